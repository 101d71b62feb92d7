//! `stalk`: the hand on the stalk's tip takes it to a detent along a minimum-jerk angle
//! reference; done when the stalk sits in that detent.

use super::fault::{FaultKind, Mismatch};
use super::module::{require_holding, ReferenceClock, Status, TIMEOUT_MARGIN_S};
use super::trajectory::{min_duration_s, Quintic};
use crate::action::{Control, Limb, StalkPosition};
use crate::plant::{ControlReference, LimbCommand, Plant};

/// A running stalk motion.
#[derive(Clone, Debug)]
pub struct StalkMove {
    limb: Limb,
    to: StalkPosition,
    reference: Quintic,
    clock: ReferenceClock,
}

impl StalkMove {
    /// Plans the motion from the sensed stalk angle.
    pub fn start(
        plant: &dyn Plant,
        limb: Limb,
        to: StalkPosition,
        nominal_s: f64,
    ) -> Result<StalkMove, FaultKind> {
        require_holding(plant, limb, Control::Stalk)?;
        let g = plant.geometry();
        let from = plant.controls().stalk_angle_rad;
        let goal = g.stalk_angle(to);
        let tip_m = (goal - from).abs() * g.stalk_length_m;
        let duration_s = nominal_s.max(min_duration_s(tip_m, plant.limits(limb)));
        Ok(StalkMove {
            limb,
            to,
            reference: Quintic::rest_to_rest(from, goal, duration_s),
            clock: ReferenceClock::default(),
        })
    }

    /// The planned duration, s.
    pub fn planned_s(&self) -> f64 {
        self.reference.duration_s()
    }

    /// One period.
    pub fn step(&mut self, plant: &mut dyn Plant, elapsed_s: f64, dt_s: f64) -> Status {
        if let Err(fault) = require_holding(plant, self.limb, Control::Stalk) {
            return Status::Failed(fault);
        }
        let detent = plant.controls().stalk;
        if elapsed_s + 1e-9 >= self.planned_s() && detent == Some(self.to) {
            return Status::Done;
        }
        if elapsed_s > self.planned_s() + TIMEOUT_MARGIN_S {
            return Status::Failed(FaultKind::MotionTimeout {
                limb: self.limb,
                mismatch: Mismatch::Stalk {
                    expected: self.to,
                    measured: detent,
                },
            });
        }
        let angle = self.reference.at(self.clock.tick(plant, self.limb, dt_s)).p;
        plant.command(
            self.limb,
            LimbCommand::Control(ControlReference::Stalk(angle)),
        );
        Status::Running
    }
}
