//! avalanche-simsol: the similarity solution for a finite granular mass (a snow or rock
//! avalanche) sliding down an inclined plane with Coulomb and Voellmy bed friction.
//!
//! The physics ([`model`]) and the integrators ([`solver`]) are plain Rust; [`simulation`]
//! drives them through the mode switches; [`outputs`] is the one table of outputs that the CSV,
//! the FMU and the Zenoh payloads are built from; [`scenario`] reads scenario files; [`field`] is
//! the flow field (depth and velocity anywhere, probes, sections, rasters, peak maps) and
//! [`raster`] its ESRI ASCII grid files; [`continuous`] is the continuous-time view for an
//! importer whose own integrator advances the states (the FMU's Model Exchange).

pub mod conditioning;
pub mod continuous;
pub mod field;
pub mod model;
pub mod outputs;
#[cfg(feature = "plot")]
pub mod plot;
#[cfg(feature = "plot")]
pub mod plot_field;
pub mod raster;
pub mod runner;
pub mod scenario;
pub mod simulation;
pub mod solver;
pub mod trajectory;

pub use model::{Parameters, Tunables};
pub use simulation::{Mode, Model, Options, Simulation};
pub use solver::{Method, Tolerances};
