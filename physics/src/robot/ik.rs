//! Inverse kinematics for a tool frame: damped least squares on a chain of revolute joints.
//!
//! Written on our f64 [`Kinematics`] rather than Rapier's multibody IK, which works on the whole
//! multibody, targets link frames (not a tool point such as the grasping frame) and ignores
//! joint limits. Here: a chain from a chosen first joint to a tool link, warm-started from the
//! caller's values, clamped to the joint limits at every iteration, position or full pose,
//! returning the residual; a target it cannot reach is an error carrying the best attempt.
//! Damping 0.05 (Rapier's default of 1.0 is far too high for arm-sized chains: see the notes).

use super::kinematics::{JointKind, Kinematics};
use rapier3d::na::{DMatrix, DVector, Isometry3, Vector3};
use std::collections::HashMap;

/// The revolute joints from a first joint down to a tool link.
#[derive(Clone, Debug)]
pub struct Chain {
    joints: Vec<usize>,
    /// Every joint from the first one down to the tip link, fixed ones included, root first:
    /// what forward kinematics walks along the chain.
    path: Vec<usize>,
    names: Vec<String>,
    limits: Vec<(f64, f64)>,
}

impl Chain {
    /// The chain's joint names, root first.
    pub fn joint_names(&self) -> &[String] {
        &self.names
    }

    /// Number of joints.
    pub fn len(&self) -> usize {
        self.joints.len()
    }

    /// Whether it has no joint.
    pub fn is_empty(&self) -> bool {
        self.joints.is_empty()
    }

    /// The joint limits, in order.
    pub fn limits(&self) -> &[(f64, f64)] {
        &self.limits
    }

    /// The tip link's pose in the root frame with the chain's joints at `q` (in chain order)
    /// and every other joint at its value in `others`.
    pub fn tip_pose(
        &self,
        kinematics: &Kinematics,
        others: &HashMap<String, f64>,
        q: &[f64],
    ) -> Isometry3<f64> {
        let mut frames = vec![Isometry3::identity(); self.len()];
        self.walk(
            kinematics,
            &self.base_pose(kinematics, others),
            q,
            &mut frames,
        )
    }

    /// The pose of the link the chain hangs from (which does not move with the chain).
    fn base_pose(&self, kinematics: &Kinematics, others: &HashMap<String, f64>) -> Isometry3<f64> {
        match self.path.first() {
            Some(&first) => kinematics.poses(others)[kinematics.joints()[first].parent],
            None => Isometry3::identity(),
        }
    }

    /// Walks the chain from its base at joint values `q`: each revolute joint's child frame goes
    /// into `frames`, the tip's pose is returned. The same products in the same order as
    /// [`Kinematics::poses`], so the results are bit-identical to the whole tree's.
    fn walk(
        &self,
        kinematics: &Kinematics,
        base: &Isometry3<f64>,
        q: &[f64],
        frames: &mut [Isometry3<f64>],
    ) -> Isometry3<f64> {
        let mut frame = *base;
        let mut col = 0;
        for &idx in &self.path {
            let joint = &kinematics.joints()[idx];
            frame *= joint.origin;
            if matches!(joint.kind, JointKind::Revolute { .. }) {
                frame *= Isometry3::from_parts(
                    rapier3d::na::Translation3::identity(),
                    rapier3d::na::UnitQuaternion::from_axis_angle(&joint.axis, q[col]),
                );
                frames[col] = frame;
                col += 1;
            }
        }
        frame
    }
}

/// Why [`Kinematics::chain`] found no chain.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ChainError {
    /// The robot has no link of this name.
    NoLink {
        /// The tip link asked for.
        link: String,
    },
    /// The joint is not on the way from the root down to the link (the robot may have no such
    /// joint at all).
    NotAbove {
        /// The first joint asked for.
        joint: String,
        /// The tip link asked for.
        link: String,
    },
}

impl std::fmt::Display for ChainError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ChainError::NoLink { link } => write!(f, "no link `{link}` in the robot"),
            ChainError::NotAbove { joint, link } => {
                write!(f, "joint `{joint}` is not above link `{link}`")
            }
        }
    }
}

impl std::error::Error for ChainError {}

impl Kinematics {
    /// The chain of revolute joints from `first_joint` down to `tip_link`.
    pub fn chain(&self, first_joint: &str, tip_link: &str) -> Result<Chain, ChainError> {
        let tip = self.link(tip_link).ok_or_else(|| ChainError::NoLink {
            link: tip_link.to_string(),
        })?;
        let mut joints = Vec::new();
        let mut path = Vec::new();
        let mut link = tip;
        loop {
            let Some(idx) = self.joints().iter().position(|j| j.child == link) else {
                return Err(ChainError::NotAbove {
                    joint: first_joint.to_string(),
                    link: tip_link.to_string(),
                });
            };
            let joint = &self.joints()[idx];
            path.push(idx);
            if matches!(joint.kind, JointKind::Revolute { .. }) {
                joints.push(idx);
            }
            if joint.name == first_joint {
                break;
            }
            link = joint.parent;
        }
        joints.reverse();
        path.reverse();
        let names = joints
            .iter()
            .map(|&j| self.joints()[j].name.clone())
            .collect();
        let limits = joints
            .iter()
            .map(|&j| match self.joints()[j].kind {
                JointKind::Revolute { lower, upper } => (lower, upper),
                JointKind::Fixed => (0.0, 0.0),
            })
            .collect();
        Ok(Chain {
            joints,
            path,
            names,
            limits,
        })
    }
}

/// Options of the solver.
#[derive(Clone, Copy, Debug)]
pub struct IkConfig {
    /// Damping λ of the least squares (rad-equivalent).
    pub damping: f64,
    /// Most iterations.
    pub max_iters: usize,
    /// Stop when the position error is below this, m.
    pub tolerance_m: f64,
    /// Stop when the orientation error is below this, rad (full-pose targets).
    pub tolerance_rad: f64,
    /// Weight of orientation error against position error, m/rad; 0 solves position only.
    pub orientation_weight: f64,
    /// A result whose position residual is above this is an error, m.
    pub reach_tolerance_m: f64,
}

impl Default for IkConfig {
    fn default() -> IkConfig {
        IkConfig {
            damping: 0.05,
            max_iters: 200,
            tolerance_m: 1e-5,
            tolerance_rad: 1e-4,
            orientation_weight: 0.0,
            reach_tolerance_m: 1e-3,
        }
    }
}

impl IkConfig {
    /// The settings of a limb tracking its target at the control rate (see [`track`]): the
    /// defaults with at most [`TRACKING_MAX_ITERS`] iterations a period.
    pub fn tracking() -> IkConfig {
        IkConfig {
            max_iters: TRACKING_MAX_ITERS,
            ..IkConfig::default()
        }
    }
}

/// The most iterations a tracking solve makes in one control period. Its warm start is last
/// period's solution and its target moved a few millimetres since, which a handful of
/// iterations close; a target out of reach would otherwise take every iteration of every
/// period, and the next period's solve goes on from where this one stopped.
pub const TRACKING_MAX_ITERS: usize = 25;

/// A solution: the chain's joint values and how far from the target they leave the tool.
#[derive(Clone, Debug, PartialEq)]
pub struct IkSolution {
    /// Joint values, in chain order, within their limits.
    pub q: Vec<f64>,
    /// Position residual, m.
    pub residual_m: f64,
    /// Orientation residual, rad (0 when solving position only).
    pub residual_rad: f64,
    /// Iterations used.
    pub iterations: usize,
}

/// The target could not be reached within the reach tolerance; `best` is the closest pose
/// found (within limits), with its residual.
#[derive(Clone, Debug, PartialEq)]
pub struct Unreachable {
    /// The best attempt.
    pub best: IkSolution,
}

impl std::fmt::Display for Unreachable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "target unreachable: the best pose within the joint limits stays {:.4} m away",
            self.best.residual_m
        )
    }
}

impl std::error::Error for Unreachable {}

/// Solves for the chain so that its tool link reaches `target` (its position, and with an
/// orientation weight its orientation too). `others` holds the values of joints outside the
/// chain (torso, other arm); `warm` starts the chain (missing values: zero, clamped). If the
/// warm start fails (a singular start such as the straight arm at zero can stall), the solve is
/// tried once more from the middle of every joint's range, and the better result is kept.
pub fn solve(
    kinematics: &Kinematics,
    chain: &Chain,
    others: &HashMap<String, f64>,
    target: &Isometry3<f64>,
    warm: &[f64],
    config: &IkConfig,
) -> Result<IkSolution, Unreachable> {
    // The chain's base does not move with the chain: placed once for both attempts.
    let base = chain.base_pose(kinematics, others);
    match solve_from(kinematics, chain, &base, target, warm, config) {
        Ok(solution) => Ok(solution),
        Err(first) => {
            let middle: Vec<f64> = chain
                .limits
                .iter()
                .map(|&(lo, hi)| 0.5 * (lo + hi))
                .collect();
            match solve_from(kinematics, chain, &base, target, &middle, config) {
                Ok(mut solution) => {
                    solution.iterations += first.best.iterations.max(config.max_iters);
                    Ok(solution)
                }
                Err(second) if second.best.residual_m < first.best.residual_m => Err(second),
                Err(_) => Err(first),
            }
        }
    }
}

/// Like [`solve`], from the warm start only, for a limb tracking a moving target at the
/// control rate: its warm start is the last period's solution, a pose near the new target and
/// not a singular one, so [`solve`]'s second attempt from mid-range would only double the work
/// spent on a target out of reach (a foot pressing into a pad at its stop: measured, a fifth of
/// a physics run's time went to such second attempts). A target out of reach gives the best pose
/// found, which the next period's solve starts from.
pub fn track(
    kinematics: &Kinematics,
    chain: &Chain,
    others: &HashMap<String, f64>,
    target: &Isometry3<f64>,
    warm: &[f64],
    config: &IkConfig,
) -> Result<IkSolution, Unreachable> {
    let base = chain.base_pose(kinematics, others);
    solve_from(kinematics, chain, &base, target, warm, config)
}

fn solve_from(
    kinematics: &Kinematics,
    chain: &Chain,
    base: &Isometry3<f64>,
    target: &Isometry3<f64>,
    warm: &[f64],
    config: &IkConfig,
) -> Result<IkSolution, Unreachable> {
    let n = chain.len();
    let mut q: Vec<f64> = (0..n)
        .map(|i| {
            let (lo, hi) = chain.limits[i];
            warm.get(i).copied().unwrap_or(0.0).clamp(lo, hi)
        })
        .collect();
    let rows = if config.orientation_weight > 0.0 {
        6
    } else {
        3
    };
    // Each chain joint's child frame, filled by every iteration's walk.
    let mut frames: Vec<Isometry3<f64>> = vec![Isometry3::identity(); n];
    let mut best = IkSolution {
        q: q.clone(),
        residual_m: f64::INFINITY,
        residual_rad: 0.0,
        iterations: 0,
    };
    for iteration in 0..=config.max_iters {
        let tool = chain.walk(kinematics, base, &q, &mut frames);
        let position_error: Vector3<f64> = target.translation.vector - tool.translation.vector;
        let rotation_error: Vector3<f64> =
            (target.rotation * tool.rotation.inverse()).scaled_axis();
        let residual_m = position_error.norm();
        let residual_rad = if rows == 6 {
            rotation_error.norm()
        } else {
            0.0
        };
        if residual_m < best.residual_m {
            best = IkSolution {
                q: q.clone(),
                residual_m,
                residual_rad,
                iterations: iteration,
            };
        }
        if residual_m < config.tolerance_m && residual_rad < config.tolerance_rad {
            break;
        }
        if iteration == config.max_iters {
            break;
        }
        // Geometric Jacobian of the tool point (and frame) over the chain's joints.
        let mut jacobian = DMatrix::<f64>::zeros(rows, n);
        for (col, &joint_idx) in chain.joints.iter().enumerate() {
            let joint = &kinematics.joints()[joint_idx];
            let frame = frames[col];
            let axis = frame.rotation * joint.axis.into_inner();
            let lever = tool.translation.vector - frame.translation.vector;
            let linear = axis.cross(&lever);
            for r in 0..3 {
                jacobian[(r, col)] = linear[r];
            }
            if rows == 6 {
                for r in 0..3 {
                    jacobian[(3 + r, col)] = axis[r] * config.orientation_weight;
                }
            }
        }
        let mut error = DVector::<f64>::zeros(rows);
        for r in 0..3 {
            error[r] = position_error[r];
            if rows == 6 {
                error[3 + r] = rotation_error[r] * config.orientation_weight;
            }
        }
        let jjt = &jacobian * jacobian.transpose()
            + DMatrix::<f64>::identity(rows, rows) * (config.damping * config.damping);
        let Some(solved) = jjt.lu().solve(&error) else {
            break;
        };
        let step = jacobian.transpose() * solved;
        for i in 0..n {
            let (lo, hi) = chain.limits[i];
            q[i] = (q[i] + step[i]).clamp(lo, hi);
        }
    }
    if best.residual_m <= config.reach_tolerance_m {
        Ok(best)
    } else {
        Err(Unreachable { best })
    }
}
