//! The exact Euclidean shortest path for a point that keeps clearance c from every obstacle
//! square (a disk robot of radius c): straight segments tangent to arcs of radius c around
//! convex obstacle corners, found by A* over the tangent visibility graph.
//!
//! The graph is generated lazily: from a wrap around a corner (or the start) every candidate
//! tangent to another corner (or the goal) is pushed with its geometric cost, and its
//! collision test (the exact segment test of the collision model, and the arc drawn as a
//! polyline that stays outside the circle) runs only when the entry is popped. Costs are exact
//! and the straight-line heuristic is consistent, so the first goal entry popped is optimal.
//!
//! What keeps a query fast (on a 256 x 256 city map, a few milliseconds on average):
//! - An upper bound from a valid path (the A* path pulled taut, nearly Theta*'s length for a
//!   fraction of its cost) prunes every corner outside the ellipse it defines, and every
//!   tangent whose cheapest completion (through the corner's circle) exceeds it, before any
//!   trigonometry.
//! - An arrival at a corner is not expanded when one expanded before at the same corner and
//!   orientation dominates it: it arrives earlier on the arc and wrapping on costs no more
//!   (see `Search::dominated`); the state of the search stays (corner, orientation, direction)
//!   without one expansion per parent.
//! - A tangent's collision verdict is kept for the other arrivals that leave along it, and
//!   the exact segment test is preceded by a coarse-to-fine look for a blocked cell on the
//!   segment, which rejects most tangents that cross a wall after a few reads.
//!
//! At c = 0 the circles shrink to the corners and the graph is the classic visibility graph;
//! pinch points (two blocked cells touching diagonally) are not passages.

use std::collections::{BinaryHeap, HashMap};
use std::time::Instant;

use super::astar::AStar;
use super::tangent::{
    arc_polyline, circle_to_circle, circle_to_point, convex_corners, in_window, point_to_circle, touch_point, turn,
    Corner,
};
use super::SearchStatus;
use crate::cell::{polyline_length, Cell, Point};
use crate::map::collision::CollisionModel;
use crate::queue::MinCost;
use crate::settings::ExactSettings;
use crate::termination::{Stop, Termination, POLL_EVERY};

/// Outcome of an exact query.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExactStatus {
    /// The shortest path was found.
    Found,
    /// Start and goal are not connected in the free space.
    NoPath,
    /// The planner's own time limit (`exact_time_limit_ms`) was hit.
    Timeout,
    /// The run stopped the search before it was done.
    Stopped(Stop),
}

/// An exact shortest path.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactPath {
    /// Outcome.
    pub status: ExactStatus,
    /// The path as a polyline; arcs are drawn by pieces tangent to them from outside, so
    /// every piece keeps the clearance.
    pub points: Vec<Point>,
    /// The exact length (straight segments plus true arcs).
    pub length: f64,
    /// Entries popped from the queue.
    pub expanded: usize,
}

/// The node of the start point (corners are numbered from 0).
const START: usize = usize::MAX;
/// The node of the goal point.
const GOAL: usize = usize::MAX - 1;

/// Entries popped between two reads of the clock for the planner's own time limit.
const TIME_CHECK_EVERY: usize = 64;

/// Slack on the upper bound: an entry whose estimate equals the bound up to rounding is kept,
/// so the path that defined the bound is still found.
const BOUND_EPS: f64 = 1e-9;

/// Consecutive path points closer than this are one point (an arc of zero turn, a tangent of
/// zero length).
const DEDUP_EPS: f64 = 1e-12;

/// One queue entry: arrival at `node` with orientation `o` along direction `psi`.
#[derive(Debug, Clone, Copy)]
struct Entry {
    node: usize,
    o: f64,
    psi: f64,
    turn_at_parent: f64,
    g: f64,
    parent: usize,
}

/// The search of one query.
struct Search<'a> {
    model: &'a CollisionModel,
    corners: Vec<Corner>,
    c: f64,
    start: Point,
    goal: Point,
    bound: f64,
    settings: ExactSettings,
    entries: Vec<Entry>,
    /// Entry ids by estimate (ties: the earlier entry).
    open: BinaryHeap<MinCost<usize>>,
    /// Straight-line distance from every corner to the goal.
    to_goal: Vec<f64>,
    /// The arrivals (cost, direction) expanded at every corner and orientation (index
    /// [`slot`]): an arrival that one of them dominates is not expanded.
    arrivals: Vec<Vec<(f64, f64)>>,
    /// Whether the tangent between two slots is free, once tested.
    tangents: HashMap<(usize, usize), bool>,
}

/// The index of a node with an orientation: `2 k` and `2 k + 1` for corner k, and the start and
/// goal (whose orientation is 0) at the end of the range.
fn slot(node: usize, o: f64) -> usize {
    if node >= GOAL {
        node
    } else {
        2 * node + usize::from(o < 0.0)
    }
}

/// Finest spacing (cells) of the points [`crosses_blocked_cell`] looks at.
const SAMPLE_SPACING: f64 = 0.5;

/// Whether a point sampled on the segment lies inside a blocked cell: then the segment is not
/// free at any clearance. The points are looked at coarse to fine (the midpoint, then the
/// quarter points, and so on down to [`SAMPLE_SPACING`]), so that a wall across the segment is
/// found after a few looks. It may miss a blocked cell the segment only clips, so `false`
/// proves nothing.
fn crosses_blocked_cell(grid: &crate::map::grid::OccupancyGrid, a: Point, b: Point) -> bool {
    let length = a.distance(b);
    if !length.is_finite() || length < 2.0 * SAMPLE_SPACING {
        return false;
    }
    let inside = |v: f64| (v - v.round()).abs() < 0.5 - 1e-9;
    let blocked_at = |t: f64| {
        let (x, y) = (a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
        inside(x) && inside(y) && grid.is_blocked(x.round() as i64, y.round() as i64)
    };
    // level k looks at the odd multiples of 2^-k
    let mut parts = 2usize;
    loop {
        let step = 1.0 / parts as f64;
        if (1..parts).step_by(2).any(|i| blocked_at(i as f64 * step)) {
            return true;
        }
        if length * step <= SAMPLE_SPACING || parts > 1 << 20 {
            return false;
        }
        parts *= 2;
    }
}

impl Search<'_> {
    fn at(&self, node: usize) -> Point {
        match node {
            START => self.start,
            GOAL => self.goal,
            k => self.corners[k].at,
        }
    }

    /// Where entry `e` touches its node when it arrives (the start and goal are points).
    fn arrival_point(&self, e: &Entry) -> Point {
        if e.node >= GOAL {
            self.at(e.node)
        } else {
            touch_point(self.at(e.node), self.c, e.o, e.psi)
        }
    }

    fn push(&mut self, entry: Entry, arrival: Point) {
        let f = entry.g + arrival.distance(self.goal);
        if f <= self.bound + BOUND_EPS {
            self.entries.push(entry);
            self.open.push(MinCost::new(f, self.entries.len() - 1));
        }
    }

    /// A tangent leaving `from` (direction ψ, length `len`) is usable if it fits the window
    /// and turn at `from`; returns the turn made there.
    fn leave_turn(&self, from: &Entry, psi: f64) -> Option<f64> {
        if from.node == START {
            return Some(0.0);
        }
        let corner = &self.corners[from.node];
        if !in_window(corner, from.o, psi) {
            return None;
        }
        turn(from.o, from.psi, psi)
    }

    fn expand(&mut self, id: usize) {
        let from = self.entries[id];
        let here = self.at(from.node);
        // any entry through corner k is at least g + |here - k| - 2c + |k - goal| - c long
        let budget = self.bound + BOUND_EPS - from.g + 3.0 * self.c;
        let goal_tangent = if from.node == START {
            Some(((self.goal.y - here.y).atan2(self.goal.x - here.x), here.distance(self.goal)))
        } else {
            circle_to_point(here, from.o, self.goal, self.c)
        };
        if let Some((psi, len)) = goal_tangent {
            if let Some(t) = self.leave_turn(&from, psi) {
                let e = Entry { node: GOAL, o: 0.0, psi, turn_at_parent: t, g: from.g + self.c * t + len, parent: id };
                self.push(e, self.goal);
            }
        }
        for k in 0..self.corners.len() {
            if k == from.node {
                continue;
            }
            let target = self.corners[k];
            let reach = budget - self.to_goal[k];
            let (dx, dy) = (target.at.x - here.x, target.at.y - here.y);
            if reach < 0.0 || dx * dx + dy * dy > reach * reach {
                continue;
            }
            for o in [1.0, -1.0] {
                let tangent = if from.node == START {
                    point_to_circle(here, target.at, o, self.c)
                } else {
                    circle_to_circle(here, from.o, target.at, o, self.c)
                };
                let Some((psi, len)) = tangent else { continue };
                if !in_window(&target, o, psi) {
                    continue;
                }
                let Some(t) = self.leave_turn(&from, psi) else { continue };
                let e = Entry { node: k, o, psi, turn_at_parent: t, g: from.g + self.c * t + len, parent: id };
                self.push(e, touch_point(target.at, self.c, o, psi));
            }
        }
    }

    /// Whether an arrival expanded before at the same corner and orientation is at least as
    /// good as `e`: it arrives earlier on the arc (so it can leave in every direction `e` can),
    /// and wrapping on to `e`'s direction, on an arc that is free, costs no more than `e`.
    /// Every path through `e` then has one through it that is not longer.
    fn dominated(&self, e: &Entry) -> bool {
        let at = self.corners[e.node].at;
        for &(g, psi) in &self.arrivals[slot(e.node, e.o)] {
            let Some(t) = turn(e.o, psi, e.psi) else { continue };
            if g + self.c * t <= e.g + BOUND_EPS {
                let arc = arc_polyline(at, self.c, e.o, psi, t, self.settings.arc_step);
                if arc.windows(2).all(|w| self.free(w[0], w[1])) {
                    return true;
                }
            }
        }
        false
    }

    /// The polyline from the parent's arrival point around its arc to `e`'s arrival point.
    fn leg(&self, e: &Entry) -> Vec<Point> {
        let p = &self.entries[e.parent];
        let mut pts = if p.node == START {
            vec![self.start]
        } else {
            arc_polyline(self.at(p.node), self.c, p.o, p.psi, e.turn_at_parent, self.settings.arc_step)
        };
        pts.push(self.arrival_point(e));
        pts
    }

    /// The deferred collision test of an entry's leg: the arc around the parent, then the
    /// tangent, whose verdict is kept (the same tangent leaves every arrival at the parent).
    fn leg_is_free(&mut self, e: &Entry) -> bool {
        let leg = self.leg(e);
        let Some((tangent, arc)) = leg.split_last() else { return true };
        if !arc.windows(2).all(|w| self.free(w[0], w[1])) {
            return false;
        }
        let Some(from) = arc.last() else { return true };
        let p = &self.entries[e.parent];
        let key = (slot(p.node, p.o), slot(e.node, e.o));
        if let Some(&free) = self.tangents.get(&key) {
            return free;
        }
        let free = self.free(*from, *tangent);
        self.tangents.insert(key, free);
        free
    }

    /// [`CollisionModel::is_free_segment`] after a quick look for a blocked cell the segment
    /// runs through (most tangents that are not free cross a wall).
    fn free(&self, a: Point, b: Point) -> bool {
        !crosses_blocked_cell(self.model.grid(), a, b) && self.model.is_free_segment(a, b)
    }

    fn path_of(&self, id: usize) -> Vec<Point> {
        let mut chain = vec![id];
        while self.entries[*chain.last().unwrap_or(&0)].node != START {
            let last = *chain.last().unwrap_or(&0);
            chain.push(self.entries[last].parent);
        }
        chain.reverse();
        let mut pts = vec![self.start];
        for &k in &chain[1..] {
            let leg = self.leg(&self.entries[k]);
            pts.extend_from_slice(&leg[1..]);
        }
        pts.dedup_by(|a, b| a.distance(*b) < DEDUP_EPS);
        pts
    }

    fn run(&mut self, stop: &Termination) -> ExactPath {
        let t0 = Instant::now();
        let none = |status, expanded| ExactPath { status, points: vec![], length: f64::INFINITY, expanded };
        self.entries.push(Entry { node: START, o: 0.0, psi: 0.0, turn_at_parent: 0.0, g: 0.0, parent: 0 });
        self.open.push(MinCost::new(self.start.distance(self.goal), 0));
        let mut expanded = 0usize;
        while let Some(MinCost { item: id, .. }) = self.open.pop() {
            if expanded % POLL_EVERY == 0 {
                if let Some(why) = stop.reason() {
                    return none(ExactStatus::Stopped(why), expanded);
                }
            }
            expanded += 1;
            if expanded % TIME_CHECK_EVERY == 0 && t0.elapsed().as_secs_f64() * 1e3 > self.settings.time_limit_ms {
                return none(ExactStatus::Timeout, expanded);
            }
            let e = self.entries[id];
            let corner = e.node < GOAL;
            if corner && self.dominated(&e) {
                continue;
            }
            if id != 0 && !self.leg_is_free(&e) {
                continue;
            }
            if e.node == GOAL {
                return ExactPath { status: ExactStatus::Found, points: self.path_of(id), length: e.g, expanded };
            }
            if corner {
                self.arrivals[slot(e.node, e.o)].push((e.g, e.psi));
            }
            self.expand(id);
        }
        none(ExactStatus::NoPath, expanded)
    }
}

/// The length of the grid path `cells` pulled taut: from each point, straight to the last
/// point of the path in sight. A path of free segments, so an upper bound of the exact length
/// (nearly Theta*'s, for a fraction of its line-of-sight tests).
fn shortcut_length(model: &CollisionModel, cells: &[Cell]) -> f64 {
    let points: Vec<Point> = cells.iter().map(|c| c.centre()).collect();
    let (mut length, mut anchor) = (0.0, 0);
    while anchor + 1 < points.len() {
        // the next grid move is free; look further while the point after is in sight
        let mut j = anchor + 1;
        while j + 1 < points.len() && model.is_free_segment(points[anchor], points[j + 1]) {
            j += 1;
        }
        length += points[anchor].distance(points[j]);
        anchor = j;
    }
    length
}

/// The exact shortest path between the centres of two free cells. Its corners come from
/// `corners` (see [`convex_corners`]; pass them in to reuse them over many queries). The
/// planner's own time limit gives [`ExactStatus::Timeout`]; `stop` ending the run gives
/// [`ExactStatus::Stopped`].
pub fn exact_path_with(
    model: &CollisionModel,
    corners: &[Corner],
    start: Cell,
    goal: Cell,
    settings: &ExactSettings,
    stop: &Termination,
) -> ExactPath {
    let none = |status| ExactPath { status, points: vec![], length: f64::INFINITY, expanded: 0 };
    if !model.is_free_cell(start) || !model.is_free_cell(goal) {
        return none(ExactStatus::NoPath);
    }
    let (s, t) = (start.centre(), goal.centre());
    if start == goal {
        return ExactPath { status: ExactStatus::Found, points: vec![s], length: 0.0, expanded: 0 };
    }
    let c = model.clearance();
    let reference = AStar::new(model.grid().cell_count()).find_path(model, start, goal, stop);
    let bound = match reference.status {
        SearchStatus::Found => shortcut_length(model, &reference.cells),
        SearchStatus::NoPath => f64::INFINITY,
        SearchStatus::Stopped(why) => return none(ExactStatus::Stopped(why)),
    };
    // Only corners inside the ellipse of the bound can be on a path that is not longer: a
    // path wrapping a corner passes within c of it, on each side of the detour.
    let kept: Vec<Corner> = corners
        .iter()
        .copied()
        .filter(|k| s.distance(k.at) + k.at.distance(t) <= bound + 2.0 * c + BOUND_EPS)
        .collect();
    let to_goal = kept.iter().map(|k| k.at.distance(t)).collect();
    let arrivals = vec![Vec::new(); 2 * kept.len()];
    let mut search = Search {
        model,
        to_goal,
        arrivals,
        tangents: HashMap::new(),
        corners: kept,
        c,
        start: s,
        goal: t,
        bound,
        settings: *settings,
        entries: Vec::new(),
        open: BinaryHeap::new(),
    };
    let found = search.run(stop);
    if found.status == ExactStatus::Found {
        debug_assert!((polyline_length(&found.points) - found.length) >= -1e-6);
    }
    found
}

/// [`exact_path_with`] with the corners of the model's grid, bounded only by the planner's own
/// time limit.
pub fn exact_path(model: &CollisionModel, start: Cell, goal: Cell, settings: &ExactSettings) -> ExactPath {
    exact_path_with(model, &convex_corners(model.grid()), start, goal, settings, &Termination::never())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::grid::OccupancyGrid;
    use crate::segment::astar::astar;
    use crate::segment::theta::theta_star;
    use proptest::prelude::*;
    use std::f64::consts::PI;
    use std::sync::Arc;

    fn solve(rows: &[&str], c: f64, a: (i64, i64), b: (i64, i64)) -> (ExactPath, CollisionModel) {
        let grid = Arc::new(OccupancyGrid::from_rows(rows).unwrap());
        let model = CollisionModel::new(grid, c).unwrap();
        let p = exact_path(&model, Cell::new(a.0, a.1), Cell::new(b.0, b.1), &ExactSettings::default());
        (p, model)
    }

    /// One blocked cell between two points on its axis: the path wraps one side: two tangents
    /// and an arc around each of the two corners it passes.
    #[test]
    fn around_one_square() {
        let rows = [".......", ".......", "...@...", ".......", "......."];
        for c in [0.0, 0.25, 0.5] {
            let (p, model) = solve(&rows, c, (0, 2), (6, 2));
            assert_eq!(p.status, ExactStatus::Found);
            // by symmetry: start (0,2) -> tangent to circle at corner (2.5, 1.5) -> straight
            // along the offset edge to (3.5, 1.5) -> tangent to (6, 2)
            let d = ((2.5f64).powi(2) + 0.25).sqrt();
            let tangent = (d * d - c * c).sqrt();
            let wrap = (0.5f64 / 2.5).atan() + (c / d).asin(); // turn at each corner
            let expect = 2.0 * tangent + 1.0 + 2.0 * c * wrap;
            assert!((p.length - expect).abs() < 1e-9, "c={c}: {} vs {expect}", p.length);
            for w in p.points.windows(2) {
                assert!(model.is_free_segment(w[0], w[1]));
            }
            assert!(polyline_length(&p.points) >= p.length - 1e-9);
        }
    }

    #[test]
    fn straight_corridor() {
        let rows = ["@@@@@@@@", "........", "@@@@@@@@"];
        let (p, _) = solve(&rows, 0.5, (0, 1), (7, 1));
        assert_eq!(p.points.len(), 2);
        assert!((p.length - 7.0).abs() < 1e-12);
    }

    #[test]
    fn no_path_and_pinch() {
        let (p, _) = solve(&[".@.", ".@.", ".@."], 0.5, (0, 0), (2, 2));
        assert_eq!(p.status, ExactStatus::NoPath);
        let (p, _) = solve(&[".@", "@."], 0.0, (0, 0), (1, 1));
        assert_eq!(p.status, ExactStatus::NoPath);
    }

    #[test]
    fn quarter_turn_arc_length() {
        // An L corridor: the path wraps the inner corner by 90 degrees... with c = 0.5 the
        // corridor is one cell wide, so the path goes along its centre line.
        let rows = ["....", "@@@.", "@@@.", "@@@."];
        let (p, model) = solve(&rows, 0.25, (0, 0), (3, 3));
        assert_eq!(p.status, ExactStatus::Found);
        // corner (2.5, 0.5): tangent from (0, 0) to the circle of radius 0.25, arc, tangent down
        let d = (2.5f64.powi(2) + 0.25).sqrt();
        let t1 = (d * d - 0.0625).sqrt();
        let d2 = (0.25f64 + 2.5f64.powi(2)).sqrt();
        let t2 = (d2 * d2 - 0.0625).sqrt();
        // arrival passes on the side of smaller y, departure on the side of larger x: the
        // direction turns with orientation +1
        let in_dir = (0.5f64).atan2(2.5) - (0.25 / d).asin();
        let out_dir = (2.5f64).atan2(0.5) + (0.25 / d2).asin();
        let expect = t1 + t2 + 0.25 * (out_dir - in_dir);
        assert!((p.length - expect).abs() < 1e-9, "{} vs {expect}", p.length);
        assert!(out_dir - in_dir < PI / 2.0);
        for w in p.points.windows(2) {
            assert!(model.is_free_segment(w[0], w[1]));
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        #[test]
        fn exact_is_shortest_and_free(cells in proptest::collection::vec(proptest::bool::weighted(0.25), 144), s in 0usize..144, t in 0usize..144, c in prop_oneof![Just(0.0), Just(0.5), 0.1f64..0.5]) {
            let grid = Arc::new(OccupancyGrid::new(12, 12, cells, 1000).unwrap());
            let model = CollisionModel::new(grid.clone(), c).unwrap();
            let (a, b) = (grid.cell(s), grid.cell(t));
            let p = exact_path(&model, a, b, &ExactSettings::default());
            let th = theta_star(&model, a, b);
            let grid_path = astar(&model, a, b);
            if grid_path.status == SearchStatus::Found {
                prop_assert_eq!(p.status, ExactStatus::Found);
                prop_assert!(p.length <= th.length + 1e-9);
                prop_assert!(p.length >= a.centre().distance(b.centre()) - 1e-9);
                for w in p.points.windows(2) {
                    prop_assert!(model.is_free_segment(w[0], w[1]), "piece {:?} -> {:?}", w[0], w[1]);
                }
                prop_assert!(polyline_length(&p.points) >= p.length - 1e-9);
                prop_assert!(polyline_length(&p.points) <= p.length * 1.01 + 1e-9);
            }
        }
    }
}
