//! End-to-end tests of the `chauffeur` program: exit codes, messages, the transcript format,
//! line-by-line answers on a live pipe, and byte-identical output for the same seed.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn wheel() -> PathBuf {
    root().join("scenarios/grammars/wheel.cfg")
}

fn chauffeur(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_chauffeur"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("run chauffeur")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn path(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// Shows expected and actual as two blocks when they differ.
macro_rules! assert_lines {
    ($actual:expr, $expected:expr) => {{
        let actual: Vec<String> = $actual.lines().map(str::to_string).collect();
        let expected: Vec<String> = $expected.iter().map(|s: &&str| s.to_string()).collect();
        assert!(
            actual == expected,
            "\n--- expected\n{}\n--- actual\n{}\n",
            expected.join("\n"),
            actual.join("\n")
        );
    }};
}

#[test]
fn check_clean_file_exits_0() {
    let out = chauffeur(&["check", "scenarios/grammars/wheel.cfg"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_lines!(text(&out.stdout), ["scenarios/grammars/wheel.cfg: ok"]);
}

#[test]
fn check_errors_exit_1_with_position_caret_and_help() {
    let out = chauffeur(&[
        "check",
        "tests/fixtures/undefined.cfg",
        "tests/fixtures/cycle.cfg",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let stdout = text(&out.stdout);
    assert!(
        stdout
            .contains("tests/fixtures/undefined.cfg:3:9: error: undefined nonterminal `A` [G010]"),
        "{stdout}"
    );
    assert!(
        stdout.contains("3 │ S -> Go A\n  │         ^ used here but never defined"),
        "{stdout}"
    );
    assert!(
        stdout.contains("tests/fixtures/cycle.cfg:3:10: error: recursion behind terminals without a command: S -> A -> 'x' A [G020]"),
        "{stdout}"
    );
    assert!(
        stdout.contains("help: put a command before the recursive `A`"),
        "{stdout}"
    );
    assert!(stdout.ends_with("2 errors, 0 warnings\n"), "{stdout}");
}

#[test]
fn check_warnings_alone_exit_0() {
    let out = chauffeur(&["check", "tests/fixtures/warning.cfg"]);
    assert_eq!(out.status.code(), Some(0));
    let stdout = text(&out.stdout);
    assert!(
        stdout.starts_with(
            "tests/fixtures/warning.cfg:4:1: warning: command `Halt` can never be accepted [G103]"
        ),
        "{stdout}"
    );
}

#[test]
fn check_json_is_one_array_for_tools() {
    let out = chauffeur(&[
        "check",
        "--format",
        "json",
        "tests/fixtures/undefined.cfg",
        "tests/fixtures/missing.cfg",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let value: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let items = value.as_array().expect("array");
    assert_eq!(items.len(), 2);
    assert_eq!(items[0]["code"], "G010");
    assert_eq!(items[0]["line"], 3);
    assert_eq!(items[0]["column"], 9);
    assert_eq!(items[0]["severity"], "error");
    assert_eq!(items[0]["file"], "tests/fixtures/undefined.cfg");
    assert_eq!(items[1]["code"], "G000");
    assert!(items[1]["message"]
        .as_str()
        .unwrap_or("")
        .starts_with("cannot read the file"));
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(chauffeur(&["check"]).status.code(), Some(2));
    assert_eq!(chauffeur(&["generate"]).status.code(), Some(2));
    let out = chauffeur(&["generate", path(&wheel()), "--mode", "lazy"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("invalid value 'lazy'"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn generate_prints_the_spec_transcript() {
    let out = chauffeur(&[
        "generate",
        path(&wheel()),
        "--policy",
        "first",
        "--commands",
        "ToLeft Finish Foo ToLeft Break Finish",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_lines!(
        text(&out.stdout),
        [
            r#"{"command":"ToLeft","accepted":true,"emitted":["PL1","LWL"]}"#,
            r#"{"command":"Finish","accepted":false,"reason":"not valid now","valid":["ToLeft","ToRight","Break"],"emitted":[]}"#,
            r#"{"command":"Foo","accepted":false,"reason":"unknown command","emitted":[]}"#,
            r#"{"command":"ToLeft","accepted":true,"emitted":["LWL"]}"#,
            r#"{"command":"Break","accepted":true,"emitted":["BRK"]}"#,
            r#"{"command":"Finish","accepted":true,"emitted":["LR","FIN"]}"#,
            r#"{"end":true,"complete":true,"emitted":[]}"#,
        ]
    );
}

#[test]
fn generate_paper_mode_keeps_the_lag() {
    let out = chauffeur(&[
        "generate",
        path(&wheel()),
        "--policy",
        "first",
        "--mode",
        "paper",
        "--commands",
        "ToLeft Break Finish",
    ]);
    assert_lines!(
        text(&out.stdout),
        [
            r#"{"command":"ToLeft","accepted":true,"emitted":["PL1"]}"#,
            r#"{"command":"Break","accepted":true,"emitted":["LWL"]}"#,
            r#"{"command":"Finish","accepted":true,"emitted":["BRK","LR"]}"#,
            r#"{"end":true,"complete":true,"emitted":["FIN"]}"#,
        ]
    );
}

#[test]
fn generate_answers_each_stdin_line_at_once() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_chauffeur"))
        .args(["generate", path(&wheel()), "--seed", "3"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn");
    let mut stdin = child.stdin.take().expect("stdin");
    let mut stdout = BufReader::new(child.stdout.take().expect("stdout"));
    // Each answer is read before the next command is written: this would block forever if
    // the program buffered its output.
    let mut answers = Vec::new();
    for command in ["ToLeft", "", "# a comment", "Break", "Nope", "Finish"] {
        writeln!(stdin, "{command}").expect("write");
        stdin.flush().expect("flush");
        if command.is_empty() || command.starts_with('#') {
            continue;
        }
        let mut line = String::new();
        stdout.read_line(&mut line).expect("read");
        answers.push(line);
    }
    drop(stdin);
    let mut end = String::new();
    stdout.read_line(&mut end).expect("read end");
    assert!(child.wait().expect("wait").success());
    assert!(
        answers[0].starts_with(r#"{"command":"ToLeft","accepted":true"#),
        "{answers:?}"
    );
    assert!(
        answers[1].starts_with(r#"{"command":"Break","accepted":true,"emitted":["BRK"]"#),
        "{answers:?}"
    );
    assert_eq!(
        answers[2],
        "{\"command\":\"Nope\",\"accepted\":false,\"reason\":\"unknown command\",\"emitted\":[]}\n"
    );
    assert!(
        answers[3].starts_with(r#"{"command":"Finish","accepted":true"#),
        "{answers:?}"
    );
    assert_eq!(end, "{\"end\":true,\"complete\":true,\"emitted\":[]}\n");
}

#[test]
fn same_seed_same_bytes_and_the_default_seed_is_named() {
    let commands = "ToLeft ToLeft Break ToRight Break ToLeft Break Finish";
    let run = |seed: Option<&str>| {
        let wheel = wheel();
        let mut args = vec!["generate", path(&wheel), "--commands", commands];
        if let Some(seed) = seed {
            args.extend(["--seed", seed]);
        }
        chauffeur(&args)
    };
    let a = run(Some("42"));
    let b = run(Some("42"));
    assert_eq!(a.stdout, b.stdout);
    assert!(a.stderr.is_empty(), "{}", text(&a.stderr));
    let default = run(None);
    assert!(
        text(&default.stderr).contains("default seed 1"),
        "{}",
        text(&default.stderr)
    );
    assert_eq!(default.stdout, run(Some("1")).stdout);
    // Different seeds do choose differently on this stream (grab points, hands, regrabs).
    let outputs: std::collections::HashSet<Vec<u8>> = (0..8)
        .map(|seed| run(Some(&seed.to_string())).stdout)
        .collect();
    assert!(outputs.len() > 1, "eight seeds gave one transcript");
}

#[test]
fn generate_refuses_a_bad_grammar_without_output() {
    let out = chauffeur(&["generate", "tests/fixtures/cycle.cfg", "--commands", "Go"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("tests/fixtures/cycle.cfg:3:10: error:"),
        "{stderr}"
    );
    assert!(
        stderr.contains("chauffeur: error: tests/fixtures/cycle.cfg has errors"),
        "{stderr}"
    );
    let missing = chauffeur(&["generate", "tests/fixtures/missing.cfg", "--commands", "Go"]);
    assert_eq!(missing.status.code(), Some(1));
    assert!(
        text(&missing.stderr).contains("tests/fixtures/missing.cfg: cannot read"),
        "{}",
        text(&missing.stderr)
    );
}

#[test]
fn a_bound_stops_the_run_and_keeps_what_was_written() {
    let commands = vec!["Go"; 100].join(" ");
    let out = chauffeur(&[
        "generate",
        "tests/fixtures/ambiguous.cfg",
        "--policy",
        "first",
        "--max-forms",
        "50",
        "--commands",
        &commands,
    ]);
    assert_eq!(out.status.code(), Some(1));
    let stdout = text(&out.stdout);
    let n_lines = stdout.lines().count();
    assert!(
        (20..30).contains(&n_lines),
        "{n_lines} lines before the bound"
    );
    assert!(stdout
        .lines()
        .all(|l| l == r#"{"command":"Go","accepted":true,"emitted":[]}"#));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("exceeds the limit of 50; consider raising --max-forms"),
        "{stderr}"
    );
}

#[test]
fn states_counts_and_draws_the_graph() {
    let out = chauffeur(&["states", path(&wheel())]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.starts_with("states: "), "{stdout}");
    assert!(stdout.contains("transitions: "), "{stdout}");
    assert!(!stdout.contains("not complete"), "{stdout}");
    let dot = chauffeur(&["states", path(&wheel()), "--dot"]);
    let graph = text(&dot.stdout);
    assert!(graph.starts_with("digraph states {"), "{graph}");
    assert!(graph.contains("[label=\"ToLeft / PL1 LWL\"]"), "{graph}");
    assert!(graph.contains("doublecircle"), "{graph}");
    assert!(text(&dot.stderr).starts_with("states: "));
    let bounded = chauffeur(&["states", "tests/fixtures/ambiguous.cfg", "--max", "5"]);
    let stdout = text(&bounded.stdout);
    assert!(stdout.starts_with("states: 5\n"), "{stdout}");
    assert!(
        stdout.contains("stopped at the bound of 5 states"),
        "{stdout}"
    );
    let memory = chauffeur(&[
        "states",
        "tests/fixtures/ambiguous.cfg",
        "--max-memory-mib",
        "0",
    ]);
    let stdout = text(&memory.stdout);
    assert!(stdout.starts_with("states: 1\n"), "{stdout}");
    assert!(
        stdout.contains("stopped at the memory bound of 0 MiB"),
        "{stdout}"
    );
}

#[test]
fn systems_check_and_generate() {
    let out = chauffeur(&["check", "grammar/testdata/systems/lever.toml"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
    assert_lines!(
        text(&out.stdout),
        ["grammar/testdata/systems/lever.toml: ok"]
    );
    let out = chauffeur(&[
        "generate",
        "grammar/testdata/systems/lever.toml",
        "--policy",
        "first",
        "--commands",
        "Reverse ShiftTo1 Done",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_lines!(
        text(&out.stdout),
        [
            r#"{"command":"Reverse","accepted":false,"reason":"refused by a component","component":"lever","refused":"lever.ToR","dispatched":[],"emitted":[]}"#,
            r#"{"command":"ShiftTo1","accepted":true,"dispatched":["clutch.ClutchIn","WorkWithLever","wheel.Break","lever.To1","StopWorkWithLever","clutch.ClutchOut"],"emitted":["clutch.LFC","clutch.CDN","lever.PLV","wheel.PL1","wheel.BRK","lever.X12","lever.NF","wheel.LR","lever.RLV","clutch.CUP","clutch.LFO"]}"#,
            r#"{"command":"Done","accepted":true,"dispatched":["wheel.Finish"],"emitted":["wheel.FIN"]}"#,
            r#"{"end":true,"complete":true,"dispatched":[],"emitted":[]}"#,
        ]
    );
}

#[test]
fn a_broken_system_names_the_file_of_each_error() {
    let out = chauffeur(&["check", "tests/fixtures/broken_system.toml"]);
    assert_eq!(out.status.code(), Some(1));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("tests/fixtures/broken_system.toml:6:18: error: component `wheel` shares `WorkWithLever`, but its grammar has no such command [G032]"), "{stdout}");
    assert!(
        stdout.contains("tests/fixtures/cycle.cfg:3:10: error: recursion behind terminals"),
        "{stdout}"
    );
    let generate = chauffeur(&[
        "generate",
        "tests/fixtures/broken_system.toml",
        "--commands",
        "x",
    ]);
    assert_eq!(generate.status.code(), Some(1));
    assert!(generate.stdout.is_empty());
}

#[test]
fn verify_reports_clean_or_a_counterexample_that_generate_reproduces() {
    let clean = chauffeur(&["verify", "scenarios/systems/cockpit.toml"]);
    assert_eq!(clean.status.code(), Some(0), "{}", text(&clean.stdout));
    let stdout = text(&clean.stdout);
    assert!(stdout.contains("; exhaustive\n"), "{stdout}");
    assert!(
        stdout.contains("violations: none\nrefused tasks: none\ndeadlocks: none\ntask commands never accepted: none\n"),
        "{stdout}"
    );

    let broken = chauffeur(&["verify", "grammar/testdata/systems/broken_cockpit.toml"]);
    assert_eq!(broken.status.code(), Some(1));
    let stdout = text(&broken.stdout);
    let line = stdout
        .lines()
        .skip_while(|l| !l.starts_with("violation: limb_on_two_controls at lever.PLV"))
        .nth(1)
        .expect("a reproduce line after the violation");
    let command = line
        .trim()
        .strip_prefix("reproduce: chauffeur ")
        .expect("a chauffeur command");
    // Split the printed command line like a shell would (quoted arguments).
    let mut args = Vec::new();
    let mut rest = command;
    while let Some(start) = rest.find(|c: char| !c.is_whitespace()) {
        rest = &rest[start..];
        if let Some(quoted) = rest.strip_prefix('"') {
            let end = quoted.find('"').expect("closing quote");
            args.push(quoted[..end].to_string());
            rest = &quoted[end + 1..];
        } else {
            let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
            args.push(rest[..end].to_string());
            rest = &rest[end..];
        }
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let replay = chauffeur(&args);
    assert_eq!(replay.status.code(), Some(0), "{}", text(&replay.stderr));
    assert!(
        text(&replay.stdout).contains(r#"{"kind":"limb_on_two_controls","terminal":"lever.PLV","message":"right_hand grabs the gear_lever while it holds the wheel"}"#),
        "{}",
        text(&replay.stdout)
    );
}

#[test]
fn bindings_errors_name_the_file_and_position() {
    let out = chauffeur(&["check", "tests/fixtures/bad_bindings_system.toml"]);
    assert_eq!(out.status.code(), Some(1));
    let stdout = text(&out.stdout);
    for expected in [
        "tests/fixtures/bad_bindings.toml:4:11: error: unknown control `steering` [G040]",
        "tests/fixtures/bad_bindings.toml:9:12: error: binding for `clutch.XYZ`, which is not a terminal of the system [G042]",
        "tests/fixtures/bad_bindings.toml:16:12: error: `clutch.LFC` is bound twice [G043]",
        "error: terminal `clutch.CDN` has no binding [G041]",
    ] {
        assert!(stdout.contains(expected), "missing `{expected}` in\n{stdout}");
    }
}

#[test]
fn sim_prints_a_json_summary_and_refuses_a_broken_cockpit() {
    let out = chauffeur(&[
        "sim",
        "scenarios/cockpit/compact_car.toml",
        "--seconds",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let value: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON line");
    for key in [
        "steps",
        "wall_s",
        "us_per_step",
        "wheel_rms_error_deg",
        "wheel_max_error_deg",
        "max_squeeze_force_n",
        "grasp_slips",
        "max_ik_residual_m",
    ] {
        assert!(value.get(key).is_some(), "no `{key}` in {value}");
    }
    assert_eq!(value["steps"], 1000);
    assert_eq!(value["grasp_slips"], 0);
    assert!(
        value["max_ik_residual_m"]
            .as_f64()
            .is_some_and(|r| r < 1e-3),
        "{value}"
    );
    let broken = chauffeur(&[
        "sim",
        "tests/fixtures/broken_cockpit.toml",
        "--seconds",
        "1",
    ]);
    assert_eq!(broken.status.code(), Some(1));
    assert!(broken.stdout.is_empty());
    assert!(
        text(&broken.stderr).contains("tests/fixtures/broken_cockpit.toml:13:16: error: `wheel.rim_radius_m` is 0, expected a radius between 0.1 and 0.4 m"),
        "{}",
        text(&broken.stderr)
    );
}

#[test]
fn characterize_writes_a_csv_and_a_png_per_mechanism() {
    let out = std::env::temp_dir().join(format!("chauffeur-characterize-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let run = chauffeur(&[
        "characterize",
        "scenarios/cockpit/compact_car.toml",
        "--out",
        path(&out),
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    for name in [
        "wheel_torque_angle",
        "accelerator_force_travel",
        "brake_force_travel",
        "clutch_force_travel",
        "lever_select_across_gates",
        "lever_shift_along_gate",
        "stalk_force_angle",
        "handbrake_force_angle",
    ] {
        let csv = std::fs::read_to_string(out.join(format!("{name}.csv")))
            .unwrap_or_else(|e| panic!("{name}.csv: {e}"));
        let mut lines = csv.lines();
        let header = lines.next().unwrap_or("");
        assert!(
            header.contains('(') && header.contains(','),
            "{name}: header {header:?}"
        );
        let rows: Vec<&str> = lines.collect();
        assert!(rows.len() > 100, "{name}: {} rows", rows.len());
        assert!(
            rows.iter().all(|r| r
                .split(',')
                .all(|v| v.parse::<f64>().is_ok_and(f64::is_finite))),
            "{name}: a bad row"
        );
        let png = std::fs::read(out.join(format!("{name}.png")))
            .unwrap_or_else(|e| panic!("{name}.png: {e}"));
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{name}.png is not a PNG");
    }
    // The brake's characteristic is progressive: the force rises faster near the end.
    let brake = std::fs::read_to_string(out.join("brake_force_travel.csv")).unwrap();
    let force_at = |travel: f64| {
        brake
            .lines()
            .skip(1)
            .filter_map(|l| l.split_once(','))
            .filter_map(|(x, y)| Some((x.parse::<f64>().ok()?, y.parse::<f64>().ok()?)))
            .find(|&(x, _)| x >= travel)
            .map(|(_, y)| y)
            .expect("a point")
    };
    assert!(
        force_at(0.9) - force_at(0.6) > force_at(0.4) - force_at(0.1),
        "not progressive"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn sim_holds_pedals_with_the_feet_and_refuses_bad_holds() {
    let held = chauffeur(&[
        "sim",
        "scenarios/cockpit/compact_car.toml",
        "--seconds",
        "2",
        "--pedal",
        "brake=0.5",
        "--pedal",
        "clutch=0.8",
    ]);
    assert_eq!(held.status.code(), Some(0), "{}", text(&held.stderr));
    let value: serde_json::Value = serde_json::from_str(text(&held.stdout).trim()).expect("JSON");
    let pedals = value["pedals"].as_array().expect("pedals");
    assert_eq!(pedals.len(), 2);
    assert_eq!(pedals[0]["pedal"], "brake");
    assert_eq!(pedals[1]["pedal"], "clutch");
    for hold in pedals {
        let commanded = hold["commanded"].as_f64().expect("commanded");
        let mean = hold["mean_travel"].as_f64().expect("mean");
        assert!((mean - commanded).abs() < 0.02, "{hold}");
        assert!(
            hold["max_contact_force_n"].as_f64().expect("force") > 5.0,
            "{hold}"
        );
    }
    for (args, expected) in [
        (
            vec!["--pedal", "gas=1"],
            "--pedal gas=1: unknown pedal `gas`, expected accelerator, brake or clutch",
        ),
        (
            vec!["--pedal", "brake=1.5"],
            "--pedal brake=1.5: the travel must be a fraction of full travel from 0 to 1",
        ),
        (
            vec!["--pedal", "brake=0.5", "--pedal", "accelerator=0.2"],
            "the right foot cannot hold both the brake and the accelerator",
        ),
    ] {
        let mut all = vec![
            "sim",
            "scenarios/cockpit/compact_car.toml",
            "--seconds",
            "1",
        ];
        all.extend(args);
        let refused = chauffeur(&all);
        assert_eq!(refused.status.code(), Some(1));
        assert!(refused.stdout.is_empty());
        assert!(
            text(&refused.stderr).contains(expected),
            "{}",
            text(&refused.stderr)
        );
    }
}
