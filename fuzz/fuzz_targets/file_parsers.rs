//! Any bytes as a scenario, character and gait file (the property: `fuzz/checks/file_parsers.rs`).
//! Run: see fuzz/README.md.
#![no_main]

#[path = "../checks/file_parsers.rs"]
mod file_parsers;

libfuzzer_sys::fuzz_target!(|data: &[u8]| file_parsers::check(data));
