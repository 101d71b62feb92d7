//! The wheel-turning run: both hands on the rim turn it back and forth and the wheel follows;
//! the same inputs give the same state, bit for bit.

use chauffeur_physics::runs::{run_wheel_turn, WheelTurnConfig};
use chauffeur_physics::testing::{compact_car, disturbance, reemc, seated};
use chauffeur_physics::world::{Limb, WorldConfig, WorldErrorKind};

fn run(seconds: f64) -> chauffeur_physics::runs::WheelTurnSummary {
    let cockpit = compact_car();
    let (robot, kinematics) = reemc();
    let config = WheelTurnConfig {
        seconds,
        ..WheelTurnConfig::default()
    };
    run_wheel_turn(&cockpit, &robot, &kinematics, &config, |_| {}).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_hands_turn_the_wheel_and_it_follows() {
    let summary = run(4.0);
    println!("{summary:?}");
    assert_eq!(summary.steps, 4000);
    assert!(summary.grasp_slips.is_empty(), "{:?}", summary.grasp_slips);
    assert!(summary.max_ik_residual_m < 1e-3, "{summary:?}");
    // Measured 2.68° and 1.56° (2 solver iterations); a margin of about 0.3° and 0.25°.
    assert!(summary.wheel_max_error_deg < 3.0, "{summary:?}");
    assert!(summary.wheel_rms_error_deg < 1.8, "{summary:?}");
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
    let cockpit = compact_car();
    let (robot, kinematics) = reemc();
    let run = |seed: u64| {
        let disturbance = disturbance("pothole", seed);
        let config = WheelTurnConfig {
            seconds: 3.0,
            world: WorldConfig {
                disturbance: Some(disturbance),
                ..WorldConfig::default()
            },
            ..WheelTurnConfig::default()
        };
        run_wheel_turn(&cockpit, &robot, &kinematics, &config, |_| {})
            .unwrap_or_else(|e| panic!("{e}"))
    };
    let calm = run_wheel_turn(
        &cockpit,
        &robot,
        &kinematics,
        &WheelTurnConfig {
            seconds: 3.0,
            ..WheelTurnConfig::default()
        },
        |_| {},
    )
    .unwrap();
    let shaken = run(1);
    println!("calm {calm:?}\nshaken {shaken:?}");
    assert!(shaken.grasp_slips.is_empty(), "{:?}", shaken.grasp_slips);
    // Measured: the squeeze 21.6 N against 19.3 N calm (the pothole goes through the
    // suspension: ±3 m/s² at the body, not the 41 m/s² of a pothole applied to it straight).
    assert!(
        shaken.max_squeeze_force_n > calm.max_squeeze_force_n + 1.0,
        "the pothole must load the grasps: {} N against {} N calm",
        shaken.max_squeeze_force_n,
        calm.max_squeeze_force_n
    );
    assert!(shaken.wheel_max_error_deg < 3.0, "{shaken:?}");
    assert_eq!(run(1).state_hash, shaken.state_hash, "same seed, same run");
    assert_ne!(
        run(2).state_hash,
        shaken.state_hash,
        "another road, another run"
    );
}

#[test]
fn a_grasp_slips_at_the_configured_grip_whatever_the_solver_iterations() {
    let cockpit = compact_car();
    let (robot, kinematics) = reemc();
    let run = |iterations: usize, grip: f64| {
        let config = WheelTurnConfig {
            seconds: 2.0,
            world: WorldConfig {
                grip_strength_n: grip,
                slip_time_s: 0.02,
                solver_iterations: iterations,
                ..WorldConfig::default()
            },
            ..WheelTurnConfig::default()
        };
        run_wheel_turn(&cockpit, &robot, &kinematics, &config, |_| {}).unwrap()
    };
    let mut sustained = Vec::new();
    for iterations in [2, 4] {
        // Held: the hands stay on their rim points. What decides a slip is the largest force
        // a grasp holds for the slip time (the force pulses at each 10 ms control update).
        let held = run(iterations, 150.0);
        assert!(held.grasp_slips.is_empty(), "{held:?}");
        let strongest = held
            .hands
            .iter()
            .map(|h| h.max_sustained_force_n)
            .fold(0.0, f64::max);
        for hand in &held.hands {
            assert!(hand.end_gap_m < 1e-3, "{hand:?}");
        }
        // A grip 2 % above it holds; one 2 % below slips.
        let above = run(iterations, 1.02 * strongest);
        assert!(above.grasp_slips.is_empty(), "{iterations} it.: {above:?}");
        let grip = 0.98 * strongest;
        let weak = run(iterations, grip);
        let first = weak.grasp_slips.first().unwrap_or_else(|| {
            panic!("{iterations} it.: a {grip:.2} N grip must slip under {strongest:.2} N")
        });
        assert!(
            first.force_n > grip && first.time_s >= 0.02,
            "{iterations} it.: {first:?} with a {grip:.2} N grip"
        );
        // The slipped hand comes off its rim point by more than the grab's capture tolerance.
        let slipped = weak.hands.iter().find(|h| h.side == first.side).unwrap();
        assert!(slipped.end_gap_m > 0.01, "{iterations} it.: {slipped:?}");
        println!("{iterations} it.: sustained {strongest:.2} N, {first:?}, {slipped:?}");
        sustained.push(strongest);
    }
    // The force is the same physical force at 2 and 4 iterations (read as impulse over the
    // step it was half as much at 4).
    assert!(
        (sustained[1] / sustained[0] - 1.0).abs() < 0.15,
        "sustained grasp force {sustained:?} N at 2 and 4 iterations"
    );
}

#[test]
fn an_exploding_body_stops_the_run_naming_it() {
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
fn feet_holding_pedals_on_a_rough_road_are_deterministic_and_hold() {
    let cockpit = compact_car();
    let (robot, kinematics) = reemc();
    let run = || {
        let disturbance = disturbance("road_class_c", 5);
        let config = WheelTurnConfig {
            seconds: 2.5,
            world: WorldConfig {
                disturbance: Some(disturbance),
                ..WorldConfig::default()
            },
            pedals: vec![
                (chauffeur_physics::cockpit::PedalKind::Brake, 0.4),
                (chauffeur_physics::cockpit::PedalKind::Clutch, 0.6),
            ],
            ..WheelTurnConfig::default()
        };
        run_wheel_turn(&cockpit, &robot, &kinematics, &config, |_| {}).unwrap()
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

#[test]
fn a_ball_joint_reads_the_weight_it_holds_at_any_solver_iteration_count() {
    use chauffeur_physics::world::{impulse_joint_force, substep_dt};
    use rapier3d::prelude::*;
    // A 2 kg mass hanging 0.3 m below a ball joint to the car, at rest: the joint holds its
    // weight, 19.62 N up, whatever the solver iterations (here the substeps: no body asks for
    // extra ones).
    for iterations in [1, 2, 4, 8] {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -9.81);
        world.integration_parameters.dt = 0.001;
        world.integration_parameters.num_solver_iterations = iterations;
        let car = world.insert_body(RigidBodyBuilder::fixed());
        let mass = world.insert_body(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(0.0, 0.0, -0.3))
                .additional_mass_properties(MassProperties::new(
                    Vector::ZERO,
                    2.0,
                    Vector::splat(0.01),
                ))
                .can_sleep(false),
        );
        let joint = world.insert_impulse_joint(
            car,
            mass,
            SphericalJointBuilder::new()
                .local_anchor1(Vector::ZERO)
                .local_anchor2(Vector::new(0.0, 0.0, 0.3)),
        );
        for _ in 0..500 {
            world.step();
        }
        let force = impulse_joint_force(
            &world,
            world.impulse_joints.get(joint).expect("joint"),
            substep_dt(&world),
        );
        let weight = 2.0 * 9.81;
        assert!(
            (force.z - weight).abs() < 0.01 * weight
                && force.x.abs() < 0.01
                && force.y.abs() < 0.01,
            "{iterations} iterations: the joint reads {force:?} N holding {weight} N"
        );
    }
}
