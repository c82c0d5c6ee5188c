//! The status lines: time, gait and state, speed, distance and steps, the balance feedback,
//! a fall.

use eframe::egui::{self, Color32};

use crate::sim::Sim;

/// Shows what the simulation is doing; holds nothing.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StatusPanel;

impl StatusPanel {
    /// The lines, from the simulation as it is.
    pub fn ui(&self, ui: &mut egui::Ui, sim: &Sim) {
        let c = sim.walker.controller();
        let (com, v) = sim.center_of_mass();
        ui.label(format!("t = {:.2} s", sim.world.time()));
        ui.label(format!(
            "gait {}, state {} for {:.2} s, stance {:?}",
            c.gait().name,
            c.state(),
            c.time_in_state(),
            c.stance()
        ));
        if let Some(g) = c.pending_gait() {
            ui.label(format!(
                "{}: stepping to a stop; starts at a foot strike below {:.2} m/s",
                g.name, g.start_below_speed
            ));
        }
        ui.label(format!(
            "speed {:.2} m/s, distance {:.2} m, {} steps",
            v.x,
            com.x - sim.start_x,
            sim.steps
        ));
        let fb = c.feedback();
        ui.label(format!(
            "balance: d {:.3} m, v {:.2} m/s, swing hip {:+.3} rad",
            fb.distance, fb.velocity, fb.swing_hip_correction
        ));
        if let Some(t) = sim.fell_at {
            ui.colored_label(
                Color32::from_rgb(190, 40, 40),
                format!("fell at {t:.2} s: press Stand up"),
            );
        }
    }
}
