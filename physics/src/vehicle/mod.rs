//! The car that the robot drives: a chassis in Rapier on a road, four tyres, the powertrain and
//! the brakes ([`Vehicle`]), driven by the cockpit's controls ([`Controls`]) and reporting
//! where the car is and what its body does ([`VehicleState`]).
//!
//! This module knows nothing of grammars or of the robot. The controls are plain travels and
//! angles. Coupling them to the simulated cockpit, and the chassis motion to the robot's car
//! frame, is the caller's job.
//!
//! Axes follow ISO 8855: x forward, y left, z up. The road is the plane z = 0 in its own frame,
//! with +x along it, plus its roughness and features ([`RoadSurface`], laid as heightfields by
//! `road.rs`). A slope turns gravity rather than the road (the same loads on a straight road,
//! and the car's position stays a distance along it).

mod powertrain;
pub(crate) mod road;
mod spec;
mod tyre;

pub use crate::cockpit::Gear;
pub use powertrain::Engine;
pub use road::{RoadClass, RoadFeature, RoadSurface};
pub use spec::{
    BrakeSpec, ChassisSpec, ClutchSpec, EngineSpec, GearboxSpec, TyreSpec, VehicleSpec,
};
pub use tyre::{peak_at, saturated, TyreForce, TyreState};

use rapier3d::glamx::EulerRot;
use rapier3d::prelude::*;

/// Standard gravity, m/s².
pub(crate) const G: f64 = 9.81;

/// The air's density at sea level and 15 °C, kg/m³.
const AIR_DENSITY: f64 = 1.225;

/// The PGS iterations that resolve the clutch and the brakes against each other each step.
const FRICTION_ITERATIONS: usize = 8;

/// The speed difference across the clutch above which it is said to slip, rad/s.
const SLIP_RAD_S: f64 = 0.5;

/// How the car is put on its road at the start: its figures, the road's slope and how fast it
/// is already going. A world simulated in the car
/// ([`WorldConfig::vehicle`](crate::world::WorldConfig::vehicle)) checks it against
/// [`VehicleSetup::RANGES`] before building anything.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleSetup {
    /// The car.
    pub spec: VehicleSpec,
    /// The road's slope, percent (uphill ahead positive).
    pub slope_percent: f64,
    /// The speed at the start, m/s (forward positive; 0 at rest).
    pub initial_speed_mps: f64,
    /// The gear the engine turns with at a moving start (its speed follows the wheels').
    pub initial_gear: Gear,
    /// The road's surface: its roughness and features.
    pub surface: RoadSurface,
}

impl VehicleSetup {
    /// Each figure's accepted range: a slope steeper than 30 % is beyond a public road's
    /// (the steepest streets are about 35 %, and no tyre model here is checked there), and
    /// 50 m/s (180 km/h) is beyond the car's top speed of 177 km/h.
    pub const RANGES: [(&'static str, f64, f64); 2] = [
        ("slope_percent", -30.0, 30.0),
        ("initial_speed_mps", -5.0, 50.0),
    ];

    /// The compact car at rest on a level road.
    pub fn compact_car_at_rest() -> VehicleSetup {
        VehicleSetup {
            spec: VehicleSpec::compact_car(),
            slope_percent: 0.0,
            initial_speed_mps: 0.0,
            initial_gear: Gear::Neutral,
            surface: RoadSurface::default(),
        }
    }

    /// The first figure outside its range, with its value and range.
    pub fn out_of_range(&self) -> Option<(&'static str, f64, (f64, f64))> {
        let values = [self.slope_percent, self.initial_speed_mps];
        VehicleSetup::RANGES
            .iter()
            .zip(values)
            .find(|((_, lo, hi), v)| !(v.is_finite() && *lo <= *v && *v <= *hi))
            .map(|((name, lo, hi), v)| (*name, v, (*lo, *hi)))
    }

    /// Why the engine cannot turn with the wheels at the initial speed in the initial gear,
    /// if it cannot: faster than its rev limit, slower than its stall speed, or a gear that
    /// drives the other way. `None` in neutral or at rest.
    pub fn engine_cannot_follow(&self) -> Option<String> {
        let v = self.initial_speed_mps;
        let ratio = self.spec.gearbox.overall_ratio(self.initial_gear)?;
        if v == 0.0 {
            return None;
        }
        let engine = &self.spec.engine;
        let rpm = v / self.spec.tyre.radius_m * ratio * 60.0 / std::f64::consts::TAU;
        if rpm < 0.0 {
            Some("that gear drives the car the other way".to_string())
        } else if rpm > engine.rev_limit_rpm {
            Some(format!(
                "the engine would turn at {rpm:.0} rpm, above its rev limit of {:.0} rpm",
                engine.rev_limit_rpm
            ))
        } else if rpm < engine.stall_rpm {
            Some(format!(
                "the engine would turn at {rpm:.0} rpm, below its stall speed of {:.0} rpm",
                engine.stall_rpm
            ))
        } else {
            None
        }
    }

    /// This setup in `cockpit`'s car: the cockpit's wheel is the car's, so one steering
    /// ratio, and the car's clutch transmits as the cockpit's pedal's engagement says (a
    /// smooth step over ±10 % of travel about its bite point). What every plant that drives
    /// the car from a cockpit builds it from.
    pub fn in_cockpit(&self, cockpit: &crate::cockpit::CockpitConfig) -> VehicleSetup {
        let mut setup = self.clone();
        setup.spec.steering_ratio = cockpit.wheel.steering_ratio;
        let bite = cockpit
            .pedal(crate::cockpit::PedalKind::Clutch)
            .bite_fraction;
        setup.spec.clutch.bite_travel = bite + 0.1;
        setup.spec.clutch.engaged_travel = bite - 0.1;
        setup
    }

    /// The car as set up, stepping `dt` at a time. The caller has checked
    /// [`VehicleSetup::out_of_range`].
    pub fn build(&self, dt: f64) -> Vehicle {
        let mut vehicle =
            Vehicle::on_road(self.spec.clone(), self.slope_percent, &self.surface, dt);
        if self.initial_speed_mps != 0.0 {
            vehicle.set_rolling(self.initial_speed_mps, self.initial_gear);
        }
        vehicle
    }
}

/// What the driver does to the car, one step's worth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controls {
    /// Accelerator travel, 0 (released) to 1 (floored).
    pub throttle: f64,
    /// Brake pedal travel, 0 to 1.
    pub brake: f64,
    /// Clutch pedal travel, 0 (released, engaged) to 1 (floored, disengaged).
    pub clutch: f64,
    /// The lever's gate position.
    pub gear: Gear,
    /// The handbrake's travel, 0 (down) to 1 (fully up).
    pub handbrake: f64,
    /// The steering wheel's angle, rad (positive to the left).
    pub steering_wheel_rad: f64,
}

/// A travel within 0–1; anything not finite is released.
fn travel(x: f64) -> f64 {
    if x.is_finite() {
        x.clamp(0.0, 1.0)
    } else {
        0.0
    }
}

impl Controls {
    /// The controls with every travel in 0–1 and a finite steering angle.
    fn checked(&self) -> Controls {
        Controls {
            throttle: travel(self.throttle),
            brake: travel(self.brake),
            clutch: travel(self.clutch),
            gear: self.gear,
            handbrake: travel(self.handbrake),
            steering_wheel_rad: if self.steering_wheel_rad.is_finite() {
                self.steering_wheel_rad
            } else {
                0.0
            },
        }
    }

    /// Everything released, in neutral, the wheel straight.
    pub const RELEASED: Controls = Controls {
        throttle: 0.0,
        brake: 0.0,
        clutch: 0.0,
        gear: Gear::Neutral,
        handbrake: 0.0,
        steering_wheel_rad: 0.0,
    };
}

/// Where the car is and what it does, after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleState {
    /// Simulated time, s.
    pub t: f64,
    /// Distance along the road, m.
    pub x_m: f64,
    /// Offset to the left of the start line, m.
    pub y_m: f64,
    /// Heading to the road, rad (positive to the left).
    pub yaw_rad: f64,
    /// Pitch (nose down positive) and roll (right side down positive), rad.
    pub pitch_rad: f64,
    /// See `pitch_rad`.
    pub roll_rad: f64,
    /// The centre of mass's height above its resting height, m.
    pub heave_m: f64,
    /// Speed along the car's axis, m/s.
    pub forward_mps: f64,
    /// Speed across it, m/s (positive to the left).
    pub lateral_mps: f64,
    /// The centre of mass's acceleration in the car's frame: forward, left, up, m/s².
    pub acceleration_mps2: [f64; 3],
    /// The body's angular velocity in its frame: roll, pitch, yaw rates, rad/s.
    pub angular_velocity_rad_s: [f64; 3],
    /// Its angular acceleration in its frame, rad/s².
    pub angular_acceleration_rad_s2: [f64; 3],
    /// What a body at rest in the car feels as gravity, in the car's frame: gravity less the
    /// centre of mass's acceleration, m/s² (−9.81 up when parked on the level).
    pub apparent_gravity_mps2: [f64; 3],
    /// The gear the lever was in over the last step.
    pub gear: Gear,
    /// The engine's speed, rpm.
    pub engine_rpm: f64,
    /// True once the engine has stalled.
    pub stalled: bool,
    /// True while the clutch slips.
    pub clutch_slipping: bool,
    /// Each wheel's spin, rad/s (front left, front right, rear left, rear right).
    pub wheel_speed_rad_s: [f64; 4],
    /// The tyres' aligning torque at the steering wheel, N·m (positive turns it left).
    pub steering_torque_nm: f64,
}

/// One wheel: where its suspension hangs and what it is doing.
#[derive(Debug, Clone)]
struct Wheel {
    /// The suspension's top, in the chassis frame (from the centre of mass), m.
    hard_point: Vector,
    /// The spring's free length, m.
    rest_length_m: f64,
    stiffness_n_m: f64,
    damping_n_s_m: f64,
    /// The last step's compression, m.
    compression_m: f64,
    /// Spin, rad/s.
    speed_rad_s: f64,
    tyre: TyreState,
    /// The last step's vertical load, N.
    load_n: f64,
    /// The last step's tyre force.
    force: TyreForce,
}

/// The car on its road, in a Rapier world of its own (the chassis, the road); it owns its
/// time step.
pub struct Vehicle {
    spec: VehicleSpec,
    world: PhysicsWorld,
    chassis: RigidBodyHandle,
    wheels: [Wheel; 4],
    engine: Engine,
    engine_speed_rad_s: f64,
    dt: f64,
    t: f64,
    rest_height_m: f64,
    last_velocity: Vector,
    last_angular_velocity: Vector,
    state: VehicleState,
    /// A rough road's heightfields, laid around the car as it goes (`None`: the plane).
    road: Option<road::RoadTiles>,
}

/// The road's length modelled, m: a straight road from x = −100 m.
const ROAD_LENGTH_M: f32 = 20_000.0;

/// Its half-width, m: wide enough for a steady circle of 0.3 g at 100 km/h (R = 262 m).
const ROAD_HALF_WIDTH_M: f32 = 1_000.0;

/// Lays `surface` in `world`: a smooth road is one cuboid's top along the whole road; a rough
/// one is heightfield tiles laid around the car as it goes, the first ones under it now.
fn lay_road(world: &mut PhysicsWorld, surface: &RoadSurface) -> Option<road::RoadTiles> {
    if surface.is_smooth() {
        let half = ROAD_LENGTH_M / 2.0;
        world.insert_collider(
            ColliderBuilder::cuboid(half, ROAD_HALF_WIDTH_M, 1.0)
                .translation(Vector::new(half - 100.0, 0.0, -1.0))
                .build(),
            None,
        );
        None
    } else {
        let mut tiles = road::RoadTiles::new(surface);
        tiles.follow(world, 0.0);
        Some(tiles)
    }
}

impl Vehicle {
    /// The car at rest on a smooth road of `slope_percent` (uphill ahead positive), its
    /// engine idling, stepping `dt` seconds at a time.
    pub fn new(spec: VehicleSpec, slope_percent: f64, dt: f64) -> Vehicle {
        Vehicle::on_road(spec, slope_percent, &RoadSurface::default(), dt)
    }

    /// The car at rest on a road of `slope_percent` with `surface`. A slope that is not
    /// finite counts as level and one past ±100 % as ±100 % (45°): the checked
    /// [`VehicleSetup`] never gives one, and Rapier never sees one.
    pub fn on_road(
        spec: VehicleSpec,
        slope_percent: f64,
        surface: &RoadSurface,
        dt: f64,
    ) -> Vehicle {
        let mut world = PhysicsWorld::new();
        let slope = if slope_percent.is_finite() {
            slope_percent.clamp(-100.0, 100.0)
        } else {
            0.0
        };
        let angle = (slope / 100.0).atan();
        world.gravity = Vector::new((-G * angle.sin()) as Real, 0.0, (-G * angle.cos()) as Real);
        world.integration_parameters.dt = dt as Real;
        let road = lay_road(&mut world, surface);
        let c = &spec.chassis;
        let t = &spec.tyre;
        let a = c.cg_behind_front_axle_m;
        let b = c.wheelbase_m - a;
        // The static loads on each axle, per wheel.
        let corner_mass = [
            c.mass_kg * b / c.wheelbase_m / 2.0,
            c.mass_kg * a / c.wheelbase_m / 2.0,
        ];
        let wheel = |axle: usize, x: f64, side: f64| {
            let stiffness =
                corner_mass[axle] * (std::f64::consts::TAU * c.ride_frequency_hz[axle]).powi(2);
            let damping = 2.0 * c.damping_ratio * (stiffness * corner_mass[axle]).sqrt();
            let static_compression = corner_mass[axle] * G / stiffness;
            let rest_length = static_compression + 0.12;
            // At rest the wheel's centre is one radius above the road.
            let z = t.radius_m - c.cg_height_m + (rest_length - static_compression);
            Wheel {
                hard_point: Vector::new(
                    x as Real,
                    (side * c.track_m[axle] / 2.0) as Real,
                    z as Real,
                ),
                rest_length_m: rest_length,
                stiffness_n_m: stiffness,
                damping_n_s_m: damping,
                compression_m: static_compression,
                speed_rad_s: 0.0,
                tyre: TyreState::default(),
                load_n: corner_mass[axle] * G,
                force: TyreForce {
                    longitudinal_n: 0.0,
                    lateral_n: 0.0,
                    aligning_nm: 0.0,
                },
            }
        };
        let wheels = [
            wheel(0, a, 1.0),
            wheel(0, a, -1.0),
            wheel(1, -b, 1.0),
            wheel(1, -b, -1.0),
        ];
        let inertia = c.inertia_kg_m2;
        let chassis = RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, c.cg_height_m as Real))
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                c.mass_kg as Real,
                Vector::new(inertia[0] as Real, inertia[1] as Real, inertia[2] as Real),
            ))
            .can_sleep(false)
            .build();
        let chassis = world.insert_body(chassis);
        // The road's collider goes into the broad phase before the first ray is cast.
        world.detect_collisions(&(), &());
        let idle = spec.engine.idle_rpm * std::f64::consts::TAU / 60.0;
        let rest_height_m = c.cg_height_m;
        let mut vehicle = Vehicle {
            spec,
            world,
            chassis,
            wheels,
            engine: Engine::running(),
            engine_speed_rad_s: idle,
            dt,
            t: 0.0,
            rest_height_m,
            last_velocity: Vector::ZERO,
            last_angular_velocity: Vector::ZERO,
            state: VehicleState {
                t: 0.0,
                x_m: 0.0,
                y_m: 0.0,
                yaw_rad: 0.0,
                pitch_rad: 0.0,
                roll_rad: 0.0,
                heave_m: 0.0,
                forward_mps: 0.0,
                lateral_mps: 0.0,
                acceleration_mps2: [0.0; 3],
                angular_velocity_rad_s: [0.0; 3],
                angular_acceleration_rad_s2: [0.0; 3],
                apparent_gravity_mps2: [0.0, 0.0, -G],
                gear: Gear::Neutral,
                engine_rpm: 0.0,
                stalled: false,
                clutch_slipping: false,
                wheel_speed_rad_s: [0.0; 4],
                steering_torque_nm: 0.0,
            },
            road,
        };
        vehicle.state = vehicle.measure(false, 0.0);
        vehicle
    }

    /// A rough road's tiles laid around `x` (a smooth road is there already). New tiles go
    /// into the broad phase before a ray is cast at them.
    fn follow_road(&mut self, x: f64) {
        if let Some(road) = &mut self.road {
            if road.follow(&mut self.world, x) {
                self.world.detect_collisions(&(), &());
            }
        }
    }

    /// The car's figures.
    pub fn spec(&self) -> &VehicleSpec {
        &self.spec
    }

    /// The time step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The state after the last step.
    pub fn state(&self) -> &VehicleState {
        &self.state
    }

    /// Puts the car in motion at `speed_mps` straight ahead, its wheels rolling and the engine
    /// turning with them in `gear` (before the first step: a scenario that starts moving).
    pub fn set_rolling(&mut self, speed_mps: f64, gear: Gear) {
        let body = &mut self.world.bodies[self.chassis];
        body.set_linvel(Vector::new(speed_mps as Real, 0.0, 0.0), true);
        self.last_velocity = body.linvel();
        let spin = speed_mps / self.spec.tyre.radius_m;
        for wheel in &mut self.wheels {
            wheel.speed_rad_s = spin;
        }
        if let Some(ratio) = self.spec.gearbox.overall_ratio(gear) {
            let idle = self.spec.engine.idle_rpm * std::f64::consts::TAU / 60.0;
            self.engine_speed_rad_s = (spin * ratio).max(idle);
        }
        self.state = self.measure(false, 0.0);
    }

    /// Advances the car one step under `controls` and returns its new state.
    ///
    /// Travels are clamped to 0–1, and a travel or an angle that is not finite counts as
    /// released or straight: the simulated cockpit's readings are checked where they are
    /// made, and this keeps a bad one from reaching Rapier.
    pub fn step(&mut self, controls: &Controls) -> &VehicleState {
        let controls = &controls.checked();
        let dt = self.dt;
        let steer = controls.steering_wheel_rad / self.spec.steering_ratio;
        let (pose, linvel, angvel, com) = {
            let body = &self.world.bodies[self.chassis];
            (
                *body.position(),
                body.linvel(),
                body.angvel(),
                body.center_of_mass(),
            )
        };
        self.follow_road(pose.translation.x as f64);
        let up = pose.rotation * Vector::Z;
        let mut forces: [(Vector, Vector); 4] = [(Vector::ZERO, Vector::ZERO); 4];
        let mut aligning = 0.0;
        // First the suspension: each wheel's ray, its compression and its spring's load.
        let mut contacts: [Option<(Vector, Vector)>; 4] = [None; 4];
        let mut loads = [0.0; 4];
        for (i, wheel) in self.wheels.iter_mut().enumerate() {
            let origin = pose.transform_point(wheel.hard_point);
            let reach = wheel.rest_length_m + self.spec.tyre.radius_m;
            let ray = Ray::new(origin, -up);
            let hit = road::cast(&self.world, &ray, reach as Real);
            let Some((_, hit)) = hit else {
                wheel.compression_m = 0.0;
                continue;
            };
            let length = hit.time_of_impact as f64 - self.spec.tyre.radius_m;
            let compression = (wheel.rest_length_m - length).max(0.0);
            let rate = (compression - wheel.compression_m) / dt;
            wheel.compression_m = compression;
            loads[i] = wheel.stiffness_n_m * compression + wheel.damping_n_s_m * rate;
            contacts[i] = Some((origin - up * hit.time_of_impact, hit.normal));
        }
        // The anti-roll bars move load across each axle.
        for axle in 0..2 {
            let (l, r) = (2 * axle, 2 * axle + 1);
            let bar = self.spec.chassis.anti_roll_n_m[axle]
                * (self.wheels[l].compression_m - self.wheels[r].compression_m);
            loads[l] += bar;
            loads[r] -= bar;
        }
        // Then the tyres, at each contact.
        for (i, wheel) in self.wheels.iter_mut().enumerate() {
            let Some((contact, normal)) = contacts[i] else {
                wheel.load_n = 0.0;
                wheel.tyre = TyreState::default();
                continue;
            };
            let load = loads[i].max(0.0);
            wheel.load_n = load;
            let heading = pose.rotation
                * if i < 2 {
                    Vector::new(steer.cos() as Real, steer.sin() as Real, 0.0)
                } else {
                    Vector::X
                };
            let forward = (heading - normal * heading.dot(normal)).normalize_or_zero();
            let left = normal.cross(forward);
            let velocity = linvel + angvel.cross(contact - com);
            let force = wheel.tyre.step(
                &self.spec.tyre,
                load,
                velocity.dot(forward) as f64,
                velocity.dot(left) as f64,
                wheel.speed_rad_s * self.spec.tyre.radius_m,
                dt,
            );
            wheel.force = force;
            if i < 2 {
                aligning += force.aligning_nm;
            }
            let f = normal * load as Real
                + forward * force.longitudinal_n as Real
                + left * force.lateral_n as Real;
            forces[i] = (f, contact);
        }
        let slipping = self.spin_wheels_and_engine(controls);
        let speed = linvel.length() as f64;
        let drag = -linvel * (0.5 * AIR_DENSITY * self.spec.drag_area_m2 * speed) as Real;
        let body = &mut self.world.bodies[self.chassis];
        body.reset_forces(false);
        body.reset_torques(false);
        for (f, p) in forces {
            body.add_force_at_point(f, p, false);
        }
        body.add_force(drag, false);
        self.last_velocity = linvel;
        self.last_angular_velocity = angvel;
        self.world.step();
        self.t += dt;
        self.state = self.measure(slipping, aligning / self.spec.steering_ratio);
        self.state.gear = controls.gear;
        &self.state
    }

    /// Integrates the engine's and the wheels' spins over one step: the engine's torque and
    /// the tyres' reactions explicitly, then the clutch (between the engine and the driven
    /// front wheels through the gearbox and an open differential), the brakes and the rolling
    /// resistance as friction impulses resolved together (projected Gauss–Seidel, each
    /// impulse within what its friction allows). Returns whether the clutch slips.
    fn spin_wheels_and_engine(&mut self, controls: &Controls) -> bool {
        let dt = self.dt;
        let spec = &self.spec;
        let r = spec.tyre.radius_m;
        let i_w = spec.tyre.wheel_inertia_kg_m2;
        let i_e = spec.engine.inertia_kg_m2;
        let engine_torque =
            self.engine
                .torque_nm(&spec.engine, self.engine_speed_rad_s, controls.throttle, dt);
        self.engine_speed_rad_s += dt * engine_torque / i_e;
        for wheel in &mut self.wheels {
            wheel.speed_rad_s -= dt * wheel.force.longitudinal_n * r / i_w;
        }
        let ratio = spec.gearbox.overall_ratio(controls.gear);
        let clutch_limit = dt * spec.clutch.capacity_nm(controls.clutch);
        let brake = controls.brake;
        let handbrake = controls.handbrake;
        let mut brake_limit = [0.0; 4];
        for (i, wheel) in self.wheels.iter().enumerate() {
            let mut torque = if i < 2 {
                brake * spec.brakes.front_nm
            } else {
                brake * spec.brakes.rear_nm + handbrake * spec.brakes.handbrake_nm
            };
            if let Some(limit) = spec.brakes.abs_slip {
                let slip = wheel.tyre.slip(&spec.tyre);
                if slip < -limit && wheel.speed_rad_s.abs() * r > 1.0 {
                    // Past the friction's peak: the valve lets go in proportion.
                    torque *= (1.0 - (-slip - limit) / limit).clamp(0.0, 1.0);
                }
            }
            let rolling = spec.tyre.rolling_resistance * wheel.load_n * r;
            brake_limit[i] = dt * (torque + rolling);
        }
        let engine_limit = if self.engine.stalled {
            dt * spec.engine.stopped_holding_nm
        } else {
            0.0
        };
        let mut clutch_impulse = 0.0;
        let mut brake_impulse = [0.0; 4];
        let mut engine_impulse = 0.0;
        for _ in 0..FRICTION_ITERATIONS {
            if let Some(ratio) = ratio {
                // The slip across the clutch, and the impulse that would cancel it.
                let output =
                    ratio * (self.wheels[0].speed_rad_s + self.wheels[1].speed_rad_s) / 2.0;
                let slip = self.engine_speed_rad_s - output;
                let mass = 1.0 / (1.0 / i_e + ratio * ratio / (2.0 * i_w));
                let total = (clutch_impulse + slip * mass).clamp(-clutch_limit, clutch_limit);
                let delta = total - clutch_impulse;
                clutch_impulse = total;
                self.engine_speed_rad_s -= delta / i_e;
                for wheel in &mut self.wheels[..2] {
                    wheel.speed_rad_s += ratio * delta / 2.0 / i_w;
                }
            }
            for (i, wheel) in self.wheels.iter_mut().enumerate() {
                let total = (brake_impulse[i] + wheel.speed_rad_s * i_w)
                    .clamp(-brake_limit[i], brake_limit[i]);
                wheel.speed_rad_s -= (total - brake_impulse[i]) / i_w;
                brake_impulse[i] = total;
            }
            let total =
                (engine_impulse + self.engine_speed_rad_s * i_e).clamp(-engine_limit, engine_limit);
            self.engine_speed_rad_s -= (total - engine_impulse) / i_e;
            engine_impulse = total;
        }
        // Slipping: a gear in, the clutch transmitting, the two sides at different speeds.
        ratio.is_some_and(|ratio| {
            let output = ratio * (self.wheels[0].speed_rad_s + self.wheels[1].speed_rad_s) / 2.0;
            clutch_limit > 0.0 && (self.engine_speed_rad_s - output).abs() > SLIP_RAD_S
        })
    }

    /// The state of the body as it now is.
    fn measure(&self, clutch_slipping: bool, steering_torque_nm: f64) -> VehicleState {
        let gear = self.state.gear;
        let body = &self.world.bodies[self.chassis];
        let pose = body.position();
        let inverse = pose.rotation.inverse();
        let velocity = inverse * body.linvel();
        let acceleration_world = (body.linvel() - self.last_velocity) / self.dt as Real;
        let acceleration = inverse * acceleration_world;
        let apparent = inverse * (self.world.gravity - acceleration_world);
        let omega = inverse * body.angvel();
        let alpha = inverse * ((body.angvel() - self.last_angular_velocity) / self.dt as Real);
        let (yaw, pitch, roll) = pose.rotation.to_euler(EulerRot::ZYX);
        VehicleState {
            t: self.t,
            x_m: pose.translation.x as f64,
            y_m: pose.translation.y as f64,
            yaw_rad: yaw as f64,
            pitch_rad: pitch as f64,
            roll_rad: roll as f64,
            heave_m: pose.translation.z as f64 - self.rest_height_m,
            forward_mps: velocity.x as f64,
            lateral_mps: velocity.y as f64,
            acceleration_mps2: [
                acceleration.x as f64,
                acceleration.y as f64,
                acceleration.z as f64,
            ],
            angular_velocity_rad_s: [omega.x as f64, omega.y as f64, omega.z as f64],
            angular_acceleration_rad_s2: [alpha.x as f64, alpha.y as f64, alpha.z as f64],
            apparent_gravity_mps2: [apparent.x as f64, apparent.y as f64, apparent.z as f64],
            gear,
            engine_rpm: self.engine_speed_rad_s * 60.0 / std::f64::consts::TAU,
            stalled: self.engine.stalled,
            clutch_slipping,
            wheel_speed_rad_s: [
                self.wheels[0].speed_rad_s,
                self.wheels[1].speed_rad_s,
                self.wheels[2].speed_rad_s,
                self.wheels[3].speed_rad_s,
            ],
            steering_torque_nm,
        }
    }
}
