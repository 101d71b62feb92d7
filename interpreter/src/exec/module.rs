//! One running action: the state machine of its kind, started on the plant's sensed state and
//! stepped once per control period.

use super::fault::FaultKind;
use super::{
    event::Event, grab::Grab, handbrake::HandbrakeWork, hold::HoldStill, lever::LeverShift,
    press::Press, release::Release, stalk::StalkMove, turn::Turn,
};
use crate::action::{Action, Binding, Control, Grip, Limb};
use crate::plant::{Grasp, Plant};

/// Where an action is after a step.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// Still going: the limb has its command for the coming period.
    Running,
    /// Finished (judged on the sensed state at the step's time).
    Done,
    /// Failed.
    Failed(FaultKind),
}

/// How long past its planned end an action may take before it is a fault, s.
pub const TIMEOUT_MARGIN_S: f64 = 0.5;

/// How far along its reference a held mechanism's motion (lever, stalk, handbrake) is, s.
/// The time along the reference stands still while the hand pushes harder than the plant's
/// push limit ([`Plant::push_force_limit_n`]): the reference waits for the mechanism instead
/// of dragging the hand on until its grip slips. Only where the reference points: an action
/// is done on its own time and the mechanism's state (a mechanism that snapped into its
/// detent ahead of a waiting reference is done), and one that never gives way times out.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct ReferenceClock {
    progress_s: f64,
}

impl ReferenceClock {
    /// One period: the time along the reference where the coming period ends, advanced by
    /// `dt_s` unless the hand pushes past the limit (a force that is not a number does not
    /// hold it back).
    pub(super) fn tick(&mut self, plant: &dyn Plant, limb: Limb, dt_s: f64) -> f64 {
        let pushing_past = plant.contact_force_n(limb) > plant.push_force_limit_n();
        if !pushing_past {
            self.progress_s += dt_s;
        }
        self.progress_s
    }
}

/// The check every motion, hold and release starts with: the limb holds its control.
pub(super) fn require_holding(
    plant: &dyn Plant,
    limb: Limb,
    control: Control,
) -> Result<(), FaultKind> {
    match plant.grasp(limb) {
        Grasp::Holding { control: c, .. } if c == control => Ok(()),
        other => Err(FaultKind::NotHolding {
            limb,
            control,
            holds: other.control(),
        }),
    }
}

/// A running action of any kind.
#[derive(Clone, Debug)]
pub enum Module {
    /// A grab.
    Grab(Box<Grab>),
    /// A release.
    Release(Box<Release>),
    /// A (synchronized) wheel turn.
    Turn(Turn),
    /// A pedal press.
    Press(Press),
    /// A gear-lever motion.
    Lever(LeverShift),
    /// A stalk motion.
    Stalk(StalkMove),
    /// A handbrake motion.
    Handbrake(HandbrakeWork),
    /// A hold.
    Hold(HoldStill),
    /// An event: no motion.
    Event(Event),
}

/// Where a turn takes the wheel, when the executor knows: the model's angle after it, or a
/// lane change's guided one ([`super::lane`]) with the time that turn is given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelGoal {
    /// The wheel's angle at the turn's end, rad.
    pub angle_rad: f64,
    /// The turn's nominal duration in place of its binding's, s (a guided lane change
    /// stretched to what the car's speed needs).
    pub duration_s: Option<f64>,
}

impl Module {
    /// Starts the action of `bindings` (one binding, or every member of a synchronized group,
    /// all on one control) from the plant's sensed state.
    /// `grips` are every bound grab (limb, control, point): where a turn may regrab the rim
    /// and a press regain its pad. `wheel_goal`, if known, is where a turn takes the wheel
    /// (its arc is then taken to there, not from the sensed angle).
    pub fn start(
        bindings: &[&Binding],
        plant: &mut dyn Plant,
        grips: &[(Limb, Control, Grip)],
        wheel_goal: Option<WheelGoal>,
    ) -> Result<Module, FaultKind> {
        let Some(first) = bindings.first() else {
            return Ok(Module::Event(Event));
        };
        let (Some(limb), Some(action)) = (first.limb(), first.action()) else {
            return Ok(Module::Event(Event));
        };
        let control = first.control;
        let nominal_s = bindings.iter().map(|b| b.duration_s).fold(0.0, f64::max);
        Ok(match action {
            Action::Grab(grip) => Module::Grab(Box::new(Grab::start(
                plant, limb, control, grip, nominal_s,
            )?)),
            Action::Release => {
                Module::Release(Box::new(Release::start(plant, limb, control, nominal_s)?))
            }
            Action::Turn { arc_deg } => {
                let hands: Vec<Limb> = bindings.iter().filter_map(|b| b.limb()).collect();
                let wheel_grips: Vec<(Limb, Grip)> = grips
                    .iter()
                    .filter(|(_, c, _)| *c == Control::Wheel)
                    .map(|(l, _, g)| (*l, g.clone()))
                    .collect();
                Module::Turn(Turn::start(
                    plant,
                    &hands,
                    arc_deg.to_radians(),
                    wheel_goal.map(|g| g.angle_rad),
                    wheel_goal.and_then(|g| g.duration_s).unwrap_or(nominal_s),
                    &wheel_grips,
                )?)
            }
            Action::Press(motion) => {
                let pad = grips
                    .iter()
                    .find(|(l, c, _)| *l == limb && *c == control)
                    .map(|(_, _, g)| g);
                Module::Press(Press::start(plant, limb, control, *motion, nominal_s, pad)?)
            }
            Action::Lever(motion) => {
                Module::Lever(LeverShift::start(plant, limb, *motion, nominal_s)?)
            }
            Action::Stalk(to) => Module::Stalk(StalkMove::start(plant, limb, *to, nominal_s)?),
            Action::Handbrake(motion) => {
                Module::Handbrake(HandbrakeWork::start(plant, limb, *motion, nominal_s)?)
            }
            Action::Hold => Module::Hold(HoldStill::start(plant, limb, control, nominal_s)?),
        })
    }

    /// One control period: judges the sensed state `elapsed_s` after the start and, if not
    /// finished, commands the limbs for the period of `dt_s` that follows.
    pub fn step(&mut self, plant: &mut dyn Plant, elapsed_s: f64, dt_s: f64) -> Status {
        match self {
            Module::Grab(m) => m.step(plant, elapsed_s, dt_s),
            Module::Release(m) => m.step(plant, elapsed_s, dt_s),
            Module::Turn(m) => m.step(plant, elapsed_s, dt_s),
            Module::Press(m) => m.step(plant, elapsed_s, dt_s),
            Module::Lever(m) => m.step(plant, elapsed_s, dt_s),
            Module::Stalk(m) => m.step(plant, elapsed_s, dt_s),
            Module::Handbrake(m) => m.step(plant, elapsed_s, dt_s),
            Module::Hold(m) => m.step(elapsed_s),
            Module::Event(_) => Status::Done,
        }
    }

    /// The planned duration, s (what the motion takes if the plant tracks it).
    pub fn planned_s(&self) -> f64 {
        match self {
            Module::Grab(m) => m.planned_s(),
            Module::Release(m) => m.planned_s(),
            Module::Turn(m) => m.planned_s(),
            Module::Press(m) => m.planned_s(),
            Module::Lever(m) => m.planned_s(),
            Module::Stalk(m) => m.planned_s(),
            Module::Handbrake(m) => m.planned_s(),
            Module::Hold(m) => m.planned_s(),
            Module::Event(_) => 0.0,
        }
    }

    /// The turn's figures, for a turn.
    pub fn turn(&self) -> Option<&Turn> {
        match self {
            Module::Turn(m) => Some(m),
            _ => None,
        }
    }

    /// A limb of the action lost its grasp `elapsed_s` into it: a turn regrabs, a press
    /// regains its pad; whether the action took the correction on (otherwise it is a fault).
    pub fn correct_slip(&mut self, plant: &mut dyn Plant, limb: Limb, elapsed_s: f64) -> bool {
        match self {
            Module::Turn(m) => m.regrab(plant, limb, elapsed_s),
            Module::Press(m) => m.regain(plant, limb, elapsed_s),
            _ => false,
        }
    }

    /// Corrections made (a turn's regrabs, a press's regains).
    pub fn n_corrections(&self) -> usize {
        match self {
            Module::Turn(m) => m.n_regrabs(),
            Module::Press(m) => m.n_regains(),
            _ => 0,
        }
    }
}
