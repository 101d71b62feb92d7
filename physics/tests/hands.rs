//! Hands in the seated world: a grasp within the capture tolerance holds the rim point and the
//! hand goes with it as the wheel turns; one beyond it is refused naming the hand, the point
//! and the distance; a released hand is free; a free hand goes to a point or a pose.

use chauffeur_physics::testing::{seated, seated_free};
use chauffeur_physics::world::{
    GraspErrorKind, HandTarget, SeatedWorld, Side, WorldConfig, GRAB_CAPTURE_M,
};
use rapier3d::na::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// Steps `steps` ms with the hands' IK at 100 Hz, `command` choosing their targets before each
/// control period; returns the largest grasp force seen on either hand, N.
fn run(world: &mut SeatedWorld, steps: usize, mut command: impl FnMut(&mut SeatedWorld)) -> f64 {
    let mut strongest: f64 = 0.0;
    for step in 0..steps {
        if step % 10 == 0 {
            command(world);
            world.control_hands(0.01);
        }
        let slips = world.step().unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(slips, Vec::new(), "at {} s", world.t());
        for side in Side::ALL {
            if let Some(force) = world.grasp_force(side) {
                strongest = strongest.max(force.length() as f64);
            }
        }
    }
    strongest
}

fn point(v: Vector3<f64>) -> HandTarget {
    HandTarget::Point(Point3::from(v))
}

const LEFT: f64 = std::f64::consts::FRAC_PI_2;
const RIGHT: f64 = -std::f64::consts::FRAC_PI_2;

/// A smooth ramp from 0 to 1 over `duration` s (minimum jerk), then 1.
fn ramp(t: f64, duration: f64) -> f64 {
    let s = (t / duration).clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

/// The right hand turns the wheel 30° left along the rim; the left hand's target is kept where
/// the hand is now, so that only its grasp (if it grasps) takes it along the rim. Returns the
/// world after 1.5 s.
fn turn_30_with_the_right_hand(left_grasps: bool) -> SeatedWorld {
    let mut world = seated_free(&WorldConfig::default());
    world.grasp(Side::Right, RIGHT).unwrap();
    if left_grasps {
        world.grasp(Side::Left, LEFT).unwrap();
    }
    let turn = 30f64.to_radians();
    run(&mut world, 1500, |world| {
        let theta = turn * ramp(world.t() + 0.005, 1.0);
        let right = world.rim_point(RIGHT + theta);
        world.command_hand(Side::Right, point(right));
        let left = world.hand_pose(Side::Left).translation.vector;
        world.command_hand(Side::Left, point(left));
    });
    world
}

#[test]
fn a_grasped_hand_goes_with_the_rim_the_other_hand_turns() {
    let start = seated_free(&WorldConfig::default())
        .hand_pose(Side::Left)
        .translation
        .vector;
    let world = turn_30_with_the_right_hand(true);
    let angle = world.wheel_angle_rad().to_degrees();
    let left = world.hand_pose(Side::Left).translation.vector;
    let gap = world.gap_to_rim(Side::Left, LEFT + world.wheel_angle_rad());
    let moved = (left - start).norm();
    println!("wheel {angle:.2}°, left hand moved {moved:.4} m, {gap:.5} m off its rim point");
    assert!((angle - 30.0).abs() < 2.0, "the wheel turned {angle:.2}°");
    // The rim point 30° on: a chord of 2·r·sin 15° (0.19 m radius: 9.8 cm).
    let chord = (world.rim_point(LEFT + world.wheel_angle_rad()) - world.rim_point(LEFT)).norm();
    assert!(
        (moved - chord).abs() < 0.01,
        "moved {moved:.4} m, the rim {chord:.4} m"
    );
    assert!(gap < 0.01, "{gap} m");
    let held = world.held_rim_angle(Side::Left).expect("held");
    assert!((held - LEFT - world.wheel_angle_rad()).abs() < 1e-12);
    // Without the grasp the same commands leave the left hand off the rim: its target following
    // it, nothing holds it up against its arm's sag.
    let free = turn_30_with_the_right_hand(false);
    let off = free.gap_to_rim(Side::Left, LEFT + free.wheel_angle_rad());
    println!("without the grasp the left hand ends {off:.4} m off the rim point");
    assert!(
        off > 0.05,
        "the free left hand is {off:.4} m off the rim point"
    );
    assert!(free.grasp_force(Side::Left).is_none());
}

#[test]
fn a_grasp_beyond_the_capture_tolerance_is_refused_naming_the_hand_the_point_and_the_gap() {
    let mut world = seated_free(&WorldConfig::default());
    let joints = world.world.impulse_joints.len();
    // The top of the rim, a quarter turn from the left hand at 9 o'clock.
    let error = world.grasp(Side::Left, 0.0).expect_err("too far");
    let top = world.rim_point(0.0);
    let gap = world.gap_to_rim(Side::Left, 0.0);
    assert!(gap > 0.2, "{gap}");
    assert_eq!(error.kind(), GraspErrorKind::TooFar);
    assert_eq!(error.side(), Side::Left);
    assert_eq!(error.point_m(), Some([top.x, top.y, top.z]));
    assert_eq!(error.gap_m(), Some(gap));
    assert_eq!(
        error.to_string(),
        format!(
            "the left hand is {gap:.4} m from its grab point on the rim at 0.0° ({:.3}, {:.3}, \
             {:.3}) m, beyond the capture tolerance of 0.01 m",
            top.x, top.y, top.z
        )
    );
    assert!(!world.is_grasping(Side::Left));
    assert_eq!(world.world.impulse_joints.len(), joints, "no joint made");
    // Holding already, or at an angle that is no number.
    world.grasp(Side::Right, RIGHT).unwrap();
    let right = world.rim_point(RIGHT);
    let again = world.grasp(Side::Right, RIGHT).expect_err("holds already");
    assert_eq!(again.kind(), GraspErrorKind::AlreadyHolding);
    assert_eq!(
        again.to_string(),
        format!(
            "the right hand cannot grasp the rim at -90.0° ({:.3}, {:.3}, {:.3}) m: it already \
             holds it; release it first",
            right.x, right.y, right.z
        )
    );
    let nan = world.grasp(Side::Left, f64::NAN).expect_err("no angle");
    assert_eq!(nan.kind(), GraspErrorKind::AngleNotFinite);
    assert_eq!((nan.point_m(), nan.gap_m()), (None, None));
    assert_eq!(
        nan.to_string(),
        "the left hand cannot grasp the rim at a rim angle of NaN rad: expected a finite angle"
    );
}

#[test]
fn a_released_hand_is_free_of_the_rim() {
    let mut world = seated(&WorldConfig::default());
    let joints = world.world.impulse_joints.len();
    run(&mut world, 200, |world| {
        for (side, angle) in [(Side::Left, LEFT), (Side::Right, RIGHT)] {
            let at = world.rim_point(angle + world.wheel_angle_rad());
            world.command_hand(side, point(at));
        }
    });
    let held = world.grasp_force(Side::Left).expect("held").length();
    assert!(held > 0.0);
    assert!(world.squeeze_force_n().is_some());
    world.release(Side::Left);
    assert!(!world.is_grasping(Side::Left));
    assert_eq!(world.grasp_force(Side::Left), None);
    assert_eq!(world.held_rim_angle(Side::Left), None);
    assert_eq!(world.world.impulse_joints.len(), joints - 1);
    // Sent 10 cm toward the driver, the free hand leaves the rim; nothing pulls it back.
    let away = world.rim_point(LEFT) - Vector3::new(0.10, 0.0, 0.0);
    let mut gaps = Vec::new();
    // A free arm rings as it settles (measured: 2 cm at 0.5 s, 1 mm at 3 s).
    run(&mut world, 3000, |world| {
        world.command_hand(Side::Left, point(away));
        world.command_hand(Side::Right, point(world.rim_point(RIGHT)));
        assert_eq!(world.grasp_force(Side::Left), None);
        assert_eq!(world.squeeze_force_n(), None);
        gaps.push(world.gap_to_rim(Side::Left, LEFT + world.wheel_angle_rad()));
    });
    let at = world.hand_pose(Side::Left).translation.vector;
    println!(
        "the released hand is {:.4} m from where it was sent",
        (at - away).norm()
    );
    assert!((at - away).norm() < 0.003, "{at:?} against {away:?}");
    assert!(world.gap_to_rim(Side::Left, LEFT) > 0.09);
    // Released twice: nothing more to let go of.
    world.release(Side::Left);
    assert_eq!(world.world.impulse_joints.len(), joints - 1);
}

#[test]
fn a_grasp_made_near_the_capture_tolerance_holds_the_hand_where_it_is_without_a_pull() {
    let mut world = seated_free(&WorldConfig::default());
    // The left hand held just inside the tolerance off its rim point, toward the driver.
    let offset = Vector3::new(-0.9 * GRAB_CAPTURE_M, 0.0, 0.0);
    let off = world.rim_point(LEFT) + offset;
    run(&mut world, 3000, |world| {
        world.command_hand(Side::Left, point(off))
    });
    let made = world.gap_to_rim(Side::Left, LEFT);
    assert!((made - 0.9 * GRAB_CAPTURE_M).abs() < 3e-3, "{made}");
    world
        .grasp(Side::Left, LEFT)
        .unwrap_or_else(|e| panic!("{e}"));
    // The grasp holds the rim where the palm is: nothing pulls the gap shut (made at the
    // grasping frame, Rapier's joint solver snapped a 9 mm gap shut with 8.7 kN).
    let peak = run(&mut world, 500, |world| {
        world.command_hand(Side::Left, point(off))
    });
    let gap = world.gap_to_rim(Side::Left, LEFT + world.wheel_angle_rad());
    println!("grasped {made:.4} m off: peak {peak:.1} N, then {gap:.5} m off");
    assert!(peak < 10.0, "peak {peak} N against the 150 N grip");
    assert!((gap - made).abs() < 1e-3, "{gap} m, made at {made} m");
}

#[test]
fn a_free_hand_goes_to_a_point_and_to_a_pose_and_grasps_the_rim_there() {
    let mut world = seated_free(&WorldConfig::default());
    // To the rim at 60° (10 o'clock), then grasp it there.
    let sixty = 60f64.to_radians();
    let residual = {
        let mut worst: f64 = 0.0;
        for step in 0..3000 {
            if step % 10 == 0 {
                world.command_hand(Side::Left, point(world.rim_point(sixty)));
                worst = world.control_hands(0.01);
            }
            world.step().unwrap_or_else(|e| panic!("{e}"));
        }
        worst
    };
    assert!(residual < 1e-3, "{residual}");
    let gap = world.gap_to_rim(Side::Left, sixty);
    assert!(gap < 2e-3, "{gap}");
    world
        .grasp(Side::Left, sixty)
        .unwrap_or_else(|e| panic!("{e}"));
    let held = world.held_rim_angle(Side::Left).expect("held");
    assert!((held - sixty).abs() < 1e-12, "{held}");
    world.release(Side::Left);
    // A pose: 5 cm back and turned 0.2 rad about the vertical from where the hand is.
    let now = world.hand_pose(Side::Left);
    let goal = Isometry3::from_parts(
        Translation3::from(now.translation.vector - Vector3::new(0.05, 0.0, 0.0)),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.2) * now.rotation,
    );
    run(&mut world, 3000, |world| {
        world.command_hand(Side::Left, HandTarget::Pose(goal))
    });
    let at = world.hand_pose(Side::Left);
    let position = (at.translation.vector - goal.translation.vector).norm();
    let angle = (at.rotation.inverse() * goal.rotation).angle();
    println!("pose reached within {position:.4} m and {angle:.4} rad");
    assert!(position < 5e-3, "{position}");
    assert!(angle < 0.05, "{angle}");
}
