//! The discrete cockpit model: the referee that checks every terminal.
//!
//! State: what each limb holds (nothing, or a control at a point); each control's discrete
//! position (wheel angle, pedal travel, lever gate and gear, stalk detent, handbrake); the car
//! (stopped, or moving one way at a speed) and how long the signal has been on. Applying a tick
//! of terminals reports [`Violation`]s by kind and never panics: a bad terminal is reported,
//! and the state goes on as sensibly as it can (a motion beyond a range is clamped, a refused
//! grab leaves the limb where it was). A task is judged as a whole between
//! [`CockpitModel::begin_task`] and [`CockpitModel::end_task`].
//!
//! The model is a value (`Clone + Eq + Hash`), so an exhaustive search can intern it. How each
//! control moves is in `controls`; the car, in `car`; the driving rules, in `driving`; what is
//! reported, in `violation`.

mod car;
mod controls;
mod driving;
mod violation;

pub use car::{CarConfig, Direction, Motion, SpeedBand};
pub use violation::{Violation, ViolationKind};

use crate::action::{Act, Action, Binding, Control, Gate, Gear, Limb, StalkPosition};
use controls::{gear_of, milli};

/// What a limb holds.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Hold {
    /// Nothing.
    Free,
    /// A control, at a named point.
    On {
        /// The control.
        control: Control,
        /// The point's name.
        point: String,
        /// On the wheel at a point placed on the rim: where, and the wheel's angle then.
        rim: Option<RimGrip>,
    },
}

/// A hand's grip on the wheel's rim. The hand moves with the rim from where it grabbed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct RimGrip {
    /// Where the point was on the rim when grabbed: millidegrees as seen by the driver,
    /// 0 = top, positive = left.
    pub point_mdeg: i64,
    /// The wheel's angle when it grabbed, millidegrees.
    pub wheel_at_grab_mdeg: i64,
}

/// Where the gear lever is along its gate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Along {
    /// In the neutral plane.
    Neutral,
    /// Forward in gear (1, 3, 5).
    Forward,
    /// Back in gear (2, 4, R).
    Back,
}

/// Limits of the discrete model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelConfig {
    /// Wheel lock, each way, degrees (≈ 1.5 turns).
    pub wheel_lock_deg: f64,
    /// Clutch travel at or above which it counts as pressed for shifting.
    pub clutch_pressed: f64,
    /// How far a hand on the wheel can be carried round from where it grabbed, each way,
    /// degrees (beyond that the arm cannot follow: the hand must regrab).
    pub hand_reach_deg: f64,
    /// The car's speeds and braking.
    pub car: CarConfig,
    /// How long a lane change's signal must be on before it steers, seconds: two seconds are
    /// two to four flashes (UN ECE R48 asks 90 ± 30 flashes a minute), warning enough for the
    /// driver behind.
    pub signal_min_s: f64,
    /// How far a lane change's steering may be from an S-curve: |∫θ dt| at most this fraction
    /// of ∫|θ| dt.
    pub s_curve_tolerance: f64,
    /// How far from where a task means to leave the wheel it may end, degrees.
    pub wheel_intent_tolerance_deg: f64,
}

impl Default for ModelConfig {
    fn default() -> ModelConfig {
        ModelConfig {
            wheel_lock_deg: 540.0,
            clutch_pressed: 0.999,
            hand_reach_deg: 120.0,
            car: CarConfig::default(),
            signal_min_s: 2.0,
            s_curve_tolerance: 0.1,
            wheel_intent_tolerance_deg: 0.5,
        }
    }
}

/// Fixed-point unit for angles and travel, so the state hashes exactly.
const MILLI: f64 = 1000.0;

/// The state of limbs and controls.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct CockpitModel {
    limbs: [Hold; 4],
    /// Wheel angle, millidegrees, positive left.
    wheel_mdeg: i64,
    /// Travel of accelerator, brake, clutch in thousandths of full travel.
    travel: [i64; 3],
    lever_gate: Gate,
    lever_along: Along,
    stalk: StalkPosition,
    handbrake_up: bool,
    handbrake_button: bool,
    motion: Motion,
    /// How long the stalk has stood in its signalling detent, milliseconds, counted up to
    /// `signal_min_ms` only (0 when off).
    signal_ms: i64,
    /// The running task's record, `None` between tasks.
    task: Option<driving::TaskProgress>,
    wheel_lock_mdeg: i64,
    clutch_pressed: i64,
    hand_reach_mdeg: i64,
    car: car::CarLimits,
    signal_min_ms: i64,
    s_curve_tolerance_permille: i64,
    wheel_intent_tolerance_mdeg: i64,
}

impl Default for CockpitModel {
    fn default() -> CockpitModel {
        CockpitModel::new(ModelConfig::default())
    }
}

fn pedal_index(control: Control) -> Option<usize> {
    match control {
        Control::Accelerator => Some(0),
        Control::Brake => Some(1),
        Control::Clutch => Some(2),
        _ => None,
    }
}

impl CockpitModel {
    /// Parked: limbs free, wheel straight, pedals up, lever in neutral (3-4 gate), stalk off,
    /// handbrake on, the car stopped.
    pub fn new(config: ModelConfig) -> CockpitModel {
        CockpitModel {
            limbs: [Hold::Free, Hold::Free, Hold::Free, Hold::Free],
            wheel_mdeg: 0,
            travel: [0; 3],
            lever_gate: Gate::ThreeFour,
            lever_along: Along::Neutral,
            stalk: StalkPosition::Off,
            handbrake_up: true,
            handbrake_button: false,
            // `as` saturates (NaN to 0): an absurd configuration gives absurd limits, never a
            // wrapped sum (the arithmetic saturates too).
            // A negative limit counts as none (a negative lock would make clamping panic).
            wheel_lock_mdeg: milli(config.wheel_lock_deg).max(0),
            clutch_pressed: milli(config.clutch_pressed),
            hand_reach_mdeg: milli(config.hand_reach_deg).max(0),
            motion: Motion::Stopped,
            signal_ms: 0,
            task: None,
            car: car::CarLimits::new(&config.car),
            signal_min_ms: milli(config.signal_min_s).max(0),
            s_curve_tolerance_permille: milli(config.s_curve_tolerance).max(0),
            wheel_intent_tolerance_mdeg: milli(config.wheel_intent_tolerance_deg).max(0),
        }
    }

    /// The car: stopped, or moving.
    pub fn motion(&self) -> Motion {
        self.motion
    }

    /// The car's speed band.
    pub fn speed_band(&self) -> SpeedBand {
        car::band(self.motion, &self.car)
    }

    /// Where a hand holding the wheel is on the rim now, degrees as seen by the driver
    /// (0 = top, positive = left); `None` if it does not hold the wheel at a placed point.
    pub fn hand_rim_angle_deg(&self, limb: Limb) -> Option<f64> {
        match &self.limbs[limb.index()] {
            Hold::On {
                control: Control::Wheel,
                rim: Some(grip),
                ..
            } => Some(
                grip.point_mdeg
                    .saturating_add(self.wheel_mdeg)
                    .saturating_sub(grip.wheel_at_grab_mdeg) as f64
                    / MILLI,
            ),
            _ => None,
        }
    }

    /// Bytes it holds on the heap (the grip points' names), for a search's memory estimate.
    pub fn heap_bytes(&self) -> usize {
        self.limbs
            .iter()
            .map(|hold| match hold {
                Hold::On { point, .. } => point.capacity(),
                Hold::Free => 0,
            })
            .sum()
    }

    /// What a limb holds.
    pub fn hold(&self, limb: Limb) -> &Hold {
        &self.limbs[limb.index()]
    }

    /// The wheel angle, degrees, positive left.
    pub fn wheel_angle_deg(&self) -> f64 {
        self.wheel_mdeg as f64 / MILLI
    }

    /// A pedal's travel as a fraction (0 for controls that are not pedals).
    pub fn travel(&self, control: Control) -> f64 {
        pedal_index(control).map_or(0.0, |i| self.travel[i] as f64 / MILLI)
    }

    /// The gear engaged.
    pub fn gear(&self) -> Gear {
        gear_of(self.lever_gate, self.lever_along)
    }

    /// The gate the lever is in.
    pub fn gate(&self) -> Gate {
        self.lever_gate
    }

    /// The stalk's detent.
    pub fn stalk(&self) -> StalkPosition {
        self.stalk
    }

    /// Whether the handbrake is on.
    pub fn handbrake_on(&self) -> bool {
        self.handbrake_up
    }

    fn holders(&self, control: Control) -> Vec<Limb> {
        Limb::ALL
            .into_iter()
            .filter(
                |l| matches!(&self.limbs[l.index()], Hold::On { control: c, .. } if *c == control),
            )
            .collect()
    }

    /// Applies one tick: its grabs and releases, then its motions, one control at a time
    /// (a synchronized group moves its control once), then checks that every limb still holding
    /// a moved control moved with it.
    pub fn apply_tick(&mut self, tick: &[&Binding]) -> Vec<Violation> {
        let before = self.before_tick();
        let mut violations = Vec::new();
        let mut report = |kind: ViolationKind, binding: &Binding, message: String| {
            violations.push(Violation {
                kind,
                terminal: binding.terminal.clone(),
                task: None,
                message,
            })
        };
        for binding in tick {
            let Act::By { limb, action } = &binding.act else {
                continue;
            };
            let limb = *limb;
            match action {
                Action::Grab(grip) => match &self.limbs[limb.index()] {
                    Hold::On { control, .. } if *control == binding.control => report(
                        ViolationKind::AlreadyHolding,
                        binding,
                        format!(
                            "{} grabs the {} it already holds",
                            limb.as_str(),
                            control.as_str()
                        ),
                    ),
                    Hold::On { control, .. } => report(
                        ViolationKind::LimbOnTwoControls,
                        binding,
                        format!(
                            "{} grabs the {} while it holds the {}",
                            limb.as_str(),
                            binding.control.as_str(),
                            control.as_str()
                        ),
                    ),
                    Hold::Free => {
                        if let Some(message) = self.pedal_foot_problem(limb, binding.control) {
                            report(ViolationKind::PedalFoot, binding, message);
                        }
                        let rim = match (grip.rim_angle_deg, binding.control) {
                            (Some(angle), Control::Wheel) => Some(RimGrip {
                                point_mdeg: milli(angle),
                                wheel_at_grab_mdeg: self.wheel_mdeg,
                            }),
                            _ => None,
                        };
                        self.limbs[limb.index()] = Hold::On {
                            control: binding.control,
                            point: grip.point.clone(),
                            rim,
                        }
                    }
                },
                Action::Release => {
                    if self.holds(limb, binding.control) {
                        self.limbs[limb.index()] = Hold::Free;
                        if let Some(p) = pedal_index(binding.control) {
                            // A pedal springs back when the foot leaves it.
                            self.travel[p] = 0;
                        }
                        if binding.control == Control::Handbrake {
                            self.handbrake_button = false;
                        }
                    } else {
                        report(
                            ViolationKind::NotHolding,
                            binding,
                            format!(
                                "{} releases the {}, which it does not hold",
                                limb.as_str(),
                                binding.control.as_str()
                            ),
                        );
                    }
                }
                Action::Hold if !self.holds(limb, binding.control) => report(
                    ViolationKind::NotHolding,
                    binding,
                    format!(
                        "{} holds the {}, which it does not hold",
                        limb.as_str(),
                        binding.control.as_str()
                    ),
                ),
                _ => {}
            }
        }
        // Motions, grouped by control in order of first appearance.
        let mut controls: Vec<Control> = Vec::new();
        for binding in tick {
            if binding.is_motion() && !controls.contains(&binding.control) {
                controls.push(binding.control);
            }
        }
        for control in controls {
            let movers: Vec<&Binding> = tick
                .iter()
                .copied()
                .filter(|b| b.control == control && b.is_motion())
                .collect();
            let mut moving = Vec::new();
            for binding in &movers {
                let Some(limb) = binding.limb() else {
                    continue;
                };
                if !self.holds(limb, control) {
                    let on_other_pedal = pedal_index(control).is_some()
                        && matches!(&self.limbs[limb.index()], Hold::On { control: c, .. } if pedal_index(*c).is_some());
                    if on_other_pedal {
                        report(
                            ViolationKind::PedalsSameFoot,
                            binding,
                            format!(
                                "{} presses the {} while it is on another pedal",
                                limb.as_str(),
                                control.as_str()
                            ),
                        );
                    } else {
                        report(
                            ViolationKind::NotHolding,
                            binding,
                            format!(
                                "{} moves the {}, which it does not hold",
                                limb.as_str(),
                                control.as_str()
                            ),
                        );
                    }
                    continue;
                }
                moving.push((limb, *binding));
            }
            let Some(&(_, first)) = moving.first() else {
                continue;
            };
            if let Some(&(_, other)) = moving.iter().find(|(_, b)| b.action() != first.action()) {
                report(
                    ViolationKind::Unsynchronized,
                    other,
                    format!(
                        "{} and {} move the {} by different amounts",
                        first.terminal,
                        other.terminal,
                        control.as_str()
                    ),
                );
            }
            for holder in self.holders(control) {
                if !moving.iter().any(|(l, _)| *l == holder) {
                    report(
                        ViolationKind::Unsynchronized,
                        first,
                        format!(
                            "{} holds the {} but does not move with {}",
                            holder.as_str(),
                            control.as_str(),
                            first.terminal
                        ),
                    );
                }
            }
            let problems: Vec<(ViolationKind, String)> = match first.action() {
                Some(Action::Turn { arc_deg }) => self.turn_wheel(*arc_deg),
                Some(Action::Press(motion)) => match pedal_index(control) {
                    Some(pedal) => self
                        .press_pedal(control, pedal, *motion)
                        .into_iter()
                        .collect(),
                    None => Vec::new(),
                },
                Some(Action::Lever(motion)) => self.move_lever(*motion).into_iter().collect(),
                Some(Action::Stalk(to)) => self.move_stalk(*to).into_iter().collect(),
                Some(Action::Handbrake(motion)) => {
                    self.work_handbrake(*motion).into_iter().collect()
                }
                Some(Action::Grab(_) | Action::Release | Action::Hold) | None => Vec::new(),
            };
            for (kind, message) in problems {
                report(kind, first, message);
            }
        }
        violations.extend(self.judge_tick(tick, &before));
        violations
    }

    fn holds(&self, limb: Limb, control: Control) -> bool {
        matches!(&self.limbs[limb.index()], Hold::On { control: c, .. } if *c == control)
    }
}

#[cfg(test)]
mod test;
#[cfg(test)]
mod test_driving;
