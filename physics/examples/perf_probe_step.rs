//! The physics workload of the instruction-count performance gate (`.ci/perf-gate`): steps of
//! the full seated world as the closed loop runs it ([`WorldConfig::closed_loop`]), as a
//! program valgrind can count.
//!
//! `perf_probe_step step`: the bundled cockpit with every mechanism, both hands holding the rim,
//! every body kept awake (as under a disturbance); 200 steps to settle, then 100 steps counted.
//! Only the function `measured_steps` is counted (callgrind's `--toggle-collect`), so loading
//! the robot and seating it do not count.

use chauffeur_physics::cockpit::load_cockpit;
use chauffeur_physics::robot::load_kinematics;
use chauffeur_physics::world::{SeatedWorld, Side, WorldConfig, WorldError};
use std::path::Path;

#[inline(never)]
fn measured_steps(world: &mut SeatedWorld, steps: usize) -> Result<(), WorldError> {
    for _ in 0..steps {
        world.step()?;
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    if std::env::args().nth(1).as_deref() != Some("step") {
        eprintln!("usage: perf_probe_step step");
        std::process::exit(2);
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let cockpit = load_cockpit(&root.join("scenarios/cockpit/compact_car.toml"))?;
    let (robot, kinematics) = load_kinematics(&root.join("scenarios/robot/reemc.urdf"))?;
    let mut world = SeatedWorld::new(&cockpit, &robot, &kinematics, &WorldConfig::closed_loop())?;
    for side in Side::ALL {
        world.grasp(side, SeatedWorld::seated_rim_angle(side))?;
    }
    for (_, body) in world.world.bodies.iter_mut() {
        body.activation_mut().time_until_sleep = f32::MAX;
    }
    for _ in 0..200 {
        world.step()?;
    }
    // `PROBE_STEPS=20000` makes a run long enough for `perf record`; the gate counts 100.
    let steps = match std::env::var("PROBE_STEPS") {
        Ok(text) => text
            .parse()
            .map_err(|_| format!("PROBE_STEPS={text:?}: expected a whole number of steps"))?,
        Err(_) => 100,
    };
    measured_steps(&mut world, steps)?;
    println!("ok");
    Ok(())
}
