//! Standing in double support: a balance law for states where both feet stay planted.
//!
//! SIMBICON's key poses suit stepping, where one leg swings freely. Standing after a walk finds
//! the feet wherever the last steps put them, and fixed joint targets for two planted legs fight
//! each other through the closed chain foot - leg - pelvis - leg - foot. Here the legs follow
//! one consistent pose instead, solved each control step:
//!
//! 1. the pelvis (both hips) is given a target position: horizontally, where the centre of
//!    mass comes over the middle of the feet (rear heel to front toe); vertically, as high as
//!    the more stretched leg allows at the state's `leg_extension` of its full length;
//! 2. each leg reaches the target by two-link inverse kinematics (knee bending backwards),
//!    which gives the thigh's and the shin's world angles; knees and ankles servo to that pose
//!    (the ankles relative to the feet as they lie), and both hips hold the torso's world angle
//!    (in [`crate::Controller`]);
//! 3. the weight and a spring-damper push of the centre of mass towards the middle of the feet
//!    (`com_stiffness`, `com_damping`) are fed forward as knee and ankle torques by virtual
//!    work, each leg pushing along the line from a point of its sole to its hip so that the
//!    centre of pressure stays on the sole.
//!
//! The capture point `x_com + v / omega` (`omega = sqrt(g / h)`) tells when standing cannot hold
//! a push: outside the feet by more than the state's `step_margin`, the controller steps (see
//! [`crate::Controller`]).

use glam::DVec2;

use crate::character::{Character, LinkShape, Side};
use crate::gait::DoubleSupport;
use crate::signals::Observation;

/// Gravity the law assumes, for the weight and the capture point (m/s^2).
const GRAVITY: f64 = 9.81;

/// One leg's chain hip - knee - ankle, in model-pose terms.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Leg {
    hip: usize,
    knee: usize,
    ankle: usize,
    thigh: usize,
    shin: usize,
    foot: usize,
    /// Hip to knee in the model pose (m).
    thigh_vector: DVec2,
    /// Knee to ankle in the model pose (m).
    shin_vector: DVec2,
    /// Hip anchor relative to the middle of both hip anchors, in the root's frame (m).
    hip_offset: DVec2,
    /// The foot's extent along x from the ankle in the model pose: heel, toe (m).
    sole: (f64, f64),
}

/// Both legs.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Legs {
    legs: [Leg; 2],
    /// Mass the legs carry: everything but the feet (kg).
    carried_mass: f64,
    /// The whole character's mass (kg).
    mass: f64,
}

/// The joint targets of one control step, and what standing found.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct StandPose {
    /// Relative targets (rad) per side: hip, knee, ankle.
    pub(crate) targets: [[f64; 3]; 2],
    /// Torques (N m) per side, hip, knee, ankle, that carry the body's weight in this pose.
    pub(crate) feedforward: [[f64; 3]; 2],
    /// Whether the capture point left the feet by more than the margin.
    pub(crate) must_step: bool,
    /// Horizontal centre of mass minus the middle of the support (m).
    pub(crate) offset: f64,
}

fn shape_x_range(shape: &LinkShape) -> (f64, f64) {
    match shape {
        LinkShape::Box {
            center,
            half_extents,
        } => (center.x - half_extents.x, center.x + half_extents.x),
        LinkShape::Capsule {
            point1,
            point2,
            radius,
        } => (
            point1.x.min(point2.x) - radius,
            point1.x.max(point2.x) + radius,
        ),
        LinkShape::Circle { center, radius } => (center.x - radius, center.x + radius),
        LinkShape::Polygon { points } => points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.x), hi.max(p.x))
            }),
    }
}

/// World angle of a model-pose segment pointing along `v`, measured like link angles (0 when
/// pointing straight down, counter-clockwise positive).
fn down_angle(v: DVec2) -> f64 {
    v.x.atan2(-v.y)
}

fn rotate(angle: f64, v: DVec2) -> DVec2 {
    DVec2::from_angle(angle).rotate(v)
}

impl Legs {
    /// The legs of a character whose hips, knees and ankles form chains; `None` if they do not.
    pub(crate) fn of(character: &Character) -> Option<Legs> {
        let leg = |side: Side| -> Option<Leg> {
            let hip_j = character.hips[side.index()];
            let ankle_j = character.ankles[side.index()];
            let hip = &character.joints[hip_j];
            let ankle = &character.joints[ankle_j];
            let knee_j = character
                .joints
                .iter()
                .position(|j| j.parent == hip.child && j.child == ankle.parent)?;
            let knee = &character.joints[knee_j];
            let other = &character.joints[character.hips[side.other().index()]];
            let foot = &character.links[ankle.child];
            let (lo, hi) = shape_x_range(&foot.shape);
            let (thigh_vector, shin_vector) =
                (knee.anchor - hip.anchor, ankle.anchor - knee.anchor);
            if thigh_vector.length() < 1e-3 || shin_vector.length() < 1e-3 {
                return None;
            }
            Some(Leg {
                hip: hip_j,
                knee: knee_j,
                ankle: ankle_j,
                thigh: hip.child,
                shin: ankle.parent,
                foot: ankle.child,
                thigh_vector,
                shin_vector,
                hip_offset: (hip.anchor - other.anchor) * 0.5,
                sole: (lo - ankle.anchor.x, hi - ankle.anchor.x),
            })
        };
        let legs = [leg(Side::Left)?, leg(Side::Right)?];
        let feet: f64 = legs.iter().map(|l| character.links[l.foot].mass).sum();
        Some(Legs {
            legs,
            carried_mass: character.total_mass() - feet,
            mass: character.total_mass(),
        })
    }

    /// Foot `i`'s extent along x (m), lower end first (a foot upside down has its toe behind).
    fn sole(&self, obs: &Observation, i: usize) -> (f64, f64) {
        let leg = &self.legs[i];
        let c = obs.link_angles[leg.foot].cos();
        let (heel, toe) = (
            obs.ankles[i].x + c * leg.sole.0,
            obs.ankles[i].x + c * leg.sole.1,
        );
        (heel.min(toe), heel.max(toe))
    }

    /// The feet's extent along x, rear end to front end (m).
    fn support(&self, obs: &Observation) -> (f64, f64) {
        let (l, r) = (self.sole(obs, 0), self.sole(obs, 1));
        (l.0.min(r.0), l.1.max(r.1))
    }

    /// The capture point `x_com + v / omega` (m).
    fn capture_point(obs: &Observation) -> f64 {
        let height = (obs.com.y - 0.5 * (obs.ankles[0].y + obs.ankles[1].y)).max(0.1);
        obs.com.x + obs.com_velocity.x / (GRAVITY / height).sqrt()
    }

    /// Whether both the centre of mass and the capture point lie over the feet, `inset` (m)
    /// inside their ends: a stand can start.
    pub(crate) fn can_stand(&self, obs: &Observation, inset: f64) -> bool {
        let (heel, toe) = self.support(obs);
        let inside = |x: f64| x > heel + inset && x < toe - inset;
        inside(obs.com.x) && inside(Self::capture_point(obs))
    }

    /// This step's pose for standing with the root (hips' parent) at `root_target` (rad).
    pub(crate) fn stand(
        &self,
        obs: &Observation,
        root: usize,
        root_target: f64,
        law: &DoubleSupport,
    ) -> StandPose {
        let a = &obs.link_angles;
        let mut hips = [DVec2::ZERO; 2];
        let mut knees = [DVec2::ZERO; 2];
        for (i, leg) in self.legs.iter().enumerate() {
            let ankle = obs.ankles[i];
            knees[i] = ankle - rotate(a[leg.shin], leg.shin_vector);
            hips[i] = knees[i] - rotate(a[leg.thigh], leg.thigh_vector);
        }
        let (heel, toe) = self.support(obs);
        let middle = 0.5 * (heel + toe);
        let offset = obs.com.x - middle;
        let v = obs.com_velocity.x;
        let pelvis = 0.5
            * (hips[0] - rotate(a[root], self.legs[0].hip_offset) + hips[1]
                - rotate(a[root], self.legs[1].hip_offset));
        let capture = Self::capture_point(obs);
        let must_step = capture < heel - law.step_margin || capture > toe + law.step_margin;
        let x = pelvis.x - offset;
        // As high as the more stretched leg allows.
        let mut y = f64::INFINITY;
        for (i, leg) in self.legs.iter().enumerate() {
            let reach = law.leg_extension * (leg.thigh_vector.length() + leg.shin_vector.length());
            let hip_x = x + rotate(root_target, leg.hip_offset).x;
            let dx = (hip_x - obs.ankles[i].x).clamp(-0.95 * reach, 0.95 * reach);
            y = y.min(obs.ankles[i].y + (reach * reach - dx * dx).sqrt());
        }
        // The legs carry the weight and push the centre of mass towards the middle of the feet,
        // F = (F_x, m g) in all. A leg pushes along the line from its centre of pressure on the
        // sole to its hip, so each centre of pressure stays on its sole: first both from the
        // middle of their soles, f_l u_l + f_r u_r = F; if that needs a leg to pull, the other
        // carries all, from the point of its sole nearest to where F's line meets the ground.
        let wanted = DVec2::new(
            -self.mass * (law.com_stiffness * offset + law.com_damping * v),
            self.carried_mass * GRAVITY,
        );
        let soles: [(f64, f64); 2] = std::array::from_fn(|i| self.sole(obs, i));
        let line =
            |i: usize, x: f64| (hips[i] - DVec2::new(x, obs.ankles[i].y)).normalize_or(DVec2::Y);
        let alone = |i: usize| -> [DVec2; 2] {
            let rise = hips[i].y - obs.ankles[i].y;
            let x = (hips[i].x - wanted.x / wanted.y * rise).clamp(soles[i].0, soles[i].1);
            let u = line(i, x);
            let mut f = [DVec2::ZERO; 2];
            f[i] = wanted.y / u.y.max(0.2) * u;
            f
        };
        let u = [
            line(0, 0.5 * (soles[0].0 + soles[0].1)),
            line(1, 0.5 * (soles[1].0 + soles[1].1)),
        ];
        let det = u[0].perp_dot(u[1]);
        let forces = if det.abs() > 0.02 {
            let f = [wanted.perp_dot(u[1]) / det, u[0].perp_dot(wanted) / det];
            if f[0] < 0.0 {
                alone(1)
            } else if f[1] < 0.0 {
                alone(0)
            } else {
                [f[0] * u[0], f[1] * u[1]]
            }
        } else {
            // Legs (nearly) parallel: shared by distance along x.
            let span = obs.ankles[1].x - obs.ankles[0].x;
            let right = if span.abs() < 0.02 {
                0.5
            } else {
                ((obs.com.x - obs.ankles[0].x) / span).clamp(0.0, 1.0)
            };
            [(1.0 - right) * wanted, right * wanted]
        };
        let mut feedforward = [[0.0; 3]; 2];
        for (i, f) in forces.iter().enumerate() {
            // Virtual work: a joint's torque is the force on the hip times the hip's motion per
            // unit of joint angle; the foot is fixed, so the ankle and knee move the hip:
            // tau = F . (-perp(hip - joint)) = F.x (hip - joint).y - F.y (hip - joint).x.
            let torque = |joint: DVec2| {
                let r = hips[i] - joint;
                f.x * r.y - f.y * r.x
            };
            feedforward[i] = [0.0, torque(knees[i]), torque(obs.ankles[i])];
        }
        let mut targets = [[0.0; 3]; 2];
        for (i, leg) in self.legs.iter().enumerate() {
            let hip = DVec2::new(x, y) + rotate(root_target, leg.hip_offset);
            let (thigh, shin) = leg.reach(hip, obs.ankles[i]);
            targets[i] = [thigh - root_target, shin - thigh, a[leg.foot] - shin];
        }
        StandPose {
            targets,
            feedforward,
            must_step,
            offset,
        }
    }
}

impl Legs {
    /// The pose's target (rad) and feedforward torque (N m) for joint `j`, if it is a leg
    /// joint.
    pub(crate) fn target(&self, pose: &StandPose, j: usize) -> Option<(f64, f64)> {
        self.legs.iter().enumerate().find_map(|(i, leg)| {
            [leg.hip, leg.knee, leg.ankle]
                .iter()
                .position(|&k| k == j)
                .map(|k| (pose.targets[i][k], pose.feedforward[i][k]))
        })
    }
}

impl Leg {
    /// World angles of thigh and shin (rad) that put the ankle at `ankle` with the hip at `hip`,
    /// the knee bending backwards; a target out of reach gets the stretched leg pointing at it.
    fn reach(&self, hip: DVec2, ankle: DVec2) -> (f64, f64) {
        let l1 = self.thigh_vector.length();
        let l2 = self.shin_vector.length();
        let to_ankle = ankle - hip;
        let d = to_ankle
            .length()
            .clamp((l1 - l2).abs() + 1e-6, l1 + l2 - 1e-9);
        // Interior angles at the hip (between thigh and hip-ankle line) and at the knee.
        let at_hip = ((l1 * l1 + d * d - l2 * l2) / (2.0 * l1 * d))
            .clamp(-1.0, 1.0)
            .acos();
        let at_knee = ((l1 * l1 + l2 * l2 - d * d) / (2.0 * l1 * l2))
            .clamp(-1.0, 1.0)
            .acos();
        let line = down_angle(to_ankle);
        let thigh_segment = line + at_hip;
        let shin_segment = thigh_segment - (std::f64::consts::PI - at_knee);
        (
            thigh_segment - down_angle(self.thigh_vector),
            shin_segment - down_angle(self.shin_vector),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leg() -> Leg {
        Leg {
            hip: 0,
            knee: 1,
            ankle: 2,
            thigh: 1,
            shin: 2,
            foot: 3,
            thigh_vector: DVec2::new(0.0, -0.45),
            shin_vector: DVec2::new(0.0, -0.45),
            hip_offset: DVec2::ZERO,
            sole: (-0.04, 0.12),
        }
    }

    fn ankle_of(leg: &Leg, hip: DVec2, thigh: f64, shin: f64) -> DVec2 {
        hip + rotate(thigh, leg.thigh_vector) + rotate(shin, leg.shin_vector)
    }

    #[test]
    fn inverse_kinematics_puts_the_ankle_where_asked_with_the_knee_behind() {
        let l = leg();
        let hip = DVec2::new(0.1, 0.85);
        for ankle in [
            DVec2::new(0.0, 0.0),
            DVec2::new(0.3, 0.1),
            DVec2::new(-0.25, 0.05),
        ] {
            let (thigh, shin) = l.reach(hip, ankle);
            assert!((ankle_of(&l, hip, thigh, shin) - ankle).length() < 1e-9);
            assert!(shin - thigh < 0.0, "the knee flexes (negative)");
        }
    }

    #[test]
    fn a_target_out_of_reach_stretches_the_leg_towards_it() {
        let l = leg();
        let (thigh, shin) = l.reach(DVec2::new(0.0, 2.0), DVec2::ZERO);
        assert!(thigh.abs() < 1e-3 && shin.abs() < 1e-3);
    }
}
