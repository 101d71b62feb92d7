//! `lever`: the hand on the knob takes the gear lever along the H pattern's path — out of
//! gear to the neutral plane, across to another gate only within the neutral plane, then
//! along the gate — one minimum-jerk segment after another in (select, shift) space. The
//! motion is done when the lever sits in the target's detent (within a tenth of the shift
//! angle of it) with the gear the model expects engaged.

use super::fault::{FaultKind, Mismatch};
use super::module::{require_holding, ReferenceClock, Status, TIMEOUT_MARGIN_S};
use super::trajectory::{min_duration_s, Quintic};
use crate::action::{Control, Gear, LeverMove, Limb};
use crate::plant::{ControlReference, LimbCommand, Plant};

#[derive(Clone, Debug)]
struct Segment {
    select: Quintic,
    shift: Quintic,
}

/// A running gear-lever motion.
#[derive(Clone, Debug)]
pub struct LeverShift {
    limb: Limb,
    segments: Vec<Segment>,
    goal: (f64, f64),
    gear: Gear,
    detent_rad: f64,
    planned_s: f64,
    clock: ReferenceClock,
}

impl LeverShift {
    /// Plans the path from the sensed lever position.
    pub fn start(
        plant: &dyn Plant,
        limb: Limb,
        motion: LeverMove,
        nominal_s: f64,
    ) -> Result<LeverShift, FaultKind> {
        require_holding(plant, limb, Control::GearLever)?;
        let g = plant.geometry();
        let lever = plant.controls().lever;
        let (select, shift) = (lever.select_rad, lever.shift_rad);
        let here = g.gate_angle(g.nearest_gate(select));
        let b = g.shift_angle_rad;
        let goal = match motion {
            LeverMove::NeutralPlane => (here, 0.0),
            LeverMove::Gate(gate) => (g.gate_angle(gate), 0.0),
            LeverMove::Forward => (here, b),
            LeverMove::Back => (here, -b),
        };
        // The H path's corners: across only in the neutral plane.
        let mut points = vec![(select, shift)];
        if g.nearest_gate(goal.0) != g.nearest_gate(select) {
            if shift != 0.0 {
                points.push((here, 0.0));
            }
            points.push((goal.0, 0.0));
        }
        points.push(goal);
        points.dedup();
        let limits = plant.limits(limb);
        let length = g.lever_length_m;
        let shortest: Vec<f64> = points
            .windows(2)
            .map(|w| {
                let knob_m = length * ((w[1].0 - w[0].0).abs() + (w[1].1 - w[0].1).abs());
                min_duration_s(knob_m, limits)
            })
            .collect();
        let total: f64 = shortest.iter().sum();
        let scale = if total > 0.0 {
            (nominal_s / total).max(1.0)
        } else {
            1.0
        };
        let segments = points
            .windows(2)
            .zip(&shortest)
            .map(|(w, &t)| Segment {
                select: Quintic::rest_to_rest(w[0].0, w[1].0, t * scale),
                shift: Quintic::rest_to_rest(w[0].1, w[1].1, t * scale),
            })
            .collect();
        Ok(LeverShift {
            limb,
            segments,
            goal,
            gear: g.gear_at(goal.0, goal.1),
            detent_rad: 0.1 * b,
            planned_s: total * scale,
            clock: ReferenceClock::default(),
        })
    }

    /// The planned duration, s.
    pub fn planned_s(&self) -> f64 {
        self.planned_s
    }

    fn reference(&self, t: f64) -> (f64, f64) {
        let mut t = t;
        for segment in &self.segments {
            if t <= segment.select.duration_s() {
                return (segment.select.at(t).p, segment.shift.at(t).p);
            }
            t -= segment.select.duration_s();
        }
        self.goal
    }

    /// One period.
    pub fn step(&mut self, plant: &mut dyn Plant, elapsed_s: f64, dt_s: f64) -> Status {
        if let Err(fault) = require_holding(plant, self.limb, Control::GearLever) {
            return Status::Failed(fault);
        }
        let lever = plant.controls().lever;
        let in_detent = (lever.shift_rad - self.goal.1).abs() <= self.detent_rad
            && (lever.select_rad - self.goal.0).abs() <= plant.geometry().gate_width_rad();
        if elapsed_s + 1e-9 >= self.planned_s && in_detent && lever.gear == self.gear {
            return Status::Done;
        }
        if elapsed_s > self.planned_s + TIMEOUT_MARGIN_S {
            return Status::Failed(FaultKind::MotionTimeout {
                limb: self.limb,
                mismatch: Mismatch::Gear {
                    expected: self.gear,
                    measured: lever.gear,
                },
            });
        }
        let along_s = self.clock.tick(plant, self.limb, dt_s);
        let (select_rad, shift_rad) = self.reference(along_s);
        plant.command(
            self.limb,
            LimbCommand::Control(ControlReference::Lever {
                select_rad,
                shift_rad,
            }),
        );
        Status::Running
    }
}
