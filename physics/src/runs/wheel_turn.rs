//! The wheel-turning run of `chauffeur sim`: the seated robot grasps the rim with both hands at
//! 9 and 3 o'clock and turns it back and forth (±90° at 0.25 Hz by default): every control
//! period each hand that holds the rim is sent to its rim point turned by the commanded angle
//! half a period ahead (one that slipped stays where it let go), the physics at 1 kHz; the feet may press and hold pedals meanwhile. It measures the
//! wheel's tracking error, the grasp and squeeze forces, the slips and the pedal holds.
//!
//! Only the public [`SeatedWorld`] API: what the world is and senses is [`crate::world`].

use crate::cockpit::{CockpitConfig, PedalKind};
use crate::robot::Kinematics;
use crate::world::{foot_for, HandTarget, Limb, SeatedWorld, Side, Slip, WorldConfig, WorldError};
use rapier3d::na::Point3;

/// Options of the run.
#[derive(Clone, Debug)]
pub struct WheelTurnConfig {
    /// Simulated time, s.
    pub seconds: f64,
    /// Amplitude of the wheel's motion, degrees.
    pub amplitude_deg: f64,
    /// Frequency of the motion, Hz.
    pub frequency_hz: f64,
    /// Control (IK) rate, Hz; the physics runs at 1 kHz.
    pub control_hz: f64,
    /// Pedals the feet press and hold during the run, each to a fraction of its travel (at most
    /// one per foot: the right one works the accelerator or the brake, the left the clutch).
    pub pedals: Vec<(PedalKind, f64)>,
    /// The world's options (solver, torso, grip, disturbance).
    pub world: WorldConfig,
}

impl Default for WheelTurnConfig {
    fn default() -> WheelTurnConfig {
        WheelTurnConfig {
            seconds: 8.0,
            amplitude_deg: 90.0,
            frequency_hz: 0.25,
            control_hz: 100.0,
            pedals: Vec::new(),
            world: WorldConfig::default(),
        }
    }
}

/// How a pedal held by a foot during a run went (measured after the first second, the foot's
/// approach).
#[derive(Clone, Debug, PartialEq)]
pub struct PedalHold {
    /// Which pedal.
    pub pedal: PedalKind,
    /// The commanded travel, a fraction of full travel.
    pub commanded: f64,
    /// Mean travel.
    pub mean_travel: f64,
    /// Largest |travel − commanded|.
    pub max_travel_error: f64,
    /// Largest normal force between the foot and the pad, N.
    pub max_contact_force_n: f64,
}

/// How a hand's grasp went.
#[derive(Clone, Debug, PartialEq)]
pub struct HandSummary {
    /// Which hand.
    pub side: Side,
    /// Largest force through its grasp while it held, N.
    pub max_grasp_force_n: f64,
    /// Largest force its grasp held for the slip time or longer (the least force over the
    /// window, at the window where that is greatest), N: a grip weaker than this slips.
    pub max_sustained_force_n: f64,
    /// At the end, how far its grasping point is from the rim point it took, m (a held grasp
    /// keeps them together; a slipped hand stays where it let go, and the wheel turns on).
    pub end_gap_m: f64,
}

/// What a run measured.
#[derive(Clone, Debug, PartialEq)]
pub struct WheelTurnSummary {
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
    /// Each hand, left then right.
    pub hands: Vec<HandSummary>,
    /// Largest IK position residual over the run (hands and feet), m.
    pub max_ik_residual_m: f64,
    /// The pedals held, in the order of [`WheelTurnConfig::pedals`].
    pub pedals: Vec<PedalHold>,
    /// A hash of every body's state at the end (bit-exact), for determinism checks.
    pub state_hash: u64,
}

/// The largest force held over a window of steps: a sliding minimum (a queue of the window's
/// forces that are less than every later one) and the greatest of those minima.
#[derive(Default)]
struct SustainedForce {
    window: std::collections::VecDeque<(usize, f64)>,
    max_n: f64,
}

impl SustainedForce {
    /// Adds step `step`'s force; `steps` is the window's length.
    fn push(&mut self, step: usize, force: f64, steps: usize) {
        while self.window.back().is_some_and(|&(_, f)| f >= force) {
            self.window.pop_back();
        }
        self.window.push_back((step, force));
        while self.window.front().is_some_and(|&(s, _)| s + steps <= step) {
            self.window.pop_front();
        }
        if let (Some(&(first, least)), true) = (self.window.front(), step + 1 >= steps) {
            debug_assert!(first + steps > step);
            self.max_n = self.max_n.max(least);
        }
    }
}

/// How long a foot is given to reach and press its pedal before a run measures the hold, s.
const PEDAL_SETTLE_S: f64 = 1.0;

/// Runs the wheel turning; `progress` gets the simulated time now and then. Fails before it
/// steps if a foot is given two pedals or the world cannot be set up, and at the step that
/// goes unstable.
pub fn run_wheel_turn(
    cockpit: &CockpitConfig,
    robot: &urdf_rs::Robot,
    kinematics: &Kinematics,
    config: &WheelTurnConfig,
    mut progress: impl FnMut(f64),
) -> Result<WheelTurnSummary, WorldError> {
    for (i, (kind, _)) in config.pedals.iter().enumerate() {
        if let Some((other, _)) = config.pedals[..i]
            .iter()
            .find(|(k, _)| foot_for(*k) == foot_for(*kind))
        {
            return Err(WorldError::foot_on_two_pedals(
                Limb::foot(foot_for(*kind)),
                *other,
                *kind,
            ));
        }
    }
    let mut world = SeatedWorld::new(cockpit, robot, kinematics, &config.world)?;
    // Each hand's rim point at zero wheel angle: where it grasps, the wheel being centred.
    let rim_angles = Side::ALL.map(SeatedWorld::seated_rim_angle);
    for (side, rim_angle) in Side::ALL.into_iter().zip(rim_angles) {
        world.grasp(side, rim_angle)?;
    }
    for &(kind, travel) in &config.pedals {
        world.command_pedal(kind, travel);
    }
    let mut holds: Vec<PedalHold> = config
        .pedals
        .iter()
        .map(|&(pedal, commanded)| PedalHold {
            pedal,
            commanded,
            mean_travel: 0.0,
            max_travel_error: 0.0,
            max_contact_force_n: 0.0,
        })
        .collect();
    let mut held_steps = 0usize;

    let dt = world.dt();
    let steps = (config.seconds / dt).round() as usize;
    let slip_steps = (config.world.slip_time_s / dt).round() as usize + 1;
    let control_every = ((1.0 / config.control_hz) / dt).round().max(1.0) as usize;
    let period_s = control_every as f64 * dt;
    let amplitude = config.amplitude_deg.to_radians();
    let omega = std::f64::consts::TAU * config.frequency_hz;
    let (mut sum_sq, mut max_error, mut max_squeeze, mut max_residual) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut max_grasp = [0.0f64; 2];
    let mut sustained = [SustainedForce::default(), SustainedForce::default()];
    let mut slips = Vec::new();
    let started = std::time::Instant::now();
    for step in 0..steps {
        let t = world.t();
        if step % control_every == 0 {
            // The commanded angle half a control period ahead, so the hands lead the wheel.
            let lead = t + 0.5 * control_every as f64 * dt;
            let theta = amplitude * (omega * lead).sin();
            for (side, rim_angle) in Side::ALL.into_iter().zip(rim_angles) {
                // A hand that slipped stays where it let go; the wheel turns on without it.
                if world.is_grasping(side) {
                    let point = Point3::from(world.rim_point(rim_angle + theta));
                    world.command_hand(side, HandTarget::Point(point));
                }
            }
            max_residual = max_residual.max(world.control_hands(period_s));
            max_residual = max_residual.max(world.control_feet(period_s));
            if step % 1000 == 0 {
                progress(t);
            }
        }
        slips.extend(world.step()?);
        for side in Side::ALL {
            if let Some(force) = world.grasp_force(side) {
                let magnitude = force.length() as f64;
                let i = side as usize;
                max_grasp[i] = max_grasp[i].max(magnitude);
                sustained[i].push(step, magnitude, slip_steps);
            }
        }
        if let Some(squeeze) = world.squeeze_force_n() {
            max_squeeze = max_squeeze.max(squeeze);
        }
        // `t + dt`, not `world.t()`: the sum the run's figures were first measured with.
        if t + dt > PEDAL_SETTLE_S {
            held_steps += 1;
            for hold in holds.iter_mut() {
                let travel = world.pedal(hold.pedal).travel(&world.world);
                hold.mean_travel += travel;
                hold.max_travel_error = hold.max_travel_error.max((travel - hold.commanded).abs());
                hold.max_contact_force_n = hold
                    .max_contact_force_n
                    .max(world.pedal_contact_force(hold.pedal));
            }
        }
        let commanded = amplitude * (omega * (t + dt)).sin();
        let e = (commanded - world.wheel_angle_rad()).to_degrees();
        sum_sq += e * e;
        max_error = max_error.max(e.abs());
    }
    let wall_s = started.elapsed().as_secs_f64();
    Ok(WheelTurnSummary {
        steps,
        wall_s,
        us_per_step: wall_s * 1e6 / steps.max(1) as f64,
        wheel_rms_error_deg: (sum_sq / steps.max(1) as f64).sqrt(),
        wheel_max_error_deg: max_error,
        max_squeeze_force_n: max_squeeze,
        grasp_slips: slips,
        hands: Side::ALL
            .into_iter()
            .zip(rim_angles)
            .map(|(side, rim_angle)| HandSummary {
                side,
                max_grasp_force_n: max_grasp[side as usize],
                max_sustained_force_n: sustained[side as usize].max_n,
                end_gap_m: world.gap_to_rim(side, rim_angle + world.wheel_angle_rad()),
            })
            .collect(),
        max_ik_residual_m: max_residual,
        pedals: holds
            .into_iter()
            .map(|mut hold| {
                hold.mean_travel /= held_steps.max(1) as f64;
                hold
            })
            .collect(),
        state_hash: world.state_hash(),
    })
}
