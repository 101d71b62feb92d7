//! Execution: what turns a discrete schedule into motion on a [`Plant`](crate::plant::Plant).
//!
//! - [`trajectory`]: quintic / minimum-jerk trajectories and the shortest duration a distance
//!   allows under a limb's limits;
//! - one module per action kind, each a small state machine started on the plant's *sensed*
//!   state and stepped once per control period: [`grab`], [`release`], [`turn`] (a synchronized
//!   group on one wheel-angle reference), [`press`], [`lever`] (along the H pattern), [`stalk`],
//!   [`handbrake`] (button and ratchet), [`hold`], [`event`]; [`module`] dispatches them;
//! - [`plan`]: the discrete schedule of a stream of tasks cut into units, with the model's
//!   expectation after every tick and the partial order the async timing keeps;
//! - [`executor`](mod@executor): runs a plan in tick or async timing, a control period at a
//!   time, tasks added as they arrive, and compares the plant with the model;
//! - [`fault`]: what can go wrong, typed, naming its action and task by [`id`].
//!
//! A motion's duration: the binding's `duration_s` is the nominal value the discrete schedule
//! (and the model's time-based rules) uses; the limits give the shortest the limb can do it
//! in. The executed duration is the longer of the two (docs/bindings-file.md says why).
//!
//! Corrections the grammar never sees: a turn whose hand slips regrabs and resumes ([`turn`]),
//! a press whose foot loses the pad comes back onto it and presses on ([`press`]); a slip
//! anywhere else is a fault. On a plant that senses a car, a clutch let up follows the
//! engine ([`press`]) and a lane change's turns follow the car's place on the road
//! ([`lane`]). Not here: anything of physics.

pub mod event;
pub mod executor;
pub mod fault;
pub mod grab;
pub mod handbrake;
pub mod hold;
pub mod id;
pub mod lane;
pub mod lever;
pub mod module;
pub mod plan;
pub mod press;
pub mod release;
pub mod stalk;
pub mod trajectory;
pub mod turn;

pub use executor::{
    execute, ExecConfig, ExecConfigError, ExecReport, ExecutedUnit, Executor, Progress, Timing,
    TurnFigures,
};
pub use fault::{Fault, FaultKind, FaultSite, Mismatch};
pub use id::{ActionId, TaskId};
pub use module::{Module, Status};
pub use plan::{Emitted, Origin, Plan, PlannedTask, PlannedTick, Unit};
