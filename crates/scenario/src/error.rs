//! Why a scenario could not be loaded, run or written out.

use datafile::LoadError;
use physics2d::PhysicsError;

/// Any error of the runner: a bad file, the engine refusing a call, or a run's output (a frame,
/// a file) that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A scenario, character or gait file was malformed.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// The physics engine rejected a call.
    #[error(transparent)]
    Physics(#[from] PhysicsError),
    /// An observer of a run could not write what it makes, and stopped the run.
    #[error("{0}")]
    Output(String),
}

impl From<simbicon::Error> for Error {
    fn from(e: simbicon::Error) -> Error {
        match e {
            simbicon::Error::Load(l) => Error::Load(l),
            simbicon::Error::Physics(p) => Error::Physics(p),
            simbicon::Error::Argument(a) => Error::Output(a),
        }
    }
}
