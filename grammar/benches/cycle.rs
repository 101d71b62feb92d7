//! `cycle`: 10,000 random valid commands on the wheel grammar, choose + update per command.
//!
//! Criterion measures whole passes (cached and uncached); per-command median and p99 are taken
//! from individually timed commands and printed as a table, because criterion summarises
//! iterations, not the spread inside one.

mod common;

use chauffeur_grammar::generator::{Config, Generator, RandomPolicy};
use common::{play, play_timed, quantile, valid_stream, wheel, POLICY_SEED};
use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};

const N_COMMANDS: usize = 10_000;

fn cycle(c: &mut Criterion) {
    let grammar = wheel();
    let stream = valid_stream(&grammar, N_COMMANDS, 7);
    let fresh = || {
        Generator::new(&grammar, Config::default(), RandomPolicy::new(POLICY_SEED))
            .expect("generator")
    };

    // Spread per command: the first (uncached) pass of fresh generators, then warm passes.
    let timer_cost = {
        let samples: Vec<u64> = (0..10_000)
            .map(|_| {
                let start = std::time::Instant::now();
                start.elapsed().as_nanos() as u64
            })
            .collect();
        quantile(&samples, 0.5)
    };
    let mut first_pass = Vec::new();
    let mut cold_first = Vec::new();
    let mut cold_20 = Vec::new();
    for _ in 0..5 {
        let times = play_timed(&mut fresh(), &stream);
        cold_first.push(times[0]);
        cold_20.push(times[..20].iter().sum::<u64>());
        first_pass.extend(times);
    }
    let mut generator = fresh();
    play(&mut generator, &stream);
    let mut cached = Vec::new();
    for _ in 0..20 {
        cached.extend(play_timed(&mut generator, &stream));
    }
    let stats = generator.cache_stats();
    println!();
    println!("cycle: {N_COMMANDS} valid commands on the wheel grammar (timer cost {timer_cost} ns included)");
    println!("  pass            median    p99       max");
    for (name, times) in [("first/uncached", &first_pass), ("cached", &cached)] {
        println!(
            "  {name:<15} {:>6} ns {:>6} ns {:>6} ns",
            quantile(times, 0.5),
            quantile(times, 0.99),
            quantile(times, 1.0)
        );
    }
    println!(
        "  cold start (fresh generator): first command {} ns, first 20 commands {} ns in all (median of 5)",
        quantile(&cold_first, 0.5),
        quantile(&cold_20, 0.5)
    );
    println!(
        "  cache after the stream: {} states ({} with tables), {} forms, ~{} KiB, {} clears",
        stats.states,
        stats.tables,
        stats.forms,
        stats.approx_bytes / 1024,
        stats.clears
    );

    let mut group = c.benchmark_group("cycle");
    group.throughput(Throughput::Elements(N_COMMANDS as u64));
    group.bench_function("cached_10k", |b| b.iter(|| play(&mut generator, &stream)));
    group.bench_function("uncached_10k", |b| {
        b.iter_batched(fresh, |mut g| play(&mut g, &stream), BatchSize::SmallInput)
    });
    group.finish();
}

criterion_group!(benches, cycle);
criterion_main!(benches);
