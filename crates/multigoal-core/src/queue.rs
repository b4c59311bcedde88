//! The priority-queue keys of the best-first searches: a float cost ordered for a min-heap
//! ([`MinCost`]), and the packed integer keys of the grid searches ([`GridQueue`]) over exact
//! octile lengths ([`Octile`]).

use std::cmp::Ordering;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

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

/// An octile length counted exactly: `straight + diagonal * sqrt 2`.
///
/// Two different counts never have the same real length (sqrt 2 is irrational), and the float
/// [`Octile::value`] is a function of the counts alone, so equal lengths reached along
/// different paths give bit-identical floats: ties between queue keys are exact, not the
/// accident of a summation order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Octile {
    /// Straight unit moves.
    pub straight: u32,
    /// Diagonal unit moves.
    pub diagonal: u32,
}

impl Octile {
    /// The octile distance between cells `dx` columns and `dy` rows apart, as counts.
    pub fn between(dx: u32, dy: u32) -> Self {
        let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
        Self { straight: hi - lo, diagonal: lo }
    }

    /// The length in cells.
    pub fn value(self) -> f64 {
        f64::from(self.straight) + f64::from(self.diagonal) * std::f64::consts::SQRT_2
    }

    /// The sum of two lengths.
    #[must_use]
    pub fn plus(self, other: Self) -> Self {
        Self { straight: self.straight + other.straight, diagonal: self.diagonal + other.diagonal }
    }
}

/// The open list of the grid searches (A*, jump point search): a min-heap of one packed
/// integer per entry. The key orders by `f` (smaller first), then by `g` (larger first: the
/// deeper node, nearer the goal), then by the cell index (smaller first), so that one integer
/// comparison does what [`MinCost`]'s three float comparisons do.
#[derive(Debug, Clone, Default)]
pub struct GridQueue {
    heap: BinaryHeap<Reverse<u128>>,
}

impl GridQueue {
    /// Empties the queue, keeping its allocation.
    pub fn clear(&mut self) {
        self.heap.clear();
    }

    /// Queues cell `item` with priority `f` (finite, non-negative) and cost so far `g`.
    pub fn push(&mut self, f: f64, g: f64, item: u32) {
        debug_assert!(f >= 0.0 && g >= 0.0 && f.is_finite() && g.is_finite());
        // Non-negative floats order as their bit patterns; the upper half of g's bits keeps 20
        // bits of its mantissa, ample for a tie-break.
        let tie = u32::MAX - (g.to_bits() >> 32) as u32;
        let key = (u128::from(f.to_bits()) << 64) | (u128::from(tie) << 32) | u128::from(item);
        self.heap.push(Reverse(key));
    }

    /// The cell with the smallest key, removed from the queue.
    pub fn pop(&mut self) -> Option<u32> {
        self.heap.pop().map(|Reverse(key)| key as u32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_queue_pops_the_cheapest_then_the_deepest_then_the_first() {
        let mut queue = GridQueue::default();
        queue.push(2.0, 0.0, 0);
        queue.push(1.0, 0.0, 1);
        queue.push(1.0, 5.0, 3);
        queue.push(1.0, 5.0, 2);
        queue.push(1e300, 0.0, 4);
        let order: Vec<u32> = std::iter::from_fn(|| queue.pop()).collect();
        assert_eq!(order, vec![2, 3, 1, 0, 4]);
    }

    #[test]
    fn octile_counts_are_exact() {
        let a = Octile::between(3, 5).plus(Octile { straight: 1, diagonal: 0 });
        assert_eq!(a, Octile { straight: 3, diagonal: 3 });
        assert_eq!(a.value(), 3.0 + 3.0 * std::f64::consts::SQRT_2);
        assert_eq!(Octile::between(0, 0).value(), 0.0);
    }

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
