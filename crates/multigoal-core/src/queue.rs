//! The priority-queue key of every best-first search: a float cost ordered for a min-heap.

use std::cmp::Ordering;

/// A queue entry: `std::collections::BinaryHeap` pops the entry with the smallest `cost`; equal
/// costs pop the larger `tie` first (searches pass the cost so far, preferring deeper nodes),
/// then the smaller `item` (the order of insertion among equals, for determinism).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MinCost<T> {
    /// The priority (lower pops first). Costs are finite or infinite, never NaN.
    pub cost: f64,
    /// Tie-break among equal costs (higher pops first).
    pub tie: f64,
    /// What the entry stands for.
    pub item: T,
}

impl<T> MinCost<T> {
    /// An entry with no tie-break.
    pub fn new(cost: f64, item: T) -> Self {
        Self { cost, tie: 0.0, item }
    }
}

impl<T: PartialEq + Ord> Eq for MinCost<T> {}

impl<T: PartialEq + Ord> Ord for MinCost<T> {
    fn cmp(&self, other: &Self) -> Ordering {
        other.cost.total_cmp(&self.cost).then(self.tie.total_cmp(&other.tie)).then_with(|| other.item.cmp(&self.item))
    }
}

impl<T: PartialEq + Ord> PartialOrd for MinCost<T> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BinaryHeap;

    #[test]
    fn pops_the_cheapest_then_the_deepest_then_the_first() {
        let mut heap = BinaryHeap::new();
        heap.push(MinCost { cost: 2.0, tie: 0.0, item: 0 });
        heap.push(MinCost { cost: 1.0, tie: 0.0, item: 1 });
        heap.push(MinCost { cost: 1.0, tie: 5.0, item: 2 });
        heap.push(MinCost { cost: 1.0, tie: 5.0, item: 3 });
        heap.push(MinCost { cost: f64::INFINITY, tie: 0.0, item: 4 });
        let order: Vec<usize> = std::iter::from_fn(|| heap.pop().map(|e| e.item)).collect();
        assert_eq!(order, vec![2, 3, 1, 0, 4]);
    }
}
