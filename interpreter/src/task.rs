//! Task intents: what each planner command means to do to the car, beyond its terminals.
//!
//! The terminals of a task say what the limbs do; the referee also needs to know what the task
//! is *for*, to judge it at its end: where it leaves the wheel, whether it is a lane change
//! (signal first, steer an S-curve, signal off), whether it must leave the car parked. A
//! bindings file says so in `[[task]]` tables, one per planner command that needs more than the
//! default:
//!
//! ```toml
//! [[task]]
//! command = "TurnLeft"
//! wheel_by_deg = 15.0        # or wheel_to_deg = 0.0; neither: the wheel ends where it was
//!
//! [[task]]
//! command = "ChangeLaneLeft"
//! lane_change = "left"       # left or right
//!
//! [[task]]
//! command = "Park"
//! ends_parked = true         # stopped, the handbrake on, when the task ends
//! ```
//!
//! A command without a table keeps the wheel where it was and is no lane change. The tables are
//! read with the bindings (`crate::binding`) and checked there against the system's planner
//! commands; this module holds the types and reads one table.

use crate::diagnostic::Code;
use chauffeur_grammar::{Diagnostic, Label, Span};
use serde::Deserialize;
use toml::Spanned;

/// Where a task leaves the wheel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum WheelIntent {
    /// Where it was when the task began.
    #[default]
    Keep,
    /// Turned by this many degrees from where it was (positive = left).
    By(f64),
    /// At this angle, degrees (positive = left).
    To(f64),
}

/// A side of the road: where a lane change goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// To the left.
    Left,
    /// To the right.
    Right,
}

impl Side {
    /// `"left"` or `"right"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
}

/// Where a task means to leave the car itself (judged on a simulated car, where there is one;
/// the discrete model has its own rules).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CarIntent {
    /// Nothing said.
    #[default]
    Any,
    /// Moving forward in first, the engine running (a start off).
    MovingOff,
    /// At rest (a stop). A task that ends parked is at rest with the handbrake on.
    AtRest,
}

impl CarIntent {
    /// The bindings file's word for it.
    pub fn as_str(self) -> &'static str {
        match self {
            CarIntent::Any => "any",
            CarIntent::MovingOff => "moving_off",
            CarIntent::AtRest => "at_rest",
        }
    }
}

/// What a planner command intends.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TaskIntent {
    /// Where it leaves the wheel.
    pub wheel: WheelIntent,
    /// A lane change to this side, or `None`.
    pub lane_change: Option<Side>,
    /// Whether it must leave the car parked: stopped, the handbrake on.
    pub ends_parked: bool,
    /// Where it leaves the car (`car = "moving_off"` or `"at_rest"`).
    pub car: CarIntent,
}

/// One `[[task]]` table as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawTask {
    pub(crate) command: Spanned<String>,
    wheel_by_deg: Option<Spanned<f64>>,
    wheel_to_deg: Option<Spanned<f64>>,
    lane_change: Option<Spanned<String>>,
    #[serde(default)]
    ends_parked: bool,
    car: Option<Spanned<String>>,
}

/// How far a task may mean to turn the wheel, each way: the binding's arc limit (any car's wheel
/// lock to lock).
const MAX_WHEEL_DEG: f64 = 1080.0;

fn span<T>(value: &Spanned<T>) -> Span {
    let range = value.span();
    Span::new(range.start, range.end)
}

fn wheel_angle(field: &str, value: &Spanned<f64>) -> Result<f64, Diagnostic> {
    crate::binding::number(
        field,
        value,
        |v| v.abs() <= MAX_WHEEL_DEG,
        "degrees within ±1080",
        "15.0",
    )
}

impl RawTask {
    /// The intent it declares, every field checked where it is written.
    pub(crate) fn parse(&self) -> Result<TaskIntent, Diagnostic> {
        let wheel = match (&self.wheel_by_deg, &self.wheel_to_deg) {
            (None, None) => WheelIntent::Keep,
            (Some(by), None) => WheelIntent::By(wheel_angle("wheel_by_deg", by)?),
            (None, Some(to)) => WheelIntent::To(wheel_angle("wheel_to_deg", to)?),
            (Some(by), Some(to)) => {
                // Marked where the later of the two is written.
                let later = if by.span().start > to.span().start {
                    span(by)
                } else {
                    span(to)
                };
                return Err(Diagnostic::new(
                    Code::BindingSyntax,
                    "a task gives both `wheel_by_deg` and `wheel_to_deg`",
                    Label::new(later, "the second"),
                )
                .with_help("a task turns the wheel by an arc or to an angle: keep one"));
            }
        };
        let lane_change = match &self.lane_change {
            None => None,
            Some(side) => Some(match side.get_ref().as_str() {
                "left" => Side::Left,
                "right" => Side::Right,
                other => {
                    return Err(Diagnostic::new(
                        Code::BindingSyntax,
                        format!("unknown `lane_change` value `{other}`"),
                        Label::new(span(side), "here"),
                    )
                    .with_help("expected `left` or `right`"))
                }
            }),
        };
        if lane_change.is_some() && wheel != WheelIntent::Keep {
            let at = self
                .wheel_by_deg
                .as_ref()
                .or(self.wheel_to_deg.as_ref())
                .map_or_else(|| span(&self.command), span);
            return Err(Diagnostic::new(
                Code::BindingSyntax,
                "a lane change gives a wheel angle",
                Label::new(at, "here"),
            )
            .with_help(
                "a lane change ends with the wheel where it began (an S-curve): remove the angle",
            ));
        }
        let car = self.car_intent(lane_change.is_some())?;
        Ok(TaskIntent {
            wheel,
            lane_change,
            ends_parked: self.ends_parked,
            car,
        })
    }

    /// The `car` field, checked against the rest of the table: a lane change and a parked end
    /// each say where the car is already.
    fn car_intent(&self, lane_change: bool) -> Result<CarIntent, Diagnostic> {
        let Some(car) = &self.car else {
            return Ok(CarIntent::Any);
        };
        let intent = match car.get_ref().as_str() {
            "moving_off" => CarIntent::MovingOff,
            "at_rest" => CarIntent::AtRest,
            other => {
                return Err(Diagnostic::new(
                    Code::BindingSyntax,
                    format!("unknown `car` value `{other}`"),
                    Label::new(span(car), "here"),
                )
                .with_help("expected `moving_off` or `at_rest`"))
            }
        };
        let clash = if lane_change {
            Some("a lane change leaves the car moving in the next lane")
        } else if self.ends_parked {
            Some("a task that ends parked leaves the car at rest with the handbrake on")
        } else {
            None
        };
        match clash {
            Some(why) => Err(Diagnostic::new(
                Code::BindingSyntax,
                "a task gives `car` as well as what already says where the car ends",
                Label::new(span(car), "here"),
            )
            .with_help(format!("{why}: remove `car`"))),
            None => Ok(intent),
        }
    }
}
