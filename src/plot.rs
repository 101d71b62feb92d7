//! `chauffeur plot TRACE_DIR [--out DIR] [--robot URDF]`: a run's trace drawn as PNGs (the
//! harness crate draws them). Glue only: the trace is read and drawn in memory, then each PNG
//! written into `--out` (default `TRACE_DIR/plots`), one line per file on standard output.
//! `--robot` gives the joints' limits; without it the joint plots (of a physics-plant trace)
//! have none, and a note says so. Exit 0 when every plot was written, 1 when the trace cannot
//! be read (its file, line and column) or a file cannot be written.

use crate::output::{self, Failure};
use chauffeur_harness::plot::{plot_trace, JointLimits};
use std::path::Path;
use std::process::ExitCode;

pub fn run(trace: &Path, out: Option<&Path>, robot: Option<&Path>) -> Result<ExitCode, Failure> {
    let limits = robot
        .map(JointLimits::from_urdf)
        .transpose()
        .map_err(|e| Failure::Message(e.to_string()))?;
    if limits.is_none() && trace.join("signals.csv").is_file() {
        let header = std::fs::read_to_string(trace.join("signals.csv"))
            .ok()
            .and_then(|t| t.lines().next().map(str::to_string))
            .unwrap_or_default();
        if header.contains("_joint_deg") {
            output::note(
                "chauffeur plot: note: no --robot URDF: the joints are drawn without their limits",
            );
        }
    }
    let default_out = trace.join("plots");
    let out = out.unwrap_or(&default_out);
    let written =
        plot_trace(trace, out, limits.as_ref()).map_err(|e| Failure::Message(e.to_string()))?;
    let stdout = std::io::stdout();
    let mut stdout = stdout.lock();
    for path in written {
        output::line(&mut stdout, &path.display().to_string())?;
    }
    Ok(ExitCode::SUCCESS)
}
