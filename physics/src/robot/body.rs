//! The robot in a Rapier world: the URDF, its fixed links folded into their parents
//! (`merge.rs`), loaded as one fixed body for the pelvis and one multibody per limb hanging
//! from it; joint motors whose force is capped at the joint's effort limit, limits kept in
//! the solver only near their stops ([`RobotBody::watch_limits`]), and the map from URDF joint
//! and link names to Rapier's bodies and frames ([`RobotBody::link_frame`]).

use super::merge::merge_fixed_links;
use super::Kinematics;
use super::RobotError;
use rapier3d::na::{Isometry3, Unit, UnitQuaternion, Vector3};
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

/// Where a link of the URDF is in the world: the body it moves with, and its pose in that
/// body's frame (the identity for a link that is a body of its own; a link fixed to its parent
/// is part of the parent's body, see `merge.rs`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkFrame {
    /// The body the link moves with.
    pub body: RigidBodyHandle,
    /// The link's frame in the body's frame.
    pub in_body: Pose,
}

impl LinkFrame {
    /// The link's pose in the world now.
    pub fn pose(&self, bodies: &RigidBodySet) -> Pose {
        *bodies[self.body].position() * self.in_body
    }
}

/// Handles of the robot in a world.
#[derive(Clone, Debug)]
pub struct RobotBody {
    joints: Vec<ActuatedJoint>,
    joint_index: HashMap<String, usize>,
    /// The links that are bodies of their own.
    links: HashMap<String, RigidBodyHandle>,
    /// The links folded into the body of the link they are fixed to.
    merged: Vec<(String, LinkFrame)>,
    /// Every link in the URDF's order, each with its URDF parent (`None` for the root).
    tree: Vec<(String, Option<String>)>,
}

/// Collision group of the robot's colliders (they do not touch the wheel's rim: hands hold it
/// through joints).
pub const ROBOT_GROUP: Group = Group::GROUP_1;

/// The torso joints of REEM-C, which [`RobotBody::insert_with_locked`] can lock.
pub const TORSO_JOINTS: [&str; 2] = ["torso_1_joint", "torso_2_joint"];

impl RobotBody {
    /// Loads `robot` into `world` with its pelvis fixed at `pelvis`, every revolute joint
    /// driven by its motor.
    ///
    /// With the pelvis fixed, the limbs hanging from it interact only through the fixed base,
    /// so each leg is its own multibody (rooted at its own fixed copy of the pelvis, without
    /// colliders) and the torso with both arms another: the same dynamics as one 28-DoF tree,
    /// at a fraction of the cost (Rapier's multibody step grows faster than linearly with the
    /// degrees of freedom: 336 µs per step for the whole tree against 93 µs for the upper body
    /// alone, measured in release).
    pub fn insert(
        world: &mut PhysicsWorld,
        robot: &urdf_rs::Robot,
        pelvis: Pose,
    ) -> Result<RobotBody, RobotError> {
        RobotBody::insert_with_locked(world, robot, pelvis, &HashMap::new())
    }

    /// Like [`RobotBody::insert`], with the named joints locked rigid at the given angles
    /// (rad) instead of driven: a seated driver with its torso held upright, say.
    ///
    /// Every link fixed to its parent is folded into the parent's body (a palm into the last
    /// wrist link; see [`RobotBody::link_frame`]). Everything rigidly attached to the fixed
    /// pelvis becomes one fixed body, and every limb hanging from it its own multibody: with the torso locked, each arm is a 7-DoF multibody
    /// instead of both sharing a 16-DoF one with the torso. Rapier assembles a multibody's mass
    /// matrix from every link's full Jacobian (links × DoF² work, 65 % of a step measured under
    /// callgrind), so the split arms cost a fraction of the whole upper body; with the torso
    /// locked the split is exact, not an approximation. Fails naming a locked joint the robot
    /// does not have or that is not revolute.
    pub fn insert_with_locked(
        world: &mut PhysicsWorld,
        robot: &urdf_rs::Robot,
        pelvis: Pose,
        locked: &HashMap<String, f64>,
    ) -> Result<RobotBody, RobotError> {
        let mut rigid = robot.clone();
        for (name, &angle) in locked {
            let joint = rigid
                .joints
                .iter_mut()
                .find(|j| &j.name == name)
                .ok_or_else(|| RobotError::NoJointToLock {
                    joint: name.clone(),
                })?;
            if !matches!(joint.joint_type, urdf_rs::JointType::Revolute) {
                return Err(RobotError::LockNotRevolute {
                    joint: name.clone(),
                });
            }
            lock_joint(joint, angle);
        }
        let kinematics = Kinematics::from_robot(&rigid)?;
        let root = kinematics.root().to_string();
        let merged_links = merge_fixed_links(&mut rigid);
        // With every fixed joint folded away, the part rigidly attached to the root is the
        // root alone, and each joint from it starts a limb.
        let fixed = [root.clone()];
        let limbs: Vec<(String, String)> = rigid
            .joints
            .iter()
            .filter(|j| fixed.contains(&j.parent.link) && !fixed.contains(&j.child.link))
            .map(|j| (j.parent.link.clone(), j.child.link.clone()))
            .collect();
        let poses = kinematics.poses(&HashMap::new());
        let pose_of = |link: &str| -> Pose {
            let p = kinematics
                .link(link)
                .map_or(Isometry3::identity(), |i| poses[i]);
            let t = p.translation.vector;
            let q = p.rotation;
            Pose::from_parts(
                Vector::new(t.x as Real, t.y as Real, t.z as Real),
                Rotation::from_xyzw(q.i as Real, q.j as Real, q.k as Real, q.w as Real),
            )
        };
        let mut parts = vec![(
            sub_robot(&rigid, |link| fixed.iter().any(|f| f == link), None),
            root.clone(),
        )];
        for (parent, child) in &limbs {
            let members = subtree(&rigid, child);
            let part = sub_robot(
                &rigid,
                |link| link == parent || members.iter().any(|m| m == link),
                Some(parent),
            );
            parts.push((part, parent.clone()));
        }
        let mut joints = Vec::new();
        let mut links = HashMap::new();
        for (index, (part, part_root)) in parts.into_iter().enumerate() {
            let offset = pose_of(&part_root);
            let options = UrdfLoaderOptions {
                make_roots_fixed: true,
                shift: pelvis * offset,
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
            for (name, link) in link_names.into_iter().zip(&handles.links) {
                // A limb's root is only an anchor; the fixed part's root is the real link.
                if index > 0 && name == part_root {
                    continue;
                }
                links.insert(name, link.body);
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
        // Joints in URDF order, whatever order the parts came in.
        let order: HashMap<&str, usize> = robot
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| (j.name.as_str(), i))
            .collect();
        joints.sort_by_key(|j| order.get(j.name.as_str()).copied().unwrap_or(usize::MAX));
        let joint_index = joints
            .iter()
            .enumerate()
            .map(|(i, j)| (j.name.clone(), i))
            .collect();
        let merged = merged_links
            .into_iter()
            .filter_map(|m| {
                let body = *links.get(&m.into)?;
                let t = m.in_parent.translation.vector;
                let q = m.in_parent.rotation;
                let in_body = Pose::from_parts(
                    Vector::new(t.x as Real, t.y as Real, t.z as Real),
                    Rotation::from_xyzw(q.i as Real, q.j as Real, q.k as Real, q.w as Real),
                );
                Some((m.name, LinkFrame { body, in_body }))
            })
            .collect();
        let tree = robot
            .links
            .iter()
            .map(|link| {
                let parent = robot
                    .joints
                    .iter()
                    .find(|j| j.child.link == link.name)
                    .map(|j| j.parent.link.clone());
                (link.name.clone(), parent)
            })
            .collect();
        let body = RobotBody {
            joints,
            joint_index,
            links,
            merged,
            tree,
        };
        body.configure_motors(world, DEFAULT_STIFFNESS, DEFAULT_DAMPING);
        Ok(body)
    }

    /// The actuated joints.
    pub fn joints(&self) -> &[ActuatedJoint] {
        &self.joints
    }

    /// The body a link moves with: its own, or for a link fixed to its parent the body it was
    /// folded into. `None` for a link the robot does not have.
    pub fn link(&self, name: &str) -> Option<RigidBodyHandle> {
        self.link_frame(name).map(|frame| frame.body)
    }

    /// Where a link is: its body and its pose in that body. `None` for a link the robot does
    /// not have.
    pub fn link_frame(&self, name: &str) -> Option<LinkFrame> {
        if let Some(&body) = self.links.get(name) {
            return Some(LinkFrame {
                body,
                in_body: Pose::IDENTITY,
            });
        }
        self.merged
            .iter()
            .find(|(merged, _)| merged == name)
            .map(|(_, frame)| *frame)
    }

    /// The links folded into another's body, each with where it is in that body (in the
    /// order they were folded, the same for the same URDF).
    pub fn merged_links(&self) -> impl Iterator<Item = (&str, LinkFrame)> {
        self.merged
            .iter()
            .map(|(name, frame)| (name.as_str(), *frame))
    }

    /// Every link of the URDF in its order, each with its URDF parent link (`None` for the
    /// root), whether it is a body of its own or folded into one: a viewer's tree.
    pub fn link_tree(&self) -> impl Iterator<Item = (&str, Option<&str>)> {
        self.tree
            .iter()
            .map(|(name, parent)| (name.as_str(), parent.as_deref()))
    }

    /// The link a body belongs to (the link that is the body, not one folded into it), if it
    /// is one of the robot's.
    pub fn link_name(&self, body: RigidBodyHandle) -> Option<&str> {
        self.links
            .iter()
            .find(|(_, &handle)| handle == body)
            .map(|(name, _)| name.as_str())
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

    /// Puts each joint's limit in Rapier's solver only while the joint is near one of its
    /// stops: within [`LIMIT_WATCH_RAD`], or within [`LIMIT_WATCH_STEPS`] steps of `dt` at its
    /// current rate. Call before every step.
    ///
    /// Why: Rapier builds a limit constraint for every limited joint at every step, with an
    /// LU solve against the multibody's mass matrix, yet the constraint only pushes once the
    /// joint is past its stop (its impulse bounds are zero until then). Far from both stops
    /// it carries exactly nothing, so leaving it out changes no impulse, only the work: 26 of
    /// the 52 constraints the robot's joints made at every step (the motors are the rest).
    pub fn watch_limits(&self, world: &mut PhysicsWorld, dt: f64) {
        for joint in &self.joints {
            let Some((multibody, link_id)) = world.multibody_joints.get_mut(joint.handle) else {
                continue;
            };
            let Some(link) = multibody.link(link_id) else {
                continue;
            };
            let q = link.joint.coords()[3] as f64;
            let rate = multibody.joint_velocity(link)[0] as f64;
            let reach = LIMIT_WATCH_RAD + LIMIT_WATCH_STEPS * rate.abs() * dt;
            // A NaN angle or rate keeps the limit on (the world's stability check reports it).
            let far = q - joint.limits.0 > reach && joint.limits.1 - q > reach;
            if let Some(link) = multibody.link_mut(link_id) {
                link.joint.data.limit_axes.set(JointAxesMask::ANG_X, !far);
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

/// The part of a robot made of the links `keep` accepts and the joints between them; the
/// `bare_root` link, if any, keeps its mass but loses its collision shapes (it is a copy).
fn sub_robot(
    robot: &urdf_rs::Robot,
    keep: impl Fn(&str) -> bool,
    bare_root: Option<&str>,
) -> urdf_rs::Robot {
    let mut part = robot.clone();
    part.links.retain(|l| keep(&l.name));
    part.joints
        .retain(|j| keep(&j.child.link) && keep(&j.parent.link));
    if let Some(bare) = bare_root {
        if let Some(root) = part.links.iter_mut().find(|l| l.name == bare) {
            root.collision.clear();
        }
    }
    part
}

/// Every link at or below `link`.
fn subtree(robot: &urdf_rs::Robot, link: &str) -> Vec<String> {
    let mut members = vec![link.to_string()];
    let mut i = 0;
    while i < members.len() {
        for joint in &robot.joints {
            if joint.parent.link == members[i] {
                members.push(joint.child.link.clone());
            }
        }
        i += 1;
    }
    members
}

/// Turns a revolute joint into a fixed one at `angle`: its origin takes the rotation.
fn lock_joint(joint: &mut urdf_rs::Joint, angle: f64) {
    let [x, y, z] = joint.origin.rpy.0;
    let axis = Vector3::new(
        joint.axis.xyz.0[0],
        joint.axis.xyz.0[1],
        joint.axis.xyz.0[2],
    );
    let rotation = UnitQuaternion::from_euler_angles(x, y, z)
        * UnitQuaternion::from_axis_angle(&Unit::new_normalize(axis), angle);
    let (roll, pitch, yaw) = rotation.euler_angles();
    joint.origin.rpy = urdf_rs::Vec3([roll, pitch, yaw]);
    joint.joint_type = urdf_rs::JointType::Fixed;
}

/// How near a stop a joint's limit is kept in the solver whatever its rate, rad (see
/// [`RobotBody::watch_limits`]): the most a joint moves in a 2 ms step at 25 rad/s, nearly
/// five times the fastest REEM-C joint's velocity limit (5.4 rad/s, the URDF's).
pub const LIMIT_WATCH_RAD: f64 = 0.05;
/// How many steps at its current rate a joint's limit is kept in the solver ahead of a stop
/// (see [`RobotBody::watch_limits`]): a step's substeps and a rate that grows within it.
pub const LIMIT_WATCH_STEPS: f64 = 4.0;

/// Default position gain of the joint motors, 1/s² (acceleration-based: about 22 Hz).
pub const DEFAULT_STIFFNESS: f64 = 20_000.0;
/// Default velocity gain of the joint motors, 1/s.
pub const DEFAULT_DAMPING: f64 = 300.0;

/// Collision group of the wheel's rim.
pub const WHEEL_GROUP: Group = Group::GROUP_2;
