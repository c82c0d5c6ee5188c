//! What the controller reads and writes, in world terms and free of any physics engine: the
//! [`Observation`] of a character, one [`JointCommand`] per joint, how commands are carried out
//! ([`ControlMode`]) and the balance [`Feedback`] it reports.

use glam::DVec2;

use crate::character::Character;

/// How commands are carried out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ControlMode {
    /// Targets and gains for the engine's implicit PD servo: stable at large time steps.
    #[default]
    Servo,
    /// Explicit PD torques, as in the paper: needs small time steps (about 0.5 ms).
    Torque,
}

/// What the controller needs to know of the character, in world terms. Indices follow the
/// character's `links` and `joints`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Observation {
    /// World angle of every link (rad).
    pub link_angles: Vec<f64>,
    /// World angular velocity of every link (rad/s).
    pub link_rates: Vec<f64>,
    /// Angle of every joint: child minus parent (rad).
    pub joint_angles: Vec<f64>,
    /// Rate of every joint (rad/s).
    pub joint_rates: Vec<f64>,
    /// Whole-body centre of mass (m).
    pub com: DVec2,
    /// Whole-body centre-of-mass velocity (m/s).
    pub com_velocity: DVec2,
    /// World position of each ankle joint, left then right (m).
    pub ankles: [DVec2; 2],
    /// Whether each foot touches the ground, left then right.
    pub foot_contact: [bool; 2],
    /// Torque each joint applied to its child during the last step (N m): servo plus explicit.
    pub joint_torques: Vec<f64>,
}

impl Observation {
    /// An observation sized for a character, all zero.
    #[must_use]
    pub fn for_character(c: &Character) -> Observation {
        Observation {
            link_angles: vec![0.0; c.links.len()],
            link_rates: vec![0.0; c.links.len()],
            joint_angles: vec![0.0; c.joints.len()],
            joint_rates: vec![0.0; c.joints.len()],
            joint_torques: vec![0.0; c.joints.len()],
            ..Observation::default()
        }
    }
}

/// A servo setting for one joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoCommand {
    /// Target joint angle (rad).
    pub target: f64,
    /// Target joint rate (rad/s).
    pub rate: f64,
    /// kp (N m/rad).
    pub stiffness: f64,
    /// kd (N m s/rad).
    pub damping: f64,
    /// Torque limit of the servo (N m).
    pub max_torque: f64,
    /// Explicit torque applied beside the servo (N m), e.g. the stance hip's compensation of the
    /// other joints' torques on the torso.
    pub feedforward: f64,
}

/// What one joint should do this step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointCommand {
    /// Apply this torque (N m): `+` on the child, `-` on the parent.
    Torque(f64),
    /// Let the engine's implicit servo track this.
    Servo(ServoCommand),
}

/// The balance feedback of the last step, for display and metrics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Feedback {
    /// Horizontal centre of mass minus stance ankle (m).
    pub distance: f64,
    /// Horizontal centre-of-mass velocity (m/s).
    pub velocity: f64,
    /// `c_d d + c_v v` added to the swing hip target (rad).
    pub swing_hip_correction: f64,
    /// The swing hip's world target after feedback and clamping (rad).
    pub swing_hip_target: f64,
}
