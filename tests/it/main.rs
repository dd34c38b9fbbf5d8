//! The root crate's integration tests, one binary (each file a module): one link instead of one
//! per file. The parameter sweep (`tests/sweep.rs`) stays a binary of its own, since the suite
//! runs it optimised with its own case count.

mod common;

mod cli;
mod errors;
mod exact;
mod field;
mod field_cli;
mod field_hazard;
mod paper_claims;
mod reference;
mod repository;
mod snapshot;
