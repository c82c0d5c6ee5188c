//! Bodies: definitions, bookkeeping and the body half of the world's API.

use glam::DVec2;

use crate::error::{PhysicsError, check_finite, check_non_negative, check_vec};
use crate::id::BodyId;
use crate::math::{Rot, Transform, cross};
use crate::shape::MassData;
use crate::world::World;

/// How a body moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BodyType {
    /// Never moves; infinite mass. Terrain.
    Static,
    /// Moves with the velocity it is given; infinite mass; unaffected by forces and contacts.
    Kinematic,
    /// Moved by forces, contacts and joints.
    #[default]
    Dynamic,
}

/// Everything needed to create a body. Shapes are added afterwards.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyDef {
    /// Static, kinematic or dynamic.
    pub body_type: BodyType,
    /// World position of the body origin (m).
    pub position: DVec2,
    /// World angle (rad, counter-clockwise).
    pub angle: f64,
    /// Initial velocity of the body origin (m/s).
    pub linear_velocity: DVec2,
    /// Initial angular velocity (rad/s).
    pub angular_velocity: f64,
    /// Linear damping (1/s, >= 0): velocity shrinks by 1/(1 + h damping) per sub-step.
    pub linear_damping: f64,
    /// Angular damping (1/s, >= 0).
    pub angular_damping: f64,
    /// Multiplier on the world's gravity for this body (dimensionless).
    pub gravity_scale: f64,
    /// A number for the user.
    pub user_data: u64,
    /// A bullet (Box2D's `isBullet`): when continuous collision is on and the body moves more
    /// than half its size in a step, it is swept against the dynamic bodies that are not
    /// bullets too, at their poses after the step, not only against static shapes, so it
    /// cannot pass through a thin dynamic body. For small fast projectiles; costs a query.
    pub is_bullet: bool,
}

impl Default for BodyDef {
    fn default() -> Self {
        BodyDef {
            body_type: BodyType::Dynamic,
            position: DVec2::ZERO,
            angle: 0.0,
            linear_velocity: DVec2::ZERO,
            angular_velocity: 0.0,
            linear_damping: 0.0,
            angular_damping: 0.0,
            gravity_scale: 1.0,
            user_data: 0,
            is_bullet: false,
        }
    }
}

/// A body's bookkeeping. The solver copies what it needs into compact arrays each step.
///
/// `repr(C)` and aligned to a cache line, in the order the step reads it: the pose (what the
/// collide stage and the joints' prepare read) in the first line; mass, velocity and torque in
/// the second; force, damping and extents in the third; in the fourth the start pose and the
/// shape list, which only a body fast enough for a sweep needs; then what no step reads. (In
/// the compiler's own field order a step touches five or six lines of each body; in this one
/// three.)
#[derive(Clone, Debug)]
#[repr(C, align(64))]
pub(crate) struct Body {
    pub alive: bool,
    pub body_type: BodyType,
    /// Swept against dynamic bodies too ([`BodyDef::is_bullet`]).
    pub bullet: bool,
    pub generation: u32,
    /// Body origin (m).
    pub origin: DVec2,
    pub rot: Rot,
    /// World centre of mass (m).
    pub center: DVec2,
    /// Continuous world angle (rad): not wrapped, so joint angles stay continuous.
    pub angle: f64,
    /// Centre of mass in the body frame (m).
    pub local_center: DVec2,
    pub inv_mass: f64,
    pub inv_inertia: f64,
    /// Velocity of the centre of mass (m/s).
    pub linear_velocity: DVec2,
    pub angular_velocity: f64,
    /// Accumulated torque (N m), cleared after each step.
    pub torque: f64,
    /// Accumulated force (N), cleared after each step.
    pub force: DVec2,
    pub linear_damping: f64,
    pub angular_damping: f64,
    pub gravity_scale: f64,
    /// Smallest shape extent (m), for continuous collision.
    pub min_extent: f64,
    /// Largest distance from the centre of mass to a shape point (m).
    pub max_extent: f64,
    /// Centre of mass and rotation at the start of the last step, for continuous collision.
    pub center0: DVec2,
    pub rot0: Rot,
    pub shapes: Vec<u32>,
    pub joints: Vec<u32>,
    pub mass: f64,
    pub inertia: f64,
    /// Mass set by the user, overriding the shapes' densities.
    pub mass_override: Option<MassData>,
    pub user_data: u64,
}

impl Body {
    pub(crate) fn new(def: &BodyDef, generation: u32) -> Body {
        let rot = Rot::from_angle(def.angle);
        let (inv_mass, mass) = if def.body_type == BodyType::Dynamic {
            (1.0, 1.0)
        } else {
            (0.0, 0.0)
        };
        Body {
            generation,
            alive: true,
            body_type: def.body_type,
            bullet: def.is_bullet,
            origin: def.position,
            angle: def.angle,
            rot,
            center: def.position,
            local_center: DVec2::ZERO,
            linear_velocity: def.linear_velocity,
            angular_velocity: def.angular_velocity,
            force: DVec2::ZERO,
            torque: 0.0,
            mass,
            inv_mass,
            inertia: 0.0,
            inv_inertia: 0.0,
            linear_damping: def.linear_damping,
            angular_damping: def.angular_damping,
            gravity_scale: def.gravity_scale,
            mass_override: None,
            shapes: Vec::new(),
            joints: Vec::new(),
            user_data: def.user_data,
            min_extent: 0.0,
            max_extent: 0.0,
            center0: def.position,
            rot0: rot,
        }
    }

    pub(crate) fn transform(&self) -> Transform {
        Transform {
            p: self.origin,
            q: self.rot,
        }
    }

    pub(crate) fn is_dynamic(&self) -> bool {
        self.body_type == BodyType::Dynamic
    }
}

fn validate_def(def: &BodyDef) -> Result<(), PhysicsError> {
    check_vec("body position", def.position)?;
    check_finite("body angle", def.angle)?;
    check_vec("body linear velocity", def.linear_velocity)?;
    check_finite("body angular velocity", def.angular_velocity)?;
    check_non_negative("body linear damping", def.linear_damping)?;
    check_non_negative("body angular damping", def.angular_damping)?;
    check_finite("body gravity scale", def.gravity_scale)
}

/// A body's motion after the last step ([`World::body_motion`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyMotion {
    /// World centre of mass (m).
    pub center: DVec2,
    /// World angle (rad), continuous: it is not wrapped into (-pi, pi].
    pub angle: f64,
    /// Velocity of the centre of mass (m/s).
    pub linear_velocity: DVec2,
    /// Angular velocity (rad/s).
    pub angular_velocity: f64,
}

impl World {
    /// Creates a body with no shapes. A dynamic body gets 1 kg until shapes or
    /// [`World::set_mass_data`] give it mass.
    pub fn create_body(&mut self, def: &BodyDef) -> Result<BodyId, PhysicsError> {
        validate_def(def)?;
        let index = match self.free_bodies.pop() {
            Some(i) => {
                let generation = self.bodies[i as usize].generation.wrapping_add(1);
                self.bodies[i as usize] = Body::new(def, generation);
                i
            }
            None => {
                self.bodies.push(Body::new(def, 0));
                (self.bodies.len() - 1) as u32
            }
        };
        Ok(BodyId {
            index,
            generation: self.bodies[index as usize].generation,
        })
    }

    /// Destroys a body with its shapes, their contacts and every joint attached to it.
    pub fn destroy_body(&mut self, id: BodyId) -> Result<(), PhysicsError> {
        let index = self.body_index(id)?;
        let joints = std::mem::take(&mut self.bodies[index].joints);
        for j in joints {
            let gen_ = self.joints[j as usize].generation;
            self.destroy_joint(crate::id::JointId {
                index: j,
                generation: gen_,
            })?;
        }
        let shapes = std::mem::take(&mut self.bodies[index].shapes);
        for s in shapes {
            self.remove_shape_internal(s);
        }
        let body = &mut self.bodies[index];
        body.alive = false;
        body.inv_mass = 0.0;
        body.inv_inertia = 0.0;
        self.free_bodies.push(index as u32);
        Ok(())
    }

    pub(crate) fn body_index(&self, id: BodyId) -> Result<usize, PhysicsError> {
        match self.bodies.get(id.index as usize) {
            Some(b) if b.alive && b.generation == id.generation => Ok(id.index as usize),
            _ => Err(PhysicsError::InvalidId { kind: "body" }),
        }
    }

    pub(crate) fn body(&self, id: BodyId) -> Result<&Body, PhysicsError> {
        self.body_index(id).map(|i| &self.bodies[i])
    }

    fn body_mut(&mut self, id: BodyId) -> Result<&mut Body, PhysicsError> {
        let i = self.body_index(id)?;
        Ok(&mut self.bodies[i])
    }

    /// Whether the id names a live body.
    #[must_use]
    pub fn body_exists(&self, id: BodyId) -> bool {
        self.body_index(id).is_ok()
    }

    /// The ids of all live bodies, in creation-slot order.
    pub fn body_ids(&self) -> impl Iterator<Item = BodyId> + '_ {
        self.bodies
            .iter()
            .enumerate()
            .filter(|(_, b)| b.alive)
            .map(|(i, b)| BodyId {
                index: i as u32,
                generation: b.generation,
            })
    }

    /// Static, kinematic or dynamic.
    pub fn body_type(&self, id: BodyId) -> Result<BodyType, PhysicsError> {
        Ok(self.body(id)?.body_type)
    }

    /// Whether the body is a bullet ([`BodyDef::is_bullet`]).
    pub fn is_bullet(&self, id: BodyId) -> Result<bool, PhysicsError> {
        Ok(self.body(id)?.bullet)
    }

    /// Makes the body a bullet or not ([`BodyDef::is_bullet`]).
    pub fn set_bullet(&mut self, id: BodyId, bullet: bool) -> Result<(), PhysicsError> {
        self.body_mut(id)?.bullet = bullet;
        Ok(())
    }

    /// World position of the body origin (m).
    pub fn body_position(&self, id: BodyId) -> Result<DVec2, PhysicsError> {
        Ok(self.body(id)?.origin)
    }

    /// World angle (rad), continuous: it is not wrapped into (-pi, pi].
    pub fn body_angle(&self, id: BodyId) -> Result<f64, PhysicsError> {
        Ok(self.body(id)?.angle)
    }

    /// The body's transform (origin in m, rotation).
    pub fn body_transform(&self, id: BodyId) -> Result<Transform, PhysicsError> {
        Ok(self.body(id)?.transform())
    }

    /// World centre of mass (m).
    pub fn body_center(&self, id: BodyId) -> Result<DVec2, PhysicsError> {
        Ok(self.body(id)?.center)
    }

    /// Centre of mass in the body frame (m).
    pub fn body_local_center(&self, id: BodyId) -> Result<DVec2, PhysicsError> {
        Ok(self.body(id)?.local_center)
    }

    /// Velocity of the centre of mass (m/s).
    pub fn linear_velocity(&self, id: BodyId) -> Result<DVec2, PhysicsError> {
        Ok(self.body(id)?.linear_velocity)
    }

    /// Angular velocity (rad/s).
    pub fn angular_velocity(&self, id: BodyId) -> Result<f64, PhysicsError> {
        Ok(self.body(id)?.angular_velocity)
    }

    /// The body's centre of mass, angle and velocities, read in one call (one id check where
    /// the four getters make four).
    pub fn body_motion(&self, id: BodyId) -> Result<BodyMotion, PhysicsError> {
        let b = self.body(id)?;
        Ok(BodyMotion {
            center: b.center,
            angle: b.angle,
            linear_velocity: b.linear_velocity,
            angular_velocity: b.angular_velocity,
        })
    }

    /// Velocity of a world point (m) fixed to the body (m/s).
    pub fn velocity_at_point(&self, id: BodyId, point: DVec2) -> Result<DVec2, PhysicsError> {
        let b = self.body(id)?;
        Ok(b.linear_velocity + crate::math::cross_sv(b.angular_velocity, point - b.center))
    }

    /// Mass (kg); 0 for static and kinematic bodies.
    pub fn body_mass(&self, id: BodyId) -> Result<f64, PhysicsError> {
        Ok(self.body(id)?.mass)
    }

    /// Rotational inertia about the centre of mass (kg m^2).
    pub fn body_inertia(&self, id: BodyId) -> Result<f64, PhysicsError> {
        Ok(self.body(id)?.inertia)
    }

    /// The user's number given in the definition.
    pub fn body_user_data(&self, id: BodyId) -> Result<u64, PhysicsError> {
        Ok(self.body(id)?.user_data)
    }

    /// The body's shapes.
    pub fn body_shapes(&self, id: BodyId) -> Result<Vec<crate::id::ShapeId>, PhysicsError> {
        let b = self.body(id)?;
        Ok(b.shapes
            .iter()
            .map(|&s| crate::id::ShapeId {
                index: s,
                generation: self.shapes[s as usize].generation,
            })
            .collect())
    }

    /// Moves a body: origin (m) and angle (rad). Velocities are kept; contacts are found anew
    /// next step.
    pub fn set_transform(
        &mut self,
        id: BodyId,
        position: DVec2,
        angle: f64,
    ) -> Result<(), PhysicsError> {
        check_vec("position", position)?;
        check_finite("angle", angle)?;
        let index = self.body_index(id)?;
        let b = &mut self.bodies[index];
        b.origin = position;
        b.angle = angle;
        b.rot = Rot::from_angle(angle);
        b.center = b.origin + b.rot.rotate(b.local_center);
        b.center0 = b.center;
        b.rot0 = b.rot;
        if b.body_type == BodyType::Static {
            self.refresh_static_aabbs(index);
        }
        Ok(())
    }

    /// Changes a body between static, kinematic and dynamic. A body made static stops; its
    /// contacts are found anew next step.
    pub fn set_body_type(&mut self, id: BodyId, body_type: BodyType) -> Result<(), PhysicsError> {
        let index = self.body_index(id)?;
        let b = &mut self.bodies[index];
        if b.body_type == body_type {
            return Ok(());
        }
        b.body_type = body_type;
        if body_type == BodyType::Static {
            b.linear_velocity = DVec2::ZERO;
            b.angular_velocity = 0.0;
        }
        b.force = DVec2::ZERO;
        b.torque = 0.0;
        let shapes = b.shapes.clone();
        for &s in &shapes {
            self.broad_phase
                .set_static(s, body_type == BodyType::Static);
        }
        self.drop_contacts(|_, c| c.body_a as usize == index || c.body_b as usize == index);
        self.update_mass(index);
        self.refresh_static_aabbs(index);
        Ok(())
    }

    /// Sets the velocity of the centre of mass (m/s).
    pub fn set_linear_velocity(&mut self, id: BodyId, v: DVec2) -> Result<(), PhysicsError> {
        check_vec("linear velocity", v)?;
        let b = self.body_mut(id)?;
        if b.body_type != BodyType::Static {
            b.linear_velocity = v;
        }
        Ok(())
    }

    /// Sets the angular velocity (rad/s).
    pub fn set_angular_velocity(&mut self, id: BodyId, w: f64) -> Result<(), PhysicsError> {
        check_finite("angular velocity", w)?;
        let b = self.body_mut(id)?;
        if b.body_type != BodyType::Static {
            b.angular_velocity = w;
        }
        Ok(())
    }

    /// Adds a force (N) at a world point (m) for the next step.
    pub fn apply_force(
        &mut self,
        id: BodyId,
        force: DVec2,
        point: DVec2,
    ) -> Result<(), PhysicsError> {
        check_vec("force", force)?;
        check_vec("force point", point)?;
        let b = self.body_mut(id)?;
        if b.is_dynamic() {
            b.force += force;
            b.torque += cross(point - b.center, force);
        }
        Ok(())
    }

    /// Adds a force (N) at the centre of mass for the next step.
    pub fn apply_force_to_center(&mut self, id: BodyId, force: DVec2) -> Result<(), PhysicsError> {
        check_vec("force", force)?;
        let b = self.body_mut(id)?;
        if b.is_dynamic() {
            b.force += force;
        }
        Ok(())
    }

    /// Adds a torque (N m) for the next step.
    pub fn apply_torque(&mut self, id: BodyId, torque: f64) -> Result<(), PhysicsError> {
        check_finite("torque", torque)?;
        let b = self.body_mut(id)?;
        if b.is_dynamic() {
            b.torque += torque;
        }
        Ok(())
    }

    /// Applies an impulse (N s) at a world point (m) now.
    pub fn apply_linear_impulse(
        &mut self,
        id: BodyId,
        impulse: DVec2,
        point: DVec2,
    ) -> Result<(), PhysicsError> {
        check_vec("impulse", impulse)?;
        check_vec("impulse point", point)?;
        let b = self.body_mut(id)?;
        if b.is_dynamic() {
            b.linear_velocity += b.inv_mass * impulse;
            b.angular_velocity += b.inv_inertia * cross(point - b.center, impulse);
        }
        Ok(())
    }

    /// Applies an angular impulse (N m s) now.
    pub fn apply_angular_impulse(&mut self, id: BodyId, impulse: f64) -> Result<(), PhysicsError> {
        check_finite("angular impulse", impulse)?;
        let b = self.body_mut(id)?;
        if b.is_dynamic() {
            b.angular_velocity += b.inv_inertia * impulse;
        }
        Ok(())
    }

    /// Sets mass (kg, > 0), centre of mass (m, body frame) and inertia about it (kg m^2, >= 0;
    /// 0 stops rotation), overriding what the shapes' densities give.
    pub fn set_mass_data(&mut self, id: BodyId, data: MassData) -> Result<(), PhysicsError> {
        check_finite("mass", data.mass)?;
        check_vec("centre of mass", data.center)?;
        check_non_negative("inertia", data.inertia)?;
        if data.mass <= 0.0 {
            return Err(PhysicsError::OutOfRange {
                what: "mass",
                reason: format!("must be > 0, got {}", data.mass),
            });
        }
        let index = self.body_index(id)?;
        self.bodies[index].mass_override = Some(data);
        self.update_mass(index);
        Ok(())
    }

    /// Recomputes mass, centre of mass and extents from the shapes (or the override).
    pub(crate) fn update_mass(&mut self, index: usize) {
        // The joints' rows hold the bodies' masses and centres.
        self.joints_changed();
        let shapes = &self.shapes;
        let b = &mut self.bodies[index];
        let mut total = MassData::default();
        let mut weighted_center = DVec2::ZERO;
        let mut inertia_origin = 0.0;
        let mut min_extent = f64::MAX;
        for &s in &b.shapes {
            let shape = &shapes[s as usize];
            min_extent = min_extent.min(shape.geometry.min_extent());
            let md = shape.geometry.mass_data(shape.density);
            total.mass += md.mass;
            weighted_center += md.mass * md.center;
            inertia_origin += md.inertia + md.mass * md.center.length_squared();
        }
        let data = if let Some(o) = b.mass_override {
            o
        } else if total.mass > 0.0 {
            let c = weighted_center / total.mass;
            MassData {
                mass: total.mass,
                center: c,
                inertia: (inertia_origin - total.mass * c.length_squared()).max(0.0),
            }
        } else {
            MassData {
                mass: 1.0,
                center: DVec2::ZERO,
                inertia: 0.0,
            }
        };
        let old_center = b.center;
        if b.is_dynamic() {
            b.mass = data.mass;
            b.inv_mass = 1.0 / data.mass;
            b.inertia = data.inertia;
            b.inv_inertia = if data.inertia > 0.0 {
                1.0 / data.inertia
            } else {
                0.0
            };
        } else {
            b.mass = 0.0;
            b.inv_mass = 0.0;
            b.inertia = 0.0;
            b.inv_inertia = 0.0;
        }
        b.local_center = data.center;
        b.center = b.origin + b.rot.rotate(b.local_center);
        b.center0 = b.center;
        // Keep the velocity of the points in place when the centre of mass moves.
        b.linear_velocity += crate::math::cross_sv(b.angular_velocity, b.center - old_center);
        b.min_extent = if min_extent == f64::MAX {
            0.0
        } else {
            min_extent
        };
        b.max_extent = b
            .shapes
            .iter()
            .map(|&s| shapes[s as usize].geometry.max_extent(data.center))
            .fold(0.0, f64::max);
    }
}
