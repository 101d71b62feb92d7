//! The controller cycle's work, counted: the deterministic side of the cycle-time budget
//! (issue 10: one syntactic cycle within 10 ms in the paper; we count work, never assert wall
//! time). Per control period: the grammar system's reactions and what they emitted, the units
//! scheduled, the executor's passes, modules started and stepped and comparisons, and the
//! executor's calls into the plant (reads and commands, through [`CountingPlant`]).
//!
//! Not here: wall-clock timing (the summary's `controller_cycle_*_us`, from `run.rs`, and the
//! criterion bench `harness/benches/controller_cycle.rs`).

use chauffeur_interpreter::action::{Control, Grip, Limb};
use chauffeur_interpreter::exec::executor::StepWork;
use chauffeur_interpreter::plant::{
    CockpitGeometry, ControlReading, GrabSite, Grasp, GraspRefusal, LimbCommand, LimbLimits,
    LimbState, Plant, PlantEvent, Tolerances,
};
use serde::Serialize;
use std::cell::Cell;

/// One control period's work (or, in the summary, each field's largest over the periods).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct CycleWork {
    /// Reactions of the grammar system (a command that arrived, or the end of input).
    pub reactions: usize,
    /// Components those reactions dispatched to (their dispatch steps).
    pub components_dispatched: usize,
    /// Terminals they emitted.
    pub terminals_emitted: usize,
    /// Units scheduled into the plan.
    pub units_scheduled: usize,
    /// The executor's passes over its units at this instant.
    pub executor_rounds: usize,
    /// Execution modules started.
    pub modules_started: usize,
    /// Execution modules stepped.
    pub modules_stepped: usize,
    /// Model-against-plant comparisons.
    pub comparisons: usize,
    /// The executor's (and its modules') reads of the plant: time, geometry, limb states and
    /// limits, grasps, contact forces, control readings, grab sites.
    pub plant_reads: usize,
    /// Its commands to the plant: limb commands, grasps asked for, releases.
    pub plant_commands: usize,
}

impl CycleWork {
    /// Adds what one executor step did.
    pub fn add_step(&mut self, step: StepWork) {
        self.executor_rounds += step.rounds;
        self.modules_started += step.modules_started;
        self.modules_stepped += step.modules_stepped;
        self.comparisons += step.comparisons;
    }

    /// Each field the larger of its own and `other`'s.
    pub fn max_each(&mut self, other: &CycleWork) {
        let CycleWork {
            reactions,
            components_dispatched,
            terminals_emitted,
            units_scheduled,
            executor_rounds,
            modules_started,
            modules_stepped,
            comparisons,
            plant_reads,
            plant_commands,
        } = *other;
        self.reactions = self.reactions.max(reactions);
        self.components_dispatched = self.components_dispatched.max(components_dispatched);
        self.terminals_emitted = self.terminals_emitted.max(terminals_emitted);
        self.units_scheduled = self.units_scheduled.max(units_scheduled);
        self.executor_rounds = self.executor_rounds.max(executor_rounds);
        self.modules_started = self.modules_started.max(modules_started);
        self.modules_stepped = self.modules_stepped.max(modules_stepped);
        self.comparisons = self.comparisons.max(comparisons);
        self.plant_reads = self.plant_reads.max(plant_reads);
        self.plant_commands = self.plant_commands.max(plant_commands);
    }
}

/// A plant that counts the calls made to it, then passes them on.
pub struct CountingPlant<'p, P: Plant + ?Sized> {
    inner: &'p mut P,
    reads: Cell<usize>,
    commands: usize,
}

impl<'p, P: Plant + ?Sized> CountingPlant<'p, P> {
    /// Counts from zero the calls to `inner`.
    pub fn new(inner: &'p mut P) -> CountingPlant<'p, P> {
        CountingPlant {
            inner,
            reads: Cell::new(0),
            commands: 0,
        }
    }

    /// Reads so far.
    pub fn reads(&self) -> usize {
        self.reads.get()
    }

    /// Commands so far.
    pub fn commands(&self) -> usize {
        self.commands
    }

    fn read(&self) {
        self.reads.set(self.reads.get() + 1);
    }
}

impl<P: Plant + ?Sized> Plant for CountingPlant<'_, P> {
    // Every method forwards, the provided ones too: a default here would replace the plant's
    // own (the physics plant's tolerances and turning limits).
    fn tolerances(&self) -> Tolerances {
        self.read();
        self.inner.tolerances()
    }

    fn turning_limits(&self, limb: Limb) -> LimbLimits {
        self.read();
        self.inner.turning_limits(limb)
    }

    fn squeeze_force_n(&self) -> Option<f64> {
        self.read();
        self.inner.squeeze_force_n()
    }

    fn push_force_limit_n(&self) -> f64 {
        self.read();
        self.inner.push_force_limit_n()
    }

    fn time_s(&self) -> f64 {
        self.read();
        self.inner.time_s()
    }

    fn geometry(&self) -> &CockpitGeometry {
        self.read();
        self.inner.geometry()
    }

    fn limb(&self, limb: Limb) -> LimbState {
        self.read();
        self.inner.limb(limb)
    }

    fn limits(&self, limb: Limb) -> LimbLimits {
        self.read();
        self.inner.limits(limb)
    }

    fn grasp(&self, limb: Limb) -> Grasp {
        self.read();
        self.inner.grasp(limb)
    }

    fn contact_force_n(&self, limb: Limb) -> f64 {
        self.read();
        self.inner.contact_force_n(limb)
    }

    fn controls(&self) -> ControlReading {
        self.read();
        self.inner.controls()
    }

    fn grab_site(&self, control: Control, grip: &Grip) -> Option<GrabSite> {
        self.read();
        self.inner.grab_site(control, grip)
    }

    fn command(&mut self, limb: Limb, command: LimbCommand) {
        self.commands += 1;
        self.inner.command(limb, command);
    }

    fn request_grasp(
        &mut self,
        limb: Limb,
        control: Control,
        grip: &Grip,
    ) -> Result<(), GraspRefusal> {
        self.commands += 1;
        self.inner.request_grasp(limb, control, grip)
    }

    fn release(&mut self, limb: Limb) {
        self.commands += 1;
        self.inner.release(limb);
    }

    fn advance(&mut self, dt_s: f64) -> Vec<PlantEvent> {
        self.inner.advance(dt_s)
    }
}
