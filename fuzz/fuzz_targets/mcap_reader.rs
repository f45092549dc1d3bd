//! The MCAP reader of `sinsrot plot` on arbitrary bytes: errors, never panics.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sins_mcap::{metadata_from_bytes, topics_from_bytes};

fuzz_target!(|data: &[u8]| {
    let _ = topics_from_bytes(data, "fuzz.mcap");
    let _ = metadata_from_bytes(data, "fuzz.mcap");
});
