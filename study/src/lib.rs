//! The work-precision study of avalanche-simsol's integrators against peers, and the stability
//! map. Everything here is measurement and reporting: the physics comes from the core crate.
//!
//! - [`scenario`]: the study's scenario set (`study/scenarios.json`) and its references.
//! - [`measure`]: the error measure (max over the outputs and the output grid, relative) and the
//!   event-time error; wall-time statistics of repeated runs.
//! - [`ours`]: our methods through `Simulation` (as a user calls them).
//! - [`peers`]: the Rust peers (`ode_solvers`, `diffsol`) on the same model and events.
//! - [`chart`]: the PNG charts (plotters).
//! - [`report`]: CSV, markdown tables, the headline.

pub mod chart;
pub mod measure;
pub mod ours;
pub mod peers;
pub mod progress;
pub mod report;
pub mod scenario;
pub mod stability;

pub use measure::{Point, Traj};
pub use scenario::StudyScenario;

/// The machine the study runs on: CPU model (from /proc/cpuinfo) and logical cores.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(0);
    format!("{cpu}, {cores} logical cores available, {} {}", std::env::consts::OS, std::env::consts::ARCH)
}
