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

    /// The rooms of the crate (a top-level module: a folder or a file of `src/`) import each other
    /// without a circle, so that each can be read knowing only the rooms below it. Read from the
    /// sources: every `crate::ROOM` a file of another room names (doc links aside).
    #[test]
    fn the_rooms_import_each_other_without_a_circle() {
        let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut files = Vec::new();
        let mut stack = vec![src.clone()];
        while let Some(dir) = stack.pop() {
            for e in std::fs::read_dir(&dir).unwrap() {
                let p = e.unwrap().path();
                if p.is_dir() {
                    stack.push(p);
                } else if p.extension().is_some_and(|x| x == "rs") {
                    files.push(p);
                }
            }
        }
        let room = |p: &std::path::Path| {
            let first = p.strip_prefix(&src).unwrap().components().next().unwrap();
            first.as_os_str().to_string_lossy().trim_end_matches(".rs").to_string()
        };
        let mut edges = std::collections::BTreeSet::new();
        for f in &files {
            let from = room(f);
            for line in std::fs::read_to_string(f).unwrap().lines() {
                let code = line.trim_start();
                if code.starts_with("//") {
                    continue;
                }
                for (i, _) in code.match_indices("crate::") {
                    let to: String =
                        code[i + 7..].chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
                    if !to.is_empty() && to != from && files.iter().any(|g| room(g) == to) {
                        edges.insert((from.clone(), to));
                    }
                }
            }
        }
        // Depth-first search for a circle.
        fn visit(
            r: &str,
            edges: &std::collections::BTreeSet<(String, String)>,
            path: &mut Vec<String>,
            done: &mut std::collections::BTreeSet<String>,
        ) {
            if let Some(k) = path.iter().position(|p| p == r) {
                panic!("the rooms import each other in a circle: {} -> {r}", path[k..].join(" -> "));
            }
            if done.contains(r) {
                return;
            }
            path.push(r.to_string());
            for (_, to) in edges.iter().filter(|(f, _)| f == r) {
                visit(to, edges, path, done);
            }
            path.pop();
            done.insert(r.to_string());
        }
        let mut done = std::collections::BTreeSet::new();
        for f in &files {
            visit(&room(f), &edges, &mut Vec::new(), &mut done);
        }
        assert!(edges.contains(&("simulation".to_string(), "solver".to_string())), "the test reads the imports");
    }

    #[test]
    fn a_panic_message_is_the_payload_text() {
        let text = |f: fn()| panic_message(&*std::panic::catch_unwind(f).unwrap_err());
        assert_eq!(text(|| panic!("static")), "static");
        assert_eq!(text(|| panic!("formatted {}", 7)), "formatted 7");
        assert_eq!(text(|| std::panic::panic_any(7)), "a panic without a message");
    }
}
