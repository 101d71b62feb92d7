//! Loading the bindings a system names, with their diagnostics on standard error.

use crate::output::Failure;
use chauffeur_grammar::system::System;
use chauffeur_grammar::{unreadable, Diagnostic, SourceFile};
use chauffeur_interpreter::{load_bindings, BindingSet};

/// The bindings' diagnostics, each with its file (for `check`), or the bindings.
pub fn check_for(system: &System) -> Result<Option<BindingSet>, Vec<(SourceFile, Diagnostic)>> {
    let Some(path) = system.bindings_path() else {
        return Ok(None);
    };
    let file = match SourceFile::read(path) {
        Ok(file) => file,
        Err(error) => {
            let (origin, span) = match system.bindings_origin() {
                Some(origin) => origin,
                None => return Err(vec![unreadable(&path.display().to_string(), &error)]),
            };
            let diagnostic = Diagnostic::new(
                chauffeur_grammar::Code::CannotRead,
                format!("cannot read the bindings `{}`: {error}", path.display()),
                chauffeur_grammar::Label::new(span, "this file"),
            )
            .with_help("paths are relative to the system file's folder");
            return Err(vec![(origin.clone(), diagnostic)]);
        }
    };
    load_bindings(&file, system)
        .map(Some)
        .map_err(|diagnostics| diagnostics.into_iter().map(|d| (file.clone(), d)).collect())
}

/// The bindings for running; errors are printed and end the run.
pub fn load_for(system: &System) -> Result<Option<BindingSet>, Failure> {
    check_for(system).map_err(|diagnostics| {
        for (file, diagnostic) in &diagnostics {
            eprintln!("{}\n", diagnostic.render(file));
        }
        Failure::Message(format!(
            "the bindings of {} have errors; run `chauffeur check {}` for the list",
            system.path(),
            system.path()
        ))
    })
}
