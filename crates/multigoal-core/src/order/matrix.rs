//! The distance matrix every ordering algorithm reads: row-major, square, and (when built by
//! [`DistanceMatrix::new`] or [`DistanceMatrix::with_starts`]) checked to hold finite,
//! non-negative distances, so that each algorithm refuses the same inputs with the same message.
//!
//! Also the candidate lists of the local searches: the `k` nearest nodes of a node.

use crate::error::{PlanError, Result};

/// Relative tolerance of the symmetry check of [`DistanceMatrix::with_starts`]: distances read
/// back from a shortest-path search or a float computation may differ in the last bits.
const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// A square row-major matrix of distances between `n` nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceMatrix {
    d: Vec<f64>,
    n: usize,
    /// Known to be exactly symmetric (checked by [`DistanceMatrix::with_starts`]); `false`
    /// says nothing.
    symmetric: bool,
}

impl DistanceMatrix {
    /// The `n` x `n` matrix of goals held row-major in `d` (`d[i * n + j]`).
    ///
    /// ```
    /// use multigoal_core::order::matrix::DistanceMatrix;
    /// let d = DistanceMatrix::new(vec![0.0, 2.0, 2.0, 0.0], 2).unwrap();
    /// assert_eq!(d.get(0, 1), 2.0);
    /// assert!(DistanceMatrix::new(vec![0.0, -1.0, 1.0, 0.0], 2).is_err());
    /// ```
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] (`distances`) when `d` does not have `n * n` entries or
    /// one of them is not finite or negative.
    pub fn new(d: Vec<f64>, n: usize) -> Result<Self> {
        check(&d, 0, n)?;
        Ok(Self { d, n, symmetric: false })
    }

    /// The matrix over `m` robot starts (nodes `0..m`) and `n` goals (nodes `m..m + n`), which
    /// must also be symmetric (up to a relative 1e-9); messages name starts and goals apart.
    ///
    /// # Errors
    /// As [`DistanceMatrix::new`], and when the matrix is not symmetric.
    pub fn with_starts(d: Vec<f64>, m: usize, n: usize) -> Result<Self> {
        let symmetric = check_symmetric(&d, m, n)?;
        Ok(Self { d, n: m + n, symmetric })
    }

    /// The `n` x `n` matrix held row-major in `d`, only checked to be square: entries may be
    /// infinite (unreachable goals) for the heuristics that cope with them (the GA).
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] (`distances`) when `d` does not have `n * n` entries.
    pub fn square(d: Vec<f64>, n: usize) -> Result<Self> {
        if n.checked_mul(n) != Some(d.len()) {
            return bad(format!("matrix has {} entries, expected {n} x {n}", d.len()));
        }
        Ok(Self { d, n, symmetric: false })
    }

    /// A matrix derived from a checked one (a sub-matrix, a symmetrised copy), not checked
    /// again: `d` must have `n * n` entries.
    pub(crate) fn derived(d: Vec<f64>, n: usize) -> Self {
        debug_assert_eq!(d.len(), n * n);
        Self { d, n, symmetric: false }
    }

    /// Whether the matrix is known to be exactly symmetric (`false`: unknown).
    pub(crate) fn known_symmetric(&self) -> bool {
        self.symmetric
    }

    /// The distance from node `a` to node `b`.
    #[inline]
    pub fn get(&self, a: usize, b: usize) -> f64 {
        self.d[a * self.n + b]
    }

    /// The number of nodes.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether there are no nodes.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The distances from node `a` to every node.
    pub fn row(&self, a: usize) -> &[f64] {
        &self.d[a * self.n..(a + 1) * self.n]
    }

    /// The entries, row-major.
    pub fn as_slice(&self) -> &[f64] {
        &self.d
    }

    /// The largest entry (0 for an empty matrix).
    pub fn max(&self) -> f64 {
        self.d.iter().copied().fold(0.0f64, f64::max)
    }

    /// The `k` nearest other nodes of every node, nearest first (ties to the lower index),
    /// flat: the list of node `i` is `[i * k..(i + 1) * k]`. `k` must be below `n`.
    pub fn neighbour_lists(&self, k: usize) -> Vec<usize> {
        let mut lists = Vec::with_capacity(self.n * k);
        let mut scratch = Vec::with_capacity(self.n);
        for i in 0..self.n {
            lists.extend_from_slice(nearest(self.row(i), (0..self.n).filter(|&j| j != i), k, &mut scratch));
        }
        lists
    }
}

/// The `k` entries of `candidates` nearest under `row` (all of them if fewer), nearest first,
/// ties to the lower index; `scratch` holds the answer.
pub(crate) fn nearest<'s>(
    row: &[f64],
    candidates: impl Iterator<Item = usize>,
    k: usize,
    scratch: &'s mut Vec<usize>,
) -> &'s [usize] {
    let by_distance = |a: &usize, b: &usize| row[*a].total_cmp(&row[*b]).then(a.cmp(b));
    scratch.clear();
    scratch.extend(candidates);
    if k < scratch.len() {
        scratch.select_nth_unstable_by(k, by_distance);
        scratch.truncate(k);
    }
    scratch.sort_unstable_by(by_distance);
    scratch
}

fn bad<T>(message: String) -> Result<T> {
    Err(PlanError::InvalidParameter { name: "distances", message })
}

/// Node `i` of a matrix whose first `m` nodes are starts, as messages name it.
fn node_name(m: usize, i: usize) -> String {
    if i < m {
        format!("start {i}")
    } else {
        format!("goal {}", i - m)
    }
}

/// Checks what [`DistanceMatrix::with_starts`] checks, without taking the matrix: square over
/// `m` starts and `n` goals, finite, non-negative and symmetric up to a relative 1e-9. Returns
/// whether it is exactly symmetric. One pass over the entries (0.1 s at 5000 nodes) unless one
/// is refused: a second pass then finds the first offending entry for the message.
///
/// # Errors
/// [`PlanError::InvalidParameter`] (`distances`) naming the first offending entry.
fn check_symmetric(d: &[f64], m: usize, n: usize) -> Result<bool> {
    let size = check_size(d, m, n)?;
    let scan = scan_pairs(d, size);
    if !scan.valid {
        check(d, m, n)?;
    }
    let tolerance = SYMMETRY_TOLERANCE * scan.largest;
    if scan.asymmetry <= tolerance {
        return Ok(scan.asymmetry == 0.0);
    }
    match first_asymmetry(d, size, tolerance) {
        Some((i, j)) => bad(format!(
            "matrix is not symmetric: distance from {} to {} is {}, back {}",
            node_name(m, i),
            node_name(m, j),
            d[i * size + j],
            d[j * size + i]
        )),
        None => Ok(false),
    }
}

/// Side of the square tiles the symmetry checks compare: a tile and its mirror image both stay
/// in cache, where reading a column of a 5000 x 5000 matrix misses it on every entry.
const TILE: usize = 64;

/// What one pass over a square matrix finds: whether every entry is finite and non-negative,
/// the largest entry and the largest difference between the two distances of a pair.
struct PairScan {
    valid: bool,
    largest: f64,
    asymmetry: f64,
}

/// Every entry of the `size` x `size` row-major `d` read once, tile by tile with its mirror.
fn scan_pairs(d: &[f64], size: usize) -> PairScan {
    let ok = |v: f64| v.is_finite() && v >= 0.0;
    let mut scan = PairScan { valid: true, largest: 0.0, asymmetry: 0.0 };
    for i in 0..size {
        let v = d[i * size + i];
        scan.valid &= ok(v);
        scan.largest = scan.largest.max(v);
    }
    for (i, j) in tiled_pairs(size) {
        let (a, b) = (d[i * size + j], d[j * size + i]);
        scan.valid &= ok(a) & ok(b);
        scan.largest = scan.largest.max(a.max(b));
        scan.asymmetry = scan.asymmetry.max((a - b).abs());
    }
    scan
}

/// Every pair `(i, j)`, `i < j`, of a `size` x `size` matrix, tile by tile (see [`TILE`]).
fn tiled_pairs(size: usize) -> impl Iterator<Item = (usize, usize)> {
    let tiles = (0..size).step_by(TILE).flat_map(move |bi| (bi..size).step_by(TILE).map(move |bj| (bi, bj)));
    tiles.flat_map(move |(bi, bj)| {
        (bi..(bi + TILE).min(size)).flat_map(move |i| ((bj.max(i + 1))..(bj + TILE).min(size)).map(move |j| (i, j)))
    })
}

/// A pair `(i, j)`, `i < j`, whose two distances in the `size` x `size` row-major `d` differ by
/// more than `tolerance` (0.0: any difference), if there is one.
pub(crate) fn first_asymmetry(d: &[f64], size: usize, tolerance: f64) -> Option<(usize, usize)> {
    tiled_pairs(size).find(|&(i, j)| (d[i * size + j] - d[j * size + i]).abs() > tolerance)
}

/// The side `m + n` of a matrix over `m` starts and `n` goals, if `d` has its square entries.
fn check_size(d: &[f64], m: usize, n: usize) -> Result<usize> {
    let size = m + n;
    if size.checked_mul(size) != Some(d.len()) {
        let parts = if m > 0 { format!(" ({m} starts + {n} goals)") } else { String::new() };
        return bad(format!("matrix has {} entries, expected {size} x {size}{parts}", d.len()));
    }
    Ok(size)
}

/// Checks that `d` is square over `m` starts and `n` goals, finite and non-negative, naming the
/// first offending entry in row-major order.
fn check(d: &[f64], m: usize, n: usize) -> Result<()> {
    let size = check_size(d, m, n)?;
    for (k, &v) in d.iter().enumerate() {
        if !v.is_finite() {
            return bad(format!(
                "distance from {} to {} is not finite ({v})",
                node_name(m, k / size),
                node_name(m, k % size)
            ));
        }
        if v < 0.0 {
            return bad(format!(
                "distance from {} to {} is negative ({v})",
                node_name(m, k / size),
                node_name(m, k % size)
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_goals_and_starts() {
        let message = |r: Result<DistanceMatrix>| match r {
            Err(PlanError::InvalidParameter { name: "distances", message }) => message,
            other => panic!("{other:?}"),
        };
        let mut d = vec![1.0; 9];
        d[5] = f64::NAN;
        assert!(message(DistanceMatrix::new(d.clone(), 3)).contains("from goal 1 to goal 2 is not finite"));
        assert!(message(DistanceMatrix::with_starts(d, 1, 2)).contains("from goal 0 to goal 1 is not finite"));
        assert!(message(DistanceMatrix::with_starts(vec![0.0; 8], 1, 2)).contains("(1 starts + 2 goals)"));
        let mut d = vec![1.0; 9];
        d[1] = 2.0;
        assert!(DistanceMatrix::new(d.clone(), 3).is_ok());
        assert!(message(DistanceMatrix::with_starts(d, 1, 2)).contains("from start 0 to goal 0"));
    }

    #[test]
    fn asymmetries_are_found_in_every_tile() {
        // The comparison runs tile by tile: each pair of every tile, the diagonal tiles and the
        // ragged last ones included, is compared once with its mirror.
        let n = 2 * TILE + 7;
        let symmetric: Vec<f64> = (0..n * n).map(|k| ((k / n) as f64 - (k % n) as f64).abs()).collect();
        assert_eq!(first_asymmetry(&symmetric, n, 0.0), None);
        for (i, j) in [(0, 1), (3, TILE + 2), (TILE, TILE + 1), (5, n - 1), (n - 2, n - 1), (TILE + 9, 2 * TILE + 3)] {
            let mut d = symmetric.clone();
            d[j * n + i] += 0.5;
            assert_eq!(first_asymmetry(&d, n, 0.0), Some((i, j)));
            assert_eq!(first_asymmetry(&d, n, 0.5), None, "within the tolerance");
            assert!(check_symmetric(&d, 0, n).is_err());
            d[j * n + i] -= 0.5 - 1e-12;
            assert_eq!(check_symmetric(&d, 0, n).ok(), Some(false), "within the relative tolerance");
        }
        assert_eq!(check_symmetric(&symmetric, 0, n).ok(), Some(true));
        assert!(DistanceMatrix::with_starts(symmetric.clone(), 0, n).unwrap().known_symmetric());
        assert!(!DistanceMatrix::new(symmetric, n).unwrap().known_symmetric());
    }

    #[test]
    fn the_first_bad_entry_in_row_major_order_is_named() {
        // the one pass reads tile by tile; the message still names the entry a reader finds first
        let n = 2 * TILE + 7;
        let mut d: Vec<f64> = (0..n * n).map(|k| ((k / n) as f64 - (k % n) as f64).abs()).collect();
        d[(TILE + 3) * n + 2] = -1.0;
        d[5 * n + TILE + 1] = f64::NAN;
        d[(n - 1) * n + n - 1] = f64::INFINITY;
        let message = |r: Result<DistanceMatrix>| match r {
            Err(PlanError::InvalidParameter { name: "distances", message }) => message,
            other => panic!("{other:?}"),
        };
        let m = message(DistanceMatrix::with_starts(d.clone(), 0, n));
        assert!(m.contains(&format!("from goal 5 to goal {} is not finite", TILE + 1)), "{m}");
        d[5 * n + TILE + 1] = 0.0;
        let m = message(DistanceMatrix::with_starts(d.clone(), 0, n));
        assert!(m.contains(&format!("from goal {} to goal 2 is negative", TILE + 3)), "{m}");
        d[(TILE + 3) * n + 2] = 0.0;
        let m = message(DistanceMatrix::with_starts(d, 0, n));
        assert!(m.contains(&format!("from goal {0} to goal {0} is not finite", n - 1)), "{m}");
    }

    #[test]
    fn neighbour_lists_are_nearest_first() {
        let xs = [0.0, 5.0, 1.0, 3.0];
        let d = DistanceMatrix::new((0..16).map(|k| f64::abs(xs[k / 4] - xs[k % 4])).collect(), 4).unwrap();
        assert_eq!(d.neighbour_lists(2), vec![2, 3, 3, 2, 0, 3, 1, 2]);
    }
}
