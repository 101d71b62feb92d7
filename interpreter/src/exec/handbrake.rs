//! `handbrake`: up (pull to full travel, the ratchet clicking and holding it), the release
//! button (held in from then on, until the hand lets go), or down (lower to rest, keeping the
//! button as it is: without it the ratchet stops the lever and the motion times out).

use super::fault::{FaultKind, Mismatch};
use super::module::{require_holding, ReferenceClock, Status, TIMEOUT_MARGIN_S};
use super::trajectory::{min_duration_s, Quintic};
use crate::action::{Control, HandbrakeMove, Limb};
use crate::plant::{ControlReference, LimbCommand, Plant};

/// A running handbrake motion.
#[derive(Clone, Debug)]
pub struct HandbrakeWork {
    limb: Limb,
    motion: HandbrakeMove,
    reference: Quintic,
    button: bool,
    clock: ReferenceClock,
}

impl HandbrakeWork {
    /// Plans the motion from the sensed lever.
    pub fn start(
        plant: &dyn Plant,
        limb: Limb,
        motion: HandbrakeMove,
        nominal_s: f64,
    ) -> Result<HandbrakeWork, FaultKind> {
        require_holding(plant, limb, Control::Handbrake)?;
        let g = plant.geometry();
        let reading = plant.controls().handbrake;
        let from = reading.angle_rad;
        let (goal, button) = match motion {
            HandbrakeMove::Up => (g.handbrake_travel_rad, false),
            HandbrakeMove::Down => (0.0, reading.button_pressed),
            HandbrakeMove::Button => (from, true),
        };
        let grip_m = (goal - from).abs() * g.handbrake_length_m;
        let duration_s = nominal_s.max(min_duration_s(grip_m, plant.limits(limb)));
        Ok(HandbrakeWork {
            limb,
            motion,
            reference: Quintic::rest_to_rest(from, goal, duration_s),
            button,
            clock: ReferenceClock::default(),
        })
    }

    /// The planned duration, s.
    pub fn planned_s(&self) -> f64 {
        self.reference.duration_s()
    }

    fn finished(&self, plant: &dyn Plant) -> Option<Mismatch> {
        let reading = plant.controls().handbrake;
        let goal = self.reference.at(self.planned_s()).p;
        let on = matches!(self.motion, HandbrakeMove::Up)
            || (matches!(self.motion, HandbrakeMove::Button)
                && plant.geometry().handbrake_on_at(goal));
        if reading.button_pressed != self.button {
            return Some(Mismatch::HandbrakeButton {
                expected_pressed: self.button,
                measured_pressed: reading.button_pressed,
            });
        }
        if (reading.angle_rad - goal).abs() > plant.tolerances().handbrake_rad || reading.on != on {
            return Some(Mismatch::Handbrake {
                expected_on: on,
                measured_on: reading.on,
            });
        }
        None
    }

    /// One period.
    pub fn step(&mut self, plant: &mut dyn Plant, elapsed_s: f64, dt_s: f64) -> Status {
        if let Err(fault) = require_holding(plant, self.limb, Control::Handbrake) {
            return Status::Failed(fault);
        }
        let unfinished = self.finished(plant);
        if elapsed_s + 1e-9 >= self.planned_s() && unfinished.is_none() {
            return Status::Done;
        }
        if let (true, Some(mismatch)) =
            (elapsed_s > self.planned_s() + TIMEOUT_MARGIN_S, unfinished)
        {
            return Status::Failed(FaultKind::MotionTimeout {
                limb: self.limb,
                mismatch,
            });
        }
        let angle_rad = self.reference.at(self.clock.tick(plant, self.limb, dt_s)).p;
        plant.command(
            self.limb,
            LimbCommand::Control(ControlReference::Handbrake {
                angle_rad,
                button: self.button,
            }),
        );
        Status::Running
    }
}
