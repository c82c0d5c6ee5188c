//! Engine-independent scene descriptions.
//!
//! A [`Scene`] lists bodies (type, position, one shape, friction, density or explicit mass,
//! filter) and revolute joints (world anchor, limits, servo) with nothing but numbers, so the
//! benchmarks can build exactly the same scene in physics2d ([`Scene::build`]) and in another
//! engine. Every body starts at angle 0; a joint's angle is 0 in the described pose.

use glam::DVec2;

use crate::{
    BodyDef, BodyId, BodyType, Capsule, Circle, Filter, JointId, MassData, PhysicsError, Polygon,
    Segment, Servo, Shape, ShapeDef, World,
};

/// The one shape of a scene body, in the body's frame (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SceneShape {
    /// A circle: centre (m) and radius (m).
    Circle {
        /// Centre (m).
        center: DVec2,
        /// Radius (m).
        radius: f64,
    },
    /// A capsule between two cap centres (m) with a radius (m).
    Capsule {
        /// First cap centre (m).
        a: DVec2,
        /// Second cap centre (m).
        b: DVec2,
        /// Radius (m).
        radius: f64,
    },
    /// An axis-aligned box: centre (m) and half-widths (m).
    Box {
        /// Centre (m).
        center: DVec2,
        /// Half-widths (m).
        half: DVec2,
    },
    /// A two-sided segment (static bodies only), end points (m).
    Segment {
        /// First end (m).
        a: DVec2,
        /// Second end (m).
        b: DVec2,
    },
    /// A convex quadrilateral: the hull of four corners (m).
    Quad {
        /// Corners (m), in any order.
        corners: [DVec2; 4],
    },
}

impl SceneShape {
    /// The same shape moved by `offset` (m).
    #[must_use]
    pub fn moved(self, offset: DVec2) -> SceneShape {
        match self {
            SceneShape::Circle { center, radius } => SceneShape::Circle {
                center: center + offset,
                radius,
            },
            SceneShape::Capsule { a, b, radius } => SceneShape::Capsule {
                a: a + offset,
                b: b + offset,
                radius,
            },
            SceneShape::Box { center, half } => SceneShape::Box {
                center: center + offset,
                half,
            },
            SceneShape::Segment { a, b } => SceneShape::Segment {
                a: a + offset,
                b: b + offset,
            },
            SceneShape::Quad { corners } => SceneShape::Quad {
                corners: corners.map(|c| c + offset),
            },
        }
    }

    fn to_shape(self) -> Result<Shape, PhysicsError> {
        Ok(match self {
            SceneShape::Circle { center, radius } => Shape::Circle(Circle { center, radius }),
            SceneShape::Capsule { a, b, radius } => Shape::Capsule(Capsule {
                center1: a,
                center2: b,
                radius,
            }),
            SceneShape::Box { center, half } => {
                if center == DVec2::ZERO {
                    Shape::Polygon(Polygon::make_box(half.x, half.y)?)
                } else {
                    Shape::Polygon(Polygon::make_offset_box(half.x, half.y, center, 0.0)?)
                }
            }
            SceneShape::Segment { a, b } => Shape::Segment(Segment {
                point1: a,
                point2: b,
            }),
            SceneShape::Quad { corners } => Shape::Polygon(Polygon::new(&corners, 0.0)?),
        })
    }
}

/// One body of a scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneBody {
    /// Static, kinematic or dynamic.
    pub body_type: BodyType,
    /// Position of the body origin (m).
    pub position: DVec2,
    /// Angle of the body (rad, counter-clockwise).
    pub angle: f64,
    /// Initial velocity (m/s).
    pub velocity: DVec2,
    /// The body's shape, in its frame.
    pub shape: SceneShape,
    /// Friction coefficient (dimensionless).
    pub friction: f64,
    /// Density (kg/m^2), used when `mass` is `None`.
    pub density: f64,
    /// Explicit mass, centre of mass and inertia, overriding the shape's.
    pub mass: Option<MassData>,
    /// Collision filter.
    pub filter: Filter,
}

impl SceneBody {
    /// A body of `body_type` at `position` (m) with `shape`, density 1 kg/m^2, friction 0.6.
    #[must_use]
    pub fn new(body_type: BodyType, position: DVec2, shape: SceneShape) -> SceneBody {
        SceneBody {
            body_type,
            position,
            angle: 0.0,
            velocity: DVec2::ZERO,
            shape,
            friction: 0.6,
            density: 1.0,
            mass: None,
            filter: Filter::default(),
        }
    }
}

/// One revolute joint of a scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneJoint {
    /// Index of the first body in [`Scene::bodies`].
    pub body_a: usize,
    /// Index of the second body.
    pub body_b: usize,
    /// Pivot in the described pose (m).
    pub anchor: DVec2,
    /// Lower and upper angle (rad), if limited.
    pub limits: Option<(f64, f64)>,
    /// PD servo, if any.
    pub servo: Option<Servo>,
}

/// A scene: bodies and joints, in creation order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    /// The bodies.
    pub bodies: Vec<SceneBody>,
    /// The joints.
    pub joints: Vec<SceneJoint>,
}

/// What [`Scene::build`] created, in the scene's order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneHandles {
    /// One id per [`Scene::bodies`] entry.
    pub bodies: Vec<BodyId>,
    /// One id per [`Scene::joints`] entry.
    pub joints: Vec<JointId>,
}

impl Scene {
    /// Adds a body and returns its index.
    pub fn add_body(&mut self, body: SceneBody) -> usize {
        self.bodies.push(body);
        self.bodies.len() - 1
    }

    /// Adds a plain revolute joint at a world point (m) and returns its index.
    pub fn add_joint(&mut self, body_a: usize, body_b: usize, anchor: DVec2) -> usize {
        self.joints.push(SceneJoint {
            body_a,
            body_b,
            anchor,
            limits: None,
            servo: None,
        });
        self.joints.len() - 1
    }

    /// Builds the scene in `world`.
    pub fn build(&self, world: &mut World) -> Result<SceneHandles, PhysicsError> {
        let mut bodies = Vec::with_capacity(self.bodies.len());
        for b in &self.bodies {
            let id = world.create_body(&BodyDef {
                body_type: b.body_type,
                position: b.position,
                angle: b.angle,
                linear_velocity: b.velocity,
                ..BodyDef::default()
            })?;
            let def = ShapeDef {
                friction: b.friction,
                density: b.density,
                filter: b.filter,
                ..ShapeDef::default()
            };
            world.create_shape(id, &def, b.shape.to_shape()?)?;
            if let Some(mass) = b.mass {
                world.set_mass_data(id, mass)?;
            }
            bodies.push(id);
        }
        let mut joints = Vec::with_capacity(self.joints.len());
        for j in &self.joints {
            let (a, b) = (
                index(&bodies, j.body_a, "joint body a")?,
                index(&bodies, j.body_b, "joint body b")?,
            );
            let mut def = world.revolute_def_at(a, b, j.anchor)?;
            if let Some((lower, upper)) = j.limits {
                def.enable_limit = true;
                def.lower_angle = lower;
                def.upper_angle = upper;
            }
            def.servo = j.servo;
            joints.push(world.create_revolute_joint(&def)?);
        }
        Ok(SceneHandles { bodies, joints })
    }
}

fn index(bodies: &[BodyId], i: usize, what: &'static str) -> Result<BodyId, PhysicsError> {
    bodies
        .get(i)
        .copied()
        .ok_or_else(|| PhysicsError::OutOfRange {
            what,
            reason: format!("body index {i} of a scene with {} bodies", bodies.len()),
        })
}
