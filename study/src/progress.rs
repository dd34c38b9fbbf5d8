//! Progress: a bar on a terminal (indicatif), plain lines when not a TTY (CI logs).

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;

pub struct Progress {
    bar: Option<ProgressBar>,
    total: u64,
    done: u64,
}

impl Progress {
    pub fn new(total: u64, what: &str) -> Self {
        if std::io::stderr().is_terminal() {
            let bar = ProgressBar::new(total);
            bar.set_style(
                ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} {elapsed_precise} {msg}")
                    .expect("template")
                    .progress_chars("=> "),
            );
            bar.set_prefix(what.to_string());
            Progress { bar: Some(bar), total, done: 0 }
        } else {
            eprintln!("{what}: {total} runs");
            Progress { bar: None, total, done: 0 }
        }
    }

    /// One run finished; `line` says what it was and how it went.
    pub fn tick(&mut self, line: &str) {
        self.done += 1;
        match &self.bar {
            Some(b) => {
                b.set_message(line.to_string());
                b.inc(1);
            }
            None => eprintln!("[{}/{}] {line}", self.done, self.total),
        }
    }

    pub fn finish(self) {
        if let Some(b) = self.bar {
            b.finish_and_clear();
        }
    }
}
