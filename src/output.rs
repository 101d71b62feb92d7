//! Writing results: line-flushed output, the records of the `generate` transcript (docs/design.md §3)
//! as serde types, and how failures end the program.
//!
//! The transcript's field order is part of its format (tools and snapshots read it), so each
//! record declares its fields in the order they are written; serde writes them that way.

use serde::{Serialize, Serializer};
use std::io::Write;

/// How a subcommand failed.
pub enum Failure {
    /// The reader of our output went away: stop quietly, as a pipeline expects.
    BrokenPipe,
    /// Print `chauffeur: error: …` and exit 1 (everything written so far stays written).
    Message(String),
    /// An input file's rendered diagnostic (its own `file:line:col: error: … [code]` line, the
    /// source snippet and the help): printed as it is, with no `chauffeur: error:` before it
    /// (which would say `error` twice), and exit 1.
    Diagnostic(String),
    /// Flags that do not go together: print `chauffeur: error: …` and exit 2, as clap does
    /// for the usage errors it finds itself.
    Usage(String),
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

/// Writes `text` and a newline to standard error, ignoring failure: a closed or full stderr
/// must neither panic (as `eprintln!` does) nor stop the run whose stdout is still wanted.
pub fn note(text: &str) {
    let stderr = std::io::stderr();
    let mut err = stderr.lock();
    let _ = err.write_all(text.as_bytes());
    let _ = err.write_all(b"\n");
    let _ = err.flush();
}

/// Writes one line and flushes it, so a reader in a live pipe sees it at once.
pub fn line(out: &mut impl Write, text: &str) -> Result<(), Failure> {
    out.write_all(text.as_bytes())?;
    out.write_all(b"\n")?;
    out.flush()?;
    Ok(())
}

/// Writes one record as a JSON line (see [`line`]).
pub fn record(out: &mut impl Write, record: &impl Serialize) -> Result<(), Failure> {
    let text = serde_json::to_string(record)
        .map_err(|e| Failure::Message(format!("cannot write the output: {e}")))?;
    line(out, &text)
}

/// A field that is always `VALUE` (`"accepted":true` on an accepted line): a constant, so no
/// record can say it was accepted and give a reason it was not.
#[derive(Clone, Copy, Debug, Default)]
pub struct Always<const VALUE: bool>;

impl<const VALUE: bool> Serialize for Always<VALUE> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_bool(VALUE)
    }
}

/// The transcript line of an accepted command.
#[derive(Serialize)]
pub struct Accepted<'a> {
    pub command: &'a str,
    pub accepted: Always<true>,
    /// A system's: the component commands the task command was dispatched as.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dispatched: Option<&'a [String]>,
    pub emitted: Vec<&'a str>,
    /// With bindings: the ticks and what the model says of them.
    #[serde(flatten)]
    pub refereed: Option<Refereed<'a>>,
}

/// The transcript line of an ignored command: nothing emitted, and why.
#[derive(Serialize)]
pub struct Ignored<'a> {
    pub command: &'a str,
    pub accepted: Always<false>,
    pub reason: &'a str,
    #[serde(flatten)]
    pub detail: Option<IgnoredDetail<'a>>,
    /// A system's line says it dispatched nothing.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dispatched: Option<[&'a str; 0]>,
    pub emitted: [&'a str; 0],
}

/// The fields that go with some reasons of an [`Ignored`] line.
#[derive(Serialize)]
#[serde(untagged)]
pub enum IgnoredDetail<'a> {
    /// Not valid now: the commands that are.
    NotValidNow { valid: Vec<&'a str> },
    /// A system's component refused its part of the task.
    Refused {
        component: &'a str,
        refused: &'a str,
    },
}

/// The last line: whether the input formed a sentence, and what the end emitted.
#[derive(Serialize)]
pub struct End<'a> {
    pub end: Always<true>,
    pub complete: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dispatched: Option<&'a [String]>,
    pub emitted: Vec<&'a str>,
    #[serde(flatten)]
    pub refereed: Option<Refereed<'a>>,
}

/// With bindings: the reaction's ticks (terminals run together), how long they take, the car
/// after them and the model's findings.
#[derive(Serialize)]
pub struct Refereed<'a> {
    pub ticks: Vec<Vec<String>>,
    /// The ticks' durations summed, seconds (rounded to milliseconds).
    pub duration_s: f64,
    pub car: CarRecord,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub violations: Vec<ViolationRecord<'a>>,
}

/// The car in the discrete model after a reaction.
#[derive(Serialize)]
pub struct CarRecord {
    /// `stopped`, `creeping` or `driving`.
    pub band: &'static str,
    /// `forward` or `backward`; absent when stopped.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub direction: Option<&'static str>,
    /// Metres per second.
    pub speed_mps: f64,
}

/// One finding of the discrete model.
#[derive(Serialize)]
pub struct ViolationRecord<'a> {
    pub kind: &'a str,
    pub terminal: &'a str,
    /// For a rule judged at a task's end, the task.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub task: Option<&'a str>,
    pub message: &'a str,
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn records_keep_the_transcript_field_order() {
        let ignored = Ignored {
            command: "Go\"",
            accepted: Always,
            reason: "not valid now",
            detail: Some(IgnoredDetail::NotValidNow { valid: vec!["A"] }),
            dispatched: Some([]),
            emitted: [],
        };
        assert_eq!(
            serde_json::to_string(&ignored).unwrap(),
            r#"{"command":"Go\"","accepted":false,"reason":"not valid now","valid":["A"],"dispatched":[],"emitted":[]}"#
        );
        let dispatched = vec!["wheel.Go".to_string()];
        let end = End {
            end: Always,
            complete: false,
            dispatched: Some(&dispatched),
            emitted: vec!["t"],
            refereed: Some(Refereed {
                ticks: vec![vec!["t".to_string()]],
                duration_s: 1.5,
                car: CarRecord {
                    band: "creeping",
                    direction: Some("forward"),
                    speed_mps: 2.778,
                },
                violations: vec![ViolationRecord {
                    kind: "k",
                    terminal: "t",
                    task: None,
                    message: "m",
                }],
            }),
        };
        assert_eq!(
            serde_json::to_string(&end).unwrap(),
            r#"{"end":true,"complete":false,"dispatched":["wheel.Go"],"emitted":["t"],"ticks":[["t"]],"duration_s":1.5,"car":{"band":"creeping","direction":"forward","speed_mps":2.778},"violations":[{"kind":"k","terminal":"t","message":"m"}]}"#
        );
    }
}
