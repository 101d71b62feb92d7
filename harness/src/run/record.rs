//! What a run writes: one JSON record per command when it completes, one for the end of
//! input, and the summary. Plain data with `serde`; the [`super::Run`] fills them in.

use crate::work::CycleWork;
use serde::Serialize;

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
    /// Where the car was when the line was written (absent without a `[road]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub car: Option<CarAt>,
}

/// The simulated car at one moment, as a command's line reports it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CarAt {
    /// Speed along the car, m/s.
    pub speed_mps: f64,
    /// Distance along the road from the start, m.
    pub distance_m: f64,
    /// Offset from the right lane's centre, m (positive to the left).
    pub lateral_offset_m: f64,
    /// Heading to the road, degrees (positive to the left).
    pub heading_deg: f64,
    /// The lane the car's centre is in, 1 the rightmost; `null` off the road.
    pub lane: Option<u32>,
    /// The engine's speed, rpm (0 stalled).
    pub engine_rpm: f64,
    /// The lever's gear (`N`, `1`…`5`, `R`).
    pub gear: &'static str,
    /// Whether the engine has stalled.
    pub stalled: bool,
    /// For a command meant to leave the car at rest, begun moving: how far it took.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopping: Option<Stopping>,
}

/// A stop's distance, against a human driver's from the same speed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Stopping {
    /// The speed when the command arrived, m/s.
    pub from_speed_mps: f64,
    /// The distance from there to where the car ended, m.
    pub distance_m: f64,
    /// A human's from the same speed: a reaction of 0.7 s, then 8 m/s² (v·0.7 + v²/16).
    pub human_distance_m: f64,
}

/// What the car did over a run, in its summary (absent without a `[road]`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CarSummary {
    /// Distance along the road from the start to the end, m.
    pub car_distance_m: f64,
    /// The highest speed, m/s.
    pub car_max_speed_mps: f64,
    /// The offset from the right lane's centre at the end, m.
    pub car_final_lateral_offset_m: f64,
    /// How many times the engine stalled (it stays stalled: 0 or 1).
    pub engine_stalls: usize,
    /// The largest longitudinal and lateral accelerations of the car's body, m/s².
    pub max_seat_longitudinal_mps2: f64,
    /// See `max_seat_longitudinal_mps2`.
    pub max_seat_lateral_mps2: f64,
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
    /// What the car did (absent without a `[road]`).
    #[serde(flatten)]
    pub car: Option<CarSummary>,
}

/// A command's line or the end of input's: what a [`super::Sink`] is given to write.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Finished {
    /// A planner command's line.
    Command(CommandLine),
    /// The end of input's line.
    End(EndLine),
}
