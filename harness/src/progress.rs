//! A run's progress on standard error: plain lines (a command accepted or ignored, the run's
//! end) wherever the output is read by a program — tests, CI, a pipe — and, on a terminal, an
//! `indicatif` bar of simulated time against `stop_after_s` with the real-time factor and the
//! current command, the same lines printed above it.
//!
//! Not here: whether standard error is a terminal (the command line decides and picks
//! [`PlainLines`] or [`ProgressBar`]), and anything that goes to standard output.

use std::time::Duration;

/// Where a run is, once per control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunStatus<'a> {
    /// Simulated time, s.
    pub sim_s: f64,
    /// The scenario's time limit, s.
    pub stop_after_s: f64,
    /// Wall-clock time since the run started, s.
    pub wall_s: f64,
    /// The last command that arrived, if any.
    pub command: Option<&'a str>,
}

/// What a run tells as it goes.
pub trait RunProgress {
    /// A line worth keeping: a command accepted or ignored, the run's end.
    fn line(&mut self, text: &str);

    /// Where the run is (every control period); a plain display ignores it.
    fn period(&mut self, _status: &RunStatus<'_>) {}

    /// The run is over (before its last line): a bar goes away.
    fn end(&mut self) {}
}

/// Plain lines, each to a function (the command line's: standard error).
pub struct PlainLines<F: FnMut(&str)>(pub F);

impl<F: FnMut(&str)> RunProgress for PlainLines<F> {
    fn line(&mut self, text: &str) {
        (self.0)(text);
    }
}

/// How often the bar is redrawn at most, s of wall time (a fast run has thousands of periods
/// a second).
const REDRAW_EVERY_S: f64 = 0.05;

/// A progress bar on standard error (for a terminal).
pub struct ProgressBar {
    bar: indicatif::ProgressBar,
    stop_after_s: f64,
    drawn_at_s: Option<f64>,
}

impl ProgressBar {
    /// A bar from 0 to `stop_after_s` of simulated time, drawn on standard error.
    pub fn new(stop_after_s: f64) -> ProgressBar {
        let bar = indicatif::ProgressBar::new(millis(stop_after_s));
        let style = indicatif::ProgressStyle::with_template("chauffeur run [{bar:30}] {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> ");
        bar.set_style(style);
        bar.enable_steady_tick(Duration::from_millis(200));
        ProgressBar {
            bar,
            stop_after_s,
            drawn_at_s: None,
        }
    }
}

/// Simulated seconds as the bar's whole milliseconds (a negative or NaN time as 0).
fn millis(seconds: f64) -> u64 {
    if seconds.is_finite() && seconds > 0.0 {
        (seconds * 1e3).round() as u64
    } else {
        0
    }
}

impl RunProgress for ProgressBar {
    fn line(&mut self, text: &str) {
        self.bar.println(text);
    }

    fn period(&mut self, status: &RunStatus<'_>) {
        if self
            .drawn_at_s
            .is_some_and(|at| status.wall_s - at < REDRAW_EVERY_S)
        {
            return;
        }
        self.drawn_at_s = Some(status.wall_s);
        self.bar.set_position(millis(status.sim_s));
        let factor = if status.wall_s > 0.0 {
            status.sim_s / status.wall_s
        } else {
            0.0
        };
        self.bar.set_message(format!(
            "{:.2}/{:.0} s simulated, {factor:.0}x real time, {}",
            status.sim_s,
            self.stop_after_s,
            status.command.unwrap_or("waiting for the first command")
        ));
    }

    fn end(&mut self) {
        self.bar.finish_and_clear();
    }
}
