//! avalanche-fmu: the similarity solution of `avalanche-simsol` as an FMI 2.0 Co-Simulation FMU.
//!
//! - [`fmi2`]: the standard's C types, written out;
//! - [`state_machine`]: which call is legal in which state (one table);
//! - [`variables`]: the variable table (parameters and inputs defined here, outputs from the
//!   core's `OUTPUTS`), with value references, causality, variability, start values and ranges;
//! - [`instance`]: one instance in safe Rust (setters, getters, `fmi2DoStep`, …);
//! - [`ffi`]: the exported C functions, each inside `catch_unwind`;
//! - [`model_description`]: `modelDescription.xml` and the GUID, generated from the table;
//! - [`serialize`]: the byte format of serialized FMU states.
//!
//! The crate links neither Zenoh nor an async runtime.

pub mod ffi;
pub mod fmi2;
pub mod instance;
pub mod log;
pub mod model_description;
pub mod serialize;
pub mod state_machine;
pub mod variables;

pub use model_description::{MODEL_IDENTIFIER, guid, model_description};
