//! The character and its gait: which ones, the commanded speed, body proportions, the control
//! mode and the step rate.

use eframe::egui;
use simbicon::ControlMode;

use super::Log;
use crate::settings::Settings;
use crate::sim::Sim;

/// The gaits offered, by name (each character has its own table of each).
const GAITS: [&str; 7] = [
    "walk",
    "run",
    "crouch_walk",
    "in_place",
    "backwards",
    "stand",
    "rough",
];

/// Edits the simulation's settings directly: it holds nothing of its own.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CharacterPanel;

impl CharacterPanel {
    /// Draws the section; returns whether the character or the gait was loaded anew (so the
    /// panels that show them must follow).
    pub fn ui(&mut self, ui: &mut egui::Ui, sim: &mut Sim, log: &mut Log) -> bool {
        let mut character = sim.settings.character.clone();
        egui::ComboBox::from_label("Character")
            .selected_text(character.as_str())
            .show_ui(ui, |ui| {
                for c in simbicon::Character::builtin_names() {
                    ui.selectable_value(&mut character, c.to_string(), c);
                }
            });
        let changed = character != sim.settings.character;
        if changed {
            let settings = Settings {
                character,
                ..sim.settings.clone()
            };
            log.result(sim.apply_settings(settings));
        }
        // Choosing a gait loads it afresh, the current one too (undoing applied edits).
        let mut chosen = None;
        egui::ComboBox::from_label("Gait")
            .selected_text(sim.settings.gait.as_str())
            .show_ui(ui, |ui| {
                for g in GAITS {
                    if ui.selectable_label(sim.settings.gait == g, g).clicked() {
                        chosen = Some(g);
                    }
                }
            });
        if let Some(g) = chosen {
            log.result(sim.set_gait(g));
        }
        let changed = changed || chosen.is_some();
        if sim.walker.controller().gait().takes_commands() {
            let mut speed = sim.walker.controller().desired_speed();
            if ui
                .add(egui::Slider::new(&mut speed, -0.5..=1.5).text("desired m/s"))
                .changed()
            {
                sim.set_desired_speed(speed);
            }
        }
        Self::proportions(ui, sim, log);
        let mut torque = sim.settings.control == ControlMode::Torque;
        if ui
            .checkbox(&mut torque, "Explicit PD torques (needs a small step)")
            .changed()
        {
            let control = if torque {
                ControlMode::Torque
            } else {
                ControlMode::Servo
            };
            sim.set_control(control);
        }
        Self::stepping(ui, sim, log);
        changed
    }

    /// Leg length, torso mass and the whole body's size, as factors of the character's own.
    fn proportions(ui: &mut egui::Ui, sim: &mut Sim, log: &mut Log) {
        ui.horizontal(|ui| {
            let mut legs = sim.settings.leg_scale;
            let mut torso = sim.settings.torso_mass_scale;
            let mut size = sim.settings.body_scale;
            // A reshaping factor, 0.5 to 2.
            let factor = |ui: &mut egui::Ui, value: &mut f64, prefix: &str| {
                ui.add(
                    egui::DragValue::new(value)
                        .range(0.5..=2.0)
                        .speed(0.01)
                        .prefix(prefix),
                )
            };
            let a = factor(ui, &mut legs, "legs x");
            let b = factor(ui, &mut torso, "torso x")
                .on_hover_text("torso (root link) mass, times the character's own");
            let c = factor(ui, &mut size, "size x")
                .on_hover_text("every length, times the character's own (masses go as its cube)");
            let s = &sim.settings;
            if (a.changed() || b.changed() || c.changed())
                && (legs != s.leg_scale || torso != s.torso_mass_scale || size != s.body_scale)
            {
                let settings = Settings {
                    leg_scale: legs,
                    torso_mass_scale: torso,
                    body_scale: size,
                    ..sim.settings.clone()
                };
                log.result(sim.apply_settings(settings));
            }
        });
    }

    /// The control rate (Hz) and the physics sub-steps per control step.
    fn stepping(ui: &mut egui::Ui, sim: &mut Sim, log: &mut Log) {
        ui.horizontal(|ui| {
            let mut hz = (1.0 / sim.settings.time_step).round();
            let mut sub = sim.settings.substeps;
            let a = ui.add(
                egui::DragValue::new(&mut hz)
                    .range(60.0..=4000.0)
                    .suffix(" Hz"),
            );
            let b = ui.add(egui::DragValue::new(&mut sub).range(1..=16).suffix(" sub"));
            if a.changed() || b.changed() {
                log.result(sim.set_stepping(1.0 / hz, sub));
            }
        });
    }
}
