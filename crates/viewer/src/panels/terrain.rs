//! The ground: flat, a slope, a step, stairs or random ground, changed while the character
//! walks.

use eframe::egui;
use scenario::Terrain;

use super::Log;
use crate::sim::Sim;

/// Terrain choices in the panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TerrainKind {
    /// Flat ground.
    Flat,
    /// A slope from 1 m ahead.
    Slope,
    /// One step.
    Step,
    /// Stairs up.
    Stairs,
    /// Random piecewise-flat ground.
    Random,
}

/// The terrain being edited; applied to the simulation when it changes.
#[derive(Clone, Debug, PartialEq)]
pub struct TerrainPanel {
    /// Terrain kind.
    pub kind: TerrainKind,
    /// Slope angle (degrees).
    pub slope_deg: f64,
    /// Step height (m).
    pub step_height: f64,
    /// Random terrain seed.
    pub seed: u64,
}

impl Default for TerrainPanel {
    fn default() -> Self {
        TerrainPanel {
            kind: TerrainKind::Flat,
            slope_deg: 0.0,
            step_height: 0.1,
            seed: 1,
        }
    }
}

impl TerrainPanel {
    /// The panel showing `terrain` (with `seed` for random ground).
    #[must_use]
    pub fn showing(terrain: &Terrain, seed: u64) -> TerrainPanel {
        let mut panel = TerrainPanel::default();
        match *terrain {
            Terrain::Flat => {}
            Terrain::Slope { angle_deg, .. } => {
                panel.kind = TerrainKind::Slope;
                panel.slope_deg = angle_deg;
            }
            Terrain::Step { height, .. } => {
                panel.kind = TerrainKind::Step;
                panel.step_height = height;
            }
            Terrain::Stairs { rise, .. } => {
                panel.kind = TerrainKind::Stairs;
                panel.step_height = rise;
            }
            Terrain::Random { .. } => {
                panel.kind = TerrainKind::Random;
                panel.seed = seed;
            }
        }
        panel
    }

    /// The terrain the panel describes.
    #[must_use]
    pub fn terrain(&self) -> Terrain {
        match self.kind {
            TerrainKind::Flat => Terrain::Flat,
            TerrainKind::Slope => Terrain::Slope {
                start: 1.0,
                angle_deg: self.slope_deg,
            },
            TerrainKind::Step => Terrain::Step {
                start: 1.5,
                height: self.step_height,
            },
            TerrainKind::Stairs => Terrain::Stairs {
                start: 1.5,
                rise: self.step_height,
                run: 0.3,
                count: 10,
            },
            TerrainKind::Random => Terrain::Random {
                start: 1.0,
                max_height: 0.03,
                min_length: 0.5,
                max_length: 1.0,
            },
        }
    }

    /// The kind buttons and the kind's setting; a change rebuilds the ground.
    pub fn ui(&mut self, ui: &mut egui::Ui, sim: &mut Sim, log: &mut Log) {
        ui.label("Terrain");
        let before = self.clone();
        ui.horizontal_wrapped(|ui| {
            for (k, name) in [
                (TerrainKind::Flat, "flat"),
                (TerrainKind::Slope, "slope"),
                (TerrainKind::Step, "step"),
                (TerrainKind::Stairs, "stairs"),
                (TerrainKind::Random, "random"),
            ] {
                ui.selectable_value(&mut self.kind, k, name);
            }
        });
        match self.kind {
            TerrainKind::Slope => {
                ui.add(egui::Slider::new(&mut self.slope_deg, -20.0..=20.0).text("slope deg"));
            }
            TerrainKind::Step | TerrainKind::Stairs => {
                ui.add(egui::Slider::new(&mut self.step_height, -0.4..=0.4).text("height m"));
            }
            TerrainKind::Random => {
                ui.add(
                    egui::DragValue::new(&mut self.seed)
                        .range(0..=u64::from(u32::MAX))
                        .prefix("seed "),
                );
            }
            TerrainKind::Flat => {}
        }
        if *self != before {
            log.result(sim.set_terrain(self.terrain(), self.seed));
        }
    }
}
