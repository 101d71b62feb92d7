//! `chauffeur plot TRACE_DIR [--out DIR]`: a run's trace (the folder `chauffeur run --trace`
//! writes) drawn as PNGs, with plotters and the embedded DejaVu Sans (no system fonts).
//!
//! The plots ([`plots`], each named by its file):
//!
//! - `wheel.png` — the wheel's angle against the running turn's reference;
//! - `squeeze.png` — the squeeze between the hands on the rim, and each hand's grip force;
//! - `joints_<limb>.png` — each joint of a limb's chain (and `joints_torso.png`), a panel per
//!   joint against its limits (from the robot's URDF when given); only for a trace with joint
//!   columns (the physics plant's);
//! - `pedals.png` — the three pedals' travels;
//! - `lever.png` — the lever's path in the gate plane (select against shift angle);
//! - `car_speed.png`, `car_path.png` — a driven car's speed and engine speed against time, and
//!   its path on the road from above; only for a trace with the car's columns;
//! - `timeline.png` — a row per limb, a bar per action, faults marked (`timeline.rs`).
//!
//! Everything is drawn in memory before any file is written, so a trace that cannot be read
//! leaves the output folder as it was; the same trace gives the same bytes.
//!
//! Not here: the trace's files (`trace/`), the command line (`src/plot.rs`).

mod charts;
mod read;
mod timeline;

pub use read::{read_trace, Action, Fault, PlotError, Signals, TraceData, REQUIRED_COLUMNS};
pub use timeline::{Bar, Timeline, EVENTS_ROW};

pub use charts::png as encode_png;
pub(crate) use charts::{render, DrawResult};

use charts::{JointPanel, Labels, Series, PALETTE};
use chauffeur_interpreter::action::Limb;
use plotters::style::FontStyle;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The size of every plot, pixels.
const SIZE: (u32, u32) = (1000, 560);

/// A joint panel's height, pixels.
const JOINT_PANEL_PX: u32 = 140;

/// Each revolute joint's limits, radians, by name: read from a URDF.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct JointLimits(pub BTreeMap<String, (f64, f64)>);

impl JointLimits {
    /// The revolute joints' limits of the URDF at `path`.
    pub fn from_urdf(path: &Path) -> Result<JointLimits, PlotError> {
        let text = chauffeur_diagnostics::read_to_string_capped(
            path,
            chauffeur_diagnostics::MAX_SOURCE_BYTES,
        )
        .map_err(|e| PlotError::file(path, format!("cannot read it: {e}")))?;
        let robot = urdf_rs::read_from_string(&text)
            .map_err(|e| PlotError::file(path, format!("not a URDF robot: {e}")))?;
        Ok(JointLimits(
            robot
                .joints
                .iter()
                .filter(|j| matches!(j.joint_type, urdf_rs::JointType::Revolute))
                .map(|j| (j.name.clone(), (j.limit.lower, j.limit.upper)))
                .collect(),
        ))
    }
}

/// One plot, drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotFile {
    /// Its file name (`wheel.png`, …).
    pub name: String,
    /// The PNG's bytes.
    pub bytes: Vec<u8>,
}

/// Registers the embedded font as plotters' `sans-serif` (once per process is enough; again
/// is harmless).
fn register_font() -> Result<(), PlotError> {
    plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
        .map_err(|_| PlotError::file(Path::new("DejaVuSans"), "the embedded font does not load"))
}

/// The joint columns of a trace (`<joint>_deg` for the physics plant's joints), grouped by the
/// limb whose chain they are in (`torso` for the rest), in column order.
fn joint_groups(signals: &Signals) -> Vec<(String, Vec<(String, usize)>)> {
    let mut groups: Vec<(String, Vec<(String, usize)>)> = Vec::new();
    for (i, name) in signals.names.iter().enumerate() {
        let Some(joint) = name.strip_suffix("_deg") else {
            continue;
        };
        if !joint.ends_with("_joint") {
            continue;
        }
        let group = match () {
            _ if joint.starts_with("arm_left") => Limb::LeftHand.as_str(),
            _ if joint.starts_with("arm_right") => Limb::RightHand.as_str(),
            _ if joint.starts_with("leg_left") => Limb::LeftFoot.as_str(),
            _ if joint.starts_with("leg_right") => Limb::RightFoot.as_str(),
            _ => "torso",
        };
        match groups.iter_mut().find(|(g, _)| g == group) {
            Some((_, joints)) => joints.push((joint.to_string(), i)),
            None => groups.push((group.to_string(), vec![(joint.to_string(), i)])),
        }
    }
    groups
}

/// Every plot of a trace, in memory.
pub fn plots(data: &TraceData, limits: Option<&JointLimits>) -> Result<Vec<PlotFile>, PlotError> {
    register_font()?;
    let signals = &data.signals;
    let time = signals.time();
    let columns = Columns { signals };
    let mut files = Vec::new();
    let mut add = |name: &str, drawn: DrawResult<Vec<u8>>| -> Result<(), PlotError> {
        let bytes =
            drawn.map_err(|e| PlotError::file(Path::new(name), format!("cannot draw it: {e}")))?;
        files.push(PlotFile {
            name: name.to_string(),
            bytes,
        });
        Ok(())
    };
    add("wheel.png", wheel_png(&columns))?;
    add("squeeze.png", squeeze_png(&columns))?;
    for (group, joints) in joint_groups(signals) {
        let panels: Vec<JointPanel> = joints
            .iter()
            .map(|(joint, i)| JointPanel {
                name: joint.trim_end_matches("_joint").to_string(),
                points: time
                    .iter()
                    .copied()
                    .zip(signals.columns[*i].iter().copied())
                    .collect(),
                limits_deg: limits
                    .and_then(|l| l.0.get(joint))
                    .map(|&(lo, hi)| (lo.to_degrees(), hi.to_degrees())),
            })
            .collect();
        let title = match limits {
            Some(_) => format!("{group}: joint angles against their limits (red)"),
            None => format!("{group}: joint angles (no URDF given: no limits)"),
        };
        let size = (SIZE.0, 40 + JOINT_PANEL_PX * panels.len() as u32);
        add(
            &format!("joints_{group}.png"),
            charts::render(size, |area| charts::joint_panels(area, &title, &panels)),
        )?;
    }

    add("pedals.png", pedals_png(&columns))?;
    add("lever.png", lever_png(&columns))?;
    if signals.column("car_speed_mps").is_some() {
        add("car_speed.png", car_speed_png(&columns))?;
        let lines = data.road.map(|road| road.lines_m()).unwrap_or_default();
        add("car_path.png", car_path_png(&columns, &lines))?;
    }
    let timeline = Timeline::of(data);
    let height = 140 + 70 * timeline.rows.len() as u32;
    add(
        "timeline.png",
        charts::render((1400, height), |area| timeline::draw(area, &timeline)),
    )?;
    Ok(files)
}

/// The trace's signals by column name, a missing column as NaN (drawn as nothing).
struct Columns<'a> {
    signals: &'a read::Signals,
}

impl Columns<'_> {
    fn time(&self) -> &[f64] {
        self.signals.time()
    }

    fn get(&self, name: &str) -> Vec<f64> {
        self.signals
            .column(name)
            .map_or_else(|| vec![f64::NAN; self.time().len()], <[f64]>::to_vec)
    }
}

/// `wheel.png`: the angle and its reference, and the tracking error.
fn wheel_png(columns: &Columns<'_>) -> DrawResult<Vec<u8>> {
    let time = columns.time();
    // The angle and its reference above; below, the tracking error (measured less the
    // reference, only while a turn runs), where a disagreement too small to see above shows.
    let measured = columns.get("wheel_angle_deg");
    let reference = columns.get("wheel_reference_deg");
    let error: Vec<f64> = measured
        .iter()
        .zip(&reference)
        .map(|(m, r)| m - r)
        .collect();
    let wheel = [
        Series::of("measured", PALETTE[0], time, &measured),
        Series::of(
            "reference (while a turn runs)",
            PALETTE[1],
            time,
            &reference,
        ),
    ];
    let tracking = [Series::of("measured − reference", PALETTE[3], time, &error)];
    charts::render((SIZE.0, SIZE.1 + 260), |area| {
        let (top, bottom) = area.split_vertically(SIZE.1);
        charts::lines(
            &top,
            Labels {
                title: "wheel angle: reference against measured",
                x: "time (s)",
                y: "wheel angle (°, positive left)",
            },
            &wheel,
            2.0,
        )?;
        charts::lines(
            &bottom,
            Labels {
                title: "tracking error",
                x: "time (s)",
                y: "error (°)",
            },
            &tracking,
            0.5,
        )
    })
}

/// `squeeze.png`: the squeeze between the hands and their grips.
fn squeeze_png(columns: &Columns<'_>) -> DrawResult<Vec<u8>> {
    let time = columns.time();
    let squeeze = [
        Series::of(
            "squeeze between the hands",
            PALETTE[3],
            time,
            &columns.get("squeeze_force_n"),
        ),
        Series::of(
            "left hand's grip",
            PALETTE[0],
            time,
            &columns.get("left_hand_contact_force_n"),
        ),
        Series::of(
            "right hand's grip",
            PALETTE[1],
            time,
            &columns.get("right_hand_contact_force_n"),
        ),
    ];
    charts::render(SIZE, |area| {
        charts::lines(
            area,
            Labels {
                title: "squeeze force (while a group turns the wheel) and grip forces",
                x: "time (s)",
                y: "force (N)",
            },
            &squeeze,
            1.0,
        )
    })
}

/// `pedals.png`: the three pedals' travels.
fn pedals_png(columns: &Columns<'_>) -> DrawResult<Vec<u8>> {
    let time = columns.time();
    let pedals = [
        Series::of(
            "accelerator",
            PALETTE[2],
            time,
            &columns.get("accelerator_travel"),
        ),
        Series::of("brake", PALETTE[3], time, &columns.get("brake_travel")),
        Series::of("clutch", PALETTE[0], time, &columns.get("clutch_travel")),
    ];
    charts::render(SIZE, |area| {
        charts::lines(
            area,
            Labels {
                title: "pedal travels",
                x: "time (s)",
                y: "travel (fraction of full)",
            },
            &pedals,
            1.0,
        )
    })
}

/// `car_speed.png` (a driven car's trace only): its speed and its engine's, against time.
fn car_speed_png(columns: &Columns<'_>) -> DrawResult<Vec<u8>> {
    let time = columns.time();
    let kmh: Vec<f64> = columns
        .get("car_speed_mps")
        .iter()
        .map(|v| v * 3.6)
        .collect();
    let krpm: Vec<f64> = columns
        .get("engine_rpm")
        .iter()
        .map(|v| v / 100.0)
        .collect();
    let series = [
        Series::of("speed (km/h)", PALETTE[0], time, &kmh),
        Series::of("engine (100 rpm)", PALETTE[3], time, &krpm),
    ];
    charts::render(SIZE, |area| {
        charts::lines(
            area,
            Labels {
                title: "the car's speed and its engine's",
                x: "time (s)",
                y: "km/h; 100 rpm",
            },
            &series,
            1.0,
        )
    })
}

/// `car_path.png` (a driven car's trace only): the car's path on the road, seen from above,
/// between its lane lines (`lines`, offsets from the right lane's centre; none from a trace
/// without `road.json`).
fn car_path_png(columns: &Columns<'_>, lines: &[f64]) -> DrawResult<Vec<u8>> {
    let path: Vec<(f64, f64)> = columns
        .get("car_x_m")
        .into_iter()
        .zip(columns.get("car_y_m"))
        .collect();
    charts::render((1000, 480), |area| {
        charts::path(
            area,
            Labels {
                title: "the car's path on the road between its lane lines, from above",
                x: "along the road from the start (m)",
                y: "to the left of the right lane's centre (m)",
            },
            &path,
            3.5,
            lines,
        )
    })
}

/// `lever.png`: the gear lever's path in the gate plane.
fn lever_png(columns: &Columns<'_>) -> DrawResult<Vec<u8>> {
    let lever: Vec<(f64, f64)> = columns
        .get("lever_select_deg")
        .into_iter()
        .zip(columns.get("lever_shift_deg"))
        .collect();
    charts::render((700, 640), |area| {
        charts::path(
            area,
            Labels {
                title: "gear lever's path in the gate plane",
                x: "select angle (°, across the gate)",
                y: "shift angle (°, along a slot)",
            },
            &lever,
            2.0,
            &[],
        )
    })
}

/// Reads the trace in `dir`, draws every plot and writes them into `out` (created if missing);
/// the paths written, in [`plots`]'s order.
pub fn plot_trace(
    dir: &Path,
    out: &Path,
    limits: Option<&JointLimits>,
) -> Result<Vec<PathBuf>, PlotError> {
    let data = read_trace(dir)?;
    let files = plots(&data, limits)?;
    if out.exists() && !out.is_dir() {
        return Err(PlotError::file(out, "it is a file, not a folder"));
    }
    std::fs::create_dir_all(out)
        .map_err(|e| PlotError::file(out, format!("cannot create the folder: {e}")))?;
    let mut written = Vec::new();
    for file in files {
        let path = out.join(&file.name);
        std::fs::write(&path, &file.bytes)
            .map_err(|e| PlotError::file(&path, format!("cannot write it: {e}")))?;
        written.push(path);
    }
    Ok(written)
}
