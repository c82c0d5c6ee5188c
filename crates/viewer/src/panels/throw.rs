//! Throwing: what is thrown (balls or boxes, size, mass); the slingshot is on the canvas.

use eframe::egui;
use glam::DVec2;

use super::Log;
use crate::sim::Sim;

/// What the next throw throws.
#[derive(Clone, Debug, PartialEq)]
pub struct ThrowPanel {
    /// Thrown ball radius, or box half-size (m).
    pub size: f64,
    /// Thrown mass (kg).
    pub mass: f64,
    /// Throw boxes instead of balls.
    pub boxes: bool,
}

impl Default for ThrowPanel {
    fn default() -> Self {
        ThrowPanel {
            size: 0.1,
            mass: 2.0,
            boxes: false,
        }
    }
}

impl ThrowPanel {
    /// Throws one from `p` (m) at velocity `v` (m/s).
    pub fn throw(&self, sim: &mut Sim, p: DVec2, v: DVec2) -> Result<(), scenario::Error> {
        if self.boxes {
            sim.throw_box(p, v, self.size, self.mass)
        } else {
            sim.throw_ball(p, v, self.size, self.mass)
        }
    }

    /// The size, mass and kind, and "Rain five" (dropped in a row above the character).
    pub fn ui(&mut self, ui: &mut egui::Ui, sim: &mut Sim, log: &mut Log) {
        ui.label("Throw (right-drag a slingshot on the canvas)");
        ui.add(egui::Slider::new(&mut self.size, 0.03..=0.4).text("size m"));
        ui.add(
            egui::Slider::new(&mut self.mass, 0.1..=50.0)
                .logarithmic(true)
                .text("kg"),
        );
        ui.checkbox(&mut self.boxes, "Boxes instead of balls");
        if ui.button("Rain five").clicked() {
            let (com, _) = sim.center_of_mass();
            for i in 0..5 {
                let p = com + DVec2::new(-1.0 + 0.5 * f64::from(i), 2.5 + 0.3 * f64::from(i));
                log.result(self.throw(sim, p, DVec2::new(0.0, -1.0)));
            }
        }
    }
}
