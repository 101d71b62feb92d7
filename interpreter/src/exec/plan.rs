//! What the executor runs: the discrete schedule of a stream of reactions — ticks, each with
//! the model's state after it — cut into *units* (one limb's action, or a synchronized group,
//! or an event), with the partial order the asynchronous timing must keep.
//!
//! The partial order: a unit comes after every unit of an earlier tick that shares a limb or
//! a control with it, or works a control a model rule couples to its own (the drivetrain's
//! accelerator, brake, clutch, lever and handbrake; the wheel and the stalk: [`coupled`]), and
//! after (and before) every *barrier* — an event terminal, or a terminal a shared command
//! dispatched (`WorkWithLever`: the hand leaves the wheel for the lever). In tick timing every
//! unit comes after every unit of every earlier tick.

use crate::action::{Control, Limb};
use crate::binding::BindingSet;
use crate::model::{CockpitModel, Violation};
use crate::referee::judge;
use crate::schedule::Tick;
use chauffeur_grammar::system::{System, SystemReaction, SystemTerminal};

/// Where a terminal came from: a component's own command, or a command several components
/// share (a barrier).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Origin {
    /// One component's command.
    Component,
    /// A shared command.
    Shared,
}

/// A terminal emitted, with its origin.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Emitted {
    /// The terminal.
    pub terminal: SystemTerminal,
    /// Its origin.
    pub origin: Origin,
}

/// One planner command's terminals, as the system emitted them.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedTask {
    /// The planner command, `None` at end of input.
    pub command: Option<String>,
    /// What it emitted, in order.
    pub emitted: Vec<Emitted>,
}

impl PlannedTask {
    /// A task whose terminals all come from components' own commands.
    pub fn new(command: Option<&str>, terminals: &[SystemTerminal]) -> PlannedTask {
        PlannedTask {
            command: command.map(str::to_string),
            emitted: terminals
                .iter()
                .map(|&terminal| Emitted {
                    terminal,
                    origin: Origin::Component,
                })
                .collect(),
        }
    }

    /// A system's reaction, each terminal marked with whether a shared command dispatched it.
    pub fn from_reaction(
        system: &System,
        command: Option<&str>,
        reaction: &SystemReaction,
    ) -> PlannedTask {
        let shared = |step: &chauffeur_grammar::system::DispatchStep| {
            step.command.is_some_and(|c| {
                system.command_names().iter().any(|name| {
                    system.targets(name).is_some_and(|targets| {
                        targets.len() > 1
                            && targets
                                .iter()
                                .any(|t| t.component == step.component && t.command == c)
                    })
                })
            })
        };
        let mut emitted = Vec::new();
        for step in reaction.steps() {
            let origin = if shared(step) {
                Origin::Shared
            } else {
                Origin::Component
            };
            // What a component emits for a shared command — before it, or forced right after
            // it in eager mode — is all its answer to that command.
            for &terminal in step.terminals.iter().chain(&step.forced) {
                emitted.push(Emitted {
                    terminal: SystemTerminal {
                        component: step.component,
                        terminal,
                    },
                    origin,
                });
            }
        }
        let same: Vec<SystemTerminal> = emitted.iter().map(|e| e.terminal).collect();
        if same != reaction.emitted() {
            // The steps do not spell out the emission (they always should): no barriers.
            return PlannedTask::new(command, reaction.emitted());
        }
        PlannedTask {
            command: command.map(str::to_string),
            emitted,
        }
    }
}

/// A tick of the plan, with the model's expectation after it.
#[derive(Clone, Debug)]
pub struct PlannedTick {
    /// Which task (index into the plan's tasks).
    pub task: usize,
    /// The tick.
    pub tick: Tick,
    /// The model's state after the tick.
    pub model_after: CockpitModel,
}

/// What runs as one: a limb's action, a synchronized group, or an event.
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    /// Its tick (index into the plan's ticks).
    pub tick: usize,
    /// Its terminals (several for a synchronized group).
    pub terminals: Vec<SystemTerminal>,
    /// The control.
    pub control: Control,
    /// The limbs (none for an event).
    pub limbs: Vec<Limb>,
    /// Whether it is a barrier (an event, or dispatched by a shared command).
    pub barrier: bool,
}

/// The discrete schedule of a stream of tasks, ready to execute; tasks may be added as they
/// arrive ([`Plan::push`]).
#[derive(Clone, Debug)]
pub struct Plan {
    ticks: Vec<PlannedTick>,
    units: Vec<Unit>,
    violations: Vec<Violation>,
    /// The model after the last task.
    model: CockpitModel,
    n_tasks: usize,
    /// Each task's lane change, if it is one (its intent).
    lane_changes: Vec<Option<crate::task::Side>>,
}

impl Plan {
    /// Schedules every task's terminals and runs them through `model` (as the referee does),
    /// keeping the model's state after every tick.
    pub fn new(bindings: &BindingSet, model: CockpitModel, tasks: &[PlannedTask]) -> Plan {
        let mut plan = Plan::starting_from(model);
        for task in tasks {
            plan.push(bindings, task);
        }
        plan
    }

    /// A plan with no task yet, from the model's state.
    pub fn starting_from(model: CockpitModel) -> Plan {
        Plan {
            ticks: Vec::new(),
            units: Vec::new(),
            violations: Vec::new(),
            model,
            n_tasks: 0,
            lane_changes: Vec::new(),
        }
    }

    /// Number of tasks.
    pub fn n_tasks(&self) -> usize {
        self.n_tasks
    }

    /// Schedules one more task after the others; returns the indices of its units.
    pub fn push(&mut self, bindings: &BindingSet, task: &PlannedTask) -> std::ops::Range<usize> {
        let first_unit = self.units.len();
        let task_index = self.n_tasks;
        self.n_tasks += 1;
        self.lane_changes.push(
            task.command
                .as_deref()
                .and_then(|command| bindings.task(command).lane_change),
        );
        let terminals: Vec<SystemTerminal> = task.emitted.iter().map(|e| e.terminal).collect();
        // The schedule keeps the emission order, tick after tick, and a terminal appears at
        // most once in a tick: each tick's terminals are the next stretch of `emitted`.
        let mut position = 0;
        let (units, ticks) = (&mut self.units, &mut self.ticks);
        let violations = judge(
            &mut self.model,
            bindings,
            task.command.as_deref(),
            &terminals,
            |tick, model_after| {
                let tick_index = ticks.len();
                let origins = task
                    .emitted
                    .get(position..position + tick.terminals.len())
                    .unwrap_or(&[]);
                position += tick.terminals.len();
                let shared = |t: SystemTerminal| {
                    origins
                        .iter()
                        .any(|e| e.terminal == t && e.origin == Origin::Shared)
                };
                let mut grouped: Vec<SystemTerminal> = Vec::new();
                for &terminal in &tick.terminals {
                    if grouped.contains(&terminal) {
                        continue;
                    }
                    let members: Vec<SystemTerminal> = tick
                        .groups
                        .iter()
                        .find(|g| g.terminals.contains(&terminal))
                        .map_or_else(|| vec![terminal], |g| g.terminals.clone());
                    grouped.extend(&members);
                    let binding = bindings.get(terminal);
                    units.push(Unit {
                        tick: tick_index,
                        control: binding.control,
                        limbs: members
                            .iter()
                            .filter_map(|&t| bindings.get(t).limb())
                            .collect(),
                        barrier: binding.limb().is_none() || members.iter().any(|&t| shared(t)),
                        terminals: members,
                    });
                }
                ticks.push(PlannedTick {
                    task: task_index,
                    tick,
                    model_after: model_after.clone(),
                });
            },
        );
        self.violations.extend(violations);
        first_unit..self.units.len()
    }

    /// The side a task changes lane to, if it is a lane change.
    pub fn lane_change(&self, task: usize) -> Option<crate::task::Side> {
        self.lane_changes.get(task).copied().flatten()
    }

    /// The task a unit belongs to.
    pub fn task_of(&self, unit: usize) -> usize {
        self.ticks[self.units[unit].tick].task
    }

    /// The ticks.
    pub fn ticks(&self) -> &[PlannedTick] {
        &self.ticks
    }

    /// The units, in schedule order.
    pub fn units(&self) -> &[Unit] {
        &self.units
    }

    /// The model after the last task.
    pub fn model(&self) -> &CockpitModel {
        &self.model
    }

    /// What the model reported while planning (the referee's violations: the grammar's
    /// business, not the executor's).
    pub fn violations(&self) -> &[Violation] {
        &self.violations
    }

    /// Whether unit `later` must wait for unit `earlier` in asynchronous timing (the partial
    /// order of the discrete schedule): a barrier, a shared limb, a shared control, or two
    /// controls a model rule couples ([`coupled`]).
    pub fn must_follow(&self, later: usize, earlier: usize) -> bool {
        let (a, b) = (&self.units[earlier], &self.units[later]);
        a.tick < b.tick
            && (a.barrier
                || b.barrier
                || a.control == b.control
                || coupled(a.control, b.control)
                || a.limbs.iter().any(|l| b.limbs.contains(l)))
    }
}

/// Whether the discrete model judges `a` and `b` together, so that running their units out of
/// the schedule's order could break a rule the schedule keeps: the drivetrain (a gear needs the
/// clutch down; the car is held by the brake, the handbrake or a gear with the clutch up; the
/// throttle is off while the lever moves) and a lane change's signal before its steering.
pub fn coupled(a: Control, b: Control) -> bool {
    let drivetrain = |c: Control| {
        matches!(
            c,
            Control::Accelerator
                | Control::Brake
                | Control::Clutch
                | Control::GearLever
                | Control::Handbrake
        )
    };
    let signalling = |c: Control| matches!(c, Control::Wheel | Control::Stalk);
    (drivetrain(a) && drivetrain(b)) || (signalling(a) && signalling(b))
}

#[cfg(test)]
mod test {
    //! The partial order as a data table: a sequence in, which unit must wait for which.

    use super::*;
    use crate::action::{Act, Action, Binding, Grip, PedalMove};

    fn bindings() -> BindingSet {
        let grab = || {
            Action::Grab(Grip {
                point: "p".into(),
                rim_angle_deg: None,
            })
        };
        // (terminal, limb, control, action)
        let rows: Vec<(&str, Option<Limb>, Control, Option<Action>)> = vec![
            ("w.PL1", Some(Limb::LeftHand), Control::Wheel, Some(grab())),
            ("w.PR1", Some(Limb::RightHand), Control::Wheel, Some(grab())),
            (
                "w.LWL",
                Some(Limb::LeftHand),
                Control::Wheel,
                Some(Action::Turn { arc_deg: 15.0 }),
            ),
            (
                "w.RWL",
                Some(Limb::RightHand),
                Control::Wheel,
                Some(Action::Turn { arc_deg: 15.0 }),
            ),
            ("w.BRK", None, Control::Wheel, None),
            ("b.RFB", Some(Limb::RightFoot), Control::Brake, Some(grab())),
            (
                "b.BP",
                Some(Limb::RightFoot),
                Control::Brake,
                Some(Action::Press(PedalMove::By(0.3))),
            ),
            ("c.LFC", Some(Limb::LeftFoot), Control::Clutch, Some(grab())),
            (
                "l.PLV",
                Some(Limb::RightHand),
                Control::GearLever,
                Some(grab()),
            ),
        ];
        BindingSet::from_table(vec![rows
            .into_iter()
            .map(|(name, limb, control, action)| Binding {
                terminal: name.to_string(),
                control,
                act: match (limb, action) {
                    (Some(limb), Some(action)) => Act::By { limb, action },
                    _ => Act::Event,
                },
                duration_s: 0.5,
            })
            .collect()])
    }

    /// A task from names; a `*` after a name marks it dispatched by a shared command.
    fn task(bindings: &BindingSet, names: &str) -> PlannedTask {
        PlannedTask {
            command: None,
            emitted: names
                .split_whitespace()
                .map(|name| Emitted {
                    terminal: bindings
                        .find(name.trim_end_matches('*'))
                        .expect("a bound name"),
                    origin: if name.ends_with('*') {
                        Origin::Shared
                    } else {
                        Origin::Component
                    },
                })
                .collect(),
        }
    }

    fn unit(plan: &Plan, bindings: &BindingSet, name: &str) -> usize {
        plan.units()
            .iter()
            .position(|u| {
                let names: Vec<&str> = u
                    .terminals
                    .iter()
                    .map(|&t| bindings.get(t).terminal.as_str())
                    .collect();
                names.join("+") == name
            })
            .unwrap_or_else(|| panic!("no unit {name}"))
    }

    #[test]
    fn the_partial_order_as_a_table() {
        // (sequence, later unit, earlier unit, must it wait, why)
        let table: &[(&str, &str, &str, bool, &str)] = &[
            ("b.RFB b.BP w.PL1", "b.BP", "b.RFB", true, "the same limb"),
            (
                "b.RFB b.BP w.PL1",
                "w.PL1",
                "b.RFB",
                false,
                "another limb, another control",
            ),
            (
                "b.RFB w.BRK w.PL1",
                "w.BRK",
                "b.RFB",
                true,
                "an event is a barrier",
            ),
            (
                "b.RFB w.BRK w.PL1",
                "w.PL1",
                "w.BRK",
                true,
                "an event is a barrier",
            ),
            (
                "b.RFB w.BRK w.PL1",
                "w.PL1",
                "b.RFB",
                false,
                "only through the barrier",
            ),
            (
                "w.PL1 w.PR1 w.LWL w.RWL",
                "w.LWL+w.RWL",
                "w.PL1",
                true,
                "a group waits for each member's limb",
            ),
            (
                "w.PL1 w.PR1 w.LWL w.RWL",
                "w.LWL+w.RWL",
                "w.PR1",
                true,
                "a group waits for each member's limb",
            ),
            (
                "w.PL1 w.LWL w.PR1",
                "w.PR1",
                "w.PL1",
                true,
                "the same control",
            ),
            (
                "w.PL1 w.LWL c.LFC",
                "c.LFC",
                "w.PL1",
                false,
                "another limb, another control",
            ),
            (
                "b.RFB b.BP l.PLV*",
                "l.PLV",
                "b.RFB",
                true,
                "a shared command's terminal is a barrier",
            ),
            (
                "b.RFB b.BP l.PLV",
                "l.PLV",
                "b.RFB",
                true,
                "no barrier, but the brake and the lever are coupled (the drivetrain)",
            ),
            (
                "b.RFB b.BP w.PL1",
                "w.PL1",
                "b.BP",
                false,
                "no barrier, and the wheel is not coupled to the brake",
            ),
            (
                "b.RFB l.PLV*",
                "l.PLV",
                "b.RFB",
                false,
                "the same tick: nothing to wait for",
            ),
        ];
        let bindings = bindings();
        for &(sequence, later, earlier, expected, why) in table {
            let plan = Plan::new(
                &bindings,
                CockpitModel::default(),
                &[task(&bindings, sequence)],
            );
            let (l, e) = (
                unit(&plan, &bindings, later),
                unit(&plan, &bindings, earlier),
            );
            assert_eq!(
                plan.must_follow(l, e),
                expected,
                "{sequence}: {later} after {earlier}? ({why})"
            );
        }
    }
}
