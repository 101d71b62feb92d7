//! The physics layer of chauffeur: the seated REEM-C robot and, in later work, the cockpit's
//! mechanisms in a Rapier world. No grammar here.
//!
//! Today: [`robot`] — the project's own REEM-C URDF, its forward kinematics (checked against
//! the fact table's derived numbers) and hand IK; [`cockpit`] — the steering wheel in a Rapier
//! world, characterised by tests.

#![warn(missing_docs)]

pub mod characterize;
pub mod cockpit;
pub mod disturbance;
pub mod robot;
pub mod sim;
