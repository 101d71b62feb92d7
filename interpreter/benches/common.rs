//! The cockpit system and its bindings, for the benchmarks.

#![allow(dead_code)]

use chauffeur_grammar::system::{check_system, System};
use chauffeur_grammar::SourceFile;
use chauffeur_interpreter::{load_bindings, BindingSet};
use std::path::Path;

pub fn cockpit() -> (System, BindingSet) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let system = check_system(&root.join("scenarios/systems/cockpit.toml"))
        .into_system()
        .unwrap_or_else(|r| panic!("{}", r.render()));
    let file = SourceFile::read(system.bindings_path().expect("bindings")).expect("bindings file");
    let bindings = load_bindings(&file, &system).unwrap_or_else(|d| panic!("{d:?}"));
    (system, bindings)
}

pub fn quantile(times: &[u64], q: f64) -> u64 {
    let mut sorted = times.to_vec();
    sorted.sort_unstable();
    let idx = ((sorted.len() as f64 - 1.0) * q).round() as usize;
    sorted.get(idx).copied().unwrap_or(0)
}
