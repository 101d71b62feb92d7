//! The compact car on a rough road: the ISO 8608 surface under its own wheels, so what the
//! body feels follows its place and speed (docs/vehicle.md, "The road").

use chauffeur_physics::vehicle::{
    Controls, Gear, RoadClass, RoadFeature, RoadSurface, Vehicle, VehicleSpec,
};

const DT: f64 = 0.002;

fn rough(class: RoadClass, features: Vec<RoadFeature>) -> RoadSurface {
    RoadSurface {
        class: Some(class),
        seed: 11,
        features,
    }
}

/// The body's vertical acceleration over `seconds` after 1 s to settle (the car rolling at
/// `speed_mps` in neutral, or parked with the handbrake on at 0): its RMS, its largest and
/// when that was, m/s² and s.
fn vertical(surface: &RoadSurface, speed_mps: f64, seconds: f64) -> (f64, f64, f64) {
    let mut car = Vehicle::on_road(VehicleSpec::compact_car(), 0.0, surface, DT);
    let controls = if speed_mps == 0.0 {
        Controls {
            handbrake: 1.0,
            ..Controls::RELEASED
        }
    } else {
        car.set_rolling(speed_mps, Gear::Neutral);
        Controls::RELEASED
    };
    let steps = (seconds / DT).round() as usize;
    let settle = (1.0 / DT) as usize;
    let (mut sum_sq, mut peak, mut peak_t) = (0.0, 0.0f64, 0.0);
    for k in 0..settle + steps {
        let state = car.step(&controls);
        if k >= settle {
            let a = state.acceleration_mps2[2];
            sum_sq += a * a;
            if a.abs() > peak {
                (peak, peak_t) = (a.abs(), state.t);
            }
        }
    }
    ((sum_sq / steps as f64).sqrt(), peak, peak_t)
}

#[test]
fn parked_on_a_rough_road_the_car_feels_nothing() {
    let (rms, peak, _) = vertical(&rough(RoadClass::C, Vec::new()), 0.0, 3.0);
    assert!(rms < 0.01 && peak < 0.05, "rms {rms}, peak {peak} m/s²");
}

#[test]
fn the_road_is_felt_more_the_faster_the_car_goes_and_the_rougher_the_road() {
    let c = rough(RoadClass::C, Vec::new());
    let (slow, _, _) = vertical(&c, 10.0, 4.0);
    let (fast, _, _) = vertical(&c, 20.0, 4.0);
    let (smooth, _, _) = vertical(&rough(RoadClass::A, Vec::new()), 20.0, 4.0);
    // Class C at 20 m/s: a few tenths of a m/s² RMS at the body's centre, as a quarter-car
    // on such a road gives (ISO 2631's "a little uncomfortable" starts at 0.315 m/s²).
    assert!(
        fast > slow && slow > 0.05,
        "{slow} at 10 m/s, {fast} at 20 m/s"
    );
    assert!(fast > 0.1 && fast < 2.0, "{fast}");
    // Class A's PSD is a sixteenth of class C's: a quarter of the amplitude (within 35 %:
    // the two roads' phases are not the same).
    let ratio = fast / smooth;
    assert!(
        (ratio - 4.0).abs() < 1.4,
        "C over A: {ratio} ({fast} against {smooth})"
    );
    eprintln!("class C: {slow:.3} m/s² RMS at 10 m/s, {fast:.3} at 20 m/s; class A {smooth:.3}");
}

#[test]
fn a_pothole_is_felt_where_the_car_reaches_it() {
    // 5 cm deep and 0.6 m long under the car's right wheels, 30 m ahead (the car starts at 0).
    let pothole = RoadFeature {
        at_m: 30.0,
        length_m: 0.6,
        height_m: -0.05,
        from_offset_m: -1.2,
        to_offset_m: -0.2,
    };
    let surface = RoadSurface {
        features: vec![pothole],
        ..RoadSurface::default()
    };
    let (_, peak, at) = vertical(&surface, 10.0, 4.0);
    let front_axle_m = VehicleSpec::compact_car().chassis.cg_behind_front_axle_m;
    // The front wheels reach it when the centre of mass is this far from it; the car slows a
    // little in neutral.
    let reach_s = (30.0 - front_axle_m) / 10.0;
    assert!(peak > 1.0, "{peak} m/s²");
    assert!(
        at > reach_s - 0.05 && at < reach_s + 0.5,
        "at {at} s, reached at {reach_s} s"
    );
    eprintln!("pothole: {peak:.2} m/s² at {at:.3} s (front wheels at {reach_s:.3} s)");
}
