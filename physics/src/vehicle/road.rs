//! The road's surface under the car: ISO 8608 roughness of a class and features across it
//! (potholes, bumps), as Rapier heightfields laid ahead of the car as it goes, so that its
//! wheels' rays meet the road where they are — the car feels the road at its own place and
//! speed, and parked it feels nothing.
//!
//! The roughness is the project's ISO 8608 generator's (`crate::disturbance`): a sum of
//! harmonics, log-spaced from 0.011 to 2.83 cycles/m, each band's amplitude from the class's
//! displacement PSD G(n) = G(n₀)·(n/n₀)⁻², n₀ = 0.1 cycles/m, random phases from the seed.
//! ISO 8608 gives one track's profile; across the road, independent profiles every
//! [`LINE_SPACING_M`] (about a track's width, so each wheel track of a lane sees its own, as
//! the disturbance's two tracks are independent) are interpolated linearly.
//!
//! Not here: the tyres' contact (the vehicle casts one ray per wheel), or the slope (gravity
//! turns, the road stays the plane z = 0 plus its roughness).

use rand::{Rng, SeedableRng};
use rapier3d::parry::utils::Array2;
use rapier3d::prelude::*;
use std::f64::consts::TAU;

/// A road's ISO 8608 roughness class.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RoadClass {
    /// Very good (G(n₀) = 16·10⁻⁶ m³).
    A,
    /// Good (64·10⁻⁶ m³).
    B,
    /// Average (256·10⁻⁶ m³).
    C,
    /// Poor (1024·10⁻⁶ m³).
    D,
    /// Very poor (4096·10⁻⁶ m³).
    E,
}

impl RoadClass {
    /// The class from its letter.
    pub fn from_letter(letter: &str) -> Option<RoadClass> {
        Some(match letter {
            "A" => RoadClass::A,
            "B" => RoadClass::B,
            "C" => RoadClass::C,
            "D" => RoadClass::D,
            "E" => RoadClass::E,
            _ => return None,
        })
    }

    /// G(n₀), m³: the geometric mean of the class's range (ISO 8608:2016, table 1).
    pub fn psd_m3(self) -> f64 {
        16e-6 * 4f64.powi(self as i32)
    }
}

/// A pothole (`height_m` negative) or a bump across part of the road: a raised cosine along
/// it, flat across it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoadFeature {
    /// Where it starts along the road, m (the car's centre starts at 0).
    pub at_m: f64,
    /// Its length along the road, m.
    pub length_m: f64,
    /// Its deepest or highest point, m (negative: a pothole).
    pub height_m: f64,
    /// Its extent across the road: from this offset to the other, m from the right lane's
    /// centre (positive to the left).
    pub from_offset_m: f64,
    /// See `from_offset_m`.
    pub to_offset_m: f64,
}

/// The road's surface: smooth (no class, no feature) or rough, with features.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RoadSurface {
    /// The roughness, or `None` for a smooth road.
    pub class: Option<RoadClass>,
    /// What draws its phases.
    pub seed: u64,
    /// Potholes and bumps.
    pub features: Vec<RoadFeature>,
}

/// How far apart the independent profiles across the road are, m.
pub const LINE_SPACING_M: f64 = 1.5;
/// The heightfield's cell along the road and across it, m.
const CELL_ALONG_M: f64 = 0.1;
const CELL_ACROSS_M: f64 = 0.25;
/// Each tile's length, m.
const TILE_LENGTH_M: f64 = 100.0;
/// The road modelled across: from this offset to the next, m (four lanes of 4.5 m and a
/// margin each side).
const ACROSS_FROM_M: f64 = -6.0;
const ACROSS_TO_M: f64 = 24.0;
/// The harmonics of each profile (log-spaced bands from 0.011 to 2.83 cycles/m: wavelengths
/// from 91 m down to 0.35 m, shorter than a tyre's contact smooths anyway).
const HARMONICS: usize = 100;
/// Points between two exact evaluations of a harmonic along a tile.
const ANCHOR_POINTS: usize = 256;
/// Tiles are laid this far ahead of the car and kept this far behind it, m.
const AHEAD_M: f64 = 60.0;
const BEHIND_M: f64 = 20.0;

impl RoadSurface {
    /// Whether it is the plane z = 0 (no roughness, no feature).
    pub fn is_smooth(&self) -> bool {
        self.class.is_none() && self.features.is_empty()
    }
}

/// One track's ISO 8608 profile as `count` harmonics (cycles/m, amplitude m, phase rad):
/// log-spaced bands from 0.011 to 2.83 cycles/m (wavelengths 91 m to 0.35 m), each band's
/// amplitude √(2·G(n)·Δn) from the displacement PSD G(n) = `g0`·(n/0.1)⁻², its phase drawn
/// from `rng`. The disturbance files' road and the car's road both draw their tracks so.
pub(crate) fn iso8608_harmonics(g0: f64, count: usize, rng: &mut impl Rng) -> Vec<(f64, f64, f64)> {
    let (n_lo, n_hi) = (0.011f64, 2.83f64);
    (0..count)
        .map(|i| {
            let f0 = n_lo * (n_hi / n_lo).powf(i as f64 / count as f64);
            let f1 = n_lo * (n_hi / n_lo).powf((i + 1) as f64 / count as f64);
            let nf = (f0 * f1).sqrt();
            let psd = g0 * (nf / 0.1).powi(-2);
            (
                nf,
                (2.0 * psd * (f1 - f0)).sqrt(),
                rng.random_range(0.0..TAU),
            )
        })
        .collect()
}

/// How far a ray that missed is moved and cast again, m: parry's heightfield misses a ray
/// that lies exactly on a line between two rows of cells (a vertical ray there takes no
/// step to the next cell; measured: every ray down at y = −5 m, a row line, missed), and a
/// tenth of a millimetre moves it off the line without moving the wheel.
const NUDGE_M: f64 = 1e-4;

/// The first surface `ray` meets within `reach` in `world`, and its normal: cast again a
/// little to the side when it misses (see [`NUDGE_M`]).
pub(super) fn cast(
    world: &PhysicsWorld,
    ray: &Ray,
    reach: Real,
) -> Option<(ColliderHandle, RayIntersection)> {
    let filter = QueryFilter::default();
    world
        .cast_ray_and_get_normal(ray, reach, true, filter)
        .or_else(|| {
            let nudged = Ray::new(
                ray.origin + Vector::new(NUDGE_M as Real, NUDGE_M as Real, 0.0),
                ray.dir,
            );
            world.cast_ray_and_get_normal(&nudged, reach, true, filter)
        })
}

/// The road's profiles across it: for each line, its harmonics (cycles/m, amplitude m,
/// phase rad).
#[derive(Clone, Debug)]
struct Profiles {
    lines: Vec<Vec<(f64, f64, f64)>>,
}

impl Profiles {
    fn draw(class: Option<RoadClass>, seed: u64) -> Profiles {
        let n_lines = ((ACROSS_TO_M - ACROSS_FROM_M) / LINE_SPACING_M).ceil() as usize + 1;
        let Some(class) = class else {
            return Profiles {
                lines: vec![Vec::new(); n_lines],
            };
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let lines = (0..n_lines)
            .map(|_| iso8608_harmonics(class.psd_m3(), HARMONICS, &mut rng))
            .collect();
        Profiles { lines }
    }

    /// Line `line`'s heights at `n` points `dx` apart from `x0`, m: each harmonic turned on
    /// by a rotation a point (a cosine computed once per harmonic, not per point; re-anchored
    /// every [`ANCHOR_POINTS`] so rounding does not build up).
    fn along(&self, line: usize, x0: f64, dx: f64, n: usize) -> Vec<f64> {
        let mut heights = vec![0.0; n];
        for &(nf, a, phase) in &self.lines[line] {
            let (step_s, step_c) = (TAU * nf * dx).sin_cos();
            let (mut s, mut c) = (0.0, 0.0);
            for (j, h) in heights.iter_mut().enumerate() {
                if j % ANCHOR_POINTS == 0 {
                    (s, c) = (TAU * nf * (x0 + j as f64 * dx) + phase).sin_cos();
                }
                *h += a * c;
                (s, c) = (s * step_c + c * step_s, c * step_c - s * step_s);
            }
        }
        heights
    }

    /// Line `line`'s height at `x`, m.
    #[cfg(test)]
    fn height(&self, line: usize, x: f64) -> f64 {
        self.lines[line]
            .iter()
            .map(|&(nf, a, phase)| a * (TAU * nf * x + phase).cos())
            .sum()
    }
}

/// `features`' height at (`x`, `y`), m.
fn features_m(features: &[RoadFeature], x: f64, y: f64) -> f64 {
    features
        .iter()
        .filter(|f| {
            let (lo, hi) = if f.from_offset_m <= f.to_offset_m {
                (f.from_offset_m, f.to_offset_m)
            } else {
                (f.to_offset_m, f.from_offset_m)
            };
            (lo..=hi).contains(&y)
        })
        .map(|f| {
            let u = (x - f.at_m) / f.length_m;
            if (0.0..=1.0).contains(&u) {
                f.height_m * 0.5 * (1.0 - (TAU * u).cos())
            } else {
                0.0
            }
        })
        .sum()
}

/// The surface laid in the car's world: the heightfield tiles around the car.
pub(super) struct RoadTiles {
    surface: RoadSurface,
    profiles: Profiles,
    /// Each laid tile's index (from x = −100 m) and collider.
    laid: Vec<(i64, ColliderHandle)>,
}

impl RoadTiles {
    /// The surface, nothing laid yet.
    pub(super) fn new(surface: &RoadSurface) -> RoadTiles {
        RoadTiles {
            profiles: Profiles::draw(surface.class, surface.seed),
            surface: surface.clone(),
            laid: Vec::new(),
        }
    }

    /// Which two profiles `y` lies between (the lower one's index) and how far from the
    /// lower, 0–1.
    fn across(&self, y: f64) -> (usize, f64) {
        let at = ((y - ACROSS_FROM_M) / LINE_SPACING_M).max(0.0);
        let line = (at.floor() as usize).min(self.profiles.lines.len() - 2);
        (line, (at - line as f64).clamp(0.0, 1.0))
    }

    /// The features' height at (`x`, `y`), m.
    #[cfg(test)]
    fn features_m(&self, x: f64, y: f64) -> f64 {
        features_m(&self.surface.features, x, y)
    }

    /// The road's height at (`x`, `y`), m: the profiles interpolated across, the features
    /// added (what the heightfield holds at its grid's points).
    #[cfg(test)]
    fn height_m(&self, x: f64, y: f64) -> f64 {
        let (line, w) = self.across(y);
        let rough =
            (1.0 - w) * self.profiles.height(line, x) + w * self.profiles.height(line + 1, x);
        rough + self.features_m(x, y)
    }

    /// Lays the tiles from [`BEHIND_M`] behind `x` to [`AHEAD_M`] ahead of it and takes up the
    /// ones further behind; whether it laid any (the caller then updates the broad phase).
    pub(super) fn follow(&mut self, world: &mut PhysicsWorld, x: f64) -> bool {
        let tile_of = |x: f64| ((x + 100.0) / TILE_LENGTH_M).floor() as i64;
        let (first, last) = (tile_of(x - BEHIND_M), tile_of(x + AHEAD_M));
        let mut laid_any = false;
        self.laid.retain(|&(k, handle)| {
            let keep = k >= first - 1;
            if !keep {
                world.remove_collider(handle);
            }
            keep
        });
        for k in first..=last {
            if self.laid.iter().any(|&(laid, _)| laid == k) {
                continue;
            }
            let handle = world.insert_collider(self.tile(k), None);
            self.laid.push((k, handle));
            laid_any = true;
        }
        laid_any
    }

    /// Tile `k`: a heightfield from x = −100 + k·L to −100 + (k + 1)·L.
    fn tile(&self, k: i64) -> Collider {
        let x0 = -100.0 + k as f64 * TILE_LENGTH_M;
        let ncols = (TILE_LENGTH_M / CELL_ALONG_M).round() as usize + 1;
        let nrows = ((ACROSS_TO_M - ACROSS_FROM_M) / CELL_ACROSS_M).round() as usize + 1;
        let xs: Vec<f64> = (0..ncols).map(|j| x0 + j as f64 * CELL_ALONG_M).collect();
        // Each profile along the tile once; the rows between interpolate them.
        let lines: Vec<Vec<f64>> = (0..self.profiles.lines.len())
            .map(|line| self.profiles.along(line, x0, CELL_ALONG_M, ncols))
            .collect();
        // Only the features on this tile are looked at for its points.
        let x1 = x0 + TILE_LENGTH_M;
        let near: Vec<RoadFeature> = self
            .surface
            .features
            .iter()
            .filter(|f| f.at_m <= x1 && f.at_m + f.length_m >= x0)
            .copied()
            .collect();
        let mut heights = Array2::zeros(nrows, ncols);
        // Parry's heightfield is y-up with rows along its z: turned a quarter about x, its
        // y is the road's z and its z the road's −y, so row 0 is the road's left edge.
        for i in 0..nrows {
            let y = ACROSS_TO_M - i as f64 * CELL_ACROSS_M;
            let (line, w) = self.across(y);
            for (j, &x) in xs.iter().enumerate() {
                let rough = (1.0 - w) * lines[line][j] + w * lines[line + 1][j];
                heights[(i, j)] = (rough + features_m(&near, x, y)) as Real;
            }
        }
        let (length, width) = (TILE_LENGTH_M as Real, (ACROSS_TO_M - ACROSS_FROM_M) as Real);
        ColliderBuilder::heightfield(heights, Vector::new(length, 1.0, width))
            .translation(Vector::new(
                (x0 + TILE_LENGTH_M / 2.0) as Real,
                ((ACROSS_FROM_M + ACROSS_TO_M) / 2.0) as Real,
                0.0,
            ))
            .rotation(Vector::new(std::f64::consts::FRAC_PI_2 as Real, 0.0, 0.0))
            .build()
    }
}

#[cfg(test)]
mod test {
    use super::*;

    /// What a ray cast straight down at (x, y) meets, m.
    fn cast_height(world: &PhysicsWorld, x: f64, y: f64) -> f64 {
        let ray = Ray::new(
            Vector::new(x as Real, y as Real, 5.0),
            Vector::new(0.0, 0.0, -1.0),
        );
        let (_, hit) = cast(world, &ray, 10.0).expect("the road under the ray");
        5.0 - hit.time_of_impact as f64
    }

    #[test]
    fn the_heightfield_holds_the_road_where_the_car_is_along_and_across() {
        let surface = RoadSurface {
            class: Some(RoadClass::C),
            seed: 3,
            features: vec![RoadFeature {
                at_m: 20.0,
                length_m: 0.6,
                height_m: -0.05,
                from_offset_m: -1.2,
                to_offset_m: -0.2,
            }],
        };
        let mut tiles = RoadTiles::new(&surface);
        let mut world = PhysicsWorld::new();
        assert!(tiles.follow(&mut world, 0.0));
        world.detect_collisions(&(), &());
        // At grid points (0.1 m along, 0.25 m across) the heightfield is the road exactly;
        // across both lanes, on either side of a tile's seam, and in the pothole.
        for (x, y) in [
            (0.0, 0.0),
            (3.4, -0.75),
            (17.3, 3.5),
            (-0.1, 6.0),
            (20.3, -0.75),
        ] {
            let (cast, road) = (cast_height(&world, x, y), tiles.height_m(x, y));
            assert!(
                (cast - road).abs() < 2e-4,
                "({x}, {y}): {cast} against {road}"
            );
        }
        assert!(
            (tiles.features_m(20.3, -0.75) + 0.05).abs() < 1e-12,
            "the pothole"
        );
        assert_eq!(tiles.features_m(20.3, 0.5), 0.0, "beside the pothole");
        // Every ray down meets the road, on the grid's lines too (where parry's heightfield
        // alone misses one in twenty: see `NUDGE_M`).
        for i in 0..400 {
            for j in 0..30 {
                let (x, y) = (0.5 + i as f64 * 0.137, -5.5 + j as f64 * 1.0);
                let ray = Ray::new(
                    Vector::new(x as Real, y as Real, 5.0),
                    Vector::new(0.0, 0.0, -1.0),
                );
                assert!(cast(&world, &ray, 10.0).is_some(), "({x}, {y})");
            }
        }
        // Class C: a few centimetres of roughness, not metres.
        let spread = (0..200)
            .map(|k| tiles.height_m(k as f64 * 0.3, 0.0).abs())
            .fold(0.0, f64::max);
        assert!(spread > 0.002 && spread < 0.1, "{spread}");
        // Laid ahead as the car goes, taken up behind; the road ahead is there.
        assert!(tiles.follow(&mut world, 250.0));
        world.detect_collisions(&(), &());
        assert!(tiles.laid.iter().all(|&(k, _)| k >= 2), "{:?}", tiles.laid);
        let (cast, road) = (cast_height(&world, 300.0, 1.0), tiles.height_m(300.0, 1.0));
        assert!((cast - road).abs() < 2e-4, "{cast} against {road}");
    }

    #[test]
    fn a_smooth_road_is_the_plane_and_classes_rise_by_fours() {
        assert!(RoadSurface::default().is_smooth());
        let psd: Vec<f64> = [RoadClass::A, RoadClass::B, RoadClass::C]
            .iter()
            .map(|c| c.psd_m3())
            .collect();
        assert_eq!(psd, [16e-6, 64e-6, 256e-6]);
        assert_eq!(RoadClass::from_letter("E"), Some(RoadClass::E));
        assert_eq!(RoadClass::from_letter("F"), None);
    }
}
