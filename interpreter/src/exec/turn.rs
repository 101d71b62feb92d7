//! `turn`: the wheel by an arc, with one hand or a synchronized group. The group follows ONE
//! reference, the wheel angle θ(t) (minimum jerk from the sensed angle), and every control
//! period each hand's target is derived from θ(t) and that hand's grip on the rim — so the
//! hands stay coupled for the whole motion, not only at the start. The duration is the
//! longest any member needs for its arc under its limits (or the nominal one, if longer).
//!
//! Measured while it runs: the largest difference between the hands' arc progress (each
//! hand's sensed angle on the rim from where it started), the largest difference between the
//! reference and the sensed wheel angle, each hand's slip along the rim (its angle against
//! its grip's) and the largest force a grip carried.

use super::fault::{FaultKind, Mismatch};
use super::module::{Status, TIMEOUT_MARGIN_S};
use super::trajectory::{min_duration_s, Quintic};
use crate::action::{Control, Limb};
use crate::plant::{Grasp, LimbCommand, Plant};
use std::f64::consts::TAU;

/// How near its goal the wheel must be for the turn to be done, rad (0.5°).
const GOAL_TOLERANCE_RAD: f64 = 0.5 * std::f64::consts::PI / 180.0;

#[derive(Clone, Debug)]
struct Hand {
    limb: Limb,
    /// The grip's angle on the rim relative to the wheel, rad.
    offset_rad: f64,
    /// The hand's sensed angle on the rim at the start, rad.
    start_rad: f64,
}

/// A running turn.
#[derive(Clone, Debug)]
pub struct Turn {
    hands: Vec<Hand>,
    reference: Quintic,
    goal_rad: f64,
    max_progress_difference_rad: f64,
    max_tracking_error_rad: f64,
    max_rim_slip_rad: f64,
    max_grip_force_n: f64,
}

/// `angle` moved by whole turns to lie within half a turn of `near`.
fn unwrap_near(angle: f64, near: f64) -> f64 {
    angle + TAU * ((near - angle) / TAU).round()
}

impl Turn {
    /// Plans the turn from the sensed wheel angle; every hand must hold the rim.
    pub fn start(
        plant: &dyn Plant,
        hands: &[Limb],
        arc_rad: f64,
        nominal_s: f64,
    ) -> Result<Turn, FaultKind> {
        let geometry = plant.geometry();
        let mut members = Vec::with_capacity(hands.len());
        let mut duration_s = nominal_s;
        for &limb in hands {
            match plant.grasp(limb) {
                Grasp::Holding {
                    control: Control::Wheel,
                    rim_offset_rad: Some(offset_rad),
                    ..
                } => members.push(Hand {
                    limb,
                    offset_rad,
                    start_rad: geometry.rim_angle_of(plant.limb(limb).position),
                }),
                other => {
                    return Err(FaultKind::NotHolding {
                        limb,
                        control: Control::Wheel,
                        holds: other.control(),
                    })
                }
            }
            let arc_m = arc_rad.abs() * geometry.rim_radius_m;
            duration_s = duration_s.max(min_duration_s(arc_m, plant.limits(limb)));
        }
        let from = plant.controls().wheel_angle_rad;
        let goal_rad = from + arc_rad;
        Ok(Turn {
            hands: members,
            reference: Quintic::rest_to_rest(from, goal_rad, duration_s),
            goal_rad,
            max_progress_difference_rad: 0.0,
            max_tracking_error_rad: 0.0,
            max_rim_slip_rad: 0.0,
            max_grip_force_n: 0.0,
        })
    }

    /// The planned duration, s.
    pub fn planned_s(&self) -> f64 {
        self.reference.duration_s()
    }

    /// The largest difference between two hands' arc progress so far, degrees (0 for one
    /// hand).
    pub fn max_progress_difference_deg(&self) -> f64 {
        self.max_progress_difference_rad.to_degrees()
    }

    /// The largest difference between the reference and the sensed wheel angle so far,
    /// degrees.
    pub fn max_tracking_error_deg(&self) -> f64 {
        self.max_tracking_error_rad.to_degrees()
    }

    /// The largest distance along the rim between a hand and its grip point (where the grip
    /// should be at the sensed wheel angle) so far, degrees.
    pub fn max_rim_slip_deg(&self) -> f64 {
        self.max_rim_slip_rad.to_degrees()
    }

    /// The largest force a hand's grip carried so far, N (on a two-hand turn, what the hands
    /// squeeze or pull the rim with).
    pub fn max_grip_force_n(&self) -> f64 {
        self.max_grip_force_n
    }

    /// The hands.
    pub fn hands(&self) -> Vec<Limb> {
        self.hands.iter().map(|h| h.limb).collect()
    }

    fn measure(&mut self, plant: &dyn Plant, elapsed_s: f64) -> f64 {
        let geometry = plant.geometry();
        let (mut least, mut most) = (f64::INFINITY, f64::NEG_INFINITY);
        for hand in &self.hands {
            let now = geometry.rim_angle_of(plant.limb(hand.limb).position);
            let progress = unwrap_near(
                now - hand.start_rad,
                self.reference.at(elapsed_s).p - self.reference.at(0.0).p,
            );
            least = least.min(progress);
            most = most.max(progress);
        }
        if self.hands.len() > 1 {
            self.max_progress_difference_rad = self.max_progress_difference_rad.max(most - least);
        }
        let wheel = plant.controls().wheel_angle_rad;
        for hand in &self.hands {
            let now = geometry.rim_angle_of(plant.limb(hand.limb).position);
            let grip = hand.offset_rad + wheel;
            let slip = (now - unwrap_near(grip, now)).abs();
            self.max_rim_slip_rad = self.max_rim_slip_rad.max(slip);
            self.max_grip_force_n = self.max_grip_force_n.max(plant.contact_force_n(hand.limb));
        }
        let error = (self.reference.at(elapsed_s).p - wheel).abs();
        self.max_tracking_error_rad = self.max_tracking_error_rad.max(error);
        wheel
    }

    /// One period.
    pub fn step(&mut self, plant: &mut dyn Plant, elapsed_s: f64, dt_s: f64) -> Status {
        let wheel = self.measure(plant, elapsed_s);
        let Some(first) = self.hands.first().map(|h| h.limb) else {
            return Status::Done;
        };
        for hand in &self.hands {
            if plant.grasp(hand.limb).control() != Some(Control::Wheel) {
                return Status::Failed(FaultKind::NotHolding {
                    limb: hand.limb,
                    control: Control::Wheel,
                    holds: plant.grasp(hand.limb).control(),
                });
            }
        }
        if elapsed_s + 1e-9 >= self.planned_s()
            && (wheel - self.goal_rad).abs() <= GOAL_TOLERANCE_RAD
        {
            return Status::Done;
        }
        if elapsed_s > self.planned_s() + TIMEOUT_MARGIN_S {
            return Status::Failed(FaultKind::MotionTimeout {
                limb: first,
                mismatch: Mismatch::WheelAngle {
                    expected_deg: self.goal_rad.to_degrees(),
                    measured_deg: wheel.to_degrees(),
                },
            });
        }
        let theta = self.reference.at(elapsed_s + dt_s);
        let geometry = plant.geometry().clone();
        for hand in &self.hands {
            let rim = hand.offset_rad + theta.p;
            plant.command(
                hand.limb,
                LimbCommand::Point {
                    position: geometry.rim_point(rim),
                    velocity: geometry.rim_velocity(rim, theta.v),
                },
            );
        }
        Status::Running
    }
}
