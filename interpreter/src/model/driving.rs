//! The driving rules: what a driving examiner checks, judged after every tick and at every
//! task's end, on the car state of [`super::car`].
//!
//! Rules about a state that lasts (the car standing unheld, the handbrake on while moving…) are
//! reported on the tick that brings the state about, not again on every tick it lasts. Rules
//! about a task (where it leaves the wheel, a lane change's signal and S-curve, parking) are
//! judged when the task ends, from what the model recorded while it ran ([`TaskProgress`],
//! which exists only while a task runs, so it never enlarges the state a search interns
//! between tasks).
//!
//! What the limbs may do to the controls (ranges, grips, synchronization) is in `super` and
//! `super::controls`; this module is only about driving.

use super::car::{advance, Change, Direction, Drive, Motion};
use super::controls::milli;
use super::{CockpitModel, Hold, Violation, ViolationKind};
use crate::action::{
    Action, Binding, Control, Gear, HandbrakeMove, LeverMove, Limb, StalkPosition,
};
use crate::task::{Side, TaskIntent, WheelIntent};

/// What a running task has recorded, for the judgement at its end.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(super) struct TaskProgress {
    /// The wheel's angle at the task's start, millidegrees.
    start_mdeg: i64,
    /// Where the task means to leave the wheel, millidegrees.
    target_mdeg: i64,
    lane_change: Option<Side>,
    ends_parked: bool,
    /// ∫(θ − θ₀) dt over the task, millidegree-milliseconds (trapezoids over the ticks): the
    /// car's heading change, up to a factor.
    angle_integral: i64,
    /// ∫|θ − θ₀| dt, the same units.
    angle_abs_integral: i64,
    /// ∫∫(θ − θ₀) dt dt, millidegree-millisecond² (trapezoids of the heading): the car's
    /// sideways displacement, up to a factor; its sign says which lane the car ends in.
    offset_integral: i128,
    /// The lever went out of gear while the car moved (a shift passes through neutral; a task
    /// that leaves it there has the car coast).
    neutral_while_moving: bool,
}

/// What the rules need of the state before a tick.
pub(super) struct Before {
    motion: Motion,
    /// Which hands held the wheel.
    wheel_hands: [bool; 2],
    throttle: bool,
    wheel_mdeg: i64,
    stalk: StalkPosition,
    signal_ms: i64,
    faults: Faults,
}

/// The lasting faults a state has.
#[derive(Clone, Copy, PartialEq, Eq)]
struct Faults {
    not_held: bool,
    stall: bool,
    handbrake_moving: bool,
    brake_with_accelerator: bool,
    hands_off_moving: bool,
}

/// Thousandths of travel within which a pedal is at its end stop (thirds do not add up).
const END_STOP: i64 = 2;

const HANDS: [Limb; 2] = [Limb::LeftHand, Limb::RightHand];

/// The terminal a rule blames: the first of the tick's terminals the first preference picks,
/// else the second's, and so on; else the tick's first terminal. Preferences go from the
/// likeliest cause to the least.
fn blame(tick: &[&Binding], prefer: &[&dyn Fn(&Binding) -> bool]) -> String {
    prefer
        .iter()
        .find_map(|p| tick.iter().find(|b| p(b)))
        .or(tick.first())
        .map_or_else(String::new, |b| b.terminal.clone())
}

/// A motion of `control`.
fn moves(control: Control) -> impl Fn(&Binding) -> bool {
    move |b: &Binding| b.control == control && b.is_motion()
}

/// Any terminal on `control`.
fn on(control: Control) -> impl Fn(&Binding) -> bool {
    move |b: &Binding| b.control == control
}

fn violation(kind: ViolationKind, terminal: String, message: String) -> Violation {
    Violation {
        kind,
        terminal,
        task: None,
        message,
    }
}

impl CockpitModel {
    fn clutch_up(&self) -> bool {
        self.travel[2] <= END_STOP
    }

    fn clutch_down(&self) -> bool {
        self.travel[2] >= self.clutch_pressed
    }

    fn holds_wheel(&self, hand: Limb) -> bool {
        matches!(
            &self.limbs[hand.index()],
            Hold::On {
                control: Control::Wheel,
                ..
            }
        )
    }

    fn faults(&self) -> Faults {
        let stopped = !self.motion.is_moving();
        let in_gear = self.gear() != Gear::Neutral;
        Faults {
            not_held: stopped
                && self.travel[1] == 0
                && !self.handbrake_up
                && !(in_gear && self.clutch_up()),
            stall: stopped && in_gear && self.clutch_up(),
            handbrake_moving: !stopped && self.handbrake_up,
            brake_with_accelerator: self.travel[0] > 0 && self.travel[1] > 0,
            hands_off_moving: !stopped && !HANDS.iter().any(|&h| self.holds_wheel(h)),
        }
    }

    /// The state the rules compare a tick's outcome with.
    pub(super) fn before_tick(&self) -> Before {
        Before {
            motion: self.motion,
            wheel_hands: HANDS.map(|h| self.holds_wheel(h)),
            throttle: self.travel[0] > 0,
            wheel_mdeg: self.wheel_mdeg,
            stalk: self.stalk,
            signal_ms: self.signal_ms,
            faults: self.faults(),
        }
    }

    /// What is wrong with `limb` taking hold of pedal `control`, if anything: the left foot
    /// works the clutch, the right foot the accelerator and the brake, one foot a pedal.
    pub(super) fn pedal_foot_problem(&self, limb: Limb, control: Control) -> Option<String> {
        let own = match control {
            Control::Clutch => Limb::LeftFoot,
            Control::Accelerator | Control::Brake => Limb::RightFoot,
            _ => return None,
        };
        if limb != own {
            return Some(format!(
                "{} takes the {}, which is the {}'s pedal",
                limb.as_str(),
                control.as_str(),
                own.as_str()
            ));
        }
        Limb::ALL
            .into_iter()
            .find(|&other| {
                other != limb
                    && matches!(&self.limbs[other.index()], Hold::On { control: c, .. } if *c == control)
            })
            .map(|other| {
                format!(
                    "{} takes the {}, which {} is already on",
                    limb.as_str(),
                    control.as_str(),
                    other.as_str()
                )
            })
    }

    /// Judges a tick whose terminals have been applied: time passes, the car moves, and every
    /// driving rule the tick breaks is reported.
    pub(super) fn judge_tick(&mut self, tick: &[&Binding], before: &Before) -> Vec<Violation> {
        let mut out = Vec::new();
        if tick.is_empty() {
            return out;
        }
        let dt_ms = tick.iter().map(|b| milli(b.duration_s)).max().unwrap_or(0);

        // The lever: never with the throttle down, never against the way the car goes.
        if let Some(lever) = tick
            .iter()
            .find(|b| b.control == Control::GearLever && b.is_motion())
        {
            if matches!(lever.action(), Some(Action::Lever(LeverMove::NeutralPlane)))
                && before.motion.is_moving()
            {
                if let Some(task) = self.task.as_mut() {
                    task.neutral_while_moving = true;
                }
            }
            if before.throttle || self.travel[0] > 0 {
                out.push(violation(
                    ViolationKind::ThrottleDuringShift,
                    lever.terminal.clone(),
                    "the gear lever moves while the accelerator is pressed".into(),
                ));
            }
            let gear = self.gear();
            let against = match before.motion.direction() {
                Some(Direction::Forward) => gear == Gear::Reverse,
                Some(Direction::Backward) => !matches!(gear, Gear::Neutral | Gear::Reverse),
                None => false,
            };
            if against {
                out.push(violation(
                    ViolationKind::GearAgainstTravel,
                    lever.terminal.clone(),
                    format!(
                        "gear {} selected while the car moves {}",
                        gear.as_str(),
                        if before.motion.direction() == Some(Direction::Forward) {
                            "forward"
                        } else {
                            "backward"
                        }
                    ),
                ));
            }
        }

        // A lane change: steer only on the signal, and record the steering for the S-curve.
        let signal_min_ms = self.signal_min_ms;
        if let Some(task) = self.task.as_mut() {
            if let Some(side) = task.lane_change {
                let turn = tick
                    .iter()
                    .find(|b| matches!(b.action(), Some(Action::Turn { .. })));
                if let Some(turn) = turn {
                    let signal = match side {
                        Side::Left => StalkPosition::Left,
                        Side::Right => StalkPosition::Right,
                    };
                    if before.stalk != signal || before.signal_ms < signal_min_ms {
                        out.push(violation(
                            ViolationKind::SteerWithoutSignal,
                            turn.terminal.clone(),
                            if before.stalk == signal {
                                format!(
                                    "the lane change steers {:.1} s after the {} signal came on, before {:.1} s",
                                    before.signal_ms as f64 / 1000.0,
                                    side.as_str(),
                                    signal_min_ms as f64 / 1000.0
                                )
                            } else {
                                format!(
                                    "the lane change to the {} steers without the {} signal on",
                                    side.as_str(),
                                    side.as_str()
                                )
                            },
                        ));
                    }
                }
                let from = before.wheel_mdeg.saturating_sub(task.start_mdeg);
                let to = self.wheel_mdeg.saturating_sub(task.start_mdeg);
                let heading_before = task.angle_integral;
                task.angle_integral = task
                    .angle_integral
                    .saturating_add(from.saturating_add(to).saturating_mul(dt_ms) / 2);
                task.offset_integral = task.offset_integral.saturating_add(
                    (i128::from(heading_before) + i128::from(task.angle_integral))
                        * i128::from(dt_ms)
                        / 2,
                );
                task.angle_abs_integral = task.angle_abs_integral.saturating_add(
                    from.saturating_abs()
                        .saturating_add(to.saturating_abs())
                        .saturating_mul(dt_ms)
                        / 2,
                );
            }
        }

        // The signal's time in its detent, kept only up to what the rule asks (a small state).
        self.signal_ms = if self.stalk != before.stalk || self.stalk == StalkPosition::Off {
            0
        } else {
            self.signal_ms.saturating_add(dt_ms).min(signal_min_ms)
        };

        // The car.
        let gear = self.gear();
        let drive = Drive {
            gear: match gear {
                Gear::Neutral => None,
                Gear::Reverse => Some(Direction::Backward),
                _ => Some(Direction::Forward),
            },
            clutch_up: self.clutch_up(),
            clutch_down: self.clutch_down(),
            throttle: self.travel[0] > 0,
            brake: self.travel[1],
            handbrake: self.handbrake_up,
        };
        let (motion, change) = advance(self.motion, drive, dt_ms, &self.car);
        self.motion = motion;
        if change == Change::MovedOff && !matches!(gear, Gear::First | Gear::Reverse) {
            out.push(violation(
                ViolationKind::WrongGearToMoveOff,
                blame(
                    tick,
                    &[
                        &moves(Control::Handbrake),
                        &moves(Control::Brake),
                        &moves(Control::Clutch),
                    ],
                ),
                format!("the car moves off in gear {}", gear.as_str()),
            ));
        }

        // A hand on the wheel whenever the car moves: a release counts at once, a grab once
        // its tick is over.
        let releases_wheel = |b: &Binding| {
            b.control == Control::Wheel && matches!(b.action(), Some(Action::Release))
        };
        let through = HANDS.iter().zip(before.wheel_hands).any(|(&hand, held)| {
            held && !tick
                .iter()
                .any(|b| releases_wheel(b) && b.limb() == Some(hand))
        });
        let moving = before.motion.is_moving() || motion.is_moving();
        if moving && !through && !before.faults.hands_off_moving {
            out.push(violation(
                ViolationKind::HandsOffWheel,
                blame(tick, &[&releases_wheel]),
                "no hand holds the wheel while the car moves".into(),
            ));
        }

        // Lasting faults, on the tick that brings them about.
        let after = self.faults();
        if after.not_held && !before.faults.not_held {
            out.push(violation(
                ViolationKind::CarNotHeld,
                blame(
                    tick,
                    &[
                        &moves(Control::Brake),
                        &moves(Control::Handbrake),
                        &moves(Control::Clutch),
                        &moves(Control::GearLever),
                        &on(Control::Brake),
                    ],
                ),
                "the car stands with nothing holding it: no brake, no handbrake, no gear with the clutch up".into(),
            ));
        }
        if after.stall && !before.faults.stall {
            out.push(violation(
                ViolationKind::Stall,
                blame(
                    tick,
                    &[
                        &moves(Control::Clutch),
                        &moves(Control::GearLever),
                        &moves(Control::Brake),
                    ],
                ),
                format!(
                    "the car stands in gear {} with the clutch up: the engine stalls",
                    gear.as_str()
                ),
            ));
        }
        // Pulled while rolling counts even when the car stands by the tick's end.
        let pulled_rolling = before.motion.is_moving()
            && tick
                .iter()
                .any(|b| matches!(b.action(), Some(Action::Handbrake(HandbrakeMove::Up))));
        if (after.handbrake_moving && !before.faults.handbrake_moving) || pulled_rolling {
            out.push(violation(
                ViolationKind::HandbrakeWhileMoving,
                blame(
                    tick,
                    &[
                        &moves(Control::Handbrake),
                        &moves(Control::Brake),
                        &moves(Control::Clutch),
                    ],
                ),
                "the car moves with the handbrake on".into(),
            ));
        }
        if after.brake_with_accelerator && !before.faults.brake_with_accelerator {
            out.push(violation(
                ViolationKind::BrakeWithAccelerator,
                blame(
                    tick,
                    &[
                        &moves(Control::Accelerator),
                        &moves(Control::Brake),
                        &on(Control::Accelerator),
                        &on(Control::Brake),
                    ],
                ),
                "the brake and the accelerator are pressed together".into(),
            ));
        }
        out
    }

    /// Starts judging a task: what it intends, from where the wheel is now.
    pub fn begin_task(&mut self, intent: &TaskIntent) {
        let target_mdeg = match intent.wheel {
            WheelIntent::Keep => self.wheel_mdeg,
            WheelIntent::By(arc) => self.wheel_mdeg.saturating_add(milli(arc)),
            WheelIntent::To(angle) => milli(angle),
        };
        self.task = Some(TaskProgress {
            start_mdeg: self.wheel_mdeg,
            target_mdeg,
            lane_change: intent.lane_change,
            ends_parked: intent.ends_parked,
            angle_integral: 0,
            angle_abs_integral: 0,
            offset_integral: 0,
            neutral_while_moving: false,
        });
    }

    /// Ends the task begun last and judges it; its violations name `terminal` (the task's last
    /// terminal, or the task itself when it emitted none). Without a task begun, nothing.
    pub fn end_task(&mut self, terminal: &str) -> Vec<Violation> {
        let Some(task) = self.task.take() else {
            return Vec::new();
        };
        let mut out = Vec::new();
        let at = || terminal.to_string();
        if self
            .wheel_mdeg
            .saturating_sub(task.target_mdeg)
            .saturating_abs()
            > self.wheel_intent_tolerance_mdeg
        {
            out.push(violation(
                ViolationKind::WheelNotAsIntended,
                at(),
                format!(
                    "the task ends with the wheel at {:.1}°, where it means to leave it at {:.1}°",
                    self.wheel_mdeg as f64 / 1000.0,
                    task.target_mdeg as f64 / 1000.0
                ),
            ));
        }
        if let Some(side) = task.lane_change {
            if self.stalk != StalkPosition::Off {
                out.push(violation(
                    ViolationKind::SignalLeftOn,
                    at(),
                    format!(
                        "the lane change to the {} ends with the signal on",
                        side.as_str()
                    ),
                ));
            }
            let toward = match side {
                Side::Left => task.offset_integral > 0,
                Side::Right => task.offset_integral < 0,
            };
            let problem = match (task.angle_abs_integral, toward) {
                (0, _) => Some("it does not steer".to_string()),
                (_, false) => Some(format!(
                    "its steering takes the car {}, away from the new lane",
                    if task.offset_integral > 0 {
                        "left"
                    } else {
                        "right"
                    }
                )),
                (_, true) => {
                    // |∫θ| ≤ tolerance × ∫|θ|, in permille; i128 cannot overflow here.
                    let net = i128::from(task.angle_integral).abs() * 1000;
                    let allowed = i128::from(task.angle_abs_integral)
                        * i128::from(self.s_curve_tolerance_permille);
                    (net > allowed).then(|| {
                        format!(
                            "its steering angle integrates to {:.1}°·s over {:.1}°·s steered: the car ends pointing off the lane",
                            task.angle_integral as f64 / 1e6,
                            task.angle_abs_integral as f64 / 1e6
                        )
                    })
                }
            };
            if let Some(problem) = problem {
                out.push(violation(
                    ViolationKind::NotSCurve,
                    at(),
                    format!(
                        "the lane change to the {} is not an S-curve: {problem}",
                        side.as_str()
                    ),
                ));
            }
        }
        if task.ends_parked && (self.motion.is_moving() || !self.handbrake_up) {
            out.push(violation(
                ViolationKind::NotParked,
                at(),
                if self.motion.is_moving() {
                    "the task ends with the car moving, not parked".into()
                } else {
                    "the task ends with the handbrake off, not parked".into()
                },
            ));
        }
        if !self.motion.is_moving()
            && self.gear() != Gear::Neutral
            && !self.clutch_up()
            && !self.clutch_down()
        {
            out.push(violation(
                ViolationKind::Stall,
                at(),
                format!(
                    "the task ends standing in gear {} on the bite point: the engine stalls unless the car moves off",
                    self.gear().as_str()
                ),
            ));
        }
        if task.neutral_while_moving && self.gear() == Gear::Neutral {
            out.push(violation(
                ViolationKind::CoastingInNeutral,
                at(),
                "the task takes the lever out of gear while the car moves and leaves it in neutral (coasting)".into(),
            ));
        }
        if self.motion.is_moving() && !self.clutch_up() && !self.clutch_down() {
            out.push(violation(
                ViolationKind::ClutchRiding,
                at(),
                format!(
                    "the task ends with the car moving and the clutch at {:.2} of its travel (riding the clutch)",
                    self.travel[2] as f64 / 1000.0
                ),
            ));
        }
        out
    }
}
