//! Space-time A* for one leg of one robot among reserved robots: moves along free unit moves
//! (1 or sqrt 2 time units at speed 1) or waits, every step tested exactly against the
//! reservations. Either on the whole grid or along a given guide path (forward, back, wait).

use std::collections::{BinaryHeap, HashMap};

use super::reservations::{Reservations, Waypoint};
use crate::cell::octile;
use crate::cell::{Cell, Point};
use crate::map::collision::CollisionModel;
use crate::queue::MinCost;
use crate::termination::{Stop, Termination, POLL_EVERY};

/// Step of the wait grid: waits end on multiples of it.
pub const WAIT: f64 = 0.5;

/// A wait ends at least this fraction of [`WAIT`] after it starts: a departure just before a
/// grid time does not produce a wait of (nearly) zero length.
const MIN_WAIT_FRACTION: f64 = 0.1;

/// Times closer than this are one time: an arrival this much before an earlier expansion is
/// not earlier (sums of move durations are rounded).
const TIME_EPS: f64 = 1e-9;

/// Where a leg may go.
#[derive(Debug, Clone, Copy)]
pub enum Space<'a> {
    /// Any free unit move of the grid.
    Grid,
    /// Only along this path of cells (forward, backward or waiting).
    Guide(&'a [Cell]),
}

/// One leg to plan.
#[derive(Debug, Clone, Copy)]
pub struct Leg<'a> {
    /// Where the robot is.
    pub from: Cell,
    /// Where it must go.
    pub to: Cell,
    /// When it leaves.
    pub t0: f64,
    /// Whether it stays at `to` forever afterwards (its last leg).
    pub park: bool,
    /// The space it may use.
    pub space: Space<'a>,
    /// Node expansions before giving up.
    pub max_expansions: usize,
}

/// Why a space-time search (one leg, or a joint search) ended without a path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unplanned {
    /// No conflict-free path within the expansion budget (or the robot is not on its guide).
    Exhausted,
    /// The run stopped the search.
    Stopped(Stop),
    /// A joint search searched its whole (finite) space: the group has no plan with the
    /// other robots as they are.
    Infeasible,
}

struct Node {
    cell: Cell,
    index: usize,
    t: f64,
    parent: usize,
}

/// The next time after `t` on the global grid of [`WAIT`] steps (at least a tenth of a step
/// later): departures after a wait happen on this grid, so the waits of different arrivals at
/// a cell coincide.
fn next_grid_time(t: f64) -> f64 {
    ((t + MIN_WAIT_FRACTION * WAIT) / WAIT).ceil() * WAIT
}

/// Longest wait before one move that a search considers: a robot that would have to wait
/// longer is better served by another route (and the waits stay a finite set to search).
pub const MAX_WAIT: f64 = 60.0;

/// The moves (cell, guide index, duration) from a node.
fn moves(model: &CollisionModel, space: Space<'_>, cell: Cell, index: usize) -> Vec<(Cell, usize, f64)> {
    let grid = model.grid();
    let mut out = Vec::with_capacity(8);
    match space {
        Space::Grid => {
            for (j, cost) in model.moves_from(grid.index(cell)) {
                out.push((grid.cell(j), 0, cost));
            }
        }
        Space::Guide(path) => {
            for k in [index.wrapping_sub(1), index + 1] {
                if let Some(&c) = path.get(k) {
                    out.push((c, k, cell.centre().distance(c.centre())));
                }
            }
        }
    }
    out
}

/// The earliest departure at or after `t` (staying at `p` meanwhile, on the wait grid) for
/// which the move `p -> q` of duration `dt` is free; `None` if waiting becomes unsafe first
/// or exceeds [`MAX_WAIT`].
fn earliest_departure(res: &Reservations, p: Point, q: Point, t: f64, dt: f64, ignore: Option<usize>) -> Option<f64> {
    let mut depart = t;
    loop {
        if res.is_free_ignoring(p, q, depart, depart + dt, ignore) {
            return Some(depart);
        }
        let next = next_grid_time(depart);
        if next - t > MAX_WAIT || !res.is_free_ignoring(p, p, depart, next, ignore) {
            return None;
        }
        depart = next;
    }
}

/// Plans a leg; returns the timed waypoints from `(t0, from)` to the arrival at `to`
/// (waits appear as repeated positions).
///
/// # Errors
/// [`Unplanned::Exhausted`] when no path is found within the expansion budget,
/// [`Unplanned::Stopped`] when `stop` ends the run first.
pub fn plan_leg(
    model: &CollisionModel,
    reservations: &Reservations,
    leg: &Leg<'_>,
    ignore: Option<usize>,
    stop: &Termination,
) -> Result<Vec<Waypoint>, Unplanned> {
    let start_index = match leg.space {
        Space::Guide(path) => path.iter().position(|&c| c == leg.from).ok_or(Unplanned::Exhausted)?,
        Space::Grid => 0,
    };
    let mut nodes = vec![Node { cell: leg.from, index: start_index, t: leg.t0, parent: usize::MAX }];
    // earliest arrival estimate first, then the later time (deeper nodes), then the first node
    let mut open = BinaryHeap::new();
    open.push(MinCost { cost: leg.t0 + octile(leg.from, leg.to), tie: leg.t0, item: 0 });
    // Per (cell, guide index): the times it was expanded at. Waiting is folded into the moves
    // (each move leaves at its earliest safe time), so a later arrival is dominated if the
    // robot could have waited there since an earlier expansion: the search stays near the size
    // of a plain A* where nobody interferes (safe-interval planning, on a wait grid).
    let mut closed: HashMap<(i64, i64, usize), Vec<f64>> = HashMap::new();
    let mut expansions = 0;
    while let Some(MinCost { item: id, .. }) = open.pop() {
        let (cell, index, t) = (nodes[id].cell, nodes[id].index, nodes[id].t);
        let times = closed.entry((cell.x, cell.y, index)).or_default();
        let p = cell.centre();
        if times.iter().any(|&t0| t0 <= t + TIME_EPS && reservations.is_free_ignoring(p, p, t0, t, ignore)) {
            continue;
        }
        times.push(t);
        if cell == leg.to && (!leg.park || reservations.can_park_ignoring(cell.centre(), t, ignore)) {
            return Ok(trace(&nodes, id));
        }
        if expansions % POLL_EVERY == 0 {
            if let Some(why) = stop.reason() {
                return Err(Unplanned::Stopped(why));
            }
        }
        expansions += 1;
        if expansions > leg.max_expansions {
            return Err(Unplanned::Exhausted);
        }
        for (next, k, dt) in moves(model, leg.space, cell, index) {
            let Some(depart) = earliest_departure(reservations, p, next.centre(), t, dt, ignore) else { continue };
            let mut parent = id;
            if depart > t {
                nodes.push(Node { cell, index, t: depart, parent: id });
                parent = nodes.len() - 1;
            }
            nodes.push(Node { cell: next, index: k, t: depart + dt, parent });
            open.push(MinCost { cost: depart + dt + octile(next, leg.to), tie: depart + dt, item: nodes.len() - 1 });
        }
    }
    Err(Unplanned::Exhausted)
}

fn trace(nodes: &[Node], goal: usize) -> Vec<Waypoint> {
    let mut out = Vec::new();
    let mut id = goal;
    while id != usize::MAX {
        out.push(Waypoint { t: nodes[id].t, p: nodes[id].cell.centre() });
        id = nodes[id].parent;
    }
    out.reverse();
    merge_waits(out)
}

/// Consecutive waits at one place become one wait.
pub(super) fn merge_waits(points: Vec<Waypoint>) -> Vec<Waypoint> {
    let mut out: Vec<Waypoint> = Vec::with_capacity(points.len());
    for w in points {
        let n = out.len();
        if n >= 2 && out[n - 1].p == w.p && out[n - 2].p == w.p {
            out[n - 1].t = w.t;
        } else {
            out.push(w);
        }
    }
    out
}
