//! Two shapes from the fuzzer's bytes, stepped over ground (the property:
//! `fuzz/checks/collision_pairs.rs`). Run: see fuzz/README.md.
#![no_main]

#[path = "../checks/collision_pairs.rs"]
mod collision_pairs;

libfuzzer_sys::fuzz_target!(|data: &[u8]| collision_pairs::check(data));
