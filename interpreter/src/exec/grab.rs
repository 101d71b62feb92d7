//! `grab`: to a pre-grasp point offset from the grab point back along the approach, then
//! straight in; the limb closes as the last stretch ends and takes hold when within the
//! plant's capture tolerance. A grab that has not taken hold `TIMEOUT_MARGIN_S` after its
//! planned end is a fault naming the limb and the point. A foot's grab is onto the pad.

use super::fault::FaultKind;
use super::module::{Status, TIMEOUT_MARGIN_S};
use super::trajectory::{min_duration_s, PointSample, PointTrajectory};
use crate::action::{Control, Grip, Limb};
use crate::plant::{Grasp, LimbCommand, Plant, Vec3};

/// How far back along the approach the pre-grasp point is, m.
pub const PRE_GRASP_OFFSET_M: f64 = 0.05;

/// A running grab.
#[derive(Clone, Debug)]
pub struct Grab {
    limb: Limb,
    control: Control,
    grip: Grip,
    site: Vec3,
    approach: PointTrajectory,
    insert: PointTrajectory,
    approach_s: f64,
    planned_s: f64,
    closing: bool,
}

impl Grab {
    /// Plans the grab from where the limb is.
    pub fn start(
        plant: &dyn Plant,
        limb: Limb,
        control: Control,
        grip: &Grip,
        nominal_s: f64,
    ) -> Result<Grab, FaultKind> {
        let refused = |refusal| FaultKind::GraspRefused {
            limb,
            control,
            refusal,
        };
        if let Some(held) = plant.grasp(limb).control() {
            return Err(refused(crate::plant::GraspRefusal::AlreadyHolding(held)));
        }
        let site = plant
            .grab_site(control, grip)
            .ok_or(refused(crate::plant::GraspRefusal::NoSuchPoint))?;
        let pre = site.position - site.approach * PRE_GRASP_OFFSET_M;
        let now = plant.limb(limb);
        let limits = plant.limits(limb);
        let far = min_duration_s(now.position.distance(pre), limits);
        let near = min_duration_s(PRE_GRASP_OFFSET_M, limits);
        // The limits give the shortest grab; a longer nominal duration stretches both parts.
        let scale = (nominal_s / (far + near)).max(1.0);
        let (approach_s, insert_s) = (far * scale, near * scale);
        let from = PointSample {
            position: now.position,
            velocity: now.velocity,
            acceleration: now.acceleration,
        };
        let at_pre = PointSample {
            position: pre,
            velocity: Vec3::ZERO,
            acceleration: Vec3::ZERO,
        };
        // From a hand still moving (a release just before), the approach may need longer than
        // the distance alone says.
        let approach = PointTrajectory::to_rest_within(from, pre, approach_s, limits);
        let approach_s = approach.duration_s();
        Ok(Grab {
            limb,
            control,
            grip: grip.clone(),
            site: site.position,
            approach,
            insert: PointTrajectory::to_rest(at_pre, site.position, insert_s),
            approach_s,
            planned_s: approach_s + insert_s,
            closing: false,
        })
    }

    /// The planned duration, s.
    pub fn planned_s(&self) -> f64 {
        self.planned_s
    }

    /// One period.
    pub fn step(&mut self, plant: &mut dyn Plant, elapsed_s: f64, dt_s: f64) -> Status {
        if matches!(plant.grasp(self.limb), Grasp::Holding { control, .. } if control == self.control)
        {
            return Status::Done;
        }
        if elapsed_s > self.planned_s + TIMEOUT_MARGIN_S {
            // How far from where the point is now (it may have moved since the plan).
            let site = plant
                .grab_site(self.control, &self.grip)
                .map_or(self.site, |s| s.position);
            return Status::Failed(FaultKind::CaptureTimeout {
                limb: self.limb,
                point: self.grip.point.clone(),
                distance_m: plant.limb(self.limb).position.distance(site),
            });
        }
        let next = elapsed_s + dt_s;
        // Close at the end of the last stretch: a limb that took hold earlier, anywhere within
        // the capture tolerance, would be pulled onto the point in one step.
        if next >= self.planned_s && !self.closing {
            if let Err(refusal) = plant.request_grasp(self.limb, self.control, &self.grip) {
                return Status::Failed(FaultKind::GraspRefused {
                    limb: self.limb,
                    control: self.control,
                    refusal,
                });
            }
            self.closing = true;
        }
        let target = if next <= self.approach_s {
            self.approach.at(next)
        } else {
            self.insert.at(next - self.approach_s)
        };
        // A point that moved since the plan (a pad springing back) is followed: its offset is
        // blended in smoothly over the whole grab (nothing for a point that stays put).
        let moved = plant
            .grab_site(self.control, &self.grip)
            .map_or(Vec3::ZERO, |site| site.position - self.site);
        let tau = (next / self.planned_s).clamp(0.0, 1.0);
        let blend = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
        plant.command(
            self.limb,
            LimbCommand::Point {
                position: target.position + moved * blend,
                velocity: target.velocity,
            },
        );
        Status::Running
    }
}
