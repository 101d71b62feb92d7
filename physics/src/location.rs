//! What the physics crate's input files (cockpit, disturbance, URDF) share: their error
//! ([`FileError`]: the file and a [`Diagnostic`] with a `P0xx` code from
//! [`crate::diagnostic::Code`], shown on one line as `file:line:col: error: message` or
//! rendered with its source snippet) built from a byte span, a reader that refuses a file
//! larger than a cap before reading it whole, and the accepted range of a number.
//! The capped reader itself is the diagnostics crate's, shared by every input of the workspace.

use crate::diagnostic::Code;
use chauffeur_diagnostics::{
    escape_controls, Code as DiagnosticCode, Diagnostic, Label, SourceFile, Span,
};

/// The most an input file may hold, bytes: the same cap as every other input's.
pub const MAX_INPUT_BYTES: u64 = chauffeur_diagnostics::MAX_SOURCE_BYTES;

/// A physics input file that cannot be used: the file's text and one [`Diagnostic`] about it.
///
/// Its `Display` is the one line of docs/design.md §3 (`file:line:col: error: message`, or
/// `file: error: message` for a file that could not be read); [`FileError::render`] adds the
/// code, the source snippet with a caret under the value, and the help.
#[derive(Clone, Debug)]
pub struct FileError {
    file: SourceFile,
    diagnostic: Diagnostic,
    /// Whether the diagnostic has a place in the file (not so for a file that could not be
    /// read, or a caller's wrong argument).
    placed: bool,
}

impl FileError {
    /// The diagnostic.
    pub fn diagnostic(&self) -> &Diagnostic {
        &self.diagnostic
    }

    /// The file it is about (empty text when the file could not be read).
    pub fn file(&self) -> &SourceFile {
        &self.file
    }

    /// The kind of problem.
    pub fn code(&self) -> DiagnosticCode {
        self.diagnostic.code()
    }

    /// The header line, the snippet and the help, as `chauffeur check` draws a grammar's.
    pub fn render(&self) -> String {
        if !self.placed {
            // No position to give: the `file: error:` line with its code, and no snippet.
            let mut out = format!(
                "{}: error: {} [{}]",
                escape_controls(self.file.path()),
                escape_controls(self.diagnostic.message()),
                self.diagnostic.code()
            );
            if let Some(help) = self.diagnostic.help() {
                out.push_str(&format!("\n  = help: {}", escape_controls(help)));
            }
            return out;
        }
        self.diagnostic.render(&self.file)
    }
}

impl std::fmt::Display for FileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let message = self.diagnostic.message();
        if !self.placed {
            return write!(f, "{}: error: {message}", self.file.path());
        }
        let (line, col) = self.file.line_col(self.diagnostic.span().start as usize);
        write!(f, "{}:{line}:{col}: error: {message}", self.file.path())
    }
}

impl std::error::Error for FileError {}

/// Declares a loader's error type: an opaque [`FileError`] with its accessors.
macro_rules! file_error {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Debug)]
        pub struct $name(crate::location::FileError);

        impl $name {
            /// The diagnostic.
            pub fn diagnostic(&self) -> &chauffeur_diagnostics::Diagnostic {
                self.0.diagnostic()
            }

            /// The file it is about (empty text when the file could not be read).
            pub fn file(&self) -> &chauffeur_diagnostics::SourceFile {
                self.0.file()
            }

            /// The kind of problem (a [`crate::diagnostic::Code`]).
            pub fn code(&self) -> chauffeur_diagnostics::Code {
                self.0.code()
            }

            /// The header line (`file:line:col: error: message [code]`), the source snippet
            /// with a caret under the value, and the help.
            pub fn render(&self) -> String {
                self.0.render()
            }
        }

        impl From<crate::location::FileError> for $name {
            fn from(error: crate::location::FileError) -> $name {
                $name(error)
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                self.0.fmt(f)
            }
        }

        impl std::error::Error for $name {}
    };
}
pub(crate) use file_error;

/// The error `message` of kind `code` about `span` of `text` (clamped to the text and to
/// character boundaries): the caret underlines the span, the value when it is known.
pub(crate) fn located(
    path: &str,
    text: &str,
    code: Code,
    span: std::ops::Range<usize>,
    message: impl Into<String>,
) -> FileError {
    let boundary = |offset: usize| {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        offset
    };
    let start = boundary(span.start);
    let end = boundary(span.end).max(start);
    let file = SourceFile::new(path, text);
    let diagnostic = Diagnostic::new(code, message, Label::new(Span::new(start, end), ""))
        .with_help(code.help());
    FileError {
        file,
        diagnostic,
        placed: true,
    }
}

/// The error `message` of kind `code` about the file at `path` as a whole, with no place in
/// it: shown as `path: error: message`.
pub(crate) fn unplaced(path: &str, code: Code, message: impl Into<String>) -> FileError {
    FileError {
        file: SourceFile::new(path, ""),
        diagnostic: Diagnostic::new(code, message, Label::new(Span::new(0, 0), ""))
            .with_help(code.help()),
        placed: false,
    }
}

/// A TOML syntax or shape error of kind `code`, placed where the parser stopped (its span
/// underlined), on one line.
pub(crate) fn toml_error(path: &str, text: &str, code: Code, error: &toml::de::Error) -> FileError {
    located(
        path,
        text,
        code,
        error.span().unwrap_or(0..0),
        error.message().trim().replace('\n', " "),
    )
}

/// `line:col` of byte `offset` of `text` (as [`located`] places it), for a message that points
/// at a second place.
pub(crate) fn line_col(text: &str, offset: usize) -> String {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let (line, col) = SourceFile::new("", text).line_col(offset);
    format!("{line}:{col}")
}

/// Reads a whole text file of at most [`MAX_INPUT_BYTES`] (the one cap every input of
/// chauffeur has, through the diagnostics crate's reader); `what` names it in messages (`the
/// cockpit file`). The error (code `P000`) shows as `path: error: cannot read the cockpit
/// file: …`.
pub(crate) fn read_capped(path: &std::path::Path, what: &str) -> Result<String, FileError> {
    chauffeur_diagnostics::read_to_string_capped(path, MAX_INPUT_BYTES).map_err(|e| {
        unplaced(
            &path.display().to_string(),
            Code::CannotRead,
            format!("cannot read {what}: {e}"),
        )
    })
}

/// The byte ranges of an inline array's elements within its text (`[1, 2, 3]`), or none if it
/// cannot be read again.
pub(crate) fn element_spans(array_text: &str) -> Vec<std::ops::Range<usize>> {
    // Spans are only kept in a document: the array is read again as one (`v = …`).
    #[derive(serde::Deserialize)]
    struct Document {
        v: Vec<toml::Spanned<toml::Value>>,
    }
    const KEY: usize = "v = ".len();
    toml::from_str::<Document>(&format!("v = {array_text}"))
        .map(|doc| {
            doc.v
                .iter()
                .map(|item| item.span().start - KEY..item.span().end - KEY)
                .collect()
        })
        .unwrap_or_default()
}

/// A number as a message shows it (the one rule every reader uses).
pub(crate) use chauffeur_diagnostics::shown_number as shown;

/// What a number read from a file must be: a quantity between two bounds (both included),
/// in a unit. Each file type keeps its ranges in one table, which its documentation quotes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// What the number is, with its article (`a mass`).
    pub quantity: &'static str,
    /// The smallest accepted value.
    pub min: f64,
    /// The largest accepted value.
    pub max: f64,
    /// The unit as written after the bounds (`kg`, `N·m/rad`; empty for a pure number).
    pub unit: &'static str,
}

/// A [`Range`], written short for the range tables: `r("a mass", 0.1, 50.0, "kg")`.
pub(crate) const fn r(quantity: &'static str, min: f64, max: f64, unit: &'static str) -> Range {
    Range {
        quantity,
        min,
        max,
        unit,
    }
}

/// The range named `name` in a table of named ranges; a name missing from the table accepts
/// nothing, so the tests that read every bundled file find it.
pub(crate) fn range_named(table: &[(&str, Range)], name: &str) -> Range {
    table
        .iter()
        .find(|(field, _)| *field == name)
        .map_or(Range::NOTHING, |(_, range)| *range)
}

impl Range {
    /// The range no number is in (for a field missing from its table).
    pub(crate) const NOTHING: Range = r("a number", f64::INFINITY, f64::NEG_INFINITY, "");

    /// Whether `value` is accepted (never a NaN).
    pub fn contains(&self, value: f64) -> bool {
        value >= self.min && value <= self.max
    }

    /// `a mass between 0.1 and 50 kg`.
    pub fn expected(&self) -> String {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        format!(
            "{} between {} and {}{unit}",
            self.quantity,
            shown(self.min),
            shown(self.max)
        )
    }
}

/// The documentation's row for a range: `| `name` | min to max | unit |` (a description may
/// follow). The docs quote these; each file type's tests check every row is there.
#[cfg(test)]
pub(crate) fn doc_row(name: &str, range: &Range) -> String {
    let unit = if range.unit.is_empty() {
        "—"
    } else {
        range.unit
    };
    format!(
        "| `{name}` | {} to {} | {unit} |",
        shown(range.min),
        shown(range.max)
    )
}

/// The rows of `ranges` missing from the document `doc` (a path from the workspace root).
#[cfg(test)]
pub(crate) fn missing_rows<'a>(
    doc: &str,
    ranges: impl Iterator<Item = (String, &'a Range)>,
) -> Vec<String> {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("..")
            .join(doc),
    )
    .unwrap_or_default();
    ranges
        .map(|(name, range)| doc_row(&name, range))
        .filter(|row| !text.contains(row.as_str()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_position_past_a_multibyte_character_is_not_a_panic() {
        let at = |offset: usize| {
            located("f", "é\nx", Code::CockpitShape, offset..offset, "m").to_string()
        };
        assert_eq!(at(1), "f:1:1: error: m");
        assert_eq!(at(99), "f:2:2: error: m");
    }

    #[test]
    fn a_file_past_the_cap_is_refused_before_it_is_read_whole() {
        let error = read_capped(std::path::Path::new("/dev/zero"), "the cockpit file").unwrap_err();
        assert_eq!(error.code(), Code::CannotRead);
        assert_eq!(
            error.to_string(),
            "/dev/zero: error: cannot read the cockpit file: larger than the 16 MiB (16777216 bytes) accepted for an input file"
        );
        let folder = read_capped(std::path::Path::new("/"), "the URDF").unwrap_err();
        assert_eq!(
            folder.to_string(),
            "/: error: cannot read the URDF: it is a folder"
        );
        assert_eq!(
            folder.render(),
            "/: error: cannot read the URDF: it is a folder [P000]\n  = help: check the path; an input file is UTF-8 text of at most 16 MiB"
        );
    }
}
