//! The executor: runs a [`Plan`] on a [`Plant`] one control period at a time, in either
//! timing, and compares the plant with the discrete model as it goes. [`Executor`] is the
//! value a co-simulation loop drives (tasks pushed as they arrive, one [`Executor::step`] per
//! control period); [`execute`] runs a whole plan in one call.
//!
//! - [`Timing::Ticks`], the paper's synchronous interpreter: a tick's units start together
//!   once every unit of the tick before has finished; a tick lasts as long as its longest
//!   action.
//! - [`Timing::Async`]: each unit starts as soon as every unit it must follow
//!   ([`Plan::must_follow`]) has finished, so each limb works through its own queue; a
//!   synchronized group is one unit (it starts and ends together); barriers wait for
//!   everything before them and hold back everything after.
//!
//! Model against plant: in tick timing after every tick, everything (what each limb holds,
//! the wheel within `wheel_tolerance_deg`, pedal travels within `travel_tolerance`, the gear,
//! the stalk, the handbrake); in async timing after every unit, what its limbs hold and — once
//! every unit of its tick on that control has finished — its control. A disagreement is a
//! [`FaultKind::Disagreement`]. The first fault stops the run.

use super::fault::{Fault, FaultKind, FaultSite, Mismatch};
use super::id::{ActionId, TaskId};
use super::lane::LaneGuide;
use super::module::{Module, Status, WheelGoal};
use super::plan::{Plan, PlannedTask};
use super::turn::Turn;
use crate::action::{Action, Control, Grip, Limb};
use crate::binding::BindingSet;
use crate::model::{CockpitModel, Hold};
use crate::plant::{Plant, PlantEvent};

/// How the units of a plan are timed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Timing {
    /// Tick after tick.
    Ticks,
    /// Each limb its own queue, within the schedule's partial order.
    Async,
}

/// The executor's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExecConfig {
    /// The timing.
    pub timing: Timing,
    /// The control period, s (100 Hz).
    pub control_period_s: f64,
    /// How far the wheel may be from the model's angle, degrees.
    pub wheel_tolerance_deg: f64,
    /// How far a pedal may be from the model's travel, fraction of full travel.
    pub travel_tolerance: f64,
    /// The longest a run may take, simulated s: beyond, it stops with a fault.
    pub max_duration_s: f64,
}

/// A setting of [`ExecConfig`] outside its range.
#[derive(Clone, Debug, PartialEq)]
pub struct ExecConfigError {
    /// The field.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// The range accepted, in words.
    pub expected: &'static str,
}

impl std::fmt::Display for ExecConfigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "`{}` is {}, expected {}",
            self.field, self.value, self.expected
        )
    }
}

impl std::error::Error for ExecConfigError {}

impl ExecConfig {
    /// Checks every setting is finite and in its range.
    pub fn check(&self) -> Result<(), ExecConfigError> {
        let fields: [(&'static str, f64, f64, f64, &'static str); 4] = [
            (
                "control_period_s",
                self.control_period_s,
                1e-4,
                1.0,
                "a period within 0.0001..1 s",
            ),
            (
                "wheel_tolerance_deg",
                self.wheel_tolerance_deg,
                0.0,
                360.0,
                "an angle within 0..360°",
            ),
            (
                "travel_tolerance",
                self.travel_tolerance,
                0.0,
                1.0,
                "a fraction of full travel within 0..1",
            ),
            (
                "max_duration_s",
                self.max_duration_s,
                0.0,
                86_400.0,
                "a duration within 0..86400 s",
            ),
        ];
        for (field, value, low, high, expected) in fields {
            if !(value.is_finite() && (low..=high).contains(&value)) {
                return Err(ExecConfigError {
                    field,
                    value,
                    expected,
                });
            }
        }
        Ok(())
    }
}

impl Default for ExecConfig {
    fn default() -> ExecConfig {
        ExecConfig {
            timing: Timing::Async,
            control_period_s: 0.01,
            wheel_tolerance_deg: 2.0,
            travel_tolerance: 0.05,
            max_duration_s: 3600.0,
        }
    }
}

/// One unit as it ran.
#[derive(Clone, Debug, PartialEq)]
pub struct ExecutedUnit {
    /// Its index in the plan's units.
    pub unit: usize,
    /// Its task's index in the plan.
    pub task: usize,
    /// Its terminals' names, `+`-joined.
    pub action: String,
    /// When it started, s.
    pub start_s: f64,
    /// When it finished, s.
    pub end_s: f64,
    /// Its planned duration, s.
    pub planned_s: f64,
    /// Regrabs it made to correct slips (a turn's hands, a press's foot).
    pub n_regrabs: usize,
    /// Whether the plant was compared with the model when it finished (and agreed: a
    /// disagreement stops the run with a fault instead).
    pub compared: bool,
    /// What that comparison looked at, each quantity expected against measured (empty when
    /// none was made).
    pub checks: Vec<Checked>,
}

/// One quantity a model-against-plant comparison looked at: the model's value and the
/// plant's (as a [`Mismatch`] holds them), and whether they agree within the tolerance.
#[derive(Clone, Debug, PartialEq)]
pub struct Checked {
    /// Expected and measured.
    pub values: Mismatch,
    /// Whether they agree.
    pub agrees: bool,
}

/// The work one [`Executor::step`] did, counted (not timed): what the controller cycle's
/// budget is judged on deterministically.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StepWork {
    /// Passes over the units at this instant (one more each time something finished in no
    /// time).
    pub rounds: usize,
    /// Execution modules started.
    pub modules_started: usize,
    /// Execution modules stepped.
    pub modules_stepped: usize,
    /// Model-against-plant comparisons made.
    pub comparisons: usize,
}

/// A unit running now.
#[derive(Clone, Copy, Debug)]
pub struct RunningUnit<'e> {
    /// Its index in the plan's units.
    pub unit: usize,
    /// Its execution module.
    pub module: &'e Module,
    /// When it started, s.
    pub start_s: f64,
}

/// What a turn measured.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TurnFigures {
    /// Turns run.
    pub n_turns: usize,
    /// Synchronized (two-hand) turns among them.
    pub n_group_turns: usize,
    /// The largest difference between two hands' arc progress in any group, degrees.
    pub max_arc_progress_difference_deg: f64,
    /// The largest difference between any turn's reference and the sensed wheel, degrees.
    pub max_tracking_error_deg: f64,
    /// The root mean square of that difference over every control period of every turn,
    /// degrees.
    pub rms_tracking_error_deg: f64,
    /// The control periods it is taken over.
    pub tracking_samples: usize,
    /// The largest slip of a hand along the rim in any turn, degrees.
    pub max_rim_slip_deg: f64,
    /// The largest force a grip carried in any turn, N.
    pub max_grip_force_n: f64,
    /// The largest squeeze between two hands in any group's turn, N (`None` on a plant without
    /// forces).
    pub max_squeeze_force_n: Option<f64>,
}

impl TurnFigures {
    /// Counts a finished turn in.
    fn add(&mut self, turn: &Turn) {
        self.n_turns += 1;
        if turn.hands().len() > 1 {
            self.n_group_turns += 1;
        }
        self.max_arc_progress_difference_deg = self
            .max_arc_progress_difference_deg
            .max(turn.max_progress_difference_deg());
        self.max_tracking_error_deg = self
            .max_tracking_error_deg
            .max(turn.max_tracking_error_deg());
        let (squares, samples) = turn.tracking_squares_deg2();
        let total = self.tracking_samples + samples;
        if total > 0 {
            let sum = self.rms_tracking_error_deg.powi(2) * self.tracking_samples as f64 + squares;
            self.rms_tracking_error_deg = (sum / total as f64).sqrt();
        }
        self.tracking_samples = total;
        self.max_rim_slip_deg = self.max_rim_slip_deg.max(turn.max_rim_slip_deg());
        self.max_grip_force_n = self.max_grip_force_n.max(turn.max_grip_force_n());
        if let Some(squeeze) = turn.max_squeeze_n() {
            self.max_squeeze_force_n = Some(
                self.max_squeeze_force_n
                    .map_or(squeeze, |m: f64| m.max(squeeze)),
            );
        }
    }
}

/// What a run did.
#[derive(Clone, Debug, PartialEq)]
pub struct ExecReport {
    /// Every unit that finished, in the order they finished.
    pub executed: Vec<ExecutedUnit>,
    /// The faults (at most one: the first stops the run).
    pub faults: Vec<Fault>,
    /// When the run began and ended, s (plant time).
    pub start_s: f64,
    /// When the run ended, s.
    pub end_s: f64,
    /// Model-against-plant comparisons made.
    pub n_comparisons: usize,
    /// Regrabs made to correct slips (a hand on the rim, a foot on its pad).
    pub n_regrabs: usize,
    /// The turns' figures.
    pub turns: TurnFigures,
}

impl ExecReport {
    /// Simulated time the run took, s.
    pub fn duration_s(&self) -> f64 {
        self.end_s - self.start_s
    }
}

enum State {
    Pending,
    Running { module: Box<Module>, start_s: f64 },
    Done,
}

/// The terminals' names of a unit, `+`-joined.
fn unit_name(plan: &Plan, bindings: &BindingSet, unit: usize) -> String {
    let names: Vec<&str> = plan.units()[unit]
        .terminals
        .iter()
        .map(|&t| bindings.get(t).terminal.as_str())
        .collect();
    names.join("+")
}

/// Compares what `limbs` hold and `controls`' positions with the model: every quantity looked
/// at, in order (the first that disagrees is the fault). The wheel is expected at the model's
/// angle plus `wheel_offset_deg` (a lane change steered by the car's place on the road).
fn compare(
    plant: &dyn Plant,
    model: &CockpitModel,
    limbs: &[Limb],
    controls: &[Control],
    config: &ExecConfig,
    wheel_offset_deg: f64,
) -> Vec<Checked> {
    let mut checks = Vec::with_capacity(limbs.len() + controls.len());
    for &limb in limbs {
        let expected = match model.hold(limb) {
            Hold::Free => None,
            Hold::On { control, .. } => Some(*control),
        };
        let measured = plant.grasp(limb).control();
        checks.push(Checked {
            values: Mismatch::Hold {
                limb,
                expected,
                measured,
            },
            agrees: expected == measured,
        });
    }
    if controls.is_empty() {
        return checks;
    }
    let reading = plant.controls();
    for &control in controls {
        let (values, agrees) = match control {
            Control::Wheel => {
                let (expected_deg, measured_deg) = (
                    model.wheel_angle_deg() + wheel_offset_deg,
                    reading.wheel_angle_rad.to_degrees(),
                );
                (
                    Mismatch::WheelAngle {
                        expected_deg,
                        measured_deg,
                    },
                    // A NaN reading disagrees rather than passing every check.
                    !outside(expected_deg - measured_deg, config.wheel_tolerance_deg),
                )
            }
            Control::Accelerator | Control::Brake | Control::Clutch => {
                let (expected, measured) = (model.travel(control), reading.travel(control));
                (
                    Mismatch::Travel {
                        control,
                        expected,
                        measured,
                    },
                    !outside(expected - measured, config.travel_tolerance),
                )
            }
            Control::GearLever => (
                Mismatch::Gear {
                    expected: model.gear(),
                    measured: reading.lever.gear,
                },
                model.gear() == reading.lever.gear,
            ),
            Control::Stalk => (
                Mismatch::Stalk {
                    expected: model.stalk(),
                    measured: reading.stalk,
                },
                Some(model.stalk()) == reading.stalk,
            ),
            Control::Handbrake => (
                Mismatch::Handbrake {
                    expected_on: model.handbrake_on(),
                    measured_on: reading.handbrake.on,
                },
                model.handbrake_on() == reading.handbrake.on,
            ),
        };
        checks.push(Checked { values, agrees });
    }
    checks
}

/// Runs `plan` on `plant` (from its current state) until every unit has finished or the
/// first fault; refuses a configuration out of range.
pub fn execute(
    plan: &Plan,
    bindings: &BindingSet,
    plant: &mut dyn Plant,
    config: &ExecConfig,
) -> Result<ExecReport, ExecConfigError> {
    let mut executor = Executor::new(bindings, plan.clone(), *config, plant)?;
    while executor.step(plant) == Progress::Busy {}
    Ok(executor.into_report())
}

/// What one [`Executor::step`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Progress {
    /// It ran a control period and advanced the plant.
    Busy,
    /// Every unit has finished: nothing ran, the plant did not advance.
    Idle,
    /// A fault stopped it (in the report); nothing more will run.
    Stopped,
}

/// The executor as a value: a plan that may grow as tasks arrive, run one control period at a
/// time ([`Executor::step`]) — what a co-simulation loop drives. [`execute`] runs it to the
/// end in one call.
pub struct Executor<'b> {
    bindings: &'b BindingSet,
    config: ExecConfig,
    plan: Plan,
    states: Vec<State>,
    waits_for: Vec<Vec<usize>>,
    stepped_at: Vec<Option<u64>>,
    period: u64,
    n_done: usize,
    /// Every unit below this one is done: the per-period scans start here, so a long stream's
    /// finished past costs nothing (the scans were 72 % of a 15,000-command fuzz run).
    done_below: usize,
    /// Every bound grab: where a hand may regrab the rim, a foot regain its pad.
    grips: Vec<(Limb, Control, Grip)>,
    report: ExecReport,
    stopped: bool,
    work: StepWork,
    /// The lane change whose turns the car's place on the road steers, its task, and how much
    /// longer than their bindings' its turns take.
    lane_guide: Option<(usize, (LaneGuide, f64))>,
    /// The running turns a lane guide set, each with how far its goal is from the model's,
    /// degrees.
    guided: Vec<(usize, f64)>,
    /// How far the wheel is meant to be from the model's angle, degrees: the last finished
    /// turn's guidance (0 once a turn went to the model's angle). The wheel is compared with
    /// the model's angle plus this.
    wheel_offset_deg: f64,
}

impl<'b> Executor<'b> {
    /// An executor for `plan`, starting at the plant's time; refuses a configuration out of
    /// range.
    pub fn new(
        bindings: &'b BindingSet,
        plan: Plan,
        config: ExecConfig,
        plant: &dyn Plant,
    ) -> Result<Executor<'b>, ExecConfigError> {
        config.check()?;
        // Every limb's limits finite and positive: a zero or NaN limit would plan NaN
        // trajectories and run to the time limit.
        for limb in Limb::ALL {
            let limits = plant.limits(limb);
            for (field, value) in [
                ("max_speed_mps", limits.max_speed_mps),
                ("max_accel_mps2", limits.max_accel_mps2),
            ] {
                if !(value.is_finite() && value > 0.0) {
                    return Err(ExecConfigError {
                        field,
                        value,
                        expected: "a finite limit above 0 for every limb",
                    });
                }
            }
        }
        let grips = bindings
            .iter()
            .filter_map(|b| match (b.limb(), b.action()) {
                (Some(limb), Some(Action::Grab(grip))) => Some((limb, b.control, grip.clone())),
                _ => None,
            })
            .collect();
        let mut executor = Executor {
            bindings,
            config,
            plan,
            states: Vec::new(),
            waits_for: Vec::new(),
            stepped_at: Vec::new(),
            period: 0,
            n_done: 0,
            done_below: 0,
            grips,
            report: ExecReport {
                executed: Vec::new(),
                faults: Vec::new(),
                start_s: plant.time_s(),
                end_s: plant.time_s(),
                n_comparisons: 0,
                n_regrabs: 0,
                turns: TurnFigures::default(),
            },
            stopped: false,
            work: StepWork::default(),
            lane_guide: None,
            guided: Vec::new(),
            wheel_offset_deg: 0.0,
        };
        executor.extend_to_plan();
        Ok(executor)
    }

    /// Adds the units of the plan not yet known to the executor.
    fn extend_to_plan(&mut self) {
        let units = self.plan.units();
        for later in self.states.len()..units.len() {
            // A unit waits only for what is not done yet: a done one never holds it back.
            let waits = (self.done_below..later)
                .filter(|&earlier| {
                    !matches!(self.states.get(earlier), Some(State::Done))
                        && match self.config.timing {
                            Timing::Ticks => units[earlier].tick < units[later].tick,
                            Timing::Async => self.plan.must_follow(later, earlier),
                        }
                })
                .collect();
            self.waits_for.push(waits);
            self.states.push(State::Pending);
            self.stepped_at.push(None);
        }
    }

    /// Schedules one more task after the plan's others (a planner command that arrived); its
    /// units wait for what they must follow and has not finished yet.
    pub fn push(&mut self, task: &PlannedTask) {
        self.plan.push(self.bindings, task);
        self.extend_to_plan();
    }

    /// The plan.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// What ran so far.
    pub fn report(&self) -> &ExecReport {
        &self.report
    }

    /// What ran.
    pub fn into_report(self) -> ExecReport {
        self.report
    }

    /// The units running now, in plan order, with their modules (a turn's hands and figures).
    pub fn running(&self) -> impl Iterator<Item = RunningUnit<'_>> + '_ {
        self.states
            .iter()
            .enumerate()
            .filter_map(|(unit, state)| match state {
                State::Running { module, start_s } => Some(RunningUnit {
                    unit,
                    module,
                    start_s: *start_s,
                }),
                _ => None,
            })
    }

    /// The work the last [`Executor::step`] did.
    pub fn last_step_work(&self) -> StepWork {
        self.work
    }

    /// Whether every unit of a task has finished.
    pub fn task_finished(&self, task: usize) -> bool {
        (0..self.states.len())
            .filter(|&u| self.plan.task_of(u) == task)
            .all(|u| matches!(self.states[u], State::Done))
    }

    /// Stops on a fault in unit `unit` (`None`: in no action).
    fn fail(&mut self, time_s: f64, unit: Option<usize>, kind: FaultKind) -> Progress {
        let site = unit.map(|u| FaultSite {
            action: ActionId::new(u),
            task: TaskId::new(self.plan.task_of(u)),
            terminals: unit_name(&self.plan, self.bindings, u),
        });
        self.report.faults.push(Fault { time_s, site, kind });
        self.report.end_s = time_s;
        self.stopped = true;
        Progress::Stopped
    }

    /// Starts what is ready and steps what runs at the plant's time, then — unless every unit
    /// has finished or a fault stopped it — advances the plant by one control period.
    pub fn step(&mut self, plant: &mut dyn Plant) -> Progress {
        self.work = StepWork::default();
        if self.stopped {
            return Progress::Stopped;
        }
        let now = plant.time_s();
        let n = self.states.len();
        let dt = self.config.control_period_s;
        // Until nothing more finishes at this instant (an event, or an action already where
        // it should be, takes no time).
        loop {
            self.work.rounds += 1;
            let mut finished_any = false;
            while self.done_below < n && matches!(self.states[self.done_below], State::Done) {
                self.done_below += 1;
            }
            let from = self.done_below;
            for u in from..n {
                if !matches!(self.states[u], State::Pending) {
                    continue;
                }
                // What it waits for, less what has finished since (never to wait again).
                let states = &self.states;
                self.waits_for[u].retain(|&w| !matches!(states[w], State::Done));
                if self.waits_for[u].is_empty() {
                    let bound: Vec<_> = self.plan.units()[u]
                        .terminals
                        .iter()
                        .map(|&t| self.bindings.get(t))
                        .collect();
                    self.work.modules_started += 1;
                    let wheel_goal = self.wheel_goal(u, &*plant, now);
                    match Module::start(&bound, plant, &self.grips, wheel_goal) {
                        Ok(module) => {
                            self.states[u] = State::Running {
                                module: Box::new(module),
                                start_s: now,
                            }
                        }
                        Err(kind) => return self.fail(now, Some(u), kind),
                    }
                }
            }
            for u in from..n {
                if self.stepped_at[u] == Some(self.period) {
                    continue;
                }
                let State::Running { module, start_s } = &mut self.states[u] else {
                    continue;
                };
                self.stepped_at[u] = Some(self.period);
                self.work.modules_stepped += 1;
                let start_s = *start_s;
                match module.step(plant, now - start_s, dt) {
                    Status::Running => {}
                    Status::Failed(kind) => return self.fail(now, Some(u), kind),
                    Status::Done => {
                        if let Some(turn) = module.turn() {
                            self.report.turns.add(turn);
                        }
                        self.report.executed.push(ExecutedUnit {
                            unit: u,
                            task: self.plan.task_of(u),
                            action: unit_name(&self.plan, self.bindings, u),
                            start_s,
                            end_s: now,
                            planned_s: module.planned_s(),
                            n_regrabs: module.n_corrections(),
                            compared: false,
                            checks: Vec::new(),
                        });
                        self.states[u] = State::Done;
                        self.n_done += 1;
                        finished_any = true;
                        if self.plan.units()[u].control == Control::Wheel {
                            self.wheel_finished(u);
                        }
                        if compares(&self.plan, &self.states, from, u, &self.config) {
                            let checks = check(
                                &self.plan,
                                &self.states,
                                from,
                                u,
                                plant,
                                &self.config,
                                self.wheel_offset_deg,
                            );
                            let mismatch =
                                checks.iter().find(|c| !c.agrees).map(|c| c.values.clone());
                            if let Some(executed) = self.report.executed.last_mut() {
                                executed.compared = true;
                                executed.checks = checks;
                            }
                            self.report.n_comparisons += 1;
                            self.work.comparisons += 1;
                            if let Some(mismatch) = mismatch {
                                let kind = FaultKind::Disagreement(mismatch);
                                return self.fail(now, Some(u), kind);
                            }
                        }
                    }
                }
            }
            if !finished_any {
                break;
            }
        }
        self.report.end_s = now;
        if self.n_done == n {
            return Progress::Idle;
        }
        if now - self.report.start_s > self.config.max_duration_s {
            let running = (0..n).find(|&u| matches!(self.states[u], State::Running { .. }));
            let limit_s = self.config.max_duration_s;
            return self.fail(now, running, FaultKind::TooLong { limit_s });
        }
        self.advance(plant, now)
    }

    /// Lets one control period pass while nothing is planned (every unit has finished and the
    /// next task has not arrived): the plant advances with the limbs holding still, and what
    /// it reports is handled as [`Executor::step`] handles it (an unplanned slip or an
    /// instability is a fault in no action). Nothing runs after a fault.
    pub fn idle(&mut self, plant: &mut dyn Plant) -> Progress {
        if self.stopped {
            return Progress::Stopped;
        }
        let now = plant.time_s();
        self.advance(plant, now)
    }

    /// Where wheel unit `u`, starting `now`, takes the wheel: the model's angle after its
    /// tick, or a lane change's guided one (its offset from the model's kept until the unit
    /// finishes); `None` for a unit of another control.
    fn wheel_goal(&mut self, u: usize, plant: &dyn Plant, now: f64) -> Option<WheelGoal> {
        let unit = &self.plan.units()[u];
        if unit.control != Control::Wheel {
            return None;
        }
        let model_rad = self.plan.ticks()[unit.tick]
            .model_after
            .wheel_angle_deg()
            .to_radians();
        let Some(guided) = self.lane_goal(u, plant, now) else {
            return Some(WheelGoal {
                angle_rad: model_rad,
                duration_s: None,
            });
        };
        self.guided
            .push((u, (guided.angle_rad - model_rad).to_degrees()));
        Some(guided)
    }

    /// Wheel unit `u` has finished: the wheel is meant to be where its goal was (the model's
    /// angle plus its guidance, if it was guided).
    fn wheel_finished(&mut self, u: usize) {
        let guided = self.guided.iter().position(|&(g, _)| g == u);
        self.wheel_offset_deg = guided.map_or(0.0, |i| self.guided.swap_remove(i).1);
    }

    /// Where a lane change's turn `u` starting `now` should take the wheel and in what time,
    /// on a plant that senses a car ([`LaneGuide`]); `None` (the model's angle, the binding's
    /// time) for a turn of any other task, without a car, and for the lane change's last
    /// turn's angle, which ends it straight ahead (it still takes the guided time).
    fn lane_goal(&mut self, u: usize, plant: &dyn Plant, now: f64) -> Option<WheelGoal> {
        let task = self.plan.task_of(u);
        let side = self.plan.lane_change(task)?;
        let car = plant.car()?;
        // The task's turns, in order, with their nominal durations (its units are contiguous).
        let units = self.plan.units();
        let nominal = |unit: usize| {
            units[unit]
                .terminals
                .iter()
                .map(|&t| self.bindings.get(t))
                .filter(|b| matches!(b.action(), Some(Action::Turn { .. })))
                .map(|b| b.duration_s)
                .reduce(f64::max)
        };
        let same_task = |&unit: &usize| self.plan.task_of(unit) == task;
        let first = (0..=u).rev().take_while(same_task).last().unwrap_or(u);
        let turns: Vec<(usize, f64)> = (first..units.len())
            .take_while(same_task)
            .filter_map(|unit| nominal(unit).map(|d| (unit, d)))
            .collect();
        let &(last, _) = turns.last()?;
        let duration_s = nominal(u)?;
        let (guide, stretch) = match self.lane_guide {
            Some((guided_task, guide)) if guided_task == task => guide,
            _ => {
                let planned_s: f64 = turns.iter().map(|(_, d)| d).sum();
                // As far as the grammar's own S-curve turns the wheel, and no further.
                // (The task's ticks are those of its units, contiguous like them.)
                let ticks = units[first].tick..=units[last].tick;
                let max_wheel_rad = self.plan.ticks()[ticks]
                    .iter()
                    .map(|tick| tick.model_after.wheel_angle_deg().abs())
                    .fold(0.0, f64::max)
                    .to_radians();
                let total_s = LaneGuide::duration_s(&car, planned_s, max_wheel_rad);
                let stretch = total_s / planned_s.max(1e-9);
                let last_s = turns.last().map_or(0.0, |(_, d)| d * stretch);
                // The path ends half-way through the last turn, which takes the wheel back.
                let guide =
                    LaneGuide::begin(&car, side, now, total_s - 0.5 * last_s, max_wheel_rad);
                self.lane_guide = Some((task, (guide, stretch)));
                (guide, stretch)
            }
        };
        let duration_s = duration_s * stretch;
        let angle_rad = if last == u {
            self.plan.ticks()[units[u].tick]
                .model_after
                .wheel_angle_deg()
                .to_radians()
        } else {
            let then_last_s = turns
                .windows(2)
                .find(|pair| pair[0].0 == u && pair[1].0 == last)
                .map(|pair| pair[1].1 * stretch);
            let wheel_rad = plant.controls().wheel_angle_rad;
            guide.wheel_goal_rad(&car, wheel_rad, now, now + duration_s, then_last_s)
        };
        Some(WheelGoal {
            angle_rad,
            duration_s: Some(duration_s),
        })
    }

    /// Advances the plant by one control period from `now` and handles its events: a slip
    /// corrected by the module running on the limb, else a fault.
    fn advance(&mut self, plant: &mut dyn Plant, now: f64) -> Progress {
        let dt = self.config.control_period_s;
        let events = plant.advance(dt);
        self.period += 1;
        // The plant's time must advance by about a period: standing still, creeping (a run
        // that would never reach its time limit) or jumping is a broken plant, not a run.
        let advanced = plant.time_s() - now;
        if !matches!(
            advanced.partial_cmp(&(0.5 * dt)),
            Some(std::cmp::Ordering::Greater)
        ) || !matches!(
            advanced.partial_cmp(&(1.5 * dt)),
            Some(std::cmp::Ordering::Less)
        ) {
            let what = format!(
                "its time went from {now} s to {} s in a step of {dt} s",
                plant.time_s()
            );
            return self.fail(now, None, FaultKind::Instability { what });
        }
        for event in events {
            let time_s = plant.time_s();
            match event {
                PlantEvent::Capture { .. } => {}
                PlantEvent::Slip {
                    limb,
                    control,
                    distance_m,
                } => {
                    let running = running_unit_of(&self.plan, &self.states, limb);
                    // A turn or a press corrects a slip itself (the grammar never hears of it).
                    if let Some(u) = running {
                        if let State::Running { module, start_s } = &mut self.states[u] {
                            let elapsed_s = time_s - *start_s;
                            if module.correct_slip(plant, limb, elapsed_s) {
                                self.report.n_regrabs += 1;
                                continue;
                            }
                        }
                    }
                    let kind = FaultKind::Slip {
                        limb,
                        control,
                        distance_m,
                    };
                    return self.fail(time_s, running, kind);
                }
                PlantEvent::Instability { what } => {
                    return self.fail(time_s, None, FaultKind::Instability { what });
                }
                PlantEvent::EngineStall { car_speed_mps } => {
                    // The action working the clutch, if one is, else any of a foot's: what
                    // let the engine die.
                    let running = running_unit_of(&self.plan, &self.states, Limb::LeftFoot)
                        .or_else(|| running_unit_of(&self.plan, &self.states, Limb::RightFoot));
                    return self.fail(time_s, running, FaultKind::EngineStall { car_speed_mps });
                }
            }
        }
        Progress::Busy
    }
}

fn running_unit_of(plan: &Plan, states: &[State], limb: Limb) -> Option<usize> {
    (0..states.len()).find(|&u| {
        matches!(states[u], State::Running { .. }) && plan.units()[u].limbs.contains(&limb)
    })
}

/// Whether a comparison is due now that unit `u` has finished (every unit below `from` is
/// done).
fn compares(plan: &Plan, states: &[State], from: usize, u: usize, config: &ExecConfig) -> bool {
    let tick = plan.units()[u].tick;
    match config.timing {
        Timing::Ticks => plan.units()[from..]
            .iter()
            .zip(&states[from..])
            .all(|(unit, state)| unit.tick != tick || matches!(state, State::Done)),
        Timing::Async => true,
    }
}

/// Whether a difference is outside a tolerance; a NaN difference (a NaN reading) is.
fn outside(difference: f64, tolerance: f64) -> bool {
    use std::cmp::Ordering::{Equal, Less};
    !matches!(difference.abs().partial_cmp(&tolerance), Some(Less | Equal))
}

/// The comparison due once unit `u` has finished (every quantity it looks at; none if no
/// comparison is due; every unit below `from` is done).
fn check(
    plan: &Plan,
    states: &[State],
    from: usize,
    u: usize,
    plant: &dyn Plant,
    config: &ExecConfig,
    wheel_offset_deg: f64,
) -> Vec<Checked> {
    if !compares(plan, states, from, u, config) {
        return Vec::new();
    }
    let unit = &plan.units()[u];
    let model = &plan.ticks()[unit.tick].model_after;
    match config.timing {
        Timing::Ticks => compare(
            plant,
            model,
            &Limb::ALL,
            &Control::ALL,
            config,
            wheel_offset_deg,
        ),
        Timing::Async => {
            let control_settled =
                plan.units()[from..]
                    .iter()
                    .zip(&states[from..])
                    .all(|(other, state)| {
                        other.tick != unit.tick
                            || other.control != unit.control
                            || matches!(state, State::Done)
                    });
            let controls: &[Control] = if control_settled && !unit.limbs.is_empty() {
                std::slice::from_ref(&unit.control)
            } else {
                &[]
            };
            compare(
                plant,
                model,
                &unit.limbs,
                controls,
                config,
                wheel_offset_deg,
            )
        }
    }
}

#[cfg(test)]
mod test {
    #[test]
    fn a_nan_reading_is_outside_every_tolerance() {
        assert!(!super::outside(0.5, 1.0));
        assert!(!super::outside(-1.0, 1.0));
        assert!(super::outside(1.5, 1.0));
        assert!(super::outside(f64::NAN, 1.0));
        assert!(super::outside(f64::INFINITY, 1.0));
    }
}
