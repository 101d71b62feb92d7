//! The feet of the seated world: the right one works the accelerator and the brake, the left
//! the clutch. [`SeatedWorld::command_pedal`] sends a foot to a pedal and a travel;
//! [`SeatedWorld::control_feet`], at the control rate, moves it there by sole IK and presses
//! the pad by contact (the pedal goes where the foot's push takes it, against its spring).
//!
//! Not here: which pedal to press when (a run or an execution module decides), or what the
//! pedals read back (`reading.rs`).

use super::{step_toward, to_na, Detail, Limb, SeatedWorld, Side, WorldError};
use crate::cockpit::{Pedal, PedalKind};
use crate::robot::{
    solve, track, Chain, IkConfig, Kinematics, RobotBody, DEFAULT_DAMPING, DEFAULT_STIFFNESS,
};
use rapier3d::na::{Isometry3, Translation3, UnitQuaternion, Vector3 as NaVector};
use rapier3d::prelude::*;
use std::collections::HashMap;

/// Weight of the sole's orientation error in its IK, m/rad (a foot presses flat on its pad).
const FOOT_ORIENTATION_WEIGHT: f64 = 0.3;

/// A foot on the pedals: its leg chain, the pedal it is at and how far it presses it.
pub(super) struct Foot {
    side: Side,
    chain: Chain,
    q: Vec<f64>,
    /// Index into the pedals.
    pedal: usize,
    /// Commanded travel, a fraction of the pedal's full travel (0: resting just off the pad).
    travel: f64,
    /// The pad angle the foot's last target was turned to, rad.
    angle: f64,
    /// How far past the commanded angle the foot is sent to hold it there (integrated), rad.
    bias: f64,
    /// On its pad and pressing (set once the foot hovers over the pad, cleared when it is sent
    /// to rest or to another pedal).
    pressing: bool,
    /// Where the ball of the foot is sent instead of to its pedal ([`SeatedWorld::command_foot`]),
    /// car frame, m: `None` while it works its pedal.
    point: Option<NaVector<f64>>,
    /// The bodies of the leg, woken when its target moves (an idle leg falls asleep).
    links: Vec<RigidBodyHandle>,
}

/// How far a resting foot stays off its pad, m: beyond Rapier's 2 cm contact prediction
/// distance, so that a resting foot makes no contact pair (and an idle leg can fall asleep).
const FOOT_REST_GAP_M: f64 = 0.025;
/// The point of the sole that presses (the ball of the foot), in the right sole's frame, m
/// (the foot's box is 1 cm off the sole frame's centre line, outward; the left is the mirror).
const FOOT_BALL: [f64; 3] = [0.06, -0.01, 0.002];

/// The ball of the foot for a side (see [`FOOT_BALL`]).
fn foot_ball(side: Side) -> NaVector<f64> {
    let [x, y, z] = FOOT_BALL;
    let y = match side {
        Side::Left => -y,
        Side::Right => y,
    };
    NaVector::new(x, y, z)
}

/// Which foot works a pedal: the right one the accelerator and the brake, the left the clutch.
pub fn foot_for(kind: PedalKind) -> Side {
    match kind {
        PedalKind::Accelerator | PedalKind::Brake => Side::Right,
        PedalKind::Clutch => Side::Left,
    }
}

/// Where the `side` sole goes, in the car frame, to be flat on `pedal`'s pad turned to `phi`
/// (rad from rest) with the ball of the foot at the pad face's centre, `offset` off the face
/// along its normal (negative: into it, which is what makes the foot push).
fn sole_target(pedal: &Pedal, side: Side, phi: f64, offset: f64) -> Isometry3<f64> {
    let (centre, normal) = pedal.rest_pad_face();
    let (centre, z) = (to_na(centre), to_na(normal));
    let y = NaVector::y();
    let x = y.cross(&z);
    let rotation = UnitQuaternion::from_rotation_matrix(&rapier3d::na::Rotation3::from_matrix(
        &rapier3d::na::Matrix3::from_columns(&[x, y, z]),
    ));
    let ball = rotation * foot_ball(side);
    let rest = Isometry3::from_parts(Translation3::from(centre + z * offset - ball), rotation);
    let pivot = NaVector::from(pedal.params().pivot_m);
    let turn = Isometry3::from_parts(
        Translation3::from(pivot),
        UnitQuaternion::from_axis_angle(&-NaVector::y_axis(), phi),
    ) * Isometry3::from_parts(Translation3::from(-pivot), UnitQuaternion::identity());
    turn * rest
}

/// How far ahead of the pad's present angle a pressing foot may be sent, rad (2.2 cm at a
/// 0.22 m arm): the foot turns with the pad instead of sweeping ahead of it, so it stays flat
/// on the pad and does not slide off its edge, yet can push as hard as the pedal needs (the
/// motors' force grows with how far the foot is behind its target).
const PRESS_LEAD_RAD: f64 = 0.1;
/// How much of the pedal's shortfall is added to its foot's bias per control period.
const PRESS_INTEGRAL: f64 = 0.2;
/// How much further a pressing foot's target turns per control period, rad.
const PRESS_STEP_RAD: f64 = 0.03;
/// How fast a foot's target moves, m/s, along a straight path (joint-by-joint velocity limits
/// alone would bow the path into a neighbouring pad).
const FOOT_SPEED_MPS: f64 = 0.5;
/// How far into the pad a foot holding a pedal is sent, m: the motors' stiffness turns it into
/// the force that holds the pedal against its spring.
const PRESS_DEPTH_M: f64 = 0.002;
/// How much further into the pad a foot pressing a pedal to the floor is sent, m.
const FLOOR_PUSH_M: f64 = 0.02;

impl Foot {
    /// The foot on `side` solved to rest just off its pedal's pad (the right one the
    /// accelerator's, the left the clutch's), its leg's joints put into `posture`.
    pub(super) fn seat(
        side: Side,
        pedals: &[Pedal],
        kinematics: &Kinematics,
        posture: &mut HashMap<String, f64>,
        pelvis_iso: &Isometry3<f64>,
        body: &RobotBody,
    ) -> Result<Foot, WorldError> {
        let pedal = match side {
            Side::Left => PedalKind::Clutch,
            Side::Right => PedalKind::Accelerator,
        } as usize;
        let foot_ik = IkConfig {
            orientation_weight: FOOT_ORIENTATION_WEIGHT,
            ..IkConfig::default()
        };
        let chain = kinematics
            .chain(&format!("leg_{side}_1_joint"), &format!("{side}_sole_link"))
            .map_err(|e| WorldError::new(Detail::Chain(e)))?;
        let target_car = sole_target(&pedals[pedal], side, 0.0, FOOT_REST_GAP_M);
        let target = pelvis_iso.inverse() * target_car;
        let warm: Vec<f64> = chain
            .joint_names()
            .iter()
            .map(|n| posture.get(n).copied().unwrap_or(0.0))
            .collect();
        let solution =
            solve(kinematics, &chain, posture, &target, &warm, &foot_ik).map_err(|ik| {
                WorldError::new(Detail::Unreachable {
                    limb: Limb::foot(side),
                    target: target_car.translation.vector,
                    ik,
                })
            })?;
        for (name, q) in chain.joint_names().iter().zip(&solution.q) {
            posture.insert(name.clone(), *q);
        }
        let links = (1..=6)
            .filter_map(|i| body.link(&format!("leg_{side}_{i}_link")))
            .collect();
        Ok(Foot {
            side,
            chain,
            q: solution.q,
            pedal,
            travel: 0.0,
            angle: 0.0,
            bias: 0.0,
            pressing: false,
            point: None,
            links,
        })
    }
}

impl SeatedWorld {
    /// Sends the foot that works `kind` (the right one the accelerator and the brake, the left
    /// the clutch) to it and has it press to `travel`, a fraction of full travel (0 rests the
    /// foot just off the pad). The foot moves at the next [`SeatedWorld::control_feet`].
    pub fn command_pedal(&mut self, kind: PedalKind, travel: f64) {
        let side = foot_for(kind);
        let foot = &mut self.feet[side.index()];
        if foot.pedal != kind as usize || travel <= 0.0 {
            foot.pressing = false;
        }
        foot.pedal = kind as usize;
        foot.travel = travel.clamp(0.0, 1.0);
        foot.point = None;
    }

    /// Sends the ball of the foot on `side` to a point (car frame, m), the sole flat as on its
    /// pedal's pad at rest: how a foot moves between pedals and onto or off a pad along a
    /// trajectory an execution module plans. A later [`SeatedWorld::command_pedal`] takes it
    /// back to working its pedal (from where it is: a foot brought onto the pad presses from
    /// there). A point that is not finite leaves the foot where it was sent last.
    pub fn command_foot(&mut self, side: Side, point: NaVector<f64>) {
        if !point.iter().all(|x| x.is_finite()) {
            return;
        }
        let foot = &mut self.feet[side.index()];
        foot.point = Some(point);
        foot.pressing = false;
        foot.travel = 0.0;
    }

    /// Which pedal the foot on `side` is at (the one it works or was last sent to).
    pub fn foot_pedal(&self, side: Side) -> PedalKind {
        PedalKind::ALL[self.feet[side.index()].pedal]
    }

    /// Sends the foot on `side` to `kind`'s pad without pressing it (it hovers over it): the
    /// pedal it then works. Nothing for a pedal another foot works.
    pub fn select_pedal(&mut self, side: Side, kind: PedalKind) {
        if foot_for(kind) == side {
            let foot = &mut self.feet[side.index()];
            if foot.pedal != kind as usize {
                foot.pressing = false;
            }
            foot.pedal = kind as usize;
        }
    }

    /// The ball of the foot on `side` now, car frame, m: from the leg's measured joint angles
    /// (the point that presses a pad, and the one [`SeatedWorld::command_foot`] places).
    pub fn foot_point(&self, side: Side) -> NaVector<f64> {
        let foot = &self.feet[side.index()];
        let q: Vec<f64> = foot
            .chain
            .joint_names()
            .iter()
            .zip(&foot.q)
            .map(|(name, &sent)| self.body.angle(&self.world, name).unwrap_or(sent))
            .collect();
        let sole = self.pelvis_iso * foot.chain.tip_pose(&self.kinematics, &self.posture, &q);
        sole * rapier3d::na::Point3::from(foot_ball(side)) - rapier3d::na::Point3::origin()
    }

    /// Moves each foot's joint targets toward its commanded pose on its pedal, by sole IK
    /// (full pose), no faster than the joints' velocity limits over `period_s`; returns the
    /// largest IK position residual, m. Call at the control rate.
    pub fn control_feet(&mut self, period_s: f64) -> f64 {
        let config = IkConfig {
            orientation_weight: FOOT_ORIENTATION_WEIGHT,
            ..IkConfig::tracking()
        };
        let mut worst: f64 = 0.0;
        let mut targets = HashMap::new();
        for foot in self.feet.iter_mut() {
            let pedal = &self.pedals[foot.pedal];
            let hover = sole_target(pedal, foot.side, 0.0, FOOT_REST_GAP_M);
            // Where the sole is sent now (the last targets' forward kinematics).
            let sole = self.pelvis_iso
                * foot
                    .chain
                    .tip_pose(&self.kinematics, &self.posture, &foot.q);
            // A foot arriving from another pedal first hovers over this one's pad (off the hover
            // point only along the pad's normal, the direction of pressing), then presses.
            let now = pedal.angle_rad(&self.world);
            if foot.travel > 0.0 && !foot.pressing {
                let normal = hover.rotation * NaVector::z();
                let off = sole.translation.vector - hover.translation.vector;
                if (off - normal * off.dot(&normal)).norm() < 0.004 {
                    foot.pressing = true;
                    foot.angle = now;
                }
            }
            let goal = if let Some(point) = foot.point {
                foot.angle = 0.0;
                foot.bias = 0.0;
                let flat = sole_target(pedal, foot.side, 0.0, 0.0).rotation;
                Isometry3::from_parts(
                    Translation3::from(point - flat * foot_ball(foot.side)),
                    flat,
                )
            } else if foot.pressing {
                let travel_rad = pedal.params().travel_rad;
                let goal = foot.travel * travel_rad;
                // What the pedal still lacks is integrated into how far past the goal the foot
                // is sent (the foot gives a little under the pedal's spring); not against the
                // end stop, which would wind it up.
                if goal < travel_rad * 0.98 {
                    foot.bias = (foot.bias + PRESS_INTEGRAL * (goal - now))
                        .clamp(-PRESS_LEAD_RAD, PRESS_LEAD_RAD);
                } else {
                    foot.bias = 0.0;
                }
                // Ahead of the pad by up to PRESS_LEAD_RAD, turning PRESS_STEP_RAD further per
                // period while the pad lags: a stalled pad is pushed harder, never far past it.
                foot.angle = (goal + foot.bias)
                    .min(foot.angle.max(now) + PRESS_STEP_RAD)
                    .min(now + PRESS_LEAD_RAD)
                    .max(0.0);
                // To the floor, the foot is sent into the pad at the end stop, as a driver
                // pushes a clutch down: sent only to the stop, it gives under the spring and
                // stops short (measured: 0.92 of the clutch's travel); turned past the stop,
                // it slides down the pad's face (measured: 5 cm, the pedal back to 0.78).
                let (angle, depth) = if goal >= travel_rad * 0.98 {
                    (now.min(travel_rad), PRESS_DEPTH_M + FLOOR_PUSH_M)
                } else {
                    (foot.angle, PRESS_DEPTH_M)
                };
                sole_target(pedal, foot.side, angle, -depth)
            } else {
                foot.angle = 0.0;
                foot.bias = 0.0;
                hover
            };
            // Straight toward the goal, at the foot's speed.
            let step = goal.translation.vector - sole.translation.vector;
            let fraction = (FOOT_SPEED_MPS * period_s / step.norm().max(1e-12)).min(1.0);
            let target_car = Isometry3::from_parts(
                Translation3::from(sole.translation.vector + step * fraction),
                sole.rotation.slerp(&goal.rotation, fraction),
            );
            let target = self.pelvis_iso.inverse() * target_car;
            let solution = match track(
                &self.kinematics,
                &foot.chain,
                &self.posture,
                &target,
                &foot.q,
                &config,
            ) {
                Ok(solution) => solution,
                Err(unreachable) => unreachable.best,
            };
            worst = worst.max(solution.residual_m);
            let moved = step_toward(
                &self.body,
                &foot.chain,
                &mut foot.q,
                &solution.q,
                period_s,
                &mut targets,
            );
            if moved {
                for &link in &foot.links {
                    self.world.bodies[link].wake_up(true);
                }
            }
        }
        self.body.set_targets(
            &mut self.world,
            &targets,
            DEFAULT_STIFFNESS,
            DEFAULT_DAMPING,
        );
        worst
    }
}
