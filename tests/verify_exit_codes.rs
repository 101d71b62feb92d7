//! `chauffeur verify`'s exit codes as a CI gate sees them: 0 only for an exhaustive clean
//! search, 3 for a search a bound stopped before it found anything, 1 for findings.

use std::process::{Command, Output};

fn chauffeur(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_chauffeur"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run chauffeur")
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn a_bounded_search_is_not_a_pass() {
    let out = chauffeur(&[
        "verify",
        "scenarios/systems/cockpit.toml",
        "--max-states",
        "200",
    ]);
    assert_eq!(out.status.code(), Some(3));
    let text = stdout(&out);
    assert!(
        text.starts_with("explored 200 states and 2408 transitions in "),
        "{text}"
    );
    assert!(
        text.contains(
            "; stopped at the bound of 200 states: NOT exhaustive (raise --max-states)\n"
        ),
        "{text}"
    );
    assert!(
        text.ends_with(
            "violations: none\nrefused tasks: none\ndeadlocks: not judged (not exhaustive)\ntask commands never accepted: not judged (not exhaustive)\n"
        ),
        "{text}"
    );
}

#[test]
fn one_state_is_not_exhaustive_and_judges_no_command_never_accepted() {
    let out = chauffeur(&[
        "verify",
        "scenarios/systems/cockpit.toml",
        "--max-states",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(3));
    let text = stdout(&out);
    assert!(
        text.starts_with("explored 1 states and 21 transitions"),
        "{text}"
    );
    assert!(
        text.ends_with("task commands never accepted: not judged (not exhaustive)\n"),
        "{text}"
    );
}

#[test]
fn zero_states_is_a_usage_error() {
    let out = chauffeur(&[
        "verify",
        "scenarios/systems/cockpit.toml",
        "--max-states",
        "0",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("expected at least 1"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn the_memory_bound_stops_verify() {
    let out = chauffeur(&[
        "verify",
        "scenarios/systems/cockpit.toml",
        "--max-memory-mib",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(3));
    let text = stdout(&out);
    assert!(
        text.contains("stopped at the memory bound of 1 MiB (estimated "),
        "{text}"
    );
    assert!(
        text.contains(" MiB held): NOT exhaustive (raise --max-memory-mib)\n"),
        "{text}"
    );
}

#[test]
fn a_violation_found_by_a_bounded_search_is_a_finding() {
    let out = chauffeur(&[
        "verify",
        "grammar/testdata/systems/broken_cockpit.toml",
        "--max-states",
        "5",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stdout(&out).contains(
            "violation: limb_on_two_controls at lever.PLV: right_hand grabs the gear_lever while it holds the wheel\n"
        ),
        "{}",
        stdout(&out)
    );
}
