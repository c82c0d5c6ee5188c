//! Reliability: hostile files, abuse of the engine and the walker, determinism, property tests
//! and a short soak (the long soak is a documented command: see `soak.rs`).

mod abuse;
mod files;
mod fuzz_replay;
mod properties;
