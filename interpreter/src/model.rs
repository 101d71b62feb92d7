//! The discrete cockpit model: the referee that checks every terminal.
//!
//! State: what each limb holds (nothing, or a control at a point); each control's discrete
//! position (wheel angle, pedal travel, lever gate and gear, stalk detent, handbrake). Applying
//! a tick of terminals reports [`Violation`]s by kind and never panics: a bad terminal is
//! reported, and the state goes on as sensibly as it can (a motion beyond a range is clamped,
//! a refused grab leaves the limb where it was).
//!
//! The model is a value (`Clone + Eq + Hash`), so an exhaustive search can intern it.

use crate::binding::{Action, Binding, Control, HandbrakeMove, LeverMove, Limb, StalkPosition};

/// Kinds of violation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ViolationKind {
    /// A grab by a limb that already holds this control.
    AlreadyHolding,
    /// A grab by a limb that holds another control: one limb on two controls.
    LimbOnTwoControls,
    /// A motion or release by a limb that does not hold that control.
    NotHolding,
    /// A motion beyond the control's range: wheel lock, pedal travel, a lever gate not
    /// reachable from here, a stalk or handbrake position it cannot take.
    OutOfRange,
    /// Into or out of gear without the clutch fully pressed.
    GearWithoutClutch,
    /// A foot pressing one pedal while it is on another (accelerator and brake at once).
    PedalsSameFoot,
    /// Limbs on one control that do not move it together: a holder left out of the motion, or
    /// movers that disagree on the displacement.
    Unsynchronized,
}

impl ViolationKind {
    /// A stable snake_case name for reports.
    pub fn as_str(self) -> &'static str {
        match self {
            ViolationKind::AlreadyHolding => "already_holding",
            ViolationKind::LimbOnTwoControls => "limb_on_two_controls",
            ViolationKind::NotHolding => "not_holding",
            ViolationKind::OutOfRange => "out_of_range",
            ViolationKind::GearWithoutClutch => "gear_without_clutch",
            ViolationKind::PedalsSameFoot => "pedals_same_foot",
            ViolationKind::Unsynchronized => "unsynchronized",
        }
    }
}

/// One reported violation.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Violation {
    /// What kind.
    pub kind: ViolationKind,
    /// The terminal that caused it.
    pub terminal: String,
    /// What happened, in words.
    pub message: String,
}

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
        /// On the wheel: where the point was on the rim when grabbed (millidegrees, as seen by
        /// the driver, 0 = top, positive = left), and the wheel's angle then. The hand moves
        /// with the rim from there.
        rim: Option<(i64, i64)>,
    },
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
}

impl Default for ModelConfig {
    fn default() -> ModelConfig {
        ModelConfig {
            wheel_lock_deg: 540.0,
            clutch_pressed: 0.999,
            hand_reach_deg: 120.0,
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
    lever_gate: u8,
    lever_along: Along,
    stalk: StalkPosition,
    handbrake_up: bool,
    handbrake_button: bool,
    wheel_lock_mdeg: i64,
    clutch_pressed: i64,
    hand_reach_mdeg: i64,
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
    /// handbrake on.
    pub fn new(config: ModelConfig) -> CockpitModel {
        CockpitModel {
            limbs: [Hold::Free, Hold::Free, Hold::Free, Hold::Free],
            wheel_mdeg: 0,
            travel: [0; 3],
            lever_gate: 1,
            lever_along: Along::Neutral,
            stalk: StalkPosition::Off,
            handbrake_up: true,
            handbrake_button: false,
            wheel_lock_mdeg: (config.wheel_lock_deg * MILLI).round() as i64,
            clutch_pressed: (config.clutch_pressed * MILLI).round() as i64,
            hand_reach_mdeg: (config.hand_reach_deg * MILLI).round() as i64,
        }
    }

    /// Where a hand holding the wheel is on the rim now, degrees as seen by the driver
    /// (0 = top, positive = left); `None` if it does not hold the wheel at a placed point.
    pub fn hand_rim_angle_deg(&self, limb: Limb) -> Option<f64> {
        match &self.limbs[limb.index()] {
            Hold::On {
                control: Control::Wheel,
                rim: Some((rim, at_grab)),
                ..
            } => Some((rim + self.wheel_mdeg - at_grab) as f64 / MILLI),
            _ => None,
        }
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

    /// The gear engaged: `"N"`, `"1"`…`"5"` or `"R"`.
    pub fn gear(&self) -> &'static str {
        match (self.lever_gate, self.lever_along) {
            (_, Along::Neutral) => "N",
            (0, Along::Forward) => "1",
            (0, Along::Back) => "2",
            (1, Along::Forward) => "3",
            (1, Along::Back) => "4",
            (2, Along::Forward) => "5",
            _ => "R",
        }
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
        let mut violations = Vec::new();
        let mut report = |kind: ViolationKind, binding: &Binding, message: String| {
            violations.push(Violation {
                kind,
                terminal: binding.terminal.clone(),
                message,
            })
        };
        for binding in tick {
            let Some(limb) = binding.limb else {
                continue;
            };
            match &binding.action {
                Action::Grab { point, .. } => match &self.limbs[limb.index()] {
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
                        let rim = match (&binding.action, binding.control) {
                            (
                                Action::Grab {
                                    rim_angle_deg: Some(angle),
                                    ..
                                },
                                Control::Wheel,
                            ) => Some(((angle * MILLI).round() as i64, self.wheel_mdeg)),
                            _ => None,
                        };
                        self.limbs[limb.index()] = Hold::On {
                            control: binding.control,
                            point: point.clone(),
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
                _ => {}
            }
        }
        // Motions, grouped by control in order of first appearance.
        let mut controls: Vec<Control> = Vec::new();
        for binding in tick {
            if binding.action.is_motion() && !controls.contains(&binding.control) {
                controls.push(binding.control);
            }
        }
        for control in controls {
            let movers: Vec<&Binding> = tick
                .iter()
                .copied()
                .filter(|b| b.control == control && b.action.is_motion())
                .collect();
            let mut moving = Vec::new();
            for binding in &movers {
                let Some(limb) = binding.limb else {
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
            if let Some(&(_, other)) = moving.iter().find(|(_, b)| b.action != first.action) {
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
            if let Some((kind, message)) = self.move_control(first) {
                report(kind, first, message);
            }
        }
        violations
    }

    fn holds(&self, limb: Limb, control: Control) -> bool {
        matches!(&self.limbs[limb.index()], Hold::On { control: c, .. } if *c == control)
    }

    /// Moves a control once; a problem is returned, the state clamped to the range.
    fn move_control(&mut self, binding: &Binding) -> Option<(ViolationKind, String)> {
        let range = |message: String| Some((ViolationKind::OutOfRange, message));
        match &binding.action {
            Action::Turn { arc_deg } => {
                let target = self.wheel_mdeg + (arc_deg * MILLI).round() as i64;
                self.wheel_mdeg = target.clamp(-self.wheel_lock_mdeg, self.wheel_lock_mdeg);
                if target != self.wheel_mdeg {
                    return range(format!(
                        "the wheel would turn to {:.1}°, beyond its lock at ±{:.1}°",
                        target as f64 / MILLI,
                        self.wheel_lock_mdeg as f64 / MILLI
                    ));
                }
                for limb in self.holders(Control::Wheel) {
                    if let Hold::On {
                        rim: Some((_, at_grab)),
                        ..
                    } = &self.limbs[limb.index()]
                    {
                        let carried = self.wheel_mdeg - at_grab;
                        if carried.abs() > self.hand_reach_mdeg {
                            return range(format!(
                                "{} would be carried {:.1}° round the rim from where it grabbed, beyond its reach of {:.1}°",
                                limb.as_str(),
                                carried.abs() as f64 / MILLI,
                                self.hand_reach_mdeg as f64 / MILLI
                            ));
                        }
                    }
                }
                None
            }
            Action::Press {
                travel_step,
                travel_to,
            } => {
                let p = pedal_index(binding.control)?;
                let target = match (travel_step, travel_to) {
                    (Some(step), _) => self.travel[p] + (step * MILLI).round() as i64,
                    (None, Some(to)) => (to * MILLI).round() as i64,
                    (None, None) => self.travel[p],
                };
                let clamped = target.clamp(0, 1000);
                self.travel[p] = clamped;
                // Thirds do not add up to exactly 1000: within 2 thousandths is the end stop.
                if (target - clamped).abs() > 2 {
                    return range(format!(
                        "the {} would travel to {:.3}, outside 0..1",
                        binding.control.as_str(),
                        target as f64 / MILLI
                    ));
                }
                None
            }
            Action::Lever(motion) => {
                let clutch = self.travel[2] >= self.clutch_pressed;
                match motion {
                    LeverMove::NeutralPlane => {
                        if self.lever_along == Along::Neutral {
                            return range("the lever is already in the neutral plane".into());
                        }
                        self.lever_along = Along::Neutral;
                        (!clutch).then(|| {
                            (
                                ViolationKind::GearWithoutClutch,
                                "out of gear without the clutch pressed".to_string(),
                            )
                        })
                    }
                    LeverMove::Gate(gate) => {
                        if self.lever_along != Along::Neutral {
                            return range(format!(
                                "the lever moves across to another gate while in gear {}",
                                self.gear()
                            ));
                        }
                        if self.lever_gate == *gate {
                            return range("the lever is already in that gate".into());
                        }
                        self.lever_gate = *gate;
                        None
                    }
                    LeverMove::Forward | LeverMove::Back => {
                        if self.lever_along != Along::Neutral {
                            return range(format!(
                                "the lever goes into gear from gear {}, not from the neutral plane",
                                self.gear()
                            ));
                        }
                        self.lever_along = if *motion == LeverMove::Forward {
                            Along::Forward
                        } else {
                            Along::Back
                        };
                        (!clutch).then(|| {
                            (
                                ViolationKind::GearWithoutClutch,
                                format!("gear {} engaged without the clutch pressed", self.gear()),
                            )
                        })
                    }
                }
            }
            Action::Stalk(to) => {
                let ok = matches!(
                    (self.stalk, to),
                    (
                        StalkPosition::Off,
                        StalkPosition::Left | StalkPosition::Right
                    ) | (
                        StalkPosition::Left | StalkPosition::Right,
                        StalkPosition::Off
                    )
                );
                if !ok {
                    return range(format!(
                        "the stalk cannot go from {:?} to {:?}",
                        self.stalk, to
                    ));
                }
                self.stalk = *to;
                None
            }
            Action::Handbrake(motion) => match motion {
                HandbrakeMove::Button => {
                    self.handbrake_button = true;
                    None
                }
                HandbrakeMove::Up => {
                    if self.handbrake_up {
                        return range("the handbrake is already on".into());
                    }
                    self.handbrake_up = true;
                    None
                }
                HandbrakeMove::Down => {
                    if !self.handbrake_up {
                        return range("the handbrake is already off".into());
                    }
                    if !self.handbrake_button {
                        return range(
                            "the ratchet holds the handbrake: press the release button first"
                                .into(),
                        );
                    }
                    self.handbrake_up = false;
                    None
                }
            },
            Action::Grab { .. } | Action::Release | Action::Event => None,
        }
    }
}

#[cfg(test)]
mod test;
