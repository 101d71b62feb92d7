//! A scenario's closed-loop run on its plant (kinematic or physics): [`Run`], a value that
//! advances one control period per [`Run::step`] and tells a [`Sink`] what happens.
//!
//! ```no_run
//! use chauffeur_harness::run::{JsonLines, Run, RunOptions, Step};
//! use chauffeur_harness::load_scenario;
//!
//! let scenario = load_scenario("scenarios/runs/lane_change.toml".as_ref()).unwrap();
//! let mut run = Run::new(&scenario, &RunOptions::default()).unwrap();
//! let mut out = std::io::stdout();
//! let mut lines = JsonLines(&mut out);
//! while let Step::Running = run.step(&mut lines).unwrap() {}
//! println!("{}", run.outcome().unwrap().summary.sim_s);
//! ```
//!
//! Output: one JSON line per command when it completes (an ignored command at once), one for
//! the end of input, then a summary ([`record`]). Times are rounded to the microsecond, other
//! figures to 1e-6 of their unit, so the lines read well; the same scenario and seed give the
//! same bytes except the summary's wall-clock fields (`wall_s`, `real_time_factor`,
//! `controller_cycle_p99_us`, `controller_cycle_max_us`), which [`RunOptions::wall_time`]
//! leaves out. Each accepted command's line gives its latencies (arrival to its first motion's
//! start and to its last action's end), the summary the largest of each and the controller
//! cycle's largest work counts ([`CycleWork`](crate::work::CycleWork), deterministic: counted,
//! not timed).
//!
//! - [`cosim`]: [`Run`] and [`RunOptions`];
//! - [`sink`]: [`Sink`], and the JSON lines, the trace's files and the progress as sinks;
//! - [`record`]: the lines and the summary;
//! - [`error`]: [`RunError`] (what cannot start) and [`RunFailure`].
//!
//! Not here: the plants themselves ([`crate::physics_plant`], the interpreter's kinematic
//! plant), the sensor-aware policy's scoring ([`crate::policy`]; the run only refreshes the
//! snapshot it reads), the model's violations (the grammar's business, `chauffeur generate`
//! prints them), the trace's formats (`trace/`).

mod car;
mod cosim;
mod error;
mod record;
mod sink;

pub use car::{
    CarMiss, CarMissKind, AT_REST_MPS, HUMAN_BRAKING_MPS2, HUMAN_REACTION_S,
    LANE_HEADING_TOLERANCE_DEG, LANE_OFFSET_TOLERANCE_M, MOVING_OFF_MPS,
};
pub use cosim::{Run, RunOptions, Step};
pub use error::{RunError, RunErrorKind, RunFailure};
pub(crate) use record::micro;
pub use record::{
    CarAt, CarSummary, CommandLine, CommandOutcome, EndLine, Execution, Finished, IgnoreDetail,
    RunEnd, RunOutcome, Stopping, Summary,
};
pub use sink::{ActionEvent, JsonLines, ProgressSink, Reacted, Sink, Tee, TraceSink};

use crate::progress::{PlainLines, RunProgress};
use crate::trace::Trace;
use std::io::Write;

/// Runs `scenario` on its plant, writing the JSON lines to `out` and progress lines (plain
/// text) to `progress`.
pub fn run(
    scenario: &crate::Scenario,
    options: &RunOptions,
    out: &mut dyn Write,
    progress: &mut dyn FnMut(&str),
) -> Result<RunOutcome, RunFailure> {
    run_with(scenario, options, out, &mut PlainLines(progress), None)
}

/// Runs `scenario` on its plant, writing the JSON lines to `out`, progress to `progress` and,
/// with a `trace`, its files as the run goes.
pub fn run_with(
    scenario: &crate::Scenario,
    options: &RunOptions,
    out: &mut dyn Write,
    progress: &mut dyn RunProgress,
    trace: Option<&mut Trace>,
) -> Result<RunOutcome, RunFailure> {
    drive(Run::new(scenario, options)?, out, progress, trace)
}

/// Steps `run` to its end, writing the JSON lines to `out`, progress to `progress` and, with a
/// `trace`, its files. A caller that opens the trace only once the run has started (so that a
/// run that cannot start leaves a trace folder as it was) makes the [`Run`] first.
pub fn drive(
    run: Run<'_>,
    out: &mut dyn Write,
    progress: &mut dyn RunProgress,
    trace: Option<&mut Trace>,
) -> Result<RunOutcome, RunFailure> {
    let mut lines = JsonLines(out);
    let mut traced = trace.map(TraceSink::new);
    let mut shown = ProgressSink(progress);
    let mut sinks: Vec<&mut dyn Sink> = vec![&mut lines];
    if let Some(traced) = &mut traced {
        sinks.push(traced);
    }
    sinks.push(&mut shown);
    run.run_to_end(&mut Tee(sinks))
}
