//! [`Run`]: one scenario's co-simulation as a value that steps itself, a control period at a
//! time, telling a [`Sink`] what happens as it happens.

use super::error::{RunError, RunErrorKind, RunFailure};
use super::record::{
    micro, CommandLine, CommandOutcome, EndLine, Execution, Finished, IgnoreDetail, RunEnd,
    RunOutcome, Summary,
};
use super::sink::{ActionEvent, Reacted, Sink};
use crate::physics_plant::{PhysicsPlant, PhysicsPlantConfig};
use crate::policy::{
    ArmReach, GraspMargins, PlantSnapshot, ReachError, SensorPolicy, SharedSnapshot,
};
use crate::scenario::{timing_name, PlantKind, PolicyKind, Scenario};
use crate::trace::TracedPlant;
use crate::work::{counting, CycleWork};
use chauffeur_grammar::generator::{ChoicePolicy, Config, FirstPolicy, RandomPolicy};
use chauffeur_grammar::system::{SystemGenerator, SystemIgnore, SystemReaction};
use chauffeur_interpreter::exec::{
    ExecConfig, ExecReport, Executor, FaultKind, Plan, PlannedTask, Progress, Timing,
};
use chauffeur_interpreter::plant::{KinematicConfig, KinematicPlant};
use chauffeur_interpreter::CockpitModel;
use chauffeur_physics::world::WorldConfig;
use std::cell::RefCell;
use std::rc::Rc;
use std::time::Instant;

/// What the command line may change in a scenario, and what the output holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunOptions {
    /// Replaces the scenario's timing.
    pub timing: Option<Timing>,
    /// Replaces the scenario's policy.
    pub policy: Option<PolicyKind>,
    /// Whether the summary holds the wall-clock figures (which differ run to run).
    pub wall_time: bool,
}

impl Default for RunOptions {
    fn default() -> RunOptions {
        RunOptions {
            timing: None,
            policy: None,
            wall_time: true,
        }
    }
}

/// What one [`Run::step`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Step {
    /// A control period passed; the run goes on.
    Running,
    /// The run is over (the sink has been told; [`Run::outcome`] has its summary).
    Ended(RunEnd),
}

/// An accepted command (or the end of input) whose line is not written yet.
struct Open {
    task: usize,
    arrived_s: f64,
    /// Where the car was when it arrived (with a `[road]`).
    car_from: Option<super::car::CarMark>,
    dispatched: Vec<String>,
    terminals: Vec<String>,
    kind: OpenKind,
}

enum OpenKind {
    Command { command: String, at_s: Option<f64> },
    End { complete: bool },
}

/// How far past an arrival time a period's start may be and still count as on it (the plant's
/// time is a sum of periods, so `0.1` may be `0.09999999999999999`).
const ARRIVAL_EPSILON_S: f64 = 1e-9;

/// What one pass over the current instant led to.
enum Pass {
    /// The instant is not done with: one more pass at the same time (the end of input was
    /// reacted to, or lines are left to write).
    Again,
    /// The plant advanced by a control period.
    Advanced,
    /// The run is over.
    Over(RunEnd),
}

/// The largest latencies of the accepted commands' lines written so far.
#[derive(Default)]
struct Latencies {
    first_motion_s: Option<f64>,
    done_s: Option<f64>,
}

impl Latencies {
    fn add(&mut self, line: &Finished) {
        // The planner commands' latencies: the end of input is no command.
        let Finished::Command(CommandLine {
            outcome: CommandOutcome::Accepted(execution),
            ..
        }) = line
        else {
            return;
        };
        let larger = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        };
        self.first_motion_s = larger(self.first_motion_s, execution.latency_first_motion_s);
        self.done_s = larger(self.done_s, execution.latency_done_s);
    }
}

/// A scenario's closed loop as a value: the plant, the system's generator with the scenario's
/// policy, the executor and the clock, advanced one control period per [`Run::step`].
///
/// Every control period (the executor's, 10 ms): the commands that have arrived are reacted
/// to by the system's generator, planned ([`PlannedTask::from_reaction`]) and pushed to the
/// [`Executor`], which starts and steps the execution modules and advances the plant. A
/// command with `at_s` arrives then; one without, at the first period after the previous
/// command's task has finished (the next period if the previous was ignored): one reaction a
/// period, the paper's syntactic cycle. The end of input comes the same way after the last
/// command: the generator finishes and what it emits runs as one more task. An ignored
/// command is reported with its reason and the run goes on; a fault stops it; so does
/// reaching `stop_after_s` with work left (a timeout).
///
/// What happens goes to the [`Sink`] given to each step, as it happens: the periods, the
/// reactions, the command lines (each when its command completes; an ignored one at once),
/// the actions as they finish, the end with its [`Summary`].
pub struct Run<'s> {
    scenario: &'s Scenario,
    timing: Timing,
    policy: PolicyKind,
    wall_time: bool,
    wall_start: Instant,
    plant: Box<dyn TracedPlant>,
    executor: Executor<'s>,
    generator: SystemGenerator<'s, Box<dyn ChoicePolicy + 's>>,
    /// What the sensor policy reads of the plant, refreshed before every reaction.
    snapshot: SharedSnapshot,
    /// The joint margins of the grasps the hands make (absent without the robot's arms).
    margins: Option<GraspMargins>,
    /// The next command to arrive.
    next: usize,
    /// The task of the last command that arrived, if it was accepted.
    previous_task: Option<usize>,
    finished_input: bool,
    open: Vec<Open>,
    n_lines: usize,
    n_ignored: usize,
    n_completed: usize,
    latencies: Latencies,
    /// The car, when the scenario has a `[road]`.
    car: Option<super::car::CarTrack>,
    /// A command that did not leave the car where it meant to (it stops the run).
    car_miss: Option<super::car::CarMiss>,
    /// The planner command of each task (`None`: the end of input).
    task_commands: Vec<Option<String>>,
    /// The executor's finished actions told to the sink so far.
    actions_told: usize,
    /// The time of the last period told to the sink.
    period_told_s: Option<f64>,
    cycles_us: Vec<f64>,
    cycle_work: CycleWork,
    max_work: CycleWork,
    units_seen: usize,
    begun: bool,
    outcome: Option<RunOutcome>,
}

/// The plant a scenario runs on, at its start.
fn make_plant(scenario: &Scenario) -> Result<Box<dyn TracedPlant>, RunError> {
    match scenario.plant {
        PlantKind::Kinematic => {
            let plant = KinematicPlant::new(KinematicConfig {
                geometry: scenario.geometry().clone(),
                ..KinematicConfig::default()
            });
            // A `[road]`'s car, driven from the kinematic plant's ideal controls.
            Ok(match scenario.road() {
                Some(road) => Box::new(chauffeur_interpreter::plant::Layered::new(
                    plant,
                    crate::kinematic_car::KinematicCar::new(road, scenario.cockpit()),
                )),
                None => Box::new(plant),
            })
        }
        PlantKind::Physics => {
            let robot = scenario.robot().ok_or_else(|| {
                RunError::new(RunErrorKind::NoRobot {
                    cockpit: scenario.cockpit_path().to_path_buf(),
                })
            })?;
            let config = PhysicsPlantConfig {
                world: WorldConfig {
                    disturbance: scenario
                        .disturbance()
                        .map(|named| named.disturbance().clone()),
                    vehicle: scenario.road().map(|road| road.vehicle.clone()),
                    ..WorldConfig::closed_loop()
                },
                lane_width_m: scenario
                    .road()
                    .map_or(crate::scenario::Road::DEFAULT_LANE_WIDTH_M, |r| {
                        r.lane_width_m
                    }),
                ..PhysicsPlantConfig::default()
            };
            let plant = PhysicsPlant::new(
                scenario.cockpit(),
                &robot.description,
                &robot.kinematics,
                scenario.geometry().clone(),
                &config,
            )
            .map_err(|why| RunError::new(RunErrorKind::Plant(why)))?;
            Ok(Box::new(plant))
        }
    }
}

impl<'s> Run<'s> {
    /// A run of `scenario` with `options`, at its start: the plant built, the generator and
    /// the executor ready. Refuses what cannot start (a physics plant without a robot, the
    /// sensor policy without the robot's arms, settings out of range).
    pub fn new(scenario: &'s Scenario, options: &RunOptions) -> Result<Run<'s>, RunError> {
        let timing = options.timing.unwrap_or(scenario.timing);
        let policy_kind = options.policy.unwrap_or(scenario.policy);
        let wall_start = Instant::now();
        let bindings = scenario.bindings();
        let mut plant = make_plant(scenario)?;
        let config = ExecConfig {
            timing,
            max_duration_s: scenario.stop_after_s,
            ..ExecConfig::default()
        };
        let executor = Executor::new(
            bindings,
            Plan::starting_from(CockpitModel::default()),
            config,
            &counting(plant.as_mut()),
        )
        .map_err(|e| RunError::new(RunErrorKind::Executor(e)))?;
        // The arms' IK, for the sensor policy (which needs it) and the grasps' margins (absent
        // without it).
        let reach = match &scenario.robot() {
            Some(robot) => ArmReach::of(robot, scenario.cockpit(), scenario.geometry()),
            None => Err(ReachError::NoRobot {
                cockpit: scenario.cockpit_path().to_path_buf(),
            }),
        };
        let margins = reach.as_ref().ok().cloned().map(GraspMargins::new);
        let snapshot: SharedSnapshot =
            Rc::new(RefCell::new(PlantSnapshot::of(plant.as_ref(), bindings)));
        let policy: Box<dyn ChoicePolicy + 's> = match policy_kind {
            PolicyKind::First => Box::new(FirstPolicy),
            PolicyKind::Random => Box::new(RandomPolicy::new(scenario.seed())),
            PolicyKind::Sensor => Box::new(SensorPolicy::new(
                scenario.system(),
                bindings,
                reach.map_err(|why| RunError::new(RunErrorKind::SensorPolicy(why)))?,
                snapshot.clone(),
            )),
        };
        let generator = SystemGenerator::new(scenario.system(), Config::default(), policy)
            .map_err(|e| RunError::new(RunErrorKind::GeneratorSettings(e)))?;
        Ok(Run {
            scenario,
            timing,
            policy: policy_kind,
            wall_time: options.wall_time,
            wall_start,
            plant,
            executor,
            generator,
            snapshot,
            margins,
            next: 0,
            previous_task: None,
            finished_input: false,
            open: Vec::new(),
            n_lines: 0,
            n_ignored: 0,
            n_completed: 0,
            latencies: Latencies::default(),
            car: scenario.road().map(super::car::CarTrack::new),
            car_miss: None,
            task_commands: Vec::new(),
            actions_told: 0,
            period_told_s: None,
            cycles_us: Vec::new(),
            cycle_work: CycleWork::default(),
            max_work: CycleWork::default(),
            units_seen: 0,
            begun: false,
            outcome: None,
        })
    }

    /// The scenario.
    pub fn scenario(&self) -> &'s Scenario {
        self.scenario
    }

    /// The plant, as it is now.
    pub fn plant(&self) -> &dyn TracedPlant {
        self.plant.as_ref()
    }

    /// The executor: the plan so far, what runs and what ran.
    pub fn executor(&self) -> &Executor<'s> {
        &self.executor
    }

    /// The planner command of a task of the plan (`None`: the end of input's task).
    pub fn task_command(&self, task: usize) -> Option<&str> {
        self.task_commands.get(task).and_then(Option::as_deref)
    }

    /// The last planner command that arrived, if any.
    pub fn last_command(&self) -> Option<&'s str> {
        self.scenario.commands[..self.next]
            .last()
            .map(|c| c.name.as_str())
    }

    /// Wall-clock time since the run was made, s.
    pub fn wall_s(&self) -> f64 {
        self.wall_start.elapsed().as_secs_f64()
    }

    /// The executor's timing (the scenario's, or the options').
    pub fn timing(&self) -> Timing {
        self.timing
    }

    /// Whether the summary holds the wall-clock figures.
    pub fn shows_wall_time(&self) -> bool {
        self.wall_time
    }

    /// The summary and the count of lines before it, once the run is over.
    pub fn outcome(&self) -> Option<&RunOutcome> {
        self.outcome.as_ref()
    }

    /// Steps the run to its end, telling `sink`; its summary and the count of lines before it.
    pub fn run_to_end(mut self, sink: &mut dyn Sink) -> Result<RunOutcome, RunFailure> {
        loop {
            if let Some(outcome) = self.outcome.take() {
                return Ok(outcome);
            }
            self.step(sink)?;
        }
    }

    /// Advances the run by one control period, telling `sink` what happens as it happens;
    /// once the run is over, does nothing and says how it ended.
    pub fn step(&mut self, sink: &mut dyn Sink) -> Result<Step, RunFailure> {
        if let Some(outcome) = &self.outcome {
            return Ok(Step::Ended(outcome.summary.end));
        }
        if !self.begun {
            self.begun = true;
            sink.begin(self)?;
        }
        loop {
            let cycle = Instant::now();
            match self.pass(sink)? {
                Pass::Again => {}
                Pass::Advanced => {
                    self.cycles_us.push(cycle.elapsed().as_secs_f64() * 1e6);
                    self.max_work.max_each(&self.cycle_work);
                    self.cycle_work = CycleWork::default();
                    return Ok(Step::Running);
                }
                Pass::Over(end) => {
                    self.conclude(end, sink)?;
                    return Ok(Step::Ended(end));
                }
            }
        }
    }

    /// One pass over the plant's current instant: what completed, what arrived, then a
    /// control period of the executor (or of waiting).
    fn pass(&mut self, sink: &mut dyn Sink) -> Result<Pass, RunFailure> {
        let now = self.plant.time_s();
        if self.period_told_s != Some(now) {
            self.period_told_s = Some(now);
            sink.period(self)?;
        }
        // Completions first: a command waiting on its predecessor arrives in this period.
        self.write_completed(sink)?;
        if self.car_miss.is_some() {
            return Ok(Pass::Over(RunEnd::Fault));
        }
        let reacted = self.arrive(now, sink)?;
        if !reacted && self.end_of_input_due() {
            self.end_input(now, sink)?;
            // Its task may have no unit: it is then finished at once.
            return Ok(Pass::Again);
        }
        if self.finished_input && self.open.is_empty() {
            return Ok(Pass::Over(RunEnd::Finished));
        }
        if now + ARRIVAL_EPSILON_S >= self.scenario.stop_after_s {
            return Ok(Pass::Over(RunEnd::Timeout));
        }
        let step = self.step_executor();
        // Only with a road: a run without one asks the plant nothing more per period.
        if let Some(track) = &mut self.car {
            if let Some(car) = self.plant.vehicle_state() {
                track.observe(&car);
            }
        }
        self.tell_finished_actions(sink)?;
        if let Some(margins) = &mut self.margins {
            margins.observe(self.plant.as_ref());
        }
        let all_arrived = self.next == self.scenario.commands.len();
        Ok(match step {
            Progress::Busy => Pass::Advanced,
            Progress::Stopped => Pass::Over(RunEnd::Fault),
            // Everything has arrived and finished: what is left is writing it (and the end of
            // input, unless a command was reacted to this period: then it waits for the next).
            Progress::Idle if all_arrived && (self.finished_input || !reacted) => Pass::Again,
            // Waiting for a command to arrive: time goes on, the limbs hold still.
            Progress::Idle => match self.executor.idle(self.plant.as_mut()) {
                Progress::Stopped => Pass::Over(RunEnd::Fault),
                _ => Pass::Advanced,
            },
        })
    }

    /// Writes the lines of the commands whose tasks have finished (the end of input's last,
    /// after every command's).
    fn write_completed(&mut self, sink: &mut dyn Sink) -> Result<(), RunFailure> {
        let mut k = 0;
        while k < self.open.len() {
            let last_to_write = match self.open[k].kind {
                OpenKind::End { .. } => self.open.len() == 1,
                OpenKind::Command { .. } => true,
            };
            if last_to_write && self.executor.task_finished(self.open[k].task) {
                let done = self.open.remove(k);
                if matches!(done.kind, OpenKind::Command { .. }) {
                    self.n_completed += 1;
                }
                let judgement = self.judge_car(&done);
                let miss = judgement.miss.as_ref().map(ToString::to_string);
                let mut line = finished(
                    done,
                    self.executor.plan(),
                    self.executor.report(),
                    true,
                    miss.as_slice(),
                );
                if let (Finished::Command(command), Some(car)) = (&mut line, &self.car) {
                    command.car = car.at().map(|at| super::CarAt {
                        stopping: judgement.stopping,
                        ..at
                    });
                }
                self.write(&line, sink)?;
                if judgement.miss.is_some() {
                    self.car_miss = judgement.miss;
                    return Ok(());
                }
            } else {
                k += 1;
            }
        }
        Ok(())
    }

    /// The car at the end of `done`'s task judged against what its command meant and the
    /// model's car after it (nothing without a `[road]`, or for the end of input).
    fn judge_car(&self, done: &Open) -> super::car::Judgement {
        let (Some(track), OpenKind::Command { command, .. }) = (&self.car, &done.kind) else {
            return super::car::Judgement::default();
        };
        let model = self
            .executor
            .plan()
            .ticks()
            .iter()
            .rev()
            .find(|tick| tick.task == done.task)
            .map(|tick| tick.model_after.motion());
        track.judge(
            command,
            &self.scenario.bindings().task(command),
            model,
            self.plant.controls().handbrake.on,
            done.car_from,
        )
    }

    fn write(&mut self, line: &Finished, sink: &mut dyn Sink) -> Result<(), RunFailure> {
        let with_car;
        let line = match (line, &self.car) {
            // A completed command's line has its car already.
            (Finished::Command(command), Some(car)) if command.car.is_none() => {
                with_car = Finished::Command(CommandLine {
                    car: car.at(),
                    ..command.clone()
                });
                &with_car
            }
            _ => line,
        };
        self.latencies.add(line);
        self.n_lines += 1;
        sink.line(line)?;
        Ok(())
    }

    /// The next command, if it is due: reacted to and pushed (or ignored, its line written).
    /// Whether one was.
    fn arrive(&mut self, now: f64, sink: &mut dyn Sink) -> Result<bool, RunFailure> {
        let commands = &self.scenario.commands;
        let due = commands
            .get(self.next)
            .is_some_and(|command| match command.at_s {
                Some(at_s) => now + ARRIVAL_EPSILON_S >= at_s,
                None => self
                    .previous_task
                    .is_none_or(|task| self.executor.task_finished(task)),
            });
        // One reaction a control period, as the paper's syntactic cycle: commands that arrive
        // together (several `at_s` at once, or after ignored ones) are reacted to in the
        // periods that follow, so that a period's work stays bounded whatever arrives.
        if !due {
            return Ok(false);
        }
        let command = &commands[self.next];
        self.next += 1;
        self.snapshot
            .borrow_mut()
            .refresh(self.plant.as_ref(), self.scenario.bindings());
        let reaction = self.generator.react(&command.name).map_err(|error| {
            RunError::new(RunErrorKind::Generator {
                command: Some(command.name.clone()),
                at_s: now,
                error,
            })
        })?;
        self.cycle_work.reactions += 1;
        self.cycle_work.components_dispatched += reaction.steps().len();
        let told = Reacted {
            number: self.next,
            command: &command.name,
            time_s: now,
            reaction: &reaction,
        };
        match reaction.reason() {
            None => {
                let task = self.push(Some(&command.name), &reaction);
                self.previous_task = Some(task);
                self.open.push(Open {
                    task,
                    arrived_s: now,
                    car_from: self.car.as_ref().and_then(|c| c.mark()),
                    dispatched: reaction.dispatched().to_vec(),
                    terminals: self.names(&reaction),
                    kind: OpenKind::Command {
                        command: command.name.clone(),
                        at_s: command.at_s,
                    },
                });
                sink.reacted(self, &told)?;
            }
            Some(reason) => {
                self.n_ignored += 1;
                self.previous_task = None;
                sink.reacted(self, &told)?;
                let line = Finished::Command(CommandLine {
                    command: command.name.clone(),
                    at_s: command.at_s.map(micro),
                    arrived_s: micro(now),
                    outcome: ignored_outcome(reason),
                    car: None,
                });
                self.write(&line, sink)?;
            }
        }
        Ok(true)
    }

    /// Whether the end of input comes now: as a command without `at_s` would.
    fn end_of_input_due(&self) -> bool {
        self.next == self.scenario.commands.len()
            && !self.finished_input
            && self
                .previous_task
                .is_none_or(|task| self.executor.task_finished(task))
    }

    /// The end of input: the generator finishes and what it emits is pushed as a task.
    fn end_input(&mut self, now: f64, sink: &mut dyn Sink) -> Result<(), RunFailure> {
        self.finished_input = true;
        self.snapshot
            .borrow_mut()
            .refresh(self.plant.as_ref(), self.scenario.bindings());
        let ending = self.generator.finish().map_err(|error| {
            RunError::new(RunErrorKind::Generator {
                command: None,
                at_s: now,
                error,
            })
        })?;
        self.cycle_work.reactions += 1;
        self.cycle_work.components_dispatched += ending.steps().len();
        let task = self.push(None, &ending);
        self.open.push(Open {
            task,
            arrived_s: now,
            car_from: self.car.as_ref().and_then(|c| c.mark()),
            dispatched: ending.dispatched().to_vec(),
            terminals: self.names(&ending),
            kind: OpenKind::End {
                complete: ending.complete(),
            },
        });
        sink.input_ended(self, &ending)?;
        Ok(())
    }

    /// Plans an accepted reaction and pushes it to the executor; its task.
    fn push(&mut self, command: Option<&str>, reaction: &SystemReaction) -> usize {
        let task = self.executor.plan().n_tasks();
        let system = self.scenario.system();
        self.executor
            .push(&PlannedTask::from_reaction(system, command, reaction));
        self.task_commands.push(command.map(str::to_string));
        self.cycle_work.terminals_emitted += reaction.emitted().len();
        task
    }

    fn names(&self, reaction: &SystemReaction) -> Vec<String> {
        let system = self.scenario.system();
        reaction
            .emitted()
            .iter()
            .map(|&t| system.name_of(t))
            .collect()
    }

    /// One control period of the executor on the plant, its work counted.
    fn step_executor(&mut self) -> Progress {
        let mut counted = counting(self.plant.as_mut());
        let step = self.executor.step(&mut counted);
        let (reads, commands) = (counted.layer.reads(), counted.layer.commands());
        self.cycle_work.add_step(self.executor.last_step_work());
        self.cycle_work.plant_reads += reads;
        self.cycle_work.plant_commands += commands;
        let n_units = self.executor.plan().units().len();
        self.cycle_work.units_scheduled += n_units - self.units_seen;
        self.units_seen = n_units;
        step
    }

    /// Tells the sink of the actions that finished since the last call.
    fn tell_finished_actions(&mut self, sink: &mut dyn Sink) -> Result<(), RunFailure> {
        while self.actions_told < self.executor.report().executed.len() {
            let done = &self.executor.report().executed[self.actions_told];
            self.actions_told += 1;
            sink.action(self, &ActionEvent::finished(done))?;
        }
        Ok(())
    }

    /// The end: what was running told with the fault if it is its action's, every command
    /// still open written unfinished (a fault on the line of its task, else on the first
    /// open one's), then the summary.
    fn conclude(&mut self, end: RunEnd, sink: &mut dyn Sink) -> Result<(), RunFailure> {
        // The period the run stopped in.
        self.max_work.max_each(&self.cycle_work);
        let report = self.executor.report();
        let fault = report.faults.first();
        let owner_task = fault.map(|fault| match fault.task() {
            Some(task) if self.open.iter().any(|o| o.task == task.index()) => Some(task.index()),
            _ => self.open.first().map(|o| o.task),
        });
        let fault_words: Vec<String> = report.faults.iter().map(ToString::to_string).collect();
        for running in self.executor.running() {
            let its_fault = fault
                .filter(|fault| fault.action().is_some_and(|a| a.index() == running.unit))
                .map(ToString::to_string);
            sink.action(self, &ActionEvent::stopped(&running, its_fault))?;
        }
        for left in std::mem::take(&mut self.open) {
            let with = if owner_task == Some(Some(left.task)) {
                fault_words.as_slice()
            } else {
                &[]
            };
            let line = finished(
                left,
                self.executor.plan(),
                self.executor.report(),
                false,
                with,
            );
            self.write(&line, sink)?;
        }
        let summary = self.summary(end);
        sink.end(self, &summary)?;
        self.outcome = Some(RunOutcome {
            summary,
            n_lines: self.n_lines,
        });
        Ok(())
    }

    /// The run in figures, at its end.
    fn summary(&mut self, end: RunEnd) -> Summary {
        let report = self.executor.report();
        let sim_s = self.plant.time_s();
        let wall_s = self.wall_s();
        self.cycles_us.sort_by(f64::total_cmp);
        let cycles_us = &self.cycles_us;
        let percentile = |p: f64| -> Option<f64> {
            let n = cycles_us.len();
            // To the nanosecond.
            (n > 0).then(|| {
                (cycles_us[((p * n as f64).ceil() as usize).clamp(1, n) - 1] * 1e3).round() / 1e3
            })
        };
        let turns = &report.turns;
        let wall_time = self.wall_time;
        Summary {
            scenario: self.scenario.path().display().to_string(),
            plant: self.scenario.plant.as_str(),
            policy: self.policy.as_str(),
            timing: timing_name(self.timing),
            seed: self.scenario.seed(),
            success: end == RunEnd::Finished && report.faults.is_empty() && self.car_miss.is_none(),
            end,
            sim_s: micro(sim_s),
            wall_s: wall_time.then_some(micro(wall_s)),
            // To a tenth: the figure varies from run to run by far more.
            real_time_factor: wall_time.then(|| {
                if wall_s > 0.0 {
                    (sim_s / wall_s * 10.0).round() / 10.0
                } else {
                    0.0
                }
            }),
            commands: self.scenario.commands.len(),
            arrived: self.next,
            ignored: self.n_ignored,
            completed: self.n_completed,
            faults: report.faults.len() + usize::from(self.car_miss.is_some()),
            regrabs: report.n_regrabs,
            comparisons: report.n_comparisons,
            actions: report.executed.len(),
            turns: turns.n_turns,
            group_turns: turns.n_group_turns,
            wheel_max_tracking_error_deg: micro(turns.max_tracking_error_deg),
            wheel_rms_error_deg: micro(turns.rms_tracking_error_deg),
            max_arc_progress_difference_deg: micro(turns.max_arc_progress_difference_deg),
            max_rim_slip_deg: micro(turns.max_rim_slip_deg),
            max_grip_force_n: micro(turns.max_grip_force_n),
            max_squeeze_force_n: turns.max_squeeze_force_n.map(micro),
            slips: report.n_regrabs
                + report
                    .faults
                    .iter()
                    .filter(|f| matches!(f.kind, FaultKind::Slip { .. }))
                    .count(),
            max_latency_first_motion_s: self.latencies.first_motion_s,
            max_latency_done_s: self.latencies.done_s,
            controller_cycle_max_work: self.max_work,
            controller_cycle_p99_us: wall_time.then(|| percentile(0.99)).flatten(),
            controller_cycle_max_us: wall_time.then(|| percentile(1.0)).flatten(),
            min_joint_margin_rad: self
                .margins
                .as_mut()
                .and_then(|m| m.figures().min_margin_rad)
                .map(micro),
            car: self.car.as_ref().and_then(|c| c.summary()),
        }
    }
}

/// An ignored command's outcome, with its reason's details.
fn ignored_outcome(reason: &SystemIgnore) -> CommandOutcome {
    CommandOutcome::Ignored {
        accepted: false,
        reason: reason.as_str(),
        detail: match reason {
            SystemIgnore::UnknownCommand => IgnoreDetail::None {},
            SystemIgnore::NotValidNow { valid } => IgnoreDetail::NotValidNow {
                valid: valid.clone(),
            },
            SystemIgnore::Refused { component, command } => IgnoreDetail::Refused {
                component: component.clone(),
                refused: command.clone(),
            },
        },
        dispatched: [],
        terminals: [],
    }
}

/// The line of an open command (or the end of input), from what its task's actions did;
/// `done`: whether they all finished.
fn finished(
    open: Open,
    plan: &Plan,
    report: &ExecReport,
    done: bool,
    faults: &[String],
) -> Finished {
    let units: Vec<_> = report
        .executed
        .iter()
        .filter(|e| e.task == open.task)
        .collect();
    let started_s = units.iter().map(|e| e.start_s).reduce(f64::min).map(micro);
    // A motion is an action of a limb: an event (a barrier) moves nothing.
    let first_motion_s = units
        .iter()
        .filter(|e| !plan.units()[e.unit].limbs.is_empty())
        .map(|e| e.start_s)
        .reduce(f64::min);
    let arrived_s = open.arrived_s;
    let end_s = done.then(|| {
        units
            .iter()
            .map(|e| e.end_s)
            .reduce(f64::max)
            .unwrap_or(arrived_s)
    });
    let execution = Execution {
        accepted: true,
        dispatched: open.dispatched,
        terminals: open.terminals,
        started_s,
        finished_s: end_s.map(micro),
        latency_first_motion_s: first_motion_s.map(|s| micro(s - arrived_s)),
        latency_done_s: end_s.map(|s| micro(s - arrived_s)),
        regrabs: units.iter().map(|e| e.n_regrabs).sum(),
        faults: faults.to_vec(),
    };
    match open.kind {
        OpenKind::Command { command, at_s } => Finished::Command(CommandLine {
            command,
            at_s: at_s.map(micro),
            arrived_s: micro(arrived_s),
            outcome: CommandOutcome::Accepted(execution),
            car: None,
        }),
        OpenKind::End { complete } => Finished::End(EndLine {
            end: true,
            complete,
            arrived_s: micro(arrived_s),
            execution,
        }),
    }
}
