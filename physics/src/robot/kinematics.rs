//! Forward kinematics of a URDF tree, in f64, independent of Rapier.
//!
//! The robot's own check (the project URDF against the fact table's derived numbers) and the
//! reference for every tool frame, whatever Rapier does with fixed links (its loader merges
//! empty ones into their parents).

use super::RobotError;
use rapier3d::na::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use std::collections::HashMap;

/// What a joint does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// Rotates about its axis, between limits (rad).
    Revolute {
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// Rigid.
    Fixed,
}

/// One joint of the tree.
#[derive(Clone, Debug)]
pub struct KinematicJoint {
    /// The URDF name.
    pub name: String,
    /// Index of the parent link.
    pub parent: usize,
    /// Index of the child link.
    pub child: usize,
    /// Child frame in the parent frame at zero.
    pub origin: Isometry3<f64>,
    /// Rotation axis in the child frame (revolute joints).
    pub axis: Unit<Vector3<f64>>,
    /// Revolute or fixed.
    pub kind: JointKind,
}

/// A URDF kinematic tree: links, joints, and the order to compute them in.
#[derive(Clone, Debug)]
pub struct Kinematics {
    links: Vec<String>,
    link_index: HashMap<String, usize>,
    joints: Vec<KinematicJoint>,
    /// Joints in an order where every parent link is placed before its children.
    order: Vec<usize>,
    root: usize,
}

pub(super) fn isometry(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = pose.xyz.0;
    let [roll, pitch, yaw] = pose.rpy.0;
    // URDF: child = parent · Translate(xyz) · Rz(yaw) · Ry(pitch) · Rx(roll).
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

impl Kinematics {
    /// Builds the tree; fails (naming the joint or link) on a joint type other than revolute
    /// or fixed, an unknown link, a zero axis, or a link with two parents or none (the root).
    pub fn from_robot(robot: &urdf_rs::Robot) -> Result<Kinematics, RobotError> {
        let links: Vec<String> = robot.links.iter().map(|l| l.name.clone()).collect();
        let link_index: HashMap<String, usize> = links
            .iter()
            .enumerate()
            .map(|(i, n)| (n.clone(), i))
            .collect();
        let mut joints = Vec::new();
        let mut parent_of: Vec<Option<usize>> = vec![None; links.len()];
        for joint in &robot.joints {
            let find = |name: &str| {
                link_index
                    .get(name)
                    .copied()
                    .ok_or_else(|| RobotError::UnknownLink {
                        joint: joint.name.clone(),
                        link: name.to_string(),
                    })
            };
            let parent = find(&joint.parent.link)?;
            let child = find(&joint.child.link)?;
            let kind = match joint.joint_type {
                urdf_rs::JointType::Revolute => JointKind::Revolute {
                    lower: joint.limit.lower,
                    upper: joint.limit.upper,
                },
                urdf_rs::JointType::Fixed => JointKind::Fixed,
                ref other => {
                    return Err(RobotError::UnsupportedJoint {
                        joint: joint.name.clone(),
                        kind: format!("{other:?}"),
                    })
                }
            };
            let [ax, ay, az] = joint.axis.xyz.0;
            let axis = Unit::try_new(Vector3::new(ax, ay, az), 1e-12).ok_or_else(|| {
                RobotError::ZeroAxis {
                    joint: joint.name.clone(),
                }
            })?;
            if let Some(other) = parent_of[child] {
                let other: &KinematicJoint = &joints[other];
                return Err(RobotError::TwoParents {
                    link: links[child].clone(),
                    first: other.name.clone(),
                    second: joint.name.clone(),
                });
            }
            parent_of[child] = Some(joints.len());
            joints.push(KinematicJoint {
                name: joint.name.clone(),
                parent,
                child,
                origin: isometry(&joint.origin),
                axis,
                kind,
            });
        }
        let roots: Vec<usize> = (0..links.len())
            .filter(|&i| parent_of[i].is_none())
            .collect();
        let [root] = roots.as_slice() else {
            return Err(RobotError::NotOneRoot {
                roots: roots.iter().map(|&i| links[i].clone()).collect(),
            });
        };
        // Breadth first from the root.
        let mut order = Vec::with_capacity(joints.len());
        let mut frontier = vec![*root];
        while let Some(link) = frontier.pop() {
            for (idx, joint) in joints.iter().enumerate() {
                if joint.parent == link {
                    order.push(idx);
                    frontier.push(joint.child);
                }
            }
        }
        if order.len() != joints.len() {
            return Err(RobotError::NotATree);
        }
        Ok(Kinematics {
            links,
            link_index,
            joints,
            order,
            root: *root,
        })
    }

    /// The root link's name.
    pub fn root(&self) -> &str {
        &self.links[self.root]
    }

    /// Every joint.
    pub fn joints(&self) -> &[KinematicJoint] {
        &self.joints
    }

    /// Index of a link by name.
    pub fn link(&self, name: &str) -> Option<usize> {
        self.link_index.get(name).copied()
    }

    /// The pose of every link in the root frame, for joint values by name (missing joints at
    /// zero; values are not clamped).
    pub fn poses(&self, q: &HashMap<String, f64>) -> Vec<Isometry3<f64>> {
        let mut poses = vec![Isometry3::identity(); self.links.len()];
        for &idx in &self.order {
            let joint = &self.joints[idx];
            let motion = match joint.kind {
                JointKind::Revolute { .. } => {
                    let angle = q.get(&joint.name).copied().unwrap_or(0.0);
                    Isometry3::from_parts(
                        Translation3::identity(),
                        UnitQuaternion::from_axis_angle(&joint.axis, angle),
                    )
                }
                JointKind::Fixed => Isometry3::identity(),
            };
            poses[joint.child] = poses[joint.parent] * joint.origin * motion;
        }
        poses
    }

    /// The pose of one link in the root frame.
    pub fn pose(&self, q: &HashMap<String, f64>, link: &str) -> Option<Isometry3<f64>> {
        let idx = self.link(link)?;
        Some(self.poses(q)[idx])
    }
}
