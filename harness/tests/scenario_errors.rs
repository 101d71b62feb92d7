//! Hostile scenario files as a data table: each a base scenario with one field changed, added
//! or removed, and the exact header of its error (`file:line:col: error: message [code]`).
//! Scenarios are written into a scratch folder beside copies of nothing: their paths point at
//! the bundled cockpit, system and streams by absolute path.

use chauffeur_harness::scenario::{parse_scenario, Defaults, ScenarioCommand};
use chauffeur_harness::{load_scenario, PlantKind, PolicyKind};
use chauffeur_interpreter::Timing;
use std::path::{Path, PathBuf};

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

/// A scratch folder of this test process.
fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("chauffeur-harness-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The base scenario, `{S}` standing for the bundled scenarios folder.
const BASE: &str = r#"cockpit = "{S}/cockpit/compact_car.toml"
system = "{S}/systems/cockpit.toml"
seed = 1
policy = "first"
timing = "async"
plant = "kinematic"
stop_after_s = 120.0
[[command]]
name = "StartOff"
at_s = 0.0
[[command]]
name = "Accelerate"
at_s = 2.0
"#;

fn base() -> String {
    BASE.replace("{S}", &scenarios().display().to_string())
}

/// `base` with the line starting `key` replaced by `with` (removed when empty).
fn with_line(text: &str, key: &str, with: &str) -> String {
    let mut found = false;
    let lines: Vec<String> = text
        .lines()
        .filter_map(|line| {
            if !found && line.starts_with(key) {
                found = true;
                (!with.is_empty()).then(|| with.to_string())
            } else {
                Some(line.to_string())
            }
        })
        .collect();
    assert!(found, "no line {key}");
    lines.join("\n") + "\n"
}

fn header(text: &str) -> String {
    let path = Path::new("s.toml");
    match parse_scenario(path, text) {
        Ok(_) => "ok".to_string(),
        Err(errors) => {
            let (file, diagnostic) = &errors[0];
            diagnostic.header(file)
        }
    }
}

#[test]
fn the_base_scenario_loads_with_every_field_read() {
    let scenario = parse_scenario(Path::new("s.toml"), &base()).expect("the base is valid");
    assert_eq!(scenario.seed(), 1);
    assert_eq!(scenario.policy, PolicyKind::First);
    assert_eq!(scenario.timing, Timing::Async);
    assert_eq!(scenario.stop_after_s, 120.0);
    assert_eq!(
        scenario.commands,
        vec![
            ScenarioCommand {
                name: "StartOff".into(),
                at_s: Some(0.0)
            },
            ScenarioCommand {
                name: "Accelerate".into(),
                at_s: Some(2.0)
            }
        ]
    );
}

#[test]
fn a_scenario_of_three_lines_gets_every_default() {
    let s = scenarios().display().to_string();
    let text = format!(
        "cockpit = \"{s}/cockpit/compact_car_assisted.toml\"\nsystem = \"{s}/systems/cockpit.toml\"\ncommand = [{{ name = \"StartOff\" }}]\n"
    );
    assert_eq!(text.lines().count(), 3);
    let scenario = parse_scenario(Path::new("s.toml"), &text).expect("three lines are a scenario");
    assert_eq!(scenario.seed(), Defaults::SEED);
    assert_eq!(scenario.seed(), 0);
    assert_eq!(scenario.policy, PolicyKind::First);
    assert_eq!(scenario.timing, Timing::Async);
    assert_eq!(scenario.plant, PlantKind::Physics);
    assert_eq!(scenario.stop_after_s, 600.0);
    assert!(scenario.disturbance().is_none());
    assert_eq!(
        scenario.commands,
        vec![ScenarioCommand {
            name: "StartOff".into(),
            at_s: None
        }]
    );
}

#[test]
fn hostile_scenarios_get_their_exact_header() {
    let s = scenarios().display().to_string();
    // (the line to change, what it becomes ("" removes it), the header expected)
    let table: Vec<(&str, String, String)> = vec![
        (
            "stop_after_s",
            "stop_after_s = nan".into(),
            "s.toml:7:16: error: `stop_after_s` is NaN, expected a duration above 0 and at most 86400 s [H002]".into(),
        ),
        (
            "stop_after_s",
            "stop_after_s = inf".into(),
            "s.toml:7:16: error: `stop_after_s` is inf, expected a duration above 0 and at most 86400 s [H002]".into(),
        ),
        (
            "stop_after_s",
            "stop_after_s = -1.0".into(),
            "s.toml:7:16: error: `stop_after_s` is -1, expected a duration above 0 and at most 86400 s [H002]".into(),
        ),
        (
            "stop_after_s",
            "stop_after_s = 0".into(),
            "s.toml:7:16: error: `stop_after_s` is 0, expected a duration above 0 and at most 86400 s [H002]".into(),
        ),
        (
            "stop_after_s",
            "stop_after_s = 1e300".into(),
            "s.toml:7:16: error: `stop_after_s` is 1e300, expected a duration above 0 and at most 86400 s [H002]".into(),
        ),
        (
            "stop_after_s",
            "stop_after_s = \"120\"".into(),
            "s.toml:7:16: error: `stop_after_s` is a string, expected f64 [H001]".into(),
        ),
        // Left out: the default (600 s).
        ("stop_after_s", "".into(), "ok".into()),
        (
            "seed",
            "seed = -1".into(),
            "s.toml:3:8: error: `seed` is -1, expected a whole number from 0 to 9223372036854775807 [H002]".into(),
        ),
        (
            "seed",
            "seed = 1e300".into(),
            "s.toml:3:8: error: `seed` is 1e300, expected a whole number from 0 to 9223372036854775807 [H002]".into(),
        ),
        (
            "seed",
            "seed = nan".into(),
            "s.toml:3:8: error: `seed` is NaN, expected a whole number from 0 to 9223372036854775807 [H002]".into(),
        ),
        (
            "seed",
            "seed = \"one\"".into(),
            "s.toml:3:8: error: `seed` is a string, expected a whole number from 0 to 9223372036854775807 [H001]".into(),
        ),
        (
            "seed",
            "sed = 1".into(),
            "s.toml:3:1: error: unknown field `sed`, expected one of `cockpit`, `system`, `disturbance`, `seed`, `policy`, `timing`, `plant`, `stop_after_s`, `command`, `stream`, `road` [H001]".into(),
        ),
        (
            "policy",
            "policy = \"best\"".into(),
            "s.toml:4:10: error: `policy` is \"best\", expected \"first\", \"random\" or \"sensor\" [H003]".into(),
        ),
        (
            "policy",
            "policy = 3".into(),
            "s.toml:4:10: error: `policy` is an integer, expected a string [H001]".into(),
        ),
        (
            "timing",
            "timing = \"sync\"".into(),
            "s.toml:5:10: error: `timing` is \"sync\", expected \"async\" or \"ticks\" [H003]".into(),
        ),
        (
            "plant",
            "plant = \"rapier\"".into(),
            "s.toml:6:9: error: `plant` is \"rapier\", expected \"kinematic\" or \"physics\" [H003]".into(),
        ),
        // Left out: the default (physics).
        ("plant", "".into(), "ok".into()),
        (
            "name = \"Accelerate\"",
            "name = \"Acelerate\"".into(),
            "s.toml:12:8: error: `Acelerate` is not a command of the system; did you mean `Accelerate`? [H010]".into(),
        ),
        (
            "name = \"Accelerate\"",
            "name = \"Fly\"".into(),
            "s.toml:12:8: error: `Fly` is not a command of the system [H010]".into(),
        ),
        (
            "name = \"Accelerate\"",
            "nme = \"Accelerate\"".into(),
            "s.toml:12:1: error: unknown field `nme`, expected `name` or `at_s` [H001]".into(),
        ),
        (
            "at_s = 2.0",
            "at_s = -1.0".into(),
            "s.toml:13:8: error: `command.at_s` is -1, expected a time from 0 to `stop_after_s` (120 s) [H002]".into(),
        ),
        (
            "at_s = 2.0",
            "at_s = nan".into(),
            "s.toml:13:8: error: `command.at_s` is NaN, expected a time from 0 to `stop_after_s` (120 s) [H002]".into(),
        ),
        (
            "at_s = 2.0",
            "at_s = 500.0".into(),
            "s.toml:13:8: error: `command.at_s` is 500, expected a time from 0 to `stop_after_s` (120 s) [H002]".into(),
        ),
        (
            "at_s = 0.0",
            "at_s = 3.0".into(),
            "s.toml:13:8: error: `command.at_s` is 2, earlier than the previous command's 3 s; arrival times must not decrease [H002]".into(),
        ),
        (
            "cockpit",
            "cockpit = \"missing.toml\"".into(),
            "s.toml:1:11: error: cannot read the cockpit file `missing.toml`: No such file or directory (os error 2) [H000]".into(),
        ),
        (
            "cockpit",
            format!("cockpit = \"{s}/systems/cockpit.toml\""),
            format!("{s}/systems/cockpit.toml:9:1: error: unknown field `central`, expected one of `robot`, `seat`, `wheel`, `pedals`, `gear_lever`, `stalk`, `handbrake` [P001]"),
        ),
        (
            "system",
            format!("system = \"{s}/streams/parking.txt\""),
            format!("{s}/streams/parking.txt:2:9: error: expected `.`, `=` [G030]"),
        ),
        (
            "system",
            "system = 5".into(),
            "s.toml:2:10: error: `system` is an integer, expected a string [H001]".into(),
        ),
        (
            "seed",
            format!("seed = 1\ndisturbance = \"{s}/cockpit/compact_car.toml\""),
            format!("{s}/cockpit/compact_car.toml:5:1: error: unknown field `robot`, expected one of `duration_s`, `road`, `sweep`, `acceleration`, `impulse` [P010]"),
        ),
        (
            "seed",
            format!("seed = 1\ndisturbance = \"{s}/disturbances/pothole.toml\""),
            "s.toml:4:15: error: the disturbance lasts 8 s (its `duration_s`), less than the scenario's `stop_after_s` (120 s) [H007]".into(),
        ),
        (
            "seed",
            format!("seed = 1\nstream = \"{s}/streams/parking.txt\""),
            "s.toml:4:10: error: both `stream` and `[[command]]` are given [H001]".into(),
        ),
    ];
    let mut wrong = Vec::new();
    for (key, with, expected) in &table {
        let text = with_line(&base(), key, with);
        let found = header(&text);
        if &found != expected {
            wrong.push(format!(
                "{key} -> {with}\n  expected {expected}\n  found    {found}"
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn stream_errors_are_in_the_stream_file() {
    let dir = scratch();
    let stream = dir.join("typo.txt");
    std::fs::write(
        &stream,
        "# a typo on line 3\nStartOff\n  Acelerate  # here\n",
    )
    .unwrap();
    let text = format!(
        "{}stream = \"typo.txt\"\n",
        base().split("[[command]]").next().unwrap()
    );
    let scenario = dir.join("typo.toml");
    std::fs::write(&scenario, &text).unwrap();
    let errors = load_scenario(&scenario).unwrap_err();
    let (file, diagnostic) = &errors[0];
    assert_eq!(
        diagnostic.header(file),
        format!(
            "{}:3:3: error: `Acelerate` is not a command of the system; did you mean `Accelerate`? [H010]",
            stream.display()
        )
    );
    std::fs::write(&stream, "# nothing\n\n").unwrap();
    let errors = load_scenario(&scenario).unwrap_err();
    let (file, diagnostic) = &errors[0];
    assert_eq!(
        diagnostic.header(file),
        format!(
            "{}:8:10: error: the stream `{}` holds no command [H011]",
            scenario.display(),
            stream.display()
        )
    );
}

#[test]
fn a_missing_or_unreadable_scenario_says_so() {
    let errors = load_scenario(Path::new("/nonexistent/s.toml")).unwrap_err();
    let (file, diagnostic) = &errors[0];
    assert_eq!(
        diagnostic.header(file),
        "/nonexistent/s.toml:1:1: error: cannot read the scenario file: No such file or directory (os error 2) [H000]"
    );
    let errors = load_scenario(Path::new("/dev/zero")).unwrap_err();
    let (file, diagnostic) = &errors[0];
    assert_eq!(
        diagnostic.header(file),
        "/dev/zero:1:1: error: cannot read the scenario file: larger than the 16 MiB (16777216 bytes) accepted for an input file [H000]"
    );
}

#[test]
fn neither_stream_nor_commands_is_refused() {
    let text = base().split("[[command]]").next().unwrap().to_string();
    assert_eq!(
        header(&text),
        "s.toml:1:1: error: no commands: neither `stream` nor `[[command]]` is given [H001]"
    );
}

#[test]
fn a_cockpit_the_kinematic_plant_cannot_take_is_refused_at_the_field() {
    let dir = scratch();
    let cockpit = std::fs::read_to_string(scenarios().join("cockpit/compact_car.toml")).unwrap();
    // The clutch's arm (the third `arm_length_m`) longer than the others.
    let at = cockpit.rfind("arm_length_m = 0.22").unwrap();
    let changed = format!(
        "{}arm_length_m = 0.25{}",
        &cockpit[..at],
        &cockpit[at + "arm_length_m = 0.22".len()..]
    );
    // The copy's robot where the original's is (its path is relative to the cockpit's folder).
    let robot = scenarios().join("robot/reemc.urdf");
    let changed = changed.replace(
        "robot = \"../robot/reemc.urdf\"",
        &format!("robot = {:?}", robot.display().to_string()),
    );
    let path = dir.join("long_clutch.toml");
    std::fs::write(&path, changed).unwrap();
    let text = with_line(
        &base(),
        "cockpit",
        &format!("cockpit = \"{}\"", path.display()),
    );
    assert_eq!(
        header(&text),
        "s.toml:1:11: error: the kinematic plant takes one pedal arm for the three pedals, and this cockpit's differ (arm_length_m 0.22, 0.22, 0.25; arm_angle_rad 0.771, 0.771, 0.771) [H006]"
    );
}

#[test]
fn the_physics_plant_without_a_robot_is_refused_at_the_field_that_chose_it() {
    let dir = scratch();
    let cockpit = std::fs::read_to_string(scenarios().join("cockpit/compact_car.toml")).unwrap();
    let robotless = cockpit.replace("robot = \"../robot/reemc.urdf\"\n", "");
    assert_ne!(robotless, cockpit, "the bundled cockpit names its robot");
    let path = dir.join("robotless.toml");
    std::fs::write(&path, robotless).unwrap();
    let text = with_line(
        &base(),
        "cockpit",
        &format!("cockpit = \"{}\"", path.display()),
    );
    // On the kinematic plant it runs.
    assert_eq!(header(&text), "ok");
    let named = format!(
        "error: the physics plant seats a robot, and the cockpit `{}` names none [H008]",
        path.display()
    );
    // `plant = "physics"` written: the error is at its value.
    let physics = with_line(&text, "plant", "plant = \"physics\"");
    assert_eq!(header(&physics), format!("s.toml:6:9: {named}"));
    // The default plant (physics) can be overridden (`run --plant kinematic`, a sweep's
    // `plant`): the scenario loads, and the run refuses the physics plant, with the code.
    let default = with_line(&text, "plant", "");
    let scenario = parse_scenario(Path::new("s.toml"), &default).expect("loads");
    let refused = chauffeur_harness::Run::new(&scenario, &chauffeur_harness::RunOptions::default())
        .err()
        .expect("no robot to seat");
    assert!(
        matches!(
            refused.kind(),
            chauffeur_harness::run::RunErrorKind::NoRobot { .. }
        ),
        "{refused}"
    );
    assert!(refused.to_string().starts_with("H008: "), "{refused}");
}

#[test]
fn a_road_table_is_read_with_its_defaults_and_each_field_checked() {
    let road = |body: &str| format!("{}[road]\n{body}\n", base());
    // The table's first field is on this line of the file.
    let line = base().lines().count() + 2;
    let scenario = parse_scenario(Path::new("s.toml"), &road("")).expect("an empty [road]");
    let r = scenario.road().expect("a road");
    assert_eq!((r.lanes, r.lane_width_m), (2, 3.5));
    assert_eq!(r.vehicle.slope_percent, 0.0);
    assert!(parse_scenario(Path::new("s.toml"), &base())
        .unwrap()
        .road()
        .is_none());
    let given = road("lanes = 3\nlane_width_m = 3.75\nslope_percent = 10.0\ninitial_speed_mps = 13.9\ninitial_gear = \"3\"");
    let r = parse_scenario(Path::new("s.toml"), &given)
        .unwrap()
        .road()
        .cloned()
        .unwrap();
    assert_eq!(
        (r.lanes, r.lane_width_m, r.vehicle.slope_percent),
        (3, 3.75, 10.0)
    );
    assert_eq!(r.vehicle.initial_speed_mps, 13.9);
    for (body, col, message) in [
        (
            "slope_percent = nan",
            17,
            "`slope_percent` is NaN, expected a slope in % from -30 to 30 [H002]",
        ),
        (
            "slope_percent = 45.0",
            17,
            "`slope_percent` is 45, expected a slope in % from -30 to 30 [H002]",
        ),
        (
            "initial_speed_mps = 1e300",
            21,
            "`initial_speed_mps` is 1e300, expected a speed in m/s from -5 to 50 [H002]",
        ),
        (
            "initial_speed_mps = -inf",
            21,
            "`initial_speed_mps` is -inf, expected a speed in m/s from -5 to 50 [H002]",
        ),
        (
            "lane_width_m = 0.0",
            16,
            "`lane_width_m` is 0, expected a width in m from 2.5 to 4.5 [H002]",
        ),
        (
            "lanes = 0",
            9,
            "`lanes` is 0, expected a whole number from 1 to 4 [H002]",
        ),
        (
            "lanes = 2.5",
            9,
            "`lanes` is 2.5, expected a whole number from 1 to 4 [H002]",
        ),
        ("initial_gear = \"6\"", 16, "`initial_gear` is \"6\""),
    ] {
        let said = header(&road(body));
        assert!(
            said.starts_with(&format!("s.toml:{line}:{col}: error: ")) && said.contains(message),
            "{body}: {said}"
        );
    }
    // A gear the engine cannot turn in at that speed, said at the gear.
    let said = header(&road("initial_speed_mps = 30.0\ninitial_gear = \"1\""));
    assert!(
        said.starts_with(&format!("s.toml:{}:16: error: ", line + 1))
            && said.contains("above its rev limit of 6000 rpm"),
        "{said}"
    );
    let said = header(&road("initial_speed_mps = 5.0\ninitial_gear = \"R\""));
    assert!(said.contains("drives the car the other way"), "{said}");
    let said = header(&road("slope = 3.0"));
    assert!(
        said.contains("unknown field `slope`") && said.contains("[H001]"),
        "{said}"
    );
}

#[test]
fn a_roads_surface_is_read_with_its_class_and_features_each_field_checked() {
    use chauffeur_physics::vehicle::{RoadClass, RoadFeature};
    let road = |body: &str| {
        format!(
            "{}[road]\n{body}\n",
            with_line(&base(), "seed = 1", "seed = 4")
        )
    };
    let surface = |body: &str| {
        parse_scenario(Path::new("s.toml"), &road(body))
            .unwrap_or_else(|e| panic!("{body}: {}", e[0].1.header(&e[0].0)))
            .road()
            .expect("a road")
            .vehicle
            .surface
            .clone()
    };
    // Class A unless said, drawn with the scenario's seed; `smooth` is the plane.
    let default = surface("");
    assert_eq!((default.class, default.seed), (Some(RoadClass::A), 4));
    assert!(default.features.is_empty());
    assert_eq!(surface("class = \"D\"").class, Some(RoadClass::D));
    assert!(surface("class = \"smooth\"").is_smooth());
    // A pothole in the left lane's right wheel track; a bump across the right lane.
    let given = surface(
        "lanes = 2\n[[road.feature]]\nkind = \"pothole\"\nat_m = 30.0\nlength_m = 0.6\nsize_m = 0.05\nlane = 2\nacross = \"right\"\n[[road.feature]]\nkind = \"bump\"\nat_m = 80.0\nlength_m = 2.0\nsize_m = 0.08\n",
    );
    assert_eq!(
        given.features,
        [
            RoadFeature {
                at_m: 30.0,
                length_m: 0.6,
                height_m: -0.05,
                from_offset_m: 1.75,
                to_offset_m: 3.5,
            },
            RoadFeature {
                at_m: 80.0,
                length_m: 2.0,
                height_m: 0.08,
                from_offset_m: -1.75,
                to_offset_m: 1.75,
            },
        ]
    );
    // A reseed draws the road again with the new seed.
    let reseeded = parse_scenario(Path::new("s.toml"), &road(""))
        .unwrap()
        .with_seed(9)
        .unwrap();
    assert_eq!(reseeded.road().unwrap().vehicle.surface.seed, 9);
    // Each bad field at its line and column, with the accepted range or words.
    let feature = |fields: &str| {
        format!("[[road.feature]]\nkind = \"pothole\"\nat_m = 30.0\nlength_m = 0.6\nsize_m = 0.05\n{fields}")
    };
    let first = base().lines().count() + 2;
    for (body, line, col, message) in [
        (
            "class = \"F\"".to_string(),
            first,
            9,
            "`class` is \"F\", expected an ISO 8608 class `A` to `E`, or `smooth` [H003]",
        ),
        (
            "class = 3".to_string(),
            first,
            9,
            "`road.class` is an integer, expected a string [H001]",
        ),
        (
            feature("").replace("\"pothole\"", "\"crater\""),
            first + 1,
            8,
            "`feature.kind` is \"crater\", expected `pothole` or `bump` [H003]",
        ),
        (
            feature("").replace("at_m = 30.0", "at_m = nan"),
            first + 2,
            8,
            "`feature.at_m` is NaN, expected m from 0 to 10000 [H002]",
        ),
        (
            feature("").replace("at_m = 30.0", "at_m = -1e300"),
            first + 2,
            8,
            "`feature.at_m` is -1e300, expected m from 0 to 10000 [H002]",
        ),
        (
            feature("").replace("length_m = 0.6", "length_m = 0.0"),
            first + 3,
            12,
            "`feature.length_m` is 0, expected m from 0.1 to 10 [H002]",
        ),
        (
            feature("").replace("size_m = 0.05", "size_m = inf"),
            first + 4,
            10,
            "`feature.size_m` is inf, expected m from 0.005 to 0.3 [H002]",
        ),
        (
            feature("lane = 3"),
            first + 5,
            8,
            "`feature.lane` is 3, expected a lane of the road, 1 to 2 [H002]",
        ),
        (
            feature("across = \"middle\""),
            first + 5,
            10,
            "`feature.across` is \"middle\", expected `right`, `left` or `both` [H003]",
        ),
        (
            feature("depth_m = 0.05"),
            first + 5,
            1,
            "unknown field `depth_m`",
        ),
    ] {
        let said = header(&road(&body));
        assert!(
            said.starts_with(&format!("s.toml:{line}:{col}: error: ")) && said.contains(message),
            "{body}: {said}"
        );
    }
    // At most 100 features: the 101st is refused where it is written.
    let many = feature("").repeat(101);
    let said = header(&road(&many));
    let at = first + 5 * 100;
    assert!(
        said.starts_with(&format!("s.toml:{at}:1: error: "))
            && said.contains("more than 100 `[[road.feature]]` tables, expected at most 100"),
        "{said}"
    );
    // A feature without its size is refused naming the field.
    let said = header(&road(&feature("").replace("size_m = 0.05\n", "")));
    assert!(said.contains("missing field `size_m`"), "{said}");
}
