//! Files: open a scenario or a recorded session, load a character or a gait, save the
//! scenario, the session, the gait or a GIF of the last seconds.

use std::path::{Path, PathBuf};

use eframe::egui;

use super::Log;
use crate::recent::RecentFrames;
use crate::session::Recording;
use crate::settings::Settings;
use crate::sim::Sim;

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
                match sim.settings.to_scenario_toml(30.0) {
                    Ok(text) => log.wrote(std::fs::write(&path, text), "the scenario", &path),
                    Err(e) => log.error = Some(e),
                }
            }
            if ui
                .button("Open session")
                .on_hover_text("Replay a recorded session from its start")
                .clicked()
            {
                let r = Recording::from_file(&path)
                    .map_err(scenario::Error::from)
                    .and_then(|rec| Sim::from_recording(&rec));
                match r {
                    Ok(replay) => {
                        *sim = replay;
                        loaded = true;
                        log.say(format!("replaying {}", path.display()));
                    }
                    Err(e) => log.error = Some(e.to_string()),
                }
            }
            if ui
                .button("Save session")
                .on_hover_text("Everything done since the start, for biped2d simulate to replay")
                .clicked()
            {
                let target = or_default(&path, "biped2d-session.toml");
                match sim.recording().to_toml() {
                    Ok(text) => log.wrote(std::fs::write(&target, text), "the session", &target),
                    Err(e) => log.error = Some(e),
                }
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

/// `path`, or `default` when it is empty.
fn or_default(path: &Path, default: &str) -> PathBuf {
    if path.as_os_str().is_empty() {
        PathBuf::from(default)
    } else {
        path.to_path_buf()
    }
}

/// Saves the recent frames to `path` (`biped2d.gif` when empty).
fn save_gif(path: &Path, sim: &Sim, recent: &RecentFrames, log: &mut Log) {
    let target = or_default(path, "biped2d.gif");
    match recent.save_gif(&target, &sim.world) {
        Ok(n) => log.say(format!("saved {} ({n} frames)", target.display())),
        Err(e) => log.error = Some(e),
    }
}
