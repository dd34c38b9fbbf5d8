//! avalanche-node: runs an avalanche-simsol scenario with the core solver and publishes every
//! output step over Eclipse Zenoh (see the crate's README for key expressions and the schema).
//!
//! The binary is a thin `main` over [`cli::main_with`]; [`config`] turns the flags into a Zenoh
//! configuration, [`payload`] holds the messages, [`node`] the session, the publishers and the run.

pub mod cli;
pub mod config;
pub mod node;
pub mod payload;

/// Runs `f`, catching a panic so that it cannot unwind into Zenoh (which would abort the
/// process): the panic is reported on stderr with `what` and swallowed.
pub fn no_unwind(what: &str, f: impl FnOnce()) {
    if let Err(p) = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        let msg = p
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        eprintln!("avalanche-node: internal error in {what} (ignored): {msg}");
    }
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
}
