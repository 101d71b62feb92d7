//! The REEM-C robot: its URDF (`scenarios/robot/reemc.urdf`), forward kinematics of every
//! frame, and damped-least-squares inverse kinematics of a tool frame.
//!
//! This module reads the robot description and computes tool frames; it is not the Rapier
//! world (that comes with the cockpit and the multibody loading).

mod body;
mod ik;
mod kinematics;

pub use body::{
    ActuatedJoint, RobotBody, DEFAULT_DAMPING, DEFAULT_STIFFNESS, ROBOT_GROUP, WHEEL_GROUP,
};
pub use ik::{solve, Chain, IkConfig, IkSolution, Unreachable};
pub use kinematics::{JointKind, KinematicJoint, Kinematics};

/// Reads a URDF file and builds its kinematic tree; errors name the file.
pub fn load_kinematics(path: &std::path::Path) -> Result<(urdf_rs::Robot, Kinematics), String> {
    let robot = urdf_rs::read_file(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let kinematics =
        Kinematics::from_robot(&robot).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok((robot, kinematics))
}
