//! The execution layer on the kinematic plant: each action kind ends where the discrete model
//! says, with terminal sequences built from the bindings (not from the shipped grammars, which
//! change); faults are typed and name what failed.

use chauffeur_grammar::system::{System, SystemTerminal};
use chauffeur_interpreter::exec::{
    execute, ExecConfig, Executor, FaultKind, Mismatch, Plan, PlannedTask, Timing,
};
use chauffeur_interpreter::plant::{
    CockpitGeometry, ControlReading, Grasp, KinematicConfig, KinematicPlant, Layered, LimbLimits,
    Plant, PlantEvent, PlantLayer,
};
use chauffeur_interpreter::{
    load_system, BindingSet, CockpitModel, Control, Gear, Limb, StalkPosition,
};
use std::path::Path;

fn load() -> (System, BindingSet) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let loaded = load_system(&root.join("scenarios/systems/cockpit.toml"))
        .unwrap_or_else(|errors| panic!("{errors:?}"));
    let bindings = loaded.bindings.expect("the cockpit names its bindings");
    (loaded.system, bindings)
}

fn terminals(bindings: &BindingSet, names: &[&str]) -> Vec<SystemTerminal> {
    names
        .iter()
        .map(|n| {
            bindings
                .find(n)
                .unwrap_or_else(|| panic!("no terminal {n}"))
        })
        .collect()
}

/// One task of the given terminals, planned from the parked model; the model must accept it
/// (`command` names the task whose intent it carries out, e.g. where it leaves the wheel).
fn plan(bindings: &BindingSet, command: Option<&str>, names: &[&str]) -> Plan {
    let task = PlannedTask::new(command, &terminals(bindings, names));
    let plan = Plan::new(bindings, CockpitModel::default(), &[task]);
    assert!(plan.violations().is_empty(), "{:?}", plan.violations());
    plan
}

/// The arc a bound turn terminal turns the wheel by, degrees.
fn arc_deg(bindings: &BindingSet, name: &str) -> f64 {
    match bindings.get(terminals(bindings, &[name])[0]).action() {
        Some(chauffeur_interpreter::Action::Turn { arc_deg }) => *arc_deg,
        other => panic!("{name} is not a turn: {other:?}"),
    }
}

/// What a bound terminal is for: its binding's action.
fn action(bindings: &BindingSet, name: &str) -> chauffeur_interpreter::Action {
    bindings
        .get(terminals(bindings, &[name])[0])
        .action()
        .cloned()
        .unwrap_or_else(|| panic!("{name} is an event"))
}

fn run(
    plan: &Plan,
    bindings: &BindingSet,
    plant: &mut dyn Plant,
    timing: Timing,
) -> chauffeur_interpreter::ExecReport {
    let config = ExecConfig {
        timing,
        ..ExecConfig::default()
    };
    execute(plan, bindings, plant, &config).expect("a valid configuration")
}

/// One step left with both hands (the task `TurnLeft` means 15° left).
const TWO_HAND_TURN: [&str; 6] = [
    "wheel.PL1",
    "wheel.PR1",
    "wheel.LWL",
    "wheel.RWL",
    "wheel.LR",
    "wheel.RR",
];

#[test]
fn a_two_hand_turn_keeps_the_hands_coupled_and_ends_where_the_model_says() {
    let (_, bindings) = load();
    let plan = plan(&bindings, Some("TurnLeft"), &TWO_HAND_TURN);
    for timing in [Timing::Ticks, Timing::Async] {
        let mut plant = KinematicPlant::new(KinematicConfig::default());
        let report = run(&plan, &bindings, &mut plant, timing);
        assert!(report.faults.is_empty(), "{timing:?}: {:?}", report.faults);
        assert_eq!(report.executed.len(), plan.units().len());
        let wheel_deg = plant.controls().wheel_angle_rad.to_degrees();
        let arc = arc_deg(&bindings, "wheel.LWL"); // one LWL+RWL step of the bound arc
        assert!((wheel_deg - arc).abs() <= 0.5, "{timing:?}: {wheel_deg}");
        assert_eq!(report.turns.n_group_turns, 1);
        assert!(
            report.turns.max_arc_progress_difference_deg <= 2.0,
            "{:?}",
            report.turns
        );
        assert!(
            report.turns.max_tracking_error_deg <= 1.0,
            "{:?}",
            report.turns
        );
        assert_eq!(plant.grasp(Limb::LeftHand), Grasp::Free);
        // After every tick in ticks timing, after every action in async.
        let n_compared = report.executed.iter().filter(|u| u.compared).count();
        let expected = match timing {
            Timing::Ticks => plan.ticks().len(),
            Timing::Async => plan.units().len(),
        };
        assert_eq!(
            (n_compared, report.n_comparisons),
            (expected, expected),
            "{timing:?}"
        );
    }
}

#[test]
fn a_group_turn_takes_its_slowest_hand_s_time_and_the_hands_stay_together() {
    let (_, bindings) = load();
    let plan = plan(&bindings, Some("TurnLeft"), &TWO_HAND_TURN);
    let mut config = KinematicConfig::default();
    // The right hand at a fifth of the left's speed: a 15° arc of the 0.185 m rim is 48 mm,
    // 0.91 s at 0.1 m/s (min-jerk peak 1.875 d/T), longer than the nominal 0.5 s.
    config.limits[Limb::RightHand.index()] = LimbLimits {
        max_speed_mps: 0.1,
        max_accel_mps2: 3.0,
    };
    let mut plant = KinematicPlant::new(config);
    let report = run(&plan, &bindings, &mut plant, Timing::Async);
    assert!(report.faults.is_empty(), "{:?}", report.faults);
    let arc_m = arc_deg(&bindings, "wheel.LWL").abs().to_radians()
        * CockpitGeometry::default().rim_radius_m;
    let slowest = 1.875 * arc_m / 0.1;
    let turn = report
        .executed
        .iter()
        .find(|u| u.action == "wheel.LWL+wheel.RWL")
        .expect("a group turn ran");
    assert!(turn.planned_s >= slowest - 1e-9, "{turn:?} vs {slowest}");
    eprintln!("{turn:?}: {:?}", report.turns);
    assert!(
        report.turns.max_arc_progress_difference_deg <= 2.0,
        "{:?}",
        report.turns
    );
}

#[test]
fn a_press_reaches_the_bound_travel_and_holds_it() {
    let (_, bindings) = load();
    let plan = plan(
        &bindings,
        None,
        &["brake.RFB", "brake.BP", "brake.BP", "brake.BH"],
    );
    let mut plant = KinematicPlant::new(KinematicConfig::default());
    let report = run(&plan, &bindings, &mut plant, Timing::Ticks);
    assert!(report.faults.is_empty(), "{:?}", report.faults);
    let travel = plant.controls().travel(Control::Brake);
    let chauffeur_interpreter::Action::Press(chauffeur_interpreter::PedalMove::By(step)) =
        action(&bindings, "brake.BP")
    else {
        panic!("brake.BP is not a press by a step")
    };
    assert!(
        (travel - 2.0 * step).abs() <= 0.03,
        "{travel} against {step}"
    );
    let hold = report
        .executed
        .iter()
        .find(|u| u.action == "brake.BH")
        .expect("held");
    // The hold is time: exactly its binding's duration, to the control period.
    assert!(
        (hold.end_s
            - hold.start_s
            - bindings
                .get(terminals(&bindings, &["brake.BH"])[0])
                .duration_s)
            .abs()
            <= 0.01 + 1e-9,
        "{hold:?}"
    );
}

#[test]
fn the_lever_goes_across_in_the_neutral_plane_and_engages_first() {
    let (_, bindings) = load();
    let plan = plan(
        &bindings,
        None,
        &[
            "clutch.LFC",
            "clutch.CDN",
            "lever.PLV",
            "lever.X12",
            "lever.NF",
        ],
    );
    for timing in [Timing::Ticks, Timing::Async] {
        let mut plant = KinematicPlant::new(KinematicConfig::default());
        let report = run(&plan, &bindings, &mut plant, timing);
        assert!(report.faults.is_empty(), "{timing:?}: {:?}", report.faults);
        assert_eq!(plant.controls().lever.gear, Gear::First);
        // The lever goes into gear only once the clutch is down, in async timing too (the
        // clutch and the lever are coupled: another limb, another control, one rule).
        let span = |name: &str| {
            let unit = report
                .executed
                .iter()
                .find(|u| u.action == name)
                .unwrap_or_else(|| panic!("{name} ran"));
            (unit.start_s, unit.end_s)
        };
        assert!(
            span("lever.NF").0 >= span("clutch.CDN").1,
            "{timing:?}: lever.NF {:?} overlaps clutch.CDN {:?}",
            span("lever.NF"),
            span("clutch.CDN")
        );
    }
}

#[test]
fn the_stalk_and_the_handbrake_end_in_their_bound_states() {
    let (_, bindings) = load();
    let plan = plan(
        &bindings,
        // A task of no intent (the end of input's must end parked; this one ends off).
        Some("SignalAndRelease"),
        &[
            "brake.RFB",
            "brake.BP",
            "stalk.PST",
            "stalk.SL",
            "handbrake.PHB",
            "handbrake.HBB",
            "handbrake.HBD",
        ],
    );
    let mut plant = KinematicPlant::new(KinematicConfig::default());
    let report = run(&plan, &bindings, &mut plant, Timing::Async);
    assert!(report.faults.is_empty(), "{:?}", report.faults);
    let reading = plant.controls();
    assert_eq!(reading.stalk, Some(StalkPosition::Left));
    assert!(!reading.handbrake.on);
    assert!(
        reading.handbrake.angle_rad.abs() <= 0.02,
        "{:?}",
        reading.handbrake
    );
}

#[test]
fn lowering_the_handbrake_without_the_button_is_a_timeout_the_ratchet_causes() {
    let (_, bindings) = load();
    let task = PlannedTask::new(
        None,
        &terminals(&bindings, &["handbrake.PHB", "handbrake.HBD"]),
    );
    let plan = Plan::new(&bindings, CockpitModel::default(), &[task]);
    // The model refuses it too.
    assert_eq!(plan.violations().len(), 1, "{:?}", plan.violations());
    let mut plant = KinematicPlant::new(KinematicConfig::default());
    let report = run(&plan, &bindings, &mut plant, Timing::Ticks);
    let [fault] = report.faults.as_slice() else {
        panic!("{:?}", report.faults)
    };
    assert_eq!(fault.terminals(), "handbrake.HBD");
    // Named by id too: the task's second action (after the grab).
    let site = fault.site.as_ref().expect("the fault is in an action");
    assert_eq!((site.action.index(), site.task.index()), (1, 0));
    assert_eq!(plan.task_of(site.action.index()), site.task.index());
    assert_eq!(
        fault.kind,
        FaultKind::MotionTimeout {
            limb: Limb::RightHand,
            mismatch: Mismatch::Handbrake {
                expected_on: false,
                measured_on: true
            }
        }
    );
    assert_eq!(
        fault.to_string(),
        format!(
            "at {:.3} s, handbrake.HBD: right_hand's motion did not finish in time: the handbrake is on, expected off",
            fault.time_s
        )
    );
}

#[test]
fn a_grab_that_never_takes_hold_is_a_fault_naming_the_limb_and_the_point() {
    let (_, bindings) = load();
    let plan = plan(&bindings, None, &["wheel.PL1"]);
    let config = KinematicConfig {
        capture_tolerance_m: -1.0, // the hand never closes on anything
        ..KinematicConfig::default()
    };
    let mut plant = KinematicPlant::new(config);
    let report = run(&plan, &bindings, &mut plant, Timing::Async);
    let [fault] = report.faults.as_slice() else {
        panic!("{:?}", report.faults)
    };
    assert!(
        matches!(&fault.kind, FaultKind::CaptureTimeout { limb: Limb::LeftHand, point, distance_m } if point == "L1" && *distance_m < 1e-9),
        "{fault:?}"
    );
    assert_eq!(
        fault.to_string(),
        format!(
            "at {:.3} s, wheel.PL1: left_hand did not take hold of L1 in time (0.000 m from it)",
            fault.time_s
        )
    );
}

/// A kinematic plant whose wheel sensor reads 3° off.
struct MisreadWheel;

impl PlantLayer for MisreadWheel {
    fn controls(&self, plant: &dyn Plant) -> ControlReading {
        let mut reading = plant.controls();
        reading.wheel_angle_rad += 3f64.to_radians();
        reading
    }
}

#[test]
fn a_plant_that_disagrees_with_the_model_is_a_fault_with_expected_and_measured() {
    let (_, bindings) = load();
    let plan = plan(&bindings, Some("TurnLeft"), &TWO_HAND_TURN);
    let mut plant = Layered::new(
        KinematicPlant::new(KinematicConfig::default()),
        MisreadWheel,
    );
    let report = run(&plan, &bindings, &mut plant, Timing::Ticks);
    let [fault] = report.faults.as_slice() else {
        panic!("{:?}", report.faults)
    };
    // The first tick (both grabs) ends with the wheel read at 3° where the model has 0°.
    assert_eq!(fault.terminals(), "wheel.PR1");
    assert!(
        matches!(fault.kind, FaultKind::Disagreement(Mismatch::WheelAngle { expected_deg, measured_deg })
            if expected_deg == 0.0 && (measured_deg - 3.0).abs() < 1e-9),
        "{fault:?}"
    );
    assert_eq!(
        fault.to_string(),
        format!(
            "at {:.3} s, wheel.PR1: the plant disagrees with the model: the wheel is at 3.00°, expected 0.00°",
            fault.time_s
        )
    );
}

#[test]
fn async_overlaps_different_limbs_and_takes_less_time_than_ticks() {
    let (_, bindings) = load();
    // The feet and the hands have nothing to do with each other here.
    let plan = plan(
        &bindings,
        Some("TurnLeft"),
        &[
            "brake.RFB",
            "wheel.PL1",
            "brake.BP",
            "wheel.PR1",
            "brake.BP",
            "clutch.LFC",
            "clutch.CDN",
            "wheel.LWL",
            "wheel.RWL",
        ],
    );
    let mut durations = Vec::new();
    for timing in [Timing::Ticks, Timing::Async] {
        let mut plant = KinematicPlant::new(KinematicConfig::default());
        let report = run(&plan, &bindings, &mut plant, timing);
        assert!(report.faults.is_empty(), "{timing:?}: {:?}", report.faults);
        durations.push(report.duration_s());
    }
    assert!(durations[1] < durations[0], "{durations:?}");
}

fn span(report: &chauffeur_interpreter::ExecReport, action: &str) -> (f64, f64) {
    let unit = report
        .executed
        .iter()
        .find(|u| u.action == action)
        .unwrap_or_else(|| panic!("{action} did not run: {:?}", report.executed));
    (unit.start_s, unit.end_s)
}

#[test]
fn async_lets_a_limb_go_ahead_of_another_s_earlier_tick_but_not_past_an_event() {
    let (_, bindings) = load();
    // Ticks: [RFB], [BP, PL1]. The hand has nothing to wait for in async timing.
    let free = plan(&bindings, None, &["brake.RFB", "brake.BP", "wheel.PL1"]);
    let mut plant = KinematicPlant::new(KinematicConfig::default());
    let report = run(&free, &bindings, &mut plant, Timing::Async);
    assert!(report.faults.is_empty(), "{:?}", report.faults);
    assert_eq!(span(&report, "wheel.PL1").0, 0.0);
    let mut plant = KinematicPlant::new(KinematicConfig::default());
    let report = run(&free, &bindings, &mut plant, Timing::Ticks);
    assert!(span(&report, "wheel.PL1").0 >= span(&report, "brake.RFB").1);
    // An event between them is a barrier in both timings.
    let barred = plan(&bindings, None, &["brake.RFB", "wheel.BRK", "wheel.PL1"]);
    for timing in [Timing::Ticks, Timing::Async] {
        let mut plant = KinematicPlant::new(KinematicConfig::default());
        let report = run(&barred, &bindings, &mut plant, timing);
        assert!(report.faults.is_empty(), "{:?}", report.faults);
        let (rfb, brk, pl1) = (
            span(&report, "brake.RFB"),
            span(&report, "wheel.BRK"),
            span(&report, "wheel.PL1"),
        );
        assert!(
            rfb.1 > 0.0 && brk.0 >= rfb.1 && pl1.0 >= brk.1,
            "{timing:?}: {rfb:?} {brk:?} {pl1:?}"
        );
    }
}

#[test]
fn terminals_a_shared_command_dispatches_are_barriers() {
    use chauffeur_grammar::generator::{Config, FirstPolicy};
    use chauffeur_grammar::system::SystemGenerator;
    use chauffeur_interpreter::exec::Origin;
    let (system, bindings) = load();
    let is_shared = |name: &String| system.targets(name).is_some_and(|t| t.len() > 1);
    let mut generator =
        SystemGenerator::new(&system, Config::default(), FirstPolicy).expect("generator");
    let before = generator.snapshot();
    let mut n_checked = 0;
    for command in generator.planner_commands() {
        generator.restore(&before);
        let reaction = generator.react(&command).expect("reacts");
        let task = PlannedTask::from_reaction(&system, Some(&command), &reaction);
        let emitted: Vec<SystemTerminal> = task.emitted.iter().map(|e| e.terminal).collect();
        assert_eq!(emitted, reaction.emitted(), "{command}");
        if !reaction.dispatched().iter().any(is_shared) {
            continue;
        }
        n_checked += 1;
        assert!(
            task.emitted.iter().any(|e| e.origin == Origin::Shared),
            "{command}"
        );
        let plan = Plan::new(
            &bindings,
            CockpitModel::default(),
            std::slice::from_ref(&task),
        );
        // By position: a terminal can be emitted twice in a task (a grab for a component
        // command, the same grab again for a shared one), with a different origin each time.
        let mut position = 0;
        for (index, planned) in plan.ticks().iter().enumerate() {
            for &terminal in &planned.tick.terminals {
                if task.emitted[position].origin == Origin::Shared {
                    let unit = plan
                        .units()
                        .iter()
                        .find(|u| u.tick == index && u.terminals.contains(&terminal))
                        .expect("every terminal is in a unit of its tick");
                    assert!(unit.barrier, "{command}: {unit:?}");
                }
                position += 1;
            }
        }
    }
    assert!(
        n_checked > 0,
        "no planner command from the start dispatches a shared command"
    );
}

#[test]
fn a_configuration_out_of_range_is_refused_naming_the_field_and_the_range() {
    let (_, bindings) = load();
    let plan = plan(&bindings, None, &["wheel.PL1"]);
    for (config, message) in [
        (
            ExecConfig {
                control_period_s: 0.0,
                ..ExecConfig::default()
            },
            "`control_period_s` is 0, expected a period within 0.0001..1 s",
        ),
        (
            ExecConfig {
                wheel_tolerance_deg: f64::NAN,
                ..ExecConfig::default()
            },
            "`wheel_tolerance_deg` is NaN, expected an angle within 0..360°",
        ),
        (
            ExecConfig {
                max_duration_s: -1.0,
                ..ExecConfig::default()
            },
            "`max_duration_s` is -1, expected a duration within 0..86400 s",
        ),
    ] {
        let mut plant = KinematicPlant::new(KinematicConfig::default());
        let error = execute(&plan, &bindings, &mut plant, &config).expect_err("refused");
        assert_eq!(error.to_string(), message);
        assert_eq!(plant.time_s(), 0.0, "nothing ran");
    }
}

#[test]
fn a_run_longer_than_its_limit_stops_with_a_fault() {
    let (_, bindings) = load();
    let plan = plan(&bindings, Some("TurnLeft"), &TWO_HAND_TURN);
    let config = ExecConfig {
        max_duration_s: 0.5,
        ..ExecConfig::default()
    };
    let mut plant = KinematicPlant::new(KinematicConfig::default());
    let report = execute(&plan, &bindings, &mut plant, &config).expect("valid");
    let [fault] = report.faults.as_slice() else {
        panic!("{:?}", report.faults)
    };
    assert_eq!(fault.kind, FaultKind::TooLong { limit_s: 0.5 });
    assert!(fault.time_s > 0.5 && fault.time_s <= 0.52, "{fault:?}");
    assert_eq!(
        fault.to_string(),
        format!(
            "at {:.3} s, wheel.PL1: the run has taken more than its limit of 0.5 s",
            fault.time_s
        )
    );
}

/// A kinematic plant whose clock advances by `step_s` a step, whatever the period asked (0:
/// stuck).
struct OddClock {
    step_s: f64,
    now_s: f64,
}

impl PlantLayer for OddClock {
    fn time_s(&self, _plant: &dyn Plant) -> f64 {
        self.now_s
    }
    fn advance(&mut self, plant: &mut dyn Plant, dt_s: f64) -> Vec<PlantEvent> {
        self.now_s += self.step_s;
        plant.advance(dt_s)
    }
}

#[test]
fn a_plant_whose_time_stands_still_creeps_or_jumps_is_a_fault_not_a_hang() {
    let (_, bindings) = load();
    let plan = plan(&bindings, None, &["wheel.PL1"]);
    for (step_s, after) in [(0.0, "0"), (1e-9, "0.000000001"), (1.0, "1")] {
        let mut plant = Layered::new(
            KinematicPlant::new(KinematicConfig::default()),
            OddClock { step_s, now_s: 0.0 },
        );
        let report = run(&plan, &bindings, &mut plant, Timing::Async);
        let [fault] = report.faults.as_slice() else {
            panic!("{:?}", report.faults)
        };
        assert_eq!(
            fault.to_string(),
            format!("at 0.000 s, -: the plant went unstable: its time went from 0 s to {after} s in a step of 0.01 s")
        );
    }
}

#[test]
fn a_hand_left_out_of_a_turn_holds_the_wheel_back_and_the_turn_times_out() {
    let (_, bindings) = load();
    let task = PlannedTask::new(
        Some("TurnLeft"),
        &terminals(&bindings, &["wheel.PL1", "wheel.PR1", "wheel.LWL"]),
    );
    let plan = Plan::new(&bindings, CockpitModel::default(), &[task]);
    // The model calls it unsynchronized; the plant cannot do it either.
    assert!(plan
        .violations()
        .iter()
        .any(|v| v.kind == chauffeur_interpreter::ViolationKind::Unsynchronized));
    let mut plant = KinematicPlant::new(KinematicConfig::default());
    let report = run(&plan, &bindings, &mut plant, Timing::Async);
    let [fault] = report.faults.as_slice() else {
        panic!("{:?}", report.faults)
    };
    assert_eq!(fault.terminals(), "wheel.LWL");
    // The right hand, told to stay, holds the rim where it is: the wheel goes no further than
    // the left hand's one step a period beyond the mean of the two.
    assert!(
        matches!(fault.kind, FaultKind::MotionTimeout { limb: Limb::LeftHand, mismatch: Mismatch::WheelAngle { expected_deg, measured_deg } }
            if (expected_deg - arc_deg(&bindings, "wheel.LWL")).abs() < 1e-9 && measured_deg < 5.0),
        "{fault:?}"
    );
}

/// A kinematic plant whose right hand loses its grip on the wheel, up to `n_slips` times,
/// each time the wheel has turned 2° since that hand last took hold.
struct WeakGrip {
    n_slips: usize,
    held_at_rad: Option<f64>,
}

impl PlantLayer for WeakGrip {
    fn advance(&mut self, plant: &mut dyn Plant, dt_s: f64) -> Vec<PlantEvent> {
        let mut events = plant.advance(dt_s);
        let wheel = plant.controls().wheel_angle_rad;
        let holds = plant.grasp(Limb::RightHand).control() == Some(Control::Wheel);
        match (holds, self.held_at_rad) {
            (true, None) => self.held_at_rad = Some(wheel),
            (true, Some(at)) if self.n_slips > 0 && (wheel - at).abs() >= 2f64.to_radians() => {
                plant.release(Limb::RightHand);
                self.n_slips -= 1;
                self.held_at_rad = None;
                events.push(PlantEvent::Slip {
                    limb: Limb::RightHand,
                    control: Control::Wheel,
                    distance_m: 0.0,
                });
            }
            (false, _) => self.held_at_rad = None,
            _ => {}
        }
        events
    }
}

#[test]
fn a_slip_in_a_turn_is_regrabbed_at_the_nearest_point_and_the_turn_completes() {
    let (_, bindings) = load();
    let plan = plan(&bindings, Some("TurnLeft"), &TWO_HAND_TURN);
    for timing in [Timing::Ticks, Timing::Async] {
        let mut plant = Layered::new(
            KinematicPlant::new(KinematicConfig::default()),
            WeakGrip {
                n_slips: 1,
                held_at_rad: None,
            },
        );
        let report = run(&plan, &bindings, &mut plant, timing);
        assert!(report.faults.is_empty(), "{timing:?}: {:?}", report.faults);
        assert_eq!(report.n_regrabs, 1);
        let turn = report
            .executed
            .iter()
            .find(|u| u.action == "wheel.LWL+wheel.RWL")
            .expect("the turn ran");
        assert_eq!(turn.n_regrabs, 1);
        let wheel_deg = plant.controls().wheel_angle_rad.to_degrees();
        let arc = arc_deg(&bindings, "wheel.LWL");
        assert!((wheel_deg - arc).abs() <= 0.5, "{wheel_deg} against {arc}");
        assert!(
            report.turns.max_arc_progress_difference_deg <= 2.0,
            "{:?}",
            report.turns
        );
    }
}

#[test]
fn a_turn_that_keeps_slipping_is_a_fault_after_its_regrabs() {
    let (_, bindings) = load();
    let plan = plan(&bindings, Some("TurnLeft"), &TWO_HAND_TURN);
    let mut plant = Layered::new(
        KinematicPlant::new(KinematicConfig::default()),
        WeakGrip {
            n_slips: 10,
            held_at_rad: None,
        },
    );
    let report = run(&plan, &bindings, &mut plant, Timing::Async);
    let [fault] = report.faults.as_slice() else {
        panic!("{:?}", report.faults)
    };
    assert_eq!(
        report.n_regrabs,
        chauffeur_interpreter::exec::turn::MAX_REGRABS
    );
    assert_eq!(fault.terminals(), "wheel.LWL+wheel.RWL");
    assert_eq!(
        fault.kind,
        FaultKind::Slip {
            limb: Limb::RightHand,
            control: Control::Wheel,
            distance_m: 0.0
        }
    );
}

#[test]
fn tasks_pushed_as_they_arrive_run_as_the_same_plan_would() {
    use chauffeur_interpreter::exec::{Executor, Progress};
    let (_, bindings) = load();
    let turn = PlannedTask::new(Some("TurnLeft"), &terminals(&bindings, &TWO_HAND_TURN));
    let brake = PlannedTask::new(None, &terminals(&bindings, &["brake.RFB", "brake.BP"]));
    let config = ExecConfig {
        timing: Timing::Ticks,
        ..ExecConfig::default()
    };
    // In ticks: the turn to its end, then the brake, is the two-task plan.
    let both = Plan::new(
        &bindings,
        CockpitModel::default(),
        &[turn.clone(), brake.clone()],
    );
    let mut plant = KinematicPlant::new(KinematicConfig::default());
    let batch = execute(&both, &bindings, &mut plant, &config).expect("valid");
    let mut plant = KinematicPlant::new(KinematicConfig::default());
    let first = Plan::new(
        &bindings,
        CockpitModel::default(),
        std::slice::from_ref(&turn),
    );
    let mut executor = Executor::new(&bindings, first, config, &plant).expect("valid");
    while executor.step(&mut plant) == Progress::Busy {}
    assert!(executor.task_finished(0));
    executor.push(&brake);
    assert!(!executor.task_finished(1));
    while executor.step(&mut plant) == Progress::Busy {}
    assert!(executor.task_finished(1));
    assert_eq!(executor.report(), &batch);

    // In async, a task that arrives while another runs starts at once on its free limb.
    let config = ExecConfig::default();
    let mut plant = KinematicPlant::new(KinematicConfig::default());
    let first = Plan::new(
        &bindings,
        CockpitModel::default(),
        std::slice::from_ref(&turn),
    );
    let mut executor = Executor::new(&bindings, first, config, &plant).expect("valid");
    while plant.time_s() < 0.5 {
        assert_eq!(executor.step(&mut plant), Progress::Busy);
    }
    let arrival_s = plant.time_s();
    executor.push(&brake);
    while executor.step(&mut plant) == Progress::Busy {}
    let report = executor.into_report();
    assert!(report.faults.is_empty(), "{:?}", report.faults);
    let rfb = report
        .executed
        .iter()
        .find(|u| u.action == "brake.RFB")
        .expect("ran");
    assert_eq!((rfb.task, rfb.start_s), (1, arrival_s));
    let release = report
        .executed
        .iter()
        .find(|u| u.action == "wheel.RR")
        .expect("ran");
    assert!(rfb.start_s < release.end_s, "{rfb:?} {release:?}");
}

/// A kinematic plant whose right foot loses the brake's pad once, at a travel of 0.2.
struct SlipperyPad {
    slipped: bool,
}

impl PlantLayer for SlipperyPad {
    fn advance(&mut self, plant: &mut dyn Plant, dt_s: f64) -> Vec<PlantEvent> {
        let mut events = plant.advance(dt_s);
        if !self.slipped && plant.controls().travel(Control::Brake) >= 0.2 {
            self.slipped = true;
            plant.release(Limb::RightFoot);
            events.push(PlantEvent::Slip {
                limb: Limb::RightFoot,
                control: Control::Brake,
                distance_m: 0.0,
            });
        }
        events
    }
}

#[test]
fn a_foot_that_loses_its_pad_mid_press_comes_back_and_presses_on() {
    let (_, bindings) = load();
    let plan = plan(&bindings, None, &["brake.RFB", "brake.BP", "brake.BP"]);
    let mut plant = Layered::new(
        KinematicPlant::new(KinematicConfig::default()),
        SlipperyPad { slipped: false },
    );
    let report = run(&plan, &bindings, &mut plant, Timing::Async);
    assert!(report.faults.is_empty(), "{:?}", report.faults);
    assert!(plant.layer.slipped);
    assert_eq!(report.n_regrabs, 1);
    let press = report
        .executed
        .iter()
        .find(|u| u.n_regrabs == 1)
        .expect("a press regained its pad");
    assert!(press.action == "brake.BP", "{press:?}");
    let chauffeur_interpreter::Action::Press(chauffeur_interpreter::PedalMove::By(step)) =
        action(&bindings, "brake.BP")
    else {
        panic!("brake.BP is not a press by a step")
    };
    let travel = plant.controls().travel(Control::Brake);
    assert!((travel - 2.0 * step).abs() <= 0.03, "{travel}");
}

#[test]
fn a_limb_limit_of_zero_or_nan_is_refused_before_anything_runs() {
    let (_, bindings) = load();
    for bad in [0.0, f64::NAN, -1.0, f64::INFINITY] {
        let mut config = KinematicConfig::default();
        config.limits[Limb::LeftHand.index()].max_speed_mps = bad;
        let plant = KinematicPlant::new(config);
        let plan = plan(&bindings, None, &["wheel.PL1"]);
        let error = Executor::new(&bindings, plan, ExecConfig::default(), &plant)
            .err()
            .expect("refused");
        assert_eq!(
            error.to_string(),
            format!("`max_speed_mps` is {bad}, expected a finite limit above 0 for every limb")
        );
    }
}

/// A kinematic plant whose hand on the gear lever feels `force_n` until `until_s` (a lever that
/// will not give way), with a push limit of 100 N.
struct StiffLever {
    force_n: f64,
    until_s: f64,
}

impl PlantLayer for StiffLever {
    fn push_force_limit_n(&self, _plant: &dyn Plant) -> f64 {
        100.0
    }
    fn contact_force_n(&self, plant: &dyn Plant, limb: Limb) -> f64 {
        let on_lever = plant.grasp(limb).control() == Some(Control::GearLever);
        if on_lever && plant.time_s() < self.until_s {
            self.force_n
        } else {
            plant.contact_force_n(limb)
        }
    }
}

#[test]
fn a_lever_pushed_past_the_force_limit_waits_and_times_out_if_it_never_gives_way() {
    let (_, bindings) = load();
    let plan = plan(
        &bindings,
        None,
        &[
            "clutch.LFC",
            "clutch.CDN",
            "lever.PLV",
            "lever.X12",
            "lever.NF",
        ],
    );
    let lever_span = |report: &chauffeur_interpreter::ExecReport, name: &str| {
        report
            .executed
            .iter()
            .find(|u| u.action == name)
            .map(|u| (u.start_s, u.end_s))
    };
    // Free: the lever goes across and into first.
    let mut free = Layered::new(
        KinematicPlant::new(KinematicConfig::default()),
        StiffLever {
            force_n: 0.0,
            until_s: 0.0,
        },
    );
    let report = run(&plan, &bindings, &mut free, Timing::Async);
    assert!(report.faults.is_empty(), "{:?}", report.faults);
    let (start, end) = lever_span(&report, "lever.X12").unwrap_or_else(|| panic!("X12 ran"));
    // Held back at 150 N for the first 0.3 s of the move across: it waits, then goes on, and
    // ends later.
    let mut held = Layered::new(
        KinematicPlant::new(KinematicConfig::default()),
        StiffLever {
            force_n: 150.0,
            until_s: start + 0.3,
        },
    );
    let report = run(&plan, &bindings, &mut held, Timing::Async);
    assert!(report.faults.is_empty(), "{:?}", report.faults);
    assert_eq!(held.inner.controls().lever.gear, Gear::First);
    let (held_start, held_end) =
        lever_span(&report, "lever.X12").unwrap_or_else(|| panic!("X12 ran"));
    assert!(
        (held_start - start).abs() < 1e-9,
        "{held_start} against {start}"
    );
    // Done once the lever sits in the detent with its own time past the plan: the detent's
    // window (a tenth of the shift angle) is reached a little before the waiting reference's
    // end, so the delay is most of the 0.3 s, never more.
    let delay = (held_end - held_start) - (end - start);
    assert!(
        (0.2..=0.31).contains(&delay),
        "waited {delay} s, expected 0.2 to 0.31 s"
    );
    // At 150 N for good, the lever never leaves neutral's gate and the move times out.
    let mut stuck = Layered::new(
        KinematicPlant::new(KinematicConfig::default()),
        StiffLever {
            force_n: 150.0,
            until_s: f64::INFINITY,
        },
    );
    let report = run(&plan, &bindings, &mut stuck, Timing::Async);
    let [fault] = report.faults.as_slice() else {
        panic!("{:?}", report.faults)
    };
    assert!(
        matches!(
            fault.kind,
            FaultKind::MotionTimeout {
                limb: Limb::RightHand,
                mismatch: Mismatch::Gear { .. }
            }
        ),
        "{fault:?}"
    );
    assert_eq!(fault.terminals(), "lever.PLV".replace("PLV", "X12"));
    // Pushed against nothing, the lever was not moved (no command past where it was sent).
    let lever = stuck.inner.controls().lever;
    assert_eq!(lever.gear, Gear::Neutral);
}

/// A kinematic plant whose engine stalls once the clutch, pressed down, comes back up past
/// half its travel (a clutch let up on a car that is held).
struct StallingEngine {
    down: bool,
    stalled: bool,
}

impl PlantLayer for StallingEngine {
    fn advance(&mut self, plant: &mut dyn Plant, dt_s: f64) -> Vec<PlantEvent> {
        let mut events = plant.advance(dt_s);
        let travel = plant.controls().travel(Control::Clutch);
        self.down |= travel > 0.9;
        if self.down && !self.stalled && travel < 0.5 {
            self.stalled = true;
            events.push(PlantEvent::EngineStall { car_speed_mps: 0.0 });
        }
        events
    }
}

#[test]
fn an_engine_stall_is_a_fault_in_the_action_that_let_the_clutch_up() {
    let (_, bindings) = load();
    let plan = plan(&bindings, None, &["clutch.LFC", "clutch.CDN", "clutch.CUP"]);
    let mut plant = Layered::new(
        KinematicPlant::new(KinematicConfig::default()),
        StallingEngine {
            down: false,
            stalled: false,
        },
    );
    let report = run(&plan, &bindings, &mut plant, Timing::Async);
    let fault = report.faults.first().expect("the stall is a fault");
    assert!(
        matches!(
            fault.kind,
            chauffeur_interpreter::exec::FaultKind::EngineStall { .. }
        ),
        "{fault}"
    );
    assert_eq!(fault.terminals(), "clutch.CUP");
    assert!(fault.to_string().contains("the engine stalled"), "{fault}");
}

/// A kinematic plant with a toy car whose clutch is let up in too high a gear: the gearbox
/// side turns at 400 rpm, below the engine's 500 rpm stall, so a clutch let up at the planned
/// pace drags the idling engine to a stall within a tenth of a second; one slipped (held
/// where the idle controller can carry it) speeds the car up until the two speeds meet.
/// `sensed`: whether the plant tells the execution modules of its car.
struct ToyCar {
    sensed: bool,
    /// Whether the clutch has been pressed down (before that the gear is not yet in).
    down: bool,
    engine_rpm: f64,
    gearbox_rpm: f64,
    stalled: bool,
    min_engine_rpm: f64,
}

impl ToyCar {
    const IDLE_RPM: f64 = 750.0;
    const STALL_RPM: f64 = 500.0;
    const RAD_S_PER_RPM: f64 = std::f64::consts::TAU / 60.0;

    fn new(sensed: bool) -> ToyCar {
        ToyCar {
            sensed,
            down: false,
            engine_rpm: ToyCar::IDLE_RPM,
            gearbox_rpm: 400.0,
            stalled: false,
            min_engine_rpm: ToyCar::IDLE_RPM,
        }
    }

    /// The clutch's capacity at `travel`, N·m: none above 0.55, 100 below 0.25.
    fn capacity_nm(travel: f64) -> f64 {
        let x = ((0.55 - travel) / 0.3).clamp(0.0, 1.0);
        100.0 * x * x * (3.0 - 2.0 * x)
    }
}

impl PlantLayer for ToyCar {
    fn car(&self, _inner: &dyn Plant) -> Option<chauffeur_interpreter::plant::CarReading> {
        self.sensed
            .then_some(chauffeur_interpreter::plant::CarReading {
                speed_mps: self.gearbox_rpm / 200.0,
                engine_rpm: if self.stalled { 0.0 } else { self.engine_rpm },
                idle_rpm: ToyCar::IDLE_RPM,
                stall_rpm: ToyCar::STALL_RPM,
                clutch_bite_travel: 0.55,
                clutch_engaged_travel: 0.25,
                lateral_offset_m: 0.0,
                heading_rad: 0.0,
                yaw_rate_rad_s: 0.0,
                lane_width_m: 3.5,
                steering_ratio: 15.0,
                wheelbase_m: 2.5,
            })
    }

    fn advance(&mut self, plant: &mut dyn Plant, dt_s: f64) -> Vec<PlantEvent> {
        let mut events = plant.advance(dt_s);
        let travel = plant.controls().travel(Control::Clutch);
        self.down |= travel > 0.9;
        let capacity = if self.down {
            ToyCar::capacity_nm(travel)
        } else {
            0.0
        };
        let steps = 100;
        let h = dt_s / steps as f64;
        for _ in 0..steps {
            if self.stalled {
                break;
            }
            // The idle controller's torque, and the clutch's toward the gearbox's speed (the
            // engine 0.15 kg·m², the car behind the gearbox 5 kg·m²).
            let engine_nm = (0.2 * (ToyCar::IDLE_RPM - self.engine_rpm)).clamp(0.0, 40.0);
            let slip = self.engine_rpm - self.gearbox_rpm;
            let clutch_nm = capacity.min(slip.abs() * 20.0) * slip.signum();
            self.engine_rpm += (engine_nm - clutch_nm) / 0.15 * h / ToyCar::RAD_S_PER_RPM;
            self.gearbox_rpm += clutch_nm / 5.0 * h / ToyCar::RAD_S_PER_RPM;
            self.min_engine_rpm = self.min_engine_rpm.min(self.engine_rpm);
            if self.engine_rpm < ToyCar::STALL_RPM {
                self.stalled = true;
                events.push(PlantEvent::EngineStall {
                    car_speed_mps: self.gearbox_rpm / 200.0,
                });
            }
        }
        events
    }
}

#[test]
fn a_clutch_let_up_follows_the_engine_where_the_plant_senses_a_car() {
    let (_, bindings) = load();
    let plan = plan(&bindings, None, &["clutch.LFC", "clutch.CDN", "clutch.CUP"]);
    let run_on = |sensed: bool| {
        let mut plant = Layered::new(
            KinematicPlant::new(KinematicConfig::default()),
            ToyCar::new(sensed),
        );
        let report = run(&plan, &bindings, &mut plant, Timing::Async);
        (report, plant.layer)
    };
    // Unsensed, the clutch comes up at the planned pace and stalls the engine.
    let (report, car) = run_on(false);
    let fault = report.faults.first().expect("the stall is a fault");
    assert!(
        matches!(fault.kind, FaultKind::EngineStall { .. }),
        "{fault}"
    );
    assert!(car.stalled);
    // Sensed, the release waits on the engine: no stall, the engine never below 600 rpm, the
    // clutch fully up in the end with the two speeds together, later than planned by the
    // slipping and within the release's limit.
    let (report, car) = run_on(true);
    assert!(report.faults.is_empty(), "{:?}", report.faults);
    assert!(!car.stalled);
    assert!(car.min_engine_rpm > 600.0, "{}", car.min_engine_rpm);
    assert!(
        (car.engine_rpm - car.gearbox_rpm).abs() < 5.0,
        "{} against {}",
        car.engine_rpm,
        car.gearbox_rpm
    );
    let took_s = |report: &chauffeur_interpreter::ExecReport| {
        let cup = report.executed.last().expect("the release ran");
        assert_eq!(cup.action, "clutch.CUP");
        cup.end_s - cup.start_s
    };
    let mut carless = KinematicPlant::new(KinematicConfig::default());
    let planned_s = took_s(&run(&plan, &bindings, &mut carless, Timing::Async));
    let slipped_s = took_s(&report);
    assert!(
        slipped_s > planned_s + 1.0 && slipped_s < planned_s + 12.0,
        "{slipped_s} s against {planned_s} s without a car"
    );
}
