//! The hands of the seated world, shaped like its feet: [`SeatedWorld::grasp`] and
//! [`SeatedWorld::release`] a point of the rim, [`SeatedWorld::command_hand`] a task-space
//! target, [`SeatedWorld::control_hands`] at the control rate (IK toward the targets, joint
//! targets within the velocity limits), [`SeatedWorld::reach`] a point's reachability. A grasp
//! is a ball joint between the hand's grasping point and the rim (an impulse joint: two hands
//! on one wheel close a kinematic loop) or a mechanism's handle (`handles.rs` makes those with
//! the same joint), which breaks when the force through it stays above the grip for the slip
//! time.
//!
//! Not here: where a hand should go (a run or an execution module decides), the handles and
//! the mechanisms' readings (`handles.rs`), or what the hands read back (`reading.rs`).

use super::error::{GraspError, GraspErrorKind, GRAB_CAPTURE_M};
use super::{
    rim_point, step_toward, to_na, Detail, Handle, Held, Limb, SeatedWorld, Side, Slip, WorldError,
};
use crate::cockpit::CockpitConfig;
use crate::robot::{
    solve, track, Chain, IkConfig, Kinematics, LinkFrame, RobotBody, DEFAULT_DAMPING,
    DEFAULT_STIFFNESS,
};
use rapier3d::na::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3 as NaVector};
use rapier3d::prelude::*;
use std::collections::HashMap;

/// The grasping point in the palm link's frame, m: where a grasp holds the rim (the URDF's
/// grasping frame).
pub(super) const GRASP_OFFSET: [f64; 3] = [0.13, 0.02, 0.0];

/// The largest gap a grasp closes at the hand's grasping frame itself, m (a larger one is
/// held where the palm is): 10 µm, three times the 3 µm that placing a seated hand on the rim
/// by IK leaves (Rapier's `f32`), and about a thousandth of the gap that pulled 8.7 kN (so,
/// linearly, about 10 N for one substep; computed, not measured).
const GRASP_SNAP_M: f64 = 1e-5;

/// Weight of a hand's orientation error in its IK for a [`HandTarget::Pose`], m/rad (as the
/// sole's: a radian off counts as much as 0.3 m off).
const HAND_ORIENTATION_WEIGHT: f64 = 0.3;

/// How much of a free hand's position error is added to its bias per control period: the
/// motors' stiffness leaves a hand held out in the air a few centimetres under its target
/// (measured: 2.8 cm at the rim's height), beyond the capture tolerance.
const HAND_INTEGRAL: f64 = 0.02;
/// The largest bias, m.
const HAND_BIAS_MAX_M: f64 = 0.06;
/// How fast a free hand's target moves toward where it is sent, m/s, along a straight line:
/// joint targets stepped at the velocity limits alone swing a free arm through 10 cm
/// overshoots that ring for seconds (measured), where a holding hand is steadied by the rim.
const FREE_HAND_SPEED_MPS: f64 = 0.3;

/// The left arm's joints at the seated pose on the rim (the IK's warm start for both arms; the
/// solve finds each arm's own).
const ARM_ANCHOR: [f64; 7] = [0.344, 0.578, -0.366, 1.699, 0.077, -0.238, 0.023];

/// Where each hand rests when the robot is seated, rad on the rim as the driver sees it: 9 and
/// 3 o'clock.
pub(super) fn seated_rim_angle(side: Side) -> f64 {
    match side {
        Side::Left => std::f64::consts::FRAC_PI_2,
        Side::Right => -std::f64::consts::FRAC_PI_2,
    }
}

/// Where a hand is sent, car frame: its grasping point's position alone, or its whole pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HandTarget {
    /// The grasping point to a point, m; the hand's orientation is left to the IK (the least
    /// joint motion that gets there).
    Point(Point3<f64>),
    /// The grasping frame to a pose (position, m, and orientation), the orientation error
    /// weighted 0.3 m/rad against the position's.
    Pose(Isometry3<f64>),
}

/// What a grasp holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum GraspedOn {
    /// A rim point, rad on the rim at zero wheel angle (from the top, positive left).
    Rim { on_wheel_rad: f64 },
    /// A mechanism's handle.
    Handle(Handle),
}

/// How a hand reaches a point (see [`SeatedWorld::reach`]): the best arm pose the IK finds
/// within the joint limits, how far from the point it leaves the grasping point, and how close
/// it comes to a limit.
#[derive(Clone, Debug, PartialEq)]
pub struct Reach {
    /// How far the grasping point stays from the point, m.
    pub residual_m: f64,
    /// The smallest distance of an arm joint from either of its limits, rad.
    pub margin_rad: f64,
    /// The joint with that margin.
    pub tightest_joint: String,
    /// The arm's joints, shoulder first, rad.
    pub q: Vec<f64>,
}

/// A hand's hold on the rim or a handle.
pub(super) struct Grasp {
    joint: ImpulseJointHandle,
    on: GraspedOn,
    /// The first step of the present run of steps with the force above the grip.
    over_since: Option<u64>,
}

impl Grasp {
    pub(super) fn new(joint: ImpulseJointHandle, on: GraspedOn) -> Grasp {
        Grasp {
            joint,
            on,
            over_since: None,
        }
    }
}

/// A hand: its arm chain, its joint targets, its task-space target and its grasp.
pub(super) struct Hand {
    side: Side,
    chain: Chain,
    /// The joint targets sent last, chain order, rad.
    q: Vec<f64>,
    /// The palm: the body it is part of (the last wrist link's) and where it is on it.
    palm: LinkFrame,
    /// The bodies of the arm, woken when its targets move (an idle free arm falls asleep).
    links: Vec<RigidBodyHandle>,
    target: Option<HandTarget>,
    /// How far past its target a free hand is sent so that it gets there against its arm's
    /// sag (integrated from the sensed error), car frame, m; frozen while the hand holds the
    /// rim, which carries the hand.
    bias: NaVector<f64>,
    /// Where a free hand was last sent on its way to its target (it goes there along a straight
    /// line at [`FREE_HAND_SPEED_MPS`]), car frame, m; `None` while it holds the rim.
    via: Option<NaVector<f64>>,
    grasp: Option<Grasp>,
    /// The force through the grasp over the last step, N, on the hand, car frame (`None` when
    /// it held nothing during that step).
    force: Option<Vector>,
}

fn grasp_local() -> Vector {
    Vector::new(
        GRASP_OFFSET[0] as Real,
        GRASP_OFFSET[1] as Real,
        GRASP_OFFSET[2] as Real,
    )
}

impl Hand {
    /// The hand on `side` solved onto its seated rim point, its arm's joints put into
    /// `posture`.
    pub(super) fn seat(
        side: Side,
        cockpit: &CockpitConfig,
        kinematics: &Kinematics,
        posture: &mut HashMap<String, f64>,
        pelvis_iso: &Isometry3<f64>,
        body: &RobotBody,
    ) -> Result<Hand, WorldError> {
        let chain = kinematics
            .chain(
                &format!("arm_{side}_1_joint"),
                &format!("hand_{side}_grasping_frame"),
            )
            .map_err(|e| WorldError::new(Detail::Chain(e)))?;
        let target_car = rim_point(cockpit, seated_rim_angle(side));
        let target = pelvis_iso.inverse()
            * Isometry3::from_parts(Translation3::from(target_car), UnitQuaternion::identity());
        let solution = solve(
            kinematics,
            &chain,
            posture,
            &target,
            &ARM_ANCHOR,
            &IkConfig::default(),
        )
        .map_err(|ik| {
            WorldError::new(Detail::Unreachable {
                limb: Limb::hand(side),
                target: target_car,
                ik,
            })
        })?;
        for (name, q) in chain.joint_names().iter().zip(&solution.q) {
            posture.insert(name.clone(), *q);
        }
        let palm_link = format!("hand_{side}_palm_link");
        let palm = body
            .link_frame(&palm_link)
            .ok_or_else(|| WorldError::new(Detail::NoBodyLink { link: palm_link }))?;
        let mut links: Vec<RigidBodyHandle> = (1..=7)
            .filter_map(|i| body.link(&format!("arm_{side}_{i}_link")))
            .collect();
        if !links.contains(&palm.body) {
            links.push(palm.body);
        }
        Ok(Hand {
            side,
            chain,
            q: solution.q,
            palm,
            links,
            target: None,
            bias: NaVector::zeros(),
            via: None,
            grasp: None,
            force: None,
        })
    }

    pub(super) fn palm(&self) -> LinkFrame {
        self.palm
    }

    /// The rim point held, rad at zero wheel angle; `None` when free or holding a handle.
    pub(super) fn held_on_wheel_rad(&self) -> Option<f64> {
        match self.grasped_on()? {
            GraspedOn::Rim { on_wheel_rad } => Some(on_wheel_rad),
            GraspedOn::Handle(_) => None,
        }
    }

    /// What the hand holds; `None` when free.
    pub(super) fn grasped_on(&self) -> Option<GraspedOn> {
        self.grasp.as_ref().map(|g| g.on)
    }

    /// Takes hold: the grasp made, the free hand's way to its target forgotten (a holding hand
    /// is carried by what it holds).
    pub(super) fn set_grasp(&mut self, grasp: Grasp) {
        self.grasp = Some(grasp);
        self.via = None;
        self.force = None;
    }

    pub(super) fn force(&self) -> Option<Vector> {
        self.force
    }
}

impl SeatedWorld {
    /// The hand on `side`.
    pub(super) fn hand(&self, side: Side) -> &Hand {
        &self.hands[side.index()]
    }

    /// The hand's grasping point now, car frame, m (the palm's pose applied to the grasp
    /// offset, in Rapier's `f32`).
    pub(super) fn grasping_point(&self, side: Side) -> NaVector<f64> {
        let palm = self.hand(side).palm.pose(&self.world.bodies);
        to_na(palm.transform_point(grasp_local()))
    }

    /// Grasps the rim with the hand on `side` at `rim_angle_rad` (from the top as the driver
    /// sees it now, positive left): a ball joint from the hand's grasping point to that point of
    /// the rim, which from then on moves with the wheel. The hand keeps its task-space target
    /// (a holding hand is usually sent along the rim with the wheel; see
    /// [`SeatedWorld::command_hand`]).
    ///
    /// Refused, naming the hand, the point and the distance, if the grasping point is farther
    /// from the rim point than the capture tolerance ([`GRAB_CAPTURE_M`]); refused if the hand
    /// already holds something (the rim or a handle) or the angle is not finite.
    pub fn grasp(&mut self, side: Side, rim_angle_rad: f64) -> Result<(), GraspError> {
        let asked = Held::Rim { rim_angle_rad };
        let refuse = |kind, point, gap| GraspError::new(side, kind, asked, point, gap);
        if !rim_angle_rad.is_finite() {
            return Err(refuse(
                GraspErrorKind::AngleNotFinite,
                NaVector::repeat(f64::NAN),
                f64::NAN,
            ));
        }
        let rim = self.rim_point(rim_angle_rad);
        let gap_m = (self.grasping_point(side) - rim).norm();
        if let Some(holding) = self.held(side) {
            return Err(refuse(GraspErrorKind::AlreadyHolding, rim, gap_m).with_holding(holding));
        }
        if gap_m > GRAB_CAPTURE_M {
            return Err(refuse(GraspErrorKind::TooFar, rim, gap_m));
        }
        let rim_f32 = Vector::new(rim.x as Real, rim.y as Real, rim.z as Real);
        let wheel_local = self.world.bodies[self.wheel.body()]
            .position()
            .inverse_transform_point(rim_f32);
        let joint = self.ball_joint_to(side, self.wheel.body(), wheel_local, rim, gap_m);
        let on_wheel_rad = rim_angle_rad - self.wheel.angle_rad();
        self.hands[side.index()].set_grasp(Grasp::new(joint, GraspedOn::Rim { on_wheel_rad }));
        Ok(())
    }

    /// A grasp's ball joint from `body` (anchored at `body_local`, which is at `point` now, car
    /// frame) to the palm of the hand on `side`, whose grasping point is `gap_m` from it.
    pub(super) fn ball_joint_to(
        &mut self,
        side: Side,
        body: RigidBodyHandle,
        body_local: Vector,
        point: NaVector<f64>,
        gap_m: f64,
    ) -> ImpulseJointHandle {
        let point_f32 = Vector::new(point.x as Real, point.y as Real, point.z as Real);
        let palm = self.hand(side).palm;
        // The anchor is in the frame of the body the palm is part of.
        // On the palm, the point at the held point now, so that the joint starts closed: made
        // at the grasping frame across a gap, Rapier's joint solver (at its default 1 MHz
        // stiffness) pulls the gap shut within one substep (measured: 8.7 kN through the grasp
        // for a 9 mm gap). A gap within GRASP_SNAP_M, what placing a hand by IK leaves, is
        // taken up at the grasping frame itself, which keeps the grip centred on the palm.
        let palm_local = if gap_m <= GRASP_SNAP_M {
            palm.in_body.transform_point(grasp_local())
        } else {
            self.world.bodies[palm.body]
                .position()
                .inverse_transform_point(point_f32)
        };
        let joint = SphericalJointBuilder::new()
            .local_anchor1(body_local)
            .local_anchor2(palm_local)
            .contacts_enabled(false);
        self.world.insert_impulse_joint(body, palm.body, joint)
    }

    /// Lets go of what the hand on `side` holds, the rim or a handle (nothing if it holds
    /// nothing): its grasp joint is removed, and the hand goes where its target sends it. A
    /// hand letting go of the handbrake's grip lets its button out.
    pub fn release(&mut self, side: Side) {
        let hand = &mut self.hands[side.index()];
        hand.force = None;
        if let Some(grasp) = hand.grasp.take() {
            self.world.remove_impulse_joint(grasp.joint);
            self.squeeze_n = None;
            if grasp.on == GraspedOn::Handle(Handle::HandbrakeGrip) {
                self.hold_handbrake_button(false);
            }
        }
    }

    /// How the hand on `side` reaches `point` (car frame, m): the arm's IK for its grasping
    /// point from the joint targets it was last sent (the robot's other joints as seated), the
    /// residual of the best pose within the joint limits and that pose's smallest margin to a
    /// limit. Moves nothing: a figure of where a hand can work.
    pub fn reach(&self, side: Side, point: Point3<f64>) -> Reach {
        let hand = self.hand(side);
        let target = self.pelvis_iso.inverse()
            * Isometry3::from_parts(Translation3::from(point.coords), UnitQuaternion::identity());
        let solution = match solve(
            &self.kinematics,
            &hand.chain,
            &self.posture,
            &target,
            &hand.q,
            &IkConfig::default(),
        ) {
            Ok(solution) => solution,
            Err(unreachable) => unreachable.best,
        };
        let (margin_rad, tightest) = solution
            .q
            .iter()
            .zip(hand.chain.limits())
            .map(|(&q, &(lo, hi))| (q - lo).min(hi - q))
            .enumerate()
            .map(|(i, margin)| (margin, i))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap_or((f64::INFINITY, 0));
        Reach {
            residual_m: solution.residual_m,
            margin_rad,
            tightest_joint: hand
                .chain
                .joint_names()
                .get(tightest)
                .cloned()
                .unwrap_or_default(),
            q: solution.q,
        }
    }

    /// Sends the hand on `side` toward `target` (car frame). The hand moves at the next
    /// [`SeatedWorld::control_hands`] and every one after, until another target is given.
    pub fn command_hand(&mut self, side: Side, target: HandTarget) {
        self.hands[side.index()].target = Some(target);
    }

    /// Moves each hand that has a target toward it, by IK (the grasping point, and its frame for
    /// a [`HandTarget::Pose`]) from the last joint targets, each joint target moved by at most
    /// its velocity limit over `period_s`. A free hand goes along a straight line to its target
    /// at 0.3 m/s and is sent past it by what it lacks of it, integrated (its arm sags under
    /// its motors' stiffness); a holding hand keeps the correction it had (what it holds, the
    /// rim or a handle, carries it: integrating against it would wind up). Returns the largest IK position residual, m
    /// (0 when no hand has a target). A target out of reach sends the hand to the best pose
    /// within the joint limits. Call at the control rate.
    pub fn control_hands(&mut self, period_s: f64) -> f64 {
        let point_ik = IkConfig::tracking();
        let pose_ik = IkConfig {
            orientation_weight: HAND_ORIENTATION_WEIGHT,
            ..IkConfig::tracking()
        };
        let mut worst: f64 = 0.0;
        let mut targets = HashMap::new();
        let sensed = Side::ALL.map(|side| self.grasping_point(side));
        for (hand, sensed) in self.hands.iter_mut().zip(sensed) {
            let Some(target) = hand.target else {
                continue;
            };
            let (mut target_car, config) = match target {
                HandTarget::Point(point) => (
                    Isometry3::from_parts(
                        Translation3::from(point.coords),
                        UnitQuaternion::identity(),
                    ),
                    &point_ik,
                ),
                HandTarget::Pose(pose) => (pose, &pose_ik),
            };
            if hand.grasp.is_none() {
                let goal = target_car.translation.vector;
                let from = hand.via.unwrap_or(sensed);
                let step = goal - from;
                let fraction = (FREE_HAND_SPEED_MPS * period_s / step.norm().max(1e-12)).min(1.0);
                let via = from + step * fraction;
                hand.via = Some(via);
                target_car.translation.vector = via;
                let error = via - sensed;
                hand.bias += error * HAND_INTEGRAL;
                let norm = hand.bias.norm();
                if norm > HAND_BIAS_MAX_M {
                    hand.bias *= HAND_BIAS_MAX_M / norm;
                }
            }
            // Zero unless the hand has been free and commanded: a run whose hands hold the rim
            // from the start sends them to their targets exactly.
            target_car.translation.vector += hand.bias;
            let target = self.pelvis_iso.inverse() * target_car;
            let solution = match track(
                &self.kinematics,
                &hand.chain,
                &self.posture,
                &target,
                &hand.q,
                config,
            ) {
                Ok(solution) => solution,
                Err(unreachable) => unreachable.best,
            };
            worst = worst.max(solution.residual_m);
            let moved = step_toward(
                &self.body,
                &hand.chain,
                &mut hand.q,
                &solution.q,
                period_s,
                &mut targets,
            );
            // A held hand moves with the wheel, which keeps it awake; a free one at rest falls
            // asleep and would not feel its new targets.
            if moved && hand.grasp.is_none() {
                for &link in &hand.links {
                    self.world.bodies[link].wake_up(true);
                }
            }
        }
        if !targets.is_empty() {
            self.body.set_targets(
                &mut self.world,
                &targets,
                DEFAULT_STIFFNESS,
                DEFAULT_DAMPING,
            );
        }
        worst
    }

    /// After a step (from time `t`): each held grasp's force read, and the grasps broken whose
    /// force stayed above the grip for the slip time; then the squeeze between the hands.
    pub(super) fn read_grasps(&mut self, t: f64) -> Vec<Slip> {
        let step = self.steps;
        let mut slips = Vec::new();
        for hand in self.hands.iter_mut() {
            let Some(grasp) = hand.grasp.as_mut() else {
                hand.force = None;
                continue;
            };
            let Some(joint) = self.world.impulse_joints.get(grasp.joint) else {
                hand.force = None;
                continue;
            };
            let force = super::impulse_joint_force(&self.world, joint, self.substep_s);
            hand.force = Some(force);
            let magnitude = force.length() as f64;
            if magnitude > self.grip_strength_n {
                // Over for the slip time: over at `since` and every step to `since + slip_time`.
                let since = *grasp.over_since.get_or_insert(step);
                if step + 1 - since >= self.slip_steps {
                    self.world.remove_impulse_joint(grasp.joint);
                    // Keeps the force of this step for the squeeze and the readings.
                    let on = grasp.on;
                    hand.grasp = None;
                    slips.push((hand.side, on, magnitude));
                }
            } else {
                grasp.over_since = None;
            }
        }
        self.squeeze_n = self.squeeze(&slips);
        let wheel_rad = self.wheel.angle_rad();
        let mut reported = Vec::with_capacity(slips.len());
        for (side, on, force_n) in slips {
            let held = match on {
                GraspedOn::Rim { on_wheel_rad } => Held::Rim {
                    rim_angle_rad: on_wheel_rad + wheel_rad,
                },
                GraspedOn::Handle(handle) => {
                    // A button nobody holds springs out.
                    if handle == Handle::HandbrakeGrip {
                        self.hold_handbrake_button(false);
                    }
                    Held::Handle(handle)
                }
            };
            reported.push(Slip {
                time_s: t,
                side,
                force_n,
                held,
            });
        }
        reported
    }

    /// The internal force between the hands through the rim over the last step, N: half the
    /// difference of their grasp forces along the line between their rim points (`None`
    /// unless both held the rim during the step). `slipped` are the grasps that broke at its
    /// end, with what they held.
    fn squeeze(&self, slipped: &[(Side, GraspedOn, f64)]) -> Option<f64> {
        let held = |side: Side| {
            let hand = self.hand(side);
            let on_wheel = hand.held_on_wheel_rad().or_else(|| {
                slipped.iter().find_map(|&(s, on, _)| match on {
                    GraspedOn::Rim { on_wheel_rad } if s == side => Some(on_wheel_rad),
                    _ => None,
                })
            })?;
            Some((on_wheel, hand.force?))
        };
        let ((a1, f1), (a2, f2)) = (held(Side::Left)?, held(Side::Right)?);
        let p1 = rim_point(&self.cockpit, a1 + self.wheel.angle_rad());
        let p2 = rim_point(&self.cockpit, a2 + self.wheel.angle_rad());
        let u = (p2 - p1).normalize();
        let u = Vector::new(u.x as Real, u.y as Real, u.z as Real);
        Some(0.5 * ((f1 - f2).dot(u) as f64).abs())
    }
}
