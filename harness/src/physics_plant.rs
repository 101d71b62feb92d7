//! The physics plant: the interpreter's [`Plant`] on the Rapier [`SeatedWorld`] — REEM-C's
//! arms and legs, driven by their motors, working the cockpit's mechanisms through grasps and
//! contact, 2 ms physics steps ([`WorldConfig::closed_loop`]) under 100 Hz control.
//!
//! Each [`Plant::advance`] of a control period: the limbs' commands turned into the world's
//! (a hand's point or a control reference becomes a task-space target for the hand's IK, a
//! foot's point or a pedal travel the foot's), the world's controllers run once
//! ([`SeatedWorld::control_hands`], [`SeatedWorld::control_feet`]), the world stepped the
//! period's physics steps, grasps that broke reported as slips, the grasps asked for taken
//! where the limb has come within the capture tolerance, and the limbs' sensed states read
//! back (velocity and acceleration by differences over the period).
//!
//! What the plant keeps itself: the interpreter's view of each grasp (which control, which
//! point, the rim offset), since the world knows rim angles and handles, not grip names; and
//! the run's figures (the largest squeeze between the hands).
//!
//! Not here: what to do (the execution modules), the world's physics (the physics crate), and
//! the mapping of control positions to points, which is the interpreter's [`CockpitGeometry`]
//! filled from the same cockpit file (the harness's `geometry_agrees` test holds the two
//! together).

use chauffeur_interpreter::action::{Control, Gear, Grip, Limb, StalkPosition};
use chauffeur_interpreter::plant::{
    pedal_index, CockpitGeometry, ControlReading, ControlReference, GrabSite, Grasp, GraspRefusal,
    HandbrakeReading, LeverReading, LimbCommand, LimbLimits, LimbState, Plant, PlantEvent,
    Tolerances, Vec3,
};
use chauffeur_physics::cockpit::{CockpitConfig, Gear as PhysicsGear, PedalKind};
use chauffeur_physics::robot::Kinematics;
use chauffeur_physics::world::{
    HandTarget, Handle, SeatedWorld, Side, WorldConfig, WorldError, GRAB_CAPTURE_M,
};
use rapier3d::na::{Point3, Vector3 as NaVector};
use std::f64::consts::TAU;

/// A hand's limits as the execution modules plan with them: below the world's free-hand speed
/// (0.3 m/s, the speed its targets move at), so that a trajectory's target never runs ahead of
/// where the world sends the hand. REEM-C's arm joints turn at up to ~1.5–2 rad/s (URDF
/// velocity limits), about 1 m/s at the hand; the grasp-and-turn speeds a driver uses are far
/// lower.
pub const HAND_LIMITS: LimbLimits = LimbLimits {
    max_speed_mps: 0.25,
    max_accel_mps2: 1.5,
};

/// A hand's limits while it turns the rim: 1 m/s and 12 m/s², within REEM-C's arm (its URDF
/// gives the shoulder 2.7 rad/s, about 1.3 m/s at the hand); a 15° step of the 0.185 m rim
/// then takes 0.14 s at the least (≈105°/s on average).
pub const TURNING_LIMITS: LimbLimits = LimbLimits {
    max_speed_mps: 1.0,
    max_accel_mps2: 12.0,
};

/// A foot's limits: below the world's foot speed (0.5 m/s).
pub const FOOT_LIMITS: LimbLimits = LimbLimits {
    max_speed_mps: 0.4,
    max_accel_mps2: 2.0,
};

/// How much of the wheel's shortfall from the angle its hands imply is added to their bias
/// each control period, and the largest bias, rad (5°).
const WHEEL_INTEGRAL: f64 = 0.1;
const WHEEL_BIAS_MAX_RAD: f64 = 5.0 * std::f64::consts::PI / 180.0;
/// The share of the grip's strength a hand may push a held lever, stalk or handbrake with
/// ([`Plant::push_force_limit_n`]): 100 N at REEM-C's 150 N grip, a margin of 1.5 before the
/// grasp slips. A lane change's largest pushes at the knob were 57 and 99 N (the lever into
/// neutral and into second, measured from its trace) and its stalk's 53 N, so the limit only
/// trims peaks; a real gearshift needs a few tens of newtons at the knob in the gate.
const PUSH_FORCE_OF_GRIP: f64 = 2.0 / 3.0;

/// How many control periods ahead of the hands' points on the rim the hands are sent while
/// they turn the wheel (see [`PhysicsPlant::update_wheel_bias`]).
const WHEEL_LEAD_PERIODS: f64 = 1.0;

/// How little the hands' implied wheel angle may move in a period for them to count as
/// holding it still, rad (0.05°, 5°/s).
const WHEEL_STILL_RAD: f64 = 0.05 * std::f64::consts::PI / 180.0;

/// How far the hands' targets move apart per newton of internal force each period, m/N (at
/// 5e-5 a 90°/s turn squeezed 9.1 N, at 1e-4 7.6 N), and the largest offset, m.
const SQUEEZE_COMPLIANCE_M_PER_N: f64 = 1e-4;
const SQUEEZE_OFFSET_MAX_M: f64 = 0.02;

/// How much of a held mechanism's shortfall from its reference is added to its hand's bias
/// each control period.
const REFERENCE_INTEGRAL: f64 = 0.1;
/// The same for the handbrake, whose return spring (up to 45 N·m, 150 N at the grip) lands on
/// the hand at once when the release button lets the pawl go: at 0.1 the lever fell 0.27 rad
/// before the hand caught it (measured).
const HANDBRAKE_INTEGRAL: f64 = 0.4;

/// The physics plant's precision (see [`Tolerances`]): a release is clear within 1 cm (a free
/// arm under its motors settles to a few mm of its target in about a second), a press within
/// 0.03 of travel and a turn within 1° (issue 10's acceptance), the handbrake within 0.05 rad
/// (a ratchet tooth).
pub const PHYSICS_TOLERANCES: Tolerances = Tolerances {
    clear_m: 0.01,
    travel: 0.03,
    wheel_rad: 1.0 * std::f64::consts::PI / 180.0,
    handbrake_rad: 0.05,
};

/// What the physics plant is built from.
#[derive(Clone, Debug)]
pub struct PhysicsPlantConfig {
    /// The world's options (grip, slip time, solver, the disturbance).
    pub world: WorldConfig,
    /// Where the seated robot's hands and feet start: the handbrake on (as the discrete model
    /// starts, parked).
    pub handbrake_on: bool,
    /// The road's lane width, m, for a driven car (`world.vehicle`): what its sensed lateral
    /// offset is read against.
    pub lane_width_m: f64,
}

impl Default for PhysicsPlantConfig {
    fn default() -> PhysicsPlantConfig {
        PhysicsPlantConfig {
            world: WorldConfig::closed_loop(),
            handbrake_on: true,
            lane_width_m: 3.5,
        }
    }
}

/// The wheel angle the hands on the rim implied at a period: the mean of their points' angles
/// less their grips' offsets.
#[derive(Clone, Copy, Debug)]
struct ImpliedWheel {
    angle_rad: f64,
    /// How many hands it is the mean of.
    hands: usize,
    /// How far it moved since the period before, rad (0 when the hands changed).
    moved_rad: f64,
}

/// A limb's sensed state and what it was told.
#[derive(Clone, Debug)]
struct LimbRecord {
    state: LimbState,
    command: Option<LimbCommand>,
    grasp: Grasp,
    pending: Option<(Control, Grip)>,
    /// How far past its reference a held lever, stalk or handbrake is sent, in the control's
    /// own coordinates (select and shift for the lever; the angle, in the first, for the
    /// others), rad: the integral of what the mechanism lacks of the reference, so that the
    /// hand pushes through the detents' and springs' torques its motors' stiffness gives
    /// under. Cleared when the limb lets go.
    reference_bias: (f64, f64),
}

/// The run's figures the physics plant measures.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhysicsFigures {
    /// The largest squeeze between two hands on the rim over any step, N.
    pub max_squeeze_n: f64,
    /// Physics steps taken.
    pub steps: u64,
}

/// REEM-C in the cockpit, simulated (see the module doc).
pub struct PhysicsPlant {
    world: SeatedWorld,
    geometry: CockpitGeometry,
    /// The road's lane width, m (see [`PhysicsPlantConfig::lane_width_m`]).
    lane_width_m: f64,
    limbs: [LimbRecord; 4],
    /// Set once a step went unstable: the world is not stepped again.
    broken: Option<String>,
    /// The force a hand may push a held mechanism with, N (see [`PUSH_FORCE_OF_GRIP`]).
    push_force_limit_n: f64,
    /// How far along the rim past their commanded points the hands on the wheel are sent, rad
    /// (see [`PhysicsPlant::update_wheel_bias`]).
    wheel_bias_rad: f64,
    /// How far ahead of the hands' points on the rim they are sent while they turn it, rad
    /// (see [`PhysicsPlant::update_wheel_bias`]).
    wheel_lead_rad: f64,
    /// The largest squeeze between the hands over the last advance, N.
    advance_squeeze_n: Option<f64>,
    /// The wheel angle the hands' points implied at the last period.
    implied_wheel: Option<ImpliedWheel>,
    /// How far apart along the line between them the two hands on the rim are sent beyond
    /// their points, m (positive: apart): integrated from the squeeze between them.
    squeeze_offset_m: f64,
    figures: PhysicsFigures,
}

fn side_of(limb: Limb) -> Side {
    match limb {
        Limb::LeftHand | Limb::LeftFoot => Side::Left,
        Limb::RightHand | Limb::RightFoot => Side::Right,
    }
}

fn is_hand(limb: Limb) -> bool {
    matches!(limb, Limb::LeftHand | Limb::RightHand)
}

fn pedal_kind(control: Control) -> Option<PedalKind> {
    match control {
        Control::Accelerator => Some(PedalKind::Accelerator),
        Control::Brake => Some(PedalKind::Brake),
        Control::Clutch => Some(PedalKind::Clutch),
        _ => None,
    }
}

/// The handle of a control a hand holds by one (the wheel's rim is held by angle).
fn handle_of(control: Control) -> Option<Handle> {
    match control {
        Control::GearLever => Some(Handle::LeverKnob),
        Control::Stalk => Some(Handle::StalkTip),
        Control::Handbrake => Some(Handle::HandbrakeGrip),
        _ => None,
    }
}

fn from_na(v: NaVector<f64>) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

fn to_na(v: Vec3) -> NaVector<f64> {
    NaVector::new(v.x, v.y, v.z)
}

fn gear_of(gear: PhysicsGear) -> Gear {
    match gear {
        PhysicsGear::Neutral => Gear::Neutral,
        PhysicsGear::First => Gear::First,
        PhysicsGear::Second => Gear::Second,
        PhysicsGear::Third => Gear::Third,
        PhysicsGear::Fourth => Gear::Fourth,
        PhysicsGear::Fifth => Gear::Fifth,
        PhysicsGear::Reverse => Gear::Reverse,
    }
}

impl PhysicsPlant {
    /// Seats the robot in `cockpit` (see [`SeatedWorld::new`]); `geometry` is the same
    /// cockpit's, in the interpreter's terms. Fails with the world's error if it cannot be set
    /// up.
    pub fn new(
        cockpit: &CockpitConfig,
        robot: &urdf_rs::Robot,
        kinematics: &Kinematics,
        geometry: CockpitGeometry,
        config: &PhysicsPlantConfig,
    ) -> Result<PhysicsPlant, WorldError> {
        let mut world = SeatedWorld::new(cockpit, robot, kinematics, &config.world)?;
        if config.handbrake_on {
            world.place_handbrake(cockpit.handbrake.travel_rad);
        }
        let mut plant = PhysicsPlant {
            world,
            geometry,
            lane_width_m: config.lane_width_m,
            limbs: std::array::from_fn(|_| LimbRecord {
                state: LimbState::default(),
                command: None,
                grasp: Grasp::Free,
                pending: None,
                reference_bias: (0.0, 0.0),
            }),
            broken: None,
            push_force_limit_n: PUSH_FORCE_OF_GRIP * config.world.grip_strength_n,
            wheel_bias_rad: 0.0,
            wheel_lead_rad: 0.0,
            advance_squeeze_n: None,
            implied_wheel: None,
            squeeze_offset_m: 0.0,
            figures: PhysicsFigures::default(),
        };
        for limb in Limb::ALL {
            plant.limbs[limb.index()].state.position = plant.sensed_position(limb);
        }
        Ok(plant)
    }

    /// The world, to read what the plant does not say (joint angles, forces).
    pub fn world(&self) -> &SeatedWorld {
        &self.world
    }

    /// The figures measured so far.
    pub fn figures(&self) -> PhysicsFigures {
        self.figures
    }

    fn sensed_position(&self, limb: Limb) -> Vec3 {
        let side = side_of(limb);
        if is_hand(limb) {
            from_na(self.world.hand_pose(side).translation.vector)
        } else {
            from_na(self.world.foot_point(side))
        }
    }

    /// Where a held control's reference puts the point its limb holds, the limb's bias added
    /// (and updated from how far the control is from the reference now).
    fn reference_point(&mut self, limb: Limb, reference: ControlReference) -> Option<Vec3> {
        let reading = self.controls();
        let g = &self.geometry;
        let (a, b) = (g.gate_angle_rad, g.shift_angle_rad);
        // The tooth the pawl holds the lever at; none with the button in (just pressed, the
        // ratchet lets go at the next step).
        let pawl_rad = if self.world.handbrake_button() {
            0.0
        } else {
            self.world.handbrake_ratchet_rad()
        };
        let bias = &mut self.limbs[limb.index()].reference_bias;
        let before = *bias;
        let gain = match reference {
            ControlReference::Handbrake { .. } => HANDBRAKE_INTEGRAL,
            _ => REFERENCE_INTEGRAL,
        };
        let mut integrate = |error: (f64, f64), limit: (f64, f64)| {
            bias.0 = (bias.0 + gain * error.0).clamp(-limit.0, limit.0);
            bias.1 = (bias.1 + gain * error.1).clamp(-limit.1, limit.1);
            *bias
        };
        Some(match reference {
            ControlReference::Lever {
                select_rad,
                shift_rad,
            } => {
                let error = (
                    select_rad - reading.lever.select_rad,
                    shift_rad - reading.lever.shift_rad,
                );
                let (ds, dh) = integrate(error, (0.5 * a, 0.5 * b));
                g.knob(select_rad + ds, shift_rad + dh)
            }
            ControlReference::Stalk(angle) => {
                let d = g.stalk_detent_rad;
                let (da, _) = integrate((angle - reading.stalk_angle_rad, 0.0), (0.5 * d, 0.0));
                g.stalk_tip((angle + da).clamp(-1.2 * d, 1.2 * d))
            }
            ControlReference::Handbrake { angle_rad, .. } => {
                let error = angle_rad - reading.handbrake.angle_rad;
                // Never past the lever's stops: pushed against one, the bias would wind up
                // until the grip slips (measured: at the top of the travel). Nor below the
                // tooth the pawl holds: a lever pulled up that catches a tooth ahead of its
                // reference cannot come back to it, and the hand pushing it into the pawl
                // took 240 N and slipped (measured). There the bias does not integrate the
                // error (the lever ahead of its reference is not the hand's sag).
                let floor = pawl_rad.clamp(0.0, g.handbrake_travel_rad);
                let (mut da, _) = integrate((error, 0.0), (0.6, 0.0));
                if angle_rad + da < floor && error < 0.0 {
                    *bias = before;
                    da = before.0;
                }
                g.handbrake_grip((angle_rad + da).clamp(floor, g.handbrake_travel_rad))
            }
            ControlReference::Travel(_) => return None,
        })
    }

    /// Turns each limb's command into the world's.
    fn send_commands(&mut self) {
        self.update_wheel_bias();
        let chord = self.update_squeeze_offset();
        for limb in Limb::ALL {
            let record = &self.limbs[limb.index()];
            let Some(command) = record.command else {
                continue;
            };
            let side = side_of(limb);
            let held = record.grasp.control();
            if is_hand(limb) {
                let point = match command {
                    LimbCommand::Point { position, .. } => match &record.grasp {
                        // A hand on the rim goes along it by the wheel's bias: both hands alike,
                        // so they stay coupled.
                        Grasp::Holding {
                            control: Control::Wheel,
                            ..
                        } => {
                            let on_rim = self.geometry.rim_point(
                                self.geometry.rim_angle_of(position)
                                    + self.wheel_bias_rad
                                    + self.wheel_lead_rad,
                            );
                            // Apart (or together) along the line between the hands by
                            // the squeeze's offset, half each.
                            let half = 0.5 * self.squeeze_offset_m;
                            Some(match (chord, side) {
                                (Some(u), Side::Left) => on_rim - u * half,
                                (Some(u), Side::Right) => on_rim + u * half,
                                (None, _) => on_rim,
                            })
                        }
                        _ => Some(position),
                    },
                    LimbCommand::Control(reference) => {
                        if let ControlReference::Handbrake { button, .. } = reference {
                            if held == Some(Control::Handbrake) {
                                self.world.set_handbrake_button(button);
                            }
                        }
                        self.reference_point(limb, reference)
                    }
                };
                if let Some(p) = point {
                    self.world
                        .command_hand(side, HandTarget::Point(Point3::from(to_na(p))));
                }
            } else {
                match (command, held.and_then(pedal_kind)) {
                    (LimbCommand::Control(ControlReference::Travel(travel)), Some(kind)) => {
                        self.world.command_pedal(kind, travel);
                    }
                    (LimbCommand::Point { position, .. }, _) => {
                        self.world.command_foot(side, to_na(position));
                    }
                    // A reference for a control the foot does not hold: it stays.
                    (LimbCommand::Control(_), _) => {}
                }
            }
        }
    }

    /// The wheel's bias and lead from the hands on the rim. The bias: the mean of the wheel
    /// angles their points imply (each point's rim angle less its grip's offset) against the
    /// sensed angle, integrated, so that the hands hold the wheel where they mean to against
    /// its friction, its centring and their arms' sag (measured without it: a lane change's −30° step ended
    /// at −31.2°). The lead: how far that mean moved over the last period, sent ahead by
    /// [`WHEEL_LEAD_PERIODS`]. Both zero while no hand holds the rim.
    fn update_wheel_bias(&mut self) {
        let measured = self.world.wheel_angle_rad();
        let implied: Vec<f64> = self
            .limbs
            .iter()
            .filter_map(|record| match (&record.grasp, record.command) {
                (
                    Grasp::Holding {
                        control: Control::Wheel,
                        rim_offset_rad: Some(offset),
                        ..
                    },
                    Some(LimbCommand::Point { position, .. }),
                ) => {
                    let angle = self.geometry.rim_angle_of(position) - offset;
                    // Unwrapped next to the sensed angle.
                    Some(angle + TAU * ((measured - angle) / TAU).round())
                }
                _ => None,
            })
            .collect();
        if implied.is_empty() {
            self.wheel_bias_rad = 0.0;
            self.wheel_lead_rad = 0.0;
            self.implied_wheel = None;
            return;
        }
        let mean = implied.iter().sum::<f64>() / implied.len() as f64;
        // Only while the hands mean to hold the wheel still (their points moved less than
        // WHEEL_STILL_RAD since the last period): integrated during a fast turn, the bias
        // winds up and overshoots its end (measured: a 45° turn in 0.5 s, RMS 0.89° → 1.11°).
        let still = self
            .implied_wheel
            .is_some_and(|last| (mean - last.angle_rad).abs() < WHEEL_STILL_RAD);
        if still {
            self.wheel_bias_rad = (self.wheel_bias_rad + WHEEL_INTEGRAL * (mean - measured))
                .clamp(-WHEEL_BIAS_MAX_RAD, WHEEL_BIAS_MAX_RAD);
        }
        // One period ahead along the way the points move: the arms follow their targets about
        // a period late (the motors' damping over their stiffness, 15 ms, and the targets held
        // over each period), so they are sent where the points will be. Measured on the
        // two-hand turns: RMS 0.86° → 0.30° at 90°/s and 2.13° → 0.45° at 180°/s; a lead of
        // 0.8 or 1.2 periods tracked worse at one rate or the other, 2 periods worse at both.
        // Not when a hand has just taken or left the rim (the mean then jumps by what the two
        // hands' points differ, which is no motion), and no more than the smaller of this
        // period's motion and the last's, in the same direction: a turn that starts from the
        // sensed angle jumps to it in one period, and sent a period further it pushed the
        // grip to 100 N (measured, lane change on the class C road).
        let moved = match self.implied_wheel {
            Some(last) if last.hands == implied.len() => mean - last.angle_rad,
            _ => 0.0,
        };
        let moved_before = self.implied_wheel.map_or(0.0, |last| last.moved_rad);
        let steady = if moved * moved_before > 0.0 {
            moved.signum() * moved.abs().min(moved_before.abs())
        } else {
            0.0
        };
        self.wheel_lead_rad =
            (WHEEL_LEAD_PERIODS * steady).clamp(-WHEEL_BIAS_MAX_RAD, WHEEL_BIAS_MAX_RAD);
        self.implied_wheel = Some(ImpliedWheel {
            angle_rad: mean,
            hands: implied.len(),
            moved_rad: moved,
        });
    }

    /// The squeeze's offset from the internal force between two hands on the rim over the last
    /// period: the two stiff arms sag differently under the wheel's load and pull against each
    /// other through it (measured: 35.7 N at 90°/s); moving their targets along the line
    /// between them by what the internal force says takes it out, as an admittance. Returns
    /// that line (left grip to right grip, unit) while both hands hold the rim; zero offset and
    /// `None` otherwise.
    fn update_squeeze_offset(&mut self) -> Option<Vec3> {
        let both = [Side::Left, Side::Right].map(|side| {
            let angle = self.world.held_rim_angle(side)?;
            let force = self.world.grasp_force(side)?;
            Some((
                self.geometry.rim_point(angle),
                Vec3::new(force.x as f64, force.y as f64, force.z as f64),
            ))
        });
        let [Some((left, f_left)), Some((right, f_right))] = both else {
            self.squeeze_offset_m = 0.0;
            return None;
        };
        let u = (right - left).normalized();
        // The grasps' forces on the hands along the line between them, half their difference:
        // the offset moves against it, which takes the squeeze out (measured at 90°/s: 35.7 N
        // without the offset, 7.6 N with it).
        let internal = 0.5 * (f_left.dot(u) - f_right.dot(u));
        self.squeeze_offset_m = (self.squeeze_offset_m - SQUEEZE_COMPLIANCE_M_PER_N * internal)
            .clamp(-SQUEEZE_OFFSET_MAX_M, SQUEEZE_OFFSET_MAX_M);
        Some(u)
    }

    /// Takes the grasps asked for whose limb has come within the capture tolerance.
    fn capture(&mut self, events: &mut Vec<PlantEvent>) {
        for limb in Limb::ALL {
            let Some((control, grip)) = self.limbs[limb.index()].pending.clone() else {
                continue;
            };
            let Some(site) = self.grab_site(control, &grip) else {
                continue;
            };
            let here = self.sensed_position(limb);
            if here.distance(site.position) > GRAB_CAPTURE_M {
                continue;
            }
            let side = side_of(limb);
            let rim_offset_rad = match (control, grip.rim_angle_deg) {
                (Control::Wheel, Some(deg)) => {
                    if self.world.grasp(side, deg.to_radians()).is_err() {
                        continue;
                    }
                    Some(deg.to_radians() - self.world.wheel_angle_rad())
                }
                (Control::Wheel, None) => continue,
                (Control::Accelerator | Control::Brake | Control::Clutch, _) => None,
                (Control::GearLever | Control::Stalk | Control::Handbrake, _) => {
                    let Some(handle) = handle_of(control) else {
                        continue;
                    };
                    if self.world.grasp_handle(side, handle).is_err() {
                        continue;
                    }
                    None
                }
            };
            let record = &mut self.limbs[limb.index()];
            record.pending = None;
            record.reference_bias = (0.0, 0.0);
            record.grasp = Grasp::Holding {
                control,
                point: grip.point,
                rim_offset_rad,
            };
            events.push(PlantEvent::Capture { limb, control });
        }
    }

    fn hand_of(side: Side) -> Limb {
        match side {
            Side::Left => Limb::LeftHand,
            Side::Right => Limb::RightHand,
        }
    }
}

impl Plant for PhysicsPlant {
    fn tolerances(&self) -> Tolerances {
        PHYSICS_TOLERANCES
    }

    fn time_s(&self) -> f64 {
        self.world.t()
    }

    fn geometry(&self) -> &CockpitGeometry {
        &self.geometry
    }

    fn limb(&self, limb: Limb) -> LimbState {
        self.limbs[limb.index()].state
    }

    fn limits(&self, limb: Limb) -> LimbLimits {
        if is_hand(limb) {
            HAND_LIMITS
        } else {
            FOOT_LIMITS
        }
    }

    fn turning_limits(&self, limb: Limb) -> LimbLimits {
        if is_hand(limb) {
            TURNING_LIMITS
        } else {
            FOOT_LIMITS
        }
    }

    fn grasp(&self, limb: Limb) -> Grasp {
        self.limbs[limb.index()].grasp.clone()
    }

    fn contact_force_n(&self, limb: Limb) -> f64 {
        let side = side_of(limb);
        if is_hand(limb) {
            self.world
                .grasp_force(side)
                .map_or(0.0, |f| f.length() as f64)
        } else {
            match self.limbs[limb.index()]
                .grasp
                .control()
                .and_then(pedal_kind)
            {
                Some(kind) => self.world.pedal_contact_force(kind),
                None => 0.0,
            }
        }
    }

    fn squeeze_force_n(&self) -> Option<f64> {
        self.advance_squeeze_n
    }

    fn push_force_limit_n(&self) -> f64 {
        self.push_force_limit_n
    }

    fn car(&self) -> Option<chauffeur_interpreter::plant::CarReading> {
        Some(car_reading(
            self.world.vehicle()?,
            self.world.vehicle_spec()?,
            self.lane_width_m,
        ))
    }

    fn controls(&self) -> ControlReading {
        let physics = &self.world.world;
        let travel = [Control::Accelerator, Control::Brake, Control::Clutch].map(|control| {
            pedal_kind(control).map_or(0.0, |kind| self.world.pedal(kind).travel(physics))
        });
        let (select_rad, shift_rad) = self.world.lever.angles(physics);
        let stalk_angle_rad = self.world.stalk.angle_rad(physics);
        let d = self.geometry.stalk_detent_rad;
        let stalk = [
            StalkPosition::Left,
            StalkPosition::Off,
            StalkPosition::Right,
        ]
        .into_iter()
        .find(|&p| (stalk_angle_rad - self.geometry.stalk_angle(p)).abs() <= 0.25 * d);
        let handbrake_rad = self.world.handbrake.angle_rad(physics);
        ControlReading {
            wheel_angle_rad: self.world.wheel_angle_rad(),
            travel,
            lever: LeverReading {
                select_rad,
                shift_rad,
                gear: gear_of(self.world.lever.gear(physics)),
            },
            stalk_angle_rad,
            stalk,
            handbrake: HandbrakeReading {
                angle_rad: handbrake_rad,
                on: self.geometry.handbrake_on_at(handbrake_rad),
                button_pressed: self.world.handbrake_button(),
            },
        }
    }

    fn grab_site(&self, control: Control, grip: &Grip) -> Option<GrabSite> {
        let reading = self.controls();
        let g = &self.geometry;
        let down = Vec3::new(0.0, 0.0, -1.0);
        Some(match control {
            Control::Wheel => GrabSite {
                position: g.rim_point(grip.rim_angle_deg?.to_radians()),
                approach: -g.column_axis(),
            },
            Control::Accelerator | Control::Brake | Control::Clutch => {
                let pedal = pedal_index(control)?;
                let travel = reading.travel[pedal];
                GrabSite {
                    position: g.pad(pedal, travel),
                    approach: g.pad_press_direction(pedal, travel),
                }
            }
            // As the kinematic plant's: the knob and the grip from above, the stalk from behind.
            Control::GearLever | Control::Handbrake => GrabSite {
                position: from_na(self.world.handle_point(handle_of(control)?)),
                approach: down,
            },
            Control::Stalk => GrabSite {
                position: from_na(self.world.handle_point(Handle::StalkTip)),
                approach: Vec3::new(1.0, 0.0, 0.0),
            },
        })
    }

    fn command(&mut self, limb: Limb, command: LimbCommand) {
        self.limbs[limb.index()].command = Some(command);
    }

    fn request_grasp(
        &mut self,
        limb: Limb,
        control: Control,
        grip: &Grip,
    ) -> Result<(), GraspRefusal> {
        if let Some(held) = self.limbs[limb.index()].grasp.control() {
            return Err(GraspRefusal::AlreadyHolding(held));
        }
        if self.grab_site(control, grip).is_none() {
            return Err(GraspRefusal::NoSuchPoint);
        }
        if let Some(kind) = pedal_kind(control) {
            if is_hand(limb) {
                return Err(GraspRefusal::NoSuchPoint);
            }
            // The foot's sole is set flat for this pedal's pad as it comes in.
            self.world.select_pedal(side_of(limb), kind);
        }
        self.limbs[limb.index()].pending = Some((control, grip.clone()));
        Ok(())
    }

    fn release(&mut self, limb: Limb) {
        let record = &mut self.limbs[limb.index()];
        record.pending = None;
        record.reference_bias = (0.0, 0.0);
        let held = std::mem::replace(&mut record.grasp, Grasp::Free);
        if is_hand(limb) {
            self.world.release(side_of(limb));
            if held.control() == Some(Control::Handbrake) {
                self.world.set_handbrake_button(false);
            }
        } else if held.control().and_then(pedal_kind).is_some() {
            // Off the pad: the foot stays where it is until its next point.
            let here = self.world.foot_point(side_of(limb));
            self.world.command_foot(side_of(limb), here);
        }
    }

    fn advance(&mut self, dt_s: f64) -> Vec<PlantEvent> {
        let mut events = Vec::new();
        if let Some(what) = &self.broken {
            events.push(PlantEvent::Instability { what: what.clone() });
            return events;
        }
        self.advance_squeeze_n = None;
        self.send_commands();
        self.world.control_hands(dt_s);
        self.world.control_feet(dt_s);
        let n = (dt_s / self.world.dt()).round().max(1.0) as u64;
        let stalled_before = self.world.vehicle().is_some_and(|car| car.stalled);
        for _ in 0..n {
            match self.world.step() {
                Ok(slips) => {
                    for slip in slips {
                        let limb = PhysicsPlant::hand_of(slip.side);
                        let record = &mut self.limbs[limb.index()];
                        if let Some(control) = record.grasp.control() {
                            let distance_m = match &record.grasp {
                                Grasp::Holding {
                                    rim_offset_rad: Some(offset),
                                    ..
                                } => {
                                    let at = self
                                        .geometry
                                        .rim_point(offset + self.world.wheel_angle_rad());
                                    from_na(self.world.hand_pose(slip.side).translation.vector)
                                        .distance(at)
                                }
                                Grasp::Holding { control, .. } => {
                                    handle_of(*control).map_or(0.0, |handle| {
                                        (self.world.hand_pose(slip.side).translation.vector
                                            - self.world.handle_point(handle))
                                        .norm()
                                    })
                                }
                                Grasp::Free => 0.0,
                            };
                            record.grasp = Grasp::Free;
                            events.push(PlantEvent::Slip {
                                limb,
                                control,
                                distance_m,
                            });
                        }
                    }
                    if let Some(squeeze) = self.world.squeeze_force_n() {
                        self.figures.max_squeeze_n = self.figures.max_squeeze_n.max(squeeze);
                        self.advance_squeeze_n = Some(
                            self.advance_squeeze_n
                                .map_or(squeeze, |m: f64| m.max(squeeze)),
                        );
                    }
                    self.figures.steps += 1;
                }
                Err(error) => {
                    let what = error.to_string();
                    self.broken = Some(what.clone());
                    events.push(PlantEvent::Instability { what });
                    return events;
                }
            }
        }
        if let Some(car) = self
            .world
            .vehicle()
            .filter(|car| car.stalled && !stalled_before)
        {
            events.push(PlantEvent::EngineStall {
                car_speed_mps: car.forward_mps,
            });
        }
        self.capture(&mut events);
        let period = n as f64 * self.world.dt();
        for limb in Limb::ALL {
            let position = self.sensed_position(limb);
            let limit = self.limits(limb).max_speed_mps;
            let state = &mut self.limbs[limb.index()].state;
            // The velocity over the period, no faster than the limb's limit; no acceleration:
            // a second difference of sensed positions is noise (a hand that slipped off the
            // rim measured hundreds of m/s², and a grab planned from it swung the arm behind
            // the seat). A motion planned from here starts at this velocity.
            let mut velocity = (position - state.position) * (1.0 / period);
            let speed = velocity.norm();
            if speed > limit {
                velocity = velocity * (limit / speed);
            }
            *state = LimbState {
                position,
                velocity,
                acceleration: Vec3::ZERO,
            };
        }
        events
    }
}

impl crate::trace::TracedPlant for PhysicsPlant {
    fn vehicle_state(&self) -> Option<chauffeur_physics::vehicle::VehicleState> {
        self.world.vehicle().copied()
    }

    /// The common columns, then every actuated joint's angle (`<joint>_deg`, in the robot's
    /// order), then the car's ([`CAR_COLUMNS`]) when it is driven.
    fn signal_columns(&self) -> Vec<String> {
        let mut columns = crate::trace::common_signal_columns();
        columns.extend(
            self.world
                .body
                .joints()
                .iter()
                .map(|joint| format!("{}_deg", joint.name)),
        );
        if self.world.vehicle().is_some() {
            columns.extend(CAR_COLUMNS.iter().map(|c| c.to_string()));
        }
        columns
    }

    /// Every actuated joint (its angle and speed from the multibody; no effort: Rapier keeps
    /// no multibody motor impulse), every URDF link by its name in its URDF parent link's
    /// frame (the root in the world's, which is the car's; a link folded into another's body
    /// at its offset there), and each mechanism's moving body in the car's frame.
    fn pose(&self, pose: &mut crate::trace::PlantPose) {
        use crate::trace::{relative_pose, FrameSample, JointSample};
        let world = &self.world;
        for joint in world.body.joints() {
            let state =
                world
                    .world
                    .multibody_joints
                    .get(joint.handle)
                    .and_then(|(multibody, link_id)| {
                        let link = multibody.link(link_id)?;
                        let velocity = multibody.joint_velocity(link).get(0).copied()?;
                        Some((link.joint.coords()[3] as f64, velocity as f64))
                    });
            let (position_rad, velocity_rad_s) = state.unwrap_or((f64::NAN, f64::NAN));
            pose.joints.push(JointSample {
                name: joint.name.clone(),
                position_rad,
                velocity_rad_s,
                effort_nm: None,
            });
        }
        let world_pose = |handle: rapier3d::prelude::RigidBodyHandle| {
            let body = &world.world.bodies[handle];
            let (p, q) = (body.translation(), body.rotation());
            (
                [p.x as f64, p.y as f64, p.z as f64],
                [q.x as f64, q.y as f64, q.z as f64, q.w as f64],
            )
        };
        let frame = |name: String, handle: rapier3d::prelude::RigidBodyHandle| {
            let (translation_m, rotation_xyzw) = world_pose(handle);
            FrameSample {
                name,
                parent: None,
                translation_m,
                rotation_xyzw,
            }
        };
        // Every URDF link, each in its URDF parent's frame (the root in `car`), as a URDF
        // viewer chains them: a link folded into another's body (a palm, a sole, the wrist's
        // sensor and tool frames, the locked torso) is placed by its offset in that body.
        let link_pose = |name: &str| {
            world.body.link_frame(name).map(|frame| {
                let pose = frame.pose(&world.world.bodies);
                let (p, q) = (pose.translation, pose.rotation);
                (
                    [p.x as f64, p.y as f64, p.z as f64],
                    [q.x as f64, q.y as f64, q.z as f64, q.w as f64],
                )
            })
        };
        for (name, parent) in world.body.link_tree() {
            let Some(at) = link_pose(name) else {
                continue;
            };
            let in_parent = parent.and_then(|parent| Some((parent, link_pose(parent)?)));
            pose.frames.push(match in_parent {
                Some((parent, parent_at)) => {
                    let (translation_m, rotation_xyzw) = relative_pose(parent_at, at);
                    FrameSample {
                        name: name.to_string(),
                        parent: Some(parent.to_string()),
                        translation_m,
                        rotation_xyzw,
                    }
                }
                None => FrameSample {
                    name: name.to_string(),
                    parent: None,
                    translation_m: at.0,
                    rotation_xyzw: at.1,
                },
            });
        }
        pose.frames
            .push(frame("steering_wheel".into(), world.wheel.body()));
        for kind in PedalKind::ALL {
            pose.frames.push(frame(
                format!("{}_pedal", kind.name()),
                world.pedal(kind).body(),
            ));
        }
        pose.frames
            .push(frame("gear_lever".into(), world.lever.body()));
        pose.frames
            .push(frame("turn_signal_stalk".into(), world.stalk.body()));
        pose.frames
            .push(frame("handbrake".into(), world.handbrake.body()));
        // The driven car on its road.
        if let Some(car) = world.vehicle() {
            pose.frames.push(car_frame_sample(car));
        }
    }

    fn signal_row(&self, row: &mut Vec<f64>) {
        crate::trace::common_signal_row(self, row);
        for joint in self.world.body.joints() {
            row.push(
                self.world
                    .body
                    .angle(&self.world.world, &joint.name)
                    .map_or(f64::NAN, f64::to_degrees),
            );
        }
        if let Some(car) = self.world.vehicle() {
            car_signal_row(car, row);
        }
    }
}

/// The car as the execution modules sense it: its state after the last step, and its
/// engine's idle and stall speeds from its specification.
pub fn car_reading(
    car: &chauffeur_physics::vehicle::VehicleState,
    spec: &chauffeur_physics::vehicle::VehicleSpec,
    lane_width_m: f64,
) -> chauffeur_interpreter::plant::CarReading {
    chauffeur_interpreter::plant::CarReading {
        lateral_offset_m: car.y_m,
        heading_rad: car.yaw_rad,
        yaw_rate_rad_s: car.angular_velocity_rad_s[2],
        lane_width_m,
        steering_ratio: spec.steering_ratio,
        wheelbase_m: spec.chassis.wheelbase_m,
        speed_mps: car.forward_mps,
        engine_rpm: car.engine_rpm,
        idle_rpm: spec.engine.idle_rpm,
        stall_rpm: spec.engine.stall_rpm,
        clutch_bite_travel: spec.clutch.bite_travel,
        clutch_engaged_travel: spec.clutch.engaged_travel,
    }
}

/// The car's values of [`CAR_COLUMNS`], appended to `row`.
pub fn car_signal_row(car: &chauffeur_physics::vehicle::VehicleState, row: &mut Vec<f64>) {
    row.extend([
        car.forward_mps,
        car.x_m,
        car.y_m,
        car.yaw_rad.to_degrees(),
        car.engine_rpm,
        car.acceleration_mps2[0],
        car.acceleration_mps2[1],
    ]);
}

/// The car on its road as a `/tf` frame: `car` in [`ROAD_FRAME`] (the road's frame: x along
/// it from the start, y to the left, z up).
pub fn car_frame_sample(
    car: &chauffeur_physics::vehicle::VehicleState,
) -> crate::trace::FrameSample {
    let half = |a: f64| (a / 2.0).sin_cos();
    let ((sr, cr), (sp, cp), (sy, cy)) =
        (half(car.roll_rad), half(car.pitch_rad), half(car.yaw_rad));
    crate::trace::FrameSample {
        name: crate::trace::CAR_FRAME.to_string(),
        parent: Some(ROAD_FRAME.to_string()),
        translation_m: [car.x_m, car.y_m, car.heave_m],
        // Z-Y-X (yaw, pitch, roll), as the vehicle reports its attitude.
        rotation_xyzw: [
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy,
        ],
    }
}

/// The frame the driven car's frame is given in, in the trace's `/tf`.
pub const ROAD_FRAME: &str = "road";

/// The driven car's columns of `signals.csv`, in order: its speed, its place on the road
/// (distance along it, offset to the left of the start, heading), the engine's speed and the
/// body's longitudinal and lateral accelerations.
pub const CAR_COLUMNS: [&str; 7] = [
    "car_speed_mps",
    "car_x_m",
    "car_y_m",
    "car_yaw_deg",
    "engine_rpm",
    "car_ax_mps2",
    "car_ay_mps2",
];
