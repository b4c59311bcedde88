//! Goal allocation across several robots (the multi-robot TSP): which robot visits which goals,
//! and in which order.
//!
//! Nodes `0..m` of the distance matrix are the robot starts, nodes `m..m + n` the goals. Every
//! goal goes to exactly one robot; a robot's route leaves its start, visits its goals in order
//! and either returns to the start (closed) or ends at its last goal (open). A robot without
//! goals has length 0. The objective is the longest route (makespan, ties broken by the total)
//! or the total length of all routes (sum, ties broken by the longest).
//!
//! The heuristic, seeded and deterministic (the [`Termination`] is only read to stop):
//!
//! 1. Construction by best insertion, goals farthest from every start first: each goal goes to
//!    the robot and position where the objective grows least (for the makespan: the smallest
//!    resulting makespan, then the smallest increase of the route).
//! 2. Every route is ordered as a TSP of its own: exactly (dynamic programme) up to
//!    [`EXACT_GOALS`] goals, otherwise by [`improve_tour`](crate::order::local_search::improve_tour) on its sub-matrix (an open route gets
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
//! 5. Routes longer than [`EXACT_GOALS`] goals are ordered once more by [`improve_tour`](crate::order::local_search::improve_tour), and
//!    the local search runs again if that changed anything.
//!
//! The files: `instance` (the problem, route lengths and objective keys), `construct` (best
//! insertion, ruin and recreate), `route` (the order of one route), `search` (relocate and
//! swap between routes).
//!
//! With 50 robots and 200 random goals a run of the default 500 rounds takes some 80-200 ms
//! (release build); on brute-forced instances of 2-3 robots and up to 8 goals it finds the
//! optimum nearly always.

mod construct;
mod instance;
mod route;
mod search;
#[cfg(test)]
mod tests;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::error::{PlanError, Result};
pub use crate::options::Objective;
use crate::order::allocate::instance::Instance;
use crate::order::matrix::DistanceMatrix;
use crate::settings::LocalSearchSettings;
use crate::termination::Termination;

/// Routes of up to this many goals are ordered exactly (2^7 x 7 states of the dynamic
/// programme).
pub const EXACT_GOALS: usize = 7;

/// Threshold of the acceptance at the first round, relative to the best objective value; it
/// falls linearly to 0 at the last round.
const THRESHOLD: f64 = 0.01;

/// Passes of the final polish (deep re-ordering, then local search) at most: each pass only
/// runs when the one before shortened a route, and two or three settle it.
const FINAL_PASSES: usize = 3;

/// Parameters of [`allocate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AllocateSettings {
    /// What to minimise.
    pub objective: Objective,
    /// Open routes end at their last goal; closed routes return to the start.
    pub open: bool,
    /// Seed of the ruin-and-recreate rounds.
    pub seed: u64,
    /// Wall-time budget in milliseconds, on top of the [`Termination`] of [`allocate`]; a
    /// safety stop, the result depends on it only when it binds.
    pub time_limit_ms: f64,
    /// Ruin-and-recreate rounds after the first local optimum (0: construction and local
    /// search only).
    pub rounds: usize,
    /// Settings of [`improve_tour`](crate::order::local_search::improve_tour) for routes of more than [`EXACT_GOALS`] goals, run after
    /// the construction and at the end (its seed is offset by `seed` and the robot; its own
    /// time limit applies within `time_limit_ms`).
    pub local_search: LocalSearchSettings,
}

impl Default for AllocateSettings {
    /// Makespan of closed routes, 500 rounds within 500 ms, and a light [`improve_tour`](crate::order::local_search::improve_tour)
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
                // a route is reordered after every round: a light search, not an anytime one
                stall_kicks_per_goal: 0,
                idle_restarts: 0,
                max_kicks: Some(5000),
                // light and repeated every round: a second run would double the work for little
                runs: 1,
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
/// routes, a shortest Hamiltonian path from the start). `stop`, with `settings.time_limit_ms`
/// on top, ends the search early with the best allocation found so far.
///
/// ```
/// use multigoal_core::order::allocate::{allocate, AllocateSettings};
/// use multigoal_core::termination::Termination;
/// // Two robots at 0 and 10 on a line, goals at 1, 2, 8 and 9: each robot sweeps its side
/// // outwards and stops there (open routes).
/// let xs: [f64; 6] = [0.0, 10.0, 1.0, 2.0, 8.0, 9.0];
/// let d: Vec<f64> = (0..36).map(|k| (xs[k / 6] - xs[k % 6]).abs()).collect();
/// let settings = AllocateSettings { open: true, ..AllocateSettings::default() };
/// let a = allocate(&d, 2, 4, &settings, &Termination::never()).unwrap();
/// assert_eq!(a.routes, vec![vec![0, 1], vec![3, 2]]);
/// assert_eq!((a.makespan, a.sum), (2.0, 4.0));
/// ```
///
/// # Errors
/// [`PlanError::InvalidParameter`] for invalid settings, for goals without robots (`robots`),
/// or when `d` is not an `(m + n)` x `(m + n)` symmetric matrix of finite, non-negative
/// entries (`distances`).
pub fn allocate(d: &[f64], m: usize, n: usize, settings: &AllocateSettings, stop: &Termination) -> Result<Allocation> {
    settings.validate()?;
    if m == 0 && n > 0 {
        return Err(PlanError::InvalidParameter {
            name: "robots",
            message: format!("no robot for {n} goal(s) (need at least one start)"),
        });
    }
    let d = DistanceMatrix::with_starts(d.to_vec(), m, n)?;
    let inst = Instance::new(&d, m, settings, stop.at_most_ms(settings.time_limit_ms));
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
            if inst.stopped() {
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
        for _ in 0..FINAL_PASSES {
            if !inst.deep_polish_all(&mut st)? || inst.stopped() {
                break;
            }
            inst.local_search(&mut st, (0..n).collect());
        }
    }
    Ok(inst.finish(st))
}
