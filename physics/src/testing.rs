//! Shared setup of the crate's own tests and benchmarks: the bundled compact car, the project's
//! REEM-C, the bundled disturbances and the seated world. Not an API: it panics on a file that
//! does not load (a broken repository, not bad input), and finds the files through the
//! crate's source folder.

use crate::cockpit::{load_cockpit, CockpitConfig};
use crate::disturbance::{load_disturbance, Disturbance};
use crate::robot::{load_kinematics, Kinematics};
use crate::world::{SeatedWorld, Side, WorldConfig};
use std::path::{Path, PathBuf};

/// A file under the repository's `scenarios/`, e.g. `cockpit/compact_car.toml`.
pub fn scenario(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join(relative)
}

/// The bundled compact car (`scenarios/cockpit/compact_car.toml`).
pub fn compact_car() -> CockpitConfig {
    load_cockpit(&scenario("cockpit/compact_car.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// The project's REEM-C (`scenarios/robot/reemc.urdf`) and its kinematics.
pub fn reemc() -> (urdf_rs::Robot, Kinematics) {
    load_kinematics(&scenario("robot/reemc.urdf")).unwrap_or_else(|e| panic!("{e}"))
}

/// A bundled disturbance (`scenarios/disturbances/NAME.toml`) with a seed, sampled at 1 ms.
pub fn disturbance(name: &str, seed: u64) -> Disturbance {
    load_disturbance(&scenario(&format!("disturbances/{name}.toml")), seed, 0.001)
        .unwrap_or_else(|e| panic!("{e}"))
}

/// REEM-C seated in the compact car with both hands grasping the rim where they rest, at 9 and
/// 3 o'clock (see [`SeatedWorld::new`], [`SeatedWorld::grasp`]).
pub fn seated(config: &WorldConfig) -> SeatedWorld {
    let mut world = seated_free(config);
    for side in Side::ALL {
        world
            .grasp(side, SeatedWorld::seated_rim_angle(side))
            .unwrap_or_else(|e| panic!("{e}"));
    }
    world
}

/// REEM-C seated in the compact car, its hands resting on the rim without grasping it.
pub fn seated_free(config: &WorldConfig) -> SeatedWorld {
    let (robot, kinematics) = reemc();
    SeatedWorld::new(&compact_car(), &robot, &kinematics, config).unwrap_or_else(|e| panic!("{e}"))
}
