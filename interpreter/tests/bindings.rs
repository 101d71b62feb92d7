//! Bindings files: every number checked where it is read, every field and limb fitting its
//! action and control, each error exact with its `file:line:col`.

use chauffeur_grammar::system::System;
use chauffeur_grammar::SourceFile;
use chauffeur_interpreter::diagnostic::Code;
use chauffeur_interpreter::{load_bindings, load_system};
use std::path::Path;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

fn cockpit() -> (System, String) {
    let loaded = load_system(&root().join("scenarios/systems/cockpit.toml"))
        .unwrap_or_else(|e| panic!("{e:?}"));
    assert!(loaded.bindings.is_some(), "the cockpit names its bindings");
    let text = std::fs::read_to_string(root().join("scenarios/bindings/cockpit.toml"))
        .expect("the cockpit's bindings");
    (loaded.system, text)
}

/// The cockpit's bindings with `old` replaced by `new` in the binding of `terminal`.
fn edited(text: &str, terminal: &str, old: &str, new: &str) -> String {
    let at = text
        .find(&format!("terminal = \"{terminal}\""))
        .unwrap_or_else(|| panic!("no binding of {terminal}"));
    let end = text[at..].find("\n\n").map_or(text.len(), |e| at + e);
    let block = &text[at..end];
    assert!(block.contains(old), "`{old}` not in {block}");
    format!(
        "{}{}{}",
        &text[..at],
        block.replacen(old, new, 1),
        &text[end..]
    )
}

/// Every diagnostic's header (`file:line:col: error: message [code]`) of loading `text`.
fn headers(system: &System, text: &str) -> Vec<String> {
    let file = SourceFile::new("b.toml", text);
    match load_bindings(&file, system) {
        Ok(_) => Vec::new(),
        Err(diagnostics) => diagnostics.iter().map(|d| d.header(&file)).collect(),
    }
}

/// The line:col at which `needle` first occurs after the binding of `terminal`.
fn position(text: &str, terminal: &str, needle: &str) -> String {
    let at = text.find(&format!("terminal = \"{terminal}\"")).unwrap();
    let offset = at + text[at..].find(needle).unwrap();
    let (line, col) = SourceFile::new("b.toml", text).line_col(offset);
    format!("{line}:{col}")
}

/// Loads the cockpit's bindings edited, expecting exactly one error of `code` at `needle`.
fn refused(code: Code, terminal: &str, old: &str, new: &str, needle: &str, message: &str) {
    let (system, text) = cockpit();
    let text = edited(&text, terminal, old, new);
    let at = position(&text, terminal, needle);
    assert_eq!(
        headers(&system, &text),
        [format!("b.toml:{at}: error: {message} [{code}]")]
    );
}

#[test]
fn the_shipped_bindings_load() {
    let (system, text) = cockpit();
    assert_eq!(headers(&system, &text), Vec::<String>::new());
}

#[test]
fn numbers_must_be_finite_and_in_their_physical_range() {
    refused(
        Code::NumberOutOfRange,
        "accelerator.AP",
        "travel_step = 0.3333",
        "travel_step = nan",
        "nan",
        "`travel_step` is NaN, expected a non-zero fraction of full travel within ±1",
    );
    refused(
        Code::NumberOutOfRange,
        "accelerator.AP",
        "travel_step = 0.3333",
        "travel_step = 1.5",
        "1.5",
        "`travel_step` is 1.5, expected a non-zero fraction of full travel within ±1",
    );
    refused(
        Code::NumberOutOfRange,
        "accelerator.AP",
        "travel_step = 0.3333",
        "travel_step = 0.0",
        "0.0",
        "`travel_step` is 0, expected a non-zero fraction of full travel within ±1",
    );
    refused(
        Code::NumberOutOfRange,
        "wheel.PL1",
        "rim_angle_deg = 90.0",
        "rim_angle_deg = nan",
        "nan",
        "`rim_angle_deg` is NaN, expected degrees within ±180 (0 = top, positive = left)",
    );
    refused(
        Code::NumberOutOfRange,
        "wheel.PL1",
        "rim_angle_deg = 90.0",
        "rim_angle_deg = 181.0",
        "181.0",
        "`rim_angle_deg` is 181, expected degrees within ±180 (0 = top, positive = left)",
    );
    refused(
        Code::NumberOutOfRange,
        "wheel.LWL",
        "arc_deg = 15.0",
        "arc_deg = 1e300",
        "1e300",
        "`arc_deg` is 1e300, expected a non-zero number of degrees within ±1080",
    );
    refused(
        Code::NumberOutOfRange,
        "wheel.LWL",
        "arc_deg = 15.0",
        "arc_deg = -inf",
        "-inf",
        "`arc_deg` is -inf, expected a non-zero number of degrees within ±1080",
    );
    refused(
        Code::NumberOutOfRange,
        "wheel.LWL",
        "duration_s = 0.5",
        "duration_s = 3600.0",
        "3600.0",
        "`duration_s` is 3600, expected seconds within 0..60",
    );
}

#[test]
fn travel_to_is_a_fraction_of_full_travel() {
    let (system, text) = cockpit();
    let block = text
        .find("travel_to = ")
        .map(|at| text[at..].lines().next().unwrap().to_string())
        .expect("the cockpit has a `travel_to`");
    let bad = text.replacen(&block, "travel_to = nan", 1);
    let offset = bad.find("travel_to = nan").unwrap() + "travel_to = ".len();
    let (line, col) = SourceFile::new("b.toml", &bad).line_col(offset);
    assert_eq!(
        headers(&system, &bad),
        [format!(
            "b.toml:{line}:{col}: error: `travel_to` is NaN, expected a fraction of full travel within 0..1 [G044]"
        )]
    );
}

#[test]
fn a_limb_must_be_able_to_work_its_control() {
    refused(
        Code::LimbCannotWork,
        "wheel.PL1",
        "limb = \"left_hand\"",
        "limb = \"left_foot\"",
        "\"left_foot\"",
        "limb `left_foot` cannot work control `wheel`",
    );
    refused(
        Code::LimbCannotWork,
        "brake.BP",
        "limb = \"right_foot\"",
        "limb = \"right_hand\"",
        "\"right_hand\"",
        "limb `right_hand` cannot work control `brake`",
    );
    refused(
        Code::FieldNotForAction,
        "wheel.BRK",
        "control = \"wheel\"",
        "limb = \"left_hand\"\ncontrol = \"wheel\"",
        "\"left_hand\"",
        "action `event` takes no limb, but `limb = \"left_hand\"` is given",
    );
}

#[test]
fn a_field_the_action_does_not_use_is_refused() {
    refused(
        Code::FieldNotForAction,
        "accelerator.AP",
        "travel_step = 0.3333",
        "travel_step = 0.3333\narc_deg = 15.0",
        "15.0",
        "`arc_deg` does not apply to action `press`",
    );
    refused(
        Code::FieldNotForAction,
        "accelerator.RFA",
        "point = \"pad\"",
        "point = \"pad\"\nrim_angle_deg = 10.0",
        "10.0",
        "`rim_angle_deg` does not apply to a grab of the accelerator",
    );
}

/// The cockpit's bindings with one more `[[task]]` table at the end; the expected header's
/// position is that of `needle` inside the appended table.
fn task_refused(table: &str, needle: &str, message: &str, code: Code) {
    let (system, text) = cockpit();
    let text = format!("{text}\n[[task]]\n{table}\n");
    let table_at = text.rfind("[[task]]").unwrap();
    let offset = table_at + text[table_at..].find(needle).unwrap();
    let (line, col) = SourceFile::new("b.toml", &text).line_col(offset);
    assert_eq!(
        headers(&system, &text),
        [format!("b.toml:{line}:{col}: error: {message} [{code}]")],
        "{table}"
    );
}

#[test]
fn a_task_table_names_a_planner_command_once_and_checks_its_fields() {
    task_refused(
        "command = \"Fly\"",
        "\"Fly\"",
        "`[[task]]` for `Fly`, which is not a planner command of the system",
        Code::UnknownTask,
    );
    task_refused(
        "command = \"TurnLeft\"",
        "\"TurnLeft\"",
        "`TurnLeft` has two `[[task]]` tables",
        Code::TaskTwice,
    );
    for (value, shown) in [
        ("nan", "NaN"),
        ("inf", "inf"),
        ("-1e300", "-1e300"),
        ("1080.5", "1080.5"),
    ] {
        task_refused(
            &format!("command = \"Accelerate\"\nwheel_by_deg = {value}"),
            value,
            &format!("`wheel_by_deg` is {shown}, expected degrees within ±1080"),
            Code::NumberOutOfRange,
        );
    }
    task_refused(
        "command = \"Accelerate\"\nwheel_by_deg = 1.0\nwheel_to_deg = 0.0",
        "0.0",
        "a task gives both `wheel_by_deg` and `wheel_to_deg`",
        Code::BindingSyntax,
    );
    task_refused(
        "command = \"Accelerate\"\nlane_change = \"up\"",
        "\"up\"",
        "unknown `lane_change` value `up`",
        Code::BindingSyntax,
    );
    task_refused(
        "command = \"Accelerate\"\nlane_change = \"left\"\nwheel_to_deg = 10.0",
        "10.0",
        "a lane change gives a wheel angle",
        Code::BindingSyntax,
    );
    task_refused(
        "command = \"Accelerate\"\nends_parked = 1",
        "1",
        "`task.ends_parked` is an integer, expected a boolean",
        Code::BindingSyntax,
    );
    task_refused(
        "command = \"Accelerate\"\ncar = \"flying\"",
        "\"flying\"",
        "unknown `car` value `flying`",
        Code::BindingSyntax,
    );
    task_refused(
        "command = \"Accelerate\"\ncar = 3",
        "3",
        "`task.car` is an integer, expected a string",
        Code::BindingSyntax,
    );
    for clash in ["lane_change = \"left\"", "ends_parked = true"] {
        task_refused(
            &format!("command = \"Accelerate\"\n{clash}\ncar = \"at_rest\""),
            "\"at_rest\"",
            "a task gives `car` as well as what already says where the car ends",
            Code::BindingSyntax,
        );
    }
}

#[test]
fn the_cockpit_says_where_its_tasks_leave_the_car() {
    let (system, text) = cockpit();
    let file = SourceFile::new("b.toml", &text);
    let bindings = load_bindings(&file, &system).unwrap_or_else(|d| panic!("{d:?}"));
    use chauffeur_interpreter::CarIntent;
    for (command, car) in [
        ("StartOff", CarIntent::MovingOff),
        ("Stop", CarIntent::AtRest),
        ("EmergencyStop", CarIntent::AtRest),
        ("Accelerate", CarIntent::Any),
        ("Park", CarIntent::Any),
    ] {
        assert_eq!(bindings.task(command).car, car, "{command}");
    }
}
