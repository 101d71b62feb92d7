//! The interpreter layer of chauffeur: what terminals do, when, and whether they may.
//!
//! - [`binding`]: terminal bindings (limb, control, action, duration), loaded and checked
//!   against a grammar system;
//! - [`schedule`]: packing a reaction's terminals into ticks with synchronized groups
//!   (SPEC §1.3);
//! - [`model`]: the discrete cockpit model that referees every terminal;
//! - [`referee`]: bindings + model, fed one reaction at a time;
//! - [`verify`]: exhaustive exploration of a system against the model.
//!
//! The interpreter parses no grammar (it takes a loaded [`System`](chauffeur_grammar::system::System)
//! and qualified terminal names) and reaches no physics: the plant comes in through a trait in a
//! later issue.

#![warn(missing_docs)]

pub mod binding;
pub mod model;
pub mod referee;
pub mod schedule;
pub mod verify;

pub use binding::{load_bindings, Action, Binding, BindingSet, Control, Limb};
pub use model::{CockpitModel, ModelConfig, Violation, ViolationKind};
pub use referee::Referee;
pub use schedule::{schedule, SyncGroup, Tick};
pub use verify::{verify, Finding, Path, Report, VerifyConfig};
