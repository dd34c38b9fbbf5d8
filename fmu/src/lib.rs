//! avalanche-fmu: the similarity solution of `avalanche-simsol` as an FMU: FMI 2.0 and FMI 3.0,
//! each with Co-Simulation and Model Exchange, from one shared library.
//!
//! - [`fmi2`], [`fmi3`]: the standards' C types, written out;
//! - [`state_machine`]: which call is legal in which state, per interface and version (one table);
//! - [`variables`]: the variable table (parameters and inputs from the core's parameter table,
//!   outputs from its output table, derivatives and event indicators from its continuous view
//!   and its stations);
//! - [`units`]: unit names and their base-unit exponents;
//! - [`value_references`]: the value references, pinned by name in `fmu/value-references.txt`;
//! - [`instance`]: the one instance core in safe Rust;
//! - [`inline`]: short strings held inline: no table of the library lives on the heap, so a
//!   host that unloads the library gets all of it back;
//! - [`abi`]: what both versions' exports share (`catch_unwind`, the instantiation, the typed get
//!   and set functions, checked slices, FMU states): the logic behind every exported function;
//! - [`ffi`], [`ffi3`]: the exported C functions of FMI 2.0 and FMI 3.0, each its signature and one
//!   call into [`abi`];
//! - [`model_description`](mod@model_description): both `modelDescription.xml` and their tokens, generated from the table;
//! - [`partials`]: partial derivatives for Model Exchange (directional and adjoint);
//! - [`serialize`]: the byte format of serialized FMU states.
//!
//! The crate links neither Zenoh nor an async runtime.

pub mod abi;
pub mod ffi;
pub mod ffi3;
pub mod fmi2;
pub mod fmi3;
pub mod inline;
pub mod instance;
pub mod log;
pub mod model_description;
pub mod partials;
pub mod serialize;
pub mod state_machine;
pub mod units;
pub mod value_references;
pub mod variables;

pub use model_description::{MODEL_IDENTIFIER, guid, model_description, token};
