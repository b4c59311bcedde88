//! The Path Enhancement Method (PEM): greedy line-of-sight shortcutting of a waypoint path.

use crate::cell::Point;
use crate::map::collision::CollisionModel;

/// Shortcuts `path`: from the anchor (the first waypoint) keep extending to the next waypoint
/// while the straight segment from the anchor stays free; when it does not, the last waypoint
/// that could be reached becomes the new anchor; repeat to the end.
///
/// The result is a subsequence of `path` with the same first and last point. If every segment
/// of `path` is free, so is every segment of the result, and it is never longer (triangle
/// inequality).
///
/// ```
/// use std::sync::Arc;
/// use multigoal_core::{enhance::pem::enhance, map::collision::CollisionModel, map::grid::OccupancyGrid, Point};
/// let grid = Arc::new(OccupancyGrid::from_rows(&["....", "....", "...."]).unwrap());
/// let model = CollisionModel::new(grid, 0.5).unwrap();
/// let path: Vec<Point> = (0..4).map(|x| Point::new(x as f64, 0.0)).collect();
/// assert_eq!(enhance(&model, &path), vec![Point::new(0.0, 0.0), Point::new(3.0, 0.0)]);
/// ```
pub fn enhance(model: &CollisionModel, path: &[Point]) -> Vec<Point> {
    if path.len() <= 2 {
        return path.to_vec();
    }
    let mut out = vec![path[0]];
    let mut anchor = 0;
    while anchor + 1 < path.len() {
        let mut reach = anchor + 1;
        while reach + 1 < path.len() && model.is_free_segment(path[anchor], path[reach + 1]) {
            reach += 1;
        }
        out.push(path[reach]);
        anchor = reach;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell::{polyline_length, Cell};
    use crate::map::grid::OccupancyGrid;
    use crate::segment::astar::astar;
    use proptest::prelude::*;
    use std::sync::Arc;

    proptest! {
        #[test]
        fn pem_is_a_free_shorter_subsequence(cells in proptest::collection::vec(proptest::bool::weighted(0.3), 144), s in 0usize..144, t in 0usize..144, c in prop_oneof![Just(0.5), Just(0.0), 0.1f64..0.9]) {
            let grid = Arc::new(OccupancyGrid::new(12, 12, cells, 1000).unwrap());
            let model = CollisionModel::new(grid.clone(), c).unwrap();
            let found = astar(&model, grid.cell(s), grid.cell(t));
            let path: Vec<Point> = found.cells.iter().map(|c: &Cell| c.centre()).collect();
            let short = enhance(&model, &path);
            prop_assert!(polyline_length(&short) <= polyline_length(&path) + 1e-9);
            let mut it = path.iter();
            for p in &short {
                prop_assert!(it.any(|q| q == p), "not a subsequence");
            }
            for w in short.windows(2) {
                prop_assert!(model.is_free_segment(w[0], w[1]));
            }
            prop_assert_eq!(short.first(), path.first());
            prop_assert_eq!(short.last(), path.last());
        }
    }
}
