//! Smooth motions: quintic (minimum-jerk when it starts and ends at rest) trajectories with
//! position, velocity and acceleration given at both ends, and the shortest duration a
//! distance allows under speed and acceleration limits.

use crate::plant::{LimbLimits, Vec3};

/// The peak speed of a rest-to-rest minimum-jerk move over distance d and duration T is
/// `1.875 d / T`.
const PEAK_SPEED_FACTOR: f64 = 1.875;
/// Its peak acceleration is `10 / √3 · d / T²` ≈ `5.774 d / T²`.
const PEAK_ACCEL_FACTOR: f64 = 5.773_502_691_896_258;

/// The shortest duration of a rest-to-rest minimum-jerk move over `distance` that keeps
/// within `limits`, s.
pub fn min_duration_s(distance: f64, limits: LimbLimits) -> f64 {
    let distance = distance.abs();
    let by_speed = PEAK_SPEED_FACTOR * distance / limits.max_speed_mps;
    let by_accel = (PEAK_ACCEL_FACTOR * distance / limits.max_accel_mps2).sqrt();
    by_speed.max(by_accel)
}

/// One coordinate's quintic polynomial over `0..=duration_s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quintic {
    c: [f64; 6],
    duration_s: f64,
}

/// A coordinate's value and its first two derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Position.
    pub p: f64,
    /// Velocity.
    pub v: f64,
    /// Acceleration.
    pub a: f64,
}

impl Quintic {
    /// From (p, v, a) at 0 to (p, v, a) at `duration_s` (a zero or negative duration is a
    /// jump to the end: the trajectory is the end state throughout).
    pub fn new(start: Sample, end: Sample, duration_s: f64) -> Quintic {
        if duration_s.is_nan() || duration_s <= 0.0 {
            return Quintic {
                c: [end.p, 0.0, 0.0, 0.0, 0.0, 0.0],
                duration_s: 0.0,
            };
        }
        let t = duration_s;
        let (p0, v0, a0, p1, v1, a1) = (start.p, start.v, start.a, end.p, end.v, end.a);
        let c3 = (20.0 * (p1 - p0) - (8.0 * v1 + 12.0 * v0) * t - (3.0 * a0 - a1) * t * t)
            / (2.0 * t.powi(3));
        let c4 = (30.0 * (p0 - p1) + (14.0 * v1 + 16.0 * v0) * t + (3.0 * a0 - 2.0 * a1) * t * t)
            / (2.0 * t.powi(4));
        let c5 = (12.0 * (p1 - p0) - 6.0 * (v1 + v0) * t - (a0 - a1) * t * t) / (2.0 * t.powi(5));
        Quintic {
            c: [p0, v0, 0.5 * a0, c3, c4, c5],
            duration_s: t,
        }
    }

    /// Rest to rest: minimum jerk.
    pub fn rest_to_rest(from: f64, to: f64, duration_s: f64) -> Quintic {
        let rest = |p| Sample { p, v: 0.0, a: 0.0 };
        Quintic::new(rest(from), rest(to), duration_s)
    }

    /// The duration, s.
    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }

    /// The value at `t` (clamped to the trajectory's span: before it the start, after it
    /// the end, at rest only if the end is).
    pub fn at(&self, t: f64) -> Sample {
        let t = t.clamp(0.0, self.duration_s);
        let c = &self.c;
        Sample {
            p: c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5])))),
            v: c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5]))),
            a: 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5])),
        }
    }
}

/// A point's quintic trajectory in the car frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointTrajectory {
    axes: [Quintic; 3],
}

/// A point's position, velocity and acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointSample {
    /// Position, m.
    pub position: Vec3,
    /// Velocity, m/s.
    pub velocity: Vec3,
    /// Acceleration, m/s².
    pub acceleration: Vec3,
}

impl PointTrajectory {
    /// From a state (position, velocity, acceleration) to rest at `to` over `duration_s`.
    pub fn to_rest(from: PointSample, to: Vec3, duration_s: f64) -> PointTrajectory {
        let axis = |p0: f64, v0: f64, a0: f64, p1: f64| {
            Quintic::new(
                Sample {
                    p: p0,
                    v: v0,
                    a: a0,
                },
                Sample {
                    p: p1,
                    v: 0.0,
                    a: 0.0,
                },
                duration_s,
            )
        };
        let (f, v, a) = (from.position, from.velocity, from.acceleration);
        PointTrajectory {
            axes: [
                axis(f.x, v.x, a.x, to.x),
                axis(f.y, v.y, a.y, to.y),
                axis(f.z, v.z, a.z, to.z),
            ],
        }
    }

    /// The duration, s.
    pub fn duration_s(&self) -> f64 {
        self.axes[0].duration_s()
    }

    /// From a state to rest at `to`, over at least `duration_s` and long enough that the
    /// planned speed and acceleration stay within `limits`. [`min_duration_s`] is exact for a
    /// start at rest; a start in motion (a grab right after a release) can need longer, so the
    /// duration is stretched by the planned peaks' excess, sampled, a few times over. A start
    /// that already exceeds the limits keeps the longest duration tried.
    pub fn to_rest_within(
        from: PointSample,
        to: Vec3,
        duration_s: f64,
        limits: LimbLimits,
    ) -> PointTrajectory {
        const SAMPLES: usize = 64;
        const ROUNDS: usize = 6;
        let mut duration_s = duration_s;
        let mut trajectory = PointTrajectory::to_rest(from, to, duration_s);
        for _ in 0..ROUNDS {
            let (mut speed, mut accel) = (0.0f64, 0.0f64);
            for i in 1..SAMPLES {
                let s = trajectory.at(duration_s * i as f64 / SAMPLES as f64);
                speed = speed.max(s.velocity.norm());
                accel = accel.max(s.acceleration.norm());
            }
            let stretch =
                (speed / limits.max_speed_mps).max((accel / limits.max_accel_mps2).sqrt());
            // NaN (a NaN state) stretches nothing either.
            if stretch.partial_cmp(&1.0) != Some(std::cmp::Ordering::Greater) {
                break;
            }
            // A little more than the excess: the peaks move as the duration grows.
            duration_s *= stretch * 1.02;
            trajectory = PointTrajectory::to_rest(from, to, duration_s);
        }
        trajectory
    }

    /// The state at `t`.
    pub fn at(&self, t: f64) -> PointSample {
        let [x, y, z] = self.axes.map(|q| q.at(t));
        PointSample {
            position: Vec3::new(x.p, y.p, z.p),
            velocity: Vec3::new(x.v, y.v, z.v),
            acceleration: Vec3::new(x.a, y.a, z.a),
        }
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn a_quintic_meets_its_boundary_conditions() {
        let start = Sample {
            p: 0.3,
            v: -0.2,
            a: 1.5,
        };
        let end = Sample {
            p: -0.4,
            v: 0.1,
            a: -0.5,
        };
        let q = Quintic::new(start, end, 1.3);
        for (got, want) in [(q.at(0.0), start), (q.at(1.3), end)] {
            assert!((got.p - want.p).abs() < 1e-12, "{got:?} {want:?}");
            assert!((got.v - want.v).abs() < 1e-12, "{got:?} {want:?}");
            assert!((got.a - want.a).abs() < 1e-12, "{got:?} {want:?}");
        }
    }

    #[test]
    fn min_duration_keeps_the_peaks_within_the_limits() {
        let limits = LimbLimits {
            max_speed_mps: 0.5,
            max_accel_mps2: 3.0,
        };
        for distance in [0.001, 0.05, 0.3, 1.2] {
            let t = min_duration_s(distance, limits);
            let q = Quintic::rest_to_rest(0.0, distance, t);
            let (mut v, mut a) = (0.0f64, 0.0f64);
            for i in 0..=10_000 {
                let s = q.at(t * i as f64 / 10_000.0);
                v = v.max(s.v.abs());
                a = a.max(s.a.abs());
            }
            assert!(v <= limits.max_speed_mps * (1.0 + 1e-9), "{distance}: {v}");
            assert!(a <= limits.max_accel_mps2 * (1.0 + 1e-6), "{distance}: {a}");
            // And one of them is reached: the duration is the shortest.
            assert!(
                v >= limits.max_speed_mps * 0.999 || a >= limits.max_accel_mps2 * 0.999,
                "{distance}: {v} {a}"
            );
        }
    }
}
