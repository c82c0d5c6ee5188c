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
    /// Far hills behind the ground, drawn moving at a quarter of the camera's motion (a
    /// sense of motion when the camera follows), or none.
    pub hills: Option<Color>,
}

impl Default for Palette {
    fn default() -> Self {
        Palette {
            sky: Color::from_rgba8(244, 246, 250, 255),
            ground: Color::from_rgba8(196, 186, 168, 255),
            ground_line: Color::from_rgba8(96, 84, 66, 255),
            outline: Color::from_rgba8(40, 44, 52, 255),
            hills: None,
        }
    }
}

impl Palette {
    /// The default colours with far hills: the viewer's.
    #[must_use]
    pub fn with_hills() -> Palette {
        Palette {
            hills: Some(Color::from_rgba8(224, 230, 238, 255)),
            ..Palette::default()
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

/// Fills the image with the sky (and the far hills, if the palette has them), then the ground
/// below every static segment of `world`, as one fill: segments filled one by one leave a light
/// seam where their anti-aliased edges meet.
pub fn draw_ground(
    pixmap: &mut Pixmap,
    world: &World,
    camera: &Camera,
    palette: &Palette,
) -> Result<(), PhysicsError> {
    pixmap.fill(palette.sky);
    if let Some(hills) = palette.hills {
        draw_hills(pixmap, camera, hills);
    }
    let (lo, hi) = camera.visible();
    let bottom = lo.y - 1.0;
    let line = Stroke {
        width: 2.0,
        line_cap: LineCap::Round,
        ..Stroke::default()
    };
    let id = tiny_skia::Transform::identity();
    let mut fill = PathBuilder::new();
    let mut surface = PathBuilder::new();
    for_each_static_shape(world, |xf, shape| {
        if let Shape::Segment(seg) = shape {
            let (p1, p2) = (xf.apply(seg.point1), xf.apply(seg.point2));
            if p1.x.max(p2.x) < lo.x || p1.x.min(p2.x) > hi.x {
                // Out of view: random ground runs thousands of segments past the picture.
                return;
            }
            let low = bottom.min(p1.y.min(p2.y) - 1.0);
            let corners = [p1, p2, DVec2::new(p2.x, low), DVec2::new(p1.x, low)];
            for (i, c) in corners.iter().enumerate() {
                let (x, y) = camera.to_screen(*c);
                if i == 0 {
                    fill.move_to(x, y);
                } else {
                    fill.line_to(x, y);
                }
            }
            fill.close();
            let (a, c) = (camera.to_screen(p1), camera.to_screen(p2));
            surface.move_to(a.0, a.1);
            surface.line_to(c.0, c.1);
        } else {
            let item = Item {
                shape,
                transform: xf,
                color: palette.ground,
            };
            draw_items(pixmap, std::slice::from_ref(&item), camera, palette);
        }
    })?;
    if let Some(path) = fill.finish() {
        pixmap.fill_path(&path, &paint(palette.ground), FillRule::Winding, id, None);
    }
    if let Some(path) = surface.finish() {
        pixmap.stroke_path(&path, &paint(palette.ground_line), &line, id, None);
    }
    Ok(())
}

/// How much of the camera's motion the far hills follow.
const HILLS_PARALLAX: f64 = 0.25;

/// Far hills: a smooth silhouette whose layer follows a quarter of the camera's motion, so it
/// slides by a quarter of what the ground does.
fn draw_hills(pixmap: &mut Pixmap, camera: &Camera, color: Color) {
    let far = Camera {
        center: camera.center * HILLS_PARALLAX,
        ..*camera
    };
    // Heights (m) of the silhouette above y = 0 in the far layer's own coordinates.
    let height = |x: f64| 1.0 + 0.6 * (0.23 * x).sin() + 0.35 * (0.61 * x + 1.3).sin();
    let (w, h) = (pixmap.width() as f32, pixmap.height() as f32);
    let mut pb = PathBuilder::new();
    pb.move_to(0.0, h);
    let mut sx = 0.0_f32;
    while sx <= w + 8.0 {
        let x = far.to_world(sx, 0.0).x;
        let (_, sy) = far.to_screen(DVec2::new(x, height(x)));
        pb.line_to(sx, sy.max(-1.0));
        sx += 8.0;
    }
    pb.line_to(w + 8.0, h);
    pb.close();
    if let Some(path) = pb.finish() {
        let id = tiny_skia::Transform::identity();
        pixmap.fill_path(&path, &paint(color), FillRule::Winding, id, None);
    }
}

/// Calls `visit` with every static shape of `world` and its body's transform.
fn for_each_static_shape(
    world: &World,
    mut visit: impl FnMut(Transform, Shape),
) -> Result<(), PhysicsError> {
    for b in world.body_ids() {
        if world.body_type(b)? != physics2d::BodyType::Static {
            continue;
        }
        let xf = world.body_transform(b)?;
        for s in world.body_shapes(b)? {
            visit(xf, *world.shape(s)?);
        }
    }
    Ok(())
}

/// The height (m) of the highest of `segments` (world end points) over `x` (m), if any.
fn height_over(segments: &[(DVec2, DVec2)], x: f64) -> Option<f64> {
    segments
        .iter()
        .filter_map(|&(p1, p2)| {
            let (lo, hi) = if p1.x <= p2.x { (p1, p2) } else { (p2, p1) };
            (x >= lo.x && x <= hi.x && hi.x - lo.x >= 1e-9)
                .then(|| lo.y + (x - lo.x) / (hi.x - lo.x) * (hi.y - lo.y))
        })
        .reduce(f64::max)
}

/// Distance marks on the ground of `world`: a tick each metre below the surface, a longer one
/// with the number every `label_every` metres (x = 0 at the world's origin).
pub fn draw_distance_marks(
    pixmap: &mut Pixmap,
    world: &World,
    camera: &Camera,
    palette: &Palette,
    label_every: u32,
) -> Result<(), PhysicsError> {
    let (lo, hi) = camera.visible();
    let stroke = Stroke {
        width: 1.5,
        ..Stroke::default()
    };
    let id = tiny_skia::Transform::identity();
    let every = i64::from(label_every.max(1));
    // The static segments in view, once.
    let mut segments = Vec::new();
    for_each_static_shape(world, |xf, shape| {
        if let Shape::Segment(seg) = shape {
            let (p1, p2) = (xf.apply(seg.point1), xf.apply(seg.point2));
            if p1.x.max(p2.x) >= lo.x && p1.x.min(p2.x) <= hi.x {
                segments.push((p1, p2));
            }
        }
    })?;
    for m in (lo.x.ceil() as i64)..=(hi.x.floor() as i64) {
        let x = m as f64;
        let Some(y) = height_over(&segments, x) else {
            continue;
        };
        let (sx, sy) = camera.to_screen(DVec2::new(x, y));
        let labelled = m.rem_euclid(every) == 0;
        let length = if labelled { 12.0 } else { 6.0 };
        let mut pb = PathBuilder::new();
        pb.move_to(sx, sy + 2.0);
        pb.line_to(sx, sy + 2.0 + length);
        if let Some(path) = pb.finish() {
            pixmap.stroke_path(&path, &paint(palette.ground_line), &stroke, id, None);
        }
        if labelled {
            let text = format!("{m} m");
            let width = crate::font::text_width(&text, 2.0);
            crate::font::draw_text(
                pixmap,
                &text,
                sx - 0.5 * width,
                sy + 18.0,
                2.0,
                palette.ground_line,
            );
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

#[cfg(test)]
mod tests {
    use physics2d::{BodyDef, BodyType, ShapeDef, WorldDef};

    use super::*;

    /// A world whose ground is `points` as one static polyline.
    fn ground(points: &[DVec2]) -> World {
        let mut world = World::new(WorldDef::default()).expect("world");
        let body = world
            .create_body(&BodyDef {
                body_type: BodyType::Static,
                ..BodyDef::default()
            })
            .expect("ground");
        world
            .create_polyline(body, &ShapeDef::default(), points)
            .expect("polyline");
        world
    }

    fn camera(x: f64) -> Camera {
        Camera {
            center: DVec2::new(x, 0.5),
            scale: 57.3,
            width: 320,
            height: 200,
        }
    }

    fn rgb(pixmap: &Pixmap, x: u32, y: u32) -> (u8, u8, u8) {
        let p = pixmap.pixel(x, y).expect("inside");
        (p.red(), p.green(), p.blue())
    }

    #[test]
    fn ground_of_many_segments_has_no_seams() {
        // Random ground's flat segments and risers at odd x: below the surface every pixel is
        // the ground's colour, with no lighter column where two segments meet.
        let mut points = Vec::new();
        for i in 0..40 {
            let (x0, x1) = (
                -10.0 + 0.4137 * f64::from(i),
                -10.0 + 0.4137 * f64::from(i + 1),
            );
            let y = 0.03 * f64::from(i % 3);
            points.push(DVec2::new(x0, y));
            points.push(DVec2::new(x1, y));
        }
        let world = ground(&points);
        let palette = Palette::default();
        let mut pixmap = Pixmap::new(320, 200).expect("pixmap");
        let cam = camera(0.0);
        draw_ground(&mut pixmap, &world, &cam, &palette).expect("drawn");
        let c = palette.ground.to_color_u8();
        let want = (c.red(), c.green(), c.blue());
        let (_, lowest) = cam.to_screen(DVec2::ZERO);
        for y in (lowest as u32 + 4)..200 {
            for x in 0..320 {
                assert_eq!(rgb(&pixmap, x, y), want, "pixel ({x}, {y})");
            }
        }
    }

    #[test]
    fn far_hills_move_a_quarter_as_far_as_the_ground() {
        let world = ground(&[DVec2::new(-50.0, 0.0), DVec2::new(50.0, 0.0)]);
        let palette = Palette::with_hills();
        let draw = |x: f64| {
            let mut pixmap = Pixmap::new(320, 200).expect("pixmap");
            draw_ground(&mut pixmap, &world, &camera(x), &palette).expect("drawn");
            pixmap
        };
        // The hills' top edge in a column: the first pixel that is not sky.
        let sky = palette.sky.to_color_u8();
        let top = |p: &Pixmap, x: u32| {
            (0..200)
                .find(|&y| rgb(p, x, y) != (sky.red(), sky.green(), sky.blue()))
                .expect("hills in every column")
        };
        let (a, b) = (draw(0.0), draw(4.0));
        // The camera moved 4 m (229 px at this scale), the hills a quarter of that: the
        // silhouette at column x is now what was at x + 57 px.
        let shift = (4.0 * HILLS_PARALLAX * camera(0.0).scale).round() as u32;
        let mut same = 0;
        for x in 0..(320 - shift) {
            if top(&b, x).abs_diff(top(&a, x + shift)) <= 1 {
                same += 1;
            }
        }
        assert!(
            same > 9 * (320 - shift) / 10,
            "{same} columns follow a {shift} px shift"
        );
        assert!(
            (0..320).any(|x| top(&a, x) != top(&b, x)),
            "the hills moved"
        );
    }

    #[test]
    fn distance_marks_tick_each_metre_and_number_every_fifth() {
        let world = ground(&[DVec2::new(-50.0, 0.0), DVec2::new(50.0, 0.0)]);
        let palette = Palette::default();
        let cam = camera(0.0);
        let mut plain = Pixmap::new(320, 200).expect("pixmap");
        draw_ground(&mut plain, &world, &cam, &palette).expect("drawn");
        let mut marked = plain.clone();
        draw_distance_marks(&mut marked, &world, &cam, &palette, 5).expect("marks");
        let (_, surface) = cam.to_screen(DVec2::ZERO);
        let below = surface as u32 + 5;
        let differs = |x: u32, y: u32| rgb(&marked, x, y) != rgb(&plain, x, y);
        for m in -2..=2 {
            let (sx, _) = cam.to_screen(DVec2::new(f64::from(m), 0.0));
            let sx = sx.round() as u32;
            assert!(
                (sx - 1..=sx + 1).any(|x| differs(x, below)),
                "a tick at {m} m"
            );
            let (mid, _) = cam.to_screen(DVec2::new(f64::from(m) + 0.5, 0.0));
            assert!(!differs(mid as u32, below), "nothing between the ticks");
        }
        // A number under 0 m (labelled every 5 m), nothing but a tick under 1 m.
        let ink = |x0: u32, x1: u32| {
            (x0..x1)
                .flat_map(|x| (below + 12..below + 30).map(move |y| (x, y)))
                .filter(|&(x, y)| differs(x, y))
                .count()
        };
        let (zero, _) = cam.to_screen(DVec2::ZERO);
        let (one, _) = cam.to_screen(DVec2::new(1.0, 0.0));
        assert!(
            ink(zero as u32 - 10, zero as u32 + 10) > 10,
            "0 m is written"
        );
        assert_eq!(
            ink(one as u32 - 10, one as u32 + 10),
            0,
            "1 m has no number"
        );
    }
}
