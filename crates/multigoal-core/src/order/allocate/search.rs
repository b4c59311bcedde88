//! Local search between routes: relocate a goal to another route, or swap two goals of
//! different routes, whenever the objective improves; a queue of goals whose surroundings
//! changed drives it.

use std::collections::VecDeque;

use crate::order::allocate::instance::{Instance, State};

/// Steps (goals taken from the queue) between two polls of the termination: a step re-orders
/// up to two routes, so this is far below [`POLL_EVERY`](crate::termination::POLL_EVERY).
const STEPS_PER_POLL: usize = 64;

impl Instance<'_> {
    /// Routes a goal may move to: those of its nearest goals and nearest starts.
    pub(super) fn candidate_routes(&self, st: &State, g: usize, out: &mut Vec<usize>) {
        out.clear();
        let goals = self.near(g).iter().map(|&h| st.owner[h]);
        for r in goals.chain(self.near_starts(g).iter().copied()) {
            if r != st.owner[g] && !out.contains(&r) {
                out.push(r);
            }
        }
    }

    /// Moves goal `g` to its best place in another route if that improves the objective;
    /// returns the routes touched.
    pub(super) fn try_relocate(&self, st: &mut State, g: usize, routes: &mut Vec<usize>) -> Option<(usize, usize)> {
        let a = st.owner[g];
        let i = st.routes[a].iter().position(|&x| x == g)?;
        let la = self.without(a, &st.routes[a], st.lengths[a], i);
        let (top, sum) = (Self::top(&st.lengths), st.lengths.iter().sum::<f64>());
        let mut best_key = self.key(&st.lengths);
        let mut best = None;
        self.candidate_routes(st, g, routes);
        for &b in routes.iter() {
            let (delta, pos) = self.best_insertion(b, &st.routes[b], None, g);
            let key = self.moved_key(st, &top, sum, (a, la), (b, st.lengths[b] + delta));
            if self.better(key, best_key) {
                best_key = key;
                best = Some((b, pos));
            }
        }
        let (b, pos) = best?;
        st.routes[a].remove(i);
        st.routes[b].insert(pos, g);
        st.owner[g] = b;
        self.polish(st, a);
        self.polish(st, b);
        Some((a, b))
    }

    /// Swaps goal `g` with a near goal of another route (each at its best place) if that
    /// improves the objective; returns the routes touched.
    pub(super) fn try_swap(&self, st: &mut State, g: usize) -> Option<(usize, usize)> {
        let a = st.owner[g];
        let i = st.routes[a].iter().position(|&x| x == g)?;
        let la = self.without(a, &st.routes[a], st.lengths[a], i);
        let (top, sum) = (Self::top(&st.lengths), st.lengths.iter().sum::<f64>());
        let mut best_key = self.key(&st.lengths);
        let mut best = None;
        for &h in self.near(g) {
            let b = st.owner[h];
            if b == a {
                continue;
            }
            let Some(j) = st.routes[b].iter().position(|&x| x == h) else { continue };
            let lb = self.without(b, &st.routes[b], st.lengths[b], j);
            let new_a = la + self.best_insertion(a, &st.routes[a], Some(i), h).0;
            let new_b = lb + self.best_insertion(b, &st.routes[b], Some(j), g).0;
            let key = self.moved_key(st, &top, sum, (a, new_a), (b, new_b));
            if self.better(key, best_key) {
                best_key = key;
                best = Some((h, b, j));
            }
        }
        let (h, b, j) = best?;
        st.routes[a].remove(i);
        st.routes[b].remove(j);
        let (_, pa) = self.best_insertion(a, &st.routes[a], None, h);
        st.routes[a].insert(pa, h);
        let (_, pb) = self.best_insertion(b, &st.routes[b], None, g);
        st.routes[b].insert(pb, g);
        st.owner[g] = b;
        st.owner[h] = a;
        self.polish(st, a);
        self.polish(st, b);
        Some((a, b))
    }

    /// Relocate and swap moves from the queued goals until none improves (or time is up).
    pub(super) fn local_search(&self, st: &mut State, initial: Vec<usize>) {
        let mut queued = vec![false; self.n];
        for &g in &initial {
            queued[g] = true;
        }
        let mut queue = VecDeque::from(initial);
        let mut routes = Vec::new();
        let mut steps = 0usize;
        while let Some(g) = queue.pop_front() {
            queued[g] = false;
            steps += 1;
            if steps % STEPS_PER_POLL == 0 && self.stopped() {
                break;
            }
            let Some((a, b)) = self.try_relocate(st, g, &mut routes).or_else(|| self.try_swap(st, g)) else {
                continue;
            };
            let near = self.near(g);
            let (ra, rb) = (st.short(a), st.short(b));
            for &y in ra.iter().chain(rb).chain(near).chain(std::iter::once(&g)) {
                if !queued[y] {
                    queued[y] = true;
                    queue.push_back(y);
                }
            }
        }
    }
}
