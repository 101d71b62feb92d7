//! The driving rules, one data table: each case a named tick sequence (and the task it runs
//! as), and exactly the violations it must raise. Clean sequences are in the table too, so no
//! rule fires without cause.

use super::*;
use crate::action::{Action, Binding, Control, Grip, HandbrakeMove, LeverMove, Limb, PedalMove};
use crate::task::{Side, TaskIntent, WheelIntent};
use std::collections::HashMap;

/// The cockpit's terminals as its bindings file binds them (durations included: the car's
/// motion depends on them), plus a left-foot brake for the foot rules and stalk holds.
fn vocabulary() -> HashMap<&'static str, Binding> {
    use Action::{Grab, Hold, Lever, Press, Release, Turn};
    use Control::{Accelerator, Brake, Clutch, GearLever, Wheel};
    use Limb::*;
    let grip = |point: &str, rim: Option<f64>| {
        Grab(Grip {
            point: point.into(),
            rim_angle_deg: rim,
        })
    };
    let entries: Vec<(&str, Limb, Control, Action, f64)> = vec![
        ("wheel.PL1", LeftHand, Wheel, grip("L1", Some(90.0)), 0.8),
        ("wheel.PR1", RightHand, Wheel, grip("R1", Some(-90.0)), 0.8),
        ("wheel.LR", LeftHand, Wheel, Release, 0.3),
        ("wheel.RR", RightHand, Wheel, Release, 0.3),
        ("wheel.LWL", LeftHand, Wheel, Turn { arc_deg: 15.0 }, 0.5),
        ("wheel.RWL", RightHand, Wheel, Turn { arc_deg: 15.0 }, 0.5),
        ("wheel.LWR", LeftHand, Wheel, Turn { arc_deg: -15.0 }, 0.5),
        ("wheel.RWR", RightHand, Wheel, Turn { arc_deg: -15.0 }, 0.5),
        (
            "accelerator.RFA",
            RightFoot,
            Accelerator,
            grip("pad", None),
            0.6,
        ),
        (
            "accelerator.AP",
            RightFoot,
            Accelerator,
            Press(PedalMove::By(0.3333)),
            0.4,
        ),
        (
            "accelerator.AE",
            RightFoot,
            Accelerator,
            Press(PedalMove::By(-0.3333)),
            0.4,
        ),
        ("accelerator.AFO", RightFoot, Accelerator, Release, 0.5),
        ("brake.RFB", RightFoot, Brake, grip("pad", None), 0.6),
        ("brake.LFB", LeftFoot, Brake, grip("pad", None), 0.6),
        (
            "brake.BP",
            RightFoot,
            Brake,
            Press(PedalMove::By(0.3333)),
            0.4,
        ),
        (
            "brake.LBP",
            LeftFoot,
            Brake,
            Press(PedalMove::By(0.3333)),
            0.4,
        ),
        (
            "brake.BE",
            RightFoot,
            Brake,
            Press(PedalMove::By(-0.3333)),
            0.4,
        ),
        ("brake.BH", RightFoot, Brake, Hold, 1.0),
        ("brake.BFO", RightFoot, Brake, Release, 0.5),
        ("clutch.LFC", LeftFoot, Clutch, grip("pad", None), 0.6),
        (
            "clutch.CDN",
            LeftFoot,
            Clutch,
            Press(PedalMove::To(1.0)),
            0.5,
        ),
        (
            "clutch.CBT",
            LeftFoot,
            Clutch,
            Press(PedalMove::To(0.4)),
            0.6,
        ),
        (
            "clutch.CUP",
            LeftFoot,
            Clutch,
            Press(PedalMove::To(0.0)),
            0.8,
        ),
        ("clutch.LFO", LeftFoot, Clutch, Release, 0.5),
        ("lever.PLV", RightHand, GearLever, grip("knob", None), 0.7),
        ("lever.RLV", RightHand, GearLever, Release, 0.4),
        (
            "lever.GN",
            RightHand,
            GearLever,
            Lever(LeverMove::NeutralPlane),
            0.4,
        ),
        (
            "lever.X12",
            RightHand,
            GearLever,
            Lever(LeverMove::Gate(Gate::OneTwo)),
            0.3,
        ),
        (
            "lever.X34",
            RightHand,
            GearLever,
            Lever(LeverMove::Gate(Gate::ThreeFour)),
            0.3,
        ),
        (
            "lever.X5R",
            RightHand,
            GearLever,
            Lever(LeverMove::Gate(Gate::FiveReverse)),
            0.3,
        ),
        (
            "lever.NF",
            RightHand,
            GearLever,
            Lever(LeverMove::Forward),
            0.4,
        ),
        (
            "lever.NB",
            RightHand,
            GearLever,
            Lever(LeverMove::Back),
            0.4,
        ),
        (
            "stalk.PST",
            LeftHand,
            Control::Stalk,
            grip("tip", None),
            0.5,
        ),
        ("stalk.RST", LeftHand, Control::Stalk, Release, 0.3),
        (
            "stalk.SL",
            LeftHand,
            Control::Stalk,
            Action::Stalk(StalkPosition::Left),
            0.3,
        ),
        (
            "stalk.SR",
            LeftHand,
            Control::Stalk,
            Action::Stalk(StalkPosition::Right),
            0.3,
        ),
        (
            "stalk.SO",
            LeftHand,
            Control::Stalk,
            Action::Stalk(StalkPosition::Off),
            0.3,
        ),
        ("stalk.SH", LeftHand, Control::Stalk, Hold, 1.0),
        (
            "handbrake.PHB",
            RightHand,
            Control::Handbrake,
            grip("grip", None),
            0.7,
        ),
        ("handbrake.RHB", RightHand, Control::Handbrake, Release, 0.4),
        (
            "handbrake.HBU",
            RightHand,
            Control::Handbrake,
            Action::Handbrake(HandbrakeMove::Up),
            0.8,
        ),
        (
            "handbrake.HBB",
            RightHand,
            Control::Handbrake,
            Action::Handbrake(HandbrakeMove::Button),
            0.2,
        ),
        (
            "handbrake.HBD",
            RightHand,
            Control::Handbrake,
            Action::Handbrake(HandbrakeMove::Down),
            0.6,
        ),
    ];
    entries
        .into_iter()
        .map(|(name, limb, control, action, duration_s)| {
            (
                name,
                Binding {
                    terminal: name.to_string(),
                    control,
                    act: Act::By { limb, action },
                    duration_s,
                },
            )
        })
        .collect()
}

/// Runs `ticks` (terminals separated by spaces, ticks by `|`) as one task with `intent`;
/// returns every violation as (terminal, kind).
fn run_task(
    model: &mut CockpitModel,
    words: &HashMap<&'static str, Binding>,
    intent: &TaskIntent,
    ticks: &str,
) -> Vec<(String, ViolationKind)> {
    model.begin_task(intent);
    let mut got = Vec::new();
    let mut last = String::new();
    for tick in ticks.split('|').map(str::trim).filter(|t| !t.is_empty()) {
        let bound: Vec<&Binding> = tick
            .split_whitespace()
            .map(|name| {
                words
                    .get(name)
                    .unwrap_or_else(|| panic!("no terminal {name}"))
            })
            .collect();
        last = bound.last().map(|b| b.terminal.clone()).unwrap_or_default();
        got.extend(model.apply_tick(&bound));
    }
    got.extend(model.end_task(&last));
    got.into_iter().map(|v| (v.terminal, v.kind)).collect()
}

/// From parked to driving in first the way a driver does it: both hands on the wheel, brake
/// and clutch down, first gear, the foot to the accelerator while the handbrake holds the car,
/// throttle and the bite point, handbrake off (the car moves off), the hand back, clutch up.
const START_OFF: &str = "wheel.PL1 brake.RFB clutch.LFC | wheel.PR1 brake.BP clutch.CDN \
    | wheel.RR | lever.PLV | lever.X12 | lever.NF | lever.RLV | wheel.PR1 \
    | brake.BE | brake.BFO | accelerator.RFA | accelerator.AP clutch.CBT \
    | wheel.RR | handbrake.PHB | handbrake.HBB | handbrake.HBD | handbrake.RHB | wheel.PR1 \
    | clutch.CUP | clutch.LFO";

/// A left lane change on the right hand alone: signal, two seconds, out, through, back, off.
const LANE_LEFT: &str = "wheel.LR | stalk.PST | stalk.SL | stalk.SH | stalk.SH \
    | wheel.RWL | wheel.RWL | wheel.RWR | wheel.RWR | wheel.RWR | wheel.RWR | wheel.RWL | wheel.RWL \
    | stalk.SO | stalk.RST | wheel.PL1";

#[test]
fn every_driving_rule_fires_where_it_should_and_only_there() {
    use ViolationKind::*;
    let words = vocabulary();
    let keep = TaskIntent::default();
    let lane_left = TaskIntent {
        lane_change: Some(Side::Left),
        ..TaskIntent::default()
    };
    let park = TaskIntent {
        ends_parked: true,
        ..TaskIntent::default()
    };
    let turn_left = TaskIntent {
        wheel: WheelIntent::By(15.0),
        ..TaskIntent::default()
    };
    // (name, prefix run as a task that keeps the wheel and must be clean, the case's task, its
    // ticks, the violations it raises).
    type Case<'a> = (
        &'a str,
        &'a str,
        &'a TaskIntent,
        String,
        Vec<(&'a str, ViolationKind)>,
    );
    let table: Vec<Case<'_>> = vec![
        ("a driver's start-off", "", &keep, START_OFF.into(), vec![]),
        (
            "both hands off the wheel while moving",
            START_OFF,
            &keep,
            "wheel.LR wheel.RR | wheel.PL1 wheel.PR1".into(),
            vec![("wheel.LR", HandsOffWheel)],
        ),
        (
            "a grab counts once finished: the hand that lets go first leaves none",
            START_OFF,
            &keep,
            "wheel.LR | wheel.RR wheel.PL1 | wheel.PR1".into(),
            vec![("wheel.RR", HandsOffWheel)],
        ),
        (
            "the handbrake released with nothing else holding the car",
            "",
            &keep,
            "handbrake.PHB | handbrake.HBB | handbrake.HBD".into(),
            vec![("handbrake.HBD", CarNotHeld)],
        ),
        (
            "moving off in third",
            "",
            &keep,
            "wheel.PL1 clutch.LFC lever.PLV | clutch.CDN | lever.NF | lever.RLV | handbrake.PHB \
             | clutch.CBT | handbrake.HBB | handbrake.HBD"
                .into(),
            // It ends creeping on the bite point, too.
            vec![
                ("handbrake.HBD", WrongGearToMoveOff),
                ("handbrake.HBD", ClutchRiding),
            ],
        ),
        (
            "a clutch dump: let fully up at a standstill, it stalls instead of moving off",
            "",
            &keep,
            "wheel.PL1 brake.RFB clutch.LFC | wheel.PR1 brake.BP clutch.CDN | wheel.RR | lever.PLV \
             | lever.X12 | lever.NF | lever.RLV | wheel.PR1 | brake.BE | brake.BFO \
             | accelerator.RFA | accelerator.AP | wheel.RR | handbrake.PHB | handbrake.HBB \
             | handbrake.HBD clutch.CUP"
                .into(),
            vec![("clutch.CUP", Stall)],
        ),
        (
            "reverse selected while moving forward",
            START_OFF,
            &keep,
            "accelerator.AE | clutch.LFC | clutch.CDN wheel.RR | lever.PLV | lever.GN \
             | lever.X5R | lever.NB"
                .into(),
            vec![("lever.NB", GearAgainstTravel)],
        ),
        (
            "neutral selected while moving, and left there",
            START_OFF,
            &keep,
            "accelerator.AE | wheel.RR clutch.LFC | lever.PLV clutch.CDN | lever.GN | lever.RLV \
             | wheel.PR1"
                .into(),
            vec![("wheel.PR1", CoastingInNeutral)],
        ),
        (
            "a shift passes through neutral and is no coasting",
            START_OFF,
            &keep,
            "accelerator.AE | wheel.RR clutch.LFC | lever.PLV clutch.CDN | lever.GN | lever.NB \
             | lever.RLV | wheel.PR1 | clutch.CUP"
                .into(),
            vec![],
        ),
        (
            "the handbrake pulled in the last of a stop (the car stands by the tick's end)",
            START_OFF,
            &keep,
            "accelerator.AE | accelerator.AFO | brake.RFB | brake.BP clutch.LFC | brake.BP \
             | clutch.CDN | wheel.RR | handbrake.PHB | handbrake.HBU"
                .into(),
            vec![("handbrake.HBU", HandbrakeWhileMoving)],
        ),
        (
            "the handbrake pulled while moving",
            START_OFF,
            &keep,
            "wheel.RR | handbrake.PHB | handbrake.HBU".into(),
            vec![("handbrake.HBU", HandbrakeWhileMoving)],
        ),
        (
            "standing in gear with the clutch up",
            "",
            &keep,
            "clutch.LFC lever.PLV | clutch.CDN lever.X12 | lever.NF | clutch.CUP".into(),
            vec![("clutch.CUP", Stall)],
        ),
        (
            "the left foot on the brake, with the accelerator pressed",
            "",
            &keep,
            "accelerator.RFA brake.LFB | accelerator.AP | brake.LBP".into(),
            vec![
                ("brake.LFB", PedalFoot),
                ("brake.LBP", BrakeWithAccelerator),
            ],
        ),
        (
            "two feet on the brake",
            "",
            &keep,
            "brake.RFB | brake.LFB".into(),
            vec![("brake.LFB", PedalFoot)],
        ),
        (
            "the lever moved with the throttle down",
            START_OFF,
            &keep,
            "wheel.RR clutch.LFC | lever.PLV clutch.CDN | lever.GN".into(),
            // The task ends there, in neutral at speed: coasting too.
            vec![
                ("lever.GN", ThrottleDuringShift),
                ("lever.GN", CoastingInNeutral),
            ],
        ),
        (
            "a driver's lane change",
            START_OFF,
            &lane_left,
            LANE_LEFT.into(),
            vec![],
        ),
        (
            "a lane change that steers a second after signalling",
            START_OFF,
            &lane_left,
            LANE_LEFT.replacen("| stalk.SH ", "", 1),
            // 1.0 s at the first steer, 1.5 s at the second; 2.0 s at the third.
            vec![
                ("wheel.RWL", SteerWithoutSignal),
                ("wheel.RWL", SteerWithoutSignal),
            ],
        ),
        (
            "a lane change on the wrong signal",
            START_OFF,
            &lane_left,
            "wheel.LR | stalk.PST | stalk.SR | stalk.SH | stalk.SH | wheel.RWL | wheel.RWR \
             | wheel.RWR | wheel.RWL | stalk.SO | stalk.RST | wheel.PL1"
                .into(),
            vec![
                ("wheel.RWL", SteerWithoutSignal),
                ("wheel.RWR", SteerWithoutSignal),
                ("wheel.RWR", SteerWithoutSignal),
                ("wheel.RWL", SteerWithoutSignal),
            ],
        ),
        (
            "a lane change that leaves the signal on",
            START_OFF,
            &lane_left,
            LANE_LEFT.replacen("| stalk.SO ", "", 1),
            vec![("wheel.PL1", SignalLeftOn)],
        ),
        (
            "a lane change out and straight back (the car ends pointing into the new lane)",
            START_OFF,
            &lane_left,
            "wheel.LR | stalk.PST | stalk.SL | stalk.SH | stalk.SH | wheel.RWL | wheel.RWL \
             | wheel.RWR | wheel.RWR | stalk.SO | stalk.RST | wheel.PL1"
                .into(),
            vec![("wheel.PL1", NotSCurve)],
        ),
        (
            "parking the way a driver does",
            "brake.RFB | brake.BP | handbrake.PHB | handbrake.HBB | handbrake.HBD | handbrake.RHB",
            &park,
            "handbrake.PHB | handbrake.HBU | handbrake.RHB | brake.BE | brake.BFO".into(),
            vec![],
        ),
        (
            "leaving the brake before the handbrake is on",
            "brake.RFB | brake.BP | handbrake.PHB | handbrake.HBB | handbrake.HBD | handbrake.RHB",
            &park,
            "brake.BE | brake.BFO | handbrake.PHB | handbrake.HBU | handbrake.RHB".into(),
            vec![("brake.BE", CarNotHeld)],
        ),
        (
            "a lane change that first steers away from the new lane",
            START_OFF,
            &lane_left,
            LANE_LEFT
                .replace("RWL", "TMP")
                .replace("RWR", "RWL")
                .replace("TMP", "RWR"),
            vec![("wheel.PL1", NotSCurve)],
        ),
        (
            "a turn left that turns right",
            START_OFF,
            &turn_left,
            "wheel.LWR wheel.RWR".into(),
            vec![("wheel.RWR", WheelNotAsIntended)],
        ),
        (
            "a turn left that does",
            START_OFF,
            &turn_left,
            "wheel.LWL wheel.RWL".into(),
            vec![],
        ),
        (
            "parking with the handbrake left off",
            "brake.RFB | brake.BP | handbrake.PHB | handbrake.HBB | handbrake.HBD | handbrake.RHB",
            &park,
            "brake.BH".into(),
            vec![("brake.BH", NotParked)],
        ),
        (
            "a task that ends on the bite point while moving",
            START_OFF,
            &keep,
            "clutch.LFC | clutch.CBT".into(),
            vec![("clutch.CBT", ClutchRiding)],
        ),
    ];
    for (name, prefix, intent, ticks, expected) in table {
        let mut model = CockpitModel::default();
        let before = run_task(&mut model, &words, &TaskIntent::default(), prefix);
        assert_eq!(before, vec![], "{name}: the prefix");
        let got = run_task(&mut model, &words, intent, &ticks);
        let expected: Vec<(String, ViolationKind)> = expected
            .into_iter()
            .map(|(t, k)| (t.to_string(), k))
            .collect();
        assert_eq!(got, expected, "{name}");
    }
}

#[test]
fn a_turn_that_does_not_turn_misses_its_intent() {
    let words = vocabulary();
    let mut model = CockpitModel::default();
    run_task(&mut model, &words, &TaskIntent::default(), START_OFF);
    let turn_left = TaskIntent {
        wheel: WheelIntent::By(15.0),
        ..TaskIntent::default()
    };
    model.begin_task(&turn_left);
    let violations = model.end_task("TurnLeft");
    assert_eq!(violations.len(), 1);
    assert_eq!(violations[0].kind, ViolationKind::WheelNotAsIntended);
    assert_eq!(violations[0].terminal, "TurnLeft");
    assert_eq!(
        violations[0].message,
        "the task ends with the wheel at 0.0°, where it means to leave it at 15.0°"
    );
}

#[test]
fn the_car_moves_off_drives_and_brakes_to_a_stop_at_the_configured_rates() {
    let words = vocabulary();
    let mut model = CockpitModel::default();
    assert_eq!(model.speed_band(), SpeedBand::Stopped);
    let keep = TaskIntent::default();
    // Up to the handbrake's release the car stands; it creeps at the bite point; drives with
    // the clutch up.
    let (to_bite, rest) = START_OFF.split_at(START_OFF.find("| handbrake.HBD").unwrap());
    // Cut here, the task ends standing in gear on the bite point (a stall unless it moves off).
    assert_eq!(
        run_task(&mut model, &words, &keep, to_bite),
        vec![("handbrake.HBB".to_string(), ViolationKind::Stall)]
    );
    assert_eq!(model.motion(), Motion::Stopped);
    let (release, clutch_up) = rest.split_at(rest.find("| clutch.CUP").unwrap());
    // Cut here, the task ends on the bite point while the car creeps.
    assert_eq!(
        run_task(&mut model, &words, &keep, release),
        vec![("wheel.PR1".to_string(), ViolationKind::ClutchRiding)]
    );
    let forward = |speed_umps| Motion::Moving {
        direction: Direction::Forward,
        speed_umps,
    };
    assert_eq!(model.motion(), forward(2_777_778));
    assert_eq!(model.speed_band(), SpeedBand::Creeping);
    assert_eq!(run_task(&mut model, &words, &keep, clutch_up), vec![]);
    assert_eq!(model.motion(), forward(13_888_889));
    assert_eq!(model.speed_band(), SpeedBand::Driving);
    // Braking by travel × 8 m/s² over each tick's duration: a third (0.333) is 2.664 m/s²,
    // two thirds (0.666) 5.328 m/s².
    let prepare = "accelerator.AE | accelerator.AFO | brake.RFB | brake.BP clutch.LFC | brake.BP";
    assert_eq!(run_task(&mut model, &words, &keep, prepare), vec![]);
    // 0.6 s at a third (the tick lasts as long as the clutch's grab), 0.4 s at two thirds.
    assert_eq!(model.motion(), forward(13_888_889 - 1_598_400 - 2_131_200));
    assert_eq!(
        run_task(&mut model, &words, &keep, "clutch.CDN | brake.BH"),
        vec![]
    );
    // 0.5 s and 1.0 s more at two thirds: 2.167 m/s left.
    assert_eq!(model.motion(), forward(10_159_289 - 2_664_000 - 5_328_000));
    assert_eq!(run_task(&mut model, &words, &keep, "brake.BH"), vec![]);
    assert_eq!(model.motion(), Motion::Stopped);
    // Held by the brake, in first with the clutch down: no rule fires.
    assert_eq!(model.gear(), Gear::First);
}

#[test]
fn a_lane_change_is_judged_by_where_the_car_ends_up_sideways() {
    let words = vocabulary();
    let lane_left = TaskIntent {
        lane_change: Some(Side::Left),
        ..TaskIntent::default()
    };
    let mut model = CockpitModel::default();
    run_task(&mut model, &words, &TaskIntent::default(), START_OFF);
    // The left lane change's S-curve mirrored: heading back to where it was, but the car one
    // lane to the right.
    let mirrored = LANE_LEFT
        .replace("RWL", "TMP")
        .replace("RWR", "RWL")
        .replace("TMP", "RWR");
    model.begin_task(&lane_left);
    for tick in mirrored.split('|') {
        let bound: Vec<&Binding> = tick.split_whitespace().map(|n| &words[n]).collect();
        assert_eq!(model.apply_tick(&bound), vec![], "{tick}");
    }
    let violations = model.end_task("wheel.PL1");
    assert_eq!(violations.len(), 1, "{violations:?}");
    assert_eq!(
        violations[0].message,
        "the lane change to the left is not an S-curve: its steering takes the car right, away from the new lane"
    );
}

#[test]
fn a_hold_is_only_for_a_limb_on_its_control() {
    let words = vocabulary();
    let mut model = CockpitModel::default();
    let got = run_task(&mut model, &words, &TaskIntent::default(), "brake.BH");
    assert_eq!(
        got,
        vec![("brake.BH".to_string(), ViolationKind::NotHolding)]
    );
}
