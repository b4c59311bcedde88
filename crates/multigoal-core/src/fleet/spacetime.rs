//! Space-time A* for one leg of one robot among reserved robots: moves along free unit moves
//! (1 or sqrt 2 time units at speed 1) or waits, every step tested exactly against the
//! reservations. Either on the whole grid or along a given guide path (forward, back, wait).

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};

use super::reservations::{Reservations, Waypoint};
use crate::cell::octile;
use crate::cell::{Cell, Point};
use crate::map::collision::CollisionModel;

/// Step of the wait grid: waits end on multiples of it.
pub const WAIT: f64 = 0.5;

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

#[derive(Clone, Copy, PartialEq)]
struct Open {
    f: f64,
    t: f64,
    id: usize,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other.f.total_cmp(&self.f).then(self.t.total_cmp(&other.t)).then(other.id.cmp(&self.id))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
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
    ((t + 0.1 * WAIT) / WAIT).ceil() * WAIT
}

/// Longest wait before one move that a search considers.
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
/// (waits appear as repeated positions), or `None` within the expansion budget.
pub fn plan_leg(
    model: &CollisionModel,
    reservations: &Reservations,
    leg: &Leg<'_>,
    ignore: Option<usize>,
) -> Option<Vec<Waypoint>> {
    let start_index = match leg.space {
        Space::Guide(path) => path.iter().position(|&c| c == leg.from)?,
        Space::Grid => 0,
    };
    let mut nodes = vec![Node { cell: leg.from, index: start_index, t: leg.t0, parent: usize::MAX }];
    let mut open = BinaryHeap::new();
    open.push(Open { f: leg.t0 + octile(leg.from, leg.to), t: leg.t0, id: 0 });
    // Per (cell, guide index): the times it was expanded at. Waiting is folded into the moves
    // (each move leaves at its earliest safe time), so a later arrival is dominated if the
    // robot could have waited there since an earlier expansion: the search stays near the size
    // of a plain A* where nobody interferes (safe-interval planning, on a wait grid).
    let mut closed: HashMap<(i64, i64, usize), Vec<f64>> = HashMap::new();
    let mut expansions = 0;
    while let Some(Open { id, .. }) = open.pop() {
        let (cell, index, t) = (nodes[id].cell, nodes[id].index, nodes[id].t);
        let times = closed.entry((cell.x, cell.y, index)).or_default();
        let p = cell.centre();
        if times.iter().any(|&t0| t0 <= t + 1e-9 && reservations.is_free_ignoring(p, p, t0, t, ignore)) {
            continue;
        }
        times.push(t);
        if cell == leg.to && (!leg.park || reservations.can_park_ignoring(cell.centre(), t, ignore)) {
            return Some(trace(&nodes, id));
        }
        expansions += 1;
        if expansions > leg.max_expansions {
            return None;
        }
        for (next, k, dt) in moves(model, leg.space, cell, index) {
            let Some(depart) = earliest_departure(reservations, p, next.centre(), t, dt, ignore) else { continue };
            let mut parent = id;
            if depart > t {
                nodes.push(Node { cell, index, t: depart, parent: id });
                parent = nodes.len() - 1;
            }
            nodes.push(Node { cell: next, index: k, t: depart + dt, parent });
            open.push(Open { f: depart + dt + octile(next, leg.to), t: depart + dt, id: nodes.len() - 1 });
        }
    }
    None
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
fn merge_waits(points: Vec<Waypoint>) -> Vec<Waypoint> {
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

/// Position at the end of a waypoint list.
pub fn end_of(points: &[Waypoint]) -> Option<(f64, Point)> {
    points.last().map(|w| (w.t, w.p))
}
