//! `chauffeur verify SYSTEM`.
//!
//! Exit codes: 0 exhaustive and clean; 1 findings (a violation, a deadlock, a command never
//! accepted — a violation found by a bounded search counts) or an error; 3 stopped by a bound
//! (`--max-states` or `--max-memory-mib`) with nothing found so far: NOT exhaustive, so not a
//! pass.

use crate::output::{self, Failure};
use chauffeur_grammar::generator::Config;
use chauffeur_interpreter::{load_system, verify, Bound, VerifyConfig};
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

/// The exit code of a search a bound stopped before it found anything.
pub const EXIT_BOUNDED: u8 = 3;

pub fn run(path: &Path, max_states: usize, config: Config) -> Result<ExitCode, Failure> {
    // Told by the extension before parsing: a grammar read as TOML gives only `invalid key`.
    if !crate::check::is_system(path) {
        return Err(Failure::Usage(format!(
            "verify takes a system file (`.toml`); {} is not one (a grammar is explored with `chauffeur states {}`)",
            path.display(),
            path.display()
        )));
    }
    let loaded = load_system(path).map_err(|errors| {
        let drawn = chauffeur_grammar::render_capped(errors.iter().map(|(file, d)| (file, d)));
        output::note(&drawn.join("\n\n"));
        Failure::Message(format!(
            "{} has errors; run `chauffeur check {}` for the list",
            path.display(),
            path.display()
        ))
    })?;
    let system = loaded.system;
    let Some(bindings) = loaded.bindings else {
        return Err(Failure::Message(format!(
            "{} names no bindings; consider adding `bindings = \"…\"` so the model can check the terminals",
            path.display()
        )));
    };
    let mode = config.mode;
    let max_memory_bytes = config.cache_limit_bytes;
    let settings = VerifyConfig {
        max_states,
        max_memory_bytes,
        generator: config,
    };
    let started = Instant::now();
    let mut last_report = Instant::now();
    let report = verify(&system, &bindings, &settings, |states, transitions| {
        if last_report.elapsed().as_secs_f64() >= 1.0 {
            output::note(&format!(
                "chauffeur: verify: {states} states, {transitions} transitions so far"
            ));
            last_report = Instant::now();
        }
    })
    .map_err(|error| Failure::Message(error.to_string()))?;
    let seconds = started.elapsed().as_secs_f64();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let system_path = path.display().to_string();
    output::line(
        &mut out,
        &format!(
            "explored {} states and {} transitions in {:.2} s ({:.0} states/s); {}",
            report.n_states,
            report.n_transitions,
            seconds,
            report.n_states as f64 / seconds.max(1e-9),
            match report.bounded_by {
                None => "exhaustive".to_string(),
                Some(Bound::States) => format!(
                    "stopped at the bound of {max_states} states: NOT exhaustive (raise --max-states)"
                ),
                Some(Bound::Memory) => format!(
                    "stopped at the memory bound of {} MiB (estimated {:.1} MiB held): NOT exhaustive (raise --max-memory-mib)",
                    max_memory_bytes >> 20,
                    report.memory_bytes as f64 / f64::from(1 << 20)
                ),
            }
        ),
    )?;
    let reproduce = |commands: &[String], choices: &[usize]| {
        let choices: Vec<String> = choices.iter().map(usize::to_string).collect();
        format!(
            "chauffeur generate {system_path} --mode {} --policy scripted --choices \"{}\" --commands \"{}\"",
            mode.as_str(),
            choices.join(" "),
            commands.join(" ")
        )
    };
    if report.violations.is_empty() {
        output::line(&mut out, "violations: none")?;
    }
    for finding in &report.violations {
        output::line(
            &mut out,
            &format!(
                "violation: {} at {}{}: {}\n  reproduce: {}",
                finding.violation.kind.as_str(),
                finding.violation.terminal,
                match (&finding.violation.task, finding.at_end) {
                    (_, true) => " (at end of input)".to_string(),
                    (Some(task), false) => format!(" (end of {task})"),
                    (None, false) => String::new(),
                },
                finding.violation.message,
                reproduce(&finding.path.commands, &finding.path.choices)
            ),
        )?;
    }
    if report.refusals.is_empty() {
        output::line(&mut out, "refused tasks: none")?;
    }
    for refusal in &report.refusals {
        output::line(
            &mut out,
            &format!(
                "refused task: {} is offered by the central grammar, but {} refuses `{}`\n  reproduce: {}",
                refusal.task,
                refusal.component,
                refusal.command,
                reproduce(&refusal.path.commands, &refusal.path.choices)
            ),
        )?;
    }
    if report.n_deadlocks == 0 {
        output::line(
            &mut out,
            if !report.is_exhaustive() {
                "deadlocks: not judged (not exhaustive)"
            } else {
                "deadlocks: none"
            },
        )?;
    } else {
        output::line(
            &mut out,
            &format!(
                "deadlocks: {} states from which no command sequence can finish",
                report.n_deadlocks
            ),
        )?;
        for path in &report.deadlocks {
            output::line(
                &mut out,
                &format!("  reached by: {}", reproduce(&path.commands, &path.choices)),
            )?;
        }
    }
    if !report.is_exhaustive() {
        output::line(
            &mut out,
            "task commands never accepted: not judged (not exhaustive)",
        )?;
    } else if report.never_accepted.is_empty() {
        output::line(&mut out, "task commands never accepted: none")?;
    } else {
        output::line(
            &mut out,
            &format!(
                "task commands never accepted: {}",
                report.never_accepted.join(" ")
            ),
        )?;
    }
    Ok(if report.has_findings() {
        ExitCode::from(1)
    } else if !report.is_exhaustive() {
        ExitCode::from(EXIT_BOUNDED)
    } else {
        ExitCode::SUCCESS
    })
}
