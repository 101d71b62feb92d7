//! `verify` on the shipped cockpit (clean, exhaustive) and on a deliberately broken variant
//! (caught, with a counterexample that replays through the generator).

use chauffeur_grammar::generator::{Config, ScriptedPolicy};
use chauffeur_grammar::system::{System, SystemGenerator};
use chauffeur_interpreter::{
    load_system, verify, BindingSet, Bound, CockpitModel, Referee, VerifyConfig, ViolationKind,
};
use std::path::Path;

fn load(path: &str) -> (System, BindingSet) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let loaded = load_system(&root.join(path)).unwrap_or_else(|errors| panic!("{errors:?}"));
    (loaded.system, loaded.bindings.expect("bindings"))
}

#[test]
fn the_cockpit_verifies_clean_and_exhaustively() {
    let (system, bindings) = load("scenarios/systems/cockpit.toml");
    let report = verify(&system, &bindings, &VerifyConfig::default(), |_, _| {}).unwrap();
    assert_eq!(report.bounded_by, None);
    // The exact, deterministic size of the cockpit's product graph (eager mode).
    assert_eq!((report.n_states, report.n_transitions), (2771, 32985));
    assert!(report.violations.is_empty(), "{:?}", report.violations);
    assert_eq!(report.n_deadlocks, 0);
    assert!(
        report.never_accepted.is_empty(),
        "{:?}",
        report.never_accepted
    );
    assert!(report.is_clean());
}

#[test]
fn a_bound_makes_it_say_not_exhaustive() {
    let (system, bindings) = load("scenarios/systems/cockpit.toml");
    let config = VerifyConfig {
        max_states: 20,
        ..VerifyConfig::default()
    };
    let report = verify(&system, &bindings, &config, |_, _| {}).unwrap();
    assert_eq!(report.bounded_by, Some(Bound::States));
    assert_eq!(report.n_states, 20);
    assert_eq!(
        report.n_deadlocks, 0,
        "deadlocks are not judged on a partial graph"
    );
    assert!(
        report.never_accepted.is_empty(),
        "nor are commands never accepted: {:?}",
        report.never_accepted
    );
    assert!(!report.has_findings() && !report.is_clean());
}

#[test]
fn a_bound_of_no_states_tries_nothing() {
    let (system, bindings) = load("scenarios/systems/cockpit.toml");
    let config = VerifyConfig {
        max_states: 0,
        ..VerifyConfig::default()
    };
    let report = verify(&system, &bindings, &config, |_, _| {}).unwrap();
    assert_eq!(report.bounded_by, Some(Bound::States));
    assert_eq!((report.n_states, report.n_transitions), (0, 0));
    assert!(report.never_accepted.is_empty());
    assert!(!report.is_clean());
}

#[test]
fn a_memory_bound_stops_the_search() {
    let (system, bindings) = load("scenarios/systems/cockpit.toml");
    let run = |max_memory_bytes: usize| {
        let config = VerifyConfig {
            max_memory_bytes,
            ..VerifyConfig::default()
        };
        verify(&system, &bindings, &config, |_, _| {}).unwrap()
    };
    let small = run(1 << 20);
    assert_eq!(small.bounded_by, Some(Bound::Memory));
    assert!(small.memory_bytes > 1 << 20, "{} bytes", small.memory_bytes);
    assert!(
        small.n_states > 0 && small.n_states < 2771,
        "{}",
        small.n_states
    );
    assert!(small.never_accepted.is_empty() && small.n_deadlocks == 0);
    let larger = run(2 << 20);
    assert!(larger.n_states > small.n_states || larger.bounded_by.is_none());
    // The whole cockpit search, measured: well under the default bound.
    let full = run(VerifyConfig::default().max_memory_bytes);
    assert_eq!(full.bounded_by, None);
    assert!(full.memory_bytes < 64 << 20, "{} bytes", full.memory_bytes);
}

#[test]
fn the_broken_variant_is_caught_with_a_counterexample_that_replays() {
    let (system, bindings) = load("grammar/testdata/systems/broken_cockpit.toml");
    let report = verify(&system, &bindings, &VerifyConfig::default(), |_, _| {}).unwrap();
    let finding = report
        .violations
        .iter()
        .find(|f| f.violation.kind == ViolationKind::LimbOnTwoControls)
        .expect("the right hand on the wheel and the lever");
    assert_eq!(finding.violation.terminal, "lever.PLV");
    assert_eq!(finding.path.commands, ["TurnAndShift"]);
    // Replay: the same commands and choices give the same violation.
    let mut generator = SystemGenerator::new(
        &system,
        Config::default(),
        ScriptedPolicy::new(finding.path.choices.clone()),
    )
    .unwrap();
    let mut referee = Referee::new(&bindings, CockpitModel::default());
    let mut found = Vec::new();
    for command in &finding.path.commands {
        let reaction = generator.react(command).unwrap();
        found.extend(referee.apply(Some(command), reaction.emitted()).1);
    }
    assert!(found.contains(&finding.violation), "{found:?}");
    // Its wheel never finishes (the central never sends Finish): every state is a deadlock.
    assert_eq!(report.n_deadlocks, report.n_states);
}

#[test]
fn a_system_with_unboundedly_many_states_stops_at_the_memory_bound() {
    let (system, bindings) = load("interpreter/tests/fixtures/unbounded/system.toml");
    let config = VerifyConfig {
        max_memory_bytes: 4 << 20,
        ..VerifyConfig::default()
    };
    let report = verify(&system, &bindings, &config, |_, _| {}).unwrap();
    assert_eq!(report.bounded_by, Some(Bound::Memory));
    assert!(report.n_states > 100, "{} states", report.n_states);
    // The violations found on the way are real: the eleventh press (the twelfth `Up`; the
    // first puts the foot on the pad) goes past full travel.
    let kinds: Vec<_> = report
        .violations
        .iter()
        .map(|f| (f.violation.terminal.as_str(), f.violation.kind))
        .collect();
    assert_eq!(
        kinds,
        [
            ("clutch.CDN", ViolationKind::OutOfRange),
            ("clutch.CUP", ViolationKind::OutOfRange)
        ]
    );
    assert_eq!(report.violations[0].path.commands.len(), 12);
    assert_eq!(
        report.violations[0].violation.message,
        "the clutch would travel to 1.100, outside 0..1"
    );
}
