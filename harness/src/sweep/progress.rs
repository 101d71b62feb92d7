//! A sweep's progress on standard error: a line per finished run wherever the output is read
//! by a program, an `indicatif` bar with the runs done, their rate and the time left on a
//! terminal.
//!
//! Not here: whether standard error is a terminal (the command line picks), the rows.

use std::time::Duration;

/// Where a sweep is after one more run.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepStatus<'a> {
    /// Runs finished in this invocation.
    pub done: usize,
    /// Runs this invocation has to do (its share less what an earlier one did).
    pub todo: usize,
    /// Wall-clock time since this invocation's runs started, s.
    pub wall_s: f64,
    /// The run just finished, in words (its axes and how it ended).
    pub run: &'a str,
}

impl SweepStatus<'_> {
    /// The time left at the rate so far, s (`None` before the first run).
    pub fn eta_s(&self) -> Option<f64> {
        (self.done > 0).then(|| self.wall_s / self.done as f64 * (self.todo - self.done) as f64)
    }
}

/// What a sweep tells as it goes. `Send`: the runs finish on the pool's threads.
pub trait SweepProgress: Send {
    /// The runs are about to start: `todo` to run, `skipped` done by an earlier invocation.
    fn started(&mut self, _todo: usize, _skipped: usize) {}
    /// A run finished.
    fn run_done(&mut self, status: &SweepStatus<'_>);
    /// The sweep's runs are over: a bar goes away.
    fn end(&mut self) {}
}

/// `12/200 runs` and the time left, as `1h02m03s`.
fn eta_words(status: &SweepStatus<'_>) -> String {
    match status.eta_s() {
        None => "ETA unknown".into(),
        Some(s) => {
            let s = s.round() as u64;
            format!("ETA {}h{:02}m{:02}s", s / 3600, s / 60 % 60, s % 60)
        }
    }
}

/// One line per finished run, each to a function (the command line's: standard error).
pub struct PlainSweepLines<F: FnMut(&str) + Send>(pub F);

impl<F: FnMut(&str) + Send> SweepProgress for PlainSweepLines<F> {
    fn started(&mut self, todo: usize, skipped: usize) {
        (self.0)(&format!(
            "chauffeur sweep: {todo} runs to do, {skipped} done before"
        ));
    }

    fn run_done(&mut self, status: &SweepStatus<'_>) {
        (self.0)(&format!(
            "chauffeur sweep: {}/{} {}, {}",
            status.done,
            status.todo,
            status.run,
            eta_words(status)
        ));
    }
}

/// A bar on standard error (for a terminal).
pub struct SweepBar {
    bar: indicatif::ProgressBar,
}

impl SweepBar {
    /// A bar of `todo` runs (until [`SweepProgress::started`] says how many are left).
    pub fn new(todo: usize) -> SweepBar {
        let bar = indicatif::ProgressBar::new(todo as u64);
        let style = indicatif::ProgressStyle::with_template(
            "chauffeur sweep [{bar:30}] {pos}/{len} runs, {per_sec}, ETA {eta} {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("=> ");
        bar.set_style(style);
        bar.enable_steady_tick(Duration::from_millis(200));
        SweepBar { bar }
    }
}

impl SweepProgress for SweepBar {
    fn started(&mut self, todo: usize, skipped: usize) {
        self.bar.set_length(todo as u64);
        if skipped > 0 {
            self.bar.println(format!(
                "chauffeur sweep: {skipped} runs done before, skipped"
            ));
        }
    }

    fn run_done(&mut self, status: &SweepStatus<'_>) {
        self.bar.set_position(status.done as u64);
        self.bar.set_message(status.run.to_string());
    }

    fn end(&mut self) {
        self.bar.finish_and_clear();
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn the_time_left_is_the_rate_so_far_times_the_runs_left() {
        let status = SweepStatus {
            done: 10,
            todo: 40,
            wall_s: 5.0,
            run: "run 3",
        };
        assert_eq!(status.eta_s(), Some(15.0));
        assert_eq!(eta_words(&status), "ETA 0h00m15s");
        let mut lines = Vec::new();
        PlainSweepLines(|l: &str| lines.push(l.to_string())).run_done(&status);
        assert_eq!(lines, ["chauffeur sweep: 10/40 run 3, ETA 0h00m15s"]);
        assert_eq!(SweepStatus { done: 0, ..status }.eta_s(), None);
    }
}
