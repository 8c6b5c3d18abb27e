//! Progress display: a bar on a terminal, plain periodic lines otherwise, nothing with --quiet.

use grainflow::run::Progress;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Seconds between plain progress lines when stderr is not a terminal.
const LINE_INTERVAL: Duration = Duration::from_secs(10);

/// Reports progress in the way that suits where stderr goes.
pub enum Reporter {
    /// An indicatif bar (stderr is a terminal).
    Bar(ProgressBar),
    /// A line every [`LINE_INTERVAL`].
    Lines(Instant),
    /// Nothing.
    Quiet,
}

impl Reporter {
    /// The reporter for this terminal and the `--quiet` flag.
    pub fn new(quiet: bool) -> Self {
        if quiet {
            Reporter::Quiet
        } else if std::io::stderr().is_terminal() {
            let bar = ProgressBar::new(1000);
            bar.set_style(
                ProgressStyle::with_template(
                    "{bar:40.cyan/blue} {percent:>3}% {msg} [{elapsed_precise} < {eta_precise}]",
                )
                .expect("static template"),
            );
            Reporter::Bar(bar)
        } else {
            Reporter::Lines(Instant::now() - LINE_INTERVAL)
        }
    }

    /// Shows one progress report.
    pub fn report(&mut self, p: &Progress) {
        let message = format!(
            "{} {} · t = {:.4e} / {:.4e} · {:.3e} {}",
            if p.unit == "collisions/s" {
                "collisions"
            } else {
                "step"
            },
            p.step,
            p.time,
            p.end_time,
            p.throughput,
            p.unit
        );
        match self {
            Reporter::Bar(bar) => {
                bar.set_position((1000.0 * p.time / p.end_time).round() as u64);
                bar.set_message(message);
            }
            Reporter::Lines(last) => {
                if last.elapsed() >= LINE_INTERVAL || p.time >= p.end_time {
                    crate::say!("{message}");
                    *last = Instant::now();
                }
            }
            Reporter::Quiet => {}
        }
    }

    /// Clears the bar at the end.
    pub fn finish(&self) {
        if let Reporter::Bar(bar) = self {
            bar.finish_and_clear();
        }
    }
}
