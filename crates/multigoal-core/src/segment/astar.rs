//! A* on the 8-connected grid of free cell centres with octile costs: complete and optimal.
//!
//! The search runs over flat arrays: one 16-byte record per cell (cost so far as exact move
//! counts, parent, generation stamp), the model's precomputed free-move masks, neighbour
//! offsets as index deltas and a packed-integer heap ([`GridQueue`]). Costs are counted in
//! straight and diagonal moves ([`Octile`]), so equal `f` values are bit-identical and the
//! tie-break toward the goal (larger `g` first) works as intended. Nothing is allocated per
//! node; the arrays and the heap are reused across queries and reset lazily by a stamp.

use super::{GridPath, SearchStatus};
use crate::cell::cell_path_length;
use crate::cell::Cell;
use crate::map::collision::{CollisionModel, DIRECTIONS};
use crate::queue::{GridQueue, Octile};
use crate::termination::{Termination, POLL_EVERY};

/// The parent of the start cell: no cell.
const NONE: u32 = u32::MAX;

/// What a search knows of one cell, as four words: the cost so far (straight and diagonal
/// moves), the parent and the stamp, the generation of the query that last touched it
/// (`generation` means open, reached; `generation + 1` closed, expanded). All zero is "never
/// touched", so a new state's records come zeroed from the allocator (page by page as a
/// search touches them) instead of being written: a one-off query on a large map costs what
/// it searches, not the map.
type Record = [u32; 4];

/// The fields of a [`Record`].
const STAMP: usize = 3;
const PARENT: usize = 2;

fn record(g: Octile, parent: u32, stamp: u32) -> Record {
    [g.straight, g.diagonal, parent, stamp]
}

fn cost(r: &Record) -> Octile {
    Octile { straight: r[0], diagonal: r[1] }
}

/// Reusable A* search state: its arrays are sized to the grid once and reset lazily by a
/// generation stamp, so repeated queries cost only what they touch.
#[derive(Debug, Clone)]
pub struct AStar {
    nodes: Vec<Record>,
    open: GridQueue,
    generation: u32,
}

/// The index deltas of [`DIRECTIONS`] on a grid `width` cells wide.
pub(crate) fn index_deltas(width: usize) -> [isize; 8] {
    DIRECTIONS.map(|(dx, dy)| dy as isize * width as isize + dx as isize)
}

/// The counts of one move in direction `k` of [`DIRECTIONS`] (odd `k` are diagonal).
pub(crate) const fn unit_move(k: usize) -> Octile {
    if k % 2 == 1 {
        Octile { straight: 0, diagonal: 1 }
    } else {
        Octile { straight: 1, diagonal: 0 }
    }
}

impl AStar {
    /// Search state for grids of `cells` cells.
    pub fn new(cells: usize) -> Self {
        Self { nodes: vec![[0; 4]; cells], open: GridQueue::default(), generation: 0 }
    }

    /// Starts a query: a fresh pair of stamps, every record reset when they run out.
    fn next_generation(&mut self) -> u32 {
        if self.generation >= u32::MAX - 2 {
            for node in &mut self.nodes {
                node[STAMP] = 0;
            }
            self.generation = 0;
        }
        self.generation += 2;
        self.generation
    }

    /// Shortest 8-connected path from `start` to `goal`. Both must be free cells of the model;
    /// otherwise the answer is [`SearchStatus::NoPath`]. When `stop` ends the run first the
    /// answer is [`SearchStatus::Stopped`].
    ///
    /// # Panics
    /// If the state was sized for a grid of another cell count.
    pub fn find_path(&mut self, model: &CollisionModel, start: Cell, goal: Cell, stop: &Termination) -> GridPath {
        let grid = model.grid();
        let none = |status, expanded| GridPath { status, cells: vec![], length: f64::INFINITY, expanded };
        if !model.is_free_cell(start) || !model.is_free_cell(goal) {
            return none(SearchStatus::NoPath, 0);
        }
        assert_eq!(self.nodes.len(), grid.cell_count(), "A* state sized for another grid");
        let open_stamp = self.next_generation();
        let closed_stamp = open_stamp + 1;
        let width = grid.width();
        let deltas = index_deltas(width);
        let (gx, gy) = (goal.x as u32, goal.y as u32);
        let (s, t) = (grid.index(start), grid.index(goal));
        let nodes = &mut self.nodes;
        let open = &mut self.open;
        open.clear();
        nodes[s] = record(Octile::default(), NONE, open_stamp);
        let h0 = Octile::between(gx.abs_diff(start.x as u32), gy.abs_diff(start.y as u32));
        open.push(h0.value(), 0.0, s as u32);
        let mut expanded = 0;
        while let Some(index) = open.pop() {
            let i = index as usize;
            let node = nodes[i];
            // a stale entry: the cell was expanded from a cheaper entry already
            if node[STAMP] == closed_stamp {
                continue;
            }
            if expanded % POLL_EVERY == 0 {
                if let Some(why) = stop.reason() {
                    return none(SearchStatus::Stopped(why), expanded);
                }
            }
            nodes[i][STAMP] = closed_stamp;
            expanded += 1;
            if i == t {
                let cells = trace(nodes, width, t);
                return GridPath { status: SearchStatus::Found, length: cell_path_length(&cells), cells, expanded };
            }
            let (x, y) = ((i % width) as u32, (i / width) as u32);
            let mut mask = model.move_mask_of(i);
            while mask != 0 {
                let k = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let j = i.wrapping_add_signed(deltas[k]);
                let next = &mut nodes[j];
                if next[STAMP] == closed_stamp {
                    continue;
                }
                let ng = cost(&node).plus(unit_move(k));
                let g = ng.value();
                if next[STAMP] == open_stamp && g >= cost(next).value() {
                    continue;
                }
                *next = record(ng, index, open_stamp);
                let (dx, dy) = DIRECTIONS[k];
                let (nx, ny) = (x.wrapping_add_signed(dx as i32), y.wrapping_add_signed(dy as i32));
                let f = ng.plus(Octile::between(nx.abs_diff(gx), ny.abs_diff(gy)));
                open.push(f.value(), g, j as u32);
            }
        }
        none(SearchStatus::NoPath, expanded)
    }
}

/// The cells from the start to `goal`, following the parents.
fn trace(nodes: &[Record], width: usize, goal: usize) -> Vec<Cell> {
    let cell = |i: usize| Cell::new((i % width) as i64, (i / width) as i64);
    let mut cells = vec![cell(goal)];
    let mut i = goal;
    while nodes[i][PARENT] != NONE {
        i = nodes[i][PARENT] as usize;
        cells.push(cell(i));
    }
    cells.reverse();
    cells
}

/// One-off A* query that runs to the end; see [`AStar::find_path`].
///
/// ```
/// use multigoal_core::{map::collision::CollisionModel, segment::astar::astar, Cell, OccupancyGrid};
/// let grid = OccupancyGrid::from_rows(&["....", ".@@.", "...."]).unwrap();
/// let model = CollisionModel::new(std::sync::Arc::new(grid.clone()), 0.5).unwrap();
/// let path = astar(&model, Cell::new(0, 1), Cell::new(3, 1));
/// // No corner cutting at clearance 0.5: up, three cells across, down.
/// assert!((path.length - 5.0).abs() < 1e-12);
/// ```
pub fn astar(model: &CollisionModel, start: Cell, goal: Cell) -> GridPath {
    AStar::new(model.grid().cell_count()).find_path(model, start, goal, &Termination::never())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::distance_field::distance_field;
    use crate::map::grid::OccupancyGrid;
    use proptest::prelude::*;

    #[test]
    fn detour_around_a_wall() {
        let grid = OccupancyGrid::from_rows(&["....", ".@@.", "...."]).unwrap();
        let model = CollisionModel::new(std::sync::Arc::new(grid.clone()), 0.5).unwrap();
        let path = astar(&model, Cell::new(0, 1), Cell::new(3, 1));
        // No corner cutting: up, across three cells, down.
        assert!((path.length - 5.0).abs() < 1e-12, "{}", path.length);
        assert_eq!(path.cells.first(), Some(&Cell::new(0, 1)));
        assert_eq!(path.cells.last(), Some(&Cell::new(3, 1)));
    }

    #[test]
    fn walled_off_goal_has_no_path() {
        let grid = OccupancyGrid::from_rows(&[".@.", ".@.", ".@."]).unwrap();
        let model = CollisionModel::new(std::sync::Arc::new(grid.clone()), 0.5).unwrap();
        let path = astar(&model, Cell::new(0, 0), Cell::new(2, 2));
        assert_eq!(path.status, SearchStatus::NoPath);
        assert!(path.cells.is_empty());
    }

    proptest! {
        #[test]
        fn astar_equals_dijkstra(cells in proptest::collection::vec(proptest::bool::weighted(0.3), 100), s in 0usize..100, t in 0usize..100) {
            let grid = OccupancyGrid::new(10, 10, cells, 1000).unwrap();
            let model = CollisionModel::new(std::sync::Arc::new(grid.clone()), 0.5).unwrap();
            let (a, b) = (grid.cell(s), grid.cell(t));
            let path = astar(&model, a, b);
            let field = distance_field(&model, &[a]);
            if model.is_free_cell(a) && model.is_free_cell(b) && field[t].is_finite() {
                prop_assert!((path.length - field[t]).abs() < 1e-9);
                for w in path.cells.windows(2) {
                    prop_assert!(model.is_free_segment(w[0].centre(), w[1].centre()));
                }
            } else {
                prop_assert_eq!(path.status, SearchStatus::NoPath);
            }
        }
    }
}
