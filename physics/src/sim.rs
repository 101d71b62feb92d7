//! The wheel-turning run of `chauffeur sim`: the seated robot holds the wheel with both hands
//! and turns it back and forth (±90° at 0.25 Hz by default) by hand-position IK at the control
//! rate, the physics at 1 kHz; grasps are ball joints between each hand's grasping point and
//! the rim (impulse joints: two hands on one wheel close a kinematic loop), each breaking when
//! the force through it stays above the grip strength for a set time.

use crate::cockpit::{CockpitConfig, Wheel};
use crate::disturbance::Disturbance;
use crate::robot::{
    solve, Chain, IkConfig, Kinematics, RobotBody, DEFAULT_DAMPING, DEFAULT_STIFFNESS,
};
use rapier3d::na::{Isometry3, Translation3, UnitQuaternion, Vector3 as NaVector};
use rapier3d::prelude::*;
use std::collections::HashMap;
use std::hash::{Hash, Hasher};

/// Options of the run.
#[derive(Clone, Debug)]
pub struct SimConfig {
    /// Simulated time, s.
    pub seconds: f64,
    /// Amplitude of the wheel's motion, degrees.
    pub amplitude_deg: f64,
    /// Frequency of the motion, Hz.
    pub frequency_hz: f64,
    /// Control (IK) rate, Hz; the physics runs at 1 kHz.
    pub control_hz: f64,
    /// Force above which a grasp starts to slip, N.
    pub grip_strength_n: f64,
    /// How long the force must stay above the grip strength before the grasp breaks, s.
    pub slip_time_s: f64,
    /// The car body's motion and inertial loads, if any (see [`crate::disturbance`]).
    pub disturbance: Option<Disturbance>,
    /// Rapier's solver iterations per step (its default is 4); the step's cost is about
    /// proportional to them.
    pub solver_iterations: usize,
}

impl Default for SimConfig {
    fn default() -> SimConfig {
        SimConfig {
            seconds: 8.0,
            amplitude_deg: 90.0,
            frequency_hz: 0.25,
            control_hz: 100.0,
            grip_strength_n: 150.0,
            slip_time_s: 0.05,
            disturbance: None,
            solver_iterations: 4,
        }
    }
}

/// A grasp that broke.
#[derive(Clone, Debug, PartialEq)]
pub struct Slip {
    /// When, s.
    pub time_s: f64,
    /// Which hand (`left` or `right`).
    pub hand: String,
    /// The force through the grasp when it broke, N.
    pub force_n: f64,
}

/// What a run measured.
#[derive(Clone, Debug, PartialEq)]
pub struct SimSummary {
    /// Physics steps.
    pub steps: usize,
    /// Wall-clock time of the stepping loop, s.
    pub wall_s: f64,
    /// Wall-clock per step, µs.
    pub us_per_step: f64,
    /// RMS of the wheel angle's error against the commanded angle, degrees.
    pub wheel_rms_error_deg: f64,
    /// Largest such error, degrees.
    pub wheel_max_error_deg: f64,
    /// Largest internal force between the hands through the rim, N.
    pub max_squeeze_force_n: f64,
    /// Grasps that broke.
    pub grasp_slips: Vec<Slip>,
    /// Largest IK position residual over the run, m.
    pub max_ik_residual_m: f64,
    /// A hash of every body's state at the end (bit-exact), for determinism checks.
    pub state_hash: u64,
}

/// Why a run could not be done.
#[derive(Clone, Debug, PartialEq)]
pub struct SimError {
    /// What went wrong, with when and where.
    pub message: String,
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for SimError {}

fn error(message: impl Into<String>) -> SimError {
    SimError {
        message: message.into(),
    }
}

struct Hand {
    side: &'static str,
    chain: Chain,
    /// The hand's place on the rim at zero wheel angle, rad from the top, positive left.
    rim_angle: f64,
    q: Vec<f64>,
    grasp: Option<ImpulseJointHandle>,
    over_since: Option<f64>,
    palm: RigidBodyHandle,
}

/// A point on the rim in the car frame, for the wheel turned by `theta` (positive left).
fn rim_point(config: &CockpitConfig, phi: f64) -> NaVector<f64> {
    let w = &config.wheel;
    let axis = Wheel::column_axis(w.column_tilt_deg);
    let axis = NaVector::new(axis.x as f64, axis.y as f64, axis.z as f64);
    let left = NaVector::new(0.0, 1.0, 0.0);
    let up = (NaVector::z() - axis * NaVector::z().dot(&axis)).normalize();
    let centre = NaVector::from(w.centre_m);
    centre + (up * phi.cos() + left * phi.sin()) * w.rim_radius_m
}

const GRASP_OFFSET: [f64; 3] = [0.13, 0.02, 0.0];

/// The seated robot with both hands on the wheel, ready to step: the world of `chauffeur sim`
/// and of the `step` benchmark.
pub struct WheelSim {
    /// Rapier's world.
    pub world: PhysicsWorld,
    /// The steering wheel.
    pub wheel: Wheel,
    /// The robot's bodies and motors.
    pub body: RobotBody,
    hands: Vec<Hand>,
    posture: HashMap<String, f64>,
    pelvis_iso: Isometry3<f64>,
    /// The car body (kinematic with a moving base, fixed otherwise).
    car: RigidBodyHandle,
    /// The pelvis in the car frame.
    pelvis: Pose,
}

impl WheelSim {
    /// Seats the robot, solves both hands onto the rim at 9 and 3 o'clock, places the arms there
    /// and grabs. Fails, naming the hand, if a grab point cannot be reached.
    pub fn new(
        cockpit: &CockpitConfig,
        robot: &urdf_rs::Robot,
        kinematics: &Kinematics,
    ) -> Result<WheelSim, SimError> {
        WheelSim::build(cockpit, robot, kinematics, false)
    }

    /// Like [`WheelSim::new`], with the car body and the pelvis kinematic so that
    /// [`WheelSim::disturb`] can move them. (Kept apart because kinematic roots cost Rapier
    /// about 70 % more per step: 340 against 200 µs measured.)
    pub fn with_moving_base(
        cockpit: &CockpitConfig,
        robot: &urdf_rs::Robot,
        kinematics: &Kinematics,
    ) -> Result<WheelSim, SimError> {
        WheelSim::build(cockpit, robot, kinematics, true)
    }

    fn build(
        cockpit: &CockpitConfig,
        robot: &urdf_rs::Robot,
        kinematics: &Kinematics,
        moving_base: bool,
    ) -> Result<WheelSim, SimError> {
        let dt = 0.001;
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -9.81);
        world.integration_parameters.dt = dt as Real;
        let car = world.insert_body(if moving_base {
            RigidBodyBuilder::kinematic_position_based()
        } else {
            RigidBodyBuilder::fixed()
        });
        let wheel = Wheel::insert(&mut world, car, cockpit.wheel.clone());
        let [px, py, pz] = cockpit.seat.pelvis_m;
        let pelvis = Pose::from_parts(
            Vector::new(px as Real, py as Real, pz as Real),
            Rotation::from_rotation_z(cockpit.seat.yaw_deg.to_radians() as Real),
        );
        let body = RobotBody::insert(&mut world, robot, pelvis);
        if moving_base {
            body.make_pelvis_kinematic(&mut world);
        }
        // Seated: thighs forward, knees bent (PAL's chair_sit), torso upright.
        let mut posture: HashMap<String, f64> = HashMap::new();
        for side in ["left", "right"] {
            posture.insert(format!("leg_{side}_3_joint"), -1.1);
            posture.insert(format!("leg_{side}_4_joint"), 1.2);
        }
        let pelvis_iso = Isometry3::from_parts(
            Translation3::new(px, py, pz),
            UnitQuaternion::from_euler_angles(0.0, 0.0, cockpit.seat.yaw_deg.to_radians()),
        );
        let ik = IkConfig::default();
        let anchor = [0.344, 0.578, -0.366, 1.699, 0.077, -0.238, 0.023];
        let mut hands = Vec::new();
        for (side, rim_angle) in [
            ("left", std::f64::consts::FRAC_PI_2),
            ("right", -std::f64::consts::FRAC_PI_2),
        ] {
            let chain = kinematics
                .chain(
                    &format!("arm_{side}_1_joint"),
                    &format!("hand_{side}_grasping_frame"),
                )
                .map_err(error)?;
            let target_car = rim_point(cockpit, rim_angle);
            let target = pelvis_iso.inverse()
                * Isometry3::from_parts(Translation3::from(target_car), UnitQuaternion::identity());
            let solution =
                solve(kinematics, &chain, &posture, &target, &anchor, &ik).map_err(|e| {
                    error(format!(
                "the {side} hand cannot reach its grab point on the rim at {target_car:?}: {e}"
            ))
                })?;
            for (name, q) in chain.joint_names().iter().zip(&solution.q) {
                posture.insert(name.clone(), *q);
            }
            let palm = body
                .link(&format!("hand_{side}_palm_link"))
                .ok_or_else(|| error(format!("the robot has no `hand_{side}_palm_link`")))?;
            hands.push(Hand {
                side,
                chain,
                rim_angle,
                q: solution.q,
                grasp: None,
                over_since: None,
                palm,
            });
        }
        body.set_configuration(&mut world, &posture);
        body.set_targets(&mut world, &posture, DEFAULT_STIFFNESS, DEFAULT_DAMPING);
        // Grab: a ball joint from each hand's grasping point to the rim point under it.
        for hand in hands.iter_mut() {
            let palm = &world.bodies[hand.palm];
            let grasp_local = Vector::new(
                GRASP_OFFSET[0] as Real,
                GRASP_OFFSET[1] as Real,
                GRASP_OFFSET[2] as Real,
            );
            let grasp_world = palm.position().transform_point(grasp_local);
            let rim = rim_point(cockpit, hand.rim_angle);
            let rim = Vector::new(rim.x as Real, rim.y as Real, rim.z as Real);
            let capture = (grasp_world - rim).length();
            if capture > 0.01 {
                return Err(error(format!(
                "the {} hand is {capture:.4} m from its grab point, beyond the capture tolerance of 0.01 m",
                hand.side
            )));
            }
            let wheel_local = world.bodies[wheel.body()]
                .position()
                .inverse_transform_point(rim);
            let joint = SphericalJointBuilder::new()
                .local_anchor1(wheel_local)
                .local_anchor2(grasp_local)
                .contacts_enabled(false);
            hand.grasp = Some(world.insert_impulse_joint(wheel.body(), hand.palm, joint));
        }
        Ok(WheelSim {
            world,
            wheel,
            body,
            hands,
            posture,
            pelvis_iso,
            car,
            pelvis,
        })
    }

    /// Moves the car body (and the seated pelvis with it) to where a disturbance sample puts it
    /// at the end of this step, and sets the inertial load of the car's acceleration.
    pub fn disturb(&mut self, sample: &crate::disturbance::Sample) {
        disturb(&mut self.world, &self.body, self.car, self.pelvis, sample);
    }

    /// One physics step (1 ms): the wheel's own torques, Rapier, the wheel's angle.
    pub fn physics_step(&mut self) {
        self.wheel.apply(&mut self.world, 0.0);
        self.world.step();
        self.wheel.update(&self.world);
    }
}

/// See [`WheelSim::disturb`].
fn disturb(
    world: &mut PhysicsWorld,
    body: &RobotBody,
    car: RigidBodyHandle,
    pelvis: Pose,
    sample: &crate::disturbance::Sample,
) {
    let car_pose = Pose::from_parts(
        Vector::new(0.0, 0.0, sample.heave_m as Real),
        Rotation::from_rotation_x(sample.roll_rad as Real)
            * Rotation::from_rotation_y(sample.pitch_rad as Real),
    );
    world.bodies[car].set_next_kinematic_position(car_pose);
    body.move_pelvis(world, car_pose * pelvis);
    // Inside an accelerating car every body feels the opposite acceleration.
    world.gravity = Vector::new(
        -sample.longitudinal_mps2 as Real,
        -sample.lateral_mps2 as Real,
        -9.81,
    );
}

/// Runs the wheel turning; `progress` gets the simulated time now and then.
pub fn run_wheel_sim(
    cockpit: &CockpitConfig,
    robot: &urdf_rs::Robot,
    kinematics: &Kinematics,
    config: &SimConfig,
    mut progress: impl FnMut(f64),
) -> Result<SimSummary, SimError> {
    let dt = 0.001;
    let mut sim = if config.disturbance.is_some() {
        WheelSim::with_moving_base(cockpit, robot, kinematics)?
    } else {
        WheelSim::new(cockpit, robot, kinematics)?
    };
    let WheelSim {
        world,
        wheel,
        body,
        hands,
        posture,
        pelvis_iso,
        car,
        pelvis,
    } = &mut sim;
    let ik = IkConfig::default();
    world.integration_parameters.num_solver_iterations = config.solver_iterations.max(1);

    let steps = (config.seconds / dt).round() as usize;
    let control_every = ((1.0 / config.control_hz) / dt).round().max(1.0) as usize;
    let amplitude = config.amplitude_deg.to_radians();
    let omega = std::f64::consts::TAU * config.frequency_hz;
    let (mut sum_sq, mut max_error, mut max_squeeze, mut max_residual) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut slips = Vec::new();
    let started = std::time::Instant::now();
    for step in 0..steps {
        let t = step as f64 * dt;
        if step % control_every == 0 {
            // The commanded angle half a control period ahead, so the hands lead the wheel.
            let lead = t + 0.5 * control_every as f64 * dt;
            let theta = amplitude * (omega * lead).sin();
            let mut targets = HashMap::new();
            for hand in hands.iter_mut() {
                let target_car = rim_point(cockpit, hand.rim_angle + theta);
                let target = pelvis_iso.inverse()
                    * Isometry3::from_parts(
                        Translation3::from(target_car),
                        UnitQuaternion::identity(),
                    );
                let solution = match solve(kinematics, &hand.chain, posture, &target, &hand.q, &ik)
                {
                    Ok(solution) => solution,
                    Err(unreachable) => unreachable.best,
                };
                max_residual = max_residual.max(solution.residual_m);
                // Respect the joints' velocity limits: a target moves at most that far per period.
                let period = control_every as f64 * dt;
                for (i, name) in hand.chain.joint_names().iter().enumerate() {
                    let limit = body.joint(name).map_or(1.0, |j| j.velocity_rad_s) * period;
                    let next = hand.q[i] + (solution.q[i] - hand.q[i]).clamp(-limit, limit);
                    hand.q[i] = next;
                    targets.insert(name.clone(), next);
                }
            }
            body.set_targets(world, &targets, DEFAULT_STIFFNESS, DEFAULT_DAMPING);
            if step % 1000 == 0 {
                progress(t);
            }
        }
        if let Some(disturbance) = &config.disturbance {
            disturb(world, body, *car, *pelvis, &disturbance.at(t + dt));
        }
        wheel.apply(world, 0.0);
        world.step();
        wheel.update(world);
        // Grasp forces and slips.
        let mut forces = Vec::new();
        for hand in hands.iter_mut() {
            let Some(handle) = hand.grasp else {
                continue;
            };
            let Some(joint) = world.impulse_joints.get(handle) else {
                continue;
            };
            let impulse = joint.impulses;
            let local = Vector::new(impulse[0], impulse[1], impulse[2]);
            let force = *world.bodies[wheel.body()].rotation() * local / dt as Real;
            let magnitude = force.length() as f64;
            forces.push((hand.rim_angle, force));
            if magnitude > config.grip_strength_n {
                let since = *hand.over_since.get_or_insert(t);
                if t - since >= config.slip_time_s {
                    world.remove_impulse_joint(handle);
                    hand.grasp = None;
                    slips.push(Slip {
                        time_s: t,
                        hand: hand.side.to_string(),
                        force_n: magnitude,
                    });
                }
            } else {
                hand.over_since = None;
            }
        }
        if let [(a1, f1), (a2, f2)] = forces.as_slice() {
            let p1 = rim_point(cockpit, a1 + wheel.angle_rad());
            let p2 = rim_point(cockpit, a2 + wheel.angle_rad());
            let u = (p2 - p1).normalize();
            let u = Vector::new(u.x as Real, u.y as Real, u.z as Real);
            let squeeze = 0.5 * ((*f1 - *f2).dot(u) as f64).abs();
            max_squeeze = max_squeeze.max(squeeze);
        }
        // Stability: a NaN or an exploding velocity stops the run, saying when and where.
        let wheel_body = &world.bodies[wheel.body()];
        if !wheel_body.translation().is_finite() || wheel_body.angvel().length() > 100.0 {
            return Err(error(format!(
                "unstable at t = {t:.3} s: the wheel's state is {:?} / {:?}",
                wheel_body.translation(),
                wheel_body.angvel()
            )));
        }
        let commanded = amplitude * (omega * (t + dt)).sin();
        let e = (commanded - wheel.angle_rad()).to_degrees();
        sum_sq += e * e;
        max_error = max_error.max(e.abs());
    }
    let wall_s = started.elapsed().as_secs_f64();
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    for (_, rb) in world.bodies.iter() {
        for v in [
            rb.translation().to_array(),
            rb.linvel().to_array(),
            rb.angvel().to_array(),
        ] {
            for x in v {
                x.to_bits().hash(&mut hasher);
            }
        }
        rb.rotation()
            .to_array()
            .map(|x| x.to_bits())
            .hash(&mut hasher);
    }
    Ok(SimSummary {
        steps,
        wall_s,
        us_per_step: wall_s * 1e6 / steps.max(1) as f64,
        wheel_rms_error_deg: (sum_sq / steps.max(1) as f64).sqrt(),
        wheel_max_error_deg: max_error,
        max_squeeze_force_n: max_squeeze,
        grasp_slips: slips,
        max_ik_residual_m: max_residual,
        state_hash: hasher.finish(),
    })
}
