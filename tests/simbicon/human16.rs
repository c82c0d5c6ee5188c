//! human16 has two forms: the benchmark ragdoll built in code (`physics2d::samples::human16`,
//! which the engine comparisons and the golden hashes use) and the controller's character file
//! (`crates/simbicon/data/characters/human16.toml`). This test keeps them one body: the same
//! links, masses, inertias, centres of mass, shapes, joints and anchors (to the file's four
//! decimals), and the same joint limits but for the one the file widens on purpose.

use glam::DVec2;
use physics2d::samples::{self, SceneShape};
use simbicon::{Character, LinkShape};

/// The file's numbers are the sample's rounded to four decimals.
const ROUNDING: f64 = 1e-4;

fn near(a: f64, b: f64) -> bool {
    (a - b).abs() <= ROUNDING
}

fn near_v(a: DVec2, b: DVec2) -> bool {
    near(a.x, b.x) && near(a.y, b.y)
}

fn same_shape(file: &LinkShape, sample: &SceneShape) -> bool {
    match (file, sample) {
        (
            LinkShape::Box {
                center,
                half_extents,
            },
            SceneShape::Box { center: c, half },
        ) => near_v(*center, *c) && near_v(*half_extents, *half),
        (
            LinkShape::Capsule {
                point1,
                point2,
                radius,
            },
            SceneShape::Capsule { a, b, radius: r },
        ) => near_v(*point1, *a) && near_v(*point2, *b) && near(*radius, *r),
        (
            LinkShape::Circle { center, radius },
            SceneShape::Circle {
                center: c,
                radius: r,
            },
        ) => near_v(*center, *c) && near(*radius, *r),
        _ => false,
    }
}

#[test]
fn the_human16_file_and_the_benchmark_ragdoll_are_one_body() {
    let file = Character::builtin("human16").expect("human16");
    let sample = samples::human16();
    let names: Vec<&str> = file.links.iter().map(|l| l.name.as_str()).collect();
    let sample_names: Vec<&str> = sample.links.iter().map(|l| l.name).collect();
    assert_eq!(names, sample_names, "the same links in the same order");
    for (f, s) in file.links.iter().zip(&sample.links) {
        assert!(
            near(f.mass, s.mass),
            "{}: mass {} vs {}",
            f.name,
            f.mass,
            s.mass
        );
        assert!(
            near(f.inertia, s.inertia),
            "{}: inertia {} vs {}",
            f.name,
            f.inertia,
            s.inertia
        );
        assert!(
            near_v(f.center, s.center),
            "{}: centre {} vs {}",
            f.name,
            f.center,
            s.center
        );
        assert!(
            same_shape(&f.shape, &s.shape),
            "{}: shape {:?} vs {:?}",
            f.name,
            f.shape,
            s.shape
        );
    }
    assert_eq!(file.joints.len(), sample.joints.len(), "as many joints");
    for (f, s) in file.joints.iter().zip(&sample.joints) {
        assert_eq!(f.name, s.name, "the same joints in the same order");
        assert_eq!(
            (f.parent, f.child),
            (s.parent, s.child),
            "{}: links",
            f.name
        );
        assert!(
            near_v(f.anchor, s.anchor),
            "{}: anchor {} vs {}",
            f.name,
            f.anchor,
            s.anchor
        );
        let (lo, hi) = f.limits.expect("every human16 joint has limits");
        let hip = f.name.ends_with("_hip");
        // The file widens hip extension to -30 degrees (its header says why); the ragdoll
        // keeps the typical -20.
        let expected_lo = if hip {
            (-30f64).to_radians()
        } else {
            s.limits.0
        };
        assert!(
            near(lo, expected_lo),
            "{}: lower limit {lo} vs {expected_lo}",
            f.name
        );
        assert!(
            near(hi, s.limits.1),
            "{}: upper limit {hi} vs {}",
            f.name,
            s.limits.1
        );
        if hip {
            assert!(near(s.limits.0, (-20f64).to_radians()), "the ragdoll's hip");
        }
    }
}
