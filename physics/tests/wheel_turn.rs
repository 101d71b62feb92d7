//! The wheel-turning run: both hands on the rim turn it back and forth and the wheel follows;
//! the same inputs give the same state, bit for bit.

use chauffeur_physics::runs::{run_wheel_turn, WheelTurnConfig};
use chauffeur_physics::testing::{compact_car, disturbance, reemc};
use chauffeur_physics::world::WorldConfig;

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

/// The figures `chauffeur sim scenarios/cockpit/compact_car.toml` prints, as the README and the
/// docs quote them (measured before the world was split from the run; the split kept them bit
/// for bit; folding each palm into its wrist link's body moved the squeeze by 0.1 N: the same
/// rigid group as one body instead of two, in f32): calm, and on the class-C road with seed 3.
#[test]
fn the_default_run_gives_the_figures_the_docs_quote() {
    let cockpit = compact_car();
    let (robot, kinematics) = reemc();
    for (disturbance, figures) in [
        (None, ["1.5644", "2.6780", "19.326"]),
        (
            Some(disturbance("road_class_c", 3)),
            ["1.5655", "2.6859", "19.340"],
        ),
    ] {
        let config = WheelTurnConfig {
            world: WorldConfig {
                disturbance,
                ..WorldConfig::default()
            },
            ..WheelTurnConfig::default()
        };
        let summary = run_wheel_turn(&cockpit, &robot, &kinematics, &config, |_| {})
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(summary.steps, 8000);
        assert_eq!(summary.grasp_slips, Vec::new());
        assert_eq!(
            [
                format!("{:.4}", summary.wheel_rms_error_deg),
                format!("{:.4}", summary.wheel_max_error_deg),
                format!("{:.3}", summary.max_squeeze_force_n),
            ],
            figures
        );
    }
}
