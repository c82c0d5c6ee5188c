//! Time of impact by conservative advancement, for continuous collision against static shapes.
//!
//! The moving shape follows a sweep (its centre of mass moves on a line, its rotation is
//! interpolated). At each iteration the separating plane of the closest points bounds how fast
//! the distance can shrink, so the advance never steps past the first contact.

use glam::DVec2;

use super::distance::core_distance;
use crate::math::Rot;
use crate::shape::Core;

/// The motion of a body over one step.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sweep {
    /// Centre of mass in the body frame (m).
    pub local_center: DVec2,
    /// Centre of mass at the start and end (m).
    pub c1: DVec2,
    pub c2: DVec2,
    /// Rotation at the start and end.
    pub q1: Rot,
    pub q2: Rot,
}

impl Sweep {
    pub(crate) fn at(&self, t: f64) -> (DVec2, Rot) {
        let c = self.c1.lerp(self.c2, t);
        let q = Rot::nlerp(self.q1, self.q2, t);
        (c - q.rotate(self.local_center), q)
    }
}

/// First fraction in (0, 1) at which the moving core comes within `target` (m) of the static
/// one, or `None` if it does not in this sweep or already touches at the start.
///
/// `local` is the moving core in its body frame; `max_extent` (m) bounds the distance from the
/// centre of mass to any of its points.
pub(crate) fn time_of_impact(
    fixed: &Core,
    local: &Core,
    sweep: &Sweep,
    max_extent: f64,
    target: f64,
) -> Option<f64> {
    let tolerance = 0.25 * crate::constants::LINEAR_SLOP;
    let translation = sweep.c2 - sweep.c1;
    let rotation = sweep.q2.relative_angle(sweep.q1).abs();
    let mut t = 0.0;
    for iteration in 0..50 {
        let (p, q) = sweep.at(t);
        let moved = place(local, p, q);
        let d = core_distance(fixed, &moved);
        if d.distance < target + tolerance {
            return if iteration == 0 { None } else { Some(t) };
        }
        // The distance to the separating plane shrinks at most this fast per unit fraction.
        let closing = (-translation.dot(d.normal)).max(0.0) + rotation * max_extent;
        if closing <= 0.0 {
            return None;
        }
        t += (d.distance - target) / closing;
        if t >= 1.0 {
            return None;
        }
    }
    Some(t)
}

/// [`place`] into `out`, reusing its storage: `out` becomes `place(core, p, q)`.
pub(crate) fn place_into(core: &Core, out: &mut Core, p: DVec2, q: Rot) {
    match (core, out) {
        (Core::Polygon(local), Core::Polygon(world)) if local.count == world.count => {
            local.transform_into(world, p, q);
        }
        // In place, as for polygons: a whole `Core` written anew is a 300-byte copy.
        (
            Core::Circle { center, radius },
            Core::Circle {
                center: world_center,
                radius: world_radius,
            },
        ) => {
            *world_center = q.rotate(*center) + p;
            *world_radius = *radius;
        }
        (core, out) => *out = place(core, p, q),
    }
}

pub(crate) fn place(core: &Core, p: DVec2, q: Rot) -> Core {
    match core {
        Core::Circle { center, radius } => Core::Circle {
            center: q.rotate(*center) + p,
            radius: *radius,
        },
        Core::Polygon(poly) => Core::Polygon(poly.transformed(p, q)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::Polygon;

    #[test]
    fn fast_ball_hits_ground_segment() {
        let ground = Core::Polygon(Polygon::from_segment(
            DVec2::new(-5.0, 0.0),
            DVec2::new(5.0, 0.0),
            0.0,
        ));
        let ball = Core::Circle {
            center: DVec2::ZERO,
            radius: 0.1,
        };
        let sweep = Sweep {
            local_center: DVec2::ZERO,
            c1: DVec2::new(0.0, 1.0),
            c2: DVec2::new(0.0, -1.0),
            q1: Rot::IDENTITY,
            q2: Rot::IDENTITY,
        };
        let t = time_of_impact(&ground, &ball, &sweep, 0.1, 0.005).expect("impact");
        // Contact at height 0.105: fraction (1 - 0.105) / 2.
        assert!((t - 0.4475).abs() < 0.002, "{t}");
    }
}
