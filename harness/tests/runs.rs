//! The bundled scenarios on the kinematic plant: each runs with no fault in both timings,
//! every command accepted and completed; the async timing takes less simulated time than
//! ticks; the same scenario and seed print the same bytes; the lines say what ran.

use chauffeur_harness::{load_scenario, run, RunOptions, Scenario};
use chauffeur_interpreter::Timing;
use std::path::Path;

const BUNDLED: &[&str] = &["start_off", "lane_change", "parking", "emergency_stop"];

/// A bundled scenario on the kinematic plant (lane_change's own is the physics plant).
fn scenario(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios/runs")
        .join(format!("{name}.toml"));
    let mut scenario = load_scenario(&path).unwrap_or_else(|errors| {
        panic!(
            "{name}: {}",
            errors
                .iter()
                .map(|(f, d)| d.header(f))
                .collect::<Vec<_>>()
                .join("\n")
        )
    });
    scenario.plant = chauffeur_harness::PlantKind::Kinematic;
    scenario
}

/// The run's stdout, without the wall-clock figures.
fn output(scenario: &Scenario, timing: Timing) -> (String, chauffeur_harness::Summary) {
    let mut out = Vec::new();
    let options = RunOptions {
        timing: Some(timing),
        policy: None,
        wall_time: false,
    };
    let outcome = run(scenario, &options, &mut out, &mut |_| {}).expect("the run starts");
    (String::from_utf8(out).expect("UTF-8"), outcome.summary)
}

#[test]
fn every_bundled_scenario_runs_with_no_fault_in_both_timings_and_async_is_never_slower() {
    for name in BUNDLED {
        let scenario = scenario(name);
        let (async_out, async_run) = output(&scenario, Timing::Async);
        let (ticks_out, ticks_run) = output(&scenario, Timing::Ticks);
        for (timing, out, summary) in [
            ("async", &async_out, &async_run),
            ("ticks", &ticks_out, &ticks_run),
        ] {
            assert!(summary.success, "{name} {timing}:\n{out}");
            assert_eq!(summary.faults, 0, "{name} {timing}");
            assert_eq!(summary.ignored, 0, "{name} {timing}:\n{out}");
            assert_eq!(summary.commands, scenario.commands.len(), "{name}");
            assert_eq!(summary.completed, summary.commands, "{name} {timing}");
            assert!(summary.actions > 0 && summary.comparisons > 0, "{name}");
            // One line per command, one for the end of input, the summary.
            let lines: Vec<serde_json::Value> = out
                .lines()
                .map(|l| serde_json::from_str(l).expect("JSON"))
                .collect();
            assert_eq!(lines.len(), summary.commands + 2, "{name} {timing}");
            let last = lines.last().unwrap();
            assert!(last.get("wall_s").is_none() && last.get("real_time_factor").is_none());
            for line in &lines[..lines.len() - 1] {
                assert_eq!(line["accepted"], true, "{line}");
                assert_eq!(line["faults"], serde_json::json!([]), "{line}");
                let finished = line["finished_s"].as_f64().expect("finished");
                assert!(finished <= summary.sim_s, "{line}");
                if let Some(started) = line["started_s"].as_f64() {
                    assert!(started <= finished, "{line}");
                    assert!(line["arrived_s"].as_f64().unwrap() <= started, "{line}");
                }
            }
        }
        // Never slower. Not faster on these four either (2026-12-15: equal to the
        // millisecond): their tasks are drivetrain work, whose controls a model rule couples
        // (a gear after the clutch, the car held while it stands), and the wheel waits for the
        // stalk in a lane change, so async keeps the schedule's order there; it gains only
        // where the wheel's hands and the drivetrain can overlap.
        assert!(
            async_run.sim_s <= ticks_run.sim_s,
            "{name}: async {} s, ticks {} s",
            async_run.sim_s,
            ticks_run.sim_s
        );
    }
}

#[test]
fn the_same_scenario_and_seed_print_the_same_bytes() {
    let scenario = scenario("lane_change");
    for timing in [Timing::Async, Timing::Ticks] {
        let (first, _) = output(&scenario, timing);
        let (second, _) = output(&scenario, timing);
        assert_eq!(first, second);
    }
}

#[test]
fn a_command_not_valid_now_is_ignored_with_its_reason_and_the_run_goes_on() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/runs/start_off.toml");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("stream = \"../streams/start_off.txt\"", "")
        + "[[command]]\nname = \"ShiftUp\"\n[[command]]\nname = \"StartOff\"\n";
    let scenario = chauffeur_harness::parse_scenario(&path, &text).expect("valid");
    let (out, summary) = output(&scenario, Timing::Async);
    let first: serde_json::Value = serde_json::from_str(out.lines().next().unwrap()).unwrap();
    assert_eq!(first["command"], "ShiftUp");
    assert_eq!(first["accepted"], false);
    assert_eq!(first["reason"], "not valid now");
    assert!(first["valid"]
        .as_array()
        .unwrap()
        .contains(&serde_json::json!("StartOff")));
    assert_eq!(summary.ignored, 1);
    assert_eq!(summary.completed, 1);
    assert!(summary.success, "{out}");
}

#[test]
fn a_run_that_does_not_finish_in_time_is_a_timeout() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/runs/parking.toml");
    // The default time limit (600 s) made short.
    let text = format!(
        "stop_after_s = 1.0\n{}",
        std::fs::read_to_string(&path).unwrap()
    );
    let scenario = chauffeur_harness::parse_scenario(&path, &text).expect("valid");
    let (out, summary) = output(&scenario, Timing::Async);
    assert!(!summary.success);
    assert_eq!(summary.end, chauffeur_harness::run::RunEnd::Timeout);
    assert!((summary.sim_s - 1.0).abs() < 1e-6, "{}", summary.sim_s);
    // The command under way is written unfinished.
    let first: serde_json::Value = serde_json::from_str(out.lines().next().unwrap()).unwrap();
    assert_eq!(first["command"], "StartOff");
    assert_eq!(first["finished_s"], serde_json::Value::Null);
}

#[test]
fn arrival_times_are_kept() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/runs/start_off.toml");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("stream = \"../streams/start_off.txt\"", "")
        + "[[command]]\nname = \"StartOff\"\nat_s = 0.5\n[[command]]\nname = \"Stop\"\nat_s = 30.0\n";
    let scenario = chauffeur_harness::parse_scenario(&path, &text).expect("valid");
    let (out, summary) = output(&scenario, Timing::Async);
    assert!(summary.success, "{out}");
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines[0]["arrived_s"], 0.5);
    assert_eq!(lines[0]["at_s"], 0.5);
    // Stop waited for its time even though StartOff was done well before.
    assert!(
        lines[0]["finished_s"].as_f64().unwrap() < 30.0,
        "{}",
        lines[0]
    );
    assert_eq!(lines[1]["command"], "Stop", "{out}");
    assert_eq!(lines[1]["arrived_s"], 30.0);
}

/// A scenario whose bindings leave `wheel.PL1`'s place on the rim out: the kinematic plant has
/// no such point, so the first grab of the left hand is a fault.
fn faulty_scenario() -> Scenario {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let dir = std::env::temp_dir().join(format!("chauffeur-harness-fault-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bindings = std::fs::read_to_string(root.join("bindings/cockpit.toml")).unwrap();
    let pl1 = bindings.find("terminal = \"wheel.PL1\"").unwrap();
    let angle = pl1 + bindings[pl1..].find("rim_angle_deg = 90.0\n").unwrap();
    let bindings = format!(
        "{}{}",
        &bindings[..angle],
        &bindings[angle + "rim_angle_deg = 90.0\n".len()..]
    );
    std::fs::write(dir.join("bindings.toml"), bindings).unwrap();
    let grammars = root.join("grammars").display().to_string();
    let system = std::fs::read_to_string(root.join("systems/cockpit.toml"))
        .unwrap()
        .replace("../grammars", &grammars)
        .replace("../bindings/cockpit.toml", "bindings.toml");
    std::fs::write(dir.join("system.toml"), system).unwrap();
    let scenario = format!(
        "cockpit = \"{}\"\nsystem = \"system.toml\"\nseed = 1\npolicy = \"first\"\ntiming = \"async\"\nplant = \"kinematic\"\nstop_after_s = 60.0\nstream = \"{}\"\n",
        root.join("cockpit/compact_car.toml").display(),
        root.join("streams/parking.txt").display()
    );
    let path = dir.join("fault.toml");
    std::fs::write(&path, scenario).unwrap();
    load_scenario(&path).unwrap_or_else(|errors| panic!("{:?}", errors[0].1))
}

#[test]
fn a_fault_stops_the_run_and_is_written_on_its_commands_line() {
    let scenario = faulty_scenario();
    let (out, summary) = output(&scenario, Timing::Async);
    assert!(!summary.success);
    assert_eq!(summary.end, chauffeur_harness::run::RunEnd::Fault);
    assert_eq!(summary.faults, 1);
    assert_eq!(summary.arrived, 1, "the run stops at the first command");
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2, "{out}");
    assert_eq!(lines[0]["command"], "StartOff");
    assert_eq!(lines[0]["finished_s"], serde_json::Value::Null);
    assert_eq!(
        lines[0]["faults"],
        serde_json::json!([
            "at 0.000 s, wheel.PL1: left_hand cannot grasp the wheel: no such point for this limb"
        ])
    );
}

/// A scenario on the road (a `[road]` table) with the bundled cockpit and system: StartOff
/// on the physics plant.
fn driven_scenario(plant: &str) -> Scenario {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let text = format!(
        "cockpit = \"{0}/cockpit/compact_car_assisted.toml\"\nsystem = \"{0}/systems/cockpit.toml\"\nplant = \"{plant}\"\nstop_after_s = 60.0\n[[command]]\nname = \"StartOff\"\nat_s = 0.0\n[road]\nslope_percent = 0.0\n",
        root.display()
    );
    chauffeur_harness::scenario::parse_scenario(Path::new("driven.toml"), &text)
        .unwrap_or_else(|e| panic!("{}", e[0].1.header(&e[0].0)))
}

#[test]
fn a_run_on_the_road_says_where_the_car_went() {
    let (out, summary) = output(&driven_scenario("physics"), Timing::Async);
    let first: serde_json::Value =
        serde_json::from_str(out.lines().next().expect("a line")).expect("JSON");
    let car = &first["car"];
    for field in [
        "speed_mps",
        "distance_m",
        "lateral_offset_m",
        "heading_deg",
        "engine_rpm",
    ] {
        assert!(car[field].is_f64(), "{field} in {car}");
    }
    assert!(
        car["gear"].is_string() && car["stalled"].is_boolean(),
        "{car}"
    );
    let car = summary.car.expect("the summary's car figures");
    assert!(car.car_distance_m.is_finite() && car.car_max_speed_mps >= 0.0);
    // Within what the tyres allow (μ = 1).
    assert!(car.max_seat_longitudinal_mps2 <= 9.81 * 1.05, "{car:?}");
    let last: serde_json::Value =
        serde_json::from_str(out.lines().last().expect("a summary")).expect("JSON");
    assert!(
        last["car_distance_m"].is_f64() && last["engine_stalls"].is_u64(),
        "{last}"
    );
}

#[test]
fn the_kinematic_plant_drives_the_same_car_from_its_ideal_controls() {
    let (out, summary) = output(&driven_scenario("kinematic"), Timing::Async);
    let first: serde_json::Value =
        serde_json::from_str(out.lines().next().expect("a line")).expect("JSON");
    let car = &first["car"];
    assert_eq!(first["command"], "StartOff");
    assert_eq!(
        (&car["gear"], &car["stalled"]),
        (&"1".into(), &false.into()),
        "{car}"
    );
    assert!(car["speed_mps"].as_f64().is_some_and(|v| v > 1.0), "{car}");
    assert!(summary.success, "{out}");
    assert_eq!(summary.car.map(|c| c.engine_stalls), Some(0));
}

/// A scenario on the road with the bundled cockpit and system: `commands` one after another,
/// `road` the `[road]` table's lines.
fn road_scenario(plant: &str, commands: &[&str], road: &str) -> Scenario {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let mut text = format!(
        "cockpit = \"{0}/cockpit/compact_car_assisted.toml\"\nsystem = \"{0}/systems/cockpit.toml\"\nplant = \"{plant}\"\nseed = 1\n",
        root.display()
    );
    for command in commands {
        text.push_str(&format!("[[command]]\nname = \"{command}\"\n"));
    }
    text.push_str(&format!("[road]\n{road}\n"));
    chauffeur_harness::scenario::parse_scenario(Path::new("road.toml"), &text)
        .unwrap_or_else(|e| panic!("{}", e[0].1.header(&e[0].0)))
}

fn lines_of(out: &str) -> Vec<serde_json::Value> {
    out.lines()
        .map(|l| serde_json::from_str(l).expect("JSON"))
        .collect()
}

#[test]
fn a_command_that_misses_what_it_meant_for_the_car_is_a_fault_naming_the_figure() {
    // The car starts in the rightmost lane: there is none to its right.
    let scenario = road_scenario("kinematic", &["StartOff", "ChangeLaneRight"], "");
    let (out, summary) = output(&scenario, Timing::Async);
    assert!(!summary.success, "{out}");
    assert_eq!(summary.end, chauffeur_harness::run::RunEnd::Fault);
    assert_eq!(summary.faults, 1);
    let lines = lines_of(&out);
    assert_eq!(lines[0]["command"], "StartOff");
    assert_eq!(lines[0]["faults"], serde_json::json!([]), "{}", lines[0]);
    assert_eq!(lines[1]["command"], "ChangeLaneRight");
    assert_eq!(
        lines[1]["faults"],
        serde_json::json!([
            "car: ChangeLaneRight is a lane change to the right, but the car is in lane 1 and \
             there is no lane on that side"
        ])
    );
    // The run stopped there: the summary follows.
    assert_eq!(lines.len(), 3, "{out}");
    // A lane change that ends off its lane's centre is a `NotInLane` miss
    // (harness/src/run/car.rs's tests): with the steering following the car's place on the
    // road, no bundled stream ends one so.
}

#[test]
fn a_stop_is_at_rest_and_reports_its_distance_against_a_humans() {
    let scenario = road_scenario(
        "kinematic",
        &["StartOff", "Accelerate", "EmergencyStop", "Park", "Finish"],
        "",
    );
    let (out, summary) = output(&scenario, Timing::Async);
    assert!(summary.success, "{out}");
    let lines = lines_of(&out);
    let stop = &lines[2];
    assert_eq!(stop["command"], "EmergencyStop");
    let car = &stop["car"];
    assert!(car["speed_mps"].as_f64().unwrap().abs() < 0.05, "{car}");
    let stopping = &car["stopping"];
    let v = stopping["from_speed_mps"].as_f64().expect("a speed");
    assert!(v > 1.0, "{stopping}");
    let human = stopping["human_distance_m"].as_f64().unwrap();
    assert!(
        (human - (v * 0.7 + v * v / 16.0)).abs() < 1e-5,
        "{stopping}"
    );
    let distance = stopping["distance_m"].as_f64().unwrap();
    assert!(distance > 0.0 && distance.is_finite(), "{stopping}");
    // Only a command meant to leave the car at rest reports a stop.
    assert!(lines[0]["car"].get("stopping").is_none(), "{}", lines[0]);
    assert!(lines[3]["car"].get("stopping").is_none(), "{}", lines[3]);
}

#[test]
fn a_hill_start_on_ten_percent_moves_off_without_a_stall_and_parks_held() {
    let scenario = road_scenario(
        "kinematic",
        &["StartOff", "Accelerate", "Stop", "Park", "Finish"],
        "slope_percent = 10.0",
    );
    let (out, summary) = output(&scenario, Timing::Async);
    assert!(summary.success, "{out}");
    let car = summary.car.expect("car figures");
    assert_eq!(car.engine_stalls, 0);
    let lines = lines_of(&out);
    let start = &lines[0]["car"];
    assert_eq!(start["gear"], "1", "{start}");
    assert!(start["speed_mps"].as_f64().unwrap() >= 0.5, "{start}");
    // Parked on the slope and held there by the handbrake while the hands let go.
    let parked = &lines[4]["car"];
    assert!(
        parked["speed_mps"].as_f64().unwrap().abs() < 0.05,
        "{parked}"
    );
    assert!(car.car_distance_m > 0.0, "{car:?}");
}

/// The lane change of a stream's `command` lines, with the speed the car had when it arrived
/// (the line before's) and where it ended.
fn lane_changes(out: &str) -> Vec<(String, f64, f64, f64)> {
    let lines = lines_of(out);
    lines
        .windows(2)
        .filter(|pair| {
            pair[1]["command"]
                .as_str()
                .is_some_and(|c| c.starts_with("ChangeLane"))
        })
        .map(|pair| {
            let car = &pair[1]["car"];
            (
                pair[1]["command"].as_str().unwrap_or_default().to_string(),
                pair[0]["car"]["speed_mps"].as_f64().unwrap_or(f64::NAN),
                car["lateral_offset_m"].as_f64().unwrap_or(f64::NAN),
                car["heading_deg"].as_f64().unwrap_or(f64::NAN),
            )
        })
        .collect()
}

#[test]
fn lane_changes_at_speeds_nobody_tuned_for_end_centred_in_the_next_lane() {
    // Streams that reach their lane changes at other speeds than the bundled ones (each
    // accelerates on through it: the guide reads the speed at every turn), on three lanes so a
    // second change to the left has somewhere to go. Each lane change is judged by the run
    // itself (a miss is a fault); here also against the tolerance, with the figures in the
    // message.
    let streams: [&[&str]; 4] = [
        &["StartOff", "ChangeLaneLeft", "ChangeLaneLeft"],
        &[
            "StartOff",
            "Accelerate",
            "Accelerate",
            "ChangeLaneLeft",
            "ChangeLaneRight",
        ],
        &[
            "StartOff",
            "Accelerate",
            "ShiftUp",
            "Accelerate",
            "Accelerate",
            "ChangeLaneLeft",
        ],
        &[
            "StartOff",
            "Accelerate",
            "Accelerate",
            "Accelerate",
            "ShiftUp",
            "ShiftUp",
            "ChangeLaneLeft",
            "ChangeLaneRight",
        ],
    ];
    let mut speeds = Vec::new();
    for stream in streams {
        let scenario = road_scenario("kinematic", stream, "lanes = 3");
        let (out, summary) = output(&scenario, Timing::Async);
        assert!(summary.success, "{stream:?}:\n{out}");
        let changes = lane_changes(&out);
        assert!(!changes.is_empty(), "{out}");
        let mut lane = 0.0;
        for (command, speed_mps, offset_m, heading_deg) in changes {
            lane += if command == "ChangeLaneLeft" {
                1.0
            } else {
                -1.0
            };
            let target_m: f64 = 3.5 * lane;
            assert!(
                (offset_m - target_m).abs() <= 0.5 && heading_deg.abs() <= 2.0,
                "{stream:?}: {command} from {speed_mps} m/s ended at {offset_m} m, \
                 {heading_deg}°"
            );
            speeds.push(speed_mps);
        }
    }
    // They span town to main-road speeds.
    let (slowest, fastest) = speeds
        .iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    assert!(slowest < 9.0 && fastest > 12.0, "{speeds:?}");
}
