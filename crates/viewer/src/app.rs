//! The egui application: the canvas drawn by `render`, the control panel's sections
//! (`panels`), one after the other, and the plots.

use eframe::egui::{
    self, Color32, Key, PointerButton, Pos2, Rect, Sense, Stroke, TextureHandle, TextureOptions,
};
use glam::DVec2;
use render::{
    Camera, Palette, Pixmap, draw_distance_marks, draw_ground, draw_items, snapshot_bodies,
};

use crate::panels::{
    CharacterPanel, FilesPanel, GaitEditor, Log, Overlays, Plots, PushPanel, RunPanel, StatusBar,
    TerrainPanel, ThrowPanel,
};
use crate::recent::RecentFrames;
use crate::screenshot::{Outcome, Screenshot, WindowShot};
use crate::sim::Sim;
use crate::view::{View, slingshot_velocity};

/// Metres between numbered distance marks on the ground.
pub const LABEL_EVERY: u32 = 5;

/// The viewer's sky, far hills, ground and distance marks, for the canvas and the GIFs.
pub(crate) fn draw_backdrop(
    pixmap: &mut Pixmap,
    world: &physics2d::World,
    camera: &Camera,
    palette: &Palette,
) -> Result<(), physics2d::PhysicsError> {
    draw_ground(pixmap, world, camera, palette)?;
    draw_distance_marks(pixmap, world, camera, palette, LABEL_EVERY)
}

/// Width of the control panel (points).
pub const PANEL_WIDTH: f32 = 280.0;
/// Height of the plots at the start (points).
pub const PLOTS_HEIGHT: f32 = 230.0;
/// Height of the status bar (points).
pub const STATUS_BAR_HEIGHT: f32 = 26.0;

/// The viewer: the simulation, the camera, and the panel's sections.
pub struct ViewerApp {
    /// The simulation.
    pub sim: Sim,
    /// The camera.
    pub view: View,
    /// The error and message lines.
    pub log: Log,
    /// Play, pause, step, reset, the speed of time.
    pub run: RunPanel,
    /// Character, gait, speed, proportions, control and stepping.
    pub character: CharacterPanel,
    /// Pushes.
    pub push: PushPanel,
    /// Throws.
    pub throw: ThrowPanel,
    /// The ground.
    pub terrain: TerrainPanel,
    /// The gait table editor.
    pub gait_editor: GaitEditor,
    /// Opening and saving files.
    pub files: FilesPanel,
    /// What is drawn over the scene.
    pub overlays: Overlays,
    /// The status bar.
    pub status: StatusBar,
    /// The plots.
    pub plots: Plots,
    recent: RecentFrames,
    pixmap: Option<Pixmap>,
    texture: Option<TextureHandle>,
    sling: Option<DVec2>,
    camera: Option<Camera>,
    canvas_rect: Option<Rect>,
    screenshots: u32,
    window_shot: Option<WindowShot>,
    /// The ground, character and gait the panels show, to follow a replay's changes.
    shown: Shown,
}

/// The settings the panels show: ground and seed, character, gait.
type Shown = (scenario::Terrain, u64, String, String);

fn shown(sim: &Sim) -> Shown {
    let s = &sim.settings;
    (
        s.terrain.clone(),
        s.seed,
        s.character.clone(),
        s.gait.clone(),
    )
}

impl ViewerApp {
    /// A viewer around a simulation.
    #[must_use]
    pub fn new(sim: Sim) -> ViewerApp {
        let shown = shown(&sim);
        let push_link = sim.walker.biped().character().push_link;
        let terrain = TerrainPanel::showing(&sim.settings.terrain, sim.settings.seed);
        ViewerApp {
            sim,
            view: View::default(),
            log: Log::default(),
            run: RunPanel::default(),
            character: CharacterPanel,
            push: PushPanel::new(push_link),
            throw: ThrowPanel::default(),
            terrain,
            gait_editor: GaitEditor::default(),
            files: FilesPanel::default(),
            overlays: Overlays::default(),
            status: StatusBar::default(),
            plots: Plots,
            recent: RecentFrames::default(),
            pixmap: None,
            texture: None,
            sling: None,
            camera: None,
            canvas_rect: None,
            screenshots: 0,
            window_shot: None,
            shown,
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

    /// Saves the whole window as `shot` says once the simulation has run that long, then
    /// closes it (in a real window: eframe takes the picture); the result lands in `outcome`.
    pub(crate) fn take_screenshot(&mut self, shot: Screenshot, outcome: Outcome) {
        self.window_shot = Some(WindowShot::new(shot, outcome));
    }

    /// Pushes the character forwards (+1) or backwards (-1) with the push panel's settings.
    pub fn push(&mut self, direction: f64) {
        self.push.push(&mut self.sim, direction);
    }

    /// Draws the whole UI into the root `ui` and advances the simulation by `dt` (s) of real
    /// time.
    pub fn ui(&mut self, ui: &mut egui::Ui, dt: f64) {
        let ctx = ui.ctx().clone();
        let replaying = self.sim.replaying();
        self.keys(&ctx);
        let mut simulated = 0.0;
        if !self.run.paused {
            match self.sim.advance(dt, self.run.rate) {
                Ok(steps) => simulated = steps as f64 * self.sim.settings.time_step,
                Err(e) => self.log.error = Some(e.to_string()),
            }
        }
        self.status.measure(dt, simulated);
        self.log.tick(dt);
        // The status bar first, so that it spans the window's whole width at the bottom; the
        // panel at a fixed width, scrolling inside itself (a wide gait table too).
        egui::Panel::bottom("status")
            .resizable(false)
            .exact_size(STATUS_BAR_HEIGHT)
            .show(ui, |ui| self.status.ui(ui, &mut self.sim, &mut self.log));
        egui::Panel::left("controls")
            .resizable(false)
            .exact_size(PANEL_WIDTH)
            .show(ui, |ui| {
                egui::ScrollArea::both()
                    .auto_shrink([false, false])
                    .show(ui, |ui| self.panel(ui));
            });
        // The plots start PLOTS_HEIGHT high; dragged, they take at most two fifths of the window.
        let most = (ctx.content_rect().height() * 0.4).max(PLOTS_HEIGHT);
        egui::Panel::bottom("plots")
            .resizable(true)
            .min_size(PLOTS_HEIGHT - 60.0)
            .max_size(most)
            .default_size(PLOTS_HEIGHT)
            .show(ui, |ui| self.plots.ui(ui, &mut self.sim));
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| self.canvas(ui));
        self.replay_news();
        // Recorded inputs (a replay, or after a rewind) change the settings behind the panels'
        // backs: the panels follow.
        let now = shown(&self.sim);
        if now != self.shown {
            if replaying || self.sim.replaying() {
                self.follow_settings();
            }
            self.shown = now;
        }
        if !self.run.paused {
            ctx.request_repaint();
        }
    }

    /// Tells when a replay (of a session, or after a rewind) reached its end, pausing at a
    /// session's end.
    fn replay_news(&mut self) {
        let Some(f) = self.sim.take_finished() else {
            return;
        };
        if f.end.pause {
            self.run.paused = true;
        }
        let at = f.end.step as f64 * self.sim.settings.time_step;
        if !f.matches() {
            self.log.error = Some(format!(
                "the replay reached its end ({at:.2} s) in another state than recorded \
                 (state hash {:016x}): a file it names may have changed",
                f.state_hash
            ));
        } else if f.end.pause {
            self.log.say(format!(
                "the session's end ({at:.2} s): the same state as recorded"
            ));
        } else {
            self.log
                .say("back at the present: the same state as before".to_string());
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
            self.run.paused = !self.run.paused;
        }
        if left {
            self.push(-1.0);
        }
        if right {
            self.push(1.0);
        }
        if r {
            self.log.result(self.sim.reset());
        }
        if s && self.run.paused {
            self.log.result(self.sim.step());
        }
        if f {
            self.view.follow = !self.view.follow;
        }
    }

    /// Sets the panels that show the simulation's settings from them, after a new character,
    /// gait or scenario replaced them: the terrain, the pushed body, the edited gait.
    fn follow_settings(&mut self) {
        let settings = &self.sim.settings;
        self.terrain = TerrainPanel::showing(&settings.terrain, settings.seed);
        self.push.link = self.sim.walker.biped().character().push_link;
        if self.gait_editor.edited.is_some() {
            self.gait_editor.edited = Some(self.sim.walker.controller().gait().clone());
        }
    }

    /// The control panel: the sections in order.
    fn panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("biped2d");
        ui.separator();
        self.run
            .ui(ui, &mut self.sim, &mut self.view, &mut self.log);
        ui.separator();
        if self.character.ui(ui, &mut self.sim, &mut self.log) {
            self.follow_settings();
        }
        ui.separator();
        self.push.ui(ui, &mut self.sim);
        ui.separator();
        self.throw.ui(ui, &mut self.sim, &mut self.log);
        ui.separator();
        self.terrain.ui(ui, &mut self.sim, &mut self.log);
        ui.separator();
        self.gait_editor.ui(ui, &mut self.sim, &mut self.log);
        ui.separator();
        if self
            .files
            .ui(ui, &mut self.sim, &self.recent, &mut self.log)
        {
            self.follow_settings();
        }
        ui.separator();
        if self.overlays.ui(ui) {
            self.screenshot();
        }
        ui.separator();
        self.status.details(ui, &self.sim);
        ui.separator();
        ui.label("Keys: Space pause, S step (paused), Left/Right push, R reset, F follow. Mouse: left-drag any body, right-drag to throw, wheel to zoom, middle-drag to pan.");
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
        let ghosts = if self.overlays.show_targets {
            Overlays::ghost_items(&self.sim)
        } else {
            Vec::new()
        };
        let pixmap = self.pixmap.as_mut()?;
        let palette = Palette::with_hills();
        if let Err(e) = draw_backdrop(pixmap, &self.sim.world, &camera, &palette) {
            self.log.error = Some(e.to_string());
        }
        let links = &self.sim.walker.biped().character().links;
        let color = |i: usize| render::limb_color(&links[i].name, 1.0);
        let mut items = ghosts;
        if let Ok(mut snap) =
            snapshot_bodies(&self.sim.world, self.sim.walker.biped().bodies(), color)
        {
            let far = render::Color::from_rgba8(52, 101, 164, 255);
            snap.items
                .sort_by_key(|it| if it.color == far { 0 } else { 1 });
            items.extend(snap.items);
        }
        if let Ok(extra) = snapshot_bodies(&self.sim.world, &self.sim.projectiles, |_| {
            render::Color::from_rgba8(200, 60, 60, 255)
        }) {
            items.extend(extra.items);
        }
        draw_items(pixmap, &items, &camera, &palette);
        let overlays = self.overlays.frame(&self.sim);
        overlays.draw(pixmap, &camera);
        self.recent
            .record(self.sim.world.time(), com, items, overlays);
        self.camera = Some(camera);
        self.pixmap.as_ref()
    }

    /// The pose the servos are driving towards, as translucent items.
    #[must_use]
    pub fn ghost_items(&self) -> Vec<render::Item> {
        Overlays::ghost_items(&self.sim)
    }

    /// Writes the last seconds as an animated GIF; returns how many frames.
    pub fn save_gif(&mut self, path: &std::path::Path) -> Result<usize, String> {
        self.recent.save_gif(path, &self.sim.world)
    }

    fn screenshot(&mut self) {
        let Some(p) = &self.pixmap else { return };
        self.screenshots += 1;
        let name = format!("biped2d-screenshot-{}.png", self.screenshots);
        match p.save_png(&name) {
            Ok(()) => self.log.say(format!("saved {name}")),
            Err(e) => self.log.error = Some(format!("cannot save {name}: {e}")),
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
        // Mouse: drag bodies, slingshot, zoom, pan. A drag takes what was under the pointer
        // when the button went down, not where it is once egui sees a drag (a quick flick from
        // a foot would grab the shin, or nothing).
        let press = ui.ctx().input(|i| i.pointer.press_origin());
        if let Some(pos) = response.interact_pointer_pos() {
            let world = to_world(pos);
            let pressed_at = press.map_or(world, to_world);
            if response.drag_started_by(PointerButton::Primary) {
                self.sim.begin_drag(pressed_at);
            }
            if response.dragged_by(PointerButton::Primary) {
                self.sim.drag_to(world);
            }
            if response.drag_started_by(PointerButton::Secondary) {
                self.sling = Some(pressed_at);
            }
            if response.dragged_by(PointerButton::Middle) {
                let d = response.drag_delta();
                self.view.pan(d.x * ppp, d.y * ppp);
            }
            if response.drag_stopped_by(PointerButton::Secondary)
                && let Some(start) = self.sling.take()
            {
                let r = self
                    .throw
                    .throw(&mut self.sim, start, slingshot_velocity(start, world));
                self.log.result(r);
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
        self.overlays.key(&painter, rect);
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
        if let Some(shot) = &mut self.window_shot {
            shot.frame(ui.ctx(), self.sim.world.time());
        }
    }
}
