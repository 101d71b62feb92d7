//! Small mechanisms on a single hinge: the turn-signal stalk (three detents) and the handbrake
//! (a ratchet lever with a release button).
//!
//! Both are revolute impulse joints to the car body. The stalk's detents are a torque from a
//! potential with wells at left, off and right (the breakaway torque out of a well is the
//! parameter); the handbrake's ratchet is a moving lower limit on the joint: the highest tooth
//! the lever has passed, latched (only the button resets it), catches the lever on its way down.

use rapier3d::prelude::*;

fn hinge(
    world: &mut PhysicsWorld,
    car: RigidBodyHandle,
    pivot: [f64; 3],
    axis: Vector,
    lever: f64,
    mass: f64,
    limits: [f64; 2],
) -> (RigidBodyHandle, ImpulseJointHandle) {
    let [x, y, z] = pivot;
    let pivot = Vector::new(x as Real, y as Real, z as Real);
    let body = world.insert_body(
        RigidBodyBuilder::dynamic()
            .pose(Pose::from_translation(pivot))
            .additional_mass_properties(MassProperties::new(
                Vector::new(lever as Real * 0.5, 0.0, 0.0),
                mass as Real,
                Vector::splat((mass * lever * lever / 3.0) as Real),
            ))
            .can_sleep(false),
    );
    let joint = RevoluteJointBuilder::new(axis)
        .local_anchor1(pivot)
        .local_anchor2(Vector::ZERO)
        .limits([limits[0] as Real, limits[1] as Real])
        .contacts_enabled(false);
    let joint = world.insert_impulse_joint(car, body, joint);
    (body, joint)
}

fn angle_about(world: &PhysicsWorld, body: RigidBodyHandle, axis: Vector) -> f64 {
    let (a, angle) = world.bodies[body].rotation().to_axis_angle();
    if angle.abs() < 1e-9 {
        0.0
    } else {
        angle as f64 * (a.dot(axis) as f64).signum()
    }
}

fn push(world: &mut PhysicsWorld, body: RigidBodyHandle, axis: Vector, torque: f64) {
    let b = &mut world.bodies[body];
    b.reset_torques(false);
    b.add_torque(axis * torque as Real, true);
}

/// The stalk's design.
#[derive(Clone, Debug, PartialEq)]
pub struct StalkParams {
    /// Pivot in the car frame, m.
    pub pivot_m: [f64; 3],
    /// Angle from off to the left or right detent, rad.
    pub detent_angle_rad: f64,
    /// Torque needed to leave a detent, N·m.
    pub breakaway_nm: f64,
    /// Viscous damping, N·m per rad/s.
    pub damping_nms: f64,
}

impl Default for StalkParams {
    fn default() -> StalkParams {
        StalkParams {
            pivot_m: [0.40, 0.08, 0.30],
            detent_angle_rad: 0.2,
            breakaway_nm: 0.75,
            damping_nms: 0.05,
        }
    }
}

/// The turn-signal stalk: up is left, down is right (turning about the car's x axis).
#[derive(Clone, Debug)]
pub struct Stalk {
    params: StalkParams,
    body: RigidBodyHandle,
}

const STALK_AXIS: Vector = Vector::X;

impl Stalk {
    /// From the pivot to where a finger pushes the stalk (its tip), m.
    pub const LENGTH_M: f64 = 0.15;
}

impl Stalk {
    /// Adds the stalk to `world`, hinged to `car`, in the off detent.
    pub fn insert(world: &mut PhysicsWorld, car: RigidBodyHandle, params: StalkParams) -> Stalk {
        let stop = params.detent_angle_rad * 1.25;
        let (body, _) = hinge(
            world,
            car,
            params.pivot_m,
            STALK_AXIS,
            Stalk::LENGTH_M,
            0.05,
            [-stop, stop],
        );
        Stalk { params, body }
    }

    /// The stalk's body.
    pub fn body(&self) -> RigidBodyHandle {
        self.body
    }

    /// Angle from off, rad (positive: toward left).
    pub fn angle_rad(&self, world: &PhysicsWorld) -> f64 {
        angle_about(world, self.body, STALK_AXIS)
    }

    /// The detent torque at an angle: wells at −d, 0, +d; its peak is the breakaway torque.
    pub fn detent_torque(&self, phi: f64) -> f64 {
        let d = self.params.detent_angle_rad;
        -self.params.breakaway_nm * (std::f64::consts::TAU * phi / d).sin()
    }

    /// The nearest detent: −1 right, 0 off, 1 left.
    pub fn detent(&self, world: &PhysicsWorld) -> i32 {
        (self.angle_rad(world) / self.params.detent_angle_rad)
            .round()
            .clamp(-1.0, 1.0) as i32
    }

    /// Applies the detent torque plus `applied` (a hand's, about the stalk's axis), N·m.
    pub fn apply(&self, world: &mut PhysicsWorld, applied_nm: f64) {
        let phi = self.angle_rad(world);
        let omega = world.bodies[self.body].angvel().dot(STALK_AXIS) as f64;
        let torque = applied_nm + self.detent_torque(phi) - self.params.damping_nms * omega;
        push(world, self.body, STALK_AXIS, torque);
    }
}

/// The handbrake's design.
#[derive(Clone, Debug, PartialEq)]
pub struct HandbrakeParams {
    /// Pivot in the car frame, m.
    pub pivot_m: [f64; 3],
    /// Full travel up, rad.
    pub travel_rad: f64,
    /// Spacing of the ratchet's teeth, rad.
    pub tooth_rad: f64,
    /// Return spring: torque at rest, N·m, and rate, N·m/rad (pulling the lever down).
    pub preload_nm: f64,
    /// The spring's rate, N·m/rad.
    pub rate_nm_per_rad: f64,
}

impl Default for HandbrakeParams {
    fn default() -> HandbrakeParams {
        HandbrakeParams {
            pivot_m: [0.10, -0.30, -0.05],
            travel_rad: 0.7,
            tooth_rad: 0.05,
            preload_nm: 18.0,
            rate_nm_per_rad: 38.6,
        }
    }
}

/// The handbrake lever: up (engaged) turns it about −y (its grip rises toward the driver).
#[derive(Clone, Debug)]
pub struct Handbrake {
    params: HandbrakeParams,
    body: RigidBodyHandle,
    joint: ImpulseJointHandle,
    button: bool,
    /// The tooth the pawl is in, rad: the highest the lever has passed since the button was
    /// last held. Latched, not recomputed from the angle: the limit is soft, so a lever resting
    /// on a tooth sits a little below it, and a limit taken from that angle would drop a tooth
    /// at every step.
    ratchet_rad: f64,
}

const HANDBRAKE_AXIS: Vector = Vector::NEG_Y;

impl Handbrake {
    /// From the pivot to the middle of the grip, m.
    pub const LENGTH_M: f64 = 0.3;
}

impl Handbrake {
    /// Adds the handbrake to `world`, hinged to `car`, lowered.
    pub fn insert(
        world: &mut PhysicsWorld,
        car: RigidBodyHandle,
        params: HandbrakeParams,
    ) -> Handbrake {
        let (body, joint) = hinge(
            world,
            car,
            params.pivot_m,
            HANDBRAKE_AXIS,
            Handbrake::LENGTH_M,
            0.4,
            [0.0, params.travel_rad],
        );
        Handbrake {
            params,
            body,
            joint,
            button: false,
            ratchet_rad: 0.0,
        }
    }

    /// The lever's body.
    pub fn body(&self) -> RigidBodyHandle {
        self.body
    }

    /// Angle up from lowered, rad.
    pub fn angle_rad(&self, world: &PhysicsWorld) -> f64 {
        angle_about(world, self.body, HANDBRAKE_AXIS)
    }

    /// Holds or lets go of the release button.
    pub fn set_button(&mut self, pressed: bool) {
        self.button = pressed;
    }

    /// The tooth the ratchet holds the lever at, rad (0 with the button held).
    pub fn ratchet_rad(&self) -> f64 {
        self.ratchet_rad
    }

    /// Applies the return spring plus `applied` (a hand's, positive pulling up), N·m, and moves
    /// the ratchet: without the button the lower limit is the highest tooth passed; the button
    /// lets the pawl go (the limit falls to 0).
    pub fn apply(&mut self, world: &mut PhysicsWorld, applied_nm: f64) {
        let phi = self.angle_rad(world);
        self.ratchet_rad = if self.button {
            0.0
        } else {
            let passed = (phi / self.params.tooth_rad).floor().max(0.0) * self.params.tooth_rad;
            self.ratchet_rad.max(passed)
        };
        let lower = self.ratchet_rad;
        if let Some(joint) = world.impulse_joints.get_mut(self.joint, true) {
            joint.data.set_limits(
                JointAxis::AngX,
                [lower as Real, self.params.travel_rad as Real],
            );
        }
        let spring = self.params.preload_nm + self.params.rate_nm_per_rad * phi.max(0.0);
        let omega = world.bodies[self.body].angvel().dot(HANDBRAKE_AXIS) as f64;
        push(
            world,
            self.body,
            HANDBRAKE_AXIS,
            applied_nm - spring - 0.05 * omega,
        );
    }
}
