//! The controller cycle of `chauffeur run` (issue 10's cycle-time budget: the paper's
//! syntactic cycle within 10 ms; target p99 ≤ 1 ms): lane_change's whole controller — the
//! grammar system's reactions as commands arrive, scheduling, the executor and every
//! execution module — against the kinematic plant, with no output kept.
//!
//! - `controller_cycle/lane_change_run`: one whole scenario run;
//! - `controller_cycle/lane_change_per_cycle`: the same run's time divided by its control
//!   periods (the mean cycle; the summary's `controller_cycle_p99_us` gives the tail).
//!
//! Figures: harness/benches/README.md.

use chauffeur_harness::{load_scenario, run, RunOptions, Scenario};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

fn lane_change() -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/runs/lane_change.toml");
    match load_scenario(&path) {
        // The controller on the kinematic plant (the scenario's own is the physics plant),
        // without the car: the controller's own cost.
        Ok(mut scenario) => {
            scenario.plant = chauffeur_harness::PlantKind::Kinematic;
            scenario.without_road()
        }
        Err(errors) => panic!(
            "{}",
            errors
                .iter()
                .map(|(f, d)| d.header(f))
                .collect::<Vec<_>>()
                .join("\n")
        ),
    }
}

/// One run with no output kept; its simulated time, s.
fn run_once(scenario: &Scenario) -> f64 {
    let options = RunOptions {
        wall_time: false,
        ..RunOptions::default()
    };
    let outcome = run(scenario, &options, &mut std::io::sink(), &mut |_| {})
        .unwrap_or_else(|_| panic!("lane_change runs"));
    assert!(outcome.summary.success, "lane_change runs with no fault");
    outcome.summary.sim_s
}

fn controller_cycle(c: &mut Criterion) {
    let scenario = lane_change();
    let sim_s = run_once(&scenario);
    // One control period every 10 ms of simulated time, the first at 0.
    let periods = (sim_s / 0.01).round() as u32 + 1;
    let mut group = c.benchmark_group("controller_cycle");
    group.sample_size(20);
    group.bench_function("lane_change_run", |b| {
        b.iter(|| black_box(run_once(black_box(&scenario))))
    });
    group.bench_function("lane_change_per_cycle", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let start = Instant::now();
                black_box(run_once(black_box(&scenario)));
                total += start.elapsed() / periods;
            }
            total
        })
    });
    group.finish();
}

criterion_group!(benches, controller_cycle);
criterion_main!(benches);
