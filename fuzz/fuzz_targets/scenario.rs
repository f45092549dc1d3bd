//! Scenario TOML text with `--set` overrides.
//!
//! The input is the TOML text, then optionally a NUL byte and override lines
//! `key.path=value` (one per line, split at the first `=` as the CLI splits `--set`).
//! Whatever parses must validate, write back to TOML that parses to the same scenario, and
//! convert to an engine configuration.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sins_core::scenario::Scenario;

fuzz_target!(|data: &[u8]| {
    let (text, overrides) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (data, &[][..]),
    };
    // Scenario files and `--set` arguments reach the parser as UTF-8 text.
    let (Ok(text), Ok(overrides)) = (std::str::from_utf8(text), std::str::from_utf8(overrides))
    else {
        return;
    };
    let scenario = match Scenario::from_toml_str(text) {
        Ok(s) => s,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    check(&scenario);
    let pairs: Vec<(String, String)> = overrides
        .lines()
        .map(|l| match l.split_once('=') {
            Some((k, v)) => (k.to_string(), v.to_string()),
            None => (l.to_string(), String::new()),
        })
        .collect();
    if pairs.is_empty() {
        return;
    }
    match scenario.with_overrides(&pairs) {
        Ok(s) => check(&s),
        Err(e) => {
            let _ = e.to_string();
        }
    }
});

/// What every scenario from the parser must satisfy.
fn check(s: &Scenario) {
    s.validate().expect("a parsed scenario validates");
    let toml = s.to_toml();
    let back = Scenario::from_toml_str(&toml)
        .unwrap_or_else(|e| panic!("to_toml output does not parse: {e}\n{toml}"));
    assert_eq!(&back, s, "to_toml does not round-trip:\n{toml}");
    // The parameters are documented as valid overrides that reproduce the scenario.
    let again = s
        .with_overrides(&s.parameters())
        .unwrap_or_else(|e| panic!("parameters are not valid overrides: {e}"));
    assert_eq!(&again, s, "parameters as overrides change the scenario");
    let _ = s.to_sim_config();
}
