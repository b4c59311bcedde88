//! Cells and points: the coordinate convention shared by every stage.
//!
//! Cell `(x, y)`: `x` is the column, `y` the row, both 0-based; row 0 is the first line of a
//! MovingAI file and the top row of an image. The centre of a cell is the point `(x, y)`; its
//! obstacle square spans `[x - 0.5, x + 0.5] x [y - 0.5, y + 0.5]`. Distances are in cells.

/// A grid cell, `x` = column, `y` = row. Coordinates may lie off the map (then it is blocked).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Cell {
    /// Column, 0-based.
    pub x: i64,
    /// Row, 0-based.
    pub y: i64,
}

impl Cell {
    /// A cell from its column and row.
    pub const fn new(x: i64, y: i64) -> Self {
        Self { x, y }
    }

    /// The cell centre as a point.
    pub fn centre(self) -> Point {
        Point::new(self.x as f64, self.y as f64)
    }
}

/// A point in the plane, in cell units (same axes as [`Cell`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Horizontal coordinate (column direction).
    pub x: f64,
    /// Vertical coordinate (row direction, downwards in images).
    pub y: f64,
}

impl Point {
    /// A point from its coordinates.
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    /// Euclidean distance to another point.
    pub fn distance(self, other: Point) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }
}

/// Length of a polyline.
pub fn polyline_length(points: &[Point]) -> f64 {
    total(points.windows(2).map(|w| w[0].distance(w[1])))
}

/// The sum of `values`, starting from +0.0. (The standard `Sum` of f64 starts from -0.0, so an
/// empty sum, the length of a path of one point, would be reported as "-0.000".)
pub fn total(values: impl Iterator<Item = f64>) -> f64 {
    values.fold(0.0, |a, b| a + b)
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
