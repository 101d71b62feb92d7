//! Why the generator could not go on.

/// The generator hit one of its bounds, or a choice policy returned a bad answer.
///
/// Opaque: ask it what happened. With the default [`Config`](super::Config) the bounds are only
/// reached by grammars whose states hold hundreds of thousands of forms; the message says which
/// bound to raise.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GenerateError {
    kind: GenerateErrorKind,
}

#[derive(Clone, Debug, PartialEq, Eq)]
enum GenerateErrorKind {
    FormLimit { forms: usize, limit: usize },
    StepLimit { steps: usize, limit: usize },
    BadChoice { chosen: usize, n_options: usize },
    Internal(&'static str),
}

impl GenerateError {
    pub(crate) fn form_limit(forms: usize, limit: usize) -> GenerateError {
        GenerateError {
            kind: GenerateErrorKind::FormLimit { forms, limit },
        }
    }

    pub(crate) fn step_limit(steps: usize, limit: usize) -> GenerateError {
        GenerateError {
            kind: GenerateErrorKind::StepLimit { steps, limit },
        }
    }

    pub(crate) fn bad_choice(chosen: usize, n_options: usize) -> GenerateError {
        GenerateError {
            kind: GenerateErrorKind::BadChoice { chosen, n_options },
        }
    }

    pub(crate) fn internal(what: &'static str) -> GenerateError {
        GenerateError {
            kind: GenerateErrorKind::Internal(what),
        }
    }

    /// Whether a state had more sentential forms than [`Config::max_forms`](super::Config).
    pub fn is_form_limit(&self) -> bool {
        matches!(self.kind, GenerateErrorKind::FormLimit { .. })
    }

    /// Whether one update took more steps (expansions and symbols written) than [`Config::max_steps`](super::Config).
    pub fn is_step_limit(&self) -> bool {
        matches!(self.kind, GenerateErrorKind::StepLimit { .. })
    }

    /// Whether a choice policy chose an option that does not exist.
    pub fn is_bad_choice(&self) -> bool {
        matches!(self.kind, GenerateErrorKind::BadChoice { .. })
    }
}

impl std::fmt::Display for GenerateError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.kind {
            GenerateErrorKind::FormLimit { forms, limit } => write!(
                f,
                "a state grew to {forms} sentential forms, which exceeds the limit of {limit}; \
                 consider raising --max-forms or making the grammar less ambiguous"
            ),
            GenerateErrorKind::StepLimit { steps, limit } => write!(
                f,
                "one state update took {steps} steps (expansions and symbols written), which exceeds the limit of {limit}; \
                 consider raising --max-steps or making the grammar less ambiguous"
            ),
            GenerateErrorKind::BadChoice { chosen, n_options } => write!(
                f,
                "the choice policy chose option {chosen} of {n_options} (options count from 0)"
            ),
            GenerateErrorKind::Internal(what) => write!(f, "internal error: {what}"),
        }
    }
}

impl std::error::Error for GenerateError {}
