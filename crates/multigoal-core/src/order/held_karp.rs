//! Exact goal ordering by the Held-Karp dynamic programme over subsets.
//!
//! Goal 0 is fixed as the start, so the table runs over subsets of the goals 1..n: entry
//! `(S, j)` is the length of the shortest path that leaves goal 0, visits exactly the goals of
//! `S` and ends at `j` in `S`. That is 2^(n-1) (n-1) lengths (f64) plus as many parents (u8),
//! and O(2^n n^2) time, which is why the number of goals is capped.

use crate::error::{PlanError, Result};
use crate::settings::MAX_EXACT_LIMIT;

/// Checks that `d` is an `n` x `n` matrix of finite, non-negative distances.
///
/// Shared by the tour improvers so that every entry point refuses the same inputs with the
/// same message.
pub(crate) fn check_matrix(d: &[f64], n: usize) -> Result<()> {
    let bad = |message: String| Err(PlanError::InvalidParameter { name: "distances", message });
    if n.checked_mul(n) != Some(d.len()) {
        return bad(format!("matrix has {} entries, expected {n} x {n}", d.len()));
    }
    for (k, &v) in d.iter().enumerate() {
        let (i, j) = (k / n, k % n);
        if !v.is_finite() {
            return bad(format!("distance from goal {i} to goal {j} is not finite ({v})"));
        }
        if v < 0.0 {
            return bad(format!("distance from goal {i} to goal {j} is negative ({v})"));
        }
    }
    Ok(())
}

/// The shortest closed tour over `n` goals under the row-major distance matrix `d`
/// (`d[i * n + j]`), starting at goal 0.
///
/// The matrix may be asymmetric; the tour is then optimal in the direction returned. Ties are
/// broken deterministically (the lower goal index wins), so equal inputs give equal tours.
///
/// ```
/// use multigoal_core::order::held_karp::held_karp;
/// use multigoal_core::options::DEFAULT_EXACT_LIMIT;
/// // Four corners of a unit square, listed so that 0-1-2-3 crosses itself.
/// let p: [(f64, f64); 4] = [(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)];
/// let d: Vec<f64> = (0..16).map(|k| (p[k / 4].0 - p[k % 4].0).hypot(p[k / 4].1 - p[k % 4].1)).collect();
/// let tour = held_karp(&d, 4, DEFAULT_EXACT_LIMIT).unwrap();
/// assert_eq!(tour[0], 0);
/// assert_eq!(multigoal_core::order::tour_length(&tour, |a, b| d[a * 4 + b]), 4.0);
/// ```
///
/// # Errors
/// [`PlanError::InvalidParameter`] when `limit` exceeds [`MAX_EXACT_LIMIT`], when `n` exceeds
/// `limit` (`exact_limit`), or when `d` is not an `n` x `n` matrix of finite, non-negative
/// entries (`distances`).
pub fn held_karp(d: &[f64], n: usize, limit: usize) -> Result<Vec<usize>> {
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
    check_matrix(d, n)?;
    if n <= 3 {
        // Every closed tour over at most three goals has the same edges up to direction; for
        // an asymmetric matrix pick the shorter direction.
        let forward: Vec<usize> = (0..n).collect();
        if n == 3 {
            let backward = vec![0, 2, 1];
            if length(&backward, d, n) < length(&forward, d, n) {
                return Ok(backward);
            }
        }
        return Ok(forward);
    }
    Ok(solve(d, n))
}

/// Bytes of the DP table (lengths and parents) for `n` goals.
fn table_bytes(n: usize) -> usize {
    let m = n.saturating_sub(1);
    (1usize << m) * m * (std::mem::size_of::<f64>() + 1)
}

/// Closed length of `order` under `d`.
fn length(order: &[usize], d: &[f64], n: usize) -> f64 {
    crate::order::tour_length(order, |a, b| d[a * n + b])
}

/// The DP proper, for 4 <= n <= [`MAX_EXACT_LIMIT`] on a checked matrix.
fn solve(d: &[f64], n: usize) -> Vec<usize> {
    // Goal g in 1..n is bit g - 1.
    let m = n - 1;
    let full = (1usize << m) - 1;
    let mut cost = vec![f64::INFINITY; (full + 1) * m];
    let mut parent = vec![u8::MAX; (full + 1) * m];
    for j in 0..m {
        cost[(1 << j) * m + j] = d[j + 1];
    }
    // Masks in increasing order: every subset of `mask` without `j` comes earlier.
    for mask in 1..=full {
        if mask.count_ones() < 2 {
            continue;
        }
        for j in BitIter(mask) {
            let prev = mask ^ (1 << j);
            let row = &cost[prev * m..(prev + 1) * m];
            let (mut best, mut arg) = (f64::INFINITY, u8::MAX);
            // Ascending i with a strict comparison: the lowest index wins a tie.
            for i in BitIter(prev) {
                let c = row[i] + d[(i + 1) * n + j + 1];
                if c < best {
                    best = c;
                    arg = i as u8;
                }
            }
            cost[mask * m + j] = best;
            parent[mask * m + j] = arg;
        }
    }
    let (mut best, mut last) = (f64::INFINITY, 0);
    for j in 0..m {
        let c = cost[full * m + j] + d[(j + 1) * n];
        if c < best {
            best = c;
            last = j;
        }
    }
    // Walk the parents back from the last goal to the first.
    let mut order = Vec::with_capacity(n);
    let mut mask = full;
    let mut j = last;
    loop {
        order.push(j + 1);
        let p = parent[mask * m + j];
        mask ^= 1 << j;
        if p == u8::MAX {
            break;
        }
        j = p as usize;
    }
    order.push(0);
    order.reverse();
    order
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
            let tour = held_karp(&d, n, DEFAULT_EXACT_LIMIT).unwrap();
            assert_tour(&tour, n);
            let opt = crate::order::testing::brute_force(&d, n);
            let got = length(&tour, &d, n);
            assert!((got - opt).abs() < 1e-9, "trial {trial}, n = {n}: {got} vs {opt}");
        }
    }

    #[test]
    fn deterministic_on_ties() {
        // All distances equal: every tour is optimal, the answer must not change.
        let n = 8;
        let d: Vec<f64> = (0..n * n).map(|k| if k / n == k % n { 0.0 } else { 1.0 }).collect();
        let first = held_karp(&d, n, DEFAULT_EXACT_LIMIT).unwrap();
        assert_tour(&first, n);
        assert_eq!(first, held_karp(&d, n, DEFAULT_EXACT_LIMIT).unwrap());
    }

    #[test]
    fn too_many_goals_are_refused() {
        let n = 6;
        let d = vec![1.0; n * n];
        let err = held_karp(&d, n, 5).unwrap_err();
        match err {
            PlanError::InvalidParameter { name, message } => {
                assert_eq!(name, "exact_limit");
                assert!(message.contains("6 goals exceed the exact ordering limit of 5"), "{message}");
            }
            other => panic!("unexpected error {other:?}"),
        }
        let err = held_karp(&d, n, MAX_EXACT_LIMIT + 1).unwrap_err();
        assert!(matches!(err, PlanError::InvalidParameter { name: "exact_limit", .. }), "{err:?}");
        assert!(held_karp(&d, n, MAX_EXACT_LIMIT).is_ok());
    }

    #[test]
    fn bad_matrices_are_refused() {
        let n = 5;
        let mut d = vec![1.0; n * n];
        d[2 * n + 3] = f64::INFINITY;
        let err = held_karp(&d, n, DEFAULT_EXACT_LIMIT).unwrap_err();
        match err {
            PlanError::InvalidParameter { name, message } => {
                assert_eq!(name, "distances");
                assert!(message.contains("distance from goal 2 to goal 3 is not finite"), "{message}");
            }
            other => panic!("unexpected error {other:?}"),
        }
        d[2 * n + 3] = f64::NAN;
        assert!(held_karp(&d, n, DEFAULT_EXACT_LIMIT).is_err());
        d[2 * n + 3] = -1.0;
        assert!(held_karp(&d, n, DEFAULT_EXACT_LIMIT).is_err());
        assert!(held_karp(&d[..n * n - 1], n, DEFAULT_EXACT_LIMIT).is_err());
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
        let tour = held_karp(&d, n, DEFAULT_EXACT_LIMIT).unwrap();
        assert_tour(&tour, n);
        let circle = 2.0 * n as f64 * (std::f64::consts::PI / n as f64).sin();
        assert!((length(&tour, &d, n) - circle).abs() < 1e-9);
    }
}
