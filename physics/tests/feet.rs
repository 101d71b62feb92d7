//! Feet on the pedals in the seated world: a foot presses its pad by contact, the pedal goes
//! where the foot takes it, the contact force balances the pedal's spring, and the pedal
//! springs back when the foot lets go.

use chauffeur_physics::cockpit::PedalKind;
use chauffeur_physics::disturbance::parse_disturbance;
use chauffeur_physics::testing::seated;
use chauffeur_physics::world::{SeatedWorld, WorldConfig};

fn sim() -> SeatedWorld {
    seated(&WorldConfig::default())
}

/// Steps `steps` ms with the feet's IK at 100 Hz; returns the largest foot IK residual.
fn run(sim: &mut SeatedWorld, steps: usize) -> f64 {
    let mut worst: f64 = 0.0;
    for step in 0..steps {
        if step % 10 == 0 {
            worst = worst.max(sim.control_feet(0.01));
        }
        sim.step().unwrap_or_else(|e| panic!("{e}"));
    }
    worst
}

fn travel(sim: &SeatedWorld, kind: PedalKind) -> f64 {
    sim.pedal(kind).travel(&sim.world)
}

/// The torque the foot's contact must supply at the pedal's present angle: the spring less
/// the arm's own weight, N·m.
fn held_torque(sim: &SeatedWorld, kind: PedalKind) -> f64 {
    let pedal = sim.pedal(kind);
    let phi = pedal.angle_rad(&sim.world);
    pedal.params().spring_torque(phi) - pedal.params().weight_torque(phi)
}

#[test]
fn resting_feet_leave_every_pedal_up() {
    let mut sim = sim();
    run(&mut sim, 500);
    for kind in [PedalKind::Accelerator, PedalKind::Brake, PedalKind::Clutch] {
        assert!(
            travel(&sim, kind) < 1e-3,
            "{kind:?}: {}",
            travel(&sim, kind)
        );
        assert_eq!(sim.pedal_contact_force(kind), 0.0, "{kind:?}");
    }
}

#[test]
fn the_right_foot_presses_the_brake_by_contact_and_it_springs_back() {
    let mut sim = sim();
    for target in [0.3, 0.7] {
        sim.command_pedal(PedalKind::Brake, target);
        let residual = run(&mut sim, 1500);
        assert!(residual < 1e-3, "foot IK residual {residual} m");
        let got = travel(&sim, PedalKind::Brake);
        assert!(
            (got - target).abs() < 0.08,
            "brake at {got}, commanded {target}"
        );
        // The pedal is held only by the foot's contact: the contact points' torque about the
        // pivot is the spring's less the arm's weight.
        let torque = sim.pedal_contact_torque(PedalKind::Brake);
        let held = held_torque(&sim, PedalKind::Brake);
        let force = sim.pedal_contact_force(PedalKind::Brake);
        println!("target {target}: travel {got:.3}, contact {force:.2} N, torque {torque:.3} against {held:.3} N·m held");
        assert!(
            (torque - held).abs() < 0.05 * held,
            "contact torque {torque:.3} N·m against {held:.3} N·m held"
        );
        assert!(force > 0.0);
        // The right foot left the accelerator to do it.
        assert!(travel(&sim, PedalKind::Accelerator) < 1e-3);
    }
    sim.command_pedal(PedalKind::Brake, 0.0);
    run(&mut sim, 1500);
    assert!(travel(&sim, PedalKind::Brake) < 0.01);
    assert_eq!(sim.pedal_contact_force(PedalKind::Brake), 0.0);
}

#[test]
fn the_right_foot_works_the_accelerator_and_the_left_the_clutch_past_its_bite() {
    let mut sim = sim();
    sim.command_pedal(PedalKind::Accelerator, 0.5);
    sim.command_pedal(PedalKind::Clutch, 0.9);
    let residual = run(&mut sim, 1500);
    // The left leg is near full extension with the clutch at 0.9 of its travel against its
    // ~105 N: the foot's target, sent past the pad to press it, is 2.8 mm beyond the best
    // pose the IK finds (measured); the pedal's travel is what the foot must achieve.
    assert!(residual < 4e-3, "foot IK residual {residual} m");
    let accelerator = travel(&sim, PedalKind::Accelerator);
    assert!(
        (accelerator - 0.5).abs() < 0.02,
        "accelerator at {accelerator}"
    );
    let clutch = sim.pedal(PedalKind::Clutch);
    assert!(
        clutch.engagement(&sim.world) < 0.05,
        "clutch at {} of its travel still engaged",
        clutch.travel(&sim.world)
    );
    sim.command_pedal(PedalKind::Clutch, 0.0);
    run(&mut sim, 1500);
    assert!(sim.pedal(PedalKind::Clutch).engagement(&sim.world) > 0.95);
    assert!((travel(&sim, PedalKind::Accelerator) - 0.5).abs() < 0.02);
}

/// A deep pothole at 2 s, when the idle legs have long been asleep: 8 cm deep, 0.6 m long, at
/// 15 m/s, through the suspension (the bundled 3 cm one moves the foot by well under a
/// millimetre once it goes through the suspension, too little to tell sleeping from awake).
const DEEP_POTHOLE: &str = "duration_s = 3.0\n[road]\nspeed_mps = 15.0\nwheelbase_m = 2.55\ntrack_m = 1.5\n[[road.feature]]\ntime_s = 2.0\nlength_m = 0.6\nheight_m = -0.08\n";

/// Under a deep pothole: the largest distance the right foot (idle, resting off the
/// accelerator) moves from where it was just before, m, over 1.9–2.6 s.
fn idle_foot_travel_in_the_pothole(sleeping: bool) -> f64 {
    let disturbance = parse_disturbance("deep_pothole.toml", DEEP_POTHOLE, 1, 0.001)
        .unwrap_or_else(|e| panic!("{e}"));
    let mut sim = seated(&WorldConfig {
        disturbance: Some(disturbance),
        ..WorldConfig::default()
    });
    if !sleeping {
        for (_, body) in sim.world.bodies.iter_mut() {
            body.activation_mut().time_until_sleep = f32::MAX;
        }
    }
    let foot = sim.body.link("leg_right_6_link").expect("right foot");
    let mut before = None;
    let mut worst: f64 = 0.0;
    for step in 0..2600 {
        if step % 10 == 0 {
            sim.control_feet(0.01);
        }
        sim.step().unwrap_or_else(|e| panic!("{e}"));
        let at = sim.world.bodies[foot].translation();
        if step == 1900 {
            before = Some(at);
        }
        if let Some(before) = before {
            worst = worst.max((at - before).length() as f64);
        }
    }
    worst
}

#[test]
fn an_idle_foot_rides_the_pothole_as_it_does_with_sleeping_off() {
    let awake = idle_foot_travel_in_the_pothole(false);
    let default = idle_foot_travel_in_the_pothole(true);
    println!("the idle right foot moves {default:.6} m, {awake:.6} m with sleeping off");
    // The pothole moves the foot (1.3 mm, measured); a sleeping leg would not move at all.
    assert!(awake > 0.001, "{awake} m");
    assert!(
        (default - awake).abs() < 0.05 * awake,
        "the idle foot moves {default:.4} m, {awake:.4} m with sleeping off"
    );
}
