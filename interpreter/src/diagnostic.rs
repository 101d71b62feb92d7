//! The interpreter's diagnostic codes: what can be wrong in a bindings file.
//!
//! The codes keep the `G04x` ids they had when the grammar crate declared them (users and
//! scripts grep for them); the interpreter declares them now, since it is what reads bindings.
//! [`Code`] converts into the shared value type [`chauffeur_diagnostics::Code`], which is what
//! a [`Diagnostic`](chauffeur_grammar::Diagnostic)'s `code()` returns; the two compare equal
//! when they name the same code. No id here is one of the grammar's (a test checks it).
//!
//! This module only names the codes; the checks that raise them live in [`crate::binding`].

chauffeur_diagnostics::code_table! {
    BindingSyntax = "G040", Error, "A bindings file is not valid TOML of the expected shape (an unknown or missing field, an unknown limb, control, action or `to` value), or an action that does not move its control.";
    UnboundTerminal = "G041", Error, "A terminal of the system has no binding.";
    UnknownTerminal = "G042", Error, "A binding names a terminal the system does not have.";
    BoundTwice = "G043", Error, "A terminal is bound by two bindings.";
    NumberOutOfRange = "G044", Error, "A number is not finite or is outside its physical range.";
    FieldNotForAction = "G045", Error, "A field is given that the binding's action does not use (`limb` on an event, `rim_angle_deg` on a grab of anything but the wheel).";
    LimbCannotWork = "G046", Error, "A limb is bound to a control it cannot work (feet work the pedals, hands the rest).";
    UnknownTask = "G047", Error, "A `[[task]]` table names a command that is not a planner command of the system.";
    TaskTwice = "G048", Error, "A planner command has two `[[task]]` tables.";
}

#[cfg(test)]
mod test {
    use super::*;
    use chauffeur_diagnostics::{Code as DiagnosticCode, Severity};

    #[test]
    fn codes_are_unique_errors_and_none_is_a_grammar_code() {
        let grammar: std::collections::HashSet<&str> = chauffeur_grammar::Code::ALL
            .iter()
            .map(|code| code.as_str())
            .collect();
        let mut seen = std::collections::HashSet::new();
        for code in Code::ALL {
            assert!(seen.insert(code.as_str()), "{code} twice");
            assert!(
                !grammar.contains(code.as_str()),
                "{code} is also a grammar code"
            );
            assert_eq!(code.severity(), Severity::Error, "{code}");
            assert_eq!(DiagnosticCode::from(*code).as_str(), code.as_str());
        }
    }
}
