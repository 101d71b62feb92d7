//! The scenario streams (`scenarios/streams/*.txt`) through the whole cockpit system, as
//! `chauffeur generate` prints them for a fixed seed: the exact dispatched commands, terminals,
//! ticks, durations and car states are snapshots in `tests/snapshots/`, the model must report
//! nothing, and each stream ends as a drive must: the car stopped and parked (the model judges
//! end of input so), every grammar complete.
//! Run with `UPDATE_SNAPSHOTS=1` to rewrite the snapshots after an intended change, then review
//! the diff.

use std::path::PathBuf;
use std::process::{Command, Stdio};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn run_stream(name: &str) -> String {
    let stream = std::fs::File::open(root().join("scenarios/streams").join(format!("{name}.txt")))
        .expect("stream file");
    let out = Command::new(env!("CARGO_BIN_EXE_chauffeur"))
        .args(["generate", "scenarios/systems/cockpit.toml", "--seed", "7"])
        .current_dir(root())
        .stdin(Stdio::from(stream))
        .output()
        .expect("run chauffeur");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

fn check(name: &str) {
    let got = run_stream(name);
    let end: serde_json::Value = got
        .lines()
        .last()
        .and_then(|line| serde_json::from_str(line).ok())
        .expect("an end-of-input line");
    assert_eq!(end["car"]["band"], "stopped", "{name}: {end}");
    assert_eq!(end["complete"], true, "{name}: {end}");
    for line in got.lines() {
        let value: serde_json::Value = serde_json::from_str(line).expect("json line");
        assert!(
            value.get("violations").is_none(),
            "{name}: the model reported: {line}"
        );
        if value.get("end").is_none() {
            assert_eq!(value["accepted"], true, "{name}: {line}");
            assert!(
                value["ticks"].as_array().is_some_and(|t| !t.is_empty()),
                "{name}: {line}"
            );
        }
    }
    let path = root().join("tests/snapshots").join(format!("{name}.jsonl"));
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        std::fs::write(&path, &got).expect("write snapshot");
        return;
    }
    let expected = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (run with UPDATE_SNAPSHOTS=1 to create it)",
            path.display()
        )
    });
    if got != expected {
        let first = got
            .lines()
            .zip(expected.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(0);
        panic!(
            "{name}: output differs from {} at line {}\n--- expected\n{}\n--- actual\n{}\n(UPDATE_SNAPSHOTS=1 rewrites it)",
            path.display(),
            first + 1,
            expected.lines().nth(first).unwrap_or(""),
            got.lines().nth(first).unwrap_or("")
        );
    }
}

#[test]
fn start_off() {
    check("start_off");
}

#[test]
fn lane_change() {
    check("lane_change");
}

#[test]
fn parking() {
    check("parking");
}

#[test]
fn emergency_stop() {
    check("emergency_stop");
}

#[test]
fn stop_and_go() {
    check("stop_and_go");
}
