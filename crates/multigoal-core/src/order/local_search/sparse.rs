//! Distances of large goal sets: exact between every goal and its nearest goals, estimated
//! between the others (see [`SparseDistances`]).

use std::collections::HashMap;

use crate::cell::{octile, Cell};

/// How much more than its lower bound a pair of unknown distance counts. Not a bound of any
/// kind, on purpose: around walls (a maze) the true distance is often several times the
/// octile one, and an edge that looks as cheap as its lower bound lures every move and kick
/// into it. Weighted, the search keeps to the exact candidate edges, which hold the edges of
/// good tours, and only takes another edge where it saves much (it is then made exact).
pub const UNKNOWN_WEIGHT: f64 = 2.0;

/// What the local search reads: a symmetric distance between the goals `0..size()`.
pub(crate) trait Metric {
    /// The number of goals.
    fn size(&self) -> usize;
    /// The distance between goals `a` and `b`.
    fn dist(&self, a: usize, b: usize) -> f64;
}

impl<M: Metric> Metric for &M {
    fn size(&self) -> usize {
        (**self).size()
    }

    #[inline]
    fn dist(&self, a: usize, b: usize) -> f64 {
        (**self).dist(a, b)
    }
}

impl Metric for crate::order::matrix::DistanceMatrix {
    fn size(&self) -> usize {
        self.len()
    }

    #[inline]
    fn dist(&self, a: usize, b: usize) -> f64 {
        self.get(a, b)
    }
}

/// Shortest 8-connected path lengths from every goal to its nearest goals, with a lower bound
/// for every other pair: no n x n matrix, so memory grows with n, not n^2.
///
/// The distance of two goals is exact when one lists the other (or when it was learnt with
/// [`SparseDistances::learn`]); otherwise it is estimated from the largest of three lower
/// bounds ([`SparseDistances::lower_bound`]): the octile distance of their cells, and each
/// goal's *floor*, the distance below which its list holds every goal (see
/// [`UNKNOWN_WEIGHT`]). The local search on these distances only needs good estimates: the tour edges
/// it ends with are made exact before it stops (see
/// [`improve_tour_sparse`](super::improve_tour_sparse)), and the length a plan reports comes
/// from its planned segments, never from these numbers.
#[derive(Debug, Clone)]
pub struct SparseDistances {
    cells: Vec<Cell>,
    /// The list of goal i is `first[i]..first[i + 1]` in `goal` and `length`, nearest first.
    first: Vec<usize>,
    goal: Vec<u32>,
    length: Vec<f64>,
    floor: Vec<f64>,
    /// Distances from the landmarks, goal-major: `landmark[i * landmarks + l]`.
    landmark: Vec<f64>,
    landmarks: usize,
    learnt: HashMap<(u32, u32), f64>,
}

impl SparseDistances {
    /// The distances over the goals on `cells` from their lists: `lists[i]` holds goals
    /// (other than i) with their exact distances from goal i, nearest first, and every goal
    /// not in it is at least `floors[i]` away from goal i.
    ///
    /// # Panics
    /// When `lists` or `floors` do not have one entry per cell, or a list names a goal that
    /// does not exist.
    pub fn new(cells: Vec<Cell>, lists: &[Vec<(u32, f64)>], floors: Vec<f64>) -> Self {
        let n = cells.len();
        assert!(lists.len() == n && floors.len() == n, "one list and one floor per goal");
        let mut first = Vec::with_capacity(n + 1);
        let total = lists.iter().map(Vec::len).sum();
        let (mut goal, mut length) = (Vec::with_capacity(total), Vec::with_capacity(total));
        first.push(0);
        for list in lists {
            for &(g, d) in list {
                assert!((g as usize) < n, "goal {g} of a list does not exist");
                goal.push(g);
                length.push(d);
            }
            first.push(goal.len());
        }
        Self { cells, first, goal, length, floor: floors, landmark: vec![], landmarks: 0, learnt: HashMap::new() }
    }

    /// The same with landmark distances: `distances[l][i]` is the distance from landmark `l`
    /// to goal `i` (finite), and by the triangle inequality every pair is at least
    /// `|distances[l][a] - distances[l][b]|` apart.
    ///
    /// # Panics
    /// When a landmark does not have one distance per goal.
    #[must_use]
    pub fn with_landmarks(mut self, distances: &[Vec<f64>]) -> Self {
        let n = self.len();
        assert!(distances.iter().all(|d| d.len() == n), "one distance per goal and landmark");
        self.landmarks = distances.len();
        self.landmark = (0..n * self.landmarks).map(|k| distances[k % self.landmarks][k / self.landmarks]).collect();
        self
    }

    /// The number of goals.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Whether there are no goals.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// The goals listed by goal `i`, nearest first.
    pub fn listed(&self, i: usize) -> &[u32] {
        &self.goal[self.first[i]..self.first[i + 1]]
    }

    /// The exact distance of goals `a` and `b`, if it is known.
    pub fn known(&self, a: usize, b: usize) -> Option<f64> {
        if a == b {
            return Some(0.0);
        }
        let (a, b) = (a.min(b), a.max(b));
        let find = |i: usize, j: usize| {
            let range = self.first[i]..self.first[i + 1];
            self.goal[range.clone()].iter().position(|&g| g as usize == j).map(|k| self.length[range.start + k])
        };
        find(a, b).or_else(|| find(b, a)).or_else(|| self.learnt.get(&(a as u32, b as u32)).copied())
    }

    /// The lower bound used for a pair whose distance is not known.
    pub fn lower_bound(&self, a: usize, b: usize) -> f64 {
        let l = self.landmarks;
        let (la, lb) = (&self.landmark[a * l..(a + 1) * l], &self.landmark[b * l..(b + 1) * l]);
        let alt = la.iter().zip(lb).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        octile(self.cells[a], self.cells[b]).max(self.floor[a]).max(self.floor[b]).max(alt)
    }

    /// The distance used for a pair whose distance is not known: [`UNKNOWN_WEIGHT`] times its
    /// lower bound.
    pub fn estimate(&self, a: usize, b: usize) -> f64 {
        UNKNOWN_WEIGHT * self.lower_bound(a, b)
    }

    /// Records the exact distance of goals `a` and `b`.
    pub fn learn(&mut self, a: usize, b: usize, d: f64) {
        self.learnt.insert((a.min(b) as u32, a.max(b) as u32), d);
    }

    /// How many pairs were learnt.
    pub fn learnt(&self) -> usize {
        self.learnt.len()
    }
}

impl Metric for SparseDistances {
    fn size(&self) -> usize {
        self.len()
    }

    #[inline]
    fn dist(&self, a: usize, b: usize) -> f64 {
        self.known(a, b).unwrap_or_else(|| self.estimate(a, b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn listed_pairs_are_exact_and_the_others_bounded() {
        let cells = vec![Cell::new(0, 0), Cell::new(3, 0), Cell::new(0, 4)];
        let lists = vec![vec![(1, 5.0)], vec![(0, 5.0)], vec![]];
        let mut d = SparseDistances::new(cells, &lists, vec![5.0, 5.0, 7.5]);
        assert_eq!(d.dist(0, 1), 5.0);
        assert_eq!(d.dist(1, 0), 5.0);
        assert_eq!(d.dist(2, 2), 0.0);
        // octile (0,0)-(0,4) is 4, the floor of goal 2 is 7.5
        assert_eq!(d.known(0, 2), None);
        assert_eq!(d.lower_bound(0, 2), 7.5);
        assert_eq!(d.dist(0, 2), UNKNOWN_WEIGHT * 7.5);
        d.learn(2, 0, 9.0);
        assert_eq!(d.dist(0, 2), 9.0);
        assert_eq!(d.learnt(), 1);
    }
}
