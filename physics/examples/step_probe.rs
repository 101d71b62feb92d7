//! Steps the `step` benchmark's world (default settings) for profiling:
//! `perf record cargo run --release -p chauffeur-physics --example step_probe -- [STEPS]`, or
//! under `valgrind --tool=callgrind` for instruction counts that do not depend on the load.

use chauffeur_physics::cockpit::load_cockpit;
use chauffeur_physics::robot::load_kinematics;
use chauffeur_physics::world::{SeatedWorld, Side, WorldConfig};
use std::path::Path;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let steps: usize = std::env::args().nth(1).map_or(Ok(5000), |s| s.parse())?;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let cockpit = load_cockpit(&root.join("scenarios/cockpit/compact_car.toml"))?;
    let (robot, kinematics) = load_kinematics(&root.join("scenarios/robot/reemc.urdf"))?;
    // `STEP_PROBE_ITERATIONS=N` and `STEP_PROBE_AWAKE=1` (no sleeping) select a setting.
    let config = WorldConfig {
        solver_iterations: std::env::var("STEP_PROBE_ITERATIONS").map_or(Ok(2), |v| v.parse())?,
        ..WorldConfig::default()
    };
    let mut sim = SeatedWorld::new(&cockpit, &robot, &kinematics, &config)?;
    for side in Side::ALL {
        sim.grasp(side, SeatedWorld::seated_rim_angle(side))?;
    }
    if std::env::var("STEP_PROBE_AWAKE").is_ok() {
        for (_, body) in sim.world.bodies.iter_mut() {
            body.activation_mut().time_until_sleep = f32::MAX;
        }
    }
    let started = Instant::now();
    for _ in 0..steps {
        sim.step()?;
    }
    let us = started.elapsed().as_secs_f64() * 1e6 / steps as f64;
    println!("{us:.1} µs per step over {steps} steps");
    Ok(())
}
