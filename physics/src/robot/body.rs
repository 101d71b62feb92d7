//! The robot in a Rapier world: the URDF loaded as one multibody with a fixed pelvis, joint
//! motors whose force is capped at the joint's effort limit, and the map from URDF joint
//! and link names to Rapier's handles.

use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot};
use std::collections::HashMap;

/// One actuated joint in the world.
#[derive(Clone, Debug)]
pub struct ActuatedJoint {
    /// The URDF name.
    pub name: String,
    /// Rapier's handle of the multibody joint.
    pub handle: MultibodyJointHandle,
    /// Effort limit, N·m (the motor's force cap).
    pub effort_nm: f64,
    /// Velocity limit, rad/s (the rate any target may move at).
    pub velocity_rad_s: f64,
    /// Position limits, rad.
    pub limits: (f64, f64),
}

/// Handles of the robot in a world.
#[derive(Clone, Debug)]
pub struct RobotBody {
    /// The fixed root of each multibody (the pelvis and its two copies for the legs).
    roots: Vec<RigidBodyHandle>,
    joints: Vec<ActuatedJoint>,
    joint_index: HashMap<String, usize>,
    links: HashMap<String, RigidBodyHandle>,
}

/// Collision group of the robot's colliders (they do not touch the wheel's rim: hands hold it
/// through joints).
pub const ROBOT_GROUP: Group = Group::GROUP_1;

impl RobotBody {
    /// Loads `robot` into `world` with its pelvis fixed at `pelvis`.
    ///
    /// With the pelvis fixed, the legs and the upper body interact only through the fixed base,
    /// so each leg is its own multibody (rooted at its own fixed copy of the pelvis, without
    /// colliders) and the torso with both arms another: the same dynamics as one 28-DoF tree,
    /// at a fraction of the cost (Rapier's multibody step grows faster than linearly with the
    /// degrees of freedom: 336 µs per step for the whole tree against 93 µs for the upper body
    /// alone, measured in release).
    pub fn insert(world: &mut PhysicsWorld, robot: &urdf_rs::Robot, pelvis: Pose) -> RobotBody {
        let is_leg = |name: &str| name.starts_with("leg_") || name.ends_with("_sole_link");
        let upper = sub_robot(robot, |link| !is_leg(link), false);
        let left = sub_robot(
            robot,
            |link| link == "base_link" || link.starts_with("leg_left_") || link == "left_sole_link",
            true,
        );
        let right = sub_robot(
            robot,
            |link| {
                link == "base_link" || link.starts_with("leg_right_") || link == "right_sole_link"
            },
            true,
        );
        let mut joints = Vec::new();
        let mut links = HashMap::new();
        let mut roots = Vec::new();
        for (part, is_leg_part) in [(upper, false), (left, true), (right, true)] {
            let options = UrdfLoaderOptions {
                make_roots_fixed: true,
                shift: pelvis,
                // The robot's parts never touch each other (as one multibody with self-contacts
                // disabled would not) nor the rim: only the cockpit's other parts, the pedals.
                collider_blueprint: ColliderBuilder::default().density(0.0).collision_groups(
                    InteractionGroups::new(
                        ROBOT_GROUP,
                        Group::ALL.difference(WHEEL_GROUP).difference(ROBOT_GROUP),
                        InteractionTestMode::And,
                    ),
                ),
                ..UrdfLoaderOptions::default()
            };
            let urdf = UrdfRobot::from_robot(&part, options, std::path::Path::new("."));
            let link_names: Vec<String> = urdf
                .links
                .iter()
                .map(|l| part.links[l.urdf_link_index].name.clone())
                .collect();
            let joint_indices: Vec<usize> =
                urdf.joints.iter().map(|j| j.urdf_joint_index).collect();
            let handles = urdf.insert_using_multibody_joints(
                &mut world.bodies,
                &mut world.colliders,
                &mut world.multibody_joints,
                UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
            );
            for (name, link) in link_names.iter().zip(&handles.links) {
                if name == "base_link" {
                    roots.push(link.body);
                }
            }
            for (name, link) in link_names.into_iter().zip(&handles.links) {
                // The legs' pelvis copies are only anchors; the upper body's is the pelvis.
                if !(is_leg_part && name == "base_link") {
                    links.insert(name, link.body);
                }
            }
            for (urdf_idx, joint) in joint_indices.into_iter().zip(&handles.joints) {
                let source = &part.joints[urdf_idx];
                let Some(handle) = joint.joint else {
                    continue;
                };
                if !matches!(source.joint_type, urdf_rs::JointType::Revolute) {
                    continue;
                }
                joints.push(ActuatedJoint {
                    name: source.name.clone(),
                    handle,
                    effort_nm: source.limit.effort,
                    velocity_rad_s: source.limit.velocity,
                    limits: (source.limit.lower, source.limit.upper),
                });
            }
        }
        let joint_index = joints
            .iter()
            .enumerate()
            .map(|(i, j)| (j.name.clone(), i))
            .collect();
        let body = RobotBody {
            roots,
            joints,
            joint_index,
            links,
        };
        body.configure_motors(world, DEFAULT_STIFFNESS, DEFAULT_DAMPING);
        body
    }

    /// Lets the pelvis move with the car: every root becomes kinematic, to be placed each step
    /// with [`RobotBody::move_pelvis`].
    pub fn make_pelvis_kinematic(&self, world: &mut PhysicsWorld) {
        for &root in &self.roots {
            world.bodies[root].set_body_type(RigidBodyType::KinematicPositionBased, true);
        }
    }

    /// Where the pelvis goes at the end of this step (every multibody root with it).
    pub fn move_pelvis(&self, world: &mut PhysicsWorld, pose: Pose) {
        for &root in &self.roots {
            world.bodies[root].set_next_kinematic_position(pose);
        }
    }

    /// The actuated joints.
    pub fn joints(&self) -> &[ActuatedJoint] {
        &self.joints
    }

    /// The body of a link (links Rapier merged into their parent are absent).
    pub fn link(&self, name: &str) -> Option<RigidBodyHandle> {
        self.links.get(name).copied()
    }

    /// An actuated joint by name.
    pub fn joint(&self, name: &str) -> Option<&ActuatedJoint> {
        self.joint_index.get(name).map(|&i| &self.joints[i])
    }

    /// Position motors on every joint: acceleration-based gains (1/s² and 1/s), each capped at
    /// the joint's effort limit.
    pub fn configure_motors(&self, world: &mut PhysicsWorld, stiffness: f64, damping: f64) {
        for joint in &self.joints {
            if let Some((multibody, link_id)) = world.multibody_joints.get_mut(joint.handle) {
                if let Some(link) = multibody.link_mut(link_id) {
                    link.joint
                        .data
                        .set_motor_model(JointAxis::AngX, MotorModel::AccelerationBased);
                    link.joint.data.set_motor_position(
                        JointAxis::AngX,
                        0.0,
                        stiffness as Real,
                        damping as Real,
                    );
                    link.joint
                        .data
                        .set_motor_max_force(JointAxis::AngX, joint.effort_nm as Real);
                }
            }
        }
    }

    /// Sets every named joint's motor target, rad.
    pub fn set_targets(
        &self,
        world: &mut PhysicsWorld,
        targets: &HashMap<String, f64>,
        stiffness: f64,
        damping: f64,
    ) {
        for (name, &q) in targets {
            let Some(joint) = self.joint(name) else {
                continue;
            };
            if let Some((multibody, link_id)) = world.multibody_joints.get_mut(joint.handle) {
                if let Some(link) = multibody.link_mut(link_id) {
                    link.joint.data.set_motor_position(
                        JointAxis::AngX,
                        q as Real,
                        stiffness as Real,
                        damping as Real,
                    );
                }
            }
        }
    }

    /// The current angle of a joint, rad.
    pub fn angle(&self, world: &PhysicsWorld, name: &str) -> Option<f64> {
        let joint = self.joint(name)?;
        let (multibody, link_id) = world.multibody_joints.get(joint.handle)?;
        Some(multibody.link(link_id)?.joint.coords()[3] as f64)
    }

    /// Puts the robot at a configuration at once (before simulating): joint coordinates set,
    /// bodies placed, velocities zero.
    pub fn set_configuration(&self, world: &mut PhysicsWorld, q: &HashMap<String, f64>) {
        for joint in &self.joints {
            let Some(&value) = q.get(&joint.name) else {
                continue;
            };
            let Some((multibody, link_id)) = world.multibody_joints.get_mut(joint.handle) else {
                continue;
            };
            let Some(link) = multibody.link(link_id) else {
                continue;
            };
            let mut disp: Vec<Real> = vec![0.0; multibody.ndofs()];
            disp[link.assembly_id()] = (value - link.joint.coords()[3] as f64) as Real;
            multibody.apply_displacements(&disp);
        }
        for joint in &self.joints {
            if let Some((multibody, _)) = world.multibody_joints.get_mut(joint.handle) {
                multibody.forward_kinematics(&world.bodies, true);
                multibody.update_rigid_bodies(&mut world.bodies, true);
            }
        }
    }
}

/// The part of a robot made of the links `keep` accepts and the joints between them; with
/// `bare_root`, the root link keeps its mass but loses its collision shapes.
fn sub_robot(
    robot: &urdf_rs::Robot,
    keep: impl Fn(&str) -> bool,
    bare_root: bool,
) -> urdf_rs::Robot {
    let mut part = robot.clone();
    part.links.retain(|l| keep(&l.name));
    part.joints
        .retain(|j| keep(&j.child.link) && keep(&j.parent.link));
    if bare_root {
        if let Some(root) = part.links.iter_mut().find(|l| l.name == "base_link") {
            root.collision.clear();
        }
    }
    part
}

/// Default position gain of the joint motors, 1/s² (acceleration-based: about 22 Hz).
pub const DEFAULT_STIFFNESS: f64 = 20_000.0;
/// Default velocity gain of the joint motors, 1/s.
pub const DEFAULT_DAMPING: f64 = 300.0;

/// Collision group of the wheel's rim.
pub const WHEEL_GROUP: Group = Group::GROUP_2;
