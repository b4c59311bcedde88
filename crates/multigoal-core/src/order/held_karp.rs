//! Exact goal ordering by the Held-Karp dynamic programme over subsets.
//!
//! `shortest_path` is the programme proper, for open and closed sequences alike: from a fixed
//! start through `k` nodes to a fixed end. Entry `(S, j)` of its table is the length of the
//! shortest path that leaves the start, visits exactly the nodes of `S` and ends at `j` in `S`.
//! That is 2^k k lengths (f64) plus as many parents (u8), and O(2^k k^2) time, which is why the
//! number of goals is capped. [`held_karp`] is the closed tour from goal 0 (k = n - 1).

use crate::error::{PlanError, Result};
use crate::order::matrix::DistanceMatrix;
use crate::order::moves::improve_path;
use crate::order::nearest::nearest_neighbour;
use crate::settings::MAX_EXACT_LIMIT;
use crate::termination::Termination;

/// Tolerance of the 2-opt fallback of a stopped [`held_karp`], relative to the largest
/// distance: gains below it are rounding noise.
const FALLBACK_EPS: f64 = 1e-10;

/// Checks that `n` goals may be ordered exactly under `limit` (the `exact_limit` setting).
///
/// # Errors
/// [`PlanError::InvalidParameter`] when `limit` exceeds [`MAX_EXACT_LIMIT`] or `n` exceeds
/// `limit`.
pub fn check_limit(n: usize, limit: usize) -> Result<()> {
    if limit > MAX_EXACT_LIMIT {
        return Err(PlanError::InvalidParameter {
            name: "exact_limit",
            message: format!(
                "{limit} exceeds the maximum of {MAX_EXACT_LIMIT} (the table for {limit} goals \
                 would need about {} MB)",
                table_bytes(limit) >> 20
            ),
        });
    }
    if n > limit {
        return Err(PlanError::InvalidParameter {
            name: "exact_limit",
            message: format!(
                "{n} goals exceed the exact ordering limit of {limit} (raise exact_limit; time \
                 and memory grow as 2^n)"
            ),
        });
    }
    Ok(())
}

/// The shortest closed tour over the goals of `d`, starting at goal 0.
///
/// The matrix may be asymmetric; the tour is then optimal in the direction returned. Ties are
/// broken deterministically (the lower goal index wins), so equal inputs give equal tours.
/// `stop` is polled between the layers of the table; a stopped run returns the
/// nearest-neighbour tour improved by 2-opt and Or-opt instead.
///
/// ```
/// use multigoal_core::order::held_karp::held_karp;
/// use multigoal_core::order::matrix::DistanceMatrix;
/// use multigoal_core::options::DEFAULT_EXACT_LIMIT;
/// use multigoal_core::termination::Termination;
/// // Four corners of a unit square, listed so that 0-1-2-3 crosses itself.
/// let p: [(f64, f64); 4] = [(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)];
/// let d: Vec<f64> = (0..16).map(|k| (p[k / 4].0 - p[k % 4].0).hypot(p[k / 4].1 - p[k % 4].1)).collect();
/// let m = DistanceMatrix::new(d, 4).unwrap();
/// let tour = held_karp(&m, DEFAULT_EXACT_LIMIT, &Termination::never()).unwrap();
/// assert_eq!(tour[0], 0);
/// assert_eq!(multigoal_core::order::tour_length(&tour, |a, b| m.get(a, b)), 4.0);
/// ```
///
/// # Errors
/// As [`check_limit`].
pub fn held_karp(d: &DistanceMatrix, limit: usize, stop: &Termination) -> Result<Vec<usize>> {
    let n = d.len();
    check_limit(n, limit)?;
    if n <= 3 {
        // Every closed tour over at most three goals has the same edges up to direction; for
        // an asymmetric matrix pick the shorter direction.
        let forward: Vec<usize> = (0..n).collect();
        if n == 3 {
            let backward = vec![0, 2, 1];
            if length(&backward, d) < length(&forward, d) {
                return Ok(backward);
            }
        }
        return Ok(forward);
    }
    let path = shortest_path(n - 1, |j| d.get(0, j + 1), |i, j| d.get(i + 1, j + 1), |j| d.get(j + 1, 0), stop);
    Ok(match path {
        Some((_, order)) => std::iter::once(0).chain(order.into_iter().map(|j| j + 1)).collect(),
        None => fallback(d),
    })
}

/// The nearest-neighbour tour improved by 2-opt and Or-opt: what a stopped [`held_karp`]
/// returns (microseconds for the sizes the table accepts).
fn fallback(d: &DistanceMatrix) -> Vec<usize> {
    let mut seq = nearest_neighbour(d.len(), |a, b| d.get(a, b));
    seq.push(0);
    improve_path(&mut seq, |a, b| d.get(a, b), FALLBACK_EPS * d.max().max(f64::MIN_POSITIVE));
    seq.pop();
    seq
}

/// Bytes of the DP table (lengths and parents) for `n` goals.
fn table_bytes(n: usize) -> usize {
    let m = n.saturating_sub(1);
    (1usize << m) * m * (std::mem::size_of::<f64>() + 1)
}

/// Closed length of `order` under `d`.
fn length(order: &[usize], d: &DistanceMatrix) -> f64 {
    crate::order::tour_length(order, |a, b| d.get(a, b))
}

/// The shortest path from a start through all of the nodes `0..k` (at most
/// [`MAX_EXACT_LIMIT`]) to an end, with its length: `first(j)` is the distance from the start
/// to `j`, `step(i, j)` from `i` to `j`, `last(j)` from `j` to the end (0 for an open path).
/// Ties go to the lower index. `None` when `stop` said to stop between two layers of the
/// table.
pub(crate) fn shortest_path(
    k: usize,
    first: impl Fn(usize) -> f64,
    step: impl Fn(usize, usize) -> f64,
    last: impl Fn(usize) -> f64,
    stop: &Termination,
) -> Option<(f64, Vec<usize>)> {
    debug_assert!(k <= MAX_EXACT_LIMIT);
    if k == 0 {
        return Some((0.0, Vec::new()));
    }
    let full = (1usize << k) - 1;
    let mut cost = vec![f64::INFINITY; (full + 1) * k];
    let mut parent = vec![u8::MAX; (full + 1) * k];
    for j in 0..k {
        cost[(1 << j) * k + j] = first(j);
    }
    // Layer by layer (subsets of `size` nodes): every subset of `mask` without `j` is in the
    // layer before.
    for size in 2..=k {
        if stop.stopped() {
            return None;
        }
        let mut mask = (1usize << size) - 1;
        while mask <= full {
            for j in BitIter(mask) {
                let prev = mask ^ (1 << j);
                let row = &cost[prev * k..(prev + 1) * k];
                let (mut best, mut arg) = (f64::INFINITY, u8::MAX);
                // Ascending i with a strict comparison: the lowest index wins a tie.
                for i in BitIter(prev) {
                    let c = row[i] + step(i, j);
                    if c < best {
                        best = c;
                        arg = i as u8;
                    }
                }
                cost[mask * k + j] = best;
                parent[mask * k + j] = arg;
            }
            mask = next_subset(mask);
        }
    }
    let (mut best, mut end) = (f64::INFINITY, 0);
    for j in 0..k {
        let c = cost[full * k + j] + last(j);
        if c < best {
            best = c;
            end = j;
        }
    }
    // Walk the parents back from the last node to the first.
    let mut order = Vec::with_capacity(k);
    let mut mask = full;
    let mut j = end;
    loop {
        order.push(j);
        let p = parent[mask * k + j];
        mask ^= 1 << j;
        if p == u8::MAX {
            break;
        }
        j = p as usize;
    }
    order.reverse();
    Some((best, order))
}

/// The next larger mask with as many set bits (Gosper's hack).
fn next_subset(mask: usize) -> usize {
    let low = mask & mask.wrapping_neg();
    let ripple = mask + low;
    ripple | (((mask ^ ripple) >> 2) / low)
}

/// Indices of the set bits of a mask, lowest first.
struct BitIter(usize);

impl Iterator for BitIter {
    type Item = usize;

    fn next(&mut self) -> Option<usize> {
        if self.0 == 0 {
            return None;
        }
        let i = self.0.trailing_zeros() as usize;
        self.0 &= self.0 - 1;
        Some(i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::DEFAULT_EXACT_LIMIT;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// [`held_karp`] on a raw matrix, checked as [`crate::order::order_matrix`] does.
    fn hk(d: &[f64], n: usize, limit: usize) -> Result<Vec<usize>> {
        check_limit(n, limit)?;
        held_karp(&DistanceMatrix::new(d.to_vec(), n)?, limit, &Termination::never())
    }

    fn euclidean(pts: &[(f64, f64)]) -> Vec<f64> {
        let n = pts.len();
        (0..n * n).map(|k| (pts[k / n].0 - pts[k % n].0).hypot(pts[k / n].1 - pts[k % n].1)).collect()
    }

    fn assert_tour(tour: &[usize], n: usize) {
        let mut sorted = tour.to_vec();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..n).collect::<Vec<_>>());
        if n > 0 {
            assert_eq!(tour[0], 0);
        }
    }

    #[test]
    fn equals_brute_force_on_random_instances() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for trial in 0..60 {
            let n = 1 + trial % 9;
            let pts: Vec<(f64, f64)> =
                (0..n).map(|_| (rng.random_range(0.0..100.0), rng.random_range(0.0..100.0))).collect();
            let d = euclidean(&pts);
            let tour = hk(&d, n, DEFAULT_EXACT_LIMIT).unwrap();
            assert_tour(&tour, n);
            let opt = crate::order::testing::brute_force(&d, n);
            let got = crate::order::tour_length(&tour, |a, b| d[a * n + b]);
            assert!((got - opt).abs() < 1e-9, "trial {trial}, n = {n}: {got} vs {opt}");
        }
    }

    #[test]
    fn deterministic_on_ties() {
        // All distances equal: every tour is optimal, the answer must not change.
        let n = 8;
        let d: Vec<f64> = (0..n * n).map(|k| if k / n == k % n { 0.0 } else { 1.0 }).collect();
        let first = hk(&d, n, DEFAULT_EXACT_LIMIT).unwrap();
        assert_tour(&first, n);
        assert_eq!(first, hk(&d, n, DEFAULT_EXACT_LIMIT).unwrap());
    }

    #[test]
    fn too_many_goals_are_refused() {
        let n = 6;
        let d = vec![1.0; n * n];
        let err = hk(&d, n, 5).unwrap_err();
        match err {
            PlanError::InvalidParameter { name, message } => {
                assert_eq!(name, "exact_limit");
                assert!(message.contains("6 goals exceed the exact ordering limit of 5"), "{message}");
            }
            other => panic!("unexpected error {other:?}"),
        }
        let err = hk(&d, n, MAX_EXACT_LIMIT + 1).unwrap_err();
        assert!(matches!(err, PlanError::InvalidParameter { name: "exact_limit", .. }), "{err:?}");
        assert!(hk(&d, n, MAX_EXACT_LIMIT).is_ok());
    }

    #[test]
    fn bad_matrices_are_refused() {
        let n = 5;
        let mut d = vec![1.0; n * n];
        d[2 * n + 3] = f64::INFINITY;
        let err = hk(&d, n, DEFAULT_EXACT_LIMIT).unwrap_err();
        match err {
            PlanError::InvalidParameter { name, message } => {
                assert_eq!(name, "distances");
                assert!(message.contains("distance from goal 2 to goal 3 is not finite"), "{message}");
            }
            other => panic!("unexpected error {other:?}"),
        }
        d[2 * n + 3] = f64::NAN;
        assert!(hk(&d, n, DEFAULT_EXACT_LIMIT).is_err());
        d[2 * n + 3] = -1.0;
        assert!(hk(&d, n, DEFAULT_EXACT_LIMIT).is_err());
        assert!(hk(&d[..n * n - 1], n, DEFAULT_EXACT_LIMIT).is_err());
    }

    #[test]
    fn a_full_size_instance_is_solved() {
        // 15 points on a circle in scrambled order: the optimum follows the circle.
        let n = 15;
        let perm: Vec<usize> = (0..n).map(|i| i * 4 % n).collect();
        let pts: Vec<(f64, f64)> = perm
            .iter()
            .map(|&k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                (t.cos(), t.sin())
            })
            .collect();
        let d = euclidean(&pts);
        let tour = hk(&d, n, DEFAULT_EXACT_LIMIT).unwrap();
        assert_tour(&tour, n);
        let circle = 2.0 * n as f64 * (std::f64::consts::PI / n as f64).sin();
        assert!((crate::order::tour_length(&tour, |a, b| d[a * n + b]) - circle).abs() < 1e-9);
    }

    #[test]
    fn a_stopped_run_returns_a_heuristic_tour() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let n = 12;
        let pts: Vec<(f64, f64)> =
            (0..n).map(|_| (rng.random_range(0.0..100.0), rng.random_range(0.0..100.0))).collect();
        let d = DistanceMatrix::new(euclidean(&pts), n).unwrap();
        let tour = held_karp(&d, DEFAULT_EXACT_LIMIT, &Termination::within_seconds(Some(0.0))).unwrap();
        assert_tour(&tour, n);
        let nn = nearest_neighbour(n, |a, b| d.get(a, b));
        assert!(length(&tour, &d) <= length(&nn, &d) + 1e-9);
    }
}
