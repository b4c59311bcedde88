//! The tour of the local search: an array with the position of every goal, so that successor,
//! predecessor and a 2-opt reversal of the shorter side are cheap.

/// An array tour with the position of every goal.
pub(super) struct Tour {
    pub(super) order: Vec<usize>,
    pub(super) pos: Vec<usize>,
}

impl Tour {
    pub(super) fn new(order: Vec<usize>) -> Self {
        let mut pos = vec![0; order.len()];
        for (i, &g) in order.iter().enumerate() {
            pos[g] = i;
        }
        Self { order, pos }
    }

    pub(super) fn succ(&self, g: usize) -> usize {
        let i = self.pos[g] + 1;
        self.order[if i == self.order.len() { 0 } else { i }]
    }

    pub(super) fn pred(&self, g: usize) -> usize {
        let i = self.pos[g];
        self.order[if i == 0 { self.order.len() - 1 } else { i - 1 }]
    }

    /// The next goal after `g` going forwards or backwards.
    pub(super) fn step(&self, g: usize, forward: bool) -> usize {
        if forward {
            self.succ(g)
        } else {
            self.pred(g)
        }
    }

    /// How many steps from `from` to `to` in the given direction.
    pub(super) fn offset(&self, from: usize, to: usize, forward: bool) -> usize {
        let n = self.order.len();
        let (a, b) = (self.pos[from], self.pos[to]);
        if forward {
            (b + n - a) % n
        } else {
            (a + n - b) % n
        }
    }

    /// Reverses the forward path from goal `from` to goal `to`, or, when that is the longer
    /// part, the rest of the tour: the same cycle, walked the other way.
    pub(super) fn reverse_path(&mut self, from: usize, to: usize) {
        let n = self.order.len();
        let (mut i, mut j) = (self.pos[from], self.pos[to]);
        let mut len = (j + n - i) % n + 1;
        if 2 * len > n {
            (i, j) = ((j + 1) % n, (i + n - 1) % n);
            len = n - len;
        }
        for _ in 0..len / 2 {
            let (a, b) = (self.order[i], self.order[j]);
            self.order[i] = b;
            self.pos[b] = i;
            self.order[j] = a;
            self.pos[a] = j;
            i = if i + 1 == n { 0 } else { i + 1 };
            j = if j == 0 { n - 1 } else { j - 1 };
        }
    }

    /// Replaces the edges (a, b) and (c, d) by (a, c) and (b, d), where b follows a and d
    /// follows c in the same direction.
    pub(super) fn two_opt_move(&mut self, a: usize, b: usize, c: usize, d: usize) {
        if self.succ(a) == b {
            debug_assert_eq!(self.succ(c), d);
            self.reverse_path(b, c);
        } else {
            debug_assert!(self.pred(a) == b && self.pred(c) == d);
            self.reverse_path(a, d);
        }
    }
}
