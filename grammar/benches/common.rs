//! Shared by the benchmarks and the instruction-count probe: the workloads themselves.

#![allow(dead_code)]

use chauffeur_grammar::generator::{Config, Generator, RandomPolicy};
use chauffeur_grammar::{check_text, Grammar, NonterminalId};
use rand::{Rng, SeedableRng};

/// The bundled wheel grammar.
pub fn wheel() -> Grammar {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenarios/grammars/wheel.cfg"
    );
    let text = std::fs::read_to_string(path).expect("scenarios/grammars/wheel.cfg");
    check_text("wheel.cfg", &text)
        .into_result()
        .unwrap_or_else(|e| panic!("{}", e.render()))
        .grammar
}

/// The seed of the choice policy in every workload.
pub const POLICY_SEED: u64 = 2026;

/// One step of a workload.
#[derive(Clone, Copy, Debug)]
pub enum Step {
    /// React to this command.
    Command(NonterminalId),
    /// The drive finished: start the next one (not counted as a command).
    Restart,
}

/// `n` commands, each drawn uniformly from those valid at that point, for a generator whose
/// policy is `RandomPolicy::new(POLICY_SEED)`: replayed with that policy, every one is accepted.
pub fn valid_stream(grammar: &Grammar, n: usize, seed: u64) -> Vec<Step> {
    let mut generator = Generator::new(grammar, Config::default(), RandomPolicy::new(POLICY_SEED))
        .expect("generator");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut stream = Vec::with_capacity(n + n / 4);
    let mut n_commands = 0;
    while n_commands < n {
        let valid = generator.valid_commands();
        if valid.is_empty() {
            // Only after Finish: start the next drive.
            generator.restart().expect("restart");
            stream.push(Step::Restart);
            continue;
        }
        let command = valid[rng.random_range(0..valid.len())];
        generator.react(command).expect("react");
        stream.push(Step::Command(command));
        n_commands += 1;
    }
    stream
}

/// Plays a stream on a generator from its start state, restarting where the stream did.
/// Returns the number of accepted commands.
pub fn play(generator: &mut Generator<'_, RandomPolicy>, stream: &[Step]) -> usize {
    *generator.policy_mut() = RandomPolicy::new(POLICY_SEED);
    generator.restart().expect("restart");
    let mut accepted = 0;
    for &step in stream {
        match step {
            Step::Command(command) => {
                let reaction = generator.react(command).expect("react");
                accepted += usize::from(reaction.is_accepted());
            }
            Step::Restart => generator.restart().expect("restart"),
        }
    }
    accepted
}

/// Like [`play`], timing every command on its own (nanoseconds, in stream order).
pub fn play_timed(generator: &mut Generator<'_, RandomPolicy>, stream: &[Step]) -> Vec<u64> {
    *generator.policy_mut() = RandomPolicy::new(POLICY_SEED);
    generator.restart().expect("restart");
    let mut times = Vec::with_capacity(stream.len());
    for &step in stream {
        match step {
            Step::Command(command) => {
                let start = std::time::Instant::now();
                let reaction = generator.react(command).expect("react");
                let elapsed = start.elapsed();
                assert!(reaction.is_accepted(), "the stream went off the grammar");
                std::hint::black_box(&reaction);
                times.push(elapsed.as_nanos() as u64);
            }
            Step::Restart => generator.restart().expect("restart"),
        }
    }
    times
}

/// The `q`-quantile (0..=1) of some timings, in nanoseconds.
pub fn quantile(times: &[u64], q: f64) -> u64 {
    let mut sorted = times.to_vec();
    sorted.sort_unstable();
    let idx = ((sorted.len() as f64 - 1.0) * q).round() as usize;
    sorted.get(idx).copied().unwrap_or(0)
}

/// The ambiguous grammar: after n `Go` commands its state holds 2n + 2 distinct forms
/// `S X^j`, while the number of derivations is 2^n.
pub const AMBIGUOUS: &str = "%commands Go End\nS -> Go S | Go S X | End\nX -> 'x'\nGo ->\nEnd ->\n";

pub fn ambiguous() -> Grammar {
    check_text("ambiguous.cfg", AMBIGUOUS)
        .into_result()
        .unwrap_or_else(|e| panic!("{}", e.render()))
        .grammar
}
