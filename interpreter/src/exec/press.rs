//! `press`: a pedal to the bound travel (`travel_step` from where it is, or `travel_to`) along
//! a minimum-jerk travel reference, as a control-space reference for the foot on the pad;
//! the foot then holds that travel until the next action on the pedal (its command stays).
//!
//! A correction the grammar never sees: a foot that loses the pad mid-press comes back onto
//! it (a [`Grab`] of the pad) and presses on to the goal from wherever the pedal sprang back
//! to. At most [`MAX_REGAINS`] per press; one more loss is a fault.

use super::fault::{FaultKind, Mismatch};
use super::grab::Grab;
use super::module::{require_holding, Status, TIMEOUT_MARGIN_S};
use super::trajectory::{min_duration_s, Quintic};
use crate::action::{Control, Grip, Limb, PedalMove};
use crate::plant::{pedal_index, ControlReference, LimbCommand, Plant};

/// How many times one press may regain its pad.
pub const MAX_REGAINS: usize = 3;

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
        let reference = self.reference.at(elapsed_s - since_s + dt_s).p;
        plant.command(
            self.limb,
            LimbCommand::Control(ControlReference::Travel(reference)),
        );
        Status::Running
    }
}
