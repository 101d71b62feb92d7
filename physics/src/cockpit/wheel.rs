//! The steering wheel: a rim on a tilted column, with column friction, a self-aligning
//! (centring) torque, lock-to-lock limits and a steering ratio to the road wheels.
//!
//! Rapier models the column as a revolute impulse joint between the car body and the wheel.
//! Coulomb friction is that joint's velocity motor driven to zero with its force capped at the
//! friction torque (it holds until the applied torque exceeds the cap, then slips at the cap).
//! Viscous friction, the centring torque and the lock (a stiff, damped end stop: Rapier's
//! revolute limits cannot span more than one turn) are torques applied before each step, from
//! the wheel's unwrapped angle.

use rapier3d::prelude::*;

/// Design parameters of the wheel, SI units (degrees only where the name says so).
#[derive(Clone, Debug, PartialEq)]
pub struct WheelParams {
    /// Rim radius, m.
    pub rim_radius_m: f64,
    /// Rim (tube) radius, m.
    pub rim_tube_radius_m: f64,
    /// Mass of the wheel, kg.
    pub mass_kg: f64,
    /// Wheel centre in the car frame (x forward, y left, z up), m.
    pub centre_m: [f64; 3],
    /// How far the column rises toward the driver, degrees from horizontal.
    pub column_tilt_deg: f64,
    /// Coulomb friction torque of the column, N·m.
    pub coulomb_friction_nm: f64,
    /// Viscous friction of the column, N·m per rad/s.
    pub viscous_friction_nms: f64,
    /// Centring stiffness at standstill, N·m/rad.
    pub centring_nm_per_rad: f64,
    /// Extra centring stiffness per m/s of road speed, N·m/rad per m/s.
    pub centring_per_speed: f64,
    /// Largest centring torque, N·m.
    pub centring_max_nm: f64,
    /// Road speed the self-aligning torque is computed for, m/s.
    pub road_speed_mps: f64,
    /// Turns from centre to each lock.
    pub lock_turns: f64,
    /// Stiffness of the lock's end stop, N·m/rad.
    pub lock_stiffness_nm_per_rad: f64,
    /// Steering ratio: wheel angle over road-wheel angle.
    pub steering_ratio: f64,
}

impl Default for WheelParams {
    /// A typical compact car's wheel (the same numbers as `scenarios/cockpit/compact_car.toml`).
    fn default() -> WheelParams {
        WheelParams {
            rim_radius_m: 0.185,
            rim_tube_radius_m: 0.015,
            mass_kg: 1.5,
            centre_m: [0.46, 0.0, 0.28],
            column_tilt_deg: 25.0,
            coulomb_friction_nm: 0.6,
            viscous_friction_nms: 0.08,
            centring_nm_per_rad: 0.5,
            centring_per_speed: 0.12,
            centring_max_nm: 6.0,
            road_speed_mps: 0.0,
            lock_turns: 1.5,
            lock_stiffness_nm_per_rad: 400.0,
            steering_ratio: 15.0,
        }
    }
}

/// The wheel in a world: its body, its joint and its unwrapped angle.
#[derive(Clone, Debug)]
pub struct Wheel {
    params: WheelParams,
    body: RigidBodyHandle,
    car: RigidBodyHandle,
    joint: ImpulseJointHandle,
    /// Column axis in the car frame, pointing from the wheel toward the driver.
    axis: Vector,
    angle_rad: f64,
    /// The wheel body's rotation when the angle was zero.
    rest: Rotation,
}

impl Wheel {
    /// Column axis (unit, car frame) for a tilt: back toward the driver and up.
    pub fn column_axis(tilt_deg: f64) -> Vector {
        let tilt = tilt_deg.to_radians();
        Vector::new(-tilt.cos() as Real, 0.0, tilt.sin() as Real)
    }

    /// Adds the wheel to `world`, hinged to the `car` body.
    pub fn insert(world: &mut PhysicsWorld, car: RigidBodyHandle, params: WheelParams) -> Wheel {
        let axis = Wheel::column_axis(params.column_tilt_deg);
        // The wheel's local z is the column axis.
        let rest = Rotation::from_rotation_arc(Vector::Z, axis);
        let [cx, cy, cz] = params.centre_m;
        let centre = Vector::new(cx as Real, cy as Real, cz as Real);
        let r = params.rim_radius_m as Real;
        let inertia_axis = (params.mass_kg * params.rim_radius_m * params.rim_radius_m) as Real;
        let mass_properties = MassProperties::new(
            Vector::ZERO,
            params.mass_kg as Real,
            Vector::new(inertia_axis * 0.5, inertia_axis * 0.5, inertia_axis),
        );
        let body = world.insert_body(
            RigidBodyBuilder::dynamic()
                .pose(Pose::from_parts(centre, rest))
                .additional_mass_properties(mass_properties)
                .can_sleep(false),
        );
        // The rim as 16 capsules round the local z axis (massless: mass is set above).
        let n = 16;
        let half = (std::f64::consts::PI * params.rim_radius_m / n as f64) as Real;
        for k in 0..n {
            let a = (k as f64 + 0.5) * std::f64::consts::TAU / n as f64;
            let (s, c) = (a.sin() as Real, a.cos() as Real);
            let position = Vector::new(r * c, r * s, 0.0);
            // capsule_x runs along local x; turn it to the rim's tangent.
            let tangent = Rotation::from_rotation_z(a as Real + std::f32::consts::FRAC_PI_2);
            world.insert_collider(
                ColliderBuilder::capsule_x(half, params.rim_tube_radius_m as Real)
                    .density(0.0)
                    .collision_groups(InteractionGroups::new(
                        crate::robot::WHEEL_GROUP,
                        Group::ALL.difference(crate::robot::ROBOT_GROUP),
                        InteractionTestMode::And,
                    ))
                    .position(Pose::from_parts(position, tangent)),
                Some(body),
            );
        }
        let joint = RevoluteJointBuilder::new(Vector::Z)
            .local_anchor1(centre)
            .local_anchor2(Vector::ZERO)
            .motor_velocity(0.0, 1.0e4)
            .motor_max_force(params.coulomb_friction_nm as Real)
            .contacts_enabled(false);
        // The car side's axis is the column (car frame); the wheel side's is its local z.
        let mut joint: GenericJoint = joint.into();
        joint.set_local_axis1(axis);
        joint.set_local_axis2(Vector::Z);
        let joint = world.insert_impulse_joint(car, body, joint);
        Wheel {
            params,
            body,
            car,
            joint,
            axis,
            angle_rad: 0.0,
            rest,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &WheelParams {
        &self.params
    }

    /// The wheel's body.
    pub fn body(&self) -> RigidBodyHandle {
        self.body
    }

    /// The column joint.
    pub fn joint(&self) -> ImpulseJointHandle {
        self.joint
    }

    /// Column axis, car frame.
    pub fn axis(&self) -> Vector {
        self.axis
    }

    /// Wheel angle from centre, rad, positive turning left (anticlockwise seen by the driver),
    /// unwrapped over several turns.
    pub fn angle_rad(&self) -> f64 {
        self.angle_rad
    }

    /// The column axis in the world now (it moves with the car body).
    fn world_axis(&self, world: &PhysicsWorld) -> Vector {
        *world.bodies[self.car].rotation() * self.axis
    }

    /// Angular velocity about the column relative to the car, rad/s.
    pub fn angular_velocity(&self, world: &PhysicsWorld) -> f64 {
        let relative = world.bodies[self.body].angvel() - world.bodies[self.car].angvel();
        relative.dot(self.world_axis(world)) as f64
    }

    /// The road wheels' angle, rad: the wheel angle over the steering ratio.
    pub fn road_wheel_angle_rad(&self) -> f64 {
        self.angle_rad / self.params.steering_ratio
    }

    /// The wheel's own torques for this step (viscous friction, centring, lock), N·m about the
    /// column; `applied` is added on top (a driver's or a test's torque).
    pub fn torque(&self, world: &PhysicsWorld, applied_nm: f64) -> f64 {
        let p = &self.params;
        let omega = self.angular_velocity(world);
        let theta = self.angle_rad;
        let stiffness = p.centring_nm_per_rad + p.centring_per_speed * p.road_speed_mps;
        let centring = (-stiffness * theta).clamp(-p.centring_max_nm, p.centring_max_nm);
        let lock = p.lock_turns * std::f64::consts::TAU;
        let beyond = theta.abs() - lock;
        let stop = if beyond > 0.0 {
            // A stiff spring with critical-ish damping (for the wheel's inertia, 1/4 s).
            -theta.signum() * p.lock_stiffness_nm_per_rad * beyond
                - 2.0
                    * omega
                    * (p.lock_stiffness_nm_per_rad * p.mass_kg * p.rim_radius_m.powi(2)).sqrt()
        } else {
            0.0
        };
        applied_nm - p.viscous_friction_nms * omega + centring + stop
    }

    /// Applies this step's torques (call before the world steps).
    pub fn apply(&self, world: &mut PhysicsWorld, applied_nm: f64) {
        let torque = self.torque(world, applied_nm);
        let axis = self.world_axis(world);
        let body = &mut world.bodies[self.body];
        body.reset_torques(false);
        body.add_torque(axis * torque as Real, true);
    }

    /// Updates the unwrapped angle from the body's rotation (call after the world steps).
    pub fn update(&mut self, world: &PhysicsWorld) {
        let rotation = *world.bodies[self.body].rotation();
        // Relative to the car body, which may be pitching and rolling.
        let rest = *world.bodies[self.car].rotation() * self.rest;
        let relative = rest.inverse() * rotation;
        let (axis, angle) = relative.to_axis_angle();
        // About local z (= the column); the sign follows the axis's z.
        let wrapped = (angle as f64) * (axis.z as f64).signum();
        let previous = self.angle_rad;
        let turns = ((previous - wrapped) / std::f64::consts::TAU).round();
        self.angle_rad = wrapped + turns * std::f64::consts::TAU;
    }
}
