//! A gait bound to a character: each state's rule per joint (a relative target, the swing
//! hip's world target, or the stance hip carrying the torso), and the helper gaits a gait names
//! (its `approach`, its slow gait), loaded and checked.

use std::path::Path;

use crate::character::{Character, Gains, Side};
use crate::gait::{DoubleSupport, Gait};
use crate::stand::Legs;
use datafile::LoadError;

/// How a joint is driven in a given state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Rule {
    Relative {
        target: f64,
        gains: Gains,
        ankle_feedback: bool,
    },
    SwingHip {
        base: f64,
        gains: Gains,
    },
    StanceHip {
        gains: Gains,
    },
}

/// A gait bound to a character: the gait as given (what [`crate::Controller::gait`] returns), as
/// scaled to the character's size ([`Gait::scaled`]: what runs), and its states' rules.
#[derive(Clone, Debug)]
pub(crate) struct Bound {
    pub(crate) source: Gait,
    pub(crate) scaled: Gait,
    pub(crate) states: Vec<BoundState>,
}

impl Bound {
    pub(crate) fn new(character: &Character, gait: Gait) -> Result<Bound, LoadError> {
        let scaled = gait.scaled(character.body_scale, character.strength);
        let states = bind(character, &scaled)?;
        Ok(Bound {
            source: gait,
            scaled,
            states,
        })
    }
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct BoundState {
    pub(crate) rules: Vec<Rule>,
    pub(crate) torso_target: f64,
    pub(crate) torso_gains: Gains,
    pub(crate) stance: Side,
    pub(crate) double_support: Option<DoubleSupport>,
}

/// Key under which a gait names a joint's target: `swing_hip`, `stance_knee`, `lumbar`, ...
fn target_key(role: &str, side: Option<Side>, stance: Side) -> String {
    match side {
        Some(s) if s == stance => format!("stance_{role}"),
        Some(_) => format!("swing_{role}"),
        None => role.to_string(),
    }
}

impl Rule {
    pub(crate) fn gains(&self) -> Gains {
        match *self {
            Rule::Relative { gains, .. }
            | Rule::SwingHip { gains, .. }
            | Rule::StanceHip { gains } => gains,
        }
    }
}

/// The swing hip's base world target (rad) of a bound state, if it has a swing hip rule.
pub(crate) fn swing_hip_base(state: &BoundState) -> Option<f64> {
    state.rules.iter().find_map(|r| match r {
        Rule::SwingHip { base, .. } => Some(*base),
        _ => None,
    })
}

/// The bound `approach` gait of a gait that names one; it must take a speed.
pub(crate) fn load_approach(
    character: &Character,
    gait: &Gait,
) -> Result<Option<Bound>, LoadError> {
    load_speed_gait(
        character,
        gait,
        gait.approach.as_ref(),
        "approach",
        "step to a stop",
    )
}

/// The bound slow gait of a gait that names one ([`crate::SlowGait`]); it must take a speed.
pub(crate) fn load_slow(character: &Character, gait: &Gait) -> Result<Option<Bound>, LoadError> {
    let name = gait.slow.as_ref().map(|s| &s.gait);
    load_speed_gait(character, gait, name, "slow_gait", "take slow commands")
}

/// The bound speed-taking gait `name` that `gait`'s key `key` names, to do `what`.
fn load_speed_gait(
    character: &Character,
    gait: &Gait,
    name: Option<&String>,
    key: &str,
    what: &str,
) -> Result<Option<Bound>, LoadError> {
    let Some(name) = name else {
        return Ok(None);
    };
    let base = if gait.source.starts_with("builtin:") {
        Path::new(".")
    } else {
        Path::new(&gait.source).parent().unwrap_or(Path::new("."))
    };
    let helper = Gait::load(name, &character.name, base)?;
    if !helper.takes_speed || helper.slow.is_some() {
        return Err(LoadError::new(
            &gait.source,
            key,
            format!("gait {name:?} takes no speed or has a slow gait, so it cannot {what}"),
        ));
    }
    Bound::new(character, helper).map(Some)
}

fn bind(character: &Character, gait: &Gait) -> Result<Vec<BoundState>, LoadError> {
    let mut out = Vec::with_capacity(gait.states.len());
    for (i, st) in gait.states.iter().enumerate() {
        let mut used = vec!["torso".to_string()];
        let mut rules = Vec::with_capacity(character.joints.len());
        for j in &character.joints {
            let key = target_key(&j.role, j.side, st.stance);
            let mut gains = j.gains;
            if let Some(o) = st.gains.get(&key) {
                gains.stiffness = o.kp;
                gains.damping = o.kd;
            }
            let rule = if j.role == "hip" && j.side == Some(st.stance) {
                Rule::StanceHip { gains }
            } else if j.role == "hip" && j.side.is_some() {
                Rule::SwingHip {
                    base: st.targets.get(&key).copied().unwrap_or(0.0),
                    gains,
                }
            } else {
                Rule::Relative {
                    target: st.targets.get(&key).copied().unwrap_or(0.0),
                    gains,
                    ankle_feedback: j.role == "ankle" && j.side == Some(st.stance),
                }
            };
            used.push(key);
            rules.push(rule);
        }
        for (table, keys) in [
            ("targets", st.targets.keys().collect::<Vec<_>>()),
            ("gains", st.gains.keys().collect()),
        ] {
            if let Some(k) = keys.into_iter().find(|k| !used.contains(*k)) {
                return Err(LoadError::new(
                    &gait.source,
                    format!("states[{i}].{table}.{k}"),
                    format!(
                        "character {:?} has no joint for the key {k:?}",
                        character.name
                    ),
                ));
            }
        }
        let stance_hip = &character.joints[character.hips[st.stance.index()]];
        let mut torso_gains = stance_hip.gains;
        if let Some(o) = st.gains.get("torso") {
            torso_gains.stiffness = o.kp;
            torso_gains.damping = o.kd;
        }
        if st.double_support.is_some() && Legs::of(character).is_none() {
            return Err(LoadError::new(
                &gait.source,
                format!("states[{i}].double_support"),
                format!(
                    "character {:?} has no hip-knee-ankle legs to stand on",
                    character.name
                ),
            ));
        }
        out.push(BoundState {
            rules,
            torso_target: st.targets.get("torso").copied().unwrap_or(0.0),
            torso_gains,
            stance: st.stance,
            double_support: st.double_support,
        });
    }
    Ok(out)
}
