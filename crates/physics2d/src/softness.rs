//! Soft constraint coefficients: stiffness and damping to solver numbers.
//!
#![doc = include_str!("../docs/softness.md")]

/// The sub-step rate (1/s) of a step of `dt` (s) in `substeps` sub-steps (at least one).
pub(crate) fn inverse_substep(dt: f64, substeps: u32) -> f64 {
    1.0 / (dt / f64::from(substeps.max(1)))
}

/// The coefficients of one soft row for one sub-step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Softness {
    /// Fraction of the position error turned into velocity per second (1/s).
    pub bias_rate: f64,
    /// Scale on the effective mass (dimensionless, 0..=1).
    pub mass_scale: f64,
    /// Scale on the accumulated impulse (dimensionless, 0..=1).
    pub impulse_scale: f64,
}

impl Softness {
    /// A rigid row: no bias, full mass, no impulse feedback.
    pub(crate) const RIGID: Softness = Softness {
        bias_rate: 0.0,
        mass_scale: 1.0,
        impulse_scale: 0.0,
    };

    /// A spring of `hertz` (Hz) and `damping_ratio` over a sub-step `h` (s).
    #[must_use]
    pub(crate) fn new(hertz: f64, damping_ratio: f64, h: f64) -> Softness {
        if hertz == 0.0 {
            return Softness::RIGID;
        }
        let omega = 2.0 * std::f64::consts::PI * hertz;
        let a1 = 2.0 * damping_ratio + h * omega;
        let a2 = h * omega * a1;
        let a3 = 1.0 / (1.0 + a2);
        Softness {
            bias_rate: omega / a1,
            mass_scale: a2 * a3,
            impulse_scale: a3,
        }
    }

    /// A PD servo with gains `kp` (N m/rad) and `kd` (N m s/rad) on a row of effective mass
    /// `m_eff` (kg m^2), over a sub-step `h` (s). See the module docs for the derivation.
    #[must_use]
    pub(crate) fn servo(kp: f64, kd: f64, h: f64, m_eff: f64) -> Softness {
        let denominator = m_eff + h * kd + h * h * kp;
        if denominator <= 0.0 || m_eff <= 0.0 {
            return Softness {
                bias_rate: 0.0,
                mass_scale: 0.0,
                impulse_scale: 1.0,
            };
        }
        let impulse_scale = m_eff / denominator;
        let gains = kd + h * kp;
        Softness {
            bias_rate: if gains > 0.0 { kp / gains } else { 0.0 },
            mass_scale: 1.0 - impulse_scale,
            impulse_scale,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn springs_scale_mass_and_impulse_into_0_1(
            hertz in 0.01..1000.0f64, zeta in 0.0..100.0f64, h in 1e-5..0.1f64,
        ) {
            let s = Softness::new(hertz, zeta, h);
            prop_assert!(s.mass_scale > 0.0 && s.mass_scale < 1.0);
            prop_assert!((s.mass_scale + s.impulse_scale - 1.0).abs() < 1e-12);
            prop_assert!(s.bias_rate > 0.0 && s.bias_rate.is_finite());
            // Stiffer springs push harder.
            prop_assert!(Softness::new(2.0 * hertz, zeta, h).mass_scale > s.mass_scale);
        }

        #[test]
        fn servo_rows_are_implicit_euler_pd(
            kp in 0.0..1e5f64, kd in 0.0..1e3f64, h in 1e-5..0.05f64, inertia in 1e-3..100.0f64,
            theta in -3.0..3.0f64, target in -3.0..3.0f64, w in -20.0..20.0f64,
        ) {
            let w_new = (inertia * w - h * kp * (theta - target)) / (inertia + h * kd + h * h * kp);
            let expected = inertia * (w_new - w);
            let s = Softness::servo(kp, kd, h, inertia);
            let c = theta - target;
            let impulse = -s.mass_scale * inertia * (w + s.bias_rate * c);
            let scale = 1.0 + expected.abs();
            prop_assert!((impulse - expected).abs() < 1e-9 * scale, "{} vs {}", impulse, expected);
            let w_after = w + impulse / inertia;
            let again = -s.mass_scale * inertia * (w_after + s.bias_rate * c) - s.impulse_scale * impulse;
            prop_assert!(again.abs() < 1e-9 * scale, "{}", again);
        }
    }

    #[test]
    fn servo_row_matches_implicit_euler() {
        let (kp, kd, h, inertia) = (300.0, 30.0, 1.0 / 60.0, 0.01);
        let (theta, target, w) = (0.3, -0.1, 2.0);
        // Implicit Euler: I (w_new - w) = -h kp (theta + h w_new - target) - h kd w_new.
        let w_new = (inertia * w - h * kp * (theta - target)) / (inertia + h * kd + h * h * kp);
        let expected = inertia * (w_new - w);
        let s = Softness::servo(kp, kd, h, inertia);
        let c = theta - target;
        let impulse = -s.mass_scale * inertia * (w + s.bias_rate * c);
        assert!(
            (impulse - expected).abs() < 1e-12,
            "{impulse} vs {expected}"
        );
        // A second pass from the accumulated impulse changes nothing: the row is at its fixed point.
        let w_after = w + impulse / inertia;
        let again =
            -s.mass_scale * inertia * (w_after + s.bias_rate * c) - s.impulse_scale * impulse;
        assert!(again.abs() < 1e-12, "{again}");
    }

    #[test]
    fn spring_coefficients() {
        let s = Softness::new(30.0, 10.0, 1.0 / 240.0);
        assert!(s.mass_scale > 0.0 && s.mass_scale < 1.0);
        assert!((s.mass_scale + s.impulse_scale - 1.0).abs() < 1e-12);
        assert_eq!(Softness::new(0.0, 1.0, 0.01), Softness::RIGID);
    }
}
