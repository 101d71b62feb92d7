//! A run's trace (`chauffeur run --trace DIR`): three text files written as the run goes, each
//! line flushed as it is written, so a run stopped by a fault or a timeout keeps everything up
//! to that point, and `trace.mcap` for Foxglove.
//!
//! - `commands.jsonl`: the per-command lines standard output gets (the end of input's line
//!   included, the summary not);
//! - `actions.jsonl`: every action (unit) as it finished — task and command, terminals
//!   (qualified), limbs, control, start, end, regrabs and the model-against-plant comparison
//!   it was judged by (each quantity expected against measured); an action still running when
//!   the run stopped comes last with no end (and the fault, if it is the fault's);
//! - `signals.csv`: one row per control period (100 Hz), from the start to the end of the run:
//!   `time_s`, the plant's columns ([`TracedPlant`]: the ones every plant gives,
//!   [`common_signal_columns`], then the plant's own), and the executor's
//!   (`squeeze_force_n`: the largest grip force of a synchronized group's hands while a group
//!   turns the wheel, empty otherwise);
//! - `trace.mcap` (`mcap_file.rs`): the same run as MCAP topics — joint states, the frames of
//!   the robot's links and the controls ([`TracedPlant::pose`], `pose.rs`), the wheel angle
//!   and its reference, grasp forces, every signal, and a log of commands, actions and faults
//!   — finished when the trace is dropped ([`Trace::finish`] to see its error).
//!
//! Numbers are written deterministically (CSV cells with six decimals, JSON numbers rounded
//! to 1e-6 and printed shortest round-trip), so the same scenario and seed give the same bytes.
//!
//! Not here: what is run (`run.rs`), and nothing of wall-clock time: a trace has none.

use crate::run::micro;
use chauffeur_interpreter::action::{Control, Gear, Limb, StalkPosition};
use chauffeur_interpreter::exec::Mismatch;
use chauffeur_interpreter::plant::{KinematicPlant, Plant};
use serde::Serialize;
use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

mod mcap_file;
mod pose;

pub use mcap_file::TOPICS as MCAP_TOPICS;
pub use pose::{
    axis_angle_xyzw, limb_and_wheel_frames, relative_pose, FrameSample, JointSample, PlantPose,
    CAR_FRAME,
};

/// A plant that can say what it is doing, a row per control period: the signals a trace
/// writes. Every plant gives the common columns ([`common_signal_columns`], written by
/// [`common_signal_row`]) first, then its own (the physics plant: every joint angle).
pub trait TracedPlant: Plant {
    /// The columns' names, in order (without `time_s`, which the trace writes first).
    fn signal_columns(&self) -> Vec<String>;

    /// Appends the current values, one per column (`NaN`: no value, an empty cell).
    fn signal_row(&self, row: &mut Vec<f64>);

    /// Appends its shape now (`trace.mcap`'s joint states and frames): by default what the
    /// [`Plant`] interface gives, the limbs' end points and the wheel
    /// ([`limb_and_wheel_frames`]).
    fn pose(&self, pose: &mut PlantPose) {
        limb_and_wheel_frames(self, &mut pose.frames);
    }

    /// The simulated car's state, if the plant drives one (the physics plant with a
    /// scenario's `[road]`).
    fn vehicle_state(&self) -> Option<chauffeur_physics::vehicle::VehicleState> {
        None
    }
}

impl TracedPlant for KinematicPlant {
    fn signal_columns(&self) -> Vec<String> {
        common_signal_columns()
    }

    fn signal_row(&self, row: &mut Vec<f64>) {
        common_signal_row(self, row);
    }
}

/// The columns every plant can give, through the [`Plant`] interface: each limb's end point
/// (m, car frame), the wheel's angle, the pedals' travels, the lever's angles and gear
/// (`0` neutral, `1`–`5`, `-1` reverse), the stalk's angle and detent (`1` left, `0` off,
/// `-1` right, empty between detents), the handbrake's angle, whether it is on and whether its
/// button is in (`1`/`0`), and each limb's contact force (N). Angles in degrees.
pub fn common_signal_columns() -> Vec<String> {
    let mut columns = Vec::with_capacity(COMMON_COLUMNS);
    for limb in Limb::ALL {
        for axis in ["x", "y", "z"] {
            columns.push(format!("{}_{axis}_m", limb.as_str()));
        }
    }
    columns.push("wheel_angle_deg".into());
    for pedal in [Control::Accelerator, Control::Brake, Control::Clutch] {
        columns.push(format!("{}_travel", pedal.as_str()));
    }
    for name in [
        "lever_select_deg",
        "lever_shift_deg",
        "gear",
        "stalk_angle_deg",
        "stalk_detent",
        "handbrake_angle_deg",
        "handbrake_on",
        "handbrake_button",
    ] {
        columns.push(name.into());
    }
    for limb in Limb::ALL {
        columns.push(format!("{}_contact_force_n", limb.as_str()));
    }
    columns
}

/// How many columns [`common_signal_columns`] has.
const COMMON_COLUMNS: usize = 4 * 3 + 1 + 3 + 8 + 4;

/// Appends the values of [`common_signal_columns`], read from `plant`.
pub fn common_signal_row(plant: &dyn Plant, row: &mut Vec<f64>) {
    for limb in Limb::ALL {
        let position = plant.limb(limb).position;
        row.extend([position.x, position.y, position.z]);
    }
    let reading = plant.controls();
    row.push(reading.wheel_angle_rad.to_degrees());
    row.extend(reading.travel);
    row.extend([
        reading.lever.select_rad.to_degrees(),
        reading.lever.shift_rad.to_degrees(),
        gear_number(reading.lever.gear),
        reading.stalk_angle_rad.to_degrees(),
        reading.stalk.map_or(f64::NAN, stalk_number),
        reading.handbrake.angle_rad.to_degrees(),
        f64::from(u8::from(reading.handbrake.on)),
        f64::from(u8::from(reading.handbrake.button_pressed)),
    ]);
    for limb in Limb::ALL {
        row.push(plant.contact_force_n(limb));
    }
}

/// A gear as a number in a signal column.
fn gear_number(gear: Gear) -> f64 {
    match gear {
        Gear::Reverse => -1.0,
        Gear::Neutral => 0.0,
        Gear::First => 1.0,
        Gear::Second => 2.0,
        Gear::Third => 3.0,
        Gear::Fourth => 4.0,
        Gear::Fifth => 5.0,
    }
}

/// A stalk detent as a number in a signal column (up, for left, positive, as its angle).
fn stalk_number(position: StalkPosition) -> f64 {
    match position {
        StalkPosition::Left => 1.0,
        StalkPosition::Off => 0.0,
        StalkPosition::Right => -1.0,
    }
}

/// A stalk detent's name in a trace.
fn stalk_name(position: StalkPosition) -> &'static str {
    match position {
        StalkPosition::Left => "left",
        StalkPosition::Off => "off",
        StalkPosition::Right => "right",
    }
}

/// The trace folder could not be used: the path it is about, what kind of trouble, and the
/// system's error.
#[derive(Debug)]
pub struct TraceError {
    path: PathBuf,
    kind: TraceErrorKind,
    source: Option<std::io::Error>,
}

/// What kind of trouble a [`TraceError`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum TraceErrorKind {
    /// The path given for the folder is a file.
    NotAFolder,
    /// The folder cannot be created.
    Folder,
    /// A file in it cannot be created (or `trace.mcap` cannot be started).
    File,
    /// A path where one of its files goes is not a regular file (a folder, a named pipe, a
    /// device): refused before any file is opened.
    NotAFile,
}

impl TraceError {
    /// The path it is about.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// What kind of trouble it is.
    pub fn kind(&self) -> TraceErrorKind {
        self.kind
    }
}

impl std::fmt::Display for TraceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "cannot write the trace to `{}`: ", self.path.display())?;
        match (self.kind, &self.source) {
            (TraceErrorKind::NotAFolder, _) => write!(f, "it is a file, not a folder"),
            (TraceErrorKind::NotAFile, _) => write!(
                f,
                "it is not a regular file (a folder, a named pipe or a device): nothing was written"
            ),
            (TraceErrorKind::Folder, Some(e)) => write!(f, "cannot create the folder: {e}"),
            (TraceErrorKind::File, Some(e)) => write!(f, "cannot create the file: {e}"),
            (_, None) => write!(f, "cannot create it"),
        }
    }
}

impl std::error::Error for TraceError {}

/// The road's file of a trace of a run on the road (`road.json`).
pub const ROAD_FILE: &str = "road.json";

/// What `road.json` holds.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RoadRecord {
    /// How many lanes; the car starts centred in the rightmost.
    pub lanes: u32,
    /// Each lane's width, m.
    pub lane_width_m: f64,
}

/// The files a trace folder holds.
const TRACE_FILES: [&str; 4] = [
    "commands.jsonl",
    "actions.jsonl",
    "signals.csv",
    "trace.mcap",
];

/// The four files of a trace, open for writing.
pub struct Trace {
    dir: PathBuf,
    commands: BufWriter<File>,
    actions: BufWriter<File>,
    signals: BufWriter<File>,
    mcap: mcap_file::McapTrace,
    pose: PlantPose,
    /// The signal columns' count, `time_s` included (0 until the header is written).
    n_columns: usize,
    line: String,
}

impl std::fmt::Debug for Trace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Trace").field("dir", &self.dir).finish()
    }
}

impl Trace {
    /// Opens (creating or truncating) the four files in `dir`, creating the folder if it is
    /// missing; refuses a path that is a file, and any folder or file it cannot write.
    pub fn create(dir: &Path) -> Result<Trace, TraceError> {
        let error =
            |path: &Path, kind: TraceErrorKind, source: Option<std::io::Error>| TraceError {
                path: path.to_path_buf(),
                kind,
                source,
            };
        if dir.exists() && !dir.is_dir() {
            return Err(error(dir, TraceErrorKind::NotAFolder, None));
        }
        std::fs::create_dir_all(dir).map_err(|e| error(dir, TraceErrorKind::Folder, Some(e)))?;
        // Every file checked before any is truncated: a folder that cannot take the whole trace
        // keeps the one it holds (and a named pipe is never opened: that would wait forever).
        let mut absent = false;
        for name in TRACE_FILES {
            let path = dir.join(name);
            match std::fs::metadata(&path) {
                Ok(meta) if meta.is_file() => {
                    std::fs::OpenOptions::new()
                        .write(true)
                        .open(&path)
                        .map_err(|e| error(&path, TraceErrorKind::File, Some(e)))?;
                }
                Ok(_) => return Err(error(&path, TraceErrorKind::NotAFile, None)),
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => absent = true,
                Err(e) => return Err(error(&path, TraceErrorKind::File, Some(e))),
            }
        }
        if absent {
            // The folder must take new files too.
            let probe = dir.join(format!(".chauffeur-trace-{}", std::process::id()));
            File::create(&probe).map_err(|e| error(dir, TraceErrorKind::Folder, Some(e)))?;
            let _ = std::fs::remove_file(&probe);
        }
        // An earlier run's road is not this one's (this run writes its own, if it has one).
        let road = dir.join(ROAD_FILE);
        if road.is_file() {
            std::fs::remove_file(&road).map_err(|e| error(&road, TraceErrorKind::File, Some(e)))?;
        }
        let open = |name: &str| -> Result<BufWriter<File>, TraceError> {
            let path = dir.join(name);
            File::create(&path)
                .map(BufWriter::new)
                .map_err(|e| error(&path, TraceErrorKind::File, Some(e)))
        };
        Ok(Trace {
            dir: dir.to_path_buf(),
            commands: open("commands.jsonl")?,
            actions: open("actions.jsonl")?,
            signals: open("signals.csv")?,
            mcap: {
                let path = dir.join("trace.mcap");
                mcap_file::McapTrace::create(&path)
                    .map_err(|e| error(&path, TraceErrorKind::File, Some(e)))?
            },
            pose: PlantPose::default(),
            n_columns: 0,
            line: String::new(),
        })
    }

    /// The folder written to.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Writes one per-command line (already JSON, without its newline).
    pub fn command_line(&mut self, json: &str) -> std::io::Result<()> {
        self.commands.write_all(json.as_bytes())?;
        self.commands.write_all(b"\n")?;
        self.commands.flush()?;
        self.mcap.command_line(json)
    }

    /// Writes one action's record.
    pub fn action(&mut self, record: &ActionRecord) -> std::io::Result<()> {
        let text = serde_json::to_string(record).map_err(std::io::Error::other)?;
        self.actions.write_all(text.as_bytes())?;
        self.actions.write_all(b"\n")?;
        self.actions.flush()?;
        self.mcap.action(record)
    }

    /// Writes the signals' header: `time_s` then `columns`.
    pub fn signal_header(&mut self, columns: &[String]) -> std::io::Result<()> {
        self.n_columns = columns.len() + 1;
        self.line.clear();
        self.line.push_str("time_s");
        for column in columns {
            self.line.push(',');
            self.line.push_str(column);
        }
        self.line.push('\n');
        self.mcap.signal_header(columns);
        self.signals.write_all(self.line.as_bytes())?;
        self.signals.flush()
    }

    /// Writes `road.json`: the road the car drives (its lanes, what the plots draw the car's
    /// path between). Only a run with a `[road]` writes it; [`Trace::create`] removes an
    /// earlier run's.
    pub fn road(&mut self, road: &RoadRecord) -> std::io::Result<()> {
        let text = serde_json::to_string(road).map_err(std::io::Error::other)?;
        std::fs::write(self.dir.join(ROAD_FILE), format!("{text}\n"))
    }

    /// Writes the plant's shape at its time to `trace.mcap` (joint states, frames).
    pub fn plant_pose(&mut self, plant: &dyn TracedPlant) -> std::io::Result<()> {
        self.pose.clear();
        plant.pose(&mut self.pose);
        self.mcap.pose(plant.time_s(), &self.pose)
    }

    /// Finishes `trace.mcap` (its summary and footer; dropping the trace does it too, without
    /// saying whether it could).
    pub fn finish(mut self) -> std::io::Result<()> {
        self.mcap.finish()
    }

    /// Writes one signals row: the time, then `values` (as many as the header's columns;
    /// `NaN` is an empty cell).
    pub fn signal_row(&mut self, time_s: f64, values: &[f64]) -> std::io::Result<()> {
        if values.len() + 1 != self.n_columns {
            return Err(std::io::Error::other(format!(
                "a signals row of {} values for {} columns: the plant's `signal_row` and `signal_columns` disagree",
                values.len() + 1,
                self.n_columns
            )));
        }
        self.line.clear();
        cell(&mut self.line, time_s);
        for &value in values {
            self.line.push(',');
            cell(&mut self.line, value);
        }
        self.line.push('\n');
        self.signals.write_all(self.line.as_bytes())?;
        self.signals.flush()?;
        self.mcap.signal_row(time_s, values)
    }
}

/// One CSV cell: six decimals, no `-0`, empty for `NaN`.
fn cell(line: &mut String, value: f64) {
    if value.is_nan() {
        return;
    }
    let value = if value.abs() < 5e-7 { 0.0 } else { value };
    // Writing to a String cannot fail.
    let _ = write!(line, "{value:.6}");
}

/// An action as `actions.jsonl` has it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ActionRecord {
    /// Its index in the plan's units.
    pub unit: usize,
    /// Its task's index (one per accepted command, and the end of input).
    pub task: usize,
    /// The planner command of the task; `None` for the end of input.
    pub command: Option<String>,
    /// Its terminals, qualified (`wheel.LWL`), two or more for a synchronized group.
    pub terminals: Vec<String>,
    /// The limbs that do it (none for an event).
    pub limbs: Vec<&'static str>,
    /// The control it works.
    pub control: &'static str,
    /// Whether it is a barrier (an event, or a shared command's terminal).
    pub barrier: bool,
    /// When it started, s.
    pub start_s: f64,
    /// When it finished, s; `None` when the run stopped while it ran.
    pub end_s: Option<f64>,
    /// Its planned duration, s (what the motion takes if the plant tracks it).
    pub planned_s: f64,
    /// Regrabs it made to correct slips.
    pub regrabs: usize,
    /// The model-against-plant comparison made when it finished; `None` when none was due
    /// (in tick timing, until its tick's last action).
    pub comparison: Option<ComparisonRecord>,
    /// The fault that stopped the run in it, in words.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fault: Option<String>,
}

/// A comparison: whether everything agreed, and each quantity.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ComparisonRecord {
    /// Every quantity agreed.
    pub ok: bool,
    /// What was compared, in order.
    pub checks: Vec<CheckRecord>,
}

/// One quantity compared: the model's value (`expected`) and the plant's (`measured`).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "what", rename_all = "snake_case")]
pub enum CheckRecord {
    /// What a limb holds (`None`: nothing).
    Hold {
        /// The limb.
        limb: &'static str,
        /// The control the model says it holds.
        expected: Option<&'static str>,
        /// The control it holds.
        measured: Option<&'static str>,
        /// Whether they agree.
        agrees: bool,
    },
    /// The wheel's angle, degrees.
    WheelAngleDeg {
        /// The model's.
        expected: f64,
        /// The plant's.
        measured: f64,
        /// Within the wheel tolerance.
        agrees: bool,
    },
    /// A pedal's travel, fraction of full travel.
    Travel {
        /// The pedal.
        control: &'static str,
        /// The model's.
        expected: f64,
        /// The plant's.
        measured: f64,
        /// Within the travel tolerance.
        agrees: bool,
    },
    /// The gear engaged.
    Gear {
        /// The model's.
        expected: &'static str,
        /// The plant's.
        measured: &'static str,
        /// Equal.
        agrees: bool,
    },
    /// The stalk's detent (`None`: between detents).
    Stalk {
        /// The model's.
        expected: &'static str,
        /// The plant's.
        measured: Option<&'static str>,
        /// Equal.
        agrees: bool,
    },
    /// Whether the handbrake is on.
    Handbrake {
        /// The model's.
        expected: bool,
        /// The plant's.
        measured: bool,
        /// Equal.
        agrees: bool,
    },
    /// Whether the handbrake's button is in.
    HandbrakeButton {
        /// The model's.
        expected: bool,
        /// The plant's.
        measured: bool,
        /// Equal.
        agrees: bool,
    },
}

impl CheckRecord {
    /// The record of one compared quantity.
    pub fn new(values: &Mismatch, agrees: bool) -> CheckRecord {
        let name = |control: Option<Control>| control.map(Control::as_str);
        match *values {
            Mismatch::Hold {
                limb,
                expected,
                measured,
            } => CheckRecord::Hold {
                limb: limb.as_str(),
                expected: name(expected),
                measured: name(measured),
                agrees,
            },
            Mismatch::WheelAngle {
                expected_deg,
                measured_deg,
            } => CheckRecord::WheelAngleDeg {
                expected: micro(expected_deg),
                measured: micro(measured_deg),
                agrees,
            },
            Mismatch::Travel {
                control,
                expected,
                measured,
            } => CheckRecord::Travel {
                control: control.as_str(),
                expected: micro(expected),
                measured: micro(measured),
                agrees,
            },
            Mismatch::Gear { expected, measured } => CheckRecord::Gear {
                expected: expected.as_str(),
                measured: measured.as_str(),
                agrees,
            },
            Mismatch::Stalk { expected, measured } => CheckRecord::Stalk {
                expected: stalk_name(expected),
                measured: measured.map(stalk_name),
                agrees,
            },
            Mismatch::Handbrake {
                expected_on,
                measured_on,
            } => CheckRecord::Handbrake {
                expected: expected_on,
                measured: measured_on,
                agrees,
            },
            Mismatch::HandbrakeButton {
                expected_pressed,
                measured_pressed,
            } => CheckRecord::HandbrakeButton {
                expected: expected_pressed,
                measured: measured_pressed,
                agrees,
            },
        }
    }
}

#[cfg(test)]
mod test {
    use super::*;
    use chauffeur_interpreter::plant::KinematicConfig;

    #[test]
    fn the_kinematic_plant_gives_a_value_for_every_common_column() {
        let plant = KinematicPlant::new(KinematicConfig::default());
        let mut row = Vec::new();
        plant.signal_row(&mut row);
        assert_eq!(plant.signal_columns().len(), COMMON_COLUMNS);
        assert_eq!(row.len(), COMMON_COLUMNS);
    }

    #[test]
    fn cells_have_six_decimals_no_negative_zero_and_nan_is_empty() {
        let mut line = String::new();
        for value in [1.0, -1e-9, f64::NAN, 0.1 + 0.2, -2.5] {
            cell(&mut line, value);
            line.push(',');
        }
        assert_eq!(line, "1.000000,0.000000,,0.300000,-2.500000,");
    }
}
