//! The Or-opt move: a segment of 1 to [`MAX_OR_SEGMENT`] goals taken out and put between two
//! adjacent goals elsewhere, in either orientation. Lin-Kernighan's reversals reach a moved
//! segment only reversed; this move also keeps its orientation.

use super::cyclic::CyclicTour;
use super::search::Search;
use super::sparse::Metric;
use crate::order::moves::MAX_OR_SEGMENT;

/// An improving Or-opt move: the segment from `s1` to `s2` (walking `forward`) goes between
/// the adjacent goals `c` and `y`, with its end `e` next to `c`.
#[derive(Debug, Clone, Copy)]
pub(super) struct OrMove {
    s1: usize,
    s2: usize,
    forward: bool,
    c: usize,
    y: usize,
    e: usize,
}

impl<M: Metric, T: CyclicTour> Search<M, T> {
    /// The best improving Or-opt move of a segment that starts at `a`, with its gain.
    pub(super) fn best_or_move(&self, a: usize) -> Option<(OrMove, f64)> {
        let mut best: Option<(OrMove, f64)> = None;
        let mut best_gain = self.eps;
        let t = &self.tour;
        for len in 1..=MAX_OR_SEGMENT.min(self.n - 3) {
            for forward in [true, false] {
                if len == 1 && !forward {
                    continue;
                }
                let s1 = a;
                let mut s2 = a;
                for _ in 1..len {
                    s2 = t.step(s2, forward);
                }
                let (p, nx) = (t.step(s1, !forward), t.step(s2, forward));
                let removed = self.dist(p, s1) + self.dist(s2, nx) - self.dist(p, nx);
                if removed <= best_gain {
                    continue;
                }
                let inside = |g: usize| if forward { t.between(s1, g, s2) } else { t.between(s2, g, s1) };
                let ends: &[(usize, usize)] = if len == 1 { &[(s1, s1)] } else { &[(s1, s2), (s2, s1)] };
                for &(e, o) in ends {
                    for (c, d_ce) in self.candidates(e) {
                        if d_ce >= removed {
                            break;
                        }
                        if inside(c) {
                            continue;
                        }
                        for y in [t.succ(c), t.pred(c)] {
                            if inside(y) {
                                continue;
                            }
                            let gain = removed - d_ce - self.dist(o, y) + self.dist(c, y);
                            if gain > best_gain {
                                best_gain = gain;
                                best = Some((OrMove { s1, s2, forward, c, y, e }, gain));
                            }
                        }
                    }
                }
            }
        }
        best
    }

    /// Carries out an Or-opt move as two or three journaled reversals and queues the goals
    /// whose edges changed.
    pub(super) fn apply_or_move(&mut self, mv: OrMove) {
        let OrMove { s1, s2, forward, c, y, e } = mv;
        let t = &self.tour;
        let (p, nx) = (t.step(s1, !forward), t.step(s2, forward));
        // Name the target edge (u, v) in the order met walking on from nx, so that the tour
        // reads p, s1..s2, nx, .., u, v, .. and back to p.
        let (u, v) = if t.step(c, forward) == y { (c, y) } else { (y, c) };
        // If v is p, read the tour the other way round: then u is nx.
        let (p, s1, s2, nx, u, v) = if v == p { (nx, s2, s1, p, v, u) } else { (p, s1, s2, nx, u, v) };
        let at_u = if u == c {
            e
        } else if e == s1 {
            s2
        } else {
            s1
        };
        // p s1..s2 nx A u v  ->  p u A' nx s2..s1 v  ->  p nx A u s2..s1 v.
        self.flip(p, s1, u, v);
        if u != nx {
            self.flip(p, u, nx, s2);
        }
        if at_u == s1 && s1 != s2 {
            // -> p nx A u s1..s2 v.
            self.flip(u, s2, s1, v);
        }
        for g in [p, nx, s1, s2, u, v] {
            self.push(g);
        }
    }
}
