//! Goal ordering by iterated Lin-Kernighan search: the strongest heuristic of the crate,
//! seeded and deterministic.
//!
//! 1. Candidate lists: the `neighbours` nearest goals of each goal; for points also the
//!    nearest goal in each quadrant around it (LKH's quadrant candidates), so that clustered
//!    goals keep candidates in the neighbouring clusters.
//! 2. Construction: the greedy-edge tour (shortest candidate edges first, fragments joined by
//!    nearest endpoint), or the nearest-neighbour tour where that is shorter (up to
//!    [`NEAREST_CHECK_LIMIT`] goals: it costs n^2 distance reads). From [`TWO_STARTS_FROM`]
//!    points a second greedy start over the nearest goals alone; each start is searched for a
//!    share of the budget and the search goes on from the better one.
//! 3. Local search to a local optimum of Lin-Kernighan moves (variable-depth sequences of
//!    2-opt reversals with Lin-Kernighan's alternate first step, see `lk.rs`) and Or-opt moves
//!    (a segment of 1 to 3 goals moved elsewhere, in either orientation), tried towards the
//!    candidates only, with a queue of "dirty" goals (don't-look bits) that keeps the work
//!    near the last change. The moves start narrow (few candidates tried at their first
//!    levels, so that many kicks fit in a short budget) and widen once the search stalls.
//! 4. Iterated local search: a random segment-swap kick (the double bridge, which no sequence
//!    of improving 2-opt moves undoes) on a stretch of the tour, local search from the six
//!    goals it touched, and the result is kept when it is not longer, else undone from the
//!    journal of its reversals; once the search has stalled with its wide moves, a kick that
//!    leaves the tour at most [`LocalSearchSettings::walk_deviation`] mean edges above the best
//!    is kept with probability 1/2 (record-to-record travel), so that the walk crosses the
//!    ridges of its basin. After [`LocalSearchSettings::stall_limit`] kicks in a row
//!    without improvement the search restarts from a perturbed tour (the best one kept): below
//!    500 goals it stops after [`LocalSearchSettings::idle_restarts`] restarts in a row that
//!    found nothing shorter, from 500 goals it goes on (so that a larger budget keeps buying
//!    shorter tours on large instances while small ones end once settled); it also stops after
//!    `max_kicks` kicks, or when the [`Termination`] (with the time limit of the settings on
//!    top) says to stop.
//!
//! 5. [`LocalSearchSettings::runs`] independent searches (2 by default) go from the same
//!    construction with their own kicks, on the threads of the pool at once, each with the
//!    whole budget, and the shortest tour is the answer: on two cores, the best of two searches
//!    of one second is shorter than one search of one second (1000 random points: 0.048% above
//!    LKH-3 against 0.068%, ten sets with six seeds each), and the first run is the single
//!    search of the seed, so more runs never give a longer tour.
//!
//! The tour is an array with a position index (`array_tour.rs`), or from [`TWO_LEVEL_FROM`]
//! goals a two-level doubly-linked list whose reversals cost O(sqrt n) (`two_level.rs`). Wall
//! time is only read to stop: with `max_kicks` set and a time limit that does not bind, the
//! result depends on the seed alone.

use rayon::prelude::*;

use crate::cell::Point;
use crate::error::Result;
use crate::order::held_karp::held_karp;
use crate::order::matrix::DistanceMatrix;
use crate::order::nearest::nearest_neighbour;
use crate::order::tour_length;
use crate::settings::LocalSearchSettings;
use crate::termination::Termination;

mod array_tour;
mod construct;
mod cyclic;
mod lk;
mod or_opt;
mod points;
mod search;
mod sparse;
mod two_level;

use array_tour::ArrayTour;
use construct::greedy_edge;
use cyclic::CyclicTour;
use search::Search;
use sparse::Metric;
pub use sparse::{SparseDistances, UNKNOWN_WEIGHT};
use two_level::TwoLevelTour;

/// Smallest instance whose tour is a two-level list rather than an array: below it the
/// array's reversals of the shorter side are cheaper on the local moves of the search
/// (measured: 5000 random points end shorter on the array, 20 000 and 50 000 on the list).
pub const TWO_LEVEL_FROM: usize = 10_000;

/// Candidates of a point taken from each quadrant around it, beyond its nearest points.
const PER_QUADRANT: usize = 1;

/// Smallest set of points searched from two starts (see [`improve_tour_points`]): where the
/// search goes from its start matters more the larger the instance, since kicks only mend the
/// tour locally, and neither start is better on every kind of goal set.
pub const TWO_STARTS_FROM: usize = 500;

/// Largest instance whose construction also tries the nearest-neighbour tour.
pub const NEAREST_CHECK_LIMIT: usize = 2000;

/// Kicks between two polls of the [`Termination`]: a kick and its repair take microseconds.
const KICKS_PER_POLL: usize = 16;

/// Relative size of the smallest gain that counts (per goal, of the initial tour length), and
/// of the tolerance of the acceptance: below it a change is rounding noise.
const RELATIVE_EPS: f64 = 1e-12;

/// Longest of the two segments a kick swaps: short enough that the local search after it has
/// only a stretch of the tour to repair, long enough to move the tour out of the basin its
/// start put it in (measured on 1000-5000 random and clustered points: 150 gave shorter tours
/// in the same time than 10, 25 or 50, and than 400 or more).
const MAX_KICK_SEGMENT: usize = 150;

/// A kick's segments are also at most this fraction (1 / share) of the goals: on a few hundred
/// goals longer ones disturb the whole tour, and each kick then costs a full local search.
const KICK_SEGMENT_SHARE: usize = 6;

/// A short closed tour over the goals of `d`, starting at goal 0; never longer than the
/// nearest-neighbour tour. `stop`, with `settings.time_limit_ms` on top, ends the kicks (and
/// the local search) early; the best tour found so far is returned.
///
/// The matrix should be symmetric; an asymmetric one is searched under the mean of both
/// directions and the tour is returned in its shorter direction.
///
/// ```
/// use multigoal_core::order::local_search::improve_tour;
/// use multigoal_core::order::matrix::DistanceMatrix;
/// use multigoal_core::settings::LocalSearchSettings;
/// use multigoal_core::termination::Termination;
/// // Eight goals on a line, listed out of order: the best tour sweeps out and back.
/// let xs: [f64; 8] = [0.0, 5.0, 2.0, 7.0, 1.0, 6.0, 3.0, 4.0];
/// let d = DistanceMatrix::new((0..64).map(|k| (xs[k / 8] - xs[k % 8]).abs()).collect(), 8).unwrap();
/// let s = LocalSearchSettings { max_kicks: Some(100), ..LocalSearchSettings::default() };
/// let tour = improve_tour(&d, &s, &Termination::never()).unwrap();
/// assert_eq!(multigoal_core::order::tour_length(&tour, |a, b| d.get(a, b)), 14.0);
/// ```
///
/// # Errors
/// [`PlanError::InvalidParameter`] for invalid settings.
///
/// [`PlanError::InvalidParameter`]: crate::error::PlanError::InvalidParameter
pub fn improve_tour(d: &DistanceMatrix, settings: &LocalSearchSettings, stop: &Termination) -> Result<Vec<usize>> {
    settings.validate()?;
    let n = d.len();
    if n <= 3 {
        return held_karp(d, 3, stop);
    }
    let stop = stop.at_most_ms(settings.time_limit_ms);
    let raw = d.as_slice();
    // A symmetric matrix is its own mean (0.5 * (a + a) == a exactly): no second n x n copy,
    // which at 5000 goals is 200 MB and a good part of a one-second budget.
    let symmetric = d.known_symmetric() || crate::order::matrix::first_asymmetry(raw, n, 0.0).is_none();
    let mean;
    let w: &DistanceMatrix = if symmetric {
        d
    } else {
        mean = DistanceMatrix::derived((0..n * n).map(|k| 0.5 * (raw[k] + raw[(k % n) * n + k / n])).collect(), n);
        &mean
    };
    let k = settings.neighbours.min(n - 1);
    let neigh = w.neighbour_lists(k);
    let first: Vec<usize> = (0..=n).map(|i| i * k).collect();
    let tour = search_from_construction(w, &neigh, &first, None, settings, &stop);
    Ok(orient(tour, d))
}

/// [`improve_tour`] over points on straight-line distances, computed when needed: no n x n
/// matrix (200 MB at 5000 points) and no n^2 work before the first kick, so that a time budget
/// holds at any size. Gives the tours [`improve_tour`] gives on the points' matrix.
///
/// # Errors
/// [`PlanError::InvalidParameter`] for invalid settings.
///
/// [`PlanError::InvalidParameter`]: crate::error::PlanError::InvalidParameter
pub fn improve_tour_points(points: &[Point], settings: &LocalSearchSettings, stop: &Termination) -> Result<Vec<usize>> {
    settings.validate()?;
    let n = points.len();
    let w = points::PointMetric::new(points);
    if n <= 3 {
        let small = (0..n * n).map(|k| w.dist(k / n, k % n)).collect();
        return held_karp(&DistanceMatrix::derived(small, n), 3, stop);
    }
    let stop = stop.at_most_ms(settings.time_limit_ms);
    let k = settings.neighbours.min(n - 1);
    let (neigh, first) = points::quadrant_points(points, k, PER_QUADRANT);
    // a second start, greedy over the nearest points alone: see `TWO_STARTS_FROM`
    // (each list starts with the k nearest: the quadrants' extras are farther)
    let nearest_lists = (n >= TWO_STARTS_FROM).then(|| {
        let lists: Vec<usize> = (0..n).flat_map(|i| neigh[first[i]..first[i] + k].iter().copied()).collect();
        (lists, (0..=n).map(|i| i * k).collect())
    });
    let tour = search_from_construction(&w, &neigh, &first, nearest_lists, settings, &stop);
    Ok(orient(tour, &w))
}

/// Construction, then `settings.runs` searches from it at once; the shortest tour found. With
/// `second` (candidate lists for a second greedy start), each search tries both starts for a
/// trial share of the budget and goes on from the better one.
fn search_from_construction<M: Metric + Sync>(
    w: M,
    neigh: &[usize],
    first: &[usize],
    second: Option<(Vec<usize>, Vec<usize>)>,
    settings: &LocalSearchSettings,
    stop: &Termination,
) -> Vec<usize> {
    let n = w.size();
    let mut initial = greedy_edge(&w, neigh, first);
    if n <= NEAREST_CHECK_LIMIT {
        let nearest = nearest_neighbour(n, |a, b| w.dist(a, b));
        if tour_length(&nearest, |a, b| w.dist(a, b)) < tour_length(&initial, |a, b| w.dist(a, b)) {
            initial = nearest;
        }
    }
    let mut starts = vec![initial];
    if let Some((other, other_first)) = second {
        starts.push(greedy_edge(&w, &other, &other_first));
    }
    let run = |k: usize| {
        // run 0 is the search of `settings.seed`; the others kick elsewhere
        let seed = settings.seed.wrapping_add((k as u64).wrapping_mul(0xD1B5_4A32_D192_ED03));
        let own = LocalSearchSettings { seed, ..*settings };
        let (neigh, first, starts) = (neigh.to_vec(), first.to_vec(), starts.clone());
        if n >= TWO_LEVEL_FROM {
            run_from_starts::<&M, TwoLevelTour>(&w, neigh, first, starts, &own, stop)
        } else {
            run_from_starts::<&M, ArrayTour>(&w, neigh, first, starts, &own, stop)
        }
    };
    let tours: Vec<(f64, Vec<usize>)> = (0..settings.runs)
        .into_par_iter()
        .map(|k| {
            let tour = run(k);
            (tour_length(&tour, |x, y| w.dist(x, y)), tour)
        })
        .collect();
    // the first of equally short tours, so that the answer does not hang on the threads
    tours.into_iter().min_by(|a, b| a.0.total_cmp(&b.0)).map(|(_, tour)| tour).unwrap_or_default()
}

/// Kicks per goal each start gets before the search keeps only the better one: a count, not a
/// share of the time, so that a larger budget continues the same search (and can only end
/// shorter), unless the trial needs more than [`TRIAL_SHARE`] of the time.
const TRIAL_KICKS_PER_GOAL: f64 = 0.5;

/// Share of the time left a start's trial may take at most.
const TRIAL_SHARE: f64 = 0.15;

/// The search from each start for its trial share, then on from the best start's tour.
fn run_from_starts<M: Metric, T: CyclicTour>(
    w: M,
    neigh: Vec<usize>,
    first: Vec<usize>,
    starts: Vec<Vec<usize>>,
    settings: &LocalSearchSettings,
    stop: &Termination,
) -> Vec<usize> {
    if starts.len() > 1 {
        let per_goal = (TRIAL_KICKS_PER_GOAL * w.size() as f64) as usize;
        let trial_kicks = settings.max_kicks.map_or(per_goal, |m| per_goal.min((m as f64 * TRIAL_SHARE) as usize));
        let trial = LocalSearchSettings { max_kicks: Some(trial_kicks), ..*settings };
        let kicks_used = trial_kicks * starts.len();
        let mut best: Option<(f64, Vec<usize>)> = None;
        for start in starts {
            let mut search: Search<&M, T> = Search::with_lists(&w, neigh.clone(), first.clone(), start);
            search.run(&trial, &stop.share(TRIAL_SHARE));
            let length = tour_length(&search.best, |a, b| w.dist(a, b));
            if best.as_ref().is_none_or(|(shortest, _)| length < *shortest) {
                best = Some((length, search.best));
            }
        }
        let rest = LocalSearchSettings {
            // new kicks, not those of the trial again
            seed: settings.seed ^ 0x9E37_79B9_7F4A_7C15,
            max_kicks: settings.max_kicks.map(|m| m.saturating_sub(kicks_used)),
            ..*settings
        };
        let mut search: Search<M, T> = Search::with_lists(w, neigh, first, best.map(|b| b.1).unwrap_or_default());
        search.run(&rest, stop);
        return search.best;
    }
    let initial = starts.into_iter().next().unwrap_or_default();
    let mut search: Search<M, T> = Search::with_lists(w, neigh, first, initial);
    search.run(settings, stop);
    search.best
}

/// Rounds of [`improve_tour_sparse`] that make the estimated edges of its tour exact.
const REPAIR_ROUNDS: usize = 3;

/// [`improve_tour`] for large goal sets, on [`SparseDistances`]: moves are tried towards the
/// `settings.neighbours` nearest goals of each list, the construction is the greedy-edge tour
/// alone (the nearest-neighbour tour costs n^2 distance reads), and the other pairs a move
/// reads are estimated ([`SparseDistances::estimate`]).
///
/// When the kicks are done, every edge of the best tour whose distance is only estimated is
/// computed by `exact` (in parallel), learnt, and the local search runs again from its ends;
/// this repeats until the tour holds only exact edges (or after a few rounds, or when `stop`
/// says to stop). An edge that turns out longer than estimated is one the search then tries
/// to replace.
///
/// # Errors
/// [`PlanError::InvalidParameter`] for invalid settings.
///
/// [`PlanError::InvalidParameter`]: crate::error::PlanError::InvalidParameter
pub fn improve_tour_sparse(
    mut d: SparseDistances,
    settings: &LocalSearchSettings,
    exact: &(dyn Fn(usize, usize) -> f64 + Sync),
    stop: &Termination,
) -> Result<Vec<usize>> {
    use rayon::prelude::*;

    settings.validate()?;
    let n = d.len();
    if n <= 3 {
        let small = (0..n * n).map(|k| d.known(k / n, k % n).unwrap_or_else(|| exact(k / n, k % n))).collect();
        return held_karp(&DistanceMatrix::derived(small, n), 3, stop);
    }
    let kicks = stop.at_most_ms(settings.time_limit_ms);
    let mut neigh = Vec::new();
    let mut first = Vec::with_capacity(n + 1);
    first.push(0);
    for i in 0..n {
        let listed = d.listed(i);
        neigh.extend(listed.iter().take(settings.neighbours).map(|&g| g as usize));
        first.push(neigh.len());
    }
    let initial = greedy_edge(&d, &neigh, &first);
    let mut search: Search<SparseDistances, ArrayTour> = Search::with_lists(d, neigh, first, initial);
    search.run(settings, &kicks);
    for _ in 0..REPAIR_ROUNDS {
        let best = &search.best;
        let unknown: Vec<(usize, usize)> =
            (0..n).map(|i| (best[i], best[(i + 1) % n])).filter(|&(a, b)| search.w.known(a, b).is_none()).collect();
        if unknown.is_empty() || stop.stopped() {
            break;
        }
        let lengths: Vec<f64> = unknown.par_iter().map(|&(a, b)| exact(a, b)).collect();
        for (&(a, b), &l) in unknown.iter().zip(&lengths) {
            search.w.learn(a, b, l);
        }
        search.repair(&unknown, stop);
    }
    d = search.w;
    Ok(orient(search.best, &d))
}

/// The tour rotated to start at goal 0, in its shorter direction under `d`; between two
/// directions of equal length (any symmetric matrix) the one whose second goal has the lower
/// index, so that the answer does not hang on rounding.
fn orient<M: Metric>(mut order: Vec<usize>, d: &M) -> Vec<usize> {
    let zero = order.iter().position(|&g| g == 0).unwrap_or(0);
    order.rotate_left(zero);
    let mut backward = order.clone();
    backward[1..].reverse();
    let (f, b) = (tour_length(&order, |a, b| d.dist(a, b)), tour_length(&backward, |a, b| d.dist(a, b)));
    let tol = RELATIVE_EPS * f.max(b);
    if b < f - tol || (b <= f + tol && backward[1] < order[1]) {
        backward
    } else {
        order
    }
}

#[cfg(test)]
mod tests;
