//! The scenario file (`scenarios/runs/*.toml`, docs/scenario-file.md): what one run is made of.
//!
//! ```toml
//! cockpit = "../cockpit/compact_car.toml"
//! system = "../systems/cockpit.toml"       # its bindings come with it
//! [[command]]
//! name = "StartOff"
//! at_s = 0.0                               # optional
//! ```
//!
//! or `stream = "../streams/start_off.txt"` instead of the `[[command]]` tables. Optional, with
//! their defaults ([`Defaults`]): `disturbance` (none), `seed = 0`, `policy = "first"`
//! (`first | random | sensor`), `timing = "async"` (`async | ticks`), `plant = "physics"`
//! (`physics | kinematic`), `stop_after_s = 600.0`. Paths are
//! relative to the scenario file's folder (absolute paths are taken as they are). Every field
//! is checked where it is read, with a `file:line:col` error naming it and what it accepts
//! (codes in [`crate::diagnostic`]); the files the scenario names are read and checked by their
//! own loaders (their errors name their own files); every command must be one the system has
//! (a misspelt one gets the nearest name). The first error stops the loading.
//!
//! This module reads and checks; it runs nothing ([`crate::run`] does).

use crate::diagnostic::Code;
use crate::geometry::kinematic_geometry;
use chauffeur_diagnostics::{
    read_to_string_capped, toml_message, Diagnostic, Label, SourceFile, Span, MAX_SOURCE_BYTES,
};
use chauffeur_grammar::generator::{Config, FirstPolicy};
use chauffeur_grammar::system::{check_system_source, System, SystemGenerator, SystemIgnore};
use chauffeur_interpreter::exec::Timing;
use chauffeur_interpreter::plant::CockpitGeometry;
use chauffeur_interpreter::{bindings_of, BindingSet};
use chauffeur_physics::cockpit::{parse_cockpit, CockpitConfig, Gear};
use chauffeur_physics::disturbance::{
    parse_disturbance, read_disturbance_text, Disturbance, DisturbanceError,
};
use chauffeur_physics::robot::{load_kinematics, Kinematics};
use chauffeur_physics::vehicle::{RoadClass, RoadFeature, RoadSurface, VehicleSetup};
use serde::Deserialize;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// Every diagnostic of a scenario that cannot be run, each with the file it is about (the
/// scenario, its stream, or a file it names), in the order found.
pub type ScenarioErrors = Vec<(SourceFile, Diagnostic)>;

/// The step the disturbance is sampled at, s (1 kHz: the physics world's default step, and
/// finer than the closed loop's 2 ms one, which reads the sample nearest its time).
pub const DISTURBANCE_STEP_S: f64 = 0.001;

/// The longest run a scenario may ask for, s (a day).
pub const MAX_STOP_AFTER_S: f64 = 86_400.0;

/// What a scenario that leaves a field out gets (docs/scenario-file.md).
pub struct Defaults;

impl Defaults {
    /// The seed of the random policy and of the disturbance's road.
    pub const SEED: u64 = 0;
    /// The choice policy.
    pub const POLICY: PolicyKind = PolicyKind::First;
    /// The timing: each limb its own queue.
    pub const TIMING: Timing = Timing::Async;
    /// The plant: REEM-C in Rapier.
    pub const PLANT: PlantKind = PlantKind::Physics;
    /// The time limit, simulated s (ten minutes: the longest bundled run takes 79 s).
    pub const STOP_AFTER_S: f64 = 600.0;
}

/// The largest seed a scenario file can hold: TOML integers are signed 64-bit (the `--seed`
/// flag takes any `u64`).
pub const MAX_FILE_SEED: u64 = i64::MAX as u64;

/// How choices between a grammar's options are made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PolicyKind {
    /// Always the first option.
    First,
    /// Uniformly at random, from the scenario's seed.
    Random,
    /// The option the robot does best from where it is: reachable with the most joint margin,
    /// the least travel and the fewest re-grabs ([`crate::policy`]).
    Sensor,
}

impl PolicyKind {
    /// As written in the file and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            PolicyKind::First => "first",
            PolicyKind::Random => "random",
            PolicyKind::Sensor => "sensor",
        }
    }
}

/// What the commands drive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlantKind {
    /// The interpreter's ideal kinematic plant (no dynamics).
    Kinematic,
    /// REEM-C simulated in Rapier (the harness's physics plant).
    Physics,
}

impl PlantKind {
    /// As written in the file.
    pub fn as_str(self) -> &'static str {
        match self {
            PlantKind::Kinematic => "kinematic",
            PlantKind::Physics => "physics",
        }
    }
}

/// The word a timing is written as.
pub fn timing_name(timing: Timing) -> &'static str {
    match timing {
        Timing::Ticks => "ticks",
        Timing::Async => "async",
    }
}

/// One planner command of the scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioCommand {
    /// The command, one the system has.
    pub name: String,
    /// When it arrives, s; `None`: as soon as the previous command is done.
    pub at_s: Option<f64>,
}

/// A disturbance file, read and checked once, its road drawn with the scenario's seed. Its
/// text is kept, so that another seed draws it again without reading the file again.
#[derive(Debug)]
pub struct NamedDisturbance {
    path: PathBuf,
    text: String,
    seed: u64,
    disturbance: Disturbance,
}

impl NamedDisturbance {
    /// Reads the disturbance file `path` and draws its road with `seed`.
    pub fn load(path: &Path, seed: u64) -> Result<NamedDisturbance, DisturbanceError> {
        let text = read_disturbance_text(path)?;
        NamedDisturbance::parse(path, text, seed)
    }

    /// A disturbance's `text` (its file's, or a copy written for it: a sweep's scaled
    /// amplitudes), its errors placed in `path`, its road drawn with `seed`.
    pub fn parse(
        path: &Path,
        text: String,
        seed: u64,
    ) -> Result<NamedDisturbance, DisturbanceError> {
        let disturbance =
            parse_disturbance(&path.display().to_string(), &text, seed, DISTURBANCE_STEP_S)?;
        Ok(NamedDisturbance {
            path: path.to_path_buf(),
            text,
            seed,
            disturbance,
        })
    }

    /// The seed its road was drawn with.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The same text drawn with `seed` (itself, if it was drawn with it).
    fn drawn_with(self, seed: u64) -> Result<NamedDisturbance, DisturbanceError> {
        if seed == self.seed {
            Ok(self)
        } else {
            NamedDisturbance::parse(&self.path, self.text, seed)
        }
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The road and the loads, as drawn.
    pub fn disturbance(&self) -> &Disturbance {
        &self.disturbance
    }
}

/// Which disturbance [`Scenario::reseed`] draws with the new seed.
#[derive(Debug)]
// Made once per run and moved into the scenario: the size of the drawn variant costs nothing.
#[allow(clippy::large_enum_variant)]
pub enum Disturbed {
    /// The scenario's own, if it has one.
    Own,
    /// None: the car stands on a calm road.
    Calm,
    /// Another disturbance (drawn again if it was drawn with another seed).
    Other(NamedDisturbance),
}

/// The robot a cockpit names, its URDF read and checked once, at the scenario's loading: the
/// physics plant and the arms' IK both take it from here.
#[derive(Debug)]
pub struct Robot {
    /// The URDF file (resolved against the cockpit file's folder).
    pub urdf: PathBuf,
    /// The URDF as parsed (what Rapier builds the robot from).
    pub description: urdf_rs::Robot,
    /// Its kinematic tree (forward kinematics, the IK chains).
    pub kinematics: Kinematics,
}

/// A scenario, every file it names read and checked.
#[derive(Debug)]
pub struct Scenario {
    // What was read from the files: private, so that none can change without the rest (the
    // geometry and the robot follow from the cockpit; the disturbance is drawn with the seed).
    path: PathBuf,
    cockpit_path: PathBuf,
    cockpit: CockpitConfig,
    robot: Option<Robot>,
    geometry: CockpitGeometry,
    system: System,
    bindings: BindingSet,
    disturbance: Option<NamedDisturbance>,
    road: Option<Road>,
    seed: u64,
    inputs: Vec<PathBuf>,
    /// The choice policy.
    pub policy: PolicyKind,
    /// The timing.
    pub timing: Timing,
    /// The plant.
    pub plant: PlantKind,
    /// A run not finished by then fails, simulated s.
    pub stop_after_s: f64,
    /// The commands, in order (at least one).
    pub commands: Vec<ScenarioCommand>,
}

impl Scenario {
    /// The scenario file, as given.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The cockpit file.
    pub fn cockpit_path(&self) -> &Path {
        &self.cockpit_path
    }

    /// The cockpit.
    pub fn cockpit(&self) -> &CockpitConfig {
        &self.cockpit
    }

    /// The robot the cockpit names, if it names one.
    pub fn robot(&self) -> Option<&Robot> {
        self.robot.as_ref()
    }

    /// The cockpit's geometry, as the plants take it.
    pub fn geometry(&self) -> &CockpitGeometry {
        &self.geometry
    }

    /// The grammar system.
    pub fn system(&self) -> &System {
        &self.system
    }

    /// Its bindings.
    pub fn bindings(&self) -> &BindingSet {
        &self.bindings
    }

    /// Every file its loading read, in order: the scenario, its cockpit, the robot's URDF,
    /// the system, its grammars, its bindings, the disturbance, the stream. What a sweep's
    /// identity hashes: an edit to any of them is another sweep.
    pub fn inputs(&self) -> &[PathBuf] {
        &self.inputs
    }

    /// The seed of the random policy and of the disturbance.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The road the car drives, if the scenario simulates the car (a `[road]` table).
    pub fn road(&self) -> Option<&Road> {
        self.road.as_ref()
    }

    /// The same scenario with no car simulated: the controller alone, for a workload that
    /// measures it (the perf gate's cycle, the controller-cycle benchmark).
    pub fn without_road(mut self) -> Scenario {
        self.road = None;
        self
    }

    /// The disturbance, drawn with the scenario's seed, if the scenario names one.
    pub fn disturbance(&self) -> Option<&NamedDisturbance> {
        self.disturbance.as_ref()
    }

    /// The one way to change the seed or the disturbance: `disturbed` drawn with `seed` (the
    /// scenario's own disturbance from the text it was read from: no file is read again).
    /// On an error the scenario is as it was.
    pub fn reseed(&mut self, seed: u64, disturbed: Disturbed) -> Result<(), ScenarioErrors> {
        let placed = |e: DisturbanceError| vec![(e.file().clone(), e.diagnostic().clone())];
        let disturbance = match disturbed {
            Disturbed::Own if seed == self.seed => return Ok(()),
            Disturbed::Own => match &self.disturbance {
                Some(own) => Some(
                    NamedDisturbance::parse(&own.path, own.text.clone(), seed).map_err(placed)?,
                ),
                None => None,
            },
            Disturbed::Calm => None,
            Disturbed::Other(other) => Some(other.drawn_with(seed).map_err(placed)?),
        };
        self.disturbance = disturbance;
        self.seed = seed;
        // The road's roughness is drawn with the run's seed too.
        if let Some(road) = &mut self.road {
            road.vehicle.surface.seed = seed;
        }
        Ok(())
    }

    /// The same scenario with another seed (the `--seed` flag): its disturbance, if any,
    /// drawn again with it ([`Scenario::reseed`]).
    pub fn with_seed(mut self, seed: u64) -> Result<Scenario, ScenarioErrors> {
        self.reseed(seed, Disturbed::Own)?;
        Ok(self)
    }
}

/// Why a disturbance cannot drive a run that may last `stop_after_s`: it ends before then (a
/// run never reads past its disturbance's end; the car body would hold its last sample).
pub fn too_short(disturbance: &Disturbance, stop_after_s: f64) -> Option<String> {
    (disturbance.duration_s() + 1e-9 < stop_after_s).then(|| {
        format!(
            "the disturbance lasts {} s (its `duration_s`), less than the scenario's `stop_after_s` ({stop_after_s} s)",
            disturbance.duration_s()
        )
    })
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    cockpit: Spanned<String>,
    system: Spanned<String>,
    disturbance: Option<Spanned<String>>,
    seed: Option<Spanned<toml::Value>>,
    policy: Option<Spanned<String>>,
    timing: Option<Spanned<String>>,
    plant: Option<Spanned<String>>,
    stop_after_s: Option<Spanned<f64>>,
    command: Option<Vec<RawCommand>>,
    stream: Option<Spanned<String>>,
    road: Option<Spanned<RawRoad>>,
}

/// The `[road]` table: the road the car drives and how it starts on it.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRoad {
    lanes: Option<Spanned<toml::Value>>,
    lane_width_m: Option<Spanned<f64>>,
    slope_percent: Option<Spanned<f64>>,
    initial_speed_mps: Option<Spanned<f64>>,
    initial_gear: Option<Spanned<String>>,
    class: Option<Spanned<String>>,
    #[serde(default)]
    feature: Vec<Spanned<RawFeature>>,
}

/// A `[[road.feature]]` table: a pothole or a bump on the road.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFeature {
    kind: Spanned<String>,
    at_m: Spanned<f64>,
    length_m: Spanned<f64>,
    size_m: Spanned<f64>,
    lane: Option<Spanned<toml::Value>>,
    across: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCommand {
    name: Spanned<String>,
    at_s: Option<Spanned<f64>>,
}

fn span<T>(value: &Spanned<T>) -> Span {
    Span::new(value.span().start, value.span().end)
}

fn error(code: Code, at: Span, message: impl Into<String>, help: impl Into<String>) -> Diagnostic {
    Diagnostic::new(code, message, Label::new(at, "here")).with_help(help)
}

/// Reads a scenario file (at most [`MAX_SOURCE_BYTES`]) and everything it names.
pub fn load_scenario(path: &Path) -> Result<Scenario, ScenarioErrors> {
    let shown_path = path.display().to_string();
    match read_to_string_capped(path, MAX_SOURCE_BYTES) {
        Ok(text) => parse_scenario(path, &text),
        Err(e) => Err(vec![(
            SourceFile::new(shown_path, ""),
            error(
                Code::ScenarioCannotRead,
                Span::new(0, 0),
                format!("cannot read the scenario file: {e}"),
                "check the path; a scenario is UTF-8 TOML of at most 16 MiB",
            ),
        )]),
    }
}

/// Checks a scenario's text; `path` names it in messages and its folder is where the paths
/// it holds are resolved from. The files it names are read.
pub fn parse_scenario(path: &Path, text: &str) -> Result<Scenario, ScenarioErrors> {
    let file = SourceFile::new(path.display().to_string(), text);
    let here = |d: Diagnostic| vec![(file.clone(), d)];
    let raw = read_raw(&file)?;
    let base = path.parent().unwrap_or(Path::new("."));
    let seed = raw.seed.as_ref().map_or(Ok(Defaults::SEED), read_seed);
    let seed = seed.map_err(here)?;
    let policy = raw
        .policy
        .as_ref()
        .map_or(Ok(Defaults::POLICY), read_policy);
    let policy = policy.map_err(here)?;
    let timing = raw
        .timing
        .as_ref()
        .map_or(Ok(Defaults::TIMING), read_timing);
    let timing = timing.map_err(here)?;
    let plant = raw.plant.as_ref().map_or(Ok(Defaults::PLANT), read_plant);
    let plant = plant.map_err(here)?;
    let stop_after_s = match &raw.stop_after_s {
        Some(value) => read_number(
            "stop_after_s",
            value,
            |v| v > 0.0 && v <= MAX_STOP_AFTER_S,
            "a duration above 0 and at most 86400 s",
            "600.0",
        )
        .map_err(here)?,
        None => Defaults::STOP_AFTER_S,
    };
    // The commands' shape before any file is read: one of the two ways, times in order.
    let inline = inline_commands(&raw, stop_after_s).map_err(here)?;
    let cockpit_path = base.join(raw.cockpit.get_ref());
    let cockpit_text = read_named(&file, &raw.cockpit, &cockpit_path, "the cockpit file")?;
    let cockpit = parse_cockpit(&cockpit_path.display().to_string(), &cockpit_text)
        .map_err(|e| vec![(e.file().clone(), e.diagnostic().clone())])?;
    let robot = read_robot(&cockpit)?;
    // Only where the scenario writes `plant = "physics"`: the default can be overridden (`run
    // --plant kinematic`, a sweep's `plant`), and the run refuses the physics plant without a
    // robot itself (`H008` too).
    if let (None, Some(written), PlantKind::Physics) = (&robot, &raw.plant, plant) {
        let at = span(written);
        return Err(here(error(
            Code::PlantNeedsRobot,
            at,
            format!(
                "the physics plant seats a robot, and the cockpit `{}` names none",
                cockpit_path.display()
            ),
            "add `robot = \"../robot/reemc.urdf\"` to the cockpit file, or give the scenario `plant = \"kinematic\"`",
        )));
    }
    let geometry = kinematic_geometry(&cockpit).map_err(|why| {
        here(error(
            Code::PlantCannotTake,
            span(&raw.cockpit),
            why.to_string(),
            "give the three pedals the same `arm_length_m` and `arm_angle_rad`, or wait for the physics plant",
        ))
    })?;
    let (system_path, system, bindings) = read_system(&file, &raw.system, base)?;
    let disturbance = match &raw.disturbance {
        Some(field) => Some(read_scenario_disturbance(
            &file,
            field,
            base,
            seed,
            stop_after_s,
        )?),
        None => None,
    };
    let commands = read_commands(&file, inline, raw.stream.as_ref(), base, &system)?;
    let road = raw.road.as_ref().map(|r| read_road(r, seed));
    let road = road.transpose().map_err(here)?;
    let mut inputs = vec![path.to_path_buf(), cockpit_path.clone()];
    inputs.extend(robot.as_ref().map(|r| r.urdf.clone()));
    inputs.push(system_path.clone());
    inputs.extend(system.grammar_files().iter().cloned());
    inputs.extend(system.bindings_path().map(Path::to_path_buf));
    inputs.extend(disturbance.as_ref().map(|d| d.path.clone()));
    inputs.extend(raw.stream.as_ref().map(|s| base.join(s.get_ref())));
    Ok(Scenario {
        inputs,
        path: path.to_path_buf(),
        cockpit_path,
        cockpit,
        robot,
        geometry,
        system,
        bindings,
        disturbance,
        road,
        seed,
        policy,
        timing,
        plant,
        stop_after_s,
        commands,
    })
}

/// The `[[command]]` tables, read (`None`: the commands are in a stream); refused if both
/// ways or neither are given.
fn inline_commands(
    raw: &RawScenario,
    stop_after_s: f64,
) -> Result<Option<Vec<(ScenarioCommand, Span)>>, Diagnostic> {
    Ok(match (&raw.command, &raw.stream) {
        (Some(_), Some(stream)) => {
            return Err(error(
                Code::ScenarioShape,
                span(stream),
                "both `stream` and `[[command]]` are given",
                "give the commands one way: a `stream` file or `[[command]]` tables",
            ))
        }
        (None, None) => {
            return Err(error(
                Code::ScenarioShape,
                Span::new(0, 0),
                "no commands: neither `stream` nor `[[command]]` is given",
                "add `[[command]]` tables (`name`, optional `at_s`) or `stream = \"FILE\"`",
            ))
        }
        (Some(commands), None) => Some(read_inline(commands, stop_after_s)?),
        (None, Some(_)) => None,
    })
}

/// The scenario's TOML in its expected shape.
fn read_raw(file: &SourceFile) -> Result<RawScenario, ScenarioErrors> {
    let here = |d: Diagnostic| vec![(file.clone(), d)];
    let text = file.text();
    toml::from_str(text).map_err(|e| {
        let at = e
            .span()
            .map_or(Span::new(0, 0), |r| Span::new(r.start, r.end));
        let said = toml_message(e.message(), e.span(), text);
        let diagnostic = error(
            Code::ScenarioShape,
            at,
            said.message,
            Code::ScenarioShape.help(),
        );
        here(match said.note {
            Some(note) => diagnostic.with_note(note),
            None => diagnostic,
        })
    })
}

/// The robot the cockpit names, its URDF read and checked (none if it names none).
fn read_robot(cockpit: &CockpitConfig) -> Result<Option<Robot>, ScenarioErrors> {
    let Some(urdf) = &cockpit.robot_urdf else {
        return Ok(None);
    };
    let (description, kinematics) =
        load_kinematics(urdf).map_err(|e| vec![(e.file().clone(), e.diagnostic().clone())])?;
    Ok(Some(Robot {
        urdf: urdf.clone(),
        description,
        kinematics,
    }))
}

/// The system the scenario names at `field`, and its bindings (which a run needs).
fn read_system(
    file: &SourceFile,
    field: &Spanned<String>,
    base: &Path,
) -> Result<(PathBuf, System, BindingSet), ScenarioErrors> {
    let system_path = base.join(field.get_ref());
    let system_text = read_named(file, field, &system_path, "the system file")?;
    let system = check_system_source(
        SourceFile::new(system_path.display().to_string(), system_text),
        system_path.parent().unwrap_or(Path::new(".")),
    )
    .into_system()
    .map_err(|report| report.diagnostics().to_vec())?;
    let bindings = match bindings_of(&system) {
        Ok(Some(bindings)) => bindings,
        Ok(None) => {
            return Err(vec![(
                file.clone(),
                error(
                    Code::ScenarioSystem,
                    span(field),
                    format!(
                    "the system `{}` names no bindings: a run needs to know what its terminals do",
                    system_path.display()
                ),
                    "add `bindings = \"…\"` to the system file (docs/system-file.md)",
                ),
            )])
        }
        Err(errors) => return Err(errors),
    };
    Ok((system_path, system, bindings))
}

/// The disturbance the scenario names at `field`, drawn with `seed`; refused if it ends
/// before `stop_after_s`.
fn read_scenario_disturbance(
    file: &SourceFile,
    field: &Spanned<String>,
    base: &Path,
    seed: u64,
    stop_after_s: f64,
) -> Result<NamedDisturbance, ScenarioErrors> {
    let path = base.join(field.get_ref());
    let text = read_named(file, field, &path, "the disturbance file")?;
    let disturbance = NamedDisturbance::parse(&path, text, seed)
        .map_err(|e| vec![(e.file().clone(), e.diagnostic().clone())])?;
    if let Some(why) = too_short(disturbance.disturbance(), stop_after_s) {
        return Err(vec![(
            file.clone(),
            error(
                Code::DisturbanceTooShort,
                span(field),
                why,
                format!("give the disturbance `duration_s = {stop_after_s}` or more, or the scenario a shorter `stop_after_s`"),
            ),
        )]);
    }
    Ok(disturbance)
}

/// The commands: the `[[command]]` tables read already (`inline`), or the stream file's;
/// each one the system has, at least one.
fn read_commands(
    file: &SourceFile,
    inline: Option<Vec<(ScenarioCommand, Span)>>,
    stream: Option<&Spanned<String>>,
    base: &Path,
    system: &System,
) -> Result<Vec<ScenarioCommand>, ScenarioErrors> {
    let here = |d: Diagnostic| vec![(file.clone(), d)];
    let mut known = KnownCommands::new(system);
    Ok(match (inline, stream) {
        (Some(commands), _) => {
            for (command, at) in &commands {
                known.check(&command.name).map_err(|(message, help)| {
                    here(error(Code::UnknownCommand, *at, message, help))
                })?;
            }
            if commands.is_empty() {
                return Err(here(error(
                    Code::EmptyCommands,
                    Span::new(0, 0),
                    "`[[command]]` is given but holds no command",
                    "add at least one `[[command]]` with a `name`",
                )));
            }
            commands.into_iter().map(|(c, _)| c).collect()
        }
        (None, Some(stream)) => {
            let stream_path = base.join(stream.get_ref());
            let stream_text = read_named(file, stream, &stream_path, "the stream file")?;
            let stream_file = SourceFile::new(stream_path.display().to_string(), stream_text);
            let commands = read_stream(stream_file.text());
            if commands.is_empty() {
                return Err(here(error(
                    Code::EmptyCommands,
                    span(stream),
                    format!("the stream `{}` holds no command", stream_path.display()),
                    "a stream holds commands separated by whitespace; `#` starts a comment",
                )));
            }
            let mut read = Vec::with_capacity(commands.len());
            for (name, at) in commands {
                known.check(name).map_err(|(message, help)| {
                    vec![(
                        stream_file.clone(),
                        error(Code::UnknownCommand, at, message, help),
                    )]
                })?;
                read.push(ScenarioCommand {
                    name: name.to_string(),
                    at_s: None,
                });
            }
            read
        }
        (None, None) => Vec::new(),
    })
}

/// Reads a file the scenario names at `field`; an unreadable one is the scenario's error, at
/// the field.
fn read_named(
    scenario: &SourceFile,
    field: &Spanned<String>,
    path: &Path,
    what: &str,
) -> Result<String, ScenarioErrors> {
    read_to_string_capped(path, MAX_SOURCE_BYTES).map_err(|e| {
        vec![(
            scenario.clone(),
            error(
                Code::ScenarioCannotRead,
                span(field),
                format!("cannot read {what} `{}`: {e}", path.display()),
                "paths are relative to the scenario file's folder",
            ),
        )]
    })
}

/// The road a scenario's car drives (its `[road]` table): the lanes, and the car set on it.
#[derive(Debug, Clone, PartialEq)]
pub struct Road {
    /// How many lanes, 1 to 4; the car starts centred in the rightmost.
    pub lanes: u32,
    /// Each lane's width, m.
    pub lane_width_m: f64,
    /// The car, the slope and the start.
    pub vehicle: VehicleSetup,
}

impl Road {
    /// The lanes and width a `[road]` table gets when it says nothing of them: two lanes of
    /// 3.5 m (a European main road's: the EU's TERN guidelines give 3.5 to 3.75 m).
    pub const DEFAULT_LANES: u32 = 2;
    /// See [`Road::DEFAULT_LANES`].
    pub const DEFAULT_LANE_WIDTH_M: f64 = 3.5;
    /// The most potholes and bumps a road may list: each is looked at for every point of the
    /// road's heightfield near it.
    pub const MAX_FEATURES: usize = 100;
}

/// The `[road]` table, each field checked where it is read; `seed` draws its roughness.
fn read_road(raw: &Spanned<RawRoad>, seed: u64) -> Result<Road, Diagnostic> {
    let road = raw.get_ref();
    let lanes = match &road.lanes {
        None => Road::DEFAULT_LANES,
        Some(value) => match value.get_ref() {
            toml::Value::Integer(n) if (1..=4).contains(n) => *n as u32,
            other => {
                return Err(error(
                    Code::ScenarioOutOfRange,
                    span(value),
                    format!("`lanes` is {other}, expected a whole number from 1 to 4"),
                    "e.g. `lanes = 2`",
                ))
            }
        },
    };
    let number =
        |field: &str, value: &Option<Spanned<f64>>, lo: f64, hi: f64, unit: &str, default: f64| {
            value.as_ref().map_or(Ok(default), |v| {
                read_number(
                    field,
                    v,
                    |x| (lo..=hi).contains(&x),
                    &format!("{unit} from {lo} to {hi}"),
                    &format!("{default:?}"),
                )
            })
        };
    let lane_width_m = number(
        "lane_width_m",
        &road.lane_width_m,
        2.5,
        4.5,
        "a width in m",
        Road::DEFAULT_LANE_WIDTH_M,
    )?;
    let [(_, slope_lo, slope_hi), (_, speed_lo, speed_hi)] = VehicleSetup::RANGES;
    let slope_percent = number(
        "slope_percent",
        &road.slope_percent,
        slope_lo,
        slope_hi,
        "a slope in %",
        0.0,
    )?;
    let initial_speed_mps = number(
        "initial_speed_mps",
        &road.initial_speed_mps,
        speed_lo,
        speed_hi,
        "a speed in m/s",
        0.0,
    )?;
    let initial_gear = match &road.initial_gear {
        None => Gear::Neutral,
        Some(word) => match word.get_ref().as_str() {
            "N" => Gear::Neutral,
            "1" => Gear::First,
            "2" => Gear::Second,
            "3" => Gear::Third,
            "4" => Gear::Fourth,
            "5" => Gear::Fifth,
            "R" => Gear::Reverse,
            _ => return Err(unknown_word("initial_gear", word, "`N`, `1` to `5` or `R`")),
        },
    };
    let surface = read_surface(road, lanes, lane_width_m, seed)?;
    let vehicle = VehicleSetup {
        initial_speed_mps,
        slope_percent,
        initial_gear,
        surface,
        ..VehicleSetup::compact_car_at_rest()
    };
    if let Some(why) = vehicle.engine_cannot_follow() {
        let at = road.initial_gear.as_ref().map_or(span(raw), span);
        return Err(error(
            Code::ScenarioOutOfRange,
            at,
            format!("`initial_gear` {} at {initial_speed_mps} m/s: {why}", initial_gear.name()),
            "give a gear whose engine speed at that speed is within the engine's range, or `initial_gear = \"N\"`",
        ));
    }
    Ok(Road {
        lanes,
        lane_width_m,
        vehicle,
    })
}

/// The `[road]` table's surface: its `class` (A unless given; `smooth` the plane) and its
/// features (at most [`Road::MAX_FEATURES`]), drawn with `seed`.
fn read_surface(
    road: &RawRoad,
    lanes: u32,
    lane_width_m: f64,
    seed: u64,
) -> Result<RoadSurface, Diagnostic> {
    let class = match &road.class {
        None => Some(RoadClass::A),
        Some(word) if word.get_ref() == "smooth" => None,
        Some(word) => Some(RoadClass::from_letter(word.get_ref()).ok_or_else(|| {
            unknown_word("class", word, "an ISO 8608 class `A` to `E`, or `smooth`")
        })?),
    };
    if let Some(extra) = road.feature.get(Road::MAX_FEATURES) {
        return Err(error(
            Code::ScenarioOutOfRange,
            span(extra),
            format!(
                "more than {} `[[road.feature]]` tables, expected at most {}",
                Road::MAX_FEATURES,
                Road::MAX_FEATURES
            ),
            "a road of potholes and bumps everywhere is a rough road: give it a `class`",
        ));
    }
    let features = road
        .feature
        .iter()
        .map(|f| read_feature(f, lanes, lane_width_m))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(RoadSurface {
        class,
        seed,
        features,
    })
}

/// A `[[road.feature]]` table on a road of `lanes` lanes `lane_width_m` wide, each field
/// checked where it is read.
fn read_feature(
    raw: &Spanned<RawFeature>,
    lanes: u32,
    lane_width_m: f64,
) -> Result<RoadFeature, Diagnostic> {
    let f = raw.get_ref();
    let sign = match f.kind.get_ref().as_str() {
        "pothole" => -1.0,
        "bump" => 1.0,
        _ => return Err(unknown_word("feature.kind", &f.kind, "`pothole` or `bump`")),
    };
    let number = |field: &str, value: &Spanned<f64>, lo: f64, hi: f64, example: &str| {
        read_number(
            field,
            value,
            |x| (lo..=hi).contains(&x),
            &format!("m from {lo} to {hi}"),
            example,
        )
    };
    let at_m = number("feature.at_m", &f.at_m, 0.0, 10_000.0, "30.0")?;
    let length_m = number("feature.length_m", &f.length_m, 0.1, 10.0, "0.6")?;
    let size_m = number("feature.size_m", &f.size_m, 0.005, 0.3, "0.05")?;
    let lane = match &f.lane {
        None => 1,
        Some(value) => match value.get_ref() {
            toml::Value::Integer(n) if (1..=i64::from(lanes)).contains(n) => *n as u32,
            other => {
                return Err(error(
                    Code::ScenarioOutOfRange,
                    span(value),
                    format!("`feature.lane` is {other}, expected a lane of the road, 1 to {lanes}"),
                    "lanes count from 1, the rightmost",
                ))
            }
        },
    };
    // The lane's centre, and which half of it: the right wheels' track, the left's, or both.
    let centre = f64::from(lane - 1) * lane_width_m;
    let half = lane_width_m / 2.0;
    let (from_offset_m, to_offset_m) = match &f.across {
        None => (centre - half, centre + half),
        Some(word) => match word.get_ref().as_str() {
            "both" => (centre - half, centre + half),
            "right" => (centre - half, centre),
            "left" => (centre, centre + half),
            _ => {
                return Err(unknown_word(
                    "feature.across",
                    word,
                    "`right`, `left` or `both`",
                ))
            }
        },
    };
    Ok(RoadFeature {
        at_m,
        length_m,
        height_m: sign * size_m,
        from_offset_m,
        to_offset_m,
    })
}

/// A number field checked where it is read.
fn read_number(
    field: &str,
    value: &Spanned<f64>,
    accepts: impl Fn(f64) -> bool,
    expected: &str,
    example: &str,
) -> Result<f64, Diagnostic> {
    chauffeur_diagnostics::checked_number(
        Code::ScenarioOutOfRange,
        field,
        *value.get_ref(),
        span(value),
        accepts,
        expected,
        example,
    )
}

fn read_seed(value: &Spanned<toml::Value>) -> Result<u64, Diagnostic> {
    let expected = format!("a whole number from 0 to {MAX_FILE_SEED}");
    let out_of_range = |shown: String| {
        error(
            Code::ScenarioOutOfRange,
            span(value),
            format!("`seed` is {shown}, expected {expected}"),
            "e.g. `seed = 1` (the `--seed` flag takes any 64-bit seed)",
        )
    };
    match value.get_ref() {
        toml::Value::Integer(n) => u64::try_from(*n).map_err(|_| out_of_range(n.to_string())),
        toml::Value::Float(x) => Err(out_of_range(chauffeur_diagnostics::shown_number(*x))),
        other => Err(error(
            Code::ScenarioShape,
            span(value),
            format!("`seed` is {}, expected {expected}", kind_of(other)),
            "e.g. `seed = 1`",
        )),
    }
}

fn kind_of(value: &toml::Value) -> &'static str {
    match value {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) => "an integer",
        toml::Value::Float(_) => "a float",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Datetime(_) => "a date",
        toml::Value::Array(_) => "an array",
        toml::Value::Table(_) => "a table",
    }
}

fn unknown_word(field: &str, value: &Spanned<String>, accepted: &str) -> Diagnostic {
    error(
        Code::ScenarioUnknownValue,
        span(value),
        format!(
            "`{field}` is \"{}\", expected {accepted}",
            value.get_ref().escape_debug()
        ),
        Code::ScenarioUnknownValue.help(),
    )
}

fn read_policy(value: &Spanned<String>) -> Result<PolicyKind, Diagnostic> {
    match value.get_ref().as_str() {
        "first" => Ok(PolicyKind::First),
        "random" => Ok(PolicyKind::Random),
        "sensor" => Ok(PolicyKind::Sensor),
        _ => Err(unknown_word(
            "policy",
            value,
            "\"first\", \"random\" or \"sensor\"",
        )),
    }
}

fn read_timing(value: &Spanned<String>) -> Result<Timing, Diagnostic> {
    match value.get_ref().as_str() {
        "async" => Ok(Timing::Async),
        "ticks" => Ok(Timing::Ticks),
        _ => Err(unknown_word("timing", value, "\"async\" or \"ticks\"")),
    }
}

fn read_plant(value: &Spanned<String>) -> Result<PlantKind, Diagnostic> {
    match value.get_ref().as_str() {
        "kinematic" => Ok(PlantKind::Kinematic),
        "physics" => Ok(PlantKind::Physics),
        _ => Err(unknown_word("plant", value, "\"kinematic\" or \"physics\"")),
    }
}

/// The `[[command]]` tables: arrival times finite, within 0 and `stop_after_s`, and never
/// decreasing. Each with where its name is written.
fn read_inline(
    raw: &[RawCommand],
    stop_after_s: f64,
) -> Result<Vec<(ScenarioCommand, Span)>, Diagnostic> {
    let mut commands = Vec::with_capacity(raw.len());
    let mut previous: Option<(f64, Span)> = None;
    for command in raw {
        let at_s = match &command.at_s {
            Some(at) => {
                let value = read_number(
                    "command.at_s",
                    at,
                    |v| (0.0..=stop_after_s).contains(&v),
                    &format!(
                        "a time from 0 to `stop_after_s` ({} s)",
                        chauffeur_diagnostics::shown_number(stop_after_s)
                    ),
                    "0.0",
                )?;
                if let Some((before, before_at)) = previous {
                    if value < before {
                        return Err(Diagnostic::new(
                            Code::ScenarioOutOfRange,
                            format!(
                                "`command.at_s` is {}, earlier than the previous command's {} s; arrival times must not decrease",
                                chauffeur_diagnostics::shown_number(value),
                                chauffeur_diagnostics::shown_number(before)
                            ),
                            Label::new(span(at), "here"),
                        )
                        .with_secondary(Label::new(before_at, "the previous arrival"))
                        .with_help("order the `[[command]]` tables by `at_s`"));
                    }
                }
                previous = Some((value, span(at)));
                Some(value)
            }
            None => None,
        };
        commands.push((
            ScenarioCommand {
                name: command.name.get_ref().clone(),
                at_s,
            },
            span(&command.name),
        ));
    }
    Ok(commands)
}

/// The commands of a stream file, each with where it is written: words separated by
/// whitespace, a `#` starting a comment to the end of its line (as `chauffeur generate` reads
/// `--commands` and standard input; its reader is private to the binary, so this is the same
/// rule written again).
pub fn read_stream(text: &str) -> Vec<(&str, Span)> {
    let mut commands = Vec::new();
    let mut line_start = 0;
    for line in text.split_inclusive('\n') {
        let content = line.split('#').next().unwrap_or("");
        let mut offset = 0;
        for word in content.split_whitespace() {
            // `split_whitespace` yields subslices of `content`: find each after the last.
            let at = content[offset..].find(word).map_or(offset, |i| offset + i);
            offset = at + word.len();
            commands.push((
                word,
                Span::new(line_start + at, line_start + at + word.len()),
            ));
        }
        line_start += line.len();
    }
    commands
}

/// Which names are commands of the system, asked of the system's generator itself (a name is
/// unknown when a fresh generator ignores it as an unknown command), remembered by name.
struct KnownCommands<'s> {
    generator: Option<SystemGenerator<'s, FirstPolicy>>,
    planner: Vec<String>,
    seen: HashMap<String, bool>,
}

impl<'s> KnownCommands<'s> {
    fn new(system: &'s System) -> KnownCommands<'s> {
        let generator = SystemGenerator::new(system, Config::default(), FirstPolicy).ok();
        let planner = generator
            .as_ref()
            .map(SystemGenerator::planner_commands)
            .unwrap_or_default();
        KnownCommands {
            generator,
            planner,
            seen: HashMap::new(),
        }
    }

    /// `Ok` for a command of the system, else the message (with the nearest name) and help.
    fn check(&mut self, name: &str) -> Result<(), (String, String)> {
        let known = match self.seen.get(name) {
            Some(&known) => known,
            None => {
                let known = match &mut self.generator {
                    Some(generator) => {
                        let fresh = generator.snapshot();
                        let reaction = generator.react(name);
                        generator.restore(&fresh);
                        // A bound exceeded is not an unknown name: the run will say it.
                        !matches!(reaction, Ok(r) if r.reason() == Some(&SystemIgnore::UnknownCommand))
                    }
                    None => self.planner.iter().any(|c| c == name),
                };
                self.seen.insert(name.to_string(), known);
                known
            }
        };
        if known {
            return Ok(());
        }
        let nearest = nearest(name, &self.planner);
        let message = match nearest {
            Some(near) => format!(
                "`{}` is not a command of the system; did you mean `{near}`?",
                name.escape_debug()
            ),
            None => format!("`{}` is not a command of the system", name.escape_debug()),
        };
        Err((
            message,
            format!("the system's commands are {}", self.planner.join(", ")),
        ))
    }
}

/// The name nearest `name` in edit distance (case ignored), if it is near enough to be a typo
/// of it: at most a third of the longer name's letters apart (and at least 1). Ties go to
/// the first in `names`.
fn nearest<'n>(name: &str, names: &'n [String]) -> Option<&'n str> {
    let lower: Vec<char> = name.to_lowercase().chars().collect();
    names
        .iter()
        .map(|candidate| {
            let other: Vec<char> = candidate.to_lowercase().chars().collect();
            (
                edit_distance(&lower, &other),
                lower.len().max(other.len()),
                candidate,
            )
        })
        .filter(|&(distance, longer, _)| distance <= (longer / 3).max(1))
        .min_by_key(|&(distance, _, _)| distance)
        .map(|(_, _, candidate)| candidate.as_str())
}

/// Edit distance counting insertions, deletions, substitutions and swaps of two neighbours
/// (`Stpo` is one edit from `Stop`): the optimal-string-alignment distance.
fn edit_distance(a: &[char], b: &[char]) -> usize {
    let width = b.len() + 1;
    let mut d = vec![0usize; (a.len() + 1) * width];
    for i in 0..=a.len() {
        d[i * width] = i;
    }
    for (j, cell) in d.iter_mut().enumerate().take(width) {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[(i - 1) * width + j] + 1)
                .min(d[i * width + j - 1] + 1)
                .min(d[(i - 1) * width + j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[(i - 2) * width + j - 2] + 1);
            }
            d[i * width + j] = best;
        }
    }
    d[a.len() * width + b.len()]
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn the_nearest_name_is_a_typo_away_or_none() {
        let names: Vec<String> = ["StartOff", "Accelerate", "Stop", "Park"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        // (typed, suggested)
        let table: &[(&str, Option<&str>)] = &[
            ("Acelerate", Some("Accelerate")),
            ("startoff", Some("StartOff")),
            ("Stpo", Some("Stop")),
            ("Prak", Some("Park")),
            ("Fly", None),
            ("", None),
        ];
        for &(typed, suggested) in table {
            assert_eq!(nearest(typed, &names), suggested, "{typed}");
        }
    }

    #[test]
    fn a_stream_is_words_with_their_places_and_comments_dropped() {
        let text = "# a comment\nStartOff  Accelerate # and\n\tStop\n";
        let words: Vec<(&str, usize, usize)> = read_stream(text)
            .into_iter()
            .map(|(w, s)| (w, s.range().start, s.range().end))
            .collect();
        assert_eq!(
            words,
            vec![
                ("StartOff", 12, 20),
                ("Accelerate", 22, 32),
                ("Stop", 40, 44)
            ]
        );
        assert_eq!(&text[40..44], "Stop");
    }
}
