//! The workload of the instruction-count performance gate (`.ci/perf-gate`): the `cycle`
//! benchmark's 10,000 valid wheel commands, as a program valgrind can count.
//!
//! `perf_probe cached` plays the stream 10 times on a warm generator; `perf_probe uncached`
//! plays it once on a fresh one. Only the functions `measured_cached` and `measured_uncached`
//! are counted (callgrind's `--toggle-collect`), so loading and stream building do not count.

#[path = "../benches/common.rs"]
mod common;

use chauffeur_grammar::generator::{Config, Generator, RandomPolicy};
use chauffeur_grammar::Grammar;
use common::{play, valid_stream, wheel, Step, POLICY_SEED};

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

fn main() {
    let grammar = wheel();
    let stream = valid_stream(&grammar, 10_000, 7);
    let accepted = match std::env::args().nth(1).as_deref() {
        Some("cached") => {
            let mut generator =
                Generator::new(&grammar, Config::default(), RandomPolicy::new(POLICY_SEED))
                    .expect("generator");
            play(&mut generator, &stream);
            measured_cached(&mut generator, &stream)
        }
        Some("uncached") => measured_uncached(&grammar, &stream),
        _ => {
            eprintln!("usage: perf_probe cached|uncached");
            std::process::exit(2);
        }
    };
    println!("{accepted} commands accepted");
}
