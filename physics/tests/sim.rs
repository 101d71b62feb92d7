//! The wheel-turning run: both hands on the rim turn it back and forth and the wheel follows;
//! the same inputs give the same state, bit for bit.

use chauffeur_physics::cockpit::load_cockpit;
use chauffeur_physics::robot::load_kinematics;
use chauffeur_physics::sim::{run_wheel_sim, SimConfig};
use std::path::Path;

fn run(seconds: f64) -> chauffeur_physics::sim::SimSummary {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let cockpit = load_cockpit(&root.join("scenarios/cockpit/compact_car.toml")).unwrap();
    let (robot, kinematics) = load_kinematics(&root.join("scenarios/robot/reemc.urdf")).unwrap();
    let config = SimConfig {
        seconds,
        ..SimConfig::default()
    };
    run_wheel_sim(&cockpit, &robot, &kinematics, &config, |_| {}).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_hands_turn_the_wheel_and_it_follows() {
    let summary = run(4.0);
    println!("{summary:?}");
    assert_eq!(summary.steps, 4000);
    assert!(summary.grasp_slips.is_empty(), "{:?}", summary.grasp_slips);
    assert!(summary.max_ik_residual_m < 1e-3, "{summary:?}");
    assert!(summary.wheel_max_error_deg < 10.0, "{summary:?}");
    assert!(summary.wheel_rms_error_deg < 5.0, "{summary:?}");
}

#[test]
fn same_inputs_same_state_after_5000_steps() {
    let a = run(5.0);
    let b = run(5.0);
    assert_eq!(a.steps, 5000);
    assert_eq!(a.state_hash, b.state_hash);
    assert_eq!(
        a.wheel_rms_error_deg.to_bits(),
        b.wheel_rms_error_deg.to_bits()
    );
}

#[test]
fn a_pothole_shakes_the_car_and_the_hands_hold_on() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let cockpit = load_cockpit(&root.join("scenarios/cockpit/compact_car.toml")).unwrap();
    let (robot, kinematics) = load_kinematics(&root.join("scenarios/robot/reemc.urdf")).unwrap();
    let run = |seed: u64| {
        let disturbance = chauffeur_physics::disturbance::load_disturbance(
            &root.join("scenarios/disturbances/pothole.toml"),
            seed,
            0.001,
        )
        .unwrap();
        let config = SimConfig {
            seconds: 3.0,
            disturbance: Some(disturbance),
            ..SimConfig::default()
        };
        run_wheel_sim(&cockpit, &robot, &kinematics, &config, |_| {})
            .unwrap_or_else(|e| panic!("{e}"))
    };
    let calm = run_wheel_sim(
        &cockpit,
        &robot,
        &kinematics,
        &SimConfig {
            seconds: 3.0,
            ..SimConfig::default()
        },
        |_| {},
    )
    .unwrap();
    let shaken = run(1);
    println!("calm {calm:?}\nshaken {shaken:?}");
    assert!(shaken.grasp_slips.is_empty(), "{:?}", shaken.grasp_slips);
    assert!(
        shaken.max_squeeze_force_n > calm.max_squeeze_force_n,
        "the pothole must load the grasps"
    );
    assert!(shaken.wheel_max_error_deg < 15.0, "{shaken:?}");
    assert_eq!(run(1).state_hash, shaken.state_hash, "same seed, same run");
    assert_ne!(
        run(2).state_hash,
        shaken.state_hash,
        "another road, another run"
    );
}

#[test]
fn a_weak_grip_slips_and_the_slip_is_reported() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let cockpit = load_cockpit(&root.join("scenarios/cockpit/compact_car.toml")).unwrap();
    let (robot, kinematics) = load_kinematics(&root.join("scenarios/robot/reemc.urdf")).unwrap();
    // A grip far weaker than the forces of turning the wheel: both hands let go early.
    let config = SimConfig {
        seconds: 2.0,
        grip_strength_n: 1.0,
        slip_time_s: 0.02,
        ..SimConfig::default()
    };
    let summary = run_wheel_sim(&cockpit, &robot, &kinematics, &config, |_| {}).unwrap();
    assert!(!summary.grasp_slips.is_empty(), "{summary:?}");
    for slip in &summary.grasp_slips {
        assert!(slip.hand == "left" || slip.hand == "right");
        assert!(slip.force_n > 1.0 && slip.time_s >= 0.02, "{slip:?}");
    }
    // With the hands off, the wheel no longer follows the command.
    assert!(summary.wheel_max_error_deg > 10.0, "{summary:?}");
}

#[test]
fn an_exploding_body_stops_the_run_naming_it() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let cockpit = load_cockpit(&root.join("scenarios/cockpit/compact_car.toml")).unwrap();
    let (robot, kinematics) = load_kinematics(&root.join("scenarios/robot/reemc.urdf")).unwrap();
    let mut sim =
        chauffeur_physics::sim::WheelSim::new(&cockpit, &robot, &kinematics, &SimConfig::default())
            .unwrap();
    sim.physics_step();
    assert_eq!(sim.check_stable(0.001), Ok(()));
    let handbrake = sim.handbrake.body();
    sim.world.bodies[handbrake].set_angvel(rapier3d::prelude::Vector::new(0.0, 500.0, 0.0), true);
    let error = sim.check_stable(0.002).unwrap_err().to_string();
    assert!(
        error.starts_with("unstable at t = 0.002 s: the handbrake is at"),
        "{error}"
    );
    let knee = sim.body.link("leg_left_4_link").unwrap();
    sim.world.bodies[handbrake].set_angvel(rapier3d::prelude::Vector::ZERO, true);
    sim.world.bodies[knee].set_linvel(rapier3d::prelude::Vector::new(f32::NAN, 0.0, 0.0), true);
    let error = sim.check_stable(0.002).unwrap_err().to_string();
    assert!(error.contains("the leg_left_4_link is at"), "{error}");
}

#[test]
fn a_pedal_out_of_the_feet_reach_is_an_error_naming_the_foot() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut cockpit = load_cockpit(&root.join("scenarios/cockpit/compact_car.toml")).unwrap();
    cockpit.clutch.pivot_m = [1.6, 0.15, -0.36];
    let (robot, kinematics) = load_kinematics(&root.join("scenarios/robot/reemc.urdf")).unwrap();
    let error =
        chauffeur_physics::sim::WheelSim::new(&cockpit, &robot, &kinematics, &SimConfig::default())
            .err()
            .expect("the clutch is out of reach")
            .to_string();
    assert!(
        error.starts_with("the left foot cannot reach its pedal's pad at"),
        "{error}"
    );
}

#[test]
fn a_robot_without_a_limb_the_cockpit_needs_is_an_error_naming_it() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let cockpit = load_cockpit(&root.join("scenarios/cockpit/compact_car.toml")).unwrap();
    let (mut robot, _) = load_kinematics(&root.join("scenarios/robot/reemc.urdf")).unwrap();
    // No left leg below the knee.
    robot.joints.retain(|j| {
        !["leg_left_5_joint", "leg_left_6_joint", "left_sole_joint"].contains(&j.name.as_str())
    });
    robot.links.retain(|l| {
        !["leg_left_5_link", "leg_left_6_link", "left_sole_link"].contains(&l.name.as_str())
    });
    let kinematics = chauffeur_physics::robot::Kinematics::from_robot(&robot).unwrap();
    let error =
        chauffeur_physics::sim::WheelSim::new(&cockpit, &robot, &kinematics, &SimConfig::default())
            .err()
            .expect("no left foot")
            .to_string();
    assert_eq!(error, "no link `left_sole_link` in the robot");
}

#[test]
fn feet_holding_pedals_on_a_rough_road_are_deterministic_and_hold() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let cockpit = load_cockpit(&root.join("scenarios/cockpit/compact_car.toml")).unwrap();
    let (robot, kinematics) = load_kinematics(&root.join("scenarios/robot/reemc.urdf")).unwrap();
    let run = || {
        let disturbance = chauffeur_physics::disturbance::load_disturbance(
            &root.join("scenarios/disturbances/road_class_c.toml"),
            5,
            0.001,
        )
        .unwrap();
        let config = SimConfig {
            seconds: 2.5,
            disturbance: Some(disturbance),
            pedals: vec![
                (chauffeur_physics::cockpit::PedalKind::Brake, 0.4),
                (chauffeur_physics::cockpit::PedalKind::Clutch, 0.6),
            ],
            ..SimConfig::default()
        };
        run_wheel_sim(&cockpit, &robot, &kinematics, &config, |_| {}).unwrap()
    };
    let (a, b) = (run(), run());
    assert_eq!(a.state_hash, b.state_hash);
    assert_eq!(a.pedals, b.pedals);
    for hold in &a.pedals {
        assert!(
            (hold.mean_travel - hold.commanded).abs() < 0.02 && hold.max_travel_error < 0.05,
            "{hold:?}"
        );
    }
}
