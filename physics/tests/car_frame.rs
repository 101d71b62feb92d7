//! The disturbance is simulated in the car's frame (`car_frame_loads`): a body moving freely
//! must follow, in that frame, exactly what the car's motion makes of its free flight in the
//! world — gravity, heave, pitch and roll with their Euler, centrifugal and Coriolis terms.

use chauffeur_physics::disturbance::parse_disturbance;
use chauffeur_physics::world::car_frame_loads;
use rapier3d::prelude::*;

fn ball(world: &mut PhysicsWorld, at: Vector) -> RigidBodyHandle {
    let handle = world.insert_body(RigidBodyBuilder::dynamic().translation(at));
    world.insert_collider(ColliderBuilder::ball(0.05).density(1000.0), Some(handle));
    handle
}

/// The compact car's: the driver's seat 0.10 m behind mid-wheelbase, 0.37 m left.
const SEAT_IN_BODY: Vector = Vector::new(-0.10, 0.37, 0.0);

#[test]
fn a_free_body_in_the_car_frame_moves_as_the_world_says() {
    // Smooth bumps starting at rest: heave, pitch and roll together.
    let text = r#"
duration_s = 1.0
[[impulse]]
axis = "heave"
time_s = 0.05
amplitude = 0.03
duration_s = 0.3
[[impulse]]
axis = "pitch"
time_s = 0.1
amplitude = 0.04
duration_s = 0.25
[[impulse]]
axis = "roll"
time_s = 0.0
amplitude = -0.05
duration_s = 0.35
"#;
    let disturbance = parse_disturbance("bumps.toml", text, 1, 0.001).expect("disturbance");
    let start = Vector::new(0.9, -0.4, 1.1);
    let mut world_frame = PhysicsWorld::new();
    world_frame.gravity = Vector::new(0.0, 0.0, -9.81);
    world_frame.integration_parameters.dt = 0.001;
    let free = ball(&mut world_frame, start + SEAT_IN_BODY);
    let mut car_frame = PhysicsWorld::new();
    car_frame.integration_parameters.dt = 0.001;
    let carried = ball(&mut car_frame, start);
    let mut worst: f32 = 0.0;
    for step in 0..400 {
        let t = step as f64 * 0.001;
        car_frame.bodies[carried].reset_forces(false);
        car_frame.bodies[carried].reset_torques(false);
        car_frame_loads(&mut car_frame, &disturbance, t, SEAT_IN_BODY);
        car_frame.step();
        world_frame.step();
        let car = disturbance.at(t + 0.001);
        let rotation = Rotation::from_rotation_x(car.roll_rad as Real)
            * Rotation::from_rotation_y(car.pitch_rad as Real);
        // The body's reference point heaves; the car turns about it; the car frame's origin is
        // SEAT_IN_BODY from it.
        let reference = Vector::new(0.0, 0.0, car.heave_m as Real);
        let expected = rotation.inverse() * (world_frame.bodies[free].translation() - reference)
            - SEAT_IN_BODY;
        let got = car_frame.bodies[carried].translation();
        worst = worst.max((got - expected).length());
    }
    // The car moves the body by centimetres relative to it; the frames agree to a fraction of
    // a millimetre (central differences of 1 ms samples and Rapier's integration).
    assert!(worst < 5e-4, "worst difference {worst} m");
}

#[test]
fn a_steady_acceleration_is_an_inertial_load() {
    let text = "duration_s = 1.0\n[[acceleration]]\naxis = \"longitudinal\"\npoints = [[0.0, 3.0], [1.0, 3.0]]\n";
    let disturbance = parse_disturbance("accel.toml", text, 1, 0.001).expect("disturbance");
    let mut world = PhysicsWorld::new();
    let body = ball(&mut world, Vector::new(0.5, 0.0, 0.0));
    car_frame_loads(&mut world, &disturbance, 0.5, SEAT_IN_BODY);
    assert_eq!(world.gravity, Vector::new(-3.0, 0.0, -9.81));
    // No rotation: no load beyond the apparent gravity.
    assert_eq!(world.bodies[body].user_force(), Vector::ZERO);
}
