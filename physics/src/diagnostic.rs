//! The physics crate's diagnostic codes: what can be wrong in a cockpit file (`P00x`), a
//! disturbance file (`P01x`) or the robot's URDF (`P02x`), one code per kind of problem (not
//! per message). Each converts into the shared value type [`chauffeur_diagnostics::Code`].
//!
//! This module only names the codes; the checks that raise them live in `cockpit/config.rs`,
//! `disturbance.rs` and `robot/`, and `location.rs` builds the diagnostics.

chauffeur_diagnostics::code_table! {
    CannotRead = "P000", Error, "The file cannot be read: missing, a folder, not UTF-8, or larger than the cap.";
    CockpitShape = "P001", Error, "Cockpit: not valid TOML, or a value of the wrong type or shape.";
    CockpitOutOfRange = "P002", Error, "Cockpit: a number outside its accepted range, or too stiff or damped for its pedal at the longest (2 ms) physics step.";
    CockpitField = "P003", Error, "Cockpit: a required field is missing, or a field is not one the section knows.";
    DisturbanceShape = "P010", Error, "Disturbance: not valid TOML, or a value of the wrong type or shape.";
    DisturbanceOutOfRange = "P011", Error, "Disturbance: a number outside its accepted range, or out of order with another (a sweep that ends before it starts, a point before the previous one).";
    DisturbanceContents = "P012", Error, "Disturbance: an unknown name (axis, road class, suspension, side), a field that does not belong with the others, or too many entries.";
    DisturbanceStep = "P013", Error, "Disturbance: the sample step asked of the loader is outside 1e-5 to 0.1 s (the caller's error, not the file's).";
    UrdfSyntax = "P020", Error, "URDF: malformed XML, or XML that urdf-rs cannot read as a robot.";
    UrdfOutOfRange = "P021", Error, "URDF: a number outside its accepted range, a zero axis, or an inertia that no body can have.";
    UrdfStructure = "P022", Error, "URDF: the elements do not make a robot (a missing attribute, a duplicate or unknown name, too deep a nesting, a collision mesh).";
}

impl Code {
    /// The `help:` line every diagnostic of this code carries: where the rules are written.
    pub fn help(self) -> &'static str {
        match self {
            Code::CannotRead => "check the path; an input file is UTF-8 text of at most 16 MiB",
            Code::CockpitShape | Code::CockpitOutOfRange | Code::CockpitField => {
                "docs/cockpit-file.md lists every field, its type and its range"
            }
            Code::DisturbanceShape | Code::DisturbanceOutOfRange | Code::DisturbanceContents => {
                "docs/disturbance-file.md lists every table, field and range"
            }
            Code::DisturbanceStep => "the sample step is the simulation's, not the file's",
            Code::UrdfSyntax | Code::UrdfOutOfRange | Code::UrdfStructure => {
                "docs/robot-file.md lists what the URDF is checked for, and each range"
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_unique_and_each_doc_lists_its_own() {
        let mut seen = std::collections::HashSet::new();
        for code in Code::ALL {
            assert!(seen.insert(code.as_str()), "{code} twice");
        }
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        for (prefix, doc) in [
            ("P00", "docs/cockpit-file.md"),
            ("P01", "docs/disturbance-file.md"),
            ("P02", "docs/robot-file.md"),
        ] {
            let text = std::fs::read_to_string(root.join(doc)).unwrap_or_default();
            for code in Code::ALL.iter().filter(|c| c.as_str().starts_with(prefix)) {
                if *code == Code::CannotRead {
                    continue;
                }
                let row = format!("| `{code}` | {} |", code.doc());
                assert!(text.contains(&row), "{doc} lacks {row}");
            }
            assert!(text.contains("| `P000` |"), "{doc} lacks P000");
        }
    }
}
