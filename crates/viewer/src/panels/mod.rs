//! The control panel's sections, each a struct holding what it edits with a `ui` method that
//! draws it and applies its changes to the simulation. `app.rs` lays them out in order.

mod character;
mod files;
mod gait_editor;
pub(crate) mod overlays;
mod plots;
mod push;
mod run;
mod status;
mod terrain;
mod throw;

pub use character::CharacterPanel;
pub use files::FilesPanel;
pub use gait_editor::GaitEditor;
pub use overlays::{OverlayFrame, Overlays};
pub use plots::Plots;
pub use push::PushPanel;
pub use run::RunPanel;
pub use status::StatusPanel;
pub use terrain::{TerrainKind, TerrainPanel};
pub use throw::ThrowPanel;

use eframe::egui::{self, Color32};

/// The panel's error and message lines.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Log {
    /// The last error, shown until dismissed.
    pub error: Option<String>,
    /// The last message (saved files, ...).
    pub message: Option<String>,
}

impl Log {
    /// Keeps the error of `r`, if any.
    pub fn result(&mut self, r: Result<(), scenario::Error>) {
        if let Err(e) = r {
            self.error = Some(e.to_string());
        }
    }

    /// The outcome of writing `what` to `path`.
    pub fn wrote(&mut self, r: std::io::Result<()>, what: &str, path: &std::path::Path) {
        match r {
            Ok(()) => self.message = Some(format!("saved {what} to {}", path.display())),
            Err(e) => self.error = Some(format!("cannot write {}: {e}", path.display())),
        }
    }

    /// The error (with a button that dismisses it) and the message.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        if let Some(e) = self.error.clone() {
            ui.colored_label(Color32::from_rgb(190, 40, 40), format!("Error: {e}"));
            if ui.button("Dismiss").clicked() {
                self.error = None;
            }
        }
        if let Some(m) = &self.message {
            ui.label(m.as_str());
        }
    }
}
