//! The fallback for robots that prioritised planning cannot separate: two robots planned
//! together in one joint space-time search (both move at once, each step lasting sqrt 2 time
//! units, so straight and diagonal moves fit one step at speed at most 1). It resolves what one
//! robot alone cannot, such as two robots swapping the ends of a corridor with a passing place.
//! Complete for the pair within its expansion budget; the other robots are fixed reservations.

use std::collections::{BinaryHeap, HashSet};

use super::reservations::{min_distance, min_separation, Reservations, Waypoint};
use super::spacetime::Unplanned;
use super::task::RobotTask;
use crate::cell::octile;
use crate::cell::{Cell, Point};
use crate::map::collision::CollisionModel;
use crate::queue::MinCost;
use crate::termination::{Termination, POLL_EVERY};

/// Duration of one joint step: a diagonal move at speed 1, so that any move of either robot
/// fits one step.
const STEP: f64 = std::f64::consts::SQRT_2;

/// Priorities are truncated to multiples of `1 / COST_QUANTUM` steps: estimates equal up to
/// rounding pop in the order their nodes were created.
const COST_QUANTUM: f64 = 1e6;

/// The queue key of a node with estimate `f` (in steps), created as node `id`.
fn key(f: f64, id: usize) -> MinCost<usize> {
    MinCost::new(((f * COST_QUANTUM) as u64) as f64, id)
}

#[derive(Clone, Copy, PartialEq, Eq, Hash)]
struct State {
    a: (i64, i64, usize),
    b: (i64, i64, usize),
    step: u32,
}

struct Node {
    state: State,
    parent: usize,
}

/// Remaining distance of a robot at `c` that has reached `k` of its targets.
fn remaining(task: &RobotTask, c: Cell, k: usize) -> f64 {
    let mut at = c;
    let mut total = 0.0;
    for &t in &task.targets[k.min(task.targets.len())..] {
        total += octile(at, t);
        at = t;
    }
    total
}

/// The moves of one robot (staying included) from `c` with `k` targets reached.
fn options(model: &CollisionModel, task: &RobotTask, c: Cell, k: usize) -> Vec<(Cell, usize)> {
    let advance = |n: Cell| if k < task.targets.len() && n == task.targets[k] { k + 1 } else { k };
    let mut out = vec![(c, advance(c))];
    if k < task.targets.len() {
        let grid = model.grid();
        out.extend(model.moves_from(grid.index(c)).map(|(j, _)| grid.cell(j)).map(|n| (n, advance(n))));
    }
    out
}

/// Whether two robots moving uniformly over one step stay `2 r` apart (the step as time 1).
fn apart(a0: Point, a1: Point, b0: Point, b1: Point, radius: f64) -> bool {
    let d0 = (a0.x - b0.x, a0.y - b0.y);
    let dv = (a1.x - a0.x - (b1.x - b0.x), a1.y - a0.y - (b1.y - b0.y));
    min_distance(d0, dv, 1.0) >= min_separation(radius)
}

fn cell(p: (i64, i64, usize)) -> Cell {
    Cell::new(p.0, p.1)
}

/// Timed waypoints per target of one robot.
pub type Legs = Vec<Vec<Waypoint>>;

/// Plans robots `ia` and `ib` together among `res` (which must hold neither; its radius is
/// theirs). Returns their legs (timed waypoints per target, as prioritised planning gives them).
///
/// # Errors
/// [`Unplanned::Exhausted`] when no joint path is found within `max_expansions`,
/// [`Unplanned::Stopped`] when `stop` ends the run first.
pub fn plan_pair(
    model: &CollisionModel,
    res: &Reservations,
    tasks: &[RobotTask],
    (ia, ib): (usize, usize),
    max_expansions: usize,
    stop: &Termination,
) -> Result<(Legs, Legs), Unplanned> {
    let radius = res.radius();
    let (ta, tb) = (&tasks[ia], &tasks[ib]);
    let start = State { a: (ta.start.x, ta.start.y, 0), b: (tb.start.x, tb.start.y, 0), step: 0 };
    let h = |s: &State| remaining(ta, cell(s.a), s.a.2).max(remaining(tb, cell(s.b), s.b.2)) / STEP;
    let mut nodes = vec![Node { state: start, parent: usize::MAX }];
    let mut open = BinaryHeap::new();
    open.push(key(h(&start), 0));
    let mut closed = HashSet::new();
    let mut expansions = 0;
    while let Some(MinCost { item: id, .. }) = open.pop() {
        let s = nodes[id].state;
        if !closed.insert(s) {
            continue;
        }
        let t = f64::from(s.step) * STEP;
        let done = s.a.2 == ta.targets.len() && s.b.2 == tb.targets.len();
        if done && res.can_park(cell(s.a).centre(), t) && res.can_park(cell(s.b).centre(), t) {
            return Ok((legs(&nodes, id, true, ta), legs(&nodes, id, false, tb)));
        }
        if expansions % POLL_EVERY == 0 {
            if let Some(why) = stop.reason() {
                return Err(Unplanned::Stopped(why));
            }
        }
        expansions += 1;
        if expansions > max_expansions {
            return Err(Unplanned::Exhausted);
        }
        let (pa, pb) = (cell(s.a).centre(), cell(s.b).centre());
        let next_b = options(model, tb, cell(s.b), s.b.2);
        for (na, ka) in options(model, ta, cell(s.a), s.a.2) {
            if !res.is_free(pa, na.centre(), t, t + STEP) {
                continue;
            }
            for &(nb, kb) in &next_b {
                if !apart(pa, na.centre(), pb, nb.centre(), radius) || !res.is_free(pb, nb.centre(), t, t + STEP) {
                    continue;
                }
                let n = State { a: (na.x, na.y, ka), b: (nb.x, nb.y, kb), step: s.step + 1 };
                if closed.contains(&n) {
                    continue;
                }
                nodes.push(Node { state: n, parent: id });
                let f = f64::from(n.step) + h(&n);
                open.push(key(f, nodes.len() - 1));
            }
        }
    }
    Err(Unplanned::Exhausted)
}

/// One robot's legs from the joint path: split where it reaches each target.
fn legs(nodes: &[Node], goal: usize, first: bool, task: &RobotTask) -> Legs {
    let mut chain = Vec::new();
    let mut id = goal;
    while id != usize::MAX {
        chain.push(nodes[id].state);
        id = nodes[id].parent;
    }
    chain.reverse();
    let mut out: Vec<Vec<Waypoint>> = vec![Vec::new(); task.targets.len()];
    let mut k = 0;
    for s in &chain {
        let r = if first { s.a } else { s.b };
        let w = Waypoint { t: f64::from(s.step) * STEP, p: cell(r).centre() };
        if k < out.len() {
            out[k].push(w);
        }
        if r.2 > k && k < out.len() {
            // reached target k at this step: it starts the next leg too
            k = r.2;
            if k < out.len() {
                out[k].push(w);
            }
        }
    }
    // a leg must end at its target (trailing waits after the last target are dropped)
    for leg in &mut out {
        if leg.is_empty() {
            leg.push(Waypoint { t: 0.0, p: task.start.centre() });
        }
    }
    out
}
