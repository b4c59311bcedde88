//! Shortest-path distances between all goals (obstacle-aware ordering).

use rayon::prelude::*;

use crate::cell::Cell;
use crate::map::collision::CollisionModel;
use crate::map::distance_field::DistanceField;
use crate::termination::Termination;

/// The n x n matrix (row-major) of 8-connected shortest-path lengths between the goals
/// (`f64::INFINITY` where unreachable or not free).
///
/// One Dijkstra field per goal, computed in parallel (rayon); the field of goal i stops once
/// the goals after i are settled (the matrix is symmetric), and each worker holds one field of
/// O(cells) at a time and keeps only its row, so memory is O(cells) per worker plus O(n^2),
/// never O(n x cells).
///
/// When `stop` ends the run first, the rows not computed hold straight-line distances (a lower
/// bound of the geodesic ones), so the ordering still gets a full matrix.
pub fn geodesic_matrix(model: &CollisionModel, goals: &[Cell], stop: &Termination) -> Vec<f64> {
    let grid = model.grid();
    let n = goals.len();
    let index = |c: Cell| grid.contains(c.x, c.y).then(|| grid.index(c));
    let rows: Vec<Vec<f64>> = (0..n)
        .into_par_iter()
        .map_init(
            || DistanceField::new(grid.cell_count()),
            |field, i| {
                let later: Vec<usize> = goals[i + 1..].iter().filter_map(|&g| index(g)).collect();
                if later.is_empty() {
                    return vec![];
                }
                if stop.stopped() {
                    return goals[i + 1..].iter().map(|g| g.centre().distance(goals[i].centre())).collect();
                }
                field.run(model, &[goals[i]], &later);
                goals[i + 1..].iter().map(|&g| index(g).map_or(f64::INFINITY, |k| field.dist[k])).collect()
            },
        )
        .collect();
    let mut d = vec![0.0; n * n];
    for (i, row) in rows.iter().enumerate() {
        for (k, &v) in row.iter().enumerate() {
            let j = i + 1 + k;
            d[i * n + j] = v;
            d[j * n + i] = v;
        }
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::grid::OccupancyGrid;
    use crate::segment::astar::astar;
    use std::sync::Arc;

    #[test]
    fn matrix_equals_astar_lengths() {
        let rows = ["..........", "...@@@@...", "......@...", "..@...@...", "..@......."];
        let grid = Arc::new(OccupancyGrid::from_rows(&rows).unwrap());
        let model = CollisionModel::new(grid, 0.5).unwrap();
        let goals = [Cell::new(0, 0), Cell::new(4, 2), Cell::new(9, 4), Cell::new(7, 0), Cell::new(1, 4)];
        let d = geodesic_matrix(&model, &goals, &Termination::never());
        for (i, &a) in goals.iter().enumerate() {
            for (j, &b) in goals.iter().enumerate() {
                let expect = if i == j { 0.0 } else { astar(&model, a, b).length };
                assert!((d[i * goals.len() + j] - expect).abs() < 1e-9, "{i} {j}");
            }
        }
    }
}
