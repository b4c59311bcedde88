//! Shortest-path distances between all goals (obstacle-aware ordering).

use rayon::prelude::*;

use super::dijkstra::distance_field;
use crate::collision::CollisionModel;
use crate::grid::Cell;

/// The n x n matrix (row-major) of 8-connected shortest-path lengths between the goals
/// (`f64::INFINITY` where unreachable). One Dijkstra field per goal, computed in parallel;
/// each worker holds one field of O(cells) at a time and keeps only its row, so memory is
/// O(cells) per worker plus O(n^2), never O(n x cells).
pub fn geodesic_matrix(model: &CollisionModel, goals: &[Cell]) -> Vec<f64> {
    let grid = model.grid();
    let n = goals.len();
    let rows: Vec<Vec<f64>> = goals
        .par_iter()
        .map(|&g| {
            let field = distance_field(model, &[g]);
            goals.iter().map(|&h| if grid.contains(h.x, h.y) { field[grid.index(h)] } else { f64::INFINITY }).collect()
        })
        .collect();
    let mut d = vec![0.0; n * n];
    for (i, row) in rows.iter().enumerate() {
        for j in 0..n {
            // both directions come from exact fields; take the smaller to make it symmetric
            // to the last bit
            d[i * n + j] = row[j].min(rows[j][i]);
        }
    }
    d
}
