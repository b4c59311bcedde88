//! Stage 4, segment planners: a path between two goals (A*, jump point search, the BNM, Theta*,
//! the exact planner).

pub mod astar;
pub mod bnm;
pub mod exact;
pub mod jps;
pub mod planners;
pub mod potential;
pub mod tangent;
pub mod theta;

use crate::cell::Cell;
use crate::termination::Stop;

/// Outcome of a point-to-point search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SearchStatus {
    /// A path was found.
    Found,
    /// The goal cannot be reached from the start.
    NoPath,
    /// The run stopped the search before it was done.
    Stopped(Stop),
}

/// A path found by a grid search.
#[derive(Debug, Clone, PartialEq)]
pub struct GridPath {
    /// Whether a path exists.
    pub status: SearchStatus,
    /// The cells from start to goal (empty if there is no path).
    pub cells: Vec<Cell>,
    /// Length in cells (straight moves 1, diagonal moves sqrt 2); infinite if there is no path.
    pub length: f64,
    /// Number of cells expanded.
    pub expanded: usize,
}
