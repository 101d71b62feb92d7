//! Folding the robot's rigidly attached links into the links they hang from, before Rapier
//! sees it: a link fixed to its parent (a wrist's sensor and tool frames, the palm, a sole) is
//! not a body of its own but part of its parent's, with its mass, inertia and collision shapes
//! moved there, and the joints below it re-hung from the parent.
//!
//! Why: Rapier assembles a multibody's mass matrix from every link's full Jacobian, so each
//! link costs a quadratic form over all the multibody's degrees of freedom at every step, a
//! fixed one as much as a moving one (the palm was one of each arm's nine links). The merged
//! body has the same mass properties as the rigid group it replaces, so the motion is the same;
//! the merged links' frames are kept ([`MergedLink`]) so that a palm or a sole is still found.
//!
//! Not here: which links make up a multibody (`body.rs`); the kinematic tree our IK works on
//! (`kinematics.rs`), which keeps every link.

use super::kinematics::isometry;
use rapier3d::na::{Isometry3, Matrix3, Vector3};

/// A link folded into the link it is fixed to.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct MergedLink {
    /// The link's URDF name.
    pub name: String,
    /// The link it is now part of (itself not merged).
    pub into: String,
    /// The link's pose in that link's frame.
    pub in_parent: Isometry3<f64>,
}

/// Folds every link attached to its parent by a fixed joint into the parent, repeatedly (a
/// chain of fixed links ends in the first moving one), and returns what was folded where.
pub(super) fn merge_fixed_links(robot: &mut urdf_rs::Robot) -> Vec<MergedLink> {
    let mut merged: Vec<MergedLink> = Vec::new();
    while let Some(index) = robot
        .joints
        .iter()
        .position(|j| matches!(j.joint_type, urdf_rs::JointType::Fixed))
    {
        let joint = robot.joints.remove(index);
        let (parent, child) = (joint.parent.link, joint.child.link);
        let in_parent = isometry(&joint.origin);
        let Some(child_index) = robot.links.iter().position(|l| l.name == child) else {
            continue;
        };
        let child_link = robot.links.remove(child_index);
        if let Some(parent_link) = robot.links.iter_mut().find(|l| l.name == parent) {
            parent_link.inertial =
                combined_inertial(&parent_link.inertial, &child_link.inertial, &in_parent);
            for mut collision in child_link.collision {
                collision.origin = urdf_pose(&(in_parent * isometry(&collision.origin)));
                parent_link.collision.push(collision);
            }
            for mut visual in child_link.visual {
                visual.origin = urdf_pose(&(in_parent * isometry(&visual.origin)));
                parent_link.visual.push(visual);
            }
        }
        for below in robot.joints.iter_mut().filter(|j| j.parent.link == child) {
            below.parent.link = parent.clone();
            below.origin = urdf_pose(&(in_parent * isometry(&below.origin)));
        }
        // Links already folded into the child now hang from the parent.
        for earlier in merged.iter_mut().filter(|m| m.into == child) {
            earlier.into = parent.clone();
            earlier.in_parent = in_parent * earlier.in_parent;
        }
        merged.push(MergedLink {
            name: child,
            into: parent,
            in_parent,
        });
    }
    merged
}

/// The inertial of two rigidly joined parts in the first part's link frame: the masses added,
/// the centre of mass their weighted mean, and each part's inertia turned into the link's
/// axes and carried to the common centre (parallel axes).
fn combined_inertial(
    parent: &urdf_rs::Inertial,
    child: &urdf_rs::Inertial,
    child_in_parent: &Isometry3<f64>,
) -> urdf_rs::Inertial {
    let parts = [
        (parent.mass.value, isometry(&parent.origin), &parent.inertia),
        (
            child.mass.value,
            child_in_parent * isometry(&child.origin),
            &child.inertia,
        ),
    ];
    let mass: f64 = parts.iter().map(|p| p.0).sum();
    if mass <= 0.0 {
        // Two massless frames make a massless one (what Rapier's loader takes as no inertial).
        return parent.clone();
    }
    let centre: Vector3<f64> = parts
        .iter()
        .map(|(m, frame, _)| frame.translation.vector * *m)
        .sum::<Vector3<f64>>()
        / mass;
    let mut inertia = Matrix3::zeros();
    for (m, frame, i) in parts {
        let local = Matrix3::new(
            i.ixx, i.ixy, i.ixz, //
            i.ixy, i.iyy, i.iyz, //
            i.ixz, i.iyz, i.izz,
        );
        let rotation = frame.rotation.to_rotation_matrix();
        let d = frame.translation.vector - centre;
        inertia += rotation.matrix() * local * rotation.matrix().transpose()
            + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m;
    }
    urdf_rs::Inertial {
        origin: urdf_pose(&Isometry3::translation(centre.x, centre.y, centre.z)),
        mass: urdf_rs::Mass { value: mass },
        inertia: urdf_rs::Inertia {
            ixx: inertia[(0, 0)],
            ixy: inertia[(0, 1)],
            ixz: inertia[(0, 2)],
            iyy: inertia[(1, 1)],
            iyz: inertia[(1, 2)],
            izz: inertia[(2, 2)],
        },
    }
}

/// A pose as URDF writes it (`xyz`, and `rpy` about fixed axes).
fn urdf_pose(pose: &Isometry3<f64>) -> urdf_rs::Pose {
    let t = pose.translation.vector;
    let (roll, pitch, yaw) = pose.rotation.euler_angles();
    urdf_rs::Pose {
        xyz: urdf_rs::Vec3([t.x, t.y, t.z]),
        rpy: urdf_rs::Vec3([roll, pitch, yaw]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rapier3d::na::Point3;

    fn link(name: &str, mass: f64, com: [f64; 3], diagonal: [f64; 3]) -> urdf_rs::Link {
        urdf_rs::Link {
            name: name.into(),
            inertial: urdf_rs::Inertial {
                origin: urdf_rs::Pose {
                    xyz: urdf_rs::Vec3(com),
                    rpy: urdf_rs::Vec3([0.0; 3]),
                },
                mass: urdf_rs::Mass { value: mass },
                inertia: urdf_rs::Inertia {
                    ixx: diagonal[0],
                    iyy: diagonal[1],
                    izz: diagonal[2],
                    ..urdf_rs::Inertia::default()
                },
            },
            visual: vec![],
            collision: vec![],
        }
    }

    fn fixed(
        name: &str,
        parent: &str,
        child: &str,
        xyz: [f64; 3],
        rpy: [f64; 3],
    ) -> urdf_rs::Joint {
        urdf_rs::Joint {
            name: name.into(),
            joint_type: urdf_rs::JointType::Fixed,
            origin: urdf_rs::Pose {
                xyz: urdf_rs::Vec3(xyz),
                rpy: urdf_rs::Vec3(rpy),
            },
            parent: urdf_rs::LinkName {
                link: parent.into(),
            },
            child: urdf_rs::LinkName { link: child.into() },
            axis: urdf_rs::Axis::default(),
            limit: urdf_rs::JointLimit::default(),
            calibration: None,
            dynamics: None,
            mimic: None,
            safety_controller: None,
        }
    }

    #[test]
    fn two_point_masses_merge_into_their_centre_with_the_parallel_axis_inertia() {
        // 1 kg at the parent's origin and 3 kg 0.4 m along x, turned 90° about z (which must
        // not matter for a point mass, and turns the child's own inertia).
        let mut robot = urdf_rs::Robot {
            name: "r".into(),
            links: vec![
                link("a", 1.0, [0.0; 3], [0.0; 3]),
                link("b", 3.0, [0.0; 3], [0.01, 0.02, 0.03]),
            ],
            joints: vec![fixed(
                "ab",
                "a",
                "b",
                [0.4, 0.0, 0.0],
                [0.0, 0.0, std::f64::consts::FRAC_PI_2],
            )],
            materials: vec![],
        };
        let merged = merge_fixed_links(&mut robot);
        assert_eq!(robot.links.len(), 1);
        assert!(robot.joints.is_empty());
        assert_eq!(merged.len(), 1);
        assert_eq!(
            (merged[0].name.as_str(), merged[0].into.as_str()),
            ("b", "a")
        );
        let inertial = &robot.links[0].inertial;
        assert!((inertial.mass.value - 4.0).abs() < 1e-12);
        assert!((inertial.origin.xyz.0[0] - 0.3).abs() < 1e-12);
        // About the common centre: 1 kg at 0.3 m and 3 kg at 0.1 m give 0.12 kg·m² about y
        // and z; the child's own 0.01/0.02 swap between x and y under the quarter turn.
        let i = &inertial.inertia;
        assert!((i.ixx - 0.02).abs() < 1e-9, "ixx {}", i.ixx);
        assert!((i.iyy - (0.01 + 0.12)).abs() < 1e-9, "iyy {}", i.iyy);
        assert!((i.izz - (0.03 + 0.12)).abs() < 1e-9, "izz {}", i.izz);
        assert!(i.ixy.abs() < 1e-9 && i.ixz.abs() < 1e-9 && i.iyz.abs() < 1e-9);
    }

    #[test]
    fn a_chain_of_fixed_links_folds_into_the_first_and_keeps_every_frame() {
        let mut robot = urdf_rs::Robot {
            name: "r".into(),
            links: vec![
                link("a", 1.0, [0.0; 3], [0.001; 3]),
                link("b", 0.0, [0.0; 3], [0.0; 3]),
                link("c", 2.0, [0.0; 3], [0.001; 3]),
            ],
            joints: vec![
                fixed("ab", "a", "b", [0.1, 0.0, 0.0], [0.0, 0.0, 0.5]),
                fixed("bc", "b", "c", [0.0, 0.2, 0.0], [0.3, 0.0, 0.0]),
            ],
            materials: vec![],
        };
        let merged = merge_fixed_links(&mut robot);
        assert_eq!(robot.links.len(), 1);
        let c = merged.iter().find(|m| m.name == "c").expect("c");
        assert_eq!(c.into, "a");
        let expected = isometry(&fixed("", "", "", [0.1, 0.0, 0.0], [0.0, 0.0, 0.5]).origin)
            * isometry(&fixed("", "", "", [0.0, 0.2, 0.0], [0.3, 0.0, 0.0]).origin);
        let point = Point3::new(0.3, -0.2, 0.1);
        assert!(((c.in_parent * point) - (expected * point)).norm() < 1e-12);
        // c's mass sits where its frame is: 2/3 of the way to it.
        let origin = robot.links[0].inertial.origin.xyz.0;
        let at = expected.translation.vector * (2.0 / 3.0);
        assert!((Vector3::from(origin) - at).norm() < 1e-12);
    }
}
