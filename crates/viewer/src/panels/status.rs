//! The status bar, always on screen: time, speed, distance, steps, gait and state, frame rate
//! and real-time factor, a fall with its "Stand up" button, and the messages; and the panel's
//! detail lines (a pending gait, the balance feedback).

use eframe::egui::{self, Color32};

use super::Log;
use crate::sim::Sim;

/// How fast the viewer draws and simulates, smoothed over the last frames.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StatusBar {
    /// Real time per drawn frame (s), smoothed.
    pub frame_time: f64,
    /// Simulated seconds per real second, smoothed.
    pub real_time_factor: f64,
}

impl Default for StatusBar {
    fn default() -> Self {
        StatusBar {
            frame_time: 1.0 / 60.0,
            real_time_factor: 0.0,
        }
    }
}

/// Weight of the newest frame in the smoothed figures.
const SMOOTHING: f64 = 0.1;

/// Red for falls and errors.
const ALARM: Color32 = Color32::from_rgb(220, 60, 60);

impl StatusBar {
    /// Takes a frame of `real` seconds (s) in which the simulation advanced `simulated` (s).
    pub fn measure(&mut self, real: f64, simulated: f64) {
        if real > 0.0 && real.is_finite() {
            self.frame_time += SMOOTHING * (real - self.frame_time);
            self.real_time_factor += SMOOTHING * (simulated / real - self.real_time_factor);
        }
    }

    /// Frames drawn per second.
    #[must_use]
    pub fn frame_rate(&self) -> f64 {
        1.0 / self.frame_time
    }

    /// The bar: the figures on the left, a fall, the error or the latest message on the right
    /// (where they never move the figures or anything else).
    pub fn ui(&self, ui: &mut egui::Ui, sim: &mut Sim, log: &mut Log) {
        let c = sim.walker.controller();
        let (com, v) = sim.center_of_mass();
        let figures = format!(
            "t {:.2} s   {:.2} m/s   {:.1} m   {} steps   {}, state {} ({:?} stance)   {:.0} fps   {:.2}x real time",
            sim.world.time(),
            v.x,
            com.x - sim.start_x,
            sim.steps,
            c.gait().name,
            c.state(),
            c.stance(),
            self.frame_rate(),
            self.real_time_factor,
        );
        ui.horizontal_centered(|ui| {
            ui.label(figures);
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                if let Some(t) = sim.fell_at {
                    if ui.button("Stand up").clicked() {
                        log.result(sim.stand_up());
                    }
                    ui.colored_label(ALARM, format!("fell at {t:.2} s"));
                }
                if let Some(e) = log.error.clone() {
                    if ui.small_button("Dismiss").clicked() {
                        log.error = None;
                    }
                    ui.colored_label(ALARM, format!("Error: {e}"))
                        .on_hover_text(e);
                } else if let Some(m) = log.toast() {
                    ui.label(m);
                }
            });
        });
    }

    /// The panel's lines: a gait waiting to start, and the balance feedback.
    pub fn details(&self, ui: &mut egui::Ui, sim: &Sim) {
        let c = sim.walker.controller();
        if let Some(g) = c.pending_gait() {
            ui.label(format!(
                "{}: stepping to a stop; starts at a foot strike below {:.2} m/s",
                g.name, g.start_below_speed
            ));
        }
        let fb = c.feedback();
        ui.label(format!(
            "balance: d {:.3} m, v {:.2} m/s, swing hip {:+.3} rad",
            fb.distance, fb.velocity, fb.swing_hip_correction
        ));
    }
}
