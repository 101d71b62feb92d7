//! A hostile cockpit file: every number out of its range, of the wrong type or absurd is
//! refused at its `file:line:col`, naming the field and the accepted range, before any world
//! is built from it.

use chauffeur_physics::cockpit::{load_cockpit, parse_cockpit};
use std::path::Path;

fn bundled() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/cockpit/compact_car.toml"),
    )
    .unwrap()
}

/// The bundled file with the first line that starts with `key =` after the line `[section]`
/// given the value `value`; the error for it.
fn refused(section: &str, key: &str, value: &str) -> String {
    let text = bundled();
    let mut in_section = false;
    let mut done = false;
    let lines: Vec<String> = text
        .lines()
        .map(|line| {
            if line.starts_with('[') {
                in_section = line == format!("[{section}]");
            }
            if in_section && !done && line.starts_with(&format!("{key} =")) {
                done = true;
                return format!("{key} = {value}");
            }
            line.to_string()
        })
        .collect();
    assert!(done, "no `{key}` in [{section}]");
    match parse_cockpit("car.toml", &lines.join("\n")) {
        Ok(_) => panic!("[{section}] {key} = {value} must be refused"),
        Err(e) => e.to_string(),
    }
}

/// The line and column of `key` in `[section]` of the bundled file, as `line:col` of its value.
fn place(section: &str, key: &str) -> String {
    let text = bundled();
    let mut in_section = false;
    for (n, line) in text.lines().enumerate() {
        if line.starts_with('[') {
            in_section = line == format!("[{section}]");
        }
        if in_section && line.starts_with(&format!("{key} =")) {
            return format!("{}:{}", n + 1, key.len() + 4);
        }
    }
    panic!("no `{key}` in [{section}]")
}

#[test]
fn absurd_numbers_are_refused_with_the_field_and_its_range() {
    let cases = [
        ("wheel", "mass_kg", "-1.0", "`wheel.mass_kg` is -1, expected a mass between 0.1 and 50 kg"),
        ("wheel", "mass_kg", "1e300", "`wheel.mass_kg` is 1e300, expected a mass between 0.1 and 50 kg"),
        ("wheel", "mass_kg", "nan", "`wheel.mass_kg` is NaN, expected a mass between 0.1 and 50 kg"),
        ("wheel", "mass_kg", "inf", "`wheel.mass_kg` is inf, expected a mass between 0.1 and 50 kg"),
        ("wheel", "mass_kg", "\"heavy\"", "`wheel.mass_kg` is a string, expected a number"),
        ("wheel", "mass_kg", "[1.5]", "`wheel.mass_kg` is a array, expected a number"),
        ("wheel", "viscous_friction_nms", "1e25", "`wheel.viscous_friction_nms` is 1e25, expected a damping between 0 and 50 N·m·s"),
        ("wheel", "lock_stiffness_nm_per_rad", "60000", "`wheel.lock_stiffness_nm_per_rad` is 60000, expected at most 12834 N·m/rad for this wheel (mass_kg × rim_radius_m² = 0.0513 kg·m², over the 2 ms step squared)"),
        ("wheel", "steering_ratio", "0", "`wheel.steering_ratio` is 0, expected a ratio between 1 and 50"),
        ("pedals.accelerator", "arm_angle_rad", "1e300", "`pedals.accelerator.arm_angle_rad` is 1e300, expected an angle between -1.5 and 1.5 rad"),
        ("pedals.brake", "progressive_nm_per_rad3", "-inf", "`pedals.brake.progressive_nm_per_rad3` is -inf, expected a cubic stiffness between 0 and 1e6 N·m/rad³"),
        ("pedals.clutch", "bite_fraction", "1", "`pedals.clutch.bite_fraction` is 1, expected a fraction between 0.05 and 0.95"),
        ("gear_lever", "wall_nm_per_rad", "0", "`gear_lever.wall_nm_per_rad` is 0, expected a stiffness between 1 and 100000 N·m/rad"),
        ("stalk", "damping_nms", "-0.01", "`stalk.damping_nms` is -0.01, expected a damping between 0 and 10 N·m·s"),
        ("handbrake", "travel_rad", "1e-300", "`handbrake.travel_rad` is 1e-300, expected an angle between 0.05 and 1.6 rad"),
        ("seat", "yaw_deg", "360", "`seat.yaw_deg` is 360, expected an angle between -180 and 180 °"),
    ];
    for (section, key, value, message) in cases {
        let expected = format!("car.toml:{}: error: {message}", place(section, key));
        assert_eq!(
            refused(section, key, value),
            expected,
            "[{section}] {key} = {value}"
        );
    }
}

#[test]
fn each_coordinate_of_a_point_is_checked_at_its_own_place() {
    let line = place("wheel", "centre_m");
    let row = line.split(':').next().unwrap();
    // `centre_m = [0.46, 0.0, 0.28]`: the second coordinate starts at column 19.
    assert_eq!(
        refused("wheel", "centre_m", "[0.46, nan, 0.28]"),
        format!("car.toml:{row}:19: error: `wheel.centre_m[1]` is NaN, expected a coordinate between -3 and 3 m")
    );
    assert_eq!(
        refused("wheel", "centre_m", "[0.46, 0.0, 0.28, 1.0]"),
        format!("car.toml:{line}: error: `wheel.centre_m` must be a point [x, y, z] of three numbers, m")
    );
    assert_eq!(
        refused("seat", "pelvis_m", "[0.0, 0.0, \"up\"]"),
        format!(
            "car.toml:{}:23: error: `seat.pelvis_m[2]` is a string, expected a number",
            place("seat", "pelvis_m").split(':').next().unwrap()
        )
    );
}

#[test]
fn a_misspelt_field_is_named_where_it_is() {
    let text = bundled().replacen("mass_kg = 1.5", "mas_kg = 1.5", 1);
    let row = place("wheel", "mass_kg")
        .split(':')
        .next()
        .unwrap()
        .to_string();
    assert_eq!(
        parse_cockpit("car.toml", &text).unwrap_err().to_string(),
        format!("car.toml:{row}:1: error: [wheel] has no `mass_kg`; it is required (is `mas_kg` a misspelling of it?)")
    );
}

#[test]
fn hostile_files_are_refused_before_they_are_read_whole() {
    let zero = load_cockpit(Path::new("/dev/zero")).unwrap_err();
    assert_eq!(
        zero.to_string(),
        "/dev/zero: error: cannot read the cockpit file: larger than the 16 MiB (16777216 bytes) accepted for an input file"
    );
    let folder = load_cockpit(Path::new("/")).unwrap_err();
    assert_eq!(
        folder.to_string(),
        "/: error: cannot read the cockpit file: it is a folder"
    );
    let binary = parse_cockpit("car.toml", "\u{0}\u{1}").unwrap_err();
    assert!(
        binary.to_string().starts_with("car.toml:1:1: error: "),
        "{binary}"
    );
}

#[test]
fn a_pedal_too_stiff_or_too_damped_for_its_arm_is_refused() {
    // A light accelerator: 0.05 kg at 0.05 m, I = 1.25e-4 kg·m²: at the longest (2 ms) step its
    // spring may be at most 31.25 N·m/rad and its damping at most 0.0625 N·m·s.
    let light = bundled()
        .replacen("arm_length_m = 0.22", "arm_length_m = 0.05", 1)
        .replacen("mass_kg = 0.6", "mass_kg = 0.05", 1);
    let stiff = light.replacen("rate_nm_per_rad = 12.2", "rate_nm_per_rad = 200.0", 1);
    assert_eq!(
        parse_cockpit("car.toml", &stiff).unwrap_err().to_string(),
        format!("car.toml:{}: error: `pedals.accelerator.rate_nm_per_rad` is 200, expected at most 31.250 N·m/rad for this pedal (its stiffness at full travel; mass_kg × arm_length_m² = 0.00013 kg·m², over the 2 ms step squared)", place("pedals.accelerator", "rate_nm_per_rad"))
    );
    assert_eq!(
        parse_cockpit("car.toml", &light).unwrap_err().to_string(),
        format!("car.toml:{}: error: `pedals.accelerator.damping_nms` is 0.5, expected at most 0.063 N·m·s for this pedal (its damping; mass_kg × arm_length_m² = 0.00013 kg·m², over the 2 ms step)", place("pedals.accelerator", "damping_nms"))
    );
}
