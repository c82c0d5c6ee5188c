//! Files: open a scenario, load a character or a gait, save the scenario, the gait or a GIF of
//! the last seconds.

use std::path::{Path, PathBuf};

use eframe::egui;

use super::Log;
use crate::recent::RecentFrames;
use crate::sim::{Settings, Sim};

/// The path typed in the file box.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FilesPanel {
    /// Path relative to the working folder.
    pub path: String,
}

impl FilesPanel {
    /// The path box and the file buttons; returns whether a file replaced the simulation's
    /// settings (so the panels that show them must follow).
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        sim: &mut Sim,
        recent: &RecentFrames,
        log: &mut Log,
    ) -> bool {
        ui.label("Files (path relative to the working folder)");
        ui.text_edit_singleline(&mut self.path);
        let path = PathBuf::from(self.path.trim());
        let mut loaded = false;
        ui.horizontal_wrapped(|ui| {
            if ui.button("Open scenario").clicked() {
                let r = Settings::from_scenario_file(&path)
                    .map_err(scenario::Error::from)
                    .and_then(|settings| sim.apply_settings(settings));
                loaded = r.is_ok();
                log.result(r);
            }
            if ui.button("Load character").clicked() {
                let settings = Settings {
                    character: path.display().to_string(),
                    ..sim.settings.clone()
                };
                let r = sim.apply_settings(settings);
                loaded = r.is_ok();
                log.result(r);
            }
            if ui.button("Load gait").clicked() {
                let r = sim.set_gait(&path.display().to_string());
                loaded = r.is_ok();
                log.result(r);
            }
            if ui.button("Save scenario").clicked() {
                let text = sim.settings.to_scenario_toml(30.0);
                log.wrote(std::fs::write(&path, text), "the scenario", &path);
            }
            if ui.button("Save gait").clicked() {
                let gait = sim.walker.controller().gait().to_toml();
                log.wrote(std::fs::write(&path, gait), "the gait", &path);
            }
            if ui.button("Save GIF (last 5 s)").clicked() {
                save_gif(&path, sim, recent, log);
            }
        });
        loaded
    }
}

/// Saves the recent frames to `path` (`biped2d.gif` when empty).
fn save_gif(path: &Path, sim: &Sim, recent: &RecentFrames, log: &mut Log) {
    let target = if path.as_os_str().is_empty() {
        PathBuf::from("biped2d.gif")
    } else {
        path.to_path_buf()
    };
    match recent.save_gif(&target, &sim.world) {
        Ok(n) => log.say(format!("saved {} ({n} frames)", target.display())),
        Err(e) => log.error = Some(e),
    }
}
