//! What the seated world senses: each hand's pose, its grasp and the force through it, the
//! squeeze between the hands, the wheel's angle, the pedals' contact with the feet, and a
//! bit-exact hash of every body's state; and how forces are read out of Rapier's impulses
//! ([`impulse_joint_force`], [`substep_dt`]).
//!
//! Only readings: nothing here moves the world.

use super::{SeatedWorld, Side};
use crate::cockpit::PedalKind;
use rapier3d::na::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use rapier3d::prelude::*;
use std::hash::{Hash, Hasher};

impl SeatedWorld {
    /// The pose of the hand's grasping frame now, car frame (position in m).
    pub fn hand_pose(&self, side: Side) -> Isometry3<f64> {
        let r = self.hand(side).palm().pose(&self.world.bodies).rotation;
        let rotation = UnitQuaternion::from_quaternion(Quaternion::new(
            r.w as f64, r.x as f64, r.y as f64, r.z as f64,
        ));
        Isometry3::from_parts(Translation3::from(self.grasping_point(side)), rotation)
    }

    /// Where the hand holds the rim now, rad from the top as the driver sees it, positive left
    /// (the rim point it grasped, turned with the wheel since); `None` when it holds nothing.
    pub fn held_rim_angle(&self, side: Side) -> Option<f64> {
        self.hand(side)
            .held_on_wheel_rad()
            .map(|on_wheel| on_wheel + self.wheel.angle_rad())
    }

    /// Whether the hand holds the rim.
    pub fn is_grasping(&self, side: Side) -> bool {
        self.hand(side).held_on_wheel_rad().is_some()
    }

    /// How far the hand's grasping point is from a rim point now, m (`rim_angle_rad` as the
    /// driver sees it): how far a grasp there would have to pull the hand.
    pub fn gap_to_rim(&self, side: Side, rim_angle_rad: f64) -> f64 {
        (self.grasping_point(side) - self.rim_point(rim_angle_rad)).norm()
    }

    /// The force through the hand's grasp over the last step, on the hand, car frame, N; `None`
    /// if it held nothing during the step (or was released since).
    pub fn grasp_force(&self, side: Side) -> Option<Vector> {
        self.hand(side).force()
    }

    /// The internal force between the hands through the rim over the last step, N: half the
    /// difference of their grasp forces along the line between their rim points, which turns
    /// no wheel and only squeezes (or pulls) it; `None` unless both hands held the rim.
    pub fn squeeze_force_n(&self) -> Option<f64> {
        self.squeeze_n
    }

    /// The wheel's angle, rad from centre, positive left, unwrapped.
    pub fn wheel_angle_rad(&self) -> f64 {
        self.wheel.angle_rad()
    }

    /// The normal force between the robot and a pedal's pad over the last step, N.
    pub fn pedal_contact_force(&self, kind: PedalKind) -> f64 {
        let pad = self.pedal(kind).body();
        let dt = self.world.integration_parameters.dt as f64;
        let mut impulse = Vector::ZERO;
        for &collider in self.world.bodies[pad].colliders() {
            for pair in self.world.narrow_phase.contact_pairs_with(collider) {
                impulse += pair.total_impulse();
            }
        }
        impulse.length() as f64 / dt
    }

    /// The torque the robot's contact puts on a pedal about its pivot over the last step,
    /// N·m, positive pressing: from every contact point's normal force and its place on the pad.
    pub fn pedal_contact_torque(&self, kind: PedalKind) -> f64 {
        let pedal = &self.pedal(kind);
        let pad = pedal.body();
        let [x, y, z] = pedal.params().pivot_m;
        let pivot = Vector::new(x as Real, y as Real, z as Real);
        let dt = self.world.integration_parameters.dt;
        let mut torque = 0.0;
        for &collider in self.world.bodies[pad].colliders() {
            for pair in self.world.narrow_phase.contact_pairs_with(collider) {
                // The normal points from the first collider to the second; the force on the
                // second is along it.
                let sign = if pair.collider2 == collider {
                    1.0
                } else {
                    -1.0
                };
                let first = self.world.colliders[pair.collider1].position();
                for manifold in pair.manifolds() {
                    for point in &manifold.points {
                        let at = first.transform_point(point.local_p1);
                        let force = manifold.data.normal * (sign * point.data.impulse / dt);
                        torque += (at - pivot).cross(force).dot(Vector::NEG_Y) as f64;
                    }
                }
            }
        }
        torque
    }

    /// A hash of every body's position, rotation and velocities, bit for bit: equal for two
    /// worlds in the same state, for determinism checks.
    pub fn state_hash(&self) -> u64 {
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        for (_, rb) in self.world.bodies.iter() {
            for v in [
                rb.translation().to_array(),
                rb.linvel().to_array(),
                rb.angvel().to_array(),
            ] {
                for x in v {
                    x.to_bits().hash(&mut hasher);
                }
            }
            rb.rotation()
                .to_array()
                .map(|x| x.to_bits())
                .hash(&mut hasher);
        }
        hasher.finish()
    }
}

/// How many substeps Rapier solves each step in: its solver iterations plus the most extra
/// iterations any body asks for (Rapier 0.36 solves a world with multibodies as one group at
/// the largest count).
pub fn substeps(world: &PhysicsWorld) -> usize {
    let extra = world
        .bodies
        .iter()
        .map(|(_, body)| body.additional_solver_iterations())
        .max()
        .unwrap_or(0);
    world.integration_parameters.num_solver_iterations.max(1) + extra
}

/// The force an impulse joint puts on its second body over the last step, N, world frame.
///
/// Rapier 0.36 solves each step in substeps of `dt / substeps` and, unless
/// `warmstart_joints` is set, restarts a joint's impulses at every substep: what it keeps in
/// `impulses` is the last substep's alone (`writeback_impulses` in
/// `solver/joint_constraint`), F·dt/N, not the step's F·dt. Contacts differ: their impulses
/// accumulate over the substeps (`impulse_accumulator`), so a contact's impulse over `dt` is
/// its force. `substep_dt` is [`substep_dt`]'s figure for the world, worked out once (it does
/// not change during a run, and finding it walks every body).
pub fn impulse_joint_force(world: &PhysicsWorld, joint: &ImpulseJoint, substep_dt: Real) -> Vector {
    let impulse = joint.impulses;
    let local = Vector::new(impulse[0], impulse[1], impulse[2]);
    // The impulses are those on the first body, in its joint frame.
    let frame = *world.bodies[joint.body1()].rotation() * joint.data.local_frame1.rotation;
    -(frame * local) / substep_dt
}

/// The length of one of the world's substeps, s: the step over [`substeps`].
pub fn substep_dt(world: &PhysicsWorld) -> Real {
    world.integration_parameters.dt / substeps(world) as Real
}
