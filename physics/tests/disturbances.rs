//! Disturbances: reproducible for a seed, scaled by road class, sweeps and impulses and
//! acceleration profiles as written, bad files refused with their position.

use chauffeur_physics::disturbance::{load_disturbance, parse_disturbance};
use std::path::Path;

fn file(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios/disturbances")
        .join(name)
}

fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v * v, n + 1));
    (sum / n.max(1) as f64).sqrt()
}

#[test]
fn same_seed_same_disturbance_bit_for_bit() {
    let a = load_disturbance(&file("road_class_c.toml"), 7, 0.001).unwrap();
    let b = load_disturbance(&file("road_class_c.toml"), 7, 0.001).unwrap();
    let bits = |d: &chauffeur_physics::disturbance::Disturbance| -> Vec<u64> {
        d.samples()
            .iter()
            .flat_map(|s| [s.heave_m, s.pitch_rad, s.roll_rad].map(f64::to_bits))
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
    let c = load_disturbance(&file("road_class_c.toml"), 8, 0.001).unwrap();
    assert_ne!(bits(&a), bits(&c), "another seed must give another road");
    assert_eq!(a.samples().len(), 600_001);
}

#[test]
fn each_road_class_doubles_the_amplitude() {
    let road = |class: &str| {
        let text = format!("duration_s = 10.0\n[road]\nclass = \"{class}\"\nspeed_mps = 15.0\nwheelbase_m = 2.55\ntrack_m = 1.5\n");
        let d = parse_disturbance("road.toml", &text, 3, 0.001).unwrap();
        rms(d.samples().iter().map(|s| s.heave_m))
    };
    let (a, b, c, e) = (road("A"), road("B"), road("C"), road("E"));
    assert!(
        (b / a - 2.0).abs() < 1e-9 && (c / a - 4.0).abs() < 1e-9 && (e / a - 16.0).abs() < 1e-9,
        "{a} {b} {c} {e}"
    );
    // Class A over this band: a few millimetres of heave.
    assert!((0.0005..0.01).contains(&a), "class A heave RMS {a} m");
}

#[test]
fn sweeps_impulses_and_profiles_are_as_written() {
    let sweep = load_disturbance(&file("heave_sweep.toml"), 1, 0.001).unwrap();
    let peak = sweep
        .samples()
        .iter()
        .map(|s| s.heave_m.abs())
        .fold(0.0, f64::max);
    assert!((peak - 0.005).abs() < 1e-4, "sweep peak {peak}");
    // A linear chirp 0.5 → 8 Hz over 20 s has (0.5 + 8) / 2 × 20 = 85 periods: 170 sign changes.
    let crossings = sweep
        .samples()
        .windows(2)
        .filter(|w| (w[0].heave_m > 0.0) != (w[1].heave_m > 0.0))
        .count();
    assert!((165..=175).contains(&crossings), "{crossings} sign changes");

    let text = "duration_s = 4.0\n[[impulse]]\naxis = \"heave\"\ntime_s = 2.0\namplitude = -0.03\nduration_s = 0.12\n";
    let pothole = parse_disturbance("p.toml", text, 1, 0.001).unwrap();
    assert!(
        (pothole.at(2.06).heave_m + 0.03).abs() < 1e-6,
        "{:?}",
        pothole.at(2.06)
    );
    assert_eq!(pothole.at(1.9).heave_m, 0.0);
    assert_eq!(pothole.at(2.2).heave_m, 0.0);

    let braking = load_disturbance(&file("moving_off_and_braking.toml"), 1, 0.001).unwrap();
    assert!((braking.at(1.0).longitudinal_mps2 - 2.5).abs() < 1e-9);
    assert!((braking.at(3.5).longitudinal_mps2 - 1.25).abs() < 1e-9);
    assert!((braking.at(9.0).longitudinal_mps2 + 6.0).abs() < 1e-9);
    let bend = load_disturbance(&file("cornering.toml"), 1, 0.001).unwrap();
    assert!((bend.at(5.0).lateral_mps2 - 4.0).abs() < 1e-9);
    // The bundled pothole is on the road, through the suspension: against the same road
    // without it, nothing before the front wheels reach it at 2 s, then the body sinks by
    // millimetres (a fraction of the hole's 3 cm) and pitches nose down, then nose up.
    let pothole =
        load_disturbance(&file("pothole.toml"), 1, 0.001).unwrap_or_else(|e| panic!("{e}"));
    let text = std::fs::read_to_string(file("pothole.toml")).unwrap();
    let road = parse_disturbance(
        "p.toml",
        &text[..text.find("[[road.feature]]").unwrap()],
        1,
        0.001,
    )
    .unwrap();
    let difference = |t: f64| {
        let (a, b) = (pothole.at(t), road.at(t));
        (a.heave_m - b.heave_m, a.pitch_rad - b.pitch_rad)
    };
    assert_eq!(difference(1.999), (0.0, 0.0));
    let (mut lowest, mut nose_down, mut nose_up) = (0.0f64, 0.0f64, 0.0f64);
    for k in 2000..4000 {
        let (heave, pitch) = difference(k as f64 * 0.001);
        lowest = lowest.min(heave);
        nose_down = nose_down.max(pitch);
        nose_up = nose_up.min(pitch);
    }
    println!("pothole: lowest {lowest:.4} m, pitch {nose_down:.4} / {nose_up:.4} rad");
    assert!(
        (-0.03..-0.002).contains(&lowest),
        "the body's drop {lowest} m"
    );
    assert!(
        nose_down > 0.0005 && nose_up < -0.0005,
        "{nose_down} {nose_up} rad"
    );
}

#[test]
fn bad_files_name_the_position() {
    let cases = [
        ("duration_s = 5.0\n[road]\nclass = \"F\"\nspeed_mps = 1.0\nwheelbase_m = 2.5\ntrack_m = 1.5\n", "d.toml:3:9: error: unknown road class `F`, expected one of A, B, C, D, E (ISO 8608)"),
        ("duration_s = -1.0\n", "d.toml:1:14: error: `duration_s` is -1, expected a duration between 0.001 and 3600 s"),
        ("duration_s = 5.0\n[[impulse]]\naxis = \"yaw\"\ntime_s = 1.0\namplitude = 0.1\nduration_s = 0.1\n", "d.toml:3:8: error: unknown axis `yaw`, expected heave, pitch or roll"),
        ("duration_s = 5.0\n[[acceleration]]\naxis = \"lateral\"\npoints = [[1.0, 0.0], [0.5, 1.0]]\n", "d.toml:4:24: error: `acceleration.points[1][0]` is 0.5, expected after the previous point's time (1)"),
        ("duration_s = 5.0\nwind = 3\n", "d.toml:2:1: error: unknown field `wind`"),
    ];
    for (text, expected) in cases {
        let error = parse_disturbance("d.toml", text, 1, 0.001).unwrap_err();
        assert!(
            error.to_string().starts_with(expected),
            "got {error}\nexpected {expected}"
        );
    }
}

#[test]
fn the_suspension_filters_the_road_the_body_feels() {
    let road = |suspension: &str| {
        let text = format!("duration_s = 20.0\n[road]\nclass = \"C\"\nspeed_mps = 15.0\nwheelbase_m = 2.55\ntrack_m = 1.5\nsuspension = \"{suspension}\"\n");
        parse_disturbance("road.toml", &text, 3, 0.001).unwrap()
    };
    let (rigid, sprung) = (road("rigid"), road("quarter_car"));
    let heave_acc = |d: &chauffeur_physics::disturbance::Disturbance| {
        let h: Vec<f64> = d.samples().iter().map(|s| s.heave_m).collect();
        rms(h.windows(3).map(|w| (w[2] - 2.0 * w[1] + w[0]) / 1e-6))
    };
    let heave = |d: &chauffeur_physics::disturbance::Disturbance| {
        rms(d.samples().iter().map(|s| s.heave_m))
    };
    // The tyre and the damper take out the harsh part: the body's vertical acceleration is a
    // small fraction of the road's, while the slow undulations still come through.
    let (a_rigid, a_sprung) = (heave_acc(&rigid), heave_acc(&sprung));
    println!("heave acceleration RMS rigid {a_rigid:.2}, quarter car {a_sprung:.2} m/s²; heave RMS {:.4} / {:.4} m", heave(&rigid), heave(&sprung));
    assert!(a_sprung < 0.25 * a_rigid, "{a_sprung} vs {a_rigid} m/s²");
    assert!(
        (0.5..2.0).contains(&(heave(&sprung) / heave(&rigid))),
        "{} vs {} m",
        heave(&sprung),
        heave(&rigid)
    );
    // A class C road at 54 km/h: the body's heave acceleration is a few tenths of a g at most.
    assert!((0.1..3.0).contains(&a_sprung), "{a_sprung} m/s²");
    // Quarter car is the default.
    let default_text = "duration_s = 20.0\n[road]\nclass = \"C\"\nspeed_mps = 15.0\nwheelbase_m = 2.55\ntrack_m = 1.5\n";
    let default = parse_disturbance("road.toml", default_text, 3, 0.001).unwrap();
    assert_eq!(default, sprung);
    let bad = parse_disturbance(
        "road.toml",
        &format!("{default_text}suspension = \"air\"\n"),
        3,
        0.001,
    )
    .unwrap_err();
    assert_eq!(
        bad.to_string(),
        "road.toml:7:14: error: unknown suspension `air`, expected quarter_car or rigid"
    );
}
