//! The plots of the last seconds: the centre of mass's speed, and the watched joint's angle,
//! servo target and torque.

use eframe::egui;

use crate::sim::{HistoryPoint, Sim};

/// Plots the simulation's history; holds nothing (the watched joint is the simulation's).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Plots;

impl Plots {
    /// The joint choice and the three plots, sized to the space given.
    pub fn ui(&mut self, ui: &mut egui::Ui, sim: &mut Sim) {
        use egui_plot::{Legend, Line, Plot, PlotPoints};
        let joints: Vec<String> = sim
            .walker
            .biped()
            .character()
            .joints
            .iter()
            .map(|j| j.name.clone())
            .collect();
        ui.horizontal(|ui| {
            ui.label("Plotted joint:");
            let current = joints.get(sim.watched_joint).cloned().unwrap_or_default();
            egui::ComboBox::from_id_salt("watched")
                .selected_text(current)
                .show_ui(ui, |ui| {
                    for (i, name) in joints.iter().enumerate() {
                        ui.selectable_value(&mut sim.watched_joint, i, name.as_str());
                    }
                });
        });
        let h = &sim.history;
        let series = |f: &dyn Fn(&HistoryPoint) -> f64| -> PlotPoints {
            h.iter()
                .filter(|p| f(p).is_finite())
                .map(|p| [p.t, f(p)])
                .collect()
        };
        let height = (ui.available_height() - 8.0).max(150.0);
        let width = (ui.available_width() / 3.0 - 8.0).max(100.0);
        let plot = |id: &str| {
            Plot::new(id)
                .width(width)
                .height(height)
                .legend(Legend::default())
        };
        ui.horizontal(|ui| {
            plot("speed").show(ui, |p| {
                p.line(Line::new("COM speed (m/s)", series(&|x| x.speed)))
            });
            plot("angle").show(ui, |p| {
                p.line(Line::new("angle (rad)", series(&|x| x.angle)));
                p.line(Line::new("servo target (rad)", series(&|x| x.target)));
            });
            plot("torque").show(ui, |p| {
                p.line(Line::new("torque (N m)", series(&|x| x.torque)))
            });
        });
    }
}
