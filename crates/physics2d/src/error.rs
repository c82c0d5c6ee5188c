//! Errors returned at the API boundary.

use thiserror::Error;

/// Why a call into the engine was refused. The world is unchanged when an error is returned.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PhysicsError {
    /// The id names a body, shape or joint that does not exist (destroyed, or from another world).
    #[error("invalid {kind} id: it was destroyed or never existed")]
    InvalidId {
        /// What kind of id: "body", "shape" or "joint".
        kind: &'static str,
    },
    /// A number that must be finite was NaN or infinite.
    #[error("{what} must be finite, got {value}")]
    NonFinite {
        /// The parameter that was rejected.
        what: &'static str,
        /// The rejected value (one non-finite component).
        value: f64,
    },
    /// A parameter was finite but outside its valid range.
    #[error("{what} is out of range: {reason}")]
    OutOfRange {
        /// The parameter that was rejected.
        what: &'static str,
        /// What the valid range is.
        reason: String,
    },
    /// A shape whose geometry cannot be simulated (zero radius, collinear points, ...).
    #[error("degenerate shape: {0}")]
    DegenerateShape(String),
    /// The operation does not apply to this object (e.g. a servo on a drag joint).
    #[error("{0}")]
    WrongKind(&'static str),
}

pub(crate) fn check_finite(what: &'static str, value: f64) -> Result<(), PhysicsError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(PhysicsError::NonFinite { what, value })
    }
}

pub(crate) fn check_vec(what: &'static str, v: glam::DVec2) -> Result<(), PhysicsError> {
    check_finite(what, v.x)?;
    check_finite(what, v.y)
}

pub(crate) fn check_non_negative(what: &'static str, value: f64) -> Result<(), PhysicsError> {
    check_finite(what, value)?;
    if value < 0.0 {
        return Err(PhysicsError::OutOfRange {
            what,
            reason: format!("must be >= 0, got {value}"),
        });
    }
    Ok(())
}
