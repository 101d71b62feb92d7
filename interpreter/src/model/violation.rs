//! What the model reports: a violation, by kind, with the terminal that caused it.

/// Kinds of violation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ViolationKind {
    /// A grab by a limb that already holds this control.
    AlreadyHolding,
    /// A grab by a limb that holds another control: one limb on two controls.
    LimbOnTwoControls,
    /// A motion or release by a limb that does not hold that control.
    NotHolding,
    /// A motion beyond the control's range: wheel lock, pedal travel, a lever gate not
    /// reachable from here, a stalk or handbrake position it cannot take.
    OutOfRange,
    /// Into or out of gear without the clutch fully pressed.
    GearWithoutClutch,
    /// A foot pressing one pedal while it is on another (accelerator and brake at once).
    PedalsSameFoot,
    /// Limbs on one control that do not move it together: a holder left out of the motion, or
    /// movers that disagree on the displacement.
    Unsynchronized,
    // The driving rules (docs/driving-rules.md has the table, with why a driver keeps each).
    /// The car moves during a tick in which no hand holds the wheel (a release counts at once,
    /// a grab once its tick is over).
    HandsOffWheel,
    /// The car stands after a tick and nothing holds it: no foot brake, no handbrake, no gear
    /// with the clutch up.
    CarNotHeld,
    /// The car moves off in a gear other than first or reverse.
    WrongGearToMoveOff,
    /// Reverse selected while moving forward, or a forward gear while moving backward.
    GearAgainstTravel,
    /// The handbrake on while the car moves.
    HandbrakeWhileMoving,
    /// The car stands in gear with the clutch up: the engine stalls.
    Stall,
    /// The foot brake and the accelerator pressed together.
    BrakeWithAccelerator,
    /// A foot on a pedal that is not its own (the left foot works the clutch, the right foot
    /// the accelerator and the brake), or two feet on one pedal.
    PedalFoot,
    /// The gear lever moves while the accelerator is pressed.
    ThrottleDuringShift,
    /// A lane change steers without the matching signal on for long enough.
    SteerWithoutSignal,
    /// A lane change ends with the signal still on.
    SignalLeftOn,
    /// A lane change whose steering is not an S-curve: none, the first steer away from the new
    /// lane, or an angle whose integral over the manoeuvre is not about zero (the car would end
    /// pointing off its lane).
    NotSCurve,
    /// A task ends with the wheel elsewhere than where the task means to leave it.
    WheelNotAsIntended,
    /// A task that must leave the car parked ends with it moving or the handbrake off.
    NotParked,
    /// A task ends with the car moving and the clutch partly down (riding the clutch).
    ClutchRiding,
    /// A task takes the lever out of gear while the car moves and leaves it in neutral
    /// (coasting: neutral belongs after the car has stopped).
    CoastingInNeutral,
}

impl ViolationKind {
    /// A stable snake_case name for reports.
    pub fn as_str(self) -> &'static str {
        match self {
            ViolationKind::AlreadyHolding => "already_holding",
            ViolationKind::LimbOnTwoControls => "limb_on_two_controls",
            ViolationKind::NotHolding => "not_holding",
            ViolationKind::OutOfRange => "out_of_range",
            ViolationKind::GearWithoutClutch => "gear_without_clutch",
            ViolationKind::PedalsSameFoot => "pedals_same_foot",
            ViolationKind::Unsynchronized => "unsynchronized",
            ViolationKind::HandsOffWheel => "hands_off_wheel",
            ViolationKind::CarNotHeld => "car_not_held",
            ViolationKind::WrongGearToMoveOff => "wrong_gear_to_move_off",
            ViolationKind::GearAgainstTravel => "gear_against_travel",
            ViolationKind::HandbrakeWhileMoving => "handbrake_while_moving",
            ViolationKind::Stall => "stall",
            ViolationKind::BrakeWithAccelerator => "brake_with_accelerator",
            ViolationKind::PedalFoot => "pedal_foot",
            ViolationKind::ThrottleDuringShift => "throttle_during_shift",
            ViolationKind::SteerWithoutSignal => "steer_without_signal",
            ViolationKind::SignalLeftOn => "signal_left_on",
            ViolationKind::NotSCurve => "not_s_curve",
            ViolationKind::WheelNotAsIntended => "wheel_not_as_intended",
            ViolationKind::NotParked => "not_parked",
            ViolationKind::ClutchRiding => "clutch_riding",
            ViolationKind::CoastingInNeutral => "coasting_in_neutral",
        }
    }

    /// Every kind, in declaration order.
    pub const ALL: [ViolationKind; 23] = [
        ViolationKind::AlreadyHolding,
        ViolationKind::LimbOnTwoControls,
        ViolationKind::NotHolding,
        ViolationKind::OutOfRange,
        ViolationKind::GearWithoutClutch,
        ViolationKind::PedalsSameFoot,
        ViolationKind::Unsynchronized,
        ViolationKind::HandsOffWheel,
        ViolationKind::CarNotHeld,
        ViolationKind::WrongGearToMoveOff,
        ViolationKind::GearAgainstTravel,
        ViolationKind::HandbrakeWhileMoving,
        ViolationKind::Stall,
        ViolationKind::BrakeWithAccelerator,
        ViolationKind::PedalFoot,
        ViolationKind::ThrottleDuringShift,
        ViolationKind::SteerWithoutSignal,
        ViolationKind::SignalLeftOn,
        ViolationKind::NotSCurve,
        ViolationKind::WheelNotAsIntended,
        ViolationKind::NotParked,
        ViolationKind::ClutchRiding,
        ViolationKind::CoastingInNeutral,
    ];
}

/// One reported violation.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Violation {
    /// What kind.
    pub kind: ViolationKind,
    /// The terminal that caused it (for a rule judged at a task's end, the task's last
    /// terminal).
    pub terminal: String,
    /// For a rule judged at a task's end, the planner command (`None` for a tick's violations
    /// and at end of input): two tasks that end on the same terminal are told apart.
    pub task: Option<String>,
    /// What happened, in words.
    pub message: String,
}
