//! The mechanisms' handles a hand can hold besides the rim: the gear lever's knob, the stalk's
//! tip and the handbrake's grip. [`SeatedWorld::grasp_handle`] takes one with the rim's kind of
//! grasp (a closed ball joint from the palm to the handle, broken by the same slip rule), so
//! that moving the hand moves the mechanism; [`SeatedWorld::held`] says what a hand holds;
//! [`SeatedWorld::set_handbrake_button`] holds the handbrake's release button in. And what the
//! mechanisms read: the lever's angles and gear, the stalk's angle and detent, the handbrake's
//! angle, whether it is on, its button.
//!
//! Not here: the rim's grasp and the hands' motion (`hands.rs`), or where a hand should go to
//! shift a gear (a plant or a test decides; the mechanisms' torques are in
//! [`crate::cockpit`]).

use super::error::{GraspError, GraspErrorKind, GRAB_CAPTURE_M};
use super::hands::{Grasp, GraspedOn};
use super::{to_na, SeatedWorld, Side};
use crate::cockpit::{Gear, Handbrake, Stalk};
use rapier3d::na::Vector3 as NaVector;
use rapier3d::prelude::*;

/// A mechanism's handle a hand can hold (the wheel's rim is held through
/// [`SeatedWorld::grasp`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Handle {
    /// The gear lever's knob: `length_m` up the lever from its ball pivot.
    LeverKnob,
    /// The turn-signal stalk's tip: [`Stalk::LENGTH_M`] from its hinge, to the left at off.
    StalkTip,
    /// The middle of the handbrake's grip: [`Handbrake::LENGTH_M`] from its hinge, forward
    /// when lowered.
    HandbrakeGrip,
}

impl Handle {
    /// Every handle.
    pub const ALL: [Handle; 3] = [Handle::LeverKnob, Handle::StalkTip, Handle::HandbrakeGrip];

    /// As messages name it: `"gear lever's knob"`, `"turn-signal stalk's tip"`,
    /// `"handbrake's grip"`.
    pub fn name(self) -> &'static str {
        match self {
            Handle::LeverKnob => "gear lever's knob",
            Handle::StalkTip => "turn-signal stalk's tip",
            Handle::HandbrakeGrip => "handbrake's grip",
        }
    }
}

impl std::fmt::Display for Handle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What a hand holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Held {
    /// A point of the rim, rad from the top as the driver sees it now, positive left.
    Rim {
        /// The rim point's angle, rad.
        rim_angle_rad: f64,
    },
    /// A mechanism's handle.
    Handle(Handle),
}

impl std::fmt::Display for Held {
    /// `"the rim at 90.0°"`, `"the gear lever's knob"`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Held::Rim { rim_angle_rad } => {
                write!(f, "the rim at {:.1}°", rim_angle_rad.to_degrees())
            }
            Held::Handle(handle) => write!(f, "the {handle}"),
        }
    }
}

/// The stalk's detent nearest its angle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StalkDetent {
    /// Down: signalling right.
    Right,
    /// The middle: no signal.
    Off,
    /// Up: signalling left.
    Left,
}

impl SeatedWorld {
    /// The body a handle is on.
    fn handle_body(&self, handle: Handle) -> RigidBodyHandle {
        match handle {
            Handle::LeverKnob => self.lever.body(),
            Handle::StalkTip => self.stalk.body(),
            Handle::HandbrakeGrip => self.handbrake.body(),
        }
    }

    /// The handle's point in its body's frame, m: each mechanism's body has its origin at its
    /// pivot and its rest orientation the car's, so these are the handles' offsets at rest
    /// (the lever upright, the stalk at off pointing left, the handbrake lowered pointing
    /// forward; as `interpreter::plant::geometry` places them).
    fn handle_local(&self, handle: Handle) -> Vector {
        match handle {
            Handle::LeverKnob => Vector::new(0.0, 0.0, self.cockpit.gear_lever.length_m as Real),
            Handle::StalkTip => Vector::new(0.0, Stalk::LENGTH_M as Real, 0.0),
            Handle::HandbrakeGrip => Vector::new(Handbrake::LENGTH_M as Real, 0.0, 0.0),
        }
    }

    /// The handle's point now, car frame, m (knob centre, stalk tip, handbrake grip): its
    /// body's pose applied to its offset, in Rapier's `f32`.
    pub fn handle_point(&self, handle: Handle) -> NaVector<f64> {
        let body = &self.world.bodies[self.handle_body(handle)];
        to_na(body.position().transform_point(self.handle_local(handle)))
    }

    /// Grasps a handle with the hand on `side`: the rim's kind of grasp, a ball joint from the
    /// palm to the handle's point, made closed (the palm's anchor is where the handle is now;
    /// see [`SeatedWorld::grasp`]), broken by the same slip rule (reported by
    /// [`SeatedWorld::step`] with the handle). The hand keeps its task-space target: send it
    /// where the handle should go.
    ///
    /// Refused, naming the hand, the handle, its point and the gap, if the grasping point is
    /// farther from the handle than the capture tolerance ([`GRAB_CAPTURE_M`]); refused if the
    /// hand already holds something, or if the other hand holds this handle.
    pub fn grasp_handle(&mut self, side: Side, handle: Handle) -> Result<(), GraspError> {
        let point = self.handle_point(handle);
        let gap_m = (self.grasping_point(side) - point).norm();
        let asked = Held::Handle(handle);
        let refuse = |kind| GraspError::new(side, kind, asked, point, gap_m);
        if let Some(holding) = self.held(side) {
            return Err(refuse(GraspErrorKind::AlreadyHolding).with_holding(holding));
        }
        if self.holder(handle).is_some() {
            return Err(refuse(GraspErrorKind::HeldByOther));
        }
        if gap_m > GRAB_CAPTURE_M {
            return Err(refuse(GraspErrorKind::TooFar));
        }
        let body = self.handle_body(handle);
        let joint = self.ball_joint_to(side, body, self.handle_local(handle), point, gap_m);
        let hand = &mut self.hands[side.index()];
        hand.set_grasp(Grasp::new(joint, GraspedOn::Handle(handle)));
        Ok(())
    }

    /// What the hand on `side` holds (`None`: nothing).
    pub fn held(&self, side: Side) -> Option<Held> {
        self.hand(side).grasped_on().map(|on| match on {
            GraspedOn::Rim { on_wheel_rad } => Held::Rim {
                rim_angle_rad: on_wheel_rad + self.wheel.angle_rad(),
            },
            GraspedOn::Handle(handle) => Held::Handle(handle),
        })
    }

    /// The hand that holds a handle, if one does.
    pub fn holder(&self, handle: Handle) -> Option<Side> {
        Side::ALL
            .into_iter()
            .find(|&side| self.hand(side).grasped_on() == Some(GraspedOn::Handle(handle)))
    }

    /// Holds the handbrake's release button in (`true`) or lets it out. Only a hand on the grip
    /// can hold it: with no hand there the button stays out (read it back with
    /// [`SeatedWorld::handbrake_button`]), and it springs out when the hand holding the grip
    /// lets go or slips. Held in, the ratchet lets the lever down (see
    /// [`Handbrake::apply`]).
    pub fn set_handbrake_button(&mut self, pressed: bool) {
        let held = self.holder(Handle::HandbrakeGrip).is_some();
        self.hold_handbrake_button(pressed && held);
    }

    /// Sets the button, here and in the mechanism.
    pub(super) fn hold_handbrake_button(&mut self, pressed: bool) {
        self.handbrake_button_in = pressed;
        self.handbrake.set_button(pressed);
    }

    /// Whether the handbrake's release button is held in.
    pub fn handbrake_button(&self) -> bool {
        self.handbrake_button_in
    }

    /// Puts a mechanism's body at rest at a rotation about its pivot, letting go of its handle
    /// first if a hand holds it.
    fn place(&mut self, handle: Handle, rotation: Rotation) {
        if let Some(side) = self.holder(handle) {
            self.release(side);
        }
        let body = self.handle_body(handle);
        let body = &mut self.world.bodies[body];
        body.set_rotation(rotation, true);
        body.set_linvel(Vector::ZERO, true);
        body.set_angvel(Vector::ZERO, true);
    }

    /// Puts the gear lever at rest at (select α, shift β), rad, each clamped to the lever's
    /// travel (its gate walls: 1.1 gate angles across, 1.15 shift angles along): a cockpit's
    /// starting state (a car parked in gear), and the geometry's tests. Not how a run moves
    /// it (a hand does, by [`SeatedWorld::grasp_handle`]); a hand holding the knob lets go.
    pub fn place_lever(&mut self, select_rad: f64, shift_rad: f64) {
        let lever = &self.cockpit.gear_lever;
        let (a, b) = (1.1 * lever.gate_angle_rad, 1.15 * lever.shift_angle_rad);
        let (select, shift) = (select_rad.clamp(-a, a), shift_rad.clamp(-b, b));
        // The knob's direction for those angles (they are read back as atan2(y, z) and
        // atan2(x, z)), reached by a swing from upright with no twist about the lever, which
        // its pivot locks.
        let knob = Vector::new(shift.tan() as Real, select.tan() as Real, 1.0).normalize();
        self.place(
            Handle::LeverKnob,
            Rotation::from_rotation_arc(Vector::Z, knob),
        );
    }

    /// Puts the stalk at rest at an angle from off, rad, positive up (left), clamped to its
    /// stops (1.25 detent angles each way); as [`SeatedWorld::place_lever`].
    pub fn place_stalk(&mut self, angle_rad: f64) {
        let stop = 1.25 * self.cockpit.stalk.detent_angle_rad;
        let angle = angle_rad.clamp(-stop, stop);
        self.place(
            Handle::StalkTip,
            Rotation::from_axis_angle(Vector::X, angle as Real),
        );
    }

    /// Puts the handbrake at rest at an angle up from lowered, rad, clamped to its travel (the
    /// ratchet takes the tooth below at the next step unless the button is in); as
    /// [`SeatedWorld::place_lever`].
    pub fn place_handbrake(&mut self, angle_rad: f64) {
        let angle = angle_rad.clamp(0.0, self.cockpit.handbrake.travel_rad);
        self.place(
            Handle::HandbrakeGrip,
            Rotation::from_axis_angle(Vector::NEG_Y, angle as Real),
        );
    }

    /// The gear lever's (select α, shift β) angles, rad: α positive with the knob to the left
    /// (the 1-2 gate at +gate angle), β positive forward (1, 3, 5).
    pub fn lever_angles(&self) -> (f64, f64) {
        self.lever.angles(&self.world)
    }

    /// The gear the lever engages (in gear beyond half the shift angle).
    pub fn gear(&self) -> Gear {
        self.lever.gear(&self.world)
    }

    /// The stalk's angle from off, rad, positive up (left).
    pub fn stalk_angle_rad(&self) -> f64 {
        self.stalk.angle_rad(&self.world)
    }

    /// The stalk's detent nearest its angle.
    pub fn stalk_detent(&self) -> StalkDetent {
        match self.stalk.detent(&self.world) {
            1 => StalkDetent::Left,
            -1 => StalkDetent::Right,
            _ => StalkDetent::Off,
        }
    }

    /// The handbrake's angle up from lowered, rad.
    pub fn handbrake_angle_rad(&self) -> f64 {
        self.handbrake.angle_rad(&self.world)
    }

    /// The tooth the handbrake's ratchet holds it at, rad (0 with the button in, or lowered).
    pub fn handbrake_ratchet_rad(&self) -> f64 {
        self.handbrake.ratchet_rad()
    }

    /// Whether the handbrake is on: at or above half its travel (as the interpreter's
    /// `CockpitGeometry::handbrake_on_at` counts it).
    pub fn handbrake_on(&self) -> bool {
        self.handbrake_angle_rad() >= 0.5 * self.cockpit.handbrake.travel_rad
    }
}
