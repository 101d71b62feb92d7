//! How a [`SeatedWorld`](super::SeatedWorld) is set up: the solver, the torso, the grip and the
//! car body's motion. Only options; what they act on is the world itself.

use crate::disturbance::Disturbance;

/// Options of a seated world.
#[derive(Clone, Debug)]
pub struct WorldConfig {
    /// Force above which a grasp starts to slip, N.
    pub grip_strength_n: f64,
    /// How long the force must stay above the grip strength before the grasp breaks, s.
    pub slip_time_s: f64,
    /// The car body's motion and inertial loads, if any (see [`crate::disturbance`]); sampled
    /// at the world's time as it steps.
    pub disturbance: Option<Disturbance>,
    /// Rapier's solver iterations (substeps) per step (Rapier's default is 4); the step's
    /// cost is about proportional to them. Each substep reassembles every multibody's mass
    /// matrix, which is most of the cost.
    pub solver_iterations: usize,
    /// Hold the torso's two joints rigid at zero (upright) instead of driving them by their
    /// motors, so that each arm is its own 7-DoF multibody (see
    /// [`RobotBody::insert_with_locked`](crate::robot::RobotBody::insert_with_locked)): about
    /// half the cost per step.
    pub lock_torso: bool,
}

impl Default for WorldConfig {
    fn default() -> WorldConfig {
        WorldConfig {
            grip_strength_n: 150.0,
            slip_time_s: 0.05,
            disturbance: None,
            solver_iterations: 2,
            lock_torso: true,
        }
    }
}
