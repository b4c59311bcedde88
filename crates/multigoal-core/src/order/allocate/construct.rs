//! Building allocations: best insertion of every goal (the construction), and the ruin and
//! recreate step of the search (remove a few near goals, insert them again).

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use crate::options::Objective;
use crate::order::allocate::instance::{Instance, Key, State, END, FULL_GOALS};

/// Probability that the recreate step passes over a route when inserting a goal, so that
/// the same ruin does not always lead back to the same allocation.
const BLINK: f64 = 0.1;

/// Probability that a ruin removes the whole route of its first goal (when it is short).
const WHOLE_ROUTE: f64 = 0.2;

/// A ruin removes at most one goal in this many (plus [`RUIN_EXTRA`]): large enough to move
/// a cluster between routes, small enough that the recreate step stays cheap.
const RUIN_SHARE: usize = 5;

/// Goals a ruin may remove on top of the share of [`RUIN_SHARE`].
const RUIN_EXTRA: usize = 3;

/// A ruin may always remove this many goals (when there are that many), however few goals
/// there are.
const RUIN_FLOOR: usize = 8;

/// A whole route is removed only if it has at most this many times the largest ruin.
const WHOLE_ROUTE_FACTOR: usize = 2;

/// Even odds: of seeding a makespan ruin on the longest route, and of reinserting the removed
/// goals in random order (else farthest from their nearest start first).
const HALF: f64 = 0.5;

impl Instance<'_> {
    /// Best insertion of goals, farthest from every start first.
    pub(super) fn construct(&self) -> State {
        let mut st = State { routes: vec![Vec::new(); self.m], lengths: vec![0.0; self.m], owner: vec![0; self.n] };
        let far: Vec<f64> =
            (0..self.n).map(|g| (0..self.m).map(|r| self.dist(r, self.m + g)).fold(f64::INFINITY, f64::min)).collect();
        let mut order: Vec<usize> = (0..self.n).collect();
        order.sort_by(|&a, &b| far[b].total_cmp(&far[a]).then(a.cmp(&b)));
        for g in order {
            self.insert_best(&mut st, g, None);
        }
        for r in 0..self.m {
            self.polish(&mut st, r);
        }
        st
    }

    /// Inserts goal `g` where the objective grows least; returns the route. With `rng`, every
    /// route is passed over with probability [`BLINK`] (but one is always taken).
    pub(super) fn insert_best(&self, st: &mut State, g: usize, mut rng: Option<&mut ChaCha8Rng>) -> usize {
        let makespan = st.lengths.iter().copied().fold(0.0, f64::max);
        let mut best: Option<(Key, usize, usize)> = None;
        let mut fallback: Option<(Key, usize, usize)> = None;
        for r in 0..self.m {
            let (delta, pos) = self.best_insertion(r, &st.routes[r], None, g);
            let key = match self.objective {
                Objective::Makespan => (makespan.max(st.lengths[r] + delta), delta),
                Objective::Sum => (delta, makespan.max(st.lengths[r] + delta)),
            };
            if fallback.is_none_or(|(k, _, _)| self.better(key, k)) {
                fallback = Some((key, r, pos));
            }
            if rng.as_mut().is_some_and(|rng| rng.random_bool(BLINK)) {
                continue;
            }
            if best.is_none_or(|(k, _, _)| self.better(key, k)) {
                best = Some((key, r, pos));
            }
        }
        let (_, r, pos) = best.or(fallback).unwrap_or(((0.0, 0.0), 0, 0));
        st.routes[r].insert(pos, g);
        st.owner[g] = r;
        st.lengths[r] = self.length(r, &st.routes[r]);
        r
    }

    /// Removes a random goal and some of its nearest goals and inserts them again; returns the
    /// goals to start the local search from.
    pub(super) fn ruin_recreate(&self, st: &mut State, rng: &mut ChaCha8Rng) -> Vec<usize> {
        let max_q = (self.n / RUIN_SHARE + RUIN_EXTRA).max(self.n.min(RUIN_FLOOR)).min(self.kg + 1).min(self.n);
        let q = rng.random_range(1..=max_q);
        let longest = Self::top(&st.lengths)[0].1;
        let seed = if self.objective == Objective::Makespan
            && longest != END
            && !st.routes[longest].is_empty()
            && rng.random_bool(HALF)
        {
            st.routes[longest][rng.random_range(0..st.routes[longest].len())]
        } else {
            rng.random_range(0..self.n)
        };
        let whole = &st.routes[st.owner[seed]];
        let mut removed = if whole.len() <= WHOLE_ROUTE_FACTOR * max_q && rng.random_bool(WHOLE_ROUTE) {
            whole.clone()
        } else {
            let mut removed = vec![seed];
            removed.extend_from_slice(&self.near(seed)[..q - 1]);
            removed
        };
        let mut touched: Vec<usize> = Vec::new();
        for &g in &removed {
            let r = st.owner[g];
            st.routes[r].retain(|&x| x != g);
            if !touched.contains(&r) {
                touched.push(r);
            }
        }
        for &r in &touched {
            st.lengths[r] = self.length(r, &st.routes[r]);
        }
        if rng.random_bool(HALF) {
            for i in (1..removed.len()).rev() {
                removed.swap(i, rng.random_range(0..=i));
            }
        } else {
            let far = |g: usize| self.dist(self.near_starts(g)[0], self.m + g);
            removed.sort_by(|&a, &b| far(b).total_cmp(&far(a)).then(a.cmp(&b)));
        }
        for &g in &removed {
            let r = self.insert_best(st, g, Some(rng));
            if !touched.contains(&r) {
                touched.push(r);
            }
        }
        for &r in &touched {
            self.polish(st, r);
        }
        // Near goals of the removed ones only where a long route hides them.
        let near = removed.iter().filter(|&&g| st.routes[st.owner[g]].len() > FULL_GOALS).flat_map(|&g| self.near(g));
        let mut start: Vec<usize> = touched.iter().flat_map(|&r| st.short(r)).chain(near).copied().collect();
        start.extend_from_slice(&removed);
        start.sort_unstable();
        start.dedup();
        start
    }
}
