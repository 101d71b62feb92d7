//! Mistakes a driving examiner would fail, each a one-line change of the shipped cockpit's
//! files (a grammar, the system or the bindings): `verify` must report every one, with the
//! kind the row names, while the unchanged cockpit verifies clean (`tests/verify.rs`).
//!
//! Each row copies `scenarios/` to a fresh folder, replaces its text — which must occur
//! exactly once in the file, so a row breaks loudly when the shipped file changes under it —
//! and verifies the copy exhaustively.

use chauffeur_interpreter::{load_system, verify, Report, VerifyConfig, ViolationKind};
use std::path::{Path, PathBuf};

/// What `verify` must report for a mutation.
enum Expect {
    /// A reachable violation of this kind.
    Violation(ViolationKind),
    /// A task offered by the central grammar but refused by a component.
    Refused(&'static str),
}

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_tree(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), &target).unwrap();
        }
    }
}

/// The shipped cockpit with `from` replaced by `to` in `file` (relative to `scenarios/`),
/// verified.
fn verify_mutated(name: &str, file: &str, from: &str, to: &str) -> Report {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let dir: PathBuf =
        std::env::temp_dir().join(format!("chauffeur-examiner-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    copy_tree(&root.join("scenarios"), &dir);
    let path = dir.join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        text.matches(from).count(),
        1,
        "{name}: `{from}` must occur exactly once in {file}"
    );
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    let loaded = load_system(&dir.join("systems/cockpit.toml"))
        .unwrap_or_else(|errors| panic!("{name}: the mutated cockpit loads: {errors:?}"));
    let bindings = loaded.bindings.expect("bindings");
    let report = verify(
        &loaded.system,
        &bindings,
        &VerifyConfig::default(),
        |_, _| {},
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"));
    let _ = std::fs::remove_dir_all(&dir);
    report
}

fn check(name: &str, file: &str, from: &str, to: &str, expect: Expect) {
    let report = verify_mutated(name, file, from, to);
    let found = match &expect {
        Expect::Violation(kind) => report.violations.iter().any(|f| f.violation.kind == *kind),
        Expect::Refused(task) => report.refusals.iter().any(|r| r.task == *task),
    };
    assert!(
        found,
        "{name}: expected {}, verify found violations {:?} and refusals {:?}",
        match expect {
            Expect::Violation(kind) => kind.as_str().to_string(),
            Expect::Refused(task) => format!("{task} refused"),
        },
        report
            .violations
            .iter()
            .map(|f| (f.violation.kind.as_str(), f.violation.terminal.as_str()))
            .collect::<Vec<_>>(),
        report
            .refusals
            .iter()
            .map(|r| (r.task.as_str(), r.command.as_str()))
            .collect::<Vec<_>>()
    );
}

macro_rules! mistakes {
    ($($name:ident: $file:literal, $from:literal => $to:literal, $expect:expr;)*) => {
        $(
            #[test]
            #[allow(unused_imports)]
            fn $name() {
                use Expect::*;
                use ViolationKind::*;
                check(stringify!($name), $file, $from, $to, $expect);
            }
        )*
    };
}

mistakes! {
    // The bindings: the left foot put on the brake.
    left_foot_on_the_brake: "bindings/cockpit.toml",
        "terminal = \"brake.RFB\"\nlimb = \"right_foot\"" => "terminal = \"brake.RFB\"\nlimb = \"left_foot\"",
        Violation(PedalFoot);
    // The clutch grammar loses its way up from fully down: every shift needs it, so the
    // central grammar offers a ShiftUp the clutch refuses.
    clutch_that_cannot_come_up: "grammars/clutch.cfg",
        "Down -> ClutchOut 'CUP' 'LFO' S | " => "Down -> ",
        Refused("ShiftUp");
}
