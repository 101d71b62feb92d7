//! Where the car went: the simulated car's state turned into what a command's line and the
//! summary report ([`CarAt`], [`CarSummary`]), tracked over a run by [`CarTrack`], and each
//! command's end judged against what it meant ([`CarTrack::judge`]: its task's
//! [`CarIntent`], a lane change, a parked end, and the discrete model's car).
//!
//! Not here: the car itself (`chauffeur_physics::vehicle`), or the rules of driving the
//! discrete model judges (`chauffeur_interpreter::model`).

use super::record::{micro, CarAt, CarSummary, Stopping};
use crate::scenario::Road;
use chauffeur_interpreter::model::{Direction, Motion};
use chauffeur_interpreter::{CarIntent, Side, TaskIntent};
use chauffeur_physics::vehicle::VehicleState;
use std::fmt;

/// Below this speed the car is at rest, m/s: a car held on its brakes creeps by well under
/// a centimetre a second in the simulation; 5 cm/s is a hand's breadth in two seconds.
pub const AT_REST_MPS: f64 = 0.05;
/// Above this speed a car that moves off is moving, m/s (1.8 km/h; creeping in first is 6–8
/// km/h, docs/vehicle.md).
pub const MOVING_OFF_MPS: f64 = 0.5;
/// How far from the target lane's centre a lane change may end, m, and how far its heading
/// from the road's, degrees (issue 19's tolerances).
pub const LANE_OFFSET_TOLERANCE_M: f64 = 0.5;
/// See [`LANE_OFFSET_TOLERANCE_M`].
pub const LANE_HEADING_TOLERANCE_DEG: f64 = 2.0;
/// A human driver's reaction time in an emergency stop, s, and a car's full braking on dry
/// asphalt, m/s²: the reference a stop's distance is reported against (Green, "How long does
/// it take to stop?", Transportation Human Factors 2(3), 2000: 0.7 s for an expected event;
/// 8 m/s² is 0.8 g, a modern car with ABS).
pub const HUMAN_REACTION_S: f64 = 0.7;
/// See [`HUMAN_REACTION_S`].
pub const HUMAN_BRAKING_MPS2: f64 = 8.0;

/// Where the car was when a command arrived: what its end is judged from.
#[derive(Clone, Copy, Debug)]
pub(super) struct CarMark {
    x_m: f64,
    y_m: f64,
    speed_mps: f64,
}

/// What a command did to the car that its line reports, and whether it missed what it meant.
#[derive(Debug, Default)]
pub(super) struct Judgement {
    /// A stop's distance against a human's (for a task meant to leave the car at rest).
    pub(super) stopping: Option<Stopping>,
    pub(super) miss: Option<CarMiss>,
}

/// A command that did not leave the car where it meant to: a fault of the run, naming the
/// command and the figure.
#[derive(Clone, Debug, PartialEq)]
pub struct CarMiss {
    /// The planner command.
    pub command: String,
    /// What was wrong.
    pub kind: CarMissKind,
}

/// What a [`CarMiss`] found.
#[derive(Clone, Debug, PartialEq)]
pub enum CarMissKind {
    /// A start off that left the car not moving forward in first with the engine running.
    NotMovingOff {
        /// Its speed, m/s.
        speed_mps: f64,
        /// The gear, as the lever reads.
        gear: &'static str,
        /// Whether the engine had stalled.
        stalled: bool,
    },
    /// A stop (or a parked end) that left the car moving.
    NotAtRest {
        /// Its speed, m/s.
        speed_mps: f64,
    },
    /// A parked end with the handbrake off.
    HandbrakeOff,
    /// A lane change with no lane on that side of the one the car began in.
    NoLane {
        /// The side.
        side: Side,
        /// The lane it began in (1 the rightmost; `None` off the road).
        from_lane: Option<u32>,
    },
    /// A lane change that did not end centred in the next lane, heading along the road.
    NotInLane {
        /// The lane it was to end in.
        lane: u32,
        /// That lane's centre's offset from the right lane's centre, m.
        target_m: f64,
        /// The car's offset, m.
        offset_m: f64,
        /// Its heading to the road, degrees.
        heading_deg: f64,
    },
    /// The discrete model's car and the simulated one disagree at the task's end: one stands,
    /// the other moves, or they move opposite ways.
    ModelDisagrees {
        /// The model's car.
        expected: Motion,
        /// The simulated car's speed, m/s (positive forward).
        measured_mps: f64,
    },
}

impl fmt::Display for CarMiss {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let command = &self.command;
        match &self.kind {
            CarMissKind::NotMovingOff {
                speed_mps,
                gear,
                stalled,
            } => write!(
                f,
                "car: {command} left it at {speed_mps:.3} m/s in gear {gear}{}; moving off is \
                 forward at {MOVING_OFF_MPS} m/s or more in gear 1, the engine running",
                if *stalled { ", the engine stalled" } else { "" }
            ),
            CarMissKind::NotAtRest { speed_mps } => write!(
                f,
                "car: {command} left it moving at {speed_mps:.3} m/s; at rest is below \
                 {AT_REST_MPS} m/s"
            ),
            CarMissKind::HandbrakeOff => write!(
                f,
                "car: {command} left it parked with the handbrake off; a parked car is held by \
                 its handbrake"
            ),
            CarMissKind::NoLane { side, from_lane } => match from_lane {
                Some(lane) => write!(
                    f,
                    "car: {command} is a lane change to the {}, but the car is in lane {lane} \
                     and there is no lane on that side",
                    side.as_str()
                ),
                None => write!(
                    f,
                    "car: {command} is a lane change to the {}, but the car began it off the \
                     road",
                    side.as_str()
                ),
            },
            CarMissKind::NotInLane {
                lane,
                target_m,
                offset_m,
                heading_deg,
            } => write!(
                f,
                "car: {command} ended {offset_m:.3} m from the right lane's centre, heading \
                 {heading_deg:.2}°; a lane change into lane {lane} ends at {target_m:.3} ± \
                 {LANE_OFFSET_TOLERANCE_M} m, heading within ±{LANE_HEADING_TOLERANCE_DEG}°"
            ),
            CarMissKind::ModelDisagrees {
                expected,
                measured_mps,
            } => {
                let model = match expected {
                    Motion::Stopped => "stopped".to_string(),
                    Motion::Moving { direction, .. } => format!(
                        "moving {}",
                        match direction {
                            Direction::Forward => "forward",
                            Direction::Backward => "backward",
                        }
                    ),
                };
                write!(
                    f,
                    "car: after {command} the model has the car {model}, the simulated car \
                     moves at {measured_mps:.3} m/s (positive forward)"
                )
            }
        }
    }
}

/// A run's record of its car: the road it is on and the extremes so far.
#[derive(Debug, Clone)]
pub(super) struct CarTrack {
    lanes: u32,
    lane_width_m: f64,
    start_x_m: Option<f64>,
    last: Option<VehicleState>,
    max_speed_mps: f64,
    max_longitudinal_mps2: f64,
    max_lateral_mps2: f64,
    stalls: usize,
}

impl CarTrack {
    /// Nothing seen yet, on `road`.
    pub(super) fn new(road: &Road) -> CarTrack {
        CarTrack {
            lanes: road.lanes,
            lane_width_m: road.lane_width_m,
            start_x_m: None,
            last: None,
            max_speed_mps: 0.0,
            max_longitudinal_mps2: 0.0,
            max_lateral_mps2: 0.0,
            stalls: 0,
        }
    }

    /// Takes the car's state at a control period.
    pub(super) fn observe(&mut self, car: &VehicleState) {
        self.start_x_m.get_or_insert(car.x_m);
        if car.stalled && !self.last.is_some_and(|l| l.stalled) {
            self.stalls += 1;
        }
        self.max_speed_mps = self.max_speed_mps.max(car.forward_mps.abs());
        self.max_longitudinal_mps2 = self
            .max_longitudinal_mps2
            .max(car.acceleration_mps2[0].abs());
        self.max_lateral_mps2 = self.max_lateral_mps2.max(car.acceleration_mps2[1].abs());
        self.last = Some(*car);
    }

    /// The lane the car's centre is in at offset `y_m` from the right lane's centre (1 the
    /// rightmost; `None` off the road).
    fn lane_of(&self, y_m: f64) -> Option<u32> {
        let from_right_edge = y_m + self.lane_width_m / 2.0;
        let lane = (from_right_edge / self.lane_width_m).floor();
        (0.0..self.lanes as f64)
            .contains(&lane)
            .then_some(lane as u32 + 1)
    }

    /// Where the car is now, to judge a command that arrives now (`None` before the first
    /// period).
    pub(super) fn mark(&self) -> Option<CarMark> {
        self.last.map(|car| CarMark {
            x_m: car.x_m,
            y_m: car.y_m,
            speed_mps: car.forward_mps,
        })
    }

    /// Judges the car now, at the end of `command`'s task, against what the task meant
    /// (`intent`), where the model has the car after it (`model`), whether the handbrake is
    /// on, and where the car was when the command arrived (`from`).
    pub(super) fn judge(
        &self,
        command: &str,
        intent: &TaskIntent,
        model: Option<Motion>,
        handbrake_on: bool,
        from: Option<CarMark>,
    ) -> Judgement {
        let Some(car) = self.last else {
            return Judgement::default();
        };
        let stopping = (intent.car == CarIntent::AtRest)
            .then_some(from)
            .flatten()
            .filter(|from| from.speed_mps.abs() >= AT_REST_MPS)
            .map(|from| {
                let v = from.speed_mps.abs();
                Stopping {
                    from_speed_mps: micro(v),
                    distance_m: micro((car.x_m - from.x_m).abs()),
                    human_distance_m: micro(
                        v * HUMAN_REACTION_S + v * v / (2.0 * HUMAN_BRAKING_MPS2),
                    ),
                }
            });
        let kind = self
            .meant(intent, &car, handbrake_on, from)
            .or_else(|| model.and_then(|m| disagreement(m, &car)));
        Judgement {
            stopping,
            miss: kind.map(|kind| CarMiss {
                command: command.to_string(),
                kind,
            }),
        }
    }

    /// What the car's state misses of the task's intent, if anything.
    fn meant(
        &self,
        intent: &TaskIntent,
        car: &VehicleState,
        handbrake_on: bool,
        from: Option<CarMark>,
    ) -> Option<CarMissKind> {
        let speed_mps = micro(car.forward_mps);
        if let Some(side) = intent.lane_change {
            let from_lane = from.and_then(|from| self.lane_of(from.y_m));
            let lane = from_lane.and_then(|lane| match side {
                Side::Left => (lane < self.lanes).then_some(lane + 1),
                Side::Right => lane.checked_sub(1).filter(|&l| l >= 1),
            });
            let Some(lane) = lane else {
                return Some(CarMissKind::NoLane { side, from_lane });
            };
            let target_m = f64::from(lane - 1) * self.lane_width_m;
            let heading_deg = car.yaw_rad.to_degrees();
            let off = (car.y_m - target_m).abs() > LANE_OFFSET_TOLERANCE_M
                || heading_deg.abs() > LANE_HEADING_TOLERANCE_DEG;
            return off.then(|| CarMissKind::NotInLane {
                lane,
                target_m: micro(target_m),
                offset_m: micro(car.y_m),
                heading_deg: micro(heading_deg),
            });
        }
        let at_rest = car.forward_mps.abs() < AT_REST_MPS;
        if intent.ends_parked || intent.car == CarIntent::AtRest {
            if !at_rest {
                return Some(CarMissKind::NotAtRest { speed_mps });
            }
            if intent.ends_parked && !handbrake_on {
                return Some(CarMissKind::HandbrakeOff);
            }
        }
        let moving_off = car.forward_mps >= MOVING_OFF_MPS
            && car.gear == chauffeur_physics::vehicle::Gear::First
            && !car.stalled;
        (intent.car == CarIntent::MovingOff && !moving_off).then(|| CarMissKind::NotMovingOff {
            speed_mps,
            gear: car.gear.name(),
            stalled: car.stalled,
        })
    }

    /// The car now, as a line reports it (`None` before the first period).
    pub(super) fn at(&self) -> Option<CarAt> {
        let car = self.last?;
        Some(CarAt {
            speed_mps: micro(car.forward_mps),
            distance_m: micro(car.x_m - self.start_x_m.unwrap_or(car.x_m)),
            lateral_offset_m: micro(car.y_m),
            heading_deg: micro(car.yaw_rad.to_degrees()),
            // The car starts centred in the rightmost lane: y is the offset from its centre.
            lane: self.lane_of(car.y_m),
            engine_rpm: micro(car.engine_rpm),
            gear: car.gear.name(),
            stalled: car.stalled,
            stopping: None,
        })
    }

    /// The run's figures (`None` if no period was seen).
    pub(super) fn summary(&self) -> Option<CarSummary> {
        let car = self.last?;
        Some(CarSummary {
            car_distance_m: micro(car.x_m - self.start_x_m.unwrap_or(car.x_m)),
            car_max_speed_mps: micro(self.max_speed_mps),
            car_final_lateral_offset_m: micro(car.y_m),
            engine_stalls: self.stalls,
            max_seat_longitudinal_mps2: micro(self.max_longitudinal_mps2),
            max_seat_lateral_mps2: micro(self.max_lateral_mps2),
        })
    }
}

/// Whether the model's car (`expected`) and the simulated one disagree: one at rest and the
/// other moving (past [`MOVING_OFF_MPS`]: the model stops or starts at once, the car over a
/// few tenths of a second), or moving opposite ways.
fn disagreement(expected: Motion, car: &VehicleState) -> Option<CarMissKind> {
    let v = car.forward_mps;
    let agrees = match expected {
        Motion::Stopped => v.abs() < MOVING_OFF_MPS,
        Motion::Moving {
            direction: Direction::Forward,
            ..
        } => v > -AT_REST_MPS,
        Motion::Moving {
            direction: Direction::Backward,
            ..
        } => v < AT_REST_MPS,
    };
    (!agrees).then(|| CarMissKind::ModelDisagrees {
        expected,
        measured_mps: micro(v),
    })
}

#[cfg(test)]
mod test {
    use super::*;
    use chauffeur_physics::vehicle::{Gear, VehicleSetup};

    fn track_with(car: impl FnOnce(&mut VehicleState)) -> CarTrack {
        let mut state = *VehicleSetup::compact_car_at_rest().build(0.002).state();
        car(&mut state);
        let mut track = CarTrack::new(&Road {
            lanes: Road::DEFAULT_LANES,
            lane_width_m: Road::DEFAULT_LANE_WIDTH_M,
            vehicle: VehicleSetup::compact_car_at_rest(),
        });
        track.observe(&state);
        track
    }

    fn miss(track: &CarTrack, intent: TaskIntent, model: Option<Motion>) -> Option<CarMissKind> {
        track
            .judge("C", &intent, model, false, track.mark())
            .miss
            .map(|m| m.kind)
    }

    #[test]
    fn each_intent_is_judged_on_its_own_figure() {
        let rolling = track_with(|car| {
            car.forward_mps = 1.0;
            car.gear = Gear::First;
        });
        let at_rest = TaskIntent {
            car: CarIntent::AtRest,
            ..TaskIntent::default()
        };
        assert_eq!(
            miss(&rolling, at_rest, None),
            Some(CarMissKind::NotAtRest { speed_mps: 1.0 })
        );
        let moving_off = TaskIntent {
            car: CarIntent::MovingOff,
            ..TaskIntent::default()
        };
        assert_eq!(miss(&rolling, moving_off, None), None);
        let parked = TaskIntent {
            ends_parked: true,
            ..TaskIntent::default()
        };
        let standing = track_with(|_| {});
        assert_eq!(
            miss(&standing, parked, None),
            Some(CarMissKind::HandbrakeOff)
        );
        assert_eq!(
            miss(&standing, moving_off, None),
            Some(CarMissKind::NotMovingOff {
                speed_mps: 0.0,
                gear: "N",
                stalled: false
            })
        );
        // The model's car: stopped against one that rolls, forward against one going back.
        let stopped = Some(Motion::Stopped);
        assert!(matches!(
            miss(&rolling, TaskIntent::default(), stopped),
            Some(CarMissKind::ModelDisagrees { .. })
        ));
        let backward = track_with(|car| car.forward_mps = -0.3);
        let forward = Some(Motion::Moving {
            direction: Direction::Forward,
            speed_umps: 2_777_778,
        });
        let found = miss(&backward, TaskIntent::default(), forward);
        assert!(
            matches!(found, Some(CarMissKind::ModelDisagrees { measured_mps, .. }) if measured_mps == -0.3),
            "{found:?}"
        );
        assert_eq!(miss(&rolling, TaskIntent::default(), forward), None);
    }

    #[test]
    fn a_lane_change_ends_centred_in_the_next_lane_heading_along_the_road() {
        let left = TaskIntent {
            lane_change: Some(Side::Left),
            ..TaskIntent::default()
        };
        // From the right lane's centre (the mark at the start) to y with heading h.
        let judge = |y: f64, heading_deg: f64| {
            let start = track_with(|_| {});
            let from = start.mark();
            let mut end = start.clone();
            let mut state = end.last.expect("a state");
            state.y_m = y;
            state.yaw_rad = heading_deg.to_radians();
            end.observe(&state);
            end.judge("ChangeLaneLeft", &left, None, false, from)
                .miss
                .map(|m| m.kind)
        };
        assert_eq!(judge(3.5, 0.0), None);
        assert_eq!(judge(3.0, 1.9), None);
        assert!(matches!(
            judge(2.9, 0.0),
            Some(CarMissKind::NotInLane { lane: 2, .. })
        ));
        assert!(matches!(
            judge(3.5, -2.1),
            Some(CarMissKind::NotInLane { lane: 2, .. })
        ));
    }
}
