//! The simulated car under the kinematic plant: [`KinematicCar`], a plant layer that drives
//! the physics layer's [`Vehicle`] from the kinematic plant's ideal controls, so that a
//! scenario's `[road]` has a real car on either plant (fuzzing and sweeps on the kinematic
//! plant see its stalls too).
//!
//! Not here: the car itself (`chauffeur_physics::vehicle`), or its loads on a robot (the
//! kinematic plant has no bodies to load).

use crate::physics_plant::{car_frame_sample, car_signal_row, CAR_COLUMNS};
use crate::scenario::Road;
use crate::trace::{common_signal_columns, common_signal_row, PlantPose, TracedPlant};
use chauffeur_interpreter::action::Gear as LeverGear;
use chauffeur_interpreter::plant::{
    CarReading, KinematicPlant, Layered, Plant, PlantEvent, PlantLayer,
};
use chauffeur_interpreter::Control;
use chauffeur_physics::cockpit::{CockpitConfig, Gear};
use chauffeur_physics::vehicle::{Controls, Vehicle, VehicleState};

/// The car's step under the kinematic plant, s: the physics plant's closed-loop step.
const CAR_STEP_S: f64 = 0.002;

/// A plant layer that steps the car from the plant's sensed controls after every advance and
/// reports its engine's stall as a [`PlantEvent::EngineStall`].
pub struct KinematicCar {
    vehicle: Vehicle,
    handbrake_travel_rad: f64,
    lane_width_m: f64,
}

impl KinematicCar {
    /// The car of `road` in `cockpit` (its steering ratio and clutch bite).
    pub fn new(road: &Road, cockpit: &CockpitConfig) -> KinematicCar {
        KinematicCar {
            vehicle: road.vehicle.in_cockpit(cockpit).build(CAR_STEP_S),
            handbrake_travel_rad: cockpit.handbrake.travel_rad,
            lane_width_m: road.lane_width_m,
        }
    }

    /// The car's state after the last step.
    pub fn state(&self) -> &VehicleState {
        self.vehicle.state()
    }
}

/// The lever's gear as the car's gearbox takes it.
fn gear(gear: LeverGear) -> Gear {
    match gear {
        LeverGear::Neutral => Gear::Neutral,
        LeverGear::First => Gear::First,
        LeverGear::Second => Gear::Second,
        LeverGear::Third => Gear::Third,
        LeverGear::Fourth => Gear::Fourth,
        LeverGear::Fifth => Gear::Fifth,
        LeverGear::Reverse => Gear::Reverse,
    }
}

impl PlantLayer for KinematicCar {
    fn car(&self, _plant: &dyn Plant) -> Option<CarReading> {
        Some(crate::physics_plant::car_reading(
            self.vehicle.state(),
            self.vehicle.spec(),
            self.lane_width_m,
        ))
    }

    fn advance(&mut self, plant: &mut dyn Plant, dt_s: f64) -> Vec<PlantEvent> {
        let mut events = plant.advance(dt_s);
        let reading = plant.controls();
        let controls = Controls {
            throttle: reading.travel(Control::Accelerator),
            brake: reading.travel(Control::Brake),
            clutch: reading.travel(Control::Clutch),
            gear: gear(reading.lever.gear),
            handbrake: (reading.handbrake.angle_rad / self.handbrake_travel_rad).clamp(0.0, 1.0),
            steering_wheel_rad: reading.wheel_angle_rad,
        };
        let stalled_before = self.vehicle.state().stalled;
        let steps = (dt_s / CAR_STEP_S).round().max(1.0) as usize;
        for _ in 0..steps {
            self.vehicle.step(&controls);
        }
        let car = self.vehicle.state();
        if car.stalled && !stalled_before {
            events.push(PlantEvent::EngineStall {
                car_speed_mps: car.forward_mps,
            });
        }
        events
    }
}

impl TracedPlant for Layered<KinematicPlant, KinematicCar> {
    fn signal_columns(&self) -> Vec<String> {
        let mut columns = common_signal_columns();
        columns.extend(CAR_COLUMNS.iter().map(|c| c.to_string()));
        columns
    }

    fn signal_row(&self, row: &mut Vec<f64>) {
        common_signal_row(self, row);
        car_signal_row(self.layer.state(), row);
    }

    fn pose(&self, pose: &mut PlantPose) {
        crate::trace::limb_and_wheel_frames(self, &mut pose.frames);
        pose.frames.push(car_frame_sample(self.layer.state()));
    }

    fn vehicle_state(&self) -> Option<VehicleState> {
        Some(*self.layer.state())
    }
}
