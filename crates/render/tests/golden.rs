//! Golden images of the renderer: biped7 and human16 standing on a 10 degree slope (settled
//! there for 0.5 s by the standing gait), with the viewer's overlays (centre of mass and
//! velocity, stance ankle).
//!
//! The images are compared pixel by pixel with `tests/golden/*.png` (a channel may differ by at
//! most 2 levels on at most 0.1 % of pixels, for anti-aliasing differences across machines). To
//! update them on purpose after a change to the drawing, run
//! `UPDATE_GOLDEN=1 cargo test -p render --test golden` and look at the new files before
//! committing them.

use std::path::PathBuf;

use glam::DVec2;
use physics2d::{BodyDef, BodyType, ShapeDef, World, WorldDef};
use render::{
    Camera, Color, Palette, Pixmap, draw_arrow, draw_dot, draw_ground, draw_items, draw_ring,
    snapshot_bodies,
};

fn scene(character: &str) -> Pixmap {
    let mut world = World::new(WorldDef::default()).expect("world");
    let ground = world
        .create_body(&BodyDef {
            body_type: BodyType::Static,
            ..BodyDef::default()
        })
        .expect("ground");
    let a = 10f64.to_radians();
    world
        .create_polyline(
            ground,
            &ShapeDef::default(),
            &[
                DVec2::new(-5.0, 0.0),
                DVec2::new(-0.2, 0.0),
                DVec2::new(-0.2 + 5.0 * a.cos(), 5.0 * a.sin()),
            ],
        )
        .expect("slope");
    let c = simbicon::Character::builtin(character).expect("character");
    // Stand the character on the slope: spawn it just above the slope under its heels and let
    // the standing gait settle it for 0.5 s.
    let x = 0.6;
    let start = DVec2::new(x, (x + 0.2) * a.tan() + 0.03);
    let stand = simbicon::Gait::builtin_for(character, "stand").expect("stand");
    let mut walker = simbicon::Walker::spawn(
        &mut world,
        &c,
        stand,
        simbicon::ControlMode::Servo,
        &simbicon::SpawnOptions {
            position: start,
            ..Default::default()
        },
    )
    .expect("spawn");
    for _ in 0..120 {
        walker.step(&mut world, 1.0 / 240.0).expect("step");
    }
    let biped = walker.biped();
    let camera = Camera::framing(DVec2::new(-0.9, -0.1), DVec2::new(2.1, 2.2), 0.1, 480, 360);
    let mut pixmap = Pixmap::new(480, 360).expect("pixmap");
    let palette = Palette::default();
    draw_ground(&mut pixmap, &world, &camera, &palette).expect("ground");
    let links = &c.links;
    let color = |i: usize| render::limb_color(&links[i].name, 1.0);
    let snap = snapshot_bodies(&world, biped.bodies(), color).expect("snapshot");
    draw_items(&mut pixmap, &snap.items, &camera, &palette);
    // Overlays as the viewer draws them: centre of mass with a velocity arrow, the left ankle.
    let (com, _) = biped.center_of_mass(&world).expect("com");
    draw_dot(&mut pixmap, &camera, com, 4.0, Color::BLACK);
    draw_arrow(
        &mut pixmap,
        &camera,
        com,
        com + DVec2::new(0.4, 0.0),
        2.0,
        Color::BLACK,
    );
    let ankle = walker.observation().ankles[0];
    draw_ring(
        &mut pixmap,
        &camera,
        ankle,
        6.0,
        Color::from_rgba8(120, 40, 160, 255),
    );
    pixmap
}

fn check(name: &str, pixmap: &Pixmap) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(format!("{name}.png"));
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        pixmap.save_png(&path).expect("write golden");
        return;
    }
    let golden = Pixmap::load_png(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; run with UPDATE_GOLDEN=1 to create it",
            path.display()
        )
    });
    assert_eq!(
        (golden.width(), golden.height()),
        (pixmap.width(), pixmap.height()),
        "{name}: size"
    );
    let differing = golden
        .data()
        .chunks(4)
        .zip(pixmap.data().chunks(4))
        .filter(|(a, b)| a.iter().zip(b.iter()).any(|(x, y)| x.abs_diff(*y) > 2))
        .count();
    let allowed = (pixmap.width() * pixmap.height()) as usize / 1000;
    if differing > allowed {
        let out = std::env::temp_dir().join(format!("{name}-actual.png"));
        let _ = pixmap.save_png(&out);
        panic!(
            "{name}: {differing} pixels differ from {} (allowed {allowed}); the new image is {}. If the change is intended, run UPDATE_GOLDEN=1 cargo test -p render --test golden",
            path.display(),
            out.display()
        );
    }
}

#[test]
fn human16_standing_on_a_slope() {
    check("human16_slope", &scene("human16"));
}

#[test]
fn biped7_standing_on_a_slope() {
    check("biped7_slope", &scene("biped7"));
}
