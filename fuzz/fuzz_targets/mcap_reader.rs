//! The MCAP reader of `sinsrot plot` on arbitrary bytes: errors, never panics.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sins_cli::mcap_sink::{read_metadata_bytes, read_topics_bytes};

fuzz_target!(|data: &[u8]| {
    let _ = read_topics_bytes(data, "fuzz.mcap");
    let _ = read_metadata_bytes(data, "fuzz.mcap");
});
