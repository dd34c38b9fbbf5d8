//! The node's integration tests, one binary (each file a module): one link of the node and
//! Zenoh instead of one per file.

mod common;

mod failures;
mod history;
mod ids;
mod lifecycle;
mod recovery;
mod router;
mod stream;
