//! A bucket grid of placed robot starts, so that "is this cell at least `2 r` from every start
//! placed so far" costs a few buckets instead of a pass over all starts (placing `m` starts on
//! a map of `n` cells is then O(n + m), not O(n m)).

use std::collections::HashMap;

use crate::cell::Cell;

/// Tolerance of the separation test, as in the planners.
const TOL: f64 = 1e-9;

/// Starts placed so far, bucketed in squares of side `2 r` (at least one cell).
#[derive(Debug)]
pub struct StartSpacing {
    min_distance: f64,
    side: i64,
    buckets: HashMap<(i64, i64), Vec<Cell>>,
}

impl StartSpacing {
    /// An empty index for robots of radius `radius` (starts at least `2 radius` apart).
    pub fn new(radius: f64) -> Self {
        let min_distance = 2.0 * radius;
        let side = (min_distance.ceil() as i64).max(1);
        Self { min_distance, side, buckets: HashMap::new() }
    }

    fn bucket(&self, c: Cell) -> (i64, i64) {
        (c.x.div_euclid(self.side), c.y.div_euclid(self.side))
    }

    /// The first placed start closer than `2 r` to `c`, if any.
    pub fn conflict(&self, c: Cell) -> Option<Cell> {
        let (bx, by) = self.bucket(c);
        // a start closer than 2 r <= side lies in the same or a neighbouring bucket
        for dy in -1..=1 {
            for dx in -1..=1 {
                if let Some(cells) = self.buckets.get(&(bx + dx, by + dy)) {
                    if let Some(&o) = cells.iter().find(|o| o.centre().distance(c.centre()) < self.min_distance - TOL) {
                        return Some(o);
                    }
                }
            }
        }
        None
    }

    /// Records a placed start.
    pub fn insert(&mut self, c: Cell) {
        let key = self.bucket(c);
        self.buckets.entry(key).or_default().push(c);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn conflicts_match_a_pass_over_all_starts(cells in proptest::collection::vec((0i64..30, 0i64..30), 1..60), r in 0.1f64..3.0) {
            let mut index = StartSpacing::new(r);
            let mut placed: Vec<Cell> = Vec::new();
            for (x, y) in cells {
                let c = Cell::new(x, y);
                let brute = placed.iter().any(|o| o.centre().distance(c.centre()) < 2.0 * r - TOL);
                prop_assert_eq!(index.conflict(c).is_some(), brute);
                if !brute {
                    index.insert(c);
                    placed.push(c);
                }
            }
        }
    }
}
