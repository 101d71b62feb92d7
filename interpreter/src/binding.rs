//! Terminal bindings: what every terminal of a system does physically.
//!
//! A bindings file (`scenarios/bindings/*.toml`) has one `[[bind]]` table per terminal:
//!
//! ```toml
//! [[bind]]
//! terminal = "wheel.PL1"     # qualified: component.terminal
//! limb = "left_hand"         # left_hand, right_hand, left_foot, right_foot (not for events)
//! control = "wheel"          # wheel, accelerator, brake, clutch, gear_lever, stalk, handbrake
//! action = "grab"            # grab, release, turn, press, lever, stalk, handbrake, event
//! point = "L1"               # grab: the named point...
//! rim_angle_deg = 150.0      # ...and, on the wheel, where it is on the rim (0 = top, + = left)
//! duration_s = 0.8           # nominal duration
//! ```
//!
//! Motions: `turn` has `arc_deg` (+ = left); `press` has `travel_step` (a signed fraction of
//! full travel) or `travel_to` (an absolute fraction); `lever` has `to` = `neutral_plane`,
//! `gate_12`, `gate_34`, `gate_5r`, `forward` or `back`; `stalk` has `to` = `left`, `off`,
//! `right`; `handbrake` has `to` = `up`, `down` or `button`. For a foot, `grab` puts it on the
//! pedal's pad and `release` takes it off.
//!
//! Loading checks every field, that every terminal of the system is bound once, and that every
//! binding names a real terminal, with `file:line:col` errors.

use chauffeur_grammar::system::System;
use chauffeur_grammar::{Code, Diagnostic, Label, SourceFile, Span};
use serde::Deserialize;
use std::collections::HashMap;
use toml::Spanned;

/// A limb of the robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Limb {
    /// The left hand.
    LeftHand,
    /// The right hand.
    RightHand,
    /// The left foot.
    LeftFoot,
    /// The right foot.
    RightFoot,
}

impl Limb {
    /// Every limb, in index order.
    pub const ALL: [Limb; 4] = [
        Limb::LeftHand,
        Limb::RightHand,
        Limb::LeftFoot,
        Limb::RightFoot,
    ];

    /// Position in [`Limb::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The name used in files.
    pub fn as_str(self) -> &'static str {
        match self {
            Limb::LeftHand => "left_hand",
            Limb::RightHand => "right_hand",
            Limb::LeftFoot => "left_foot",
            Limb::RightFoot => "right_foot",
        }
    }

    fn parse(name: &str) -> Option<Limb> {
        Limb::ALL.into_iter().find(|l| l.as_str() == name)
    }
}

/// A control of the car.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Control {
    /// The steering wheel.
    Wheel,
    /// The accelerator pedal.
    Accelerator,
    /// The brake pedal.
    Brake,
    /// The clutch pedal.
    Clutch,
    /// The gear lever.
    GearLever,
    /// The turn-signal stalk.
    Stalk,
    /// The handbrake.
    Handbrake,
}

impl Control {
    /// Every control, in index order.
    pub const ALL: [Control; 7] = [
        Control::Wheel,
        Control::Accelerator,
        Control::Brake,
        Control::Clutch,
        Control::GearLever,
        Control::Stalk,
        Control::Handbrake,
    ];

    /// Position in [`Control::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The name used in files.
    pub fn as_str(self) -> &'static str {
        match self {
            Control::Wheel => "wheel",
            Control::Accelerator => "accelerator",
            Control::Brake => "brake",
            Control::Clutch => "clutch",
            Control::GearLever => "gear_lever",
            Control::Stalk => "stalk",
            Control::Handbrake => "handbrake",
        }
    }

    fn parse(name: &str) -> Option<Control> {
        Control::ALL.into_iter().find(|c| c.as_str() == name)
    }

    /// Whether it is a pedal.
    pub fn is_pedal(self) -> bool {
        matches!(
            self,
            Control::Accelerator | Control::Brake | Control::Clutch
        )
    }
}

/// A gear-lever motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LeverMove {
    /// Out of gear, to the neutral plane of the current gate.
    NeutralPlane,
    /// Across to a gate (0 = 1-2, 1 = 3-4, 2 = 5-R), in the neutral plane only.
    Gate(u8),
    /// Forward into gear.
    Forward,
    /// Back into gear.
    Back,
}

/// A stalk detent.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StalkPosition {
    /// Signal left.
    Left,
    /// Off.
    Off,
    /// Signal right.
    Right,
}

/// A handbrake motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum HandbrakeMove {
    /// Pull up: engage (the ratchet holds it).
    Up,
    /// Lower: disengage (needs the button).
    Down,
    /// Press the release button.
    Button,
}

/// What a terminal does.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Take hold of the control at a named point (a foot: onto the pad).
    Grab {
        /// The point's name.
        point: String,
        /// On the wheel: the point's angle on the rim, as seen by the driver (0 = top,
        /// positive = left), in degrees.
        rim_angle_deg: Option<f64>,
    },
    /// Let go (a foot: off the pad).
    Release,
    /// Turn the wheel by an arc (positive = left), in degrees.
    Turn {
        /// The arc.
        arc_deg: f64,
    },
    /// Move a pedal: by a signed fraction of full travel, or to an absolute fraction.
    Press {
        /// Relative step, if given.
        travel_step: Option<f64>,
        /// Absolute target, if given.
        travel_to: Option<f64>,
    },
    /// Move the gear lever.
    Lever(LeverMove),
    /// Move the stalk to a detent.
    Stalk(StalkPosition),
    /// Work the handbrake.
    Handbrake(HandbrakeMove),
    /// A control-level event (`BRK`, `FIN`): a barrier between ticks, no motion.
    Event,
}

impl Action {
    /// Whether the action moves its control (rather than grabbing, releasing or marking).
    pub fn is_motion(&self) -> bool {
        !matches!(self, Action::Grab { .. } | Action::Release | Action::Event)
    }
}

/// One terminal's binding.
#[derive(Clone, Debug, PartialEq)]
pub struct Binding {
    /// The qualified terminal, `wheel.PL1`.
    pub terminal: String,
    /// The limb (`None` for events).
    pub limb: Option<Limb>,
    /// The control.
    pub control: Control,
    /// What it does.
    pub action: Action,
    /// Nominal duration, seconds.
    pub duration_s: f64,
}

/// Every binding of a system, by qualified terminal.
#[derive(Clone, Debug, Default)]
pub struct BindingSet {
    bindings: Vec<Binding>,
    index: HashMap<String, usize>,
}

impl BindingSet {
    /// A set made directly from bindings (later ones replace earlier ones of the same
    /// terminal): for tests and generated bindings. Files go through [`load_bindings`].
    pub fn from_bindings(bindings: impl IntoIterator<Item = Binding>) -> BindingSet {
        let mut set = BindingSet::default();
        for binding in bindings {
            match set.index.get(&binding.terminal) {
                Some(&idx) => set.bindings[idx] = binding,
                None => {
                    set.index
                        .insert(binding.terminal.clone(), set.bindings.len());
                    set.bindings.push(binding);
                }
            }
        }
        set
    }

    /// The binding of a qualified terminal.
    pub fn get(&self, terminal: &str) -> Option<&Binding> {
        self.index.get(terminal).map(|&i| &self.bindings[i])
    }

    /// Every binding, in file order.
    pub fn iter(&self) -> impl Iterator<Item = &Binding> {
        self.bindings.iter()
    }

    /// Number of bindings.
    pub fn len(&self) -> usize {
        self.bindings.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.bindings.is_empty()
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    #[serde(default)]
    bind: Vec<RawBinding>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBinding {
    terminal: Spanned<String>,
    limb: Option<Spanned<String>>,
    control: Spanned<String>,
    action: Spanned<String>,
    point: Option<String>,
    rim_angle_deg: Option<f64>,
    arc_deg: Option<Spanned<f64>>,
    travel_step: Option<Spanned<f64>>,
    travel_to: Option<Spanned<f64>>,
    to: Option<Spanned<String>>,
    duration_s: Spanned<f64>,
}

fn span<T>(value: &Spanned<T>) -> Span {
    let range = value.span();
    Span::new(range.start, range.end)
}

fn error(at: Span, message: impl Into<String>, help: impl Into<String>) -> Diagnostic {
    Diagnostic::new(Code::BindingSyntax, message, Label::new(at, "here")).with_help(help)
}

fn parse_binding(raw: &RawBinding) -> Result<Binding, Diagnostic> {
    let control = Control::parse(raw.control.get_ref()).ok_or_else(|| {
        error(
            span(&raw.control),
            format!("unknown control `{}`", raw.control.get_ref()),
            "controls are wheel, accelerator, brake, clutch, gear_lever, stalk, handbrake",
        )
    })?;
    let action_span = span(&raw.action);
    let to = |what: &str| {
        raw.to.as_ref().ok_or_else(|| {
            error(
                action_span,
                format!("action `{}` needs `to`", raw.action.get_ref()),
                format!("add `to = ...` ({what})"),
            )
        })
    };
    let bad_to = |to: &Spanned<String>, what: &str| {
        error(
            span(to),
            format!("unknown `to` value `{}`", to.get_ref()),
            format!("expected one of {what}"),
        )
    };
    let needs = |wanted: Control| -> Result<(), Diagnostic> {
        if control == wanted {
            Ok(())
        } else {
            Err(error(
                action_span,
                format!(
                    "action `{}` does not fit control `{}`",
                    raw.action.get_ref(),
                    control.as_str()
                ),
                format!("`{}` moves the {}", raw.action.get_ref(), wanted.as_str()),
            ))
        }
    };
    let action =
        match raw.action.get_ref().as_str() {
            "grab" => Action::Grab {
                point: raw.point.clone().ok_or_else(|| {
                    error(
                        action_span,
                        "action `grab` needs `point`",
                        "name the grab point, e.g. `point = \"L1\"`",
                    )
                })?,
                rim_angle_deg: raw.rim_angle_deg,
            },
            "release" => Action::Release,
            "event" => Action::Event,
            "turn" => {
                needs(Control::Wheel)?;
                let arc = raw.arc_deg.as_ref().ok_or_else(|| {
                    error(
                        action_span,
                        "action `turn` needs `arc_deg`",
                        "give the arc in degrees, positive to the left",
                    )
                })?;
                if !arc.get_ref().is_finite() || *arc.get_ref() == 0.0 {
                    return Err(error(
                        span(arc),
                        "`arc_deg` must be a non-zero number",
                        "e.g. `arc_deg = 15.0`",
                    ));
                }
                Action::Turn {
                    arc_deg: *arc.get_ref(),
                }
            }
            "press" => {
                if !control.is_pedal() {
                    return Err(error(
                        action_span,
                        format!("action `press` does not fit control `{}`", control.as_str()),
                        "`press` moves a pedal",
                    ));
                }
                let step = raw.travel_step.as_ref().map(|s| *s.get_ref());
                let target = raw.travel_to.as_ref().map(|s| *s.get_ref());
                match (step, target) {
                    (Some(_), Some(_)) | (None, None) => return Err(error(
                        action_span,
                        "action `press` needs exactly one of `travel_step` and `travel_to`",
                        "a relative step (`travel_step = 0.33`) or a target (`travel_to = 1.0`)",
                    )),
                    _ => {}
                }
                if let Some(t) = &raw.travel_to {
                    if !(0.0..=1.0).contains(t.get_ref()) {
                        return Err(error(
                            span(t),
                            "`travel_to` must be between 0 and 1",
                            "a fraction of the full travel",
                        ));
                    }
                }
                Action::Press {
                    travel_step: step,
                    travel_to: target,
                }
            }
            "lever" => {
                needs(Control::GearLever)?;
                let to = to("neutral_plane, gate_12, gate_34, gate_5r, forward, back")?;
                Action::Lever(match to.get_ref().as_str() {
                    "neutral_plane" => LeverMove::NeutralPlane,
                    "gate_12" => LeverMove::Gate(0),
                    "gate_34" => LeverMove::Gate(1),
                    "gate_5r" => LeverMove::Gate(2),
                    "forward" => LeverMove::Forward,
                    "back" => LeverMove::Back,
                    _ => {
                        return Err(bad_to(
                            to,
                            "neutral_plane, gate_12, gate_34, gate_5r, forward, back",
                        ))
                    }
                })
            }
            "stalk" => {
                needs(Control::Stalk)?;
                let to = to("left, off, right")?;
                Action::Stalk(match to.get_ref().as_str() {
                    "left" => StalkPosition::Left,
                    "off" => StalkPosition::Off,
                    "right" => StalkPosition::Right,
                    _ => return Err(bad_to(to, "left, off, right")),
                })
            }
            "handbrake" => {
                needs(Control::Handbrake)?;
                let to = to("up, down, button")?;
                Action::Handbrake(match to.get_ref().as_str() {
                    "up" => HandbrakeMove::Up,
                    "down" => HandbrakeMove::Down,
                    "button" => HandbrakeMove::Button,
                    _ => return Err(bad_to(to, "up, down, button")),
                })
            }
            other => {
                return Err(error(
                    action_span,
                    format!("unknown action `{other}`"),
                    "actions are grab, release, turn, press, lever, stalk, handbrake, event",
                ))
            }
        };
    let limb = match &raw.limb {
        Some(limb) => Some(Limb::parse(limb.get_ref()).ok_or_else(|| {
            error(
                span(limb),
                format!("unknown limb `{}`", limb.get_ref()),
                "limbs are left_hand, right_hand, left_foot, right_foot",
            )
        })?),
        None => None,
    };
    if limb.is_none() && action != Action::Event {
        return Err(error(
            span(&raw.terminal),
            format!("binding of `{}` has no `limb`", raw.terminal.get_ref()),
            "every action but `event` is done by a limb",
        ));
    }
    let duration = *raw.duration_s.get_ref();
    if !duration.is_finite() || duration < 0.0 {
        return Err(error(
            span(&raw.duration_s),
            "`duration_s` must be a number of seconds, at least 0",
            "e.g. `duration_s = 0.5`",
        ));
    }
    Ok(Binding {
        terminal: raw.terminal.get_ref().clone(),
        limb,
        control,
        action,
        duration_s: duration,
    })
}

/// Reads bindings from text and checks them against a system: every terminal bound exactly
/// once, every binding a real terminal. Returns every diagnostic when anything is wrong.
pub fn load_bindings(file: &SourceFile, system: &System) -> Result<BindingSet, Vec<Diagnostic>> {
    let raw: RawFile = toml::from_str(file.text()).map_err(|e| {
        let at = e
            .span()
            .map_or(Span::new(0, 0), |r| Span::new(r.start, r.end));
        vec![error(
            at,
            e.message().trim().to_string(),
            "a bindings file is a list of `[[bind]]` tables; see the module docs for the fields",
        )]
    })?;
    let known: HashMap<String, ()> = system
        .qualified_terminals()
        .into_iter()
        .map(|(name, _, _)| (name, ()))
        .collect();
    let mut diagnostics = Vec::new();
    let mut set = BindingSet::default();
    let mut first_span: HashMap<String, Span> = HashMap::new();
    for raw in &raw.bind {
        let name = raw.terminal.get_ref();
        if !known.contains_key(name) {
            diagnostics.push(
                Diagnostic::new(
                    Code::UnknownTerminal,
                    format!("binding for `{name}`, which is not a terminal of the system"),
                    Label::new(span(&raw.terminal), "no such terminal"),
                )
                .with_help("terminals are qualified by their component, e.g. `wheel.PL1`"),
            );
            continue;
        }
        if let Some(&first) = first_span.get(name) {
            diagnostics.push(
                Diagnostic::new(
                    Code::UnknownTerminal,
                    format!("`{name}` is bound twice"),
                    Label::new(span(&raw.terminal), "bound again here"),
                )
                .with_secondary(Label::new(first, "first bound here"))
                .with_help("keep one binding per terminal"),
            );
            continue;
        }
        first_span.insert(name.clone(), span(&raw.terminal));
        match parse_binding(raw) {
            Ok(binding) => {
                set.index
                    .insert(binding.terminal.clone(), set.bindings.len());
                set.bindings.push(binding);
            }
            Err(diagnostic) => diagnostics.push(diagnostic),
        }
    }
    let end = file.text().len();
    for (name, _, _) in system.qualified_terminals() {
        if !first_span.contains_key(&name) {
            diagnostics.push(
                Diagnostic::new(
                    Code::UnboundTerminal,
                    format!("terminal `{name}` has no binding"),
                    Label::new(Span::new(end, end), "expected a `[[bind]]` for it"),
                )
                .with_help(format!("add `[[bind]]` with `terminal = \"{name}\"`, its limb, control, action and duration")),
            );
        }
    }
    if diagnostics.is_empty() {
        Ok(set)
    } else {
        Err(diagnostics)
    }
}
