//! The robot in a Rapier world: setting a configuration places the bodies where our forward
//! kinematics says (so joint angles mean the same in both), and the motors hold a seated
//! posture against gravity within their effort limits.

use chauffeur_physics::robot::RobotBody;
use chauffeur_physics::testing::reemc;
use rapier3d::prelude::*;
use std::collections::HashMap;

fn load() -> (urdf_rs::Robot, chauffeur_physics::robot::Kinematics) {
    reemc()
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

/// Each link's body is within 0.1 mm of where our forward kinematics puts it at `q`.
fn assert_links_where_kinematics_puts_them(
    world: &PhysicsWorld,
    body: &RobotBody,
    kinematics: &chauffeur_physics::robot::Kinematics,
    q: &HashMap<String, f64>,
    links: &[&str],
) {
    let expected = kinematics.poses(q);
    for &link in links {
        let frame = body.link_frame(link).unwrap_or_else(|| panic!("{link}"));
        let t = frame.pose(&world.bodies).translation;
        let e = expected[kinematics.link(link).expect("link")]
            .translation
            .vector;
        let error =
            ((t.x as f64 - e.x).powi(2) + (t.y as f64 - e.y).powi(2) + (t.z as f64 - e.z).powi(2))
                .sqrt();
        assert!(error < 1e-4, "{link}: rapier {t:?}, ours {e:?} ({error} m)");
    }
}

#[test]
fn a_configuration_puts_the_bodies_where_forward_kinematics_does() {
    let (robot, kinematics) = load();
    let mut world = PhysicsWorld::new();
    let body = RobotBody::insert(&mut world, &robot, Pose::IDENTITY).expect("robot");
    assert_eq!(body.joints().len(), 28);
    let q = pose();
    body.set_configuration(&mut world, &q);
    assert_links_where_kinematics_puts_them(
        &world,
        &body,
        &kinematics,
        &q,
        &[
            "hand_right_palm_link",
            "hand_left_palm_link",
            // Links folded into their parents' bodies, found at their own frames.
            "hand_right_grasping_frame",
            "wrist_left_ft_link",
            "right_sole_link",
            "arm_left_4_link",
            "leg_right_6_link",
        ],
    );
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
    let body = RobotBody::insert(&mut world, &robot, Pose::IDENTITY).expect("robot");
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

#[test]
fn a_locked_torso_is_rigid_at_its_angles_and_the_arms_hang_from_it() {
    let (robot, kinematics) = load();
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    world.integration_parameters.dt = 0.001;
    let locked: HashMap<String, f64> = [("torso_1_joint", -0.2), ("torso_2_joint", 0.1)]
        .into_iter()
        .map(|(n, v)| (n.to_string(), v))
        .collect();
    let body =
        RobotBody::insert_with_locked(&mut world, &robot, Pose::IDENTITY, &locked).expect("robot");
    assert_eq!(body.joints().len(), 26);
    assert!(body.joint("torso_1_joint").is_none());
    let mut q = pose();
    q.extend(locked.clone());
    body.set_configuration(&mut world, &q);
    // Everything sits where our kinematics puts it with the torso at the locked angles: the
    // torso's own links (now one fixed body) and the arms split off it.
    assert_links_where_kinematics_puts_them(
        &world,
        &body,
        &kinematics,
        &q,
        &[
            "torso_2_link",
            "arm_left_1_link",
            "arm_right_4_link",
            "hand_right_palm_link",
            "leg_left_6_link",
        ],
    );
    // The locked torso is folded into the pelvis's fixed body (it cannot move under the
    // arms' weight); the arms' motors hold as before.
    let torso = body.link("torso_2_link").expect("torso");
    assert_eq!(Some(torso), body.link("base_link"));
    assert!(world.bodies[torso].is_fixed());
    body.set_targets(&mut world, &q, 20000.0, 300.0);
    for _ in 0..1000 {
        world.step();
    }
    for joint in body.joints() {
        let error = (body.angle(&world, &joint.name).expect("joint")
            - q.get(&joint.name).copied().unwrap_or(0.0))
        .abs();
        assert!(error < 0.02, "{} is {error:.4} rad off", joint.name);
    }
}

#[test]
fn locking_a_joint_the_robot_lacks_is_an_error_naming_it() {
    let (robot, _) = load();
    let mut world = PhysicsWorld::new();
    let locked: HashMap<String, f64> = [("torso_9_joint".to_string(), 0.0)].into();
    let error = RobotBody::insert_with_locked(&mut world, &robot, Pose::IDENTITY, &locked)
        .expect_err("no such joint");
    assert_eq!(
        error,
        chauffeur_physics::robot::RobotError::NoJointToLock {
            joint: "torso_9_joint".to_string()
        }
    );
    assert_eq!(
        error.to_string(),
        "cannot lock `torso_9_joint`: the robot has no such joint"
    );
}

/// Both worlds the same: the seated posture, with each elbow sent 0.4 rad past its upper stop
/// and each shoulder's first joint 0.4 rad past its lower one.
fn world_with_joints_pushed_past_their_stops() -> (PhysicsWorld, RobotBody, HashMap<String, f64>) {
    let (robot, _) = load();
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    world.integration_parameters.dt = 0.002;
    let body = RobotBody::insert(&mut world, &robot, Pose::IDENTITY).expect("robot");
    let q = pose();
    body.set_configuration(&mut world, &q);
    let mut targets = q.clone();
    for side in ["left", "right"] {
        let elbow = body.joint(&format!("arm_{side}_4_joint")).expect("elbow");
        targets.insert(elbow.name.clone(), elbow.limits.1 + 0.4);
        let shoulder = body
            .joint(&format!("arm_{side}_1_joint"))
            .expect("shoulder");
        targets.insert(shoulder.name.clone(), shoulder.limits.0 - 0.4);
    }
    body.set_targets(&mut world, &targets, 20000.0, 300.0);
    (world, body, targets)
}

fn limit_on(world: &PhysicsWorld, body: &RobotBody, joint: &str) -> bool {
    let handle = body.joint(joint).expect("joint").handle;
    let (multibody, link) = world.multibody_joints.get(handle).expect("multibody");
    let link = multibody.link(link).expect("link");
    link.joint.data.limit_axes.contains(JointAxesMask::ANG_X)
}

#[test]
fn watching_the_limits_keeps_every_stop_and_changes_no_bit_of_the_motion() {
    let (mut watched, body, _) = world_with_joints_pushed_past_their_stops();
    let (mut always, _, _) = world_with_joints_pushed_past_their_stops();
    let mut far_limit_left_out = false;
    for _ in 0..500 {
        body.watch_limits(&mut watched, 0.002);
        // The wrist's last joint stays mid-range: its limit is out of the solver.
        far_limit_left_out |= !limit_on(&watched, &body, "arm_left_7_joint");
        watched.step();
        always.step();
    }
    assert!(
        far_limit_left_out,
        "a mid-range joint's limit stayed in the solver"
    );
    for side in ["left", "right"] {
        let elbow = body.joint(&format!("arm_{side}_4_joint")).expect("elbow");
        let angle = body.angle(&watched, &elbow.name).expect("angle");
        assert!(
            (angle - elbow.limits.1).abs() < 0.02,
            "{} at {angle:.4} rad, its stop at {:.4}",
            elbow.name,
            elbow.limits.1
        );
        assert!(limit_on(&watched, &body, &elbow.name));
        let shoulder = body
            .joint(&format!("arm_{side}_1_joint"))
            .expect("shoulder");
        let angle = body.angle(&watched, &shoulder.name).expect("angle");
        assert!(
            (angle - shoulder.limits.0).abs() < 0.02,
            "{} at {angle:.4} rad, its stop at {:.4}",
            shoulder.name,
            shoulder.limits.0
        );
    }
    for ((_, a), (_, b)) in watched.bodies.iter().zip(always.bodies.iter()) {
        assert_eq!(a.translation(), b.translation());
        assert_eq!(a.rotation(), b.rotation());
        assert_eq!(a.linvel(), b.linvel());
        assert_eq!(a.angvel(), b.angvel());
    }
}

#[test]
fn folding_fixed_links_into_their_parents_keeps_the_robots_mass_and_centre_of_mass() {
    let (robot, kinematics) = load();
    let mut world = PhysicsWorld::new();
    let body = RobotBody::insert(&mut world, &robot, Pose::IDENTITY).expect("robot");
    let q = pose();
    body.set_configuration(&mut world, &q);
    // One step, without gravity and with the motors holding the configuration, for Rapier to
    // compute the bodies' mass properties.
    body.set_targets(&mut world, &q, 20000.0, 300.0);
    world.gravity = Vector::ZERO;
    world.step();
    // The palm is part of the last wrist link's body now.
    assert_eq!(
        body.link("hand_right_palm_link"),
        body.link("arm_right_7_link")
    );
    let poses = kinematics.poses(&q);
    let (mut mass, mut moment) = (0.0, rapier3d::na::Vector3::zeros());
    for link in &robot.links {
        let m = link.inertial.mass.value;
        let [x, y, z] = link.inertial.origin.xyz.0;
        let at =
            poses[kinematics.link(&link.name).expect("link")] * rapier3d::na::Point3::new(x, y, z);
        mass += m;
        moment += at.coords * m;
    }
    let (mut rapier_mass, mut rapier_moment) = (0.0, rapier3d::na::Vector3::zeros());
    for (handle, rigid) in world.bodies.iter() {
        if body.link_name(handle).is_none() {
            continue; // a limb's anchor: a fixed copy of the link it hangs from
        }
        let m = rigid.mass() as f64;
        let c = rigid.center_of_mass();
        rapier_mass += m;
        rapier_moment += rapier3d::na::Vector3::new(c.x as f64, c.y as f64, c.z as f64) * m;
    }
    assert!(
        (rapier_mass - mass).abs() < 1e-4,
        "{rapier_mass} kg against the URDF's {mass} kg"
    );
    let (ours, urdf) = (rapier_moment / rapier_mass, moment / mass);
    assert!(
        (ours - urdf).norm() < 1e-5,
        "centre of mass {ours:?} against the URDF's {urdf:?}"
    );
}
