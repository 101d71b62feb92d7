//! `press`: a pedal to the bound travel (`travel_step` from where it is, or `travel_to`) along
//! a minimum-jerk travel reference, as a control-space reference for the foot on the pad;
//! the foot then holds that travel until the next action on the pedal (its command stays).

use super::fault::{FaultKind, Mismatch};
use super::module::{require_holding, Status, TIMEOUT_MARGIN_S};
use super::trajectory::{min_duration_s, Quintic};
use crate::action::{Control, Limb, PedalMove};
use crate::plant::{pedal_index, ControlReference, LimbCommand, Plant};

/// How near the bound travel the pedal must be for the press to be done.
const TRAVEL_TOLERANCE: f64 = 0.01;

/// A running press.
#[derive(Clone, Debug)]
pub struct Press {
    limb: Limb,
    control: Control,
    reference: Quintic,
    goal: f64,
}

impl Press {
    /// Plans the press from the sensed travel.
    pub fn start(
        plant: &dyn Plant,
        limb: Limb,
        control: Control,
        motion: PedalMove,
        nominal_s: f64,
    ) -> Result<Press, FaultKind> {
        require_holding(plant, limb, control)?;
        let from = plant.controls().travel(control);
        let goal = match motion {
            PedalMove::By(step) => from + step,
            PedalMove::To(to) => to,
        }
        .clamp(0.0, 1.0);
        let geometry = plant.geometry();
        let travel_rad = pedal_index(control).map_or(0.0, |p| geometry.pedal_travel_rad[p]);
        let pad_m = (goal - from).abs() * travel_rad * geometry.pedal_arm_m;
        let duration_s = nominal_s.max(min_duration_s(pad_m, plant.limits(limb)));
        Ok(Press {
            limb,
            control,
            reference: Quintic::rest_to_rest(from, goal, duration_s),
            goal,
        })
    }

    /// The planned duration, s.
    pub fn planned_s(&self) -> f64 {
        self.reference.duration_s()
    }

    /// One period.
    pub fn step(&mut self, plant: &mut dyn Plant, elapsed_s: f64, dt_s: f64) -> Status {
        if let Err(fault) = require_holding(plant, self.limb, self.control) {
            return Status::Failed(fault);
        }
        let travel = plant.controls().travel(self.control);
        if elapsed_s + 1e-9 >= self.planned_s() && (travel - self.goal).abs() <= TRAVEL_TOLERANCE {
            return Status::Done;
        }
        if elapsed_s > self.planned_s() + TIMEOUT_MARGIN_S {
            return Status::Failed(FaultKind::MotionTimeout {
                limb: self.limb,
                mismatch: Mismatch::Travel {
                    control: self.control,
                    expected: self.goal,
                    measured: travel,
                },
            });
        }
        let reference = self.reference.at(elapsed_s + dt_s).p;
        plant.command(
            self.limb,
            LimbCommand::Control(ControlReference::Travel(reference)),
        );
        Status::Running
    }
}
