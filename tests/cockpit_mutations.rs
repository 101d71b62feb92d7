//! One-line mistakes in the shipped cockpit's grammars that a driving examiner would fail, each
//! caught by `verify` as the violation kind it should be: so the clean verdict on the shipped
//! files (interpreter/tests/verify.rs) is a verdict of rules that can fail, not an empty search.
//!
//! Each case copies the cockpit's grammars, bindings and system file to a fresh folder, replaces
//! one piece of text in one of them (every occurrence; the text must occur), and searches the
//! copy breadth first, up to a bound a little above the shipped cockpit's 2771 states: a broken
//! variant may have far more states (its mistakes multiply them), and a violation found before
//! the bound is as real as one found by an exhaustive search.

use chauffeur_interpreter::{load_system, verify, Report, VerifyConfig, ViolationKind};
use std::fs;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A copy of the cockpit with `from` replaced by `to` in `file` (relative to `scenarios/`).
fn mutated_cockpit(case: &str, file: &str, from: &str, to: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("chauffeur-mutation-{}-{case}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    for sub in ["grammars", "bindings", "systems"] {
        fs::create_dir_all(dir.join(sub)).expect("temp folder");
        for entry in fs::read_dir(root().join("scenarios").join(sub)).expect("scenarios folder") {
            let path = entry.expect("entry").path();
            if path.extension().is_some_and(|e| e == "cfg" || e == "toml") {
                let name = path.file_name().expect("file name");
                fs::copy(&path, dir.join(sub).join(name)).expect("copy");
            }
        }
    }
    let target = dir.join(file);
    let text = fs::read_to_string(&target).expect("file to mutate");
    assert!(text.contains(from), "{case}: `{from}` is not in {file}");
    fs::write(&target, text.replace(from, to)).expect("write mutation");
    dir
}

fn report_of(dir: &Path) -> Report {
    let loaded = load_system(&dir.join("systems/cockpit.toml"))
        .unwrap_or_else(|errors| panic!("{errors:?}"));
    let bindings = loaded.bindings.expect("bindings");
    let config = VerifyConfig {
        max_states: 4000,
        ..VerifyConfig::default()
    };
    verify(&loaded.system, &bindings, &config, |_, _| {}).expect("verify")
}

fn assert_caught(case: &str, file: &str, from: &str, to: &str, kind: ViolationKind) {
    let dir = mutated_cockpit(case, file, from, to);
    let report = report_of(&dir);
    let _ = fs::remove_dir_all(&dir);
    let kinds: Vec<ViolationKind> = report.violations.iter().map(|f| f.violation.kind).collect();
    assert!(
        kinds.contains(&kind),
        "{case}: expected {kind:?}, found {kinds:?}"
    );
}

/// The mistake makes the central grammar offer `task` where a component refuses it.
fn assert_refused(case: &str, file: &str, from: &str, to: &str, task: &str) {
    let dir = mutated_cockpit(case, file, from, to);
    let report = report_of(&dir);
    let _ = fs::remove_dir_all(&dir);
    assert!(
        report.refusals.iter().any(|r| r.task == task),
        "{case}: expected {task} refused, found refusals {:?} and violations {:?}",
        report
            .refusals
            .iter()
            .map(|r| (r.task.as_str(), r.command.as_str()))
            .collect::<Vec<_>>(),
        report
            .violations
            .iter()
            .map(|f| f.violation.kind)
            .collect::<Vec<_>>()
    );
}

const CENTRAL: &str = "grammars/cockpit_central.cfg";

#[test]
fn the_wheel_regrabs_while_the_hand_still_holds_the_lever() {
    // StopWorkWithLever reaching the wheel first: its regrab comes before the lever's release.
    assert_caught(
        "stop_order",
        "systems/cockpit.toml",
        r#"StopWorkWithLever = ["lever", "wheel"]"#,
        r#"StopWorkWithLever = ["wheel", "lever"]"#,
        ViolationKind::LimbOnTwoControls,
    );
}

#[test]
fn both_hands_leave_the_wheel_for_the_lever() {
    assert_caught(
        "both_hands_off",
        "grammars/wheel_lever.cfg",
        "| WorkWithLever ReleaseR LeftAlone GrabR",
        "| WorkWithLever ReleaseR ReleaseL LeftAlone GrabL GrabR",
        ViolationKind::HandsOffWheel,
    );
}

#[test]
fn the_handbrake_comes_off_before_the_clutch_bites() {
    assert_caught(
        "handbrake_early",
        CENTRAL,
        "'clutch.ClutchBite' 'WorkWithHandbrake' 'handbrake.Disengage' 'StopWorkWithHandbrake'",
        "'WorkWithHandbrake' 'handbrake.Disengage' 'StopWorkWithHandbrake' 'clutch.ClutchBite'",
        ViolationKind::CarNotHeld,
    );
}

#[test]
fn moving_off_in_third() {
    assert_caught(
        "third",
        CENTRAL,
        "'lever.To1'",
        "'lever.To3'",
        ViolationKind::WrongGearToMoveOff,
    );
}

#[test]
fn a_stop_without_neutral_stalls() {
    assert_caught(
        "no_neutral",
        CENTRAL,
        "'WorkWithLever' 'lever.ToN' 'StopWorkWithLever' 'clutch.ClutchOut'",
        "'clutch.ClutchOut'",
        ViolationKind::Stall,
    );
}

#[test]
fn the_throttle_stays_down_through_a_shift() {
    assert_caught(
        "throttle_shift",
        CENTRAL,
        "'accelerator.Lift' 'clutch.ClutchIn' 'WorkWithLever'",
        "'clutch.ClutchIn' 'WorkWithLever'",
        ViolationKind::ThrottleDuringShift,
    );
}

#[test]
fn a_lane_change_to_the_left_signals_right() {
    assert_caught(
        "wrong_signal",
        CENTRAL,
        "'stalk.SignalLeft'",
        "'stalk.SignalRight'",
        ViolationKind::SteerWithoutSignal,
    );
}

#[test]
fn a_lane_change_steers_before_the_signal_has_shown_two_seconds() {
    assert_caught(
        "short_signal",
        CENTRAL,
        "'stalk.Hold' ",
        "",
        ViolationKind::SteerWithoutSignal,
    );
}

#[test]
fn a_lane_change_leaves_the_signal_on() {
    assert_caught(
        "signal_on",
        CENTRAL,
        "'WorkWithStalk' 'stalk.SignalOff' 'StopWorkWithStalk' ",
        "",
        ViolationKind::SignalLeftOn,
    );
}

#[test]
fn a_lane_change_that_is_not_an_s_curve() {
    // Out two steps and back: the car ends pointing into the new lane.
    assert_caught(
        "no_s_curve",
        CENTRAL,
        "'wheel.ToLeft' 'wheel.ToLeft' 'wheel.ToRight' 'wheel.ToRight' 'wheel.ToRight' 'wheel.ToRight' 'wheel.ToLeft' 'wheel.ToLeft'",
        "'wheel.ToLeft' 'wheel.ToLeft' 'wheel.ToRight' 'wheel.ToRight'",
        ViolationKind::NotSCurve,
    );
}

#[test]
fn parking_without_the_handbrake() {
    assert_caught(
        "no_handbrake",
        CENTRAL,
        "'WorkWithHandbrake' 'handbrake.Engage' 'StopWorkWithHandbrake' 'brake.Lift' Park",
        "'brake.Lift' Park",
        ViolationKind::CarNotHeld,
    );
}

#[test]
fn an_emergency_stop_that_turns_the_wheel() {
    assert_caught(
        "estop_turns",
        CENTRAL,
        "'brake.Press' 'brake.Hold' 'brake.Hold' 'WorkWithLever'",
        "'brake.Press' 'brake.Hold' 'brake.Hold' 'wheel.ToLeft' 'wheel.Break' 'WorkWithLever'",
        ViolationKind::WheelNotAsIntended,
    );
}

#[test]
fn a_shift_up_without_the_clutch_is_refused_not_silent() {
    // The clutch is up when the shift asks it out: the clutch refuses, and verify says so.
    assert_refused(
        "shift_no_clutch",
        CENTRAL,
        "'accelerator.Lift' 'clutch.ClutchIn' 'WorkWithLever' 'lever.Up'",
        "'accelerator.Lift' 'WorkWithLever' 'lever.Up'",
        "ShiftUp",
    );
}

#[test]
fn a_clutch_that_cannot_come_up_refuses_every_shift() {
    assert_refused(
        "clutch_stuck",
        "grammars/clutch.cfg",
        "Down -> ClutchOut 'CUP' 'LFO' S | ",
        "Down -> ",
        "ShiftUp",
    );
}

#[test]
fn a_stop_that_selects_neutral_before_the_car_stands() {
    assert_caught(
        "stop_no_holds",
        CENTRAL,
        "'brake.Press' 'brake.Hold' 'brake.Hold' 'brake.Hold' 'WorkWithLever' 'lever.ToN'",
        "'brake.Press' 'WorkWithLever' 'lever.ToN'",
        ViolationKind::CoastingInNeutral,
    );
}

#[test]
fn reverse_selected_while_moving() {
    assert_caught(
        "reverse",
        CENTRAL,
        "'lever.Down'",
        "'lever.ToR'",
        ViolationKind::GearAgainstTravel,
    );
}

#[test]
fn the_handbrake_pulled_while_braking_to_a_stop() {
    assert_caught(
        "handbrake_moving",
        CENTRAL,
        "'brake.Press' 'brake.Hold' 'brake.Hold' 'brake.Hold' 'WorkWithLever' 'lever.ToN'",
        "'brake.Press' 'WorkWithHandbrake' 'handbrake.Engage' 'StopWorkWithHandbrake' 'brake.Hold' 'brake.Hold' 'brake.Hold' 'WorkWithLever' 'lever.ToN'",
        ViolationKind::HandbrakeWhileMoving,
    );
}

#[test]
fn moving_off_with_the_handbrake_on_stalls() {
    // The car never moves; the clutch comes up in first at a standstill.
    assert_caught(
        "handbrake_on",
        CENTRAL,
        "'clutch.ClutchBite' 'WorkWithHandbrake' 'handbrake.Disengage' 'StopWorkWithHandbrake' 'clutch.ClutchOut'",
        "'clutch.ClutchBite' 'clutch.ClutchOut'",
        ViolationKind::Stall,
    );
}

#[test]
fn starting_off_on_the_bite_point_rides_the_clutch() {
    assert_caught(
        "ride",
        CENTRAL,
        "'StopWorkWithHandbrake' 'clutch.ClutchOut' StartOff",
        "'StopWorkWithHandbrake' StartOff",
        ViolationKind::ClutchRiding,
    );
}

#[test]
fn the_left_foot_put_on_the_brake() {
    assert_caught(
        "left_foot_brake",
        "bindings/cockpit.toml",
        "terminal = \"brake.RFB\"\nlimb = \"right_foot\"",
        "terminal = \"brake.RFB\"\nlimb = \"left_foot\"",
        ViolationKind::PedalFoot,
    );
}

#[test]
fn the_left_foot_put_on_the_accelerator() {
    assert_caught(
        "left_foot_accelerator",
        "bindings/cockpit.toml",
        "terminal = \"accelerator.RFA\"\nlimb = \"right_foot\"",
        "terminal = \"accelerator.RFA\"\nlimb = \"left_foot\"",
        ViolationKind::PedalFoot,
    );
}
