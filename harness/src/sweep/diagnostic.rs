//! The sweep file's diagnostic codes (`H05x`): what can be wrong in a sweep file
//! (`scenarios/sweeps/*.toml`, docs/sweep-file.md) before anything runs. Each converts into the
//! shared value type [`chauffeur_diagnostics::Code`]; none is a scenario (`H0[01]x`), grammar,
//! interpreter or physics code (a test checks it).
//!
//! This module only names the codes; the checks that raise them live in [`super::file`] and
//! [`super::amplitude`].

chauffeur_diagnostics::code_table! {
    SweepCannotRead = "H050", Error, "The sweep file, or a scenario or disturbance file it names, cannot be read: missing, a folder, not UTF-8, or larger than the cap.";
    SweepShape = "H051", Error, "The sweep file is not valid TOML of the expected shape: a missing or unknown field, a value of the wrong type, an empty list.";
    SweepOutOfRange = "H052", Error, "A number outside its accepted range (`amplitude_scale`, `seeds`), or a grid larger than the cap.";
    SweepUnknownValue = "H053", Error, "A `policy` or `plant` that is not one of the accepted words.";
    SweepDuplicate = "H054", Error, "An axis names the same value twice (the grid would run the same run twice).";
    SweepScaleCannotApply = "H055", Error, "An `amplitude_scale` that cannot be applied to a disturbance: a road class scaled by other than a power of two, or a scaled amplitude outside the disturbance file's ranges.";
    SweepDisturbanceTooShort = "H056", Error, "A disturbance that lasts less than the longest `stop_after_s` of the sweep's scenarios (as a scenario's `H007`).";
}

impl Code {
    /// The `help:` line of this code's diagnostics when nothing more telling is said.
    pub fn help(self) -> &'static str {
        "docs/sweep-file.md lists every field, its type and its range"
    }
}

#[cfg(test)]
mod test {
    use super::*;
    use chauffeur_diagnostics::{Code as DiagnosticCode, Severity};
    use std::collections::HashSet;

    #[test]
    fn codes_are_unique_errors_and_none_is_another_tables() {
        let others: HashSet<&str> = chauffeur_grammar::Code::ALL
            .iter()
            .map(|c| c.as_str())
            .chain(
                chauffeur_interpreter::diagnostic::Code::ALL
                    .iter()
                    .map(|c| c.as_str()),
            )
            .chain(
                chauffeur_physics::diagnostic::Code::ALL
                    .iter()
                    .map(|c| c.as_str()),
            )
            .chain(crate::diagnostic::Code::ALL.iter().map(|c| c.as_str()))
            .collect();
        let mut seen = HashSet::new();
        for code in Code::ALL {
            assert!(seen.insert(code.as_str()), "{code} twice");
            assert!(code.as_str().starts_with("H05"), "{code}");
            assert!(!others.contains(code.as_str()), "{code} clashes");
            assert_eq!(code.severity(), Severity::Error, "{code}");
            assert_eq!(DiagnosticCode::from(*code).as_str(), code.as_str());
        }
    }

    #[test]
    fn the_sweep_doc_lists_every_code() {
        let doc = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/sweep-file.md"),
        )
        .unwrap_or_default();
        for code in Code::ALL {
            let row = format!("| `{code}` | {} |", code.doc());
            assert!(doc.contains(&row), "docs/sweep-file.md lacks {row}");
        }
    }
}
