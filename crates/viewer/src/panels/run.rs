//! Running: play and pause, one step, reset, stand up, the speed of time, the camera.

use eframe::egui;

use super::Log;
use crate::sim::Sim;
use crate::view::View;

/// Whether and how fast the simulation runs.
#[derive(Clone, Debug, PartialEq)]
pub struct RunPanel {
    /// Running or paused.
    pub paused: bool,
    /// Simulated seconds per real second.
    pub rate: f64,
}

impl Default for RunPanel {
    fn default() -> Self {
        RunPanel {
            paused: false,
            rate: 1.0,
        }
    }
}

impl RunPanel {
    /// Play/Pause, Step, Reset and Stand up; the speed slider; camera follow.
    pub fn ui(&mut self, ui: &mut egui::Ui, sim: &mut Sim, view: &mut View, log: &mut Log) {
        ui.horizontal(|ui| {
            let label = if self.paused { "Play" } else { "Pause" };
            if ui.button(label).clicked() {
                self.paused = !self.paused;
            }
            if ui.button("Step").clicked() {
                self.paused = true;
                log.result(sim.step());
            }
            if ui.button("Reset").clicked() {
                log.result(sim.reset());
            }
            if ui.button("Stand up").clicked() {
                log.result(sim.stand_up());
            }
        });
        ui.add(
            egui::Slider::new(&mut self.rate, 0.05..=8.0)
                .logarithmic(true)
                .text("speed x"),
        );
        ui.checkbox(&mut view.follow, "Camera follows (F)");
    }
}
