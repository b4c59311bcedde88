//! Single-robot searches on the 8-connected grid of free cell centres.

pub mod astar;
pub mod components;
pub mod dijkstra;
pub mod exact;
pub mod geodesic;
pub mod tangent;
pub mod theta;

use crate::grid::Cell;

/// Outcome of a point-to-point search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SearchStatus {
    /// A path was found.
    Found,
    /// The goal cannot be reached from the start.
    NoPath,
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

/// Octile distance: the length of the shortest 8-connected path on an empty grid.
pub fn octile(a: Cell, b: Cell) -> f64 {
    let dx = (a.x - b.x).abs() as f64;
    let dy = (a.y - b.y).abs() as f64;
    let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
    hi - lo + lo * std::f64::consts::SQRT_2
}

/// Length of an 8-connected cell path, summed by move type so that it is exact to the last
/// bit for paths of any length.
pub fn cell_path_length(cells: &[Cell]) -> f64 {
    let diagonal = cells.windows(2).filter(|w| w[0].x != w[1].x && w[0].y != w[1].y).count();
    let straight = cells.len().saturating_sub(1) - diagonal;
    straight as f64 + diagonal as f64 * std::f64::consts::SQRT_2
}
