//! `chauffeur check FILE…`.

use crate::output::{self, Failure};
use chauffeur_grammar::{check, unreadable, SourceFile};
use std::path::PathBuf;
use std::process::ExitCode;

pub fn run(files: &[PathBuf], json: bool) -> Result<ExitCode, Failure> {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut n_errors = 0;
    let mut n_warnings = 0;
    let mut json_items = Vec::new();
    for path in files {
        let (file, diagnostics) = match SourceFile::read(path) {
            Ok(file) => {
                let report = check(file);
                (report.file().clone(), report.diagnostics().to_vec())
            }
            Err(error) => {
                let (file, diagnostic) = unreadable(&path.display().to_string(), &error);
                (file, vec![diagnostic])
            }
        };
        for diagnostic in &diagnostics {
            match diagnostic.severity() {
                chauffeur_grammar::Severity::Error => n_errors += 1,
                chauffeur_grammar::Severity::Warning => n_warnings += 1,
            }
            if json {
                json_items.push(diagnostic.to_json(&file));
            } else {
                output::line(&mut out, &format!("{}\n", diagnostic.render(&file)))?;
            }
        }
        if !json && diagnostics.is_empty() {
            output::line(&mut out, &format!("{}: ok", file.path()))?;
        }
    }
    if json {
        output::line(&mut out, &serde_json::Value::Array(json_items).to_string())?;
    } else if n_errors + n_warnings > 0 {
        output::line(
            &mut out,
            &format!(
                "{n_errors} error{}, {n_warnings} warning{}",
                plural(n_errors),
                plural(n_warnings)
            ),
        )?;
    }
    Ok(if n_errors > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}
