//! The errors of a seated world and of the run on it, one per kind: each asserted by its kind,
//! its details and its whole message.

use chauffeur_physics::cockpit::PedalKind;
use chauffeur_physics::robot::RobotError;
use chauffeur_physics::runs::{run_wheel_turn, WheelTurnConfig};
use chauffeur_physics::testing::{compact_car, reemc, seated};
use chauffeur_physics::world::{
    GraspErrorKind, Limb, SeatedWorld, Side, WorldConfig, WorldErrorKind,
};

#[test]
fn one_foot_asked_to_hold_two_pedals_is_refused_naming_both() {
    let cockpit = compact_car();
    let (robot, kinematics) = reemc();
    let config = WheelTurnConfig {
        seconds: 0.1,
        pedals: vec![(PedalKind::Accelerator, 0.3), (PedalKind::Brake, 0.5)],
        ..WheelTurnConfig::default()
    };
    let error = run_wheel_turn(&cockpit, &robot, &kinematics, &config, |_| {})
        .expect_err("the right foot works both");
    assert_eq!(error.kind(), WorldErrorKind::FootOnTwoPedals);
    assert_eq!(error.limb(), Some(Limb::RightFoot));
    assert_eq!(
        error.pedals(),
        Some((PedalKind::Accelerator, PedalKind::Brake))
    );
    assert_eq!(
        error.to_string(),
        "the right foot cannot hold both the accelerator and the brake"
    );
}

#[test]
fn a_robot_body_without_a_palm_is_a_missing_link() {
    let cockpit = compact_car();
    let (mut robot, kinematics) = reemc();
    // The left palm and everything below it leave the robot put into the world; the kinematics
    // (which the IK solves on) keep them, so the hands still reach the rim.
    let mut gone = vec!["hand_left_palm_link".to_string()];
    let mut i = 0;
    while i < gone.len() {
        for joint in &robot.joints {
            if joint.parent.link == gone[i] {
                gone.push(joint.child.link.clone());
            }
        }
        i += 1;
    }
    robot.links.retain(|l| !gone.contains(&l.name));
    robot.joints.retain(|j| !gone.contains(&j.child.link));
    let error = SeatedWorld::new(&cockpit, &robot, &kinematics, &WorldConfig::default())
        .err()
        .expect("no left palm");
    assert_eq!(error.kind(), WorldErrorKind::MissingLink);
    assert_eq!(error.link(), Some("hand_left_palm_link"));
    assert_eq!(error.joint(), None);
    assert_eq!(error.to_string(), "the robot has no `hand_left_palm_link`");
}

#[test]
fn a_torso_joint_to_lock_that_the_robot_lacks_cannot_seat_it() {
    let cockpit = compact_car();
    let (mut robot, kinematics) = reemc();
    for joint in robot.joints.iter_mut() {
        if joint.name == "torso_1_joint" {
            joint.name = "torso_yaw_joint".to_string();
        }
    }
    let error = SeatedWorld::new(&cockpit, &robot, &kinematics, &WorldConfig::default())
        .err()
        .expect("the torso is locked by name");
    assert_eq!(error.kind(), WorldErrorKind::CannotSeat);
    assert_eq!(
        error.robot_error(),
        Some(&RobotError::NoJointToLock {
            joint: "torso_1_joint".to_string()
        })
    );
    assert_eq!(
        error.to_string(),
        "cannot seat the robot: cannot lock `torso_1_joint`: the robot has no such joint"
    );
}

#[test]
fn a_kind_has_only_its_own_details() {
    let cockpit = compact_car();
    let (robot, kinematics) = reemc();
    let config = WheelTurnConfig {
        pedals: vec![(PedalKind::Clutch, 0.3), (PedalKind::Clutch, 0.5)],
        ..WheelTurnConfig::default()
    };
    let error = run_wheel_turn(&cockpit, &robot, &kinematics, &config, |_| {})
        .expect_err("the left foot cannot hold the clutch twice");
    assert_eq!(error.kind(), WorldErrorKind::FootOnTwoPedals);
    assert_eq!(error.limb(), Some(Limb::LeftFoot));
    assert_eq!(
        error.to_string(),
        "the left foot cannot hold both the clutch and the clutch"
    );
    assert_eq!(
        (
            error.body(),
            error.time_s(),
            error.target_m(),
            error.residual_m(),
            error.gap_m(),
            error.link(),
            error.robot_error()
        ),
        (None, None, None, None, None, None, None)
    );
}

#[test]
fn a_chain_whose_first_joint_the_robot_lacks_is_a_missing_joint() {
    let cockpit = compact_car();
    let (mut robot, _) = reemc();
    for joint in robot.joints.iter_mut() {
        if joint.name == "arm_left_1_joint" {
            joint.name = "arm_left_shoulder_joint".to_string();
        }
    }
    let kinematics = chauffeur_physics::robot::Kinematics::from_robot(&robot).unwrap();
    let error = SeatedWorld::new(&cockpit, &robot, &kinematics, &WorldConfig::default())
        .err()
        .expect("no `arm_left_1_joint`");
    assert_eq!(error.kind(), WorldErrorKind::MissingJoint);
    assert_eq!(error.joint(), Some("arm_left_1_joint"));
    assert_eq!(error.link(), Some("hand_left_grasping_frame"));
    assert_eq!(
        error.to_string(),
        "joint `arm_left_1_joint` is not above link `hand_left_grasping_frame`"
    );
}

#[test]
fn a_hand_placed_off_its_grab_point_is_refused_with_the_gap() {
    let cockpit = compact_car();
    let (robot, _) = reemc();
    // The IK solves on kinematics whose left grasping frame is 5 cm further along the palm than
    // the body's grasp point: the solved hand puts that frame on the rim, and the body's grasp
    // point ends 5 cm from it, beyond the 1 cm a grasp takes up.
    let mut shifted = robot.clone();
    for joint in shifted.joints.iter_mut() {
        if joint.name == "hand_left_grasping_fixed_joint" {
            joint.origin.xyz[0] += 0.05;
        }
    }
    let kinematics = chauffeur_physics::robot::Kinematics::from_robot(&shifted).unwrap();
    let mut world = SeatedWorld::new(&cockpit, &robot, &kinematics, &WorldConfig::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let left = SeatedWorld::seated_rim_angle(Side::Left);
    let error = world
        .grasp(Side::Left, left)
        .expect_err("the left hand is off its grab point");
    assert_eq!(error.kind(), GraspErrorKind::TooFar);
    assert_eq!(error.side(), Side::Left);
    let gap = error.gap_m().unwrap();
    assert!((gap - 0.05).abs() < 2e-3, "{error}");
    let point = world.rim_point(left);
    assert_eq!(error.point_m(), Some([point.x, point.y, point.z]));
    assert_eq!(
        error.to_string(),
        format!(
            "the left hand is {gap:.4} m from its grab point on the rim at 90.0° ({:.3}, {:.3}, \
             {:.3}) m, beyond the capture tolerance of 0.01 m",
            point.x, point.y, point.z
        )
    );
    assert!(!world.is_grasping(Side::Left));
    // The run that grasps there stops with the same error, as a world error of its kind.
    let error = run_wheel_turn(
        &cockpit,
        &robot,
        &kinematics,
        &WheelTurnConfig::default(),
        |_| {},
    )
    .expect_err("the run grasps with the left hand first");
    assert_eq!(error.kind(), WorldErrorKind::Grasp);
    assert_eq!(error.limb(), Some(Limb::LeftHand));
    assert_eq!(error.gap_m(), Some(gap));
    assert_eq!(
        error.grasp_error().map(|e| e.to_string()),
        Some(error.to_string())
    );
}

#[test]
fn a_wheel_out_of_the_hands_reach_is_unreachable_naming_the_hand() {
    let mut cockpit = compact_car();
    cockpit.wheel.centre_m[0] += 1.0;
    let (robot, kinematics) = reemc();
    let error = SeatedWorld::new(&cockpit, &robot, &kinematics, &WorldConfig::default())
        .err()
        .expect("the wheel is a metre beyond the hands");
    assert_eq!(error.kind(), WorldErrorKind::Unreachable);
    assert_eq!(error.limb(), Some(Limb::LeftHand));
    let target = error.target_m().unwrap();
    // The left grab point is at 9 o'clock: on the wheel's centre line, the rim's radius left.
    let centre = cockpit.wheel.centre_m;
    assert!((target[0] - centre[0]).abs() < 0.1, "{error}");
    assert!(target[1] > centre[1], "{error}");
    let residual = error.residual_m().unwrap();
    assert!(residual > 0.5, "{error}");
    assert_eq!(
        error.to_string(),
        format!(
            "the left hand cannot reach its grab point on the rim at {:?}: target unreachable: \
             the best pose within the joint limits stays {residual:.4} m away",
            rapier3d::na::Vector3::from(target)
        )
    );
}

#[test]
fn an_exploding_body_is_unstable_naming_it() {
    let mut sim = seated(&WorldConfig::default());
    assert_eq!(sim.step(), Ok(Vec::new()));
    assert_eq!(sim.step(), Ok(Vec::new()));
    assert_eq!(sim.t(), 0.002);
    let handbrake = sim.handbrake.body();
    sim.world.bodies[handbrake].set_angvel(rapier3d::prelude::Vector::new(0.0, 500.0, 0.0), true);
    let error = sim.check_stable().unwrap_err();
    assert_eq!(error.kind(), WorldErrorKind::Unstable);
    assert_eq!(error.body(), Some("handbrake"));
    assert_eq!(error.time_s(), Some(0.002));
    let state = &sim.world.bodies[handbrake];
    let (position, linvel) = (state.translation(), state.linvel());
    assert_eq!(error.position_m(), Some(position));
    assert_eq!(error.linear_velocity_mps(), Some(linvel));
    let spin = rapier3d::prelude::Vector::new(0.0, 500.0, 0.0);
    assert_eq!(error.angular_velocity_rad_s(), Some(spin));
    assert_eq!(error.limb(), None);
    assert_eq!(
        error.to_string(),
        format!(
            "unstable at t = 0.002 s: the handbrake is at {position:?} m moving at {linvel:?} m/s, \
             {spin:?} rad/s; consider more solver iterations (--solver-iterations)"
        )
    );
    let knee = sim.body.link("leg_left_4_link").unwrap();
    sim.world.bodies[handbrake].set_angvel(rapier3d::prelude::Vector::ZERO, true);
    sim.world.bodies[knee].set_linvel(rapier3d::prelude::Vector::new(f32::NAN, 0.0, 0.0), true);
    let error = sim.check_stable().unwrap_err();
    assert_eq!(error.kind(), WorldErrorKind::Unstable);
    assert_eq!(error.body(), Some("leg_left_4_link"));
    assert!(error.linear_velocity_mps().unwrap().x.is_nan(), "{error}");
}

#[test]
fn a_pedal_out_of_the_feet_reach_is_an_error_naming_the_foot() {
    let mut cockpit = compact_car();
    cockpit.clutch.pivot_m = [1.6, 0.15, -0.36];
    let (robot, kinematics) = reemc();
    let error = chauffeur_physics::world::SeatedWorld::new(
        &cockpit,
        &robot,
        &kinematics,
        &WorldConfig::default(),
    )
    .err()
    .expect("the clutch is out of reach");
    assert_eq!(error.kind(), WorldErrorKind::Unreachable);
    assert_eq!(error.limb(), Some(Limb::LeftFoot));
    // The sole is sent over the clutch's pad, under its pivot moved to 1.6 m forward (the
    // target measured at x = 1.388 m): far beyond the leg, whose best pose stays 0.7545 m short.
    let target = error.target_m().unwrap();
    assert!(target[0] > 1.3, "{error}");
    let residual = error.residual_m().unwrap();
    assert!(residual > 0.5, "{error}");
    assert_eq!(
        error.to_string(),
        format!(
            "the left foot cannot reach its pedal's pad at {:?}: target unreachable: the best pose \
             within the joint limits stays {residual:.4} m away",
            rapier3d::na::Vector3::from(target)
        )
    );
}

#[test]
fn a_robot_without_a_limb_the_cockpit_needs_is_an_error_naming_it() {
    let cockpit = compact_car();
    let (mut robot, _) = reemc();
    // No left leg below the knee.
    robot.joints.retain(|j| {
        !["leg_left_5_joint", "leg_left_6_joint", "left_sole_joint"].contains(&j.name.as_str())
    });
    robot.links.retain(|l| {
        !["leg_left_5_link", "leg_left_6_link", "left_sole_link"].contains(&l.name.as_str())
    });
    let kinematics = chauffeur_physics::robot::Kinematics::from_robot(&robot).unwrap();
    let error = chauffeur_physics::world::SeatedWorld::new(
        &cockpit,
        &robot,
        &kinematics,
        &WorldConfig::default(),
    )
    .err()
    .expect("no left foot");
    assert_eq!(error.kind(), WorldErrorKind::MissingLink);
    assert_eq!(error.link(), Some("left_sole_link"));
    assert_eq!(error.to_string(), "no link `left_sole_link` in the robot");
}

#[test]
fn a_step_out_of_range_or_no_solver_iteration_is_refused_before_anything_is_built() {
    let cockpit = compact_car();
    let (robot, kinematics) = reemc();
    let cases = [
        (f64::NAN, 1, 2),
        (0.0, 1, 2),
        (-0.001, 1, 2),
        (0.0021, 1, 2),
        (1e300, 1, 2),
        (f64::INFINITY, 1, 2),
        (0.002, 0, 2),
        (0.002, 1, 0),
    ];
    for (step_s, solver_iterations, pgs_iterations) in cases {
        let config = WorldConfig {
            step_s,
            solver_iterations,
            pgs_iterations,
            ..WorldConfig::default()
        };
        let error = match SeatedWorld::new(&cockpit, &robot, &kinematics, &config) {
            Ok(_) => panic!("{step_s} s, {solver_iterations}, {pgs_iterations}: accepted"),
            Err(error) => error,
        };
        assert_eq!(error.kind(), WorldErrorKind::BadStep);
        assert_eq!(error.step_s().map(f64::to_bits), Some(step_s.to_bits()));
        let message = if step_s == 0.002 {
            format!("the physics step has {solver_iterations} solver iterations and {pgs_iterations} Gauss–Seidel passes per substep, expected at least 1 of each")
        } else {
            format!("the physics step is {step_s} s, expected more than 0 and at most 0.002 s (the longest step the cockpit's mechanisms are checked stable for)")
        };
        assert_eq!(error.to_string(), message);
    }
    // The longest step is accepted, and the closed loop's settings are.
    for config in [
        WorldConfig {
            step_s: 0.002,
            ..WorldConfig::default()
        },
        WorldConfig::closed_loop(),
    ] {
        assert!(SeatedWorld::new(&cockpit, &robot, &kinematics, &config).is_ok());
    }
}
