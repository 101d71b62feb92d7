//! Robustness sweeps (`chauffeur sweep run|merge|report`, docs/sweep-file.md): the product of
//! scenarios × policies × disturbances × amplitude scales × seeds, run in parallel into a
//! folder that survives a kill, split into shards for batch engines, merged, and reported as
//! success rates with Wilson intervals and box plots.
//!
//! - `file`: the sweep file, every field checked where it is read (`file:line:col`);
//! - [`diagnostic`]: its codes (`H05x`);
//! - `amplitude`: a disturbance's amplitudes scaled in its own text;
//! - `grid`: the grid in its deterministic order and the `--shard I/N` share of it;
//! - `row`: the columns of `runs.csv`, a run's row;
//! - `csv`: the CSV written and read back;
//! - `output`: the output folder (`sweep.json`, `runs.csv` appended atomically);
//! - `runner`: the runs on a rayon pool, resumed where a killed sweep stopped;
//! - `progress`: progress lines or a bar with the time left;
//! - `merge`: shard folders joined into one, other sweeps' folders refused;
//! - `report`: success rate against amplitude (CSV, PNG), box plots (PNG).
//!
//! Not here: the runs themselves ([`crate::run`]) and the batch engines' scripts
//! (`deploy/slurm/`, `deploy/kubernetes/`).

mod amplitude;
mod csv;
pub mod diagnostic;
mod file;
mod grid;
mod merge;
mod output;
mod progress;
mod report;
mod row;
mod runner;

// The public surface: loading and running a sweep, its shards, merging and reporting, the
// progress a caller draws, and the names of the output folder's files and `runs.csv`'s
// columns (docs/sweep-file.md documents both). The rest is the modules' business.
pub use csv::records;
pub use file::{inputs_hash, load_sweep, parse_sweep, SweepFile};
pub use grid::{grid_len, Shard, ShardError, MAX_SHARDS};
pub use merge::merge;
pub use output::{open_for_run, Opened, OutputError, OutputErrorKind, LOCK, MANIFEST, RUNS};
pub use progress::{PlainSweepLines, SweepBar, SweepProgress, SweepStatus};
pub use report::{report, ReportOutcome};
pub use row::{column, summary_fields, CAR_SUMMARY_COLUMNS, SUMMARY_COLUMNS};
pub use runner::{default_jobs, run_sweep, SweepOptions, SweepOutcome};
