//! Shortest-path distances between goals (obstacle-aware ordering): the full matrix
//! ([`geodesic_matrix`]), or, for large goal sets ordered by `best`, the distances from every
//! goal to its nearest goals only ([`geodesic_candidates`]).
//!
//! The full matrix costs one Dijkstra field per goal over the map and n^2 numbers: for 5000
//! goals on a 512 x 512 map some 5000 fields of a quarter million cells, 200 MB for the matrix
//! and as much again for the local search's symmetrised copy. The local search only moves a goal
//! next to one of its nearest goals, so above [`GEODESIC_FULL_LIMIT`] goals it gets each goal's
//! [`GEODESIC_CANDIDATES`] nearest goals by a Dijkstra that stops once they are settled (its
//! cost is that of the region around the goal, not of the map), and lower bounds for the other
//! pairs; see [`SparseDistances`] for how the tour stays honest.

use rayon::prelude::*;

use crate::cell::{octile, Cell};
use crate::map::collision::CollisionModel;
use crate::map::distance_field::{DistanceField, NO_GOAL};
use crate::order::local_search::SparseDistances;
use crate::termination::Termination;

/// Most goals whose `best` order on geodesic distances reads the full matrix; above, it reads
/// [`geodesic_candidates`]. At 200 goals the matrix takes 200 fields of the map (about a second
/// on a 512 x 512 map), the candidates a few milliseconds, and the tours of both are within a
/// fraction of a percent of each other (`benchmarks/large_goals.py`, the `large_goals` bench).
pub const GEODESIC_FULL_LIMIT: usize = 200;

/// Nearest goals whose geodesic distances [`geodesic_candidates`] computes per goal: more than
/// the local search's candidates (10 by default), so that most pairs a move reads besides its
/// candidate edge are exact too.
pub const GEODESIC_CANDIDATES: usize = 16;

/// The geodesic distances from every goal to its `k` nearest goals (all others if fewer),
/// with the lower bounds of [`SparseDistances`] for the other pairs. One bounded Dijkstra per
/// goal, in parallel, each stopping once its `k` nearest goals are settled: memory is O(n k)
/// plus O(cells) per worker.
///
/// When `stop` ends the run first, the goals not yet searched get empty lists (their
/// distances are then the lower bounds).
pub fn geodesic_candidates(model: &CollisionModel, goals: &[Cell], k: usize, stop: &Termination) -> SparseDistances {
    let grid = model.grid();
    let mut goal_of = vec![NO_GOAL; grid.cell_count()];
    for (i, g) in goals.iter().enumerate() {
        if grid.contains(g.x, g.y) {
            goal_of[grid.index(*g)] = u32::try_from(i).unwrap_or(NO_GOAL);
        }
    }
    let count = k.min(goals.len().saturating_sub(1));
    let searched: Vec<(Vec<(u32, f64)>, f64)> = goals
        .par_iter()
        .map_init(
            || DistanceField::new(grid.cell_count()),
            |field, &g| {
                if stop.stopped() {
                    return (vec![], 0.0);
                }
                let mut found = Vec::with_capacity(count);
                field.run_nearest(model, g, &goal_of, count, &mut found);
                // every goal is reachable (checked with the problem), so a run that settled
                // the whole region listed them all and needs no floor
                let floor = if field.floor().is_finite() { field.floor() } else { 0.0 };
                (found, floor)
            },
        )
        .collect();
    let (lists, floors): (Vec<_>, Vec<_>) = searched.into_iter().unzip();
    let sparse = SparseDistances::new(goals.to_vec(), &lists, floors);
    let landmarks = spread(goals, LANDMARKS);
    let fields: Vec<Vec<f64>> = landmarks
        .par_iter()
        .map_init(
            || DistanceField::new(grid.cell_count()),
            |field, &l| {
                if stop.stopped() {
                    return vec![0.0; goals.len()];
                }
                field.run(model, &[goals[l]], &[]);
                goals.iter().map(|g| field.dist[grid.index(*g)]).map(|d| if d.is_finite() { d } else { 0.0 }).collect()
            },
        )
        .collect();
    sparse.with_landmarks(&fields)
}

/// Landmarks of the lower bounds of [`geodesic_candidates`]: goals whose full distance fields
/// bound every pair from below (the triangle inequality, as in ALT search).
pub const LANDMARKS: usize = 16;

/// `count` goals spread over the map: goal 0, then each time the goal farthest (octile) from
/// those chosen.
fn spread(goals: &[Cell], count: usize) -> Vec<usize> {
    let mut chosen = Vec::with_capacity(count);
    if goals.is_empty() {
        return chosen;
    }
    let mut near = vec![f64::INFINITY; goals.len()];
    let mut next = 0;
    for _ in 0..count.min(goals.len()) {
        chosen.push(next);
        for (d, g) in near.iter_mut().zip(goals) {
            *d = d.min(octile(*g, goals[next]));
        }
        next = (0..goals.len()).max_by(|&a, &b| near[a].total_cmp(&near[b]).then(b.cmp(&a))).unwrap_or(0);
    }
    chosen
}

/// The n x n matrix (row-major) of 8-connected shortest-path lengths between the goals
/// (`f64::INFINITY` where unreachable or not free).
///
/// One Dijkstra field per goal, computed in parallel (rayon); the field of goal i stops once
/// the goals after i are settled (the matrix is symmetric), and each worker holds one field of
/// O(cells) at a time and keeps only its row, so memory is O(cells) per worker plus O(n^2),
/// never O(n x cells).
///
/// The first `unpaired` goals are never needed among themselves (the starts of a fleet: no
/// route goes from one start to another): they get no field of their own, their distances to
/// the others come from the others' fields, and their entries among themselves hold
/// straight-line distances (lower bounds).
///
/// When `stop` ends the run first, the rows not computed hold straight-line distances (a lower
/// bound of the geodesic ones), so the ordering still gets a full matrix.
pub fn geodesic_matrix(model: &CollisionModel, goals: &[Cell], unpaired: usize, stop: &Termination) -> Vec<f64> {
    let grid = model.grid();
    let n = goals.len();
    let unpaired = unpaired.min(n);
    let index = |c: Cell| grid.contains(c.x, c.y).then(|| grid.index(c));
    let straight = |i: usize, j: usize| goals[j].centre().distance(goals[i].centre());
    // row i: the goals it pairs with (the unpaired ones first, then the later ones) and their distances
    let partners = |i: usize| (0..unpaired).chain(i + 1..n);
    let rows: Vec<Vec<f64>> = (0..n)
        .into_par_iter()
        .map_init(
            || DistanceField::new(grid.cell_count()),
            |field, i| {
                if i < unpaired {
                    return vec![];
                }
                let later: Vec<usize> = partners(i).filter_map(|j| index(goals[j])).collect();
                if later.is_empty() {
                    return partners(i).map(|_| f64::INFINITY).collect();
                }
                if stop.stopped() {
                    return partners(i).map(|j| straight(i, j)).collect();
                }
                field.run(model, &[goals[i]], &later);
                partners(i).map(|j| index(goals[j]).map_or(f64::INFINITY, |k| field.dist[k])).collect()
            },
        )
        .collect();
    let mut d = vec![0.0; n * n];
    for i in 0..unpaired {
        for j in 0..unpaired {
            if i != j {
                d[i * n + j] = straight(i, j);
            }
        }
    }
    for (i, row) in rows.iter().enumerate() {
        for (j, &v) in partners(i).zip(row) {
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
        let d = geodesic_matrix(&model, &goals, 0, &Termination::never());
        for (i, &a) in goals.iter().enumerate() {
            for (j, &b) in goals.iter().enumerate() {
                let expect = if i == j { 0.0 } else { astar(&model, a, b).length };
                assert!((d[i * goals.len() + j] - expect).abs() < 1e-9, "{i} {j}");
            }
        }
    }

    #[test]
    fn candidates_are_the_nearest_goals_at_their_matrix_distances() {
        let rows = ["..........", "...@@@@...", "......@...", "..@...@...", "..@......."];
        let grid = Arc::new(OccupancyGrid::from_rows(&rows).unwrap());
        let model = CollisionModel::new(grid, 0.5).unwrap();
        let goals =
            [Cell::new(0, 0), Cell::new(4, 2), Cell::new(9, 4), Cell::new(7, 0), Cell::new(1, 4), Cell::new(5, 4)];
        let n = goals.len();
        let full = geodesic_matrix(&model, &goals, 0, &Termination::never());
        for k in [0, 2, 3, n] {
            let sparse = geodesic_candidates(&model, &goals, k, &Termination::never());
            for i in 0..n {
                let listed = sparse.listed(i);
                assert_eq!(listed.len(), k.min(n - 1));
                // nearest first, and no goal left out is nearer than one listed
                let far = listed.last().map_or(0.0, |&g| full[i * n + g as usize]);
                for j in (0..n).filter(|&j| j != i) {
                    let d = full[i * n + j];
                    if let Some(v) = sparse.known(i, j) {
                        assert!((v - d).abs() < 1e-9, "{i} {j}");
                    } else {
                        assert!(d >= far - 1e-9, "{i} {j}");
                        assert!(sparse.lower_bound(i, j) <= d + 1e-9, "{i} {j}");
                    }
                }
            }
        }
        let stopped = geodesic_candidates(&model, &goals, 3, &Termination::within_seconds(Some(0.0)));
        assert!((0..n).all(|i| stopped.listed(i).is_empty()));
    }

    /// The ordering of large goal sets on the candidates: a valid tour whose true length is
    /// close to that of the full matrix, also when the run is stopped at once.
    #[test]
    fn sparse_order_is_close_to_the_full_matrix_order() {
        use crate::order::local_search::{improve_tour, improve_tour_sparse};
        use crate::order::matrix::DistanceMatrix;
        use crate::order::tour_length;
        use crate::problem::goals::random_goals;
        use crate::settings::LocalSearchSettings;
        // a comb of walls: geodesic distances far from the straight ones
        let rows: Vec<String> = (0..40)
            .map(|y| (0..40).map(|x| if x % 8 == 4 && (y + x / 8 * 13) % 40 > 6 { '@' } else { '.' }).collect())
            .collect();
        let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
        let grid = Arc::new(OccupancyGrid::from_rows(&rows).unwrap());
        let model = CollisionModel::new(grid, 0.5).unwrap();
        let goals = random_goals(&model, 300, 3).unwrap();
        let n = goals.len();
        let never = Termination::never();
        let full = geodesic_matrix(&model, &goals, 0, &never);
        let ls =
            LocalSearchSettings { max_kicks: Some(500), time_limit_ms: 60_000.0, ..LocalSearchSettings::default() };
        let dense = improve_tour(&DistanceMatrix::new(full.clone(), n).unwrap(), &ls, &never).unwrap();
        let exact = |a: usize, b: usize| full[a * n + b];
        let true_length = |t: &[usize]| tour_length(t, |a, b| full[a * n + b]);
        for stop in [never.clone(), Termination::within_seconds(Some(0.0))] {
            let sparse = geodesic_candidates(&model, &goals, GEODESIC_CANDIDATES, &stop);
            let tour = improve_tour_sparse(sparse, &ls, &exact, &stop).unwrap();
            let mut sorted = tour.clone();
            sorted.sort_unstable();
            assert!(sorted.into_iter().eq(0..n) && tour[0] == 0);
            if !stop.stopped() {
                let (got, reference) = (true_length(&tour), true_length(&dense));
                assert!(got <= 1.03 * reference, "{got} against {reference}");
            }
        }
    }

    #[test]
    fn unpaired_goals_keep_every_other_distance() {
        let rows = ["..........", "...@@@@...", "......@...", "..@...@...", "..@......."];
        let grid = Arc::new(OccupancyGrid::from_rows(&rows).unwrap());
        let model = CollisionModel::new(grid, 0.5).unwrap();
        let goals = [Cell::new(0, 0), Cell::new(4, 2), Cell::new(9, 4), Cell::new(7, 0), Cell::new(1, 4)];
        let n = goals.len();
        let full = geodesic_matrix(&model, &goals, 0, &Termination::never());
        let part = geodesic_matrix(&model, &goals, 2, &Termination::never());
        for i in 0..n {
            for j in 0..n {
                let expect = if i < 2 && j < 2 && i != j {
                    goals[i].centre().distance(goals[j].centre())
                } else {
                    full[i * n + j]
                };
                assert!((part[i * n + j] - expect).abs() < 1e-12, "{i} {j}");
            }
        }
    }
}
