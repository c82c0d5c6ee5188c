//! What is drawn over the scene, and the switches for it: pushes, the centre of mass with its
//! velocity and the stance ankle, contact points with their forces, the servo targets as a
//! ghost pose.

use eframe::egui;
use render::{Camera, Pixmap, draw_arrow, draw_dot, draw_ring};

use crate::sim::Sim;

/// Which overlays are shown.
#[derive(Clone, Debug, PartialEq)]
pub struct Overlays {
    /// Show the centre of mass, its velocity and the stance ankle.
    pub show_com: bool,
    /// Show contact points.
    pub show_contacts: bool,
    /// Show the servo targets as a ghost pose.
    pub show_targets: bool,
}

impl Default for Overlays {
    fn default() -> Self {
        Overlays {
            show_com: true,
            show_contacts: false,
            show_targets: false,
        }
    }
}

impl Overlays {
    /// The switches and the screenshot button; returns whether a screenshot was asked for.
    pub fn ui(&mut self, ui: &mut egui::Ui) -> bool {
        ui.checkbox(&mut self.show_targets, "Joint targets (ghost limbs)");
        ui.checkbox(&mut self.show_com, "Centre of mass, velocity, stance ankle");
        ui.checkbox(&mut self.show_contacts, "Contact points");
        ui.button("Save screenshot (PNG)").clicked()
    }

    /// World-space overlays, drawn into the pixmap: pushes, centre of mass and velocity, the
    /// stance ankle, contacts.
    pub fn draw(&self, pixmap: &mut Pixmap, camera: &Camera, sim: &Sim) {
        let red = render::Color::from_rgba8(200, 40, 40, 255);
        for p in &sim.pushes {
            if let Ok(c) = sim.world.body_center(p.body) {
                let tail = c - p.force.normalize_or_zero() * (0.2 + p.force.length() / 1000.0);
                draw_arrow(pixmap, camera, tail, c, 3.0, red);
            }
        }
        if self.show_com {
            let (com, v) = sim.center_of_mass();
            draw_dot(pixmap, camera, com, 4.0, render::Color::BLACK);
            draw_arrow(
                pixmap,
                camera,
                com,
                com + 0.3 * v,
                2.0,
                render::Color::BLACK,
            );
            let stance = sim.walker.controller().stance().index();
            let ankle = sim.walker.observation().ankles[stance];
            draw_ring(
                pixmap,
                camera,
                ankle,
                6.0,
                render::Color::from_rgba8(120, 40, 160, 255),
            );
        }
        if self.show_contacts {
            let per_step = sim.settings.time_step / f64::from(sim.settings.substeps);
            for c in sim.world.contacts() {
                for p in c.points() {
                    draw_dot(pixmap, camera, p.point, 3.0, red);
                    // 1 cm of line per 10 N.
                    let force = p.normal_impulse / per_step;
                    draw_arrow(
                        pixmap,
                        camera,
                        p.point,
                        p.point + c.normal * (force * 0.001).min(0.5),
                        1.5,
                        red,
                    );
                }
            }
        }
    }

    /// The pose the servos are driving towards, as translucent items: each link placed by its
    /// servo's target angle relative to its parent's target pose, from the root as it is.
    pub fn ghost_items(sim: &Sim) -> Vec<render::Item> {
        let biped = sim.walker.biped();
        let c = biped.character();
        let world = &sim.world;
        let n = c.links.len();
        let mut angle: Vec<Option<f64>> = vec![None; n];
        let mut xf: Vec<Option<physics2d::Transform>> = vec![None; n];
        let Ok(root) = world.body_transform(biped.bodies()[c.root]) else {
            return Vec::new();
        };
        angle[c.root] = world.body_angle(biped.bodies()[c.root]).ok();
        xf[c.root] = Some(root);
        for _ in 0..n {
            for (j, joint) in c.joints.iter().enumerate() {
                if xf[joint.child].is_some() {
                    continue;
                }
                let (Some(pa), Some(pxf)) = (angle[joint.parent], xf[joint.parent]) else {
                    continue;
                };
                let Ok(Some(servo)) = world.servo(biped.joints()[j]) else {
                    return Vec::new();
                };
                let a = pa + servo.target_angle;
                let anchor = pxf.apply(joint.anchor - c.links[joint.parent].center);
                let q = physics2d::Rot::from_angle(a);
                let p = anchor - q.rotate(joint.anchor - c.links[joint.child].center);
                angle[joint.child] = Some(a);
                xf[joint.child] = Some(physics2d::Transform { p, q });
            }
        }
        let ghost = render::Color::from_rgba8(60, 170, 90, 70);
        let mut items = Vec::new();
        for (i, b) in biped.bodies().iter().enumerate() {
            let Some(transform) = xf[i] else { continue };
            if i == c.root {
                continue;
            }
            for s in world.body_shapes(*b).unwrap_or_default() {
                if let Ok(shape) = world.shape(s) {
                    items.push(render::Item {
                        shape: *shape,
                        transform,
                        color: ghost,
                    });
                }
            }
        }
        items
    }
}
