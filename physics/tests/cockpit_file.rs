//! The cockpit file: the bundled one loads with the wheel's default numbers; bad files are
//! refused with `file:line:col`, the field and what was expected.

use chauffeur_physics::cockpit::{load_cockpit, parse_cockpit, WheelParams};
use std::path::Path;

#[test]
fn the_compact_car_loads() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/cockpit/compact_car.toml");
    let config = load_cockpit(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(config.wheel, WheelParams::default());
    assert_eq!(config.seat.pelvis_m, [0.0, 0.0, 0.0]);
    let urdf = config.robot_urdf.expect("the cockpit names its robot");
    assert!(
        urdf.ends_with("scenarios/cockpit/../robot/reemc.urdf"),
        "{}",
        urdf.display()
    );
    assert!(urdf.exists());
}

#[test]
fn bad_files_name_the_position_and_the_field() {
    let good = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/cockpit/compact_car.toml"),
    )
    .unwrap();
    let cases = [
        (good.replace("mass_kg = 1.5", "mass_kg = -1.5"), "car.toml:15:11: error: `wheel.mass_kg` is -1.5, expected a positive number"),
        (good.replace("mass_kg = 1.5", "mass_kg = \"heavy\""), "car.toml:15:11: error: invalid type: string \"heavy\", expected f64"),
        (good.replace("mass_kg = 1.5", "mass_kg = 1.5\nmas_kg = 2.0"), "car.toml:16:1: error: unknown field `mas_kg`"),
        (good.replace("rim_tube_radius_m = 0.015", "rim_tube_radius_m = 0.3"), "car.toml:14:21: error: `wheel.rim_tube_radius_m` is 0.3, expected less than `wheel.rim_radius_m` (0.185)"),
    ];
    for (text, expected) in cases {
        let error = parse_cockpit("car.toml", &text).unwrap_err();
        assert!(
            error.to_string().starts_with(expected),
            "got {error}\nexpected {expected}"
        );
    }
    let missing = load_cockpit(Path::new("no/such.toml")).unwrap_err();
    assert!(
        missing
            .to_string()
            .starts_with("no/such.toml: error: cannot read the cockpit file"),
        "{missing}"
    );
}
