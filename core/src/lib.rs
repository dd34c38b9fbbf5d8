//! avalanche-core: the physics of avalanche-simsol, the similarity solution for a finite granular
//! mass (a snow or rock avalanche) sliding down an inclined plane with Coulomb and Voellmy bed
//! friction.
//!
//! The physics ([`model`]: the parameter table, the equations, the early-time series and the
//! switching rules) and the integrators ([`solver`]) are plain Rust; [`simulation`] drives them
//! through the mode switches, with [`conditioning`] saying where its accuracy promise holds;
//! [`trajectory`] keeps a run's dense output; [`continuous`] is the
//! continuous-time view for an importer whose own integrator advances the states (the FMU's Model
//! Exchange); [`clock`] (of the simulation) shows times in seconds or dimensionless; [`panic_message`] is
//! the text of a caught panic for the faces that must not unwind.
//!
//! This crate depends on `nalgebra` and `serde` only (a test checks it with `cargo tree`): it
//! knows no file format, FMI, Zenoh, Python or command-line type. The root crate
//! `avalanche-simsol` re-exports these modules under the same paths.

pub mod conditioning;
pub mod continuous;
pub mod model;
pub mod simulation;
pub use simulation::clock;
pub mod solver;
pub mod trajectory;

pub use model::{Parameters, Tunables};
pub use simulation::{Mode, Model, Options, Simulation};
pub use solver::{Method, Tolerances};

use std::any::Any;

/// The text of a caught panic's payload (`panic!`'s message), for a face that catches panics so
/// that none crosses the C ABI, unwinds into Zenoh or reaches Python.
pub fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::process::Command;

    /// The dependency rule, kept by cargo: the physics depends on nalgebra and serde and nothing
    /// else (no toml, clap, plotters, zenoh, pyo3, libc).
    #[test]
    fn the_core_depends_on_nalgebra_and_serde_only() {
        let out = Command::new(env!("CARGO"))
            .args(["tree", "-p", "avalanche-core", "-e", "normal", "--depth", "1", "--prefix", "none", "--offline"])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("cargo tree runs");
        assert!(out.status.success(), "cargo tree failed: {}", String::from_utf8_lossy(&out.stderr));
        let tree = String::from_utf8_lossy(&out.stdout);
        let mut deps: Vec<&str> =
            tree.lines().skip(1).filter_map(|l| l.split_whitespace().next()).filter(|n| !n.is_empty()).collect();
        deps.sort_unstable();
        deps.dedup();
        assert_eq!(
            deps,
            ["nalgebra", "serde"],
            "avalanche-core may depend on nalgebra and serde only (the physics knows no face); `cargo tree` shows:\n{tree}"
        );
        assert!(tree.lines().next().is_some_and(|l| l.starts_with("avalanche-core")), "unexpected tree:\n{tree}");
    }

    #[test]
    fn a_panic_message_is_the_payload_text() {
        let text = |f: fn()| panic_message(&*std::panic::catch_unwind(f).unwrap_err());
        assert_eq!(text(|| panic!("static")), "static");
        assert_eq!(text(|| panic!("formatted {}", 7)), "formatted 7");
        assert_eq!(text(|| std::panic::panic_any(7)), "a panic without a message");
    }
}
