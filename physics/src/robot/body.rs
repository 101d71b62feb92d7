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
    joints: Vec<ActuatedJoint>,
    joint_index: HashMap<String, usize>,
    links: HashMap<String, RigidBodyHandle>,
}

/// Collision group of the robot's colliders (they do not touch the wheel's rim: hands hold it
/// through joints).
pub const ROBOT_GROUP: Group = Group::GROUP_1;

impl RobotBody {
    /// Loads `robot` into `world` with its pelvis fixed at `pelvis`.
    pub fn insert(world: &mut PhysicsWorld, robot: &urdf_rs::Robot, pelvis: Pose) -> RobotBody {
        let options = UrdfLoaderOptions {
            make_roots_fixed: true,
            shift: pelvis,
            collider_blueprint: ColliderBuilder::default()
                .density(0.0)
                .collision_groups(InteractionGroups::new(ROBOT_GROUP, Group::ALL.difference(WHEEL_GROUP), InteractionTestMode::And)),
            ..UrdfLoaderOptions::default()
        };
        let urdf = UrdfRobot::from_robot(robot, options, std::path::Path::new("."));
        let link_names: Vec<String> = urdf.links.iter().map(|l| robot.links[l.urdf_link_index].name.clone()).collect();
        let joint_names: Vec<usize> = urdf.joints.iter().map(|j| j.urdf_joint_index).collect();
        let handles = urdf.insert_using_multibody_joints(
            &mut world.bodies,
            &mut world.colliders,
            &mut world.multibody_joints,
            UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
        );
        let links = link_names.into_iter().zip(handles.links.iter().map(|l| l.body)).collect();
        let mut joints = Vec::new();
        for (urdf_idx, joint) in joint_names.into_iter().zip(&handles.joints) {
            let source = &robot.joints[urdf_idx];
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
        let joint_index = joints.iter().enumerate().map(|(i, j)| (j.name.clone(), i)).collect();
        let body = RobotBody { joints, joint_index, links };
        body.configure_motors(world, DEFAULT_STIFFNESS, DEFAULT_DAMPING);
        body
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
                    link.joint.data.set_motor_model(JointAxis::AngX, MotorModel::AccelerationBased);
                    link.joint.data.set_motor_position(JointAxis::AngX, 0.0, stiffness as Real, damping as Real);
                    link.joint.data.set_motor_max_force(JointAxis::AngX, joint.effort_nm as Real);
                }
            }
        }
    }

    /// Sets every named joint's motor target, rad.
    pub fn set_targets(&self, world: &mut PhysicsWorld, targets: &HashMap<String, f64>, stiffness: f64, damping: f64) {
        for (name, &q) in targets {
            let Some(joint) = self.joint(name) else {
                continue;
            };
            if let Some((multibody, link_id)) = world.multibody_joints.get_mut(joint.handle) {
                if let Some(link) = multibody.link_mut(link_id) {
                    link.joint.data.set_motor_position(JointAxis::AngX, q as Real, stiffness as Real, damping as Real);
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
        let Some(first) = self.joints.first() else {
            return;
        };
        let Some((multibody, _)) = world.multibody_joints.get_mut(first.handle) else {
            return;
        };
        let mut disp = vec![0.0 as Real; multibody.ndofs()];
        for joint in &self.joints {
            let Some(&value) = q.get(&joint.name) else {
                continue;
            };
            // All joints are in one multibody; re-borrow per joint to read its link.
            let Some((mb, link_id)) = world.multibody_joints.get(joint.handle) else {
                continue;
            };
            let Some(link) = mb.link(link_id) else {
                continue;
            };
            let current = link.joint.coords()[3] as f64;
            disp[link.assembly_id()] = (value - current) as Real;
        }
        if let Some((multibody, _)) = world.multibody_joints.get_mut(first.handle) {
            multibody.apply_displacements(&disp);
            multibody.forward_kinematics(&world.bodies, true);
            multibody.update_rigid_bodies(&mut world.bodies, true);
        }
    }
}

/// Default position gain of the joint motors, 1/s² (acceleration-based: about 22 Hz).
pub const DEFAULT_STIFFNESS: f64 = 20_000.0;
/// Default velocity gain of the joint motors, 1/s.
pub const DEFAULT_DAMPING: f64 = 300.0;

/// Collision group of the wheel's rim.
pub const WHEEL_GROUP: Group = Group::GROUP_2;
