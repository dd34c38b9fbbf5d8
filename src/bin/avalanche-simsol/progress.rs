//! Progress of a long command on a terminal: one line on stderr, rewritten in place at most twice
//! a second once the command has taken a second, and cleared before any other line is written
//! under it (an event, a warning, the summary), so that no line is left half overwritten.

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

pub struct Progress {
    out: Option<Box<dyn Write>>,
    start: Instant,
    last: Option<Instant>,
    /// The width of the line on screen, 0 when none is shown.
    shown: usize,
}

impl Progress {
    /// Progress on stderr when it is a terminal and the command is not `quiet`.
    pub fn new(quiet: bool) -> Self {
        let on = !quiet && std::io::stderr().is_terminal();
        Progress::to(on.then(|| Box::new(std::io::stderr()) as Box<dyn Write>))
    }

    /// Progress written to `out` (none: no progress).
    pub fn to(out: Option<Box<dyn Write>>) -> Self {
        Progress { out, start: Instant::now(), last: None, shown: 0 }
    }

    /// Shows `text()` as the progress line if it is time to (at `now`).
    pub fn tick_at(&mut self, now: Instant, text: impl FnOnce() -> String) {
        let Some(out) = &mut self.out else { return };
        if now.duration_since(self.start) < Duration::from_secs(1)
            || self.last.is_some_and(|l| now.duration_since(l) < Duration::from_millis(500))
        {
            return;
        }
        self.last = Some(now);
        let text = text();
        let pad = self.shown.saturating_sub(text.chars().count());
        let _ = write!(out, "\r{text}{}", " ".repeat(pad));
        let _ = out.flush();
        self.shown = text.chars().count();
    }

    /// Shows `text()` as the progress line if it is time to.
    pub fn tick(&mut self, text: impl FnOnce() -> String) {
        self.tick_at(Instant::now(), text)
    }

    /// Removes the progress line, if one is shown, so that the next line starts on a clean one.
    pub fn clear(&mut self) {
        if let Some(out) = &mut self.out
            && self.shown > 0
        {
            let _ = write!(out, "\r{}\r", " ".repeat(self.shown));
            let _ = out.flush();
            self.shown = 0;
        }
    }

    /// A line on stderr below the progress: the progress line is cleared first.
    pub fn say(&mut self, msg: std::fmt::Arguments) {
        self.clear();
        super::say(msg);
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    /// A writer whose bytes the test can read.
    #[derive(Clone, Default)]
    struct Screen(Arc<Mutex<Vec<u8>>>);

    impl Write for Screen {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            self.0.lock().unwrap().extend_from_slice(b);
            Ok(b.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    impl Screen {
        fn text(&self) -> String {
            String::from_utf8(self.0.lock().unwrap().clone()).unwrap()
        }
    }

    #[test]
    fn the_line_appears_after_a_second_at_most_twice_a_second_and_is_cleared_wholly() {
        let screen = Screen::default();
        let mut p = Progress::to(Some(Box::new(screen.clone())));
        let t0 = p.start;
        let at = |ms: u64| t0 + Duration::from_millis(ms);
        p.tick_at(at(900), || "too early".into());
        assert_eq!(screen.text(), "");
        p.tick_at(at(1000), || "t = 1 s of 60 s (2 %)".into());
        p.tick_at(at(1200), || "too soon after the last".into());
        p.tick_at(at(1500), || "t = 9 s (15 %)".into());
        // The shorter line blanks out the rest of the longer one.
        assert_eq!(screen.text(), "\rt = 1 s of 60 s (2 %)\rt = 9 s (15 %)       ");
        p.clear();
        assert!(screen.text().ends_with(&format!("\r{}\r", " ".repeat(14))));
        let before = screen.text();
        p.clear();
        assert_eq!(screen.text(), before, "nothing to clear twice");
    }

    #[test]
    fn no_progress_writes_nothing() {
        let mut p = Progress::to(None);
        p.tick_at(Instant::now() + Duration::from_secs(5), || panic!("not asked for"));
        p.clear();
    }
}
