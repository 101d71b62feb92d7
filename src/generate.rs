//! `chauffeur generate FILE`: the docs/design.md §3 transcript.

use crate::output::{
    self, Accepted, Always, CarRecord, End, Failure, Ignored, IgnoredDetail, Refereed,
    ViolationRecord,
};
use chauffeur_grammar::generator::{
    Choice, ChoicePolicy, Config, FirstPolicy, Generator, IgnoreReason, RandomPolicy, DEFAULT_SEED,
};
use chauffeur_grammar::system::{check_system, SystemGenerator, SystemIgnore, SystemReaction};
use chauffeur_interpreter::model::{Direction, Motion, SpeedBand};
use chauffeur_interpreter::{CockpitModel, Referee, Tick, Violation};
use std::cell::Cell;
use std::io::{BufRead, Read};
use std::path::PathBuf;
use std::process::ExitCode;
use std::rc::Rc;

/// Which choice policy.
pub enum PolicyKind {
    Random,
    First,
    Scripted,
}

impl PolicyKind {
    /// As the `--policy` value.
    fn as_str(&self) -> &'static str {
        match self {
            PolicyKind::Random => "random",
            PolicyKind::First => "first",
            PolicyKind::Scripted => "scripted",
        }
    }
}

pub struct Settings {
    file: PathBuf,
    seed: Option<u64>,
    config: Config,
    policy: PolicyKind,
    choices: Vec<usize>,
    commands: Option<String>,
}

impl Settings {
    /// Resolves the raw flags: `--choices` must be indices and goes with `--policy scripted`,
    /// `--seed` goes with `--policy random` (a flag that would be silently ignored is a usage
    /// error).
    pub fn new(
        file: PathBuf,
        seed: Option<u64>,
        config: Config,
        policy: PolicyKind,
        choices: Option<String>,
        commands: Option<String>,
    ) -> Result<Settings, Failure> {
        if let (Some(_), PolicyKind::First | PolicyKind::Scripted) = (seed, &policy) {
            return Err(Failure::Usage(format!(
                "--seed only seeds --policy random, and the policy is {}; drop --seed or use --policy random",
                policy.as_str()
            )));
        }
        let choices = match (&policy, choices) {
            (PolicyKind::Scripted, Some(text)) => text
                .split_whitespace()
                .map(|c| {
                    c.parse::<usize>().map_err(|_| {
                        Failure::Usage(format!(
                            "--choices takes option indices (0, 1, ...) separated by spaces, found `{c}`"
                        ))
                    })
                })
                .collect::<Result<Vec<_>, _>>()?,
            (PolicyKind::Scripted, None) => Vec::new(),
            (_, Some(_)) => {
                return Err(Failure::Usage(format!(
                    "--choices goes with --policy scripted, and the policy is {}; add --policy scripted",
                    policy.as_str()
                )))
            }
            (_, None) => Vec::new(),
        };
        Ok(Settings {
            file,
            seed,
            config,
            policy,
            choices,
            commands,
        })
    }
}

/// Loads a grammar for running, printing its warnings to standard error.
pub fn load(path: &std::path::Path) -> Result<chauffeur_grammar::Grammar, Failure> {
    match chauffeur_grammar::load(path) {
        Ok(loaded) => {
            let source = loaded.grammar.source();
            for drawn in
                chauffeur_grammar::render_capped(loaded.warnings.iter().map(|w| (source, w)))
            {
                crate::output::note(&drawn);
            }
            Ok(loaded.grammar)
        }
        Err(error) => {
            if error.diagnostics().is_empty() {
                Err(Failure::Message(error.to_string()))
            } else {
                crate::output::note(&error.render());
                Err(Failure::Message(format!(
                    "{} has errors; run `chauffeur check {}` for the list",
                    error.path(),
                    error.path()
                )))
            }
        }
    }
}

fn policy(settings: &Settings) -> (Box<dyn ChoicePolicy>, ScriptWatch) {
    let watch = ScriptWatch::default();
    let policy: Box<dyn ChoicePolicy> = match settings.policy {
        PolicyKind::First => Box::new(FirstPolicy),
        PolicyKind::Scripted => Box::new(StrictScript {
            script: settings.choices.clone(),
            watch: watch.clone(),
        }),
        PolicyKind::Random => {
            let seed = settings.seed.unwrap_or_else(|| {
                crate::output::note(&format!("chauffeur: random policy with the default seed {DEFAULT_SEED} (choose one with --seed N)"));
                DEFAULT_SEED
            });
            Box::new(RandomPolicy::new(seed))
        }
    };
    (policy, watch)
}

/// A `--choices` index past the options of its choice.
#[derive(Clone, Copy, Debug)]
struct OutOfRange {
    /// Which `--choices` entry, from 1.
    position: usize,
    index: usize,
    options: usize,
}

/// Where the scripted policy leaves the first out-of-range index, for the run to refuse, and
/// how many choices it made, so entries left over at the end are not silently ignored.
#[derive(Clone, Debug, Default)]
struct ScriptWatch {
    out_of_range: Rc<Cell<Option<OutOfRange>>>,
    made: Rc<Cell<usize>>,
}

impl ScriptWatch {
    /// At end of input: an error when fewer choices were made than `given` entries.
    fn check_all_used(&self, given: usize) -> Result<(), Failure> {
        let made = self.made.get();
        let unused = given.saturating_sub(made);
        if unused == 0 {
            return Ok(());
        }
        Err(Failure::Message(format!(
            "{unused} --choices entr{} unused: the run made {made} choice{} and {given} entr{} given",
            if unused == 1 { "y was" } else { "ies were" },
            if made == 1 { "" } else { "s" },
            if given == 1 { "y was" } else { "ies were" },
        )))
    }

    /// The error for the first `--choices` entry past its options, if there was one.
    fn check(&self) -> Result<(), Failure> {
        match self.out_of_range.get() {
            None => Ok(()),
            Some(OutOfRange {
                position,
                index,
                options,
            }) => Err(Failure::Message(format!(
                "--choices entry {position} asks for option {index}, but that choice has {options} option{} (0 to {})",
                if options == 1 { "" } else { "s" },
                options.saturating_sub(1)
            ))),
        }
    }
}

/// `--choices` as the user gave them: an index past the options is an error (the library's
/// `ScriptedPolicy` clamps, which suits replaying choices it recorded itself, not a typo), and
/// past the end of the script the first option is taken, as `verify` prints counterexamples.
struct StrictScript {
    script: Vec<usize>,
    watch: ScriptWatch,
}

impl ChoicePolicy for StrictScript {
    fn choose(&mut self, choice: &Choice<'_>) -> usize {
        let made = self.watch.made.get();
        let wanted = self.script.get(made).copied().unwrap_or(0);
        self.watch.made.set(made + 1);
        if wanted >= choice.len() && self.watch.out_of_range.get().is_none() {
            self.watch.out_of_range.set(Some(OutOfRange {
                position: made + 1,
                index: wanted,
                options: choice.len(),
            }));
        }
        wanted.min(choice.len().saturating_sub(1))
    }
}

/// The longest command line read from standard input; a longer one (no command is near it:
/// `/dev/zero` piped in, say) is ignored without being held in memory.
const MAX_COMMAND_LINE_BYTES: usize = 64 * 1024;

/// The planner's commands: from `--commands`, or from standard input, each handed to `answer`
/// as soon as it is read. Both are read the same way ([`commands_in`]): commands are separated
/// by whitespace (spaces, tabs, newlines) and a `#` starts a comment to the end of its line, as
/// in grammar files. A byte-order mark at the start of standard input is dropped. On standard
/// input, a line that is not UTF-8 or is longer than
/// [`MAX_COMMAND_LINE_BYTES`] is ignored with a message on standard error naming its line, and
/// the stream goes on (a live planner should not be cut off by one bad line; standard output
/// keeps the transcript format).
fn for_each_command(
    commands: &Option<String>,
    mut answer: impl FnMut(&str) -> Result<(), Failure>,
) -> Result<(), Failure> {
    match commands {
        Some(commands) => {
            for line in commands.lines() {
                for command in commands_in(line) {
                    answer(command)?;
                }
            }
        }
        None => {
            let stdin = std::io::stdin();
            let mut input = stdin.lock();
            let mut bytes = Vec::new();
            for number in 1.. {
                bytes.clear();
                let cannot = |e: std::io::Error| {
                    Failure::Message(format!("cannot read standard input: {e}"))
                };
                let n = (&mut input)
                    .take(MAX_COMMAND_LINE_BYTES as u64 + 1)
                    .read_until(b'\n', &mut bytes)
                    .map_err(cannot)?;
                if n == 0 {
                    break;
                }
                if bytes.len() > MAX_COMMAND_LINE_BYTES && bytes.last() != Some(&b'\n') {
                    // Said before the rest is skipped: the rest may never end.
                    crate::output::note(&format!("chauffeur: standard input line {number}: longer than {MAX_COMMAND_LINE_BYTES} bytes; line ignored"));
                    skip_line(&mut input).map_err(cannot)?;
                    continue;
                }
                let line = match std::str::from_utf8(&bytes) {
                    Ok(line) => line,
                    Err(error) => {
                        crate::output::note(&format!("chauffeur: standard input line {number}: not UTF-8 text (invalid byte at column {}); line ignored",
                            error.valid_up_to() + 1
                        ));
                        continue;
                    }
                };
                let line = if number == 1 {
                    line.strip_prefix('\u{feff}').unwrap_or(line)
                } else {
                    line
                };
                for command in commands_in(line) {
                    answer(command)?;
                }
            }
        }
    }
    Ok(())
}

/// The commands of one line: whitespace-separated words before any `#`.
fn commands_in(line: &str) -> impl Iterator<Item = &str> {
    line.split('#').next().unwrap_or("").split_whitespace()
}

/// Reads and drops the rest of a line (through its newline or the end of input).
fn skip_line(input: &mut impl BufRead) -> std::io::Result<()> {
    loop {
        let buffer = input.fill_buf()?;
        if buffer.is_empty() {
            return Ok(());
        }
        match buffer.iter().position(|&b| b == b'\n') {
            Some(at) => {
                input.consume(at + 1);
                return Ok(());
            }
            None => {
                let n = buffer.len();
                input.consume(n);
            }
        }
    }
}

pub fn run(settings: Settings) -> Result<ExitCode, Failure> {
    if crate::check::is_system(&settings.file) {
        return run_system(settings);
    }
    let grammar = load(&settings.file)?;
    let (policy, script) = policy(&settings);
    let mut generator = Generator::new(&grammar, settings.config, policy)
        .map_err(|e| Failure::Message(e.to_string()))?;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut answer = |command: &str| -> Result<(), Failure> {
        let reaction = generator
            .react_named(command)
            .map_err(|e| Failure::Message(format!("on command `{command}`: {e}")))?;
        script.check().map_err(|e| on_command(command, e))?;
        match reaction.reason() {
            None => output::record(
                &mut out,
                &Accepted {
                    command,
                    accepted: Always,
                    dispatched: None,
                    emitted: reaction
                        .emitted()
                        .map(|t| grammar.terminal_name(t))
                        .collect(),
                    refereed: None,
                },
            ),
            Some(reason) => output::record(
                &mut out,
                &Ignored {
                    command,
                    accepted: Always,
                    reason: reason.as_str(),
                    detail: match reason {
                        IgnoreReason::NotValidNow { valid } => Some(IgnoredDetail::NotValidNow {
                            valid: valid.iter().map(|&c| grammar.nonterminal_name(c)).collect(),
                        }),
                        IgnoreReason::UnknownCommand => None,
                    },
                    dispatched: None,
                    emitted: [],
                },
            ),
        }
    };
    for_each_command(&settings.commands, &mut answer)?;
    let ending = generator
        .finish()
        .map_err(|e| Failure::Message(format!("at end of input: {e}")))?;
    script
        .check()
        .map_err(|e| on_command("(end of input)", e))?;
    script
        .check_all_used(settings.choices.len())
        .map_err(|e| on_command("(end of input)", e))?;
    output::record(
        &mut out,
        &End {
            end: Always,
            complete: ending.complete,
            dispatched: None,
            emitted: ending
                .emitted
                .iter()
                .map(|&t| grammar.terminal_name(t))
                .collect(),
            refereed: None,
        },
    )?;
    Ok(ExitCode::SUCCESS)
}

/// Says which command a failure came on.
fn on_command(command: &str, failure: Failure) -> Failure {
    match failure {
        Failure::Message(message) => Failure::Message(format!("on command `{command}`: {message}")),
        other => other,
    }
}

fn run_system(settings: Settings) -> Result<ExitCode, Failure> {
    let system = match check_system(&settings.file).into_system() {
        Ok(system) => system,
        Err(report) => {
            crate::output::note(&report.render());
            return Err(Failure::Message(format!(
                "{} has errors; run `chauffeur check {}` for the list",
                settings.file.display(),
                settings.file.display()
            )));
        }
    };
    let bindings = crate::bindings::load_for(&system)?;
    let mut referee = bindings
        .as_ref()
        .map(|b| Referee::new(b, CockpitModel::default()));
    let (policy, script) = policy(&settings);
    let mut generator = SystemGenerator::new(&system, settings.config.clone(), policy)
        .map_err(|e| Failure::Message(e.to_string()))?;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let names = |reaction: &SystemReaction| -> Vec<String> {
        reaction
            .emitted()
            .iter()
            .map(|&t| system.name_of(t))
            .collect()
    };
    // With bindings: the ticks of the reaction and what the model says of them.
    let mut refereed = |task: Option<&str>,
                        reaction: &SystemReaction|
     -> Result<Option<(Vec<_>, Vec<_>, Motion, SpeedBand)>, Failure> {
        let Some(referee) = referee.as_mut() else {
            return Ok(None);
        };
        let (ticks, violations) = referee.apply(task, reaction.emitted());
        let model = referee.model();
        Ok(Some((
            ticks,
            violations,
            model.motion(),
            model.speed_band(),
        )))
    };
    let mut answer = |command: &str| -> Result<(), Failure> {
        let reaction = generator
            .react(command)
            .map_err(|e| Failure::Message(format!("on command `{command}`: {e}")))?;
        script.check().map_err(|e| on_command(command, e))?;
        match reaction.reason() {
            None => {
                let emitted = names(&reaction);
                // The task as the bindings' `[[task]]` tables name it: the central command, or
                // without a central grammar the component command it resolved to.
                let task = match system.central() {
                    Some(_) => Some(command),
                    None => reaction.dispatched().first().map(String::as_str),
                };
                let judged = refereed(task, &reaction)?;
                output::record(
                    &mut out,
                    &Accepted {
                        command,
                        accepted: Always,
                        dispatched: Some(reaction.dispatched()),
                        emitted: emitted.iter().map(String::as_str).collect(),
                        refereed: judged.as_ref().map(|j| refereed_record(&system, j)),
                    },
                )
            }
            Some(reason) => output::record(
                &mut out,
                &Ignored {
                    command,
                    accepted: Always,
                    reason: reason.as_str(),
                    detail: match reason {
                        SystemIgnore::UnknownCommand => None,
                        SystemIgnore::NotValidNow { valid } => Some(IgnoredDetail::NotValidNow {
                            valid: valid.iter().map(String::as_str).collect(),
                        }),
                        SystemIgnore::Refused { component, command } => {
                            Some(IgnoredDetail::Refused {
                                component,
                                refused: command,
                            })
                        }
                    },
                    dispatched: Some([]),
                    emitted: [],
                },
            ),
        }
    };
    for_each_command(&settings.commands, &mut answer)?;
    let ending = generator
        .finish()
        .map_err(|e| Failure::Message(format!("at end of input: {e}")))?;
    script
        .check()
        .map_err(|e| on_command("(end of input)", e))?;
    script
        .check_all_used(settings.choices.len())
        .map_err(|e| on_command("(end of input)", e))?;
    let emitted = names(&ending);
    let judged = refereed(None, &ending)?;
    output::record(
        &mut out,
        &End {
            end: Always,
            complete: ending.complete(),
            dispatched: Some(ending.dispatched()),
            emitted: emitted.iter().map(String::as_str).collect(),
            refereed: judged.as_ref().map(|j| refereed_record(&system, j)),
        },
    )?;
    Ok(ExitCode::SUCCESS)
}

/// The ticks, the car and the model's findings as transcript fields.
fn refereed_record<'a>(
    system: &chauffeur_grammar::system::System,
    (ticks, violations, motion, band): &'a (Vec<Tick>, Vec<Violation>, Motion, SpeedBand),
) -> Refereed<'a> {
    // A fold from +0.0: an empty sum of floats is -0.0, which would print as such.
    let seconds = ticks.iter().fold(0.0, |sum, t| sum + t.duration_s);
    Refereed {
        ticks: ticks
            .iter()
            .map(|t| t.terminals.iter().map(|&t| system.name_of(t)).collect())
            .collect(),
        duration_s: (seconds * 1000.0).round() / 1000.0,
        car: CarRecord {
            band: match band {
                SpeedBand::Stopped => "stopped",
                SpeedBand::Creeping => "creeping",
                SpeedBand::Driving => "driving",
            },
            direction: motion.direction().map(|d| match d {
                Direction::Forward => "forward",
                Direction::Backward => "backward",
            }),
            speed_mps: motion.speed_mps(),
        },
        violations: violations
            .iter()
            .map(|v| ViolationRecord {
                kind: v.kind.as_str(),
                terminal: &v.terminal,
                task: v.task.as_deref(),
                message: &v.message,
            })
            .collect(),
    }
}
