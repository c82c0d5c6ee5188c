//! # viewer
//!
//! The interactive biped2d viewer (egui/eframe). The scene is drawn by the `render` crate into
//! a tiny-skia pixmap and shown as a texture; the simulation ([`Sim`]) and the camera
//! ([`View`]) hold no egui, so they are tested on their own.
//!
//! `biped2d` with no arguments opens it; `biped2d view SCENARIO` opens a scenario's character,
//! gait and terrain, and `biped2d view SESSION` replays a recorded session ([`session`]).

#![forbid(unsafe_code)]

mod app;
mod panels;
mod recent;
mod screenshot;
pub mod session;
mod settings;
mod sim;
mod view;

use std::path::Path;

pub use app::{PANEL_WIDTH, STATUS_BAR_HEIGHT, ViewerApp};
/// The egui version the viewer is built with, for tests and embedders.
pub use eframe::egui;
pub use panels::{
    CharacterPanel, FilesPanel, GaitEditor, Log, OverlayFrame, Overlays, Plots, PushPanel,
    RunPanel, StatusBar, TIMELINE_STEP, TOAST_SECONDS, TerrainKind, TerrainPanel, ThrowPanel,
};
pub use recent::{GIF_SECONDS, RecentFrames};
pub use screenshot::Screenshot;
pub use session::{Input, Recording, Thrown, Timed};
pub use settings::Settings;
pub use sim::timeline::{End, Finished, KEYFRAME_SECONDS, WINDOW_SECONDS};
pub use sim::{ActivePush, HISTORY_SECONDS, HistoryPoint, Sim};
pub use view::{View, slingshot_velocity};

/// The simulation a file starts: a scenario's character, gait and terrain, or a recorded
/// session replayed from its start.
pub fn open(path: &Path) -> Result<Sim, scenario::Error> {
    let text = datafile::read_text(path, session::MAX_SESSION_BYTES)?;
    if Recording::is_session(&text) {
        let recording = Recording::from_toml(&path.display().to_string(), &text)?;
        Sim::from_recording(&recording)
    } else {
        Sim::new(Settings::from_scenario_file(path)?, 0.0)
    }
}

/// Opens the viewer window on `sim` (blocks until it closes); with a screenshot, saves the
/// whole window after that much simulated time and closes.
pub fn run(sim: Sim, screenshot: Option<Screenshot>) -> Result<(), String> {
    let mut app = ViewerApp::new(sim);
    let outcome = screenshot::Outcome::default();
    if let Some(shot) = screenshot {
        app.take_screenshot(shot, outcome.clone());
    }
    let options = eframe::NativeOptions {
        viewport: eframe::egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 820.0])
            .with_title("biped2d"),
        ..eframe::NativeOptions::default()
    };
    eframe::run_native("biped2d", options, Box::new(|_cc| Ok(Box::new(app))))
        .map_err(|e| e.to_string())?;
    match outcome.lock().map_err(|e| e.to_string())?.take() {
        Some(written) => written,
        None => Ok(()),
    }
}
