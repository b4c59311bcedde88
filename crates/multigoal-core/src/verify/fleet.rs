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
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::f64::consts::SQRT_2;

    fn traj(robot: usize, pts: &[(f64, f64, f64)]) -> FleetTrajectory {
        FleetTrajectory { robot, points: pts.iter().map(|&(t, x, y)| TimedPoint::new(t, x, y)).collect() }
    }

    fn open(w: usize, h: usize) -> OccupancyGrid {
        OccupancyGrid::new(w, h, vec![false; w * h], 1 << 20).unwrap()
    }

    fn kinds(r: &FleetReport) -> Vec<&'static str> {
        r.problems.iter().map(|p| p.kind).collect()
    }

    /// Reference position: linear scan, wait before the start and after the end.
    fn position(tr: &FleetTrajectory, t: f64) -> Point {
        let p = &tr.points;
        if t <= p[0].t {
            return p[0].p;
        }
        for w in p.windows(2) {
            if t <= w[1].t && w[1].t > w[0].t {
                let s = (t - w[0].t) / (w[1].t - w[0].t);
                return Point::new(w[0].p.x + s * (w[1].p.x - w[0].p.x), w[0].p.y + s * (w[1].p.y - w[0].p.y));
            }
        }
        p[p.len() - 1].p
    }

    fn close_pt(p: Point, x: f64, y: f64) -> bool {
        (p.x - x).abs() < 1e-9 && (p.y - y).abs() < 1e-9
    }

    #[test]
    fn head_on_swap_in_a_corridor() {
        let grid = OccupancyGrid::from_rows(&["@@@@@", ".....", "@@@@@"]).unwrap();
        let a = traj(0, &[(0.0, 0.0, 1.0), (4.0, 4.0, 1.0)]);
        let b = traj(1, &[(0.0, 4.0, 1.0), (4.0, 0.0, 1.0)]);
        let r = check_fleet(&grid, 0.5, 0.5, 1.0, &[a, b], &[]);
        assert_eq!(r.conflicts.len(), 1, "{r:?}");
        let c = r.conflicts[0];
        assert_eq!((c.a, c.b), (0, 1));
        assert!((c.t - 2.0).abs() < 1e-12 && c.distance.abs() < 1e-12);
        assert!(close_pt(c.at_a, 2.0, 1.0) && close_pt(c.at_b, 2.0, 1.0));
        assert_eq!(kinds(&r), vec!["conflict"]);
        assert!(!r.is_valid());
        assert_eq!(r.pairs_checked, 1);
    }

    #[test]
    fn right_angle_crossing_depends_on_timing() {
        let grid = open(5, 5);
        let a = traj(0, &[(0.0, 0.0, 2.0), (4.0, 4.0, 2.0)]);
        // Without waiting both are at (2, 2) at t = 2.
        let b = traj(1, &[(0.0, 2.0, 0.0), (4.0, 2.0, 4.0)]);
        let r = check_fleet(&grid, 0.0, 0.5, 1.0, &[a.clone(), b], &[]);
        assert_eq!(r.conflicts.len(), 1);
        assert!((r.conflicts[0].t - 2.0).abs() < 1e-12 && r.conflicts[0].distance < 1e-12);
        // Waiting 2: A = (t, 2), B = (2, t - 2) on [2, 4]; |d|^2 = (t-2)^2 + (t-4)^2, minimum
        // sqrt 2 at t = 3; before and after, the distance stays >= 2.
        let b = traj(1, &[(0.0, 2.0, 0.0), (2.0, 2.0, 0.0), (6.0, 2.0, 4.0)]);
        let fine = check_fleet(&grid, 0.0, SQRT_2 / 2.0, 1.0, &[a.clone(), b.clone()], &[]);
        // disks of this radius touch the map border from row 2 of a 5-row map: only the
        // separation is asked here
        assert!(fine.problems.iter().all(|p| p.kind == "collision") && fine.conflicts.is_empty(), "{fine:?}");
        assert!(fine.intervals_checked >= 2, "the crossing needs the exact solve");
        let r = check_fleet(&grid, 0.0, SQRT_2 / 2.0 + 1e-6, 1.0, &[a, b], &[]);
        assert_eq!(r.conflicts.len(), 1);
        let c = r.conflicts[0];
        assert!((c.t - 3.0).abs() < 1e-9 && (c.distance - SQRT_2).abs() < 1e-12);
        assert!(close_pt(c.at_a, 3.0, 2.0) && close_pt(c.at_b, 2.0, 1.0));
    }

    #[test]
    fn a_disk_keeps_its_radius_from_walls() {
        let grid = open(9, 9);
        let a = traj(0, &[(0.0, 1.0, 4.0), (6.0, 7.0, 4.0)]);
        // 1.5 from the left and right borders at its ends: free for a disk of radius 1.5, not 2
        assert!(check_fleet(&grid, 0.5, 1.5, 1.0, std::slice::from_ref(&a), &[]).is_valid());
        let r = check_fleet(&grid, 0.5, 2.0, 1.0, &[a], &[]);
        assert_eq!(kinds(&r), vec!["collision"], "{r:?}");
        assert!(r.problems[0].message.contains("closer than 2"), "{r:?}");
    }

    #[test]
    fn passing_at_exactly_two_radii_is_fine() {
        let grid = open(5, 2);
        let a = traj(0, &[(0.0, 0.0, 0.0), (4.0, 4.0, 0.0)]);
        let b = traj(1, &[(0.0, 4.0, 1.0), (4.0, 0.0, 1.0)]);
        let r = check_fleet(&grid, 0.0, 0.5, 1.0, &[a.clone(), b.clone()], &[]);
        assert!(r.is_valid(), "{r:?}");
        let r = check_fleet(&grid, 0.0, 0.5 + 1e-6, 1.0, &[a, b], &[]);
        assert_eq!(r.conflicts.len(), 1);
        assert!((r.conflicts[0].t - 2.0).abs() < 1e-12 && (r.conflicts[0].distance - 1.0).abs() < 1e-12);
    }

    #[test]
    fn parked_robot_on_a_path_is_detected() {
        let grid = open(7, 3);
        // A finishes at t = 2 on (3, 0) and stays there; B reaches x = 3 at t = 3.
        let a = traj(0, &[(0.0, 3.0, 2.0), (2.0, 3.0, 0.0)]);
        let b = traj(1, &[(0.0, 0.0, 0.0), (6.0, 6.0, 0.0)]);
        let r = check_fleet(&grid, 0.0, 0.5, 1.0, &[a, b], &[]);
        assert_eq!(r.conflicts.len(), 1, "{r:?}");
        let c = r.conflicts[0];
        assert!((c.t - 3.0).abs() < 1e-12 && c.distance < 1e-12);
        assert!(close_pt(c.at_a, 3.0, 0.0) && close_pt(c.at_b, 3.0, 0.0));
    }

    #[test]
    fn waiting_before_the_first_time_is_checked_and_reported() {
        let grid = open(7, 3);
        let a = traj(0, &[(3.0, 3.0, 0.0), (5.0, 3.0, 2.0)]);
        let b = traj(1, &[(0.0, 0.0, 0.0), (6.0, 6.0, 0.0)]);
        let r = check_fleet(&grid, 0.0, 0.5, 1.0, &[a, b], &[]);
        assert!(kinds(&r).contains(&"time"));
        assert_eq!(r.conflicts.len(), 1);
        assert!((r.conflicts[0].t - 3.0).abs() < 1e-12);
    }

    #[test]
    fn speed_limit() {
        let grid = open(3, 3);
        let fast = traj(0, &[(0.0, 0.0, 0.0), (1.0, 1.0, 1.0)]);
        let r = check_fleet(&grid, 0.0, 0.5, 1.0, &[fast], &[]);
        assert_eq!(kinds(&r), vec!["speed"]);
        assert_eq!(r.problems[0].robot, Some(0));
        let ok = traj(0, &[(0.0, 0.0, 0.0), (SQRT_2, 1.0, 1.0)]);
        assert!(check_fleet(&grid, 0.0, 0.5, 1.0, &[ok], &[]).is_valid());
    }

    #[test]
    fn time_problems() {
        let grid = open(3, 3);
        let back = traj(0, &[(0.0, 0.0, 0.0), (2.0, 1.0, 0.0), (1.0, 2.0, 0.0)]);
        let jump = traj(1, &[(0.0, 0.0, 2.0), (1.0, 0.0, 2.0), (1.0, 2.0, 2.0)]);
        let wait = traj(2, &[(0.0, 1.0, 1.0), (1.0, 1.0, 1.0), (1.0, 1.0, 1.0)]);
        let r = check_fleet(&grid, 0.0, 0.1, 10.0, &[back, jump, wait, traj(3, &[])], &[]);
        let robots: Vec<_> = r.problems.iter().map(|p| (p.robot, p.kind)).collect();
        assert_eq!(robots, vec![(Some(0), "time"), (Some(1), "time"), (Some(3), "time")]);
        assert_eq!(r.pairs_checked, 0);
    }

    #[test]
    fn piece_through_an_obstacle_is_a_collision() {
        let grid = OccupancyGrid::from_rows(&["...", ".@.", "..."]).unwrap();
        let t = traj(0, &[(0.0, 0.0, 1.0), (2.0, 2.0, 1.0)]);
        let r = check_fleet(&grid, 0.0, 0.5, 1.0, &[t], &[]);
        assert_eq!(kinds(&r), vec!["collision"]);
        let around = traj(0, &[(0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (2.0, 1.0, 0.0), (3.0, 2.0, 0.0), (4.0, 2.0, 1.0)]);
        assert!(check_fleet(&grid, 0.0, 0.5, 1.0, &[around], &[]).is_valid());
    }

    #[test]
    fn goals_must_be_passed() {
        let grid = open(5, 2);
        let t = traj(0, &[(0.0, 0.0, 0.0), (4.0, 4.0, 0.0)]);
        let visits = [
            (0, Point::new(2.0, 0.0)),
            (0, Point::new(4.0, 0.0)),
            (0, Point::new(2.0, 1.0)),
            (5, Point::new(0.0, 0.0)),
        ];
        let r = check_fleet(&grid, 0.0, 0.5, 1.0, &[t], &visits);
        let got: Vec<_> = r.problems.iter().map(|p| (p.robot, p.kind)).collect();
        assert_eq!(got, vec![(Some(0), "goal"), (Some(5), "goal")]);
        assert!(r.problems[0].message.contains("(2, 1)"));
    }

    #[test]
    fn fifty_robots_with_two_thousand_breakpoints() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let grid = open(300, 300);
        let fleet: Vec<FleetTrajectory> = (0..50)
            .map(|i| {
                let (mut x, mut y, mut t) = ((i % 10) as f64 * 20.0 + 50.0, (i / 10) as f64 * 40.0 + 50.0, 0.0);
                let mut pts = vec![TimedPoint::new(t, x, y)];
                for _ in 0..2000 {
                    x = (x + rng.random_range(-1.0..1.0)).clamp(0.0, 299.0);
                    y = (y + rng.random_range(-1.0..1.0)).clamp(0.0, 299.0);
                    t += 2.0;
                    pts.push(TimedPoint::new(t, x, y));
                }
                FleetTrajectory { robot: i, points: pts }
            })
            .collect();
        let r = check_fleet(&grid, 0.0, 0.3, 1.0, &fleet, &[]);
        assert_eq!(r.pairs_checked, 50 * 49 / 2);
        assert!(r.intervals_checked * 10 < unpruned_intervals(&fleet), "windows should skip most intervals");
        let tracks = build_tracks(&fleet.iter().collect::<Vec<_>>(), usize::MAX);
        let mut one_window = FleetReport::default();
        check_pairs(&tracks, 0.3, &mut one_window);
        assert_eq!(r.conflicts, one_window.conflicts);
        assert!(!r.conflicts.is_empty(), "walks that cross should meet somewhere");
    }

    /// Upper bound on the intervals a sweep without pruning would solve (merged breakpoints).
    fn unpruned_intervals(fleet: &[FleetTrajectory]) -> usize {
        let n = fleet.len();
        fleet.iter().map(|t| t.points.len() - 1).sum::<usize>() * (n - 1)
    }

    fn arb_trajectory() -> impl Strategy<Value = Vec<(f64, f64, f64)>> {
        proptest::collection::vec((prop_oneof![Just(0.0), 0.05f64..2.0], 0.0f64..6.0, 0.0f64..6.0), 1..8).prop_map(
            |v| {
                let mut t = 0.0;
                v.into_iter()
                    .enumerate()
                    .map(|(k, (dt, x, y))| {
                        if k > 0 {
                            t += dt.max(0.05);
                        }
                        (t, x, y)
                    })
                    .collect()
            },
        )
    }

    /// Dense sampled minimum distance of two trajectories over `[0, end]`.
    fn sampled_min(a: &FleetTrajectory, b: &FleetTrajectory, end: f64) -> f64 {
        let n = 20_000;
        (0..=n)
            .map(|k| end * f64::from(k) / f64::from(n))
            .map(|t| position(a, t).distance(position(b, t)))
            .fold(f64::INFINITY, f64::min)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]
        /// With a huge radius the whole span is one violating interval, so the reported conflict
        /// is the exact minimum distance of the pair.
        #[test]
        fn exact_minimum_matches_dense_sampling(pa in arb_trajectory(), pb in arb_trajectory(), waits in 0usize..2) {
            let (a, mut b) = (traj(0, &pa), traj(1, &pb));
            if waits == 1 {
                b.points.insert(0, TimedPoint::new(0.0, b.points[0].p.x, b.points[0].p.y));
            }
            let end = a.points.last().unwrap().t.max(b.points.last().unwrap().t);
            let r = check_fleet(&open(7, 7), 0.0, 1e6, 1e9, &[a.clone(), b.clone()], &[]);
            // disks of radius 1e6 overlap every wall ("collision"): only the separation is asked
            prop_assert!(r.problems.iter().all(|p| p.kind == "conflict" || p.kind == "collision"), "{:?}", r.problems);
            prop_assert_eq!(r.conflicts.len(), 1);
            let c = r.conflicts[0];
            let sampled = sampled_min(&a, &b, end);
            prop_assert!(sampled >= c.distance - 1e-9, "sampled {} below exact {}", sampled, c.distance);
            let at = (position(&a, c.t), position(&b, c.t));
            prop_assert!((at.0.distance(at.1) - c.distance).abs() < 1e-6);
            prop_assert!(at.0.distance(c.at_a) < 1e-6 && at.1.distance(c.at_b) < 1e-6);
        }

        /// At a moderate radius, the pruned sweep finds a conflict exactly when sampling sees one
        /// clearly, and every reported conflict is real.
        #[test]
        fn conflicts_agree_with_sampling(pa in arb_trajectory(), pb in arb_trajectory(), pc in arb_trajectory(), radius in 0.05f64..1.5) {
            let fleet = [traj(0, &pa), traj(1, &pb), traj(2, &pc)];
            let end = fleet.iter().map(|t| t.points.last().unwrap().t).fold(0.0, f64::max);
            let r = check_fleet(&open(7, 7), 0.0, radius, 1e9, &fleet, &[]);
            for (i, j) in [(0, 1), (0, 2), (1, 2)] {
                let found: Vec<_> = r.conflicts.iter().filter(|c| (c.a, c.b) == (i, j)).collect();
                let sampled = sampled_min(&fleet[i], &fleet[j], end);
                if sampled < 2.0 * radius - 1e-9 {
                    prop_assert!(!found.is_empty());
                }
                for c in found {
                    let d = position(&fleet[i], c.t).distance(position(&fleet[j], c.t));
                    prop_assert!(c.distance < 2.0 * radius - 1e-9 && (d - c.distance).abs() < 1e-6);
                }
            }
        }
    }
}
