//! The data-driven suite of `grammar/testdata/` (see its README): every diagnostics case, and
//! every generation case in both modes. No skips.

use chauffeur_grammar::generator::{Config, FirstPolicy, Generator, IgnoreReason, Mode};
use chauffeur_grammar::{check_text, Grammar};
use serde::Deserialize;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[derive(Deserialize)]
struct Cases<T> {
    case: Vec<T>,
}

#[derive(Deserialize)]
struct DiagnosticCase {
    name: String,
    grammar: Option<String>,
    file: Option<String>,
    expect: Vec<String>,
    message: Option<String>,
}

#[derive(Deserialize)]
struct GenerateCase {
    name: String,
    grammar: Option<String>,
    file: Option<String>,
    commands: String,
    paper: Vec<String>,
    eager: Vec<String>,
}

fn read<T: for<'de> Deserialize<'de>>(name: &str) -> Vec<T> {
    let path = root().join("grammar/testdata").join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let cases: Cases<T> = toml::from_str(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
    cases.case
}

fn source(name: &str, grammar: &Option<String>, file: &Option<String>) -> (String, String) {
    match (grammar, file) {
        (Some(text), None) => (format!("{name}.cfg"), text.clone()),
        (None, Some(file)) => {
            let path = root().join("scenarios/grammars").join(file);
            let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{file}: {e}"));
            (file.clone(), text)
        }
        _ => panic!("case `{name}`: give exactly one of `grammar` and `file`"),
    }
}

#[test]
fn diagnostics() {
    let mut failures = Vec::new();
    for case in read::<DiagnosticCase>("diagnostics.toml") {
        let (path, text) = source(&case.name, &case.grammar, &case.file);
        let report = check_text(&path, &text);
        let got: Vec<String> = report
            .diagnostics()
            .iter()
            .map(|d| {
                let (line, col) = report.file().line_col(d.span().start as usize);
                format!("{}@{line}:{col}", d.code())
            })
            .collect();
        if got != case.expect {
            failures.push(format!(
                "{}:\n  expected {:?}\n  got      {:?}\n{}",
                case.name,
                case.expect,
                got,
                report.render()
            ));
            continue;
        }
        if let Some(message) = &case.message {
            let first = report
                .diagnostics()
                .first()
                .map(|d| d.message().to_string());
            if first.as_deref() != Some(message.as_str()) {
                failures.push(format!(
                    "{}: message {first:?}, expected {message:?}",
                    case.name
                ));
            }
        }
        // A grammar with errors is never half-loaded.
        let has_errors = report.n_errors() > 0;
        assert_eq!(report.grammar().is_none(), has_errors, "{}", case.name);
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n\n"));
}

fn play(grammar: &Grammar, mode: Mode, commands: &str) -> Vec<String> {
    let config = Config {
        mode,
        ..Config::default()
    };
    let mut generator = Generator::new(grammar, config, FirstPolicy).expect("generator");
    let mut lines = Vec::new();
    for command in commands.split_whitespace() {
        let reaction = generator.react_named(command).expect("reaction");
        let line = match reaction.reason() {
            None => {
                let emitted: Vec<_> = reaction.emitted().collect();
                format!("{command}: {}", generator.names(&emitted).join(" "))
            }
            Some(IgnoreReason::UnknownCommand) => format!("{command}: ignored (unknown command)"),
            Some(IgnoreReason::NotValidNow { valid }) => {
                let mut names: Vec<_> =
                    valid.iter().map(|&c| grammar.nonterminal_name(c)).collect();
                if names.is_empty() {
                    names.push("none");
                }
                format!(
                    "{command}: ignored (not valid now; valid: {})",
                    names.join(" ")
                )
            }
        };
        lines.push(line.trim_end().to_string());
    }
    let ending = generator.finish().expect("finish");
    lines.push(if ending.complete {
        format!(
            "end: complete {}",
            generator.names(&ending.emitted).join(" ")
        )
        .trim_end()
        .to_string()
    } else {
        "end: incomplete".to_string()
    });
    lines
}

#[test]
fn generate_in_both_modes() {
    let mut failures = Vec::new();
    for case in read::<GenerateCase>("generate.toml") {
        let (path, text) = source(&case.name, &case.grammar, &case.file);
        let loaded = check_text(&path, &text)
            .into_result()
            .unwrap_or_else(|e| panic!("{}: {}", case.name, e.render()));
        for (mode, expected) in [(Mode::Paper, &case.paper), (Mode::Eager, &case.eager)] {
            let got = play(&loaded.grammar, mode, &case.commands);
            if &got != expected {
                failures.push(format!(
                    "{} ({}):\n  expected {expected:?}\n  got      {got:?}",
                    case.name,
                    mode.as_str()
                ));
            }
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n\n"));
}
