//! The steering wheel, probed in simulation: each designed behaviour measured and compared
//! with its parameter — breakaway torque of the column friction, viscous terminal speed, the
//! centring spring (and its road-speed scaling) with its return, the lock that holds, and the
//! steering ratio.

use chauffeur_physics::cockpit::{WheelParams, WheelRig};

fn world(params: WheelParams) -> WheelRig {
    WheelRig::new(params)
}

#[test]
fn breakaway_torque_matches_the_coulomb_friction() {
    let params = WheelParams {
        centring_nm_per_rad: 0.0,
        centring_per_speed: 0.0,
        viscous_friction_nms: 0.0,
        ..WheelParams::default()
    };
    let friction = params.coulomb_friction_nm;
    let mut w = world(params);
    let rate = 0.5; // N·m/s, slow against the wheel's dynamics
    let mut breakaway = None;
    for step in 0..4000 {
        let applied = rate * step as f64 * 0.001;
        w.step(applied);
        if w.wheel.angular_velocity(&w.world).abs() > 0.01 {
            breakaway = Some(applied);
            break;
        }
    }
    let breakaway = breakaway.expect("the wheel must start turning below 2 N·m");
    assert!(
        (breakaway - friction).abs() / friction < 0.05,
        "breakaway at {breakaway:.3} N·m, friction {friction} N·m"
    );
}

#[test]
fn viscous_friction_sets_the_terminal_speed() {
    let params = WheelParams {
        centring_nm_per_rad: 0.0,
        centring_per_speed: 0.0,
        ..WheelParams::default()
    };
    let (coulomb, viscous) = (params.coulomb_friction_nm, params.viscous_friction_nms);
    let mut w = world(params);
    let applied = 0.7;
    for _ in 0..5000 {
        w.step(applied);
    }
    let omega = w.wheel.angular_velocity(&w.world);
    let expected = (applied - coulomb) / viscous;
    assert!(
        (omega - expected).abs() / expected < 0.05,
        "terminal {omega:.3} rad/s, expected {expected:.3}"
    );
}

#[test]
fn the_centring_spring_scales_with_speed_and_returns_the_wheel() {
    for speed in [0.0, 10.0] {
        let params = WheelParams {
            coulomb_friction_nm: 0.0,
            road_speed_mps: speed,
            ..WheelParams::default()
        };
        let stiffness = params.centring_nm_per_rad + params.centring_per_speed * speed;
        let mut w = world(params);
        for _ in 0..10_000 {
            w.step(1.0);
        }
        let expected = 1.0 / stiffness;
        let angle = w.wheel.angle_rad();
        assert!(
            (angle - expected).abs() / expected < 0.02,
            "at {speed} m/s: {angle:.4} rad, expected {expected:.4}"
        );
        assert!((w.wheel.road_wheel_angle_rad() - angle / 15.0).abs() < 1e-12);
        // Let go: the spring brings it back to the centre.
        for _ in 0..15_000 {
            w.step(0.0);
        }
        assert!(
            w.wheel.angle_rad().abs() < 0.01,
            "at {speed} m/s it stays at {:.4} rad",
            w.wheel.angle_rad()
        );
    }
}

#[test]
fn the_lock_holds_against_a_large_torque() {
    let params = WheelParams::default();
    let lock = params.lock_turns * std::f64::consts::TAU;
    let mut w = world(params);
    for _ in 0..6000 {
        w.step(8.0);
    }
    let angle = w.wheel.angle_rad();
    assert!(
        angle > lock - 0.05 && angle < lock + 0.05,
        "at {angle:.3} rad, lock at {lock:.3}"
    );
    for _ in 0..6000 {
        w.step(-8.0);
    }
    let angle = w.wheel.angle_rad();
    assert!(
        angle < -lock + 0.05 && angle > -lock - 0.05,
        "at {angle:.3} rad, lock at -{lock:.3}"
    );
}
