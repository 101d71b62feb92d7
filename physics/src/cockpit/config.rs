//! The cockpit file (`scenarios/cockpit/*.toml`): geometry and mechanism parameters.
//!
//! Errors name the file, the line and column, the field and what was expected; nothing is
//! half-loaded.

use super::wheel::WheelParams;
use serde::Deserialize;
use toml::Spanned;

/// Where the robot sits.
#[derive(Clone, Debug, PartialEq)]
pub struct SeatParams {
    /// The pelvis (base_link) origin in the car frame, m.
    pub pelvis_m: [f64; 3],
    /// The pelvis's yaw in the car frame, degrees.
    pub yaw_deg: f64,
}

/// A whole cockpit.
#[derive(Clone, Debug, PartialEq)]
pub struct CockpitConfig {
    /// The robot's URDF, as the file names it (`robot = "…"`), resolved against the cockpit
    /// file's folder by [`load_cockpit`].
    pub robot_urdf: Option<std::path::PathBuf>,
    /// The seat.
    pub seat: SeatParams,
    /// The steering wheel.
    pub wheel: WheelParams,
}

/// A cockpit file that cannot be used: `file:line:col: error: message`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConfigError {
    /// The whole message, SPEC §3 form.
    pub message: String,
}

impl std::fmt::Display for ConfigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ConfigError {}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    robot: Option<String>,
    seat: RawSeat,
    wheel: RawWheel,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSeat {
    pelvis_m: [f64; 3],
    yaw_deg: Spanned<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWheel {
    rim_radius_m: Spanned<f64>,
    rim_tube_radius_m: Spanned<f64>,
    mass_kg: Spanned<f64>,
    centre_m: [f64; 3],
    column_tilt_deg: Spanned<f64>,
    coulomb_friction_nm: Spanned<f64>,
    viscous_friction_nms: Spanned<f64>,
    centring_nm_per_rad: Spanned<f64>,
    centring_per_speed: Spanned<f64>,
    centring_max_nm: Spanned<f64>,
    road_speed_mps: Spanned<f64>,
    lock_turns: Spanned<f64>,
    lock_stiffness_nm_per_rad: Spanned<f64>,
    steering_ratio: Spanned<f64>,
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// Parses and checks a cockpit file's text; `path` is only used in messages.
pub fn parse_cockpit(path: &str, text: &str) -> Result<CockpitConfig, ConfigError> {
    let error_at = |offset: usize, message: String| {
        let (line, col) = line_col(text, offset);
        ConfigError {
            message: format!("{path}:{line}:{col}: error: {message}"),
        }
    };
    let raw: RawFile = toml::from_str(text).map_err(|e| {
        let offset = e.span().map_or(0, |s| s.start);
        error_at(offset, e.message().trim().replace('\n', " "))
    })?;
    // Every physical quantity must be finite; most must be positive.
    let check = |field: &str, value: &Spanned<f64>, positive: bool| -> Result<f64, ConfigError> {
        let v = *value.get_ref();
        if !v.is_finite() || (positive && v <= 0.0) || v < 0.0 {
            let expected = if positive {
                "a positive number"
            } else {
                "a number, at least 0"
            };
            return Err(error_at(
                value.span().start,
                format!("`{field}` is {v}, expected {expected}"),
            ));
        }
        Ok(v)
    };
    let w = &raw.wheel;
    let wheel = WheelParams {
        rim_radius_m: check("wheel.rim_radius_m", &w.rim_radius_m, true)?,
        rim_tube_radius_m: check("wheel.rim_tube_radius_m", &w.rim_tube_radius_m, true)?,
        mass_kg: check("wheel.mass_kg", &w.mass_kg, true)?,
        centre_m: w.centre_m,
        column_tilt_deg: check("wheel.column_tilt_deg", &w.column_tilt_deg, false)?,
        coulomb_friction_nm: check("wheel.coulomb_friction_nm", &w.coulomb_friction_nm, false)?,
        viscous_friction_nms: check("wheel.viscous_friction_nms", &w.viscous_friction_nms, false)?,
        centring_nm_per_rad: check("wheel.centring_nm_per_rad", &w.centring_nm_per_rad, false)?,
        centring_per_speed: check("wheel.centring_per_speed", &w.centring_per_speed, false)?,
        centring_max_nm: check("wheel.centring_max_nm", &w.centring_max_nm, false)?,
        road_speed_mps: check("wheel.road_speed_mps", &w.road_speed_mps, false)?,
        lock_turns: check("wheel.lock_turns", &w.lock_turns, true)?,
        lock_stiffness_nm_per_rad: check(
            "wheel.lock_stiffness_nm_per_rad",
            &w.lock_stiffness_nm_per_rad,
            true,
        )?,
        steering_ratio: check("wheel.steering_ratio", &w.steering_ratio, true)?,
    };
    if wheel.rim_tube_radius_m >= wheel.rim_radius_m {
        return Err(error_at(
            w.rim_tube_radius_m.span().start,
            format!(
                "`wheel.rim_tube_radius_m` is {}, expected less than `wheel.rim_radius_m` ({})",
                wheel.rim_tube_radius_m, wheel.rim_radius_m
            ),
        ));
    }
    let yaw = *raw.seat.yaw_deg.get_ref();
    if !yaw.is_finite() {
        return Err(error_at(
            raw.seat.yaw_deg.span().start,
            "`seat.yaw_deg` must be a finite number".into(),
        ));
    }
    Ok(CockpitConfig {
        robot_urdf: raw.robot.map(std::path::PathBuf::from),
        seat: SeatParams {
            pelvis_m: raw.seat.pelvis_m,
            yaw_deg: yaw,
        },
        wheel,
    })
}

/// Reads and checks a cockpit file.
pub fn load_cockpit(path: &std::path::Path) -> Result<CockpitConfig, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|e| ConfigError {
        message: format!(
            "{}: error: cannot read the cockpit file: {e}",
            path.display()
        ),
    })?;
    let mut config = parse_cockpit(&path.display().to_string(), &text)?;
    if let (Some(urdf), Some(folder)) = (&config.robot_urdf, path.parent()) {
        config.robot_urdf = Some(folder.join(urdf));
    }
    Ok(config)
}
