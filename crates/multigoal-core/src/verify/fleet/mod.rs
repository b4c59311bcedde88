//! The independent fleet-plan checker: timed trajectories of several disk robots.
//!
//! Motion model: each robot follows its timed points `(t, x, y)` piecewise linearly in time,
//! sits at its first point before its first time and stays parked at its last point until the
//! latest end time of the fleet. Robots are disks of radius `r`; two robots conflict when their
//! centres come closer than `2 r` at any real time. The separation of each pair is solved exactly
//! on every interval where both move linearly (the squared distance is a quadratic in time), not
//! by sampling. Obstacle clearance uses the checker's own geometry, [`verify::piece_is_free`];
//! nothing here is shared with the planners' collision or conflict code.
//!
//! [`verify::piece_is_free`]: crate::verify::plan::piece_is_free

use crate::cell::Point;
use crate::map::grid::OccupancyGrid;
use crate::verify::plan::piece_is_free;

/// Absolute tolerance on distances and times.
const TOL: f64 = 1e-9;
/// Relative tolerance on the speed limit.
const SPEED_TOL: f64 = 1e-9;
/// Tolerance for a goal being passed.
const GOAL_TOL: f64 = 1e-6;
/// Pieces per time-space window used to prune the pairwise sweep.
const WINDOW: usize = 32;

/// A point of a trajectory at a time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimedPoint {
    /// Time.
    pub t: f64,
    /// Position of the robot centre at time `t`.
    pub p: Point,
}

impl TimedPoint {
    /// A timed point from its time and coordinates.
    pub const fn new(t: f64, x: f64, y: f64) -> Self {
        Self { t, p: Point::new(x, y) }
    }
}

/// The timed trajectory of one robot.
#[derive(Debug, Clone, PartialEq)]
pub struct FleetTrajectory {
    /// Robot id (used in reports and to match `visits`).
    pub robot: usize,
    /// Timed points, times non-decreasing (equal only for equal positions), starting at 0.
    pub points: Vec<TimedPoint>,
}

/// Two robots closer than `2 r`: one maximal time interval of violation, reported at the earliest
/// time of closest approach within it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FleetConflict {
    /// First robot id.
    pub a: usize,
    /// Second robot id.
    pub b: usize,
    /// Earliest time at which the minimum distance of the violating interval is attained.
    pub t: f64,
    /// Minimum centre distance over the violating interval.
    pub distance: f64,
    /// Position of robot `a` at time `t`.
    pub at_a: Point,
    /// Position of robot `b` at time `t`.
    pub at_b: Point,
}

/// One thing wrong with a fleet plan.
#[derive(Debug, Clone, PartialEq)]
pub struct FleetProblem {
    /// Robot concerned, if any (for a conflict: the first robot of the pair).
    pub robot: Option<usize>,
    /// Short machine-readable kind (`conflict`, `collision`, `speed`, `time`, `goal`).
    pub kind: &'static str,
    /// Human-readable explanation with coordinates.
    pub message: String,
}

/// The fleet checker's verdict.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FleetReport {
    /// Every problem found, conflicts included (empty: the plan is valid).
    pub problems: Vec<FleetProblem>,
    /// Every robot-robot conflict, in pair order then time order.
    pub conflicts: Vec<FleetConflict>,
    /// Number of robot pairs whose separation was established (pruned or swept).
    pub pairs_checked: usize,
    /// Number of time intervals on which the separation was solved exactly.
    pub intervals_checked: usize,
}

impl FleetReport {
    /// Whether no problem and no conflict was found.
    pub fn is_valid(&self) -> bool {
        self.problems.is_empty() && self.conflicts.is_empty()
    }

    fn add(&mut self, robot: Option<usize>, kind: &'static str, message: String) {
        self.problems.push(FleetProblem { robot, kind, message });
    }
}

/// Checks a fleet plan: (1) times non-decreasing, equal only at one position, starting at 0;
/// (2) speed at most `v_max` (relative tolerance 1e-9) on every piece; (3) every piece keeps
/// `max(clearance, radius)` from every obstacle (a robot is a disk: its whole body keeps off
/// the walls, and the clearance is a floor on top of that); (4) every pair of robots at least `2 radius` apart (tolerance 1e-9) at every
/// real time, parked robots included; (5) each `(robot, goal)` of `visits` passed by that
/// robot's trajectory (a point or a piece within 1e-6 of the goal).
///
/// A trajectory with out-of-order times or a jump at one time is left out of the pairwise
/// check (its position is undefined); the problem says so.
pub fn check_fleet(
    grid: &OccupancyGrid,
    clearance: f64,
    radius: f64,
    v_max: f64,
    trajectories: &[FleetTrajectory],
    visits: &[(usize, Point)],
) -> FleetReport {
    let mut report = FleetReport::default();
    let params_ok = check_params(clearance, radius, v_max, &mut report);
    let mut timed = Vec::new();
    for traj in trajectories {
        if !check_times(traj, &mut report) {
            continue;
        }
        if params_ok[0] && params_ok[1] {
            check_collisions(grid, clearance.max(radius), traj, &mut report);
        }
        if params_ok[2] {
            check_speed(v_max, traj, &mut report);
        }
        if ordered(traj) {
            timed.push(traj);
        }
    }
    if params_ok[1] {
        let tracks = build_tracks(&timed, WINDOW);
        check_pairs(&tracks, radius, &mut report);
    }
    check_visits(trajectories, visits, &mut report);
    report
}

/// Validates the parameters; returns whether clearance, radius and speed limit are usable.
fn check_params(clearance: f64, radius: f64, v_max: f64, report: &mut FleetReport) -> [bool; 3] {
    let ok = [clearance >= 0.0 && clearance.is_finite(), radius >= 0.0 && radius.is_finite(), v_max > 0.0];
    if !ok[0] {
        report.add(None, "collision", format!("clearance {clearance} is not a finite non-negative number"));
    }
    if !ok[1] {
        report.add(None, "conflict", format!("robot radius {radius} is not a finite non-negative number"));
    }
    if !ok[2] {
        report.add(None, "speed", format!("speed limit {v_max} is not positive"));
    }
    ok
}

/// Reports time problems; returns false if the trajectory is unusable (empty or non-finite).
fn check_times(traj: &FleetTrajectory, report: &mut FleetReport) -> bool {
    let r = Some(traj.robot);
    let Some(first) = traj.points.first() else {
        report.add(r, "time", "trajectory is empty".to_string());
        return false;
    };
    if let Some((k, q)) =
        traj.points.iter().enumerate().find(|(_, q)| !(q.t.is_finite() && q.p.x.is_finite() && q.p.y.is_finite()))
    {
        report.add(
            r,
            "time",
            format!("point {k} ({}, {}, {}) is not finite; trajectory not checked", q.t, q.p.x, q.p.y),
        );
        return false;
    }
    if first.t.abs() > TOL {
        report.add(r, "time", format!("trajectory starts at t = {}, not at 0", first.t));
    }
    for (k, w) in traj.points.windows(2).enumerate() {
        let (p, q) = (w[0], w[1]);
        if q.t < p.t {
            report.add(
                r,
                "time",
                format!(
                    "time goes back from {} to {} at point {}; robot left out of the conflict check",
                    p.t,
                    q.t,
                    k + 1
                ),
            );
        } else if q.t == p.t && p.p.distance(q.p) > TOL {
            report.add(
                r,
                "time",
                format!(
                    "jump from ({}, {}) to ({}, {}) at t = {}; robot left out of the conflict check",
                    p.p.x, p.p.y, q.p.x, q.p.y, p.t
                ),
            );
        }
    }
    true
}

/// Whether the trajectory is a function of time (non-decreasing times, no jumps).
fn ordered(traj: &FleetTrajectory) -> bool {
    traj.points.windows(2).all(|w| w[1].t > w[0].t || (w[1].t == w[0].t && w[0].p.distance(w[1].p) <= TOL))
}

fn check_collisions(grid: &OccupancyGrid, clearance: f64, traj: &FleetTrajectory, report: &mut FleetReport) {
    let pts = &traj.points;
    if pts.len() == 1 && !piece_is_free(grid, clearance, pts[0].p, pts[0].p) {
        report.add(
            Some(traj.robot),
            "collision",
            format!("point ({}, {}) is not free at clearance {clearance}", pts[0].p.x, pts[0].p.y),
        );
    }
    for (k, w) in pts.windows(2).enumerate() {
        let (a, b) = (w[0].p, w[1].p);
        if !piece_is_free(grid, clearance, a, b) {
            let msg = format!(
                "piece {k} ({}, {}) -> ({}, {}) at t = {}..{} comes closer than {clearance} to an obstacle",
                a.x, a.y, b.x, b.y, w[0].t, w[1].t
            );
            report.add(Some(traj.robot), "collision", msg);
        }
    }
}

fn check_speed(v_max: f64, traj: &FleetTrajectory, report: &mut FleetReport) {
    for (k, w) in traj.points.windows(2).enumerate() {
        let (dt, d) = (w[1].t - w[0].t, w[0].p.distance(w[1].p));
        if dt > 0.0 && d > v_max * dt * (1.0 + SPEED_TOL) {
            let msg = format!(
                "piece {k} covers {d} in time {dt} (t = {}..{}): speed {} above {v_max}",
                w[0].t,
                w[1].t,
                d / dt
            );
            report.add(Some(traj.robot), "speed", msg);
        }
    }
}

/// Distance from `c` to the segment `p`-`q`.
fn segment_distance(c: Point, p: Point, q: Point) -> f64 {
    let (ux, uy) = (q.x - p.x, q.y - p.y);
    let l2 = ux * ux + uy * uy;
    let s = if l2 > 0.0 { (((c.x - p.x) * ux + (c.y - p.y) * uy) / l2).clamp(0.0, 1.0) } else { 0.0 };
    (c.x - p.x - s * ux).hypot(c.y - p.y - s * uy)
}

fn check_visits(trajectories: &[FleetTrajectory], visits: &[(usize, Point)], report: &mut FleetReport) {
    for &(robot, g) in visits {
        let mut own = trajectories.iter().filter(|t| t.robot == robot).peekable();
        if own.peek().is_none() {
            report.add(
                Some(robot),
                "goal",
                format!("robot {robot} has no trajectory to visit goal ({}, {})", g.x, g.y),
            );
            continue;
        }
        let passes = |t: &FleetTrajectory| {
            t.points.iter().any(|q| q.p.distance(g) <= GOAL_TOL)
                || t.points.windows(2).any(|w| segment_distance(g, w[0].p, w[1].p) <= GOAL_TOL)
        };
        if !own.any(passes) {
            report.add(Some(robot), "goal", format!("robot {robot} never passes goal ({}, {})", g.x, g.y));
        }
    }
}

/// Axis-aligned box `[x0, x1] x [y0, y1]`.
#[derive(Debug, Clone, Copy)]
struct Bbox {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

impl Bbox {
    fn of(points: &[Point]) -> Self {
        let init = Self { x0: f64::INFINITY, x1: f64::NEG_INFINITY, y0: f64::INFINITY, y1: f64::NEG_INFINITY };
        points.iter().fold(init, |b, p| Self {
            x0: b.x0.min(p.x),
            x1: b.x1.max(p.x),
            y0: b.y0.min(p.y),
            y1: b.y1.max(p.y),
        })
    }

    fn union(self, o: Self) -> Self {
        Self { x0: self.x0.min(o.x0), x1: self.x1.max(o.x1), y0: self.y0.min(o.y0), y1: self.y1.max(o.y1) }
    }

    /// Whether some point of `self` and some point of `o` may be closer than `sep`.
    fn may_come_within(self, o: Self, sep: f64) -> bool {
        let dx = (self.x0 - o.x1).max(o.x0 - self.x1).max(0.0);
        let dy = (self.y0 - o.y1).max(o.y0 - self.y1).max(0.0);
        dx.hypot(dy) < sep
    }
}

/// A time-space window: a run of pieces of a track, its time span and the box holding it.
#[derive(Debug, Clone, Copy)]
struct Window {
    t0: f64,
    t1: f64,
    bbox: Bbox,
}

/// A trajectory as a function of time on the common span: strictly increasing times (or two
/// equal times for a zero-length span), extended by waiting at both ends.
#[derive(Debug, Clone)]
struct Track {
    id: usize,
    times: Vec<f64>,
    pts: Vec<Point>,
    windows: Vec<Window>,
    bbox: Bbox,
}

impl Track {
    fn new(traj: &FleetTrajectory, lo: f64, hi: f64, window: usize) -> Self {
        let (mut times, mut pts) =
            (Vec::with_capacity(traj.points.len() + 2), Vec::with_capacity(traj.points.len() + 2));
        for q in &traj.points {
            if times.last() == Some(&q.t) {
                *pts.last_mut().expect("pts and times have equal length") = q.p;
            } else {
                times.push(q.t);
                pts.push(q.p);
            }
        }
        if times[0] > lo {
            times.insert(0, lo);
            pts.insert(0, pts[0]);
        }
        if times.len() == 1 || times[times.len() - 1] < hi {
            times.push(hi);
            pts.push(pts[pts.len() - 1]);
        }
        let windows: Vec<Window> = (0..times.len() - 1)
            .step_by(window.max(1))
            .map(|s| {
                let e = (s + window.max(1)).min(times.len() - 1);
                Window { t0: times[s], t1: times[e], bbox: Bbox::of(&pts[s..=e]) }
            })
            .collect();
        let bbox = windows.iter().map(|w| w.bbox).reduce(Bbox::union).expect("a track has a piece");
        Self { id: traj.robot, times, pts, windows, bbox }
    }

    /// Index of the piece holding time `t` (the last piece for `t` at or past the end).
    fn piece_at(&self, t: f64) -> usize {
        self.times.partition_point(|&x| x <= t).saturating_sub(1).min(self.times.len() - 2)
    }

    /// Position at time `t` within piece `k`.
    fn pos(&self, k: usize, t: f64) -> Point {
        let (t0, t1, p, q) = (self.times[k], self.times[k + 1], self.pts[k], self.pts[k + 1]);
        if t <= t0 {
            p
        } else if t >= t1 {
            q
        } else {
            let s = (t - t0) / (t1 - t0);
            Point::new(p.x + s * (q.x - p.x), p.y + s * (q.y - p.y))
        }
    }
}

/// Tracks of the usable trajectories on the common span `[min(0, first times), last end]`.
fn build_tracks(trajectories: &[&FleetTrajectory], window: usize) -> Vec<Track> {
    let lo = trajectories.iter().map(|t| t.points[0].t).fold(0.0, f64::min);
    let hi = trajectories.iter().map(|t| t.points[t.points.len() - 1].t).fold(lo, f64::max);
    trajectories.iter().map(|t| Track::new(t, lo, hi, window)).collect()
}

/// State of the sweep over one pair: the conflicts so far and whether one is still open.
struct Sweep<'a> {
    a: &'a Track,
    b: &'a Track,
    thr: f64,
    open: bool,
    conflicts: Vec<FleetConflict>,
    intervals: usize,
}

impl Sweep<'_> {
    /// Sweeps the merged breakpoints of both tracks over `[lo, hi]`.
    fn run(&mut self, lo: f64, hi: f64) {
        let (mut ia, mut ib) = (self.a.piece_at(lo), self.b.piece_at(lo));
        let mut t = lo;
        loop {
            let next = self.a.times[ia + 1].min(self.b.times[ib + 1]).min(hi);
            self.interval(ia, ib, t, next);
            if next >= hi {
                break;
            }
            if self.a.times[ia + 1] <= next {
                ia += 1;
            }
            if self.b.times[ib + 1] <= next {
                ib += 1;
            }
            t = next;
        }
    }

    /// Exact minimum of the distance on `[t, next]`, where both robots move linearly.
    fn interval(&mut self, ia: usize, ib: usize, t: f64, next: f64) {
        self.intervals += 1;
        let (pa0, pa1) = (self.a.pos(ia, t), self.a.pos(ia, next));
        let (pb0, pb1) = (self.b.pos(ib, t), self.b.pos(ib, next));
        let d0 = (pb0.x - pa0.x, pb0.y - pa0.y);
        let d1 = (pb1.x - pa1.x, pb1.y - pa1.y);
        let e = (d1.0 - d0.0, d1.1 - d0.1);
        let ee = e.0 * e.0 + e.1 * e.1;
        let u = if ee > 0.0 { (-(d0.0 * e.0 + d0.1 * e.1) / ee).clamp(0.0, 1.0) } else { 0.0 };
        let dmin = (d0.0 + u * e.0).hypot(d0.1 + u * e.1);
        let violating = dmin < self.thr;
        if violating {
            let lerp = |p: Point, q: Point| Point::new(p.x + u * (q.x - p.x), p.y + u * (q.y - p.y));
            let c = FleetConflict {
                a: self.a.id,
                b: self.b.id,
                t: t + u * (next - t),
                distance: dmin,
                at_a: lerp(pa0, pa1),
                at_b: lerp(pb0, pb1),
            };
            match self.conflicts.last_mut() {
                Some(last) if self.open => {
                    if c.distance < last.distance {
                        *last = c;
                    }
                }
                _ => self.conflicts.push(c),
            }
        }
        self.open = violating && d1.0.hypot(d1.1) < self.thr;
    }
}

/// Conflicts of one pair: walks both window lists in time order and sweeps only the time spans
/// where the two windows' boxes come within `sep`.
fn pair_conflicts(a: &Track, b: &Track, sep: f64) -> (Vec<FleetConflict>, usize) {
    let mut sweep = Sweep { a, b, thr: sep - TOL, open: false, conflicts: Vec::new(), intervals: 0 };
    if !a.bbox.may_come_within(b.bbox, sep) {
        return (sweep.conflicts, 0);
    }
    let (mut wa, mut wb) = (0, 0);
    while wa < a.windows.len() && wb < b.windows.len() {
        let (x, y) = (a.windows[wa], b.windows[wb]);
        let (lo, hi) = (x.t0.max(y.t0), x.t1.min(y.t1));
        if x.bbox.may_come_within(y.bbox, sep) {
            sweep.run(lo, hi);
        } else {
            sweep.open = false;
        }
        wa += usize::from(x.t1 <= hi);
        wb += usize::from(y.t1 <= hi);
    }
    (sweep.conflicts, sweep.intervals)
}

fn check_pairs(tracks: &[Track], radius: f64, report: &mut FleetReport) {
    let sep = 2.0 * radius;
    for (i, a) in tracks.iter().enumerate() {
        for b in &tracks[i + 1..] {
            let (conflicts, intervals) = pair_conflicts(a, b, sep);
            report.pairs_checked += 1;
            report.intervals_checked += intervals;
            for c in conflicts {
                let msg = format!(
                    "robots {} and {} are {} apart (below 2r = {sep}) at t = {}, at ({}, {}) and ({}, {})",
                    c.a, c.b, c.distance, c.t, c.at_a.x, c.at_a.y, c.at_b.x, c.at_b.y
                );
                report.add(Some(c.a), "conflict", msg);
                report.conflicts.push(c);
            }
        }
    }
}

#[cfg(test)]
mod tests;
