//! # viewer
//!
//! The interactive biped2d viewer (egui/eframe). The scene is drawn by the `render` crate into
//! a tiny-skia pixmap and shown as a texture; the simulation ([`Sim`]) and the camera
//! ([`View`]) hold no egui, so they are tested on their own.
//!
//! `biped2d` with no arguments opens it; `biped2d view SCENARIO` opens a scenario's character,
//! gait and terrain.

#![forbid(unsafe_code)]

mod app;
mod panels;
mod recent;
mod screenshot;
mod sim;
mod view;

use std::path::Path;

pub use app::{PANEL_WIDTH, STATUS_BAR_HEIGHT, ViewerApp};
/// The egui version the viewer is built with, for tests and embedders.
pub use eframe::egui;
pub use panels::{
    CharacterPanel, FilesPanel, GaitEditor, Log, OverlayFrame, Overlays, Plots, PushPanel,
    RunPanel, StatusBar, TOAST_SECONDS, TerrainKind, TerrainPanel, ThrowPanel,
};
pub use recent::{GIF_SECONDS, RecentFrames};
pub use screenshot::Screenshot;
pub use sim::{ActivePush, HISTORY_SECONDS, HistoryPoint, Settings, Sim};
pub use view::{View, slingshot_velocity};

/// Opens the viewer window (blocks until it closes). With a scenario file, starts from its
/// character, gait and terrain; with a screenshot, saves the whole window after that much
/// simulated time and closes.
pub fn run(scenario: Option<&Path>, screenshot: Option<Screenshot>) -> Result<(), String> {
    let settings = match scenario {
        None => Settings::default(),
        Some(path) => Settings::from_scenario_file(path).map_err(|e| e.to_string())?,
    };
    let sim = Sim::new(settings, 0.0).map_err(|e| e.to_string())?;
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
