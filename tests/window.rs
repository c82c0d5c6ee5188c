//! The viewer in a real X11 window: `biped2d view SCENARIO --screenshot FILE --after SECONDS`
//! opens it, runs the scenario's character for that long, saves the whole window and exits.
//!
//! Needs a display, so `cargo test` leaves it out (`test = false` in Cargo.toml); CI runs it
//! under Xvfb: `xvfb-run -a -s "-screen 0 1280x900x24" cargo test --test window`.

use std::process::Command;

/// Counts the pixels of `image` within 12 levels of `(r, g, b)`.
fn count(image: &[u8], (r, g, b): (u8, u8, u8)) -> usize {
    image
        .chunks_exact(4)
        .filter(|p| p[0].abs_diff(r) <= 12 && p[1].abs_diff(g) <= 12 && p[2].abs_diff(b) <= 12)
        .count()
}

#[test]
fn a_screenshot_of_the_real_window_shows_the_panel_the_character_and_the_status_bar() {
    let dir = std::env::temp_dir().join(format!("window-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let png = dir.join("window.png");
    let root = env!("CARGO_MANIFEST_DIR");
    let out = Command::new(env!("CARGO_BIN_EXE_biped2d"))
        .args(["view", &format!("{root}/scenarios/walk_human16.toml")])
        .arg("--screenshot")
        .arg(&png)
        .args(["--after", "1.5"])
        .output()
        .expect("biped2d runs");
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    let decoded = render::Pixmap::load_png(&png).expect("a PNG");
    assert_eq!(
        (decoded.width(), decoded.height()),
        (1280, 820),
        "the whole window"
    );
    let data = decoded.data();
    // human16's right limbs (orange), its left ones (blue), the ground, the dark panel.
    let orange = count(data, (230, 145, 56));
    let blue = count(data, (52, 101, 164));
    let ground = count(data, (196, 186, 168));
    let panel = count(data, (27, 27, 27));
    assert!(
        orange > 2000 && blue > 2000,
        "the character: {orange} orange, {blue} blue"
    );
    assert!(ground > 50_000, "the ground: {ground} pixels");
    assert!(panel > 100_000, "the panels: {panel} pixels");
    let _ = std::fs::remove_dir_all(&dir);
}
