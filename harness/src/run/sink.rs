//! Where a run's events go: the [`Sink`] trait, in the manner of ripgrep's searcher sinks,
//! and the sinks the harness has — the JSON lines ([`JsonLines`]), the trace's files
//! ([`TraceSink`]), progress on standard error ([`ProgressSink`]) — and [`Tee`], which hands
//! every event to several.
//!
//! A sink is told each event while it happens, with the [`Run`] to read (the plant at the
//! period's start, the executor's plan and running actions); it cannot change the run. A sink
//! that fails (its output cannot be written) stops the run with
//! [`RunFailure::Output`](super::RunFailure::Output).

use super::cosim::Run;
use super::record::{micro, Finished, Summary};
use crate::progress::{RunProgress, RunStatus};
use crate::trace::{ActionRecord, CheckRecord, ComparisonRecord, Trace};
use chauffeur_grammar::system::{SystemIgnore, SystemReaction};
use chauffeur_interpreter::exec::executor::RunningUnit;
use chauffeur_interpreter::exec::ExecutedUnit;
use serde::Serialize;
use std::io::{self, Write};

/// What a run tells as it goes. Every method has a default that ignores the event, so a sink
/// implements only what it writes.
pub trait Sink {
    /// Before the first period: the plant is built, nothing has run.
    fn begin(&mut self, _run: &Run<'_>) -> io::Result<()> {
        Ok(())
    }

    /// A control period starts at the plant's time (before its arrivals and reactions).
    fn period(&mut self, _run: &Run<'_>) -> io::Result<()> {
        Ok(())
    }

    /// A planner command was reacted to (an accepted one's task is in the executor's plan).
    fn reacted(&mut self, _run: &Run<'_>, _reacted: &Reacted<'_>) -> io::Result<()> {
        Ok(())
    }

    /// The input ended: the generator finished, and what it emitted is the plan's last task.
    fn input_ended(&mut self, _run: &Run<'_>, _ending: &SystemReaction) -> io::Result<()> {
        Ok(())
    }

    /// A command's line (or the end of input's) is complete: an ignored command at once, an
    /// accepted one when its actions have finished or the run stopped.
    fn line(&mut self, _line: &Finished) -> io::Result<()> {
        Ok(())
    }

    /// An action finished, or was running when the run stopped.
    fn action(&mut self, _run: &Run<'_>, _action: &ActionEvent<'_>) -> io::Result<()> {
        Ok(())
    }

    /// The run is over: its summary (after every line).
    fn end(&mut self, _run: &Run<'_>, _summary: &Summary) -> io::Result<()> {
        Ok(())
    }
}

/// A planner command the system reacted to.
#[derive(Clone, Copy, Debug)]
pub struct Reacted<'a> {
    /// Its place in the scenario's commands, from 1.
    pub number: usize,
    /// The command.
    pub command: &'a str,
    /// When, simulated s.
    pub time_s: f64,
    /// What the system did (its `reason()` says why, if it ignored the command).
    pub reaction: &'a SystemReaction,
}

impl Reacted<'_> {
    /// `None`: accepted; else why it was ignored.
    pub fn ignored(&self) -> Option<&SystemIgnore> {
        self.reaction.reason()
    }
}

/// An action the run tells of: finished (with its comparison), or running when the run
/// stopped (with the fault, if the fault is in it).
#[derive(Clone, Debug)]
pub struct ActionEvent<'a> {
    /// The plan's unit.
    pub unit: usize,
    /// When it started, s.
    pub start_s: f64,
    /// When it finished, s; `None` when the run stopped while it ran.
    pub end_s: Option<f64>,
    /// Its planned duration, s.
    pub planned_s: f64,
    /// Regrabs it made to correct slips.
    pub regrabs: usize,
    /// What the executor recorded of it, once finished (its comparison).
    pub executed: Option<&'a ExecutedUnit>,
    /// The fault that stopped the run in it, in words.
    pub fault: Option<String>,
}

impl<'a> ActionEvent<'a> {
    pub(crate) fn finished(done: &'a ExecutedUnit) -> ActionEvent<'a> {
        ActionEvent {
            unit: done.unit,
            start_s: done.start_s,
            end_s: Some(done.end_s),
            planned_s: done.planned_s,
            regrabs: done.n_regrabs,
            executed: Some(done),
            fault: None,
        }
    }

    pub(crate) fn stopped(running: &RunningUnit<'_>, fault: Option<String>) -> ActionEvent<'a> {
        ActionEvent {
            unit: running.unit,
            start_s: running.start_s,
            end_s: None,
            planned_s: running.module.planned_s(),
            regrabs: running.module.n_corrections(),
            executed: None,
            fault,
        }
    }

    /// As `actions.jsonl` has it.
    pub fn record(&self, run: &Run<'_>) -> ActionRecord {
        let plan = run.executor().plan();
        let planned = &plan.units()[self.unit];
        let task = plan.task_of(self.unit);
        let system = run.scenario().system();
        let comparison = self
            .executed
            .filter(|done| done.compared)
            .map(|done| ComparisonRecord {
                ok: done.checks.iter().all(|c| c.agrees),
                checks: done
                    .checks
                    .iter()
                    .map(|c| CheckRecord::new(&c.values, c.agrees))
                    .collect(),
            });
        ActionRecord {
            unit: self.unit,
            task,
            command: run.task_command(task).map(str::to_string),
            terminals: planned
                .terminals
                .iter()
                .map(|&t| system.name_of(t))
                .collect(),
            limbs: planned.limbs.iter().map(|l| l.as_str()).collect(),
            control: planned.control.as_str(),
            barrier: planned.barrier,
            start_s: micro(self.start_s),
            end_s: self.end_s.map(micro),
            planned_s: micro(self.planned_s),
            regrabs: self.regrabs,
            comparison,
            fault: self.fault.clone(),
        }
    }
}

/// Every event to each sink in turn, in order.
pub struct Tee<'a>(pub Vec<&'a mut dyn Sink>);

impl Sink for Tee<'_> {
    fn begin(&mut self, run: &Run<'_>) -> io::Result<()> {
        self.0.iter_mut().try_for_each(|sink| sink.begin(run))
    }

    fn period(&mut self, run: &Run<'_>) -> io::Result<()> {
        self.0.iter_mut().try_for_each(|sink| sink.period(run))
    }

    fn reacted(&mut self, run: &Run<'_>, reacted: &Reacted<'_>) -> io::Result<()> {
        self.0.iter_mut().try_for_each(|s| s.reacted(run, reacted))
    }

    fn input_ended(&mut self, run: &Run<'_>, ending: &SystemReaction) -> io::Result<()> {
        self.0
            .iter_mut()
            .try_for_each(|s| s.input_ended(run, ending))
    }

    fn line(&mut self, line: &Finished) -> io::Result<()> {
        self.0.iter_mut().try_for_each(|sink| sink.line(line))
    }

    fn action(&mut self, run: &Run<'_>, action: &ActionEvent<'_>) -> io::Result<()> {
        self.0.iter_mut().try_for_each(|s| s.action(run, action))
    }

    fn end(&mut self, run: &Run<'_>, summary: &Summary) -> io::Result<()> {
        self.0.iter_mut().try_for_each(|s| s.end(run, summary))
    }
}

/// One JSON object a line, flushed: `record` to `out`.
fn write_json(out: &mut dyn Write, record: &impl Serialize) -> io::Result<()> {
    let text = serde_json::to_string(record).map_err(io::Error::other)?;
    out.write_all(text.as_bytes())?;
    out.write_all(b"\n")?;
    out.flush()
}

/// The run's JSON lines (`chauffeur run`'s standard output): one per command, one for the end
/// of input, the summary; each flushed as it is written.
pub struct JsonLines<'a>(pub &'a mut dyn Write);

impl Sink for JsonLines<'_> {
    fn line(&mut self, line: &Finished) -> io::Result<()> {
        write_json(self.0, line)
    }

    fn end(&mut self, _run: &Run<'_>, summary: &Summary) -> io::Result<()> {
        write_json(self.0, summary)
    }
}

/// The columns [`TraceSink`] adds after the plant's signals.
const EXECUTOR_SIGNAL_COLUMNS: [&str; 2] = ["wheel_reference_deg", "squeeze_force_n"];

/// The trace's files as the run goes (`--trace DIR`): the command lines, every action, the
/// signals and the plant's pose at every period.
pub struct TraceSink<'a> {
    trace: &'a mut Trace,
    row: Vec<f64>,
}

impl<'a> TraceSink<'a> {
    /// Writes to `trace` (which the caller finishes once the run is over).
    pub fn new(trace: &'a mut Trace) -> TraceSink<'a> {
        TraceSink {
            trace,
            row: Vec::new(),
        }
    }
}

impl Sink for TraceSink<'_> {
    fn begin(&mut self, run: &Run<'_>) -> io::Result<()> {
        if let Some(road) = run.scenario().road() {
            self.trace.road(&crate::trace::RoadRecord {
                lanes: road.lanes,
                lane_width_m: road.lane_width_m,
            })?;
        }
        let mut columns = run.plant().signal_columns();
        columns.extend(EXECUTOR_SIGNAL_COLUMNS.map(String::from));
        self.trace.signal_header(&columns)
    }

    /// The signals row at the plant's time: the plant's columns, then the executor's.
    fn period(&mut self, run: &Run<'_>) -> io::Result<()> {
        let plant = run.plant();
        self.row.clear();
        plant.signal_row(&mut self.row);
        let now = plant.time_s();
        let turns: Vec<_> = run
            .executor()
            .running()
            .filter_map(|running| running.module.turn().map(|turn| (turn, running.start_s)))
            .collect();
        // The wheel-angle reference of the turn running, if any (one turn at a time: the
        // wheel's hands are one group).
        let reference = turns
            .first()
            .map(|(turn, start_s)| turn.reference_rad(now - start_s).to_degrees());
        self.row.push(reference.unwrap_or(f64::NAN));
        // The squeeze between the hands while a group turns (the plant's; none on a plant
        // without forces).
        let grouped = turns.iter().any(|(turn, _)| turn.hands().len() > 1);
        let squeeze = grouped.then(|| plant.squeeze_force_n()).flatten();
        self.row.push(squeeze.unwrap_or(f64::NAN));
        self.trace.signal_row(now, &self.row)?;
        self.trace.plant_pose(plant)
    }

    fn line(&mut self, line: &Finished) -> io::Result<()> {
        let text = serde_json::to_string(line).map_err(io::Error::other)?;
        self.trace.command_line(&text)
    }

    fn action(&mut self, run: &Run<'_>, action: &ActionEvent<'_>) -> io::Result<()> {
        self.trace.action(&action.record(run))
    }
}

/// Progress lines and a bar (whatever the [`RunProgress`] draws): each command accepted or
/// ignored, the run's end.
pub struct ProgressSink<'a>(pub &'a mut dyn RunProgress);

impl Sink for ProgressSink<'_> {
    fn period(&mut self, run: &Run<'_>) -> io::Result<()> {
        self.0.period(&RunStatus {
            sim_s: run.plant().time_s(),
            stop_after_s: run.scenario().stop_after_s,
            wall_s: run.wall_s(),
            command: run.last_command(),
        });
        Ok(())
    }

    fn reacted(&mut self, run: &Run<'_>, reacted: &Reacted<'_>) -> io::Result<()> {
        let n = run.scenario().commands.len();
        let said = match reacted.ignored() {
            None => "accepted".to_string(),
            Some(reason) => format!("ignored: {}", reason.as_str()),
        };
        self.0.line(&format!(
            "chauffeur run: {:9.3} s  command {}/{n} {} {said}",
            reacted.time_s, reacted.number, reacted.command
        ));
        Ok(())
    }

    fn end(&mut self, run: &Run<'_>, summary: &Summary) -> io::Result<()> {
        self.0.end();
        let ended = match summary.end {
            super::RunEnd::Finished => "finished",
            super::RunEnd::Fault => "stopped by a fault",
            super::RunEnd::Timeout => "timed out",
        };
        let wall = if run.shows_wall_time() {
            format!(
                " in {:.3} s of wall time ({:.0}x real time)",
                summary.wall_s.unwrap_or(0.0),
                summary.real_time_factor.unwrap_or(0.0)
            )
        } else {
            String::new()
        };
        self.0.line(&format!(
            "chauffeur run: {:9.3} s  {ended}{wall}",
            run.plant().time_s()
        ));
        Ok(())
    }
}
