//! The independent checkers: every fact a plan claims is re-derived from the map alone.

pub mod fleet;
pub mod plan;
