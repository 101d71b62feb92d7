//! `--trace DIR` on the kinematic plant: the three files exist with the stated columns, one
//! signals row per control period, the same bytes for the same scenario and seed, and a run
//! stopped by a timeout or a fault keeps what was written; a bad trace folder is refused
//! before anything runs. And the controller cycle's work counts stay within their bounds on
//! every bundled scenario.

use chauffeur_harness::physics_plant::CAR_COLUMNS;
use chauffeur_harness::progress::PlainLines;
use chauffeur_harness::trace::common_signal_columns;
use chauffeur_harness::{load_scenario, run_with, PolicyKind, RunOptions, Scenario, Trace};
use chauffeur_interpreter::Timing;
use std::path::{Path, PathBuf};

const BUNDLED: &[&str] = &["start_off", "lane_change", "parking", "emergency_stop"];

fn load(path: &Path) -> Scenario {
    load_scenario(path).unwrap_or_else(|errors| {
        panic!(
            "{}",
            errors
                .iter()
                .map(|(f, d)| d.header(f))
                .collect::<Vec<_>>()
                .join("\n")
        )
    })
}

/// A bundled scenario on the kinematic plant (lane_change's own is the physics plant).
fn bundled(name: &str) -> Scenario {
    let mut scenario = load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../scenarios/runs")
            .join(format!("{name}.toml")),
    );
    scenario.plant = chauffeur_harness::PlantKind::Kinematic;
    scenario
}

/// A fresh folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("chauffeur-trace-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Runs `scenario` traced into `dir`; its standard output and summary.
fn traced(
    scenario: &Scenario,
    options: &RunOptions,
    dir: &Path,
) -> (String, chauffeur_harness::Summary) {
    let mut trace = Trace::create(dir).expect("the trace folder");
    let mut out = Vec::new();
    let outcome = run_with(
        scenario,
        options,
        &mut out,
        &mut PlainLines(|_: &str| {}),
        Some(&mut trace),
    )
    .unwrap_or_else(|_| panic!("the run starts"));
    (String::from_utf8(out).expect("UTF-8"), outcome.summary)
}

fn no_wall_time() -> RunOptions {
    RunOptions {
        wall_time: false,
        ..RunOptions::default()
    }
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn json_lines(text: &str) -> Vec<serde_json::Value> {
    text.lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

#[test]
fn the_three_files_hold_every_command_action_and_control_period() {
    let dir = scratch("files");
    let (stdout, summary) = traced(&bundled("lane_change"), &no_wall_time(), &dir);
    assert!(summary.success);

    // commands.jsonl: standard output's lines but the summary.
    let lines: Vec<&str> = stdout.lines().collect();
    let commands = read(&dir, "commands.jsonl");
    assert_eq!(
        commands.lines().collect::<Vec<_>>(),
        lines[..lines.len() - 1]
    );
    assert_eq!(
        commands.lines().count(),
        summary.commands + 1,
        "and the end of input's"
    );

    // actions.jsonl: every action, each compared and agreeing, in the order they finished.
    let actions = json_lines(&read(&dir, "actions.jsonl"));
    assert_eq!(actions.len(), summary.actions);
    let mut last_end = 0.0;
    for action in &actions {
        let (start, end) = (
            action["start_s"].as_f64().unwrap(),
            action["end_s"].as_f64().unwrap(),
        );
        assert!(start <= end && end >= last_end, "{action}");
        last_end = end;
        assert!(!action["terminals"].as_array().unwrap().is_empty());
        assert!(
            action["terminals"][0].as_str().unwrap().contains('.'),
            "qualified: {action}"
        );
        assert_eq!(action["comparison"]["ok"], true, "{action}");
        assert!(action.get("fault").is_none());
    }
    // A two-hand turn names both hands and is compared on the wheel's angle.
    let group = actions
        .iter()
        .find(|a| a["terminals"] == serde_json::json!(["wheel.LWL", "wheel.RWL"]))
        .expect("a synchronized turn");
    assert_eq!(
        group["limbs"],
        serde_json::json!(["left_hand", "right_hand"])
    );
    assert_eq!(group["control"], "wheel");
    let checks = group["comparison"]["checks"].as_array().unwrap();
    let wheel = checks
        .iter()
        .find(|c| c["what"] == "wheel_angle_deg")
        .expect("the wheel compared");
    let (expected, measured) = (
        wheel["expected"].as_f64().unwrap(),
        wheel["measured"].as_f64().unwrap(),
    );
    assert!((expected - measured).abs() <= 2.0, "{wheel}");

    // signals.csv: the header, then a row every 10 ms from 0 to the end, every row complete.
    let signals = read(&dir, "signals.csv");
    let mut rows = signals.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let mut expected_header = vec!["time_s".to_string()];
    expected_header.extend(common_signal_columns());
    // The car's, on the road.
    expected_header.extend(CAR_COLUMNS.iter().map(|c| c.to_string()));
    expected_header.push("wheel_reference_deg".into());
    expected_header.push("squeeze_force_n".into());
    assert_eq!(header, expected_header);
    let rows: Vec<Vec<&str>> = rows.map(|r| r.split(',').collect()).collect();
    let periods = (summary.sim_s / 0.01).round() as usize;
    assert_eq!(rows.len(), periods + 1);
    let reference = header.len() - 2;
    let wheel = header.iter().position(|c| *c == "wheel_angle_deg").unwrap();
    let (mut turning, mut turned) = (0, 0.0f64);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), header.len(), "row {k}");
        let time: f64 = row[0].parse().unwrap();
        assert!((time - k as f64 * 0.01).abs() < 1e-6, "row {k} at {time}");
        let measured = row[wheel].parse::<f64>().unwrap();
        if !row[reference].is_empty() {
            turning += 1;
            // The kinematic plant follows its reference within the turn's tracking error.
            let wanted: f64 = row[reference].parse().unwrap();
            assert!(
                (wanted - measured).abs() <= 1.0,
                "row {k}: {wanted} against {measured}"
            );
        }
        // The kinematic plant has no forces: no squeeze.
        assert!(row[header.len() - 1].is_empty(), "row {k}");
        turned = turned.max(measured.abs());
    }
    // The turns ran for a while, and the wheel went a step of 15° or more (the lane changes,
    // guided by the car's place on the road, turn it no further than they need: 22° here).
    assert!(turning > 100, "{turning} rows with a turn running");
    assert!(turned >= 15.0, "{turned}°");
}

#[test]
fn the_same_scenario_and_seed_write_the_same_bytes() {
    let scenario = bundled("lane_change").with_seed(7).expect("a seed");
    let options = RunOptions {
        policy: Some(PolicyKind::Random),
        timing: Some(Timing::Ticks),
        ..no_wall_time()
    };
    let (first, second) = (scratch("same-1"), scratch("same-2"));
    let (out_1, _) = traced(&scenario, &options, &first);
    let (out_2, _) = traced(&scenario, &options, &second);
    assert_eq!(out_1, out_2);
    for file in ["commands.jsonl", "actions.jsonl", "signals.csv"] {
        let (a, b) = (
            std::fs::read(first.join(file)).unwrap(),
            std::fs::read(second.join(file)).unwrap(),
        );
        assert!(!a.is_empty(), "{file}");
        assert!(a == b, "{file} differs");
    }
}

#[test]
fn a_timeout_keeps_what_was_written_and_the_action_that_was_running() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let dir = scratch("timeout");
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = std::fs::read_to_string(root.join("runs/parking.toml"))
        .unwrap()
        .replace("../", &format!("{}/", root.display()));
    // The default time limit (600 s) made short.
    let scenario = format!("stop_after_s = 2.0\n{scenario}");
    let path = dir.join("timeout.toml");
    std::fs::write(&path, scenario).unwrap();
    let trace_dir = dir.join("trace");
    let (_, summary) = traced(&load(&path), &no_wall_time(), &trace_dir);
    assert_eq!(summary.end, chauffeur_harness::run::RunEnd::Timeout);
    let signals = read(&trace_dir, "signals.csv");
    // Rows from 0 to the 2 s limit.
    assert_eq!(signals.lines().count(), 1 + 201);
    assert!(signals.lines().last().unwrap().starts_with("2.000000,"));
    let actions = json_lines(&read(&trace_dir, "actions.jsonl"));
    assert_eq!(
        actions.iter().filter(|a| !a["end_s"].is_null()).count(),
        summary.actions
    );
    let running: Vec<_> = actions.iter().filter(|a| a["end_s"].is_null()).collect();
    assert!(!running.is_empty(), "something was running at 2 s");
    for action in running {
        assert!(action["start_s"].as_f64().unwrap() <= 2.0);
        assert!(action["comparison"].is_null());
    }
    let commands = json_lines(&read(&trace_dir, "commands.jsonl"));
    assert_eq!(commands[0]["command"], "StartOff");
    assert!(commands[0]["finished_s"].is_null());
    assert!(commands[0]["latency_done_s"].is_null());
}

#[test]
fn a_fault_keeps_what_was_written() {
    // The bindings leave `wheel.PL1`'s place on the rim out: the left hand's first grab is a
    // fault at 0 s.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let dir = scratch("fault");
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
    let system = std::fs::read_to_string(root.join("systems/cockpit.toml"))
        .unwrap()
        .replace("../grammars", &root.join("grammars").display().to_string())
        .replace("../bindings/cockpit.toml", "bindings.toml");
    std::fs::write(dir.join("system.toml"), system).unwrap();
    let scenario = format!(
        "cockpit = \"{}\"\nsystem = \"system.toml\"\nseed = 1\npolicy = \"first\"\ntiming = \"async\"\nplant = \"kinematic\"\nstop_after_s = 60.0\nstream = \"{}\"\n",
        root.join("cockpit/compact_car.toml").display(),
        root.join("streams/parking.txt").display()
    );
    let path = dir.join("fault.toml");
    std::fs::write(&path, scenario).unwrap();
    let trace_dir = dir.join("trace");
    let (stdout, summary) = traced(&load(&path), &no_wall_time(), &trace_dir);
    assert_eq!(summary.end, chauffeur_harness::run::RunEnd::Fault);
    let commands = json_lines(&read(&trace_dir, "commands.jsonl"));
    assert_eq!(commands.len(), stdout.lines().count() - 1);
    assert_eq!(
        commands[0]["faults"][0],
        "at 0.000 s, wheel.PL1: left_hand cannot grasp the wheel: no such point for this limb"
    );
    // The header and the row at the fault's instant.
    let signals = read(&trace_dir, "signals.csv");
    assert_eq!(signals.lines().count(), 2, "{signals}");
    assert!(signals.lines().nth(1).unwrap().starts_with("0.000000,"));
}

#[test]
fn a_bad_trace_folder_is_refused_naming_it() {
    let dir = scratch("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("a_file");
    std::fs::write(&file, "not a folder").unwrap();
    let error = Trace::create(&file).expect_err("a file is no folder");
    assert_eq!(
        error.to_string(),
        format!(
            "cannot write the trace to `{}`: it is a file, not a folder",
            file.display()
        )
    );
    let under_a_file = file.join("trace");
    let error = Trace::create(&under_a_file).expect_err("no folder under a file");
    assert!(
        error.to_string().starts_with(&format!(
            "cannot write the trace to `{}`: cannot create the folder: ",
            under_a_file.display()
        )),
        "{error}"
    );
    // An existing folder is reused, its files replaced.
    let reused = dir.join("reused");
    std::fs::create_dir_all(&reused).unwrap();
    std::fs::write(reused.join("signals.csv"), "old").unwrap();
    drop(Trace::create(&reused).expect("an existing folder"));
    assert_eq!(read(&reused, "signals.csv"), "");
}

#[test]
fn the_controller_cycles_work_stays_within_its_bounds_on_every_bundled_scenario() {
    for name in BUNDLED {
        for timing in [Timing::Async, Timing::Ticks] {
            let options = RunOptions {
                timing: Some(timing),
                ..no_wall_time()
            };
            let mut out = Vec::new();
            let outcome = chauffeur_harness::run(&bundled(name), &options, &mut out, &mut |_| {})
                .unwrap_or_else(|_| panic!("{name} starts"));
            let summary = outcome.summary;
            assert!(summary.success, "{name}");
            let work = summary.controller_cycle_max_work;
            let at = format!("{name} {timing:?}: {work:?}");
            // Commands arrive one at a time: at most one reaction (or the end of input) a
            // period.
            assert_eq!(work.reactions, 1, "{at}");
            // A limb has one action running at a time; in one period at most the one that
            // finishes and the next that starts on it are stepped: two per limb (events, which
            // take no time, are barriers that start alone).
            assert!(work.modules_stepped <= 2 * 4, "{at}");
            assert!(work.modules_started <= 2 * 4, "{at}");
            assert!(work.executor_rounds <= 4, "{at}");
            // Each module commands its limbs once a period, a grab also closes its hand.
            assert!(work.plant_commands <= 2 * 2 * 4, "{at}");
            // About a dozen reads per module stepped (its limbs' states and grasps, the
            // controls' reading), for at most eight modules.
            assert!(work.plant_reads <= 12 * 8, "{at}");
            assert!(work.comparisons <= 2 * 4, "{at}");
            // And something ran.
            assert!(work.modules_stepped >= 2 && work.plant_reads > 0, "{at}");
        }
    }
}

#[test]
fn a_driven_car_is_traced_its_speed_place_and_engine_in_the_signals_and_on_the_road_in_tf() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let text = format!(
        "cockpit = \"{0}/cockpit/compact_car_assisted.toml\"\nsystem = \"{0}/systems/cockpit.toml\"\nstop_after_s = 60.0\n[[command]]\nname = \"StartOff\"\nat_s = 0.0\n[road]\n",
        root.display()
    );
    let scenario = chauffeur_harness::scenario::parse_scenario(Path::new("driven.toml"), &text)
        .unwrap_or_else(|e| panic!("{}", e[0].1.header(&e[0].0)));
    let dir = scratch("driven");
    let (_, summary) = traced(&scenario, &no_wall_time(), &dir);
    assert!(summary.success);
    let signals = read(&dir, "signals.csv");
    let header: Vec<&str> = signals.lines().next().unwrap().split(',').collect();
    let column = |name: &str| {
        header
            .iter()
            .position(|c| *c == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let last: Vec<f64> = signals
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap_or(f64::NAN))
        .collect();
    // At StartOff's end the car moves in first: speed, distance and a running engine.
    assert!(
        last[column("car_speed_mps")] > 1.0,
        "{:?}",
        last[column("car_speed_mps")]
    );
    assert!(last[column("car_x_m")] > 1.0);
    assert!(last[column("engine_rpm")] > 700.0);
    // `/tf` places the car on the road.
    let bytes = std::fs::read(dir.join("trace.mcap")).unwrap();
    let on_road = mcap::MessageStream::new(&bytes)
        .expect("an MCAP file")
        .filter_map(Result::ok)
        .filter(|m| m.channel.topic == "/tf")
        .any(|m| {
            let text = String::from_utf8_lossy(&m.data);
            text.contains("\"parent_frame_id\":\"road\"")
                && text.contains("\"child_frame_id\":\"car\"")
        });
    assert!(on_road, "no road → car transform in /tf");
    let _ = std::fs::remove_dir_all(&dir);
}
