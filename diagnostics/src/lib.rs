//! What every chauffeur input file has in common when something is wrong with it: its text and
//! path ([`SourceFile`]), byte ranges into it ([`Span`]), and findings about it ([`Diagnostic`])
//! drawn as text (`file:line:col: severity: message [code]` and a snippet, docs/design.md §3) or JSON.
//!
//! A leaf crate: it knows no grammar, no binding and no physics. Each crate that raises
//! diagnostics declares its own codes with [`code_table!`] (the grammar its `G0xx`/`G1xx`, the
//! interpreter its `G04x`, physics its `P0xx`): an enum converting into the value type
//! [`Code`], with its own list of them for docs and tests.
//!
//! It also holds the one way input files are read, [`read_to_string_capped`]: an input larger
//! than a stated cap is refused before it is read whole, so `/dev/zero` or a runaway file
//! cannot exhaust memory. And the one check a number read from a file gets where it is read,
//! [`checked_number`] (finite, in the field's range; shown by [`shown_number`]).
//!
//! ```
//! use chauffeur_diagnostics::{Code, Diagnostic, Label, Severity, SourceFile, Span};
//! const NO_WHEEL: Code = Code::new("X001", Severity::Error);
//! let file = SourceFile::new("car.toml", "wheel = 3\n");
//! let diagnostic = Diagnostic::new(NO_WHEEL, "three is not a wheel", Label::new(Span::new(8, 9), "here"));
//! assert_eq!(diagnostic.header(&file), "car.toml:1:9: error: three is not a wheel [X001]");
//! ```

#![warn(missing_docs)]

mod code_table;
mod diagnostic;
mod excerpt;
mod number;
mod read;
mod source;
mod toml_message;

pub use diagnostic::{
    render_capped, Code, Diagnostic, Label, Severity, MAX_DRAWN_LABELS, MAX_PER_CODE,
};
pub use excerpt::{escape_controls, MAX_COLUMNS};
pub use number::{checked_number, shown_number};
pub use read::{read_to_string_capped, MAX_SOURCE_BYTES};
pub use source::{SourceFile, Span};
pub use toml_message::{toml_message, TomlMessage};
