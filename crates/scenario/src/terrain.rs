//! Terrain: flat ground, slopes, single steps, stairs and random piecewise-flat ground, built as
//! one static polyline.

use glam::DVec2;
use physics2d::{BodyDef, BodyId, BodyType, PhysicsError, ShapeDef, World};

/// The shape of the ground. Every feature begins at `start` (m, along x); before it the ground
/// is flat at height 0.
#[derive(Clone, Debug, PartialEq)]
pub enum Terrain {
    /// Flat ground at y = 0.
    Flat,
    /// A slope of `angle_deg` degrees (positive climbs along +x) from `start` on.
    Slope {
        /// x where the slope begins (m).
        start: f64,
        /// Angle (degrees); positive climbs.
        angle_deg: f64,
    },
    /// One step of `height` (m, positive up) at `start`.
    Step {
        /// x of the step (m).
        start: f64,
        /// Height (m), negative for a step down.
        height: f64,
    },
    /// `count` steps, each `run` deep and `rise` high, from `start` on; flat after.
    Stairs {
        /// x of the first step (m).
        start: f64,
        /// Each step's rise (m), negative for stairs down.
        rise: f64,
        /// Each step's depth (m).
        run: f64,
        /// Number of steps.
        count: usize,
    },
    /// Piecewise-flat ground from `start` on: segments of length U[min_length, max_length]
    /// whose height changes by U[-max_height, max_height] from one to the next.
    Random {
        /// x where the rough ground begins (m).
        start: f64,
        /// Largest height change between segments (m).
        max_height: f64,
        /// Shortest segment (m).
        min_length: f64,
        /// Longest segment (m).
        max_length: f64,
    },
}

/// A small deterministic generator (SplitMix64), so terrain depends only on the seed.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    #[must_use]
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// A number uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A number uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

impl Terrain {
    /// The ground's outline from `x0` to `x1` (m), left to right.
    #[must_use]
    pub fn outline(&self, x0: f64, x1: f64, seed: u64) -> Vec<DVec2> {
        let mut pts = vec![DVec2::new(x0, 0.0)];
        match *self {
            Terrain::Flat => {}
            Terrain::Slope { start, angle_deg } => {
                let a = angle_deg.to_radians();
                pts.push(DVec2::new(start, 0.0));
                let run = (x1 - start).max(0.0);
                pts.push(DVec2::new(start + run, run * a.tan()));
            }
            Terrain::Step { start, height } => {
                pts.push(DVec2::new(start, 0.0));
                pts.push(DVec2::new(start, height));
                pts.push(DVec2::new(x1, height));
            }
            Terrain::Stairs {
                start,
                rise,
                run,
                count,
            } => {
                let mut x = start;
                let mut y = 0.0;
                pts.push(DVec2::new(x, y));
                for _ in 0..count {
                    y += rise;
                    pts.push(DVec2::new(x, y));
                    x += run;
                    pts.push(DVec2::new(x, y));
                }
                pts.push(DVec2::new(x1.max(x + 1.0), y));
            }
            Terrain::Random {
                start,
                max_height,
                min_length,
                max_length,
            } => {
                let mut rng = Rng::new(seed);
                let mut x = start;
                let mut y = 0.0;
                pts.push(DVec2::new(x, y));
                while x < x1 {
                    y += rng.range(-max_height, max_height);
                    pts.push(DVec2::new(x, y));
                    x += rng.range(min_length, max_length);
                    pts.push(DVec2::new(x, y));
                }
            }
        }
        let last = pts.last().copied().unwrap_or(DVec2::ZERO);
        if last.x < x1 {
            pts.push(DVec2::new(x1, last.y));
        }
        pts
    }

    /// The outline from `x0` to `x1` (m) laid from `origin` (m): the feature begins `start`
    /// past `origin.x`, and the flat ground before it is at `origin.y`.
    #[must_use]
    pub fn outline_from(&self, origin: DVec2, x0: f64, x1: f64, seed: u64) -> Vec<DVec2> {
        let mut pts = self.outline(x0 - origin.x, x1 - origin.x, seed);
        for p in &mut pts {
            *p += origin;
        }
        pts
    }
}

/// Builds `outline` (m) as a static body with `friction`.
pub fn build_ground(
    world: &mut World,
    outline: &[DVec2],
    friction: f64,
) -> Result<BodyId, PhysicsError> {
    let ground = world.create_body(&BodyDef {
        body_type: BodyType::Static,
        ..BodyDef::default()
    })?;
    let def = ShapeDef {
        friction,
        ..ShapeDef::default()
    };
    world.create_polyline(ground, &def, outline)?;
    Ok(ground)
}

/// Height of an outline at `x` (m): the highest point of the outline above `x`.
#[must_use]
pub fn height_at(outline: &[DVec2], x: f64) -> f64 {
    let mut best = f64::MIN;
    for w in outline.windows(2) {
        let (a, b) = (w[0], w[1]);
        if (a.x - b.x).abs() < 1e-12 {
            if (x - a.x).abs() < 1e-12 {
                best = best.max(a.y.max(b.y));
            }
        } else if x >= a.x.min(b.x) && x <= a.x.max(b.x) {
            let t = (x - a.x) / (b.x - a.x);
            best = best.max(a.y + t * (b.y - a.y));
        }
    }
    if best == f64::MIN { 0.0 } else { best }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_outline_laid_from_an_origin_is_the_outline_moved_there() {
        let t = Terrain::Step {
            start: 1.5,
            height: 0.2,
        };
        let origin = DVec2::new(30.0, 0.7);
        let o = t.outline_from(origin, 0.0, 60.0, 0);
        assert!(
            (height_at(&o, 31.0) - 0.7).abs() < 1e-12,
            "flat at the origin's height"
        );
        assert!(
            (height_at(&o, 32.0) - 0.9).abs() < 1e-12,
            "the step 1.5 m past it"
        );
        assert_eq!(o.first().map(|p| p.x), Some(0.0));
        assert_eq!(o.last().map(|p| p.x), Some(60.0));
    }

    #[test]
    fn stairs_climb_count_times_rise() {
        let t = Terrain::Stairs {
            start: 2.0,
            rise: 0.15,
            run: 0.3,
            count: 10,
        };
        let o = t.outline(-5.0, 20.0, 0);
        assert!((height_at(&o, 10.0) - 1.5).abs() < 1e-12);
        assert!((height_at(&o, 2.1) - 0.15).abs() < 1e-12);
        assert_eq!(height_at(&o, 1.0), 0.0);
    }

    #[test]
    fn random_ground_is_seeded() {
        let t = Terrain::Random {
            start: 1.0,
            max_height: 0.05,
            min_length: 0.5,
            max_length: 1.0,
        };
        assert_eq!(t.outline(0.0, 30.0, 7), t.outline(0.0, 30.0, 7));
        assert_ne!(t.outline(0.0, 30.0, 7), t.outline(0.0, 30.0, 8));
    }
}
