//! A* on the 8-connected grid of free cell centres with octile costs: complete and optimal.

use std::collections::BinaryHeap;

use super::{GridPath, SearchStatus};
use crate::cell::Cell;
use crate::cell::{cell_path_length, octile};
use crate::map::collision::CollisionModel;
use crate::queue::MinCost;
use crate::termination::{Termination, POLL_EVERY};

/// The parent of the start cell: no cell.
const NONE: u32 = u32::MAX;

/// Reusable A* search state: its arrays are sized to the grid once and reset lazily by a
/// generation stamp, so repeated queries cost only what they touch.
#[derive(Debug, Clone)]
pub struct AStar {
    g: Vec<f64>,
    parent: Vec<u32>,
    stamp: Vec<u32>,
    closed: Vec<u32>,
    generation: u32,
}

impl AStar {
    /// Search state for grids of `cells` cells.
    pub fn new(cells: usize) -> Self {
        Self {
            g: vec![0.0; cells],
            parent: vec![NONE; cells],
            stamp: vec![0; cells],
            closed: vec![0; cells],
            generation: 0,
        }
    }

    fn next_generation(&mut self) {
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.fill(0);
            self.closed.fill(0);
            self.generation = 1;
        }
    }

    /// Shortest 8-connected path from `start` to `goal`. Both must be free cells of the model;
    /// otherwise the answer is [`SearchStatus::NoPath`]. When `stop` ends the run first the
    /// answer is [`SearchStatus::Stopped`].
    pub fn find_path(&mut self, model: &CollisionModel, start: Cell, goal: Cell, stop: &Termination) -> GridPath {
        let grid = model.grid();
        let none = |status, expanded| GridPath { status, cells: vec![], length: f64::INFINITY, expanded };
        if !model.is_free_cell(start) || !model.is_free_cell(goal) {
            return none(SearchStatus::NoPath, 0);
        }
        self.next_generation();
        let gen = self.generation;
        let (s, t) = (grid.index(start), grid.index(goal));
        let mut open = BinaryHeap::new();
        self.g[s] = 0.0;
        self.parent[s] = NONE;
        self.stamp[s] = gen;
        // smaller f first, then larger g (deeper nodes), then the smaller cell index
        open.push(MinCost { cost: octile(start, goal), tie: 0.0, item: s as u32 });
        let mut expanded = 0;
        while let Some(MinCost { tie: g, item: index, .. }) = open.pop() {
            let i = index as usize;
            if self.closed[i] == gen || g > self.g[i] {
                continue;
            }
            if expanded % POLL_EVERY == 0 {
                if let Some(why) = stop.reason() {
                    return none(SearchStatus::Stopped(why), expanded);
                }
            }
            self.closed[i] = gen;
            expanded += 1;
            if i == t {
                let cells = self.trace(model, t);
                return GridPath { status: SearchStatus::Found, length: cell_path_length(&cells), cells, expanded };
            }
            for (j, cost) in model.moves_from(i) {
                let ng = g + cost;
                if self.closed[j] == gen || (self.stamp[j] == gen && ng >= self.g[j]) {
                    continue;
                }
                self.stamp[j] = gen;
                self.g[j] = ng;
                self.parent[j] = index;
                open.push(MinCost { cost: ng + octile(grid.cell(j), goal), tie: ng, item: j as u32 });
            }
        }
        none(SearchStatus::NoPath, expanded)
    }

    fn trace(&self, model: &CollisionModel, goal: usize) -> Vec<Cell> {
        let mut cells = vec![model.grid().cell(goal)];
        let mut i = goal;
        while self.parent[i] != NONE {
            i = self.parent[i] as usize;
            cells.push(model.grid().cell(i));
        }
        cells.reverse();
        cells
    }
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
