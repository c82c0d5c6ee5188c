//! The fuzz targets' properties (`fuzz/checks/`) replayed on their seeds and on every crash
//! regression (`fuzz/seeds/TARGET/`, `fuzz/regressions/TARGET/`), and, for the file parsers, on
//! every shipped scenario, character and gait file: what `cargo fuzz` found stays fixed
//! without the fuzzer.

use std::path::{Path, PathBuf};

#[path = "../../fuzz/checks/collision_pairs.rs"]
mod collision_pairs;
#[path = "../../fuzz/checks/file_parsers.rs"]
mod file_parsers;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The files directly in `dir` (none if it does not exist), sorted.
fn files_in(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = match std::fs::read_dir(dir) {
        Ok(entries) => entries
            .map(|e| e.expect("directory entry").path())
            .filter(|p| p.is_file())
            .collect(),
        Err(_) => Vec::new(),
    };
    out.sort();
    out
}

/// The seeds and the crash regressions of a target.
fn inputs(target: &str) -> Vec<PathBuf> {
    let fuzz = root().join("fuzz");
    let mut out = files_in(&fuzz.join("seeds").join(target));
    out.extend(files_in(&fuzz.join("regressions").join(target)));
    out
}

fn replay(inputs: &[PathBuf], check: fn(&[u8])) {
    for path in inputs {
        let data = std::fs::read(path).expect("input readable");
        let outcome = std::panic::catch_unwind(|| check(&data));
        assert!(outcome.is_ok(), "{} fails its property", path.display());
    }
}

#[test]
fn the_collision_pair_seeds_and_regressions_hold() {
    let inputs = inputs("collision_pairs");
    assert!(inputs.len() >= 10, "seeds found: {}", inputs.len());
    replay(&inputs, collision_pairs::check);
}

#[test]
fn the_file_parser_seeds_regressions_and_shipped_files_hold() {
    let mut inputs = inputs("file_parsers");
    assert!(inputs.len() >= 10, "seeds found: {}", inputs.len());
    let data = root().join("crates/simbicon/data");
    for dir in [
        root().join("scenarios"),
        data.join("characters"),
        data.join("gaits"),
    ] {
        inputs.extend(
            files_in(&dir)
                .into_iter()
                .filter(|p| p.extension().is_some_and(|e| e == "toml")),
        );
    }
    replay(&inputs, file_parsers::check);
}
