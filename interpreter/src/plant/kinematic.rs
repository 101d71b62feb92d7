//! An ideal kinematic plant: limbs are points that go to their targets within their speed
//! limits, and every mechanism follows the limb that holds it within the mechanism's own
//! constraints — the discrete model's controls made continuous. No force, no dynamics, no
//! noise: fast and exact, for property tests and for checking the execution logic without
//! Rapier.
//!
//! - A limb moves straight toward its target, at most `max_speed_mps × dt` per advance.
//! - The wheel turns to the mean of the angles its holding hands imply (each hand's angle on
//!   the rim less its grip's offset), within the lock; the accelerator, brake and clutch
//!   travel to where their foot puts the pad (0..1) and spring back to 0 when it leaves;
//!   the gear lever follows its hand along the H pattern only (across the gates only within
//!   the neutral plane, along a gate only from within it) and stays where it is left; the
//!   stalk follows its hand within its end detents and snaps to the nearest detent when let
//!   go; the handbrake follows its hand over its travel, its ratchet catching it on the way
//!   down unless the release button is held in, and falls to the pawl when let go.
//! - A held limb sits on its grip point (the mechanism stops it); when its command pulls it
//!   further than `slip_distance_m` from the point (a lever against a wall, two hands pulling
//!   the wheel apart) the grip slips. The "contact force" is a virtual spring on that
//!   distance.
//! - Not modelled: the reverse lock-out (a force), pedal and grip forces, friction, collision
//!   between limbs and controls.

use super::{
    pedal_index, CarReading, CockpitGeometry, ControlReading, ControlReference, GrabSite, Grasp,
    GraspRefusal, HandbrakeReading, LeverReading, LimbCommand, LimbLimits, LimbState, Plant,
    PlantEvent, Tolerances, Vec3,
};
use crate::action::{Control, Grip, Limb, StalkPosition};
use std::f64::consts::TAU;

/// The kinematic plant's parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct KinematicConfig {
    /// Where the controls are.
    pub geometry: CockpitGeometry,
    /// Each limb's limits, in [`Limb::ALL`] order.
    pub limits: [LimbLimits; 4],
    /// Each limb's rest point, in [`Limb::ALL`] order: where it starts.
    pub rest: [Vec3; 4],
    /// How near its point a closing limb must be to take hold, m.
    pub capture_tolerance_m: f64,
    /// How far a held limb may be pulled from its grip point before the grip slips, m.
    pub slip_distance_m: f64,
    /// The virtual spring between a held limb's command and its grip point, N/m.
    pub grip_stiffness_n_per_m: f64,
}

/// A hand's limits: 0.5 m/s and 3 m/s². REEM-C's shoulder joints turn at up to 2.7 and
/// 3.66 rad/s, the elbow and upper-arm rotation at 4.58 rad/s and the wrist at 1.76 rad/s
/// (`/work/shared/reference/reemc-kinematics.md`, joint table, from PAL's
/// `joint_limits.yaml`); with about 0.5 m from shoulder to grasping frame the shoulder alone
/// gives some 1.35 m/s. 0.5 m/s keeps every joint well inside its limit in any posture the
/// cockpit asks for; the acceleration is a choice of the same prudence.
pub const HAND_LIMITS: LimbLimits = LimbLimits {
    max_speed_mps: 0.5,
    max_accel_mps2: 3.0,
};

/// A foot's limits: 0.4 m/s and 2 m/s². The knee turns at up to 3.225 rad/s and the ankle
/// pitch at 2.44 rad/s (same source), 0.3 m of shank and 0.117 m from ankle to sole: about
/// 1 m/s at the sole from the knee alone; a pedal is pressed slower than that.
pub const FOOT_LIMITS: LimbLimits = LimbLimits {
    max_speed_mps: 0.4,
    max_accel_mps2: 2.0,
};

impl Default for KinematicConfig {
    fn default() -> KinematicConfig {
        KinematicConfig {
            geometry: CockpitGeometry::default(),
            limits: [HAND_LIMITS, HAND_LIMITS, FOOT_LIMITS, FOOT_LIMITS],
            // Hands over the thighs, the feet on the floor just behind the clutch and between
            // the accelerator and the brake (the pads at rest are 0.47 m forward, 0.52 m down).
            rest: [
                Vec3::new(0.25, 0.20, 0.05),
                Vec3::new(0.25, -0.20, 0.05),
                Vec3::new(0.40, 0.22, -0.55),
                Vec3::new(0.40, -0.07, -0.55),
            ],
            capture_tolerance_m: 0.01,
            slip_distance_m: 0.03,
            grip_stiffness_n_per_m: 2000.0,
        }
    }
}

#[derive(Clone, Debug)]
struct Body {
    state: LimbState,
    command: LimbCommand,
    grasp: Grasp,
    pending: Option<(Control, Grip)>,
    /// How far the command pulls the limb from its grip point, m.
    strain_m: f64,
}

/// The ideal kinematic plant (see the module's documentation).
#[derive(Clone, Debug)]
pub struct KinematicPlant {
    config: KinematicConfig,
    time_s: f64,
    bodies: [Body; 4],
    wheel_rad: f64,
    travel: [f64; 3],
    select_rad: f64,
    shift_rad: f64,
    stalk_rad: f64,
    handbrake_rad: f64,
    /// The highest tooth the pawl holds, rad.
    ratchet_rad: f64,
    button: bool,
}

impl KinematicPlant {
    /// Parked as the discrete model starts: limbs at rest and free, wheel straight, pedals
    /// up, lever in neutral in the 3-4 gate, stalk off, handbrake fully on.
    pub fn new(config: KinematicConfig) -> KinematicPlant {
        let bodies = config.rest.map(|position| Body {
            state: LimbState {
                position,
                ..LimbState::default()
            },
            command: LimbCommand::Point {
                position,
                velocity: Vec3::ZERO,
            },
            grasp: Grasp::Free,
            pending: None,
            strain_m: 0.0,
        });
        let travel = config.geometry.handbrake_travel_rad;
        KinematicPlant {
            time_s: 0.0,
            bodies,
            wheel_rad: 0.0,
            travel: [0.0; 3],
            select_rad: 0.0,
            shift_rad: 0.0,
            stalk_rad: 0.0,
            handbrake_rad: travel,
            ratchet_rad: travel,
            button: false,
            config,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &KinematicConfig {
        &self.config
    }

    /// Where the point a limb holds is now.
    fn grip_point(&self, control: Control, rim_offset_rad: Option<f64>) -> Vec3 {
        let g = &self.config.geometry;
        match control {
            Control::Wheel => g.rim_point(rim_offset_rad.unwrap_or(0.0) + self.wheel_rad),
            Control::Accelerator | Control::Brake | Control::Clutch => {
                let pedal = pedal_index(control).unwrap_or(0);
                g.pad(pedal, self.travel[pedal])
            }
            Control::GearLever => g.knob(self.select_rad, self.shift_rad),
            Control::Stalk => g.stalk_tip(self.stalk_rad),
            Control::Handbrake => g.handbrake_grip(self.handbrake_rad),
        }
    }

    /// Where a limb is sent: its point, or the held control's point at the reference.
    fn target_of(&self, body: &Body) -> Vec3 {
        let g = &self.config.geometry;
        let held = body.grasp.control();
        match (body.command, held) {
            (LimbCommand::Point { position, .. }, _) => position,
            (LimbCommand::Control(ControlReference::Travel(travel)), Some(control)) => {
                match pedal_index(control) {
                    Some(pedal) => g.pad(pedal, travel.clamp(0.0, 1.0)),
                    None => body.state.position,
                }
            }
            (
                LimbCommand::Control(ControlReference::Lever {
                    select_rad,
                    shift_rad,
                }),
                Some(Control::GearLever),
            ) => g.knob(select_rad, shift_rad),
            (LimbCommand::Control(ControlReference::Stalk(angle)), Some(Control::Stalk)) => {
                g.stalk_tip(angle)
            }
            (
                LimbCommand::Control(ControlReference::Handbrake { angle_rad, .. }),
                Some(Control::Handbrake),
            ) => g.handbrake_grip(angle_rad),
            // A reference for a control the limb does not hold: it stays where it is.
            (LimbCommand::Control(_), _) => body.state.position,
        }
    }

    fn holder(&self, control: Control) -> Option<usize> {
        self.bodies
            .iter()
            .position(|b| b.grasp.control() == Some(control))
    }

    /// The lever's position after its hand pulls it toward (α, β): along the H pattern only.
    fn constrain_lever(&self, select: f64, shift: f64) -> (f64, f64) {
        let g = &self.config.geometry;
        let (a, b) = (g.gate_angle_rad, g.shift_angle_rad);
        let (plane, width) = (g.neutral_plane_rad(), g.gate_width_rad());
        let mut select = select.clamp(-a - width, a + width);
        let mut shift = shift.clamp(-b, b);
        if self.shift_rad.abs() > plane {
            // In a gate, out of the neutral plane: across is a wall.
            let centre = g.gate_angle(g.nearest_gate(self.select_rad));
            select = select.clamp(centre - width, centre + width);
        } else if shift.abs() > plane {
            // Leaving the neutral plane: only into a gate.
            let centre = g.gate_angle(g.nearest_gate(select));
            if (select - centre).abs() > width {
                shift = shift.clamp(-plane, plane);
            }
        }
        (select, shift)
    }

    fn move_limbs(&mut self, dt_s: f64) {
        for i in 0..4 {
            let target = self.target_of(&self.bodies[i]);
            let limit = self.config.limits[i].max_speed_mps * dt_s;
            let body = &mut self.bodies[i];
            let step = target - body.state.position;
            let length = step.norm();
            let moved = if length > limit && length > 0.0 {
                step * (limit / length)
            } else {
                step
            };
            body.state.position = body.state.position + moved;
        }
    }

    fn capture(&mut self, events: &mut Vec<PlantEvent>) {
        for (i, limb) in Limb::ALL.into_iter().enumerate() {
            let Some((control, grip)) = self.bodies[i].pending.clone() else {
                continue;
            };
            let Some(site) = self.grab_site(control, &grip) else {
                continue;
            };
            if self.bodies[i].state.position.distance(site.position)
                <= self.config.capture_tolerance_m
            {
                let rim_offset_rad = match (control, grip.rim_angle_deg) {
                    (Control::Wheel, Some(deg)) => Some(deg.to_radians() - self.wheel_rad),
                    _ => None,
                };
                let body = &mut self.bodies[i];
                body.pending = None;
                body.grasp = Grasp::Holding {
                    control,
                    point: grip.point,
                    rim_offset_rad,
                };
                events.push(PlantEvent::Capture { limb, control });
            }
        }
    }

    fn follow(&mut self) {
        let g = self.config.geometry.clone();
        // The wheel: the mean of the angles its hands imply.
        let mut sum = 0.0;
        let mut n = 0.0;
        for body in &self.bodies {
            if let Grasp::Holding {
                control: Control::Wheel,
                rim_offset_rad: Some(offset),
                ..
            } = body.grasp
            {
                let raw = g.rim_angle_of(body.state.position) - offset;
                sum += raw + TAU * ((self.wheel_rad - raw) / TAU).round();
                n += 1.0;
            }
        }
        if n > 0.0 {
            self.wheel_rad = (sum / n).clamp(-g.wheel_lock_rad, g.wheel_lock_rad);
        }
        for control in [Control::Accelerator, Control::Brake, Control::Clutch] {
            let pedal = pedal_index(control).unwrap_or(0);
            self.travel[pedal] = match self.holder(control) {
                Some(i) => g
                    .travel_of(pedal, self.bodies[i].state.position)
                    .clamp(0.0, 1.0),
                None => 0.0,
            };
        }
        if let Some(i) = self.holder(Control::GearLever) {
            let (select, shift) = g.lever_angles_of(self.bodies[i].state.position);
            (self.select_rad, self.shift_rad) = self.constrain_lever(select, shift);
        }
        let d = g.stalk_detent_rad;
        self.stalk_rad = match self.holder(Control::Stalk) {
            Some(i) => g.stalk_angle_of(self.bodies[i].state.position).clamp(-d, d),
            None => (self.stalk_rad / d).round().clamp(-1.0, 1.0) * d,
        };
        let tooth = g.handbrake_tooth_rad;
        let latch = |angle: f64| (angle / tooth + 1e-9).floor() * tooth;
        match self.holder(Control::Handbrake) {
            Some(i) => {
                let wanted = g
                    .handbrake_angle_of(self.bodies[i].state.position)
                    .clamp(0.0, g.handbrake_travel_rad);
                self.button = matches!(
                    self.bodies[i].command,
                    LimbCommand::Control(ControlReference::Handbrake { button: true, .. })
                );
                if self.button {
                    self.handbrake_rad = wanted;
                    self.ratchet_rad = 0.0;
                } else {
                    self.handbrake_rad = wanted.max(self.ratchet_rad);
                    self.ratchet_rad = self.ratchet_rad.max(latch(self.handbrake_rad));
                }
            }
            None => {
                self.button = false;
                self.handbrake_rad = self.ratchet_rad;
            }
        }
    }

    /// Holds every grasping limb on its grip point (the mechanism stops it); a limb pulled
    /// too far slips.
    fn hold_on(&mut self, events: &mut Vec<PlantEvent>) {
        for (i, limb) in Limb::ALL.into_iter().enumerate() {
            let Grasp::Holding {
                control,
                rim_offset_rad,
                ..
            } = self.bodies[i].grasp
            else {
                self.bodies[i].strain_m = 0.0;
                continue;
            };
            let point = self.grip_point(control, rim_offset_rad);
            let body = &mut self.bodies[i];
            let strain = body.state.position.distance(point);
            if strain > self.config.slip_distance_m {
                body.grasp = Grasp::Free;
                body.strain_m = 0.0;
                events.push(PlantEvent::Slip {
                    limb,
                    control,
                    distance_m: strain,
                });
            } else {
                body.strain_m = strain;
                body.state.position = point;
            }
        }
    }
}

impl Plant for KinematicPlant {
    fn tolerances(&self) -> Tolerances {
        // An ideal plant: the model's own tolerances.
        Tolerances::default()
    }

    fn push_force_limit_n(&self) -> f64 {
        // No grip to slip.
        f64::INFINITY
    }

    fn turning_limits(&self, limb: Limb) -> LimbLimits {
        self.limits(limb)
    }

    fn squeeze_force_n(&self) -> Option<f64> {
        // No forces.
        None
    }

    fn time_s(&self) -> f64 {
        self.time_s
    }

    fn geometry(&self) -> &CockpitGeometry {
        &self.config.geometry
    }

    fn limb(&self, limb: Limb) -> LimbState {
        self.bodies[limb.index()].state
    }

    fn limits(&self, limb: Limb) -> LimbLimits {
        self.config.limits[limb.index()]
    }

    fn grasp(&self, limb: Limb) -> Grasp {
        self.bodies[limb.index()].grasp.clone()
    }

    fn contact_force_n(&self, limb: Limb) -> f64 {
        self.bodies[limb.index()].strain_m * self.config.grip_stiffness_n_per_m
    }

    /// It drives no car (a layer over it may: the harness's `KinematicCar`).
    fn car(&self) -> Option<CarReading> {
        None
    }

    fn controls(&self) -> ControlReading {
        let g = &self.config.geometry;
        let d = g.stalk_detent_rad;
        let stalk = [
            StalkPosition::Left,
            StalkPosition::Off,
            StalkPosition::Right,
        ]
        .into_iter()
        .find(|&p| (self.stalk_rad - g.stalk_angle(p)).abs() <= 0.25 * d);
        ControlReading {
            wheel_angle_rad: self.wheel_rad,
            travel: self.travel,
            lever: LeverReading {
                select_rad: self.select_rad,
                shift_rad: self.shift_rad,
                gear: g.gear_at(self.select_rad, self.shift_rad),
            },
            stalk_angle_rad: self.stalk_rad,
            stalk,
            handbrake: HandbrakeReading {
                angle_rad: self.handbrake_rad,
                on: g.handbrake_on_at(self.handbrake_rad),
                button_pressed: self.button,
            },
        }
    }

    fn grab_site(&self, control: Control, grip: &Grip) -> Option<GrabSite> {
        let g = &self.config.geometry;
        let down = Vec3::new(0.0, 0.0, -1.0);
        Some(match control {
            Control::Wheel => GrabSite {
                position: g.rim_point(grip.rim_angle_deg?.to_radians()),
                approach: -g.column_axis(),
            },
            Control::Accelerator | Control::Brake | Control::Clutch => {
                let pedal = pedal_index(control)?;
                GrabSite {
                    position: g.pad(pedal, self.travel[pedal]),
                    approach: g.pad_press_direction(pedal, self.travel[pedal]),
                }
            }
            Control::GearLever => GrabSite {
                position: g.knob(self.select_rad, self.shift_rad),
                approach: down,
            },
            Control::Stalk => GrabSite {
                position: g.stalk_tip(self.stalk_rad),
                approach: Vec3::new(1.0, 0.0, 0.0),
            },
            Control::Handbrake => GrabSite {
                position: g.handbrake_grip(self.handbrake_rad),
                approach: down,
            },
        })
    }

    fn command(&mut self, limb: Limb, command: LimbCommand) {
        self.bodies[limb.index()].command = command;
    }

    fn request_grasp(
        &mut self,
        limb: Limb,
        control: Control,
        grip: &Grip,
    ) -> Result<(), GraspRefusal> {
        if let Some(held) = self.bodies[limb.index()].grasp.control() {
            return Err(GraspRefusal::AlreadyHolding(held));
        }
        if !limb.can_work(control) || self.grab_site(control, grip).is_none() {
            return Err(GraspRefusal::NoSuchPoint);
        }
        self.bodies[limb.index()].pending = Some((control, grip.clone()));
        Ok(())
    }

    fn release(&mut self, limb: Limb) {
        let body = &mut self.bodies[limb.index()];
        body.grasp = Grasp::Free;
        body.pending = None;
        body.strain_m = 0.0;
        // What a released control does (a pedal springs back, the stalk drops into its
        // detent, the handbrake onto its pawl) it does at once.
        self.follow();
    }

    fn advance(&mut self, dt_s: f64) -> Vec<PlantEvent> {
        let mut events = Vec::new();
        if !(dt_s.is_finite() && dt_s > 0.0) {
            events.push(PlantEvent::Instability {
                what: format!("advance by {dt_s} s: expected a positive finite step"),
            });
            return events;
        }
        let before: [LimbState; 4] = self.bodies.clone().map(|b| b.state);
        self.move_limbs(dt_s);
        self.capture(&mut events);
        self.follow();
        self.hold_on(&mut events);
        for (body, old) in self.bodies.iter_mut().zip(before) {
            let velocity = (body.state.position - old.position) * (1.0 / dt_s);
            body.state.acceleration = (velocity - old.velocity) * (1.0 / dt_s);
            body.state.velocity = velocity;
        }
        self.time_s += dt_s;
        events
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn geometry_round_trips_every_control_coordinate() {
        let g = CockpitGeometry::default();
        for phi in [-3.0, -1.2, 0.0, 0.7, 2.9] {
            assert!((g.rim_angle_of(g.rim_point(phi)) - phi).abs() < 1e-12);
            assert!((g.rim_point(phi).distance(g.wheel_centre) - g.rim_radius_m).abs() < 1e-12);
        }
        for travel in [0.0, 0.3, 1.0] {
            for pedal in 0..3 {
                assert!((g.travel_of(pedal, g.pad(pedal, travel)) - travel).abs() < 1e-12);
            }
        }
        let (a, b) = g.lever_angles_of(g.knob(0.2, -0.25));
        assert!((a - 0.2).abs() < 1e-12 && (b + 0.25).abs() < 1e-12);
        assert!((g.stalk_angle_of(g.stalk_tip(-0.2)) + 0.2).abs() < 1e-12);
        assert!((g.handbrake_angle_of(g.handbrake_grip(0.6)) - 0.6).abs() < 1e-12);
    }

    #[test]
    fn a_limb_moves_no_faster_than_its_limit() {
        let mut plant = KinematicPlant::new(KinematicConfig::default());
        let far = Vec3::new(1.0, 1.0, 1.0);
        let start = plant.limb(Limb::LeftHand).position;
        plant.command(
            Limb::LeftHand,
            LimbCommand::Point {
                position: far,
                velocity: Vec3::ZERO,
            },
        );
        plant.advance(0.01);
        let moved = plant.limb(Limb::LeftHand).position.distance(start);
        assert!((moved - HAND_LIMITS.max_speed_mps * 0.01).abs() < 1e-12);
    }

    #[test]
    fn the_lever_does_not_cross_the_gates_out_of_the_neutral_plane() {
        let mut plant = KinematicPlant::new(KinematicConfig::default());
        plant.select_rad = 0.0;
        plant.shift_rad = 0.25;
        // In third, pulled toward the 1-2 gate: held at the 3-4 gate's wall (a tenth of the
        // gate angle off its centre), still in gear.
        let (select, shift) = plant.constrain_lever(0.2, 0.25);
        assert!(
            (select - 0.02).abs() < 1e-12 && shift == 0.25,
            "{select} {shift}"
        );
        plant.shift_rad = 0.0;
        // In the neutral plane between two gates, pushed forward: held in the neutral plane.
        let (select, shift) = plant.constrain_lever(0.1, 0.25);
        assert!(
            select == 0.1 && (shift - 0.0625).abs() < 1e-12,
            "{select} {shift}"
        );
    }
}
