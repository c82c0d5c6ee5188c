//! Progress bars for the command line's long jobs (push maps, sweeps, GIFs), drawn on standard
//! error only when both standard output and standard error are terminals: piped or redirected,
//! a job prints nothing but its results.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A bar that fills as a job's parts are done; hidden when the output is not a terminal.
pub(crate) struct Bar {
    bar: ProgressBar,
}

impl Bar {
    /// A bar for `job`, counting `unit` (its length is set by the first report).
    pub(crate) fn new(job: &str, unit: &str) -> Bar {
        let shown = std::io::stdout().is_terminal() && std::io::stderr().is_terminal();
        let target = if shown {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        };
        let bar = ProgressBar::with_draw_target(None, target);
        let template = format!("{job} [{{bar:30}}] {{pos}}/{{len}} {unit}, {{eta}} left");
        if let Ok(style) = ProgressStyle::with_template(&template) {
            bar.set_style(style.progress_chars("=> "));
        }
        Bar { bar }
    }

    /// `done` of `total` parts are done.
    pub(crate) fn set(&self, done: usize, total: usize) {
        self.bar.set_length(total as u64);
        self.bar.set_position(done as u64);
    }

    /// The job is over: the bar goes.
    pub(crate) fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
