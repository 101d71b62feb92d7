//! `step`: one 1 kHz physics step of the full world — the seated robot (torso, both arms,
//! both legs), the steering wheel, both hands grasping the rim — in µs, with the settings
//! tried printed side by side.

use chauffeur_physics::cockpit::load_cockpit;
use chauffeur_physics::robot::load_kinematics;
use chauffeur_physics::sim::WheelSim;
use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;
use std::time::Instant;

fn world() -> WheelSim {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let cockpit = load_cockpit(&root.join("scenarios/cockpit/compact_car.toml")).expect("cockpit");
    let (robot, kinematics) =
        load_kinematics(&root.join("scenarios/robot/reemc.urdf")).expect("urdf");
    WheelSim::new(&cockpit, &robot, &kinematics).expect("world")
}

fn per_step(sim: &mut WheelSim, n: usize) -> f64 {
    let started = Instant::now();
    for _ in 0..n {
        sim.physics_step();
    }
    started.elapsed().as_secs_f64() * 1e6 / n as f64
}

fn step(c: &mut Criterion) {
    println!();
    println!("step: µs per 1 kHz step (mean of 2,000 steps after 200 to settle)");
    let settings = [
        ("default (4 solver iterations)", None),
        ("2 solver iterations", Some(2)),
        ("1 solver iteration", Some(1)),
        ("8 solver iterations", Some(8)),
    ];
    for (name, iterations) in settings {
        let mut sim = world();
        if let Some(n) = iterations {
            sim.world.integration_parameters.num_solver_iterations = n;
        }
        per_step(&mut sim, 200);
        println!("  {name:<32} {:>7.1}", per_step(&mut sim, 2000));
    }
    let mut sim = world();
    c.bench_function("step/full_world", |b| b.iter(|| sim.physics_step()));
}

criterion_group!(benches, step);
criterion_main!(benches);
