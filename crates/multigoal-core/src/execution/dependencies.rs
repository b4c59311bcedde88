//! The action dependency graph of a fleet: which robot lets which go first, so that no delay
//! can make two robots collide.
//!
//! Two pieces of different robots conflict when their regions come closer than the sum of the
//! robots' reaches (a reach is the robot radius, plus the largest distance by which its
//! controller strays from the piece it holds) less `1e-10`. For each conflicting pair the
//! piece the plan enters first (earlier plan entry; ties by robot, then piece) goes first: the
//! other robot enters its piece only once the first has left its own. With each robot's pieces
//! in order, two conflicting pieces are never held at once, whatever the delays; since a robot
//! always lies within its reach of the piece it holds, robots never come closer than the sum
//! of their radii.
//!
//! The graph must be acyclic. When it is not (robots that pass each other closely while both
//! move, or a closed chain of robots), the segments of its cycles are halved ([`Route::halved`])
//! and the graph rebuilt, until it is acyclic; a cycle whose segments are all shorter than
//! [`MIN_PIECE`], more than [`MAX_HALVINGS`] halvings, or a robot that would wait for one that
//! never leaves its last waypoint, is a [`PlanError::NotExecutable`] naming the robots.

use std::collections::BTreeMap;

use crate::error::{PlanError, Result};
use crate::execution::labels::{label, Label};
use crate::execution::route::{Piece, Route};

/// Margin below the sum of the reaches under which two regions conflict.
pub const CONFLICT_MARGIN: f64 = 1e-10;
/// Most segments halved, in all, to break the cycles of one fleet.
pub const MAX_HALVINGS: usize = 256;
/// Segments shorter than this (cells) are not halved further.
pub const MIN_PIECE: f64 = 1e-3;

/// Robot `robot` (its own) enters `piece` only after robot `other` has left `other_piece`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Dependency {
    /// The waiting robot's piece.
    pub piece: usize,
    /// The robot waited for (its index in the fleet).
    pub other: usize,
    /// Its piece, which it must have left.
    pub other_piece: usize,
}

/// The dependencies of every robot of a fleet, on its routes with some segments halved.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Dependencies {
    /// How many segments of the routes were halved.
    pub halvings: usize,
    /// Per robot (index in the fleet), its dependencies, sorted.
    pub of_robot: Vec<Vec<Dependency>>,
}

/// A topological order of the events "robot enters piece": `(robot, piece)` pairs.
pub type Events = Vec<(usize, usize)>;

/// An entry of a `dependencies` list in a plan file: `(piece, other robot, other piece)`.
pub type Named = (String, usize, String);

impl Dependencies {
    /// The dependencies by name (see [`crate::execution::labels`]); robots by index.
    pub fn named(&self, routes: &[Route]) -> Vec<Vec<Named>> {
        self.of_robot
            .iter()
            .enumerate()
            .map(|(r, deps)| {
                deps.iter()
                    .map(|d| (label(&routes[r], d.piece), d.other, label(&routes[d.other], d.other_piece)))
                    .collect()
            })
            .collect()
    }

    /// Dependencies read from names, with the routes refined as the names require; `None` if a
    /// name is malformed, names a piece the routes do not have, mixes refinements, or names a
    /// robot that is not in the fleet.
    pub fn from_named(routes: &[Route], named: &[Vec<Named>]) -> Option<(Vec<Route>, Self)> {
        if named.len() != routes.len() {
            return None;
        }
        let parsed: Option<Vec<Vec<(Label, usize, Label)>>> = named
            .iter()
            .map(|deps| deps.iter().map(|(a, o, b)| Some((Label::parse(a)?, *o, Label::parse(b)?))).collect())
            .collect();
        let parsed = parsed?;
        // each robot's route with the waypoints the names mention
        let mut marks: Vec<Vec<f64>> = vec![Vec::new(); routes.len()];
        for (r, deps) in parsed.iter().enumerate() {
            for &(a, other, b) in deps {
                marks.get_mut(other)?.extend(b.marks());
                marks[r].extend(a.marks());
            }
        }
        let refined: Option<Vec<Route>> = routes.iter().zip(&marks).map(|(r, m)| r.with_marks(m)).collect();
        let refined = refined?;
        let mut of_robot = Vec::with_capacity(routes.len());
        for (r, deps) in parsed.iter().enumerate() {
            let mut list = Vec::with_capacity(deps.len());
            for &(a, other, b) in deps {
                if other == r {
                    return None;
                }
                list.push(Dependency { piece: a.find(&refined[r])?, other, other_piece: b.find(&refined[other])? });
            }
            list.sort_unstable();
            of_robot.push(list);
        }
        let halvings = refined.iter().map(|r| r.halvings).sum();
        Some((refined, Self { halvings, of_robot }))
    }

    /// Whether these dependencies order every conflict of `routes` at the robots' `reach`, one
    /// way or the other: a robot waits for the other to leave its piece, or a later one, from
    /// its own piece or an earlier one.
    pub fn covers(&self, routes: &[Route], reach: &[f64]) -> bool {
        let waits = |then: usize, tj: usize, first: usize, fj: usize| {
            self.of_robot[then].iter().any(|d| d.other == first && d.other_piece >= fj && d.piece <= tj)
        };
        conflicts(routes, reach).into_iter().all(|(a, ja, b, jb)| waits(b, jb, a, ja) || waits(a, ja, b, jb))
    }
}

/// The events "robot enters piece" of a fleet as nodes, with the edges "happens before".
///
/// The graph keeps a topological order of its events (`rank`), updated when an edge goes
/// against it (the dynamic ordering of Pearce and Kelly: only the events between the two ends
/// move). A path only climbs in that order, so a search for an event never leaves the events
/// ranked at most as high, and an event ranked above another cannot reach it at all: most
/// checks while conflicts are oriented end at once. An edge that would close a cycle is not
/// added ([`EventGraph::add_edge`]): the graph stays acyclic, and that bound with it.
struct EventGraph {
    offsets: Vec<usize>,
    succ: Vec<Vec<usize>>,
    pred: Vec<Vec<usize>>,
    rank: Vec<usize>,
    /// Per event, the search that last visited it (no clearing between searches).
    mark: Vec<u32>,
    /// Per event, the event the last search that visited it came from.
    parent: Vec<usize>,
    search: u32,
    /// Events visited by all searches so far: the work of keeping the order.
    visits: usize,
}

impl EventGraph {
    /// The events of `routes` with each robot's own order, ranked by plan time (ties by robot,
    /// then piece; a robot's first piece first): edges that follow the plan keep this order.
    fn new(routes: &[Route]) -> Self {
        let mut offsets = Vec::with_capacity(routes.len());
        let mut total = 0;
        for r in routes {
            offsets.push(total);
            total += r.piece_count();
        }
        let mut succ = vec![Vec::new(); total];
        let mut pred = vec![Vec::new(); total];
        let mut keyed = Vec::with_capacity(total);
        for (r, route) in routes.iter().enumerate() {
            keyed.push((f64::NEG_INFINITY, r, 0, offsets[r]));
            for j in 1..route.piece_count() {
                let (u, v) = (offsets[r] + j - 1, offsets[r] + j);
                succ[u].push(v);
                pred[v].push(u);
                keyed.push((route.plan_entry(j), r, j, v));
            }
        }
        keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then((a.1, a.2).cmp(&(b.1, b.2))));
        let mut rank = vec![0; total];
        for (k, &(.., node)) in keyed.iter().enumerate() {
            rank[node] = k;
        }
        Self { offsets, succ, pred, rank, mark: vec![0; total], parent: vec![0; total], search: 0, visits: 0 }
    }

    fn node(&self, robot: usize, piece: usize) -> usize {
        self.offsets[robot] + piece
    }

    /// The event `(robot, piece)` of a node.
    fn event(&self, node: usize) -> (usize, usize) {
        let robot = self.offsets.partition_point(|&o| o <= node) - 1;
        (robot, node - self.offsets[robot])
    }

    /// A fresh search: every event unvisited.
    fn begin(&mut self) -> u32 {
        self.search = self.search.wrapping_add(1);
        if self.search == 0 {
            self.mark.fill(0);
            self.search = 1;
        }
        self.search
    }

    /// The events reached from `from` along `next` (successors or predecessors) whose rank
    /// passes `keep`; whether `stop` is among them.
    fn collect(&mut self, from: usize, forward: bool, keep: impl Fn(usize) -> bool, stop: usize) -> (Vec<usize>, bool) {
        let id = self.begin();
        self.mark[from] = id;
        let (mut stack, mut found) = (vec![from], Vec::new());
        while let Some(v) = stack.pop() {
            self.visits += 1;
            if v == stop {
                return (found, true);
            }
            found.push(v);
            let next = if forward { &self.succ[v] } else { &self.pred[v] };
            for &w in next {
                if self.mark[w] != id && keep(self.rank[w]) {
                    self.mark[w] = id;
                    self.parent[w] = v;
                    stack.push(w);
                }
            }
        }
        (found, false)
    }

    /// Adds the edge `u -> v` ("u happens before v"), keeping the order topological, unless
    /// `v` already leads to `u`: then the graph stays as it was, and the error is the cycle the
    /// edge closes, its events each waiting for the next (`u` first, `v` last).
    ///
    /// Such an edge is left out because no topological order survives it, and without one
    /// every later search may cover the whole graph: on a long fleet (20 robots visiting all
    /// goals of a 512 x 512 maze: 20 000 events, 100 000 searches) that took over a minute.
    /// The caller still keeps the dependency, so the cycle is in the result and is halved; the
    /// conflicts after it are oriented against the acyclic rest.
    fn add_edge(&mut self, u: usize, v: usize) -> std::result::Result<(), Vec<usize>> {
        if self.rank[u] < self.rank[v] {
            self.succ[u].push(v);
            self.pred[v].push(u);
            return Ok(());
        }
        let (lo, hi) = (self.rank[v], self.rank[u]);
        let (ahead, cycle) = self.collect(v, true, |r| r <= hi, u);
        if cycle {
            let mut events = vec![u];
            while let Some(&at) = events.last().filter(|&&at| at != v) {
                events.push(self.parent[at]);
            }
            return Err(events);
        }
        self.succ[u].push(v);
        self.pred[v].push(u);
        let (behind, _) = self.collect(u, false, |r| r >= lo, usize::MAX);
        // the events behind u, then those ahead of v, take the same ranks in that order
        let by_rank = |mut nodes: Vec<usize>, rank: &[usize]| {
            nodes.sort_unstable_by_key(|&n| rank[n]);
            nodes
        };
        let moved: Vec<usize> = by_rank(behind, &self.rank).into_iter().chain(by_rank(ahead, &self.rank)).collect();
        let mut ranks: Vec<usize> = moved.iter().map(|&n| self.rank[n]).collect();
        ranks.sort_unstable();
        for (n, r) in moved.into_iter().zip(ranks) {
            self.rank[n] = r;
        }
        Ok(())
    }

    /// Whether `to` can be reached from `from`.
    fn reaches(&mut self, from: usize, to: usize) -> bool {
        let top = self.rank[to];
        self.rank[from] <= top && self.collect(from, true, |r| r <= top, to).1
    }
}

/// Every pair of conflicting pieces `(robot a, piece, robot b, piece)` with `a < b`, sorted.
pub fn conflicts(routes: &[Route], reach: &[f64]) -> Vec<(usize, usize, usize, usize)> {
    let mut out = Vec::new();
    each_conflict(routes, reach, |a, ja, b, jb| out.push((a, ja, b, jb)));
    out.sort_unstable();
    out
}

/// Calls `f` with every pair of conflicting pieces `(robot a, piece, robot b, piece)`, `a < b`,
/// in no particular order (a long fleet has a million: [`derive_at`] neither keeps nor sorts them).
fn each_conflict(routes: &[Route], reach: &[f64], mut f: impl FnMut(usize, usize, usize, usize)) {
    // a sweep over the pieces by their left edge, each compared with those starting before
    // its right edge plus the largest reach sum
    let mut items: Vec<([f64; 4], usize, usize)> = Vec::new();
    for (r, route) in routes.iter().enumerate() {
        for j in 0..route.piece_count() {
            items.push((route.region(j).bounds(), r, j));
        }
    }
    items.sort_by(|a, b| a.0[0].total_cmp(&b.0[0]));
    let widest = 2.0 * reach.iter().copied().fold(0.0, f64::max);
    for (i, &(bi, ri, ji)) in items.iter().enumerate() {
        for &(bk, rk, jk) in &items[i + 1..] {
            if bk[0] > bi[2] + widest {
                break;
            }
            if rk == ri {
                continue;
            }
            let limit = reach[ri] + reach[rk] - CONFLICT_MARGIN;
            if bk[1] > bi[3] + limit || bi[1] > bk[3] + limit || bk[0] > bi[2] + limit {
                continue;
            }
            if routes[ri].region(ji).distance(&routes[rk].region(jk)) < limit {
                if ri < rk {
                    f(ri, ji, rk, jk);
                } else {
                    f(rk, jk, ri, ji);
                }
            }
        }
    }
}

/// Plan times closer than this are equal.
const TIE: f64 = 1e-9;

/// The dependencies of `routes` at the robots' `reach`, without the acyclicity check: one per
/// conflict, less those implied by another (waiting for a later piece of the same robot, from
/// an earlier piece).
///
/// The piece entered first in the plan goes first (ties by robot, then piece; a robot's first
/// piece is held from the start, entered before anything). When the plan leaves that piece
/// before the other is entered, this follows the plan and cannot close a cycle. When the plan
/// holds both at once (robots passing close while both move, or one starting as the other
/// arrives), these pairs are oriented after the others, in plan order, each the way that closes
/// no cycle with the order so far (first come first if both do or neither does; a robot's last
/// piece, which it never leaves, goes second, and its first, held from the start, first). A
/// pair that closes a cycle either way is left out of the order the later pairs are checked
/// against (it is in the result, where [`order`] finds the cycle).
pub fn derive_at(routes: &[Route], reach: &[f64]) -> Dependencies {
    orient(routes, reach).deps
}

/// What [`derive_at`] finds.
pub(super) struct Oriented {
    /// The dependencies.
    pub deps: Dependencies,
    /// The cycles some of them close, each one's events waiting for the next, as in
    /// [`Blocked::Cycle`] (the order of the others ignores the edges that close them).
    pub cycles: Vec<Events>,
    /// Events visited by the searches that kept the order.
    #[cfg(test)]
    pub visits: usize,
}

/// [`derive_at`], with the cycles found and the work done.
pub(super) fn orient(routes: &[Route], reach: &[f64]) -> Oriented {
    let entry = |r: usize, j: usize| if j == 0 { f64::NEG_INFINITY } else { routes[r].plan_entry(j) };
    let last = |r: usize, j: usize| j + 1 == routes[r].piece_count();
    let leave = |r: usize, j: usize| if last(r, j) { f64::INFINITY } else { routes[r].plan_entry(j + 1) };
    let mut graph = EventGraph::new(routes);
    // those the plan order orients, parked or not
    let (mut parked, mut ordered) = (Vec::new(), Vec::new());
    let mut overlapping = Vec::new();
    each_conflict(routes, reach, |a, ja, b, jb| {
        let a_first = (entry(a, ja), a, ja).partial_cmp(&(entry(b, jb), b, jb)).is_some_and(std::cmp::Ordering::is_lt);
        let (first, fj, then, tj) = if a_first { (a, ja, b, jb) } else { (b, jb, a, ja) };
        if leave(first, fj) < entry(then, tj) - TIE {
            if last(first, fj) { &mut parked } else { &mut ordered }.push((then, tj, first, fj));
        } else {
            overlapping.push((entry(then, tj), first, fj, then, tj));
        }
    });
    // A dependency implied by another adds no path to the graph (its edge joins two events
    // that the other's edge and the robots' own orders already join), so only the minimal ones
    // the plan order gives enter it: a long fleet has a million conflicts, a few thousand of
    // them minimal, and the graph is searched while the overlapping ones are oriented.
    let mut chosen = minimal(ordered);
    chosen.append(&mut parked);
    let mut cycles: Vec<Events> = Vec::new();
    let mut add = |graph: &mut EventGraph, then: usize, tj: usize, first: usize, fj: usize| {
        if !last(first, fj) {
            let (u, v) = (graph.node(first, fj + 1), graph.node(then, tj));
            if let Err(cycle) = graph.add_edge(u, v) {
                cycles.push(cycle.into_iter().map(|n| graph.event(n)).collect());
            }
        }
    };
    for &(then, tj, first, fj) in &chosen {
        add(&mut graph, then, tj, first, fj);
    }
    overlapping.sort_by(|x, y| x.0.total_cmp(&y.0).then((x.1, x.2, x.3, x.4).cmp(&(y.1, y.2, y.3, y.4))));
    for (_, first, fj, then, tj) in overlapping {
        // `first` cannot go first if it never leaves its piece, if the other holds its piece from
        // the start, or if the other entering its piece leads to `first` leaving its own (a cycle)
        let closes = |graph: &mut EventGraph, first: usize, fj: usize, then: usize, tj: usize| {
            last(first, fj) || tj == 0 || {
                let (from, to) = (graph.node(then, tj), graph.node(first, fj + 1));
                graph.reaches(from, to)
            }
        };
        let way = if closes(&mut graph, first, fj, then, tj) && !closes(&mut graph, then, tj, first, fj) {
            (first, fj, then, tj)
        } else {
            (then, tj, first, fj)
        };
        add(&mut graph, way.0, way.1, way.2, way.3);
        chosen.push(way);
    }
    let mut of_robot = vec![Vec::new(); routes.len()];
    for (then, piece, other, other_piece) in minimal(chosen) {
        of_robot[then].push(Dependency { piece, other, other_piece });
    }
    for deps in &mut of_robot {
        deps.sort_unstable();
    }
    let deps = Dependencies { halvings: routes.iter().map(|r| r.halvings).sum(), of_robot };
    Oriented {
        deps,
        cycles,
        #[cfg(test)]
        visits: graph.visits,
    }
}

/// The Pareto-minimal of dependencies `(waiting robot, its piece, robot waited for, its piece)`:
/// per pair of robots, those that no other implies by an earlier own piece or a later piece
/// waited for.
fn minimal(mut deps: Vec<(usize, usize, usize, usize)>) -> Vec<(usize, usize, usize, usize)> {
    // per pair: earliest own piece first, and for each, the latest piece waited for first
    deps.sort_unstable_by(|x, y| (x.0, x.2, x.1).cmp(&(y.0, y.2, y.1)).then(y.3.cmp(&x.3)));
    let mut out: Vec<(usize, usize, usize, usize)> = Vec::new();
    for d in deps {
        if out.last().is_none_or(|l| (l.0, l.2) != (d.0, d.2) || d.3 > l.3) {
            out.push(d);
        }
    }
    out
}

/// Why a set of dependencies cannot be followed.
#[derive(Debug, Clone, PartialEq)]
pub enum Blocked {
    /// These robots wait on each other in a cycle.
    Cycle {
        /// The robots of the cycle (indices, sorted).
        robots: Vec<usize>,
        /// Its events `(robot, piece entered)`, each waiting for the next.
        events: Vec<(usize, usize)>,
    },
    /// Robots `a` and `b` (indices) start closer than the sum of their reaches.
    Starts {
        /// The first robot.
        a: usize,
        /// The second.
        b: usize,
    },
    /// Robot `waiting` would wait at its piece for robot `parked`, which never leaves its last
    /// waypoint.
    Parked {
        /// The waiting robot (index).
        waiting: usize,
        /// Its piece.
        piece: usize,
        /// The parked robot (index).
        parked: usize,
    },
}

/// A topological order of the events "robot enters piece" (pairs `(robot, piece)`): each
/// robot's pieces in turn, and each piece after the pieces it depends on were left.
///
/// # Errors
/// [`Blocked`] if there is no such order.
///
/// # Panics
/// Never: the events left over by the sort all wait for one another.
pub fn order(routes: &[Route], deps: &Dependencies) -> std::result::Result<Events, Blocked> {
    let mut graph = EventGraph::new(routes);
    for (r, list) in deps.of_robot.iter().enumerate() {
        for d in list {
            if d.piece == 0 {
                return Err(Blocked::Starts { a: d.other.min(r), b: d.other.max(r) });
            }
            if d.other_piece + 1 >= routes[d.other].piece_count() {
                return Err(Blocked::Parked { waiting: r, piece: d.piece, parked: d.other });
            }
            let (u, v) = (graph.node(d.other, d.other_piece + 1), graph.node(r, d.piece));
            graph.succ[u].push(v);
        }
    }
    let total = graph.succ.len();
    let mut node_of = Vec::with_capacity(total);
    for (r, route) in routes.iter().enumerate() {
        node_of.extend((0..route.piece_count()).map(|j| (r, j)));
    }
    let mut pred: Vec<Vec<usize>> = vec![Vec::new(); total];
    for (u, list) in graph.succ.iter().enumerate() {
        for &v in list {
            pred[v].push(u);
        }
    }
    let succ = graph.succ;
    let mut indegree: Vec<usize> = pred.iter().map(Vec::len).collect();
    let mut ready: Vec<usize> = (0..total).filter(|&v| indegree[v] == 0).collect();
    let mut out = Vec::with_capacity(total);
    while let Some(v) = ready.pop() {
        out.push(node_of[v]);
        for &w in &succ[v] {
            indegree[w] -= 1;
            if indegree[w] == 0 {
                ready.push(w);
            }
        }
    }
    if out.len() == total {
        return Ok(out);
    }
    // walk back along unfinished predecessors until a node repeats: that closes a cycle
    let mut at = (0..total).find(|&v| indegree[v] > 0).expect("an unfinished event");
    let mut seen = vec![usize::MAX; total];
    let mut walk = Vec::new();
    while seen[at] == usize::MAX {
        seen[at] = walk.len();
        walk.push(at);
        at = *pred[at].iter().find(|&&p| indegree[p] > 0).expect("an unfinished predecessor");
    }
    let events: Vec<(usize, usize)> = walk[seen[at]..].iter().map(|&v| node_of[v]).collect();
    let mut robots: Vec<usize> = events.iter().map(|e| e.0).collect();
    robots.sort_unstable();
    robots.dedup();
    Err(Blocked::Cycle { robots, events })
}

/// The dependency graph of `routes` and an order of its events, halving the segments of each
/// cycle until there is none. `reach` gives the robots' reaches on routes with halved segments
/// (a controller that strays from its pieces strays differently from smaller ones).
///
/// # Errors
/// [`PlanError::NotExecutable`] for a cycle that halving does not break (see the module docs)
/// or a robot that would wait for a parked one.
pub fn derive(routes: &[Route], reach: impl Fn(&[Route]) -> Vec<f64>) -> Result<(Vec<Route>, Dependencies, Events)> {
    derive_rounds(routes, reach).map(|(routes, deps, events, _)| (routes, deps, events))
}

/// [`derive`], with the number of times it oriented the conflicts of the whole fleet.
pub(super) fn derive_rounds(
    routes: &[Route],
    reach: impl Fn(&[Route]) -> Vec<f64>,
) -> Result<(Vec<Route>, Dependencies, Events, usize)> {
    let mut current: Vec<Route> = routes.to_vec();
    let mut rounds = 0;
    loop {
        rounds += 1;
        let Oriented { deps, cycles, .. } = orient(&current, &reach(&current));
        let blocked = match order(&current, &deps) {
            Ok(events) => return Ok((current, deps, events, rounds)),
            Err(blocked) => blocked,
        };
        let Blocked::Cycle { events, .. } = &blocked else {
            return Err(not_executable(&current, &blocked));
        };
        let own = halvable(&current, [events]);
        if own.is_empty() || deps.halvings >= MAX_HALVINGS {
            return Err(not_executable(&current, &blocked));
        }
        // The cycles met while orienting are halved in the same round as the one `order`
        // found: every round orients all conflicts anew (a million for a long fleet), and one
        // cycle a round took as many rounds as the fleet has close passes (dozens). Near the
        // budget, only that one is halved, so that the last halvings go to a cycle still there.
        let all = halvable(&current, std::iter::once(events).chain(&cycles));
        let count = |h: &BTreeMap<usize, Vec<usize>>| h.values().map(Vec::len).sum::<usize>();
        let halve = if deps.halvings + count(&all) <= MAX_HALVINGS { all } else { own };
        for (r, segments) in halve {
            current[r] = current[r].halved(&segments);
        }
    }
}

/// Per robot, the segments (sorted, distinct) that the `cycles` enter or leave, less those too
/// short to halve.
fn halvable<'a>(routes: &[Route], cycles: impl IntoIterator<Item = &'a Events>) -> BTreeMap<usize, Vec<usize>> {
    let mut halve: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for &(r, j) in cycles.into_iter().flatten() {
        for p in [j, j.saturating_sub(1)] {
            if let Piece::Segment(k) = Piece::of(p) {
                if routes[r].segment_length(k) > MIN_PIECE {
                    halve.entry(r).or_default().push(k);
                }
            }
        }
    }
    for segments in halve.values_mut() {
        segments.sort_unstable();
        segments.dedup();
    }
    halve
}

/// The error for dependencies that cannot be followed, with robot ids and piece names.
pub fn not_executable(routes: &[Route], blocked: &Blocked) -> PlanError {
    match blocked {
        Blocked::Cycle { robots, events } => {
            let ids: Vec<usize> = robots.iter().map(|&r| routes[r].robot).collect();
            let names: Vec<String> = ids.iter().map(ToString::to_string).collect();
            let chain: Vec<String> = events
                .iter()
                .rev()
                .take(8)
                .map(|&(r, j)| format!("robot {} enters {}", routes[r].robot, label(&routes[r], j)))
                .collect();
            PlanError::NotExecutable {
                message: format!(
                    "robots {} would wait for each other in a cycle ({}{}; {} segments halved): their routes pass \
                     closer than twice the robot radius in both orders; plan them with the robot's radius \
                     (--robot-radius)",
                    names.join(", "),
                    chain.join(", then "),
                    if events.len() > 8 { ", ..." } else { "" },
                    routes.iter().map(|r| r.halvings).sum::<usize>()
                ),
                robots: ids,
            }
        }
        &Blocked::Starts { a, b } => {
            let (a, b) = (routes[a].robot, routes[b].robot);
            PlanError::NotExecutable {
                message: format!("robots {a} and {b} start closer than twice the robot radius"),
                robots: vec![a, b],
            }
        }
        &Blocked::Parked { waiting, piece, parked } => {
            let (w, p) = (routes[waiting].robot, routes[parked].robot);
            let last = routes[parked].points[routes[parked].points.len() - 1];
            PlanError::NotExecutable {
                message: format!(
                    "robot {w} would wait for ever at {} for robot {p}, which stays at its last waypoint ({}, {}) \
                     closer than twice the robot radius to it: plan them with the robot's radius (--robot-radius)",
                    label(&routes[waiting], piece),
                    last.x,
                    last.y
                ),
                robots: vec![w, p],
            }
        }
    }
}
