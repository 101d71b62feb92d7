//! The plant: the robot in its cockpit as the execution modules see it, in the interpreter's
//! own terms (limbs, controls, task-space points in the car frame, control positions).
//!
//! [`Plant`] is what the execution modules ([`crate::exec`]) drive: they *sense* (limb states,
//! control readings, grasps, contact forces), *command* (a limb's target point or a
//! control-space reference for the control it holds), *grasp and release*, and the executor
//! *advances* it by a control period, which reports what happened ([`PlantEvent`]). The
//! physics plant (Rapier) implements it in the harness; [`KinematicPlant`] here is an ideal
//! kinematic one for property tests and for checking the execution logic without Rapier.
//!
//! Not here: trajectories, timing and faults (those are the execution layer's), and anything
//! of grammars or bindings beyond the [`Limb`] and [`Control`] types.

mod geometry;
mod kinematic;
mod layer;
mod vec3;

pub use geometry::{pedal_index, CockpitGeometry, GrabSite};
pub use kinematic::{KinematicConfig, KinematicPlant};
pub use layer::{Layered, PlantLayer};
pub use vec3::Vec3;

use crate::action::{Control, Gear, Grip, Limb, StalkPosition};

/// A limb's sensed state: its end point (a hand's grasping frame, a foot's sole), car frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LimbState {
    /// Position, m.
    pub position: Vec3,
    /// Velocity, m/s.
    pub velocity: Vec3,
    /// Acceleration, m/s².
    pub acceleration: Vec3,
}

/// How fast a limb's end point may move: what a motion's duration is planned from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimbLimits {
    /// Largest Cartesian speed, m/s.
    pub max_speed_mps: f64,
    /// Largest Cartesian acceleration, m/s².
    pub max_accel_mps2: f64,
}

/// What a limb holds, as sensed.
#[derive(Clone, Debug, PartialEq)]
pub enum Grasp {
    /// Nothing (a foot: off every pad).
    Free,
    /// A control at a named point.
    Holding {
        /// The control.
        control: Control,
        /// The point's name, as the binding's grip names it.
        point: String,
        /// On the wheel's rim: the grip's angle on the rim relative to the wheel, rad (its
        /// angle as the driver sees it is this plus the wheel's angle).
        rim_offset_rad: Option<f64>,
    },
}

impl Grasp {
    /// The control held, if any.
    pub fn control(&self) -> Option<Control> {
        match self {
            Grasp::Free => None,
            Grasp::Holding { control, .. } => Some(*control),
        }
    }
}

/// The gear lever as sensed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeverReading {
    /// Select angle α, rad (knob to the left positive).
    pub select_rad: f64,
    /// Shift angle β, rad (forward positive).
    pub shift_rad: f64,
    /// The gear engaged.
    pub gear: Gear,
}

/// The handbrake as sensed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandbrakeReading {
    /// The lever's angle from rest, rad.
    pub angle_rad: f64,
    /// Whether it is on (holds the car).
    pub on: bool,
    /// Whether the release button is held in.
    pub button_pressed: bool,
}

/// Every control's sensed position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlReading {
    /// The wheel's angle, rad, positive left, unwrapped over turns.
    pub wheel_angle_rad: f64,
    /// Accelerator, brake and clutch travel, fractions of full travel.
    pub travel: [f64; 3],
    /// The gear lever.
    pub lever: LeverReading,
    /// The stalk's angle, rad (up, for left, positive).
    pub stalk_angle_rad: f64,
    /// The stalk's detent, `None` between detents.
    pub stalk: Option<StalkPosition>,
    /// The handbrake.
    pub handbrake: HandbrakeReading,
}

impl ControlReading {
    /// A pedal's travel (0 for a control that is not a pedal).
    pub fn travel(&self, control: Control) -> f64 {
        pedal_index(control).map_or(0.0, |i| self.travel[i])
    }
}

/// The car as sensed, on a plant that drives one: what the execution modules correct their
/// motions by (a clutch let up against the engine's speed), in the grammar's place.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CarReading {
    /// Speed along the car, m/s (positive forward).
    pub speed_mps: f64,
    /// The engine's speed, rpm (0 stalled).
    pub engine_rpm: f64,
    /// The speed its idle controller holds, rpm.
    pub idle_rpm: f64,
    /// Below this speed it stalls, rpm.
    pub stall_rpm: f64,
    /// The clutch pedal's travel where the clutch begins to carry torque (its bite point) and
    /// where it carries all it can (its engaged end), fractions of full travel: what a driver
    /// learns of a car's clutch.
    pub clutch_bite_travel: f64,
    /// See `clutch_bite_travel`.
    pub clutch_engaged_travel: f64,
    /// Where the car is across its road: the offset of its centre from the right lane's centre,
    /// m (positive to the left), as a driver sees it against the lane lines.
    pub lateral_offset_m: f64,
    /// Its heading to the road, rad (positive to the left).
    pub heading_rad: f64,
    /// Its yaw rate, rad/s (positive to the left): with the speed, the lateral acceleration
    /// it has now (the steering's effect lags the wheel by the tyres' build-up).
    pub yaw_rate_rad_s: f64,
    /// The road's lane width, m (lane centres lie at whole multiples of it from the right
    /// lane's).
    pub lane_width_m: f64,
    /// The steering wheel's angle per road-wheel angle, and the wheelbase, m: how the wheel
    /// turns the car (a driver's feel for the car's steering).
    pub steering_ratio: f64,
    /// See `steering_ratio`.
    pub wheelbase_m: f64,
}

/// A reference in a control's own space, for the limb that holds it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ControlReference {
    /// A pedal's travel, fraction of full travel.
    Travel(f64),
    /// The gear lever's (select, shift) angles, rad.
    Lever {
        /// Select angle α.
        select_rad: f64,
        /// Shift angle β.
        shift_rad: f64,
    },
    /// The stalk's angle, rad.
    Stalk(f64),
    /// The handbrake's angle, rad, with the release button held in or not.
    Handbrake {
        /// The lever's angle from rest.
        angle_rad: f64,
        /// Whether the button is held in.
        button: bool,
    },
}

/// What a limb is told to do; it keeps doing it until told otherwise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LimbCommand {
    /// Go to a point with a velocity (the trajectory's, for tracking).
    Point {
        /// Where, car frame, m.
        position: Vec3,
        /// At what velocity, m/s.
        velocity: Vec3,
    },
    /// Take the held control to a position in its own space.
    Control(ControlReference),
}

/// Why a grasp cannot be asked for.
#[derive(Clone, Debug, PartialEq)]
pub enum GraspRefusal {
    /// The limb holds something already.
    AlreadyHolding(Control),
    /// The control has no such point for this limb.
    NoSuchPoint,
}

/// Something that happened while the plant advanced.
#[derive(Clone, Debug, PartialEq)]
pub enum PlantEvent {
    /// A grasp asked for took hold.
    Capture {
        /// The limb.
        limb: Limb,
        /// What it holds now.
        control: Control,
    },
    /// A grasp let go without being told to (pulled too far from its point).
    Slip {
        /// The limb.
        limb: Limb,
        /// What it held.
        control: Control,
        /// How far the limb was from its grip point when it slipped, m.
        distance_m: f64,
    },
    /// The car's engine stalled (a plant that simulates the car): it stays stalled, so the
    /// run cannot drive on.
    EngineStall {
        /// The car's speed when it stalled, m/s.
        car_speed_mps: f64,
    },
    /// The simulation went unstable: the run cannot go on.
    Instability {
        /// What went wrong, in words.
        what: String,
    },
}

/// How close an execution module must bring a limb or a control to its goal for the action to
/// count as done: a plant's own precision. The kinematic plant is exact, so its tolerances are
/// tight (the defaults); a simulated robot, whose motors sag and whose mechanisms have
/// friction and detents, gives wider ones (issue 10's acceptance: a press ±0.03 of its travel,
/// a turn ±1°).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// How near its retreat point a released limb must be to count as clear, m.
    pub clear_m: f64,
    /// How near its goal a pressed pedal must be, fraction of full travel.
    pub travel: f64,
    /// How near its goal a turned wheel must be, rad.
    pub wheel_rad: f64,
    /// How near its goal the handbrake's angle must be, rad.
    pub handbrake_rad: f64,
}

impl Default for Tolerances {
    /// The kinematic plant's: 2 mm, 0.01 of travel, 0.5°, 0.02 rad.
    fn default() -> Tolerances {
        Tolerances {
            clear_m: 0.002,
            travel: 0.01,
            wheel_rad: 0.5f64.to_radians(),
            handbrake_rad: 0.02,
        }
    }
}

/// The robot in its cockpit, as the execution modules drive it.
///
/// It provides no method: every plant says each of its figures, and a layer over a plant
/// ([`Layered`], [`PlantLayer`]) passes every call on, so none can fall back to a default
/// instead of the plant's own value.
pub trait Plant {
    /// How close the execution modules must come to their goals on this plant
    /// ([`Tolerances::default`] on an ideal one).
    fn tolerances(&self) -> Tolerances;

    /// The force a hand may push a held lever, stalk or handbrake with, N: above it, the
    /// motion's reference waits where it is (see the execution modules) rather than drag the
    /// hand on until its grip slips. Unbounded (`f64::INFINITY`) on a plant that cannot slip.
    fn push_force_limit_n(&self) -> f64;

    /// Simulated time, s.
    fn time_s(&self) -> f64;

    /// The cockpit's geometry: where grab points are.
    fn geometry(&self) -> &CockpitGeometry;

    /// A limb's sensed state.
    fn limb(&self, limb: Limb) -> LimbState;

    /// A limb's speed and acceleration limits.
    fn limits(&self, limb: Limb) -> LimbLimits;

    /// A hand's limits while it turns the rim it holds: the wheel carries and steadies it, so a
    /// plant may allow more than for a free hand (whose targets it moves no faster than it can
    /// settle them); the free limits on a plant that makes no difference.
    fn turning_limits(&self, limb: Limb) -> LimbLimits;

    /// What a limb holds.
    fn grasp(&self, limb: Limb) -> Grasp;

    /// The force a limb exerts on what it holds (a grip's pull, a foot's push), N.
    fn contact_force_n(&self, limb: Limb) -> f64;

    /// The internal force between two hands holding the rim, N, the largest over the last
    /// advance (the force that turns no wheel and only squeezes or pulls it); `None` unless
    /// two hands held the rim, or on a plant without forces.
    fn squeeze_force_n(&self) -> Option<f64>;

    /// Every control's position.
    fn controls(&self) -> ControlReading;

    /// The car, if the plant drives one (`None`: the car frame only moves as told).
    fn car(&self) -> Option<CarReading>;

    /// Where a grab point of a control is now and how a limb comes onto it; `None` if the
    /// control has no such point.
    fn grab_site(&self, control: Control, grip: &Grip) -> Option<GrabSite>;

    /// Tells a limb what to do from now on.
    fn command(&mut self, limb: Limb, command: LimbCommand);

    /// Closes a limb on a grab point: it takes hold (a [`PlantEvent::Capture`]) on the first
    /// advance that finds it within the capture tolerance of the point, and keeps trying until
    /// then or until [`Plant::release`].
    fn request_grasp(
        &mut self,
        limb: Limb,
        control: Control,
        grip: &Grip,
    ) -> Result<(), GraspRefusal>;

    /// Opens a limb: it lets go of what it holds (and stops trying to grasp).
    fn release(&mut self, limb: Limb);

    /// Advances by `dt_s` seconds; returns what happened.
    fn advance(&mut self, dt_s: f64) -> Vec<PlantEvent>;
}
