//! Writing results: line-flushed output and how failures end the program.

use std::io::Write;

/// How a subcommand failed.
pub enum Failure {
    /// The reader of our output went away: stop quietly, as a pipeline expects.
    BrokenPipe,
    /// Print `chauffeur: error: …` and exit 1 (everything written so far stays written).
    Message(String),
}

impl From<std::io::Error> for Failure {
    fn from(error: std::io::Error) -> Failure {
        if error.kind() == std::io::ErrorKind::BrokenPipe {
            Failure::BrokenPipe
        } else {
            Failure::Message(format!("cannot write the output: {error}"))
        }
    }
}

/// Writes one line and flushes it, so a reader in a live pipe sees it at once.
pub fn line(out: &mut impl Write, text: &str) -> Result<(), Failure> {
    out.write_all(text.as_bytes())?;
    out.write_all(b"\n")?;
    out.flush()?;
    Ok(())
}

/// A JSON string literal.
pub fn json_string(text: &str) -> String {
    serde_json::Value::from(text).to_string()
}

/// A JSON array of strings.
pub fn json_strings<'a>(items: impl IntoIterator<Item = &'a str>) -> String {
    let items: Vec<String> = items.into_iter().map(json_string).collect();
    format!("[{}]", items.join(","))
}

/// The transcript line of an ignored command: `detail` holds the reason's extra fields
/// (each starting with a comma); a system's line also carries an empty `dispatched`.
pub fn ignored_line(command: &str, reason: &str, detail: &str, system: bool) -> String {
    let dispatched = if system { ",\"dispatched\":[]" } else { "" };
    format!(
        "{{\"command\":{},\"accepted\":false,\"reason\":{}{detail}{dispatched},\"emitted\":[]}}",
        json_string(command),
        json_string(reason)
    )
}
