//! Small 2D math helpers on top of `glam::DVec2`: rotations, transforms and cross products.
//!
//! All angles are in radians, counter-clockwise positive; +y is up.

use glam::DVec2;
use wide::f64x2;

/// The largest turn (rad) [`Rot::integrate`] takes from its Taylor series: at pi/2 they are
/// still within 6e-8 of sine and cosine (the step's renormalisation takes the length back to
/// rounding); far past it they diverge.
const MAX_SERIES_ANGLE: f64 = std::f64::consts::FRAC_PI_2;

/// A rotation stored as cosine and sine of its angle.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Rot {
    /// Cosine of the angle (dimensionless).
    pub c: f64,
    /// Sine of the angle (dimensionless).
    pub s: f64,
}

impl Rot {
    /// The identity rotation.
    pub const IDENTITY: Rot = Rot { c: 1.0, s: 0.0 };

    /// Rotation by `angle` (rad).
    #[must_use]
    pub fn from_angle(angle: f64) -> Rot {
        let (s, c) = angle.sin_cos();
        Rot { c, s }
    }

    /// The angle in (-pi, pi] (rad).
    #[must_use]
    pub fn angle(self) -> f64 {
        self.s.atan2(self.c)
    }

    /// Rotates a vector.
    #[must_use]
    #[inline]
    pub fn rotate(self, v: DVec2) -> DVec2 {
        DVec2::new(self.c * v.x - self.s * v.y, self.s * v.x + self.c * v.y)
    }

    /// Rotates a vector by the inverse rotation.
    #[must_use]
    #[inline]
    pub fn inv_rotate(self, v: DVec2) -> DVec2 {
        DVec2::new(self.c * v.x + self.s * v.y, -self.s * v.x + self.c * v.y)
    }

    /// Angle of `self` relative to `other`, in (-pi, pi] (rad).
    #[must_use]
    #[inline]
    pub fn relative_angle(self, other: Rot) -> f64 {
        // angle(self * other^-1)
        let s = self.s * other.c - self.c * other.s;
        let c = self.c * other.c + self.s * other.s;
        s.atan2(c)
    }

    /// Advances the rotation by a small angle `delta` (rad; the solver caps it at pi/4 per
    /// sub-step). Sine and cosine come from their Taylor series to the 11th and 12th power (the
    /// 9th and 8th below 1/16 rad): to rounding for |delta| < 0.1, within 1e-11 at pi/4, and
    /// without a `sin_cos` call, so a body rotated by sub-steps h w stays the rotation by the
    /// summed angle. Beyond pi/2 (the velocity integration caps a sub-step's turn at pi/4, but
    /// a constraint may spin a body faster within the sub-step), the exact `sin_cos`.
    #[must_use]
    #[inline]
    pub fn integrate(self, delta: f64) -> Rot {
        // s = delta (1 - x2/6 (1 - x2/20 (1 - x2/42 (1 - x2/72 (1 - x2/110))))) and
        // c = 1 - x2/2 (1 - x2/12 (1 - x2/30 (1 - x2/56 (1 - x2/90 (1 - x2/132))))), evaluated
        // from the inside out with the two series side by side in the lanes of one `f64x2`
        // (the sine's innermost term is multiplied by an exact 1), each division by a constant
        // a multiplication by its reciprocal: a division takes several times a multiplication's
        // time, and every moving body integrates its rotation every sub-step.
        const INVERSE: [[f64; 2]; 5] = [
            [1.0 / 110.0, 1.0 / 90.0],
            [1.0 / 72.0, 1.0 / 56.0],
            [1.0 / 42.0, 1.0 / 30.0],
            [1.0 / 20.0, 1.0 / 12.0],
            [1.0 / 6.0, 1.0 / 2.0],
        ];
        let x2 = delta * delta;
        if x2 > MAX_SERIES_ANGLE * MAX_SERIES_ANGLE {
            // Past the series' range: a constraint spun the body faster than the velocity
            // integration's cap within the sub-step (a tiny shape struck hard). The series
            // would give a rotation far from unit length, which the step's renormalisation
            // then drives to infinity.
            return self.then(Rot::from_angle(delta));
        }
        let x2s = f64x2::splat(x2);
        let one = f64x2::ONE;
        // Below 1/16 rad (30 rad/s at 480 sub-steps a second), the terms past delta^9 and
        // delta^8 are below a thousandth of the last bit: the series stop there, two steps
        // shorter along each body's chain.
        let (mut t, from) = if x2 < 1.0 / 256.0 {
            (one, 1)
        } else {
            (f64x2::from([1.0, 1.0 - x2 * (1.0 / 132.0)]), 0)
        };
        for inverse in &INVERSE[from..] {
            t = one - x2s * f64x2::from(*inverse) * t;
        }
        let [s, c] = t.to_array();
        self.then(Rot { c, s: delta * s })
    }

    /// The rotation `self` followed by `other` (angles add).
    #[must_use]
    #[inline]
    pub fn then(self, other: Rot) -> Rot {
        Rot {
            c: self.c * other.c - self.s * other.s,
            s: self.s * other.c + self.c * other.s,
        }
    }

    /// The same rotation scaled back to unit length (identity if degenerate).
    #[must_use]
    #[inline]
    pub fn normalized(self) -> Rot {
        let mag = (self.c * self.c + self.s * self.s).sqrt();
        if mag > 0.0 {
            let inv = 1.0 / mag;
            Rot {
                c: inv * self.c,
                s: inv * self.s,
            }
        } else {
            Rot::IDENTITY
        }
    }

    /// A rotation within rounding of unit length (one composed of unit rotations) scaled back
    /// to it by one Newton step for `1 / sqrt(c^2 + s^2)` about 1: `1.5 - 0.5 (c^2 + s^2)`, whose
    /// error is of the order of the squared drift, without the square root and the division of
    /// [`Rot::normalized`].
    #[must_use]
    #[inline]
    pub fn renormalized(self) -> Rot {
        let k = 1.5 - 0.5 * (self.c * self.c + self.s * self.s);
        Rot {
            c: k * self.c,
            s: k * self.s,
        }
    }

    /// Normalised linear interpolation between two rotations, `t` in [0, 1].
    #[must_use]
    pub fn nlerp(a: Rot, b: Rot, t: f64) -> Rot {
        let c = (1.0 - t) * a.c + t * b.c;
        let s = (1.0 - t) * a.s + t * b.s;
        let mag = (c * c + s * s).sqrt();
        if mag > 0.0 {
            Rot {
                c: c / mag,
                s: s / mag,
            }
        } else {
            Rot::IDENTITY
        }
    }
}

/// A rigid transform: a rotation followed by a translation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Translation (m).
    pub p: DVec2,
    /// Rotation.
    pub q: Rot,
}

impl Transform {
    /// The identity transform.
    pub const IDENTITY: Transform = Transform {
        p: DVec2::ZERO,
        q: Rot::IDENTITY,
    };

    /// A transform from a position (m) and an angle (rad).
    #[must_use]
    pub fn new(p: DVec2, angle: f64) -> Transform {
        Transform {
            p,
            q: Rot::from_angle(angle),
        }
    }

    /// Maps a point from local to world coordinates.
    #[must_use]
    #[inline]
    pub fn apply(self, v: DVec2) -> DVec2 {
        self.q.rotate(v) + self.p
    }

    /// Maps a point from world to local coordinates.
    #[must_use]
    #[inline]
    pub fn inv_apply(self, v: DVec2) -> DVec2 {
        self.q.inv_rotate(v - self.p)
    }
    /// `other` seen from `self`'s frame, `self^-1 other`: maps `other`'s local coordinates to
    /// `self`'s.
    #[must_use]
    #[inline]
    pub fn inv_mul(self, other: Transform) -> Transform {
        let (a, b) = (self.q, other.q);
        Transform {
            p: self.inv_apply(other.p),
            q: Rot {
                c: a.c * b.c + a.s * b.s,
                s: a.c * b.s - a.s * b.c,
            },
        }
    }
}

/// 2D cross product of two vectors (a scalar).
#[must_use]
#[inline]
pub fn cross(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Cross product of a scalar (an angular velocity about z) and a vector: `w x v`.
#[must_use]
#[inline]
pub fn cross_sv(s: f64, v: DVec2) -> DVec2 {
    DVec2::new(-s * v.y, s * v.x)
}

/// Left perpendicular (rotated +90 degrees).
#[must_use]
#[inline]
pub fn left_perp(v: DVec2) -> DVec2 {
    DVec2::new(-v.y, v.x)
}

/// Right perpendicular (rotated -90 degrees).
#[must_use]
#[inline]
pub fn right_perp(v: DVec2) -> DVec2 {
    DVec2::new(v.y, -v.x)
}

/// Solves the symmetric 2x2 system `K x = b` with `K = [[k11, k12], [k12, k22]]`;
/// returns zero when `K` is singular.
#[must_use]
#[inline]
pub fn solve22(k11: f64, k12: f64, k22: f64, b: DVec2) -> DVec2 {
    let det = k11 * k22 - k12 * k12;
    if det == 0.0 {
        return DVec2::ZERO;
    }
    let inv = 1.0 / det;
    DVec2::new(inv * (k22 * b.x - k12 * b.y), inv * (k11 * b.y - k12 * b.x))
}

/// Closest point on segment `a`-`b` to `p`.
#[inline]
pub(crate) fn closest_on_segment(p: DVec2, a: DVec2, b: DVec2) -> DVec2 {
    let e = b - a;
    let ee = e.dot(e);
    if ee <= 0.0 {
        return a;
    }
    let t = ((p - a).dot(e) / ee).clamp(0.0, 1.0);
    a + t * e
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrate_is_the_rotation_by_the_angle() {
        let start = Rot::from_angle(0.4);
        for (delta, tol) in [(1e-3, 1e-16), (0.1, 1e-15), (-0.5, 1e-13), (0.785, 1e-11)] {
            let got = start.integrate(delta);
            let want = Rot::from_angle(0.4 + delta);
            assert!(
                (got.c - want.c).abs() < tol && (got.s - want.s).abs() < tol,
                "{delta}"
            );
        }
    }

    #[test]
    fn integrate_is_as_exact_on_both_sides_of_the_short_series() {
        // The short series (below 1/16 rad) and the long one, at and around the switch, and
        // the largest error over many small angles, against `sin_cos` (both to rounding).
        let start = Rot::from_angle(-1.3);
        let mut worst = 0.0_f64;
        for i in -2000..=2000 {
            let delta = f64::from(i) * (0.07 / 2000.0);
            let got = start.integrate(delta);
            let want = Rot::from_angle(-1.3 + delta);
            worst = worst.max((got.c - want.c).abs().max((got.s - want.s).abs()));
        }
        assert!(worst < 4e-16, "worst error {worst:e}");
    }

    #[test]
    fn integrate_past_the_series_range_stays_the_rotation_by_the_angle() {
        // A tiny shape struck hard can turn tens of radians in a sub-step: there the series
        // alone gave a rotation some 1e29 long, which the step's renormalisation drove to
        // infinity (`fuzz/regressions/collision_pairs/spin_past_the_rotation_series-*`).
        for delta in [1.6, -3.0, 54.0, -1.0e4] {
            let got = Rot::from_angle(0.4).integrate(delta);
            let want = Rot::from_angle(0.4 + delta);
            assert!(
                (got.c - want.c).abs() < 1e-9 && (got.s - want.s).abs() < 1e-9,
                "{delta} rad: {got:?} against {want:?}"
            );
        }
        // Up to pi/2 the series hold to 6e-8.
        let got = Rot::IDENTITY.integrate(std::f64::consts::FRAC_PI_2);
        assert!(got.c.abs() < 6e-8 && (got.s - 1.0).abs() < 6e-8, "{got:?}");
    }

    #[test]
    fn renormalized_keeps_composed_rotations_unit() {
        // Ten thousand compositions of sub-step rotations, renormalised after each.
        let mut q = Rot::from_angle(0.3);
        let step = Rot::IDENTITY.integrate(0.0123);
        for _ in 0..10_000 {
            q = q.then(step).renormalized();
        }
        assert!((q.c * q.c + q.s * q.s - 1.0).abs() < 1e-15);
        let want = Rot::from_angle(0.3 + 10_000.0 * 0.0123);
        assert!((q.c - want.c).abs() < 1e-11 && (q.s - want.s).abs() < 1e-11);
        // A drift far past rounding is corrected to its square.
        let drifted = Rot {
            c: 0.6 * (1.0 + 1e-6),
            s: 0.8 * (1.0 + 1e-6),
        };
        let r = drifted.renormalized();
        assert!((r.c * r.c + r.s * r.s - 1.0).abs() < 1e-11);
    }

    #[test]
    fn inv_mul_maps_the_other_frame_into_this_one() {
        let a = Transform::new(DVec2::new(1.0, -2.0), 0.7);
        let b = Transform::new(DVec2::new(-0.5, 3.0), -1.1);
        let v = DVec2::new(0.3, 0.4);
        let ab = a.inv_mul(b);
        assert!((a.apply(ab.apply(v)) - b.apply(v)).length() < 1e-12);
        assert!((ab.q.relative_angle(Rot::IDENTITY) - (-1.8)).abs() < 1e-12);
    }

    #[test]
    fn relative_angle_matches_difference() {
        let a = Rot::from_angle(0.3);
        let b = Rot::from_angle(-1.2);
        assert!((a.relative_angle(b) - 1.5).abs() < 1e-12);
    }

    #[test]
    fn transform_round_trip() {
        let xf = Transform::new(DVec2::new(1.0, -2.0), 0.7);
        let p = DVec2::new(0.3, 0.9);
        assert!((xf.inv_apply(xf.apply(p)) - p).length() < 1e-12);
    }

    #[test]
    fn solve22_solves() {
        let x = solve22(2.0, 0.5, 1.0, DVec2::new(1.0, 2.0));
        assert!((2.0 * x.x + 0.5 * x.y - 1.0).abs() < 1e-12);
        assert!((0.5 * x.x + x.y - 2.0).abs() < 1e-12);
    }
}
