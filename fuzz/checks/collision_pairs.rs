//! Two shapes of any kind, size, position, angle and velocity, made from the fuzzer's bytes
//! through the public API and stepped together over ground: a degenerate shape is rejected
//! with an error, and an accepted pair never produces NaN or a non-unit contact normal. Shared
//! by the fuzz target `collision_pairs` and the replay test
//! (`tests/reliability/fuzz_replay.rs`).

use glam::DVec2;
use physics2d::{
    BodyDef, BodyType, Capsule, Circle, Polygon, Segment, Shape, ShapeDef, World, WorldDef,
};

/// Reads numbers from the fuzzer's bytes, each mapped into a range.
struct Input<'a>(&'a [u8]);

impl Input<'_> {
    fn unit(&mut self) -> f64 {
        let (head, rest) = self.0.split_at(self.0.len().min(2));
        self.0 = rest;
        let mut b = [0u8; 2];
        b[..head.len()].copy_from_slice(head);
        f64::from(u16::from_le_bytes(b)) / f64::from(u16::MAX)
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn point(&mut self, r: f64) -> DVec2 {
        DVec2::new(self.range(-r, r), self.range(-r, r))
    }
}

fn shape(input: &mut Input) -> Shape {
    // Sizes from 1e-4 m to 10 m, on a log scale, so tiny and huge both come up.
    let size = |input: &mut Input| 10f64.powf(input.range(-4.0, 1.0));
    match (input.unit() * 4.0) as u32 {
        0 => Shape::Circle(Circle {
            center: input.point(0.5),
            radius: size(input),
        }),
        1 => Shape::Capsule(Capsule {
            center1: input.point(1.0),
            center2: input.point(1.0),
            radius: size(input),
        }),
        2 => Shape::Segment(Segment {
            point1: input.point(2.0),
            point2: input.point(2.0),
        }),
        _ => {
            let n = 3 + (input.unit() * 6.0) as usize;
            let scale = size(input);
            let points: Vec<DVec2> = (0..n).map(|_| input.point(1.0) * scale).collect();
            match Polygon::new(&points, input.range(0.0, 0.2) * scale) {
                Ok(p) => Shape::Polygon(p),
                Err(_) => Shape::Circle(Circle {
                    center: DVec2::ZERO,
                    radius: 0.1,
                }),
            }
        }
    }
}

/// Checks one input; panics if the property fails.
pub fn check(data: &[u8]) {
    let mut input = Input(data);
    let mut world = World::new(WorldDef::default()).expect("world");
    let ground = world
        .create_body(&BodyDef {
            body_type: BodyType::Static,
            ..BodyDef::default()
        })
        .expect("ground");
    world
        .create_shape(
            ground,
            &ShapeDef::default(),
            Shape::Segment(Segment {
                point1: DVec2::new(-50.0, -1.0),
                point2: DVec2::new(50.0, -1.0),
            }),
        )
        .expect("segment");
    let mut bodies = Vec::new();
    for _ in 0..2 {
        let def = BodyDef {
            position: input.point(1.0),
            angle: input.range(-4.0, 4.0),
            linear_velocity: input.point(50.0),
            angular_velocity: input.range(-50.0, 50.0),
            ..BodyDef::default()
        };
        let shape = shape(&mut input);
        let body = world.create_body(&def).expect("body");
        // Degenerate shapes must come back as errors, never panics.
        if world
            .create_shape(body, &ShapeDef::default(), shape)
            .is_ok()
        {
            bodies.push(body);
        }
    }
    for _ in 0..30 {
        world.step(1.0 / 60.0).expect("step");
        assert!(!world.has_non_finite(), "NaN");
        for c in world.contacts() {
            assert!(
                (c.normal.length() - 1.0).abs() < 1e-6,
                "normal {:?}",
                c.normal
            );
            for p in c.points() {
                assert!(p.point.is_finite() && p.separation.is_finite());
            }
        }
    }
}
