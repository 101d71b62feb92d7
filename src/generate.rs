//! `chauffeur generate FILE`: the SPEC §3 transcript.

use crate::output::{self, json_string, json_strings, Failure};
use chauffeur_grammar::generator::{
    ChoicePolicy, Config, FirstPolicy, Generator, IgnoreReason, RandomPolicy, DEFAULT_SEED,
};
use chauffeur_grammar::system::{check_system, SystemGenerator, SystemIgnore, SystemReaction};
use std::io::BufRead;
use std::path::PathBuf;
use std::process::ExitCode;

pub struct Settings {
    pub file: PathBuf,
    pub seed: Option<u64>,
    pub config: Config,
    pub first_policy: bool,
    pub commands: Option<String>,
}

/// Loads a grammar for running, printing its warnings to standard error.
pub fn load(path: &std::path::Path) -> Result<chauffeur_grammar::Grammar, Failure> {
    match chauffeur_grammar::load(path) {
        Ok(loaded) => {
            for warning in &loaded.warnings {
                eprintln!("{}", warning.render(loaded.grammar.source()));
            }
            Ok(loaded.grammar)
        }
        Err(error) => {
            if error.diagnostics().is_empty() {
                Err(Failure::Message(error.to_string()))
            } else {
                eprintln!("{}", error.render());
                Err(Failure::Message(format!(
                    "{} has errors; run `chauffeur check {}` for the list",
                    error.path(),
                    error.path()
                )))
            }
        }
    }
}

fn policy(settings: &Settings) -> Box<dyn ChoicePolicy> {
    if settings.first_policy {
        Box::new(FirstPolicy)
    } else {
        let seed = settings.seed.unwrap_or_else(|| {
            eprintln!("chauffeur: random policy with the default seed {DEFAULT_SEED} (choose one with --seed N)");
            DEFAULT_SEED
        });
        Box::new(RandomPolicy::new(seed))
    }
}

/// The planner's commands: from `--commands`, or one per line from standard input (blank and
/// `#` lines skipped), each handed to `answer` as soon as it is read.
fn for_each_command(
    commands: &Option<String>,
    mut answer: impl FnMut(&str) -> Result<(), Failure>,
) -> Result<(), Failure> {
    match commands {
        Some(commands) => {
            for command in commands.split_whitespace() {
                answer(command)?;
            }
        }
        None => {
            for line in std::io::stdin().lock().lines() {
                let line =
                    line.map_err(|e| Failure::Message(format!("cannot read standard input: {e}")))?;
                let command = line.trim();
                if command.is_empty() || command.starts_with('#') {
                    continue;
                }
                answer(command)?;
            }
        }
    }
    Ok(())
}

pub fn run(settings: Settings) -> Result<ExitCode, Failure> {
    if crate::check::is_system(&settings.file) {
        return run_system(settings);
    }
    let grammar = load(&settings.file)?;
    let policy = policy(&settings);
    let mut generator = Generator::new(&grammar, settings.config, policy)
        .map_err(|e| Failure::Message(e.to_string()))?;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut answer = |command: &str| -> Result<(), Failure> {
        let reaction = generator
            .react_named(command)
            .map_err(|e| Failure::Message(format!("on command `{command}`: {e}")))?;
        let line = match reaction.reason() {
            None => {
                let emitted: Vec<&str> = reaction
                    .emitted()
                    .map(|t| grammar.terminal_name(t))
                    .collect();
                format!(
                    "{{\"command\":{},\"accepted\":true,\"emitted\":{}}}",
                    json_string(command),
                    json_strings(emitted)
                )
            }
            Some(reason) => {
                let valid = match reason {
                    IgnoreReason::NotValidNow { valid } => format!(
                        ",\"valid\":{}",
                        json_strings(valid.iter().map(|&c| grammar.nonterminal_name(c)))
                    ),
                    IgnoreReason::UnknownCommand => String::new(),
                };
                format!(
                    "{{\"command\":{},\"accepted\":false,\"reason\":{}{valid},\"emitted\":[]}}",
                    json_string(command),
                    json_string(reason.as_str())
                )
            }
        };
        output::line(&mut out, &line)
    };
    for_each_command(&settings.commands, &mut answer)?;
    let ending = generator
        .finish()
        .map_err(|e| Failure::Message(format!("at end of input: {e}")))?;
    let emitted: Vec<&str> = ending
        .emitted
        .iter()
        .map(|&t| grammar.terminal_name(t))
        .collect();
    output::line(
        &mut out,
        &format!(
            "{{\"end\":true,\"complete\":{},\"emitted\":{}}}",
            ending.complete,
            json_strings(emitted)
        ),
    )?;
    Ok(ExitCode::SUCCESS)
}

fn run_system(settings: Settings) -> Result<ExitCode, Failure> {
    let system = match check_system(&settings.file).into_system() {
        Ok(system) => system,
        Err(report) => {
            eprintln!("{}", report.render());
            return Err(Failure::Message(format!(
                "{} has errors; run `chauffeur check {}` for the list",
                settings.file.display(),
                settings.file.display()
            )));
        }
    };
    let policy = policy(&settings);
    let mut generator = SystemGenerator::new(&system, settings.config.clone(), policy)
        .map_err(|e| Failure::Message(e.to_string()))?;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let emitted = |reaction: &SystemReaction| {
        let names: Vec<String> = reaction
            .emitted()
            .iter()
            .map(|&(c, t)| system.qualified_terminal(c, t))
            .collect();
        json_strings(names.iter().map(String::as_str))
    };
    let dispatched =
        |reaction: &SystemReaction| json_strings(reaction.dispatched().iter().map(String::as_str));
    let mut answer = |command: &str| -> Result<(), Failure> {
        let reaction = generator
            .react(command)
            .map_err(|e| Failure::Message(format!("on command `{command}`: {e}")))?;
        let line = match reaction.reason() {
            None => format!(
                "{{\"command\":{},\"accepted\":true,\"dispatched\":{},\"emitted\":{}}}",
                json_string(command),
                dispatched(&reaction),
                emitted(&reaction)
            ),
            Some(reason) => {
                let detail = match reason {
                    SystemIgnore::UnknownCommand => String::new(),
                    SystemIgnore::NotValidNow { valid } => format!(
                        ",\"valid\":{}",
                        json_strings(valid.iter().map(String::as_str))
                    ),
                    SystemIgnore::Refused { component, command } => format!(
                        ",\"component\":{},\"refused\":{}",
                        json_string(component),
                        json_string(command)
                    ),
                };
                format!(
                    "{{\"command\":{},\"accepted\":false,\"reason\":{}{detail},\"dispatched\":[],\"emitted\":[]}}",
                    json_string(command),
                    json_string(reason.as_str())
                )
            }
        };
        output::line(&mut out, &line)
    };
    for_each_command(&settings.commands, &mut answer)?;
    let ending = generator
        .finish()
        .map_err(|e| Failure::Message(format!("at end of input: {e}")))?;
    output::line(
        &mut out,
        &format!(
            "{{\"end\":true,\"complete\":{},\"dispatched\":{},\"emitted\":{}}}",
            ending.complete(),
            dispatched(&ending),
            emitted(&ending)
        ),
    )?;
    Ok(ExitCode::SUCCESS)
}
