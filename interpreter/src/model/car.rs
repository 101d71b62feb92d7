//! The car in the discrete model: stopped, or moving one way at a speed.
//!
//! An abstraction coarse enough that an exhaustive search stays small and fine enough for the
//! driving rules: the model does not integrate an engine or a drivetrain, it knows three things.
//!
//! - **Moving off** (stopped → creeping, [`CarConfig::creep_mps`], 10 km/h) happens after a
//!   tick in which nothing holds the car back and the engine drives it through a slipping
//!   clutch: a gear in, the clutch at the bite point (neither fully up nor fully down), the foot
//!   brake released and the handbrake off. The car moves the way the gear points. A clutch let
//!   fully up at a standstill does not move the car off: it stalls the engine (a clutch dump).
//! - **Driving speed** ([`CarConfig::drive_mps`], 50 km/h, a town's limit): after a tick with
//!   the clutch fully up, a forward gear and the accelerator pressed. The model does not
//!   resolve speeds above it; gear and throttle hold the car there. In reverse the car only
//!   creeps.
//! - **Braking** decelerates by the foot brake's travel × [`CarConfig::full_brake_mps2`] for the
//!   tick's duration, and a braked car slower than [`CarConfig::stopped_below_mps`] stands, so
//!   a stop takes time: from 50 km/h at two-thirds brake (5.3 m/s²) about 2.5 s of ticks with
//!   the brake held. Otherwise the car coasts at its speed (engine braking and rolling
//!   resistance are not modelled: they only lengthen a stop the rules do not time).
//!
//! Speeds are kept in micrometres per second, so the state hashes exactly and a short tick's
//! braking is not lost to rounding; every figure is a configuration value, not physics the
//! model derives.

/// Micrometres (per second) in a metre.
const MICRO: f64 = 1e6;

/// The car's figures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CarConfig {
    /// The speed a car moves off at, on the clutch's bite point, m/s (10 km/h: walking pace to
    /// a slow crawl, where the clutch slips).
    pub creep_mps: f64,
    /// The speed the model drives at once the clutch is up, m/s (50 km/h, the urban limit of
    /// most of Europe).
    pub drive_mps: f64,
    /// Deceleration at full foot-brake travel, m/s²; proportional to the travel below it. 8 m/s²
    /// is a dry road's limit (tyre friction μ ≈ 0.8); at a third of the travel, 2.7 m/s², the
    /// comfortable stop road design assumes (AASHTO uses 3.4 m/s²).
    pub full_brake_mps2: f64,
    /// A braked car slower than this stands, m/s (0.5 m/s: at 5 m/s² the last of it goes in a
    /// tenth of a second, well inside one tick).
    pub stopped_below_mps: f64,
}

impl Default for CarConfig {
    fn default() -> CarConfig {
        CarConfig {
            creep_mps: 10.0 / 3.6,
            drive_mps: 50.0 / 3.6,
            full_brake_mps2: 8.0,
            stopped_below_mps: 0.5,
        }
    }
}

/// Which way a moving car goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Forward.
    Forward,
    /// Backward (in reverse).
    Backward,
}

/// The car: stopped, or moving.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Motion {
    /// At a standstill.
    Stopped,
    /// Moving.
    Moving {
        /// Which way.
        direction: Direction,
        /// How fast, micrometres per second (> 0).
        speed_umps: i64,
    },
}

impl Motion {
    /// Whether the car moves.
    pub fn is_moving(self) -> bool {
        matches!(self, Motion::Moving { .. })
    }

    /// The speed, m/s (0 when stopped).
    pub fn speed_mps(self) -> f64 {
        match self {
            Motion::Stopped => 0.0,
            Motion::Moving { speed_umps, .. } => speed_umps as f64 / MICRO,
        }
    }

    /// Which way it moves, `None` when stopped.
    pub fn direction(self) -> Option<Direction> {
        match self {
            Motion::Stopped => None,
            Motion::Moving { direction, .. } => Some(direction),
        }
    }
}

/// A speed band, as reports name it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SpeedBand {
    /// At a standstill.
    Stopped,
    /// At most the creeping speed: moving off, or the last metres of a stop.
    Creeping,
    /// Above it.
    Driving,
}

/// What drives and holds the car after a tick: the controls the dynamics read.
#[derive(Clone, Copy, Debug)]
pub(super) struct Drive {
    /// A gear is in, and which way it drives (`None`: neutral).
    pub gear: Option<Direction>,
    /// The clutch is fully up: the engine's torque goes through.
    pub clutch_up: bool,
    /// The clutch is fully down: nothing goes through.
    pub clutch_down: bool,
    /// The accelerator is pressed.
    pub throttle: bool,
    /// The foot brake's travel, thousandths.
    pub brake: i64,
    /// The handbrake is on.
    pub handbrake: bool,
}

/// What happened to the car in a tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Change {
    /// Nothing the rules look at.
    None,
    /// It moved off from a standstill.
    MovedOff,
    /// It came to a standstill.
    Stopped,
}

/// [`CarConfig`] in the model's fixed point (micrometres, milliseconds), so it hashes with the
/// state. Every figure is made sensible here — `as` saturates (NaN to 0), a negative rate or
/// speed counts as none, the creep speed is at least 1 µm/s and the driving speed at least the
/// creep speed — so an absurd configuration gives an absurd car, never a panic, a car that
/// "moves" at no speed, or a brake that speeds it up.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct CarLimits {
    creep_umps: i64,
    drive_umps: i64,
    full_brake_umps2: i64,
    stopped_below_umps: i64,
}

impl CarLimits {
    pub(super) fn new(config: &CarConfig) -> CarLimits {
        let micro = |value: f64| ((value * MICRO).round() as i64).max(0);
        let creep_umps = micro(config.creep_mps).max(1);
        CarLimits {
            creep_umps,
            drive_umps: micro(config.drive_mps).max(creep_umps),
            full_brake_umps2: micro(config.full_brake_mps2),
            stopped_below_umps: micro(config.stopped_below_mps),
        }
    }
}

/// The car after a tick of `dt_ms` with the controls as `drive` leaves them.
pub(super) fn advance(
    motion: Motion,
    drive: Drive,
    dt_ms: i64,
    config: &CarLimits,
) -> (Motion, Change) {
    match motion {
        Motion::Stopped => {
            let held = drive.brake > 0 || drive.handbrake;
            let slipping = !drive.clutch_down && !drive.clutch_up;
            match drive.gear {
                Some(direction) if !held && slipping => (
                    Motion::Moving {
                        direction,
                        speed_umps: config.creep_umps,
                    },
                    Change::MovedOff,
                ),
                _ => (Motion::Stopped, Change::None),
            }
        }
        Motion::Moving {
            direction,
            speed_umps,
        } => {
            if drive.brake > 0 {
                // µm/s lost: (travel / 1000) × a [µm/s²] × dt [ms] / 1000.
                let lost = drive
                    .brake
                    .saturating_mul(config.full_brake_umps2)
                    .saturating_mul(dt_ms)
                    / 1_000_000;
                let left = speed_umps.saturating_sub(lost);
                if left < config.stopped_below_umps.max(1) {
                    return (Motion::Stopped, Change::Stopped);
                }
                return (
                    Motion::Moving {
                        direction,
                        speed_umps: left,
                    },
                    Change::None,
                );
            }
            let pulls = drive.gear == Some(direction) && drive.clutch_up && drive.throttle;
            let speed_umps = match direction {
                Direction::Forward if pulls => config.drive_umps,
                Direction::Backward if pulls => speed_umps.max(config.creep_umps),
                _ => speed_umps,
            };
            (
                Motion::Moving {
                    direction,
                    speed_umps,
                },
                Change::None,
            )
        }
    }
}

/// The band a motion is in.
pub(super) fn band(motion: Motion, config: &CarLimits) -> SpeedBand {
    match motion {
        Motion::Stopped => SpeedBand::Stopped,
        Motion::Moving { speed_umps, .. } if speed_umps <= config.creep_umps => SpeedBand::Creeping,
        Motion::Moving { .. } => SpeedBand::Driving,
    }
}
