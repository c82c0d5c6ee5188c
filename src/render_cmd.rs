//! `biped2d render SCENARIO --out FILE`: a filmstrip (`.png`) or an animation (`.gif`) of a run,
//! drawn with the same renderer as the viewer.

use std::path::Path;

use glam::DVec2;
use physics2d::{BodyType, World};
use render::{
    Camera, Color, GifWriter, Item, Palette, Pixmap, draw_distance_marks, draw_ground, draw_items,
    snapshot_bodies,
};
use scenario::{RunOptions, Scenario, run_observed};
use simbicon::Walker;

use crate::Failure;

/// The walker's links and anything else that moves (balls), as drawn items.
fn items(world: &World, walker: &Walker, fade: f32) -> Result<Vec<Item>, Failure> {
    let links = &walker.biped().character().links;
    let mut snap = snapshot_bodies(world, walker.biped().bodies(), |i| {
        render::limb_color(&links[i].name, fade)
    })
    .map_err(|e| Failure::Other(e.to_string()))?;
    // Draw the far limbs (left) first so the near ones cover them.
    snap.items.sort_by_key(|it| {
        if it.color == render::limb_color("left", fade) {
            0
        } else {
            1
        }
    });
    for b in world.body_ids() {
        if world
            .body_type(b)
            .map_err(|e| Failure::Other(e.to_string()))?
            == BodyType::Dynamic
            && !walker.biped().bodies().contains(&b)
        {
            let extra = snapshot_bodies(world, &[b], |_| Color::from_rgba8(200, 60, 60, 255))
                .map_err(|e| Failure::Other(e.to_string()))?;
            snap.items.extend(extra.items);
        }
    }
    Ok(snap.items)
}

/// Renders a run of the scenario at `path` into `out` (`.png` filmstrip or `.gif`).
pub fn render(path: &Path, out: &Path, every: f64, width: u32) -> Result<(), Failure> {
    let s = Scenario::from_file(path).map_err(|e| Failure::Invalid(e.to_string()))?;
    if !(every.is_finite() && every > 0.0) {
        return Err(Failure::Invalid(format!(
            "--every must be positive seconds, got {every}"
        )));
    }
    match out.extension().and_then(|e| e.to_str()) {
        Some("png") => filmstrip(&s, out, every, width),
        Some("gif") => animation(&s, out, width),
        _ => Err(Failure::Invalid(format!(
            "{}: --out must end in .png or .gif",
            out.display()
        ))),
    }
}

fn filmstrip(s: &Scenario, out: &Path, every: f64, width: u32) -> Result<(), Failure> {
    // Each pose with its time (s) and the centre of mass's x (m), for its label.
    let mut frames: Vec<(Vec<Item>, f64, f64)> = Vec::new();
    let mut next = 0.0;
    let mut lo = DVec2::splat(f64::MAX);
    let mut hi = DVec2::splat(f64::MIN);
    let report = run_observed(
        s,
        RunOptions {
            stop_at_fall: false,
            no_samples: true,
        },
        &mut |world, walker| {
            if world.time() + 1e-9 >= next {
                next += every;
                let fade = 0.45 + 0.55 * (world.time() / s.duration) as f32;
                let it = items(world, walker, fade.min(1.0)).map_err(Failure::into_frame_error)?;
                for i in &it {
                    let aabb = i.shape.aabb(i.transform);
                    lo = lo.min(aabb.min);
                    hi = hi.max(aabb.max);
                }
                let (com, _) = walker.biped().center_of_mass(world)?;
                frames.push((it, world.time(), com.x));
            }
            Ok(())
        },
    )?;
    // Room below the ground for the metre marks and the times.
    lo.y = lo.y.min(0.0) - 0.9;
    hi.y += 0.2;
    let aspect = (hi.y - lo.y + 0.6) / (hi.x - lo.x + 0.6);
    let height = ((f64::from(width) * aspect).ceil() as u32).clamp(120, 4000);
    let camera = Camera::framing(lo, hi, 0.3, width, height);
    let mut pixmap = Pixmap::new(width, height)
        .ok_or_else(|| Failure::Invalid(format!("cannot make a {width} x {height} image")))?;
    let palette = Palette::default();
    let ground = s.stage()?.world;
    draw_ground(&mut pixmap, &ground, &camera, &palette)
        .and_then(|()| {
            // A number each metre while they fit, else every 5 m.
            let every = if camera.scale >= 60.0 { 1 } else { 5 };
            draw_distance_marks(&mut pixmap, &ground, &camera, &palette, every)
        })
        .map_err(|e| Failure::Other(e.to_string()))?;
    for (f, _, _) in &frames {
        draw_items(&mut pixmap, f, &camera, &palette);
    }
    // Each pose's time under it, below the metre marks.
    let (_, bottom) = camera.to_screen(DVec2::new(0.0, lo.y));
    for (_, t, x) in &frames {
        let label = format!("{t:.1} s");
        let (sx, _) = camera.to_screen(DVec2::new(*x, 0.0));
        let w = render::text_width(&label, 1.5);
        render::draw_text(
            &mut pixmap,
            &label,
            sx - 0.5 * w,
            bottom - 20.0,
            1.5,
            Color::from_rgba8(40, 44, 52, 255),
        );
    }
    pixmap
        .save_png(out)
        .map_err(|e| Failure::Other(format!("cannot write {}: {e}", out.display())))?;
    say!(
        "wrote {}: {} poses, one every {every} s; {}",
        out.display(),
        frames.len(),
        match report.fall_time {
            Some(t) => format!("fell at {t:.2} s"),
            None => "no fall".to_string(),
        }
    );
    Ok(())
}

fn animation(s: &Scenario, out: &Path, width: u32) -> Result<(), Failure> {
    let height = (width * 9 / 16).max(90);
    let file = std::fs::File::create(out)
        .map_err(|e| Failure::Other(format!("cannot write {}: {e}", out.display())))?;
    let mut gif = GifWriter::new(std::io::BufWriter::new(file), width, height)
        .map_err(|e| Failure::Invalid(e.to_string()))?;
    let palette = Palette::default();
    let fps = 20.0;
    let mut next = 0.0;
    let mut count = 0;
    let frames = (s.duration * fps).ceil() as usize + 1;
    let bar = crate::progress::Bar::new("GIF", "frames");
    let mut pixmap =
        Pixmap::new(width, height).ok_or_else(|| Failure::Invalid("bad image size".into()))?;
    run_observed(
        s,
        RunOptions {
            stop_at_fall: false,
            no_samples: true,
        },
        &mut |world, walker| {
            if world.time() + 1e-9 < next {
                return Ok(());
            }
            next += 1.0 / fps;
            let (com, _) = walker.biped().center_of_mass(world)?;
            let camera = Camera {
                center: DVec2::new(com.x, com.y + 0.1),
                scale: f64::from(height) / 2.6,
                width,
                height,
            };
            draw_ground(&mut pixmap, world, &camera, &palette)?;
            let it = items(world, walker, 1.0).map_err(Failure::into_frame_error)?;
            draw_items(&mut pixmap, &it, &camera, &palette);
            gif.add(&pixmap, 1.0 / fps)
                .map_err(|e| scenario::Error::Output(format!("{}: {e}", out.display())))?;
            count += 1;
            bar.set(count.min(frames), frames);
            Ok(())
        },
    )?;
    bar.finish();
    gif.finish()
        .map_err(|e| Failure::Other(format!("{}: {e}", out.display())))?;
    say!(
        "wrote {}: {count} frames at {fps} frames per second",
        out.display()
    );
    Ok(())
}
