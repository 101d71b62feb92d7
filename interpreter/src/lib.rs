//! The interpreter layer of chauffeur: what terminals do, when, and whether they may.
//!
//! - [`action`]: what a terminal does — limbs, controls, motions —, the types the model, the
//!   scheduler and the plant share;
//! - [`binding`]: reading a bindings file into them, every field checked, against a grammar
//!   system;
//! - [`task`]: what each planner command intends (where it leaves the wheel, a lane change,
//!   parking), read from the bindings file's `[[task]]` tables;
//! - [`diagnostic`]: the codes of what can be wrong in a bindings file (`G040`–`G048`);
//! - [`load`]: a system with its bindings, in one call, every diagnostic with its file;
//! - [`schedule`](mod@schedule): packing a reaction's terminals into ticks with synchronized groups
//!   (docs/design.md §1.3);
//! - [`model`]: the discrete cockpit model that referees every terminal;
//! - [`referee`]: bindings + model, fed one reaction at a time;
//! - [`verify`](mod@verify): exhaustive exploration of a system against the model, bounded in states and
//!   memory;
//! - [`plant`]: the [`Plant`] trait the execution drives (sense, command, grasp, advance) and
//!   [`KinematicPlant`], an ideal kinematic cockpit for tests;
//! - [`exec`]: one execution module per action kind, the plan of a task stream and the
//!   executor (tick or async timing) that runs it on a plant and compares it with the model.
//!
//! The interpreter parses no grammar (it takes a loaded [`System`](chauffeur_grammar::system::System)
//! and its typed terminals, [`SystemTerminal`](chauffeur_grammar::system::SystemTerminal)) and
//! reaches no physics: a physical plant comes in through [`Plant`], implemented outside.

#![warn(missing_docs)]

pub mod action;
pub mod binding;
pub mod diagnostic;
pub mod exec;
pub mod load;
pub mod model;
pub mod plant;
pub mod referee;
pub mod schedule;
pub mod task;
pub mod verify;

pub use action::{
    Act, Action, Binding, Control, Gate, Gear, Grip, HandbrakeMove, LeverMove, Limb, PedalMove,
    StalkPosition,
};
pub use binding::{load_bindings, BindingSet};
pub use exec::{execute, ExecConfig, ExecReport, Fault, FaultKind, Plan, PlannedTask, Timing};
pub use load::{bindings_of, load_system, LoadErrors, LoadedSystem};
pub use model::{CockpitModel, ModelConfig, RimGrip, Violation, ViolationKind};
pub use plant::{KinematicConfig, KinematicPlant, Plant};
pub use referee::Referee;
pub use schedule::{schedule, SyncGroup, Tick};
pub use task::{CarIntent, Side, TaskIntent, WheelIntent};
pub use verify::{verify, Bound, Finding, Path, Refusal, Report, VerifyConfig, VerifyError};
