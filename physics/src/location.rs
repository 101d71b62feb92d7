//! `file:line:col: error: message` for the physics crate's input files (cockpit, disturbance,
//! URDF): one place that turns a byte offset into a line and a column.

/// The message placed at byte `offset` of `text` (clamped to its end), in the SPEC §3 form.
pub(crate) fn located(path: &str, text: &str, offset: usize, message: &str) -> String {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    format!("{path}:{line}:{col}: error: {message}")
}

/// A TOML syntax or shape error, placed where the parser stopped, on one line.
pub(crate) fn toml_error(path: &str, text: &str, error: &toml::de::Error) -> String {
    located(
        path,
        text,
        error.span().map_or(0, |s| s.start),
        &error.message().trim().replace('\n', " "),
    )
}
