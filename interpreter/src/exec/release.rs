//! `release`: let go at once, then retreat from the control back the way a grab comes in
//! (`PRE_GRASP_OFFSET_M`), clear of it. The limb stays there until its next action.

use super::fault::FaultKind;
use super::grab::PRE_GRASP_OFFSET_M;
use super::module::{require_holding, Status, TIMEOUT_MARGIN_S};
use super::trajectory::{min_duration_s, PointSample, PointTrajectory};
use crate::action::{Control, Grip, Limb};
use crate::plant::{LimbCommand, Plant, Vec3};

/// A running release.
#[derive(Clone, Debug)]
pub struct Release {
    limb: Limb,
    retreat: PointTrajectory,
    to: Vec3,
}

impl Release {
    /// Lets go and plans the retreat.
    pub fn start(
        plant: &mut dyn Plant,
        limb: Limb,
        control: Control,
        nominal_s: f64,
    ) -> Result<Release, FaultKind> {
        require_holding(plant, limb, control)?;
        let here = plant.limb(limb);
        // Back along the direction a grab of this control comes in by (the rim: toward the
        // driver; a pad: against its press; the lever, stalk and handbrake: up or back).
        let grip = Grip {
            point: String::new(),
            rim_angle_deg: Some(plant.geometry().rim_angle_of(here.position).to_degrees()),
        };
        let approach = plant
            .grab_site(control, &grip)
            .map_or(Vec3::new(0.0, 0.0, -1.0), |site| site.approach);
        plant.release(limb);
        let to = here.position - approach * PRE_GRASP_OFFSET_M;
        let duration_s = nominal_s.max(min_duration_s(PRE_GRASP_OFFSET_M, plant.limits(limb)));
        let from = PointSample {
            position: here.position,
            velocity: here.velocity,
            acceleration: here.acceleration,
        };
        Ok(Release {
            limb,
            retreat: PointTrajectory::to_rest_within(from, to, duration_s, plant.limits(limb)),
            to,
        })
    }

    /// The planned duration, s.
    pub fn planned_s(&self) -> f64 {
        self.retreat.duration_s()
    }

    /// One period.
    pub fn step(&mut self, plant: &mut dyn Plant, elapsed_s: f64, dt_s: f64) -> Status {
        let distance_m = plant.limb(self.limb).position.distance(self.to);
        if elapsed_s + 1e-9 >= self.planned_s() && distance_m <= plant.tolerances().clear_m {
            return Status::Done;
        }
        if elapsed_s > self.planned_s() + TIMEOUT_MARGIN_S {
            return Status::Failed(FaultKind::Unreached {
                limb: self.limb,
                distance_m,
            });
        }
        let target = self.retreat.at(elapsed_s + dt_s);
        plant.command(
            self.limb,
            LimbCommand::Point {
                position: target.position,
                velocity: target.velocity,
            },
        );
        Status::Running
    }
}
