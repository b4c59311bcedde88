//! What the local search needs of a tour: neighbours, order queries and path reversals, so
//! that the representation can follow the size of the instance.

/// A cyclic tour over the goals `0..len()`. Its direction is the representation's own: a
/// reversal may turn the whole cycle round (see [`CyclicTour::reverse_path`]), so callers read
/// directions afresh after every change.
pub(super) trait CyclicTour {
    /// The tour that visits `order` in turn.
    fn from_order(order: &[usize]) -> Self;

    /// The number of goals.
    fn len(&self) -> usize;

    /// The goal after `g`.
    fn succ(&self, g: usize) -> usize;

    /// The goal before `g`.
    fn pred(&self, g: usize) -> usize;

    /// The next goal after `g` going forwards or backwards.
    fn step(&self, g: usize, forward: bool) -> usize {
        if forward {
            self.succ(g)
        } else {
            self.pred(g)
        }
    }

    /// Whether `b` lies on the forward path from `a` to `c`, both ends included.
    fn between(&self, a: usize, b: usize, c: usize) -> bool;

    /// Reverses the forward path from goal `from` to goal `to`, or else the rest of the tour
    /// (the same cycle walked the other way, so that the cheaper side can be turned).
    fn reverse_path(&mut self, from: usize, to: usize);

    /// The goals in tour order from `start`, into `out` (of length [`CyclicTour::len`]).
    fn write_order(&self, start: usize, out: &mut [usize]);

    /// Replaces the edges (a, b) and (c, d) by (a, c) and (b, d), where b follows a and d
    /// follows c in the same direction. `two_opt_move(a, c, b, d)` undoes it.
    fn two_opt_move(&mut self, a: usize, b: usize, c: usize, d: usize) {
        if self.succ(a) == b {
            debug_assert_eq!(self.succ(c), d);
            self.reverse_path(b, c);
        } else {
            debug_assert!(self.pred(a) == b && self.pred(c) == d);
            self.reverse_path(a, d);
        }
    }
}
