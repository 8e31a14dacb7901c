//! A run's progress as the command line shows it: a bar on a terminal, a
//! line every few seconds in a log.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use nadare::driver;
use std::io::IsTerminal;
use std::time::Instant;

/// A run's progress, after every step: a bar on a terminal; otherwise (a
/// batch job, a log file) a line on stderr every [`Progress::EVERY`]
/// seconds, with the steps taken (a large scene may take minutes per
/// frame). Only the first MPI rank shows it.
pub(super) struct Progress {
    bar: ProgressBar,
    t_end: Option<f64>,
    steps: u64,
    /// Lines instead of the bar.
    lines: bool,
    started: Instant,
    last: Instant,
}

impl Progress {
    const EVERY: f64 = 10.0;

    /// For a run to `t_end`, when known.
    pub(super) fn new(t_end: Option<f64>) -> Progress {
        let now = Instant::now();
        let root = nadare::ranks::world().is_root();
        Progress {
            bar: if root { progress_bar() } else { ProgressBar::hidden() },
            t_end,
            steps: 0,
            lines: root && !std::io::stderr().is_terminal(),
            started: now,
            last: now,
        }
    }

    /// At simulated time `t`, with step `dt`.
    fn update(&mut self, t: f64, dt: f64) {
        if let Some(end) = self.t_end {
            self.bar.set_position((1000.0 * t / end) as u64);
        }
        self.bar
            .set_message(format!("t = {t:.3e} s, dt = {dt:.2e} s, {} steps", self.steps));
        if self.lines && self.last.elapsed().as_secs_f64() >= Self::EVERY {
            self.last = Instant::now();
            let share = self
                .t_end
                .map_or(String::new(), |end| format!("{:.1} %: ", 100.0 * t / end));
            eprintln!(
                "progress: {share}t = {t:.3e} s, dt = {dt:.2e} s, {} steps, {:.0} s elapsed",
                self.steps,
                self.started.elapsed().as_secs_f64()
            );
        }
    }

    pub(super) fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl driver::Watch for &mut Progress {
    fn frame(&mut self, row: &nadare::measures::Summary) {
        self.update(row.time, row.dt);
    }

    fn step(&mut self, time: f64, dt: f64) {
        self.steps += 1;
        self.update(time, dt);
    }
}

/// A progress bar on a terminal, hidden otherwise.
fn progress_bar() -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::hidden());
    if std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::stderr());
    }
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {percent:>3}% {msg} [{elapsed_precise}, eta {eta}]")
            .expect("valid template"),
    );
    bar
}
