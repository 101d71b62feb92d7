//! Pedals: accelerator, brake and clutch. Each is an arm hinged at a pivot under the dashboard
//! (a revolute impulse joint about the car's lateral axis), slanting down and back toward the
//! driver, with a pad at its end square to the arm that the foot presses forward by contact, a return spring with a preload (it rests against its stop until the foot's torque
//! exceeds the preload) and a rate, travel limits, and per kind a progressive force curve
//! (brake) or a bite point (clutch).

use rapier3d::prelude::*;

/// Which pedal.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PedalKind {
    /// Accelerator: linear spring.
    Accelerator,
    /// Brake: progressive spring (cubic term).
    Brake,
    /// Clutch: linear spring, with a bite point.
    Clutch,
}

impl PedalKind {
    /// Every pedal, in the order the cockpit keeps them (`kind as usize` indexes it).
    pub const ALL: [PedalKind; 3] = [PedalKind::Accelerator, PedalKind::Brake, PedalKind::Clutch];

    /// The pedal's name in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            PedalKind::Accelerator => "accelerator",
            PedalKind::Brake => "brake",
            PedalKind::Clutch => "clutch",
        }
    }
}

/// Design parameters of a pedal, SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct PedalParams {
    /// Which pedal.
    pub kind: PedalKind,
    /// The pivot in the car frame, m.
    pub pivot_m: [f64; 3],
    /// From the pivot to the pad face's centre, m.
    pub arm_length_m: f64,
    /// The arm's slant at rest: its angle from straight down, back toward the driver, rad.
    /// Pressing turns it forward; the pad's face is square to the arm, so a foot pushing
    /// along the pad's normal turns the pedal without sliding.
    pub arm_angle_rad: f64,
    /// Full travel, rad.
    pub travel_rad: f64,
    /// Spring torque at rest (against the stop), N·m.
    pub preload_nm: f64,
    /// Spring rate, N·m/rad.
    pub rate_nm_per_rad: f64,
    /// Brake only: cubic term of the spring, N·m/rad³ (0 for the others).
    pub progressive_nm_per_rad3: f64,
    /// Clutch only: where it bites, as a fraction of full travel from the top.
    pub bite_fraction: f64,
    /// Mass of the pedal arm and pad, kg.
    pub mass_kg: f64,
    /// Viscous damping of the hinge, N·m per rad/s (keeps the pad from ringing on its spring).
    pub damping_nms: f64,
}

impl PedalParams {
    /// The defaults of a compact car's pedal of this kind (as in `compact_car.toml`).
    pub fn default_for(kind: PedalKind) -> PedalParams {
        let (y, preload, rate, cubic, travel) = match kind {
            PedalKind::Accelerator => (-0.13, 4.86, 12.2, 0.0, 0.30),
            PedalKind::Brake => (0.0, 5.3, 50.0, 1320.0, 0.25),
            PedalKind::Clutch => (0.15, 18.5, 17.8, 0.0, 0.35),
        };
        PedalParams {
            kind,
            pivot_m: [0.626, y, -0.36],
            arm_length_m: 0.22,
            arm_angle_rad: 0.771,
            travel_rad: travel,
            preload_nm: preload,
            rate_nm_per_rad: rate,
            progressive_nm_per_rad3: cubic,
            bite_fraction: if kind == PedalKind::Clutch { 0.55 } else { 0.0 },
            mass_kg: 0.6,
            damping_nms: 0.5,
        }
    }

    /// The arm's own weight's torque about the pivot at angle `phi` (rad from rest) under
    /// standard gravity, positive pressing (the pad, where the mass is, swings toward hanging
    /// straight down), N·m.
    pub fn weight_torque(&self, phi: f64) -> f64 {
        self.mass_kg * 9.81 * self.arm_length_m * (self.arm_angle_rad - phi).sin()
    }

    /// The spring's torque against pressing at angle `phi` (rad from rest), N·m.
    pub fn spring_torque(&self, phi: f64) -> f64 {
        let phi = phi.max(0.0);
        self.preload_nm + self.rate_nm_per_rad * phi + self.progressive_nm_per_rad3 * phi.powi(3)
    }
}

/// Half the pad plate's thickness, m.
const PAD_HALF_THICKNESS_M: Real = 0.01;

/// A pedal in a world.
#[derive(Clone, Debug)]
pub struct Pedal {
    params: PedalParams,
    body: RigidBodyHandle,
    joint: ImpulseJointHandle,
}

/// The lateral axis every pedal turns about: a positive turn about −y takes a pad below the
/// pivot forward (+x), which is pressing.
const AXIS: Vector = Vector::NEG_Y;

impl Pedal {
    /// Adds the pedal to `world`, hinged to `car`, resting against its stop.
    pub fn insert(world: &mut PhysicsWorld, car: RigidBodyHandle, params: PedalParams) -> Pedal {
        let [x, y, z] = params.pivot_m;
        let pivot = Vector::new(x as Real, y as Real, z as Real);
        let l = params.arm_length_m as Real;
        // In its own frame the arm hangs along −z from the pivot; at rest that frame is turned
        // back by the arm's slant.
        let rest = Pedal::rest_rotation(&params);
        let body = world.insert_body(
            RigidBodyBuilder::dynamic()
                .pose(Pose::from_parts(pivot, rest))
                .additional_mass_properties(MassProperties::new(
                    Vector::new(0.0, 0.0, -l),
                    params.mass_kg as Real,
                    Vector::splat(0.002),
                ))
                .can_sleep(false),
        );
        // The pad: a plate whose face toward the driver (−x in the arm's frame) is at the arm's
        // end.
        world.insert_collider(
            ColliderBuilder::cuboid(PAD_HALF_THICKNESS_M, 0.04, 0.05)
                .density(0.0)
                .friction(0.9)
                // A rubber pad grips a shoe at its own friction, not the average with the
                // robot's default 0.5 (which let a foot pushing a clutch to the floor slide
                // down the pad: measured 2 cm, the pedal stopping at 0.96 of its travel).
                .friction_combine_rule(CoefficientCombineRule::Max)
                .position(Pose::from_translation(Vector::new(
                    PAD_HALF_THICKNESS_M,
                    0.0,
                    -l,
                ))),
            Some(body),
        );
        let mut joint = RevoluteJointBuilder::new(AXIS)
            .local_anchor1(pivot)
            .local_anchor2(Vector::ZERO)
            .limits([0.0, params.travel_rad as Real])
            .contacts_enabled(false)
            .build();
        // Zero angle at the slanted rest, not at hanging straight down.
        let frame1 = joint.data.local_frame1;
        joint
            .data
            .set_local_frame1(Pose::from_parts(frame1.translation, rest * frame1.rotation));
        let joint = world.insert_impulse_joint(car, body, joint);
        Pedal {
            params,
            body,
            joint,
        }
    }

    fn rest_rotation(params: &PedalParams) -> Rotation {
        // About +y by the slant takes the hanging arm's end back toward the driver.
        Rotation::from_rotation_y(params.arm_angle_rad as Real)
    }

    /// The pad face's centre at rest and its normal toward the driver, in the car frame: where
    /// a foot comes to press it.
    pub fn rest_pad_face(&self) -> (Vector, Vector) {
        let [x, y, z] = self.params.pivot_m;
        let pivot = Vector::new(x as Real, y as Real, z as Real);
        let rest = Pedal::rest_rotation(&self.params);
        let l = self.params.arm_length_m as Real;
        (
            pivot + rest * Vector::new(0.0, 0.0, -l),
            rest * Vector::NEG_X,
        )
    }

    /// The parameters.
    pub fn params(&self) -> &PedalParams {
        &self.params
    }

    /// The pedal's body.
    pub fn body(&self) -> RigidBodyHandle {
        self.body
    }

    /// The hinge.
    pub fn joint(&self) -> ImpulseJointHandle {
        self.joint
    }

    /// Angle from rest, rad (positive pressed).
    pub fn angle_rad(&self, world: &PhysicsWorld) -> f64 {
        let relative =
            Pedal::rest_rotation(&self.params).inverse() * *world.bodies[self.body].rotation();
        let (axis, angle) = relative.to_axis_angle();
        angle as f64 * (axis.dot(AXIS) as f64).signum()
    }

    /// Travel as a fraction of full travel.
    pub fn travel(&self, world: &PhysicsWorld) -> f64 {
        (self.angle_rad(world) / self.params.travel_rad).clamp(0.0, 1.0)
    }

    /// Clutch: how engaged it is, 1 fully up (engaged) to 0 past the bite point pressed
    /// (a smooth step over ±10 % of travel around the bite point).
    pub fn engagement(&self, world: &PhysicsWorld) -> f64 {
        let t = self.travel(world);
        let (b, w) = (self.params.bite_fraction, 0.1);
        let s = ((b + w - t) / (2.0 * w)).clamp(0.0, 1.0);
        s * s * (3.0 - 2.0 * s)
    }

    /// The pad's centre in the car frame now, m.
    pub fn pad_position(&self, world: &PhysicsWorld) -> Vector {
        world.bodies[self.body]
            .position()
            .transform_point(Vector::new(0.0, 0.0, -self.params.arm_length_m as Real))
    }

    /// Applies the spring's torque plus `applied` (a test's or a foot's torque about the
    /// pivot, positive pressing), N·m; call before each step.
    pub fn apply(&self, world: &mut PhysicsWorld, applied_nm: f64) {
        let phi = self.angle_rad(world);
        let omega = world.bodies[self.body].angvel().dot(AXIS) as f64;
        let torque = applied_nm - self.params.spring_torque(phi) - self.params.damping_nms * omega;
        let body = &mut world.bodies[self.body];
        body.reset_torques(false);
        body.add_torque(AXIS * torque as Real, true);
    }
}
