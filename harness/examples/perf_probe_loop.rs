//! Workloads of the instruction-count performance gate (`.ci/perf-gate`) over the closed loop,
//! as a program valgrind can count. Only the `measured_*` functions are counted (callgrind's
//! `--toggle-collect`), so loading files does not count unless the mode says so.
//!
//! - `perf_probe_loop cycle`: the controller cycle — lane_change's whole controller (reactions,
//!   scheduling, the executor and every execution module) on the kinematic plant, the
//!   `controller_cycle` benchmark's workload, once (the scenario loaded beforehand);
//! - `perf_probe_loop scenario`: one short scenario end to end — `scenarios/runs/start_off.toml`
//!   read and checked from its files (cockpit, system and its grammars, bindings) and run on
//!   the kinematic plant.

use chauffeur_harness::{load_scenario, run, PlantKind, RunOptions, Scenario};
use std::path::{Path, PathBuf};

fn scenario_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios/runs")
        .join(name)
}

fn load(path: &Path) -> Scenario {
    match load_scenario(path) {
        Ok(mut scenario) => {
            scenario.plant = PlantKind::Kinematic;
            scenario
        }
        Err(errors) => {
            for (file, diagnostic) in errors.iter() {
                eprintln!("{}", diagnostic.header(file));
            }
            std::process::exit(1);
        }
    }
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
fn measured_scenario(path: &Path) -> bool {
    run_quietly(&load(path))
}

fn main() {
    let success = match std::env::args().nth(1).as_deref() {
        Some("cycle") => measured_cycle(&load(&scenario_path("lane_change.toml"))),
        Some("scenario") => measured_scenario(&scenario_path("start_off.toml")),
        _ => {
            eprintln!("usage: perf_probe_loop cycle|scenario");
            std::process::exit(2);
        }
    };
    if !success {
        eprintln!("perf_probe_loop: the scenario did not succeed");
        std::process::exit(1);
    }
    println!("ok");
}
