//! Helpers for the tests that run the `biped2d` binary.

use std::path::PathBuf;
use std::process::Command;

/// Runs `biped2d` with `args`: (exit code, standard output, standard error).
pub fn biped2d(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_biped2d"))
        .args(args)
        .output()
        .expect("runs biped2d");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Writes `text` to `name` in this test process's own temporary folder; returns the path.
pub fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("biped2d-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write");
    p
}
