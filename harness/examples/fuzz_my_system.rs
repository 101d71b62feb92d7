//! "My grammar system, 256 random streams through the kinematic plant, these invariants": the
//! example docs/fuzzing.md walks through, to copy into your own test.
//!
//! ```text
//! cargo run --release -p chauffeur-harness --example fuzz_my_system -- \
//!     scenarios/systems/cockpit.toml scenarios/cockpit/compact_car_assisted.toml
//! ```
//!
//! It draws valid task streams from the system with `strategy::task_streams`, runs each as a
//! `chauffeur run` scenario on the kinematic plant (`FuzzTarget::check`, the same code path as
//! `chauffeur fuzz`), and checks a chosen set of invariants; proptest shrinks a failure to a
//! minimal stream, printed with the scenario that reproduces it. Exit 1 on a failure.

use chauffeur_harness::fuzz::{load_target, FuzzConfig, FuzzInputs};
use chauffeur_harness::invariants::Invariant;
use chauffeur_harness::strategy::{task_streams, StreamConfig};
use chauffeur_harness::PlantKind;
use proptest::test_runner::{Config, TestCaseError, TestError, TestRunner};
use std::cell::RefCell;
use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1).map(PathBuf::from);
    let (Some(system), Some(cockpit)) = (args.next(), args.next()) else {
        eprintln!("usage: fuzz_my_system SYSTEM.toml COCKPIT.toml");
        return ExitCode::from(2);
    };
    // My system on my cockpit, on the kinematic plant.
    let inputs = FuzzInputs {
        system,
        cockpit,
        disturbance: None,
        plant: PlantKind::Kinematic,
    };
    // These invariants (any subset of `Invariant::ALL`, checked in its order).
    let config = FuzzConfig {
        invariants: vec![
            Invariant::GrammarCorrect,
            Invariant::ModelSilent,
            Invariant::OneControlPerLimb,
            Invariant::LimbsSynchronized,
            Invariant::NoFault,
        ],
        ..FuzzConfig::default()
    };
    let target = match load_target(&inputs, &config) {
        Ok(target) => target,
        Err(errors) => {
            for (file, diagnostic) in &errors {
                eprintln!("{}", diagnostic.header(file));
            }
            return ExitCode::from(1);
        }
    };
    // Streams of up to 30 valid commands drawn from the system (its own copy, since the
    // target is borrowed mutably by each case).
    let system = target.system().clone();
    let streams = match task_streams(&system, StreamConfig::new(30)) {
        Ok(streams) => streams,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(1);
        }
    };
    let target = RefCell::new(target);
    // 256 cases; proptest shrinks the first failure.
    let mut runner = TestRunner::new(Config {
        cases: 256,
        failure_persistence: None,
        ..Config::default()
    });
    let result = runner.run(&streams, |stream| {
        target
            .borrow_mut()
            .check(&stream, &config)
            .map(|_summary| ())
            .map_err(|failure| TestCaseError::fail(failure.to_string()))
    });
    match result {
        Ok(()) => {
            println!("256 streams kept every invariant");
            ExitCode::SUCCESS
        }
        Err(TestError::Fail(reason, stream)) => {
            println!("{reason}\nminimal stream: {}", stream.names().join(" "));
            println!("\n{}", target.borrow().scenario_for(&stream, &config));
            ExitCode::from(1)
        }
        Err(TestError::Abort(reason)) => {
            eprintln!("{reason}");
            ExitCode::from(1)
        }
    }
}
