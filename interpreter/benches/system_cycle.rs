//! `system_cycle`: one task command through the whole cockpit — central grammar, feasibility
//! search, components, tick scheduling and the discrete model — on random valid streams.
//! Per-command median and p99 are printed; criterion measures whole streams.

mod common;

use chauffeur_grammar::generator::{Config, RandomPolicy};
use chauffeur_grammar::system::{System, SystemGenerator};
use chauffeur_interpreter::{BindingSet, CockpitModel, Referee};
use common::{cockpit, quantile};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use std::time::Instant;

const N_COMMANDS: usize = 2_000;
const POLICY_SEED: u64 = 11;

/// A stream of task commands each valid where it stands (for the policy seeded POLICY_SEED);
/// when nothing is valid any more the drive starts over ("" marks the restart).
fn valid_stream(system: &System) -> Vec<String> {
    let mut generator =
        SystemGenerator::new(system, Config::default(), RandomPolicy::new(POLICY_SEED))
            .expect("generator");
    let start = generator.snapshot();
    let commands = generator.planner_commands();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut stream = Vec::new();
    while stream.iter().filter(|c: &&String| !c.is_empty()).count() < N_COMMANDS {
        let here = generator.snapshot();
        let valid: Vec<&String> = commands
            .iter()
            .filter(|c| {
                let ok = generator.react(c).expect("react").is_accepted();
                generator.restore(&here);
                ok
            })
            .collect();
        if valid.is_empty() {
            generator.restore(&start);
            stream.push(String::new());
            continue;
        }
        let command = valid[rng.random_range(0..valid.len())].clone();
        generator.react(&command).expect("react");
        stream.push(command);
    }
    stream
}

/// Plays the stream once; returns the time of each command in nanoseconds.
fn play(
    bindings: &BindingSet,
    generator: &mut SystemGenerator<'_, RandomPolicy>,
    stream: &[String],
    timed: bool,
) -> Vec<u64> {
    let start = generator.snapshot();
    *generator.policy_mut() = RandomPolicy::new(POLICY_SEED);
    let mut referee = Referee::new(bindings, CockpitModel::default());
    let mut times = Vec::with_capacity(stream.len());
    for command in stream {
        if command.is_empty() {
            generator.restore(&start);
            referee.set_model(CockpitModel::default());
            continue;
        }
        let begin = timed.then(Instant::now);
        let reaction = generator.react(command).expect("react");
        let (ticks, violations) = referee.apply(Some(command), reaction.emitted());
        std::hint::black_box((&ticks, &violations));
        if let Some(begin) = begin {
            times.push(begin.elapsed().as_nanos() as u64);
        }
        assert!(reaction.is_accepted() && violations.is_empty());
    }
    generator.restore(&start);
    times
}

fn system_cycle(c: &mut Criterion) {
    let (system, bindings) = cockpit();
    let stream = valid_stream(&system);
    let mut generator =
        SystemGenerator::new(&system, Config::default(), RandomPolicy::new(POLICY_SEED))
            .expect("generator");
    let first = play(&bindings, &mut generator, &stream, true);
    let mut warm = Vec::new();
    for _ in 0..5 {
        warm.extend(play(&bindings, &mut generator, &stream, true));
    }
    println!();
    println!("system_cycle: {N_COMMANDS} valid task commands on the cockpit (central + components + ticks + model)");
    println!("  pass            median      p99       max");
    for (name, times) in [("first/uncached", &first), ("warm", &warm)] {
        println!(
            "  {name:<15} {:>7.2} µs {:>7.2} µs {:>8.2} µs",
            quantile(times, 0.5) as f64 / 1e3,
            quantile(times, 0.99) as f64 / 1e3,
            quantile(times, 1.0) as f64 / 1e3
        );
    }
    let mut group = c.benchmark_group("system_cycle");
    group.throughput(Throughput::Elements(N_COMMANDS as u64));
    group.sample_size(20);
    group.bench_function("warm_2k", |b| {
        b.iter(|| play(&bindings, &mut generator, &stream, false))
    });
    group.finish();
}

criterion_group!(benches, system_cycle);
criterion_main!(benches);
