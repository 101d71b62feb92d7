//! Which side of the robot, and which limb: what the world's commands and readings take and
//! its errors name.

/// A side of the robot, as its driver sees it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Side {
    /// The left side (the left hand starts at 9 o'clock; the left foot works the clutch).
    Left,
    /// The right side (the right hand starts at 3 o'clock; the right foot works the accelerator
    /// and the brake).
    Right,
}

impl Side {
    /// Both sides, left first: the order of every per-side list of the world.
    pub const ALL: [Side; 2] = [Side::Left, Side::Right];

    /// `"left"` or `"right"`: as the robot's link and joint names spell it.
    pub fn as_str(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }

    /// Position in [`Side::ALL`].
    pub(crate) fn index(self) -> usize {
        self as usize
    }
}

impl std::fmt::Display for Side {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A limb of the robot, as the world's errors name it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Limb {
    /// The left hand.
    LeftHand,
    /// The right hand.
    RightHand,
    /// The left foot (the clutch).
    LeftFoot,
    /// The right foot (the accelerator and the brake).
    RightFoot,
}

impl Limb {
    /// The hand on `side`.
    pub fn hand(side: Side) -> Limb {
        match side {
            Side::Left => Limb::LeftHand,
            Side::Right => Limb::RightHand,
        }
    }

    /// The foot on `side`.
    pub fn foot(side: Side) -> Limb {
        match side {
            Side::Left => Limb::LeftFoot,
            Side::Right => Limb::RightFoot,
        }
    }

    /// Its side.
    pub fn side(self) -> Side {
        match self {
            Limb::LeftHand | Limb::LeftFoot => Side::Left,
            Limb::RightHand | Limb::RightFoot => Side::Right,
        }
    }

    /// `"left hand"`, `"right foot"`: as messages name it.
    pub fn as_str(self) -> &'static str {
        match self {
            Limb::LeftHand => "left hand",
            Limb::RightHand => "right hand",
            Limb::LeftFoot => "left foot",
            Limb::RightFoot => "right foot",
        }
    }
}

impl std::fmt::Display for Limb {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}
