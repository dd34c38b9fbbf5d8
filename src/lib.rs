//! avalanche-simsol: the similarity solution for a finite granular mass (a snow or rock
//! avalanche) sliding down an inclined plane with Coulomb and Voellmy bed friction.
//!
//! The physics ([`model`]), the integrators ([`solver`]), the [`simulation`] that drives them
//! through the mode switches, its [`trajectory`] and the [`continuous`]-time view live in the crate
//! `avalanche-core` (which depends on nalgebra and serde only) and are re-exported here under the
//! same paths. Above them: [`outputs`] is the one table of outputs that the CSV,
//! the FMU and the Zenoh payloads are built from; [`scenario`] reads scenario files; [`field`] is
//! the flow field (depth and velocity anywhere, probes, sections, rasters, peak maps) and
//! [`raster`] its ESRI ASCII grid files; [`files`] reads input files within bounds.

pub mod field;
pub mod files;
pub mod hazard;
pub mod names;
pub mod outputs;
#[cfg(feature = "plot")]
pub mod picture;
#[cfg(feature = "plot")]
pub mod plot;
#[cfg(feature = "plot")]
pub mod plot_field;
pub mod raster;
pub mod runner;
pub mod scenario;
pub mod text;

pub use avalanche_core::{Method, Mode, Model, Options, Parameters, Simulation, Tolerances, Tunables, panic_message};
pub use avalanche_core::{clock, conditioning, continuous, model, simulation, solver, trajectory};
