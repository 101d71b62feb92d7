//! Hands on the mechanisms' handles, driven as the closed loop's plant drives them: a target
//! point per control period (`command_hand` + `control_hands(0.01)`), ten 1 ms steps between.
//! The right hand takes the gear lever's knob and shifts through the H pattern; the left takes
//! the stalk's tip and signals left; a hand works the handbrake with its button; grasps are
//! refused beyond the capture tolerance, released, and slip when pulled hard; the reachability
//! of every handle position; two identical runs end in the same state.

use chauffeur_physics::cockpit::{CockpitConfig, Gear};
use chauffeur_physics::testing::{compact_car, seated_free};
use chauffeur_physics::world::{
    GraspErrorKind, HandTarget, Handle, Held, SeatedWorld, Side, Slip, StalkDetent, WorldConfig,
    GRAB_CAPTURE_M,
};
use rapier3d::na::{Point3, Vector3};

/// The control period, s, and the physics steps in it.
const PERIOD_S: f64 = 0.01;
const STEPS_PER_PERIOD: usize = 10;

/// How fast the tests send a free hand along its straight line, m/s (the world's own cap is
/// 0.3 m/s).
const APPROACH_MPS: f64 = 0.25;

fn target(p: Vector3<f64>) -> HandTarget {
    HandTarget::Point(Point3::from(p))
}

/// Runs `periods` control periods, `command` sending the hands before each one; returns every
/// slip reported.
fn drive(
    world: &mut SeatedWorld,
    periods: usize,
    mut command: impl FnMut(&mut SeatedWorld, usize),
) -> Vec<Slip> {
    let mut slips = Vec::new();
    for period in 0..periods {
        command(world, period);
        world.control_hands(PERIOD_S);
        for _ in 0..STEPS_PER_PERIOD {
            slips.extend(world.step().unwrap_or_else(|e| panic!("{e}")));
        }
    }
    slips
}

/// Sends the free hand on `side` from where it is to `to` along a straight line at
/// [`APPROACH_MPS`], then holds it there for `settle_s`; returns its gap to `to` at the end, m.
fn approach(world: &mut SeatedWorld, side: Side, to: Vector3<f64>, settle_s: f64) -> f64 {
    let from = world.hand_pose(side).translation.vector;
    let travel_s = (to - from).norm() / APPROACH_MPS;
    let periods = ((travel_s + settle_s) / PERIOD_S).ceil() as usize;
    let slips = drive(world, periods, |world, period| {
        let s = ((period + 1) as f64 * PERIOD_S / travel_s).min(1.0);
        world.command_hand(side, target(from + (to - from) * s));
    });
    assert_eq!(slips, Vec::new());
    (world.hand_pose(side).translation.vector - to).norm()
}

/// A smooth ramp from 0 to 1 (minimum jerk).
fn ramp(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

/// The knob at (select α, shift β): `length_m` from the pivot along (tan β, tan α, 1), the
/// lever's angles as `GearLever::angles` reads them.
fn knob(cockpit: &CockpitConfig, select: f64, shift: f64) -> Vector3<f64> {
    let lever = &cockpit.gear_lever;
    Vector3::from(lever.pivot_m)
        + Vector3::new(shift.tan(), select.tan(), 1.0).normalize() * lever.length_m
}

/// The stalk's tip at an angle up from off: it points left at off, turning about x.
fn stalk_tip(cockpit: &CockpitConfig, angle: f64) -> Vector3<f64> {
    Vector3::from(cockpit.stalk.pivot_m)
        + Vector3::new(0.0, angle.cos(), angle.sin()) * chauffeur_physics::cockpit::Stalk::LENGTH_M
}

/// The handbrake's grip at an angle up from lowered: forward at rest, turning about −y.
fn handbrake_grip(cockpit: &CockpitConfig, angle: f64) -> Vector3<f64> {
    Vector3::from(cockpit.handbrake.pivot_m)
        + Vector3::new(angle.cos(), 0.0, angle.sin())
            * chauffeur_physics::cockpit::Handbrake::LENGTH_M
}

/// The lever's (α, β) for each gear, and neutral in each gate.
fn lever_positions(cockpit: &CockpitConfig) -> Vec<(&'static str, f64, f64)> {
    let (a, b) = (
        cockpit.gear_lever.gate_angle_rad,
        cockpit.gear_lever.shift_angle_rad,
    );
    vec![
        ("N (1-2 gate)", a, 0.0),
        ("N (3-4 gate)", 0.0, 0.0),
        ("N (5-R gate)", -a, 0.0),
        ("1", a, b),
        ("2", a, -b),
        ("3", 0.0, b),
        ("4", 0.0, -b),
        ("5", -a, b),
        ("R", -a, -b),
    ]
}

#[test]
fn every_handle_position_is_within_reach_of_the_hand_that_works_it() {
    let cockpit = compact_car();
    let world = seated_free(&WorldConfig::default());
    let mut rows: Vec<(Handle, String, Side, Vector3<f64>)> = Vec::new();
    for (name, select, shift) in lever_positions(&cockpit) {
        let point = knob(&cockpit, select, shift);
        rows.push((Handle::LeverKnob, name.to_string(), Side::Right, point));
    }
    let d = cockpit.stalk.detent_angle_rad;
    for (name, angle) in [("left", d), ("off", 0.0), ("right", -d)] {
        let point = stalk_tip(&cockpit, angle);
        rows.push((Handle::StalkTip, name.to_string(), Side::Left, point));
    }
    let travel = cockpit.handbrake.travel_rad;
    for (name, angle) in [
        ("lowered", 0.0),
        ("half travel (on)", 0.5 * travel),
        ("fully up", travel),
    ] {
        let point = handbrake_grip(&cockpit, angle);
        rows.push((Handle::HandbrakeGrip, name.to_string(), Side::Right, point));
    }
    // Measured: the right hand reaches every knob and grip position exactly (margins 0.33 rad
    // at R to 0.82 rad in first; 0.42–0.69 rad on the handbrake), the left every stalk
    // position (0.27–0.34 rad, its elbow the tightest). The other hand falls 4–22 cm short of
    // each, at a joint limit.
    for (handle, name, side, point) in &rows {
        for hand in Side::ALL {
            let reach = world.reach(hand, Point3::from(*point));
            println!(
                "{handle} {name:<16} {hand:<5} hand: residual {:.4} m, margin {:.3} rad ({}){}",
                reach.residual_m,
                reach.margin_rad,
                reach.tightest_joint,
                if hand == *side { "  <- works it" } else { "" }
            );
            if hand == *side {
                assert!(reach.residual_m <= 0.005, "{handle} {name}: {reach:?}");
                assert!(reach.margin_rad > 0.1, "{handle} {name}: {reach:?}");
            } else {
                assert!(
                    reach.residual_m > 0.03,
                    "{handle} {name}, {hand} hand: {reach:?}"
                );
            }
        }
    }
}

/// Moves the knob a hand holds from (α, β) `from` to `to` over `duration_s` (a minimum-jerk
/// ramp of the angles), then holds it there for `hold_s`; returns when, from the start, the
/// lever first read `gear` (`None`: it never did), and the largest grasp force seen, N.
#[allow(clippy::too_many_arguments)]
fn shift(
    world: &mut SeatedWorld,
    cockpit: &CockpitConfig,
    side: Side,
    from: (f64, f64),
    to: (f64, f64),
    duration_s: f64,
    hold_s: f64,
    gear: Gear,
) -> (Option<f64>, f64) {
    let periods = ((duration_s + hold_s) / PERIOD_S).round() as usize;
    let mut reached = None;
    let mut strongest: f64 = 0.0;
    let slips = drive(world, periods, |world, period| {
        if reached.is_none() && world.gear() == gear {
            reached = Some(period as f64 * PERIOD_S);
        }
        if let Some(force) = world.grasp_force(side) {
            strongest = strongest.max(force.length() as f64);
        }
        let s = ramp((period + 1) as f64 * PERIOD_S / duration_s);
        let (select, shift) = (from.0 + (to.0 - from.0) * s, from.1 + (to.1 - from.1) * s);
        world.command_hand(side, target(knob(cockpit, select, shift)));
    });
    assert_eq!(slips, Vec::new());
    if reached.is_none() && world.gear() == gear {
        reached = Some(periods as f64 * PERIOD_S);
    }
    (reached, strongest)
}

/// The right hand from the rim to the knob, grasping it.
fn right_hand_on_the_knob() -> SeatedWorld {
    let mut world = seated_free(&WorldConfig::default());
    let knob = world.handle_point(Handle::LeverKnob);
    let gap = approach(&mut world, Side::Right, knob, 1.5);
    println!("the right hand reached the knob within {gap:.4} m");
    assert!(gap < 0.5 * GRAB_CAPTURE_M, "{gap} m from the knob");
    world
        .grasp_handle(Side::Right, Handle::LeverKnob)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        world.held(Side::Right),
        Some(Held::Handle(Handle::LeverKnob))
    );
    assert_eq!(world.holder(Handle::LeverKnob), Some(Side::Right));
    assert!(
        !world.is_grasping(Side::Right),
        "the rim's reading stays the rim's"
    );
    assert_eq!(world.held_rim_angle(Side::Right), None);
    world
}

#[test]
fn the_right_hand_shifts_through_the_h_pattern_by_the_knob() {
    let cockpit = compact_car();
    let (a, b) = (
        cockpit.gear_lever.gate_angle_rad,
        cockpit.gear_lever.shift_angle_rad,
    );
    let mut world = right_hand_on_the_knob();
    assert_eq!(world.gear(), Gear::Neutral);
    let right = Side::Right;
    // Neutral → first: across to the 1-2 gate in the neutral plane, then forward.
    let legs = [
        ((0.0, 0.0), (a, 0.0), Gear::Neutral),
        ((a, 0.0), (a, b), Gear::First),
        ((a, b), (a, 0.0), Gear::Neutral),
        ((a, 0.0), (0.0, 0.0), Gear::Neutral),
        ((0.0, 0.0), (0.0, b), Gear::Third),
        ((0.0, b), (0.0, 0.0), Gear::Neutral),
        ((0.0, 0.0), (-a, 0.0), Gear::Neutral),
        ((-a, 0.0), (-a, -b), Gear::Reverse),
    ];
    let mut peaks = Vec::new();
    for (from, to, gear) in legs {
        let (reached, peak) = shift(&mut world, &cockpit, right, from, to, 1.0, 0.5, gear);
        let (alpha, beta) = world.lever_angles();
        println!(
            "({:+.2}, {:+.2}) → ({:+.2}, {:+.2}): {} at {reached:?} s, lever at ({alpha:+.3}, \
             {beta:+.3}) rad, peak grasp force {peak:.1} N",
            from.0,
            from.1,
            to.0,
            to.1,
            gear.name()
        );
        assert_eq!(world.gear(), gear, "after the leg to {to:?}");
        let at = reached.expect("reached");
        assert!(at <= 1.5, "{} reached after {at} s", gear.name());
        peaks.push(peak);
    }
    // Into reverse the hand pushes through the lock-out on top of the detent: measured 62 N
    // against 33 N into first and 28 N into third; the lock-out alone is 5 N·m over the 0.2 m
    // lever, 25 N.
    let lockout_n = cockpit.gear_lever.reverse_lockout_nm / cockpit.gear_lever.length_m;
    let (first, third, reverse) = (peaks[1], peaks[4], peaks[7]);
    assert!(
        reverse > first.max(third) + 0.5 * lockout_n,
        "into reverse {reverse:.1} N, into first {first:.1} N, third {third:.1} N"
    );
}

/// Moves a held handle along `path` (its point at a fraction of the way) over `duration_s`,
/// then holds it at the end for `hold_s`; returns the largest grasp force seen, N.
fn carry(
    world: &mut SeatedWorld,
    side: Side,
    path: impl Fn(f64) -> Vector3<f64>,
    duration_s: f64,
    hold_s: f64,
) -> f64 {
    let periods = ((duration_s + hold_s) / PERIOD_S).round() as usize;
    let mut strongest: f64 = 0.0;
    let slips = drive(world, periods, |world, period| {
        if let Some(force) = world.grasp_force(side) {
            strongest = strongest.max(force.length() as f64);
        }
        let s = ramp((period + 1) as f64 * PERIOD_S / duration_s);
        world.command_hand(side, target(path(s)));
    });
    assert_eq!(slips, Vec::new());
    strongest
}

/// Keeps the hand on `side` where it is for `seconds`.
fn stay(world: &mut SeatedWorld, side: Side, seconds: f64) {
    let here = world.hand_pose(side).translation.vector;
    let slips = drive(world, (seconds / PERIOD_S).round() as usize, |world, _| {
        world.command_hand(side, target(here));
    });
    assert_eq!(slips, Vec::new());
}

#[test]
fn the_left_hand_pushes_the_stalk_up_into_the_left_detent_where_it_stays() {
    let cockpit = compact_car();
    let d = cockpit.stalk.detent_angle_rad;
    let mut world = seated_free(&WorldConfig::default());
    let tip = world.handle_point(Handle::StalkTip);
    let gap = approach(&mut world, Side::Left, tip, 1.0);
    println!("the left hand reached the stalk's tip within {gap:.4} m");
    assert!(gap < 0.5 * GRAB_CAPTURE_M, "{gap} m");
    world
        .grasp_handle(Side::Left, Handle::StalkTip)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(world.stalk_detent(), StalkDetent::Off);
    let peak = carry(
        &mut world,
        Side::Left,
        |s| stalk_tip(&cockpit, d * s),
        0.8,
        0.5,
    );
    let pushed = world.stalk_angle_rad();
    println!(
        "pushed up: {pushed:.4} rad, detent {:?}, peak grasp force {peak:.1} N",
        world.stalk_detent()
    );
    assert_eq!(world.stalk_detent(), StalkDetent::Left);
    // Within the left detent's well (its torque peaks a quarter of the detent angle off it): the
    // hand, still sent past its target by the sag it corrected on the way (frozen while it
    // holds), pushes it on toward the stop at 1.25 d (measured 0.222 rad of 0.2).
    assert!((pushed - d).abs() < 0.25 * d, "{pushed} rad");
    world.release(Side::Left);
    assert_eq!(world.held(Side::Left), None);
    stay(&mut world, Side::Left, 1.0);
    // The detent's well holds it: the model has no self-cancelling return.
    let left = world.stalk_angle_rad();
    println!("released: {left:.4} rad, detent {:?}", world.stalk_detent());
    assert_eq!(world.stalk_detent(), StalkDetent::Left);
    assert!((left - d).abs() < 0.05 * d, "{left} rad");
}

#[test]
fn the_right_hand_pulls_the_handbrake_on_with_the_button_and_lowers_it_again() {
    let cockpit = compact_car();
    let travel = cockpit.handbrake.travel_rad;
    let up = 0.8 * travel;
    let mut world = seated_free(&WorldConfig::default());
    // Nobody holds the grip: the button stays out.
    world.set_handbrake_button(true);
    assert!(!world.handbrake_button());
    let grip = world.handle_point(Handle::HandbrakeGrip);
    let gap = approach(&mut world, Side::Right, grip, 1.5);
    println!("the right hand reached the handbrake's grip within {gap:.4} m");
    assert!(gap < 0.5 * GRAB_CAPTURE_M, "{gap} m");
    world
        .grasp_handle(Side::Right, Handle::HandbrakeGrip)
        .unwrap_or_else(|e| panic!("{e}"));
    world.set_handbrake_button(true);
    assert!(world.handbrake_button());
    let peak = carry(
        &mut world,
        Side::Right,
        |s| handbrake_grip(&cockpit, up * s),
        1.5,
        0.5,
    );
    let pulled = world.handbrake_angle_rad();
    println!("pulled up with the button in: {pulled:.4} rad of {up:.4}, peak {peak:.1} N");
    // The return spring (18 N·m preload, 38.6 N·m/rad over the 0.3 m lever) needs about 124 N
    // at the grip at 0.5 rad: the pull comes close to the 150 N grip (measured: 143 N peak).
    assert!(peak < WorldConfig::default().grip_strength_n, "{peak} N");
    assert!(world.handbrake_on(), "{pulled} rad");
    world.set_handbrake_button(false);
    stay(&mut world, Side::Right, 0.3);
    world.release(Side::Right);
    stay(&mut world, Side::Right, 1.0);
    let held = world.handbrake_angle_rad();
    println!(
        "let go: {held:.4} rad on the tooth at {:.4} rad",
        world.handbrake_ratchet_rad()
    );
    assert!(world.handbrake_on(), "{held} rad");
    assert!(
        (held - world.handbrake_ratchet_rad()).abs() < 0.02,
        "{held} rad"
    );
    // Taken again, the button in, lowered: off.
    let grip = world.handle_point(Handle::HandbrakeGrip);
    let gap = approach(&mut world, Side::Right, grip, 1.0);
    assert!(gap < 0.5 * GRAB_CAPTURE_M, "{gap} m");
    world
        .grasp_handle(Side::Right, Handle::HandbrakeGrip)
        .unwrap_or_else(|e| panic!("{e}"));
    world.set_handbrake_button(true);
    let peak = carry(
        &mut world,
        Side::Right,
        |s| handbrake_grip(&cockpit, held * (1.0 - s)),
        1.5,
        0.5,
    );
    let lowered = world.handbrake_angle_rad();
    println!("lowered with the button in: {lowered:.4} rad, peak {peak:.1} N");
    assert!(!world.handbrake_on());
    assert!(lowered < 0.05, "{lowered} rad");
    // Letting go lets the button out.
    world.release(Side::Right);
    assert!(!world.handbrake_button());
}

#[test]
fn a_handle_grasp_is_refused_beyond_the_capture_tolerance_released_and_slips_when_pulled() {
    let mut world = seated_free(&WorldConfig::default());
    let joints = world.world.impulse_joints.len();
    // From the rim at 3 o'clock the knob is far.
    let knob = world.handle_point(Handle::LeverKnob);
    let gap = (world.hand_pose(Side::Right).translation.vector - knob).norm();
    let error = world
        .grasp_handle(Side::Right, Handle::LeverKnob)
        .expect_err("too far");
    assert_eq!(error.kind(), GraspErrorKind::TooFar);
    assert_eq!(error.side(), Side::Right);
    assert_eq!(error.handle(), Some(Handle::LeverKnob));
    assert_eq!(error.rim_angle_rad(), None);
    assert_eq!(error.point_m(), Some([knob.x, knob.y, knob.z]));
    assert!((error.gap_m().unwrap() - gap).abs() < 1e-6, "{error}");
    assert_eq!(
        error.to_string(),
        format!(
            "the right hand is {:.4} m from the gear lever's knob ({:.3}, {:.3}, {:.3}) m, \
             beyond the capture tolerance of 0.01 m",
            error.gap_m().unwrap(),
            knob.x,
            knob.y,
            knob.z
        )
    );
    assert_eq!(world.held(Side::Right), None);
    assert_eq!(world.world.impulse_joints.len(), joints, "no joint made");
    // A hand that holds the rim takes no handle, and one that holds a handle no rim.
    world
        .grasp(Side::Left, SeatedWorld::seated_rim_angle(Side::Left))
        .unwrap();
    let busy = world
        .grasp_handle(Side::Left, Handle::StalkTip)
        .expect_err("holds the rim");
    assert_eq!(busy.kind(), GraspErrorKind::AlreadyHolding);
    assert!(matches!(busy.holding(), Some(Held::Rim { .. })));
    assert!(
        busy.to_string()
            .ends_with("it already holds the rim; release it first"),
        "{busy}"
    );
    world.release(Side::Left);
    // On the knob, then released: free.
    let mut world = right_hand_on_the_knob();
    let joints = world.world.impulse_joints.len();
    let rim = world.grasp(Side::Right, 0.0).expect_err("holds the knob");
    assert_eq!(rim.holding(), Some(Held::Handle(Handle::LeverKnob)));
    assert!(
        rim.to_string()
            .ends_with("it already holds the gear lever's knob; release it first"),
        "{rim}"
    );
    let other = world
        .grasp_handle(Side::Left, Handle::LeverKnob)
        .expect_err("the right hand holds it");
    assert_eq!(other.kind(), GraspErrorKind::HeldByOther);
    let at = world.handle_point(Handle::LeverKnob);
    assert_eq!(
        other.to_string(),
        format!(
            "the left hand cannot grasp the gear lever's knob ({:.3}, {:.3}, {:.3}) m: the right \
             hand holds it",
            at.x, at.y, at.z
        )
    );
    stay(&mut world, Side::Right, 0.2);
    assert!(world.grasp_force(Side::Right).is_some());
    world.release(Side::Right);
    assert_eq!(world.held(Side::Right), None);
    assert_eq!(world.holder(Handle::LeverKnob), None);
    assert_eq!(world.grasp_force(Side::Right), None);
    assert_eq!(world.world.impulse_joints.len(), joints - 1);
    // Taken again and pulled hard away, up and back toward the driver: the grasp slips, naming
    // the knob.
    world
        .grasp_handle(Side::Right, Handle::LeverKnob)
        .unwrap_or_else(|e| panic!("{e}"));
    let away = world.handle_point(Handle::LeverKnob) + Vector3::new(-0.15, 0.0, 0.15);
    let slips = drive(&mut world, 100, |world, _| {
        world.command_hand(Side::Right, target(away))
    });
    println!("pulled away: {slips:?}");
    assert_eq!(slips.len(), 1, "{slips:?}");
    let slip = &slips[0];
    assert_eq!(slip.side, Side::Right);
    assert_eq!(slip.held, Held::Handle(Handle::LeverKnob));
    assert!(
        slip.force_n > WorldConfig::default().grip_strength_n,
        "{slip:?}"
    );
    assert_eq!(world.held(Side::Right), None);
    assert_eq!(world.world.impulse_joints.len(), joints - 1);
}

/// The right hand to the knob, grasping it and shifting toward first for 0.5 s.
fn knob_run() -> SeatedWorld {
    let cockpit = compact_car();
    let mut world = right_hand_on_the_knob();
    let a = cockpit.gear_lever.gate_angle_rad;
    shift(
        &mut world,
        &cockpit,
        Side::Right,
        (0.0, 0.0),
        (a, 0.0),
        0.5,
        0.0,
        Gear::Neutral,
    );
    world
}

#[test]
fn two_identical_handle_runs_end_in_the_same_state() {
    let (first, second) = (knob_run(), knob_run());
    assert_eq!(first.steps(), second.steps());
    assert_eq!(first.state_hash(), second.state_hash());
    assert_eq!(first.lever_angles(), second.lever_angles());
}
