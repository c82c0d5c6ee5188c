//! The engine's fixed tolerances and broad-phase margins (as Box2D's `core.h` and
//! `constants.h`): lengths in metres, times in seconds.

/// Tolerance for collision and constraint position errors (m), as Box2D.
pub(crate) const LINEAR_SLOP: f64 = 0.005;

/// Contact points are kept while the gap is below this (m): speculative contacts.
pub(crate) const SPECULATIVE_DISTANCE: f64 = 4.0 * LINEAR_SLOP;

/// How far the broad phase's box of a moving shape reaches beyond its tight box (m), as
/// Box2D's `B2_AABB_MARGIN`: pairs are searched again only when a shape leaves its enlarged
/// box.
pub(crate) const AABB_MARGIN: f64 = 0.1;

/// How far ahead (s) a moving shape's enlarged box reaches along the way it moved in the last
/// step, beyond [`AABB_MARGIN`] (Box2D v2's predictive enlargement, `b2_aabbMultiplier`, which
/// is four 60 Hz steps of travel, as a time). A shape moving at a steady speed leaves its box
/// less often; a settled one gets the margin alone.
pub(crate) const AABB_PREDICTION: f64 = 0.05;

/// The most the prediction adds on a side (m): a shape moved far in one step (set to a new
/// place) gets a box of ordinary size.
pub(crate) const AABB_PREDICTION_LIMIT: f64 = 4.0 * AABB_MARGIN;
