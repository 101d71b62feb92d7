//! `trace.mcap`, read back with the `mcap` crate's reader: its channels and their JSON schemas,
//! a message on each per-period topic for every `signals.csv` row at that row's time, a log
//! message for every command line and action, timestamps that never go back; the same bytes for
//! the same scenario and seed; and on the physics plant, every joint's state and a frame for
//! every robot link the world simulates and for each control's moving part.

use chauffeur_harness::progress::PlainLines;
use chauffeur_harness::trace::MCAP_TOPICS;
use chauffeur_harness::{load_scenario, run_with, PlantKind, RunOptions, Scenario, Trace};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A bundled scenario on the kinematic plant (lane_change's own is the physics plant).
fn bundled(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios/runs")
        .join(format!("{name}.toml"));
    let mut scenario = load_scenario(&path).unwrap_or_else(|errors| {
        panic!(
            "{}",
            errors
                .iter()
                .map(|(f, d)| d.header(f))
                .collect::<Vec<_>>()
                .join("\n")
        )
    });
    scenario.plant = chauffeur_harness::PlantKind::Kinematic;
    scenario
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("chauffeur-mcap-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Runs `scenario` traced into `dir` (the trace finished), returning the summary.
fn traced(scenario: &Scenario, dir: &Path) -> chauffeur_harness::Summary {
    let mut trace = Trace::create(dir).expect("the trace folder");
    let options = RunOptions {
        wall_time: false,
        ..RunOptions::default()
    };
    let outcome = run_with(
        scenario,
        &options,
        &mut Vec::new(),
        &mut PlainLines(|_: &str| {}),
        Some(&mut trace),
    )
    .unwrap_or_else(|_| panic!("the run starts"));
    trace.finish().expect("trace.mcap finished");
    outcome.summary
}

/// One message as read back.
struct Read {
    topic: String,
    log_time: u64,
    json: serde_json::Value,
}

/// A channel's schema name, schema encoding and message encoding.
type ChannelKind = (String, String, String);

/// Every message of `trace.mcap`, in file order; and each channel's kind by topic.
fn read_mcap(dir: &Path) -> (Vec<Read>, BTreeMap<String, ChannelKind>) {
    let bytes = std::fs::read(dir.join("trace.mcap")).expect("trace.mcap");
    let mut channels = BTreeMap::new();
    let mut messages = Vec::new();
    for message in mcap::MessageStream::new(&bytes).expect("an MCAP file") {
        let message = message.expect("a readable message");
        let schema = message.channel.schema.as_ref().expect("a schema");
        channels.insert(
            message.channel.topic.clone(),
            (
                schema.name.clone(),
                schema.encoding.clone(),
                message.channel.message_encoding.clone(),
            ),
        );
        messages.push(Read {
            topic: message.channel.topic.clone(),
            log_time: message.log_time,
            json: serde_json::from_slice(&message.data).expect("a JSON message"),
        });
    }
    (messages, channels)
}

/// The times of `signals.csv`'s rows, ns.
fn row_times(dir: &Path) -> Vec<u64> {
    let text = std::fs::read_to_string(dir.join("signals.csv")).expect("signals.csv");
    text.lines()
        .skip(1)
        .map(|row| {
            let t: f64 = row.split(',').next().unwrap().parse().unwrap();
            (t * 1e9).round() as u64
        })
        .collect()
}

fn of<'a>(messages: &'a [Read], topic: &str) -> Vec<&'a Read> {
    messages.iter().filter(|m| m.topic == topic).collect()
}

#[test]
fn the_kinematic_run_has_every_channel_a_message_per_period_and_its_log() {
    let dir = scratch("kinematic");
    let summary = traced(&bundled("lane_change"), &dir);
    assert!(summary.success);
    let (messages, channels) = read_mcap(&dir);

    // The summary lists every channel with its schema, JSON throughout.
    let bytes = std::fs::read(dir.join("trace.mcap")).unwrap();
    let file_summary = mcap::Summary::read(&bytes)
        .expect("a summary")
        .expect("the summary section");
    let mut topics: Vec<&str> = file_summary
        .channels
        .values()
        .map(|c| c.topic.as_str())
        .collect();
    topics.sort_unstable();
    let mut expected: Vec<&str> = MCAP_TOPICS.to_vec();
    expected.sort_unstable();
    assert_eq!(topics, expected);
    for channel in file_summary.channels.values() {
        let schema = channel.schema.as_ref().expect("a schema");
        assert_eq!(schema.encoding, "jsonschema", "{}", channel.topic);
        assert_eq!(channel.message_encoding, "json", "{}", channel.topic);
        let schema: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
        assert_eq!(schema["type"], "object", "{}", channel.topic);
    }
    let names: BTreeMap<&str, &str> = file_summary
        .channels
        .values()
        .map(|c| (c.topic.as_str(), c.schema.as_ref().unwrap().name.as_str()))
        .collect();
    assert_eq!(names["/tf"], "foxglove.FrameTransforms");
    assert_eq!(names["/log"], "foxglove.Log");
    assert_eq!(names["/joint_states"], "sensor_msgs/msg/JointState");

    // A message on each per-period topic at every row's time, in order; no joint states on a
    // plant without a robot.
    let times = row_times(&dir);
    assert_eq!(times.len(), (summary.sim_s / 0.01).round() as usize + 1);
    for topic in ["/signals", "/wheel_angle", "/grasp_forces", "/tf"] {
        let stamps: Vec<u64> = of(&messages, topic).iter().map(|m| m.log_time).collect();
        assert_eq!(stamps, times, "{topic}");
    }
    assert!(of(&messages, "/joint_states").is_empty());
    assert!(!channels.contains_key("/joint_states"));
    let statistics = file_summary.stats.expect("statistics");
    assert_eq!(statistics.message_count, messages.len() as u64);
    assert_eq!(statistics.message_start_time, 0);
    assert_eq!(statistics.message_end_time, *times.last().unwrap());

    // Each message's own timestamp is its log time; times never go back in the file.
    let mut last = 0;
    for message in &messages {
        assert!(message.log_time >= last, "{} went back", message.topic);
        last = message.log_time;
        let stamp = match message.topic.as_str() {
            "/signals" | "/wheel_angle" | "/grasp_forces" | "/log" => &message.json["timestamp"],
            "/tf" => &message.json["transforms"][0]["timestamp"],
            other => panic!("an unexpected topic {other}"),
        };
        let ns = stamp["sec"].as_u64().unwrap() * 1_000_000_000 + stamp["nsec"].as_u64().unwrap();
        assert_eq!(ns, message.log_time, "{}", message.topic);
    }

    // The kinematic plant's frames: the four limbs' end points and the wheel, from the car,
    // then the car on the road.
    let tf = &of(&messages, "/tf")[0].json["transforms"];
    let frames: Vec<&str> = tf
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["child_frame_id"].as_str().unwrap())
        .collect();
    assert_eq!(
        frames,
        [
            "left_hand",
            "right_hand",
            "left_foot",
            "right_foot",
            "steering_wheel",
            "car"
        ]
    );
    assert!(tf.as_array().unwrap().iter().all(|t| t["parent_frame_id"]
        == if t["child_frame_id"] == "car" {
            "road"
        } else {
            "car"
        }));

    // The wheel topic carries the signals' angle; the reference only while a turn runs, and
    // then within 2° of the angle on the kinematic plant.
    let signals = of(&messages, "/signals");
    let wheel = of(&messages, "/wheel_angle");
    let mut turning = 0;
    for (s, w) in signals.iter().zip(&wheel) {
        assert_eq!(
            s.json["values"]["wheel_angle_deg"], w.json["measured_deg"],
            "at {}",
            s.log_time
        );
        assert_eq!(
            s.json["values"]["wheel_reference_deg"],
            w.json["reference_deg"]
        );
        if let (Some(r), Some(m)) = (
            w.json["reference_deg"].as_f64(),
            w.json["measured_deg"].as_f64(),
        ) {
            turning += 1;
            assert!((r - m).abs() <= 2.0, "reference {r} against {m}");
        }
    }
    assert!(turning > 0, "a lane change turns the wheel");

    // The log: every command line, then each action as it finished, as the text files have them.
    let commands = std::fs::read_to_string(dir.join("commands.jsonl")).unwrap();
    let actions = std::fs::read_to_string(dir.join("actions.jsonl")).unwrap();
    let log = of(&messages, "/log");
    let logged_commands: Vec<&str> = log
        .iter()
        .filter(|m| m.json["name"] == "command")
        .map(|m| m.json["message"].as_str().unwrap())
        .collect();
    assert_eq!(logged_commands, commands.lines().collect::<Vec<_>>());
    let logged_actions = log.iter().filter(|m| m.json["name"] == "action").count();
    assert_eq!(logged_actions, actions.lines().count());
    assert!(
        log.iter().all(|m| m.json["level"] == 2),
        "all info: no fault"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_same_scenario_and_seed_write_the_same_mcap_bytes() {
    let (a, b) = (scratch("same-a"), scratch("same-b"));
    let scenario = bundled("parking");
    traced(&scenario, &a);
    traced(&scenario, &b);
    let (x, y) = (
        std::fs::read(a.join("trace.mcap")).unwrap(),
        std::fs::read(b.join("trace.mcap")).unwrap(),
    );
    assert!(x.len() > 1000);
    assert!(x == y, "trace.mcap differs between two runs of one seed");
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn a_fault_is_an_error_in_the_log_and_the_file_is_finished() {
    // The bindings leave `wheel.PL1`'s place on the rim out: the left hand's first grab is a
    // fault at 0 s (as in `trace.rs`).
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let dir = scratch("fault");
    std::fs::create_dir_all(&dir).unwrap();
    let bindings = std::fs::read_to_string(root.join("bindings/cockpit.toml")).unwrap();
    let pl1 = bindings.find("terminal = \"wheel.PL1\"").unwrap();
    let angle = pl1 + bindings[pl1..].find("rim_angle_deg = 90.0\n").unwrap();
    let bindings = format!(
        "{}{}",
        &bindings[..angle],
        &bindings[angle + "rim_angle_deg = 90.0\n".len()..]
    );
    std::fs::write(dir.join("bindings.toml"), bindings).unwrap();
    let system = std::fs::read_to_string(root.join("systems/cockpit.toml"))
        .unwrap()
        .replace("../grammars", &root.join("grammars").display().to_string())
        .replace("../bindings/cockpit.toml", "bindings.toml");
    std::fs::write(dir.join("system.toml"), system).unwrap();
    let scenario = format!(
        "cockpit = \"{}\"\nsystem = \"system.toml\"\nseed = 1\npolicy = \"first\"\ntiming = \"async\"\nplant = \"kinematic\"\nstop_after_s = 60.0\nstream = \"{}\"\n",
        root.join("cockpit/compact_car.toml").display(),
        root.join("streams/parking.txt").display()
    );
    let path = dir.join("fault.toml");
    std::fs::write(&path, scenario).unwrap();
    let scenario = load_scenario(&path).unwrap_or_else(|_| panic!("the fault scenario loads"));
    let trace_dir = dir.join("trace");
    let summary = traced(&scenario, &trace_dir);
    assert_eq!(summary.end, chauffeur_harness::run::RunEnd::Fault);
    let (messages, _) = read_mcap(&trace_dir);
    let errors: Vec<&Read> = of(&messages, "/log")
        .into_iter()
        .filter(|m| m.json["level"] == 4)
        .collect();
    assert!(!errors.is_empty(), "the fault logged as an error");
    assert!(
        errors.iter().all(|m| m.log_time == 0),
        "the fault is at 0 s"
    );
    let command = errors
        .iter()
        .find(|m| m.json["name"] == "command")
        .expect("the faulted command's line");
    assert!(command.json["message"]
        .as_str()
        .unwrap()
        .contains("left_hand cannot grasp the wheel"));
    // One period: its signals, frames and nothing after.
    assert_eq!(of(&messages, "/signals").len(), 1);
    assert_eq!(of(&messages, "/tf").len(), 1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_physics_run_has_joint_states_and_a_frame_per_link_and_control() {
    let dir = scratch("physics");
    let mut scenario = bundled("start_off");
    scenario.plant = PlantKind::Physics;
    let summary = traced(&scenario, &dir);
    let (messages, channels) = read_mcap(&dir);
    let times = row_times(&dir);
    assert_eq!(channels["/joint_states"].0, "sensor_msgs/msg/JointState");

    // A joint state per period, every actuated joint named, angles in the URDF's limits
    // (a motor may overshoot a limit a little: 0.05 rad).
    let urdf = urdf_rs::read_file(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/robot/reemc.urdf"),
    )
    .expect("the URDF");
    let limits: BTreeMap<&str, (f64, f64)> = urdf
        .joints
        .iter()
        .filter(|j| matches!(j.joint_type, urdf_rs::JointType::Revolute))
        .map(|j| (j.name.as_str(), (j.limit.lower, j.limit.upper)))
        .collect();
    let first_signals = &of(&messages, "/signals")[0].json["values"];
    let actuated: Vec<&str> = limits
        .keys()
        .copied()
        .filter(|j| first_signals.get(format!("{j}_deg")).is_some())
        .collect();
    assert!(actuated.len() >= 20, "{actuated:?}");
    let states = of(&messages, "/joint_states");
    assert_eq!(states.iter().map(|m| m.log_time).collect::<Vec<_>>(), times);
    for state in &states {
        let names = state.json["name"].as_array().unwrap();
        let positions = state.json["position"].as_array().unwrap();
        let velocities = state.json["velocity"].as_array().unwrap();
        // Every actuated joint: the ones the signals have a column of (the locked torso's
        // joints are not actuated).
        assert_eq!(names.len(), actuated.len(), "every actuated joint");
        assert_eq!(positions.len(), names.len());
        assert_eq!(velocities.len(), names.len());
        assert!(state.json["effort"].as_array().unwrap().is_empty());
        for (name, q) in names.iter().zip(positions) {
            let (lo, hi) = limits[name.as_str().unwrap()];
            let q = q.as_f64().expect("a finite angle");
            assert!(
                q >= lo - 0.05 && q <= hi + 0.05,
                "{name} at {q} outside [{lo}, {hi}]"
            );
        }
    }
    // The joint states agree with the signals' joint columns (degrees there, radians here).
    let last_signals = of(&messages, "/signals").last().unwrap().json["values"].clone();
    let last_state = &states.last().unwrap().json;
    for (name, q) in last_state["name"]
        .as_array()
        .unwrap()
        .iter()
        .zip(last_state["position"].as_array().unwrap())
    {
        let deg = last_signals[format!("{}_deg", name.as_str().unwrap())]
            .as_f64()
            .unwrap();
        assert!(
            (deg.to_radians() - q.as_f64().unwrap()).abs() < 1e-5,
            "{name}"
        );
    }

    // Frames: robot links by their URDF names (each once), then the controls' moving parts,
    // every rotation a unit quaternion, the same frames at every period.
    let link_names: Vec<&str> = urdf.links.iter().map(|l| l.name.as_str()).collect();
    let tf = of(&messages, "/tf");
    assert_eq!(tf.len(), times.len());
    let frames_of = |m: &Read| -> Vec<String> {
        m.json["transforms"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| t["child_frame_id"].as_str().unwrap().to_string())
            .collect()
    };
    let every = frames_of(tf[0]);
    let controls = [
        "steering_wheel",
        "accelerator_pedal",
        "brake_pedal",
        "clutch_pedal",
        "gear_lever",
        "turn_signal_stalk",
        "handbrake",
    ];
    // start_off drives the car on the road: its frame in the road's comes last.
    let (car, first) = every.split_last().expect("frames");
    assert_eq!(car, "car");
    assert_eq!(first[first.len() - controls.len()..], controls);
    let links = &first[..first.len() - controls.len()];
    // Every URDF link, once, in the URDF's order (those folded into another's body too: a
    // viewer finds every frame the URDF names in the data).
    assert_eq!(links, link_names.as_slice(), "a frame per URDF link");
    // Each link from its URDF parent link (the root from `car`), as a URDF viewer chains
    // them; a revolute joint keeps its child's origin at the joint's origin in the parent
    // whatever its angle, so every link's offset from its parent is the URDF's, to 1 mm, and
    // a fixed joint's whole pose is (checked at mid-run, with the limbs away from their
    // seated posture).
    for t in tf[tf.len() / 2].json["transforms"].as_array().unwrap() {
        let child = t["child_frame_id"].as_str().unwrap();
        let parent = t["parent_frame_id"].as_str().unwrap();
        match urdf.joints.iter().find(|j| j.child.link == child) {
            Some(joint) => {
                assert_eq!(parent, joint.parent.link, "{child}'s parent");
                let offset = &t["translation"];
                for (axis, expected) in ["x", "y", "z"].iter().zip(joint.origin.xyz.0) {
                    let got = offset[axis].as_f64().unwrap();
                    assert!(
                        (got - expected).abs() < 1e-3,
                        "{child}: {offset} against the URDF's {:?}",
                        joint.origin.xyz.0
                    );
                }
                if matches!(joint.joint_type, urdf_rs::JointType::Fixed) {
                    let [roll, pitch, yaw] = joint.origin.rpy.0;
                    let q = rapier3d::na::UnitQuaternion::from_euler_angles(roll, pitch, yaw);
                    let r = &t["rotation"];
                    let got = rapier3d::na::UnitQuaternion::from_quaternion(
                        rapier3d::na::Quaternion::new(
                            r["w"].as_f64().unwrap(),
                            r["x"].as_f64().unwrap(),
                            r["y"].as_f64().unwrap(),
                            r["z"].as_f64().unwrap(),
                        ),
                    );
                    assert!(
                        got.angle_to(&q) < 1e-3,
                        "{child}: {r} against the URDF's rpy {:?}",
                        joint.origin.rpy.0
                    );
                }
            }
            None if child == "car" => assert_eq!(parent, "road", "the car is on the road"),
            None => assert_eq!(parent, "car", "{child} is a root or a control"),
        }
    }
    for m in &tf {
        assert_eq!(frames_of(m), every);
        for t in m.json["transforms"].as_array().unwrap() {
            let r = &t["rotation"];
            let norm: f64 = ["x", "y", "z", "w"]
                .iter()
                .map(|k| r[k].as_f64().unwrap().powi(2))
                .sum();
            assert!((norm - 1.0).abs() < 1e-5, "{t}");
        }
    }
    // The wheel frame sits at the wheel's centre, as the cockpit file places it.
    let cockpit = scenario.cockpit();
    let wheel = tf[0].json["transforms"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["child_frame_id"] == "steering_wheel")
        .unwrap()["translation"]
        .clone();
    for (axis, expected) in ["x", "y", "z"].iter().zip(cockpit.wheel.centre_m) {
        assert!(
            (wheel[axis].as_f64().unwrap() - expected).abs() < 1e-3,
            "{wheel}"
        );
    }
    assert!(summary.sim_s > 0.0);
    let _ = std::fs::remove_dir_all(&dir);
}
