//! The array tour: the goals in order with the position of every goal. Neighbours and order
//! queries are O(1), a reversal costs the shorter of its two sides, which is cheap on the
//! tours of a few thousand goals and their local moves.

use super::cyclic::CyclicTour;

/// An array tour with the position of every goal.
#[derive(Debug, Clone)]
pub(super) struct ArrayTour {
    order: Vec<usize>,
    pos: Vec<usize>,
}

impl CyclicTour for ArrayTour {
    fn from_order(order: &[usize]) -> Self {
        let mut pos = vec![0; order.len()];
        for (i, &g) in order.iter().enumerate() {
            pos[g] = i;
        }
        Self { order: order.to_vec(), pos }
    }

    fn len(&self) -> usize {
        self.order.len()
    }

    #[inline]
    fn succ(&self, g: usize) -> usize {
        let i = self.pos[g] + 1;
        self.order[if i == self.order.len() { 0 } else { i }]
    }

    #[inline]
    fn pred(&self, g: usize) -> usize {
        let i = self.pos[g];
        self.order[if i == 0 { self.order.len() - 1 } else { i - 1 }]
    }

    #[inline]
    fn between(&self, a: usize, b: usize, c: usize) -> bool {
        let (a, b, c) = (self.pos[a], self.pos[b], self.pos[c]);
        if a <= c {
            a <= b && b <= c
        } else {
            b >= a || b <= c
        }
    }

    fn reverse_path(&mut self, from: usize, to: usize) {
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

    fn write_order(&self, start: usize, out: &mut [usize]) {
        let s = self.pos[start];
        let n = self.order.len();
        out[..n - s].copy_from_slice(&self.order[s..]);
        out[n - s..].copy_from_slice(&self.order[..s]);
    }
}
