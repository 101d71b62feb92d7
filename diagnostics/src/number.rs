//! Numbers read from files: how a message shows one, and the check every reader makes where it
//! reads one (finite, and in the range the field accepts).
//!
//! Each reader keeps its own ranges and codes; this is only the shared shape of the refusal:
//! `` `field` is VALUE, expected RANGE `` at the value, with `help: e.g. `field = EXAMPLE``.

use crate::{Code, Diagnostic, Label, Span};

/// A number as a message shows it: plain when it reads well, in exponent form when huge or tiny
/// (from a million up, under 1e-4: `1e6`, `1e300`, not three hundred digits).
pub fn shown_number(value: f64) -> String {
    let magnitude = value.abs();
    if value.is_finite() && magnitude != 0.0 && !(1e-4..1e6).contains(&magnitude) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

/// `value`, read at `at` for `field`, if it is finite and `accepts` it; else a diagnostic of
/// `code` saying what was read and what is `expected` (the range, in words), with an `example`.
pub fn checked_number(
    code: impl Into<Code>,
    field: &str,
    value: f64,
    at: Span,
    accepts: impl Fn(f64) -> bool,
    expected: &str,
    example: &str,
) -> Result<f64, Diagnostic> {
    if value.is_finite() && accepts(value) {
        Ok(value)
    } else {
        Err(Diagnostic::new(
            code,
            format!("`{field}` is {}, expected {expected}", shown_number(value)),
            Label::new(at, "here"),
        )
        .with_help(format!("e.g. `{field} = {example}`")))
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn numbers_read_plainly_unless_huge_or_tiny() {
        for (value, shown) in [
            (0.0, "0"),
            (-1.5, "-1.5"),
            (999_999.0, "999999"),
            (1e6, "1e6"),
            (1e300, "1e300"),
            (1e-5, "1e-5"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            assert_eq!(shown_number(value), shown, "{value}");
        }
    }
}
