//! Runs: programs that drive a [`SeatedWorld`](crate::world::SeatedWorld) through its public
//! API and measure what it did. Each is a fixed motion, not a planner; what a grammar commands
//! goes through the harness, not here.
//!
//! - [`wheel_turn`] — `chauffeur sim`: both hands grasp the rim at 9 and 3 o'clock and turn it
//!   back and forth along a sinusoid; the feet may hold pedals meanwhile.

pub mod wheel_turn;

pub use wheel_turn::{run_wheel_turn, HandSummary, PedalHold, WheelTurnConfig, WheelTurnSummary};
