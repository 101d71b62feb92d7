//! `turn`: the wheel by an arc, with one hand or a synchronized group. The group follows ONE
//! reference, the wheel angle θ(t) (minimum jerk from the sensed angle), and every control
//! period each hand's target is derived from θ(t) and that hand's grip on the rim — so the
//! hands stay coupled for the whole motion, not only at the start. The duration is the
//! longest any member needs for its arc under its limits (or the nominal one, if longer).
//!
//! A correction the grammar never sees: when a hand's grip slips, the others hold the wheel
//! where it is, the hand regrabs at its grab point nearest where it is on the rim (a
//! [`Grab`]), and the turn resumes with what was left of the arc, re-planned from the sensed
//! angle. At most [`MAX_REGRABS`] per turn; one more slip is a fault.
//!
//! Measured while it runs: the largest difference between the hands' arc progress (each
//! hand's sensed angle on the rim from where the current reference started), the largest
//! difference between the reference and the sensed wheel angle, each hand's slip along the
//! rim (its angle against its grip's) and the largest force a grip carried.

use super::fault::{FaultKind, Mismatch};
use super::grab::Grab;
use super::module::{Status, TIMEOUT_MARGIN_S};
use super::trajectory::{min_duration_s, Quintic};
use crate::action::{Control, Grip, Limb};
use crate::plant::{Grasp, LimbCommand, Plant, Vec3};
use std::f64::consts::TAU;

/// How many regrabs one turn may make.
pub const MAX_REGRABS: usize = 3;

#[derive(Clone, Debug)]
struct Hand {
    limb: Limb,
    /// The grip's angle on the rim relative to the wheel, rad.
    offset_rad: f64,
    /// The hand's sensed angle on the rim when the current reference started, rad.
    start_rad: f64,
}

#[derive(Clone, Debug)]
enum Phase {
    /// Following the reference, which started at this elapsed time.
    Turning { since_s: f64 },
    /// A hand regrabbing since this elapsed time, the others holding the wheel.
    Regrabbing {
        limb: Limb,
        grab: Box<Grab>,
        since_s: f64,
    },
}

/// A running turn.
#[derive(Clone, Debug)]
pub struct Turn {
    hands: Vec<Hand>,
    reference: Quintic,
    goal_rad: f64,
    arc_rad: f64,
    nominal_s: f64,
    phase: Phase,
    /// Every hand's grab points on the rim, for a regrab.
    grips: Vec<(Limb, Grip)>,
    n_regrabs: usize,
    planned_s: f64,
    max_progress_difference_rad: f64,
    max_tracking_error_rad: f64,
    /// The sum of the squared tracking errors over the periods sampled, rad², and how many.
    tracking_sum_sq_rad2: f64,
    tracking_samples: usize,
    /// The largest squeeze between the hands the plant reported while turning, N.
    max_squeeze_n: Option<f64>,
    max_rim_slip_rad: f64,
    max_grip_force_n: f64,
}

/// `angle` moved by whole turns to lie within half a turn of `near`.
fn unwrap_near(angle: f64, near: f64) -> f64 {
    angle + TAU * ((near - angle) / TAU).round()
}

/// The minimum-jerk wheel-angle reference from the sensed angle to `goal`, slow enough for
/// every hand.
fn reference(plant: &dyn Plant, hands: &[Hand], goal_rad: f64, nominal_s: f64) -> Quintic {
    let from = plant.controls().wheel_angle_rad;
    let arc_m = (goal_rad - from).abs() * plant.geometry().rim_radius_m;
    let duration_s = hands
        .iter()
        .map(|h| min_duration_s(arc_m, plant.turning_limits(h.limb)))
        .fold(nominal_s, f64::max);
    Quintic::rest_to_rest(from, goal_rad, duration_s)
}

impl Turn {
    /// Plans the turn from the sensed wheel angle to `goal_rad` (the model's angle after it,
    /// where known) or else by `arc_rad`; every hand must hold the rim. `grips` are the grab
    /// points a hand may regrab at (each limb's wheel grabs with a rim angle).
    pub fn start(
        plant: &dyn Plant,
        hands: &[Limb],
        arc_rad: f64,
        goal_rad: Option<f64>,
        nominal_s: f64,
        grips: &[(Limb, Grip)],
    ) -> Result<Turn, FaultKind> {
        let geometry = plant.geometry();
        let mut members = Vec::with_capacity(hands.len());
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
        }
        // The model's angle at the end, where the executor knows it: a turn relative to the
        // sensed angle would carry every earlier turn's error and every drift after a release
        // into the next (measured on the physics plant: 2.06° off after a lane change's four
        // steps, past the 2° the model allows).
        let goal_rad = goal_rad.unwrap_or(plant.controls().wheel_angle_rad + arc_rad);
        let reference = reference(plant, &members, goal_rad, nominal_s);
        Ok(Turn {
            hands: members,
            planned_s: reference.duration_s(),
            reference,
            goal_rad,
            arc_rad,
            nominal_s,
            phase: Phase::Turning { since_s: 0.0 },
            grips: grips
                .iter()
                .filter(|(limb, grip)| hands.contains(limb) && grip.rim_angle_deg.is_some())
                .cloned()
                .collect(),
            n_regrabs: 0,
            max_progress_difference_rad: 0.0,
            max_tracking_error_rad: 0.0,
            tracking_sum_sq_rad2: 0.0,
            tracking_samples: 0,
            max_squeeze_n: None,
            max_rim_slip_rad: 0.0,
            max_grip_force_n: 0.0,
        })
    }

    /// The planned duration, s (growing with each regrab).
    pub fn planned_s(&self) -> f64 {
        self.planned_s
    }

    /// Regrabs made.
    pub fn n_regrabs(&self) -> usize {
        self.n_regrabs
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

    /// The wheel-angle reference `elapsed_s` after the turn started, rad (during a regrab,
    /// where the reference stands).
    pub fn reference_rad(&self, elapsed_s: f64) -> f64 {
        let since_s = match self.phase {
            Phase::Turning { since_s } | Phase::Regrabbing { since_s, .. } => since_s,
        };
        self.reference.at(elapsed_s - since_s).p
    }

    /// The largest squeeze between the hands while turning, N (`None` on a plant without
    /// forces, or with one hand).
    pub fn max_squeeze_n(&self) -> Option<f64> {
        self.max_squeeze_n
    }

    /// The tracking errors sampled (one a control period while turning): their sum of squares,
    /// degrees², and how many.
    pub fn tracking_squares_deg2(&self) -> (f64, usize) {
        (
            self.tracking_sum_sq_rad2 * (180.0 / std::f64::consts::PI).powi(2),
            self.tracking_samples,
        )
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

    /// A hand's grip slipped `elapsed_s` into the turn: the others hold the wheel and the hand
    /// regrabs at its nearest grab point. Refused (the slip stays a fault) for a hand not in
    /// the turn, a second slip during a regrab, past [`MAX_REGRABS`], or with no grab point.
    pub fn regrab(&mut self, plant: &mut dyn Plant, limb: Limb, elapsed_s: f64) -> bool {
        if !matches!(self.phase, Phase::Turning { .. })
            || self.n_regrabs >= MAX_REGRABS
            || !self.hands.iter().any(|h| h.limb == limb)
        {
            return false;
        }
        let geometry = plant.geometry();
        let here = geometry.rim_angle_of(plant.limb(limb).position);
        let off = |grip: &Grip| {
            let angle = grip.rim_angle_deg.unwrap_or(0.0).to_radians();
            (unwrap_near(angle, here) - here).abs()
        };
        let Some(grip) = self
            .grips
            .iter()
            .filter(|(l, _)| *l == limb)
            .map(|(_, g)| g)
            .min_by(|a, b| off(a).total_cmp(&off(b)))
            .cloned()
        else {
            return false;
        };
        let Ok(grab) = Grab::start(plant, limb, Control::Wheel, &grip, 0.0) else {
            return false;
        };
        for hand in self.hands.iter().filter(|h| h.limb != limb) {
            let position = plant.limb(hand.limb).position;
            plant.command(
                hand.limb,
                LimbCommand::Point {
                    position,
                    velocity: Vec3::ZERO,
                },
            );
        }
        self.planned_s = elapsed_s + grab.planned_s();
        self.phase = Phase::Regrabbing {
            limb,
            grab: Box::new(grab),
            since_s: elapsed_s,
        };
        self.n_regrabs += 1;
        true
    }

    fn measure(&mut self, plant: &dyn Plant, since_s: f64, elapsed_s: f64) -> f64 {
        let geometry = plant.geometry();
        let t = elapsed_s - since_s;
        let progressed = self.reference.at(t).p - self.reference.at(0.0).p;
        let (mut least, mut most) = (f64::INFINITY, f64::NEG_INFINITY);
        for hand in &self.hands {
            let now = geometry.rim_angle_of(plant.limb(hand.limb).position);
            let progress = unwrap_near(now - hand.start_rad, progressed);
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
        let error = (self.reference.at(t).p - wheel).abs();
        self.max_tracking_error_rad = self.max_tracking_error_rad.max(error);
        self.tracking_sum_sq_rad2 += error * error;
        self.tracking_samples += 1;
        if let Some(squeeze) = plant.squeeze_force_n() {
            self.max_squeeze_n = Some(self.max_squeeze_n.map_or(squeeze, |m| m.max(squeeze)));
        }
        wheel
    }

    /// One period.
    pub fn step(&mut self, plant: &mut dyn Plant, elapsed_s: f64, dt_s: f64) -> Status {
        match &mut self.phase {
            Phase::Regrabbing {
                limb,
                grab,
                since_s,
            } => match grab.step(plant, elapsed_s - *since_s, dt_s) {
                Status::Running => Status::Running,
                Status::Failed(fault) => Status::Failed(fault),
                Status::Done => {
                    let limb = *limb;
                    if let Grasp::Holding {
                        rim_offset_rad: Some(offset),
                        ..
                    } = plant.grasp(limb)
                    {
                        if let Some(hand) = self.hands.iter_mut().find(|h| h.limb == limb) {
                            hand.offset_rad = offset;
                        }
                    }
                    self.resume(plant, elapsed_s);
                    self.turning_step(plant, elapsed_s, dt_s)
                }
            },
            Phase::Turning { .. } => self.turning_step(plant, elapsed_s, dt_s),
        }
    }

    /// Re-plans what is left of the arc from the sensed angle, from every hand's grip now.
    fn resume(&mut self, plant: &dyn Plant, elapsed_s: f64) {
        let geometry = plant.geometry();
        for hand in &mut self.hands {
            hand.start_rad = geometry.rim_angle_of(plant.limb(hand.limb).position);
        }
        let left = plant.controls().wheel_angle_rad - self.goal_rad;
        let nominal = if self.arc_rad == 0.0 {
            0.0
        } else {
            self.nominal_s * (left / self.arc_rad).abs()
        };
        self.reference = reference(plant, &self.hands, self.goal_rad, nominal);
        self.planned_s = elapsed_s + self.reference.duration_s();
        self.phase = Phase::Turning { since_s: elapsed_s };
    }

    fn turning_step(&mut self, plant: &mut dyn Plant, elapsed_s: f64, dt_s: f64) -> Status {
        let since_s = match self.phase {
            Phase::Turning { since_s } => since_s,
            Phase::Regrabbing { since_s, .. } => since_s,
        };
        let wheel = self.measure(plant, since_s, elapsed_s);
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
        if elapsed_s + 1e-9 >= self.planned_s
            && (wheel - self.goal_rad).abs() <= plant.tolerances().wheel_rad
        {
            return Status::Done;
        }
        if elapsed_s > self.planned_s + TIMEOUT_MARGIN_S {
            return Status::Failed(FaultKind::MotionTimeout {
                limb: first,
                mismatch: Mismatch::WheelAngle {
                    expected_deg: self.goal_rad.to_degrees(),
                    measured_deg: wheel.to_degrees(),
                },
            });
        }
        let theta = self.reference.at(elapsed_s - since_s + dt_s);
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
