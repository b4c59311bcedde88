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
    let w = DistanceMatrix::derived((0..n * n).map(|k| 0.5 * (raw[k] + raw[(k % n) * n + k / n])).collect(), n);
    let k = settings.neighbours.min(n - 1);
    let neigh = w.neighbour_lists(k);
    let greedy = greedy_edge(&w, &neigh, k);
    let nearest = nearest_neighbour(n, |a, b| w.get(a, b));
    let initial = if tour_length(&greedy, |a, b| w.get(a, b)) <= tour_length(&nearest, |a, b| w.get(a, b)) {
        greedy
    } else {
        nearest
    };
    let mut search = Search::new(w, neigh, k, initial);
    search.run(settings, &stop);
    Ok(orient(search.best, d))
}

/// The tour rotated to start at goal 0, in its shorter direction under `d`; between two
/// directions of equal length (any symmetric matrix) the one whose second goal has the lower
/// index, so that the answer does not hang on rounding.
fn orient(mut order: Vec<usize>, d: &DistanceMatrix) -> Vec<usize> {
    let zero = order.iter().position(|&g| g == 0).unwrap_or(0);
    order.rotate_left(zero);
    let mut backward = order.clone();
    backward[1..].reverse();
    let (f, b) = (tour_length(&order, |a, b| d.get(a, b)), tour_length(&backward, |a, b| d.get(a, b)));
    let tol = RELATIVE_EPS * f.max(b);
    if b < f - tol || (b <= f + tol && backward[1] < order[1]) {
        backward
    } else {
        order
    }
}

/// No goal: a free side in [`greedy_edge`].
const NONE: usize = usize::MAX;

/// Union-find root of `x`, halving the path on the way.
fn find(root: &mut [usize], mut x: usize) -> usize {
    while root[x] != x {
        root[x] = root[root[x]];
        x = root[x];
    }
    x
}

/// Greedy-edge construction: candidate edges shortest first, each taken when both ends still
/// have a free side and it closes no cycle; the fragments are then chained, each to the nearest
/// free end of another. Usually some 15-20 % above the optimum, against about 25 % for the
/// nearest-neighbour tour, which leaves the local search less to do.
fn greedy_edge(w: &DistanceMatrix, neigh: &[usize], k: usize) -> Vec<usize> {
    let n = w.len();
    let mut edges: Vec<(usize, usize)> = Vec::with_capacity(n * k);
    for i in 0..n {
        for &j in &neigh[i * k..(i + 1) * k] {
            edges.push((i.min(j), i.max(j)));
        }
    }
    edges.sort_unstable_by(|a, b| w.get(a.0, a.1).total_cmp(&w.get(b.0, b.1)).then(a.cmp(b)));
    edges.dedup();
    let mut adj = vec![[NONE; 2]; n];
    let mut root: Vec<usize> = (0..n).collect();
    for (a, b) in edges {
        if adj[a][1] != NONE || adj[b][1] != NONE {
            continue;
        }
        let (ra, rb) = (find(&mut root, a), find(&mut root, b));
        if ra == rb {
            continue;
        }
        root[ra] = rb;
        let (side_a, side_b) = (usize::from(adj[a][0] != NONE), usize::from(adj[b][0] != NONE));
        adj[a][side_a] = b;
        adj[b][side_b] = a;
    }
    // Chain the fragments: walk one to its far end, jump to the nearest free end elsewhere.
    let mut visited = vec![false; n];
    let mut order = Vec::with_capacity(n);
    let mut end = (0..n).find(|&g| adj[g][1] == NONE).unwrap_or(0);
    loop {
        let (mut prev, mut cur) = (NONE, end);
        loop {
            visited[cur] = true;
            order.push(cur);
            let next = adj[cur].into_iter().find(|&g| g != NONE && g != prev && !visited[g]);
            match next {
                Some(g) => (prev, cur) = (cur, g),
                None => break,
            }
        }
        let row = w.row(cur);
        let free = (0..n).filter(|&g| !visited[g] && adj[g][1] == NONE).min_by(|&a, &b| row[a].total_cmp(&row[b]));
        match free {
            Some(g) => end = g,
            None => break,
        }
    }
    order
}

/// An array tour with the position of every goal.
struct Tour {
    order: Vec<usize>,
    pos: Vec<usize>,
}

impl Tour {
    fn new(order: Vec<usize>) -> Self {
        let mut pos = vec![0; order.len()];
        for (i, &g) in order.iter().enumerate() {
            pos[g] = i;
        }
        Self { order, pos }
    }

    fn succ(&self, g: usize) -> usize {
        let i = self.pos[g] + 1;
        self.order[if i == self.order.len() { 0 } else { i }]
    }

    fn pred(&self, g: usize) -> usize {
        let i = self.pos[g];
        self.order[if i == 0 { self.order.len() - 1 } else { i - 1 }]
    }

    /// The next goal after `g` going forwards or backwards.
    fn step(&self, g: usize, forward: bool) -> usize {
        if forward {
            self.succ(g)
        } else {
            self.pred(g)
        }
    }

    /// How many steps from `from` to `to` in the given direction.
    fn offset(&self, from: usize, to: usize, forward: bool) -> usize {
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

    /// Replaces the edges (a, b) and (c, d) by (a, c) and (b, d), where b follows a and d
    /// follows c in the same direction.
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

/// An improving move found by [`Search::best_move`].
#[derive(Debug, Clone, Copy)]
enum Move {
    /// Edges (a, b), (c, d) become (a, c), (b, d).
    TwoOpt { a: usize, b: usize, c: usize, d: usize },
    /// The segment from `s1` to `s2` (walking `forward`) goes between the adjacent goals `c`
    /// and `y`, with its end `e` next to `c`.
    OrOpt { s1: usize, s2: usize, forward: bool, c: usize, y: usize, e: usize },
}

/// State of one run: matrix, candidate lists, the current and the best tour.
struct Search {
    w: DistanceMatrix,
    n: usize,
    neigh: Vec<usize>,
    k: usize,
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

impl Search {
    fn new(w: DistanceMatrix, neigh: Vec<usize>, k: usize, initial: Vec<usize>) -> Self {
        let n = w.len();
        let eps = (RELATIVE_EPS * tour_length(&initial, |a, b| w.get(a, b)) / n as f64).max(f64::MIN_POSITIVE);
        let best = initial.clone();
        Self {
            w,
            n,
            neigh,
            k,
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

    fn dist(&self, a: usize, b: usize) -> f64 {
        self.w.get(a, b)
    }

    fn candidates(&self, g: usize) -> &[usize] {
        &self.neigh[g * self.k..(g + 1) * self.k]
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
        let mut current = tour_length(&self.tour.order, |a, b| self.w.get(a, b));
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
mod tests {
    use super::*;
    use crate::error::PlanError;

    /// [`improve_tour`] on a raw matrix, checked as [`crate::order::order_matrix`] does.
    fn ls(d: &[f64], n: usize, s: &LocalSearchSettings) -> Result<Vec<usize>> {
        s.validate()?;
        improve_tour(&DistanceMatrix::new(d.to_vec(), n)?, s, &Termination::never())
    }

    fn euclidean(pts: &[(f64, f64)]) -> Vec<f64> {
        let n = pts.len();
        (0..n * n).map(|k| (pts[k / n].0 - pts[k % n].0).hypot(pts[k / n].1 - pts[k % n].1)).collect()
    }

    fn random_points(n: usize, rng: &mut ChaCha8Rng) -> Vec<(f64, f64)> {
        (0..n).map(|_| (rng.random_range(0.0..100.0), rng.random_range(0.0..100.0))).collect()
    }

    fn length(tour: &[usize], d: &[f64], n: usize) -> f64 {
        tour_length(tour, |a, b| d[a * n + b])
    }

    fn assert_tour(tour: &[usize], n: usize) {
        let mut sorted = tour.to_vec();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..n).collect::<Vec<_>>());
        if n > 0 {
            assert_eq!(tour[0], 0);
        }
    }

    fn settings(kicks: usize, seed: u64) -> LocalSearchSettings {
        LocalSearchSettings { time_limit_ms: 60_000.0, max_kicks: Some(kicks), seed, ..LocalSearchSettings::default() }
    }

    #[test]
    fn tours_are_valid_and_not_longer_than_nearest_neighbour() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for n in (0..12).chain([20, 57, 120]) {
            let d = euclidean(&random_points(n, &mut rng));
            let tour = ls(&d, n, &settings(300, n as u64)).unwrap();
            assert_tour(&tour, n);
            let nn = nearest_neighbour(n, |a, b| d[a * n + b]);
            assert!(length(&tour, &d, n) <= length(&nn, &d, n) + 1e-9, "n = {n}");
        }
    }

    #[test]
    fn local_optimum_alone_is_valid() {
        // No kicks at all: construction plus one local search.
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let n = 200;
        let d = euclidean(&random_points(n, &mut rng));
        let tour = ls(&d, n, &settings(0, 0)).unwrap();
        assert_tour(&tour, n);
        let nn = nearest_neighbour(n, |a, b| d[a * n + b]);
        assert!(length(&tour, &d, n) < 0.95 * length(&nn, &d, n));
    }

    #[test]
    fn finds_the_brute_force_optimum_on_small_instances() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for trial in 0..150 {
            let n = 4 + trial % 6;
            let d = euclidean(&random_points(n, &mut rng));
            let tour = ls(&d, n, &settings(200, trial as u64)).unwrap();
            assert_tour(&tour, n);
            let opt = crate::order::testing::brute_force(&d, n);
            let got = length(&tour, &d, n);
            assert!((got - opt).abs() < 1e-9, "trial {trial}, n = {n}: {got} vs {opt}");
        }
    }

    #[test]
    fn same_seed_same_tour() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let n = 80;
        let d = euclidean(&random_points(n, &mut rng));
        let s = settings(2000, 9);
        let first = ls(&d, n, &s).unwrap();
        assert_eq!(first, ls(&d, n, &s).unwrap());
    }

    #[test]
    fn points_on_a_circle_are_visited_in_circle_order() {
        let n = 60;
        // Scrambled listing: goal i sits at angle step (i * 7 mod n).
        let at: Vec<usize> = (0..n).map(|i| i * 7 % n).collect();
        let pts: Vec<(f64, f64)> = at
            .iter()
            .map(|&k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                (100.0 * t.cos(), 100.0 * t.sin())
            })
            .collect();
        let d = euclidean(&pts);
        let tour = ls(&d, n, &settings(2000, 5)).unwrap();
        assert_tour(&tour, n);
        for w in tour.windows(2) {
            let step = (at[w[1]] + n - at[w[0]]) % n;
            assert!(step == 1 || step == n - 1, "{tour:?}");
        }
    }

    #[test]
    fn unit_grid_of_36_points_has_length_36() {
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        let mut pts: Vec<(f64, f64)> = (0..36).map(|i| ((i % 6) as f64, (i / 6) as f64)).collect();
        // Shuffle the listing so that the construction does not start from the answer.
        for i in (1..pts.len()).rev() {
            pts.swap(i, rng.random_range(0..=i));
        }
        let d = euclidean(&pts);
        for seed in 0..3 {
            let tour = ls(&d, 36, &settings(3000, seed)).unwrap();
            assert_tour(&tour, 36);
            assert!((length(&tour, &d, 36) - 36.0).abs() < 1e-9, "seed {seed}: {}", length(&tour, &d, 36));
        }
    }

    #[test]
    fn degenerate_instances_terminate() {
        // All goals in one place, and goals stacked two by two on a line.
        let n = 12;
        let zero = vec![0.0; n * n];
        let tour = ls(&zero, n, &settings(500, 0)).unwrap();
        assert_tour(&tour, n);
        let pts: Vec<(f64, f64)> = (0..n).map(|i| ((i / 2) as f64, 0.0)).collect();
        let d = euclidean(&pts);
        let tour = ls(&d, n, &settings(500, 0)).unwrap();
        assert_tour(&tour, n);
        assert!((length(&tour, &d, n) - 10.0).abs() < 1e-9);
    }

    #[test]
    fn bad_inputs_are_refused() {
        let n = 6;
        let mut d = vec![1.0; n * n];
        d[n + 4] = f64::INFINITY;
        let err = ls(&d, n, &LocalSearchSettings::default()).unwrap_err();
        match err {
            PlanError::InvalidParameter { name, message } => {
                assert_eq!(name, "distances");
                assert!(message.contains("distance from goal 1 to goal 4 is not finite"), "{message}");
            }
            other => panic!("unexpected error {other:?}"),
        }
        d[n + 4] = f64::NAN;
        assert!(ls(&d, n, &LocalSearchSettings::default()).is_err());
        let d = vec![1.0; n * n];
        for bad in [
            LocalSearchSettings { time_limit_ms: 0.0, ..LocalSearchSettings::default() },
            LocalSearchSettings { time_limit_ms: f64::NAN, ..LocalSearchSettings::default() },
            LocalSearchSettings { neighbours: 0, ..LocalSearchSettings::default() },
        ] {
            assert!(matches!(ls(&d, n, &bad), Err(PlanError::InvalidParameter { .. })), "{bad:?}");
        }
    }

    #[test]
    fn or_opt_moves_keep_the_tour_consistent() {
        // Random Or-opt and 2-opt moves on a small ring, checked against a recomputed length.
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        for n in 4..12 {
            let d = euclidean(&random_points(n, &mut rng));
            let k = n - 1;
            let dm = DistanceMatrix::new(d.clone(), n).unwrap();
            let neigh = dm.neighbour_lists(k);
            let mut s = Search::new(dm.clone(), neigh, k, (0..n).collect());
            for _ in 0..200 {
                let a = rng.random_range(0..n);
                let before = tour_length(&s.tour.order, |a, b| dm.get(a, b));
                if let Some((mv, gain)) = s.best_move(a) {
                    s.apply(mv);
                    let after = tour_length(&s.tour.order, |a, b| dm.get(a, b));
                    assert!((before - after - gain).abs() < 1e-9, "n = {n}, {mv:?}");
                }
                let before = tour_length(&s.tour.order, |a, b| dm.get(a, b));
                let delta = s.kick(&mut rng);
                let after = tour_length(&s.tour.order, |a, b| dm.get(a, b));
                assert!((after - before - delta).abs() < 1e-9, "n = {n}: kick");
                for (i, &g) in s.tour.order.iter().enumerate() {
                    assert_eq!(s.tour.pos[g], i);
                }
            }
        }
    }

    #[test]
    fn a_stopped_run_returns_a_valid_tour() {
        let mut rng = ChaCha8Rng::seed_from_u64(10);
        let n = 300;
        let d = DistanceMatrix::new(euclidean(&random_points(n, &mut rng)), n).unwrap();
        let tour = improve_tour(&d, &settings(1000, 0), &Termination::within_seconds(Some(0.0))).unwrap();
        assert_tour(&tour, n);
        let nn = nearest_neighbour(n, |a, b| d.get(a, b));
        assert!(tour_length(&tour, |a, b| d.get(a, b)) <= tour_length(&nn, |a, b| d.get(a, b)) + 1e-9);
    }
}
