//! Goal allocation across several robots (the multi-robot TSP): which robot visits which goals,
//! and in which order.
//!
//! Nodes `0..m` of the distance matrix are the robot starts, nodes `m..m + n` the goals. Every
//! goal goes to exactly one robot; a robot's route leaves its start, visits its goals in order
//! and either returns to the start (closed) or ends at its last goal (open). A robot without
//! goals has length 0. The objective is the longest route (makespan, ties broken by the total)
//! or the total length of all routes (sum, ties broken by the longest).
//!
//! The heuristic, seeded and deterministic (wall time is only read to stop):
//!
//! 1. Construction by best insertion, goals farthest from every start first: each goal goes to
//!    the robot and position where the objective grows least (for the makespan: the smallest
//!    resulting makespan, then the smallest increase of the route).
//! 2. Every route is ordered as a TSP of its own: exactly (dynamic programme) up to
//!    [`EXACT_GOALS`] goals, otherwise by [`improve_tour`] on its sub-matrix (an open route gets
//!    a dummy node at distance 0 from the start and a large distance from every goal, so that
//!    the best tour runs start, goals, dummy, start: the dummy closes the path from its last
//!    goal back to the start for free). With one robot this is the whole answer.
//!    Whenever a move below changes a route, it is re-ordered: exactly when short, otherwise by
//!    2-opt and Or-opt from its current order (every move up to 40 goals, beyond that only
//!    moves towards the nearest goals).
//! 3. Local search between routes: move one goal to the best position of another route, or
//!    swap two goals of different routes, whenever the objective improves; the touched routes
//!    are re-ordered after each move. Moves are tried towards the routes of the nearest goals
//!    and the nearest starts, with a queue of goals whose surroundings changed.
//! 4. Ruin and recreate: remove a random goal and some of its nearest goals (for the makespan,
//!    half of the time around a goal of the longest route), insert them again by best
//!    insertion (passing over a route now and then), run the local search, and accept the
//!    result by record-to-record travel (within a threshold above the best, falling from 1 %
//!    to 0 over the `rounds` rounds); the best allocation seen is kept.
//! 5. Routes longer than [`EXACT_GOALS`] goals are ordered once more by [`improve_tour`], and
//!    the local search runs again if that changed anything.
//!
//! With 50 robots and 200 random goals a run of the default 500 rounds takes some 80-200 ms
//! (release build); on brute-forced instances of 2-3 robots and up to 8 goals it finds the
//! optimum nearly always.

use std::collections::VecDeque;
use std::time::{Duration, Instant};

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{PlanError, Result};
pub use crate::options::Objective;
use crate::order::local_search::improve_tour;
use crate::settings::LocalSearchSettings;

/// Routes of up to this many goals are ordered exactly (2^7 x 7 states of the dynamic
/// programme).
pub const EXACT_GOALS: usize = 7;

/// Routes of up to this many goals are improved by trying every 2-opt and Or-opt move;
/// longer ones only by moves towards the nearest goals.
const FULL_GOALS: usize = 40;

/// Candidate list size: moves of a goal are tried towards the routes of this many nearest
/// goals, and swaps with these goals.
const NEAR_GOALS: usize = 24;

/// Moves of a goal are also tried towards the routes of this many nearest starts.
const NEAR_STARTS: usize = 8;

/// Longest segment the Or-opt move of the route improvement relocates.
const MAX_OR_SEGMENT: usize = 3;

/// Probability that the recreate step passes over a route when inserting a goal, so that
/// the same ruin does not always lead back to the same allocation.
const BLINK: f64 = 0.1;

/// Threshold of the acceptance at the first round, relative to the best objective value; it
/// falls linearly to 0 at the last round.
const THRESHOLD: f64 = 0.01;

/// Probability that a ruin removes the whole route of its first goal (when it is short).
const WHOLE_ROUTE: f64 = 0.2;

/// The end of an open route: at distance 0 from every node.
const END: usize = usize::MAX;

/// Parameters of [`allocate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AllocateSettings {
    /// What to minimise.
    pub objective: Objective,
    /// Open routes end at their last goal; closed routes return to the start.
    pub open: bool,
    /// Seed of the ruin-and-recreate rounds.
    pub seed: u64,
    /// Wall-time budget in milliseconds; a safety stop, the result depends on it only when it
    /// binds.
    pub time_limit_ms: f64,
    /// Ruin-and-recreate rounds after the first local optimum (0: construction and local
    /// search only).
    pub rounds: usize,
    /// Settings of [`improve_tour`] for routes of more than [`EXACT_GOALS`] goals, run after
    /// the construction and at the end (its seed is offset by `seed` and the robot; its own
    /// time limit applies on top of `time_limit_ms`).
    pub local_search: LocalSearchSettings,
}

impl Default for AllocateSettings {
    /// Makespan of closed routes, 500 rounds within 500 ms, and a light [`improve_tour`]
    /// (500 kicks without improvement, 5000 at most, 200 ms at most).
    fn default() -> Self {
        Self {
            objective: Objective::Makespan,
            open: false,
            seed: 0,
            time_limit_ms: 500.0,
            rounds: 500,
            local_search: LocalSearchSettings {
                time_limit_ms: 200.0,
                max_stall_kicks: 500,
                max_kicks: Some(5000),
                ..LocalSearchSettings::default()
            },
        }
    }
}

impl AllocateSettings {
    /// Checks the ranges.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for a time limit that is not a positive finite number
    /// of milliseconds, or invalid [`LocalSearchSettings`].
    pub fn validate(&self) -> Result<()> {
        if !(self.time_limit_ms.is_finite() && self.time_limit_ms > 0.0) {
            return Err(PlanError::InvalidParameter {
                name: "time_limit_ms",
                message: format!("{:?} (must be a positive number of milliseconds)", self.time_limit_ms),
            });
        }
        self.local_search.validate()
    }
}

/// The routes of all robots.
#[derive(Debug, Clone, PartialEq)]
pub struct Allocation {
    /// Per robot, its goals in visiting order as goal indices `0..n` (goal `g` is node
    /// `m + g` of the matrix).
    pub routes: Vec<Vec<usize>>,
    /// Per robot, the length of its route (0 without goals).
    pub lengths: Vec<f64>,
    /// The longest route.
    pub makespan: f64,
    /// The total length of all routes.
    pub sum: f64,
}

/// Allocates `n` goals to `m` robots and orders every robot's goals.
///
/// `d` is the row-major `(m + n)` x `(m + n)` matrix (`d[i * (m + n) + j]`) over the robot
/// starts (nodes `0..m`) and the goals (nodes `m..m + n`); it must be symmetric (up to a
/// relative 1e-9), finite and non-negative. With `m == 1` this is a single TSP (or, for open
/// routes, a shortest Hamiltonian path from the start).
///
/// ```
/// use multigoal_core::order::allocate::{allocate, AllocateSettings};
/// // Two robots at 0 and 10 on a line, goals at 1, 2, 8 and 9: each robot sweeps its side
/// // outwards and stops there (open routes).
/// let xs: [f64; 6] = [0.0, 10.0, 1.0, 2.0, 8.0, 9.0];
/// let d: Vec<f64> = (0..36).map(|k| (xs[k / 6] - xs[k % 6]).abs()).collect();
/// let settings = AllocateSettings { open: true, ..AllocateSettings::default() };
/// let a = allocate(&d, 2, 4, &settings).unwrap();
/// assert_eq!(a.routes, vec![vec![0, 1], vec![3, 2]]);
/// assert_eq!((a.makespan, a.sum), (2.0, 4.0));
/// ```
///
/// # Errors
/// [`PlanError::InvalidParameter`] for invalid settings, for goals without robots (`robots`),
/// or when `d` is not an `(m + n)` x `(m + n)` symmetric matrix of finite, non-negative
/// entries (`distances`).
pub fn allocate(d: &[f64], m: usize, n: usize, settings: &AllocateSettings) -> Result<Allocation> {
    settings.validate()?;
    if m == 0 && n > 0 {
        return Err(PlanError::InvalidParameter {
            name: "robots",
            message: format!("no robot for {n} goal(s) (need at least one start)"),
        });
    }
    let max_d = check_matrix(d, m, n)?;
    let start = Instant::now();
    let inst = Instance::new(d, m, n, settings, max_d, start);
    let mut st = inst.construct();
    if n == 0 {
        return Ok(inst.finish(st));
    }
    inst.deep_polish_all(&mut st)?;
    if m > 1 {
        inst.local_search(&mut st, (0..n).collect());
        let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
        let mut best = st.clone();
        let mut best_key = inst.key(&best.lengths);
        for round in 0..settings.rounds {
            if inst.timed_out() {
                break;
            }
            let mut cand = st.clone();
            let touched = inst.ruin_recreate(&mut cand, &mut rng);
            inst.local_search(&mut cand, touched);
            let key = inst.key(&cand.lengths);
            // Record-to-record travel: accept within a shrinking threshold above the best.
            let threshold = THRESHOLD * (1.0 - round as f64 / settings.rounds as f64) * best_key.0;
            if inst.better(key, best_key) {
                best = cand.clone();
                best_key = key;
                st = cand;
            } else if key.0 <= best_key.0 + threshold {
                st = cand;
            }
        }
        st = best;
        // The routes as the rounds left them were only ordered by 2-opt and Or-opt.
        for _ in 0..3 {
            if !inst.deep_polish_all(&mut st)? || inst.timed_out() {
                break;
            }
            inst.local_search(&mut st, (0..n).collect());
        }
    }
    Ok(inst.finish(st))
}

/// Checks the matrix; returns its largest entry.
fn check_matrix(d: &[f64], m: usize, n: usize) -> Result<f64> {
    let size = m + n;
    let bad = |message: String| Err(PlanError::InvalidParameter { name: "distances", message });
    if size.checked_mul(size) != Some(d.len()) {
        return bad(format!("matrix has {} entries, expected {size} x {size} ({m} starts + {n} goals)", d.len()));
    }
    let node = |i: usize| if i < m { format!("start {i}") } else { format!("goal {}", i - m) };
    let mut max_d = 0.0f64;
    for (k, &v) in d.iter().enumerate() {
        if !v.is_finite() {
            return bad(format!("distance from {} to {} is not finite ({v})", node(k / size), node(k % size)));
        }
        if v < 0.0 {
            return bad(format!("distance from {} to {} is negative ({v})", node(k / size), node(k % size)));
        }
        max_d = max_d.max(v);
    }
    for i in 0..size {
        for j in i + 1..size {
            let (a, b) = (d[i * size + j], d[j * size + i]);
            if (a - b).abs() > 1e-9 * max_d {
                return bad(format!(
                    "matrix is not symmetric: distance from {} to {} is {a}, back {b}",
                    node(i),
                    node(j)
                ));
            }
        }
    }
    Ok(max_d)
}

/// Objective value compared lexicographically: (primary, tie-break).
type Key = (f64, f64);

/// An allocation under construction.
#[derive(Debug, Clone)]
struct State {
    routes: Vec<Vec<usize>>,
    lengths: Vec<f64>,
    /// Route of every goal.
    owner: Vec<usize>,
}

/// A move found by [`Instance::improve_sequence_near`] for the goal at position `p`.
#[derive(Debug, Clone, Copy)]
enum NearMove {
    /// New edges (a, c) and (b, d): b and d follow a and c (`forward`) or precede them.
    TwoOpt { forward: bool, q: usize },
    /// The segment `lo..=hi` (one end a) goes next to c at `q`, after it or before it.
    OrOpt { lo: usize, hi: usize, q: usize, after: bool, a_at_lo: bool },
}

impl State {
    /// The goals of route `r` if it is short (up to [`FULL_GOALS`]), else none: after a
    /// change of a long route the local search only restarts near the goals that moved.
    fn short(&self, r: usize) -> &[usize] {
        let goals = &self.routes[r];
        if goals.len() <= FULL_GOALS {
            goals
        } else {
            &[]
        }
    }
}

/// The three longest routes (length, robot), longest first; missing ones are (0, END).
type Top = [(f64, usize); 3];

/// The problem and its candidate lists.
struct Instance<'a> {
    d: &'a [f64],
    size: usize,
    m: usize,
    n: usize,
    open: bool,
    objective: Objective,
    max_d: f64,
    /// Smallest change of a length that counts, so that rounding noise cannot cycle.
    eps: f64,
    /// The nearest other goals of every goal, nearest first, flat (`kg` per goal).
    near_goals: Vec<usize>,
    kg: usize,
    /// The nearest starts of every goal, flat (`ks` per goal).
    near_starts: Vec<usize>,
    ks: usize,
    settings: AllocateSettings,
    start: Instant,
    limit: Duration,
}

impl<'a> Instance<'a> {
    fn new(d: &'a [f64], m: usize, n: usize, settings: &AllocateSettings, max_d: f64, start: Instant) -> Self {
        let size = m + n;
        let kg = NEAR_GOALS.min(n.saturating_sub(1));
        let ks = NEAR_STARTS.min(m);
        let mut near_goals = Vec::with_capacity(n * kg);
        let mut near_starts = Vec::with_capacity(n * ks);
        let mut others: Vec<usize> = Vec::with_capacity(size);
        for g in 0..n {
            let row = &d[(m + g) * size..(m + g + 1) * size];
            let by_distance = |a: &usize, b: &usize| row[*a].total_cmp(&row[*b]).then(a.cmp(b));
            for (range, k, out) in [(m..size, kg, &mut near_goals), (0..m, ks, &mut near_starts)] {
                others.clear();
                others.extend(range.filter(|&j| j != m + g));
                if k < others.len() {
                    others.select_nth_unstable_by(k, by_distance);
                    others.truncate(k);
                }
                others.sort_unstable_by(by_distance);
                out.extend(others.iter().map(|&j| if j >= m { j - m } else { j }));
            }
        }
        Self {
            d,
            size,
            m,
            n,
            open: settings.open,
            objective: settings.objective,
            max_d,
            eps: 1e-10 * max_d.max(f64::MIN_POSITIVE),
            near_goals,
            kg,
            near_starts,
            ks,
            settings: *settings,
            start,
            limit: Duration::try_from_secs_f64(settings.time_limit_ms / 1000.0).unwrap_or(Duration::MAX),
        }
    }

    fn timed_out(&self) -> bool {
        self.start.elapsed() >= self.limit
    }

    /// Distance between two nodes; [`END`] is at distance 0 from everything.
    fn dist(&self, a: usize, b: usize) -> f64 {
        if a == END || b == END {
            0.0
        } else {
            self.d[a * self.size + b]
        }
    }

    /// Where route `r` ends after its last goal.
    fn tail(&self, r: usize) -> usize {
        if self.open {
            END
        } else {
            r
        }
    }

    /// Length of robot `r`'s route through `goals`.
    fn length(&self, r: usize, goals: &[usize]) -> f64 {
        if goals.is_empty() {
            return 0.0;
        }
        let mut prev = r;
        let mut total = 0.0;
        for &g in goals {
            total += self.dist(prev, self.m + g);
            prev = self.m + g;
        }
        total + self.dist(prev, self.tail(r))
    }

    /// Length of route `r` (currently `len` long) once its goal at index `i` is left out.
    fn without(&self, r: usize, goals: &[usize], len: f64, i: usize) -> f64 {
        if goals.len() == 1 {
            return 0.0;
        }
        let node = self.m + goals[i];
        let prev = if i == 0 { r } else { self.m + goals[i - 1] };
        let next = if i + 1 == goals.len() { self.tail(r) } else { self.m + goals[i + 1] };
        len - self.dist(prev, node) - self.dist(node, next) + self.dist(prev, next)
    }

    /// Cheapest insertion of goal `x` into route `r` (its goals with index `skip` left out):
    /// the increase of the length and the position in the (reduced) list.
    fn best_insertion(&self, r: usize, goals: &[usize], skip: Option<usize>, x: usize) -> (f64, usize) {
        let xn = self.m + x;
        let (mut prev, mut pos, mut any) = (r, 0, false);
        let mut best = (f64::INFINITY, 0);
        for (i, &g) in goals.iter().enumerate() {
            if Some(i) == skip {
                continue;
            }
            let node = self.m + g;
            let delta = self.dist(prev, xn) + self.dist(xn, node) - self.dist(prev, node);
            if delta < best.0 {
                best = (delta, pos);
            }
            prev = node;
            pos += 1;
            any = true;
        }
        let tail = self.tail(r);
        let closing = if any { self.dist(prev, tail) } else { 0.0 };
        let delta = self.dist(prev, xn) + self.dist(xn, tail) - closing;
        if delta < best.0 {
            best = (delta, pos);
        }
        best
    }

    fn key_of(&self, makespan: f64, sum: f64) -> Key {
        match self.objective {
            Objective::Makespan => (makespan, sum),
            Objective::Sum => (sum, makespan),
        }
    }

    fn key(&self, lengths: &[f64]) -> Key {
        self.key_of(lengths.iter().copied().fold(0.0, f64::max), lengths.iter().sum())
    }

    /// Whether `a` is clearly better than `b`.
    fn better(&self, a: Key, b: Key) -> bool {
        a.0 < b.0 - self.eps || (a.0 <= b.0 + self.eps && a.1 < b.1 - self.eps)
    }

    fn top(lengths: &[f64]) -> Top {
        let mut top = [(0.0, END); 3];
        for (r, &l) in lengths.iter().enumerate() {
            if l > top[2].0 || top[2].1 == END {
                top[2] = (l, r);
                top.sort_by(|a, b| b.0.total_cmp(&a.0).then((a.1 == END).cmp(&(b.1 == END))));
            }
        }
        top
    }

    /// The key once routes `a` and `b` have the lengths `la` and `lb`.
    fn moved_key(&self, st: &State, top: &Top, sum: f64, (a, la): (usize, f64), (b, lb): (usize, f64)) -> Key {
        let others = top.iter().find(|t| t.1 != a && t.1 != b).map_or(0.0, |t| t.0);
        let sum = sum - st.lengths[a] - st.lengths[b] + la + lb;
        self.key_of(others.max(la).max(lb), sum)
    }

    /// Best insertion of goals, farthest from every start first.
    fn construct(&self) -> State {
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
    fn insert_best(&self, st: &mut State, g: usize, mut rng: Option<&mut ChaCha8Rng>) -> usize {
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

    /// Re-orders route `r` (exactly when short, by 2-opt and Or-opt otherwise) and updates its
    /// length.
    fn polish(&self, st: &mut State, r: usize) {
        let goals = &st.routes[r];
        if goals.len() >= 2 {
            let current = self.length(r, goals);
            if goals.len() <= EXACT_GOALS {
                let (len, order) = self.exact(r, goals);
                if len < current - self.eps {
                    st.routes[r] = order;
                }
            } else {
                let mut seq = Vec::with_capacity(goals.len() + 2);
                seq.push(r);
                seq.extend(goals.iter().map(|&g| self.m + g));
                seq.push(self.tail(r));
                if goals.len() <= FULL_GOALS {
                    self.improve_sequence(&mut seq);
                } else {
                    self.improve_sequence_near(&mut seq);
                }
                st.routes[r] = seq[1..seq.len() - 1].iter().map(|&v| v - self.m).collect();
            }
        }
        st.lengths[r] = self.length(r, &st.routes[r]);
    }

    /// The shortest order of `goals` for robot `r` by the Held-Karp recursion (at most
    /// [`EXACT_GOALS`] goals); ties go to the lower index.
    fn exact(&self, r: usize, goals: &[usize]) -> (f64, Vec<usize>) {
        let k = goals.len();
        let node = |j: usize| self.m + goals[j];
        let full = (1usize << k) - 1;
        let mut cost = vec![f64::INFINITY; (full + 1) * k];
        let mut parent = vec![usize::MAX; (full + 1) * k];
        for j in 0..k {
            cost[(1 << j) * k + j] = self.dist(r, node(j));
        }
        for mask in 1..=full {
            for j in 0..k {
                let c = cost[mask * k + j];
                if mask & (1 << j) == 0 || !c.is_finite() {
                    continue;
                }
                for t in 0..k {
                    if mask & (1 << t) != 0 {
                        continue;
                    }
                    let next = (mask | (1 << t)) * k + t;
                    let v = c + self.dist(node(j), node(t));
                    if v < cost[next] {
                        cost[next] = v;
                        parent[next] = j;
                    }
                }
            }
        }
        let tail = self.tail(r);
        let (mut best, mut last) = (f64::INFINITY, 0);
        for j in 0..k {
            let c = cost[full * k + j] + self.dist(node(j), tail);
            if c < best {
                best = c;
                last = j;
            }
        }
        let mut order = Vec::with_capacity(k);
        let (mut mask, mut j) = (full, last);
        loop {
            order.push(goals[j]);
            let p = parent[mask * k + j];
            mask ^= 1 << j;
            if p == usize::MAX {
                break;
            }
            j = p;
        }
        order.reverse();
        (best, order)
    }

    /// 2-opt and Or-opt (segments of up to [`MAX_OR_SEGMENT`] goals, either orientation) on
    /// `seq` = start, goals, tail, until no move shortens it by more than `eps`.
    fn improve_sequence(&self, seq: &mut Vec<usize>) {
        let k = seq.len() - 2;
        let dd = |a: usize, b: usize| self.dist(a, b);
        let mut segment = Vec::with_capacity(MAX_OR_SEGMENT);
        loop {
            let mut improved = false;
            for i in 1..k {
                for j in i + 1..=k {
                    let delta = dd(seq[i - 1], seq[j]) + dd(seq[i], seq[j + 1])
                        - dd(seq[i - 1], seq[i])
                        - dd(seq[j], seq[j + 1]);
                    if delta < -self.eps {
                        seq[i..=j].reverse();
                        improved = true;
                    }
                }
            }
            for len in 1..=MAX_OR_SEGMENT.min(k - 1) {
                let mut i = 1;
                while i + len - 1 <= k {
                    let e = i + len - 1;
                    let removed = dd(seq[i - 1], seq[i]) + dd(seq[e], seq[e + 1]) - dd(seq[i - 1], seq[e + 1]);
                    let mut best: Option<(f64, usize, bool)> = None;
                    let mut best_gain = self.eps;
                    for j in (0..i.saturating_sub(1)).chain(e + 1..=k) {
                        let base = dd(seq[j], seq[j + 1]);
                        let forward = dd(seq[j], seq[i]) + dd(seq[e], seq[j + 1]) - base;
                        let backward = dd(seq[j], seq[e]) + dd(seq[i], seq[j + 1]) - base;
                        let (add, rev) = if backward < forward { (backward, true) } else { (forward, false) };
                        if removed - add > best_gain {
                            best_gain = removed - add;
                            best = Some((best_gain, j, rev));
                        }
                    }
                    if let Some((_, j, rev)) = best {
                        segment.clear();
                        segment.extend(seq.drain(i..=e));
                        if rev {
                            segment.reverse();
                        }
                        let at = if j < i { j + 1 } else { j + 1 - len };
                        seq.splice(at..at, segment.iter().copied());
                        improved = true;
                    }
                    i += 1;
                }
            }
            if !improved {
                break;
            }
        }
    }

    /// 2-opt and Or-opt as in [`Self::improve_sequence`], but only moves that put a goal next
    /// to one of its nearest goals (of the same route): O(k K) per pass instead of O(k^2).
    fn improve_sequence_near(&self, seq: &mut Vec<usize>) {
        let k = seq.len() - 2;
        let m = self.m;
        let mut pos = vec![usize::MAX; self.n];
        for (i, &v) in seq.iter().enumerate().take(k + 1).skip(1) {
            pos[v - m] = i;
        }
        let mut segment: Vec<usize> = Vec::with_capacity(MAX_OR_SEGMENT);
        loop {
            let mut improved = false;
            for p in 1..=k {
                let (from, to) = match self.best_near_move(seq, &pos, p) {
                    None => continue,
                    Some(NearMove::TwoOpt { forward, q }) => {
                        let (i, j) = match (forward, q > p) {
                            (true, true) => (p + 1, q),
                            (true, false) => (q + 1, p),
                            (false, false) => (q, p - 1),
                            (false, true) => (p, q - 1),
                        };
                        seq[i..=j].reverse();
                        (i, j)
                    }
                    Some(NearMove::OrOpt { lo, hi, q, after, a_at_lo }) => {
                        segment.clear();
                        segment.extend(seq.drain(lo..=hi));
                        // Next to c the segment shows its end a: first when inserted after c,
                        // last when inserted before it.
                        if after != a_at_lo {
                            segment.reverse();
                        }
                        let mut at = if after { q + 1 } else { q };
                        if at > hi {
                            at -= hi + 1 - lo;
                        }
                        seq.splice(at..at, segment.iter().copied());
                        (lo.min(at), (hi.max(at + hi - lo)).min(k))
                    }
                };
                for i in from..=to {
                    pos[seq[i] - m] = i;
                }
                improved = true;
            }
            if !improved {
                break;
            }
        }
    }

    /// The best improving move of [`Self::improve_sequence_near`] that puts the goal a at
    /// position `p` of `seq` next to one of its nearest goals; `pos` is the position of every
    /// goal of the route (`usize::MAX` for the others).
    fn best_near_move(&self, seq: &[usize], pos: &[usize], p: usize) -> Option<NearMove> {
        let k = seq.len() - 2;
        let dd = |a: usize, b: usize| self.dist(a, b);
        let a = seq[p];
        let near = &self.near_goals[(a - self.m) * self.kg..(a - self.m + 1) * self.kg];
        let mut best_gain = self.eps;
        let mut best: Option<NearMove> = None;
        for forward in [true, false] {
            let pb = if forward { p + 1 } else { p - 1 };
            let d_ab = dd(a, seq[pb]);
            for &cg in near {
                let q = pos[cg];
                if q == usize::MAX {
                    continue;
                }
                let g1 = d_ab - dd(a, seq[q]);
                if g1 <= self.eps {
                    break;
                }
                let qd = if forward { q + 1 } else { q - 1 };
                if q == pb || qd == p {
                    continue;
                }
                let gain = g1 + dd(seq[q], seq[qd]) - dd(seq[pb], seq[qd]);
                if gain > best_gain {
                    best_gain = gain;
                    best = Some(NearMove::TwoOpt { forward, q });
                }
            }
        }
        for len in 1..=MAX_OR_SEGMENT.min(k - 1) {
            for forward in [true, false] {
                if len == 1 && !forward {
                    continue;
                }
                let (lo, hi) = if forward { (p, p + len - 1) } else { (p + 1 - len.min(p), p) };
                if hi > k || hi + 1 - lo != len {
                    continue;
                }
                let (prev, next) = (seq[lo - 1], seq[hi + 1]);
                let other = if seq[lo] == a { seq[hi] } else { seq[lo] };
                let removed = dd(prev, seq[lo]) + dd(seq[hi], next) - dd(prev, next);
                if removed <= best_gain {
                    continue;
                }
                for &cg in near {
                    let q = pos[cg];
                    if q == usize::MAX {
                        continue;
                    }
                    let d_ca = dd(seq[q], a);
                    if d_ca >= removed {
                        break;
                    }
                    if (lo..=hi).contains(&q) {
                        continue;
                    }
                    for qy in [q - 1, q + 1] {
                        if (lo..=hi).contains(&qy) {
                            continue;
                        }
                        let gain = removed - d_ca - dd(other, seq[qy]) + dd(seq[q], seq[qy]);
                        if gain > best_gain {
                            best_gain = gain;
                            best = Some(NearMove::OrOpt { lo, hi, q, after: qy == q + 1, a_at_lo: seq[lo] == a });
                        }
                    }
                }
            }
        }
        best
    }

    /// Orders every route of more than [`EXACT_GOALS`] goals by [`improve_tour`], keeping the
    /// shorter order; returns whether any route got shorter.
    fn deep_polish_all(&self, st: &mut State) -> Result<bool> {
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
    fn deep(&self, r: usize, goals: &[usize]) -> Result<Option<Vec<usize>>> {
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
        let tour = improve_tour(&sub, size, &ls)?;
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

    /// Routes a goal may move to: those of its nearest goals and nearest starts.
    fn candidate_routes(&self, st: &State, g: usize, out: &mut Vec<usize>) {
        out.clear();
        let goals = self.near_goals[g * self.kg..(g + 1) * self.kg].iter().map(|&h| st.owner[h]);
        for r in goals.chain(self.near_starts[g * self.ks..(g + 1) * self.ks].iter().copied()) {
            if r != st.owner[g] && !out.contains(&r) {
                out.push(r);
            }
        }
    }

    /// Moves goal `g` to its best place in another route if that improves the objective;
    /// returns the routes touched.
    fn try_relocate(&self, st: &mut State, g: usize, routes: &mut Vec<usize>) -> Option<(usize, usize)> {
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
    fn try_swap(&self, st: &mut State, g: usize) -> Option<(usize, usize)> {
        let a = st.owner[g];
        let i = st.routes[a].iter().position(|&x| x == g)?;
        let la = self.without(a, &st.routes[a], st.lengths[a], i);
        let (top, sum) = (Self::top(&st.lengths), st.lengths.iter().sum::<f64>());
        let mut best_key = self.key(&st.lengths);
        let mut best = None;
        for &h in &self.near_goals[g * self.kg..(g + 1) * self.kg] {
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
    fn local_search(&self, st: &mut State, initial: Vec<usize>) {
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
            if steps % 64 == 0 && self.timed_out() {
                break;
            }
            let Some((a, b)) = self.try_relocate(st, g, &mut routes).or_else(|| self.try_swap(st, g)) else {
                continue;
            };
            let near = &self.near_goals[g * self.kg..(g + 1) * self.kg];
            let (ra, rb) = (st.short(a), st.short(b));
            for &y in ra.iter().chain(rb).chain(near).chain(std::iter::once(&g)) {
                if !queued[y] {
                    queued[y] = true;
                    queue.push_back(y);
                }
            }
        }
    }

    /// Removes a random goal and some of its nearest goals and inserts them again; returns the
    /// goals to start the local search from.
    fn ruin_recreate(&self, st: &mut State, rng: &mut ChaCha8Rng) -> Vec<usize> {
        let max_q = (self.n / 5 + 3).max(self.n.min(8)).min(self.kg + 1).min(self.n);
        let q = rng.random_range(1..=max_q);
        let longest = Self::top(&st.lengths)[0].1;
        let seed = if self.objective == Objective::Makespan
            && longest != END
            && !st.routes[longest].is_empty()
            && rng.random_bool(0.5)
        {
            st.routes[longest][rng.random_range(0..st.routes[longest].len())]
        } else {
            rng.random_range(0..self.n)
        };
        let whole = &st.routes[st.owner[seed]];
        let mut removed = if whole.len() <= 2 * max_q && rng.random_bool(WHOLE_ROUTE) {
            whole.clone()
        } else {
            let mut removed = vec![seed];
            removed.extend_from_slice(&self.near_goals[seed * self.kg..seed * self.kg + q - 1]);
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
        if rng.random_bool(0.5) {
            for i in (1..removed.len()).rev() {
                removed.swap(i, rng.random_range(0..=i));
            }
        } else {
            let far = |g: usize| self.dist(self.near_starts[g * self.ks], self.m + g);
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
        let near = removed
            .iter()
            .filter(|&&g| st.routes[st.owner[g]].len() > FULL_GOALS)
            .flat_map(|&g| &self.near_goals[g * self.kg..(g + 1) * self.kg]);
        let mut start: Vec<usize> = touched.iter().flat_map(|&r| st.short(r)).chain(near).copied().collect();
        start.extend_from_slice(&removed);
        start.sort_unstable();
        start.dedup();
        start
    }

    fn finish(&self, st: State) -> Allocation {
        let lengths: Vec<f64> = (0..self.m).map(|r| self.length(r, &st.routes[r])).collect();
        let makespan = lengths.iter().copied().fold(0.0, f64::max);
        let sum = lengths.iter().sum();
        Allocation { routes: st.routes, lengths, makespan, sum }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::order::held_karp::held_karp;

    /// Starts then goals, uniform in a `side` x `side` square.
    fn random_instance(m: usize, n: usize, side: f64, rng: &mut ChaCha8Rng) -> Vec<(f64, f64)> {
        (0..m + n).map(|_| (rng.random_range(0.0..side), rng.random_range(0.0..side))).collect()
    }

    fn euclidean(pts: &[(f64, f64)]) -> Vec<f64> {
        let n = pts.len();
        (0..n * n).map(|k| (pts[k / n].0 - pts[k % n].0).hypot(pts[k / n].1 - pts[k % n].1)).collect()
    }

    fn route_length(d: &[f64], m: usize, n: usize, r: usize, goals: &[usize], open: bool) -> f64 {
        let size = m + n;
        if goals.is_empty() {
            return 0.0;
        }
        let mut prev = r;
        let mut total = 0.0;
        for &g in goals {
            total += d[prev * size + m + g];
            prev = m + g;
        }
        if !open {
            total += d[prev * size + r];
        }
        total
    }

    /// Every goal exactly once, and the reported lengths match the matrix.
    fn check(a: &Allocation, d: &[f64], m: usize, n: usize, open: bool) {
        assert_eq!(a.routes.len(), m);
        assert_eq!(a.lengths.len(), m);
        let mut seen = vec![0; n];
        for route in &a.routes {
            for &g in route {
                seen[g] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c == 1), "{seen:?}");
        let lengths: Vec<f64> = (0..m).map(|r| route_length(d, m, n, r, &a.routes[r], open)).collect();
        for (x, y) in lengths.iter().zip(&a.lengths) {
            assert!((x - y).abs() <= 1e-9 * (1.0 + x), "{lengths:?} vs {:?}", a.lengths);
        }
        let makespan = lengths.iter().copied().fold(0.0, f64::max);
        let sum: f64 = lengths.iter().sum();
        assert!((makespan - a.makespan).abs() <= 1e-9 * (1.0 + makespan));
        assert!((sum - a.sum).abs() <= 1e-9 * (1.0 + sum));
    }

    fn settings(objective: Objective, open: bool, seed: u64) -> AllocateSettings {
        AllocateSettings { objective, open, seed, time_limit_ms: 60_000.0, ..AllocateSettings::default() }
    }

    /// The optimal key by enumerating every assignment and every order per robot.
    fn brute_force(d: &[f64], m: usize, n: usize, open: bool, objective: Objective) -> Key {
        fn best_order(d: &[f64], m: usize, n: usize, r: usize, open: bool, rest: &mut [usize], k: usize) -> f64 {
            if k == rest.len() {
                return route_length(d, m, n, r, rest, open);
            }
            let mut best = f64::INFINITY;
            for i in k..rest.len() {
                rest.swap(k, i);
                best = best.min(best_order(d, m, n, r, open, rest, k + 1));
                rest.swap(k, i);
            }
            best
        }
        // Shortest route of every robot over every subset of goals.
        let mut table = vec![0.0; m << n];
        for r in 0..m {
            for mask in 0..1usize << n {
                let mut goals: Vec<usize> = (0..n).filter(|&g| mask & (1 << g) != 0).collect();
                table[(r << n) | mask] = best_order(d, m, n, r, open, &mut goals, 0);
            }
        }
        let mut best: Key = (f64::INFINITY, f64::INFINITY);
        for code in 0..m.pow(n as u32) {
            let mut masks = vec![0usize; m];
            let mut c = code;
            for g in 0..n {
                masks[c % m] |= 1 << g;
                c /= m;
            }
            let lengths: Vec<f64> = (0..m).map(|r| table[(r << n) | masks[r]]).collect();
            let makespan = lengths.iter().copied().fold(0.0, f64::max);
            let sum: f64 = lengths.iter().sum();
            let key = match objective {
                Objective::Makespan => (makespan, sum),
                Objective::Sum => (sum, makespan),
            };
            if key.0 < best.0 - 1e-12 || (key.0 <= best.0 + 1e-12 && key.1 < best.1) {
                best = key;
            }
        }
        best
    }

    fn primary(a: &Allocation, objective: Objective) -> f64 {
        match objective {
            Objective::Makespan => a.makespan,
            Objective::Sum => a.sum,
        }
    }

    #[test]
    fn allocate_matches_brute_force_on_tiny_instances() {
        for objective in [Objective::Makespan, Objective::Sum] {
            for open in [false, true] {
                let mut rng = ChaCha8Rng::seed_from_u64(11 + u64::from(open));
                let (mut exact, mut worst) = (0, 0.0f64);
                let trials = 40;
                for t in 0..trials {
                    let m = 2 + t % 2;
                    let n = 3 + (t / 2) % 4;
                    let pts = random_instance(m, n, 100.0, &mut rng);
                    let d = euclidean(&pts);
                    let a = allocate(&d, m, n, &settings(objective, open, t as u64)).unwrap();
                    check(&a, &d, m, n, open);
                    let opt = brute_force(&d, m, n, open, objective);
                    let got = primary(&a, objective);
                    assert!(got >= opt.0 - 1e-9, "below the optimum?");
                    if got <= opt.0 + 1e-9 {
                        exact += 1;
                    }
                    worst = worst.max(got / opt.0 - 1.0);
                }
                let case = format!("{} open={open}", objective.name());
                assert!(exact * 100 >= trials * 95, "{case}: optimum on {exact}/{trials}");
                assert!(worst <= 0.05, "{case}: worst gap {worst}");
            }
        }
    }

    #[test]
    fn objectives_trade_off_on_tiny_instances() {
        // Each objective is at least as good as the other on its own measure.
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        for t in 0..30 {
            let (m, n) = (2 + t % 2, 4 + t % 3);
            let d = euclidean(&random_instance(m, n, 100.0, &mut rng));
            for open in [false, true] {
                let mk = allocate(&d, m, n, &settings(Objective::Makespan, open, 1)).unwrap();
                let sm = allocate(&d, m, n, &settings(Objective::Sum, open, 1)).unwrap();
                assert!(mk.makespan <= sm.makespan + 1e-9, "trial {t}: {} vs {}", mk.makespan, sm.makespan);
                assert!(sm.sum <= mk.sum + 1e-9, "trial {t}: {} vs {}", sm.sum, mk.sum);
            }
        }
    }

    #[test]
    fn larger_instances_are_valid_and_trade_off() {
        let mut rng = ChaCha8Rng::seed_from_u64(31);
        for (m, n) in [(3, 30), (5, 60), (10, 100), (2, 40), (2, 150)] {
            let d = euclidean(&random_instance(m, n, 256.0, &mut rng));
            for open in [false, true] {
                let mk = allocate(&d, m, n, &settings(Objective::Makespan, open, 2)).unwrap();
                let sm = allocate(&d, m, n, &settings(Objective::Sum, open, 2)).unwrap();
                check(&mk, &d, m, n, open);
                check(&sm, &d, m, n, open);
                // A heuristic: allow a tiny tolerance.
                assert!(mk.makespan <= sm.makespan * 1.001, "m {m} n {n}: {} vs {}", mk.makespan, sm.makespan);
                assert!(sm.sum <= mk.sum * 1.001, "m {m} n {n}: {} vs {}", sm.sum, mk.sum);
            }
        }
    }

    #[test]
    fn two_clusters_split_by_cluster() {
        // Robots at (0, 0) and (100, 0), five goals around each, listed interleaved.
        let mut pts = vec![(0.0, 0.0), (100.0, 0.0)];
        let offsets = [(3.0, 1.0), (-2.0, 4.0), (1.0, -3.0), (4.0, 4.0), (-3.0, -2.0)];
        for &(dx, dy) in &offsets {
            pts.push((dx, dy));
            pts.push((100.0 - dx, dy));
        }
        let d = euclidean(&pts);
        for objective in [Objective::Makespan, Objective::Sum] {
            for open in [false, true] {
                let a = allocate(&d, 2, 10, &settings(objective, open, 0)).unwrap();
                check(&a, &d, 2, 10, open);
                let mut left = a.routes[0].clone();
                let mut right = a.routes[1].clone();
                left.sort_unstable();
                right.sort_unstable();
                assert_eq!(left, vec![0, 2, 4, 6, 8], "{objective:?} open={open}");
                assert_eq!(right, vec![1, 3, 5, 7, 9], "{objective:?} open={open}");
                assert!((a.lengths[0] - a.lengths[1]).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn one_robot_is_a_tsp() {
        let mut rng = ChaCha8Rng::seed_from_u64(41);
        for n in [1, 2, 5, 8, 12, 40, 100] {
            let d = euclidean(&random_instance(1, n, 100.0, &mut rng));
            let s = settings(Objective::Makespan, false, 0);
            let a = allocate(&d, 1, n, &s).unwrap();
            check(&a, &d, 1, n, false);
            let tour = if n < 15 {
                held_karp(&d, n + 1, 15).unwrap()
            } else {
                improve_tour(&d, n + 1, &s.local_search).unwrap()
            };
            let tsp = crate::order::tour_length(&tour, |x, y| d[x * (n + 1) + y]);
            assert!(a.sum <= tsp + 1e-9, "n = {n}: {} vs {tsp}", a.sum);
            if n < 15 {
                assert!((a.sum - tsp).abs() < 1e-9, "n = {n}: {} vs {tsp}", a.sum);
            }
        }
    }

    #[test]
    fn one_robot_open_is_the_shortest_path_from_the_start() {
        // Exact open paths from held_karp on the matrix with a free return to the start; sizes
        // above EXACT_GOALS go through improve_tour with the dummy node.
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        for n in [3, 7, 10, 12, 14] {
            let size = n + 1;
            let d = euclidean(&random_instance(1, n, 100.0, &mut rng));
            let a = allocate(&d, 1, n, &settings(Objective::Sum, true, 0)).unwrap();
            check(&a, &d, 1, n, true);
            let mut free_return = d.clone();
            for i in 0..size {
                free_return[i * size] = 0.0;
            }
            let tour = held_karp(&free_return, size, 15).unwrap();
            let opt = crate::order::tour_length(&tour, |x, y| free_return[x * size + y]);
            assert!((a.sum - opt).abs() < 1e-9, "n = {n}: {} vs {opt}", a.sum);
        }
    }

    #[test]
    fn dummy_node_turns_the_tour_into_an_open_path() {
        // Goals on a line to one side of the start: the open route sweeps outwards.
        let xs: Vec<f64> = std::iter::once(0.0).chain((1..=20).map(|i| f64::from((i * 7) % 20 + 1))).collect();
        let size = xs.len();
        let d: Vec<f64> = (0..size * size).map(|k| (xs[k / size] - xs[k % size]).abs()).collect();
        let inst = Instance::new(&d, 1, 20, &settings(Objective::Sum, true, 0), 20.0, Instant::now());
        let goals: Vec<usize> = (0..20).collect();
        let order = inst.deep(0, &goals).unwrap().unwrap();
        assert!((inst.length(0, &order) - 20.0).abs() < 1e-9, "{order:?}");
    }

    #[test]
    fn improve_sequence_never_lengthens() {
        let mut rng = ChaCha8Rng::seed_from_u64(43);
        for open in [false, true] {
            let (m, n) = (2, 30);
            let d = euclidean(&random_instance(m, n, 100.0, &mut rng));
            let inst = Instance::new(&d, m, n, &settings(Objective::Sum, open, 0), 200.0, Instant::now());
            let goals: Vec<usize> = (0..n).collect();
            let mut seq: Vec<usize> = std::iter::once(1).chain(goals.iter().map(|&g| m + g)).collect();
            seq.push(inst.tail(1));
            inst.improve_sequence(&mut seq);
            let order: Vec<usize> = seq[1..=n].iter().map(|&v| v - m).collect();
            let mut sorted = order.clone();
            sorted.sort_unstable();
            assert_eq!(sorted, goals);
            assert_eq!(*seq.last().unwrap(), inst.tail(1));
            assert!(inst.length(1, &order) < 0.5 * inst.length(1, &goals));
        }
    }

    #[test]
    fn near_moves_keep_long_routes_consistent() {
        let mut rng = ChaCha8Rng::seed_from_u64(46);
        for open in [false, true] {
            let (m, n) = (2, 150);
            let d = euclidean(&random_instance(m, n, 100.0, &mut rng));
            let max_d = d.iter().copied().fold(0.0, f64::max);
            let inst = Instance::new(&d, m, n, &settings(Objective::Sum, open, 0), max_d, Instant::now());
            let mut goals: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                goals.swap(i, rng.random_range(0..=i));
            }
            let sequence = |goals: &[usize]| -> Vec<usize> {
                std::iter::once(0).chain(goals.iter().map(|&g| m + g)).chain(std::iter::once(inst.tail(0))).collect()
            };
            let (mut near, mut full) = (sequence(&goals), sequence(&goals));
            inst.improve_sequence_near(&mut near);
            inst.improve_sequence(&mut full);
            let mut lengths = Vec::new();
            for seq in [&near, &full] {
                assert_eq!((seq[0], seq[n + 1]), (0, inst.tail(0)));
                let order: Vec<usize> = seq[1..=n].iter().map(|&v| v - m).collect();
                let mut sorted = order.clone();
                sorted.sort_unstable();
                assert_eq!(sorted, (0..n).collect::<Vec<_>>());
                lengths.push(inst.length(0, &order));
            }
            let before = inst.length(0, &goals);
            assert!(lengths[0] < 0.2 * before, "open={open}: {lengths:?} from {before}");
            assert!(lengths[0] < 1.15 * lengths[1], "open={open}: near {} vs full {}", lengths[0], lengths[1]);
        }
    }

    #[test]
    fn degenerate_sizes() {
        // No goals: empty routes.
        let d = vec![0.0, 3.0, 3.0, 0.0];
        let a = allocate(&d, 2, 0, &AllocateSettings::default()).unwrap();
        assert_eq!(a.routes, vec![Vec::<usize>::new(), Vec::new()]);
        assert_eq!((a.makespan, a.sum), (0.0, 0.0));
        let a = allocate(&[], 0, 0, &AllocateSettings::default()).unwrap();
        assert!(a.routes.is_empty());
        // More robots than goals, all goals in one place.
        let mut rng = ChaCha8Rng::seed_from_u64(44);
        let d = euclidean(&random_instance(6, 3, 50.0, &mut rng));
        for objective in [Objective::Makespan, Objective::Sum] {
            let a = allocate(&d, 6, 3, &settings(objective, false, 0)).unwrap();
            check(&a, &d, 6, 3, false);
        }
        let zero = vec![0.0; 64];
        let a = allocate(&zero, 3, 5, &AllocateSettings::default()).unwrap();
        check(&a, &zero, 3, 5, false);
        assert_eq!(a.makespan, 0.0);
    }

    #[test]
    fn same_seed_same_allocation() {
        let mut rng = ChaCha8Rng::seed_from_u64(45);
        let (m, n) = (6, 80);
        let d = euclidean(&random_instance(m, n, 256.0, &mut rng));
        for objective in [Objective::Makespan, Objective::Sum] {
            let s = settings(objective, false, 7);
            let first = allocate(&d, m, n, &s).unwrap();
            assert_eq!(first, allocate(&d, m, n, &s).unwrap());
        }
    }

    #[test]
    fn bad_inputs_are_refused() {
        let s = AllocateSettings::default();
        let invalid = |r: Result<Allocation>, want: &str| match r {
            Err(PlanError::InvalidParameter { name, .. }) => assert_eq!(name, want),
            other => panic!("expected {want} error, got {other:?}"),
        };
        invalid(allocate(&[0.0; 4], 0, 2, &s), "robots");
        invalid(allocate(&[0.0; 8], 1, 2, &s), "distances");
        let mut d = vec![1.0; 9];
        d[5] = f64::NAN;
        invalid(allocate(&d, 1, 2, &s), "distances");
        d[5] = -1.0;
        invalid(allocate(&d, 1, 2, &s), "distances");
        d[5] = f64::INFINITY;
        invalid(allocate(&d, 1, 2, &s), "distances");
        d[5] = 2.0;
        match allocate(&d, 1, 2, &s) {
            Err(PlanError::InvalidParameter { name, message }) => {
                assert_eq!(name, "distances");
                assert!(message.contains("not symmetric") && message.contains("goal 0 to goal 1"), "{message}");
            }
            other => panic!("{other:?}"),
        }
        let d = vec![1.0; 9];
        invalid(allocate(&d, 1, 2, &AllocateSettings { time_limit_ms: 0.0, ..s }), "time_limit_ms");
        let ls = LocalSearchSettings { neighbours: 0, ..s.local_search };
        invalid(allocate(&d, 1, 2, &AllocateSettings { local_search: ls, ..s }), "neighbours");
    }

    #[test]
    fn objective_parse() {
        assert_eq!(Objective::parse("makespan").unwrap(), Objective::Makespan);
        assert!(Objective::parse(" Sum ").is_err(), "choices are exact, as for every option");
        for o in [Objective::Makespan, Objective::Sum] {
            assert_eq!(Objective::parse(o.name()).unwrap(), o);
        }
        match Objective::parse("max") {
            Err(PlanError::InvalidParameter { name, message }) => {
                assert_eq!(name, "objective");
                assert!(message.contains("makespan") && message.contains("sum"), "{message}");
            }
            other => panic!("{other:?}"),
        }
    }

    /// Timing of 50 robots and 200 goals. Run with
    /// `cargo test --release -p multigoal-core --lib allocate -- --ignored --nocapture`.
    #[test]
    #[ignore = "measurement"]
    #[allow(clippy::print_stdout)]
    fn timing_50_robots_200_goals() {
        let (m, n) = (50, 200);
        for objective in [Objective::Makespan, Objective::Sum] {
            for open in [false, true] {
                let mut total = 0.0;
                let mut worst = 0.0f64;
                for seed in 0..5 {
                    let mut rng = ChaCha8Rng::seed_from_u64(100 + seed);
                    let d = euclidean(&random_instance(m, n, 256.0, &mut rng));
                    let s = AllocateSettings { objective, open, seed, ..AllocateSettings::default() };
                    let t0 = Instant::now();
                    let a = allocate(&d, m, n, &s).unwrap();
                    let ms = t0.elapsed().as_secs_f64() * 1000.0;
                    check(&a, &d, m, n, open);
                    let base = AllocateSettings { rounds: 0, ..s };
                    let ls_only = allocate(&d, m, n, &base).unwrap();
                    total += ms;
                    worst = worst.max(ms);
                    println!(
                        "{} open={open} seed {seed}: {ms:.1} ms, makespan {:.2} sum {:.2} (no rounds: makespan {:.2} sum {:.2}), longest route {} goals",
                        objective.name(),
                        a.makespan,
                        a.sum,
                        ls_only.makespan,
                        ls_only.sum,
                        a.routes.iter().map(Vec::len).max().unwrap_or(0)
                    );
                }
                println!("{} open={open}: mean {:.1} ms, max {worst:.1} ms", objective.name(), total / 5.0);
            }
        }
    }
}
