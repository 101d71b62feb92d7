//! An event terminal (`BRK`, `FIN`): a barrier between what comes before and after it, no
//! limb, no motion. The executor keeps the barrier; the module finishes at once.

/// A running event.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Event;
