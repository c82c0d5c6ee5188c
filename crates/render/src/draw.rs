//! Drawing shapes and ground.

use glam::DVec2;
use physics2d::{BodyId, PhysicsError, Shape, Transform, World};
use tiny_skia::{Color, FillRule, LineCap, Paint, PathBuilder, Pixmap, Stroke};

use crate::camera::Camera;

/// One shape placed in the world, with its colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Item {
    /// Geometry in its body's frame.
    pub shape: Shape,
    /// The body's transform.
    pub transform: Transform,
    /// Fill colour.
    pub color: Color,
}

/// The shapes of some bodies at one moment.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snapshot {
    /// What to draw.
    pub items: Vec<Item>,
}

/// Colours of a drawing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Palette {
    /// Background above the ground.
    pub sky: Color,
    /// The ground's fill.
    pub ground: Color,
    /// The ground's surface line.
    pub ground_line: Color,
    /// Outline of every shape.
    pub outline: Color,
}

impl Default for Palette {
    fn default() -> Self {
        Palette {
            sky: Color::from_rgba8(244, 246, 250, 255),
            ground: Color::from_rgba8(196, 186, 168, 255),
            ground_line: Color::from_rgba8(96, 84, 66, 255),
            outline: Color::from_rgba8(40, 44, 52, 255),
        }
    }
}

/// The colour of a character's link by its name: left limbs blue, right limbs orange, the rest
/// grey, lightened towards white by `1 - fade` (fade in 0..=1).
#[must_use]
pub fn limb_color(name: &str, fade: f32) -> Color {
    let (r, g, b) = if name.starts_with("left") {
        (52.0, 101.0, 164.0)
    } else if name.starts_with("right") {
        (230.0, 145.0, 56.0)
    } else {
        (150.0, 156.0, 166.0)
    };
    let f = fade.clamp(0.0, 1.0);
    let mix = |c: f32| (c * f + 255.0 * (1.0 - f)) as u8;
    Color::from_rgba8(mix(r), mix(g), mix(b), 255)
}

/// The shapes of `bodies` as they are now, coloured by `color`.
pub fn snapshot_bodies(
    world: &World,
    bodies: &[BodyId],
    color: impl Fn(usize) -> Color,
) -> Result<Snapshot, PhysicsError> {
    let mut items = Vec::new();
    for (i, b) in bodies.iter().enumerate() {
        let transform = world.body_transform(*b)?;
        for s in world.body_shapes(*b)? {
            items.push(Item {
                shape: *world.shape(s)?,
                transform,
                color: color(i),
            });
        }
    }
    Ok(Snapshot { items })
}

/// A straight path between two world points (m), in pixels.
fn line_path(camera: &Camera, a: DVec2, b: DVec2) -> Option<tiny_skia::Path> {
    let (ax, ay) = camera.to_screen(a);
    let (bx, by) = camera.to_screen(b);
    let mut pb = PathBuilder::new();
    pb.move_to(ax, ay);
    pb.line_to(bx, by);
    pb.finish()
}

fn paint(color: Color) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color(color);
    p.anti_alias = true;
    p
}

/// Fills the image with the sky, then the ground below every static segment of `world`.
pub fn draw_ground(
    pixmap: &mut Pixmap,
    world: &World,
    camera: &Camera,
    palette: &Palette,
) -> Result<(), PhysicsError> {
    pixmap.fill(palette.sky);
    let bottom = camera.visible().0.y - 1.0;
    let line = Stroke {
        width: 2.0,
        line_cap: LineCap::Round,
        ..Stroke::default()
    };
    for b in world.body_ids() {
        if world.body_type(b)? != physics2d::BodyType::Static {
            continue;
        }
        let xf = world.body_transform(b)?;
        for s in world.body_shapes(b)? {
            if let Shape::Segment(seg) = world.shape(s)? {
                let (p1, p2) = (xf.apply(seg.point1), xf.apply(seg.point2));
                let mut pb = PathBuilder::new();
                let a = camera.to_screen(p1);
                let c = camera.to_screen(p2);
                let low = bottom.min(p1.y.min(p2.y) - 1.0);
                let d = camera.to_screen(DVec2::new(p2.x, low));
                let e = camera.to_screen(DVec2::new(p1.x, low));
                pb.move_to(a.0, a.1);
                pb.line_to(c.0, c.1);
                pb.line_to(d.0, d.1);
                pb.line_to(e.0, e.1);
                pb.close();
                if let Some(path) = pb.finish() {
                    pixmap.fill_path(
                        &path,
                        &paint(palette.ground),
                        FillRule::Winding,
                        tiny_skia::Transform::identity(),
                        None,
                    );
                }
                if let Some(path) = line_path(camera, p1, p2) {
                    pixmap.stroke_path(
                        &path,
                        &paint(palette.ground_line),
                        &line,
                        tiny_skia::Transform::identity(),
                        None,
                    );
                }
            } else {
                let item = Item {
                    shape: *world.shape(s)?,
                    transform: xf,
                    color: palette.ground,
                };
                draw_items(pixmap, std::slice::from_ref(&item), camera, palette);
            }
        }
    }
    Ok(())
}

/// Draws items in order (later ones on top).
pub fn draw_items(pixmap: &mut Pixmap, items: &[Item], camera: &Camera, palette: &Palette) {
    let scale = camera.scale as f32;
    let outline = Stroke {
        width: 1.2,
        ..Stroke::default()
    };
    let id = tiny_skia::Transform::identity();
    for item in items {
        let xf = item.transform;
        match item.shape {
            Shape::Circle(c) => {
                let (x, y) = camera.to_screen(xf.apply(c.center));
                if let Some(path) = PathBuilder::from_circle(x, y, (c.radius * camera.scale) as f32)
                {
                    pixmap.fill_path(&path, &paint(item.color), FillRule::Winding, id, None);
                    pixmap.stroke_path(&path, &paint(palette.outline), &outline, id, None);
                }
                // A spoke shows the rotation.
                let spoke = line_path(
                    camera,
                    xf.apply(c.center),
                    xf.apply(c.center + DVec2::new(c.radius, 0.0)),
                );
                if let Some(path) = spoke {
                    pixmap.stroke_path(&path, &paint(palette.outline), &outline, id, None);
                }
            }
            Shape::Capsule(c) => {
                if let Some(path) = line_path(camera, xf.apply(c.center1), xf.apply(c.center2)) {
                    let width = 2.0 * c.radius as f32 * scale;
                    let border = Stroke {
                        width: width + 2.4,
                        line_cap: LineCap::Round,
                        ..Stroke::default()
                    };
                    let body = Stroke {
                        width,
                        line_cap: LineCap::Round,
                        ..Stroke::default()
                    };
                    pixmap.stroke_path(&path, &paint(palette.outline), &border, id, None);
                    pixmap.stroke_path(&path, &paint(item.color), &body, id, None);
                }
            }
            Shape::Polygon(p) => {
                let mut pb = PathBuilder::new();
                for (i, v) in p.vertices().iter().enumerate() {
                    let (x, y) = camera.to_screen(xf.apply(*v));
                    if i == 0 {
                        pb.move_to(x, y);
                    } else {
                        pb.line_to(x, y);
                    }
                }
                pb.close();
                if let Some(path) = pb.finish() {
                    pixmap.fill_path(&path, &paint(item.color), FillRule::Winding, id, None);
                    pixmap.stroke_path(&path, &paint(palette.outline), &outline, id, None);
                }
            }
            Shape::Segment(s) => {
                if let Some(path) = line_path(camera, xf.apply(s.point1), xf.apply(s.point2)) {
                    pixmap.stroke_path(
                        &path,
                        &paint(item.color),
                        &Stroke {
                            width: 2.0,
                            ..Stroke::default()
                        },
                        id,
                        None,
                    );
                }
            }
        }
    }
}

/// Overlay: a filled dot of `radius` px at a world point (m).
pub fn draw_dot(pixmap: &mut Pixmap, camera: &Camera, p: DVec2, radius: f32, color: Color) {
    let (x, y) = camera.to_screen(p);
    if let Some(path) = PathBuilder::from_circle(x, y, radius) {
        pixmap.fill_path(
            &path,
            &paint(color),
            FillRule::Winding,
            tiny_skia::Transform::identity(),
            None,
        );
    }
}

/// Overlay: a ring of `radius` px at a world point (m).
pub fn draw_ring(pixmap: &mut Pixmap, camera: &Camera, p: DVec2, radius: f32, color: Color) {
    let (x, y) = camera.to_screen(p);
    if let Some(path) = PathBuilder::from_circle(x, y, radius) {
        let stroke = Stroke {
            width: 2.0,
            ..Stroke::default()
        };
        pixmap.stroke_path(
            &path,
            &paint(color),
            &stroke,
            tiny_skia::Transform::identity(),
            None,
        );
    }
}

/// Overlay: an arrow from `from` to `to` (m), `width` px wide.
pub fn draw_arrow(
    pixmap: &mut Pixmap,
    camera: &Camera,
    from: DVec2,
    to: DVec2,
    width: f32,
    color: Color,
) {
    let (ax, ay) = camera.to_screen(from);
    let (bx, by) = camera.to_screen(to);
    let (dx, dy) = (bx - ax, by - ay);
    let len = (dx * dx + dy * dy).sqrt();
    if len < 1.0 {
        return;
    }
    let (ux, uy) = (dx / len, dy / len);
    let head = (4.0 * width).min(0.5 * len);
    let mut pb = PathBuilder::new();
    pb.move_to(ax, ay);
    pb.line_to(bx, by);
    pb.move_to(bx - head * (ux - 0.5 * uy), by - head * (uy + 0.5 * ux));
    pb.line_to(bx, by);
    pb.line_to(bx - head * (ux + 0.5 * uy), by - head * (uy - 0.5 * ux));
    if let Some(path) = pb.finish() {
        let stroke = Stroke {
            width,
            line_cap: LineCap::Round,
            ..Stroke::default()
        };
        pixmap.stroke_path(
            &path,
            &paint(color),
            &stroke,
            tiny_skia::Transform::identity(),
            None,
        );
    }
}
