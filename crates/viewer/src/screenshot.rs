//! `biped2d view --screenshot FILE --after SECONDS`: the whole window saved as a PNG once the
//! simulation has run that long, then the window closes (for documentation, and for tests in a
//! real window).

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use eframe::egui;
use render::Pixmap;

/// A screenshot of the whole window to take, and then close the window.
#[derive(Clone, Debug, PartialEq)]
pub struct Screenshot {
    /// The PNG file to write.
    pub path: PathBuf,
    /// Simulated time (s) to run before the picture.
    pub after: f64,
}

/// How a screenshot went: none yet, or written, or the error.
pub type Outcome = Arc<Mutex<Option<Result<(), String>>>>;

/// The screenshot in progress.
pub(crate) struct WindowShot {
    shot: Screenshot,
    requested: bool,
    outcome: Outcome,
}

impl WindowShot {
    pub(crate) fn new(shot: Screenshot, outcome: Outcome) -> WindowShot {
        WindowShot {
            shot,
            requested: false,
            outcome,
        }
    }

    /// Each frame: asks for the picture once the simulation's clock reaches the time, and
    /// closes the window once it is written (or failed).
    pub(crate) fn frame(&mut self, ctx: &egui::Context, sim_time: f64) {
        let done = self.outcome.lock().map(|o| o.is_some()).unwrap_or(true);
        if done {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            return;
        }
        if !self.requested && sim_time >= self.shot.after {
            self.requested = true;
            let (path, outcome) = (self.shot.path.clone(), self.outcome.clone());
            let repaint = ctx.clone();
            ctx.request_screenshot(move |image| {
                let written = save(&image, &path);
                if let Ok(mut o) = outcome.lock() {
                    *o = Some(written);
                }
                repaint.request_repaint();
            });
        }
        ctx.request_repaint();
    }
}

/// Writes `image` as a PNG at `path`.
fn save(image: &egui::ColorImage, path: &std::path::Path) -> Result<(), String> {
    let [w, h] = image.size;
    let mut pixmap = Pixmap::new(w as u32, h as u32).ok_or("the window has no size")?;
    for (out, c) in pixmap.data_mut().chunks_exact_mut(4).zip(&image.pixels) {
        out.copy_from_slice(&c.to_array());
    }
    pixmap
        .save_png(path)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}
