//! The orchestrator: the only module that knows every stage.

pub mod batch;
pub mod fleet;
pub mod segment;
pub mod tour;
