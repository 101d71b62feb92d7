//! `hold`: keep the control where it is for the binding's duration. The limb keeps its last
//! command (a foot its travel, a hand its point); only time passes.

use super::fault::FaultKind;
use super::module::{require_holding, Status};
use crate::action::{Control, Limb};
use crate::plant::Plant;

/// A running hold.
#[derive(Clone, Debug)]
pub struct HoldStill {
    duration_s: f64,
}

impl HoldStill {
    /// Starts holding; the limb must hold the control.
    pub fn start(
        plant: &dyn Plant,
        limb: Limb,
        control: Control,
        duration_s: f64,
    ) -> Result<HoldStill, FaultKind> {
        require_holding(plant, limb, control)?;
        Ok(HoldStill { duration_s })
    }

    /// The duration: the binding's, exactly (a hold is time, not a motion).
    pub fn planned_s(&self) -> f64 {
        self.duration_s
    }

    /// Done once the duration has passed.
    pub fn step(&mut self, elapsed_s: f64) -> Status {
        if elapsed_s + 1e-9 >= self.duration_s {
            Status::Done
        } else {
            Status::Running
        }
    }
}
