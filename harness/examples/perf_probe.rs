//! The workloads of the instruction-count performance gate (`.ci/perf-gate`), as one program
//! valgrind can count (one whole-program build for the gate, not one per crate). Only the
//! `measured_*` functions are counted (callgrind's `--toggle-collect`), so loading files and
//! building streams do not count unless the mode says so.
//!
//! - `perf_probe cached`: the grammar's `cycle` benchmark — 10,000 valid wheel commands played
//!   10 times on a warm generator; `perf_probe uncached`: played once on a fresh one;
//! - `perf_probe step`: 100 steps of the full seated world as the closed loop runs it
//!   (`WorldConfig::closed_loop`): the bundled cockpit with every mechanism, both hands holding
//!   the rim, every body kept awake (as under a disturbance), after 200 steps to settle
//!   (`PROBE_STEPS=20000` makes a run long enough for `perf record`);
//! - `perf_probe cycle`: the controller cycle — lane_change's whole controller (reactions,
//!   scheduling, the executor and every execution module) on the kinematic plant, without its
//!   car, the `controller_cycle` benchmark's workload, once (the scenario loaded beforehand);
//! - `perf_probe scenario`: one short scenario end to end — `scenarios/runs/start_off.toml`
//!   read and checked from its files (cockpit, system and its grammars, bindings) and run on
//!   the kinematic plant, with its car on the road (`[road]`, class A): the car's 2 ms steps,
//!   five a control period, and the road's heightfields are most of its instructions (1,001 M
//!   against 91 M without the car; 768 M of them on a smooth road).

#[path = "../../grammar/benches/common.rs"]
mod common;

use chauffeur_grammar::generator::{Config, Generator, RandomPolicy};
use chauffeur_grammar::Grammar;
use chauffeur_harness::{load_scenario, run, PlantKind, RunOptions, Scenario};
use chauffeur_physics::cockpit::load_cockpit;
use chauffeur_physics::robot::load_kinematics;
use chauffeur_physics::world::{SeatedWorld, Side, WorldConfig, WorldError};
use common::{play, valid_stream, wheel, Step, POLICY_SEED};
use std::path::{Path, PathBuf};

#[inline(never)]
fn measured_cached(generator: &mut Generator<'_, RandomPolicy>, stream: &[Step]) -> usize {
    (0..10).map(|_| play(generator, stream)).sum()
}

#[inline(never)]
fn measured_uncached(grammar: &Grammar, stream: &[Step]) -> usize {
    let mut generator = Generator::new(grammar, Config::default(), RandomPolicy::new(POLICY_SEED))
        .expect("generator");
    play(&mut generator, stream)
}

fn grammar_cycle(cached: bool) -> Result<(), String> {
    let grammar = wheel();
    let stream = valid_stream(&grammar, 10_000, 7);
    let accepted = if cached {
        let mut generator =
            Generator::new(&grammar, Config::default(), RandomPolicy::new(POLICY_SEED))
                .map_err(|e| e.to_string())?;
        play(&mut generator, &stream);
        measured_cached(&mut generator, &stream)
    } else {
        measured_uncached(&grammar, &stream)
    };
    println!("{accepted} commands accepted");
    Ok(())
}

#[inline(never)]
fn measured_step(world: &mut SeatedWorld, steps: usize) -> Result<(), WorldError> {
    for _ in 0..steps {
        world.step()?;
    }
    Ok(())
}

fn world_steps() -> Result<(), Box<dyn std::error::Error>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let cockpit = load_cockpit(&root.join("scenarios/cockpit/compact_car.toml"))?;
    let (robot, kinematics) = load_kinematics(&root.join("scenarios/robot/reemc.urdf"))?;
    let mut world = SeatedWorld::new(&cockpit, &robot, &kinematics, &WorldConfig::closed_loop())?;
    for side in Side::ALL {
        world.grasp(side, SeatedWorld::seated_rim_angle(side))?;
    }
    for (_, body) in world.world.bodies.iter_mut() {
        body.activation_mut().time_until_sleep = f32::MAX;
    }
    for _ in 0..200 {
        world.step()?;
    }
    let steps = match std::env::var("PROBE_STEPS") {
        Ok(text) => text
            .parse()
            .map_err(|_| format!("PROBE_STEPS={text:?}: expected a whole number of steps"))?,
        Err(_) => 100,
    };
    measured_step(&mut world, steps)?;
    println!("ok");
    Ok(())
}

fn scenario_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios/runs")
        .join(name)
}

fn load(path: &Path) -> Result<Scenario, String> {
    let mut scenario = load_scenario(path).map_err(|errors| {
        let said: Vec<String> = errors.iter().map(|(f, d)| d.header(f)).collect();
        said.join("\n")
    })?;
    scenario.plant = PlantKind::Kinematic;
    Ok(scenario)
}

/// Runs a scenario with no output kept; whether it succeeded.
fn run_quietly(scenario: &Scenario) -> bool {
    let options = RunOptions {
        wall_time: false,
        ..RunOptions::default()
    };
    match run(scenario, &options, &mut std::io::sink(), &mut |_| {}) {
        Ok(outcome) => outcome.summary.success,
        Err(_) => false,
    }
}

#[inline(never)]
fn measured_cycle(scenario: &Scenario) -> bool {
    run_quietly(scenario)
}

#[inline(never)]
fn measured_scenario(path: &Path) -> Result<bool, String> {
    Ok(run_quietly(&load(path)?))
}

fn closed_loop(mode: &str) -> Result<(), String> {
    let success = match mode {
        // The controller alone: without its car, whose steps would be most of the count.
        "cycle" => measured_cycle(&load(&scenario_path("lane_change.toml"))?.without_road()),
        _ => measured_scenario(&scenario_path("start_off.toml"))?,
    };
    if !success {
        return Err("the scenario did not succeed".into());
    }
    println!("ok");
    Ok(())
}

fn main() {
    let result = match std::env::args().nth(1).as_deref() {
        Some("cached") => grammar_cycle(true),
        Some("uncached") => grammar_cycle(false),
        Some("step") => world_steps().map_err(|e| e.to_string()),
        Some(mode @ ("cycle" | "scenario")) => closed_loop(mode),
        _ => {
            eprintln!("usage: perf_probe cached|uncached|step|cycle|scenario");
            std::process::exit(2);
        }
    };
    if let Err(why) = result {
        eprintln!("perf_probe: {why}");
        std::process::exit(1);
    }
}
