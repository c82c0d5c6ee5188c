//! The repository's layout rule: no Rust source file over 800 lines (split one that grows past
//! it into a folder of files, as physics2d's `joint/` and `contact/` are).

use std::path::{Path, PathBuf};

const LIMIT: usize = 800;

/// Every `.rs` file under `dir`, build output left aside.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries {
        let path = entry.expect("directory entry").path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n == "target") {
                continue;
            }
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn no_rust_source_file_is_over_800_lines() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["crates", "src", "tests", "benches", "fuzz"] {
        rust_files(&root.join(dir), &mut files);
    }
    assert!(files.len() > 50, "the sources were found: {}", files.len());
    let mut long: Vec<String> = files
        .iter()
        .filter_map(|path| {
            let lines = std::fs::read_to_string(path).ok()?.lines().count();
            (lines > LIMIT).then(|| format!("{}: {lines} lines", path.display()))
        })
        .collect();
    long.sort();
    assert!(long.is_empty(), "over {LIMIT} lines:\n{}", long.join("\n"));
}
