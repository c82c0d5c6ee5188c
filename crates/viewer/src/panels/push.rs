//! Pushes: force, duration and the body pushed; buttons (and the arrow keys) push.

use eframe::egui;
use glam::DVec2;

use crate::sim::Sim;

/// The next push's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct PushPanel {
    /// Push magnitude (N).
    pub force: f64,
    /// Push duration (s).
    pub duration: f64,
    /// Index of the link pushed.
    pub link: usize,
}

impl PushPanel {
    /// The default push on link `link` (the character's push link).
    #[must_use]
    pub fn new(link: usize) -> PushPanel {
        PushPanel {
            force: 300.0,
            duration: 0.2,
            link,
        }
    }

    /// Pushes the character forwards (+1) or backwards (-1).
    pub fn push(&self, sim: &mut Sim, direction: f64) {
        let f = DVec2::new(direction * self.force, 0.0);
        sim.push(self.link, f, self.duration);
    }

    /// The sliders, the body choice and the push buttons.
    pub fn ui(&mut self, ui: &mut egui::Ui, sim: &mut Sim) {
        ui.label("Push (arrow keys)");
        ui.add(egui::Slider::new(&mut self.force, 0.0..=2000.0).text("N"));
        ui.add(egui::Slider::new(&mut self.duration, 0.05..=1.0).text("s"));
        let links: Vec<String> = sim
            .walker
            .biped()
            .character()
            .links
            .iter()
            .map(|l| l.name.clone())
            .collect();
        let current = links.get(self.link).cloned().unwrap_or_default();
        egui::ComboBox::from_label("pushed body")
            .selected_text(current)
            .show_ui(ui, |ui| {
                for (i, name) in links.iter().enumerate() {
                    ui.selectable_value(&mut self.link, i, name.as_str());
                }
            });
        ui.horizontal(|ui| {
            if ui.button("Push back").clicked() {
                self.push(sim, -1.0);
            }
            if ui.button("Push forward").clicked() {
                self.push(sim, 1.0);
            }
        });
    }
}
