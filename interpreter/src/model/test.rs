//! The model's rules, each shown firing on a hand-built terminal sequence, and a clean
//! sequence showing none fires without cause.

use super::*;
use crate::action::{
    Action, Binding, Control, Gate, Grip, HandbrakeMove, LeverMove, Limb, PedalMove,
};

fn bind(terminal: &str, limb: Limb, control: Control, action: Action) -> Binding {
    Binding {
        terminal: terminal.to_string(),
        control,
        act: Act::By { limb, action },
        duration_s: 0.5,
    }
}

fn grab(terminal: &str, limb: Limb, control: Control) -> Binding {
    bind(
        terminal,
        limb,
        control,
        Action::Grab(Grip {
            point: "P".into(),
            rim_angle_deg: None,
        }),
    )
}

fn release(terminal: &str, limb: Limb, control: Control) -> Binding {
    bind(terminal, limb, control, Action::Release)
}

fn turn(terminal: &str, limb: Limb, arc_deg: f64) -> Binding {
    bind(terminal, limb, Control::Wheel, Action::Turn { arc_deg })
}

fn lever(terminal: &str, motion: LeverMove) -> Binding {
    bind(
        terminal,
        Limb::RightHand,
        Control::GearLever,
        Action::Lever(motion),
    )
}

fn clutch_to(terminal: &str, to: f64) -> Binding {
    bind(
        terminal,
        Limb::LeftFoot,
        Control::Clutch,
        Action::Press(PedalMove::To(to)),
    )
}

/// A named sequence of ticks and the violations it must raise.
type Case<'a> = (
    &'a str,
    Vec<Vec<&'a Binding>>,
    Vec<(&'a str, ViolationKind)>,
);

/// Applies each tick in turn; returns (terminal, kind) of every violation.
fn run(model: &mut CockpitModel, ticks: &[Vec<&Binding>]) -> Vec<(String, ViolationKind)> {
    ticks
        .iter()
        .flat_map(|tick| model.apply_tick(tick))
        .map(|v| (v.terminal, v.kind))
        .collect()
}

#[test]
fn a_limb_conflict_is_reported_exactly() {
    let pr1 = grab("wheel.PR1", Limb::RightHand, Control::Wheel);
    let plv = grab("lever.PLV", Limb::RightHand, Control::GearLever);
    let mut model = CockpitModel::default();
    assert!(model.apply_tick(&[&pr1]).is_empty());
    let violations = model.apply_tick(&[&plv]);
    assert_eq!(
        violations,
        [Violation {
            kind: ViolationKind::LimbOnTwoControls,
            terminal: "lever.PLV".into(),
            task: None,
            message: "right_hand grabs the gear_lever while it holds the wheel".into(),
        }]
    );
    // The refused grab leaves the hand on the wheel.
    assert!(matches!(
        model.hold(Limb::RightHand),
        Hold::On {
            control: Control::Wheel,
            ..
        }
    ));
    assert_eq!(
        model.apply_tick(&[&pr1])[0].kind,
        ViolationKind::AlreadyHolding
    );
}

#[test]
fn every_rule_fires_where_it_should() {
    let pl1 = grab("wheel.PL1", Limb::LeftHand, Control::Wheel);
    let pr1 = grab("wheel.PR1", Limb::RightHand, Control::Wheel);
    let lwl = turn("wheel.LWL", Limb::LeftHand, 15.0);
    let rwl = turn("wheel.RWL", Limb::RightHand, 15.0);
    let rwl_big = turn("wheel.RWL", Limb::RightHand, 30.0);
    let lr = release("wheel.LR", Limb::LeftHand, Control::Wheel);
    let plv = grab("lever.PLV", Limb::RightHand, Control::GearLever);
    let x12 = lever("lever.X12", LeverMove::Gate(Gate::OneTwo));
    let nf = lever("lever.NF", LeverMove::Forward);
    let x34 = lever("lever.X34", LeverMove::Gate(Gate::ThreeFour));
    let gn = lever("lever.GN", LeverMove::NeutralPlane);
    let lfc = grab("clutch.LFC", Limb::LeftFoot, Control::Clutch);
    let cdn = clutch_to("clutch.CDN", 1.0);
    let rfa = grab("accelerator.RFA", Limb::RightFoot, Control::Accelerator);
    let bp = bind(
        "brake.BP",
        Limb::RightFoot,
        Control::Brake,
        Action::Press(PedalMove::By(0.333)),
    );
    let ap = bind(
        "accelerator.AP",
        Limb::RightFoot,
        Control::Accelerator,
        Action::Press(PedalMove::By(0.334)),
    );
    let phb = grab("handbrake.PHB", Limb::LeftHand, Control::Handbrake);
    let hbd = bind(
        "handbrake.HBD",
        Limb::LeftHand,
        Control::Handbrake,
        Action::Handbrake(HandbrakeMove::Down),
    );
    use ViolationKind::*;
    let table: Vec<Case<'_>> = vec![
        (
            "release without holding",
            vec![vec![&lr]],
            vec![("wheel.LR", NotHolding)],
        ),
        (
            "turn without holding",
            vec![vec![&lwl]],
            vec![("wheel.LWL", NotHolding)],
        ),
        (
            "one hand turns, the other holds",
            vec![vec![&pl1, &pr1], vec![&lwl]],
            vec![("wheel.LWL", Unsynchronized)],
        ),
        (
            "two hands disagree",
            vec![vec![&pl1, &pr1], vec![&lwl, &rwl_big]],
            vec![("wheel.RWL", Unsynchronized)],
        ),
        (
            "two hands together",
            vec![vec![&pl1, &pr1], vec![&lwl, &rwl]],
            vec![],
        ),
        (
            "gear without clutch",
            vec![vec![&plv], vec![&x12], vec![&nf]],
            // Standing in gear with the clutch up stalls the engine, too.
            vec![("lever.NF", GearWithoutClutch), ("lever.NF", Stall)],
        ),
        (
            "gear with clutch",
            vec![vec![&lfc, &plv], vec![&cdn, &x12], vec![&nf]],
            vec![],
        ),
        (
            "across while in gear",
            vec![vec![&lfc, &plv], vec![&cdn, &x12], vec![&nf], vec![&x34]],
            vec![("lever.X34", OutOfRange)],
        ),
        (
            "out of gear twice",
            vec![vec![&lfc, &plv], vec![&cdn, &gn]],
            vec![("lever.GN", OutOfRange)],
        ),
        (
            "brake pressed by the foot on the accelerator",
            vec![vec![&rfa], vec![&bp]],
            vec![("brake.BP", PedalsSameFoot)],
        ),
        (
            "accelerator beyond full travel",
            vec![vec![&rfa], vec![&ap], vec![&ap], vec![&ap], vec![&ap]],
            vec![("accelerator.AP", OutOfRange)],
        ),
        (
            "handbrake down without the button",
            vec![vec![&phb], vec![&hbd]],
            vec![("handbrake.HBD", OutOfRange)],
        ),
    ];
    for (name, ticks, expected) in table {
        let mut model = CockpitModel::default();
        let got = run(&mut model, &ticks);
        let expected: Vec<(String, ViolationKind)> = expected
            .into_iter()
            .map(|(t, k)| (t.to_string(), k))
            .collect();
        assert_eq!(got, expected, "{name}");
    }
}

#[test]
fn the_wheel_stops_at_its_lock() {
    // A grab point without a rim position: only the lock limits the turn.
    let pl1 = grab("wheel.PL1", Limb::LeftHand, Control::Wheel);
    let big = turn("wheel.LWL", Limb::LeftHand, 200.0);
    let mut model = CockpitModel::default();
    model.apply_tick(&[&pl1]);
    assert!(model.apply_tick(&[&big]).is_empty());
    assert!(model.apply_tick(&[&big]).is_empty());
    let violations = model.apply_tick(&[&big]);
    assert_eq!(violations[0].kind, ViolationKind::OutOfRange);
    assert_eq!(
        violations[0].message,
        "the wheel would turn to 600.0°, beyond its lock at ±540.0°"
    );
    assert_eq!(model.wheel_angle_deg(), 540.0);
}

#[test]
fn releasing_a_pedal_lets_it_spring_back_and_the_gear_is_read_off() {
    let rfa = grab("accelerator.RFA", Limb::RightFoot, Control::Accelerator);
    let ap = bind(
        "accelerator.AP",
        Limb::RightFoot,
        Control::Accelerator,
        Action::Press(PedalMove::By(0.5)),
    );
    let afo = release("accelerator.AFO", Limb::RightFoot, Control::Accelerator);
    let mut model = CockpitModel::default();
    run(&mut model, &[vec![&rfa], vec![&ap]]);
    assert_eq!(model.travel(Control::Accelerator), 0.5);
    run(&mut model, &[vec![&afo]]);
    assert_eq!(model.travel(Control::Accelerator), 0.0);
    assert_eq!(model.gear(), Gear::Neutral);
    assert!(model.handbrake_on());
}

#[test]
fn hands_move_with_the_rim_and_cannot_be_carried_beyond_their_reach() {
    let pl1 = bind(
        "wheel.PL1",
        Limb::LeftHand,
        Control::Wheel,
        Action::Grab(Grip {
            point: "L1".into(),
            rim_angle_deg: Some(90.0),
        }),
    );
    let lwl = turn("wheel.LWL", Limb::LeftHand, 45.0);
    let mut model = CockpitModel::default();
    model.apply_tick(&[&pl1]);
    assert_eq!(model.hand_rim_angle_deg(Limb::LeftHand), Some(90.0));
    assert!(model.apply_tick(&[&lwl]).is_empty());
    assert!(model.apply_tick(&[&lwl]).is_empty());
    assert_eq!(model.hand_rim_angle_deg(Limb::LeftHand), Some(180.0));
    let violations = model.apply_tick(&[&lwl]);
    assert_eq!(violations.len(), 1);
    assert_eq!(violations[0].kind, ViolationKind::OutOfRange);
    assert_eq!(
        violations[0].message,
        "left_hand would be carried 135.0° round the rim from where it grabbed, beyond its reach of 120.0°"
    );
    assert_eq!(model.hand_rim_angle_deg(Limb::RightHand), None);
}

#[test]
fn negative_and_nan_limits_count_as_none_and_never_panic() {
    let config = ModelConfig {
        wheel_lock_deg: -5.0,
        hand_reach_deg: f64::NAN,
        car: CarConfig {
            creep_mps: -1.0,
            drive_mps: f64::NAN,
            full_brake_mps2: -8.0,
            stopped_below_mps: f64::NEG_INFINITY,
        },
        signal_min_s: -2.0,
        ..ModelConfig::default()
    };
    let mut model = CockpitModel::new(config);
    let pl1 = grab("wheel.PL1", Limb::LeftHand, Control::Wheel);
    let lwl = turn("wheel.LWL", Limb::LeftHand, 15.0);
    model.apply_tick(&[&pl1]);
    // A lock of none: every turn is beyond it, and the wheel stays straight.
    assert_eq!(model.apply_tick(&[&lwl])[0].kind, ViolationKind::OutOfRange);
    assert_eq!(model.wheel_angle_deg(), 0.0);
}

#[test]
fn absurd_limits_and_arcs_saturate_instead_of_wrapping() {
    // Bindings from files cannot carry such arcs (the loader bounds them to ±1080°), and a
    // configuration this large is absurd; the fixed-point sums saturate rather than wrap (in a
    // debug build a wrap would panic here).
    let config = ModelConfig {
        wheel_lock_deg: f64::MAX,
        hand_reach_deg: f64::INFINITY,
        ..ModelConfig::default()
    };
    let mut model = CockpitModel::new(config);
    let pl1 = bind(
        "wheel.PL1",
        Limb::LeftHand,
        Control::Wheel,
        Action::Grab(Grip {
            point: "L1".into(),
            rim_angle_deg: Some(90.0),
        }),
    );
    let far = turn("wheel.LWL", Limb::LeftHand, 1e300);
    assert!(model.apply_tick(&[&pl1]).is_empty());
    assert!(model.apply_tick(&[&far]).is_empty());
    assert!(model.apply_tick(&[&far]).is_empty());
    let top = i64::MAX as f64 / 1000.0;
    assert_eq!(model.wheel_angle_deg(), top);
    assert_eq!(model.hand_rim_angle_deg(Limb::LeftHand), Some(top));
    let back = turn("wheel.LWR", Limb::LeftHand, -1e300);
    assert!(model.apply_tick(&[&back]).is_empty());
    assert_eq!(model.wheel_angle_deg(), -0.001);
}

#[test]
fn every_problem_of_one_motion_is_reported() {
    // The wheel beyond its lock and both hands beyond their reach, in one turn: three
    // violations at the one terminal, not only the first.
    let config = ModelConfig {
        wheel_lock_deg: 130.0,
        ..ModelConfig::default()
    };
    let grab_at = |terminal: &str, limb: Limb, rim: f64| {
        bind(
            terminal,
            limb,
            Control::Wheel,
            Action::Grab(Grip {
                point: terminal.into(),
                rim_angle_deg: Some(rim),
            }),
        )
    };
    let pl1 = grab_at("wheel.PL1", Limb::LeftHand, 90.0);
    let pr1 = grab_at("wheel.PR1", Limb::RightHand, -90.0);
    let lwl = turn("wheel.LWL", Limb::LeftHand, 150.0);
    let rwl = turn("wheel.RWL", Limb::RightHand, 150.0);
    let mut model = CockpitModel::new(config);
    assert!(model.apply_tick(&[&pl1, &pr1]).is_empty());
    let got: Vec<(String, ViolationKind, String)> = model
        .apply_tick(&[&lwl, &rwl])
        .into_iter()
        .map(|v| (v.terminal, v.kind, v.message))
        .collect();
    let at = |message: &str| {
        (
            "wheel.LWL".to_string(),
            ViolationKind::OutOfRange,
            message.to_string(),
        )
    };
    assert_eq!(
        got,
        [
            at("the wheel would turn to 150.0°, beyond its lock at ±130.0°"),
            at("left_hand would be carried 130.0° round the rim from where it grabbed, beyond its reach of 120.0°"),
            at("right_hand would be carried 130.0° round the rim from where it grabbed, beyond its reach of 120.0°"),
        ]
    );
}
