//! A scenario run on the kinematic plant: the closed loop of issue 10 without physics.
//!
//! Every control period (the executor's, 10 ms): the commands that have arrived are reacted
//! by the [`SystemGenerator`] with the scenario's policy, planned
//! ([`PlannedTask::from_reaction`]) and pushed to the [`Executor`], which starts and steps
//! the execution modules and advances the plant. A command with `at_s` arrives then; one
//! without, at the first period after the previous command's task has finished (the next
//! period if the previous was ignored): one reaction a period, the paper's syntactic cycle.
//! The end of input comes the same way after the last command:
//! the generator finishes and what it emits runs as one more task. An ignored command is reported with its
//! reason, as `chauffeur generate` does, and the run goes on; a fault stops it; so does
//! reaching `stop_after_s` with work left (a timeout).
//!
//! Output: one JSON line per command when it completes (an ignored command at once), one for
//! the end of input, then a summary. Times are rounded to the microsecond, other figures to
//! 1e-6 of their unit, so the lines read well; the same scenario and seed give the same bytes
//! except the summary's wall-clock fields (`wall_s`, `real_time_factor`,
//! `controller_cycle_p99_us`, `controller_cycle_max_us`), which [`RunOptions::wall_time`]
//! leaves out.
//!
//! Each accepted command's line gives its latencies (arrival to its first motion's start and
//! to its last action's end), the summary the largest of each and the controller cycle's
//! largest work counts ([`CycleWork`], deterministic: counted, not timed). With a [`Trace`]
//! ([`run_with`]) the same lines, every action and the signals at 100 Hz go to files as well;
//! progress goes to a [`RunProgress`] (plain lines, or a bar on a terminal).
//!
//! Not here: the plants themselves ([`crate::physics_plant`], the interpreter's kinematic
//! plant), the sensor-aware policy's scoring ([`crate::policy`]; the run only refreshes the
//! snapshot it reads), the model's violations (the grammar's business, `chauffeur generate`
//! prints them), the trace's formats (`trace/`).

use crate::physics_plant::{PhysicsPlant, PhysicsPlantConfig};
use crate::policy::{ArmReach, GraspMargins, PlantSnapshot, SensorPolicy, SharedSnapshot};
use crate::progress::{PlainLines, RunProgress, RunStatus};
use crate::scenario::{timing_name, PlantKind, PolicyKind, Scenario};
use crate::trace::{ActionRecord, CheckRecord, ComparisonRecord, Trace, TracedPlant};
use crate::work::{CountingPlant, CycleWork};
use chauffeur_grammar::generator::{ChoicePolicy, Config, FirstPolicy, RandomPolicy};
use chauffeur_grammar::system::{SystemGenerator, SystemIgnore, SystemReaction};
use chauffeur_interpreter::exec::{
    ExecConfig, ExecReport, Executor, Fault, FaultKind, Plan, PlannedTask, Progress, Timing,
};
use chauffeur_interpreter::plant::{KinematicConfig, KinematicPlant, PlantEvent};
use chauffeur_interpreter::CockpitModel;
use chauffeur_physics::robot::load_kinematics;
use chauffeur_physics::world::WorldConfig;
use serde::Serialize;
use std::cell::RefCell;
use std::io::Write;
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

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunEnd {
    /// Every command arrived and every accepted one ran to its end with no fault.
    Finished,
    /// A fault stopped it.
    Fault,
    /// `stop_after_s` was reached with work left.
    Timeout,
}

/// What a run did, and how to say it.
#[derive(Clone, Debug, PartialEq)]
pub struct RunOutcome {
    /// The summary (also the last line written).
    pub summary: Summary,
    /// How many lines were written before the summary.
    pub n_lines: usize,
}

/// A value rounded to 1e-6 of its unit (a microsecond for a time), never `-0`: what every
/// figure the runs and traces write is rounded to.
pub(crate) fn micro(value: f64) -> f64 {
    let rounded = (value * 1e6).round() / 1e6;
    // An empty sum or a rounded tiny negative is -0.0, which would print as such.
    if rounded == 0.0 {
        0.0
    } else {
        rounded
    }
}

/// The line of one command, when it completes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CommandLine {
    /// The planner command.
    pub command: String,
    /// Its arrival time as the scenario gives it, s; absent: as soon as the previous was done.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at_s: Option<f64>,
    /// When it was reacted to, s.
    pub arrived_s: f64,
    /// Accepted or not, and what followed.
    #[serde(flatten)]
    pub outcome: CommandOutcome,
}

/// What became of a command.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum CommandOutcome {
    /// The system ignored it: nothing ran.
    Ignored {
        /// Always `false`.
        accepted: bool,
        /// Why (`unknown command`, `not valid now`, `refused by a component`).
        reason: &'static str,
        /// The reason's details.
        #[serde(flatten)]
        detail: IgnoreDetail,
        /// Always empty: nothing was dispatched.
        dispatched: [&'static str; 0],
        /// Always empty: nothing was emitted.
        terminals: [&'static str; 0],
    },
    /// The system accepted it: its terminals ran (or were running when the run stopped).
    Accepted(Execution),
}

/// The fields that go with some ignore reasons.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum IgnoreDetail {
    /// No detail.
    None {},
    /// Not valid now: the planner commands that are.
    NotValidNow {
        /// The commands valid now.
        valid: Vec<String>,
    },
    /// A component refused its part.
    Refused {
        /// The component.
        component: String,
        /// The component command it refused.
        refused: String,
    },
}

/// An accepted command's (or the end of input's) execution.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Execution {
    /// Always `true`.
    pub accepted: bool,
    /// The component commands it was dispatched as.
    pub dispatched: Vec<String>,
    /// The terminals it emitted, in order, qualified.
    pub terminals: Vec<String>,
    /// When its first action started, s; absent if none did.
    pub started_s: Option<f64>,
    /// When its last action finished, s; absent if the run stopped before.
    pub finished_s: Option<f64>,
    /// From its arrival to the start of its first motion (an action of a limb), s; absent if
    /// none started.
    pub latency_first_motion_s: Option<f64>,
    /// From its arrival to the end of its last action, s; absent if the run stopped before.
    pub latency_done_s: Option<f64>,
    /// Regrabs its actions made to correct slips.
    pub regrabs: usize,
    /// The faults in its actions (a fault stops the run), in words.
    pub faults: Vec<String>,
}

/// The line of the end of input: what the generator's finish emitted and ran.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EndLine {
    /// Always `true`.
    pub end: bool,
    /// Whether the commands formed a whole sentence of every grammar.
    pub complete: bool,
    /// When it happened, s.
    pub arrived_s: f64,
    /// What it ran.
    #[serde(flatten)]
    pub execution: Execution,
}

/// The last line: the run in figures. Figures the kinematic plant cannot give (squeeze
/// forces, an RMS tracking error) are not in it; the joint margin is REEM-C's arm IK's at the
/// points where the plant's hands took hold.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// The scenario file, as given.
    pub scenario: String,
    /// `kinematic`.
    pub plant: &'static str,
    /// `first`, `random` or `sensor`.
    pub policy: &'static str,
    /// `async` or `ticks`.
    pub timing: &'static str,
    /// The seed.
    pub seed: u64,
    /// Every accepted command ran with no fault and the run ended before `stop_after_s`.
    pub success: bool,
    /// How it ended.
    pub end: RunEnd,
    /// Simulated time, s.
    pub sim_s: f64,
    /// Wall-clock time of the run, s (not with `--no-wall-time`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall_s: Option<f64>,
    /// Simulated over wall-clock time (not with `--no-wall-time`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub real_time_factor: Option<f64>,
    /// Commands in the scenario.
    pub commands: usize,
    /// Commands that arrived before the run ended.
    pub arrived: usize,
    /// Commands ignored.
    pub ignored: usize,
    /// Accepted commands whose actions all finished.
    pub completed: usize,
    /// Faults (the first stops the run).
    pub faults: usize,
    /// Regrabs made to correct slips.
    pub regrabs: usize,
    /// Model-against-plant comparisons made (every tick, or every action in async).
    pub comparisons: usize,
    /// Actions run.
    pub actions: usize,
    /// Wheel turns run, and synchronized (two-hand) ones among them.
    pub turns: usize,
    /// Synchronized turns.
    pub group_turns: usize,
    /// The largest difference between a turn's reference and the sensed wheel, degrees.
    pub wheel_max_tracking_error_deg: f64,
    /// The root mean square of that difference over every control period of every turn,
    /// degrees.
    pub wheel_rms_error_deg: f64,
    /// The largest difference between two hands' arc progress in a group, degrees.
    pub max_arc_progress_difference_deg: f64,
    /// The largest slip of a hand along the rim, degrees.
    pub max_rim_slip_deg: f64,
    /// The largest force a grip carried in a turn, N (the kinematic plant's virtual spring).
    pub max_grip_force_n: f64,
    /// The largest squeeze between two hands on the rim in a turn, N; `null` on the kinematic
    /// plant, which has no forces.
    pub max_squeeze_force_n: Option<f64>,
    /// Grasps that slipped (each corrected by a regrab, or a fault).
    pub slips: usize,
    /// The largest latency from a command's arrival to its first motion, s (absent: none).
    pub max_latency_first_motion_s: Option<f64>,
    /// The largest latency from a command's arrival to its last action's end, s.
    pub max_latency_done_s: Option<f64>,
    /// The controller cycle's largest work: each count's largest over the control periods.
    pub controller_cycle_max_work: CycleWork,
    /// The 99th percentile of one control period's work (reactions, scheduling, the
    /// executor's step, the kinematic plant's advance included), wall-clock µs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub controller_cycle_p99_us: Option<f64>,
    /// The longest control period's work, wall-clock µs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub controller_cycle_max_us: Option<f64>,
    /// The smallest joint-limit margin of REEM-C's arm IK at the points where the hands took
    /// hold, rad ([`crate::policy::GraspMargins`]); `null` if no hand took hold or the
    /// cockpit names no robot.
    pub min_joint_margin_rad: Option<f64>,
}

/// An accepted command whose line is not written yet.
struct Open {
    line: Line,
    task: usize,
}

enum Line {
    Command {
        command: String,
        at_s: Option<f64>,
        arrived_s: f64,
        dispatched: Vec<String>,
        terminals: Vec<String>,
    },
    End {
        complete: bool,
        arrived_s: f64,
        dispatched: Vec<String>,
        terminals: Vec<String>,
    },
}

/// A scenario's run could not start: the generator or the executor refused its settings.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunError(pub String);

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for RunError {}

/// How a run failed to finish writing.
#[derive(Debug)]
pub enum RunFailure {
    /// It could not start.
    Start(RunError),
    /// Its output could not be written.
    Output(std::io::Error),
}

impl From<std::io::Error> for RunFailure {
    fn from(error: std::io::Error) -> RunFailure {
        RunFailure::Output(error)
    }
}

fn write_line(out: &mut dyn Write, record: &impl Serialize) -> std::io::Result<()> {
    let text = serde_json::to_string(record).map_err(std::io::Error::other)?;
    out.write_all(text.as_bytes())?;
    out.write_all(b"\n")?;
    out.flush()
}

/// A per-command line, to the output and the trace's `commands.jsonl`.
fn write_command_line(
    out: &mut dyn Write,
    trace: &mut Option<&mut Trace>,
    record: &impl Serialize,
) -> std::io::Result<()> {
    let text = serde_json::to_string(record).map_err(std::io::Error::other)?;
    out.write_all(text.as_bytes())?;
    out.write_all(b"\n")?;
    out.flush()?;
    match trace {
        Some(trace) => trace.command_line(&text),
        None => Ok(()),
    }
}

/// The largest latencies of the accepted commands' lines written so far.
#[derive(Default)]
struct Latencies {
    first_motion_s: Option<f64>,
    done_s: Option<f64>,
}

impl Latencies {
    fn add(&mut self, line: &Finished) {
        if let Finished::Command(CommandLine {
            outcome: CommandOutcome::Accepted(execution),
            ..
        }) = line
        {
            let larger = |a: Option<f64>, b: Option<f64>| match (a, b) {
                (Some(a), Some(b)) => Some(a.max(b)),
                (a, b) => a.or(b),
            };
            self.first_motion_s = larger(self.first_motion_s, execution.latency_first_motion_s);
            self.done_s = larger(self.done_s, execution.latency_done_s);
        }
    }
}

/// The actions that finished since the last call, to the trace's `actions.jsonl`.
fn trace_finished_actions(
    trace: &mut Option<&mut Trace>,
    written: &mut usize,
    executor: &Executor<'_>,
    scenario: &Scenario,
    task_commands: &[Option<String>],
) -> std::io::Result<()> {
    let Some(trace) = trace else {
        return Ok(());
    };
    let executed = &executor.report().executed;
    while *written < executed.len() {
        let done = &executed[*written];
        *written += 1;
        let comparison = done.compared.then(|| ComparisonRecord {
            ok: done.checks.iter().all(|c| c.agrees),
            checks: done
                .checks
                .iter()
                .map(|c| CheckRecord::new(&c.values, c.agrees))
                .collect(),
        });
        trace.action(&action_record(
            executor,
            scenario,
            task_commands,
            done.unit,
            ActionTimes {
                start_s: done.start_s,
                end_s: Some(done.end_s),
                planned_s: done.planned_s,
                regrabs: done.n_regrabs,
            },
            comparison,
            None,
        ))?;
    }
    Ok(())
}

/// When an action ran, as its record gives it.
struct ActionTimes {
    start_s: f64,
    end_s: Option<f64>,
    planned_s: f64,
    regrabs: usize,
}

fn action_record(
    executor: &Executor<'_>,
    scenario: &Scenario,
    task_commands: &[Option<String>],
    unit: usize,
    times: ActionTimes,
    comparison: Option<ComparisonRecord>,
    fault: Option<String>,
) -> ActionRecord {
    let plan = executor.plan();
    let planned = &plan.units()[unit];
    let task = plan.task_of(unit);
    ActionRecord {
        unit,
        task,
        command: task_commands.get(task).cloned().flatten(),
        terminals: planned
            .terminals
            .iter()
            .map(|&t| scenario.system.name_of(t))
            .collect(),
        limbs: planned.limbs.iter().map(|l| l.as_str()).collect(),
        control: planned.control.as_str(),
        barrier: planned.barrier,
        start_s: micro(times.start_s),
        end_s: times.end_s.map(micro),
        planned_s: micro(times.planned_s),
        regrabs: times.regrabs,
        comparison,
        fault,
    }
}

/// The signals row at the plant's time: the plant's columns, then the executor's
/// (`squeeze_force_n`).
fn trace_signals(
    trace: &mut Trace,
    plant: &dyn TracedPlant,
    executor: &Executor<'_>,
    row: &mut Vec<f64>,
) -> std::io::Result<()> {
    row.clear();
    plant.signal_row(row);
    let now = plant.time_s();
    let turns: Vec<_> = executor
        .running()
        .filter_map(|running| running.module.turn().map(|turn| (turn, running.start_s)))
        .collect();
    // The wheel-angle reference of the turn running, if any (one turn at a time: the wheel's
    // hands are one group).
    let reference = turns
        .first()
        .map(|(turn, start_s)| turn.reference_rad(now - start_s).to_degrees());
    row.push(reference.unwrap_or(f64::NAN));
    // The squeeze between the hands while a group turns (the plant's; none on a plant without
    // forces).
    let grouped = turns.iter().any(|(turn, _)| turn.hands().len() > 1);
    let squeeze = grouped.then(|| plant.squeeze_force_n()).flatten();
    row.push(squeeze.unwrap_or(f64::NAN));
    trace.signal_row(now, row)?;
    trace.plant_pose(plant)
}

/// The columns [`trace_signals`] adds after the plant's.
const EXECUTOR_SIGNAL_COLUMNS: [&str; 2] = ["wheel_reference_deg", "squeeze_force_n"];

/// How far past an arrival time a period's start may be and still count as on it (the plant's
/// time is a sum of periods, so `0.1` may be `0.09999999999999999`).
const ARRIVAL_EPSILON_S: f64 = 1e-9;

/// The plant a scenario runs on, at its start.
fn make_plant(scenario: &Scenario) -> Result<Box<dyn TracedPlant>, RunFailure> {
    match scenario.plant {
        PlantKind::Kinematic => Ok(Box::new(KinematicPlant::new(KinematicConfig {
            geometry: scenario.geometry.clone(),
            ..KinematicConfig::default()
        }))),
        PlantKind::Physics => {
            let start = |message: String| RunFailure::Start(RunError(message));
            let urdf = scenario.cockpit.robot_urdf.as_ref().ok_or_else(|| {
                start(format!(
                    "{} names no robot, and the physics plant needs one; consider adding `robot = \"../robot/reemc.urdf\"`",
                    scenario.cockpit_path.display()
                ))
            })?;
            // Relative to the cockpit file, as `load_cockpit` resolves it.
            let urdf = match scenario.cockpit_path.parent() {
                Some(folder) if urdf.is_relative() => folder.join(urdf),
                _ => urdf.clone(),
            };
            let (robot, kinematics) = load_kinematics(&urdf).map_err(|e| start(e.to_string()))?;
            let config = PhysicsPlantConfig {
                world: WorldConfig {
                    disturbance: scenario
                        .disturbance
                        .as_ref()
                        .map(|named| named.disturbance.clone()),
                    ..WorldConfig::closed_loop()
                },
                ..PhysicsPlantConfig::default()
            };
            let plant = PhysicsPlant::new(
                &scenario.cockpit,
                &robot,
                &kinematics,
                scenario.geometry.clone(),
                &config,
            )
            .map_err(start)?;
            Ok(Box::new(plant))
        }
    }
}

/// Runs `scenario` on its plant, writing the JSON lines to `out` and progress lines (plain
/// text) to `progress`.
pub fn run(
    scenario: &Scenario,
    options: &RunOptions,
    out: &mut dyn Write,
    progress: &mut dyn FnMut(&str),
) -> Result<RunOutcome, RunFailure> {
    run_with(scenario, options, out, &mut PlainLines(progress), None)
}

/// Runs `scenario` on its plant, writing the JSON lines to `out`, progress to `progress` and,
/// with a `trace`, its files as the run goes.
pub fn run_with(
    scenario: &Scenario,
    options: &RunOptions,
    out: &mut dyn Write,
    progress: &mut dyn RunProgress,
    mut trace: Option<&mut Trace>,
) -> Result<RunOutcome, RunFailure> {
    let timing = options.timing.unwrap_or(scenario.timing);
    let policy_kind = options.policy.unwrap_or(scenario.policy);
    let wall_start = Instant::now();
    let system = &scenario.system;
    let bindings = &scenario.bindings;
    let mut plant = make_plant(scenario)?;
    let config = ExecConfig {
        timing,
        max_duration_s: scenario.stop_after_s,
        ..ExecConfig::default()
    };
    let dt = config.control_period_s;
    let mut executor = Executor::new(
        bindings,
        Plan::starting_from(CockpitModel::default()),
        config,
        &CountingPlant::new(plant.as_mut()),
    )
    .map_err(|e| RunFailure::Start(RunError(format!("the executor refuses its settings: {e}"))))?;
    // The arms' IK, for the sensor policy (which needs it) and the grasps' margins (absent
    // without it); what the policy reads of the plant, refreshed before every reaction.
    let reach = ArmReach::new(
        &scenario.cockpit,
        &scenario.cockpit_path,
        &scenario.geometry,
    );
    let mut margins = reach.as_ref().ok().cloned().map(GraspMargins::new);
    let snapshot: SharedSnapshot =
        Rc::new(RefCell::new(PlantSnapshot::of(plant.as_ref(), bindings)));
    let policy: Box<dyn ChoicePolicy + '_> = match policy_kind {
        PolicyKind::First => Box::new(FirstPolicy),
        PolicyKind::Random => Box::new(RandomPolicy::new(scenario.seed)),
        PolicyKind::Sensor => Box::new(SensorPolicy::new(
            system,
            bindings,
            reach.map_err(|e| {
                RunFailure::Start(RunError(format!(
                    "the sensor policy needs the robot's arms: {e}"
                )))
            })?,
            snapshot.clone(),
        )),
    };
    let mut generator = SystemGenerator::new(system, Config::default(), policy)
        .map_err(|e| RunFailure::Start(RunError(e.to_string())))?;
    let names = |reaction: &SystemReaction| -> Vec<String> {
        reaction
            .emitted()
            .iter()
            .map(|&t| system.name_of(t))
            .collect()
    };
    let commands = &scenario.commands;
    let mut next = 0;
    // The task of the last command that arrived, if it was accepted.
    let mut previous_task: Option<usize> = None;
    let mut finished_input = false;
    let mut open: Vec<Open> = Vec::new();
    let mut n_lines = 0;
    let mut ignored = 0;
    let mut completed = 0;
    let mut harness_faults: Vec<Fault> = Vec::new();
    let mut cycles_us: Vec<f64> = Vec::new();
    let mut latencies = Latencies::default();
    // The planner command of each task, for the trace's actions.
    let mut task_commands: Vec<Option<String>> = Vec::new();
    let mut actions_traced = 0;
    let mut signals = Vec::new();
    let mut signals_at_s: Option<f64> = None;
    if let Some(trace) = trace.as_deref_mut() {
        let mut columns = plant.signal_columns();
        columns.extend(EXECUTOR_SIGNAL_COLUMNS.map(String::from));
        trace.signal_header(&columns)?;
    }
    let mut cycle_work = CycleWork::default();
    let mut max_work = CycleWork::default();
    let mut units_seen = 0;
    let end = loop {
        let cycle = Instant::now();
        let now = plant.time_s();
        if let Some(trace) = trace.as_deref_mut() {
            if signals_at_s != Some(now) {
                signals_at_s = Some(now);
                trace_signals(trace, plant.as_ref(), &executor, &mut signals)?;
            }
        }
        progress.period(&RunStatus {
            sim_s: now,
            stop_after_s: scenario.stop_after_s,
            wall_s: wall_start.elapsed().as_secs_f64(),
            command: commands[..next].last().map(|c| c.name.as_str()),
        });
        // Completions first: a command waiting on its predecessor arrives in this period.
        let report = executor.report();
        let mut k = 0;
        while k < open.len() {
            // The end of input's line comes last, after every command's.
            let last_to_write = match open[k].line {
                Line::End { .. } => open.len() == 1,
                Line::Command { .. } => true,
            };
            if last_to_write && executor.task_finished(open[k].task) {
                let done = open.remove(k);
                if matches!(done.line, Line::Command { .. }) {
                    completed += 1;
                }
                let line = finished(done, executor.plan(), report, true, &[]);
                latencies.add(&line);
                write_command_line(out, &mut trace, &line)?;
                n_lines += 1;
            } else {
                k += 1;
            }
        }
        // Arrivals.
        let due = commands
            .get(next)
            .is_some_and(|command| match command.at_s {
                Some(at_s) => now + ARRIVAL_EPSILON_S >= at_s,
                None => previous_task.is_none_or(|task| executor.task_finished(task)),
            });
        // One reaction a control period, as the paper's syntactic cycle: commands that arrive
        // together (several `at_s` at once, or after ignored ones) are reacted to in the
        // periods that follow, so that a period's work stays bounded whatever arrives.
        let reacted = due;
        if due {
            let command = &commands[next];
            next += 1;
            snapshot.borrow_mut().refresh(plant.as_ref(), bindings);
            let reaction = match generator.react(&command.name) {
                Ok(reaction) => reaction,
                Err(e) => {
                    return Err(RunFailure::Start(RunError(format!(
                        "on command `{}` at {:.3} s: {e}",
                        command.name, now
                    ))))
                }
            };
            match reaction.reason() {
                None => {
                    let task = executor.plan().n_tasks();
                    executor.push(&PlannedTask::from_reaction(
                        system,
                        Some(&command.name),
                        &reaction,
                    ));
                    task_commands.push(Some(command.name.clone()));
                    cycle_work.reactions += 1;
                    cycle_work.components_dispatched += reaction.steps().len();
                    cycle_work.terminals_emitted += reaction.emitted().len();
                    progress.line(&format!(
                        "chauffeur run: {now:9.3} s  command {}/{} {} accepted",
                        next,
                        commands.len(),
                        command.name
                    ));
                    previous_task = Some(task);
                    open.push(Open {
                        task,
                        line: Line::Command {
                            command: command.name.clone(),
                            at_s: command.at_s,
                            arrived_s: now,
                            dispatched: reaction.dispatched().to_vec(),
                            terminals: names(&reaction),
                        },
                    });
                }
                Some(reason) => {
                    ignored += 1;
                    previous_task = None;
                    cycle_work.reactions += 1;
                    cycle_work.components_dispatched += reaction.steps().len();
                    progress.line(&format!(
                        "chauffeur run: {now:9.3} s  command {}/{} {} ignored: {}",
                        next,
                        commands.len(),
                        command.name,
                        reason.as_str()
                    ));
                    write_command_line(
                        out,
                        &mut trace,
                        &CommandLine {
                            command: command.name.clone(),
                            at_s: command.at_s.map(micro),
                            arrived_s: micro(now),
                            outcome: CommandOutcome::Ignored {
                                accepted: false,
                                reason: reason.as_str(),
                                detail: match reason {
                                    SystemIgnore::UnknownCommand => IgnoreDetail::None {},
                                    SystemIgnore::NotValidNow { valid } => {
                                        IgnoreDetail::NotValidNow {
                                            valid: valid.clone(),
                                        }
                                    }
                                    SystemIgnore::Refused { component, command } => {
                                        IgnoreDetail::Refused {
                                            component: component.clone(),
                                            refused: command.clone(),
                                        }
                                    }
                                },
                                dispatched: [],
                                terminals: [],
                            },
                        },
                    )?;
                    n_lines += 1;
                }
            }
        }
        // The end of input comes as a command without `at_s` would.
        if next == commands.len()
            && !reacted
            && !finished_input
            && previous_task.is_none_or(|task| executor.task_finished(task))
        {
            finished_input = true;
            snapshot.borrow_mut().refresh(plant.as_ref(), bindings);
            let ending = generator.finish().map_err(|e| {
                RunFailure::Start(RunError(format!("at end of input at {now:.3} s: {e}")))
            })?;
            let task = executor.plan().n_tasks();
            executor.push(&PlannedTask::from_reaction(system, None, &ending));
            task_commands.push(None);
            cycle_work.reactions += 1;
            cycle_work.components_dispatched += ending.steps().len();
            cycle_work.terminals_emitted += ending.emitted().len();
            open.push(Open {
                task,
                line: Line::End {
                    complete: ending.complete(),
                    arrived_s: now,
                    dispatched: ending.dispatched().to_vec(),
                    terminals: names(&ending),
                },
            });
            // Its task may have no unit: it is then finished at once.
            continue;
        }
        if finished_input && open.is_empty() {
            break RunEnd::Finished;
        }
        if now + ARRIVAL_EPSILON_S >= scenario.stop_after_s {
            break RunEnd::Timeout;
        }
        let (step, reads, plant_commands) = {
            let mut counted = CountingPlant::new(plant.as_mut());
            let step = executor.step(&mut counted);
            (step, counted.reads(), counted.commands())
        };
        cycle_work.add_step(executor.last_step_work());
        cycle_work.plant_reads += reads;
        cycle_work.plant_commands += plant_commands;
        let n_units = executor.plan().units().len();
        cycle_work.units_scheduled += n_units - units_seen;
        units_seen = n_units;
        trace_finished_actions(
            &mut trace,
            &mut actions_traced,
            &executor,
            scenario,
            &task_commands,
        )?;
        if let Some(margins) = &mut margins {
            margins.observe(plant.as_ref());
        }
        match step {
            Progress::Busy => {}
            Progress::Stopped => break RunEnd::Fault,
            // Everything has arrived and finished: what is left is writing it (and the end of
            // input, unless a command was reacted to this period: then it waits for the next).
            Progress::Idle if next == commands.len() && (finished_input || !reacted) => continue,
            Progress::Idle => {
                // Waiting for a command to arrive: time goes on, the limbs hold still.
                let events = plant.advance(dt);
                if let Some(kind) = events.into_iter().find_map(|event| match event {
                    PlantEvent::Capture { .. } => None,
                    PlantEvent::Slip {
                        limb,
                        control,
                        distance_m,
                    } => Some(FaultKind::Slip {
                        limb,
                        control,
                        distance_m,
                    }),
                    PlantEvent::Instability { what } => Some(FaultKind::Instability { what }),
                }) {
                    harness_faults.push(Fault {
                        time_s: plant.time_s(),
                        action: "-".into(),
                        kind,
                    });
                    break RunEnd::Fault;
                }
            }
        }
        cycles_us.push(cycle.elapsed().as_secs_f64() * 1e6);
        max_work.max_each(&cycle_work);
        cycle_work = CycleWork::default();
    };
    // The period the run stopped in.
    max_work.max_each(&cycle_work);
    let report = executor.report();
    let faults: Vec<Fault> = report
        .faults
        .iter()
        .chain(&harness_faults)
        .cloned()
        .collect();
    // Every command still open is written unfinished; a fault goes on the line of the command
    // whose action it is in, else on the first open one.
    let fault_owner = faults.first().map(|fault| {
        let plan = executor.plan();
        let in_action = (0..plan.units().len()).find(|&u| {
            let name: Vec<String> = plan.units()[u]
                .terminals
                .iter()
                .map(|&t| bindings.get(t).terminal.clone())
                .collect();
            name.join("+") == fault.action && !report.executed.iter().any(|e| e.unit == u)
        });
        in_action.map(|u| plan.task_of(u))
    });
    let owner_task = match fault_owner {
        Some(Some(task)) if open.iter().any(|o| o.task == task) => Some(task),
        Some(_) => open.first().map(|o| o.task),
        None => None,
    };
    let fault_words: Vec<String> = faults.iter().map(Fault::to_string).collect();
    if let Some(trace) = trace.as_deref_mut() {
        // What was running when the run stopped, with the fault if it is its action's.
        for running in executor.running() {
            let unit = running.unit;
            let fault = faults
                .first()
                .filter(|fault| {
                    let plan = executor.plan();
                    let name: Vec<&str> = plan.units()[unit]
                        .terminals
                        .iter()
                        .map(|&t| bindings.get(t).terminal.as_str())
                        .collect();
                    name.join("+") == fault.action
                })
                .map(Fault::to_string);
            trace.action(&action_record(
                &executor,
                scenario,
                &task_commands,
                unit,
                ActionTimes {
                    start_s: running.start_s,
                    end_s: None,
                    planned_s: running.module.planned_s(),
                    regrabs: running.module.n_corrections(),
                },
                None,
                fault,
            ))?;
        }
    }
    for left in open {
        let with = if Some(left.task) == owner_task {
            fault_words.as_slice()
        } else {
            &[]
        };
        let line = finished(left, executor.plan(), report, false, with);
        latencies.add(&line);
        write_command_line(out, &mut trace, &line)?;
        n_lines += 1;
    }
    let sim_s = plant.time_s();
    let wall_s = wall_start.elapsed().as_secs_f64();
    cycles_us.sort_by(f64::total_cmp);
    let percentile = |p: f64| -> Option<f64> {
        let n = cycles_us.len();
        // To the nanosecond.
        (n > 0).then(|| {
            (cycles_us[((p * n as f64).ceil() as usize).clamp(1, n) - 1] * 1e3).round() / 1e3
        })
    };
    let turns = &report.turns;
    let summary = Summary {
        scenario: scenario.path.display().to_string(),
        plant: scenario.plant.as_str(),
        policy: policy_kind.as_str(),
        timing: timing_name(timing),
        seed: scenario.seed,
        success: end == RunEnd::Finished && faults.is_empty(),
        end,
        sim_s: micro(sim_s),
        wall_s: options.wall_time.then_some(micro(wall_s)),
        // To a tenth: the figure varies from run to run by far more.
        real_time_factor: options.wall_time.then(|| {
            if wall_s > 0.0 {
                (sim_s / wall_s * 10.0).round() / 10.0
            } else {
                0.0
            }
        }),
        commands: commands.len(),
        arrived: next,
        ignored,
        completed,
        faults: faults.len(),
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
            + faults
                .iter()
                .filter(|f| matches!(f.kind, FaultKind::Slip { .. }))
                .count(),
        max_latency_first_motion_s: latencies.first_motion_s,
        max_latency_done_s: latencies.done_s,
        controller_cycle_max_work: max_work,
        controller_cycle_p99_us: options.wall_time.then(|| percentile(0.99)).flatten(),
        controller_cycle_max_us: options.wall_time.then(|| percentile(1.0)).flatten(),
        min_joint_margin_rad: margins
            .as_mut()
            .and_then(|m| m.figures().min_margin_rad)
            .map(micro),
    };
    progress.end();
    progress.line(&format!(
        "chauffeur run: {:9.3} s  {}{}",
        sim_s,
        match end {
            RunEnd::Finished => "finished",
            RunEnd::Fault => "stopped by a fault",
            RunEnd::Timeout => "timed out",
        },
        if options.wall_time {
            format!(
                " in {wall_s:.3} s of wall time ({:.0}x real time)",
                summary.real_time_factor.unwrap_or(0.0)
            )
        } else {
            String::new()
        }
    ));
    write_line(out, &summary)?;
    Ok(RunOutcome { summary, n_lines })
}

/// A command's line or the end's.
#[derive(Serialize)]
#[serde(untagged)]
enum Finished {
    Command(CommandLine),
    End(EndLine),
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
    let execution = |dispatched: Vec<String>, terminals: Vec<String>, arrived_s: f64| {
        let end_s = done.then(|| {
            units
                .iter()
                .map(|e| e.end_s)
                .reduce(f64::max)
                .unwrap_or(arrived_s)
        });
        Execution {
            accepted: true,
            dispatched,
            terminals,
            started_s,
            finished_s: end_s.map(micro),
            latency_first_motion_s: first_motion_s.map(|s| micro(s - arrived_s)),
            latency_done_s: end_s.map(|s| micro(s - arrived_s)),
            regrabs: units.iter().map(|e| e.n_regrabs).sum(),
            faults: faults.to_vec(),
        }
    };
    match open.line {
        Line::Command {
            command,
            at_s,
            arrived_s,
            dispatched,
            terminals,
        } => Finished::Command(CommandLine {
            command,
            at_s: at_s.map(micro),
            arrived_s: micro(arrived_s),
            outcome: CommandOutcome::Accepted(execution(dispatched, terminals, arrived_s)),
        }),
        Line::End {
            complete,
            arrived_s,
            dispatched,
            terminals,
        } => Finished::End(EndLine {
            end: true,
            complete,
            arrived_s: micro(arrived_s),
            execution: execution(dispatched, terminals, arrived_s),
        }),
    }
}
