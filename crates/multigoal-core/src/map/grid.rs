//! The occupancy grid (the coordinate convention is in [`crate::cell`]).
//!
//! Cell `(x, y)`: `x` is the column, `y` the row, both 0-based; row 0 is the first line of a
//! MovingAI file and the top row of an image. The centre of a cell is the point `(x, y)`; its
//! obstacle square spans `[x - 0.5, x + 0.5] x [y - 0.5, y + 0.5]`. Everything outside the map
//! counts as obstacle.

use crate::cell::Cell;
use crate::error::{PlanError, Result};

/// Default upper bound on the number of cells a grid may have (8192 x 8192).
pub const DEFAULT_MAX_CELLS: usize = 1 << 26;

/// A static 2D occupancy grid: each cell is free or blocked.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OccupancyGrid {
    width: usize,
    height: usize,
    blocked: Vec<bool>,
}

impl OccupancyGrid {
    /// A grid from row-major blocked flags (`blocked[y * width + x]`).
    ///
    /// # Errors
    /// [`PlanError::EmptyMap`], [`PlanError::MapTooLarge`] above `max_cells`,
    /// [`PlanError::ShapeMismatch`] if `blocked.len() != width * height`.
    pub fn new(width: usize, height: usize, blocked: Vec<bool>, max_cells: usize) -> Result<Self> {
        check_size(width, height, max_cells)?;
        if blocked.len() != width * height {
            return Err(PlanError::ShapeMismatch { expected: width * height, actual: blocked.len() });
        }
        Ok(Self { width, height, blocked })
    }

    /// A grid from text rows; `.` is free, any other character blocked. Meant for tests and
    /// examples.
    ///
    /// # Errors
    /// As [`OccupancyGrid::new`]; rows of unequal length give [`PlanError::ShapeMismatch`].
    ///
    /// ```
    /// use multigoal_core::map::grid::OccupancyGrid;
    /// let grid = OccupancyGrid::from_rows(&["..@", "..."]).unwrap();
    /// assert!(grid.is_blocked(2, 0));
    /// assert!(grid.is_blocked(-1, 0)); // outside counts as obstacle
    /// ```
    pub fn from_rows(rows: &[&str]) -> Result<Self> {
        let height = rows.len();
        let width = rows.first().map_or(0, |r| r.chars().count());
        let blocked: Vec<bool> = rows.iter().flat_map(|r| r.chars().map(|c| c != '.')).collect();
        Self::new(width, height, blocked, DEFAULT_MAX_CELLS)
    }

    /// Width (number of columns).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height (number of rows).
    pub fn height(&self) -> usize {
        self.height
    }

    /// Number of cells.
    pub fn cell_count(&self) -> usize {
        self.blocked.len()
    }

    /// Number of blocked cells.
    pub fn blocked_count(&self) -> usize {
        self.blocked.iter().filter(|&&b| b).count()
    }

    /// Whether `(x, y)` lies on the map.
    pub fn contains(&self, x: i64, y: i64) -> bool {
        x >= 0 && y >= 0 && (x as u64) < self.width as u64 && (y as u64) < self.height as u64
    }

    /// Whether the cell is blocked; cells off the map are blocked.
    pub fn is_blocked(&self, x: i64, y: i64) -> bool {
        !self.contains(x, y) || self.blocked[y as usize * self.width + x as usize]
    }

    /// Row-major index of an on-map cell.
    pub fn index(&self, cell: Cell) -> usize {
        cell.y as usize * self.width + cell.x as usize
    }

    /// The cell of a row-major index.
    pub fn cell(&self, index: usize) -> Cell {
        Cell::new((index % self.width) as i64, (index / self.width) as i64)
    }

    /// The row-major blocked flags.
    pub fn blocked(&self) -> &[bool] {
        &self.blocked
    }
}

/// Checks a grid size before anything is allocated.
///
/// # Errors
/// [`PlanError::EmptyMap`] or [`PlanError::MapTooLarge`].
pub fn check_size(width: usize, height: usize, max_cells: usize) -> Result<()> {
    if width == 0 || height == 0 {
        return Err(PlanError::EmptyMap { width, height });
    }
    match width.checked_mul(height) {
        Some(n) if n <= max_cells && i32::try_from(width).is_ok() && i32::try_from(height).is_ok() => Ok(()),
        _ => Err(PlanError::MapTooLarge { width, height, limit: max_cells }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn size_limits_are_checked_before_allocation() {
        assert!(matches!(check_size(0, 5, 100), Err(PlanError::EmptyMap { .. })));
        assert!(matches!(check_size(100_000, 10_000, DEFAULT_MAX_CELLS), Err(PlanError::MapTooLarge { .. })));
        assert!(matches!(check_size(usize::MAX, 3, usize::MAX), Err(PlanError::MapTooLarge { .. })));
        assert!(check_size(1024, 1024, DEFAULT_MAX_CELLS).is_ok());
    }

    #[test]
    fn shape_mismatch_is_reported() {
        let err = OccupancyGrid::new(3, 2, vec![false; 5], 100).unwrap_err();
        assert_eq!(err, PlanError::ShapeMismatch { expected: 6, actual: 5 });
    }

    #[test]
    fn indices_round_trip() {
        let grid = OccupancyGrid::from_rows(&["...", "..@"]).unwrap();
        let c = Cell::new(2, 1);
        assert_eq!(grid.cell(grid.index(c)), c);
        assert!(grid.is_blocked(2, 1));
        assert!(!grid.is_blocked(1, 1));
        assert!(grid.is_blocked(3, 0));
        assert_eq!(grid.blocked_count(), 1);
    }
}
