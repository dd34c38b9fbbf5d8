//! avalanche-node: runs an avalanche-simsol scenario with the core solver and publishes every
//! output step over Eclipse Zenoh (see the crate's README for key expressions, the schema and the
//! delivery guarantees).
//!
//! The binary is a thin `main` over [`cli::main_with`]; [`config`] turns the flags into a Zenoh
//! configuration, [`payload`] holds the messages, [`history`] the run's states and the queries
//! that return them, [`links`] the watch over the session's connections, [`node`] the session,
//! the publishers and the run. [`subscriber`] is the reader side: every state of a run, in order,
//! exactly once, gaps filled from the history.

pub mod cli;
pub mod config;
pub mod history;
pub mod links;
pub mod node;
pub mod payload;
pub mod subscriber;

/// The node's version: the workspace version (`[workspace.package]` in the root Cargo.toml), the
/// one every face reports.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Writes one line `avalanche-node: …` to stderr, formatted like `format!`.
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::say_line(format_args!($($arg)*))
    };
}

/// The line of [`say!`]. A failed write (stderr closed or full) is ignored: a message must never
/// stop the node, let alone panic it.
pub fn say_line(args: std::fmt::Arguments) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "avalanche-node: {args}");
}

/// A number as a user would write it: `1e300`, not three hundred digits.
pub fn number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-3..1e9).contains(&v.abs()) { format!("{v:e}") } else { format!("{v}") }
}

/// Runs `f`, catching a panic so that it cannot unwind into Zenoh (which would abort the
/// process): the panic is reported on stderr with `what` and swallowed.
pub fn no_unwind(what: &str, f: impl FnOnce()) {
    if let Err(p) = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        let msg = avalanche_simsol::panic_message(p.as_ref());
        say!("internal error in {what} (ignored): {msg}");
    }
}

/// An error of Zenoh as text for a user: without the source locations Zenoh appends to its
/// messages (` at /…/zenoh-x.y.z/src/file.rs:86.`), which name files of a dependency that nobody
/// reading the message can act on.
pub fn zenoh_text(e: &dyn std::fmt::Display) -> String {
    let text = e.to_string();
    let mut out = String::with_capacity(text.len());
    let mut rest = text.as_str();
    while let Some(i) = rest.find(" at ") {
        let after = &rest[i + 4..];
        let end = after.find(char::is_whitespace).unwrap_or(after.len());
        if is_source_location(&after[..end]) {
            out.push_str(&rest[..i]);
            rest = &after[end..];
        } else {
            out.push_str(&rest[..i + 4]);
            rest = after;
        }
    }
    out.push_str(rest);
    out
}

/// `path/to/file.rs:123` with an optional final period.
fn is_source_location(token: &str) -> bool {
    let t = token.strip_suffix('.').unwrap_or(token);
    t.rsplit_once(':').is_some_and(|(file, line)| {
        file.ends_with(".rs") && !line.is_empty() && line.bytes().all(|b| b.is_ascii_digit())
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn no_unwind_swallows_a_panic_and_runs_the_closure() {
        let mut ran = false;
        super::no_unwind("test", || ran = true);
        assert!(ran);
        super::no_unwind("test", || panic!("boom"));
    }

    #[test]
    fn zenoh_texts_lose_the_source_locations_of_the_dependency() {
        let e = "Unable to connect to any of [tcp/127.0.0.1:1]!  at /root/.cargo/registry/src/index.crates.io-1949cf8c6b5b557f/zenoh-1.10.2/src/net/runtime/orchestrator.rs:447. - Caused by timeout at src/a.rs:3.";
        assert_eq!(super::zenoh_text(&e), "Unable to connect to any of [tcp/127.0.0.1:1]!  - Caused by timeout");
        // Other uses of " at " stay.
        let e = "stopped at t = 3.5 at the rear";
        assert_eq!(super::zenoh_text(&e), e);
    }
}
