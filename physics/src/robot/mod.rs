//! The REEM-C robot: its URDF (`scenarios/robot/reemc.urdf`), forward kinematics of every
//! frame, and damped-least-squares inverse kinematics of a tool frame.
//!
//! This module reads the robot description and computes tool frames; it is not the Rapier
//! world (that comes with the cockpit and the multibody loading).

mod body;
mod error;
mod ik;
mod kinematics;
mod merge;
mod urdf_check;

use crate::diagnostic::Code;

pub use body::{
    ActuatedJoint, LinkFrame, RobotBody, DEFAULT_DAMPING, DEFAULT_STIFFNESS, ROBOT_GROUP,
    TORSO_JOINTS, WHEEL_GROUP,
};
pub use error::{FrameKind, RobotError};
pub use ik::{solve, track, Chain, ChainError, IkConfig, IkSolution, Unreachable};
pub use kinematics::{JointKind, KinematicJoint, Kinematics};
pub use urdf_check::{check_driver_frames, MAX_DEPTH};

crate::location::file_error! {
    /// A URDF that cannot be used: shown as `file:line:col: error: message` (docs/design.md
    /// §3), rendered with its code (`P000`, `P020`–`P022`) and source snippet.
    UrdfError
}

/// Reads a URDF file (at most [`crate::location::MAX_INPUT_BYTES`]), checks it (see
/// `docs/robot-file.md`) and builds its kinematic tree. Errors show as `file:line:col: error: …`:
/// malformed XML at the place the parser stopped; a bad value, a duplicate name or an unknown
/// link at the element or value that holds it (the start of the file when it cannot be placed).
pub fn load_kinematics(path: &std::path::Path) -> Result<(urdf_rs::Robot, Kinematics), UrdfError> {
    let text = crate::location::read_capped(path, "the URDF")?;
    parse_kinematics(&path.display().to_string(), &text)
}

/// [`load_kinematics`] of a URDF's text; `shown` names it in messages.
pub fn parse_kinematics(
    shown: &str,
    text: &str,
) -> Result<(urdf_rs::Robot, Kinematics), UrdfError> {
    let at = |code: Code, span: std::ops::Range<usize>, message: &str| {
        UrdfError::from(crate::location::located(shown, text, code, span, message))
    };
    // Every value and name checked at its element first (one streaming pass, which also
    // refuses a nesting urdf-rs's recursive parser could not take).
    urdf_check::check_urdf(shown, text)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| {
        let message = e.to_string();
        // urdf-rs quotes a bad value as "for [value]": point at it.
        let span = message
            .rsplit_once("for [")
            .and_then(|(_, rest)| rest.strip_suffix(']'))
            .and_then(|value| text.find(value).map(|start| start..start + value.len()))
            .unwrap_or(0..0);
        at(Code::UrdfSyntax, span, &format!("invalid URDF: {message}"))
    })?;
    let kinematics = Kinematics::from_robot(&robot).map_err(|error| {
        // Point at the element of the joint or link the error names.
        let offset = error
            .element()
            .and_then(|name| text.find(&format!("\"{name}\"")))
            .map_or(0, |quote| text[..quote].rfind('<').unwrap_or(quote));
        at(Code::UrdfStructure, offset..offset, &error.to_string())
    })?;
    Ok((robot, kinematics))
}
