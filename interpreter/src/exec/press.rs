//! `press`: a pedal to the bound travel (`travel_step` from where it is, or `travel_to`) along
//! a minimum-jerk travel reference, as a control-space reference for the foot on the pad;
//! the foot then holds that travel until the next action on the pedal (its command stays).
//!
//! Corrections the grammar never sees:
//! - a foot that loses the pad mid-press comes back onto it (a [`Grab`] of the pad) and
//!   presses on to the goal from wherever the pedal sprang back to. At most [`MAX_REGAINS`]
//!   per press; one more loss is a fault;
//! - on a plant that drives a car ([`Plant::car`]), a clutch let up follows the engine's
//!   speed, as a driver's foot does: the reference goes on at full pace while the engine
//!   turns near its idle speed, slows through the bite ([`SLIPPING_PACE`]), waits
//!   where it is when the clutch drags the engine down, and goes back toward the floor when
//!   it nears its stall speed ([`release_pace`], looking [`CLUTCH_LOOKAHEAD_S`] ahead), for at most
//!   [`MAX_CLUTCH_WAIT_S`] in all; then it goes on, and a stall is the plant's fault to tell.

use super::fault::{FaultKind, Mismatch};
use super::grab::Grab;
use super::module::{require_holding, Status, TIMEOUT_MARGIN_S};
use super::trajectory::{min_duration_s, Quintic};
use crate::action::{Control, Grip, Limb, PedalMove};
use crate::plant::{pedal_index, CarReading, ControlReference, LimbCommand, Plant};

/// How many times one press may regain its pad.
pub const MAX_REGAINS: usize = 3;

/// The longest a clutch release may wait on the engine, s, in all: longer than a hill start
/// takes a driver, short enough that a clutch that cannot be let up is not slipped for ever.
pub const MAX_CLUTCH_WAIT_S: f64 = 10.0;

/// How fast a clutch release goes on, as a fraction of its planned pace (−1 to 1), by the
/// engine's speed: at full pace from a fifth of the way from idle down to the stall speed
/// (700 rpm for an idle of 750 and a stall at 500), still at halfway (625 rpm), back toward
/// the floor as fast below that, at full pace by 550 rpm.
pub fn release_pace(car: &CarReading) -> f64 {
    let band = (car.idle_rpm - car.stall_rpm).max(1.0);
    let hold = car.idle_rpm - 0.5 * band;
    let full = car.idle_rpm - 0.2 * band;
    let pace = (car.engine_rpm - hold) / (full - hold);
    // A stalled engine (0 rpm) or a NaN reading: the release goes on (nothing to wait for).
    if car.engine_rpm <= 0.0 || !pace.is_finite() {
        1.0
    } else {
        pace.clamp(-1.0, 1.0)
    }
}

/// How far ahead a clutch release looks at the engine's speed, s: the clutch grips within a
/// tenth of a second of the bite point (measured on the simulated car: from 740 rpm to a stall
/// in 50 ms, let up in third at 2.4 m/s), faster than the foot can answer a speed it sees.
pub const CLUTCH_LOOKAHEAD_S: f64 = 0.15;

/// The fastest a clutch release goes through the clutch's engagement (from a little above its
/// bite point to its engaged end), as a fraction of its planned pace: a driver's foot slows
/// through the bite, where a few millimetres take the engine from idle to a stall (measured on
/// the simulated car: from 740 rpm to a stall in 50 ms, let up in third at 2.4 m/s at the
/// planned pace; the leg cannot stop the pedal that fast once it sees the speed fall).
pub const SLIPPING_PACE: f64 = 0.3;
/// How far above the bite point the release slows, fraction of full travel: the leg's time
/// to slow from its planned pace.
pub const BITE_APPROACH_TRAVEL: f64 = 0.15;

/// Where a clutch release that follows the engine is along its reference.
#[derive(Clone, Copy, Debug)]
struct Following {
    /// The reference's time, s (behind the press's own time by what it waited).
    progress_s: f64,
    /// How long it has waited in all, s.
    waited_s: f64,
    /// The engine's speed a period ago, rpm (`None` at the first).
    last_rpm: Option<f64>,
}

impl Following {
    /// The pace now: by the engine's speed [`CLUTCH_LOOKAHEAD_S`] ahead at its present rate.
    fn pace(&mut self, car: &CarReading, travel: f64, dt_s: f64) -> f64 {
        let rate = self
            .last_rpm
            .map_or(0.0, |last| (car.engine_rpm - last) / dt_s);
        self.last_rpm = Some(car.engine_rpm);
        // Only a falling speed is looked ahead on (a rising one waits for itself), and a
        // running engine is never looked ahead to 0 rpm, which `release_pace` reads as a
        // stall (nothing to wait for). `release_pace` rises with the speed, so the pace ahead
        // is never above the pace now.
        let ahead = car.engine_rpm + rate.min(0.0) * CLUTCH_LOOKAHEAD_S;
        let pace = release_pace(&CarReading {
            engine_rpm: ahead.max(f64::MIN_POSITIVE).min(car.engine_rpm),
            ..*car
        });
        let engaging = car.clutch_engaged_travel..=car.clutch_bite_travel + BITE_APPROACH_TRAVEL;
        if engaging.contains(&travel) {
            pace.min(SLIPPING_PACE)
        } else {
            pace
        }
    }
}

#[derive(Clone, Debug)]
enum Phase {
    /// Following the reference, which started at this elapsed time.
    Pressing { since_s: f64 },
    /// Coming back onto the pad since this elapsed time.
    Regaining { grab: Box<Grab>, since_s: f64 },
}

/// A running press.
#[derive(Clone, Debug)]
pub struct Press {
    limb: Limb,
    control: Control,
    reference: Quintic,
    goal: f64,
    /// The foot's grab of this pad, to regain it.
    pad: Option<Grip>,
    phase: Phase,
    planned_s: f64,
    n_regains: usize,
    /// A clutch let up on a plant with a car: the release follows the engine.
    following: Option<Following>,
}

/// The time at which a monotone rest-to-rest `reference` passes `travel`, within `[0, by_s]`
/// (bisection: the reference is a quintic, and this runs only while a release is held back).
fn time_at(reference: &Quintic, travel: f64, by_s: f64) -> f64 {
    let (from, to) = (reference.at(0.0).p, reference.at(by_s).p);
    if (travel - from) * (to - from) <= 0.0 {
        return 0.0;
    }
    if (travel - to) * (to - from) >= 0.0 {
        return by_s;
    }
    let (mut lo, mut hi) = (0.0, by_s);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if (reference.at(mid).p - travel) * (to - from) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

fn follows_engine(plant: &dyn Plant, control: Control, goal: f64) -> Option<Following> {
    (control == Control::Clutch && goal < plant.controls().travel(control) && plant.car().is_some())
        .then_some(Following {
            progress_s: 0.0,
            waited_s: 0.0,
            last_rpm: None,
        })
}

/// The travel reference from the sensed travel to `goal`, no faster than the foot may go.
fn reference(
    plant: &dyn Plant,
    limb: Limb,
    control: Control,
    goal: f64,
    nominal_s: f64,
) -> Quintic {
    let from = plant.controls().travel(control);
    let geometry = plant.geometry();
    let travel_rad = pedal_index(control).map_or(0.0, |p| geometry.pedal_travel_rad[p]);
    let pad_m = (goal - from).abs() * travel_rad * geometry.pedal_arm_m;
    let duration_s = nominal_s.max(min_duration_s(pad_m, plant.limits(limb)));
    Quintic::rest_to_rest(from, goal, duration_s)
}

impl Press {
    /// Plans the press from the sensed travel; `pad` is the foot's grab of this pedal, if
    /// bound (what a regain grabs).
    pub fn start(
        plant: &dyn Plant,
        limb: Limb,
        control: Control,
        motion: PedalMove,
        nominal_s: f64,
        pad: Option<&Grip>,
    ) -> Result<Press, FaultKind> {
        require_holding(plant, limb, control)?;
        let from = plant.controls().travel(control);
        let goal = match motion {
            PedalMove::By(step) => from + step,
            PedalMove::To(to) => to,
        }
        .clamp(0.0, 1.0);
        let reference = reference(plant, limb, control, goal, nominal_s);
        Ok(Press {
            limb,
            control,
            planned_s: reference.duration_s(),
            reference,
            goal,
            pad: pad.cloned(),
            phase: Phase::Pressing { since_s: 0.0 },
            n_regains: 0,
            following: follows_engine(plant, control, goal),
        })
    }

    /// The planned duration, s (growing with each regain).
    pub fn planned_s(&self) -> f64 {
        self.planned_s
    }

    /// Times the foot came back onto the pad.
    pub fn n_regains(&self) -> usize {
        self.n_regains
    }

    /// The foot lost the pad `elapsed_s` into the press: it comes back onto it. Refused (the
    /// loss stays a fault) for another limb, during a regain, past [`MAX_REGAINS`], or
    /// without a bound grab of the pad.
    pub fn regain(&mut self, plant: &mut dyn Plant, limb: Limb, elapsed_s: f64) -> bool {
        if limb != self.limb
            || !matches!(self.phase, Phase::Pressing { .. })
            || self.n_regains >= MAX_REGAINS
        {
            return false;
        }
        let Some(pad) = &self.pad else {
            return false;
        };
        let Ok(grab) = Grab::start(plant, limb, self.control, pad, 0.0) else {
            return false;
        };
        self.planned_s = elapsed_s + grab.planned_s();
        self.phase = Phase::Regaining {
            grab: Box::new(grab),
            since_s: elapsed_s,
        };
        self.n_regains += 1;
        true
    }

    /// One period.
    pub fn step(&mut self, plant: &mut dyn Plant, elapsed_s: f64, dt_s: f64) -> Status {
        let since_s = match &mut self.phase {
            Phase::Regaining { grab, since_s } => {
                match grab.step(plant, elapsed_s - *since_s, dt_s) {
                    Status::Done => {
                        let nominal = 0.0;
                        self.reference =
                            reference(plant, self.limb, self.control, self.goal, nominal);
                        self.planned_s = elapsed_s + self.reference.duration_s();
                        self.phase = Phase::Pressing { since_s: elapsed_s };
                        let waited_s = self.following.map(|f| f.waited_s);
                        self.following =
                            follows_engine(plant, self.control, self.goal).map(|f| Following {
                                waited_s: waited_s.unwrap_or(0.0),
                                ..f
                            });
                        elapsed_s
                    }
                    other => return other,
                }
            }
            Phase::Pressing { since_s } => *since_s,
        };
        if let Err(fault) = require_holding(plant, self.limb, self.control) {
            return Status::Failed(fault);
        }
        let travel = plant.controls().travel(self.control);
        if elapsed_s + 1e-9 >= self.planned_s
            && (travel - self.goal).abs() <= plant.tolerances().travel
        {
            return Status::Done;
        }
        if elapsed_s > self.planned_s + TIMEOUT_MARGIN_S {
            return Status::Failed(FaultKind::MotionTimeout {
                limb: self.limb,
                mismatch: Mismatch::Travel {
                    control: self.control,
                    expected: self.goal,
                    measured: travel,
                },
            });
        }
        let at_s = match &mut self.following {
            None => elapsed_s - since_s + dt_s,
            Some(following) => {
                let pace = match plant.car() {
                    Some(car) if following.waited_s < MAX_CLUTCH_WAIT_S => {
                        following.pace(&car, travel, dt_s)
                    }
                    _ => 1.0,
                };
                let duration_s = self.reference.duration_s();
                if pace < 1.0 {
                    // Slowed or held: from where the pedal is, not from where the reference
                    // ran ahead to (the pedal lags it, and would go on into the bite).
                    following.progress_s = following.progress_s.min(time_at(
                        &self.reference,
                        travel,
                        following.progress_s,
                    ));
                }
                if following.progress_s < duration_s {
                    following.waited_s += (1.0 - pace) * dt_s;
                    following.progress_s =
                        (following.progress_s + pace * dt_s).clamp(0.0, duration_s);
                    // Done when the reference is: later than planned by what it waited.
                    self.planned_s = elapsed_s + dt_s - following.progress_s + duration_s;
                }
                following.progress_s
            }
        };
        let reference = self.reference.at(at_s).p;
        plant.command(
            self.limb,
            LimbCommand::Control(ControlReference::Travel(reference)),
        );
        Status::Running
    }
}
