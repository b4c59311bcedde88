//! The paper's reactive multi-robot method (Section 5.2, Figure 5): every robot steps with its
//! own BNM toward its current target, and boundary nodes that another robot's disk touches
//! count as blocked, so the robot turns aside until it has passed.
//!
//! Lock-step motion model. All robots step together; in one step each robot either stays or
//! makes one unit move to a boundary node (Eq. 4). A step lasts `sqrt 2` time units when some
//! robot moves diagonally in it and 1 otherwise, and every moving robot moves uniformly over
//! the whole step, so no robot is ever faster than 1 cell per time unit. Because all robots
//! share the step times, two robots move linearly over the same interval in every step and
//! their closest approach in it is solved exactly ([`min_distance`]).
//!
//! One step. The robots decide in a fixed priority order. A robot's wish is the next cell of
//! its BNM path to its target (computed with [`Bnm`] on the static map, with parked robots as
//! obstacles, and recomputed after every deviation). A boundary node is blocked for this step
//! when the move to it is not a free move of the collision model, or when, during the step,
//! the robot would come closer than `2 r` to another robot: to the move a robot that decided
//! before it has chosen, or to the position of a robot that has not decided yet (which, if it
//! later moves, tests its move against this one). Staying put never conflicts: every chosen
//! move was tested against it. So each step keeps every pair `2 r` apart in continuous time,
//! and every plan passes `verify::fleet`.
//!
//! When the wished node is blocked by robots that are moving, the robot waits behind them
//! (at most [`PATIENCE`] steps); otherwise, or after that, it turns aside: it takes the free
//! boundary node of lowest potential other than the blocked one and the one it came from, from
//! which its BNM reaches the target, and follows the BNM from there. When nothing is free it
//! waits, as the BNM does when it is stuck.
//!
//! A robot that does not reach its next target within [`STEPS_PER_FREE_CELL`] steps per free
//! cell of the map (at least [`STEPS_MIN`]) is blocked: the fleet is simulated again with that
//! robot deciding first (priority inheritance), or, when that order was tried already or
//! [`MAX_ORDERS`] orders were, with that robot staying at its start (the convention for robots
//! that could not be planned; it fails with [`Failure::FleetBlocked`]), until every remaining
//! robot arrives. When the run's [`Termination`]
//! stops it, unfinished robots fail with [`Failure::Stopped`] at their starts, and finished
//! robots whose trajectories would come near those starts are dropped as well.

use std::sync::Arc;

use super::reservations::{min_distance, min_separation, Waypoint};
use super::task::{RobotTask, Schedule};
use crate::cell::{Cell, Point};
use crate::map::collision::{CollisionModel, DIRECTIONS};
use crate::map::grid::OccupancyGrid;
use crate::segment::bnm::{Bnm, BnmStatus};
use crate::segment::potential::Potential;
use crate::settings::PotentialKind;
use crate::solution::Failure;
use crate::termination::{Stop, Termination};

/// Steps a robot may take toward one target per free cell of the map before it fails.
pub const STEPS_PER_FREE_CELL: usize = 2;

/// The smallest step budget per target, for tiny maps.
pub const STEPS_MIN: usize = 256;

/// Steps a robot waits behind robots that are moving before it turns aside.
pub const PATIENCE: usize = 2;

/// Priority orders simulated before robots that are still blocked stay at their starts.
pub const MAX_ORDERS: usize = 8;

/// Steps between polls of the run's termination.
const POLL_STEPS: usize = 32;

/// What a robot is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    /// On its way to `targets[next]`.
    Active,
    /// Parked at its last target.
    Done,
    /// Staying at its start for the whole plan (failed in an earlier simulation).
    Frozen,
}

/// One robot during a simulation.
#[derive(Debug, Clone)]
struct Robot {
    state: State,
    at: Cell,
    /// The cell it came from (not taken when turning aside).
    prev: Option<Cell>,
    /// Index of the current target.
    next: usize,
    /// The BNM path followed (it starts at `route[pos]`, the robot's cell).
    route: Vec<Cell>,
    pos: usize,
    /// Whether the route is still to be followed (false: recompute it).
    route_valid: bool,
    /// Where the route was computed from (a failed computation is not repeated there).
    route_from: Cell,
    moved_last: bool,
    waits: usize,
    leg_steps: usize,
    /// Timed positions, one per step plus the start.
    points: Vec<Waypoint>,
    /// Index in `points` where each reached target was reached.
    leg_ends: Vec<usize>,
}

/// How one simulation ended.
enum Outcome {
    /// Every robot that was not frozen arrived.
    Arrived,
    /// A robot ran out of steps.
    Blocked(usize, Failure),
    /// The run stopped.
    Stopped(Stop),
}

/// The shared inputs and the route state of one simulation.
struct Sim<'a> {
    model: &'a CollisionModel,
    tasks: &'a [RobotTask],
    radius: f64,
    potential: PotentialKind,
    stop: &'a Termination,
    budget: usize,
    bnm: Bnm,
    /// The model with parked robots as obstacles (routes only; `None`: no robot parked).
    route_model: Option<CollisionModel>,
    /// Parked or frozen robots when `route_model` was built.
    modelled: usize,
    robots: Vec<Robot>,
    time: f64,
}

impl Sim<'_> {
    /// Whether `robot` moving from `from` to `to` this step keeps `2 r` from every other robot,
    /// given the moves decided so far (`next`); otherwise the robots in the way.
    fn blockers(&self, robot: usize, from: Cell, to: Cell, next: &[Option<Cell>]) -> Vec<usize> {
        let min_sep = min_separation(self.radius);
        let (a, b) = (from.centre(), to.centre());
        let mut out = Vec::new();
        for (j, other) in self.robots.iter().enumerate() {
            if j == robot {
                continue;
            }
            let (c, d) = (other.at.centre(), next[j].unwrap_or(other.at).centre());
            let d0 = (a.x - c.x, a.y - c.y);
            let dv = ((b.x - a.x) - (d.x - c.x), (b.y - a.y) - (d.y - c.y));
            if min_distance(d0, dv, 1.0) < min_sep {
                out.push(j);
            }
        }
        out
    }

    /// Whether `cells` pass closer than `2 r` to a parked or frozen robot.
    fn near_parked(&self, cells: &[Cell]) -> bool {
        let min_sep = min_separation(self.radius);
        self.robots.iter().filter(|r| r.state != State::Active).any(|r| {
            let p = r.at.centre();
            cells.iter().any(|c| c.centre().distance(p) < min_sep)
        })
    }

    /// A robot has parked: the routes that pass near it are recomputed (around it).
    fn parked_at(&mut self, at: Cell) {
        let min_sep = min_separation(self.radius);
        for r in self.robots.iter_mut().filter(|r| r.state == State::Active) {
            if r.route.iter().skip(r.pos).any(|c| c.centre().distance(at.centre()) < min_sep) {
                r.route_valid = false;
            }
        }
    }

    /// Rebuilds the route model with every parked or frozen robot as an obstacle: the cells
    /// whose centres are closer than `2 r` to its centre.
    fn rebuild_route_model(&mut self) {
        let grid = self.model.grid();
        let mut blocked = grid.blocked().to_vec();
        let reach = (2.0 * self.radius).ceil() as i64;
        let min_sep = min_separation(self.radius);
        let parked: Vec<Cell> = self.robots.iter().filter(|r| r.state != State::Active).map(|r| r.at).collect();
        for &at in &parked {
            for y in at.y - reach..=at.y + reach {
                for x in at.x - reach..=at.x + reach {
                    let c = Cell::new(x, y);
                    if grid.contains(x, y) && (c == at || c.centre().distance(at.centre()) < min_sep) {
                        blocked[grid.index(c)] = true;
                    }
                }
            }
        }
        self.route_model = OccupancyGrid::new(grid.width(), grid.height(), blocked, grid.cell_count())
            .and_then(|g| CollisionModel::new(Arc::new(g), self.model.clearance()))
            .ok();
        self.modelled = parked.len();
    }

    /// The BNM path from `from` to `to`, around parked robots if possible, else on the map.
    /// The route model (the map with parked robots) is rebuilt only when a path on the map or
    /// on an older route model passes near a robot parked since.
    fn bnm_path(&mut self, from: Cell, to: Cell) -> Option<Vec<Cell>> {
        let never = Termination::never();
        let parked = self.robots.iter().filter(|r| r.state != State::Active).count();
        for attempt in 0..2 {
            let model = self.route_model.as_ref().unwrap_or(self.model);
            let p = self.bnm.find_path(model, from, to, self.potential, &never);
            let reached = p.status == BnmStatus::Reached;
            if attempt == 0 && self.modelled < parked && (!reached || self.near_parked(&p.cells)) {
                self.rebuild_route_model();
                continue;
            }
            if reached {
                return Some(p.cells);
            }
            break;
        }
        // the route model found nothing: the map without parked robots
        self.route_model.as_ref()?;
        let p = self.bnm.find_path(self.model, from, to, self.potential, &never);
        (p.status == BnmStatus::Reached).then_some(p.cells)
    }

    /// Makes sure `robot` has a current route from where it stands.
    fn ensure_route(&mut self, robot: usize) {
        let r = &self.robots[robot];
        let current = r.route.get(r.pos) == Some(&r.at) || (r.route.is_empty() && r.route_from == r.at);
        if r.route_valid && current {
            return;
        }
        let (at, to) = (r.at, self.tasks[robot].targets[r.next]);
        let route = self.bnm_path(at, to).unwrap_or_default();
        let r = &mut self.robots[robot];
        r.route = route;
        r.pos = 0;
        r.route_valid = true;
        r.route_from = at;
    }

    /// Where `robot` goes this step (its own cell: it waits).
    fn decide(&mut self, robot: usize, next: &[Option<Cell>]) -> Cell {
        self.ensure_route(robot);
        let r = &self.robots[robot];
        let at = r.at;
        let Some(&wish) = r.route.get(r.pos + 1) else {
            return at;
        };
        let in_way = self.blockers(robot, at, wish, next);
        if in_way.is_empty() {
            let r = &mut self.robots[robot];
            r.pos += 1;
            return wish;
        }
        let moving = in_way.iter().all(|&j| match next[j] {
            Some(c) => c != self.robots[j].at,
            None => self.robots[j].moved_last,
        });
        if moving && r.waits < PATIENCE {
            return at;
        }
        self.turn_aside(robot, wish, next).unwrap_or(at)
    }

    /// The free boundary node of lowest potential (not `blocked`, not the cell the robot came
    /// from) from which the BNM reaches the target; the route continues from there.
    fn turn_aside(&mut self, robot: usize, blocked: Cell, next: &[Option<Cell>]) -> Option<Cell> {
        let r = &self.robots[robot];
        let (at, prev) = (r.at, r.prev);
        let target = self.tasks[robot].targets[r.next];
        let origin = r.route.first().copied().unwrap_or(at);
        let potential = Potential::new(self.potential, origin.centre(), target.centre());
        let index = self.model.grid().index(at);
        let mut nodes: Vec<(f64, Cell)> = (0..8)
            .filter(|&k| self.model.can_move(index, k))
            .map(|k| Cell::new(at.x + DIRECTIONS[k].0, at.y + DIRECTIONS[k].1))
            .filter(|&c| c != blocked && Some(c) != prev)
            .filter(|&c| self.blockers(robot, at, c, next).is_empty())
            .map(|c| (potential.at(c.centre()), c))
            .collect();
        nodes.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (_, c) in nodes {
            if let Some(route) = self.bnm_path(c, target) {
                let r = &mut self.robots[robot];
                r.route = route;
                r.pos = 0;
                r.route_valid = true;
                r.route_from = c;
                return Some(c);
            }
        }
        None
    }

    /// Marks targets reached by `robot` where it stands; parks it after the last.
    fn arrive(&mut self, robot: usize) -> bool {
        let targets = &self.tasks[robot].targets;
        let r = &mut self.robots[robot];
        let mut parked = false;
        while r.state == State::Active && targets.get(r.next) == Some(&r.at) {
            r.leg_ends.push(r.points.len() - 1);
            r.next += 1;
            r.leg_steps = 0;
            r.route.clear();
            r.route_valid = false;
            if r.next == targets.len() {
                r.state = State::Done;
                parked = true;
            }
        }
        if r.state == State::Active && targets.is_empty() {
            // nothing to do: parked where it starts
            r.state = State::Done;
            parked = true;
        }
        parked
    }

    /// Runs the fleet until every robot has arrived, one runs out of steps, or the run stops.
    fn run(&mut self, order: &[usize]) -> Outcome {
        let m = self.robots.len();
        for r in 0..m {
            if self.arrive(r) {
                self.parked_at(self.robots[r].at);
            }
        }
        let mut step = 0usize;
        while self.robots.iter().any(|r| r.state == State::Active) {
            if step % POLL_STEPS == 0 {
                if let Some(why) = self.stop.reason() {
                    return Outcome::Stopped(why);
                }
            }
            step += 1;
            let mut next: Vec<Option<Cell>> = vec![None; m];
            for &r in order {
                let to = if self.robots[r].state == State::Active { self.decide(r, &next) } else { self.robots[r].at };
                next[r] = Some(to);
            }
            let diagonal =
                (0..m).any(|r| next[r].is_some_and(|c| c.x != self.robots[r].at.x && c.y != self.robots[r].at.y));
            self.time += if diagonal { std::f64::consts::SQRT_2 } else { 1.0 };
            let mut out_of_steps = None;
            for &r in order {
                let to = next[r].unwrap_or(self.robots[r].at);
                let time = self.time;
                let rb = &mut self.robots[r];
                if rb.state != State::Active {
                    continue;
                }
                let moved = to != rb.at;
                if moved {
                    rb.prev = Some(rb.at);
                    rb.waits = 0;
                } else {
                    rb.waits += 1;
                }
                rb.moved_last = moved;
                rb.at = to;
                rb.points.push(Waypoint { t: time, p: to.centre() });
                rb.leg_steps += 1;
                if self.arrive(r) {
                    self.parked_at(self.robots[r].at);
                }
                let rb = &self.robots[r];
                if rb.state == State::Active && rb.leg_steps > self.budget {
                    out_of_steps = Some(r);
                }
            }
            if let Some(r) = out_of_steps {
                let rb = &self.robots[r];
                let to = self.tasks[r].targets[rb.next];
                let near: Vec<usize> = (0..m)
                    .filter(|&j| {
                        j != r && self.robots[j].at.centre().distance(rb.at.centre()) < 2.0 * self.radius + 2.0
                    })
                    .collect();
                let message = format!(
                    "robot {r}: reactive BNM did not reach ({}, {}) within {} steps (at ({}, {}) at t = {:.2}; robots nearby: {near:?})",
                    to.x, to.y, self.budget, rb.at.x, rb.at.y, self.time
                );
                return Outcome::Blocked(r, Failure::FleetBlocked { robot: r, message });
            }
        }
        Outcome::Arrived
    }
}

/// Drops consecutive equal positions inside a wait (its first and last point stay).
fn compress(points: &[Waypoint]) -> Vec<Waypoint> {
    let mut out: Vec<Waypoint> = Vec::with_capacity(points.len());
    for (k, w) in points.iter().enumerate() {
        let inner_wait = k > 0 && k + 1 < points.len() && points[k - 1].p == w.p && points[k + 1].p == w.p;
        if !inner_wait {
            out.push(*w);
        }
    }
    out
}

/// The legs of a finished robot.
fn legs_of(robot: &Robot) -> Vec<Vec<Waypoint>> {
    let mut legs = Vec::with_capacity(robot.leg_ends.len());
    let mut from = 0;
    for &end in &robot.leg_ends {
        legs.push(compress(&robot.points[from..=end]));
        from = end;
    }
    legs
}

/// Whether a trajectory keeps `2 r` from a robot standing at `p` all the time.
fn clear_of(legs: &[Vec<Waypoint>], p: Point, radius: f64) -> bool {
    let min_sep = min_separation(radius);
    legs.iter().flatten().collect::<Vec<_>>().windows(2).all(|w| {
        let d0 = (w[0].p.x - p.x, w[0].p.y - p.y);
        min_distance(d0, (w[1].p.x - w[0].p.x, w[1].p.y - w[0].p.y), 1.0) >= min_sep
    }) && legs.iter().flatten().all(|w| w.p.distance(p) >= min_sep)
}

/// The step budget per target on `model`: [`STEPS_PER_FREE_CELL`] per free cell.
pub fn step_budget(model: &CollisionModel) -> usize {
    let grid = model.grid();
    let free = (0..grid.cell_count()).filter(|&i| model.is_free_cell(grid.cell(i))).count();
    (STEPS_PER_FREE_CELL * free).max(STEPS_MIN)
}

/// Plans the fleet reactively (see the module documentation): robots decide in `order` each
/// step, each following its BNM under `potential`. Returns one schedule per robot, in the
/// format of [`super::prioritized::plan_fleet`]: robots that failed stay at their starts.
pub fn plan_reactive(
    model: &CollisionModel,
    tasks: &[RobotTask],
    order: &[usize],
    radius: f64,
    potential: PotentialKind,
    stop: &Termination,
) -> Vec<Schedule> {
    let m = tasks.len();
    let budget = step_budget(model);
    let mut failures: Vec<Option<Failure>> = vec![None; m];
    let mut order = order.to_vec();
    let mut tried = vec![order.clone()];
    loop {
        let robots = tasks
            .iter()
            .zip(&failures)
            .map(|(t, f)| Robot {
                state: if f.is_some() { State::Frozen } else { State::Active },
                at: t.start,
                prev: None,
                next: 0,
                route: Vec::new(),
                pos: 0,
                route_valid: false,
                route_from: t.start,
                moved_last: false,
                waits: 0,
                leg_steps: 0,
                points: vec![Waypoint { t: 0.0, p: t.start.centre() }],
                leg_ends: Vec::new(),
            })
            .collect();
        let mut sim = Sim {
            model,
            tasks,
            radius,
            potential,
            stop,
            budget,
            bnm: Bnm::new(model.grid().cell_count()),
            route_model: None,
            modelled: 0,
            robots,
            time: 0.0,
        };
        let mut stopped = None;
        match sim.run(&order) {
            Outcome::Blocked(r, why) => {
                // first the blocked robot decides first (priority inheritance); when that order
                // was tried already, it stays at its start
                let mut first = vec![r];
                first.extend(order.iter().copied().filter(|&j| j != r));
                if tried.len() < MAX_ORDERS && !tried.contains(&first) {
                    tried.push(first.clone());
                    order = first;
                } else {
                    failures[r] = Some(why);
                }
                continue;
            }
            Outcome::Arrived => {}
            Outcome::Stopped(why) => {
                stopped = Some(why);
                for (r, robot) in sim.robots.iter().enumerate() {
                    if robot.state == State::Active {
                        failures[r] = Some(Failure::Stopped(why));
                    }
                }
            }
        }
        let mut legs: Vec<Vec<Vec<Waypoint>>> = sim.robots.iter().map(legs_of).collect();
        // robots that stay at their starts: the others must keep clear of them (this only
        // drops robots when the run stopped mid-way; a full simulation already avoided them)
        loop {
            let mut dropped = false;
            for r in 0..m {
                if failures[r].is_some() {
                    continue;
                }
                let hit =
                    (0..m).find(|&j| failures[j].is_some() && !clear_of(&legs[r], tasks[j].start.centre(), radius));
                if hit.is_some() {
                    failures[r] = Some(Failure::Stopped(stopped.unwrap_or(Stop::TimeLimit)));
                    legs[r].clear();
                    dropped = true;
                }
            }
            if !dropped {
                break;
            }
        }
        return (0..m)
            .map(|r| {
                let failure = failures[r].take();
                let legs = if failure.is_some() { vec![] } else { std::mem::take(&mut legs[r]) };
                let guided = vec![failure.is_none(); legs.len()];
                Schedule { legs, guided, failure, reordered: false }
            })
            .collect();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fleet::prioritized::flatten;
    use crate::verify::fleet::{check_fleet, FleetTrajectory, TimedPoint};

    fn model(rows: &[&str]) -> CollisionModel {
        CollisionModel::new(Arc::new(OccupancyGrid::from_rows(rows).unwrap()), 0.5).unwrap()
    }

    fn task(start: (i64, i64), targets: &[(i64, i64)]) -> RobotTask {
        RobotTask {
            start: Cell::new(start.0, start.1),
            targets: targets.iter().map(|&(x, y)| Cell::new(x, y)).collect(),
            guides: vec![None; targets.len()],
        }
    }

    fn plan(model: &CollisionModel, tasks: &[RobotTask], stop: &Termination) -> Vec<Schedule> {
        let order: Vec<usize> = (0..tasks.len()).collect();
        plan_reactive(model, tasks, &order, 0.5, PotentialKind::DEFAULT, stop)
    }

    /// The trajectories as the checker sees them (failed robots at their starts).
    fn trajectories(tasks: &[RobotTask], schedules: &[Schedule]) -> Vec<FleetTrajectory> {
        tasks
            .iter()
            .zip(schedules)
            .enumerate()
            .map(|(r, (t, s))| FleetTrajectory {
                robot: r,
                points: flatten(t.start, &s.legs).iter().map(|w| TimedPoint { t: w.t, p: w.p }).collect(),
            })
            .collect()
    }

    /// Checks the plan with the independent checker, every planned robot visiting its targets.
    fn assert_valid(model: &CollisionModel, tasks: &[RobotTask], schedules: &[Schedule]) {
        let visits: Vec<(usize, Point)> = tasks
            .iter()
            .zip(schedules)
            .enumerate()
            .filter(|(_, (_, s))| s.failure.is_none())
            .flat_map(|(r, (t, _))| t.targets.iter().map(move |c| (r, c.centre())))
            .collect();
        let report = check_fleet(model.grid(), 0.5, 0.5, 1.0, &trajectories(tasks, schedules), &visits);
        assert!(report.is_valid(), "{:?}", report.problems);
        for (t, s) in tasks.iter().zip(schedules) {
            if s.failure.is_none() {
                assert_eq!(s.legs.len(), t.targets.len());
                assert_eq!(s.legs.last().and_then(|l| l.last()).map(|w| w.p), t.targets.last().map(|c| c.centre()));
            }
        }
    }

    const OPEN: [&str; 7] = [
        "............",
        "............",
        "............",
        "............",
        "............",
        "............",
        "............",
    ];

    #[test]
    fn a_robot_without_targets_stays_parked() {
        let m = model(&OPEN);
        let tasks = [task((1, 3), &[(10, 3)]), task((5, 3), &[])];
        let s = plan(&m, &tasks, &Termination::never());
        assert!(s.iter().all(|s| s.failure.is_none()));
        assert!(s[1].legs.is_empty());
        assert_valid(&m, &tasks, &s);
    }

    #[test]
    fn head_on_in_open_space_turns_aside() {
        let m = model(&OPEN);
        let tasks = [task((1, 3), &[(10, 3)]), task((10, 3), &[(1, 3)])];
        let s = plan(&m, &tasks, &Termination::never());
        assert!(s.iter().all(|s| s.failure.is_none()), "{:?}", s.iter().map(|s| &s.failure).collect::<Vec<_>>());
        assert_valid(&m, &tasks, &s);
        // somebody left the row to let the other pass
        let off_row = s.iter().flat_map(|s| s.legs.iter().flatten()).any(|w| w.p.y != 3.0);
        assert!(off_row);
        // and it did not take long: a detour of a few steps
        let makespan = s.iter().filter_map(|s| s.legs.last()).filter_map(|l| l.last()).map(|w| w.t).fold(0.0, f64::max);
        assert!(makespan < 9.0 + 8.0, "makespan {makespan}");
    }

    #[test]
    fn crossing_diagonals_wait_although_the_ends_are_apart() {
        // both moves start and end 1 = 2 r apart but cross at (0.5, 0.5) half-way through
        let m = model(&["...", "...", "..."]);
        let tasks = [task((0, 0), &[(1, 1)]), task((1, 0), &[(0, 1)])];
        let s = plan(&m, &tasks, &Termination::never());
        assert!(s.iter().all(|s| s.failure.is_none()));
        assert_valid(&m, &tasks, &s);
        let leaves = |s: &Schedule| s.legs[0].iter().find(|w| w.p != s.legs[0][0].p).map(|w| w.t);
        assert_ne!(leaves(&s[0]), leaves(&s[1]), "they did not move at once");
    }

    #[test]
    fn crossing_and_swapping_robots_never_collide() {
        let m = model(&OPEN);
        let tasks =
            [task((0, 3), &[(11, 3)]), task((11, 3), &[(0, 3)]), task((5, 0), &[(5, 6)]), task((6, 6), &[(6, 0)])];
        let s = plan(&m, &tasks, &Termination::never());
        assert!(s.iter().all(|s| s.failure.is_none()));
        assert_valid(&m, &tasks, &s);
    }

    #[test]
    fn steps_respect_the_speed_limit_and_share_times() {
        let m = model(&OPEN);
        // one robot moves diagonally, the other straight: the straight one is slower then
        let tasks = [task((0, 0), &[(4, 4)]), task((0, 6), &[(8, 6)])];
        let s = plan(&m, &tasks, &Termination::never());
        assert_valid(&m, &tasks, &s);
        for leg in s.iter().flat_map(|s| &s.legs) {
            for w in leg.windows(2) {
                assert!(w[0].p.distance(w[1].p) <= (w[1].t - w[0].t) * (1.0 + 1e-12));
            }
        }
    }

    #[test]
    fn several_targets_and_a_wall() {
        let rows = ["..........", "....@.....", "....@.....", "....@.....", "....@.....", ".........."];
        let m = model(&rows);
        let tasks = [task((1, 3), &[(8, 3), (1, 3)]), task((8, 2), &[(1, 2), (8, 2)])];
        let s = plan(&m, &tasks, &Termination::never());
        assert!(s.iter().all(|s| s.failure.is_none()));
        assert_valid(&m, &tasks, &s);
    }

    #[test]
    fn head_on_in_a_corridor_fails_typed_and_stays_valid() {
        let rows = ["@@@@@@@@@@", "..........", "@@@@@@@@@@"];
        let m = model(&rows);
        let tasks = [task((0, 1), &[(9, 1)]), task((9, 1), &[(0, 1)])];
        let s = plan(&m, &tasks, &Termination::never());
        let blocked = s.iter().filter(|s| matches!(s.failure, Some(Failure::FleetBlocked { .. }))).count();
        assert!(blocked >= 1);
        let msg = s.iter().find_map(|s| s.failure.as_ref()).map(ToString::to_string).unwrap_or_default();
        assert!(msg.contains("within") && msg.contains("steps"), "{msg}");
        assert_valid(&m, &tasks, &s);
    }

    #[test]
    fn a_stopped_run_reports_stopped_robots() {
        let m = model(&OPEN);
        let tasks = [task((1, 3), &[(10, 3)]), task((10, 3), &[(1, 3)])];
        let stop = Termination::within_seconds(Some(0.0));
        std::thread::sleep(std::time::Duration::from_millis(2));
        let s = plan(&m, &tasks, &stop);
        assert!(s.iter().all(|s| matches!(s.failure, Some(Failure::Stopped(_)))));
        assert_valid(&m, &tasks, &s);
    }

    #[test]
    fn compress_keeps_the_ends_of_waits() {
        let p = |t: f64, x: f64| Waypoint { t, p: Point::new(x, 0.0) };
        let pts = [p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0), p(3.0, 1.0), p(4.0, 1.0)];
        assert_eq!(compress(&pts), vec![p(0.0, 0.0), p(2.0, 0.0), p(3.0, 1.0), p(4.0, 1.0)]);
    }
}
