//! Terminal bindings: what every terminal of a system does physically.
//!
//! A bindings file (`scenarios/bindings/*.toml`) has one `[[bind]]` table per terminal:
//!
//! ```toml
//! [[bind]]
//! terminal = "wheel.PL1"     # qualified: component.terminal
//! limb = "left_hand"         # left_hand, right_hand, left_foot, right_foot (not for events)
//! control = "wheel"          # wheel, accelerator, brake, clutch, gear_lever, stalk, handbrake
//! action = "grab"            # grab, release, hold, turn, press, lever, stalk, handbrake, event
//! point = "L1"               # grab: the named point...
//! rim_angle_deg = 150.0      # ...and, on the wheel, where it is on the rim (0 = top, + = left)
//! duration_s = 0.8           # nominal duration
//! ```
//!
//! Motions: `turn` has `arc_deg` (+ = left); `press` has `travel_step` (a signed fraction of
//! full travel) or `travel_to` (an absolute fraction); `lever` has `to` = `neutral_plane`,
//! `gate_12`, `gate_34`, `gate_5r`, `forward` or `back`; `stalk` has `to` = `left`, `off`,
//! `right`; `handbrake` has `to` = `up`, `down` or `button`; `hold` keeps the control where it
//! is for `duration_s`. For a foot, `grab` puts it on the pedal's pad and `release` takes it off.
//! `[[task]]` tables say what planner commands intend ([`crate::task`]).
//!
//! Loading checks every field where it is read — each number finite and in its range
//! (`arc_deg` non-zero within ±1080, `rim_angle_deg` within ±180, `travel_step` non-zero within
//! ±1, `travel_to` within 0..1, `duration_s` within 0..60), each field one its action uses, each
//! limb one that can work its control (feet the pedals, hands the rest; events no limb) —, that
//! every terminal of the system is bound once, and that every binding names a real terminal,
//! with `file:line:col` errors (codes in [`crate::diagnostic`]). The types the bindings are read
//! into live in [`crate::action`].

use crate::action::{
    Act, Action, Binding, Control, Gate, Grip, HandbrakeMove, LeverMove, Limb, PedalMove,
    StalkPosition,
};
use crate::diagnostic::Code;
use crate::task::{RawTask, TaskIntent};
use chauffeur_grammar::system::{ComponentId, System, SystemTerminal};
use chauffeur_grammar::{Diagnostic, Label, SourceFile, Span, TerminalId};
use serde::Deserialize;
use std::collections::HashMap;
use toml::Spanned;

/// Every binding of a system: a dense table by component and terminal, complete — loading
/// proved every terminal of the system bound exactly once, so a lookup cannot miss.
#[derive(Clone, Debug)]
pub struct BindingSet {
    table: Vec<Vec<Binding>>,
    /// The declared intents, by planner command; a command not here has the default.
    tasks: HashMap<String, TaskIntent>,
}

impl BindingSet {
    /// A set made directly from a table (`table[component][terminal]`, in the system's
    /// component and terminal order): for tests and generated bindings. Files go through
    /// [`load_bindings`], which checks them against the system.
    pub fn from_table(table: Vec<Vec<Binding>>) -> BindingSet {
        BindingSet {
            table,
            tasks: HashMap::new(),
        }
    }

    /// The same set with a task's intent declared (for tests; files declare them in `[[task]]`).
    pub fn with_task(mut self, command: &str, intent: TaskIntent) -> BindingSet {
        self.tasks.insert(command.to_string(), intent);
        self
    }

    /// What a planner command intends: its `[[task]]` table, or the default (the wheel kept,
    /// no lane change, no parking).
    pub fn task(&self, command: &str) -> TaskIntent {
        self.tasks.get(command).copied().unwrap_or_default()
    }

    /// The binding of a terminal. A terminal of another system (one outside the table) is a
    /// programming error and panics.
    pub fn get(&self, terminal: SystemTerminal) -> &Binding {
        &self.table[terminal.component.index()][terminal.terminal.as_usize()]
    }

    /// The terminal bound under a qualified name (`wheel.PL1`), if any.
    pub fn find(&self, name: &str) -> Option<SystemTerminal> {
        self.table.iter().enumerate().find_map(|(c, bindings)| {
            bindings
                .iter()
                .position(|b| b.terminal == name)
                .map(|t| SystemTerminal {
                    component: ComponentId::new(c),
                    terminal: TerminalId::new(t),
                })
        })
    }

    /// Every binding, by component and terminal.
    pub fn iter(&self) -> impl Iterator<Item = &Binding> {
        self.table.iter().flatten()
    }

    /// Number of bindings.
    pub fn len(&self) -> usize {
        self.table.iter().map(Vec::len).sum()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    #[serde(default)]
    bind: Vec<RawBinding>,
    #[serde(default)]
    task: Vec<RawTask>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBinding {
    terminal: Spanned<String>,
    limb: Option<Spanned<String>>,
    control: Spanned<String>,
    action: Spanned<String>,
    point: Option<Spanned<String>>,
    rim_angle_deg: Option<Spanned<f64>>,
    arc_deg: Option<Spanned<f64>>,
    travel_step: Option<Spanned<f64>>,
    travel_to: Option<Spanned<f64>>,
    to: Option<Spanned<String>>,
    duration_s: Spanned<f64>,
}

/// The physical ranges of the numbers in a binding.
const MAX_ARC_DEG: f64 = 1080.0;
const MAX_RIM_ANGLE_DEG: f64 = 180.0;
const MAX_DURATION_S: f64 = 60.0;

fn span<T>(value: &Spanned<T>) -> Span {
    let range = value.span();
    Span::new(range.start, range.end)
}

fn error(code: Code, at: Span, message: impl Into<String>, help: impl Into<String>) -> Diagnostic {
    Diagnostic::new(code, message, Label::new(at, "here")).with_help(help)
}

/// A number field checked where it is read: `accepts` says whether it is in range, `expected`
/// what the range is (in the message).
pub(crate) fn number(
    field: &str,
    value: &Spanned<f64>,
    accepts: impl Fn(f64) -> bool,
    expected: &str,
    example: &str,
) -> Result<f64, Diagnostic> {
    chauffeur_diagnostics::checked_number(
        Code::NumberOutOfRange,
        field,
        *value.get_ref(),
        span(value),
        accepts,
        expected,
        example,
    )
}

/// Refuses a field the action does not use.
fn unused<T>(
    field: &str,
    value: &Option<Spanned<T>>,
    action: &str,
    used_by: &str,
) -> Result<(), Diagnostic> {
    match value {
        Some(value) => Err(error(
            Code::FieldNotForAction,
            span(value),
            format!("`{field}` does not apply to action `{action}`"),
            format!("`{field}` is for {used_by}; remove it here"),
        )),
        None => Ok(()),
    }
}

fn parse_binding(raw: &RawBinding) -> Result<Binding, Diagnostic> {
    let control = Control::parse(raw.control.get_ref()).ok_or_else(|| {
        error(
            Code::BindingSyntax,
            span(&raw.control),
            format!("unknown control `{}`", raw.control.get_ref()),
            "controls are wheel, accelerator, brake, clutch, gear_lever, stalk, handbrake",
        )
    })?;
    let action_name = raw.action.get_ref().as_str();
    let action_span = span(&raw.action);
    let to = |what: &str| {
        raw.to.as_ref().ok_or_else(|| {
            error(
                Code::BindingSyntax,
                action_span,
                format!("action `{action_name}` needs `to`"),
                format!("add `to = ...` ({what})"),
            )
        })
    };
    let bad_to = |to: &Spanned<String>, what: &str| {
        error(
            Code::BindingSyntax,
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
                Code::BindingSyntax,
                action_span,
                format!(
                    "action `{action_name}` does not fit control `{}`",
                    control.as_str()
                ),
                format!("`{action_name}` moves the {}", wanted.as_str()),
            ))
        }
    };
    // Which optional fields each action uses; any other is refused where it is written.
    let known = [
        "grab",
        "release",
        "event",
        "turn",
        "press",
        "lever",
        "stalk",
        "handbrake",
        "hold",
    ];
    if known.contains(&action_name) {
        if action_name != "grab" {
            unused("point", &raw.point, action_name, "`grab`")?;
        }
        if let Some(angle) = &raw.rim_angle_deg {
            if action_name != "grab" {
                unused("rim_angle_deg", &raw.rim_angle_deg, action_name, "`grab`")?;
            } else if control != Control::Wheel {
                return Err(error(
                    Code::FieldNotForAction,
                    span(angle),
                    format!(
                        "`rim_angle_deg` does not apply to a grab of the {}",
                        control.as_str()
                    ),
                    "`rim_angle_deg` places a grab on the wheel's rim; remove it here",
                ));
            }
        }
        if action_name != "turn" {
            unused("arc_deg", &raw.arc_deg, action_name, "`turn`")?;
        }
        if action_name != "press" {
            unused("travel_step", &raw.travel_step, action_name, "`press`")?;
            unused("travel_to", &raw.travel_to, action_name, "`press`")?;
        }
        if !matches!(action_name, "lever" | "stalk" | "handbrake") {
            unused(
                "to",
                &raw.to,
                action_name,
                "`lever`, `stalk` and `handbrake`",
            )?;
        }
    }
    // `None`: an event.
    let action =
        match action_name {
            "grab" => Some(Action::Grab(Grip {
                point: raw
                    .point
                    .as_ref()
                    .map(|p| p.get_ref().clone())
                    .ok_or_else(|| {
                        error(
                            Code::BindingSyntax,
                            action_span,
                            "action `grab` needs `point`",
                            "name the grab point, e.g. `point = \"L1\"`",
                        )
                    })?,
                rim_angle_deg: match &raw.rim_angle_deg {
                    Some(angle) => Some(number(
                        "rim_angle_deg",
                        angle,
                        |a| a.abs() <= MAX_RIM_ANGLE_DEG,
                        "degrees within ±180 (0 = top, positive = left)",
                        "90.0",
                    )?),
                    None => None,
                },
            })),
            "release" => Some(Action::Release),
            "hold" => Some(Action::Hold),
            "event" => None,
            "turn" => {
                needs(Control::Wheel)?;
                let arc = raw.arc_deg.as_ref().ok_or_else(|| {
                    error(
                        Code::BindingSyntax,
                        action_span,
                        "action `turn` needs `arc_deg`",
                        "give the arc in degrees, positive to the left",
                    )
                })?;
                Some(Action::Turn {
                    arc_deg: number(
                        "arc_deg",
                        arc,
                        |a| a != 0.0 && a.abs() <= MAX_ARC_DEG,
                        "a non-zero number of degrees within ±1080",
                        "15.0",
                    )?,
                })
            }
            "press" => {
                if !control.is_pedal() {
                    return Err(error(
                        Code::BindingSyntax,
                        action_span,
                        format!("action `press` does not fit control `{}`", control.as_str()),
                        "`press` moves a pedal",
                    ));
                }
                Some(Action::Press(match (&raw.travel_step, &raw.travel_to) {
                    (Some(step), None) => PedalMove::By(number(
                        "travel_step",
                        step,
                        |s| s != 0.0 && s.abs() <= 1.0,
                        "a non-zero fraction of full travel within ±1",
                        "0.33",
                    )?),
                    (None, Some(target)) => PedalMove::To(number(
                        "travel_to",
                        target,
                        |t| (0.0..=1.0).contains(&t),
                        "a fraction of full travel within 0..1",
                        "1.0",
                    )?),
                    _ => return Err(error(
                        Code::BindingSyntax,
                        action_span,
                        "action `press` needs exactly one of `travel_step` and `travel_to`",
                        "a relative step (`travel_step = 0.33`) or a target (`travel_to = 1.0`)",
                    )),
                }))
            }
            "lever" => {
                needs(Control::GearLever)?;
                let to = to("neutral_plane, gate_12, gate_34, gate_5r, forward, back")?;
                Some(Action::Lever(match to.get_ref().as_str() {
                    "neutral_plane" => LeverMove::NeutralPlane,
                    "gate_12" => LeverMove::Gate(Gate::OneTwo),
                    "gate_34" => LeverMove::Gate(Gate::ThreeFour),
                    "gate_5r" => LeverMove::Gate(Gate::FiveReverse),
                    "forward" => LeverMove::Forward,
                    "back" => LeverMove::Back,
                    _ => {
                        return Err(bad_to(
                            to,
                            "neutral_plane, gate_12, gate_34, gate_5r, forward, back",
                        ))
                    }
                }))
            }
            "stalk" => {
                needs(Control::Stalk)?;
                let to = to("left, off, right")?;
                Some(Action::Stalk(match to.get_ref().as_str() {
                    "left" => StalkPosition::Left,
                    "off" => StalkPosition::Off,
                    "right" => StalkPosition::Right,
                    _ => return Err(bad_to(to, "left, off, right")),
                }))
            }
            "handbrake" => {
                needs(Control::Handbrake)?;
                let to = to("up, down, button")?;
                Some(Action::Handbrake(match to.get_ref().as_str() {
                    "up" => HandbrakeMove::Up,
                    "down" => HandbrakeMove::Down,
                    "button" => HandbrakeMove::Button,
                    _ => return Err(bad_to(to, "up, down, button")),
                }))
            }
            other => {
                return Err(error(
                    Code::BindingSyntax,
                    action_span,
                    format!("unknown action `{other}`"),
                    "actions are grab, release, hold, turn, press, lever, stalk, handbrake, event",
                ))
            }
        };
    let act = match (&raw.limb, action) {
        (Some(name), action) => {
            let limb = Limb::parse(name.get_ref()).ok_or_else(|| {
                error(
                    Code::BindingSyntax,
                    span(name),
                    format!("unknown limb `{}`", name.get_ref()),
                    "limbs are left_hand, right_hand, left_foot, right_foot",
                )
            })?;
            let Some(action) = action else {
                return Err(error(
                    Code::FieldNotForAction,
                    span(name),
                    format!(
                        "action `event` takes no limb, but `limb = \"{}\"` is given",
                        limb.as_str()
                    ),
                    "an event is a barrier between ticks that no limb does: remove `limb`",
                ));
            };
            if !limb.can_work(control) {
                return Err(Diagnostic::new(
                    Code::LimbCannotWork,
                    format!(
                        "limb `{}` cannot work control `{}`",
                        limb.as_str(),
                        control.as_str()
                    ),
                    Label::new(span(name), "this limb"),
                )
                .with_secondary(Label::new(span(&raw.control), "this control"))
                .with_help("feet work the pedals (accelerator, brake, clutch); hands work the wheel, gear_lever, stalk and handbrake"));
            }
            Act::By { limb, action }
        }
        (None, None) => Act::Event,
        (None, Some(_)) => {
            return Err(error(
                Code::BindingSyntax,
                span(&raw.terminal),
                format!("binding of `{}` has no `limb`", raw.terminal.get_ref()),
                "every action but `event` is done by a limb",
            ))
        }
    };
    let duration_s = number(
        "duration_s",
        &raw.duration_s,
        |d| (0.0..=MAX_DURATION_S).contains(&d),
        "seconds within 0..60",
        "0.5",
    )?;
    Ok(Binding {
        terminal: raw.terminal.get_ref().clone(),
        control,
        act,
        duration_s,
    })
}

/// Reads bindings from text and checks them against a system: every terminal bound exactly
/// once, every binding a real terminal. Returns every diagnostic when anything is wrong.
pub fn load_bindings(file: &SourceFile, system: &System) -> Result<BindingSet, Vec<Diagnostic>> {
    let raw: RawFile = toml::from_str(file.text()).map_err(|e| {
        let at = e
            .span()
            .map_or(Span::new(0, 0), |r| Span::new(r.start, r.end));
        let said = chauffeur_grammar::toml_message(e.message(), e.span(), file.text());
        let diagnostic = error(
            Code::BindingSyntax,
            at,
            said.message,
            "a bindings file is a list of `[[bind]]` tables and, optionally, `[[task]]` tables; see docs/bindings-file.md for the fields",
        );
        vec![match said.note {
            Some(note) => diagnostic.with_note(note),
            None => diagnostic,
        }]
    })?;
    let known: HashMap<String, SystemTerminal> = system
        .terminals()
        .map(|terminal| (system.name_of(terminal), terminal))
        .collect();
    let mut table: Vec<Vec<Option<Binding>>> = system
        .components()
        .iter()
        .map(|c| vec![None; c.grammar().n_terminals()])
        .collect();
    let mut diagnostics = Vec::new();
    let mut first_span: HashMap<String, Span> = HashMap::new();
    for raw in &raw.bind {
        let name = raw.terminal.get_ref();
        let Some(&terminal) = known.get(name) else {
            diagnostics.push(
                Diagnostic::new(
                    Code::UnknownTerminal,
                    format!("binding for `{name}`, which is not a terminal of the system"),
                    Label::new(span(&raw.terminal), "no such terminal"),
                )
                .with_help("terminals are qualified by their component, e.g. `wheel.PL1`"),
            );
            continue;
        };
        if let Some(&first) = first_span.get(name) {
            diagnostics.push(
                Diagnostic::new(
                    Code::BoundTwice,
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
                table[terminal.component.index()][terminal.terminal.as_usize()] = Some(binding)
            }
            Err(diagnostic) => diagnostics.push(diagnostic),
        }
    }
    let end = file.text().len();
    for terminal in system.terminals() {
        let name = system.name_of(terminal);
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
    let tasks = load_tasks(&raw.task, system, &mut diagnostics);
    // Without a diagnostic every cell is filled: each terminal was bound (else G041) and its
    // binding parsed (else one of G040, G044–G046); the tasks are checked apart (G047, G048).
    let dense: Option<Vec<Vec<Binding>>> = table
        .into_iter()
        .map(|row| row.into_iter().collect())
        .collect();
    match dense {
        Some(table) if diagnostics.is_empty() => Ok(BindingSet { table, tasks }),
        _ => Err(diagnostics),
    }
}

/// Reads the `[[task]]` tables: each names a planner command of the system, once.
fn load_tasks(
    raw: &[RawTask],
    system: &System,
    diagnostics: &mut Vec<Diagnostic>,
) -> HashMap<String, TaskIntent> {
    let planner: Vec<String> = match system.central() {
        Some(central) => central
            .commands()
            .iter()
            .map(|&c| central.nonterminal_name(c).to_string())
            .collect(),
        None => system.command_names().to_vec(),
    };
    let mut tasks = HashMap::new();
    let mut first_span: HashMap<&str, Span> = HashMap::new();
    for task in raw {
        let name = task.command.get_ref();
        if !planner.contains(name) {
            diagnostics.push(
                Diagnostic::new(
                    Code::UnknownTask,
                    format!(
                        "`[[task]]` for `{name}`, which is not a planner command of the system"
                    ),
                    Label::new(span(&task.command), "no such command"),
                )
                .with_help(format!("the planner commands are {}", planner.join(", "))),
            );
            continue;
        }
        if let Some(&first) = first_span.get(name.as_str()) {
            diagnostics.push(
                Diagnostic::new(
                    Code::TaskTwice,
                    format!("`{name}` has two `[[task]]` tables"),
                    Label::new(span(&task.command), "again here"),
                )
                .with_secondary(Label::new(first, "first here"))
                .with_help("keep one `[[task]]` per command"),
            );
            continue;
        }
        first_span.insert(name, span(&task.command));
        match task.parse() {
            Ok(intent) => {
                tasks.insert(name.clone(), intent);
            }
            Err(diagnostic) => diagnostics.push(diagnostic),
        }
    }
    tasks
}
