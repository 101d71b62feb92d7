//! The physics crate's integration tests, one binary: one module per mechanism, the robot, the loaders and their hostile inputs.
//!
//! One test binary per crate (each links the crate and its dependencies once); each module
//! below was a test binary of its own.

mod broken_urdf;
mod car_frame;
mod cockpit_file;
mod disturbances;
mod driven_car;
mod feet;
mod file_diagnostics;
mod forward_kinematics;
mod gear_lever;
mod handles;
mod hands;
mod hostile_cockpit;
mod hostile_disturbance;
mod hostile_urdf;
mod inverse_kinematics;
mod loaders_no_panic;
mod pedals;
mod rapier_loading;
mod robot_world;
mod stalk_and_handbrake;
mod vehicle;
mod vehicle_road;
mod wheel;
mod wheel_turn;
mod world_errors;
