//! `sinsrot import-motion`: a gnss-ins-sim motion definition CSV to scenario TOML.
//!
//! The conversion must never panic, and the TOML it returns must parse as a scenario.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sins_core::scenario::Scenario;

fuzz_target!(|data: &[u8]| {
    // The CLI reads the file as UTF-8 text.
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match sins_cli::commands::import_motion::import_motion_str(text, "fuzz.csv") {
        Ok(toml) => {
            if let Err(e) = Scenario::from_toml_str(&toml) {
                panic!("the imported scenario does not parse: {e}\n{toml}");
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
