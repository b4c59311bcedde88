//! The complete fallback for a group of up to [`MAX_GROUP`] robots that prioritised planning
//! cannot separate: one joint space-time A* with operator decomposition (the robots of the
//! group choose their moves one after another within a joint step, so a step branches about 9
//! ways instead of `9^k`). Every move lasts one step of sqrt 2 time units (a diagonal at speed
//! 1; straight moves are slower), is tested against the reservations of the other robots
//! (moving obstacles) and, continuously over the step, against the moves already chosen in the
//! same step. A robot that has reached all its targets may still move aside, and must be back
//! at its last target at the end.
//!
//! Once every reserved robot is parked, time no longer matters: states later than that are
//! one, so the search space is finite and an exhausted search (within its budget) means the
//! group has no plan on the grid of steps with the others as they are.

use std::collections::{BinaryHeap, HashSet};

use super::joint::Legs;
use super::reservations::{min_distance, min_separation, Reservations, Waypoint};
use super::spacetime::{merge_waits, Unplanned};
use super::task::RobotTask;
use crate::cell::{Cell, Point};
use crate::map::collision::CollisionModel;
use crate::map::grid::OccupancyGrid;
use crate::queue::MinCost;
use crate::termination::{Termination, POLL_EVERY};

/// Most robots of one joint search: the state space grows as (free cells)^k.
pub const MAX_GROUP: usize = 4;

/// Duration of one joint step: a diagonal move at speed 1, so any move fits one step.
const STEP: f64 = std::f64::consts::SQRT_2;

/// Priorities are truncated to multiples of `1 / COST_QUANTUM` steps: estimates equal up to
/// rounding pop in the order their nodes were created.
const COST_QUANTUM: f64 = 1e6;

/// A joint state: per robot its cell index and targets reached; during a step, the moves
/// chosen so far (robots `0..which`); the step (clamped past the reservations' horizon in
/// the closed set).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
struct State {
    at: [u32; MAX_GROUP],
    k: [u16; MAX_GROUP],
    next: [u32; MAX_GROUP],
    next_k: [u16; MAX_GROUP],
    which: u8,
    step: u32,
}

struct Node {
    state: State,
    parent: usize,
}

/// Steps (moves of the model, each one joint step) from every cell to `to` (`u32::MAX`
/// where it cannot be reached): the exact single-robot remainder, so the joint estimate is
/// tight when the robots do not meet.
fn steps_to(model: &CollisionModel, to: Cell) -> Vec<u32> {
    let grid = model.grid();
    let mut dist = vec![u32::MAX; grid.cell_count()];
    let start = grid.index(to);
    dist[start] = 0;
    let mut queue = std::collections::VecDeque::from([start]);
    while let Some(i) = queue.pop_front() {
        for (j, _) in model.moves_from(i) {
            if dist[j] == u32::MAX {
                dist[j] = dist[i] + 1;
                queue.push_back(j);
            }
        }
    }
    dist
}

/// Per robot of a group: the steps from each cell to its target `k`, and the steps from
/// target `k` on to the end of its tour.
struct Remaining {
    to: Vec<Vec<u32>>,
    after: Vec<f64>,
}

impl Remaining {
    fn new(model: &CollisionModel, task: &RobotTask) -> Self {
        let to: Vec<Vec<u32>> = task.targets.iter().map(|&t| steps_to(model, t)).collect();
        let grid = model.grid();
        let mut after = vec![0.0; task.targets.len()];
        for k in (0..task.targets.len().saturating_sub(1)).rev() {
            let d = to[k + 1][grid.index(task.targets[k])];
            after[k] = after[k + 1] + if d == u32::MAX { f64::INFINITY } else { f64::from(d) };
        }
        Self { to, after }
    }

    /// Steps left for a robot at cell index `c` with `k` targets reached.
    fn steps(&self, c: u32, k: usize) -> f64 {
        if k >= self.to.len() {
            return 0.0;
        }
        let d = self.to[k][c as usize];
        if d == u32::MAX {
            f64::INFINITY
        } else {
            f64::from(d) + self.after[k]
        }
    }
}

/// Targets reached after moving to `n` with `k` reached: the next one if `n` is it; a robot
/// that had finished and leaves its last target has that one to reach again.
fn advance(task: &RobotTask, k: usize, n: Cell) -> usize {
    let len = task.targets.len();
    if k < len && n == task.targets[k] {
        k + 1
    } else if k == len && len > 0 && n != task.targets[len - 1] {
        len - 1
    } else {
        k
    }
}

/// Whether two robots moving uniformly over one step stay `2 r` apart.
fn apart(a0: Point, a1: Point, b0: Point, b1: Point, radius: f64) -> bool {
    let d0 = (a0.x - b0.x, a0.y - b0.y);
    let dv = (a1.x - a0.x - (b1.x - b0.x), a1.y - a0.y - (b1.y - b0.y));
    min_distance(d0, dv, 1.0) >= min_separation(radius)
}

/// Plans the robots `group` (at most [`MAX_GROUP`], given as indices of `tasks`) together
/// among `res` (which must hold none of them; its radius is theirs). Returns their legs in
/// the order of `group`. Adds the expansions it made to `spent`.
///
/// # Errors
/// [`Unplanned::Exhausted`] when no joint plan is found within `max_expansions`,
/// [`Unplanned::Infeasible`] when the whole finite space was searched without one,
/// [`Unplanned::Stopped`] when `stop` ends the run first.
///
/// # Panics
/// If `group` is empty or larger than [`MAX_GROUP`].
pub fn plan_group(
    model: &CollisionModel,
    res: &Reservations,
    tasks: &[&RobotTask],
    max_expansions: usize,
    stop: &Termination,
    spent: &mut usize,
) -> Result<Vec<Legs>, Unplanned> {
    let n = tasks.len();
    assert!((1..=MAX_GROUP).contains(&n), "a group has 1 to {MAX_GROUP} robots");
    let grid = model.grid();
    let radius = res.radius();
    let cell = |i: u32| grid.cell(i as usize);
    // past this step every reserved robot is parked: later states are the same state
    let horizon = (res.horizon() / STEP).ceil() as u32 + 1;
    let mut start = State {
        at: [0; MAX_GROUP],
        k: [0; MAX_GROUP],
        next: [0; MAX_GROUP],
        next_k: [0; MAX_GROUP],
        which: 0,
        step: 0,
    };
    for (r, t) in tasks.iter().enumerate() {
        start.at[r] = grid.index(t.start) as u32;
    }
    let left: Vec<Remaining> = tasks.iter().map(|t| Remaining::new(model, t)).collect();
    let rem = |r: usize, c: u32, k: u16| left[r].steps(c, k as usize);
    // estimate (steps) and the sum of remaining distances (the tie-break: progress first)
    let estimate = |s: &State| {
        let (mut worst, mut sum) = (0.0_f64, 0.0);
        for r in 0..n {
            let h = if r < s.which as usize { rem(r, s.next[r], s.next_k[r]) } else { rem(r, s.at[r], s.k[r]) };
            sum += h;
            // an unmoved robot's estimate counts from the end of the step under way
            let h = if s.which > 0 && r >= s.which as usize { (h - 1.0).max(0.0) } else { h };
            worst = worst.max(h);
        }
        let g = f64::from(s.step) + if s.which > 0 { 1.0 } else { 0.0 };
        (g + worst, -sum)
    };
    let push = |open: &mut BinaryHeap<MinCost<usize>>, s: &State, id: usize| {
        let (f, tie) = estimate(s);
        open.push(MinCost { cost: ((f * COST_QUANTUM) as u64) as f64, tie, item: id });
    };
    let mut nodes = vec![Node { state: start, parent: usize::MAX }];
    let mut open = BinaryHeap::new();
    push(&mut open, &start, 0);
    let mut closed = HashSet::new();
    let mut expansions = 0usize;
    while let Some(MinCost { item: id, .. }) = open.pop() {
        let s = nodes[id].state;
        if !closed.insert(State { step: s.step.min(horizon), ..s }) {
            continue;
        }
        let t = f64::from(s.step) * STEP;
        if s.which == 0
            && (0..n).all(|r| s.k[r] as usize == tasks[r].targets.len() && res.can_park(cell(s.at[r]).centre(), t))
        {
            return Ok(legs(grid, &nodes, id, tasks));
        }
        if expansions % POLL_EVERY == 0 {
            if let Some(why) = stop.reason() {
                return Err(Unplanned::Stopped(why));
            }
        }
        expansions += 1;
        *spent += 1;
        if expansions > max_expansions {
            return Err(Unplanned::Exhausted);
        }
        let w = s.which as usize;
        let here = s.at[w];
        let k = s.k[w] as usize;
        let p = cell(here).centre();
        // a robot without targets stays where it is (its schedule has no legs to move in)
        let still = tasks[w].targets.is_empty();
        let moves = std::iter::once(here as usize)
            .chain(model.moves_from(here as usize).map(|(j, _)| j).filter(move |_| !still));
        for j in moves {
            let c = grid.cell(j);
            let q = c.centre();
            if !res.is_free(p, q, t, t + STEP) {
                continue;
            }
            if !(0..w).all(|o| apart(cell(s.at[o]).centre(), cell(s.next[o]).centre(), p, q, radius)) {
                continue;
            }
            let mut child = s;
            child.next[w] = j as u32;
            child.next_k[w] = advance(tasks[w], k, c) as u16;
            if w + 1 < n {
                child.which = s.which + 1;
            } else {
                child = State {
                    at: child.next,
                    k: child.next_k,
                    next: [0; MAX_GROUP],
                    next_k: [0; MAX_GROUP],
                    which: 0,
                    step: s.step + 1,
                };
            }
            if closed.contains(&State { step: child.step.min(horizon), ..child }) {
                continue;
            }
            nodes.push(Node { state: child, parent: id });
            push(&mut open, &child, nodes.len() - 1);
        }
    }
    Err(Unplanned::Infeasible)
}

/// The legs of every robot from the joint path (full states only): leg `j` runs while `j`
/// targets are reached (the last leg also after all are, should the robot step aside), and
/// the arrival at target `j` ends leg `j` and starts leg `j + 1`.
fn legs(grid: &OccupancyGrid, nodes: &[Node], goal: usize, tasks: &[&RobotTask]) -> Vec<Legs> {
    let mut chain = Vec::new();
    let mut id = goal;
    while id != usize::MAX {
        if nodes[id].state.which == 0 {
            chain.push(nodes[id].state);
        }
        id = nodes[id].parent;
    }
    chain.reverse();
    let mut out = Vec::with_capacity(tasks.len());
    for (r, task) in tasks.iter().enumerate() {
        let n = task.targets.len();
        let mut legs: Legs = vec![Vec::new(); n];
        if n == 0 {
            out.push(legs);
            continue;
        }
        let mut prev = 0usize;
        for s in &chain {
            let kk = (s.k[r] as usize).min(n - 1);
            let c = grid.cell(s.at[r] as usize).centre();
            let w = Waypoint { t: f64::from(s.step) * STEP, p: c };
            for leg in legs.iter_mut().take(kk).skip(prev) {
                leg.push(w);
            }
            legs[kk].push(w);
            prev = kk;
        }
        // the last leg ends at its last arrival: the waits after it are parking
        let last = &mut legs[n - 1];
        while last.len() >= 2 && last[last.len() - 1].p == last[last.len() - 2].p {
            last.pop();
        }
        for leg in &mut legs {
            *leg = merge_waits(std::mem::take(leg));
        }
        out.push(legs);
    }
    out
}
