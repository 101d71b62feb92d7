//! The cockpit's mechanisms in a Rapier world, and the cockpit file that describes them.
//! The steering wheel, the three pedals, the gear lever, the turn-signal stalk and the
//! handbrake.

mod config;
mod detent;
mod lever;
mod pedal;
mod wheel;

pub use config::{load_cockpit, parse_cockpit, CockpitConfig, ConfigError, SeatParams, MAX_STEP_S};
pub use detent::{Handbrake, HandbrakeParams, Stalk, StalkParams};
pub use lever::{Gate, Gear, GearLever, LeverParams};
pub use pedal::{Pedal, PedalKind, PedalParams};
pub use wheel::{Wheel, WheelParams};

use rapier3d::prelude::*;

/// The car body and the steering wheel alone in a Rapier world at 1 kHz, no robot: the wheel's
/// own tests and characteristic (the whole cockpit with the robot seated in it is
/// [`crate::world::SeatedWorld`]).
pub struct WheelRig {
    /// Rapier's sets and pipeline.
    pub world: PhysicsWorld,
    /// The car body every mechanism is hinged to.
    pub car: RigidBodyHandle,
    /// The steering wheel.
    pub wheel: Wheel,
}

impl WheelRig {
    /// A world with gravity along −z (the URDF convention: z up) at 1 kHz.
    pub fn new(wheel: WheelParams) -> WheelRig {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -9.81);
        world.integration_parameters.dt = 0.001;
        let car = world.insert_body(RigidBodyBuilder::fixed());
        let wheel = Wheel::insert(&mut world, car, wheel);
        WheelRig { world, car, wheel }
    }

    /// One step with a torque applied to the wheel about its column, N·m.
    pub fn step(&mut self, wheel_torque_nm: f64) {
        self.wheel.apply(&mut self.world, wheel_torque_nm);
        self.world.step();
        self.wheel.update(&self.world);
    }
}
