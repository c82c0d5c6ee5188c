//! Running: play and pause, one step, reset, stand up, the speed of time, the timeline, the
//! camera.

use eframe::egui;

use super::Log;
use crate::sim::Sim;
use crate::view::View;

/// The timeline's resolution (s).
pub const TIMELINE_STEP: f64 = 0.25;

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
        self.timeline(ui, sim, log);
        ui.checkbox(&mut view.follow, "Camera follows (F)");
    }

    /// The timeline: seconds before the last moment known (the present, or the end of what
    /// is being replayed); moving it pauses and goes there. Played on, the recorded inputs
    /// happen again until a person acts or "Continue from here" drops them.
    fn timeline(&mut self, ui: &mut egui::Ui, sim: &mut Sim, log: &mut Log) {
        let (first, head) = sim.timeline_span();
        let dt = sim.settings.time_step;
        // Shown on the slider's grid: a value off it would be moved onto it, and read as the
        // person's change.
        // The range starts at a whole number of slider steps before the end, so that the
        // slider's steps (counted from its start) land on the present; the value is kept in
        // it, or the slider would clamp it and report a change.
        let span = (head - first) as f64 * dt;
        let earliest = -(span / TIMELINE_STEP).floor().max(1.0) * TIMELINE_STEP;
        let behind = (head - sim.step_count) as f64 * dt;
        let mut at = (-(behind / TIMELINE_STEP).round() * TIMELINE_STEP).max(earliest);
        let slider = egui::Slider::new(&mut at, earliest..=0.0)
            .step_by(TIMELINE_STEP)
            .fixed_decimals(2)
            .text("timeline s");
        if ui
            .add_enabled(head > first, slider)
            .on_hover_text("Scrub back through the last 30 s (pauses)")
            .changed()
        {
            self.paused = true;
            let back = ((-at) / dt).round().max(0.0) as u64;
            log.result(sim.seek(head.saturating_sub(back)));
        }
        ui.horizontal(|ui| {
            let replaying = sim.replaying();
            if ui
                .add_enabled(replaying, egui::Button::new("Continue from here"))
                .on_hover_text("Forget what was recorded after this moment and run live")
                .clicked()
            {
                sim.continue_from_here();
                self.paused = false;
            }
            if replaying {
                ui.label("replaying");
            }
        });
    }
}
