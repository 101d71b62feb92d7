//! The CSV the sweep writes and reads back (RFC 4180): fields separated by commas, a field
//! holding a comma, a quote or a line break quoted, with its quotes doubled; records end with
//! `\n`.
//!
//! Not here: which columns a row has (`super::row`) or where the file lives (`super::output`).

/// One field as written.
pub fn field(text: &str) -> std::borrow::Cow<'_, str> {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\"")).into()
    } else {
        text.into()
    }
}

/// One record as written, with its `\n`.
pub fn record<S: AsRef<str>>(fields: &[S]) -> String {
    let mut line = String::new();
    for (k, f) in fields.iter().enumerate() {
        if k > 0 {
            line.push(',');
        }
        line.push_str(&field(f.as_ref()));
    }
    line.push('\n');
    line
}

/// A record that cannot be read, at its line (1-based).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CsvError {
    /// The line the record starts on.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// The records read: each with the (1-based) line it starts on.
pub type Records = Vec<(usize, Vec<String>)>;

/// Every complete record of `text`, each with the line it starts on and the byte offset just
/// past its `\n`. A last record without its `\n` (a write cut short) is not returned: the
/// offset past the last complete one says where the whole records end.
pub fn records(text: &str) -> Result<(Records, usize), CsvError> {
    let mut out = Vec::new();
    let bytes = text.as_bytes();
    let (mut at, mut line) = (0usize, 1usize);
    let mut complete_end = 0;
    'records: while at < bytes.len() {
        let start_line = line;
        let mut fields = Vec::new();
        let mut current = String::new();
        loop {
            if at < bytes.len() && bytes[at] == b'"' {
                // A quoted field: up to the closing quote, `""` standing for one.
                at += 1;
                loop {
                    let Some(quote) = text[at..].find('"') else {
                        break 'records; // unterminated: a cut-short write
                    };
                    current.push_str(&text[at..at + quote]);
                    line += text[at..at + quote].matches('\n').count();
                    at += quote + 1;
                    if bytes.get(at) == Some(&b'"') {
                        current.push('"');
                        at += 1;
                    } else {
                        break;
                    }
                }
                match bytes.get(at) {
                    Some(b',') | Some(b'\n') | None => {}
                    Some(_) => {
                        return Err(CsvError {
                            line,
                            message: "a quoted field is followed by something other than a comma or the end of the line".into(),
                        })
                    }
                }
            } else {
                let end = text[at..].find([',', '\n']).map_or(bytes.len(), |i| at + i);
                let raw = &text[at..end];
                if raw.contains('"') {
                    return Err(CsvError {
                        line,
                        message: "a quote inside an unquoted field".into(),
                    });
                }
                current.push_str(raw);
                at = end;
            }
            fields.push(std::mem::take(&mut current));
            match bytes.get(at) {
                Some(b',') => at += 1,
                Some(b'\n') => {
                    at += 1;
                    line += 1;
                    complete_end = at;
                    out.push((start_line, fields));
                    continue 'records;
                }
                // The end of the text without a `\n`: a cut-short record.
                _ => break 'records,
            }
        }
    }
    Ok((out, complete_end))
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn records_round_trip_with_quotes_commas_and_line_breaks() {
        let rows = [
            vec!["a", "b,c", "say \"hi\"", ""],
            vec!["line\nbreak", "x", "", "1.5"],
        ];
        let text: String = rows.iter().map(|r| record(r)).collect();
        let (read, end) = records(&text).expect("reads");
        assert_eq!(end, text.len());
        assert_eq!(read.len(), 2);
        assert_eq!(read[0].0, 1);
        assert_eq!(read[1].0, 2);
        for ((_, got), want) in read.iter().zip(&rows) {
            assert_eq!(got, want);
        }
    }

    #[test]
    fn a_record_cut_short_is_left_out_and_its_start_given() {
        let whole = record(&["1", "two"]);
        for cut in ["3,fo", "3,\"fo", "3"] {
            let text = format!("{whole}{cut}");
            let (read, end) = records(&text).expect("reads");
            assert_eq!(read.len(), 1, "{cut}");
            assert_eq!(end, whole.len(), "{cut}");
        }
        assert!(records("a\"b,c\n").is_err());
        assert!(records("\"a\"b,c\n").is_err());
    }
}
