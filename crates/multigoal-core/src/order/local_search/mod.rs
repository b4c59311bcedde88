//! Goal ordering by iterated local search: the strongest heuristic of the crate, seeded and
//! deterministic.
//!
//! 1. Construction: the greedy-edge tour (shortest candidate edges first, fragments joined by
//!    nearest endpoint) or the nearest-neighbour tour, whichever is shorter.
//! 2. Local search to a local optimum of 2-opt and Or-opt (a segment of 1 to 3 goals moved
//!    elsewhere, in either orientation). Moves are only tried towards the `neighbours` nearest
//!    goals of a goal, and a queue of "dirty" goals (don't-look bits) keeps the work near the
//!    last change.
//! 3. Iterated local search: a random segment-swap kick (the double bridge, which no sequence
//!    of improving 2-opt moves undoes) on a short stretch of the tour, local search from the
//!    six goals it touched, and the result is kept when it is not longer. The run stops after
//!    `max_stall_kicks` kicks in a row without improvement, after `max_kicks` kicks, or when
//!    the [`Termination`] (with the time limit of the settings on top) says to stop.
//!
//! The tour is an array with a position index; a 2-opt move reverses the shorter of the two
//! paths, and an Or-opt move is done as two or three such reversals. Wall time is only read to
//! stop: with `max_kicks` set and a time limit that does not bind, the result depends on the
//! seed alone.

use std::collections::VecDeque;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::Result;
use crate::order::held_karp::held_karp;
use crate::order::matrix::DistanceMatrix;
use crate::order::moves::MAX_OR_SEGMENT;
use crate::order::nearest::nearest_neighbour;
use crate::order::tour_length;
use crate::settings::LocalSearchSettings;
use crate::termination::{Termination, POLL_EVERY};

mod array_tour;
mod construct;
mod sparse;

use array_tour::Tour;
use construct::greedy_edge;
use sparse::Metric;
pub use sparse::{SparseDistances, UNKNOWN_WEIGHT};

/// Kicks between two polls of the [`Termination`]: a kick and its repair take microseconds.
const KICKS_PER_POLL: usize = 16;

/// Relative size of the smallest gain that counts (per goal, of the initial tour length), and
/// of the tolerance of the acceptance: below it a change is rounding noise.
const RELATIVE_EPS: f64 = 1e-12;

/// Longest of the two segments a kick swaps: short kicks keep the perturbation local, so the
/// local search that follows only has a few goals to repair.
const MAX_KICK_SEGMENT: usize = 50;

/// A short closed tour over the goals of `d`, starting at goal 0; never longer than the
/// nearest-neighbour tour. `stop`, with `settings.time_limit_ms` on top, ends the kicks (and
/// the local search) early; the best tour found so far is returned.
///
/// The matrix should be symmetric; an asymmetric one is searched under the mean of both
/// directions and the tour is returned in its shorter direction.
///
/// ```
/// use multigoal_core::order::local_search::improve_tour;
/// use multigoal_core::order::matrix::DistanceMatrix;
/// use multigoal_core::settings::LocalSearchSettings;
/// use multigoal_core::termination::Termination;
/// // Eight goals on a line, listed out of order: the best tour sweeps out and back.
/// let xs: [f64; 8] = [0.0, 5.0, 2.0, 7.0, 1.0, 6.0, 3.0, 4.0];
/// let d = DistanceMatrix::new((0..64).map(|k| (xs[k / 8] - xs[k % 8]).abs()).collect(), 8).unwrap();
/// let s = LocalSearchSettings { max_kicks: Some(100), ..LocalSearchSettings::default() };
/// let tour = improve_tour(&d, &s, &Termination::never()).unwrap();
/// assert_eq!(multigoal_core::order::tour_length(&tour, |a, b| d.get(a, b)), 14.0);
/// ```
///
/// # Errors
/// [`PlanError::InvalidParameter`] for invalid settings.
///
/// [`PlanError::InvalidParameter`]: crate::error::PlanError::InvalidParameter
pub fn improve_tour(d: &DistanceMatrix, settings: &LocalSearchSettings, stop: &Termination) -> Result<Vec<usize>> {
    settings.validate()?;
    let n = d.len();
    if n <= 3 {
        return held_karp(d, 3, stop);
    }
    let stop = stop.at_most_ms(settings.time_limit_ms);
    let raw = d.as_slice();
    // A symmetric matrix is its own mean (0.5 * (a + a) == a exactly): no second n x n copy,
    // which at 5000 goals is 200 MB and a good part of a one-second budget.
    let symmetric = (0..n).all(|i| (i + 1..n).all(|j| raw[i * n + j] == raw[j * n + i]));
    let mean;
    let w: &DistanceMatrix = if symmetric {
        d
    } else {
        mean = DistanceMatrix::derived((0..n * n).map(|k| 0.5 * (raw[k] + raw[(k % n) * n + k / n])).collect(), n);
        &mean
    };
    let k = settings.neighbours.min(n - 1);
    let neigh = w.neighbour_lists(k);
    let first: Vec<usize> = (0..=n).map(|i| i * k).collect();
    let greedy = greedy_edge(w, &neigh, &first);
    let nearest = nearest_neighbour(n, |a, b| w.get(a, b));
    let initial = if tour_length(&greedy, |a, b| w.get(a, b)) <= tour_length(&nearest, |a, b| w.get(a, b)) {
        greedy
    } else {
        nearest
    };
    let mut search = Search::with_lists(w, neigh, first, initial);
    search.run(settings, &stop);
    Ok(orient(search.best, d))
}

/// Rounds of [`improve_tour_sparse`] that make the estimated edges of its tour exact.
const REPAIR_ROUNDS: usize = 3;

/// [`improve_tour`] for large goal sets, on [`SparseDistances`]: moves are tried towards the
/// `settings.neighbours` nearest goals of each list, the construction is the greedy-edge tour
/// alone (the nearest-neighbour tour costs n^2 distance reads), and the other pairs a move
/// reads are estimated ([`SparseDistances::estimate`]).
///
/// When the kicks are done, every edge of the best tour whose distance is only estimated is
/// computed by `exact` (in parallel), learnt, and the local search runs again from its ends;
/// this repeats until the tour holds only exact edges (or after a few rounds, or when `stop`
/// says to stop). An edge that turns out longer than estimated is one the search then tries
/// to replace.
///
/// # Errors
/// [`PlanError::InvalidParameter`] for invalid settings.
///
/// [`PlanError::InvalidParameter`]: crate::error::PlanError::InvalidParameter
pub fn improve_tour_sparse(
    mut d: SparseDistances,
    settings: &LocalSearchSettings,
    exact: &(dyn Fn(usize, usize) -> f64 + Sync),
    stop: &Termination,
) -> Result<Vec<usize>> {
    use rayon::prelude::*;

    settings.validate()?;
    let n = d.len();
    if n <= 3 {
        let small = (0..n * n).map(|k| d.known(k / n, k % n).unwrap_or_else(|| exact(k / n, k % n))).collect();
        return held_karp(&DistanceMatrix::derived(small, n), 3, stop);
    }
    let kicks = stop.at_most_ms(settings.time_limit_ms);
    let mut neigh = Vec::new();
    let mut first = Vec::with_capacity(n + 1);
    first.push(0);
    for i in 0..n {
        let listed = d.listed(i);
        neigh.extend(listed.iter().take(settings.neighbours).map(|&g| g as usize));
        first.push(neigh.len());
    }
    let initial = greedy_edge(&d, &neigh, &first);
    let mut search = Search::with_lists(d, neigh, first, initial);
    search.run(settings, &kicks);
    for _ in 0..REPAIR_ROUNDS {
        let best = &search.best;
        let unknown: Vec<(usize, usize)> =
            (0..n).map(|i| (best[i], best[(i + 1) % n])).filter(|&(a, b)| search.w.known(a, b).is_none()).collect();
        if unknown.is_empty() || stop.stopped() {
            break;
        }
        let lengths: Vec<f64> = unknown.par_iter().map(|&(a, b)| exact(a, b)).collect();
        for (&(a, b), &l) in unknown.iter().zip(&lengths) {
            search.w.learn(a, b, l);
        }
        search.repair(&unknown, stop);
    }
    d = search.w;
    Ok(orient(search.best, &d))
}

/// The tour rotated to start at goal 0, in its shorter direction under `d`; between two
/// directions of equal length (any symmetric matrix) the one whose second goal has the lower
/// index, so that the answer does not hang on rounding.
fn orient<M: Metric>(mut order: Vec<usize>, d: &M) -> Vec<usize> {
    let zero = order.iter().position(|&g| g == 0).unwrap_or(0);
    order.rotate_left(zero);
    let mut backward = order.clone();
    backward[1..].reverse();
    let (f, b) = (tour_length(&order, |a, b| d.dist(a, b)), tour_length(&backward, |a, b| d.dist(a, b)));
    let tol = RELATIVE_EPS * f.max(b);
    if b < f - tol || (b <= f + tol && backward[1] < order[1]) {
        backward
    } else {
        order
    }
}

/// An improving move found by [`Search::best_move`].
#[derive(Debug, Clone, Copy)]
enum Move {
    /// Edges (a, b), (c, d) become (a, c), (b, d).
    TwoOpt { a: usize, b: usize, c: usize, d: usize },
    /// The segment from `s1` to `s2` (walking `forward`) goes between the adjacent goals `c`
    /// and `y`, with its end `e` next to `c`.
    OrOpt { s1: usize, s2: usize, forward: bool, c: usize, y: usize, e: usize },
}

/// State of one run: distances, candidate lists, the current and the best tour.
struct Search<M: Metric> {
    w: M,
    n: usize,
    /// The candidates of goal g are `neigh[first[g]..first[g + 1]]`, nearest first.
    neigh: Vec<usize>,
    first: Vec<usize>,
    tour: Tour,
    queue: VecDeque<usize>,
    queued: Vec<bool>,
    /// Smallest gain that counts, so that rounding noise cannot make the search cycle.
    eps: f64,
    best: Vec<usize>,
    /// Scratch space of the kick.
    stretch: Vec<usize>,
    /// Pops of the queue since the start, to poll the [`Termination`] every [`POLL_EVERY`].
    pops: usize,
    /// The [`Termination`] said to stop: the local search left the queue.
    halted: bool,
}

impl<M: Metric> Search<M> {
    /// A search whose goals all have `k` candidates, listed in turn in `neigh`.
    #[cfg(test)]
    fn new(w: M, neigh: Vec<usize>, k: usize, initial: Vec<usize>) -> Self {
        let first = (0..=w.size()).map(|i| i * k).collect();
        Self::with_lists(w, neigh, first, initial)
    }

    fn with_lists(w: M, neigh: Vec<usize>, first: Vec<usize>, initial: Vec<usize>) -> Self {
        let n = w.size();
        let eps = (RELATIVE_EPS * tour_length(&initial, |a, b| w.dist(a, b)) / n as f64).max(f64::MIN_POSITIVE);
        let best = initial.clone();
        Self {
            w,
            n,
            neigh,
            first,
            tour: Tour::new(initial),
            queue: VecDeque::new(),
            queued: vec![false; n],
            eps,
            best,
            stretch: Vec::new(),
            pops: 0,
            halted: false,
        }
    }

    #[inline]
    fn dist(&self, a: usize, b: usize) -> f64 {
        self.w.dist(a, b)
    }

    fn candidates(&self, g: usize) -> &[usize] {
        &self.neigh[self.first[g]..self.first[g + 1]]
    }

    /// Local search from the best tour, starting at the ends of `edges` (whose distances
    /// changed); the result is the new best tour.
    fn repair(&mut self, edges: &[(usize, usize)], stop: &Termination) {
        self.tour = Tour::new(self.best.clone());
        for &(a, b) in edges {
            self.push(a);
            self.push(b);
        }
        self.local_search(stop);
        self.best.copy_from_slice(&self.tour.order);
    }

    fn push(&mut self, g: usize) {
        if !self.queued[g] {
            self.queued[g] = true;
            self.queue.push_back(g);
        }
    }

    /// Local search, kicks, acceptance; leaves the best tour found in `self.best`.
    fn run(&mut self, settings: &LocalSearchSettings, stop: &Termination) {
        let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
        for i in 0..self.n {
            self.push(self.tour.order[i]);
        }
        self.local_search(stop);
        let mut current = tour_length(&self.tour.order, |a, b| self.w.dist(a, b));
        let mut best = current;
        self.best.copy_from_slice(&self.tour.order);
        let mut saved = Tour { order: self.tour.order.clone(), pos: self.tour.pos.clone() };
        let tol = RELATIVE_EPS * current.max(f64::MIN_POSITIVE);
        let (mut kicks, mut stall) = (0usize, 0usize);
        while stall < settings.max_stall_kicks && settings.max_kicks.is_none_or(|m| kicks < m) {
            if self.halted || (kicks % KICKS_PER_POLL == 0 && stop.stopped()) {
                break;
            }
            kicks += 1;
            let delta = self.kick(&mut rng) - self.local_search(stop);
            if delta <= tol {
                // Not longer: keep it, also on a plateau, so the walk can cross it.
                current += delta;
                saved.order.copy_from_slice(&self.tour.order);
                saved.pos.copy_from_slice(&self.tour.pos);
                if current < best - tol {
                    best = current;
                    self.best.copy_from_slice(&self.tour.order);
                    stall = 0;
                    continue;
                }
            } else {
                self.tour.order.copy_from_slice(&saved.order);
                self.tour.pos.copy_from_slice(&saved.pos);
            }
            stall += 1;
        }
    }

    /// Applies improving moves from the queued goals until none is left or `stop` says to
    /// stop (then [`Search::halted`] is set); returns the gain.
    fn local_search(&mut self, stop: &Termination) -> f64 {
        let mut gain = 0.0;
        while let Some(g) = self.queue.pop_front() {
            self.queued[g] = false;
            self.pops += 1;
            if self.pops % POLL_EVERY == 0 && stop.stopped() {
                self.halted = true;
                break;
            }
            if let Some((mv, g_mv)) = self.best_move(g) {
                gain += g_mv;
                self.apply(mv);
            }
        }
        gain
    }

    /// The best improving 2-opt or Or-opt move that puts `a` next to one of its candidates.
    fn best_move(&self, a: usize) -> Option<(Move, f64)> {
        let mut best: Option<(Move, f64)> = None;
        let mut best_gain = self.eps;
        let t = &self.tour;
        for forward in [true, false] {
            let b = t.step(a, forward);
            let d_ab = self.dist(a, b);
            for &c in self.candidates(a) {
                // The new edge (a, c) must be shorter than the one it replaces at a.
                let g1 = d_ab - self.dist(a, c);
                if g1 <= self.eps {
                    break;
                }
                let d = t.step(c, forward);
                if c == b || d == a {
                    continue;
                }
                let gain = g1 + self.dist(c, d) - self.dist(b, d);
                if gain > best_gain {
                    best_gain = gain;
                    best = Some((Move::TwoOpt { a, b, c, d }, gain));
                }
            }
        }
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
                let inside = |g: usize| t.offset(s1, g, forward) < len;
                let ends: &[(usize, usize)] = if len == 1 { &[(s1, s1)] } else { &[(s1, s2), (s2, s1)] };
                for &(e, o) in ends {
                    for &c in self.candidates(e) {
                        let d_ce = self.dist(c, e);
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
                                best = Some((Move::OrOpt { s1, s2, forward, c, y, e }, gain));
                            }
                        }
                    }
                }
            }
        }
        best
    }

    /// Carries out a move and queues the goals whose edges changed.
    fn apply(&mut self, mv: Move) {
        match mv {
            Move::TwoOpt { a, b, c, d } => {
                self.tour.two_opt_move(a, b, c, d);
                for g in [a, b, c, d] {
                    self.push(g);
                }
            }
            Move::OrOpt { s1, s2, forward, c, y, e } => {
                let t = &self.tour;
                let (p, nx) = (t.step(s1, !forward), t.step(s2, forward));
                // Name the target edge (u, v) in the order met walking on from nx, so that
                // the tour reads p, s1..s2, nx, .., u, v, .. and back to p.
                let (u, v) = if t.offset(nx, c, forward) < t.offset(nx, y, forward) { (c, y) } else { (y, c) };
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
                self.tour.two_opt_move(p, s1, u, v);
                if u != nx {
                    self.tour.two_opt_move(p, u, nx, s2);
                }
                if at_u == s1 && s1 != s2 {
                    // -> p nx A u s1..s2 v.
                    self.tour.two_opt_move(u, s2, s1, v);
                }
                for g in [p, nx, s1, s2, u, v] {
                    self.push(g);
                }
            }
        }
    }

    /// Swaps two adjacent random segments (a double bridge confined to a stretch of at most
    /// 2 x [`MAX_KICK_SEGMENT`] goals); returns how much longer the tour got.
    fn kick(&mut self, rng: &mut ChaCha8Rng) -> f64 {
        let n = self.n;
        let max_len = MAX_KICK_SEGMENT.min((n - 2) / 2).max(1);
        let l1 = rng.random_range(1..=max_len);
        let l2 = rng.random_range(1..=max_len);
        let s = rng.random_range(0..n);
        let at = |i: usize| (s + i) % n;
        let o = &self.tour.order;
        let (a, b1, b2, c1, c2, nx) =
            (o[at(0)], o[at(1)], o[at(l1)], o[at(l1 + 1)], o[at(l1 + l2)], o[at(l1 + l2 + 1)]);
        let delta = self.dist(a, c1) + self.dist(c2, b1) + self.dist(b2, nx)
            - self.dist(a, b1)
            - self.dist(b2, c1)
            - self.dist(c2, nx);
        // a B C nx -> a C B nx: rotate the stretch left by the length of B.
        self.stretch.clear();
        self.stretch.extend((1..=l1 + l2).map(|i| o[at(i)]));
        for (i, &g) in self.stretch[l1..].iter().chain(&self.stretch[..l1]).enumerate() {
            let p = at(i + 1);
            self.tour.order[p] = g;
            self.tour.pos[g] = p;
        }
        for g in [a, b1, b2, c1, c2, nx] {
            self.push(g);
        }
        delta
    }
}

#[cfg(test)]
mod tests;
