//! The physics world's handles are where the interpreter's kinematic geometry puts them: the
//! knob, the stalk's tip and the handbrake's grip of a `SeatedWorld` whose mechanisms are placed
//! at a few angles, against `CockpitGeometry::knob`, `stalk_tip` and `handbrake_grip` at the
//! same angles (filled from the same cockpit file by `kinematic_geometry`), and the angles,
//! gear and on/off the world reads back against the geometry's.

use chauffeur_harness::geometry::kinematic_geometry;
use chauffeur_interpreter::action::Gear as GeometryGear;
use chauffeur_interpreter::plant::{CockpitGeometry, Vec3};
use chauffeur_physics::cockpit::Gear;
use chauffeur_physics::testing::{compact_car, seated_free};
use chauffeur_physics::world::{Handle, SeatedWorld, WorldConfig};

/// How far apart the two may put a point, m (the world's points are Rapier's `f32`).
const AGREE_M: f64 = 1e-3;

fn world_and_geometry() -> (SeatedWorld, CockpitGeometry) {
    let geometry = kinematic_geometry(&compact_car()).unwrap_or_else(|e| panic!("{e}"));
    (seated_free(&WorldConfig::default()), geometry)
}

fn gap(world: &SeatedWorld, handle: Handle, expected: Vec3) -> f64 {
    let p = world.handle_point(handle);
    (Vec3::new(p.x, p.y, p.z) - expected).norm()
}

fn gear_name(gear: GeometryGear) -> &'static str {
    match gear {
        GeometryGear::Neutral => "N",
        GeometryGear::First => "1",
        GeometryGear::Second => "2",
        GeometryGear::Third => "3",
        GeometryGear::Fourth => "4",
        GeometryGear::Fifth => "5",
        GeometryGear::Reverse => "R",
    }
}

#[test]
fn the_knob_is_where_the_kinematic_geometry_puts_it_in_every_gear() {
    let (mut world, geometry) = world_and_geometry();
    let (a, b) = (geometry.gate_angle_rad, geometry.shift_angle_rad);
    let mut worst: f64 = 0.0;
    for (select, shift) in [
        (0.0, 0.0),
        (a, 0.0),
        (-a, 0.0),
        (a, b),
        (a, -b),
        (0.0, b),
        (0.0, -b),
        (-a, b),
        (-a, -b),
        (0.5 * a, 0.3 * b),
    ] {
        world.place_lever(select, shift);
        let off = gap(&world, Handle::LeverKnob, geometry.knob(select, shift));
        worst = worst.max(off);
        assert!(off < AGREE_M, "at ({select}, {shift}): {off} m apart");
        let (alpha, beta) = world.lever_angles();
        assert!(
            (alpha - select).abs() < 1e-5 && (beta - shift).abs() < 1e-5,
            "placed at ({select}, {shift}), read ({alpha}, {beta})"
        );
        let gear: Gear = world.gear();
        assert_eq!(gear.name(), gear_name(geometry.gear_at(select, shift)));
        // The geometry's inverse finds the same angles from the world's knob.
        let p = world.handle_point(Handle::LeverKnob);
        let (s, t) = geometry.lever_angles_of(Vec3::new(p.x, p.y, p.z));
        assert!((s - select).abs() < 1e-5 && (t - shift).abs() < 1e-5);
    }
    println!("knob: the two agree within {worst:.2e} m");
}

#[test]
fn the_stalk_tip_and_the_handbrake_grip_are_where_the_geometry_puts_them() {
    let (mut world, geometry) = world_and_geometry();
    let d = geometry.stalk_detent_rad;
    let mut worst: f64 = 0.0;
    for angle in [-d, -0.5 * d, 0.0, 0.5 * d, d] {
        world.place_stalk(angle);
        let off = gap(&world, Handle::StalkTip, geometry.stalk_tip(angle));
        worst = worst.max(off);
        assert!(off < AGREE_M, "stalk at {angle}: {off} m apart");
        assert!((world.stalk_angle_rad() - angle).abs() < 1e-5);
        let p = world.handle_point(Handle::StalkTip);
        assert!((geometry.stalk_angle_of(Vec3::new(p.x, p.y, p.z)) - angle).abs() < 1e-5);
    }
    let travel = geometry.handbrake_travel_rad;
    for angle in [0.0, 0.25 * travel, 0.5 * travel, 0.75 * travel, travel] {
        world.place_handbrake(angle);
        let off = gap(
            &world,
            Handle::HandbrakeGrip,
            geometry.handbrake_grip(angle),
        );
        worst = worst.max(off);
        assert!(off < AGREE_M, "handbrake at {angle}: {off} m apart");
        assert!((world.handbrake_angle_rad() - angle).abs() < 1e-5);
        // On at and above half its travel, both ways: compared away from the threshold, where
        // f32 could tip one.
        if (angle - 0.5 * travel).abs() > 1e-3 {
            assert_eq!(world.handbrake_on(), geometry.handbrake_on_at(angle));
        }
    }
    println!("stalk and handbrake: the two agree within {worst:.2e} m");
}
