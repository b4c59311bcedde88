//! The exact collision model shared by every planner.
//!
//! A point is free iff its distance to every obstacle square (and to the outside of the map) is
//! at least the clearance `c`; a straight segment is free iff all of its points are. With
//! `c = 0.5`, the paper's safety distance and the default, diagonal moves may not cut obstacle
//! corners, which is the MovingAI no-corner-cutting rule.
//!
//! `c = 0` means "touching is allowed": a segment is free iff it stays inside the map, does not
//! enter the interior of the obstacles (the open interior of a square, or an edge shared by two
//! blocked squares) and does not pass through a *pinch point*, the corner where two diagonally
//! adjacent blocked squares meet while the other two cells there are free (not a passage).

use std::sync::{Arc, OnceLock};

use rayon::prelude::*;

use crate::cell::{Cell, Point};
use crate::error::{PlanError, Result};
use crate::map::geometry::{
    clearance_floor, point_segment_distance, point_square_distance, segment_enters_square, segment_square_distance,
    EPS, MIN_CLEARANCE,
};
use crate::map::grid::OccupancyGrid;

/// The eight moves of the 8-connected grid, counter-clockwise from +x (in image axes,
/// +y points down). Index `k` is bit `k` of the move masks.
pub const DIRECTIONS: [(i64, i64); 8] = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)];

/// A grid together with a clearance, with the free cells and free unit moves precomputed.
#[derive(Debug, Clone)]
pub struct CollisionModel {
    grid: Arc<OccupancyGrid>,
    clearance: f64,
    cell_free: Vec<bool>,
    moves: Vec<u8>,
    /// Component labels and sizes, computed on first use (`map::components`).
    components: OnceLock<(Vec<u32>, Vec<usize>)>,
}

impl CollisionModel {
    /// Builds the model; precomputation is parallel over rows.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] if the clearance is negative, not finite, larger
    /// than the map, or positive but below [`MIN_CLEARANCE`].
    pub fn new(grid: Arc<OccupancyGrid>, clearance: f64) -> Result<Self> {
        let limit = grid.width().max(grid.height()) as f64;
        if !clearance.is_finite() || clearance < 0.0 || clearance > limit {
            return Err(PlanError::InvalidParameter {
                name: "clearance",
                message: format!("{clearance:?} (must be a finite number of cells from 0 to {limit})"),
            });
        }
        if clearance > 0.0 && clearance < MIN_CLEARANCE {
            return Err(PlanError::InvalidParameter {
                name: "clearance",
                message: format!(
                    "{clearance:?} (a positive clearance must be at least {MIN_CLEARANCE:?} cells; 0 allows touching)"
                ),
            });
        }
        let cells = grid.cell_count();
        let mut model = Self { grid, clearance, cell_free: Vec::new(), moves: Vec::new(), components: OnceLock::new() };
        model.cell_free =
            (0..cells).into_par_iter().map(|i| model.is_free_point(model.grid.cell(i).centre())).collect();
        model.moves = (0..cells).into_par_iter().map(|i| model.move_mask(i)).collect();
        Ok(model)
    }

    fn move_mask(&self, index: usize) -> u8 {
        if !self.cell_free[index] {
            return 0;
        }
        let cell = self.grid.cell(index);
        let mut mask = 0u8;
        for (k, (dx, dy)) in DIRECTIONS.iter().enumerate() {
            let next = Cell::new(cell.x + dx, cell.y + dy);
            if self.is_free_cell(next) && self.is_free_segment(cell.centre(), next.centre()) {
                mask |= 1 << k;
            }
        }
        mask
    }

    /// The grid.
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// The shared grid handle.
    pub fn grid_arc(&self) -> &Arc<OccupancyGrid> {
        &self.grid
    }

    /// The slot of the model's connected components, filled once on first use by
    /// `map::components::components`: every later problem on this model reuses them.
    pub fn components_slot(&self) -> &OnceLock<(Vec<u32>, Vec<usize>)> {
        &self.components
    }

    /// The clearance in cells.
    pub fn clearance(&self) -> f64 {
        self.clearance
    }

    /// Whether the centre of `cell` is a free point (false off the map).
    pub fn is_free_cell(&self, cell: Cell) -> bool {
        self.grid.contains(cell.x, cell.y) && self.cell_free[self.grid.index(cell)]
    }

    /// Whether the unit move in direction `k` of [`DIRECTIONS`] from the cell with row-major
    /// `index` is a free segment between free cells.
    pub fn can_move(&self, index: usize, k: usize) -> bool {
        self.moves[index] & (1 << k) != 0
    }

    /// Bit mask of the free moves from a cell (bit `k` = [`DIRECTIONS`]`[k]`).
    pub fn move_mask_of(&self, index: usize) -> u8 {
        self.moves[index]
    }

    /// The free unit moves from the cell with row-major `index`: `(neighbour index, cost)`,
    /// cost 1 for straight and sqrt 2 for diagonal moves.
    pub fn moves_from(&self, index: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let mask = self.moves[index];
        let width = self.grid.width() as i64;
        DIRECTIONS.iter().enumerate().filter(move |(k, _)| mask & (1 << k) != 0).map(move |(_, &(dx, dy))| {
            let cost = if dx != 0 && dy != 0 { std::f64::consts::SQRT_2 } else { 1.0 };
            ((index as i64 + dy * width + dx) as usize, cost)
        })
    }

    /// Whether the point is free.
    pub fn is_free_point(&self, p: Point) -> bool {
        self.is_free_segment(p, p)
    }

    /// Whether every point of the straight segment `a`-`b` is free (exact geometry).
    pub fn is_free_segment(&self, a: Point, b: Point) -> bool {
        if !a.x.is_finite() || !a.y.is_finite() || !b.x.is_finite() || !b.y.is_finite() {
            return false;
        }
        if !self.inside_border(a) || !self.inside_border(b) {
            return false;
        }
        let c = self.clearance;
        let mut free = true;
        for_each_candidate(&self.grid, a, b, c + 0.5, |x, y| {
            if free && self.grid.is_blocked(x, y) {
                let centre = Point::new(x as f64, y as f64);
                free = if c == 0.0 {
                    !segment_enters_square(a, b, centre)
                        && !self.touches_pinch(a, b, x, y)
                        && !self.runs_inside_wall(a, b, x, y)
                } else {
                    segment_square_distance(a, b, centre) >= clearance_floor(c)
                };
            }
        });
        free
    }

    /// The outside of the map is an obstacle; it is convex's complement, so the distance of a
    /// segment to it is the smaller endpoint distance.
    fn inside_border(&self, p: Point) -> bool {
        let (w, h) = (self.grid.width() as f64, self.grid.height() as f64);
        let margin = (p.x + 0.5).min(w - 0.5 - p.x).min(p.y + 0.5).min(h - 0.5 - p.y);
        margin >= clearance_floor(self.clearance)
    }

    /// Whether the segment runs (over a positive length) along an edge of blocked cell `(x, y)`
    /// whose other side is blocked too: that edge is inside the obstacle, not on its boundary.
    fn runs_inside_wall(&self, a: Point, b: Point, x: i64, y: i64) -> bool {
        let (xf, yf) = (x as f64, y as f64);
        for (dx, dy) in [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)] {
            if !self.grid.is_blocked(x + dx, y + dy) {
                continue;
            }
            // the shared edge: on the line `along` = `line`, spanning `centre` +- 0.5 across it
            let (line, ends, centre) = if dx != 0 {
                (xf + 0.5 * dx as f64, (a.x, b.x, a.y, b.y), yf)
            } else {
                (yf + 0.5 * dy as f64, (a.y, b.y, a.x, b.x), xf)
            };
            let (p0, p1, q0, q1) = ends;
            let on_line = (p0 - line).abs() < EPS && (p1 - line).abs() < EPS;
            let overlap = q0.max(q1).min(centre + 0.5) - q0.min(q1).max(centre - 0.5);
            if on_line && overlap > EPS {
                return true;
            }
        }
        false
    }

    /// Whether the segment contains a pinch corner of blocked cell `(x, y)`.
    fn touches_pinch(&self, a: Point, b: Point, x: i64, y: i64) -> bool {
        let g = &self.grid;
        for (dx, dy) in [(1, 1), (1, -1), (-1, 1), (-1, -1)] {
            let pinch = g.is_blocked(x + dx, y + dy)
                && g.contains(x + dx, y)
                && !g.is_blocked(x + dx, y)
                && g.contains(x, y + dy)
                && !g.is_blocked(x, y + dy);
            if pinch {
                let corner = Point::new(x as f64 + 0.5 * dx as f64, y as f64 + 0.5 * dy as f64);
                if point_segment_distance(corner, a, b) < EPS {
                    return true;
                }
            }
        }
        false
    }

    /// Exact distance from a point to the nearest obstacle square or the map border, searching
    /// squares up to `max_reach` away (returns `max_reach` if none is nearer).
    pub fn point_distance(&self, p: Point, max_reach: f64) -> f64 {
        let (w, h) = (self.grid.width() as f64, self.grid.height() as f64);
        let mut best = (p.x + 0.5).min(w - 0.5 - p.x).min(p.y + 0.5).min(h - 0.5 - p.y).max(0.0).min(max_reach);
        for_each_candidate(&self.grid, p, p, max_reach + 0.5, |x, y| {
            if self.grid.is_blocked(x, y) {
                best = best.min(point_square_distance(p, Point::new(x as f64, y as f64)));
            }
        });
        best
    }
}

/// Calls `f(x, y)` for every on-map cell whose centre is within Chebyshev distance `reach` of
/// some point of segment `a`-`b`: a superset of the cells whose square can be within
/// `reach - 0.5` of the segment. Column sweep: O(length x reach) cells, not the bounding box.
pub fn for_each_candidate(grid: &OccupancyGrid, a: Point, b: Point, reach: f64, mut f: impl FnMut(i64, i64)) {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let r = reach + EPS;
    let x_lo = ((a.x.min(b.x) - r).ceil() as i64).max(0);
    let x_hi = ((a.x.max(b.x) + r).floor() as i64).min(w - 1);
    let dx = b.x - a.x;
    for x in x_lo..=x_hi {
        let (mut y0, mut y1) = if dx == 0.0 {
            (a.y, b.y)
        } else {
            let mut t0 = ((x as f64 - r - a.x) / dx).clamp(0.0, 1.0);
            let mut t1 = ((x as f64 + r - a.x) / dx).clamp(0.0, 1.0);
            if t0 > t1 {
                std::mem::swap(&mut t0, &mut t1);
            }
            (a.y + t0 * (b.y - a.y), a.y + t1 * (b.y - a.y))
        };
        if y0 > y1 {
            std::mem::swap(&mut y0, &mut y1);
        }
        let y_lo = ((y0 - r).ceil() as i64).max(0);
        let y_hi = ((y1 + r).floor() as i64).min(h - 1);
        for y in y_lo..=y_hi {
            f(x, y);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Brute force over every blocked cell of the map, with its own border rule.
    fn brute_force_free(grid: &OccupancyGrid, c: f64, a: Point, b: Point) -> bool {
        let (w, h) = (grid.width() as f64, grid.height() as f64);
        for p in [a, b] {
            let m = clearance_floor(c);
            if p.x + 0.5 < m || p.y + 0.5 < m || w - 0.5 - p.x < m || h - 0.5 - p.y < m {
                return false;
            }
        }
        let model = CollisionModel {
            grid: Arc::new(grid.clone()),
            clearance: c,
            cell_free: vec![],
            moves: vec![],
            components: OnceLock::new(),
        };
        for i in 0..grid.cell_count() {
            let cell = grid.cell(i);
            if !grid.is_blocked(cell.x, cell.y) {
                continue;
            }
            let centre = cell.centre();
            let hit = if c == 0.0 {
                segment_enters_square(a, b, centre)
                    || model.touches_pinch(a, b, cell.x, cell.y)
                    || model.runs_inside_wall(a, b, cell.x, cell.y)
            } else {
                segment_square_distance(a, b, centre) < clearance_floor(c)
            };
            if hit {
                return false;
            }
        }
        true
    }

    fn arb_case() -> impl Strategy<Value = (OccupancyGrid, f64, Point, Point)> {
        (2usize..12, 2usize..12).prop_flat_map(|(w, h)| {
            (
                proptest::collection::vec(proptest::bool::weighted(0.25), w * h),
                prop_oneof![
                    Just(0.0),
                    Just(MIN_CLEARANCE),
                    Just(0.5),
                    (0.0f64..1.6).prop_map(|c| if c < MIN_CLEARANCE { 0.0 } else { c })
                ],
                (-1.0f64..w as f64, -1.0f64..h as f64, -1.0f64..w as f64, -1.0f64..h as f64),
            )
                .prop_map(move |(cells, c, (ax, ay, bx, by))| {
                    let grid = OccupancyGrid::new(w, h, cells, 1000).unwrap();
                    (grid, c, Point::new(ax, ay), Point::new(bx, by))
                })
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(3000))]
        #[test]
        fn accelerated_check_equals_brute_force((grid, c, a, b) in arb_case()) {
            let model = CollisionModel::new(Arc::new(grid.clone()), c).unwrap();
            prop_assert_eq!(model.is_free_segment(a, b), brute_force_free(&grid, c, a, b));
        }

        #[test]
        fn grid_moves_equal_brute_force((grid, c, _a, _b) in arb_case()) {
            let model = CollisionModel::new(Arc::new(grid.clone()), c).unwrap();
            for i in 0..grid.cell_count() {
                let cell = grid.cell(i);
                for (k, (dx, dy)) in DIRECTIONS.iter().enumerate() {
                    let next = Cell::new(cell.x + dx, cell.y + dy);
                    let expect = brute_force_free(&grid, c, cell.centre(), cell.centre())
                        && brute_force_free(&grid, c, next.centre(), next.centre())
                        && brute_force_free(&grid, c, cell.centre(), next.centre());
                    prop_assert_eq!(model.can_move(i, k), expect);
                }
            }
        }
    }

    #[test]
    fn half_cell_clearance_forbids_corner_cutting() {
        let grid = OccupancyGrid::from_rows(&["..", "@."]).unwrap();
        let model = CollisionModel::new(Arc::new(grid.clone()), 0.5).unwrap();
        assert!(!model.is_free_segment(Point::new(0.0, 0.0), Point::new(1.0, 1.0)));
        assert!(model.is_free_segment(Point::new(0.0, 0.0), Point::new(1.0, 0.0)));
        let touching = CollisionModel::new(Arc::new(grid.clone()), 0.0).unwrap();
        assert!(touching.is_free_segment(Point::new(0.0, 0.0), Point::new(1.0, 1.0)));
    }

    #[test]
    fn an_edge_between_two_blocked_cells_is_inside_the_wall() {
        let grid = OccupancyGrid::from_rows(&["...", "@@.", "..."]).unwrap();
        let model = CollisionModel::new(Arc::new(grid), 0.0).unwrap();
        // along the shared edge x = 0.5 of the two blocked cells of row 1: not free
        assert!(!model.is_free_segment(Point::new(0.5, 0.6), Point::new(0.5, 1.4)));
        // along the outer edge y = 0.5 of the same wall: touching, free
        assert!(model.is_free_segment(Point::new(0.0, 0.5), Point::new(1.5, 0.5)));
    }

    /// A positive clearance never admits the interior of an obstacle, however small.
    #[test]
    fn the_smallest_clearance_keeps_walls_closed() {
        let grid =
            Arc::new(OccupancyGrid::from_rows(&["...@...", "...@...", "...@...", "...@...", "...@..."]).unwrap());
        let model = CollisionModel::new(grid, MIN_CLEARANCE).unwrap();
        assert!(!model.is_free_segment(Point::new(0.0, 2.0), Point::new(6.0, 2.0)));
        assert!(!model.is_free_cell(Cell::new(3, 2)));
        // touching the wall is not keeping a positive clearance
        assert!(!model.is_free_point(Point::new(2.5, 2.0)));
        assert!(model.is_free_point(Point::new(2.5 - 2.0 * MIN_CLEARANCE, 2.0)));
        assert!((0..7).all(|x| (0..5).all(|y| model.is_free_cell(Cell::new(x, y)) == (x != 3))));
    }

    #[test]
    fn pinch_points_are_not_passages_at_zero_clearance() {
        let grid = OccupancyGrid::from_rows(&[".@", "@."]).unwrap();
        let model = CollisionModel::new(Arc::new(grid.clone()), 0.0).unwrap();
        assert!(!model.is_free_segment(Point::new(0.0, 0.0), Point::new(1.0, 1.0)));
    }

    #[test]
    fn bad_clearance_is_rejected() {
        let grid = OccupancyGrid::from_rows(&["..", ".."]).unwrap();
        for c in [-0.1, f64::NAN, f64::INFINITY, 100.0, 1e-9, 1e-300, 0.99e-6] {
            assert!(CollisionModel::new(Arc::new(grid.clone()), c).is_err());
        }
    }
}
