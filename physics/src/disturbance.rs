//! Disturbances of the car body (`scenarios/disturbances/*.toml`), seeded and reproducible.
//!
//! The cockpit's base moves: heave, pitch and roll from a road profile of an ISO 8608 class
//! (A–E) driven over at a speed, with road features (potholes, bumps) on it, plus sinusoid
//! sweeps and single impulses as a shaker table would make; and the car accelerates:
//! longitudinal and lateral profiles, felt inside the car as inertial loads (an extra
//! acceleration on every body, opposite to the car's). A [`Disturbance`] is sampled at the
//! physics rate lazily, as far as a run asks for it (never the whole file's duration up
//! front); the same file and seed give the same samples, bit for bit.
//!
//! Model and its limits: each wheel's road height goes through a quarter-car suspension (a
//! sprung corner of the body on a spring and damper over an unsprung wheel on its tyre; by
//! default 1.3 Hz body bounce at 30 % damping, 11 Hz wheel hop, unsprung mass 12 % of the
//! sprung), or straight to the body with `suspension = "rigid"`. Heave is the mean of the four
//! body corners, pitch the front–rear difference over the wheelbase, roll the left–right
//! difference over the track; left and right tracks are independent profiles, the rear wheels
//! meet the front ones' road (and its features) a wheelbase later. The corners are independent
//! (no anti-roll bar, no pitch–heave coupling beyond the geometry). Sweeps and impulses move
//! the body directly; a sweep fades in and out over raised-cosine ramps, so the body starts
//! and ends it at rest. The roughness is synthesised as a sum of cosines with seeded random
//! phases whose amplitudes follow the class's displacement PSD, G(n) = G(n0)·(n/n0)^−2 with
//! n0 = 0.1 cycle/m, over 0.011–2.83 cycles/m.
//!
//! Past `duration_s` the disturbance holds its last sample (the body stops dead, which the
//! car-frame loads would feel as a jolt): a run must not be longer, and `chauffeur sim`
//! refuses one that is. Every field, unit and range: `docs/disturbance-file.md`.

use crate::diagnostic::Code;
use crate::location::{r, range_named, Range};
use rand::SeedableRng;
use serde::Deserialize;
use std::f64::consts::{PI, TAU};
use std::sync::{Mutex, MutexGuard};
use toml::Spanned;

/// A byte range of the file.
type SpanRange = std::ops::Range<usize>;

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

/// What each number of a disturbance file must be: the one place the checks and
/// `docs/disturbance-file.md` take their ranges from. Amplitudes are per axis: heave in m,
/// pitch and roll in rad.
pub(crate) const RANGES: &[(&str, Range)] = &[
    ("duration_s", r("a duration", 0.001, MAX_DURATION_S, "s")),
    ("road.speed_mps", r("a speed", 0.1, 70.0, "m/s")),
    ("road.wheelbase_m", r("a wheelbase", 0.5, 8.0, "m")),
    ("road.track_m", r("a track", 0.5, 3.0, "m")),
    ("road.body_hz", r("a frequency", 0.3, 5.0, "Hz")),
    (
        "road.body_damping_ratio",
        r("a damping ratio", 0.05, 2.0, ""),
    ),
    ("road.wheel_hop_hz", r("a frequency", 3.0, 30.0, "Hz")),
    ("road.unsprung_ratio", r("a mass ratio", 0.03, 0.5, "")),
    ("road.feature.time_s", r("a time", 0.0, MAX_DURATION_S, "s")),
    ("road.feature.length_m", r("a length", 0.05, 50.0, "m")),
    ("road.feature.height_m", r("a height", -0.3, 0.3, "m")),
    (
        "sweep.amplitude (heave)",
        r("a displacement", -0.2, 0.2, "m"),
    ),
    (
        "sweep.amplitude (pitch, roll)",
        r("an angle", -0.2, 0.2, "rad"),
    ),
    ("sweep.start_hz", r("a frequency", 0.01, 50.0, "Hz")),
    ("sweep.end_hz", r("a frequency", 0.01, 50.0, "Hz")),
    ("sweep.start_s", r("a time", 0.0, MAX_DURATION_S, "s")),
    ("sweep.end_s", r("a time", 0.0, MAX_DURATION_S, "s")),
    ("sweep.ramp_s", r("a duration", 0.01, MAX_DURATION_S, "s")),
    ("impulse.time_s", r("a time", 0.0, MAX_DURATION_S, "s")),
    (
        "impulse.amplitude (heave)",
        r("a displacement", -0.2, 0.2, "m"),
    ),
    (
        "impulse.amplitude (pitch, roll)",
        r("an angle", -0.2, 0.2, "rad"),
    ),
    ("impulse.duration_s", r("a duration", 0.005, 10.0, "s")),
    (
        "acceleration.points time",
        r("a time", 0.0, MAX_DURATION_S, "s"),
    ),
    (
        "acceleration.points value",
        r("an acceleration", -30.0, 30.0, "m/s²"),
    ),
];

/// The longest disturbance, s (an hour at 1 kHz is 3.6 million samples).
pub const MAX_DURATION_S: f64 = 3600.0;

/// The most entries of each array table (`[[sweep]]`, `[[impulse]]`, `[[acceleration]]`,
/// `[[road.feature]]`): every sample sums them all.
pub const MAX_ENTRIES: usize = 100;

/// The most points of one acceleration profile.
pub const MAX_POINTS: usize = 10_000;

/// The default length of a sweep's fade-in and fade-out: 1 s, or a quarter of the sweep if
/// that is shorter.
const DEFAULT_RAMP_S: f64 = 1.0;

/// The named range of [`RANGES`] (none: a name missing from it accepts nothing).
fn range(name: &str) -> Range {
    range_named(RANGES, name)
}

crate::location::file_error! {
    /// A disturbance file that cannot be used: shown as `file:line:col: error: message`
    /// (docs/design.md §3), rendered with its code (`P000`, `P010`–`P013`) and source snippet.
    DisturbanceError
}

type Number = Spanned<toml::Value>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    duration_s: Number,
    road: Option<RawRoad>,
    #[serde(default)]
    sweep: Option<Spanned<Vec<RawSweep>>>,
    #[serde(default)]
    acceleration: Option<Spanned<Vec<RawAcceleration>>>,
    #[serde(default)]
    impulse: Option<Spanned<Vec<RawImpulse>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRoad {
    #[serde(default)]
    class: Option<Spanned<String>>,
    speed_mps: Number,
    wheelbase_m: Number,
    track_m: Number,
    #[serde(default)]
    suspension: Option<Spanned<String>>,
    #[serde(default)]
    body_hz: Option<Number>,
    #[serde(default)]
    body_damping_ratio: Option<Number>,
    #[serde(default)]
    wheel_hop_hz: Option<Number>,
    #[serde(default)]
    unsprung_ratio: Option<Number>,
    #[serde(default)]
    feature: Option<Spanned<Vec<RawFeature>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFeature {
    time_s: Number,
    length_m: Number,
    height_m: Number,
    side: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    axis: Spanned<String>,
    amplitude: Number,
    start_hz: Number,
    end_hz: Number,
    start_s: Number,
    end_s: Number,
    #[serde(default)]
    ramp_s: Option<Number>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAcceleration {
    axis: Spanned<String>,
    /// [time s, acceleration m/s²] points, linear in between.
    points: Number,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawImpulse {
    axis: Spanned<String>,
    time_s: Number,
    amplitude: Number,
    duration_s: Number,
}

/// A quarter car: the body's corner (sprung) on a spring and damper over the wheel
/// (unsprung) on its tyre, both per unit sprung mass.
#[derive(Clone, Copy, Debug, PartialEq)]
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

/// One corner's quarter car now: body and wheel heights and speeds.
#[derive(Clone, Copy, Debug, Default)]
struct CornerState {
    zs: f64,
    vs: f64,
    zu: f64,
    vu: f64,
}

impl QuarterCar {
    /// The state at rest on road height `z`.
    fn at_rest(z: f64) -> CornerState {
        CornerState {
            zs: z,
            vs: 0.0,
            zu: z,
            vu: 0.0,
        }
    }

    /// One sample `dt` over road height `zr` (semi-implicit Euler in ten substeps); the body
    /// corner's height after it.
    fn advance(&self, state: &mut CornerState, zr: f64, dt: f64) -> f64 {
        let h = dt / 10.0;
        let CornerState {
            mut zs,
            mut vs,
            mut zu,
            mut vu,
        } = *state;
        for _ in 0..10 {
            let suspension = self.body_w2 * (zu - zs) + self.body_c * (vu - vs);
            let tyre = self.wheel_w2 * self.mass_ratio * (zr - zu);
            vs += h * suspension;
            vu += h * (tyre - suspension) / self.mass_ratio;
            zs += h * vs;
            zu += h * vu;
        }
        *state = CornerState { zs, vs, zu, vu };
        zs
    }
}

/// Which wheels a road feature is under.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Side {
    Left,
    Right,
    Both,
}

/// A pothole (negative height) or a bump across the road: a raised-cosine dip or hump.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Feature {
    /// Where it starts along the road, m (the front axle starts at the wheelbase).
    start_m: f64,
    length_m: f64,
    height_m: f64,
    side: Side,
}

/// The road: roughness of two tracks, features, how it is driven and what carries the body.
#[derive(Clone, Debug, PartialEq)]
struct Road {
    /// Each track's (spatial frequency cycles/m, amplitude m, phase rad); empty for a smooth
    /// road.
    tracks: [Vec<(f64, f64, f64)>; 2],
    features: Vec<Feature>,
    speed_mps: f64,
    wheelbase_m: f64,
    track_m: f64,
    suspension: Option<QuarterCar>,
}

impl Road {
    /// A track's height at distance `x` along the road (0 left, 1 right).
    #[cfg(test)]
    fn height(&self, track: usize, x: f64) -> f64 {
        let rough: f64 = self.tracks[track]
            .iter()
            .map(|&(nf, a, ph)| a * (TAU * nf * x + ph).cos())
            .sum();
        rough + self.features_height(track, x)
    }

    /// The features' part of a track's height at distance `x`.
    fn features_height(&self, track: usize, x: f64) -> f64 {
        let mut z = 0.0;
        for f in &self.features {
            let on_track = match f.side {
                Side::Both => true,
                Side::Left => track == 0,
                Side::Right => track == 1,
            };
            let u = (x - f.start_m) / f.length_m;
            if on_track && (0.0..=1.0).contains(&u) {
                z += f.height_m * 0.5 * (1.0 - (TAU * u).cos());
            }
        }
        z
    }

    /// Where the four wheels are along the road at time `t`, m: front left, front right, rear
    /// left, rear right.
    fn wheel_distances(&self, t: f64) -> [f64; 4] {
        let lag = self.wheelbase_m / self.speed_mps;
        let x_front = self.speed_mps * t + self.wheelbase_m;
        let x_rear = self.speed_mps * (t - lag) + self.wheelbase_m;
        [x_front, x_front, x_rear, x_rear]
    }

    /// The four wheels' road heights at sample `k` (time `k × dt`): front left, front right,
    /// rear left, rear right. The roughness comes from `phasors`, advanced to `k`.
    fn under_wheels(&self, k: usize, dt: f64, phasors: &mut RoughPhasors) -> [f64; 4] {
        let x = self.wheel_distances(k as f64 * dt);
        phasors.advance_to(self, k, dt);
        std::array::from_fn(|corner| {
            let track = corner % 2;
            phasors.rough(self, corner) + self.features_height(track, x[corner])
        })
    }
}

/// Samples between two exact evaluations of the roughness phasors (see [`RoughPhasors`]).
const PHASOR_RESYNC: usize = 256;

/// Each wheel's roughness harmonics as unit phasors `exp(i(2π·n·x + φ))` at one sample. The
/// car drives at a constant speed, so every harmonic's phase grows by the same angle each
/// sample: a phasor is advanced by one complex multiplication where a cosine was computed (the
/// 4 × 200 cosines of a sample were 8 % of a closed-loop physics run, measured with `perf`).
/// They are evaluated exactly every [`PHASOR_RESYNC`] samples, so rounding cannot build up
/// (between two, the heights agree with the cosines' to about 1e-15 of the amplitude).
#[derive(Debug, Default)]
struct RoughPhasors {
    /// The sample they are at; `None` before the first.
    at: Option<usize>,
    /// Per wheel (front left, front right, rear left, rear right), per harmonic: cos, sin.
    z: [Vec<(f64, f64)>; 4],
    /// Per track, per harmonic: the rotation of one sample, cos, sin.
    step: [Vec<(f64, f64)>; 2],
}

impl RoughPhasors {
    fn advance_to(&mut self, road: &Road, k: usize, dt: f64) {
        let exact = match self.at {
            Some(at) if at + 1 == k && !k.is_multiple_of(PHASOR_RESYNC) => false,
            Some(at) if at == k => return,
            _ => true,
        };
        if exact {
            let x = road.wheel_distances(k as f64 * dt);
            for (corner, z) in self.z.iter_mut().enumerate() {
                *z = road.tracks[corner % 2]
                    .iter()
                    .map(|&(nf, _, ph)| {
                        let (s, c) = (TAU * nf * x[corner] + ph).sin_cos();
                        (c, s)
                    })
                    .collect();
            }
            for (track, step) in self.step.iter_mut().enumerate() {
                *step = road.tracks[track]
                    .iter()
                    .map(|&(nf, _, _)| {
                        let (s, c) = (TAU * nf * road.speed_mps * dt).sin_cos();
                        (c, s)
                    })
                    .collect();
            }
        } else {
            for (corner, z) in self.z.iter_mut().enumerate() {
                for (z, &(rc, rs)) in z.iter_mut().zip(&self.step[corner % 2]) {
                    *z = (z.0 * rc - z.1 * rs, z.0 * rs + z.1 * rc);
                }
            }
        }
        self.at = Some(k);
    }

    /// A wheel's roughness height at the sample the phasors are at, m.
    fn rough(&self, road: &Road, corner: usize) -> f64 {
        road.tracks[corner % 2]
            .iter()
            .zip(&self.z[corner])
            .map(|(&(_, a, _), &(c, _))| a * c)
            .sum()
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Axis {
    Heave,
    Pitch,
    Roll,
}

/// A linear chirp faded in and out over raised-cosine ramps.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Sweep {
    axis: Axis,
    amplitude: f64,
    start_hz: f64,
    end_hz: f64,
    start_s: f64,
    end_s: f64,
    ramp_s: f64,
}

impl Sweep {
    fn at(&self, t: f64) -> f64 {
        if t < self.start_s || t > self.end_s {
            return 0.0;
        }
        let tau = t - self.start_s;
        let rate = (self.end_hz - self.start_hz) / (self.end_s - self.start_s);
        // The envelope and its slope are zero at both ends: the body starts and ends at rest.
        let edge = tau.min(self.end_s - t);
        let envelope = if edge < self.ramp_s {
            0.5 * (1.0 - (PI * edge / self.ramp_s).cos())
        } else {
            1.0
        };
        // A linear chirp: the phase is the integral of the frequency.
        envelope * self.amplitude * (TAU * (self.start_hz * tau + 0.5 * rate * tau * tau)).sin()
    }
}

/// A smooth bump on one axis (half a cosine period down and back).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Impulse {
    axis: Axis,
    time_s: f64,
    amplitude: f64,
    duration_s: f64,
}

/// A piecewise-linear acceleration profile, held at its first and last points outside them.
#[derive(Clone, Debug, PartialEq)]
struct Profile {
    lateral: bool,
    points: Vec<[f64; 2]>,
}

impl Profile {
    fn at(&self, t: f64) -> f64 {
        let points = &self.points;
        match points.partition_point(|p| p[0] <= t) {
            0 => points[0][1],
            i if i == points.len() => points[i - 1][1],
            i => {
                let (a, b) = (points[i - 1], points[i]);
                a[1] + (b[1] - a[1]) * (t - a[0]) / (b[0] - a[0])
            }
        }
    }
}

/// The samples computed so far, from t = 0, and the quarter cars' states after the last.
#[derive(Debug, Default)]
struct SampleCache {
    states: [CornerState; 4],
    phasors: RoughPhasors,
    samples: Vec<Sample>,
}

/// A whole disturbance, sampled every `dt` on demand.
#[derive(Debug)]
pub struct Disturbance {
    /// Time step of the samples, s.
    pub dt: f64,
    duration_s: f64,
    road: Option<Road>,
    sweeps: Vec<Sweep>,
    impulses: Vec<Impulse>,
    profiles: Vec<Profile>,
    /// The suspension's state is a running integration: samples are computed in order, as far
    /// as asked, and kept.
    cache: Mutex<SampleCache>,
}

impl Clone for Disturbance {
    fn clone(&self) -> Disturbance {
        Disturbance {
            dt: self.dt,
            duration_s: self.duration_s,
            road: self.road.clone(),
            sweeps: self.sweeps.clone(),
            impulses: self.impulses.clone(),
            profiles: self.profiles.clone(),
            cache: Mutex::default(),
        }
    }
}

/// Two disturbances are equal when they describe the same motion (what was computed of it so
/// far does not matter).
impl PartialEq for Disturbance {
    fn eq(&self, other: &Disturbance) -> bool {
        self.dt == other.dt
            && self.duration_s == other.duration_s
            && self.road == other.road
            && self.sweeps == other.sweeps
            && self.impulses == other.impulses
            && self.profiles == other.profiles
    }
}

impl Disturbance {
    /// How long the file says it lasts, s.
    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }

    /// The number of samples from 0 to `duration_s`.
    pub fn len(&self) -> usize {
        (self.duration_s / self.dt).round() as usize + 1
    }

    /// Never: a disturbance has at least the sample at t = 0.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The sample at time `t`, rounded to the nearest step: the first one before t = 0, the
    /// last one past `duration_s` (see the module's note).
    pub fn at(&self, t: f64) -> Sample {
        // NaN and negative times go to 0, infinite and late ones to the last sample.
        let index = (t / self.dt).round().max(0.0).min((self.len() - 1) as f64) as usize;
        self.sample(index)
    }

    /// Every sample from 0 to `duration_s` (the whole file: for inspection, not for a run).
    pub fn samples(&self) -> Vec<Sample> {
        (0..self.len()).map(|k| self.sample(k)).collect()
    }

    fn lock(&self) -> MutexGuard<'_, SampleCache> {
        // A panic elsewhere cannot leave the cache half-written: samples are pushed whole (the
        // states are advanced with them).
        self.cache.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Sample `k`, computing (and keeping) every sample up to it not yet computed.
    fn sample(&self, k: usize) -> Sample {
        let mut cache = self.lock();
        while cache.samples.len() <= k {
            let next = cache.samples.len();
            let cache = &mut *cache;
            let sample = self.compute(next, &mut cache.states, &mut cache.phasors);
            cache.samples.push(sample);
        }
        cache.samples[k]
    }

    /// Sample `k`, given the quarter cars' states after sample `k − 1` (advanced past it).
    fn compute(
        &self,
        k: usize,
        states: &mut [CornerState; 4],
        phasors: &mut RoughPhasors,
    ) -> Sample {
        let t = k as f64 * self.dt;
        let mut sample = Sample::default();
        if let Some(road) = &self.road {
            let under = road.under_wheels(k, self.dt, phasors);
            let [fl, fr, rl, rr] = match &road.suspension {
                None => under,
                Some(quarter_car) => {
                    if k == 0 {
                        *states = under.map(QuarterCar::at_rest);
                    }
                    let mut corners = [0.0; 4];
                    for (c, state) in states.iter_mut().enumerate() {
                        corners[c] = quarter_car.advance(state, under[c], self.dt);
                    }
                    corners
                }
            };
            sample.heave_m += 0.25 * (fl + fr + rl + rr);
            sample.pitch_rad += ((rl + rr) - (fl + fr)) * 0.5 / road.wheelbase_m;
            sample.roll_rad += ((fl + rl) - (fr + rr)) * 0.5 / road.track_m;
        }
        let add = |sample: &mut Sample, axis: Axis, value: f64| match axis {
            Axis::Heave => sample.heave_m += value,
            Axis::Pitch => sample.pitch_rad += value,
            Axis::Roll => sample.roll_rad += value,
        };
        for sweep in &self.sweeps {
            // Zero outside its own span.
            add(&mut sample, sweep.axis, sweep.at(t));
        }
        for impulse in &self.impulses {
            let tau = t - impulse.time_s;
            if (0.0..=impulse.duration_s).contains(&tau) {
                add(
                    &mut sample,
                    impulse.axis,
                    impulse.amplitude * 0.5 * (1.0 - (TAU * tau / impulse.duration_s).cos()),
                );
            }
        }
        for profile in &self.profiles {
            let value = profile.at(t);
            if profile.lateral {
                sample.lateral_mps2 += value;
            } else {
                sample.longitudinal_mps2 += value;
            }
        }
        sample
    }
}

/// ISO 8608 class → G(n0), m³ (the geometric mean of the class's range).
fn class_psd(class: &str) -> Option<f64> {
    crate::vehicle::RoadClass::from_letter(class).map(crate::vehicle::RoadClass::psd_m3)
}

/// Reads the numbers of one file, each against its range, at its place.
struct Reader<'a> {
    path: &'a str,
    text: &'a str,
}

impl Reader<'_> {
    /// The error `message` of kind `code` about `span` (the value, when it is known).
    fn error(&self, code: Code, span: SpanRange, message: String) -> DisturbanceError {
        crate::location::located(self.path, self.text, code, span, message).into()
    }

    /// A number `value` at `at`, shown as `shown`, in the range named `range_name`.
    fn number_at(
        &self,
        shown: &str,
        value: &toml::Value,
        at: SpanRange,
        range_name: &str,
    ) -> Result<f64, DisturbanceError> {
        let v = match value {
            toml::Value::Float(v) => *v,
            toml::Value::Integer(v) => *v as f64,
            other => {
                return Err(self.error(
                    Code::DisturbanceShape,
                    at,
                    format!("`{shown}` is a {}, expected a number", other.type_str()),
                ))
            }
        };
        let range = range(range_name);
        if !range.contains(v) {
            return Err(self.error(
                Code::DisturbanceOutOfRange,
                at,
                format!(
                    "`{shown}` is {}, expected {}",
                    crate::location::shown(v),
                    range.expected()
                ),
            ));
        }
        Ok(v)
    }

    /// The field `name` (its range is `name` too, or `range_name` when given).
    fn number(&self, name: &str, value: &Number) -> Result<f64, DisturbanceError> {
        self.number_ranged(name, value, name)
    }

    fn number_ranged(
        &self,
        shown: &str,
        value: &Number,
        range_name: &str,
    ) -> Result<f64, DisturbanceError> {
        self.number_at(shown, value.get_ref(), value.span(), range_name)
    }

    fn optional(
        &self,
        name: &str,
        value: &Option<Number>,
        default: f64,
    ) -> Result<f64, DisturbanceError> {
        value.as_ref().map_or(Ok(default), |v| self.number(name, v))
    }

    /// An array table's entries, at most [`MAX_ENTRIES`] of them.
    fn entries<'e, T>(
        &self,
        table: &str,
        entries: &'e Option<Spanned<Vec<T>>>,
    ) -> Result<&'e [T], DisturbanceError> {
        let Some(entries) = entries else {
            return Ok(&[]);
        };
        if entries.get_ref().len() > MAX_ENTRIES {
            return Err(self.error(
                Code::DisturbanceContents,
                entries.span().start..entries.span().start,
                format!(
                    "{} [[{table}]] entries, expected at most {MAX_ENTRIES}",
                    entries.get_ref().len()
                ),
            ));
        }
        Ok(entries.get_ref())
    }

    fn axis(&self, axis: &Spanned<String>) -> Result<Axis, DisturbanceError> {
        match axis.get_ref().as_str() {
            "heave" => Ok(Axis::Heave),
            "pitch" => Ok(Axis::Pitch),
            "roll" => Ok(Axis::Roll),
            other => Err(self.error(
                Code::DisturbanceContents,
                axis.span(),
                format!("unknown axis `{other}`, expected heave, pitch or roll"),
            )),
        }
    }

    /// An amplitude on `axis`: m for heave, rad for pitch and roll.
    fn amplitude(&self, table: &str, axis: Axis, value: &Number) -> Result<f64, DisturbanceError> {
        let range_name = match axis {
            Axis::Heave => format!("{table}.amplitude (heave)"),
            Axis::Pitch | Axis::Roll => format!("{table}.amplitude (pitch, roll)"),
        };
        self.number_ranged(&format!("{table}.amplitude"), value, &range_name)
    }

    /// `[[time, acceleration], …]` in increasing time, each pair and each number checked.
    fn points(&self, value: &Number) -> Result<Vec<[f64; 2]>, DisturbanceError> {
        let at = value.span().start;
        let shape = || {
            self.error(
                Code::DisturbanceShape,
                value.span(),
                format!(
                    "`acceleration.points` must be 1 to {MAX_POINTS} [time s, acceleration m/s²] pairs in increasing time"
                ),
            )
        };
        let items = value.get_ref().as_array().ok_or_else(shape)?;
        if items.is_empty() || items.len() > MAX_POINTS {
            return Err(shape());
        }
        let array_text = &self.text[value.span()];
        let places = crate::location::element_spans(array_text);
        let mut points: Vec<[f64; 2]> = Vec::with_capacity(items.len());
        for (k, item) in items.iter().enumerate() {
            let item_span = places.get(k).map_or(at..at, |p| at + p.start..at + p.end);
            let item_at = item_span.start;
            let pair = item
                .as_array()
                .filter(|pair| pair.len() == 2)
                .ok_or_else(|| {
                    self.error(
                        Code::DisturbanceShape,
                        item_span.clone(),
                        format!(
                            "`acceleration.points[{k}]` must be a pair [time s, acceleration m/s²]"
                        ),
                    )
                })?;
            let inner = places
                .get(k)
                .map(|p| crate::location::element_spans(&array_text[p.clone()]))
                .unwrap_or_default();
            let place = |j: usize| {
                inner
                    .get(j)
                    .map_or(item_at..item_at, |p| item_at + p.start..item_at + p.end)
            };
            let time = self.number_at(
                &format!("acceleration.points[{k}][0]"),
                &pair[0],
                place(0),
                "acceleration.points time",
            )?;
            let value = self.number_at(
                &format!("acceleration.points[{k}][1]"),
                &pair[1],
                place(1),
                "acceleration.points value",
            )?;
            if let Some(previous) = points.last() {
                if time <= previous[0] {
                    return Err(self.error(
                        Code::DisturbanceOutOfRange,
                        place(0),
                        format!(
                            "`acceleration.points[{k}][0]` is {time}, expected after the previous point's time ({})",
                            previous[0]
                        ),
                    ));
                }
            }
            points.push([time, value]);
        }
        Ok(points)
    }
}

/// Parses and checks a disturbance file, to be sampled at `dt` (s) with `seed`; `path` is only
/// used in messages. Nothing is sampled yet.
pub fn parse_disturbance(
    path: &str,
    text: &str,
    seed: u64,
    dt: f64,
) -> Result<Disturbance, DisturbanceError> {
    let read = Reader { path, text };
    if !(dt.is_finite() && (1e-5..=0.1).contains(&dt)) {
        return Err(crate::location::unplaced(
            path,
            Code::DisturbanceStep,
            format!("a sample step of {dt} s, expected 1e-5 to 0.1 s"),
        )
        .into());
    }
    let raw: RawFile = toml::from_str(text)
        .map_err(|e| crate::location::toml_error(path, text, Code::DisturbanceShape, &e))?;
    let duration_s = read.number("duration_s", &raw.duration_s)?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let road = match &raw.road {
        None => None,
        Some(road) => Some(read_road(&read, road, &mut rng)?),
    };
    let mut sweeps = Vec::new();
    for sweep in read.entries("sweep", &raw.sweep)? {
        let axis = read.axis(&sweep.axis)?;
        let start_s = read.number("sweep.start_s", &sweep.start_s)?;
        let end_s = read.number("sweep.end_s", &sweep.end_s)?;
        if end_s <= start_s {
            return Err(read.error(
                Code::DisturbanceOutOfRange,
                sweep.end_s.span(),
                format!("`sweep.end_s` is {end_s}, expected after `sweep.start_s` ({start_s})"),
            ));
        }
        let length = end_s - start_s;
        let ramp_s = match &sweep.ramp_s {
            None => DEFAULT_RAMP_S.min(0.25 * length),
            Some(value) => {
                let ramp = read.number("sweep.ramp_s", value)?;
                if ramp > 0.5 * length {
                    return Err(read.error(
                        Code::DisturbanceOutOfRange,
                        value.span(),
                        format!(
                            "`sweep.ramp_s` is {ramp}, expected at most half the sweep ({} s)",
                            0.5 * length
                        ),
                    ));
                }
                ramp
            }
        };
        sweeps.push(Sweep {
            axis,
            amplitude: read.amplitude("sweep", axis, &sweep.amplitude)?,
            start_hz: read.number("sweep.start_hz", &sweep.start_hz)?,
            end_hz: read.number("sweep.end_hz", &sweep.end_hz)?,
            start_s,
            end_s,
            ramp_s,
        });
    }
    let mut impulses = Vec::new();
    for impulse in read.entries("impulse", &raw.impulse)? {
        let axis = read.axis(&impulse.axis)?;
        impulses.push(Impulse {
            axis,
            time_s: read.number("impulse.time_s", &impulse.time_s)?,
            amplitude: read.amplitude("impulse", axis, &impulse.amplitude)?,
            duration_s: read.number("impulse.duration_s", &impulse.duration_s)?,
        });
    }
    let mut profiles = Vec::new();
    for profile in read.entries("acceleration", &raw.acceleration)? {
        let lateral = match profile.axis.get_ref().as_str() {
            "longitudinal" => false,
            "lateral" => true,
            other => {
                return Err(read.error(
                    Code::DisturbanceContents,
                    profile.axis.span(),
                    format!("unknown axis `{other}`, expected longitudinal or lateral"),
                ))
            }
        };
        profiles.push(Profile {
            lateral,
            points: read.points(&profile.points)?,
        });
    }
    Ok(Disturbance {
        dt,
        duration_s,
        road,
        sweeps,
        impulses,
        profiles,
        cache: Mutex::default(),
    })
}

fn read_road(
    read: &Reader<'_>,
    road: &RawRoad,
    rng: &mut rand_chacha::ChaCha8Rng,
) -> Result<Road, DisturbanceError> {
    let g0 = match &road.class {
        None => None,
        Some(class) => Some(class_psd(class.get_ref()).ok_or_else(|| {
            read.error(
                Code::DisturbanceContents,
                class.span(),
                format!(
                    "unknown road class `{}`, expected one of A, B, C, D, E (ISO 8608)",
                    class.get_ref()
                ),
            )
        })?),
    };
    let speed_mps = read.number("road.speed_mps", &road.speed_mps)?;
    let wheelbase_m = read.number("road.wheelbase_m", &road.wheelbase_m)?;
    let track_m = read.number("road.track_m", &road.track_m)?;
    // Two independent tracks, 200 spatial frequencies each, log-spaced.
    let mut tracks: [Vec<(f64, f64, f64)>; 2] = Default::default();
    if let Some(g0) = g0 {
        for track in tracks.iter_mut() {
            *track = crate::vehicle::road::iso8608_harmonics(g0, 200, rng);
        }
    }
    let suspension = match road.suspension.as_ref().map(|s| (s.get_ref().as_str(), s)) {
        None | Some(("quarter_car", _)) => {
            let body_w = TAU * read.optional("road.body_hz", &road.body_hz, 1.3)?;
            let zeta = read.optional("road.body_damping_ratio", &road.body_damping_ratio, 0.3)?;
            let wheel_w = TAU * read.optional("road.wheel_hop_hz", &road.wheel_hop_hz, 11.0)?;
            Some(QuarterCar {
                body_w2: body_w * body_w,
                body_c: 2.0 * zeta * body_w,
                wheel_w2: wheel_w * wheel_w,
                mass_ratio: read.optional("road.unsprung_ratio", &road.unsprung_ratio, 0.12)?,
            })
        }
        Some(("rigid", _)) => {
            // The suspension's own numbers mean nothing on a rigid body: refuse them rather
            // than ignore them.
            for (name, value) in [
                ("body_hz", &road.body_hz),
                ("body_damping_ratio", &road.body_damping_ratio),
                ("wheel_hop_hz", &road.wheel_hop_hz),
                ("unsprung_ratio", &road.unsprung_ratio),
            ] {
                if let Some(value) = value {
                    return Err(read.error(
                        Code::DisturbanceContents,
                        value.span(),
                        format!(
                            "`road.{name}` is set, but `road.suspension` is rigid; remove it or choose quarter_car"
                        ),
                    ));
                }
            }
            None
        }
        Some((other, spanned)) => {
            return Err(read.error(
                Code::DisturbanceContents,
                spanned.span(),
                format!("unknown suspension `{other}`, expected quarter_car or rigid"),
            ))
        }
    };
    let mut features = Vec::new();
    for feature in read.entries("road.feature", &road.feature)? {
        let time_s = read.number("road.feature.time_s", &feature.time_s)?;
        let side = match feature.side.as_ref().map(|s| (s.get_ref().as_str(), s)) {
            None | Some(("both", _)) => Side::Both,
            Some(("left", _)) => Side::Left,
            Some(("right", _)) => Side::Right,
            Some((other, spanned)) => {
                return Err(read.error(
                    Code::DisturbanceContents,
                    spanned.span(),
                    format!("unknown side `{other}`, expected left, right or both"),
                ))
            }
        };
        features.push(Feature {
            // The front axle is at the wheelbase at t = 0 and meets it at `time_s`.
            start_m: speed_mps * time_s + wheelbase_m,
            length_m: read.number("road.feature.length_m", &feature.length_m)?,
            height_m: read.number("road.feature.height_m", &feature.height_m)?,
            side,
        });
    }
    Ok(Road {
        tracks,
        features,
        speed_mps,
        wheelbase_m,
        track_m,
        suspension,
    })
}

/// Reads a disturbance file (at most [`crate::location::MAX_INPUT_BYTES`]) and checks it.
pub fn load_disturbance(
    path: &std::path::Path,
    seed: u64,
    dt: f64,
) -> Result<Disturbance, DisturbanceError> {
    let text = read_disturbance_text(path)?;
    parse_disturbance(&path.display().to_string(), &text, seed, dt)
}

/// Reads a disturbance file's text (at most [`crate::location::MAX_INPUT_BYTES`]), to parse
/// once per seed with [`parse_disturbance`] without reading the file again.
pub fn read_disturbance_text(path: &std::path::Path) -> Result<String, DisturbanceError> {
    Ok(crate::location::read_capped(path, "the disturbance file")?)
}

#[cfg(test)]
mod tests {
    /// The phasors give the cosines' heights, sample after sample, across resyncs and with
    /// the road's features: within 1e-12 m over a minute of a class-C road with a pothole.
    #[test]
    fn the_roughness_phasors_agree_with_the_cosines() {
        let text = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../scenarios/disturbances/road_class_c.toml"),
        )
        .unwrap_or_default();
        let disturbance = super::parse_disturbance("road_class_c.toml", &text, 3, 0.001)
            .unwrap_or_else(|e| panic!("{e}"));
        let road = disturbance
            .road
            .as_ref()
            .unwrap_or_else(|| panic!("no road"));
        assert!(road.tracks[0].len() >= 100, "a rough road");
        let mut phasors = super::RoughPhasors::default();
        let mut worst: f64 = 0.0;
        for k in 0..60_000 {
            let under = road.under_wheels(k, 0.001, &mut phasors);
            let x = road.wheel_distances(k as f64 * 0.001);
            for corner in 0..4 {
                worst = worst.max((under[corner] - road.height(corner % 2, x[corner])).abs());
            }
        }
        assert!(worst < 1e-12, "{worst} m");
    }

    #[test]
    fn the_docs_quote_every_range() {
        let missing = crate::location::missing_rows(
            "docs/disturbance-file.md",
            super::RANGES
                .iter()
                .map(|(name, range)| (name.to_string(), range)),
        );
        assert!(
            missing.is_empty(),
            "docs/disturbance-file.md lacks:\n{}",
            missing.join("\n")
        );
    }
}
