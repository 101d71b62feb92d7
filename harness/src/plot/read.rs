//! A trace folder read back for plotting: `signals.csv` as columns of numbers, the actions of
//! `actions.jsonl` and the faults of `commands.jsonl`. Every error names the file, and the line
//! and column (and the column's name) where it can.
//!
//! Not here: the drawing (`charts.rs`, `timeline.rs`).

use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A trace that cannot be plotted, in words, with where.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotError {
    /// The file it is about.
    pub path: PathBuf,
    /// Its line (1-based), when it is about one.
    pub line: Option<usize>,
    /// Its column (1-based, a character in the line), when it is about one.
    pub column: Option<usize>,
    /// What is wrong.
    pub what: String,
}

impl std::fmt::Display for PlotError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.path.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(column) = self.column {
                write!(f, ":{column}")?;
            }
        }
        write!(f, ": {}", self.what)
    }
}

impl std::error::Error for PlotError {}

impl PlotError {
    pub(crate) fn file(path: &Path, what: impl Into<String>) -> PlotError {
        PlotError {
            path: path.to_path_buf(),
            line: None,
            column: None,
            what: what.into(),
        }
    }

    fn at(path: &Path, line: usize, column: Option<usize>, what: impl Into<String>) -> PlotError {
        PlotError {
            path: path.to_path_buf(),
            line: Some(line),
            column,
            what: what.into(),
        }
    }
}

/// `signals.csv`: its columns by name, each a value per row (`NaN`: an empty cell).
#[derive(Debug, Clone, PartialEq)]
pub struct Signals {
    /// The header's names, `time_s` first.
    pub names: Vec<String>,
    /// `columns[i][row]`.
    pub columns: Vec<Vec<f64>>,
}

impl Signals {
    /// A column by name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(&self.columns[i])
    }

    /// The times, s.
    pub fn time(&self) -> &[f64] {
        &self.columns[0]
    }
}

/// An action of `actions.jsonl`, the fields the timeline draws.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Action {
    /// Its terminals, qualified.
    pub terminals: Vec<String>,
    /// The limbs that do it (none for an event).
    pub limbs: Vec<String>,
    /// The control it works.
    pub control: String,
    /// When it started, s.
    pub start_s: f64,
    /// When it finished, s; `None` when the run stopped while it ran.
    pub end_s: Option<f64>,
    /// The fault that stopped the run in it.
    #[serde(default)]
    pub fault: Option<String>,
}

/// A fault of the run: when (s) and what.
#[derive(Debug, Clone, PartialEq)]
pub struct Fault {
    /// When it happened, s (the `at T s` its text starts with; the run's end otherwise).
    pub time_s: f64,
    /// Its text.
    pub what: String,
}

/// What a trace folder holds for the plots.
#[derive(Debug, Clone, PartialEq)]
pub struct TraceData {
    /// `signals.csv`.
    pub signals: Signals,
    /// `actions.jsonl`, in file order.
    pub actions: Vec<Action>,
    /// The faults of `commands.jsonl`'s lines, and of actions that name one.
    pub faults: Vec<Fault>,
    /// `road.json`, for a run on the road.
    pub road: Option<Road>,
}

/// `road.json`: the road's lanes (written by a run with a `[road]`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Road {
    /// How many lanes, 1 to 4; the car starts centred in the rightmost.
    pub lanes: u32,
    /// Each lane's width, m, 2.5 to 4.5.
    pub lane_width_m: f64,
}

impl Road {
    /// The lane lines' offsets from the right lane's centre, m: the road's right edge first.
    pub fn lines_m(&self) -> Vec<f64> {
        (0..=self.lanes)
            .map(|k| (f64::from(k) - 0.5) * self.lane_width_m)
            .collect()
    }
}

/// Reads `road.json` if the trace has one, its figures within a scenario's ranges.
fn read_road(dir: &Path) -> Result<Option<Road>, PlotError> {
    let path = dir.join("road.json");
    if !path.exists() {
        return Ok(None);
    }
    let text = read(&path)?;
    let road: Road = serde_json::from_str(&text).map_err(|e| {
        PlotError::at(
            &path,
            e.line(),
            Some(e.column()),
            format!("not a road record: {e}"),
        )
    })?;
    if !(1..=4).contains(&road.lanes) {
        let what = format!("`lanes` is {}, expected 1 to 4", road.lanes);
        return Err(PlotError::at(&path, 1, None, what));
    }
    if !(2.5..=4.5).contains(&road.lane_width_m) {
        let what = format!(
            "`lane_width_m` is {:?}, expected 2.5 to 4.5 m",
            road.lane_width_m
        );
        return Err(PlotError::at(&path, 1, None, what));
    }
    Ok(Some(road))
}

/// The columns every trace has and the plots need.
pub const REQUIRED_COLUMNS: [&str; 7] = [
    "time_s",
    "wheel_angle_deg",
    "accelerator_travel",
    "brake_travel",
    "clutch_travel",
    "lever_select_deg",
    "lever_shift_deg",
];

/// The largest magnitude of a signal `plot` draws: far past any a run writes (m, degrees, N,
/// s), and small enough that an axis over it has ticks to draw.
pub const MAX_SIGNAL: f64 = 1e12;

/// The largest trace file `plot` reads, 1 GiB: what a run writes, not a hand-written input
/// (the 16 MiB cap of input files would refuse a physics trace of a quarter of an hour; 1 GiB
/// is about four and a half hours of a physics run's `signals.csv` at 100 Hz).
pub const MAX_TRACE_FILE_BYTES: u64 = 1 << 30;

fn read(path: &Path) -> Result<String, PlotError> {
    chauffeur_diagnostics::read_to_string_capped(path, MAX_TRACE_FILE_BYTES)
        .map_err(|e| PlotError::file(path, format!("cannot read it: {e}")))
}

/// Reads `dir`'s `signals.csv`, `actions.jsonl` and `commands.jsonl`.
pub fn read_trace(dir: &Path) -> Result<TraceData, PlotError> {
    if !dir.is_dir() {
        return Err(PlotError::file(
            dir,
            "not a trace folder (the folder `chauffeur run --trace DIR` writes)",
        ));
    }
    let signals_path = dir.join("signals.csv");
    let signals = parse_signals(&signals_path, &read(&signals_path)?)?;
    let actions_path = dir.join("actions.jsonl");
    let actions = parse_actions(&actions_path, &read(&actions_path)?)?;
    let commands_path = dir.join("commands.jsonl");
    let end_s = signals.time().last().copied().unwrap_or(0.0);
    let mut faults = parse_command_faults(&commands_path, &read(&commands_path)?, end_s)?;
    for action in &actions {
        if let Some(what) = &action.fault {
            if !faults
                .iter()
                .any(|f| what.contains(&f.what) || f.what.contains(what))
            {
                faults.push(Fault {
                    time_s: fault_time(what).unwrap_or(end_s),
                    what: what.clone(),
                });
            }
        }
    }
    Ok(TraceData {
        signals,
        actions,
        faults,
        road: read_road(dir)?,
    })
}

/// Parses `signals.csv`'s text: a header with [`REQUIRED_COLUMNS`], then rows of as many
/// cells, each a number or empty.
pub fn parse_signals(path: &Path, text: &str) -> Result<Signals, PlotError> {
    let mut lines = text.lines();
    let header = lines
        .next()
        .ok_or_else(|| PlotError::file(path, "it is empty: no header line"))?;
    let names: Vec<String> = header.split(',').map(str::to_string).collect();
    for required in REQUIRED_COLUMNS {
        if !names.iter().any(|n| n == required) {
            return Err(PlotError::at(
                path,
                1,
                None,
                format!("no column `{required}`: not the signals of `chauffeur run --trace`"),
            ));
        }
    }
    if names[0] != "time_s" {
        return Err(PlotError::at(
            path,
            1,
            Some(1),
            format!("the first column is `{}`, not `time_s`", names[0]),
        ));
    }
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for (index, line) in lines.enumerate() {
        let number = index + 2;
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != names.len() {
            return Err(PlotError::at(
                path,
                number,
                None,
                format!("{} cells for {} columns", cells.len(), names.len()),
            ));
        }
        let mut col = 1;
        for (i, cell) in cells.iter().enumerate() {
            let value = if cell.is_empty() {
                f64::NAN
            } else {
                match cell.parse::<f64>() {
                    Ok(v) if v.is_finite() && v.abs() <= MAX_SIGNAL => v,
                    Ok(v) if v.is_finite() => {
                        // No run writes it (an edited file), and an axis to 1e308 has no ticks.
                        return Err(PlotError::at(
                            path,
                            number,
                            Some(col),
                            format!(
                                "`{cell}` in column `{}` is beyond ±{MAX_SIGNAL:e}, the range of any signal a run writes",
                                names[i]
                            ),
                        ));
                    }
                    _ => {
                        return Err(PlotError::at(
                            path,
                            number,
                            Some(col),
                            format!("`{cell}` in column `{}` is not a finite number", names[i]),
                        ))
                    }
                }
            };
            if i == 0 {
                if value.is_nan() {
                    return Err(PlotError::at(path, number, Some(col), "no time"));
                }
                if columns[0].last().is_some_and(|&t| value < t) {
                    return Err(PlotError::at(
                        path,
                        number,
                        Some(col),
                        format!("the time {value} goes back"),
                    ));
                }
            }
            columns[i].push(value);
            col += cell.chars().count() + 1;
        }
    }
    if columns[0].is_empty() {
        return Err(PlotError::at(path, 1, None, "a header and no row"));
    }
    Ok(Signals { names, columns })
}

/// Parses `actions.jsonl`'s text, one action a line.
pub fn parse_actions(path: &Path, text: &str) -> Result<Vec<Action>, PlotError> {
    let mut actions = Vec::new();
    for (index, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let action: Action = serde_json::from_str(line).map_err(|e| {
            PlotError::at(
                path,
                index + 1,
                Some(e.column()),
                format!("not an action: {e}"),
            )
        })?;
        let a_time = |t: f64| t.is_finite() && (0.0..=MAX_SIGNAL).contains(&t);
        if !a_time(action.start_s) || action.end_s.is_some_and(|e| !a_time(e)) {
            return Err(PlotError::at(
                path,
                index + 1,
                None,
                format!(
                    "an action from {} s to {:?} s: times are from 0 to {MAX_SIGNAL:e} s",
                    action.start_s, action.end_s
                ),
            ));
        }
        if action.end_s.is_some_and(|e| e < action.start_s) {
            return Err(PlotError::at(
                path,
                index + 1,
                None,
                format!(
                    "an action from {} s to {:?} s: the end is before the start",
                    action.start_s, action.end_s
                ),
            ));
        }
        actions.push(action);
    }
    Ok(actions)
}

/// The lines of `commands.jsonl` as far as the faults go.
#[derive(Deserialize)]
struct CommandFaults {
    #[serde(default)]
    faults: Vec<String>,
}

fn parse_command_faults(path: &Path, text: &str, end_s: f64) -> Result<Vec<Fault>, PlotError> {
    let mut faults = Vec::new();
    for (index, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let record: CommandFaults = serde_json::from_str(line).map_err(|e| {
            PlotError::at(
                path,
                index + 1,
                Some(e.column()),
                format!("not a command line: {e}"),
            )
        })?;
        for what in record.faults {
            if !faults.iter().any(|f: &Fault| f.what == what) {
                faults.push(Fault {
                    time_s: fault_time(&what).unwrap_or(end_s),
                    what,
                });
            }
        }
    }
    Ok(faults)
}

/// The time a fault's text starts with (`at 1.230 s, …`).
fn fault_time(what: &str) -> Option<f64> {
    let rest = what.strip_prefix("at ")?;
    let end = rest.find(" s")?;
    rest[..end]
        .parse()
        .ok()
        .filter(|t: &f64| t.is_finite() && t.abs() <= MAX_SIGNAL)
}

#[cfg(test)]
mod test {
    use super::*;

    fn header() -> String {
        REQUIRED_COLUMNS.join(",")
    }

    #[test]
    fn a_bad_cell_is_placed_by_line_column_and_name() {
        let text = format!("{}\n0.000000,1,0,0,0,0,0\n0.010000,2,x,0,0,0,0\n", header());
        let error = parse_signals(Path::new("s.csv"), &text).unwrap_err();
        assert_eq!(
            error.to_string(),
            "s.csv:3:12: `x` in column `accelerator_travel` is not a finite number"
        );
    }

    #[test]
    fn a_number_near_the_largest_float_is_refused_not_drawn() {
        // An axis to 1e308 has no ticks: drawn, it hung the plot.
        let text = format!("{}\n0.0,1.7e308,0,0,0,0,0\n", header());
        let error = parse_signals(Path::new("s.csv"), &text).unwrap_err();
        assert_eq!(
            error.to_string(),
            "s.csv:2:5: `1.7e308` in column `wheel_angle_deg` is beyond ±1e12, the range of any signal a run writes"
        );
        let text = format!("{}\n0.0,-1e12,0,0,0,0,0\n", header());
        assert!(parse_signals(Path::new("s.csv"), &text).is_ok());
        let line = r#"{"unit":0,"task":0,"command":null,"terminals":["wheel.PL1"],"limbs":["left_hand"],"control":"wheel","barrier":false,"start_s":1e300,"end_s":null,"planned_s":1.0,"regrabs":0,"comparison":null}"#;
        let error = parse_actions(Path::new("a.jsonl"), line).unwrap_err();
        assert!(
            error.to_string().ends_with("times are from 0 to 1e12 s"),
            "{error}"
        );
    }

    #[test]
    fn a_short_row_and_a_missing_column_are_refused() {
        let text = format!("{}\n0.0,1\n", header());
        let error = parse_signals(Path::new("s.csv"), &text).unwrap_err();
        assert_eq!(error.to_string(), "s.csv:2: 2 cells for 7 columns");
        let error = parse_signals(Path::new("s.csv"), "time_s,wheel_angle_deg\n0,0\n").unwrap_err();
        assert!(error
            .to_string()
            .starts_with("s.csv:1: no column `accelerator_travel`"));
    }

    #[test]
    fn empty_cells_are_nan_and_time_must_not_go_back() {
        let text = format!("{}\n0.0,,0,0,0,0,0\n", header());
        let signals = parse_signals(Path::new("s.csv"), &text).unwrap();
        assert!(signals.column("wheel_angle_deg").unwrap()[0].is_nan());
        let text = format!("{}\n0.5,0,0,0,0,0,0\n0.4,0,0,0,0,0,0\n", header());
        let error = parse_signals(Path::new("s.csv"), &text).unwrap_err();
        assert_eq!(error.to_string(), "s.csv:3:1: the time 0.4 goes back");
    }

    #[test]
    fn a_bad_action_line_is_placed() {
        let error = parse_actions(Path::new("a.jsonl"), "{\"terminals\": 3}\n").unwrap_err();
        assert_eq!(error.line, Some(1));
        assert!(error.to_string().starts_with("a.jsonl:1:"), "{error}");
    }

    #[test]
    fn a_fault_is_timed_by_its_text() {
        assert_eq!(fault_time("at 1.250 s, wheel.PL1: no"), Some(1.25));
        assert_eq!(fault_time("the plant went unstable"), None);
    }
}
