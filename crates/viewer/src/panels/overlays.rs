//! What is drawn over the scene, and the switches for it: pushes, the centre of mass with its
//! velocity and the stance ankle, contact points with their forces, the servo targets as a
//! ghost pose.

use eframe::egui;
use glam::DVec2;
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

    /// The colour key of what is shown: (colour, meaning).
    #[must_use]
    pub fn key_entries(&self) -> Vec<((u8, u8, u8), &'static str)> {
        let mut entries = vec![(PUSH_COLOR, "push, force")];
        if self.show_com {
            entries.push((COM_COLOR, "centre of mass, velocity"));
            entries.push((ANKLE_COLOR, "stance ankle"));
        }
        if self.show_contacts {
            entries.push((CONTACT_COLOR, "contact, normal force (1 cm per 10 N)"));
        }
        if self.show_targets {
            entries.push((GHOST_COLOR, "servo targets"));
        }
        entries
    }

    /// Paints the colour key in the top right corner of `rect` (the canvas).
    pub fn key(&self, painter: &egui::Painter, rect: egui::Rect) {
        let entries = self.key_entries();
        let font = egui::FontId::proportional(12.0);
        let line = 16.0;
        let width = 250.0;
        let top_right = rect.right_top() + egui::vec2(-8.0, 8.0);
        let bg = egui::Rect::from_min_size(
            top_right - egui::vec2(width, 0.0),
            egui::vec2(width, line * entries.len() as f32 + 8.0),
        );
        painter.rect_filled(bg, 4.0, egui::Color32::from_white_alpha(200));
        for (i, ((r, g, b), text)) in entries.into_iter().enumerate() {
            let y = bg.min.y + 4.0 + line * (i as f32 + 0.5);
            let dot = egui::pos2(bg.min.x + 10.0, y);
            painter.circle_filled(dot, 4.5, egui::Color32::from_rgb(r, g, b));
            painter.text(
                dot + egui::vec2(10.0, 0.0),
                egui::Align2::LEFT_CENTER,
                text,
                font.clone(),
                egui::Color32::from_gray(30),
            );
        }
    }

    /// What the shown overlays are at this moment of `sim`.
    #[must_use]
    pub fn frame(&self, sim: &Sim) -> OverlayFrame {
        let pushes = sim
            .pushes
            .iter()
            .filter_map(|p| Some((sim.world.body_center(p.body).ok()?, p.force)))
            .collect();
        let com = self.show_com.then(|| {
            let (com, v) = sim.center_of_mass();
            let stance = sim.walker.controller().stance().index();
            (com, v, sim.walker.observation().ankles[stance])
        });
        let mut contacts = Vec::new();
        if self.show_contacts {
            let per_step = sim.settings.time_step / f64::from(sim.settings.substeps);
            for c in sim.world.contacts() {
                for p in c.points() {
                    contacts.push((p.point, c.normal * (p.normal_impulse / per_step)));
                }
            }
        }
        OverlayFrame {
            pushes,
            com,
            contacts,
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
        let (r, g, b) = GHOST_COLOR;
        let ghost = render::Color::from_rgba8(r, g, b, 70);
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

/// What the overlays show at one moment, read off the simulation: drawn on the canvas, and kept
/// with the recent frames so that a GIF shows them too.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OverlayFrame {
    /// Pushes acting: the pushed body's centre (m) and the force (N).
    pub pushes: Vec<(DVec2, DVec2)>,
    /// The centre of mass (m), its velocity (m/s) and the stance ankle (m), when shown.
    pub com: Option<(DVec2, DVec2, DVec2)>,
    /// Contact points (m) and their normal forces (N), when shown.
    pub contacts: Vec<(DVec2, DVec2)>,
}

/// Overlay colours, also named in the canvas's key.
pub const PUSH_COLOR: (u8, u8, u8) = (200, 40, 40);
/// Colour of the centre of mass and its velocity.
pub const COM_COLOR: (u8, u8, u8) = (0, 0, 0);
/// Colour of the stance ankle's ring.
pub const ANKLE_COLOR: (u8, u8, u8) = (120, 40, 160);
/// Colour of contact points and forces.
pub const CONTACT_COLOR: (u8, u8, u8) = (230, 120, 0);
/// Colour of the ghost pose of the servo targets (drawn translucent).
pub const GHOST_COLOR: (u8, u8, u8) = (60, 170, 90);

fn color((r, g, b): (u8, u8, u8)) -> render::Color {
    render::Color::from_rgba8(r, g, b, 255)
}

impl OverlayFrame {
    /// Draws the overlays into `pixmap`; sizes are in pixels, the same at any zoom.
    pub fn draw(&self, pixmap: &mut Pixmap, camera: &Camera) {
        for &(c, force) in &self.pushes {
            let tail = c - force.normalize_or_zero() * (0.2 + force.length() / 1000.0);
            draw_arrow(pixmap, camera, tail, c, 3.0, color(PUSH_COLOR));
        }
        if let Some((com, v, ankle)) = self.com {
            draw_dot(pixmap, camera, com, 4.0, color(COM_COLOR));
            draw_arrow(pixmap, camera, com, com + 0.3 * v, 2.0, color(COM_COLOR));
            draw_ring(pixmap, camera, ankle, 6.0, color(ANKLE_COLOR));
        }
        for &(p, force) in &self.contacts {
            draw_dot(pixmap, camera, p, 4.5, color(CONTACT_COLOR));
            // 1 cm of line per 10 N, at most 0.5 m.
            let length = (force.length() * 0.001).min(0.5);
            let tip = p + force.normalize_or_zero() * length;
            draw_arrow(pixmap, camera, p, tip, 2.5, color(CONTACT_COLOR));
        }
    }
}
