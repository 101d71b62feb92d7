//! The bundled scenarios on the physics plant (issue 10): each finishes with no fault, calm
//! and on a class-C road, for seeds 1–5, in both timings — REEM-C simulated in Rapier working
//! every control the four scenarios use.
//!
//! The bundled scenarios' car is the compact car with an assisted handbrake
//! (`scenarios/cockpit/compact_car_assisted.toml`: REEM-C's arm cannot hold the real lever).
//!
//! Eighty runs of a minute of simulated time each: a few minutes in an optimised build, so
//! the test is `#[ignore]`d in the first part of the README's test command and run by its
//! second part (`--test harness -- --ignored`, see `.ci/run`). One short calm run stays in
//! the first part.

use chauffeur_harness::scenario::{Disturbed, NamedDisturbance, ScenarioCommand};
use chauffeur_harness::strategy::{draw_stream, DrawPolicy, StreamConfig};
use chauffeur_harness::{load_scenario, run, PlantKind, RunOptions, Scenario};
use chauffeur_interpreter::Timing;
use proptest::prelude::*;
use std::path::{Path, PathBuf};

const BUNDLED: &[&str] = &[
    "start_off",
    "lane_change",
    "parking",
    "emergency_stop",
    "hill_start",
    "lane_change_fast",
];

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

/// A bundled scenario on the physics plant, with `seed` and, if `road`, the class-C road.
fn scenario(name: &str, seed: u64, road: bool) -> Scenario {
    let path = scenarios().join("runs").join(format!("{name}.toml"));
    let mut scenario =
        load_scenario(&path).unwrap_or_else(|errors| panic!("{name}: {} errors", errors.len()));
    scenario.plant = PlantKind::Physics;
    let disturbed = if road {
        let path = scenarios().join("disturbances/road_class_c.toml");
        Disturbed::Other(NamedDisturbance::load(&path, seed).expect("the bundled road"))
    } else {
        Disturbed::Own
    };
    scenario
        .reseed(seed, disturbed)
        .unwrap_or_else(|errors| panic!("{name}: {} errors", errors.len()));
    scenario
}

/// The bundled cockpit and system on the physics plant, calm, with no road (and no command:
/// the caller gives them).
fn off_road() -> Scenario {
    let text = format!(
        "cockpit = \"{0}/cockpit/compact_car_assisted.toml\"\nsystem = \"{0}/systems/cockpit.toml\"\nplant = \"physics\"\nseed = 1\npolicy = \"first\"\n[[command]]\nname = \"StartOff\"\n",
        scenarios().display()
    );
    chauffeur_harness::scenario::parse_scenario(Path::new("off_road.toml"), &text)
        .unwrap_or_else(|e| panic!("{}", e[0].1.header(&e[0].0)))
}

/// Runs a scenario in `timing`; its output and whether it succeeded.
fn outcome(scenario: &Scenario, timing: Timing) -> (String, chauffeur_harness::Summary) {
    let mut out = Vec::new();
    let options = RunOptions {
        timing: Some(timing),
        wall_time: false,
        ..RunOptions::default()
    };
    let outcome = run(scenario, &options, &mut out, &mut |_| {}).expect("the run starts");
    (String::from_utf8(out).expect("UTF-8"), outcome.summary)
}

fn check(name: &str, seed: u64, road: bool, timing: Timing) -> chauffeur_harness::Summary {
    let scenario = scenario(name, seed, road);
    let (out, summary) = outcome(&scenario, timing);
    let last_lines: Vec<&str> = out.lines().rev().take(3).collect();
    assert!(
        summary.success && summary.faults == 0,
        "{name} seed {seed} road {road} {timing:?}:\n{}",
        last_lines.join("\n")
    );
    assert_eq!(summary.completed, summary.commands, "{name} {seed} {road}");
    summary
}

#[test]
fn start_off_runs_on_the_physics_plant_with_no_fault() {
    check("start_off", 1, false, Timing::Async);
}

#[test]
#[ignore = "eighty physics runs: run with --release -- --ignored"]
fn every_bundled_scenario_runs_on_the_physics_plant_calm_and_on_a_class_c_road() {
    let mut cases = Vec::new();
    for name in BUNDLED {
        for seed in 1..=5 {
            for road in [false, true] {
                for timing in [Timing::Async, Timing::Ticks] {
                    cases.push((*name, seed, road, timing));
                }
            }
        }
    }
    // On every core: each run is independent and deterministic.
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let next = std::sync::atomic::AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(&(name, seed, road, timing)) = cases.get(i) else {
                    break;
                };
                let summary = check(name, seed, road, timing);
                eprintln!(
                    "{name} seed {seed} road {road} {timing:?}: {} s, regrabs {}, rms {}°, squeeze {:?} N",
                    summary.sim_s, summary.regrabs, summary.wheel_rms_error_deg, summary.max_squeeze_force_n
                );
            });
        }
    });
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 3,
        ..ProptestConfig::default()
    })]

    /// Short random valid streams (drawn at each state from the commands valid there) run on
    /// the physics plant with no fault; a failing seed is kept in
    /// `physics_runs.proptest-regressions` and tried first next time.
    #[test]
    fn short_random_valid_streams_run_on_the_physics_plant_with_no_fault(
        draws in prop::collection::vec((any::<u8>(), any::<u8>()), 1..=3),
    ) {
        // Calm and with no road: a random stream's lane change to a side with no lane would be
        // the car's fault, not the execution's.
        let mut scenario = off_road();
        // Drawn with the scenario's policy (`first`), so every command is accepted in the run.
        let config = StreamConfig {
            policy: DrawPolicy::First,
            ..StreamConfig::new(3)
        };
        let stream = draw_stream(scenario.system(), config, 0, &draws).expect("a generator");
        let stream = stream.names();
        scenario.commands = stream
            .iter()
            .map(|name| ScenarioCommand { name: name.to_string(), at_s: None })
            .collect();
        let (out, summary) = outcome(&scenario, Timing::Async);
        let last: Vec<&str> = out.lines().rev().take(2).collect();
        prop_assert!(summary.success, "{stream:?}:\n{}", last.join("\n"));
        prop_assert_eq!(summary.faults, 0);
    }
}

/// A scenario of three lines (cockpit, system, one command) runs as written: on the default
/// plant, physics, with the default policy, timing, seed and time limit.
#[test]
#[ignore = "the physics plant: run with --release -- --ignored"]
fn a_scenario_of_three_lines_runs_on_the_default_physics_plant() {
    let s = scenarios().display().to_string();
    let text = format!(
        "cockpit = \"{s}/cockpit/compact_car_assisted.toml\"\nsystem = \"{s}/systems/cockpit.toml\"\ncommand = [{{ name = \"StartOff\" }}]\n"
    );
    let path =
        std::env::temp_dir().join(format!("chauffeur-three-lines-{}.toml", std::process::id()));
    std::fs::write(&path, &text).expect("a scratch scenario");
    let scenario = load_scenario(&path).unwrap_or_else(|e| panic!("{} errors", e.len()));
    let _ = std::fs::remove_file(&path);
    let (out, summary) = outcome(&scenario, scenario.timing);
    assert_eq!(summary.plant, "physics");
    assert_eq!(
        (summary.policy, summary.timing, summary.seed),
        ("first", "async", 0)
    );
    assert!(summary.success && summary.completed == 1, "{out}");
}
