//! Theta*: any-angle A* over free cell centres. A node's parent may be any earlier node in
//! line of sight (the exact segment test of the collision model), so paths bend only where
//! they must, not at every cell.

use std::collections::BinaryHeap;

use super::SearchStatus;
use crate::cell::{polyline_length, Cell, Point};
use crate::map::collision::CollisionModel;
use crate::queue::MinCost;
use crate::termination::{Termination, POLL_EVERY};

/// A cell not reached yet has no parent.
const NONE: u32 = u32::MAX;

/// A neighbour's cost must improve by more than this to replace its parent: rounding in the
/// sums of Euclidean distances does not count as a shorter path.
const IMPROVEMENT_EPS: f64 = 1e-12;

/// An any-angle path.
#[derive(Debug, Clone, PartialEq)]
pub struct AnyAnglePath {
    /// Whether a path exists.
    pub status: SearchStatus,
    /// The corner points from start to goal (cell centres).
    pub points: Vec<Point>,
    /// Length in cells; infinite without a path.
    pub length: f64,
    /// Nodes expanded.
    pub expanded: usize,
}

/// Theta* from `start` to `goal` (both must be free cells of the model), to the end; see
/// [`theta_star_until`].
///
/// ```
/// use std::sync::Arc;
/// use multigoal_core::{map::collision::CollisionModel, segment::theta::theta_star, Cell, OccupancyGrid};
/// let grid = Arc::new(OccupancyGrid::from_rows(&[".....", ".....", "....."]).unwrap());
/// let model = CollisionModel::new(grid, 0.5).unwrap();
/// let path = theta_star(&model, Cell::new(0, 0), Cell::new(4, 1));
/// assert_eq!(path.points.len(), 2); // straight line
/// assert!((path.length - 17f64.sqrt()).abs() < 1e-12);
/// ```
pub fn theta_star(model: &CollisionModel, start: Cell, goal: Cell) -> AnyAnglePath {
    theta_star_until(model, start, goal, &Termination::never())
}

/// Theta* from `start` to `goal` (both must be free cells of the model); when `stop` ends the
/// run first the answer is [`SearchStatus::Stopped`].
pub fn theta_star_until(model: &CollisionModel, start: Cell, goal: Cell, stop: &Termination) -> AnyAnglePath {
    let none = AnyAnglePath { status: SearchStatus::NoPath, points: vec![], length: f64::INFINITY, expanded: 0 };
    if !model.is_free_cell(start) || !model.is_free_cell(goal) {
        return none;
    }
    let grid = model.grid();
    let n = grid.cell_count();
    let (s, t) = (grid.index(start), grid.index(goal));
    let centre = |i: usize| grid.cell(i).centre();
    let goal_pt = goal.centre();
    let mut g = vec![f64::INFINITY; n];
    let mut parent = vec![NONE; n];
    let mut closed = vec![false; n];
    let mut open = BinaryHeap::new();
    g[s] = 0.0;
    parent[s] = s as u32;
    // smaller f first, then the smaller cell index
    open.push(MinCost::new(centre(s).distance(goal_pt), s as u32));
    let mut expanded = 0;
    while let Some(MinCost { item: index, .. }) = open.pop() {
        let i = index as usize;
        if closed[i] {
            continue;
        }
        if expanded % POLL_EVERY == 0 {
            if let Some(why) = stop.reason() {
                return AnyAnglePath { status: SearchStatus::Stopped(why), expanded, ..none };
            }
        }
        closed[i] = true;
        expanded += 1;
        if i == t {
            let points = trace(&parent, t, &centre);
            return AnyAnglePath { status: SearchStatus::Found, length: polyline_length(&points), points, expanded };
        }
        let p = parent[i] as usize;
        for (j, cost) in model.moves_from(i) {
            if closed[j] {
                continue;
            }
            // Path 2 of Theta*: straight from the grandparent when it sees the neighbour.
            let (via, candidate) = if model.is_free_segment(centre(p), centre(j)) {
                (p, g[p] + centre(p).distance(centre(j)))
            } else {
                (i, g[i] + cost)
            };
            if candidate < g[j] - IMPROVEMENT_EPS {
                g[j] = candidate;
                parent[j] = via as u32;
                open.push(MinCost::new(candidate + centre(j).distance(goal_pt), j as u32));
            }
        }
    }
    AnyAnglePath { expanded, ..none }
}

fn trace(parent: &[u32], goal: usize, centre: &dyn Fn(usize) -> Point) -> Vec<Point> {
    let mut points = vec![centre(goal)];
    let mut i = goal;
    while parent[i] as usize != i {
        i = parent[i] as usize;
        points.push(centre(i));
    }
    points.reverse();
    points
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::grid::OccupancyGrid;
    use crate::segment::astar::astar;
    use proptest::prelude::*;
    use std::sync::Arc;

    proptest! {
        #[test]
        fn theta_is_free_and_not_longer_than_astar(cells in proptest::collection::vec(proptest::bool::weighted(0.25), 196), s in 0usize..196, t in 0usize..196) {
            let grid = Arc::new(OccupancyGrid::new(14, 14, cells, 1000).unwrap());
            let model = CollisionModel::new(grid.clone(), 0.5).unwrap();
            let (a, b) = (grid.cell(s), grid.cell(t));
            let any = theta_star(&model, a, b);
            let grid_path = astar(&model, a, b);
            prop_assert_eq!(any.status, grid_path.status);
            if any.status == SearchStatus::Found {
                for w in any.points.windows(2) {
                    prop_assert!(model.is_free_segment(w[0], w[1]));
                }
                prop_assert!(any.length <= grid_path.length + 1e-9);
                prop_assert!(any.length >= a.centre().distance(b.centre()) - 1e-9);
            }
        }
    }
}
