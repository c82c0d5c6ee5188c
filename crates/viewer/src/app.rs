//! The egui application: a canvas drawn by `render`, a control panel, plots.

use eframe::egui::{
    self, Color32, Key, PointerButton, Pos2, Rect, Sense, Stroke, TextureHandle, TextureOptions,
};
use glam::DVec2;
use render::{
    Camera, GifWriter, Palette, Pixmap, draw_arrow, draw_dot, draw_ground, draw_items, draw_ring,
    snapshot_bodies,
};
use scenario::Terrain;
use simbicon::ControlMode;

use crate::sim::{Settings, Sim};
use crate::view::{View, slingshot_velocity};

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

/// What the panel edits; applied to the simulation when it changes.
#[derive(Clone, Debug, PartialEq)]
pub struct Controls {
    /// Running or paused.
    pub paused: bool,
    /// Simulated seconds per real second.
    pub rate: f64,
    /// Push magnitude (N).
    pub push_force: f64,
    /// Push duration (s).
    pub push_duration: f64,
    /// Index of the link pushed.
    pub push_link: usize,
    /// Terrain kind.
    pub terrain: TerrainKind,
    /// Slope angle (degrees).
    pub slope_deg: f64,
    /// Step height (m).
    pub step_height: f64,
    /// Random terrain seed.
    pub seed: u64,
    /// Thrown ball radius (m).
    pub ball_radius: f64,
    /// Thrown ball mass (kg).
    pub ball_mass: f64,
    /// Throw boxes instead of balls.
    pub throw_boxes: bool,
    /// Show the centre of mass, its velocity and the stance ankle.
    pub show_com: bool,
    /// Show contact points.
    pub show_contacts: bool,
    /// Show the servo targets as a ghost pose.
    pub show_targets: bool,
}

impl Default for Controls {
    fn default() -> Self {
        Controls {
            paused: false,
            rate: 1.0,
            push_force: 300.0,
            push_duration: 0.2,
            push_link: 0,
            terrain: TerrainKind::Flat,
            slope_deg: 0.0,
            step_height: 0.1,
            seed: 1,
            ball_radius: 0.1,
            ball_mass: 2.0,
            throw_boxes: false,
            show_com: true,
            show_contacts: false,
            show_targets: false,
        }
    }
}

impl Controls {
    fn terrain(&self) -> Terrain {
        match self.terrain {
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
}

const GAITS: [&str; 7] = [
    "walk",
    "run",
    "crouch_walk",
    "in_place",
    "backwards",
    "stand",
    "rough",
];

/// The viewer.
pub struct ViewerApp {
    /// The simulation.
    pub sim: Sim,
    /// The panel's state.
    pub controls: Controls,
    /// The camera.
    pub view: View,
    /// The last error, shown until dismissed.
    pub error: Option<String>,
    /// The last message (saved files, ...).
    pub message: Option<String>,
    pixmap: Option<Pixmap>,
    texture: Option<TextureHandle>,
    sling: Option<DVec2>,
    camera: Option<Camera>,
    canvas_rect: Option<Rect>,
    screenshots: u32,
    /// The last seconds as drawn items, for "Save GIF": (time, centre of mass, items).
    recent: std::collections::VecDeque<(f64, DVec2, Vec<render::Item>)>,
    /// The gait being edited in the table, if the editor is open.
    pub edited_gait: Option<simbicon::Gait>,
    /// Path typed in the file box.
    pub file_path: String,
}

/// Seconds of recent frames kept for the GIF export.
pub const GIF_SECONDS: f64 = 5.0;

impl ViewerApp {
    /// A viewer around a simulation.
    #[must_use]
    pub fn new(sim: Sim) -> ViewerApp {
        let push_link = sim.walker.biped().character().push_link;
        let mut controls = Controls {
            push_link,
            ..Controls::default()
        };
        match sim.settings.terrain {
            Terrain::Flat => {}
            Terrain::Slope { angle_deg, .. } => {
                controls.terrain = TerrainKind::Slope;
                controls.slope_deg = angle_deg;
            }
            Terrain::Step { height, .. } => {
                controls.terrain = TerrainKind::Step;
                controls.step_height = height;
            }
            Terrain::Stairs { rise, .. } => {
                controls.terrain = TerrainKind::Stairs;
                controls.step_height = rise;
            }
            Terrain::Random { .. } => {
                controls.terrain = TerrainKind::Random;
                controls.seed = sim.settings.seed;
            }
        }
        ViewerApp {
            sim,
            controls,
            view: View::default(),
            error: None,
            message: None,
            pixmap: None,
            texture: None,
            sling: None,
            camera: None,
            canvas_rect: None,
            screenshots: 0,
            recent: std::collections::VecDeque::new(),
            edited_gait: None,
            file_path: String::new(),
        }
    }

    /// Where a world point (m) is on the screen (egui points), as of the last frame.
    #[must_use]
    pub fn screen_position(&self, p: DVec2) -> Option<Pos2> {
        let (camera, rect) = (self.camera?, self.canvas_rect?);
        let (x, y) = camera.to_screen(p);
        let ppp = f64::from(camera.width) / f64::from(rect.width());
        Some(Pos2::new(
            rect.min.x + (f64::from(x) / ppp) as f32,
            rect.min.y + (f64::from(y) / ppp) as f32,
        ))
    }

    fn try_do(&mut self, r: Result<(), scenario::Error>) {
        if let Err(e) = r {
            self.error = Some(e.to_string());
        }
    }

    /// Pushes the character forwards (+1) or backwards (-1) with the panel's settings.
    pub fn push(&mut self, direction: f64) {
        let f = DVec2::new(direction * self.controls.push_force, 0.0);
        self.sim
            .push(self.controls.push_link, f, self.controls.push_duration);
    }

    /// Draws the whole UI into the root `ui` and advances the simulation by `dt` (s) of real
    /// time.
    pub fn ui(&mut self, ui: &mut egui::Ui, dt: f64) {
        let ctx = ui.ctx().clone();
        self.keys(&ctx);
        if !self.controls.paused {
            let r = self.sim.advance(dt, self.controls.rate).map(|_| ());
            self.try_do(r);
        }
        egui::Panel::left("controls")
            .resizable(false)
            .default_size(280.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.panel(ui));
            });
        egui::Panel::bottom("plots")
            .resizable(true)
            .min_size(190.0)
            .default_size(210.0)
            .show(ui, |ui| self.plots(ui));
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| self.canvas(ui));
        if !self.controls.paused {
            ctx.request_repaint();
        }
    }

    fn keys(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let (space, left, right, r, s, f) = ctx.input(|i| {
            (
                i.key_pressed(Key::Space),
                i.key_pressed(Key::ArrowLeft),
                i.key_pressed(Key::ArrowRight),
                i.key_pressed(Key::R),
                i.key_pressed(Key::S),
                i.key_pressed(Key::F),
            )
        });
        if space {
            self.controls.paused = !self.controls.paused;
        }
        if left {
            self.push(-1.0);
        }
        if right {
            self.push(1.0);
        }
        if r {
            let res = self.sim.reset();
            self.try_do(res);
        }
        if s && self.controls.paused {
            let res = self.sim.step();
            self.try_do(res);
        }
        if f {
            self.view.follow = !self.view.follow;
        }
    }

    fn panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("biped2d");
        if let Some(e) = self.error.clone() {
            ui.colored_label(Color32::from_rgb(190, 40, 40), format!("Error: {e}"));
            if ui.button("Dismiss").clicked() {
                self.error = None;
            }
        }
        if let Some(m) = &self.message {
            ui.label(m.as_str());
        }
        ui.separator();
        ui.horizontal(|ui| {
            let label = if self.controls.paused {
                "Play"
            } else {
                "Pause"
            };
            if ui.button(label).clicked() {
                self.controls.paused = !self.controls.paused;
            }
            if ui.button("Step").clicked() {
                self.controls.paused = true;
                let r = self.sim.step();
                self.try_do(r);
            }
            if ui.button("Reset").clicked() {
                let r = self.sim.reset();
                self.try_do(r);
            }
            if ui.button("Stand up").clicked() {
                let r = self.sim.stand_up();
                self.try_do(r);
            }
        });
        ui.add(
            egui::Slider::new(&mut self.controls.rate, 0.05..=8.0)
                .logarithmic(true)
                .text("speed x"),
        );
        ui.checkbox(&mut self.view.follow, "Camera follows (F)");

        ui.separator();
        let mut character = self.sim.settings.character.clone();
        egui::ComboBox::from_label("Character")
            .selected_text(character.as_str())
            .show_ui(ui, |ui| {
                for c in ["biped7", "human16"] {
                    ui.selectable_value(&mut character, c.to_string(), c);
                }
            });
        if character != self.sim.settings.character {
            let settings = Settings {
                character,
                ..self.sim.settings.clone()
            };
            let r = self.sim.apply_settings(settings);
            self.try_do(r);
            self.controls.push_link = self.sim.walker.biped().character().push_link;
        }
        let mut gait = self.sim.settings.gait.clone();
        egui::ComboBox::from_label("Gait")
            .selected_text(gait.as_str())
            .show_ui(ui, |ui| {
                for g in &GAITS {
                    ui.selectable_value(&mut gait, (*g).to_string(), *g);
                }
            });
        if gait != self.sim.settings.gait {
            let r = self.sim.set_gait(&gait);
            self.try_do(r);
        }
        if self.sim.walker.controller().gait().takes_speed {
            let mut speed = self.sim.settings.desired_speed;
            if ui
                .add(egui::Slider::new(&mut speed, -0.5..=1.5).text("desired m/s"))
                .changed()
            {
                self.sim.set_desired_speed(speed);
            }
        }
        ui.horizontal(|ui| {
            let mut legs = self.sim.settings.leg_scale;
            let mut torso = self.sim.settings.torso_mass_scale;
            let a = ui.add(
                egui::DragValue::new(&mut legs)
                    .range(0.5..=2.0)
                    .speed(0.01)
                    .prefix("legs x"),
            );
            let b = ui.add(
                egui::DragValue::new(&mut torso)
                    .range(0.5..=2.0)
                    .speed(0.01)
                    .prefix("torso mass x"),
            );
            if (a.changed() || b.changed())
                && (legs != self.sim.settings.leg_scale
                    || torso != self.sim.settings.torso_mass_scale)
            {
                let settings = Settings {
                    leg_scale: legs,
                    torso_mass_scale: torso,
                    ..self.sim.settings.clone()
                };
                let r = self.sim.apply_settings(settings);
                self.try_do(r);
            }
        });
        let mut torque = self.sim.settings.control == ControlMode::Torque;
        if ui
            .checkbox(&mut torque, "Explicit PD torques (needs a small step)")
            .changed()
        {
            let control = if torque {
                ControlMode::Torque
            } else {
                ControlMode::Servo
            };
            self.sim.walker.controller_mut().set_mode(control);
            self.sim.settings.control = control;
        }
        ui.horizontal(|ui| {
            let mut hz = (1.0 / self.sim.settings.time_step).round();
            let mut sub = self.sim.settings.substeps;
            let a = ui.add(
                egui::DragValue::new(&mut hz)
                    .range(60.0..=4000.0)
                    .suffix(" Hz"),
            );
            let b = ui.add(egui::DragValue::new(&mut sub).range(1..=16).suffix(" sub"));
            if a.changed() || b.changed() {
                self.sim.settings.time_step = 1.0 / hz;
                self.sim.settings.substeps = sub;
                let r = self
                    .sim
                    .world
                    .set_substeps(sub)
                    .map_err(scenario::Error::from);
                self.try_do(r);
            }
        });

        ui.separator();
        ui.label("Push (arrow keys)");
        ui.add(egui::Slider::new(&mut self.controls.push_force, 0.0..=2000.0).text("N"));
        ui.add(egui::Slider::new(&mut self.controls.push_duration, 0.05..=1.0).text("s"));
        let links: Vec<String> = self
            .sim
            .walker
            .biped()
            .character()
            .links
            .iter()
            .map(|l| l.name.clone())
            .collect();
        let current = links
            .get(self.controls.push_link)
            .cloned()
            .unwrap_or_default();
        egui::ComboBox::from_label("pushed body")
            .selected_text(current)
            .show_ui(ui, |ui| {
                for (i, name) in links.iter().enumerate() {
                    ui.selectable_value(&mut self.controls.push_link, i, name.as_str());
                }
            });
        ui.horizontal(|ui| {
            if ui.button("Push back").clicked() {
                self.push(-1.0);
            }
            if ui.button("Push forward").clicked() {
                self.push(1.0);
            }
        });

        ui.separator();
        ui.label("Throw (right-drag a slingshot on the canvas)");
        ui.add(egui::Slider::new(&mut self.controls.ball_radius, 0.03..=0.4).text("size m"));
        ui.add(
            egui::Slider::new(&mut self.controls.ball_mass, 0.1..=50.0)
                .logarithmic(true)
                .text("kg"),
        );
        ui.checkbox(&mut self.controls.throw_boxes, "Boxes instead of balls");
        if ui.button("Rain five").clicked() {
            let (com, _) = self.sim.center_of_mass();
            for i in 0..5 {
                let p = com + DVec2::new(-1.0 + 0.5 * f64::from(i), 2.5 + 0.3 * f64::from(i));
                let r = self.throw(p, DVec2::new(0.0, -1.0));
                self.try_do(r);
            }
        }

        ui.separator();
        ui.label("Terrain");
        let before = self.controls.clone();
        ui.horizontal_wrapped(|ui| {
            for (k, name) in [
                (TerrainKind::Flat, "flat"),
                (TerrainKind::Slope, "slope"),
                (TerrainKind::Step, "step"),
                (TerrainKind::Stairs, "stairs"),
                (TerrainKind::Random, "random"),
            ] {
                ui.selectable_value(&mut self.controls.terrain, k, name);
            }
        });
        match self.controls.terrain {
            TerrainKind::Slope => {
                ui.add(
                    egui::Slider::new(&mut self.controls.slope_deg, -20.0..=20.0).text("slope deg"),
                );
            }
            TerrainKind::Step | TerrainKind::Stairs => {
                ui.add(
                    egui::Slider::new(&mut self.controls.step_height, -0.4..=0.4).text("height m"),
                );
            }
            TerrainKind::Random => {
                ui.add(egui::DragValue::new(&mut self.controls.seed).prefix("seed "));
            }
            TerrainKind::Flat => {}
        }
        if self.controls.terrain != before.terrain
            || self.controls.slope_deg != before.slope_deg
            || self.controls.step_height != before.step_height
            || self.controls.seed != before.seed
        {
            let r = self
                .sim
                .set_terrain(self.controls.terrain(), self.controls.seed);
            self.try_do(r);
        }

        ui.separator();
        self.gait_editor(ui);
        ui.separator();
        self.files(ui);
        ui.separator();
        ui.checkbox(
            &mut self.controls.show_targets,
            "Joint targets (ghost limbs)",
        );
        ui.checkbox(
            &mut self.controls.show_com,
            "Centre of mass, velocity, stance ankle",
        );
        ui.checkbox(&mut self.controls.show_contacts, "Contact points");
        if ui.button("Save screenshot (PNG)").clicked() {
            self.screenshot();
        }

        ui.separator();
        self.status(ui);
        ui.separator();
        ui.label("Keys: Space pause, S step (paused), Left/Right push, R reset, F follow. Mouse: left-drag any body, right-drag to throw, wheel to zoom, middle-drag to pan.");
    }

    fn status(&self, ui: &mut egui::Ui) {
        let c = self.sim.walker.controller();
        let (com, v) = self.sim.center_of_mass();
        ui.label(format!("t = {:.2} s", self.sim.world.time()));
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
            com.x - self.sim.start_x,
            self.sim.steps
        ));
        let fb = c.feedback();
        ui.label(format!(
            "balance: d {:.3} m, v {:.2} m/s, swing hip +{:.3} rad",
            fb.distance, fb.velocity, fb.swing_hip_correction
        ));
        if let Some(t) = self.sim.fell_at {
            ui.colored_label(
                Color32::from_rgb(190, 40, 40),
                format!("fell at {t:.2} s: press Stand up"),
            );
        }
    }

    fn plots(&mut self, ui: &mut egui::Ui) {
        use egui_plot::{Legend, Line, Plot, PlotPoints};
        let joints: Vec<String> = self
            .sim
            .walker
            .biped()
            .character()
            .joints
            .iter()
            .map(|j| j.name.clone())
            .collect();
        ui.horizontal(|ui| {
            ui.label("Plotted joint:");
            let current = joints
                .get(self.sim.watched_joint)
                .cloned()
                .unwrap_or_default();
            egui::ComboBox::from_id_salt("watched")
                .selected_text(current)
                .show_ui(ui, |ui| {
                    for (i, name) in joints.iter().enumerate() {
                        ui.selectable_value(&mut self.sim.watched_joint, i, name.as_str());
                    }
                });
        });
        let h = &self.sim.history;
        let series = |f: &dyn Fn(&crate::sim::HistoryPoint) -> f64| -> PlotPoints {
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

    fn throw(&mut self, p: DVec2, v: DVec2) -> Result<(), scenario::Error> {
        if self.controls.throw_boxes {
            self.sim
                .throw_box(p, v, self.controls.ball_radius, self.controls.ball_mass)
        } else {
            self.sim
                .throw_ball(p, v, self.controls.ball_radius, self.controls.ball_mass)
        }
    }

    /// Renders the scene into the canvas pixmap (also used for screenshots).
    pub fn render(&mut self, width: u32, height: u32) -> Option<&Pixmap> {
        let (com, _) = self.sim.center_of_mass();
        let camera = self.view.camera(
            com,
            width,
            height,
            self.sim.drag.is_some() || self.sling.is_some(),
        );
        let resize = self
            .pixmap
            .as_ref()
            .is_none_or(|p| p.width() != width || p.height() != height);
        if resize {
            self.pixmap = Pixmap::new(width, height);
        }
        let ghosts = if self.controls.show_targets {
            self.ghost_items()
        } else {
            Vec::new()
        };
        let pixmap = self.pixmap.as_mut()?;
        let palette = Palette::default();
        if let Err(e) = draw_ground(pixmap, &self.sim.world, &camera, &palette) {
            self.error = Some(e.to_string());
        }
        let links = &self.sim.walker.biped().character().links;
        let color = |i: usize| render::limb_color(&links[i].name, 1.0);
        draw_items(pixmap, &ghosts, &camera, &palette);
        if let Ok(mut snap) =
            snapshot_bodies(&self.sim.world, self.sim.walker.biped().bodies(), color)
        {
            let far = render::Color::from_rgba8(52, 101, 164, 255);
            snap.items
                .sort_by_key(|it| if it.color == far { 0 } else { 1 });
            if let Ok(extra) = snapshot_bodies(&self.sim.world, &self.sim.projectiles, |_| {
                render::Color::from_rgba8(200, 60, 60, 255)
            }) {
                snap.items.extend(extra.items);
            }
            draw_items(pixmap, &snap.items, &camera, &palette);
            let t = self.sim.world.time();
            if self
                .recent
                .back()
                .is_none_or(|(last, _, _)| t >= last + 0.05 || t < *last)
            {
                if self.recent.back().is_some_and(|(last, _, _)| t < *last) {
                    self.recent.clear();
                }
                self.recent.push_back((t, com, snap.items));
                while self
                    .recent
                    .front()
                    .is_some_and(|(first, _, _)| *first < t - GIF_SECONDS)
                {
                    self.recent.pop_front();
                }
            }
        }
        self.draw_overlays(&camera);
        self.camera = Some(camera);
        self.pixmap.as_ref()
    }

    /// World-space overlays, drawn into the pixmap: pushes, centre of mass and velocity, the
    /// stance ankle, contacts.
    fn draw_overlays(&mut self, camera: &Camera) {
        let Some(pixmap) = self.pixmap.as_mut() else {
            return;
        };
        let red = render::Color::from_rgba8(200, 40, 40, 255);
        for p in &self.sim.pushes {
            if let Ok(c) = self.sim.world.body_center(p.body) {
                let tail = c - p.force.normalize_or_zero() * (0.2 + p.force.length() / 1000.0);
                draw_arrow(pixmap, camera, tail, c, 3.0, red);
            }
        }
        if self.controls.show_com {
            let (com, v) = self.sim.center_of_mass();
            draw_dot(pixmap, camera, com, 4.0, render::Color::BLACK);
            draw_arrow(
                pixmap,
                camera,
                com,
                com + 0.3 * v,
                2.0,
                render::Color::BLACK,
            );
            let stance = self.sim.walker.controller().stance().index();
            let ankle = self.sim.walker.observation().ankles[stance];
            draw_ring(
                pixmap,
                camera,
                ankle,
                6.0,
                render::Color::from_rgba8(120, 40, 160, 255),
            );
        }
        if self.controls.show_contacts {
            let per_step = self.sim.settings.time_step / f64::from(self.sim.settings.substeps);
            for c in self.sim.world.contacts() {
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
    pub fn ghost_items(&self) -> Vec<render::Item> {
        let biped = self.sim.walker.biped();
        let c = biped.character();
        let world = &self.sim.world;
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

    /// Writes the last seconds as an animated GIF; returns the file name.
    pub fn save_gif(&mut self, path: &std::path::Path) -> Result<usize, String> {
        let (width, height) = (480u32, 300u32);
        let file = std::fs::File::create(path)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        let mut gif = GifWriter::new(std::io::BufWriter::new(file), width, height)
            .map_err(|e| e.to_string())?;
        let mut pixmap = Pixmap::new(width, height).ok_or("bad size")?;
        let palette = Palette::default();
        for (_, com, items) in &self.recent {
            let camera = Camera {
                center: DVec2::new(com.x, com.y.max(0.9)),
                scale: f64::from(height) / 2.4,
                width,
                height,
            };
            draw_ground(&mut pixmap, &self.sim.world, &camera, &palette)
                .map_err(|e| e.to_string())?;
            draw_items(&mut pixmap, items, &camera, &palette);
            gif.add(&pixmap, 0.05).map_err(|e| e.to_string())?;
        }
        gif.finish().map_err(|e| e.to_string())?;
        Ok(self.recent.len())
    }

    fn files(&mut self, ui: &mut egui::Ui) {
        ui.label("Files (path relative to the working folder)");
        ui.text_edit_singleline(&mut self.file_path);
        let path = std::path::PathBuf::from(self.file_path.trim());
        ui.horizontal_wrapped(|ui| {
            if ui.button("Open scenario").clicked() {
                let r = Settings::from_scenario_file(&path)
                    .map_err(scenario::Error::from)
                    .and_then(|settings| self.sim.apply_settings(settings));
                self.try_do(r);
            }
            if ui.button("Load character").clicked() {
                let settings = Settings {
                    character: path.display().to_string(),
                    ..self.sim.settings.clone()
                };
                let r = self.sim.apply_settings(settings);
                self.try_do(r);
            }
            if ui.button("Load gait").clicked() {
                let r = self.sim.set_gait(&path.display().to_string());
                self.try_do(r);
            }
            if ui.button("Save scenario").clicked() {
                match std::fs::write(&path, self.sim.settings.to_scenario_toml(30.0)) {
                    Ok(()) => {
                        self.message = Some(format!("saved the scenario to {}", path.display()))
                    }
                    Err(e) => self.error = Some(format!("cannot write {}: {e}", path.display())),
                }
            }
            if ui.button("Save gait").clicked() {
                let gait = self.sim.walker.controller().gait().to_toml();
                match std::fs::write(&path, gait) {
                    Ok(()) => self.message = Some(format!("saved the gait to {}", path.display())),
                    Err(e) => self.error = Some(format!("cannot write {}: {e}", path.display())),
                }
            }
            if ui.button("Save GIF (last 5 s)").clicked() {
                let target = if path.as_os_str().is_empty() {
                    std::path::PathBuf::from("biped2d.gif")
                } else {
                    path.clone()
                };
                match self.save_gif(&target) {
                    Ok(n) => {
                        self.message = Some(format!("saved {} ({n} frames)", target.display()))
                    }
                    Err(e) => self.error = Some(e),
                }
            }
        });
    }

    fn gait_editor(&mut self, ui: &mut egui::Ui) {
        let open = self.edited_gait.is_some();
        if ui.selectable_label(open, "Edit the gait table").clicked() {
            self.edited_gait = if open {
                None
            } else {
                Some(self.sim.walker.controller().gait().clone())
            };
        }
        let Some(gait) = self.edited_gait.as_mut() else {
            return;
        };
        let mut apply = false;
        for (i, st) in gait.states.iter_mut().enumerate() {
            ui.collapsing(
                format!("state {i} ({:?} stance, next {})", st.stance, st.next),
                |ui| {
                    match &mut st.end {
                        simbicon::EndCondition::Time(d)
                        | simbicon::EndCondition::TimeOrContact(d) => {
                            ui.add(
                                egui::DragValue::new(d)
                                    .speed(0.005)
                                    .range(0.01..=5.0)
                                    .prefix("duration ")
                                    .suffix(" s"),
                            );
                        }
                        simbicon::EndCondition::Contact => {
                            ui.label("ends at swing-foot contact");
                        }
                        simbicon::EndCondition::Never => {
                            ui.label("never ends");
                        }
                    }
                    ui.add(
                        egui::DragValue::new(&mut st.com_distance_gain)
                            .speed(0.01)
                            .prefix("c_d ")
                            .suffix(" rad/m"),
                    );
                    ui.add(
                        egui::DragValue::new(&mut st.com_velocity_gain)
                            .speed(0.01)
                            .prefix("c_v ")
                            .suffix(" rad s/m"),
                    );
                    egui::Grid::new(format!("targets{i}")).show(ui, |ui| {
                        for (key, value) in st.targets.iter_mut() {
                            ui.label(key.as_str());
                            ui.add(egui::DragValue::new(value).speed(0.005).suffix(" rad"));
                            match st.gains.get_mut(key) {
                                Some(g) => {
                                    ui.add(
                                        egui::DragValue::new(&mut g.kp)
                                            .speed(1.0)
                                            .range(0.0..=5000.0)
                                            .prefix("kp "),
                                    );
                                    ui.add(
                                        egui::DragValue::new(&mut g.kd)
                                            .speed(0.1)
                                            .range(0.0..=500.0)
                                            .prefix("kd "),
                                    );
                                }
                                None => {
                                    ui.label("default gains");
                                }
                            }
                            ui.end_row();
                        }
                        // Overrides of joints without a target (e.g. the torso's gains).
                        for (key, g) in st
                            .gains
                            .iter_mut()
                            .filter(|(k, _)| !st.targets.contains_key(*k))
                        {
                            ui.label(key.as_str());
                            ui.label("");
                            ui.add(
                                egui::DragValue::new(&mut g.kp)
                                    .speed(1.0)
                                    .range(0.0..=5000.0)
                                    .prefix("kp "),
                            );
                            ui.add(
                                egui::DragValue::new(&mut g.kd)
                                    .speed(0.1)
                                    .range(0.0..=500.0)
                                    .prefix("kd "),
                            );
                            ui.end_row();
                        }
                    });
                },
            );
        }
        ui.horizontal(|ui| {
            apply = ui.button("Apply to the walker").clicked();
            if ui.button("Revert").clicked() {
                self.edited_gait = Some(self.sim.walker.controller().gait().clone());
            }
        });
        if apply && let Some(g) = self.edited_gait.clone() {
            let r = self.sim.walker.set_gait(g).map_err(scenario::Error::from);
            self.try_do(r);
        }
    }

    fn screenshot(&mut self) {
        let Some(p) = &self.pixmap else { return };
        self.screenshots += 1;
        let name = format!("biped2d-screenshot-{}.png", self.screenshots);
        match p.save_png(&name) {
            Ok(()) => self.message = Some(format!("saved {name}")),
            Err(e) => self.error = Some(format!("cannot save {name}: {e}")),
        }
    }

    fn canvas(&mut self, ui: &mut egui::Ui) {
        let size = ui.available_size();
        let (rect, response) = ui.allocate_exact_size(size, Sense::click_and_drag());
        self.canvas_rect = Some(rect);
        let ppp = ui.ctx().pixels_per_point();
        let (w, h) = (
            ((rect.width() * ppp) as u32).max(16),
            ((rect.height() * ppp) as u32).max(16),
        );
        if let Some(pixmap) = self.render(w, h) {
            let image =
                egui::ColorImage::from_rgba_premultiplied([w as usize, h as usize], pixmap.data());
            match &mut self.texture {
                Some(t) => t.set(image, TextureOptions::LINEAR),
                None => {
                    self.texture = Some(ui.ctx().load_texture(
                        "canvas",
                        image,
                        TextureOptions::LINEAR,
                    ))
                }
            }
        }
        if let Some(t) = &self.texture {
            ui.painter().image(
                t.id(),
                rect,
                Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0)),
                Color32::WHITE,
            );
        }
        let Some(camera) = self.camera else { return };
        let to_world =
            |p: Pos2| camera.to_world((p.x - rect.min.x) * ppp, (p.y - rect.min.y) * ppp);
        let to_screen = |p: DVec2| {
            let (x, y) = camera.to_screen(p);
            Pos2::new(rect.min.x + x / ppp, rect.min.y + y / ppp)
        };
        // Mouse: drag bodies, slingshot, zoom, pan.
        if let Some(pos) = response.interact_pointer_pos() {
            let world = to_world(pos);
            if response.drag_started_by(PointerButton::Primary) {
                self.sim.begin_drag(world);
            }
            if response.dragged_by(PointerButton::Primary) {
                self.sim.drag_to(world);
            }
            if response.drag_started_by(PointerButton::Secondary) {
                self.sling = Some(world);
            }
            if response.dragged_by(PointerButton::Middle) {
                let d = response.drag_delta();
                self.view.pan(d.x * ppp, d.y * ppp);
            }
            if response.drag_stopped_by(PointerButton::Secondary)
                && let Some(start) = self.sling.take()
            {
                let r = self.throw(start, slingshot_velocity(start, world));
                self.try_do(r);
            }
        }
        if response.drag_stopped_by(PointerButton::Primary) {
            self.sim.end_drag();
        }
        if let Some(hover) = response.hover_pos() {
            let scroll = ui.ctx().input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.view
                    .zoom(f64::from((scroll / 200.0).exp()), to_world(hover));
            }
            if let Some(b) = self.sim.body_at(to_world(hover))
                && let Ok(c) = self.sim.world.body_center(b)
            {
                ui.painter().circle_stroke(
                    to_screen(c),
                    6.0,
                    Stroke::new(2.0, Color32::from_rgb(40, 160, 90)),
                );
            }
        }
        let painter = ui.painter_at(rect);
        // Slingshot band.
        if let (Some(start), Some(pos)) = (self.sling, response.interact_pointer_pos()) {
            painter.line_segment(
                [to_screen(start), pos],
                Stroke::new(2.0, Color32::from_rgb(200, 60, 60)),
            );
        }
        // Drag line.
        if let Some(j) = self.sim.drag
            && let (Ok((_, b)), Some(pos)) = (
                self.sim.world.joint_bodies(j),
                response.interact_pointer_pos(),
            )
            && let Ok(c) = self.sim.world.body_center(b)
        {
            painter.line_segment(
                [to_screen(c), pos],
                Stroke::new(1.5, Color32::from_rgb(40, 160, 90)),
            );
        }
    }
}

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let dt = ui.ctx().input(|i| f64::from(i.stable_dt)).min(0.1);
        ViewerApp::ui(self, ui, dt);
    }
}
