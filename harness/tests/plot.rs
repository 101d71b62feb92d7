//! `chauffeur plot`'s library on real traces: a kinematic run's trace gives every plot but the
//! joints' as a PNG of the stated size that is not blank; the same trace gives the same bytes;
//! the timeline has a bar for every action in each of its limbs' rows; the wheel plot draws
//! the reference only where the trace has one; and a broken trace is refused naming the file,
//! line and column, leaving the output folder unwritten.

use chauffeur_harness::plot::{plot_trace, plots, read_trace, JointLimits, Timeline, EVENTS_ROW};
use chauffeur_harness::progress::PlainLines;
use chauffeur_harness::{load_scenario, run_with, RunOptions, Trace};
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("chauffeur-plot-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// A kinematic run of a bundled scenario, traced into `dir`.
fn trace_of(name: &str, dir: &Path) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios/runs")
        .join(format!("{name}.toml"));
    let mut scenario = load_scenario(&path).unwrap_or_else(|_| panic!("{name} loads"));
    // The kinematic plant (lane_change's own is the physics plant).
    scenario.plant = chauffeur_harness::PlantKind::Kinematic;
    let mut trace = Trace::create(dir).expect("the trace folder");
    let options = RunOptions {
        wall_time: false,
        ..RunOptions::default()
    };
    run_with(
        &scenario,
        &options,
        &mut Vec::new(),
        &mut PlainLines(|_: &str| {}),
        Some(&mut trace),
    )
    .unwrap_or_else(|_| panic!("the run starts"));
}

/// A PNG decoded (by the `png` crate's decoder): its size and its RGB pixels.
fn decoded(bytes: &[u8]) -> ((u32, u32), Vec<[u8; 3]>) {
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .expect("a PNG");
    let mut buffer = vec![0; reader.output_buffer_size()];
    let frame = reader.next_frame(&mut buffer).expect("its pixels");
    assert_eq!(
        (frame.color_type, frame.bit_depth),
        (png::ColorType::Rgb, png::BitDepth::Eight),
        "plots are 8-bit RGB"
    );
    let pixels = buffer[..frame.buffer_size()]
        .chunks_exact(3)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    ((frame.width, frame.height), pixels)
}

/// A PNG's size and how many of its pixels are not white.
fn inked(bytes: &[u8]) -> ((u32, u32), usize) {
    let (size, pixels) = decoded(bytes);
    (
        size,
        pixels.iter().filter(|p| **p != [255, 255, 255]).count(),
    )
}

#[test]
fn a_kinematic_trace_gives_every_plot_but_the_joints_and_the_same_bytes_twice() {
    let dir = scratch("kinematic");
    trace_of("lane_change", &dir);
    let out = dir.join("plots");
    let written = plot_trace(&dir, &out, None).expect("the plots");
    let names: Vec<String> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        [
            "wheel.png",
            "squeeze.png",
            "pedals.png",
            "lever.png",
            "car_speed.png",
            "car_path.png",
            "timeline.png"
        ],
        "no joint columns on the kinematic plant: no joint plots (its car's, on the road)"
    );
    for path in &written {
        let (size, ink) = inked(&std::fs::read(path).unwrap());
        assert!(
            size.0 >= 700 && size.1 >= 400,
            "{}: {size:?}",
            path.display()
        );
        // Axes, labels and lines: well above a blank canvas's none.
        assert!(
            ink > (size.0 * size.1 / 100) as usize,
            "{}: {ink} pixels inked",
            path.display()
        );
    }
    let again = plots(&read_trace(&dir).unwrap(), None).unwrap();
    for (path, plot) in written.iter().zip(&again) {
        assert!(
            std::fs::read(path).unwrap() == plot.bytes,
            "{} differs between two drawings of one trace",
            plot.name
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_timeline_has_a_bar_per_action_in_each_of_its_limbs_rows() {
    let dir = scratch("timeline");
    trace_of("parking", &dir);
    let data = read_trace(&dir).expect("the trace");
    let timeline = Timeline::of(&data);
    let total: usize = data.actions.iter().map(|a| a.limbs.len().max(1)).sum();
    let bars: usize = timeline.rows.iter().map(|(_, bars)| bars.len()).sum();
    assert_eq!(bars, total);
    let row = |name: &str| &timeline.rows.iter().find(|(n, _)| n == name).unwrap().1;
    for action in &data.actions {
        let rows: Vec<&str> = if action.limbs.is_empty() {
            vec![EVENTS_ROW]
        } else {
            action.limbs.iter().map(String::as_str).collect()
        };
        for r in rows {
            assert!(
                row(r)
                    .iter()
                    .any(|b| b.start_s == action.start_s && Some(b.end_s) == action.end_s),
                "{action:?} in {r}"
            );
        }
    }
    // In a row, a limb does one action at a time: its bars do not overlap.
    for (name, bars) in &timeline.rows {
        if name == EVENTS_ROW {
            continue;
        }
        let mut sorted: Vec<(f64, f64)> = bars.iter().map(|b| (b.start_s, b.end_s)).collect();
        sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
        for pair in sorted.windows(2) {
            assert!(pair[1].0 >= pair[0].1 - 1e-9, "{name}: {pair:?} overlap");
        }
    }
    assert!(timeline.faults.is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn joint_columns_give_a_plot_per_limb_with_its_limits() {
    // A trace with the physics plant's joint columns, made by hand (a physics run is slow):
    // an arm joint and a leg joint.
    let dir = scratch("joints");
    std::fs::create_dir_all(&dir).unwrap();
    let mut header = chauffeur_harness::plot::REQUIRED_COLUMNS.join(",");
    header.push_str(",arm_left_4_joint_deg,leg_right_4_joint_deg");
    let mut text = header + "\n";
    for i in 0..50 {
        let t = f64::from(i) * 0.01;
        text.push_str(&format!(
            "{t:.6},0,0,0,0,0,0,{:.6},{:.6}\n",
            -30.0 * t,
            60.0 * t
        ));
    }
    std::fs::write(dir.join("signals.csv"), text).unwrap();
    std::fs::write(dir.join("actions.jsonl"), "").unwrap();
    std::fs::write(dir.join("commands.jsonl"), "").unwrap();
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/robot/reemc.urdf");
    let limits = JointLimits::from_urdf(&urdf).expect("the URDF's limits");
    assert!(limits.0.contains_key("arm_left_4_joint"));
    let files = plots(&read_trace(&dir).unwrap(), Some(&limits)).unwrap();
    let names: Vec<&str> = files.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "wheel.png",
            "squeeze.png",
            "joints_left_hand.png",
            "joints_right_foot.png",
            "pedals.png",
            "lever.png",
            "timeline.png"
        ]
    );
    // The limits are drawn in red: the plot with them has red pixels, the one without none.
    let red = |bytes: &[u8]| {
        decoded(bytes)
            .1
            .iter()
            .filter(|p| **p == [214, 39, 40])
            .count()
    };
    let without = plots(&read_trace(&dir).unwrap(), None).unwrap();
    assert!(red(&files[2].bytes) > 500, "the limits drawn");
    assert_eq!(red(&without[2].bytes), 0, "no limits without the URDF");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_broken_trace_is_refused_by_file_line_and_column_and_nothing_is_written() {
    let dir = scratch("broken");
    trace_of("start_off", &dir);
    let signals = std::fs::read_to_string(dir.join("signals.csv")).unwrap();
    let mut lines: Vec<String> = signals.lines().map(str::to_string).collect();
    // The third row's wheel angle (the 14th column) is not a number.
    let header: Vec<&str> = lines[0].split(',').collect();
    let wheel = header.iter().position(|c| *c == "wheel_angle_deg").unwrap();
    let mut cells: Vec<String> = lines[3].split(',').map(str::to_string).collect();
    let column = cells[..wheel].iter().map(|c| c.len() + 1).sum::<usize>() + 1;
    cells[wheel] = "north".into();
    lines[3] = cells.join(",");
    std::fs::write(dir.join("signals.csv"), lines.join("\n") + "\n").unwrap();
    let out = dir.join("plots");
    let error = plot_trace(&dir, &out, None).expect_err("a broken trace");
    assert_eq!(
        error.to_string(),
        format!(
            "{}:4:{column}: `north` in column `wheel_angle_deg` is not a finite number",
            dir.join("signals.csv").display()
        )
    );
    assert!(!out.exists(), "nothing written");

    // A missing file names itself; a folder that is no trace says so.
    std::fs::remove_file(dir.join("actions.jsonl")).unwrap();
    std::fs::write(dir.join("signals.csv"), signals).unwrap();
    let error = plot_trace(&dir, &out, None).expect_err("no actions");
    assert!(
        error.to_string().starts_with(&format!(
            "{}: cannot read it",
            dir.join("actions.jsonl").display()
        )),
        "{error}"
    );
    let error = plot_trace(&dir.join("nowhere"), &out, None).expect_err("no folder");
    assert!(error.to_string().contains("not a trace folder"), "{error}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_driven_cars_trace_gets_its_speed_and_its_path_drawn() {
    let dir = scratch("driven");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let text = format!(
        "cockpit = \"{0}/cockpit/compact_car_assisted.toml\"\nsystem = \"{0}/systems/cockpit.toml\"\nplant = \"kinematic\"\nstop_after_s = 60.0\n[[command]]\nname = \"StartOff\"\nat_s = 0.0\n[road]\n",
        root.display()
    );
    let scenario = chauffeur_harness::scenario::parse_scenario(Path::new("driven.toml"), &text)
        .unwrap_or_else(|e| panic!("{}", e[0].1.header(&e[0].0)));
    let mut trace = Trace::create(&dir).expect("the trace folder");
    let options = RunOptions {
        wall_time: false,
        ..RunOptions::default()
    };
    run_with(
        &scenario,
        &options,
        &mut Vec::new(),
        &mut PlainLines(|_: &str| {}),
        Some(&mut trace),
    )
    .unwrap_or_else(|_| panic!("the run starts"));
    // The road's lanes are in the trace, and the path is drawn between their lines: the road's
    // edges black, the line between the lanes grey.
    let data = read_trace(&dir).unwrap();
    let road = data.road.expect("road.json");
    assert_eq!((road.lanes, road.lane_width_m), (2, 3.5));
    assert_eq!(road.lines_m(), [-1.75, 1.75, 5.25]);
    let files = plots(&data, None).unwrap();
    for name in ["car_speed.png", "car_path.png"] {
        let file = files
            .iter()
            .find(|f| f.name == name)
            .unwrap_or_else(|| panic!("no {name}"));
        let (size, ink) = inked(&file.bytes);
        assert!(ink > 2_000, "{name}: {ink} pixels inked of {size:?}");
    }
    let path = files.iter().find(|f| f.name == "car_path.png").unwrap();
    let (_, pixels) = decoded(&path.bytes);
    let black = pixels.iter().filter(|p| **p == [0, 0, 0]).count();
    let grey = pixels.iter().filter(|p| **p == [120, 120, 120]).count();
    assert!(
        black > 2 * 2 * 800 && grey > 2 * 800,
        "{black} black, {grey} grey"
    );
    // A bad road record is refused naming the file and the figure; a missing one is no road.
    for (text, said) in [
        (
            "{\"lanes\":9,\"lane_width_m\":3.5}",
            "`lanes` is 9, expected 1 to 4",
        ),
        (
            "{\"lanes\":2,\"lane_width_m\":1e300}",
            "`lane_width_m` is 1e300, expected 2.5 to 4.5 m",
        ),
        ("{\"lanes\":2}", "missing field `lane_width_m`"),
        ("\"road\"", "not a road record"),
    ] {
        std::fs::write(dir.join("road.json"), text).unwrap();
        let error = read_trace(&dir).expect_err(text).to_string();
        assert!(
            error.contains("road.json") && error.contains(said),
            "{text}: {error}"
        );
    }
    std::fs::remove_file(dir.join("road.json")).unwrap();
    assert!(read_trace(&dir).unwrap().road.is_none());
    // A new trace in the folder does not keep an earlier run's road.
    std::fs::write(dir.join("road.json"), "{\"lanes\":2,\"lane_width_m\":3.5}").unwrap();
    drop(Trace::create(&dir).expect("the trace folder again"));
    assert!(!dir.join("road.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
