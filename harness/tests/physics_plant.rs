//! The execution layer on the physics plant: each action kind ends where the discrete model
//! says, on REEM-C simulated in Rapier, within the physics plant's tolerances (issue 10: a
//! turn ±1°, a press ±0.03 of travel, a grab attached within the capture tolerance, the
//! lever, stalk and handbrake in their bound states).

use chauffeur_grammar::system::SystemTerminal;
use chauffeur_harness::geometry::kinematic_geometry;
use chauffeur_harness::physics_plant::{PhysicsPlant, PhysicsPlantConfig};
use chauffeur_interpreter::exec::{execute, ExecConfig, ExecReport, Plan, PlannedTask, Timing};
use chauffeur_interpreter::plant::{Grasp, Plant};
use chauffeur_interpreter::{load_system, BindingSet, CockpitModel, Limb};
use chauffeur_physics::cockpit::load_cockpit;
use chauffeur_physics::robot::load_kinematics;
use std::path::Path;

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn bindings() -> BindingSet {
    let loaded = load_system(&root().join("scenarios/systems/cockpit.toml"))
        .unwrap_or_else(|errors| panic!("{errors:?}"));
    loaded.bindings.expect("the cockpit names its bindings")
}

fn plant(config: &PhysicsPlantConfig) -> PhysicsPlant {
    let cockpit = load_cockpit(&root().join("scenarios/cockpit/compact_car.toml"))
        .expect("the bundled cockpit");
    let urdf = cockpit
        .robot_urdf
        .clone()
        .expect("the cockpit names its robot");
    let (robot, kinematics) = load_kinematics(&urdf).expect("the bundled robot");
    let geometry = kinematic_geometry(&cockpit).expect("one pedal arm");
    PhysicsPlant::new(&cockpit, &robot, &kinematics, geometry, config).expect("a seated robot")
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

/// Runs one task of `names` from the parked model on a fresh physics plant.
fn run(names: &[&str], command: Option<&str>, timing: Timing) -> (PhysicsPlant, ExecReport) {
    let bindings = bindings();
    let task = PlannedTask::new(command, &terminals(&bindings, names));
    let plan = Plan::new(&bindings, CockpitModel::default(), &[task]);
    assert!(plan.violations().is_empty(), "{:?}", plan.violations());
    let mut plant = plant(&PhysicsPlantConfig::default());
    let config = ExecConfig {
        timing,
        max_duration_s: 30.0,
        ..ExecConfig::default()
    };
    let report = execute(&plan, &bindings, &mut plant, &config).expect("a valid configuration");
    (plant, report)
}

#[test]
fn the_clutch_pressed_to_the_floor_ends_at_full_travel() {
    let (plant, report) = run(&["clutch.LFC", "clutch.CDN"], None, Timing::Ticks);
    assert!(report.faults.is_empty(), "{:?}", report.faults);
    let travel = plant.controls().travel[2];
    assert!((travel - 1.0).abs() <= 0.03, "clutch travel {travel}");
    assert!(matches!(plant.grasp(Limb::LeftFoot), Grasp::Holding { .. }));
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
fn a_two_hand_turn_ends_one_step_on_within_a_degree_without_a_slip() {
    for timing in [Timing::Ticks, Timing::Async] {
        let (plant, report) = run(&TWO_HAND_TURN, Some("TurnLeft"), timing);
        assert!(report.faults.is_empty(), "{timing:?}: {:?}", report.faults);
        let wheel_deg = plant.controls().wheel_angle_rad.to_degrees();
        assert!(
            (wheel_deg - 15.0).abs() <= 1.0,
            "{timing:?}: wheel at {wheel_deg}°"
        );
        assert_eq!(report.n_regrabs, 0, "{timing:?}");
        assert_eq!(report.turns.n_group_turns, 1);
        assert!(
            report.turns.max_arc_progress_difference_deg <= 2.0,
            "{:?}",
            report.turns
        );
        let squeeze = plant.figures().max_squeeze_n;
        assert!(squeeze <= 20.0, "{timing:?}: squeeze {squeeze} N");
        eprintln!("{timing:?}: wheel {wheel_deg:.3}°, tracking {:.3}°, squeeze {squeeze:.2} N, sim {:.2} s", report.turns.max_tracking_error_deg, plant.time_s());
        assert_eq!(plant.grasp(Limb::LeftHand), Grasp::Free);
        assert_eq!(plant.grasp(Limb::RightHand), Grasp::Free);
    }
}

#[test]
fn a_grab_takes_hold_within_the_capture_tolerance() {
    let (plant, report) = run(&["wheel.PL1"], None, Timing::Ticks);
    assert!(report.faults.is_empty(), "{:?}", report.faults);
    assert!(matches!(plant.grasp(Limb::LeftHand), Grasp::Holding { .. }));
    let hand = plant.limb(Limb::LeftHand).position;
    let site = plant
        .grab_site(
            chauffeur_interpreter::Control::Wheel,
            &chauffeur_interpreter::Grip {
                point: String::new(),
                rim_angle_deg: Some(90.0),
            },
        )
        .expect("a rim point");
    let gap = hand.distance(site.position);
    assert!(gap <= chauffeur_physics::world::GRAB_CAPTURE_M, "{gap} m");
}

#[test]
fn a_brake_press_ends_at_the_bound_travel() {
    let (plant, report) = run(&["brake.RFB", "brake.BP"], None, Timing::Ticks);
    assert!(report.faults.is_empty(), "{:?}", report.faults);
    let travel = plant.controls().travel[1];
    // brake.BP presses by a third of the travel from the pedal at rest.
    assert!((travel - 0.3333).abs() <= 0.03, "brake travel {travel}");
}

#[test]
#[ignore]
fn debug_clutch() {
    use chauffeur_interpreter::exec::{Executor, Progress};
    let bindings = bindings();
    let task = PlannedTask::new(None, &terminals(&bindings, &["clutch.LFC", "clutch.CDN"]));
    let plan = Plan::new(&bindings, CockpitModel::default(), &[task]);
    let mut plant = plant(&PhysicsPlantConfig::default());
    let mut ex = Executor::new(&bindings, plan, ExecConfig::default(), &plant).unwrap();
    let mut i = 0;
    loop {
        let p = ex.step(&mut plant);
        if i % 5 == 0 {
            let f = plant.limb(Limb::LeftFoot).position;
            eprintln!(
                "{:.2} travel {:.3} foot {:.3} {:.3} {:.3} force {:.1}",
                plant.time_s(),
                plant.controls().travel[2],
                f.x,
                f.y,
                f.z,
                plant.contact_force_n(Limb::LeftFoot)
            );
        }
        i += 1;
        if !matches!(p, Progress::Busy) {
            break;
        }
    }
}
