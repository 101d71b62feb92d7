//! `exec`: the published lane change (`scenarios/streams/lane_change.txt`, the system's first
//! choice at every choice) executed on the kinematic plant at 100 Hz, in both timings: the
//! executor's own cost per control period (every running module, the comparisons, the
//! kinematic plant's advance), without the grammar reactions. Prints the simulated time and
//! the periods of each run; criterion measures whole runs.

mod common;

use chauffeur_grammar::generator::{Config, FirstPolicy};
use chauffeur_grammar::system::SystemGenerator;
use chauffeur_interpreter::exec::{execute, ExecConfig, Plan, PlannedTask, Timing};
use chauffeur_interpreter::plant::{KinematicConfig, KinematicPlant};
use chauffeur_interpreter::CockpitModel;
use common::cockpit;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::path::Path;

fn bench(c: &mut Criterion) {
    let (system, bindings) = cockpit();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let stream = std::fs::read_to_string(root.join("scenarios/streams/lane_change.txt"))
        .expect("the lane change stream");
    let mut generator =
        SystemGenerator::new(&system, Config::default(), FirstPolicy).expect("generator");
    let tasks: Vec<PlannedTask> = stream
        .lines()
        .map(|line| line.split('#').next().unwrap_or("").trim())
        .filter(|command| !command.is_empty())
        .map(|command| {
            let reaction = generator.react(command).expect("react");
            PlannedTask::from_reaction(&system, Some(command), &reaction)
        })
        .collect();
    let plan = Plan::new(&bindings, CockpitModel::default(), &tasks);
    let mut group = c.benchmark_group("exec");
    for (name, timing) in [
        ("lane_change_async", Timing::Async),
        ("lane_change_ticks", Timing::Ticks),
    ] {
        let config = ExecConfig {
            timing,
            ..ExecConfig::default()
        };
        let run = || {
            let mut plant = KinematicPlant::new(KinematicConfig::default());
            execute(&plan, &bindings, &mut plant, &config).expect("valid")
        };
        let report = run();
        let periods = (report.duration_s() / config.control_period_s).round() as u64;
        println!(
            "{name}: {} units, {:.2} s simulated, {periods} control periods, {} faults",
            plan.units().len(),
            report.duration_s(),
            report.faults.len()
        );
        group.throughput(Throughput::Elements(periods.max(1)));
        group.bench_function(name, |b| b.iter(run));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
