//! One row of `runs.csv`: a run's axis values and every figure of its `chauffeur run`
//! summary, in fixed columns.
//!
//! The columns are the grid's axes (`index`, `scenario`, `policy`, `disturbance`,
//! `amplitude_scale`, `seed`), then the summary's fields as `chauffeur run --no-wall-time`
//! writes them (nested ones as `controller_cycle_max_work.reactions`; the summary's own
//! `scenario`, `policy` and `seed` are the axes' and not repeated; the car's figures empty
//! without a `[road]`), then `fault`: the run's
//! faults in words, or why it has no summary. A run that could not start has `end = error`, one
//! that panicked `end = panic`; their figures are empty. The wall-clock figures are left out so
//! the same sweep gives the same bytes (the sweep's wall time is its own line, not a row's).
//!
//! Not here: running (`super::runner`) or the file (`super::output`).

use super::file::SweepFile;
use super::grid::RunPoint;
use crate::run::Summary;

/// The axis columns, first in every row.
pub const AXIS_COLUMNS: [&str; 6] = [
    "index",
    "scenario",
    "policy",
    "disturbance",
    "amplitude_scale",
    "seed",
];

/// The summary's columns, in the order `chauffeur run` writes them (a test holds this to the
/// [`Summary`] type: a new field fails it until it is added here).
pub const SUMMARY_COLUMNS: [&str; 34] = [
    "plant",
    "timing",
    "success",
    "end",
    "sim_s",
    "commands",
    "arrived",
    "ignored",
    "completed",
    "faults",
    "regrabs",
    "comparisons",
    "actions",
    "turns",
    "group_turns",
    "wheel_max_tracking_error_deg",
    "wheel_rms_error_deg",
    "max_arc_progress_difference_deg",
    "max_rim_slip_deg",
    "max_grip_force_n",
    "max_squeeze_force_n",
    "slips",
    "max_latency_first_motion_s",
    "max_latency_done_s",
    "controller_cycle_max_work.reactions",
    "controller_cycle_max_work.components_dispatched",
    "controller_cycle_max_work.terminals_emitted",
    "controller_cycle_max_work.units_scheduled",
    "controller_cycle_max_work.executor_rounds",
    "controller_cycle_max_work.modules_started",
    "controller_cycle_max_work.modules_stepped",
    "controller_cycle_max_work.comparisons",
    "controller_cycle_max_work.plant_reads",
    "controller_cycle_max_work.plant_commands",
];

/// The summary's car figures (a scenario with a `[road]`; empty without), after
/// `min_joint_margin_rad` as the summary writes them.
pub const CAR_SUMMARY_COLUMNS: [&str; 6] = [
    "car_distance_m",
    "car_max_speed_mps",
    "car_final_lateral_offset_m",
    "engine_stalls",
    "max_seat_longitudinal_mps2",
    "max_seat_lateral_mps2",
];

/// The summary fields that repeat an axis, not written twice.
const AXIS_IN_SUMMARY: [&str; 3] = ["scenario", "policy", "seed"];

/// Every column of `runs.csv`, in order.
pub fn columns() -> Vec<&'static str> {
    AXIS_COLUMNS
        .iter()
        .chain(SUMMARY_COLUMNS.iter())
        .chain(["min_joint_margin_rad"].iter())
        .chain(CAR_SUMMARY_COLUMNS.iter())
        .chain(["fault"].iter())
        .copied()
        .collect()
}

/// The column `name`'s place in a row.
pub fn column(name: &str) -> Option<usize> {
    columns().iter().position(|c| *c == name)
}

/// The largest magnitude any run's figure has (a force in N, an angle in degrees, a time in s
/// are all far inside it): a row past it was not written by a run.
pub const MAX_FIGURE: f64 = 1e12;

/// The summary's columns that count (whole numbers from 0).
const COUNT_COLUMNS: [&str; 22] = [
    "engine_stalls",
    "commands",
    "arrived",
    "ignored",
    "completed",
    "faults",
    "regrabs",
    "comparisons",
    "actions",
    "turns",
    "group_turns",
    "slips",
    "controller_cycle_max_work.reactions",
    "controller_cycle_max_work.components_dispatched",
    "controller_cycle_max_work.terminals_emitted",
    "controller_cycle_max_work.units_scheduled",
    "controller_cycle_max_work.executor_rounds",
    "controller_cycle_max_work.modules_started",
    "controller_cycle_max_work.modules_stepped",
    "controller_cycle_max_work.comparisons",
    "controller_cycle_max_work.plant_reads",
    "controller_cycle_max_work.plant_commands",
];

/// A field of a row that a run would not have written: its column and what the column takes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BadField {
    /// The column.
    pub column: &'static str,
    /// What it holds.
    pub value: String,
    /// What it takes, in words.
    pub expected: &'static str,
}

/// Checks a row of [`columns`] field by field as a run writes it: the words of `policy`,
/// `plant`, `timing`, `success` and `end`; whole numbers for `index`, `seed` and the counts;
/// finite numbers within ±[`MAX_FIGURE`] for the figures (empty where the run had none);
/// `success` only with `end = finished`.
pub fn check_row(row: &[String]) -> Result<(), BadField> {
    let columns = columns();
    for (column, value) in columns.iter().zip(row) {
        let bad = |expected| {
            Err(BadField {
                column,
                value: value.clone(),
                expected,
            })
        };
        let v = value.as_str();
        let ok = match *column {
            "scenario" | "disturbance" | "fault" => true,
            "index" | "seed" => v.parse::<u64>().is_ok(),
            "policy" => matches!(v, "first" | "random" | "sensor"),
            "plant" => matches!(v, "kinematic" | "physics"),
            "timing" => matches!(v, "async" | "ticks" | ""),
            "success" => matches!(v, "true" | "false"),
            "end" => matches!(v, "finished" | "fault" | "timeout" | "error" | "panic"),
            "amplitude_scale" => v.parse::<f64>().is_ok_and(|x| {
                x.is_finite() && (0.0..=super::file::MAX_AMPLITUDE_SCALE).contains(&x)
            }),
            c if COUNT_COLUMNS.contains(&c) => v.is_empty() || v.parse::<u64>().is_ok(),
            _ => {
                v.is_empty()
                    || v.parse::<f64>()
                        .is_ok_and(|x| x.is_finite() && x.abs() <= MAX_FIGURE)
            }
        };
        if !ok {
            return bad(match *column {
                "index" | "seed" => "a whole number from 0",
                "policy" => "first, random or sensor",
                "plant" => "kinematic or physics",
                "timing" => "async, ticks or empty",
                "success" => "true or false",
                "end" => "finished, fault, timeout, error or panic",
                "amplitude_scale" => "a number from 0 to 100",
                c if COUNT_COLUMNS.contains(&c) => "a whole number from 0, or empty",
                _ => "a finite number within ±1e12, or empty",
            });
        }
    }
    let field = |name| column(name).and_then(|i| row.get(i)).map(String::as_str);
    if field("success") == Some("true") && field("end") != Some("finished") {
        return Err(BadField {
            column: "success",
            value: "true".into(),
            expected: "false unless `end` is finished",
        });
    }
    Ok(())
}

/// How a run ended without a summary.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoSummary {
    /// It could not start (the generator or the executor refused its settings, or its files
    /// changed since the sweep was loaded).
    Error,
    /// It panicked (a bug: the sweep goes on, the row keeps the message).
    Panic,
}

impl NoSummary {
    /// The `end` column's word.
    pub fn as_str(self) -> &'static str {
        match self {
            NoSummary::Error => "error",
            NoSummary::Panic => "panic",
        }
    }
}

/// A number as the row writes it: shortest round-trip form, `-0` as `0`.
pub fn number(value: f64) -> String {
    if value == 0.0 {
        "0".into()
    } else {
        format!("{value}")
    }
}

/// A run's axis columns, as its row starts.
pub fn axis_fields(sweep: &SweepFile, point: &RunPoint) -> Vec<String> {
    vec![
        point.index.to_string(),
        sweep.scenarios[point.scenario].written.clone(),
        point.policy.as_str().to_string(),
        sweep.disturbances[point.disturbance].written().to_string(),
        number(point.amplitude_scale(sweep)),
        point.seed.to_string(),
    ]
}

/// The summary's fields by flattened name (objects as `outer.inner`), JSON's `null` as "".
fn flattened(value: &serde_json::Value, prefix: &str, into: &mut Vec<(String, String)>) {
    match value {
        serde_json::Value::Object(map) => {
            for (key, inner) in map {
                let name = if prefix.is_empty() {
                    key.clone()
                } else {
                    format!("{prefix}.{key}")
                };
                flattened(inner, &name, into);
            }
        }
        serde_json::Value::Null => into.push((prefix.to_string(), String::new())),
        serde_json::Value::String(s) => into.push((prefix.to_string(), s.clone())),
        serde_json::Value::Number(n) => into.push((
            prefix.to_string(),
            n.as_f64()
                .filter(|_| n.is_f64())
                .map_or_else(|| n.to_string(), number),
        )),
        other => into.push((prefix.to_string(), other.to_string())),
    }
}

/// A summary's fields, flattened, without the axes it repeats.
pub fn summary_fields(summary: &Summary) -> Vec<(String, String)> {
    let mut fields = Vec::new();
    // A `Summary` is plain data: serialising it cannot fail (the fallback is an empty row).
    if let Ok(value) = serde_json::to_value(summary) {
        flattened(&value, "", &mut fields);
    }
    fields.retain(|(name, _)| !AXIS_IN_SUMMARY.contains(&name.as_str()));
    fields
}

/// The row of a run that gave a summary (`faults`: its faults in words).
pub fn summary_row(
    sweep: &SweepFile,
    point: &RunPoint,
    summary: &Summary,
    faults: &[String],
) -> Vec<String> {
    let fields = summary_fields(summary);
    let value = |name: &str| {
        fields
            .iter()
            .find(|(n, _)| n == name)
            .map_or_else(String::new, |(_, v)| v.clone())
    };
    let mut row = axis_fields(sweep, point);
    row.extend(SUMMARY_COLUMNS.iter().map(|c| value(c)));
    row.push(value("min_joint_margin_rad"));
    row.extend(CAR_SUMMARY_COLUMNS.iter().map(|c| value(c)));
    row.push(faults.join("; "));
    row
}

/// The row of a run without a summary: its axes, the plant, `end`, `success = false` and why.
pub fn failed_row(
    sweep: &SweepFile,
    point: &RunPoint,
    plant: &str,
    end: NoSummary,
    why: &str,
) -> Vec<String> {
    let mut row = axis_fields(sweep, point);
    for column in SUMMARY_COLUMNS {
        row.push(match column {
            "plant" => plant.to_string(),
            "success" => "false".to_string(),
            "end" => end.as_str().to_string(),
            _ => String::new(),
        });
    }
    row.push(String::new());
    row.extend(CAR_SUMMARY_COLUMNS.iter().map(|_| String::new()));
    row.push(why.to_string());
    row
}
