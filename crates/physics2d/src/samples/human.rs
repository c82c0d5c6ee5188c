//! A 16-link human ragdoll from anthropometric data (Dempster via Winter), as an
//! engine-independent description plus a builder for physics2d.
//!
//! The description is in *model* coordinates: the character stands upright facing +x, feet on
//! y = 0, hips at x = 0. Every link is at angle 0 in that pose, so joint angles are 0 there.
//! Benchmarks against other engines build the same character from the same description, and
//! simbicon's `human16.toml` is the same body (`tests/simbicon/human16.rs` checks they agree).

use glam::DVec2;

use super::scene::{Scene, SceneShape};
use crate::{BodyId, JointId, PhysicsError, World};

/// Total mass of the human (kg).
pub const HUMAN_MASS: f64 = 70.0;
/// Standing height of the human (m).
pub const HUMAN_HEIGHT: f64 = 1.75;

/// The shape of one link, in model coordinates: a scene shape (the human uses capsules, boxes
/// and a circle).
pub type LinkShape = SceneShape;

/// One rigid link.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkSpec {
    /// Name, e.g. "left_thigh".
    pub name: &'static str,
    /// Collision shape (model coordinates).
    pub shape: LinkShape,
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass (m, model coordinates).
    pub center: DVec2,
    /// Rotational inertia about the centre of mass (kg m^2).
    pub inertia: f64,
}

/// One revolute joint.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSpec {
    /// Name, e.g. "left_knee".
    pub name: &'static str,
    /// Index of the parent link.
    pub parent: usize,
    /// Index of the child link.
    pub child: usize,
    /// Pivot (m, model coordinates).
    pub anchor: DVec2,
    /// Lower and upper joint angle (rad), child relative to parent, 0 in the model pose.
    pub limits: (f64, f64),
    /// Servo stiffness kp (N m/rad).
    pub stiffness: f64,
    /// Servo damping kd (N m s/rad).
    pub damping: f64,
    /// Servo torque limit (N m).
    pub max_torque: f64,
}

/// An articulated character description.
#[derive(Clone, Debug, PartialEq)]
pub struct RagdollSpec {
    /// The links; the first is the root (pelvis).
    pub links: Vec<LinkSpec>,
    /// The joints, each after its parent.
    pub joints: Vec<JointSpec>,
}

fn deg(d: f64) -> f64 {
    d.to_radians()
}

/// The 16-link human: pelvis, abdomen, thorax, head, upper arms, forearms, hands, thighs,
/// shanks, feet (15 joints), 70 kg and 1.75 m, with the typical sagittal joint ranges.
#[must_use]
pub fn human16() -> RagdollSpec {
    let m = HUMAN_MASS;
    let h = HUMAN_HEIGHT;
    let hip_y = 0.530 * h;
    let knee_y = hip_y - 0.245 * h;
    let ankle_y = 0.039 * h;
    let shoulder_y = 0.818 * h;
    let lumbar_y = hip_y + 0.12;
    let thoracic_y = lumbar_y + 0.15;
    let neck_y = 0.5 * (shoulder_y + 0.870 * h);
    let elbow_y = shoulder_y - 0.186 * h;
    let wrist_y = elbow_y - 0.146 * h;
    let hand_end_y = wrist_y - 0.108 * h;
    let foot_len = 0.152 * h;

    let limb =
        |name, top: f64, bottom: f64, mass_frac: f64, com_frac: f64, gyration: f64, radius: f64| {
            let len = top - bottom;
            let mass = mass_frac * m;
            let k = gyration * len;
            LinkSpec {
                name,
                shape: LinkShape::Capsule {
                    a: DVec2::new(0.0, top - radius.min(0.5 * len - 0.01)),
                    b: DVec2::new(0.0, bottom + radius.min(0.5 * len - 0.01)),
                    radius,
                },
                mass,
                center: DVec2::new(0.0, top - com_frac * len),
                inertia: mass * k * k,
            }
        };
    let block = |name, bottom: f64, top: f64, half_width: f64, mass_frac: f64, com_frac: f64| {
        let mass = mass_frac * m;
        let height = top - bottom;
        let half = DVec2::new(half_width, 0.5 * height);
        LinkSpec {
            name,
            shape: LinkShape::Box {
                center: DVec2::new(0.0, 0.5 * (top + bottom)),
                half,
            },
            mass,
            // com_frac measured from the proximal (lower) end.
            center: DVec2::new(0.0, bottom + com_frac * height),
            inertia: mass * (4.0 * half.x * half.x + 4.0 * half.y * half.y) / 12.0,
        }
    };
    let foot = |name| {
        let mass = 0.0145 * m;
        let k = 0.475 * foot_len;
        let heel = -0.25 * foot_len;
        let half = DVec2::new(0.5 * foot_len, 0.5 * ankle_y);
        let center = DVec2::new(heel + half.x, half.y);
        LinkSpec {
            name,
            shape: LinkShape::Box { center, half },
            mass,
            center,
            inertia: mass * k * k,
        }
    };
    let head_radius = 0.5 * (h - 0.870 * h) + 0.02;
    let head_mass = 0.081 * m;
    let links = vec![
        // 0
        block("pelvis", hip_y - 0.04, lumbar_y, 0.12, 0.142, 0.5),
        // 1
        block("abdomen", lumbar_y, thoracic_y, 0.11, 0.139, 0.44),
        // 2
        block("thorax", thoracic_y, shoulder_y + 0.02, 0.13, 0.216, 0.5),
        // 3
        LinkSpec {
            name: "head",
            shape: LinkShape::Circle {
                center: DVec2::new(0.0, h - head_radius),
                radius: head_radius,
            },
            mass: head_mass,
            center: DVec2::new(0.0, h - head_radius),
            inertia: head_mass * (0.495 * (h - neck_y)).powi(2),
        },
        // 4..9: arms
        limb(
            "left_upper_arm",
            shoulder_y,
            elbow_y,
            0.028,
            0.436,
            0.322,
            0.045,
        ),
        limb("left_forearm", elbow_y, wrist_y, 0.016, 0.430, 0.303, 0.038),
        limb("left_hand", wrist_y, hand_end_y, 0.006, 0.506, 0.297, 0.03),
        limb(
            "right_upper_arm",
            shoulder_y,
            elbow_y,
            0.028,
            0.436,
            0.322,
            0.045,
        ),
        limb(
            "right_forearm",
            elbow_y,
            wrist_y,
            0.016,
            0.430,
            0.303,
            0.038,
        ),
        limb("right_hand", wrist_y, hand_end_y, 0.006, 0.506, 0.297, 0.03),
        // 10..15: legs
        limb("left_thigh", hip_y, knee_y, 0.100, 0.433, 0.323, 0.065),
        limb("left_shank", knee_y, ankle_y, 0.0465, 0.433, 0.302, 0.05),
        foot("left_foot"),
        limb("right_thigh", hip_y, knee_y, 0.100, 0.433, 0.323, 0.065),
        limb("right_shank", knee_y, ankle_y, 0.0465, 0.433, 0.302, 0.05),
        foot("right_foot"),
    ];
    let joint = |name, parent, child, y: f64, lo: f64, hi: f64, kp: f64, kd: f64| JointSpec {
        name,
        parent,
        child,
        anchor: DVec2::new(0.0, y),
        limits: (deg(lo), deg(hi)),
        stiffness: kp,
        damping: kd,
        max_torque: 400.0,
    };
    // Flexion is positive for hips, shoulders, elbows and ankles (counter-clockwise for a
    // character facing +x), negative for knees and for the trunk and neck bending forward.
    let joints = vec![
        joint("lumbar", 0, 1, lumbar_y, -30.0, 20.0, 600.0, 60.0),
        joint("thoracic", 1, 2, thoracic_y, -30.0, 20.0, 600.0, 60.0),
        joint("neck", 2, 3, neck_y, -50.0, 40.0, 60.0, 6.0),
        joint("left_shoulder", 2, 4, shoulder_y, -60.0, 180.0, 60.0, 6.0),
        joint("left_elbow", 4, 5, elbow_y, 0.0, 145.0, 30.0, 3.0),
        joint("left_wrist", 5, 6, wrist_y, -70.0, 70.0, 10.0, 1.0),
        joint("right_shoulder", 2, 7, shoulder_y, -60.0, 180.0, 60.0, 6.0),
        joint("right_elbow", 7, 8, elbow_y, 0.0, 145.0, 30.0, 3.0),
        joint("right_wrist", 8, 9, wrist_y, -70.0, 70.0, 10.0, 1.0),
        joint("left_hip", 0, 10, hip_y, -20.0, 120.0, 600.0, 60.0),
        joint("left_knee", 10, 11, knee_y, -140.0, 0.0, 600.0, 60.0),
        joint("left_ankle", 11, 12, ankle_y, -45.0, 20.0, 300.0, 30.0),
        joint("right_hip", 0, 13, hip_y, -20.0, 120.0, 600.0, 60.0),
        joint("right_knee", 13, 14, knee_y, -140.0, 0.0, 600.0, 60.0),
        joint("right_ankle", 14, 15, ankle_y, -45.0, 20.0, 300.0, 30.0),
    ];
    RagdollSpec { links, joints }
}

/// A ragdoll in a world: one body per link and one joint per spec joint, in spec order.
#[derive(Clone, Debug, PartialEq)]
pub struct Ragdoll {
    /// Bodies, in the order of [`RagdollSpec::links`].
    pub bodies: Vec<BodyId>,
    /// Joints, in the order of [`RagdollSpec::joints`].
    pub joints: Vec<JointId>,
}

/// How to place a ragdoll.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RagdollOptions {
    /// Where the model origin (between the feet, on the ground) goes (m).
    pub position: DVec2,
    /// Velocity given to every link (m/s).
    pub velocity: DVec2,
    /// Filter group: negative keeps the ragdoll's own links apart; give each ragdoll its own.
    pub group: i32,
    /// Hold the model pose with the spec's servos.
    pub servos: bool,
    /// Enforce the joint limits.
    pub limits: bool,
    /// Friction of every link (dimensionless).
    pub friction: f64,
}

impl Default for RagdollOptions {
    fn default() -> Self {
        RagdollOptions {
            position: DVec2::ZERO,
            velocity: DVec2::ZERO,
            group: -1,
            servos: true,
            limits: true,
            friction: 0.8,
        }
    }
}

/// Builds `spec` in `world`.
pub fn spawn_ragdoll(
    world: &mut World,
    spec: &RagdollSpec,
    options: &RagdollOptions,
) -> Result<Ragdoll, PhysicsError> {
    let mut scene = Scene::default();
    let parts = scene.ragdoll(spec, options);
    Ok(parts.resolve(&scene.build(world)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn human16_has_the_anthropometric_totals() {
        let spec = human16();
        assert_eq!(spec.links.len(), 16);
        assert_eq!(spec.joints.len(), 15);
        let total: f64 = spec.links.iter().map(|l| l.mass).sum();
        assert!((total - HUMAN_MASS).abs() < 1e-9, "{total}");
        for (i, j) in spec.joints.iter().enumerate() {
            assert!(j.parent < j.child, "joint {i} comes after its parent");
            assert!(
                j.limits.0 <= 0.0 && 0.0 <= j.limits.1,
                "{} allows the model pose",
                j.name
            );
        }
    }
}
