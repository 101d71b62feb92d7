//! What a plant says of its shape at a control period, for the trace's 3D view: the robot's
//! joints (name, angle, speed, effort, as ROS 2 `sensor_msgs/JointState` has them) and the
//! poses of frames in the car frame (the robot's links, each control's moving part).
//!
//! A plant gives what it has ([`crate::trace::TracedPlant::pose`]): the kinematic plant has no
//! robot, so it gives the limbs' end points and the wheel ([`limb_and_wheel_frames`]); the
//! physics plant gives every URDF link (in its URDF parent's frame) and each mechanism's body.
//!
//! Not here: how a pose is written (`mcap_file.rs`).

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

/// One frame's pose in its parent frame.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameSample {
    /// The frame's name: a URDF link's, or a control's moving part (`steering_wheel`,
    /// `accelerator_pedal`, …), or a limb's end point (`left_hand`, …).
    pub name: String,
    /// The frame it is given in: a robot link's parent link (as the URDF's joints chain them,
    /// which is how a URDF viewer builds its tree), or `None` for [`CAR_FRAME`].
    pub parent: Option<String>,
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

/// A rotation applied to a vector.
fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let [x, y, z, w] = q;
    // v + 2w(u × v) + 2u × (u × v), u the quaternion's vector part.
    let u = [x, y, z];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let t = cross(u, v).map(|c| 2.0 * c);
    let ut = cross(u, t);
    [
        v[0] + w * t[0] + ut[0],
        v[1] + w * t[1] + ut[1],
        v[2] + w * t[2] + ut[2],
    ]
}

/// The product `a · b` of two rotations.
fn multiply(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    let [ax, ay, az, aw] = a;
    let [bx, by, bz, bw] = b;
    [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ]
}

/// A child's pose `(translation, rotation)` in its parent's frame, both given in a common
/// frame: `parent⁻¹ · child`.
pub fn relative_pose(
    parent: ([f64; 3], [f64; 4]),
    child: ([f64; 3], [f64; 4]),
) -> ([f64; 3], [f64; 4]) {
    let (pp, pq) = parent;
    let (cp, cq) = child;
    let inverse = [-pq[0], -pq[1], -pq[2], pq[3]];
    let offset = [cp[0] - pp[0], cp[1] - pp[1], cp[2] - pp[2]];
    (rotate(inverse, offset), multiply(inverse, cq))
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
            parent: None,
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
        parent: None,
        translation_m: [centre.x, centre.y, centre.z],
        rotation_xyzw: axis_angle_xyzw(axis, plant.controls().wheel_angle_rad),
    });
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn a_relative_pose_composes_back_to_the_child() {
        // Parent: 1 m along x, turned 90° about z; child: at (1, 1, 0), turned 180° about z.
        let parent = (
            [1.0, 0.0, 0.0],
            axis_angle_xyzw([0.0, 0.0, 1.0], std::f64::consts::FRAC_PI_2),
        );
        let child = (
            [1.0, 1.0, 0.0],
            axis_angle_xyzw([0.0, 0.0, 1.0], std::f64::consts::PI),
        );
        let (t, q) = relative_pose(parent, child);
        // In the parent's frame the child is 1 m along its x (the world's y), turned 90°.
        for (a, b) in t.iter().zip([1.0, 0.0, 0.0]) {
            assert!((a - b).abs() < 1e-12, "{t:?}");
        }
        let expected = axis_angle_xyzw([0.0, 0.0, 1.0], std::f64::consts::FRAC_PI_2);
        for (a, b) in q.iter().zip(expected) {
            assert!((a - b).abs() < 1e-12, "{q:?}");
        }
        // parent · relative = child.
        let back = rotate(parent.1, t);
        for (i, b) in back.iter().enumerate() {
            assert!((b + parent.0[i] - child.0[i]).abs() < 1e-12);
        }
    }

    #[test]
    fn a_half_turn_about_z_is_the_quaternion_z() {
        let q = axis_angle_xyzw([0.0, 0.0, 1.0], std::f64::consts::PI);
        assert!(q[0].abs() < 1e-12 && q[1].abs() < 1e-12);
        assert!((q[2] - 1.0).abs() < 1e-12 && q[3].abs() < 1e-12);
    }
}
