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
        Ok(Self { d, n })
    }

    /// The matrix over `m` robot starts (nodes `0..m`) and `n` goals (nodes `m..m + n`), which
    /// must also be symmetric (up to a relative 1e-9); messages name starts and goals apart.
    ///
    /// # Errors
    /// As [`DistanceMatrix::new`], and when the matrix is not symmetric.
    pub fn with_starts(d: Vec<f64>, m: usize, n: usize) -> Result<Self> {
        check(&d, m, n)?;
        let size = m + n;
        let max_d = d.iter().copied().fold(0.0f64, f64::max);
        for i in 0..size {
            for j in i + 1..size {
                let (a, b) = (d[i * size + j], d[j * size + i]);
                if (a - b).abs() > SYMMETRY_TOLERANCE * max_d {
                    return bad(format!(
                        "matrix is not symmetric: distance from {} to {} is {a}, back {b}",
                        node_name(m, i),
                        node_name(m, j)
                    ));
                }
            }
        }
        Ok(Self { d, n: size })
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
        Ok(Self { d, n })
    }

    /// A matrix derived from a checked one (a sub-matrix, a symmetrised copy), not checked
    /// again: `d` must have `n * n` entries.
    pub(crate) fn derived(d: Vec<f64>, n: usize) -> Self {
        debug_assert_eq!(d.len(), n * n);
        Self { d, n }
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

/// Checks that `d` is square over `m` starts and `n` goals, finite and non-negative.
fn check(d: &[f64], m: usize, n: usize) -> Result<()> {
    let size = m + n;
    if size.checked_mul(size) != Some(d.len()) {
        let parts = if m > 0 { format!(" ({m} starts + {n} goals)") } else { String::new() };
        return bad(format!("matrix has {} entries, expected {size} x {size}{parts}", d.len()));
    }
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
    fn neighbour_lists_are_nearest_first() {
        let xs = [0.0, 5.0, 1.0, 3.0];
        let d = DistanceMatrix::new((0..16).map(|k| f64::abs(xs[k / 4] - xs[k % 4])).collect(), 4).unwrap();
        assert_eq!(d.neighbour_lists(2), vec![2, 3, 3, 2, 0, 3, 1, 2]);
    }
}
