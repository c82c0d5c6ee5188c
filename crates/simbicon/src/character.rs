//! Characters as data: links, joints, feet, gains, read from TOML and checked.
//!
//! Everything is given in the *model pose*: the character stands upright facing +x with its
//! feet on y = 0; every link is at angle 0 there, so every joint angle is 0 in that pose.
//! Joint angles are the child's world angle minus the parent's (rad, counter-clockwise).

use std::collections::HashMap;
use std::path::Path;

use glam::DVec2;
use serde::Deserialize;

use datafile::{Checker, LoadError, MAX_FILE_BYTES, parse_toml, read_text};

/// Left or right.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// The left limb.
    Left,
    /// The right limb.
    Right,
}

impl Side {
    /// The other side.
    #[must_use]
    pub fn other(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// 0 for left, 1 for right.
    #[must_use]
    pub fn index(self) -> usize {
        match self {
            Side::Left => 0,
            Side::Right => 1,
        }
    }
}

/// A link's collision shape, in model-pose coordinates (m).
#[derive(Clone, Debug, PartialEq)]
pub enum LinkShape {
    /// An axis-aligned box: centre and half-extents (m).
    Box {
        /// Centre (m).
        center: DVec2,
        /// Half-widths (m).
        half_extents: DVec2,
    },
    /// A capsule between two cap centres (m) with a radius (m).
    Capsule {
        /// First cap centre (m).
        point1: DVec2,
        /// Second cap centre (m).
        point2: DVec2,
        /// Radius (m).
        radius: f64,
    },
    /// A circle: centre and radius (m).
    Circle {
        /// Centre (m).
        center: DVec2,
        /// Radius (m).
        radius: f64,
    },
    /// A convex polygon (m), 3 to 8 points in order.
    Polygon {
        /// The points (m).
        points: Vec<DVec2>,
    },
}

/// PD gains and torque limit of a joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// Proportional gain kp (N m/rad).
    pub stiffness: f64,
    /// Derivative gain kd (N m s/rad).
    pub damping: f64,
    /// Torque limit (N m).
    pub max_torque: f64,
}

/// One rigid link.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// Unique name.
    pub name: String,
    /// Index of the parent link; `None` for the root.
    pub parent: Option<usize>,
    /// Mass (kg).
    pub mass: f64,
    /// Rotational inertia about the centre of mass (kg m^2).
    pub inertia: f64,
    /// Centre of mass in the model pose (m).
    pub center: DVec2,
    /// Collision shape in the model pose.
    pub shape: LinkShape,
    /// Friction coefficient of the link's shape (dimensionless).
    pub friction: f64,
}

/// The joint between a link and its parent.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Name of the joint (the child link's name unless given).
    pub name: String,
    /// Parent link index.
    pub parent: usize,
    /// Child link index.
    pub child: usize,
    /// Pivot in the model pose (m).
    pub anchor: DVec2,
    /// What the joint is for the controller: "hip", "knee", "ankle", "shoulder", ...
    pub role: String,
    /// Which side, for limbs.
    pub side: Option<Side>,
    /// Lower and upper joint angle (rad); `None` for a free joint.
    pub limits: Option<(f64, f64)>,
    /// Default PD gains.
    pub gains: Gains,
}

/// A checked character description.
#[derive(Clone, Debug, PartialEq)]
pub struct Character {
    /// Name.
    pub name: String,
    /// Links; `links[root]` has no parent.
    pub links: Vec<Link>,
    /// One joint per non-root link.
    pub joints: Vec<Joint>,
    /// The root link: its world angle is the "torso" the controller keeps upright.
    pub root: usize,
    /// The link pushed by default.
    pub push_link: usize,
    /// Foot links, left then right.
    pub feet: [usize; 2],
    /// Hip joints, left then right (children of the root).
    pub hips: [usize; 2],
    /// Ankle joints, left then right.
    pub ankles: [usize; 2],
    /// How many times larger in every length than the described body this one is
    /// ([`Character::scaled_body`]; 1 as read from a file). The controller scales the times,
    /// speeds and feedback gains of the gaits it runs by it, so one gait drives every size.
    pub body_scale: f64,
    /// How many times the described body's joint torques this one needs (1 as read from a
    /// file): `s^4` for [`Character::scaled_body`], the total mass ratio for
    /// [`Character::scaled`]. The joints' default gains already include it; the controller
    /// scales the gaits' gain overrides by it.
    pub strength: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCharacter {
    name: String,
    root: String,
    push_link: String,
    feet: Vec<String>,
    links: Vec<RawLink>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLink {
    name: String,
    #[serde(default)]
    parent: Option<String>,
    mass: f64,
    #[serde(default)]
    inertia: Option<f64>,
    center: [f64; 2],
    shape: RawShape,
    #[serde(default)]
    friction: Option<f64>,
    #[serde(default)]
    joint: Option<RawJoint>,
}

#[derive(Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
enum RawShape {
    Box {
        center: [f64; 2],
        half_extents: [f64; 2],
    },
    Capsule {
        point1: [f64; 2],
        point2: [f64; 2],
        radius: f64,
    },
    Circle {
        center: [f64; 2],
        radius: f64,
    },
    Polygon {
        points: Vec<[f64; 2]>,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJoint {
    #[serde(default)]
    name: Option<String>,
    anchor: [f64; 2],
    role: String,
    #[serde(default)]
    side: Option<Side>,
    #[serde(default)]
    limits: Option<[f64; 2]>,
    kp: f64,
    kd: f64,
    max_torque: f64,
}

/// Coordinates beyond this are surely a mistake (m).
const MAX_COORDINATE: f64 = 100.0;

const BUILTIN: &[(&str, &str)] = &[
    ("biped7", include_str!("../data/characters/biped7.toml")),
    ("human16", include_str!("../data/characters/human16.toml")),
];

impl Character {
    /// The names of the built-in characters.
    #[must_use]
    pub fn builtin_names() -> Vec<&'static str> {
        BUILTIN.iter().map(|(n, _)| *n).collect()
    }

    /// A built-in character by name (`biped7`, `human16`).
    pub fn builtin(name: &str) -> Result<Character, LoadError> {
        let (_, text) = BUILTIN.iter().find(|(n, _)| *n == name).ok_or_else(|| {
            LoadError::new(
                &format!("builtin:{name}"),
                "(file)",
                format!(
                    "no built-in character named {name:?}; built-ins: {:?}",
                    Character::builtin_names()
                ),
            )
        })?;
        Character::from_toml(&format!("builtin:{name}"), text)
    }

    /// A built-in name, or else a file path (relative paths against `base`).
    pub fn load(name_or_path: &str, base: &Path) -> Result<Character, LoadError> {
        if BUILTIN.iter().any(|(n, _)| *n == name_or_path) {
            return Character::builtin(name_or_path);
        }
        Character::from_file(&base.join(name_or_path))
    }

    /// Reads a character file.
    pub fn from_file(path: &Path) -> Result<Character, LoadError> {
        let text = read_text(path, MAX_FILE_BYTES)?;
        Character::from_toml(&path.display().to_string(), &text)
    }

    /// Parses and checks a character from TOML text; `file` names it in errors.
    pub fn from_toml(file: &str, text: &str) -> Result<Character, LoadError> {
        let raw: RawCharacter = parse_toml(file, text)?;
        build(file, raw)
    }

    /// Index of the link with this name.
    #[must_use]
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Index of the joint with this name.
    #[must_use]
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Total mass (kg).
    #[must_use]
    pub fn total_mass(&self) -> f64 {
        self.links.iter().map(|l| l.mass).sum()
    }

    /// A copy with legs `leg_scale` times as long (heights below the hips scale, everything
    /// above moves up with them; leg masses scale with length and inertias with its cube) and
    /// the root link `torso_mass_scale` times as heavy; the joints' default gains and torque
    /// limits scale with the total mass ([`Character::strength`]). Both factors must be in
    /// 0.5..=2.
    pub fn scaled(&self, leg_scale: f64, torso_mass_scale: f64) -> Result<Character, LoadError> {
        let file = format!("{} (scaled)", self.name);
        check_scale(&file, "leg_scale", leg_scale)?;
        check_scale(&file, "torso_mass_scale", torso_mass_scale)?;
        let hip_y = self.joints[self.hips[0]].anchor.y;
        let is_leg = |mut i: usize| loop {
            if let Some(j) = self.joints.iter().find(|j| j.child == i) {
                if self.hips.iter().any(|&h| self.joints[h].child == i) {
                    return true;
                }
                i = j.parent;
            } else {
                return false;
            }
        };
        let map = |p: DVec2, leg: bool| {
            if leg {
                DVec2::new(p.x, p.y * leg_scale)
            } else {
                p + DVec2::new(0.0, hip_y * (leg_scale - 1.0))
            }
        };
        let mut out = self.clone();
        for (i, link) in out.links.iter_mut().enumerate() {
            let leg = is_leg(i);
            link.center = map(link.center, leg);
            link.shape = match &link.shape {
                LinkShape::Box {
                    center,
                    half_extents,
                } => LinkShape::Box {
                    center: map(*center, leg),
                    half_extents: if leg {
                        DVec2::new(half_extents.x, half_extents.y * leg_scale)
                    } else {
                        *half_extents
                    },
                },
                LinkShape::Capsule {
                    point1,
                    point2,
                    radius,
                } => LinkShape::Capsule {
                    point1: map(*point1, leg),
                    point2: map(*point2, leg),
                    radius: *radius,
                },
                LinkShape::Circle { center, radius } => LinkShape::Circle {
                    center: map(*center, leg),
                    radius: *radius,
                },
                LinkShape::Polygon { points } => LinkShape::Polygon {
                    points: points.iter().map(|p| map(*p, leg)).collect(),
                },
            };
            if leg {
                link.mass *= leg_scale;
                link.inertia *= leg_scale.powi(3);
            }
            if i == out.root {
                link.mass *= torso_mass_scale;
                link.inertia *= torso_mass_scale;
            }
        }
        // Both maps agree at the hips, so a hip's anchor may take either.
        for j in &mut out.joints {
            j.anchor = map(j.anchor, is_leg(j.child));
        }
        // The joints carry the body's weight: their gains and limits go with its mass.
        let ratio = out.total_mass() / self.total_mass();
        for j in &mut out.joints {
            j.gains.stiffness *= ratio;
            j.gains.damping *= ratio;
            j.gains.max_torque *= ratio;
        }
        out.strength *= ratio;
        Ok(out)
    }
}

/// Checks a reshaping factor: finite and in 0.5..=2.
fn check_scale(file: &str, key: &str, v: f64) -> Result<(), LoadError> {
    if v.is_finite() && (0.5..=2.0).contains(&v) {
        Ok(())
    } else {
        Err(LoadError::new(
            file,
            key,
            format!("must be between 0.5 and 2, got {v}"),
        ))
    }
}

impl LinkShape {
    /// The shape with every length `s` times as long.
    fn scaled(&self, s: f64) -> LinkShape {
        match self {
            LinkShape::Box {
                center,
                half_extents,
            } => LinkShape::Box {
                center: *center * s,
                half_extents: *half_extents * s,
            },
            LinkShape::Capsule {
                point1,
                point2,
                radius,
            } => LinkShape::Capsule {
                point1: *point1 * s,
                point2: *point2 * s,
                radius: radius * s,
            },
            LinkShape::Circle { center, radius } => LinkShape::Circle {
                center: *center * s,
                radius: radius * s,
            },
            LinkShape::Polygon { points } => LinkShape::Polygon {
                points: points.iter().map(|p| *p * s).collect(),
            },
        }
    }
}

impl Character {
    /// This character reshaped: [`Character::scaled`] by `leg_scale` and `torso_mass_scale`,
    /// then [`Character::scaled_body`] by `body_scale` (each 0.5..=2; 1 leaves that alone, so
    /// `(1, 1, 1)` is the character itself).
    pub fn reshaped(
        &self,
        leg_scale: f64,
        torso_mass_scale: f64,
        body_scale: f64,
    ) -> Result<Character, LoadError> {
        let proportioned = if leg_scale == 1.0 && torso_mass_scale == 1.0 {
            self.clone()
        } else {
            self.scaled(leg_scale, torso_mass_scale)?
        };
        if body_scale == 1.0 {
            Ok(proportioned)
        } else {
            proportioned.scaled_body(body_scale)
        }
    }

    /// A copy `s` times as large (0.5..=2) and dynamically similar to this one: every length
    /// times `s`, masses times `s^3`, inertias times `s^5`, and the joints' default gains and
    /// torque limits as a body of that size needs them to move alike under the same gravity
    /// (torques `m g L` times `s^4`; time runs `sqrt(s)` times as slow, so kp times `s^4`, kd
    /// times `s^4.5`). Joint limits and friction stay. The controller scales gaits to match
    /// (`Gait::scaled`), by the returned character's [`Character::body_scale`].
    pub fn scaled_body(&self, s: f64) -> Result<Character, LoadError> {
        check_scale(&format!("{} (scaled)", self.name), "body_scale", s)?;
        let mut out = self.clone();
        for link in &mut out.links {
            link.center *= s;
            link.shape = link.shape.scaled(s);
            link.mass *= s.powi(3);
            link.inertia *= s.powi(5);
        }
        for j in &mut out.joints {
            j.anchor *= s;
            j.gains.stiffness *= s.powi(4);
            j.gains.damping *= s.powi(4) * s.sqrt();
            j.gains.max_torque *= s.powi(4);
        }
        out.body_scale *= s;
        out.strength *= s.powi(4);
        Ok(out)
    }
}

fn build(file: &str, raw: RawCharacter) -> Result<Character, LoadError> {
    let c = Checker { file };
    if raw.name.trim().is_empty() {
        return Err(c.error("name", "must not be empty"));
    }
    if raw.links.is_empty() {
        return Err(c.error("links", "a character needs at least one link"));
    }
    let mut index: HashMap<&str, usize> = HashMap::new();
    for (i, l) in raw.links.iter().enumerate() {
        if index.insert(l.name.as_str(), i).is_some() {
            return Err(c.error(
                format!("links[{i}].name"),
                format!("duplicate link name {:?}", l.name),
            ));
        }
    }
    let find = |key: &str, name: &str| {
        index
            .get(name)
            .copied()
            .ok_or_else(|| c.error(key, format!("no link named {name:?}")))
    };
    let root = find("root", &raw.root)?;
    let push_link = find("push_link", &raw.push_link)?;
    let mut links = Vec::with_capacity(raw.links.len());
    let mut joints = Vec::new();
    for (i, l) in raw.links.iter().enumerate() {
        let key = |k: &str| format!("links[{i}].{k}");
        let parent = match &l.parent {
            Some(p) => Some(find(&key("parent"), p)?),
            None => None,
        };
        if i == root && parent.is_some() {
            return Err(c.error(
                key("parent"),
                format!("the root link {:?} cannot have a parent", l.name),
            ));
        }
        if i != root && parent.is_none() {
            return Err(c.error(
                key("parent"),
                format!(
                    "link {:?} needs a parent (only the root {:?} has none)",
                    l.name, raw.root
                ),
            ));
        }
        let mass = c.positive(&key("mass"), l.mass, "kg")?;
        let center = c.point(&key("center"), l.center)?;
        let shape = build_shape(&c, &key("shape"), &l.shape)?;
        let inertia = match l.inertia {
            Some(v) => c.positive(&key("inertia"), v, "kg m^2")?,
            None => derived_inertia(&shape, mass, center),
        };
        let friction = c.non_negative(&key("friction"), l.friction.unwrap_or(1.0), "")?;
        for (k, v) in [("center", center)] {
            if v.abs().max_element() > MAX_COORDINATE {
                return Err(c.error(
                    key(k),
                    format!("is {v}: coordinates beyond {MAX_COORDINATE} m are not a character"),
                ));
            }
        }
        match (&l.joint, parent) {
            (Some(j), Some(p)) => {
                let jkey = |k: &str| format!("links[{i}].joint.{k}");
                let anchor = c.point(&jkey("anchor"), j.anchor)?;
                let limits = match j.limits {
                    Some([lo, hi]) => {
                        c.finite(&jkey("limits"), lo)?;
                        c.finite(&jkey("limits"), hi)?;
                        if lo > 0.0 || hi < 0.0 {
                            return Err(c.error(
                                jkey("limits"),
                                format!("[{lo}, {hi}] rad must contain 0, the model pose"),
                            ));
                        }
                        Some((lo, hi))
                    }
                    None => None,
                };
                joints.push(Joint {
                    name: j.name.clone().unwrap_or_else(|| l.name.clone()),
                    parent: p,
                    child: i,
                    anchor,
                    role: j.role.clone(),
                    side: j.side,
                    limits,
                    gains: Gains {
                        stiffness: c.non_negative(&jkey("kp"), j.kp, "N m/rad")?,
                        damping: c.non_negative(&jkey("kd"), j.kd, "N m s/rad")?,
                        max_torque: c.non_negative(&jkey("max_torque"), j.max_torque, "N m")?,
                    },
                });
            }
            (None, Some(_)) => {
                return Err(c.error(
                    key("joint"),
                    format!("link {:?} has a parent but no joint", l.name),
                ));
            }
            (Some(_), None) => return Err(c.error(key("joint"), "the root link has no joint")),
            (None, None) => {}
        }
        links.push(Link {
            name: l.name.clone(),
            parent,
            mass,
            inertia,
            center,
            shape,
            friction,
        });
    }
    // Every chain of parents must reach the root: no cycles.
    for (i, l) in links.iter().enumerate() {
        let mut at = i;
        let mut hops = 0;
        while let Some(p) = links[at].parent {
            at = p;
            hops += 1;
            if hops > links.len() {
                return Err(c.error(
                    format!("links[{i}].parent"),
                    format!("link {:?} is part of a cycle of parents", l.name),
                ));
            }
        }
    }
    if raw.feet.len() != 2 {
        return Err(c.error(
            "feet",
            format!(
                "needs exactly two feet, left then right; got {}",
                raw.feet.len()
            ),
        ));
    }
    let feet = [
        find("feet[0]", &raw.feet[0])?,
        find("feet[1]", &raw.feet[1])?,
    ];
    if feet[0] == feet[1] {
        return Err(c.error("feet", "the two feet must be different links"));
    }
    let sided = |role: &str, side: Side, key: &str| -> Result<usize, LoadError> {
        joints
            .iter()
            .position(|j| j.role == role && j.side == Some(side))
            .ok_or_else(|| {
                c.error(
                    key,
                    format!("needs a joint with role {role:?} and side {side:?}"),
                )
            })
    };
    let hips = [
        sided("hip", Side::Left, "links")?,
        sided("hip", Side::Right, "links")?,
    ];
    for h in hips {
        if joints[h].parent != root {
            return Err(c.error(
                "links",
                format!(
                    "hip joint {:?} must attach to the root link",
                    joints[h].name
                ),
            ));
        }
    }
    let ankles = [
        sided("ankle", Side::Left, "links")?,
        sided("ankle", Side::Right, "links")?,
    ];
    for (s, a) in ankles.iter().enumerate() {
        if joints[*a].child != feet[s] {
            return Err(c.error(
                "feet",
                format!(
                    "foot {:?} is not the child of the ankle {:?}",
                    links[feet[s]].name, joints[*a].name
                ),
            ));
        }
    }
    Ok(Character {
        name: raw.name,
        links,
        joints,
        root,
        push_link,
        feet,
        hips,
        ankles,
        body_scale: 1.0,
        strength: 1.0,
    })
}

fn build_shape(c: &Checker, key: &str, s: &RawShape) -> Result<LinkShape, LoadError> {
    let check_size = |k: &str, v: f64| -> Result<f64, LoadError> {
        let v = c.positive(&format!("{key}.{k}"), v, "m")?;
        if v > MAX_COORDINATE {
            return Err(c.error(
                format!("{key}.{k}"),
                format!("{v} m is too large for a character"),
            ));
        }
        Ok(v)
    };
    Ok(match s {
        RawShape::Box {
            center,
            half_extents,
        } => LinkShape::Box {
            center: c.point(&format!("{key}.center"), *center)?,
            half_extents: DVec2::new(
                check_size("half_extents", half_extents[0])?,
                check_size("half_extents", half_extents[1])?,
            ),
        },
        RawShape::Capsule {
            point1,
            point2,
            radius,
        } => {
            let p1 = c.point(&format!("{key}.point1"), *point1)?;
            let p2 = c.point(&format!("{key}.point2"), *point2)?;
            if (p2 - p1).length() < 0.005 {
                return Err(c.error(
                    format!("{key}.point2"),
                    "capsule points coincide: use a circle",
                ));
            }
            LinkShape::Capsule {
                point1: p1,
                point2: p2,
                radius: check_size("radius", *radius)?,
            }
        }
        RawShape::Circle { center, radius } => LinkShape::Circle {
            center: c.point(&format!("{key}.center"), *center)?,
            radius: check_size("radius", *radius)?,
        },
        RawShape::Polygon { points } => {
            let pts = points
                .iter()
                .enumerate()
                .map(|(i, p)| c.point(&format!("{key}.points[{i}]"), *p))
                .collect::<Result<Vec<_>, _>>()?;
            physics2d::Polygon::new(&pts, 0.0)
                .map_err(|e| c.error(format!("{key}.points"), e.to_string()))?;
            LinkShape::Polygon { points: pts }
        }
    })
}

impl LinkShape {
    /// The shape for physics2d, relative to a point `origin` (m, model pose).
    pub fn to_physics(&self, origin: DVec2) -> Result<physics2d::Shape, physics2d::PhysicsError> {
        use physics2d::{Capsule, Circle, Polygon, Shape};
        Ok(match self {
            LinkShape::Box {
                center,
                half_extents,
            } => Shape::Polygon(Polygon::make_offset_box(
                half_extents.x,
                half_extents.y,
                *center - origin,
                0.0,
            )?),
            LinkShape::Capsule {
                point1,
                point2,
                radius,
            } => Shape::Capsule(Capsule {
                center1: *point1 - origin,
                center2: *point2 - origin,
                radius: *radius,
            }),
            LinkShape::Circle { center, radius } => Shape::Circle(Circle {
                center: *center - origin,
                radius: *radius,
            }),
            LinkShape::Polygon { points } => {
                let local: Vec<DVec2> = points.iter().map(|p| *p - origin).collect();
                Shape::Polygon(Polygon::new(&local, 0.0)?)
            }
        })
    }
}

/// Inertia of the shape filled uniformly with `mass`, about `center` (kg m^2).
fn derived_inertia(shape: &LinkShape, mass: f64, center: DVec2) -> f64 {
    match shape.to_physics(DVec2::ZERO) {
        Ok(s) => {
            let unit = s.mass_data(1.0);
            if unit.mass <= 0.0 {
                return 0.0;
            }
            let scale = mass / unit.mass;
            scale * unit.inertia + mass * (unit.center - center).length_squared()
        }
        Err(_) => 0.0,
    }
}
