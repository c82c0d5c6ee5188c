//! The control panel's sections and the status bar, each a struct holding what it edits with a
//! `ui` method that draws it and applies its changes to the simulation. `app.rs` lays them out.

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
pub use run::{RunPanel, TIMELINE_STEP};
pub use status::StatusBar;
pub use terrain::{TerrainKind, TerrainPanel};
pub use throw::ThrowPanel;

/// The error and the messages, shown in the status bar.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Log {
    /// The last error, shown until dismissed.
    pub error: Option<String>,
    /// The last message (saved files, ...), shown for [`TOAST_SECONDS`].
    pub message: Option<String>,
    /// How long the message has been shown (s of real time).
    pub message_age: f64,
}

/// How long a message stays in the status bar (s).
pub const TOAST_SECONDS: f64 = 6.0;

impl Log {
    /// Keeps the error of `r`, if any.
    pub fn result(&mut self, r: Result<(), scenario::Error>) {
        if let Err(e) = r {
            self.error = Some(e.to_string());
        }
    }

    /// Shows `message` from now on, for [`TOAST_SECONDS`].
    pub fn say(&mut self, message: String) {
        self.message = Some(message);
        self.message_age = 0.0;
    }

    /// The outcome of writing `what` to `path`.
    pub fn wrote(&mut self, r: std::io::Result<()>, what: &str, path: &std::path::Path) {
        match r {
            Ok(()) => self.say(format!("saved {what} to {}", path.display())),
            Err(e) => self.error = Some(format!("cannot write {}: {e}", path.display())),
        }
    }

    /// Ages the message by a frame of `dt` seconds.
    pub fn tick(&mut self, dt: f64) {
        self.message_age += dt;
    }

    /// The message, while it is fresh.
    #[must_use]
    pub fn toast(&self) -> Option<&str> {
        self.message
            .as_deref()
            .filter(|_| self.message_age < TOAST_SECONDS)
    }
}
