//! How each control moves in the model: one function per control, each returning the problem
//! (if any) and leaving the state clamped to the control's range.
//!
//! Arithmetic on the fixed-point state saturates: with checked bindings (arcs within ±1080°,
//! rim angles within ±180°, pedal steps within ±1) and a wheel clamped to its lock every value
//! stays below 10⁷ and saturation never happens; it is there so that a [`super::ModelConfig`]
//! with absurd limits cannot make the sums wrap.

use super::{Along, CockpitModel, Hold, ViolationKind, MILLI};
use crate::action::{Control, Gate, HandbrakeMove, LeverMove, Limb, PedalMove, StalkPosition};

/// A problem with a motion: its kind and what happened, in words.
pub(super) type Problem = Option<(ViolationKind, String)>;

fn range(message: String) -> Problem {
    Some((ViolationKind::OutOfRange, message))
}

/// Degrees to the model's millidegrees (or fractions to thousandths); the inputs are checked
/// finite and bounded where they are read, and `as` saturates anyway.
pub(super) fn milli(value: f64) -> i64 {
    (value * MILLI).round() as i64
}

impl CockpitModel {
    /// Turns the wheel by an arc; beyond the lock, or beyond a hand's reach round the rim, is
    /// out of range — every such problem, not only the first (both hands can be carried too
    /// far at once).
    pub(super) fn turn_wheel(&mut self, arc_deg: f64) -> Vec<(ViolationKind, String)> {
        let mut problems = Vec::new();
        let target = self.wheel_mdeg.saturating_add(milli(arc_deg));
        self.wheel_mdeg = target.clamp(-self.wheel_lock_mdeg, self.wheel_lock_mdeg);
        if target != self.wheel_mdeg {
            problems.extend(range(format!(
                "the wheel would turn to {:.1}°, beyond its lock at ±{:.1}°",
                target as f64 / MILLI,
                self.wheel_lock_mdeg as f64 / MILLI
            )));
        }
        for limb in Limb::ALL {
            if let Hold::On {
                control: Control::Wheel,
                rim: Some(grip),
                ..
            } = &self.limbs[limb.index()]
            {
                let carried = self
                    .wheel_mdeg
                    .saturating_sub(grip.wheel_at_grab_mdeg)
                    .saturating_abs();
                if carried > self.hand_reach_mdeg {
                    problems.extend(range(format!(
                        "{} would be carried {:.1}° round the rim from where it grabbed, beyond its reach of {:.1}°",
                        limb.as_str(),
                        carried as f64 / MILLI,
                        self.hand_reach_mdeg as f64 / MILLI
                    )));
                }
            }
        }
        problems
    }

    /// Moves pedal `pedal` (an index into the travels); beyond 0..1 is out of range.
    pub(super) fn press_pedal(
        &mut self,
        control: Control,
        pedal: usize,
        motion: PedalMove,
    ) -> Problem {
        let target = match motion {
            PedalMove::By(step) => self.travel[pedal].saturating_add(milli(step)),
            PedalMove::To(to) => milli(to),
        };
        let clamped = target.clamp(0, 1000);
        self.travel[pedal] = clamped;
        // Thirds do not add up to exactly 1000: within 2 thousandths is the end stop.
        if target.saturating_sub(clamped).saturating_abs() > 2 {
            return range(format!(
                "the {} would travel to {:.3}, outside 0..1",
                control.as_str(),
                target as f64 / MILLI
            ));
        }
        None
    }

    /// Moves the gear lever: across gates only in the neutral plane, into and out of gear only
    /// with the clutch pressed.
    pub(super) fn move_lever(&mut self, motion: LeverMove) -> Problem {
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
                        self.gear().as_str()
                    ));
                }
                if self.lever_gate == gate {
                    return range("the lever is already in that gate".into());
                }
                self.lever_gate = gate;
                None
            }
            LeverMove::Forward | LeverMove::Back => {
                if self.lever_along != Along::Neutral {
                    return range(format!(
                        "the lever goes into gear from gear {}, not from the neutral plane",
                        self.gear().as_str()
                    ));
                }
                self.lever_along = if motion == LeverMove::Forward {
                    Along::Forward
                } else {
                    Along::Back
                };
                (!clutch).then(|| {
                    (
                        ViolationKind::GearWithoutClutch,
                        format!(
                            "gear {} engaged without the clutch pressed",
                            self.gear().as_str()
                        ),
                    )
                })
            }
        }
    }

    /// Moves the stalk: from off to a side, or back to off.
    pub(super) fn move_stalk(&mut self, to: StalkPosition) -> Problem {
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
        self.stalk = to;
        None
    }

    /// Works the handbrake: up when down, down only after the release button.
    pub(super) fn work_handbrake(&mut self, motion: HandbrakeMove) -> Problem {
        match motion {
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
                        "the ratchet holds the handbrake: press the release button first".into(),
                    );
                }
                self.handbrake_up = false;
                None
            }
        }
    }
}

/// The gear a lever position engages.
pub(super) fn gear_of(gate: Gate, along: Along) -> crate::action::Gear {
    use crate::action::Gear;
    match (gate, along) {
        (_, Along::Neutral) => Gear::Neutral,
        (Gate::OneTwo, Along::Forward) => Gear::First,
        (Gate::OneTwo, Along::Back) => Gear::Second,
        (Gate::ThreeFour, Along::Forward) => Gear::Third,
        (Gate::ThreeFour, Along::Back) => Gear::Fourth,
        (Gate::FiveReverse, Along::Forward) => Gear::Fifth,
        (Gate::FiveReverse, Along::Back) => Gear::Reverse,
    }
}
