//! Layers over a plant: a [`PlantLayer`] changes or watches some of a plant's calls, and
//! [`Layered`] puts one over a plant. Every call the layer does not take goes to the inner
//! plant: the layer's defaults pass it on, so a layer states only what it changes.
//!
//! Why not wrappers that implement [`Plant`] by hand: each forwarded every method, and one that
//! forgot a method the trait provides got the trait's default instead of the inner plant's
//! value (it happened: a counting wrapper gave the physics plant the default tolerances). Here
//! [`Plant`] provides nothing, so the one forwarding impl — [`Layered`]'s, and the `&mut P`
//! one — must name every method, and a new method of [`Plant`] is a compile error until it
//! is added to [`PlantLayer`] with its pass-through default.

use super::{
    CarReading, CockpitGeometry, ControlReading, GrabSite, Grasp, GraspRefusal, LimbCommand,
    LimbLimits, LimbState, Plant, PlantEvent, Tolerances,
};
use crate::action::{Control, Grip, Limb};

/// What a layer does with each call to the plant under it; every default passes the call to
/// `inner` unchanged.
///
/// Two hooks see every call of a kind, whatever the method: [`PlantLayer::on_read`] before
/// each reading (every `&self` method), [`PlantLayer::on_command`] before each command
/// ([`Plant::command`], [`Plant::request_grasp`], [`Plant::release`]); [`Plant::advance`] is
/// neither. A layer that counts or records calls uses them, and so sees a method added later.
pub trait PlantLayer {
    /// Before each reading of the plant.
    fn on_read(&self) {}
    /// Before each command to the plant.
    fn on_command(&mut self) {}
    /// [`Plant::geometry`].
    fn geometry<'p>(&self, inner: &'p dyn Plant) -> &'p CockpitGeometry {
        inner.geometry()
    }
    /// [`Plant::tolerances`].
    fn tolerances(&self, inner: &dyn Plant) -> Tolerances {
        inner.tolerances()
    }
    /// [`Plant::push_force_limit_n`].
    fn push_force_limit_n(&self, inner: &dyn Plant) -> f64 {
        inner.push_force_limit_n()
    }
    /// [`Plant::time_s`].
    fn time_s(&self, inner: &dyn Plant) -> f64 {
        inner.time_s()
    }
    /// [`Plant::limb`].
    fn limb(&self, inner: &dyn Plant, limb: Limb) -> LimbState {
        inner.limb(limb)
    }
    /// [`Plant::limits`].
    fn limits(&self, inner: &dyn Plant, limb: Limb) -> LimbLimits {
        inner.limits(limb)
    }
    /// [`Plant::turning_limits`].
    fn turning_limits(&self, inner: &dyn Plant, limb: Limb) -> LimbLimits {
        inner.turning_limits(limb)
    }
    /// [`Plant::grasp`].
    fn grasp(&self, inner: &dyn Plant, limb: Limb) -> Grasp {
        inner.grasp(limb)
    }
    /// [`Plant::contact_force_n`].
    fn contact_force_n(&self, inner: &dyn Plant, limb: Limb) -> f64 {
        inner.contact_force_n(limb)
    }
    /// [`Plant::squeeze_force_n`].
    fn squeeze_force_n(&self, inner: &dyn Plant) -> Option<f64> {
        inner.squeeze_force_n()
    }
    /// [`Plant::controls`].
    fn controls(&self, inner: &dyn Plant) -> ControlReading {
        inner.controls()
    }
    /// [`Plant::car`].
    fn car(&self, inner: &dyn Plant) -> Option<CarReading> {
        inner.car()
    }
    /// [`Plant::grab_site`].
    fn grab_site(&self, inner: &dyn Plant, control: Control, grip: &Grip) -> Option<GrabSite> {
        inner.grab_site(control, grip)
    }
    /// [`Plant::command`].
    fn command(&mut self, inner: &mut dyn Plant, limb: Limb, command: LimbCommand) {
        inner.command(limb, command)
    }
    /// [`Plant::request_grasp`].
    fn request_grasp(
        &mut self,
        inner: &mut dyn Plant,
        limb: Limb,
        control: Control,
        grip: &Grip,
    ) -> Result<(), GraspRefusal> {
        inner.request_grasp(limb, control, grip)
    }
    /// [`Plant::release`].
    fn release(&mut self, inner: &mut dyn Plant, limb: Limb) {
        inner.release(limb)
    }
    /// [`Plant::advance`].
    fn advance(&mut self, inner: &mut dyn Plant, dt_s: f64) -> Vec<PlantEvent> {
        inner.advance(dt_s)
    }
}

/// A plant with a layer over it.
pub struct Layered<P, L> {
    /// The plant underneath.
    pub inner: P,
    /// What changes or watches its calls.
    pub layer: L,
}

impl<P: Plant, L: PlantLayer> Layered<P, L> {
    /// `layer` over `inner`.
    pub fn new(inner: P, layer: L) -> Layered<P, L> {
        Layered { inner, layer }
    }
}

impl<P: Plant, L: PlantLayer> Plant for Layered<P, L> {
    fn tolerances(&self) -> Tolerances {
        self.layer.on_read();
        self.layer.tolerances(&self.inner)
    }
    fn push_force_limit_n(&self) -> f64 {
        self.layer.on_read();
        self.layer.push_force_limit_n(&self.inner)
    }
    fn time_s(&self) -> f64 {
        self.layer.on_read();
        self.layer.time_s(&self.inner)
    }
    fn geometry(&self) -> &CockpitGeometry {
        self.layer.on_read();
        self.layer.geometry(&self.inner)
    }
    fn limb(&self, limb: Limb) -> LimbState {
        self.layer.on_read();
        self.layer.limb(&self.inner, limb)
    }
    fn limits(&self, limb: Limb) -> LimbLimits {
        self.layer.on_read();
        self.layer.limits(&self.inner, limb)
    }
    fn turning_limits(&self, limb: Limb) -> LimbLimits {
        self.layer.on_read();
        self.layer.turning_limits(&self.inner, limb)
    }
    fn grasp(&self, limb: Limb) -> Grasp {
        self.layer.on_read();
        self.layer.grasp(&self.inner, limb)
    }
    fn contact_force_n(&self, limb: Limb) -> f64 {
        self.layer.on_read();
        self.layer.contact_force_n(&self.inner, limb)
    }
    fn squeeze_force_n(&self) -> Option<f64> {
        self.layer.on_read();
        self.layer.squeeze_force_n(&self.inner)
    }
    fn controls(&self) -> ControlReading {
        self.layer.on_read();
        self.layer.controls(&self.inner)
    }
    fn car(&self) -> Option<CarReading> {
        self.layer.on_read();
        self.layer.car(&self.inner)
    }
    fn grab_site(&self, control: Control, grip: &Grip) -> Option<GrabSite> {
        self.layer.on_read();
        self.layer.grab_site(&self.inner, control, grip)
    }
    fn command(&mut self, limb: Limb, command: LimbCommand) {
        self.layer.on_command();
        self.layer.command(&mut self.inner, limb, command)
    }
    fn request_grasp(
        &mut self,
        limb: Limb,
        control: Control,
        grip: &Grip,
    ) -> Result<(), GraspRefusal> {
        self.layer.on_command();
        self.layer
            .request_grasp(&mut self.inner, limb, control, grip)
    }
    fn release(&mut self, limb: Limb) {
        self.layer.on_command();
        self.layer.release(&mut self.inner, limb)
    }
    fn advance(&mut self, dt_s: f64) -> Vec<PlantEvent> {
        self.layer.advance(&mut self.inner, dt_s)
    }
}

/// A borrowed plant is a plant: so a layer can go over one that someone else owns.
impl<P: Plant + ?Sized> Plant for &mut P {
    fn tolerances(&self) -> Tolerances {
        (**self).tolerances()
    }
    fn push_force_limit_n(&self) -> f64 {
        (**self).push_force_limit_n()
    }
    fn time_s(&self) -> f64 {
        (**self).time_s()
    }
    fn geometry(&self) -> &CockpitGeometry {
        (**self).geometry()
    }
    fn limb(&self, limb: Limb) -> LimbState {
        (**self).limb(limb)
    }
    fn limits(&self, limb: Limb) -> LimbLimits {
        (**self).limits(limb)
    }
    fn turning_limits(&self, limb: Limb) -> LimbLimits {
        (**self).turning_limits(limb)
    }
    fn grasp(&self, limb: Limb) -> Grasp {
        (**self).grasp(limb)
    }
    fn contact_force_n(&self, limb: Limb) -> f64 {
        (**self).contact_force_n(limb)
    }
    fn squeeze_force_n(&self) -> Option<f64> {
        (**self).squeeze_force_n()
    }
    fn controls(&self) -> ControlReading {
        (**self).controls()
    }
    fn car(&self) -> Option<CarReading> {
        (**self).car()
    }
    fn grab_site(&self, control: Control, grip: &Grip) -> Option<GrabSite> {
        (**self).grab_site(control, grip)
    }
    fn command(&mut self, limb: Limb, command: LimbCommand) {
        (**self).command(limb, command)
    }
    fn request_grasp(
        &mut self,
        limb: Limb,
        control: Control,
        grip: &Grip,
    ) -> Result<(), GraspRefusal> {
        (**self).request_grasp(limb, control, grip)
    }
    fn release(&mut self, limb: Limb) {
        (**self).release(limb)
    }
    fn advance(&mut self, dt_s: f64) -> Vec<PlantEvent> {
        (**self).advance(dt_s)
    }
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::plant::{KinematicConfig, KinematicPlant};
    use std::cell::Cell;

    /// A plant whose figures differ from every ideal default.
    struct Stiff;

    impl PlantLayer for Stiff {
        fn push_force_limit_n(&self, _inner: &dyn Plant) -> f64 {
            100.0
        }
        fn squeeze_force_n(&self, _inner: &dyn Plant) -> Option<f64> {
            Some(7.0)
        }
        fn tolerances(&self, inner: &dyn Plant) -> Tolerances {
            Tolerances {
                travel: 0.5,
                ..inner.tolerances()
            }
        }
    }

    /// Counts what passes through.
    #[derive(Default)]
    struct Count {
        reads: Cell<usize>,
        commands: usize,
    }

    impl PlantLayer for Count {
        fn on_read(&self) {
            self.reads.set(self.reads.get() + 1);
        }
        fn on_command(&mut self) {
            self.commands += 1;
        }
    }

    #[test]
    fn a_layer_over_a_layer_passes_on_the_plants_own_figures_and_sees_every_call() {
        let stiff = Layered::new(KinematicPlant::new(KinematicConfig::default()), Stiff);
        let mut counted = Layered::new(stiff, Count::default());
        // What the inner layer says, not the ideal plant's defaults.
        assert_eq!(counted.push_force_limit_n(), 100.0);
        assert_eq!(counted.squeeze_force_n(), Some(7.0));
        assert_eq!(counted.tolerances().travel, 0.5);
        let limits = counted.limits(Limb::LeftHand);
        assert_eq!(counted.turning_limits(Limb::LeftHand), limits);
        let _ = (counted.time_s(), counted.geometry(), counted.controls());
        let _ = (counted.limb(Limb::LeftHand), counted.grasp(Limb::LeftHand));
        let _ = counted.contact_force_n(Limb::LeftHand);
        assert_eq!(counted.layer.reads.get(), 11);
        counted.release(Limb::LeftHand);
        counted.advance(0.01);
        assert_eq!(counted.layer.commands, 1, "an advance is no command");
        assert!((counted.time_s() - 0.01).abs() < 1e-12);
    }
}
