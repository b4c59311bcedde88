//! Stage 3, ordering: which goal to visit next (and, for fleets, which robot visits it). A tour is a permutation of goal indices that starts
//! at goal 0 and returns to it.

pub mod allocate;
pub mod ga;
pub mod geodesic;
pub mod held_karp;
pub mod local_search;
pub mod matrix;
pub mod moves;
pub mod nearest;

use std::borrow::Cow;

use crate::cell::{Cell, Point};
use crate::error::Result;
use crate::map::collision::CollisionModel;
use crate::options::{Distance, Order};
use crate::order::ga::ga_tour;
use crate::order::geodesic::geodesic_matrix;
use crate::order::held_karp::{check_limit, held_karp};
use crate::order::local_search::{improve_tour, improve_tour_points};
use crate::order::matrix::DistanceMatrix;
use crate::order::nearest::nearest_neighbour;
use crate::settings::LocalSearchSettings;
use crate::settings::TourSettings;
use crate::termination::Termination;

/// Row-major n x n straight-line distances between points.
pub fn euclidean_matrix(points: &[Point]) -> Vec<f64> {
    let n = points.len();
    (0..n * n).map(|k| points[k / n].distance(points[k % n])).collect()
}

/// The distance matrix of the goals under `distance`; the first `unpaired` goals are not
/// needed among themselves (see [`geodesic_matrix`]).
pub fn distance_matrix(
    model: &CollisionModel,
    goals: &[Cell],
    distance: Distance,
    unpaired: usize,
    stop: &Termination,
) -> Vec<f64> {
    match distance {
        Distance::Euclidean => euclidean_matrix(&goals.iter().map(|g| g.centre()).collect::<Vec<_>>()),
        Distance::Geodesic => geodesic_matrix(model, goals, unpaired, stop),
    }
}

/// The closed tour from goal 0 over a row-major n x n distance matrix. `stop` ends the GA,
/// the exact table and the local search early, each with the best tour it has.
///
/// The exact and the `best` orders need finite, non-negative distances; the others take any
/// (an unreachable goal is at infinite distance).
///
/// # Errors
/// Invalid settings, more goals than `exact` accepts, or a matrix that is not n x n (or not
/// finite and non-negative where that is needed).
pub fn order_matrix(d: &[f64], n: usize, settings: &TourSettings, stop: &Termination) -> Result<Vec<usize>> {
    let dist = |a: usize, b: usize| d[a * n + b];
    match settings.order {
        Order::Given => Ok((0..n).collect()),
        Order::Nearest => Ok(nearest_neighbour(n, dist)),
        Order::Ga => ga_tour(&DistanceMatrix::square(d.to_vec(), n)?, &settings.ga, settings.seed, stop),
        Order::Exact => {
            check_limit(n, settings.exact_order_limit)?;
            held_karp(&DistanceMatrix::new(d.to_vec(), n)?, settings.exact_order_limit, stop)
        }
        Order::Best => improve_tour(&DistanceMatrix::new(d.to_vec(), n)?, &best_settings(settings)?, stop),
    }
}

/// [`order_matrix`] over a matrix that must also be symmetric (up to a relative 1e-9): checked
/// once, and not copied when it is given owned, where [`order_matrix`] copies its slice. The
/// time budget of `best` (`settings.local_search.time_limit_ms`) counts from the call, so that
/// the copy of a borrowed matrix and the check of the n x n entries (together 0.3 s at 5000
/// goals) are part of it.
///
/// # Errors
/// Invalid settings, more goals than `exact` accepts, or a matrix that is not n x n, finite,
/// non-negative and symmetric (the message names the first offending entry).
pub fn order_symmetric_matrix(
    d: Cow<'_, [f64]>,
    n: usize,
    settings: &TourSettings,
    stop: &Termination,
) -> Result<Vec<usize>> {
    match settings.order {
        Order::Best => {
            let ls = best_settings(settings)?;
            let stop = stop.at_most_ms(ls.time_limit_ms);
            improve_tour(&DistanceMatrix::with_starts(d.into_owned(), 0, n)?, &ls, &stop)
        }
        Order::Exact => {
            check_limit(n, settings.exact_order_limit)?;
            held_karp(&DistanceMatrix::with_starts(d.into_owned(), 0, n)?, settings.exact_order_limit, stop)
        }
        _ => order_matrix(DistanceMatrix::with_starts(d.into_owned(), 0, n)?.as_slice(), n, settings, stop),
    }
}

/// The local search settings of `order best` under `settings` (their seed), checked.
fn best_settings(settings: &TourSettings) -> Result<LocalSearchSettings> {
    let ls = LocalSearchSettings { seed: settings.seed, ..settings.local_search };
    ls.validate()?;
    Ok(ls)
}

/// The closed tour from point 0 over arbitrary points on straight-line distances.
///
/// # Errors
/// As [`order_matrix`].
pub fn order_points(points: &[Point], settings: &TourSettings, stop: &Termination) -> Result<Vec<usize>> {
    crate::problem::goals::check_goal_count(points.len())?;
    // `best`'s time budget counts from here: building the matrix of thousands of points is part
    // of the ordering a caller waits for
    if settings.order != Order::Best {
        return order_matrix(&euclidean_matrix(points), points.len(), settings, stop);
    }
    if let Some(p) = points.iter().position(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return Err(crate::error::PlanError::InvalidParameter {
            name: "points",
            message: format!("point {p} is ({}, {}): coordinates must be finite", points[p].x, points[p].y),
        });
    }
    improve_tour_points(points, &best_settings(settings)?, stop)
}

/// Length of the closed tour `order` under the distance `dist`.
pub fn tour_length(order: &[usize], dist: impl Fn(usize, usize) -> f64) -> f64 {
    if order.len() < 2 {
        return 0.0;
    }
    let closing = dist(order[order.len() - 1], order[0]);
    order.windows(2).map(|w| dist(w[0], w[1])).sum::<f64>() + closing
}

/// Test helpers shared by the ordering modules.
#[cfg(test)]
pub(crate) mod testing {
    /// The optimal closed-tour length from goal 0 over a row-major `n` x `n` matrix, by
    /// enumerating every order (small `n` only).
    pub fn brute_force(d: &[f64], n: usize) -> f64 {
        fn permute(rest: &mut [usize], k: usize, d: &[f64], n: usize, best: &mut f64) {
            if k == rest.len() {
                let mut t = vec![0];
                t.extend_from_slice(rest);
                *best = best.min(super::tour_length(&t, |a, b| d[a * n + b]));
                return;
            }
            for i in k..rest.len() {
                rest.swap(k, i);
                permute(rest, k + 1, d, n, best);
                rest.swap(k, i);
            }
        }
        if n < 2 {
            return 0.0;
        }
        let mut rest: Vec<usize> = (1..n).collect();
        let mut best = f64::INFINITY;
        permute(&mut rest, 0, d, n, &mut best);
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::PlanError;

    fn points_matrix(n: usize) -> Vec<f64> {
        // a deterministic scatter: no two points coincide, no symmetry of the layout
        let pts: Vec<Point> = (0..n).map(|i| Point::new((i * 37 % 101) as f64, (i * 53 % 89) as f64)).collect();
        euclidean_matrix(&pts)
    }

    fn settings(order: Order) -> TourSettings {
        let mut s = TourSettings { order, seed: 7, ..TourSettings::default() };
        s.local_search.max_kicks = Some(200);
        s
    }

    #[test]
    fn the_owned_matrix_gives_every_order_the_tour_of_the_slice() {
        let n = 12;
        let d = points_matrix(n);
        for &order in Order::ALL {
            let s = settings(order);
            let owned = order_symmetric_matrix(Cow::Owned(d.clone()), n, &s, &Termination::never()).unwrap();
            assert_eq!(owned, order_matrix(&d, n, &s, &Termination::never()).unwrap(), "{order:?}");
        }
    }

    #[test]
    fn the_owned_matrix_must_be_symmetric_for_every_order() {
        let n = 6;
        let mut d = points_matrix(n);
        d[4 * n + 2] += 1.0;
        for &order in Order::ALL {
            match order_symmetric_matrix(Cow::Borrowed(&d), n, &settings(order), &Termination::never()) {
                Err(PlanError::InvalidParameter { name, message }) => {
                    assert_eq!(name, "distances");
                    assert!(message.contains("from goal 2 to goal 4"), "{message}");
                }
                other => panic!("{order:?}: {other:?}"),
            }
        }
    }
}
