//! The gait editor: the current gait's table (durations, balance gains, targets and gains by
//! joint role), edited and applied to the walker.

use eframe::egui;

use super::Log;
use crate::sim::Sim;

/// The gait being edited.
#[derive(Clone, Debug, Default)]
pub struct GaitEditor {
    /// The edited copy, while the editor is open.
    pub edited: Option<simbicon::Gait>,
}

impl GaitEditor {
    /// The toggle, and while open the table and its Apply and Revert buttons.
    pub fn ui(&mut self, ui: &mut egui::Ui, sim: &mut Sim, log: &mut Log) {
        let open = self.edited.is_some();
        if ui.selectable_label(open, "Edit the gait table").clicked() {
            self.edited = if open {
                None
            } else {
                Some(sim.walker.controller().gait().clone())
            };
        }
        let Some(gait) = self.edited.as_mut() else {
            return;
        };
        let mut apply = false;
        for (i, st) in gait.states.iter_mut().enumerate() {
            ui.collapsing(
                format!("state {i} ({:?} stance, next {})", st.stance, st.next),
                |ui| {
                    match &mut st.end {
                        simbicon::EndCondition::Time(d)
                        | simbicon::EndCondition::TimeOrContact(d) => {
                            ui.add(
                                egui::DragValue::new(d)
                                    .speed(0.005)
                                    .range(0.01..=5.0)
                                    .prefix("duration ")
                                    .suffix(" s"),
                            );
                        }
                        simbicon::EndCondition::Contact => {
                            ui.label("ends at swing-foot contact");
                        }
                        simbicon::EndCondition::Never => {
                            ui.label("never ends");
                        }
                    }
                    ui.add(
                        egui::DragValue::new(&mut st.com_distance_gain)
                            .speed(0.01)
                            .prefix("c_d ")
                            .suffix(" rad/m"),
                    );
                    ui.add(
                        egui::DragValue::new(&mut st.com_velocity_gain)
                            .speed(0.01)
                            .prefix("c_v ")
                            .suffix(" rad s/m"),
                    );
                    egui::Grid::new(format!("targets{i}")).show(ui, |ui| {
                        for (key, value) in st.targets.iter_mut() {
                            ui.label(key.as_str());
                            ui.add(egui::DragValue::new(value).speed(0.005).suffix(" rad"));
                            match st.gains.get_mut(key) {
                                Some(g) => gains_ui(ui, g),
                                None => {
                                    ui.label("default gains");
                                }
                            }
                            ui.end_row();
                        }
                        // Overrides of joints without a target (e.g. the torso's gains).
                        for (key, g) in st
                            .gains
                            .iter_mut()
                            .filter(|(k, _)| !st.targets.contains_key(*k))
                        {
                            ui.label(key.as_str());
                            ui.label("");
                            gains_ui(ui, g);
                            ui.end_row();
                        }
                    });
                },
            );
        }
        let mut revert = false;
        ui.horizontal(|ui| {
            apply = ui.button("Apply to the walker").clicked();
            revert = ui
                .button("Revert")
                .on_hover_text("Back to the built-in or loaded gait, on the walker too")
                .clicked();
        });
        if apply && let Some(g) = self.edited.clone() {
            log.result(sim.set_gait_table(g));
        }
        if revert {
            self.revert(sim, log);
        }
    }

    /// Reloads the gait the settings name (built-in or file) onto the walker and into the
    /// table, whatever was applied since.
    pub fn revert(&mut self, sim: &mut Sim, log: &mut Log) {
        let source = sim.settings.gait.clone();
        let r = sim.set_gait(&source);
        if r.is_ok() && self.edited.is_some() {
            self.edited = Some(sim.walker.controller().gait().clone());
        }
        log.result(r);
    }
}

/// A gain override's kp (N m/rad) and kd (N m s/rad) fields.
fn gains_ui(ui: &mut egui::Ui, g: &mut simbicon::GainOverride) {
    ui.add(
        egui::DragValue::new(&mut g.kp)
            .speed(1.0)
            .range(0.0..=5000.0)
            .prefix("kp "),
    );
    ui.add(
        egui::DragValue::new(&mut g.kd)
            .speed(0.1)
            .range(0.0..=500.0)
            .prefix("kd "),
    );
}
