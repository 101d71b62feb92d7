//! The seated world: REEM-C in the driver's seat of the whole cockpit (the wheel, the three
//! pedals, the gear lever, the stalk, the handbrake), a world you give commands to and read
//! back, one 1 kHz physics step at a time.
//!
//! - [`SeatedWorld`] owns Rapier's world, its time step, its time and the car body's motion
//!   (an optional [`Disturbance`]); [`SeatedWorld::step`] advances it one step and reports the
//!   grasps that slipped.
//! - Hands (`hands.rs`): [`SeatedWorld::grasp`] / [`SeatedWorld::release`] a rim point,
//!   [`SeatedWorld::command_hand`] a task-space target, [`SeatedWorld::control_hands`] at the
//!   control rate, [`SeatedWorld::reach`] a point's reachability. Handles (`handles.rs`):
//!   [`SeatedWorld::grasp_handle`] the lever's knob, the stalk's tip or the handbrake's grip,
//!   [`SeatedWorld::held`], [`SeatedWorld::set_handbrake_button`], and the mechanisms'
//!   readings (gear, stalk detent, handbrake on). Feet (`feet.rs`): [`SeatedWorld::command_pedal`],
//!   [`SeatedWorld::control_feet`], pressing by contact.
//! - Readings (`reading.rs`): hand poses, grasps and their forces, the squeeze between the
//!   hands, pedal contact, a bit-exact state hash.
//! - The car frame's loads (`car_frame.rs`, [`car_frame_loads`]), the errors (`error.rs`), the
//!   [`Side`] and [`Limb`] the commands and errors name (`limb.rs`), the options
//!   (`config.rs`, [`WorldConfig`]).
//!
//! Not here: what to do with the world. A run that drives it (the wheel turning of
//! `chauffeur sim`) is in [`crate::runs`], on this public API only; the world knows nothing of
//! grammars, terminals or bindings.
//!
//! A world that cannot be set up, or a step that goes unstable, fails with a [`WorldError`]:
//! its [`kind`](WorldError::kind) ([`WorldErrorKind`]) says what happened, its accessors which
//! body, limb, link or time, its `Display` the whole sentence.

use crate::cockpit::{CockpitConfig, GearLever, Handbrake, Pedal, PedalKind, Stalk, Wheel};
use crate::disturbance::Disturbance;
use crate::robot::{
    Chain, Kinematics, RobotBody, DEFAULT_DAMPING, DEFAULT_STIFFNESS, TORSO_JOINTS,
};
use crate::vehicle::{Controls, Vehicle, VehicleState};
use car_frame::{apply_car_motion, CarMotion};
use rapier3d::na::{Isometry3, Translation3, UnitQuaternion, Vector3 as NaVector};
use rapier3d::prelude::*;
use std::collections::HashMap;

mod car_frame;
mod config;
mod error;
mod feet;
mod handles;
mod hands;
mod limb;
mod reading;

pub use car_frame::{car_frame_loads, FRAME_WAKE_MPS2};
pub use config::WorldConfig;
use error::Detail;
pub use error::{GraspError, GraspErrorKind, WorldError, WorldErrorKind, GRAB_CAPTURE_M};
pub use feet::foot_for;
use feet::Foot;
pub use handles::{Handle, Held, StalkDetent};
use hands::Hand;
pub use hands::{HandTarget, Reach};
pub use limb::{Limb, Side};
pub use reading::{impulse_joint_force, substep_dt, substeps};

/// A grasp that broke.
#[derive(Clone, Debug, PartialEq)]
pub struct Slip {
    /// When: the time at the start of the step it broke in, s.
    pub time_s: f64,
    /// Which hand.
    pub side: Side,
    /// The force through the grasp when it broke, N.
    pub force_n: f64,
    /// What it held: the rim (at the angle of the rim point it held, as the driver saw it when
    /// it broke) or a handle.
    pub held: Held,
}

/// The seated robot in the whole cockpit, its hands resting on the rim at 9 and 3 o'clock (not
/// yet grasping it) and its feet resting off the clutch and the accelerator: the world of
/// `chauffeur sim` and of the `step` benchmark.
pub struct SeatedWorld {
    /// Rapier's world.
    pub world: PhysicsWorld,
    /// The steering wheel.
    pub wheel: Wheel,
    /// The robot's bodies and motors.
    pub body: RobotBody,
    /// The gear lever.
    pub lever: GearLever,
    /// The turn-signal stalk.
    pub stalk: Stalk,
    /// The handbrake.
    pub handbrake: Handbrake,
    /// The hands, in [`Side::ALL`] order.
    hands: [Hand; 2],
    /// The feet, in [`Side::ALL`] order.
    feet: [Foot; 2],
    /// The pedals, in [`PedalKind::ALL`] order.
    pedals: Vec<Pedal>,
    cockpit: CockpitConfig,
    /// The seated configuration the world started in: the joints outside a limb's chain when
    /// its IK solves.
    posture: HashMap<String, f64>,
    pelvis_iso: Isometry3<f64>,
    kinematics: Kinematics,
    /// The car frame's origin relative to the body's reference point (the cockpit's
    /// `seat.position_in_body_m`).
    origin_in_body: Vector,
    disturbance: Option<Disturbance>,
    /// The car, when it is driven (see [`WorldConfig::vehicle`]).
    vehicle: Option<Vehicle>,
    grip_strength_n: f64,
    /// How many steps a force above the grip must last for the grasp to break.
    slip_steps: u64,
    /// The length of one of Rapier's substeps, s (see [`substep_dt`]): fixed once the world is
    /// built.
    substep_s: Real,
    /// Steps taken; the time is `steps × dt`, not a running sum, so that it is exact.
    steps: u64,
    dt: f64,
    /// The internal force between the hands through the rim over the last step, N, when both
    /// held it.
    squeeze_n: Option<f64>,
    /// Whether the handbrake's release button is held in (only while a hand holds the grip).
    handbrake_button_in: bool,
}

/// A point on the rim in the car frame at `phi` (rad from the top as the driver sees it,
/// positive left).
fn rim_point(config: &CockpitConfig, phi: f64) -> NaVector<f64> {
    let w = &config.wheel;
    let axis = Wheel::column_axis(w.column_tilt_deg);
    let axis = NaVector::new(axis.x as f64, axis.y as f64, axis.z as f64);
    let left = NaVector::new(0.0, 1.0, 0.0);
    let up = (NaVector::z() - axis * NaVector::z().dot(&axis)).normalize();
    let centre = NaVector::from(w.centre_m);
    centre + (up * phi.cos() + left * phi.sin()) * w.rim_radius_m
}

fn to_na(v: Vector) -> NaVector<f64> {
    NaVector::new(v.x as f64, v.y as f64, v.z as f64)
}

/// Moves a limb's joint targets `q` toward an IK solution, each by at most its velocity limit
/// over `period_s`, and records them in `targets`; whether any moved.
fn step_toward(
    body: &RobotBody,
    chain: &Chain,
    q: &mut [f64],
    solution: &[f64],
    period_s: f64,
    targets: &mut HashMap<String, f64>,
) -> bool {
    let mut moved = false;
    for (i, name) in chain.joint_names().iter().enumerate() {
        let limit = body.joint(name).map_or(1.0, |j| j.velocity_rad_s) * period_s;
        let next = q[i] + (solution[i] - q[i]).clamp(-limit, limit);
        moved |= (next - q[i]).abs() > 1e-9;
        q[i] = next;
        targets.insert(name.clone(), next);
    }
    moved
}

impl SeatedWorld {
    /// Seats the robot: solves both hands onto the rim at 9 and 3 o'clock and the feet to rest
    /// just off the clutch and the accelerator, and places every joint there, motors holding
    /// it. The hands rest on the rim without grasping it: [`SeatedWorld::grasp`] takes it.
    /// Fails, naming the limb, if a hand's rim point or a foot's pad cannot be reached, or if
    /// the robot lacks a link or joint the cockpit needs.
    ///
    /// The world is the car's frame: a disturbance in `config` moves it, and
    /// [`SeatedWorld::step`] applies the loads that motion puts on every body.
    pub fn new(
        cockpit: &CockpitConfig,
        robot: &urdf_rs::Robot,
        kinematics: &Kinematics,
        config: &WorldConfig,
    ) -> Result<SeatedWorld, WorldError> {
        let dt = config.step_s;
        if !(dt > 0.0 && dt <= crate::cockpit::MAX_STEP_S)
            || config.solver_iterations == 0
            || config.pgs_iterations == 0
        {
            return Err(WorldError::new(Detail::BadStep {
                step_s: dt,
                solver_iterations: config.solver_iterations,
                pgs_iterations: config.pgs_iterations,
            }));
        }
        if let Some((field, value, range)) = config.vehicle.as_ref().and_then(|v| v.out_of_range())
        {
            return Err(WorldError::new(Detail::BadVehicle {
                field,
                value,
                range,
            }));
        }
        let mut world = PhysicsWorld::new();
        world.gravity = car_frame::STANDARD_GRAVITY;
        world.integration_parameters.dt = dt as Real;
        let car = world.insert_body(RigidBodyBuilder::fixed());
        let mut wheel_params = cockpit.wheel.clone();
        let vehicle = config.vehicle.as_ref().map(|setup| {
            // The tyres' aligning torque replaces the wheel's speed-scaled centring (its
            // parked part stays).
            wheel_params.road_speed_mps = 0.0;
            setup.in_cockpit(cockpit).build(dt)
        });
        let wheel = Wheel::insert(&mut world, car, wheel_params);
        let pedals: Vec<Pedal> = PedalKind::ALL
            .into_iter()
            .map(|kind| Pedal::insert(&mut world, car, cockpit.pedal(kind).clone()))
            .collect();
        let lever = GearLever::insert(&mut world, car, cockpit.gear_lever.clone());
        let stalk = Stalk::insert(&mut world, car, cockpit.stalk.clone());
        let handbrake = Handbrake::insert(&mut world, car, cockpit.handbrake.clone());
        let [px, py, pz] = cockpit.seat.pelvis_m;
        let pelvis = Pose::from_parts(
            Vector::new(px as Real, py as Real, pz as Real),
            Rotation::from_rotation_z(cockpit.seat.yaw_deg.to_radians() as Real),
        );
        world.integration_parameters.num_solver_iterations = config.solver_iterations;
        world.integration_parameters.num_internal_pgs_iterations = config.pgs_iterations;
        let locked: HashMap<String, f64> = if config.lock_torso {
            TORSO_JOINTS.iter().map(|j| (j.to_string(), 0.0)).collect()
        } else {
            HashMap::new()
        };
        let body = RobotBody::insert_with_locked(&mut world, robot, pelvis, &locked)
            .map_err(|reason| WorldError::new(Detail::CannotSeat { reason }))?;
        // Seated: thighs forward, knees bent (PAL's chair_sit), torso upright.
        let mut posture: HashMap<String, f64> = HashMap::new();
        for side in Side::ALL {
            posture.insert(format!("leg_{side}_3_joint"), -1.1);
            posture.insert(format!("leg_{side}_4_joint"), 1.2);
        }
        let pelvis_iso = Isometry3::from_parts(
            Translation3::new(px, py, pz),
            UnitQuaternion::from_euler_angles(0.0, 0.0, cockpit.seat.yaw_deg.to_radians()),
        );
        let hands = [
            Hand::seat(
                Side::Left,
                cockpit,
                kinematics,
                &mut posture,
                &pelvis_iso,
                &body,
            )?,
            Hand::seat(
                Side::Right,
                cockpit,
                kinematics,
                &mut posture,
                &pelvis_iso,
                &body,
            )?,
        ];
        let feet = [
            Foot::seat(
                Side::Left,
                &pedals,
                kinematics,
                &mut posture,
                &pelvis_iso,
                &body,
            )?,
            Foot::seat(
                Side::Right,
                &pedals,
                kinematics,
                &mut posture,
                &pelvis_iso,
                &body,
            )?,
        ];
        body.set_configuration(&mut world, &posture);
        body.set_targets(&mut world, &posture, DEFAULT_STIFFNESS, DEFAULT_DAMPING);
        let substep_s = substep_dt(&world);
        Ok(SeatedWorld {
            world,
            wheel,
            body,
            lever,
            stalk,
            handbrake,
            hands,
            feet,
            pedals,
            cockpit: cockpit.clone(),
            posture,
            pelvis_iso,
            kinematics: kinematics.clone(),
            origin_in_body: {
                let [x, y, z] = cockpit.seat.position_in_body_m;
                Vector::new(x as Real, y as Real, z as Real)
            },
            disturbance: config.disturbance.clone(),
            vehicle,
            grip_strength_n: config.grip_strength_n,
            slip_steps: (config.slip_time_s / dt).round() as u64 + 1,
            substep_s,
            steps: 0,
            dt,
            squeeze_n: None,
            handbrake_button_in: false,
        })
    }

    /// The time step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The simulated time, s: the steps taken times the time step.
    pub fn t(&self) -> f64 {
        self.steps as f64 * self.dt
    }

    /// The physics steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The car body's motion the world is simulated in, if any.
    pub fn disturbance(&self) -> Option<&Disturbance> {
        self.disturbance.as_ref()
    }

    /// The cockpit the world was built from.
    pub fn cockpit(&self) -> &CockpitConfig {
        &self.cockpit
    }

    /// The driven car's state after the last step, if the car is driven.
    pub fn vehicle(&self) -> Option<&VehicleState> {
        self.vehicle.as_ref().map(|v| v.state())
    }

    /// The driven car's specification, if the car is driven.
    pub fn vehicle_spec(&self) -> Option<&crate::vehicle::VehicleSpec> {
        self.vehicle.as_ref().map(|v| v.spec())
    }

    /// What the cockpit's mechanisms do to the car now: each pedal's travel, the lever's gear,
    /// the handbrake's angle over its full travel and the wheel's angle.
    pub fn vehicle_controls(&self) -> Controls {
        let handbrake = self.handbrake_angle_rad() / self.cockpit.handbrake.travel_rad;
        Controls {
            throttle: self.pedal(PedalKind::Accelerator).travel(&self.world),
            brake: self.pedal(PedalKind::Brake).travel(&self.world),
            clutch: self.pedal(PedalKind::Clutch).travel(&self.world),
            gear: self.gear(),
            handbrake: handbrake.clamp(0.0, 1.0),
            steering_wheel_rad: self.wheel_angle_rad(),
        }
    }

    /// One physics step from [`SeatedWorld::t`]: every body's user forces cleared, the
    /// mechanisms' own torques (the wheel's friction and centring, the pedals' springs, the
    /// lever's gates and detents, the stalk's detents, the handbrake's ratchet), the loads of
    /// the car body's motion if there is a disturbance (see [`car_frame_loads`]), Rapier, the
    /// wheel's unwrapped angle, then each grasp's force read and the grasps broken that held a
    /// force above the grip for the slip time (returned), and the time advanced.
    ///
    /// Fails if a body's state is then not finite or moves faster than anything in a cockpit
    /// can (see [`SeatedWorld::check_stable`]).
    pub fn step(&mut self) -> Result<Vec<Slip>, WorldError> {
        let t = self.t();
        for (_, body) in self.world.bodies.iter_mut() {
            if body.user_force() != Vector::ZERO || body.user_torque() != Vector::ZERO {
                body.reset_forces(false);
                body.reset_torques(false);
            }
        }
        let mut steering_torque_nm = 0.0;
        let mut motion = None;
        if self.vehicle.is_some() {
            let controls = self.vehicle_controls();
            if let Some(vehicle) = &mut self.vehicle {
                let state = vehicle.step(&controls);
                steering_torque_nm = state.steering_torque_nm;
                motion = Some(CarMotion::of_vehicle(state));
            }
        }
        self.wheel.apply(&mut self.world, steering_torque_nm);
        for pedal in &self.pedals {
            pedal.apply(&mut self.world, 0.0);
        }
        self.lever.apply(&mut self.world, 0.0, 0.0);
        self.stalk.apply(&mut self.world, 0.0);
        self.handbrake.apply(&mut self.world, 0.0);
        match (motion, &self.disturbance) {
            (Some(motion), Some(disturbance)) => apply_car_motion(
                &mut self.world,
                &motion.plus(disturbance, t),
                self.origin_in_body,
            ),
            (Some(motion), None) => apply_car_motion(&mut self.world, &motion, self.origin_in_body),
            (None, Some(disturbance)) => {
                car_frame_loads(&mut self.world, disturbance, t, self.origin_in_body)
            }
            (None, None) => {}
        }
        self.body.watch_limits(&mut self.world, self.dt);
        self.world.step();
        self.wheel.update(&self.world);
        let slips = self.read_grasps(t);
        self.steps += 1;
        self.check_stable()?;
        Ok(slips)
    }

    /// The name of a body of this world: a robot link or a mechanism.
    pub fn body_name(&self, handle: RigidBodyHandle) -> String {
        if let Some(link) = self.body.link_name(handle) {
            return link.to_string();
        }
        if let Some(kind) = PedalKind::ALL
            .into_iter()
            .find(|&kind| self.pedal(kind).body() == handle)
        {
            return format!("{} pedal", kind.name());
        }
        let mechanisms = [
            (self.wheel.body(), "steering wheel"),
            (self.lever.body(), "gear lever"),
            (self.stalk.body(), "turn-signal stalk"),
            (self.handbrake.body(), "handbrake"),
        ];
        mechanisms
            .iter()
            .find(|(h, _)| *h == handle)
            .map_or_else(|| "car body".to_string(), |(_, name)| name.to_string())
    }

    /// Fails, naming the body, its position and its velocities and the time reached, if any
    /// body's state is not finite or moves faster than anything in a cockpit can (50 m/s,
    /// 200 rad/s): an unstable step. [`SeatedWorld::step`] checks it after every step.
    pub fn check_stable(&self) -> Result<(), WorldError> {
        for (handle, body) in self.world.bodies.iter() {
            let (p, v, w) = (body.translation(), body.linvel(), body.angvel());
            let finite = p.is_finite() && v.is_finite() && w.is_finite();
            if !finite || v.length() > 50.0 || w.length() > 200.0 {
                return Err(WorldError::new(Detail::Unstable {
                    body: self.body_name(handle),
                    time_s: self.t(),
                    position: p,
                    linvel: v,
                    angvel: w,
                }));
            }
        }
        Ok(())
    }

    /// A pedal of the cockpit.
    pub fn pedal(&self, kind: PedalKind) -> &Pedal {
        &self.pedals[kind as usize]
    }

    /// A point on the rim now, car frame, m: `rim_angle_rad` from the top as the driver sees it,
    /// positive left (the point a hand grasps, or is sent to, at that angle).
    pub fn rim_point(&self, rim_angle_rad: f64) -> NaVector<f64> {
        rim_point(&self.cockpit, rim_angle_rad)
    }

    /// Where the seated robot's hand rests on the rim, rad as the driver sees it: 9 o'clock
    /// (π/2) for the left, 3 o'clock (−π/2) for the right.
    pub fn seated_rim_angle(side: Side) -> f64 {
        hands::seated_rim_angle(side)
    }
}
