//! The wheel-turning run of `chauffeur sim`: the seated robot holds the wheel with both hands
//! and turns it back and forth (±90° at 0.25 Hz by default) by hand-position IK at the control
//! rate, the physics at 1 kHz; grasps are ball joints between each hand's grasping point and
//! the rim (impulse joints: two hands on one wheel close a kinematic loop), each breaking when
//! the force through it stays above the grip strength for a set time.

use crate::cockpit::{CockpitConfig, Wheel};
use crate::disturbance::Disturbance;
use crate::robot::{
    solve, Chain, IkConfig, Kinematics, RobotBody, DEFAULT_DAMPING, DEFAULT_STIFFNESS, TORSO_JOINTS,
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
    /// Rapier's solver iterations (substeps) per step (Rapier's default is 4); the step's
    /// cost is about proportional to them. Each substep reassembles every multibody's mass
    /// matrix, which is most of the cost.
    pub solver_iterations: usize,
    /// Hold the torso's two joints rigid at zero (upright) instead of driving them by their
    /// motors, so that each arm is its own 7-DoF multibody (see
    /// [`RobotBody::insert_with_locked`]): about half the cost per step.
    pub lock_torso: bool,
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
            solver_iterations: 2,
            lock_torso: true,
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
}

impl WheelSim {
    /// Seats the robot, solves both hands onto the rim at 9 and 3 o'clock, places the arms there
    /// and grabs. Fails, naming the hand, if a grab point cannot be reached.
    ///
    /// From `config` it takes the solver iterations and the torso's locking. The world is the
    /// car's frame: a disturbance moves it, and [`WheelSim::disturb`] applies the loads that
    /// motion puts on every body.
    pub fn new(
        cockpit: &CockpitConfig,
        robot: &urdf_rs::Robot,
        kinematics: &Kinematics,
        config: &SimConfig,
    ) -> Result<WheelSim, SimError> {
        let dt = 0.001;
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -9.81);
        world.integration_parameters.dt = dt as Real;
        let car = world.insert_body(RigidBodyBuilder::fixed());
        let wheel = Wheel::insert(&mut world, car, cockpit.wheel.clone());
        let [px, py, pz] = cockpit.seat.pelvis_m;
        let pelvis = Pose::from_parts(
            Vector::new(px as Real, py as Real, pz as Real),
            Rotation::from_rotation_z(cockpit.seat.yaw_deg.to_radians() as Real),
        );
        world.integration_parameters.num_solver_iterations = config.solver_iterations.max(1);
        let locked: HashMap<String, f64> = if config.lock_torso {
            TORSO_JOINTS.iter().map(|j| (j.to_string(), 0.0)).collect()
        } else {
            HashMap::new()
        };
        let body = RobotBody::insert_with_locked(&mut world, robot, pelvis, &locked)
            .map_err(|e| error(format!("cannot seat the robot: {e}")))?;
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
        })
    }

    /// Applies the loads of the car body's motion at time `t` (see [`car_frame_loads`]); call
    /// after the wheel's own torques and before the step.
    pub fn disturb(&mut self, disturbance: &Disturbance, t: f64) {
        car_frame_loads(&mut self.world, self.wheel.body(), disturbance, t);
    }

    /// One physics step (1 ms): the wheel's own torques, Rapier, the wheel's angle.
    pub fn physics_step(&mut self) {
        self.wheel.apply(&mut self.world, 0.0);
        self.world.step();
        self.wheel.update(&self.world);
    }
}

/// The car body's motion at one time, in the car's frame: what the bodies inside feel.
struct CarMotion {
    /// Gravity less the car's linear acceleration, m/s².
    apparent_gravity: Vector,
    /// Angular velocity, rad/s.
    omega: Vector,
    /// Angular acceleration, rad/s².
    alpha: Vector,
}

fn car_rotation(sample: &crate::disturbance::Sample) -> Rotation {
    Rotation::from_rotation_x(sample.roll_rad as Real)
        * Rotation::from_rotation_y(sample.pitch_rad as Real)
}

/// The car's angular velocity in its own frame between two samples `h` apart.
fn car_omega(a: &crate::disturbance::Sample, b: &crate::disturbance::Sample, h: f64) -> Vector {
    let relative = car_rotation(a).inverse() * car_rotation(b);
    let (axis, angle) = relative.to_axis_angle();
    axis * (angle / h as Real)
}

impl CarMotion {
    /// Central differences of the disturbance's samples around `t` (they are smooth: sums of
    /// sinusoids and cosine bumps, sampled at the 1 ms step).
    fn at(disturbance: &Disturbance, t: f64) -> CarMotion {
        let h = disturbance.dt;
        let (before, now, after) = (
            disturbance.at(t - h),
            disturbance.at(t),
            disturbance.at(t + h),
        );
        let heave_acc = (after.heave_m - 2.0 * now.heave_m + before.heave_m) / (h * h);
        let rotation = car_rotation(&now);
        // Gravity and the car's acceleration are level-road quantities; the body sees them
        // rotated by its pitch and roll.
        let level = Vector::new(
            -now.longitudinal_mps2 as Real,
            -now.lateral_mps2 as Real,
            (-9.81 - heave_acc) as Real,
        );
        let omega_before = car_omega(&before, &now, h);
        let omega_after = car_omega(&now, &after, h);
        CarMotion {
            apparent_gravity: rotation.inverse() * level,
            omega: 0.5 * (omega_before + omega_after),
            alpha: (omega_after - omega_before) / h as Real,
        }
    }
}

/// Simulates the car body's motion in the car's own frame: the cockpit and the pelvis stay
/// fixed and every body feels the frame's loads — gravity less the car's acceleration, rotated
/// by pitch and roll, plus the Euler, centrifugal and Coriolis forces of its rotation
/// (`−m(α×r + ω×(ω×r) + 2ω×v)` at the centre of mass) and the Euler torque `−Iα`.
///
/// Chosen over moving the car body and the pelvis kinematically through the world: the robot's
/// multibodies keep fixed roots (a kinematic root adds six degrees of freedom to each, about
/// 70 % more per step), and the figures measured in the car, where the driver sits, come out
/// directly. The torques quadratic in ω are left out (ω stays below about 0.1 rad/s on a road).
///
/// User forces and torques of every dynamic body are replaced, except the torque of
/// `keep_torque` (the wheel, whose own torques are applied first).
pub fn car_frame_loads(
    world: &mut PhysicsWorld,
    keep_torque: RigidBodyHandle,
    disturbance: &Disturbance,
    t: f64,
) {
    let motion = CarMotion::at(disturbance, t);
    world.gravity = motion.apparent_gravity;
    let (omega, alpha) = (motion.omega, motion.alpha);
    for (handle, body) in world.bodies.iter_mut() {
        if !body.is_dynamic() {
            continue;
        }
        let mass = body.mass();
        let r = body.center_of_mass();
        let v = body.linvel();
        let force = -mass * (alpha.cross(r) + omega.cross(omega.cross(r)) + 2.0 * omega.cross(v));
        let props = body.mass_properties().local_mprops;
        let frame = *body.rotation() * props.principal_inertia_local_frame;
        let euler = -(frame * (props.principal_inertia() * (frame.inverse() * alpha)));
        body.reset_forces(false);
        if handle != keep_torque {
            body.reset_torques(false);
        }
        body.add_force(force, false);
        body.add_torque(euler, false);
    }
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
    let mut sim = WheelSim::new(cockpit, robot, kinematics, config)?;
    let WheelSim {
        world,
        wheel,
        body,
        hands,
        posture,
        pelvis_iso,
    } = &mut sim;
    let ik = IkConfig::default();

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
        wheel.apply(world, 0.0);
        if let Some(disturbance) = &config.disturbance {
            car_frame_loads(world, wheel.body(), disturbance, t);
        }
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
