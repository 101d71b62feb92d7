//! Where the cockpit's grab points are: the geometry a plant and the execution modules share.
//!
//! The numbers are the bundled compact car's (`scenarios/cockpit/compact_car.toml`, whose
//! fields `docs/cockpit-file.md` describes); the interpreter does not read cockpit files (it
//! does not depend on physics), so a plant built on another cockpit fills this struct from its
//! own configuration. The conventions are the physics layer's: the car frame (x forward, y
//! left, z up), the wheel angle positive to the left, the lever's select angle α positive
//! with the knob to the left (1-2 gate) and its shift angle β positive forward (1, 3, 5), the
//! stalk up for left, the handbrake's angle from its rest position up.
//!
//! This module only maps control positions to points and back; it moves nothing.

use super::Vec3;
use crate::action::{Control, Gate, Gear, StalkPosition};

/// The cockpit's geometry, SI units (metres, radians).
#[derive(Clone, Debug, PartialEq)]
pub struct CockpitGeometry {
    /// `wheel.centre_m`.
    pub wheel_centre: Vec3,
    /// `wheel.rim_radius_m`.
    pub rim_radius_m: f64,
    /// `wheel.column_tilt_deg`, in radians.
    pub column_tilt_rad: f64,
    /// `wheel.lock_turns`, as an angle each way, rad.
    pub wheel_lock_rad: f64,
    /// `pedals.*.pivot_m`, accelerator, brake, clutch.
    pub pedal_pivot: [Vec3; 3],
    /// `pedals.*.arm_length_m`.
    pub pedal_arm_m: f64,
    /// `pedals.*.arm_angle_rad`: the arm's slant at rest from hanging straight down.
    pub pedal_arm_angle_rad: f64,
    /// `pedals.*.travel_rad`, accelerator, brake, clutch.
    pub pedal_travel_rad: [f64; 3],
    /// `gear_lever.pivot_m`.
    pub lever_pivot: Vec3,
    /// `gear_lever.length_m`.
    pub lever_length_m: f64,
    /// `gear_lever.gate_angle_rad`.
    pub gate_angle_rad: f64,
    /// `gear_lever.shift_angle_rad`.
    pub shift_angle_rad: f64,
    /// `stalk.pivot_m`.
    pub stalk_pivot: Vec3,
    /// From the stalk's pivot to its tip, m (the physics layer's `Stalk::LENGTH_M`).
    pub stalk_length_m: f64,
    /// `stalk.detent_angle_rad`.
    pub stalk_detent_rad: f64,
    /// `handbrake.pivot_m`.
    pub handbrake_pivot: Vec3,
    /// From the handbrake's pivot to its grip, m (the physics layer's `Handbrake::LENGTH_M`).
    pub handbrake_length_m: f64,
    /// `handbrake.travel_rad`.
    pub handbrake_travel_rad: f64,
    /// `handbrake.tooth_rad`: the ratchet's pitch.
    pub handbrake_tooth_rad: f64,
}

impl Default for CockpitGeometry {
    /// The compact car (`scenarios/cockpit/compact_car.toml`).
    fn default() -> CockpitGeometry {
        CockpitGeometry {
            wheel_centre: Vec3::new(0.46, 0.0, 0.28),
            rim_radius_m: 0.185,
            column_tilt_rad: 25f64.to_radians(),
            wheel_lock_rad: 1.5 * std::f64::consts::TAU,
            pedal_pivot: [
                Vec3::new(0.626, -0.13, -0.36),
                Vec3::new(0.626, 0.0, -0.36),
                Vec3::new(0.626, 0.15, -0.36),
            ],
            pedal_arm_m: 0.22,
            pedal_arm_angle_rad: 0.771,
            pedal_travel_rad: [0.30, 0.25, 0.35],
            lever_pivot: Vec3::new(0.35, -0.25, -0.15),
            lever_length_m: 0.2,
            gate_angle_rad: 0.2,
            shift_angle_rad: 0.25,
            stalk_pivot: Vec3::new(0.40, 0.08, 0.30),
            stalk_length_m: 0.15,
            stalk_detent_rad: 0.2,
            handbrake_pivot: Vec3::new(0.10, -0.30, -0.05),
            handbrake_length_m: 0.3,
            handbrake_travel_rad: 0.7,
            handbrake_tooth_rad: 0.05,
        }
    }
}

/// A grab point as a limb approaches it: where it is and the direction of the last straight
/// move into it (unit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GrabSite {
    /// The point, car frame, m.
    pub position: Vec3,
    /// The direction a limb moves in along its last stretch to the point.
    pub approach: Vec3,
}

/// The index of a pedal among accelerator, brake and clutch.
pub fn pedal_index(control: Control) -> Option<usize> {
    match control {
        Control::Accelerator => Some(0),
        Control::Brake => Some(1),
        Control::Clutch => Some(2),
        _ => None,
    }
}

impl CockpitGeometry {
    /// The column axis, pointing toward the driver.
    pub fn column_axis(&self) -> Vec3 {
        Vec3::new(-self.column_tilt_rad.cos(), 0.0, self.column_tilt_rad.sin())
    }

    /// The wheel plane's "up" (12 o'clock as the driver sees it).
    fn wheel_up(&self) -> Vec3 {
        let axis = self.column_axis();
        let z = Vec3::new(0.0, 0.0, 1.0);
        (z - axis * z.dot(axis)).normalized()
    }

    /// The point of the rim at an angle as the driver sees it (0 = top, positive = left), rad.
    pub fn rim_point(&self, rim_angle_rad: f64) -> Vec3 {
        let left = Vec3::new(0.0, 1.0, 0.0);
        self.wheel_centre
            + (self.wheel_up() * rim_angle_rad.cos() + left * rim_angle_rad.sin())
                * self.rim_radius_m
    }

    /// The rim angle (as the driver sees it) of the point of the rim nearest `p`, in −π..π.
    pub fn rim_angle_of(&self, p: Vec3) -> f64 {
        let d = p - self.wheel_centre;
        d.y.atan2(d.dot(self.wheel_up()))
    }

    /// The velocity of a point held on the rim when the wheel turns at `rate` rad/s.
    pub fn rim_velocity(&self, rim_angle_rad: f64, rate_rad_s: f64) -> Vec3 {
        let left = Vec3::new(0.0, 1.0, 0.0);
        (self.wheel_up() * -rim_angle_rad.sin() + left * rim_angle_rad.cos())
            * (self.rim_radius_m * rate_rad_s)
    }

    /// The pad's slant from hanging straight down at a travel (fraction of full travel).
    fn pad_angle(&self, pedal: usize, travel: f64) -> f64 {
        self.pedal_arm_angle_rad - travel * self.pedal_travel_rad[pedal]
    }

    /// A pedal's pad at a travel (0 = up, 1 = fully down).
    pub fn pad(&self, pedal: usize, travel: f64) -> Vec3 {
        let angle = self.pad_angle(pedal, travel);
        self.pedal_pivot[pedal] + Vec3::new(-angle.sin(), 0.0, -angle.cos()) * self.pedal_arm_m
    }

    /// The travel at which the pad is nearest `p` (not clamped).
    pub fn travel_of(&self, pedal: usize, p: Vec3) -> f64 {
        let d = p - self.pedal_pivot[pedal];
        let angle = (-d.x).atan2(-d.z);
        (self.pedal_arm_angle_rad - angle) / self.pedal_travel_rad[pedal]
    }

    /// The direction the pad moves in as it is pressed: how a foot comes onto it.
    pub fn pad_press_direction(&self, pedal: usize, travel: f64) -> Vec3 {
        let angle = self.pad_angle(pedal, travel);
        Vec3::new(angle.cos(), 0.0, -angle.sin())
    }

    /// The select angle of a gate.
    pub fn gate_angle(&self, gate: Gate) -> f64 {
        match gate {
            Gate::OneTwo => self.gate_angle_rad,
            Gate::ThreeFour => 0.0,
            Gate::FiveReverse => -self.gate_angle_rad,
        }
    }

    /// The gate nearest a select angle.
    pub fn nearest_gate(&self, select_rad: f64) -> Gate {
        let a = self.gate_angle_rad;
        if select_rad > 0.5 * a {
            Gate::OneTwo
        } else if select_rad < -0.5 * a {
            Gate::FiveReverse
        } else {
            Gate::ThreeFour
        }
    }

    /// How far the neutral plane reaches along the shift, each way, rad: across the gates the
    /// lever moves only within it.
    pub fn neutral_plane_rad(&self) -> f64 {
        0.25 * self.shift_angle_rad
    }

    /// How far off a gate's select angle the lever may be and still be in it, rad.
    pub fn gate_width_rad(&self) -> f64 {
        0.1 * self.gate_angle_rad
    }

    /// The gear a lever position engages: in gear beyond half the shift angle, as the physics
    /// layer counts it.
    pub fn gear_at(&self, select_rad: f64, shift_rad: f64) -> Gear {
        if shift_rad.abs() < 0.5 * self.shift_angle_rad {
            return Gear::Neutral;
        }
        match (self.nearest_gate(select_rad), shift_rad > 0.0) {
            (Gate::OneTwo, true) => Gear::First,
            (Gate::OneTwo, false) => Gear::Second,
            (Gate::ThreeFour, true) => Gear::Third,
            (Gate::ThreeFour, false) => Gear::Fourth,
            (Gate::FiveReverse, true) => Gear::Fifth,
            (Gate::FiveReverse, false) => Gear::Reverse,
        }
    }

    /// The knob at (select α, shift β).
    pub fn knob(&self, select_rad: f64, shift_rad: f64) -> Vec3 {
        let k = Vec3::new(shift_rad.tan(), select_rad.tan(), 1.0).normalized();
        self.lever_pivot + k * self.lever_length_m
    }

    /// (select α, shift β) of the lever whose knob is nearest `p`.
    pub fn lever_angles_of(&self, p: Vec3) -> (f64, f64) {
        let d = p - self.lever_pivot;
        (d.y.atan2(d.z), d.x.atan2(d.z))
    }

    /// The stalk's angle at a detent.
    pub fn stalk_angle(&self, position: StalkPosition) -> f64 {
        match position {
            StalkPosition::Left => self.stalk_detent_rad,
            StalkPosition::Off => 0.0,
            StalkPosition::Right => -self.stalk_detent_rad,
        }
    }

    /// The stalk's tip at an angle (up, for left, positive).
    pub fn stalk_tip(&self, angle_rad: f64) -> Vec3 {
        self.stalk_pivot + Vec3::new(0.0, angle_rad.cos(), angle_rad.sin()) * self.stalk_length_m
    }

    /// The stalk's angle whose tip is nearest `p`.
    pub fn stalk_angle_of(&self, p: Vec3) -> f64 {
        let d = p - self.stalk_pivot;
        d.z.atan2(d.y)
    }

    /// The handbrake's grip at an angle from rest (up positive).
    pub fn handbrake_grip(&self, angle_rad: f64) -> Vec3 {
        self.handbrake_pivot
            + Vec3::new(angle_rad.cos(), 0.0, angle_rad.sin()) * self.handbrake_length_m
    }

    /// The handbrake's angle whose grip is nearest `p`.
    pub fn handbrake_angle_of(&self, p: Vec3) -> f64 {
        let d = p - self.handbrake_pivot;
        d.z.atan2(d.x)
    }

    /// Where the handbrake counts as on: above half its travel.
    pub fn handbrake_on_at(&self, angle_rad: f64) -> bool {
        angle_rad >= 0.5 * self.handbrake_travel_rad
    }
}
