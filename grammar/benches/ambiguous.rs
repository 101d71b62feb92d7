//! `ambiguous`: a grammar whose states grow to thousands of forms.
//!
//! `S -> Go S | Go S X | End`: after n `Go` commands the state holds the 2n + 2 distinct forms
//! `S X^j`/`Go S X^j` while the number of derivations is 2^n. Every command makes a new state,
//! so nothing is cached: this measures the update itself. The table shows time per command and
//! forms per state as n grows; the work must follow the forms (linear in n here, so about
//! constant time per form) and never the derivations (2^n).

mod common;

use chauffeur_grammar::generator::{Config, FirstPolicy, Generator};
use common::ambiguous;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::time::Instant;

/// Runs `n` `Go` commands, returning the time of each of the last `window` and the forms then.
fn advance(n: usize, window: usize) -> (Vec<f64>, usize, chauffeur_grammar::generator::CacheStats) {
    let grammar = ambiguous();
    let go = grammar.command("Go").expect("Go");
    let mut generator =
        Generator::new(&grammar, Config::default(), FirstPolicy).expect("generator");
    let mut times = Vec::new();
    for idx in 0..n {
        let start = Instant::now();
        let reaction = generator.react(go).expect("react");
        let elapsed = start.elapsed().as_secs_f64();
        assert!(reaction.is_accepted());
        if idx + window >= n {
            times.push(elapsed);
        }
    }
    (times, generator.n_forms(), generator.cache_stats())
}

fn ambiguous_growth(c: &mut Criterion) {
    println!();
    println!("ambiguous: time per command as the state grows (mean of the last 10 commands)");
    println!("  commands  forms/state  log2(derivations)  µs/command  ns/form  cache KiB  clears");
    for n in [10, 30, 100, 300, 1000, 3000] {
        let (times, forms, stats) = advance(n, 10);
        let mean = times.iter().sum::<f64>() / times.len() as f64;
        println!(
            "  {n:>8}  {forms:>11}  {n:>17}  {:>10.2}  {:>7.1}  {:>9}  {:>6}",
            mean * 1e6,
            mean * 1e9 / forms as f64,
            stats.approx_bytes / 1024,
            stats.clears
        );
    }
    let mut group = c.benchmark_group("ambiguous");
    group.sample_size(10);
    for n in [100, 300, 1000] {
        group.bench_with_input(BenchmarkId::new("run_of_go", n), &n, |b, &n| {
            b.iter(|| advance(n, 1))
        });
    }
    group.finish();
}

criterion_group!(benches, ambiguous_growth);
criterion_main!(benches);
