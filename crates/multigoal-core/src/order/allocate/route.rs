//! The order of one route: exact (Held-Karp) when short, 2-opt and Or-opt after every change,
//! and [`improve_tour`] on the route's sub-matrix for the long ones.

use crate::error::Result;
use crate::order::allocate::instance::{Instance, State, FULL_GOALS};
use crate::order::allocate::EXACT_GOALS;
use crate::order::held_karp::shortest_path;
use crate::order::local_search::improve_tour;
use crate::order::matrix::DistanceMatrix;
use crate::order::moves::{improve_path, improve_path_near, Candidates};
use crate::settings::LocalSearchSettings;
use crate::termination::Termination;

impl Instance<'_> {
    /// Re-orders route `r` (exactly when short, by 2-opt and Or-opt otherwise) and updates its
    /// length.
    pub(super) fn polish(&self, st: &mut State, r: usize) {
        let goals = &st.routes[r];
        if goals.len() >= 2 {
            let current = self.length(r, goals);
            if goals.len() <= EXACT_GOALS {
                if let Some((len, order)) = self.exact(r, goals) {
                    if len < current - self.eps {
                        st.routes[r] = order;
                    }
                }
            } else {
                let mut seq = Vec::with_capacity(goals.len() + 2);
                seq.push(r);
                seq.extend(goals.iter().map(|&g| self.m + g));
                seq.push(self.tail(r));
                let dist = |a: usize, b: usize| self.dist(a, b);
                if goals.len() <= FULL_GOALS {
                    improve_path(&mut seq, dist, self.eps);
                } else {
                    let near = Candidates { lists: self.near_all(), k: self.kg, offset: self.m, count: self.n };
                    improve_path_near(&mut seq, dist, self.eps, &near);
                }
                st.routes[r] = seq[1..seq.len() - 1].iter().map(|&v| v - self.m).collect();
            }
        }
        st.lengths[r] = self.length(r, &st.routes[r]);
    }

    /// The shortest order of `goals` for robot `r` by [`shortest_path`] (at most
    /// [`EXACT_GOALS`] goals, microseconds: not worth a poll of the termination); ties go to
    /// the lower index.
    fn exact(&self, r: usize, goals: &[usize]) -> Option<(f64, Vec<usize>)> {
        let node = |j: usize| self.m + goals[j];
        let tail = self.tail(r);
        let (len, order) = shortest_path(
            goals.len(),
            |j| self.dist(r, node(j)),
            |i, j| self.dist(node(i), node(j)),
            |j| self.dist(node(j), tail),
            &Termination::never(),
        )?;
        Some((len, order.into_iter().map(|j| goals[j]).collect()))
    }

    /// Orders every route of more than [`EXACT_GOALS`] goals by [`improve_tour`], keeping the
    /// shorter order; returns whether any route got shorter.
    pub(super) fn deep_polish_all(&self, st: &mut State) -> Result<bool> {
        let mut changed = false;
        for r in 0..self.m {
            if st.routes[r].len() <= EXACT_GOALS {
                continue;
            }
            if let Some(order) = self.deep(r, &st.routes[r])? {
                let len = self.length(r, &order);
                if len < st.lengths[r] - self.eps {
                    st.routes[r] = order;
                    st.lengths[r] = len;
                    changed = true;
                }
            }
        }
        Ok(changed)
    }

    /// Route `r` through `goals` ordered by [`improve_tour`] on its sub-matrix (goals sorted by
    /// index, so the answer depends on the set alone); `None` if the dummy of an open route
    /// did not end up next to the start.
    pub(super) fn deep(&self, r: usize, goals: &[usize]) -> Result<Option<Vec<usize>>> {
        let mut sorted = goals.to_vec();
        sorted.sort_unstable();
        let k = sorted.len();
        let size = if self.open { k + 2 } else { k + 1 };
        let nodes: Vec<usize> = std::iter::once(r).chain(sorted.iter().map(|&g| self.m + g)).collect();
        // Any tour with the dummy between two goals costs at least 2 big, one with it next to
        // the start at most big + k max_d.
        let big = (k as f64 + 1.0) * self.max_d + 1.0;
        let mut sub = vec![0.0; size * size];
        for i in 0..size {
            for j in 0..size {
                sub[i * size + j] = if i == j {
                    0.0
                } else if i == k + 1 || j == k + 1 {
                    if i == 0 || j == 0 {
                        0.0
                    } else {
                        big
                    }
                } else {
                    self.dist(nodes[i], nodes[j])
                };
            }
        }
        let ls = LocalSearchSettings {
            seed: self.settings.local_search.seed.wrapping_add(self.settings.seed).wrapping_add(r as u64),
            ..self.settings.local_search
        };
        let tour = improve_tour(&DistanceMatrix::derived(sub, size), &ls, self.stop())?;
        let mut order: Vec<usize> = tour[1..].to_vec();
        if self.open {
            let dummy = k + 1;
            if order.first() == Some(&dummy) {
                order.reverse();
            }
            if order.pop() != Some(dummy) {
                return Ok(None);
            }
        }
        Ok(Some(order.iter().map(|&i| sorted[i - 1]).collect()))
    }
}
