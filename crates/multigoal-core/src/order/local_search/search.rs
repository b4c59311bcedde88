//! One run of the iterated local search: the tour, its candidate lists, the queue of goals to
//! look at, the journal of reversals that lets a rejected kick be undone, and the best tour.

use std::collections::VecDeque;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::cyclic::CyclicTour;
use super::sparse::Metric;
use super::{KICKS_PER_POLL, KICK_SEGMENT_SHARE, MAX_KICK_SEGMENT, RELATIVE_EPS};
use crate::order::tour_length;
use crate::settings::LocalSearchSettings;
use crate::termination::{Termination, POLL_EVERY};

/// State of one run: distances, candidate lists, the current and the best tour.
pub(super) struct Search<M: Metric, T: CyclicTour> {
    pub(super) w: M,
    pub(super) n: usize,
    /// The candidates of goal g are `neigh[first[g]..first[g + 1]]`.
    neigh: Vec<usize>,
    /// `cand_dist[k]` is the distance from a goal to its candidate `neigh[k]`.
    cand_dist: Vec<f64>,
    first: Vec<usize>,
    pub(super) tour: T,
    queue: VecDeque<usize>,
    queued: Vec<bool>,
    /// Smallest gain that counts, so that rounding noise cannot make the search cycle.
    pub(super) eps: f64,
    pub(super) best: Vec<usize>,
    /// Every 2-opt move since the last accepted state, as `[a, b, c, d]` of
    /// [`CyclicTour::two_opt_move`]: undone in reverse order, they restore it without a copy of
    /// the tour (which at thousands of goals costs more than the kick itself).
    pub(super) journal: Vec<[usize; 4]>,
    /// Pops of the queue since the start, to poll the [`Termination`] every [`POLL_EVERY`].
    pops: usize,
    /// The [`Termination`] said to stop: the local search left the queue.
    halted: bool,
    /// Kicks before the first restart, if there was one.
    pub(super) first_restart: Option<usize>,
    /// Candidates the first levels of a Lin-Kernighan move try: [`NARROW`] until the search
    /// stalls, then [`WIDE`].
    pub(super) breadth: &'static [usize],
    /// Kicks kept although they lengthened the tour (the record-to-record walk).
    pub(super) walked: usize,
}

impl<M: Metric, T: CyclicTour> Search<M, T> {
    /// A search whose goals all have `k` candidates, listed in turn in `neigh`.
    #[cfg(test)]
    pub(super) fn new(w: M, neigh: Vec<usize>, k: usize, initial: Vec<usize>) -> Self {
        let first = (0..=w.size()).map(|i| i * k).collect();
        Self::with_lists(w, neigh, first, initial)
    }

    /// A search over the candidate lists `neigh[first[g]..first[g + 1]]`, each sorted here
    /// nearest first: a move stops reading a list at the first candidate too far to gain.
    pub(super) fn with_lists(w: M, mut neigh: Vec<usize>, first: Vec<usize>, initial: Vec<usize>) -> Self {
        let n = w.size();
        debug_assert_eq!(initial.len(), n);
        let eps = (RELATIVE_EPS * tour_length(&initial, |a, b| w.dist(a, b)) / n as f64).max(f64::MIN_POSITIVE);
        let mut cand_dist = Vec::with_capacity(neigh.len());
        let mut list: Vec<(f64, usize)> = Vec::new();
        for g in 0..n {
            let range = first[g]..first[g + 1];
            list.clear();
            list.extend(neigh[range.clone()].iter().map(|&c| (w.dist(g, c), c)));
            list.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            for (slot, &(d, c)) in neigh[range].iter_mut().zip(&list) {
                *slot = c;
                cand_dist.push(d);
            }
        }
        Self {
            w,
            n,
            neigh,
            cand_dist,
            first,
            tour: T::from_order(&initial),
            queue: VecDeque::new(),
            queued: vec![false; n],
            eps,
            best: initial,
            journal: Vec::new(),
            pops: 0,
            halted: false,
            first_restart: None,
            breadth: &NARROW,
            walked: 0,
        }
    }

    #[inline]
    pub(super) fn dist(&self, a: usize, b: usize) -> f64 {
        self.w.dist(a, b)
    }

    /// The candidates of `g` with their distances from `g`, nearest first.
    pub(super) fn candidates(&self, g: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let range = self.first[g]..self.first[g + 1];
        self.neigh[range.clone()].iter().copied().zip(self.cand_dist[range].iter().copied())
    }

    pub(super) fn push(&mut self, g: usize) {
        if !self.queued[g] {
            self.queued[g] = true;
            self.queue.push_back(g);
        }
    }

    /// A 2-opt move, journaled.
    pub(super) fn flip(&mut self, a: usize, b: usize, c: usize, d: usize) {
        self.tour.two_opt_move(a, b, c, d);
        self.journal.push([a, b, c, d]);
    }

    /// Undoes the journaled moves after the first `mark`.
    pub(super) fn undo_to(&mut self, mark: usize) {
        while self.journal.len() > mark {
            let [a, b, c, d] = self.journal.pop().unwrap_or_default();
            self.tour.two_opt_move(a, c, b, d);
        }
    }

    /// Length of the current tour.
    pub(super) fn length(&self) -> f64 {
        let (mut g, mut total) = (0, 0.0);
        for _ in 0..self.n {
            let next = self.tour.succ(g);
            total += self.dist(g, next);
            g = next;
        }
        total
    }

    fn save_best(&mut self) {
        let start = self.best[0];
        self.tour.write_order(start, &mut self.best);
    }

    /// Local search from the best tour, starting at the ends of `edges` (whose distances
    /// changed); the result is the new best tour.
    pub(super) fn repair(&mut self, edges: &[(usize, usize)], stop: &Termination) {
        self.tour = T::from_order(&self.best);
        for &(a, b) in edges {
            self.push(a);
            self.push(b);
        }
        self.local_search(stop);
        self.journal.clear();
        self.save_best();
    }

    /// Local search, kicks, acceptance; leaves the best tour found in `self.best`.
    pub(super) fn run(&mut self, settings: &LocalSearchSettings, stop: &Termination) {
        let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
        for i in 0..self.n {
            self.push(self.best[i]);
        }
        self.local_search(stop);
        self.journal.clear();
        let mut current = self.length();
        let mut best = current;
        self.save_best();
        let tol = RELATIVE_EPS * current.max(f64::MIN_POSITIVE);
        let stall_limit = settings.stall_limit(self.n);
        // Stalled, a large instance restarts rather than stops (see `RESTART_FROM`): its time
        // limit (always finite) or `max_kicks` ends it.
        let restarts = self.n >= RESTART_FROM;
        let widen_after = ((WIDEN_AFTER_PER_GOAL * self.n as f64) as usize).min(MAX_WIDEN_AFTER);
        // of the best tour's length: `walk_deviation` mean edges
        let deviation = settings.walk_deviation / self.n as f64;
        // restarts since the best tour last got shorter
        let (mut kicks, mut stall, mut idle_restarts) = (0usize, 0usize, 0usize);
        while settings.max_kicks.is_none_or(|m| kicks < m) {
            if self.halted || (kicks % KICKS_PER_POLL == 0 && stop.stopped()) {
                break;
            }
            if stall >= widen_after && self.breadth == NARROW {
                // stalled with the narrow moves: the wide ones from every goal, then on
                self.breadth = &WIDE;
                current -= self.search_everywhere(stop);
                if current < best - tol {
                    best = current;
                    self.save_best();
                }
                stall = 0;
                continue;
            }
            if stall >= stall_limit {
                if !restarts && idle_restarts >= settings.idle_restarts {
                    break;
                }
                idle_restarts += 1;
                self.first_restart = self.first_restart.or(Some(kicks));
                kicks += self.perturb(&mut rng, stop);
                current = self.length();
                stall = 0;
                continue;
            }
            kicks += 1;
            let delta = self.kick(&mut rng) - self.local_search(stop);
            let walk = delta > tol
                && stall >= widen_after
                && current + delta <= best + deviation * best
                && rng.random_bool(WALK_KEEP);
            self.walked += usize::from(walk);
            if delta <= tol || walk {
                // Not longer (or walked): keep it, also on a plateau, so the walk can cross it.
                current += delta;
                self.journal.clear();
                if current < best - tol {
                    best = current;
                    self.save_best();
                    stall = 0;
                    idle_restarts = 0;
                    continue;
                }
            } else {
                self.undo_to(0);
            }
            stall += 1;
        }
    }

    /// Local search from every goal, kept; returns the gain.
    fn search_everywhere(&mut self, stop: &Termination) -> f64 {
        for g in 0..self.n {
            self.push(g);
        }
        let gain = self.local_search(stop);
        self.journal.clear();
        gain
    }

    /// A restart: kicks, each with its local search, kept whatever they cost, so that the walk
    /// leaves the basin it settled in (the best tour stays saved); returns how many.
    fn perturb(&mut self, rng: &mut ChaCha8Rng, stop: &Termination) -> usize {
        let count = (self.n / PERTURB_SHARE).max(MIN_PERTURB_KICKS);
        for _ in 0..count {
            self.kick(rng);
            self.local_search(stop);
        }
        self.journal.clear();
        count
    }

    /// Applies improving moves from the queued goals until none is left or `stop` says to
    /// stop (then [`Search::halted`] is set); returns the gain.
    pub(super) fn local_search(&mut self, stop: &Termination) -> f64 {
        let mut gain = 0.0;
        while let Some(g) = self.queue.pop_front() {
            self.queued[g] = false;
            self.pops += 1;
            if self.pops % POLL_EVERY == 0 && stop.stopped() {
                self.halted = true;
                break;
            }
            let g_lk = self.lk_move(g);
            if g_lk > 0.0 {
                gain += g_lk;
                self.push(g);
            } else if let Some((mv, g_mv)) = self.best_or_move(g) {
                gain += g_mv;
                self.apply_or_move(mv);
            }
        }
        gain
    }

    /// Swaps two adjacent random segments of 1 to [`MAX_KICK_SEGMENT`] goals (a double bridge,
    /// which no sequence of improving 2-opt moves undoes, confined to a short stretch of the
    /// tour); returns how much longer the tour got. Cut points chosen near each other in the
    /// plane but anywhere on the tour (random walks over the candidate lists) were tried and
    /// gave longer tours in the same time.
    pub(super) fn kick(&mut self, rng: &mut ChaCha8Rng) -> f64 {
        let n = self.tour.len();
        let max_len = MAX_KICK_SEGMENT.min(n / KICK_SEGMENT_SHARE).max(1);
        let (l1, l2) = (rng.random_range(1..=max_len), rng.random_range(1..=max_len));
        let a = rng.random_range(0..n);
        let walk = |mut g: usize, steps: usize| {
            for _ in 0..steps {
                g = self.tour.succ(g);
            }
            g
        };
        let b2 = walk(a, l1);
        let c2 = walk(b2, l2);
        let touched = [a, self.tour.succ(a), b2, self.tour.succ(b2), c2, self.tour.succ(c2)];
        let delta = self.segment_swap(a, b2, c2);
        for g in touched {
            self.push(g);
        }
        delta
    }

    /// a B C nx -> a C B nx, where B runs from the goal after `a` to `b2` and C from the goal
    /// after `b2` to `c2` (forward, both non-empty); returns how much longer the tour got.
    pub(super) fn segment_swap(&mut self, a: usize, b2: usize, c2: usize) -> f64 {
        let (b1, c1, nx) = (self.tour.succ(a), self.tour.succ(b2), self.tour.succ(c2));
        let delta = self.dist(a, c1) + self.dist(c2, b1) + self.dist(b2, nx)
            - self.dist(a, b1)
            - self.dist(b2, c1)
            - self.dist(c2, nx);
        // a B C nx -> a C' B' nx -> a C B' nx -> a C B nx.
        self.flip(a, b1, c2, nx);
        if c1 != c2 {
            self.flip(a, c2, c1, b2);
        }
        if b1 != b2 {
            self.flip(c2, b2, b1, nx);
        }
        delta
    }
}

/// Smallest instance that restarts when stalled until its budget; smaller ones restart at most
/// [`LocalSearchSettings::idle_restarts`] times in a row without gain, then return (on 10 sets
/// of 200 random points, 3 restarts took the mean gap to LKH-3 from 0.03-0.07% to 0.01-0.02%,
/// at 0.6-0.9 s instead of 0.25 s).
const RESTART_FROM: usize = 500;

/// A restart is one kick per this many goals (measured at 1000-2000 points with 5 s: one per
/// 100 goals gave shorter tours than one per 20 or per 300).
const PERTURB_SHARE: usize = 100;

/// Kicks of a restart at least (one per [`PERTURB_SHARE`] goals is one kick below 200 goals).
const MIN_PERTURB_KICKS: usize = 2;

/// Breadth of the Lin-Kernighan moves (candidates tried at their first levels) until the search
/// stalls: narrow moves are cheap, so more kicks fit in a short budget. Measured on 10 sets of
/// 1000 random points with 1 s and 3 seeds: 0.056% above LKH-3 on average, against 0.085% with
/// [`WIDE`] from the start.
pub(super) const NARROW: [usize; 2] = [3, 2];

/// Breadth once the search has stalled: slower moves that find what the narrow ones miss
/// (1000 points with 3 s: 0.055% above LKH-3, against 0.065% narrow throughout).
pub(super) const WIDE: [usize; 3] = [5, 3, 2];

/// Chance that a stalled search keeps a kick that lengthened the tour within
/// [`LocalSearchSettings::walk_deviation`] of the best (record-to-record travel, Dueck 1993).
/// Measured on 10 sets of 1000 random points with 1 s and 6 seeds each: 0.068% above LKH-3
/// against 0.091% without the walk; keeping every such kick, or walking from the first kick
/// rather than once stalled, left clustered goal sets longer (median 0.03-0.07% against 0.02%).
const WALK_KEEP: f64 = 0.5;

/// Kicks in a row without improvement, per goal, after which the moves widen and the walk
/// starts (see [`MAX_WIDEN_AFTER`]).
const WIDEN_AFTER_PER_GOAL: f64 = 0.3;

/// At most this many kicks in a row without improvement before the moves widen: at 2000 and
/// 5000 points with 5-10 s, widening after 300 kicks did as well as wide moves throughout
/// (within the spread of the runs), and better than after 0.3 per goal at 5000.
const MAX_WIDEN_AFTER: usize = 300;
