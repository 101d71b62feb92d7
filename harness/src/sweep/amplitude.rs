//! A disturbance's amplitudes multiplied by a sweep's `amplitude_scale`, in the disturbance
//! file's own text, which the physics crate's reader then checks as it checks any file.
//!
//! Every amplitude a disturbance file holds is scaled: each `[[sweep]]` and `[[impulse]]`
//! `amplitude`, each `[[road.feature]]` `height_m` and each `[[acceleration]]` point's value.
//! The road's roughness has no number in the file, only its ISO 8608 `class`, whose classes
//! are a factor 4 apart in displacement PSD and so exactly a factor 2 apart in every
//! component's amplitude (the random phases drawn from the seed do not depend on the class):
//! a power-of-two scale moves the class (C × 2 = D, C × 0.5 = B); any other scale of a rough
//! road is refused. Everything else (durations, frequencies, speeds, the suspension) is kept.
//! The model is linear in these amplitudes (the quarter car included), so the scaled file
//! gives the unscaled car-body motion times the scale.
//!
//! Not here: reading or checking the file (`chauffeur_physics::disturbance` does both, on the
//! text this returns: a scaled amplitude out of its range is refused there, at its place).

use toml_edit::{DocumentMut, Item, TableLike, Value};

/// The ISO 8608 classes, each a factor 2 rougher (in amplitude) than the one before.
const ROAD_CLASSES: [&str; 5] = ["A", "B", "C", "D", "E"];

/// Why a scale cannot be applied to a disturbance file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ScaleRefusal {
    /// A rough road scaled by other than a power of two: the format has only the classes.
    NotAPowerOfTwo {
        /// The road's class.
        class: String,
    },
    /// A power-of-two scale that moves the class past A or E.
    PastTheClasses {
        /// The road's class.
        class: String,
        /// How many classes the scale moves it (negative: smoother).
        shift: i32,
    },
}

impl std::fmt::Display for ScaleRefusal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ScaleRefusal::NotAPowerOfTwo { class } => write!(
                f,
                "the road's roughness is given by its class (`{class}`), and classes are a factor 2 apart: only a power of two (0.25, 0.5, 1, 2, 4, …) can scale it"
            ),
            ScaleRefusal::PastTheClasses { class, shift } => write!(
                f,
                "it moves road class `{class}` {} class(es) {}, past ISO 8608's A to E",
                shift.abs(),
                if *shift < 0 { "smoother" } else { "rougher" }
            ),
        }
    }
}

/// `text` (a disturbance file) with its amplitudes multiplied by `scale` (finite, positive).
/// A text that is not TOML comes back as it is: the disturbance reader says what is wrong with
/// it, at its place. Comments and layout are kept, so a scaled value stays on its line.
pub fn scale_disturbance_text(text: &str, scale: f64) -> Result<String, ScaleRefusal> {
    if scale == 1.0 {
        return Ok(text.to_string());
    }
    let Ok(mut document) = text.parse::<DocumentMut>() else {
        return Ok(text.to_string());
    };
    for (table, key) in [("sweep", "amplitude"), ("impulse", "amplitude")] {
        if let Some(item) = document.get_mut(table) {
            for_each_table(item, |entry| scale_number(entry.get_mut(key), scale));
        }
    }
    if let Some(item) = document.get_mut("acceleration") {
        for_each_table(item, |entry| {
            if let Some(points) = entry.get_mut("points").and_then(Item::as_array_mut) {
                for point in points.iter_mut() {
                    if let Some(pair) = point.as_array_mut() {
                        if let Some(value) = pair.get_mut(1) {
                            scale_value(value, scale);
                        }
                    }
                }
            }
        });
    }
    if let Some(road) = document.get_mut("road").and_then(Item::as_table_like_mut) {
        if let Some(feature) = road.get_mut("feature") {
            for_each_table(feature, |entry| {
                scale_number(entry.get_mut("height_m"), scale)
            });
        }
        if let Some(class) = road.get_mut("class").and_then(Item::as_value_mut) {
            if let Some(name) = class.as_str().map(str::to_string) {
                // An unknown class is left for the reader to refuse.
                if let Some(index) = ROAD_CLASSES.iter().position(|c| *c == name) {
                    let shift =
                        power_of_two(scale).ok_or_else(|| ScaleRefusal::NotAPowerOfTwo {
                            class: name.clone(),
                        })?;
                    let moved = index as i32 + shift;
                    if !(0..ROAD_CLASSES.len() as i32).contains(&moved) {
                        return Err(ScaleRefusal::PastTheClasses { class: name, shift });
                    }
                    replace_keeping_decor(class, Value::from(ROAD_CLASSES[moved as usize]));
                }
            }
        }
    }
    Ok(document.to_string())
}

/// `k` when `scale` is exactly 2^k (|k| ≤ 64).
fn power_of_two(scale: f64) -> Option<i32> {
    let k = scale.log2().round();
    (k.abs() <= 64.0 && 2f64.powi(k as i32) == scale).then_some(k as i32)
}

/// Calls `f` on every table of an array of tables (`[[x]]`) or an array of inline tables.
fn for_each_table(item: &mut Item, mut f: impl FnMut(&mut dyn TableLike)) {
    match item {
        Item::ArrayOfTables(tables) => {
            for table in tables.iter_mut() {
                f(table);
            }
        }
        Item::Value(Value::Array(values)) => {
            for value in values.iter_mut() {
                if let Some(table) = value.as_inline_table_mut() {
                    f(table);
                }
            }
        }
        // Another shape is the reader's to refuse.
        _ => {}
    }
}

fn scale_number(item: Option<&mut Item>, scale: f64) {
    if let Some(value) = item.and_then(Item::as_value_mut) {
        scale_value(value, scale);
    }
}

/// A number multiplied by `scale` (written as a float); anything else is left for the reader.
fn scale_value(value: &mut Value, scale: f64) {
    let number = match value {
        Value::Float(x) => *x.value(),
        Value::Integer(n) => *n.value() as f64,
        _ => return,
    };
    replace_keeping_decor(value, Value::from(number * scale));
}

fn replace_keeping_decor(value: &mut Value, new: Value) {
    let decor = value.decor().clone();
    *value = new;
    *value.decor_mut() = decor;
}

#[cfg(test)]
mod test {
    use super::*;
    use chauffeur_physics::disturbance::parse_disturbance;

    const FILE: &str = r#"# a comment that stays
duration_s = 4.0

[road]
class = "C"
speed_mps = 10.0
wheelbase_m = 2.55
track_m = 1.5

[[road.feature]]
time_s = 1.0
length_m = 1.2
height_m = -0.03   # a pothole

[[sweep]]
axis = "heave"
amplitude = 0.005
start_hz = 0.5
end_hz = 2.0
start_s = 0.0
end_s = 4.0

[[impulse]]
axis = "pitch"
time_s = 2.0
amplitude = 0.01
duration_s = 0.1

[[acceleration]]
axis = "lateral"
points = [[0.0, 0], [1.0, 2.0]]
"#;

    #[test]
    fn a_power_of_two_scales_every_amplitude_and_the_motion_by_it() {
        let scaled = scale_disturbance_text(FILE, 2.0).expect("a power of two");
        for kept in ["# a comment that stays", "# a pothole", "duration_s = 4.0"] {
            assert!(scaled.contains(kept), "{kept} lost:\n{scaled}");
        }
        let base = parse_disturbance("f", FILE, 7, 0.001).expect("the file reads");
        let double = parse_disturbance("f", &scaled, 7, 0.001).expect("the scaled file reads");
        // The model is linear in the amplitudes: every sample doubles (to rounding).
        let mut largest = 0.0f64;
        for k in 0..4000 {
            let t = k as f64 * 0.001;
            let (a, b) = (base.at(t), double.at(t));
            for (x, y) in [
                (a.heave_m, b.heave_m),
                (a.pitch_rad, b.pitch_rad),
                (a.roll_rad, b.roll_rad),
                (a.lateral_mps2, b.lateral_mps2),
                (a.longitudinal_mps2, b.longitudinal_mps2),
            ] {
                assert!(
                    (2.0 * x - y).abs() <= 1e-12 + 1e-9 * y.abs(),
                    "t {t}: {x} → {y}"
                );
                largest = largest.max(x.abs());
            }
        }
        assert!(largest > 1e-3, "the disturbance moves ({largest})");
        assert!(scaled.contains("class = \"D\""), "{scaled}");
    }

    #[test]
    fn a_rough_road_refuses_other_scales_and_scales_past_its_classes() {
        assert_eq!(
            scale_disturbance_text(FILE, 1.5),
            Err(ScaleRefusal::NotAPowerOfTwo { class: "C".into() })
        );
        assert_eq!(
            scale_disturbance_text(FILE, 8.0),
            Err(ScaleRefusal::PastTheClasses {
                class: "C".into(),
                shift: 3
            })
        );
        assert!(scale_disturbance_text(FILE, 0.25)
            .expect("C to A")
            .contains("class = \"A\""));
        // Without a class, any scale.
        let smooth = FILE.replace("class = \"C\"\n", "");
        let scaled = scale_disturbance_text(&smooth, 1.5).expect("no class");
        assert!(scaled.contains("height_m = -0.045"), "{scaled}");
    }

    #[test]
    fn a_text_that_is_not_toml_is_left_for_the_reader() {
        assert_eq!(scale_disturbance_text("x = [", 2.0).as_deref(), Ok("x = ["));
        assert_eq!(power_of_two(0.5), Some(-1));
        assert_eq!(power_of_two(3.0), None);
    }
}
