//! `chauffeur verify SYSTEM`.

use crate::output::{self, Failure};
use chauffeur_grammar::generator::Config;
use chauffeur_grammar::system::check_system;
use chauffeur_interpreter::{verify, VerifyConfig};
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

pub fn run(path: &Path, max_states: usize, config: Config) -> Result<ExitCode, Failure> {
    let system = check_system(path).into_system().map_err(|report| {
        eprintln!("{}", report.render());
        Failure::Message(format!(
            "{} has errors; run `chauffeur check {}` for the list",
            path.display(),
            path.display()
        ))
    })?;
    let Some(bindings) = crate::bindings::load_for(&system)? else {
        return Err(Failure::Message(format!(
            "{} names no bindings; consider adding `bindings = \"…\"` so the model can check the terminals",
            path.display()
        )));
    };
    let mode = config.mode;
    let settings = VerifyConfig {
        max_states,
        generator: config,
    };
    let started = Instant::now();
    let mut last_report = Instant::now();
    let report = verify(&system, &bindings, &settings, |states, transitions| {
        if last_report.elapsed().as_secs_f64() >= 1.0 {
            eprintln!("chauffeur: verify: {states} states, {transitions} transitions so far");
            last_report = Instant::now();
        }
    })
    .map_err(Failure::Message)?;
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
            if report.truncated {
                format!("stopped at the bound of {max_states} states: NOT exhaustive (raise --max-states)")
            } else {
                "exhaustive".to_string()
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
                if finding.at_end {
                    " (at end of input)"
                } else {
                    ""
                },
                finding.violation.message,
                reproduce(&finding.path.commands, &finding.path.choices)
            ),
        )?;
    }
    if report.n_deadlocks == 0 {
        output::line(
            &mut out,
            if report.truncated {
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
    if report.never_accepted.is_empty() {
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
    Ok(if report.is_clean() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
