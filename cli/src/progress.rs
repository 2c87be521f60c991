//! A progress bar per run, on a terminal and for long runs only.

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use std::fmt;
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Runs shorter than this never show a bar.
const SHOW_AFTER: Duration = Duration::from_millis(800);
/// At most ~20 redraws a second.
const REDRAW_EVERY: Duration = Duration::from_millis(50);

/// Where the bars of one command are drawn: stdout when it is a terminal, else nowhere.
#[derive(Clone)]
pub struct Bars {
    multi: Option<MultiProgress>,
}

impl Bars {
    pub fn for_stdout() -> Self {
        let multi = std::io::stdout()
            .is_terminal()
            .then(|| MultiProgress::with_draw_target(ProgressDrawTarget::stdout_with_hz(20)));
        Self { multi }
    }

    /// Progress over `rows` output rows, the k-th (from 0) at `k·interval` up to `t_end`.
    pub fn row_progress(&self, label: &str, rows: u64, interval: f64, t_end: f64) -> RowProgress {
        let now = Instant::now();
        RowProgress {
            multi: self.multi.clone(),
            bar: None,
            label: label.to_string(),
            rows,
            interval,
            t_end,
            started: now,
            last_redraw: now,
        }
    }
}

impl Bars {
    /// Progress over `total` runs of a sweep, drawn from the start (a sweep is never short).
    pub fn count_progress(&self, label: &str, total: u64) -> ProgressBar {
        let Some(multi) = &self.multi else {
            return ProgressBar::hidden();
        };
        let style = ProgressStyle::with_template(
            "{prefix:>20} [{bar:40}] {pos}/{len} runs, {per_sec}, {elapsed} (eta {eta})",
        )
        .expect("the template is valid")
        .progress_chars("=> ");
        multi.add(
            ProgressBar::new(total)
                .with_style(style)
                .with_prefix(label.to_string()),
        )
    }
}

/// Output rows written by one run, shown once the run has lasted [`SHOW_AFTER`].
pub struct RowProgress {
    multi: Option<MultiProgress>,
    bar: Option<ProgressBar>,
    label: String,
    rows: u64,
    interval: f64,
    t_end: f64,
    started: Instant,
    last_redraw: Instant,
}

impl RowProgress {
    pub fn rows_done(&mut self, done: u64) {
        let Some(multi) = &self.multi else {
            return;
        };
        let now = Instant::now();
        if now.duration_since(self.last_redraw) < REDRAW_EVERY
            || now.duration_since(self.started) < SHOW_AFTER
        {
            return;
        }
        self.last_redraw = now;
        match &self.bar {
            Some(bar) => bar.set_position(done),
            None => {
                let bar = ProgressBar::new(self.rows)
                    .with_style(self.style())
                    .with_prefix(self.label.clone())
                    .with_position(done)
                    .with_elapsed(now.duration_since(self.started));
                self.bar = Some(multi.add(bar));
            }
        }
    }

    /// The simulated time is derived from the position, so that an update is a single redraw.
    fn style(&self) -> ProgressStyle {
        let (interval, t_end) = (self.interval, self.t_end);
        ProgressStyle::with_template(
            "{prefix:>20} [{bar:40}] t = {sim_time} s, {percent:>3}%, {elapsed} (eta {eta})",
        )
        .expect("the template is valid")
        .with_key(
            "sim_time",
            move |state: &ProgressState, w: &mut dyn fmt::Write| {
                let time = (state.pos().saturating_sub(1) as f64 * interval).min(t_end);
                let _ = write!(w, "{time:.1}");
            },
        )
        .progress_chars("=> ")
    }

    pub fn finish(self) {
        if let Some(bar) = self.bar {
            bar.finish_and_clear();
        }
    }
}
