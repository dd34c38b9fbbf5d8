//! The work-precision study of avalanche-simsol's integrators against peers, and the stability
//! map. Everything here is measurement and reporting: the physics comes from the core crate.
//!
//! - [`scenario`]: the study's scenario set (`study/scenarios.json`) and its references.
//! - [`measure`]: the error measure (max over the outputs and the output grid, relative) and the
//!   event-time error; wall-time statistics of repeated runs.
//! - [`ours`]: our methods through `Simulation` (as a user calls them).
//! - [`peers`]: the Rust peers (`ode_solvers`, `diffsol`) on the same model and events.
//! - [`bare`]: the bare Dopri5 and Dop853 steppers against ode_solvers' on identical work.
//! - [`baseline`]: the same full solves against a build of the baseline commit, in turns.
//! - [`chart`]: the PNG charts (plotters).
//! - [`floor`]: the cost of one right-hand-side evaluation, the floor of a full solve.
//! - [`report`]: CSV, markdown tables, the headline.

pub mod bare;
pub mod baseline;
pub mod chart;
pub mod floor;
pub mod measure;
pub mod ours;
pub mod peers;
pub mod progress;
pub mod report;
pub mod scenario;
pub mod stability;

pub use measure::{Point, Traj};
pub use scenario::StudyScenario;

#[path = "../../benches/support/machine.rs"]
mod machine;
pub use machine::machine;
