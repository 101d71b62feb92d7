//! Disturbances of the car body (`scenarios/disturbances/*.toml`), seeded and reproducible.
//!
//! The cockpit's base moves: heave, pitch and roll from a road profile of an ISO 8608 class
//! (A–E) driven over at a speed, plus sinusoid sweeps and single impulses (a pothole); and the
//! car accelerates: longitudinal and lateral profiles, felt inside the car as inertial loads
//! (an extra acceleration on every body, opposite to the car's). A [`Disturbance`] is the
//! whole time history, sampled at the physics rate, so a run can replay it exactly: the same
//! file and seed give the same samples, bit for bit.
//!
//! Model and its limits: each wheel's road height goes through a quarter-car suspension (a
//! sprung corner of the body on a spring and damper over an unsprung wheel on its tyre; by
//! default 1.3 Hz body bounce at 30 % damping, 11 Hz wheel hop, unsprung mass 12 % of the
//! sprung), or straight to the body with `suspension = "rigid"`. Heave is the mean of the four
//! body corners, pitch the front–rear difference over the wheelbase, roll the left–right
//! difference over the track; left and right tracks are independent profiles, the rear wheels
//! meet the front ones' road a wheelbase later. The corners are independent (no anti-roll
//! bar, no pitch–heave coupling beyond the geometry). Sweeps and impulses move the body
//! directly, as a shaker table would. The profile is synthesised as
//! a sum of cosines with seeded random phases whose amplitudes follow the class's displacement
//! PSD, G(n) = G(n0)·(n/n0)^−2 with n0 = 0.1 cycle/m, over 0.011–2.83 cycles/m.

use rand::{Rng, SeedableRng};
use serde::Deserialize;
use std::f64::consts::TAU;
use toml::Spanned;

/// One sample of the disturbance.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    /// Vertical displacement of the body, m.
    pub heave_m: f64,
    /// Pitch, rad (positive nose down).
    pub pitch_rad: f64,
    /// Roll, rad (positive right side down).
    pub roll_rad: f64,
    /// The car's longitudinal acceleration, m/s² (positive speeding up).
    pub longitudinal_mps2: f64,
    /// The car's lateral acceleration, m/s² (positive toward the left).
    pub lateral_mps2: f64,
}

/// A whole disturbance, sampled every `dt`.
#[derive(Clone, Debug, PartialEq)]
pub struct Disturbance {
    /// Time step of the samples, s.
    pub dt: f64,
    /// The samples, from t = 0.
    pub samples: Vec<Sample>,
}

impl Disturbance {
    /// The sample at time `t` (the last one after the end, a calm one before any).
    pub fn at(&self, t: f64) -> Sample {
        let idx = (t / self.dt).round().max(0.0) as usize;
        self.samples
            .get(idx)
            .or(self.samples.last())
            .copied()
            .unwrap_or_default()
    }
}

/// A disturbance file that cannot be used: `file:line:col: error: message`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DisturbanceError {
    /// The message.
    pub message: String,
}

impl std::fmt::Display for DisturbanceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for DisturbanceError {}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    duration_s: Spanned<f64>,
    road: Option<RawRoad>,
    #[serde(default)]
    sweep: Vec<RawSweep>,
    #[serde(default)]
    acceleration: Vec<RawAcceleration>,
    #[serde(default)]
    impulse: Vec<RawImpulse>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRoad {
    class: Spanned<String>,
    speed_mps: Spanned<f64>,
    wheelbase_m: f64,
    track_m: f64,
    #[serde(default)]
    suspension: Option<Spanned<String>>,
    #[serde(default)]
    body_hz: Option<Spanned<f64>>,
    #[serde(default)]
    body_damping_ratio: Option<Spanned<f64>>,
    #[serde(default)]
    wheel_hop_hz: Option<Spanned<f64>>,
    #[serde(default)]
    unsprung_ratio: Option<Spanned<f64>>,
}

/// A quarter car: the body's corner (sprung) on a spring and damper over the wheel
/// (unsprung) on its tyre, both per unit sprung mass.
#[derive(Clone, Copy)]
struct QuarterCar {
    /// Body bounce: ω_b² = k_s/m_s, 1/s².
    body_w2: f64,
    /// 2ζω_b = c_s/m_s, 1/s.
    body_c: f64,
    /// Wheel hop: ω_w² = k_t/m_u, 1/s².
    wheel_w2: f64,
    /// m_u/m_s.
    mass_ratio: f64,
}

impl QuarterCar {
    /// The body corner's height over a road height sequence sampled every `dt`, starting at
    /// rest on the first sample (semi-implicit Euler in ten substeps per sample).
    fn filter(&self, road: &[f64], dt: f64) -> Vec<f64> {
        let Some(&first) = road.first() else {
            return Vec::new();
        };
        let (mut zs, mut vs, mut zu, mut vu) = (first, 0.0, first, 0.0);
        let h = dt / 10.0;
        road.iter()
            .map(|&zr| {
                for _ in 0..10 {
                    let suspension = self.body_w2 * (zu - zs) + self.body_c * (vu - vs);
                    let tyre = self.wheel_w2 * self.mass_ratio * (zr - zu);
                    vs += h * suspension;
                    vu += h * (tyre - suspension) / self.mass_ratio;
                    zs += h * vs;
                    zu += h * vu;
                }
                zs
            })
            .collect()
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    axis: Spanned<String>,
    amplitude: f64,
    start_hz: Spanned<f64>,
    end_hz: f64,
    start_s: f64,
    end_s: Spanned<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAcceleration {
    axis: Spanned<String>,
    /// [time s, acceleration m/s²] points, linear in between.
    points: Spanned<Vec<[f64; 2]>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawImpulse {
    axis: Spanned<String>,
    time_s: f64,
    amplitude: f64,
    duration_s: Spanned<f64>,
}

/// ISO 8608 class → G(n0), m³ (the geometric mean of the class's range).
fn class_psd(class: &str) -> Option<f64> {
    let k = ["A", "B", "C", "D", "E"].iter().position(|c| *c == class)?;
    Some(16e-6 * 4f64.powi(k as i32))
}

#[derive(Clone, Copy, PartialEq)]
enum Axis {
    Heave,
    Pitch,
    Roll,
}

/// Parses a disturbance file and synthesises its samples at `dt` with `seed`.
pub fn parse_disturbance(
    path: &str,
    text: &str,
    seed: u64,
    dt: f64,
) -> Result<Disturbance, DisturbanceError> {
    let error_at = |offset: usize, message: String| DisturbanceError {
        message: crate::location::located(path, text, offset, &message),
    };
    let raw: RawFile = toml::from_str(text).map_err(|e| DisturbanceError {
        message: crate::location::toml_error(path, text, &e),
    })?;
    let duration = *raw.duration_s.get_ref();
    if !(duration.is_finite() && duration > 0.0 && duration <= 3600.0) {
        return Err(error_at(
            raw.duration_s.span().start,
            format!("`duration_s` is {duration}, expected a positive number of seconds up to 3600"),
        ));
    }
    let n = (duration / dt).round() as usize + 1;
    let mut samples = vec![Sample::default(); n];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    if let Some(road) = &raw.road {
        let g0 = class_psd(road.class.get_ref()).ok_or_else(|| {
            error_at(
                road.class.span().start,
                format!(
                    "unknown road class `{}`, expected one of A, B, C, D, E (ISO 8608)",
                    road.class.get_ref()
                ),
            )
        })?;
        let speed = *road.speed_mps.get_ref();
        if !(speed.is_finite() && speed > 0.0) {
            return Err(error_at(
                road.speed_mps.span().start,
                format!("`speed_mps` is {speed}, expected a positive speed"),
            ));
        }
        // Two independent tracks, 200 spatial frequencies each, log-spaced.
        let (n_lo, n_hi, count) = (0.011f64, 2.83f64, 200usize);
        let mut tracks = Vec::new();
        for _ in 0..2 {
            let mut components = Vec::with_capacity(count);
            for i in 0..count {
                let f0 = n_lo * (n_hi / n_lo).powf(i as f64 / count as f64);
                let f1 = n_lo * (n_hi / n_lo).powf((i + 1) as f64 / count as f64);
                let nf = (f0 * f1).sqrt();
                let psd = g0 * (nf / 0.1).powi(-2);
                let amplitude = (2.0 * psd * (f1 - f0)).sqrt();
                let phase = rng.random_range(0.0..TAU);
                components.push((nf, amplitude, phase));
            }
            tracks.push(components);
        }
        let height = |track: &[(f64, f64, f64)], x: f64| -> f64 {
            track
                .iter()
                .map(|&(nf, a, ph)| a * (TAU * nf * x + ph).cos())
                .sum()
        };
        let positive = |field: &str, value: &Option<Spanned<f64>>, default: f64| match value {
            None => Ok(default),
            Some(v) if v.get_ref().is_finite() && *v.get_ref() > 0.0 => Ok(*v.get_ref()),
            Some(v) => Err(error_at(
                v.span().start,
                format!(
                    "`road.{field}` is {}, expected a positive number",
                    v.get_ref()
                ),
            )),
        };
        let quarter_car = match road.suspension.as_ref().map(|s| (s.get_ref().as_str(), s)) {
            None | Some(("quarter_car", _)) => {
                let body_w = TAU * positive("body_hz", &road.body_hz, 1.3)?;
                let zeta = positive("body_damping_ratio", &road.body_damping_ratio, 0.3)?;
                let wheel_w = TAU * positive("wheel_hop_hz", &road.wheel_hop_hz, 11.0)?;
                Some(QuarterCar {
                    body_w2: body_w * body_w,
                    body_c: 2.0 * zeta * body_w,
                    wheel_w2: wheel_w * wheel_w,
                    mass_ratio: positive("unsprung_ratio", &road.unsprung_ratio, 0.12)?,
                })
            }
            Some(("rigid", _)) => None,
            Some((other, spanned)) => {
                return Err(error_at(
                    spanned.span().start,
                    format!("unknown suspension `{other}`, expected quarter_car or rigid"),
                ))
            }
        };
        let lag = road.wheelbase_m / speed;
        // The four wheels' road heights: front left, front right, rear left, rear right.
        let mut corners: [Vec<f64>; 4] = Default::default();
        for k in 0..samples.len() {
            let t = k as f64 * dt;
            let x_front = speed * t + road.wheelbase_m;
            let x_rear = speed * (t - lag) + road.wheelbase_m;
            corners[0].push(height(&tracks[0], x_front));
            corners[1].push(height(&tracks[1], x_front));
            corners[2].push(height(&tracks[0], x_rear));
            corners[3].push(height(&tracks[1], x_rear));
        }
        if let Some(quarter_car) = quarter_car {
            for corner in corners.iter_mut() {
                *corner = quarter_car.filter(corner, dt);
            }
        }
        for (k, sample) in samples.iter_mut().enumerate() {
            let (fl, fr, rl, rr) = (corners[0][k], corners[1][k], corners[2][k], corners[3][k]);
            sample.heave_m += 0.25 * (fl + fr + rl + rr);
            sample.pitch_rad += ((rl + rr) - (fl + fr)) * 0.5 / road.wheelbase_m;
            sample.roll_rad += ((fl + rl) - (fr + rr)) * 0.5 / road.track_m;
        }
    }
    let axis_of = |axis: &Spanned<String>| match axis.get_ref().as_str() {
        "heave" => Ok(Axis::Heave),
        "pitch" => Ok(Axis::Pitch),
        "roll" => Ok(Axis::Roll),
        other => Err(error_at(
            axis.span().start,
            format!("unknown axis `{other}`, expected heave, pitch or roll"),
        )),
    };
    let add = |sample: &mut Sample, axis: Axis, value: f64| match axis {
        Axis::Heave => sample.heave_m += value,
        Axis::Pitch => sample.pitch_rad += value,
        Axis::Roll => sample.roll_rad += value,
    };
    for sweep in &raw.sweep {
        let axis = axis_of(&sweep.axis)?;
        let (t0, t1) = (sweep.start_s, *sweep.end_s.get_ref());
        if t1.is_nan() || t1 <= t0 {
            return Err(error_at(
                sweep.end_s.span().start,
                format!("`end_s` is {t1}, expected after `start_s` ({t0})"),
            ));
        }
        let (f0, f1) = (*sweep.start_hz.get_ref(), sweep.end_hz);
        if f0.is_nan() || f1.is_nan() || f0 <= 0.0 || f1 <= 0.0 {
            return Err(error_at(
                sweep.start_hz.span().start,
                "sweep frequencies must be positive".into(),
            ));
        }
        for (k, sample) in samples.iter_mut().enumerate() {
            let t = k as f64 * dt;
            if t < t0 || t > t1 {
                continue;
            }
            // A linear chirp: the phase is the integral of the frequency.
            let tau = t - t0;
            let rate = (f1 - f0) / (t1 - t0);
            add(
                sample,
                axis,
                sweep.amplitude * (TAU * (f0 * tau + 0.5 * rate * tau * tau)).sin(),
            );
        }
    }
    for impulse in &raw.impulse {
        let axis = axis_of(&impulse.axis)?;
        let width = *impulse.duration_s.get_ref();
        if width.is_nan() || width <= 0.0 {
            return Err(error_at(
                impulse.duration_s.span().start,
                format!("`duration_s` is {width}, expected a positive duration"),
            ));
        }
        for (k, sample) in samples.iter_mut().enumerate() {
            let tau = k as f64 * dt - impulse.time_s;
            if (0.0..=width).contains(&tau) {
                // A smooth bump (half a cosine period down and back).
                add(
                    sample,
                    axis,
                    impulse.amplitude * 0.5 * (1.0 - (TAU * tau / width).cos()),
                );
            }
        }
    }
    for profile in &raw.acceleration {
        let points = profile.points.get_ref();
        if points.is_empty() || points.windows(2).any(|w| w[1][0] <= w[0][0]) {
            return Err(error_at(
                profile.points.span().start,
                "`points` must be [time, acceleration] pairs in increasing time".into(),
            ));
        }
        let lateral = match profile.axis.get_ref().as_str() {
            "longitudinal" => false,
            "lateral" => true,
            other => {
                return Err(error_at(
                    profile.axis.span().start,
                    format!("unknown axis `{other}`, expected longitudinal or lateral"),
                ))
            }
        };
        for (k, sample) in samples.iter_mut().enumerate() {
            let t = k as f64 * dt;
            let value = match points.iter().position(|p| p[0] > t) {
                Some(0) => points[0][1],
                Some(i) => {
                    let (a, b) = (points[i - 1], points[i]);
                    a[1] + (b[1] - a[1]) * (t - a[0]) / (b[0] - a[0])
                }
                None => points[points.len() - 1][1],
            };
            if lateral {
                sample.lateral_mps2 += value;
            } else {
                sample.longitudinal_mps2 += value;
            }
        }
    }
    Ok(Disturbance { dt, samples })
}

/// Reads a disturbance file and synthesises it.
pub fn load_disturbance(
    path: &std::path::Path,
    seed: u64,
    dt: f64,
) -> Result<Disturbance, DisturbanceError> {
    let text = std::fs::read_to_string(path).map_err(|e| DisturbanceError {
        message: format!(
            "{}: error: cannot read the disturbance file: {e}",
            path.display()
        ),
    })?;
    parse_disturbance(&path.display().to_string(), &text, seed, dt)
}
