//! The robot in a Rapier world: setting a configuration places the bodies where our forward
//! kinematics says (so joint angles mean the same in both), and the motors hold a seated
//! posture against gravity within their effort limits.

use chauffeur_physics::robot::{load_kinematics, RobotBody};
use rapier3d::prelude::*;
use std::collections::HashMap;
use std::path::Path;

fn load() -> (urdf_rs::Robot, chauffeur_physics::robot::Kinematics) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/robot/reemc.urdf");
    load_kinematics(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn pose() -> HashMap<String, f64> {
    let mut q = HashMap::new();
    for (side, values) in [
        ("right", [0.344, 0.578, -0.366, 1.699, 0.077, -0.238, 0.023]),
        ("left", [0.344, 0.578, -0.366, 1.699, 0.077, -0.238, 0.023]),
    ] {
        for (i, v) in values.iter().enumerate() {
            q.insert(format!("arm_{side}_{}_joint", i + 1), *v);
        }
    }
    q.insert("torso_2_joint".into(), 0.1);
    for side in ["right", "left"] {
        q.insert(format!("leg_{side}_3_joint"), -1.1);
        q.insert(format!("leg_{side}_4_joint"), 1.2);
    }
    q
}

#[test]
fn a_configuration_puts_the_bodies_where_forward_kinematics_does() {
    let (robot, kinematics) = load();
    let mut world = PhysicsWorld::new();
    let body = RobotBody::insert(&mut world, &robot, Pose::IDENTITY);
    assert_eq!(body.joints().len(), 28);
    let q = pose();
    body.set_configuration(&mut world, &q);
    let expected = kinematics.poses(&q);
    for link in [
        "hand_right_palm_link",
        "hand_left_palm_link",
        "arm_left_4_link",
        "leg_right_6_link",
    ] {
        let handle = body.link(link).unwrap_or_else(|| panic!("{link}"));
        let t = world.bodies[handle].translation();
        let e = expected[kinematics.link(link).expect("link")]
            .translation
            .vector;
        let error =
            ((t.x as f64 - e.x).powi(2) + (t.y as f64 - e.y).powi(2) + (t.z as f64 - e.z).powi(2))
                .sqrt();
        assert!(error < 1e-4, "{link}: rapier {t:?}, ours {e:?}");
    }
    for (name, value) in &q {
        let angle = body.angle(&world, name).expect("joint");
        assert!((angle - value).abs() < 1e-5, "{name}: {angle} vs {value}");
    }
}

#[test]
fn the_motors_hold_the_seated_posture_against_gravity() {
    let (robot, _) = load();
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    world.integration_parameters.dt = 0.001;
    let body = RobotBody::insert(&mut world, &robot, Pose::IDENTITY);
    let q = pose();
    body.set_configuration(&mut world, &q);
    body.set_targets(&mut world, &q, 20000.0, 300.0);
    for _ in 0..1000 {
        world.step();
    }
    let mut worst = (String::new(), 0.0f64);
    for (name, value) in &q {
        let error = (body.angle(&world, name).expect("joint") - value).abs();
        if error > worst.1 {
            worst = (name.clone(), error);
        }
    }
    assert!(
        worst.1 < 0.02,
        "after 1 s, {} is {:.4} rad off",
        worst.0,
        worst.1
    );
}
