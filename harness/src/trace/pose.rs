//! What a plant says of its shape at a control period, for the trace's 3D view: the robot's
//! joints (name, angle, speed, effort, as ROS 2 `sensor_msgs/JointState` has them) and the
//! poses of frames in the car frame (the robot's links, each control's moving part).
//!
//! A plant gives what it has ([`crate::trace::TracedPlant::pose`]): the kinematic plant has no
//! robot, so it gives the limbs' end points and the wheel ([`limb_and_wheel_frames`]); the
//! physics plant gives every link body and mechanism body of its world.
//!
//! Not here: how a pose is written (`mcap.rs`).

use chauffeur_interpreter::action::Limb;
use chauffeur_interpreter::plant::Plant;

/// The name of the frame every pose is given in: the car's (x forward, y left, z up).
pub const CAR_FRAME: &str = "car";

/// One joint's state.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSample {
    /// The URDF joint's name.
    pub name: String,
    /// Its angle, rad.
    pub position_rad: f64,
    /// Its speed, rad/s.
    pub velocity_rad_s: f64,
    /// The torque it exerts, N·m; `None` where the plant does not know it.
    pub effort_nm: Option<f64>,
}

/// One frame's pose in [`CAR_FRAME`].
#[derive(Clone, Debug, PartialEq)]
pub struct FrameSample {
    /// The frame's name: a URDF link's, or a control's moving part (`steering_wheel`,
    /// `accelerator_pedal`, …), or a limb's end point (`left_hand`, …).
    pub name: String,
    /// Its origin, m.
    pub translation_m: [f64; 3],
    /// Its orientation, a unit quaternion `[x, y, z, w]`.
    pub rotation_xyzw: [f64; 4],
}

/// A plant's shape at one instant.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlantPose {
    /// The robot's actuated joints, in the plant's order (none without a robot).
    pub joints: Vec<JointSample>,
    /// The frames, in the plant's order (the same at every period).
    pub frames: Vec<FrameSample>,
}

impl PlantPose {
    /// Empties both lists, keeping their memory.
    pub fn clear(&mut self) {
        self.joints.clear();
        self.frames.clear();
    }
}

/// The identity rotation.
pub const IDENTITY_XYZW: [f64; 4] = [0.0, 0.0, 0.0, 1.0];

/// A rotation of `angle_rad` about the unit `axis`, as `[x, y, z, w]`.
pub fn axis_angle_xyzw(axis: [f64; 3], angle_rad: f64) -> [f64; 4] {
    let (s, c) = (angle_rad / 2.0).sin_cos();
    [axis[0] * s, axis[1] * s, axis[2] * s, c]
}

/// What every plant has through the [`Plant`] interface: each limb's end point (named by the
/// limb, no orientation: the interface has none) and the steering wheel turned by its angle
/// about its column (the column tilted back by `column_tilt_rad` from the car's x axis, as
/// the cockpit file has it).
pub fn limb_and_wheel_frames<P: Plant + ?Sized>(plant: &P, frames: &mut Vec<FrameSample>) {
    for limb in Limb::ALL {
        let p = plant.limb(limb).position;
        frames.push(FrameSample {
            name: limb.as_str().to_string(),
            translation_m: [p.x, p.y, p.z],
            rotation_xyzw: IDENTITY_XYZW,
        });
    }
    let geometry = plant.geometry();
    let centre = geometry.wheel_centre;
    // The column points from the wheel toward the driver (−x), tilted up by the column tilt:
    // the wheel's angle (positive left, counter-clockwise as the driver sees it) turns about it.
    let tilt = geometry.column_tilt_rad;
    let axis = [-tilt.cos(), 0.0, tilt.sin()];
    frames.push(FrameSample {
        name: "steering_wheel".to_string(),
        translation_m: [centre.x, centre.y, centre.z],
        rotation_xyzw: axis_angle_xyzw(axis, plant.controls().wheel_angle_rad),
    });
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn a_half_turn_about_z_is_the_quaternion_z() {
        let q = axis_angle_xyzw([0.0, 0.0, 1.0], std::f64::consts::PI);
        assert!(q[0].abs() < 1e-12 && q[1].abs() < 1e-12);
        assert!((q[2] - 1.0).abs() < 1e-12 && q[3].abs() < 1e-12);
    }
}
