//! Taut enhancement: the shortest path through the corridor of an initial path.
//!
//! The corridor is every cell the initial path passes through, widened by a margin of
//! `ceil(clearance) + 2` cells; everything else is treated as obstacle and the exact planner
//! finds the shortest path inside it. That is string pulling: the result may leave cell centres
//! and bends only at corners at the clearance. It is never longer than the initial path (which
//! lies inside the corridor, at least the margin away from its artificial walls) and, because
//! the corridor only adds obstacles, it is free in the real map. Where the corridor is wide
//! enough to hold a small obstacle the path may pass it on the other side than the initial path
//! did; it is then still valid and no longer.

use std::sync::Arc;

use crate::cell::{polyline_length, Cell, Point};
use crate::map::collision::{for_each_candidate, CollisionModel};
use crate::map::grid::{OccupancyGrid, DEFAULT_MAX_CELLS};
use crate::segment::exact::{exact_path_with, ExactStatus};
use crate::segment::tangent::convex_corners;
use crate::settings::ExactSettings;
use crate::termination::Termination;

/// A taut path and its exact length.
#[derive(Debug, Clone, PartialEq)]
pub struct TautPath {
    /// The path (arcs drawn from outside, as the exact planner draws them).
    pub points: Vec<Point>,
    /// The exact length.
    pub length: f64,
}

/// The corridor of `path` on a window of the map: (origin x, origin y, width, height, blocked).
fn corridor(grid: &OccupancyGrid, path: &[Point], margin: i64) -> (i64, i64, usize, usize, Vec<bool>) {
    let (mut x0, mut y0, mut x1, mut y1) = (i64::MAX, i64::MAX, i64::MIN, i64::MIN);
    let mut touched = Vec::new();
    for w in path.windows(2) {
        for_each_candidate(grid, w[0], w[1], 0.5, |x, y| touched.push((x, y)));
    }
    // One more ring than the corridor: the window's edge then runs along cells that are
    // blocked in the window, so a path cannot follow the edge (which, as the outside of the
    // window, would hide pinch points that the real map has there).
    for &(x, y) in &touched {
        x0 = x0.min(x - margin - 1);
        y0 = y0.min(y - margin - 1);
        x1 = x1.max(x + margin + 1);
        y1 = y1.max(y + margin + 1);
    }
    let (x0, y0) = (x0.max(0), y0.max(0));
    let (x1, y1) = (x1.min(grid.width() as i64 - 1), y1.min(grid.height() as i64 - 1));
    let (w, h) = ((x1 - x0 + 1) as usize, (y1 - y0 + 1) as usize);
    let mut inside = vec![false; w * h];
    for &(x, y) in &touched {
        for yy in (y - margin).max(y0)..=(y + margin).min(y1) {
            for xx in (x - margin).max(x0)..=(x + margin).min(x1) {
                inside[(yy - y0) as usize * w + (xx - x0) as usize] = true;
            }
        }
    }
    let blocked = (0..w * h).map(|i| !inside[i] || grid.is_blocked(x0 + (i % w) as i64, y0 + (i / w) as i64)).collect();
    (x0, y0, w, h, blocked)
}

/// The shortest path through the corridor of `path`, which must run between two cell centres
/// and be free in `model`. `None` if the path does not start and end at cell centres or the
/// exact search gives up (time limit); the caller then keeps the path it had.
pub fn taut_path(
    model: &CollisionModel,
    path: &[Point],
    settings: &ExactSettings,
    stop: &Termination,
) -> Option<TautPath> {
    let (first, last) = (*path.first()?, *path.last()?);
    if path.len() <= 2 {
        return Some(TautPath { points: path.to_vec(), length: polyline_length(path) });
    }
    let as_cell = |p: Point| (p.x.fract() == 0.0 && p.y.fract() == 0.0).then(|| Cell::new(p.x as i64, p.y as i64));
    let (a, b) = (as_cell(first)?, as_cell(last)?);
    let margin = model.clearance().ceil() as i64 + 2;
    let (x0, y0, w, h, blocked) = corridor(model.grid(), path, margin);
    let window = Arc::new(OccupancyGrid::new(w, h, blocked, DEFAULT_MAX_CELLS.max(w * h)).ok()?);
    let local = CollisionModel::new(window, model.clearance()).ok()?;
    let (from, to) = (Cell::new(a.x - x0, a.y - y0), Cell::new(b.x - x0, b.y - y0));
    let found = exact_path_with(&local, &convex_corners(local.grid()), from, to, settings, stop);
    if found.status != ExactStatus::Found {
        return None;
    }
    let points = found.points.iter().map(|p| Point::new(p.x + x0 as f64, p.y + y0 as f64)).collect();
    Some(TautPath { points, length: found.length })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segment::astar::astar;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(150))]
        #[test]
        fn taut_is_free_and_not_longer(cells in proptest::collection::vec(proptest::bool::weighted(0.25), 196), s in 0usize..196, t in 0usize..196, c in prop_oneof![Just(0.5), Just(0.0), 0.1f64..0.5]) {
            let grid = Arc::new(OccupancyGrid::new(14, 14, cells, 1000).unwrap());
            let model = CollisionModel::new(grid.clone(), c).unwrap();
            let found = astar(&model, grid.cell(s), grid.cell(t));
            prop_assume!(found.cells.len() > 2);
            let path: Vec<Point> = found.cells.iter().map(|c| c.centre()).collect();
            let taut = taut_path(&model, &path, &ExactSettings::default(), &Termination::never()).expect("taut path");
            prop_assert!(taut.length <= polyline_length(&path) + 1e-9);
            prop_assert!(polyline_length(&taut.points) >= taut.length - 1e-9);
            for w in taut.points.windows(2) {
                prop_assert!(model.is_free_segment(w[0], w[1]));
            }
            prop_assert_eq!(taut.points.first(), path.first());
            prop_assert_eq!(taut.points.last(), path.last());
        }
    }
}
