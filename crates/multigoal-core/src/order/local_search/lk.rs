//! The Lin-Kernighan move: a variable-depth sequence of 2-opt reversals that all share the
//! goal `t1`, each chosen over the candidate lists by the gain it leaves open, kept up to the
//! prefix that shortens the tour most.
//!
//! With `t2` next to `t1`, a step removes the edge (t1, t2), joins `t2` to a candidate `t3`
//! and removes the edge from `t3` to its neighbour `t4` on the side of `t2`: reversing the
//! path from `t2` to `t4` closes the tour again with the edge (t4, t1), and `t4` is the next
//! step's `t2`. A step must keep the gain positive (the removed edges outweigh the added ones
//! before the closing edge), never removes an edge the move added, and the first levels try
//! several candidates (`Search::breadth`) with backtracking; one to three steps are the 2-opt and
//! the sequential 3-opt moves (a segment moved with reversal among them), deeper ones the
//! rest of the sequence. Where no reversal step leads anywhere, Lin-Kernighan's alternate
//! first step (`lk_alternate`) tries the sequential 3-opt move that moves a segment without
//! reversing it, of any length, and goes on from there.

use super::cyclic::CyclicTour;
use super::search::{Search, WIDE};
use super::sparse::Metric;

/// Steps of one move at most.
const MAX_DEPTH: usize = 10;

impl<M: Metric, T: CyclicTour> Search<M, T> {
    /// The best Lin-Kernighan move from goal `t1` (towards either of its neighbours), applied
    /// and journaled; the goals whose edges changed are queued. Returns the gain (0.0: the
    /// tour is unchanged).
    pub(super) fn lk_move(&mut self, t1: usize) -> f64 {
        for t2 in [self.tour.succ(t1), self.tour.pred(t1)] {
            let mark = self.journal.len();
            // the alternate step only where the reversal steps found nothing: tried first, it
            // gave longer tours in the same time (measured on random points)
            let found = self.lk_level(t1, t2, 0, 0.0, -self.eps, mark).or_else(|| self.lk_alternate(t1, t2, mark));
            if let Some(delta) = found {
                for k in mark..self.journal.len() {
                    for g in self.journal[k] {
                        self.push(g);
                    }
                }
                return -delta;
            }
        }
        0.0
    }

    /// One level: `delta` is how much longer the tour is than at the start of the move (which
    /// began at journal entry `mark`). Leaves the tour `Some(delta)` shorter than `target`
    /// (`delta < target`), or restores it and returns `None`.
    fn lk_level(&mut self, t1: usize, t2: usize, level: usize, delta: f64, target: f64, mark: usize) -> Option<f64> {
        let forward = self.tour.succ(t1) == t2;
        // Gain of the move so far before its closing edge (t2, t1).
        let open = self.dist(t1, t2) - delta;
        // candidates tried at this level; deeper than the breadth lists, the best one alone
        let breadth = self.breadth.get(level).copied().unwrap_or(1);
        let mut options = [(f64::NEG_INFINITY, 0, 0); WIDE[0]];
        let after_t2 = self.tour.step(t2, forward);
        for (t3, d23) in self.candidates(t2) {
            let g1 = open - d23;
            if g1 <= self.eps {
                break;
            }
            if t3 == t1 || t3 == after_t2 {
                continue;
            }
            let t4 = self.tour.step(t3, !forward);
            if self.added_since(mark, t3, t4) {
                continue;
            }
            let value = g1 + self.dist(t3, t4);
            if value > options[breadth - 1].0 {
                // Insertion into the few best so far, best first.
                let mut k = breadth - 1;
                while k > 0 && options[k - 1].0 < value {
                    options[k] = options[k - 1];
                    k -= 1;
                }
                options[k] = (value, t3, t4);
            }
        }
        let here = self.journal.len();
        for &(value, t3, t4) in &options[..breadth] {
            if value == f64::NEG_INFINITY {
                break;
            }
            let closed = delta + self.dist(t2, t3) + self.dist(t1, t4) - self.dist(t1, t2) - self.dist(t3, t4);
            if closed < target {
                self.flip(t1, t2, t4, t3);
                // Shorter: look for a longer prefix that is shorter still.
                return self.lk_deeper(t1, t4, level, closed, closed - self.eps, mark).or(Some(closed));
            }
            if !self.can_go_deeper(t1, t4, level, closed) {
                // the next level would find nothing: spare the reversal and its undoing
                continue;
            }
            self.flip(t1, t2, t4, t3);
            if let Some(found) = self.lk_deeper(t1, t4, level, closed, target, mark) {
                return Some(found);
            }
            self.undo_to(here);
        }
        None
    }

    /// Lin-Kernighan's alternate first step: (t3, t4) with t4 on the far side of t3, which
    /// alone would split the tour in two, mended by (t5, t6) inside the split-off cycle. The
    /// result is the segment swap t1 [t2..t5][t6..t3] t4 -> t1 [t6..t3][t2..t5] t4 (a pure
    /// sequential 3-opt move, no reversal), which the reversal steps cannot reach; the search
    /// goes on from (t1, t6) like after any step.
    pub(super) fn lk_alternate(&mut self, t1: usize, t2: usize, mark: usize) -> Option<f64> {
        let forward = self.tour.succ(t1) == t2;
        let d12 = self.dist(t1, t2);
        let mut best = (f64::NEG_INFINITY, 0, 0, 0, 0);
        let after_t2 = self.tour.step(t2, forward);
        for (t3, d23) in self.candidates(t2) {
            let g1 = d12 - d23;
            if g1 <= self.eps {
                break;
            }
            if t3 == t1 || t3 == after_t2 {
                continue;
            }
            let t4 = self.tour.step(t3, forward);
            if t4 == t1 {
                continue;
            }
            let g2 = g1 + self.dist(t3, t4);
            for (t5, d45) in self.candidates(t4) {
                let g3 = g2 - d45;
                if g3 <= self.eps {
                    break;
                }
                // t5 and t6 after it both in the cycle t2..t3
                let inside = if forward { self.tour.between(t2, t5, t3) } else { self.tour.between(t3, t5, t2) };
                if !inside || t5 == t3 {
                    continue;
                }
                let t6 = self.tour.step(t5, forward);
                let value = g3 + self.dist(t5, t6);
                if value > best.0 {
                    best = (value, t3, t4, t5, t6);
                }
            }
        }
        let (value, t3, t4, t5, t6) = best;
        if value == f64::NEG_INFINITY {
            return None;
        }
        let here = self.journal.len();
        let delta = self.dist(t2, t3) + self.dist(t4, t5) + self.dist(t6, t1)
            - self.dist(t1, t2)
            - self.dist(t3, t4)
            - self.dist(t5, t6);
        if delta >= -self.eps && !self.can_go_deeper(t1, t6, 0, delta) {
            return None;
        }
        if forward {
            self.segment_swap(t1, t5, t3);
        } else {
            self.segment_swap(t4, t6, t2);
        }
        if delta < -self.eps {
            return self.lk_deeper(t1, t6, 0, delta, delta - self.eps, mark).or(Some(delta));
        }
        if let Some(found) = self.lk_deeper(t1, t6, 0, delta, -self.eps, mark) {
            return Some(found);
        }
        self.undo_to(here);
        None
    }

    /// Whether the level after `level`, from `t1` and `t2` with the tour `delta` longer, has
    /// a candidate to try: the nearest candidate of `t2` leaves a positive gain (the lists are
    /// sorted, so no other would).
    fn can_go_deeper(&self, t1: usize, t2: usize, level: usize, delta: f64) -> bool {
        let open = self.dist(t1, t2) - delta;
        level + 1 < MAX_DEPTH && self.candidates(t2).next().is_some_and(|(_, d23)| open - d23 > self.eps)
    }

    fn lk_deeper(&mut self, t1: usize, t2: usize, level: usize, delta: f64, target: f64, mark: usize) -> Option<f64> {
        if level + 1 < MAX_DEPTH {
            self.lk_level(t1, t2, level + 1, delta, target, mark)
        } else {
            None
        }
    }

    /// Whether the edge (a, b) was added by the move that began at journal entry `mark`.
    fn added_since(&self, mark: usize, a: usize, b: usize) -> bool {
        self.journal[mark..].iter().any(|&[p, q, r, s]| {
            let e = (a.min(b), a.max(b));
            e == (p.min(r), p.max(r)) || e == (q.min(s), q.max(s))
        })
    }
}
