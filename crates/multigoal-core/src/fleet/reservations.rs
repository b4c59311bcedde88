//! Space-time reservations of planned robots, for the planners' conflict tests.
//!
//! A reserved robot is a disk moving along a piecewise-linear timed polyline and parked at its
//! last point forever after. A per-cell index lists, for every cell, the time intervals during
//! which some reserved robot is near it, so a test looks only at robots that can be close.
//! (The independent checker in `verify::fleet` shares none of this.)

use crate::cell::Point;
use crate::map::grid::OccupancyGrid;

/// A timed position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    /// Time.
    pub t: f64,
    /// Position.
    pub p: Point,
}

/// Planner-side tolerance: separations down to `2 r - SEPARATION_EPS` pass (the checker
/// allows 1e-9, so rounding can never make a planned plan fail it).
const SEPARATION_EPS: f64 = 1e-10;

/// Spacing of the points sampled along a piece to index it by cell: every point of the piece
/// is within half of it of a sample.
const SAMPLE_STEP: f64 = 0.5;

/// Distinct robots whose exact test one query remembers, to test each robot once; a query
/// near more robots than this only repeats some exact tests.
const SEEN_CAP: usize = 16;

/// Cells the index reaches beyond `2 r` around a sample: a reserved robot is within 0.25 of a
/// sample of its piece, the tested robot likewise, and rounding each to a cell moves it by up
/// to 0.71, so 1.92 cells suffice.
const REACH_MARGIN: f64 = 2.0;

/// Two index intervals of one robot and cell this close in time are merged into one.
const MERGE_EPS: f64 = 1e-9;

/// "Forever" for a parked robot: later than any planned time, far from overflowing.
const PARK_HORIZON: f64 = f64::MAX / 4.0;

#[derive(Debug, Clone, Copy)]
struct Near {
    from: f64,
    until: f64,
    robot: u32,
}

/// The reservations of all robots planned so far.
#[derive(Debug, Clone)]
pub struct Reservations {
    width: usize,
    height: usize,
    radius: f64,
    reach: i64,
    trajectories: Vec<Vec<Waypoint>>,
    near: Vec<Vec<Near>>,
    /// Robots not planned yet sit at their starts: static obstacles until they are planned.
    waiting: Vec<(usize, Point)>,
}

/// The closest approach of two robots moving uniformly for a time `len`: the minimum over
/// `s` in `[0, len]` of |d0 + dv s|, for the relative position `d0` at the start and the
/// relative velocity `dv`. The one continuous-time distance of the fleet planners.
pub fn min_distance(d0: (f64, f64), dv: (f64, f64), len: f64) -> f64 {
    let vv = dv.0 * dv.0 + dv.1 * dv.1;
    let s = if vv > 0.0 { (-(d0.0 * dv.0 + d0.1 * dv.1) / vv).clamp(0.0, len) } else { 0.0 };
    let (x, y) = (d0.0 + dv.0 * s, d0.1 + dv.1 * s);
    // no overflow to guard against at map scale: sqrt is exact enough and much cheaper than hypot
    (x * x + y * y).sqrt()
}

/// The smallest distance between the centres of two robots of `radius` that the planners
/// accept: `2 r` less the tolerance `SEPARATION_EPS`.
pub fn min_separation(radius: f64) -> f64 {
    2.0 * radius - SEPARATION_EPS
}

/// Points every [`SAMPLE_STEP`] along segment `a`-`b`, both ends included: every point of the
/// segment is within half a step of one of them.
fn samples(a: Point, b: Point) -> impl Iterator<Item = Point> {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let steps = ((dx * dx + dy * dy).sqrt() / SAMPLE_STEP).ceil().max(1.0) as usize;
    (0..=steps).map(move |k| {
        let s = k as f64 / steps as f64;
        Point::new(a.x + s * (b.x - a.x), a.y + s * (b.y - a.y))
    })
}

/// Position and velocity of a timed polyline at time `t` (parked before and after).
fn state_at(traj: &[Waypoint], t: f64) -> (Point, (f64, f64)) {
    let k = traj.partition_point(|w| w.t <= t);
    if k == 0 {
        return (traj[0].p, (0.0, 0.0));
    }
    if k == traj.len() {
        return (traj[k - 1].p, (0.0, 0.0));
    }
    let (a, b) = (traj[k - 1], traj[k]);
    let dt = b.t - a.t;
    let v = if dt > 0.0 { ((b.p.x - a.p.x) / dt, (b.p.y - a.p.y) / dt) } else { (0.0, 0.0) };
    (Point::new(a.p.x + v.0 * (t - a.t), a.p.y + v.1 * (t - a.t)), v)
}

impl Reservations {
    /// Empty reservations on a grid, for robots of `radius` cells.
    pub fn new(grid: &OccupancyGrid, radius: f64) -> Self {
        let reach = (2.0 * radius + REACH_MARGIN).ceil() as i64;
        Self {
            width: grid.width(),
            height: grid.height(),
            radius,
            reach,
            trajectories: Vec::new(),
            near: vec![Vec::new(); grid.cell_count()],
            waiting: Vec::new(),
        }
    }

    /// The radius of the robots, in cells.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Marks robots that are not planned yet as standing at their starts.
    pub fn set_waiting(&mut self, waiting: Vec<(usize, Point)>) {
        self.waiting = waiting;
    }

    /// Adds a planned robot (and removes it from the waiting ones).
    pub fn add(&mut self, robot: usize, trajectory: Vec<Waypoint>) {
        self.waiting.retain(|w| w.0 != robot);
        if self.trajectories.len() <= robot {
            self.trajectories.resize(robot + 1, Vec::new());
        }
        let last = trajectory.len().saturating_sub(1);
        for (k, w) in trajectory.iter().enumerate() {
            let until = if k == last { f64::INFINITY } else { trajectory[k + 1].t };
            let to = if k == last { w.p } else { trajectory[k + 1].p };
            let mut previous = None;
            for p in samples(w.p, to) {
                let centre = (p.x.round() as i64, p.y.round() as i64);
                if previous != Some(centre) {
                    self.mark(robot as u32, centre, previous, w.t, until);
                    previous = Some(centre);
                }
            }
        }
        self.trajectories[robot] = trajectory;
    }

    /// Lists the robot near the cells within `reach` of the cell `(cx, cy)` from `from` to
    /// `until`, leaving out those within `reach` of `skip`: the previous sample of the same
    /// piece, which listed them for the same times already. (The centres of a piece's samples
    /// move monotonically, so a cell near two of them is near every one between.)
    fn mark(&mut self, robot: u32, (cx, cy): (i64, i64), skip: Option<(i64, i64)>, from: f64, until: f64) {
        let reach = self.reach;
        let (x_lo, x_hi) = ((cx - reach).max(0), (cx + reach).min(self.width as i64 - 1));
        for y in (cy - reach).max(0)..=(cy + reach).min(self.height as i64 - 1) {
            // the columns of this row left to list: all, or those either side of skip's
            let (left, right) = match skip {
                Some((sx, sy)) if (y - sy).abs() <= reach => {
                    (x_lo..=x_hi.min(sx - reach - 1), (sx + reach + 1).max(x_lo)..=x_hi)
                }
                _ => (x_lo..=x_hi, x_hi + 1..=x_hi),
            };
            for x in left.chain(right) {
                let list = &mut self.near[y as usize * self.width + x as usize];
                match list.last_mut() {
                    Some(n) if n.robot == robot && n.until >= from - MERGE_EPS => n.until = n.until.max(until),
                    _ => list.push(Near { from, until, robot }),
                }
            }
        }
    }

    /// Whether a disk moving uniformly from `a` at `t0` to `b` at `t1` keeps `2 r` from every
    /// reserved robot (and from the robots still waiting at their starts).
    pub fn is_free(&self, a: Point, b: Point, t0: f64, t1: f64) -> bool {
        self.is_free_ignoring(a, b, t0, t1, None)
    }

    /// As [`Reservations::is_free`], leaving robot `ignore` out (when re-planning it).
    pub fn is_free_ignoring(&self, a: Point, b: Point, t0: f64, t1: f64, ignore: Option<usize>) -> bool {
        let min_sep = min_separation(self.radius);
        // the box of the move grown by the separation: a waiting robot outside it is far enough
        let (lo_x, hi_x) = (a.x.min(b.x) - min_sep, a.x.max(b.x) + min_sep);
        let (lo_y, hi_y) = (a.y.min(b.y) - min_sep, a.y.max(b.y) + min_sep);
        for &(robot, p) in &self.waiting {
            if p.x < lo_x || p.x > hi_x || p.y < lo_y || p.y > hi_y || Some(robot) == ignore {
                continue;
            }
            let d = crate::map::geometry::point_segment_distance(p, a, b);
            if d < min_sep {
                return false;
            }
        }
        let mut seen: [u32; SEEN_CAP] = [u32::MAX; SEEN_CAP];
        let mut n_seen = 0;
        let mut last_cell = (i64::MIN, i64::MIN);
        for p in samples(a, b) {
            if (p.x.round() as i64, p.y.round() as i64) == last_cell {
                continue;
            }
            last_cell = (p.x.round() as i64, p.y.round() as i64);
            let (cx, cy) = (p.x.round() as i64, p.y.round() as i64);
            if cx < 0 || cy < 0 || cx >= self.width as i64 || cy >= self.height as i64 {
                continue;
            }
            for n in &self.near[cy as usize * self.width + cx as usize] {
                if n.until < t0
                    || n.from > t1
                    || Some(n.robot as usize) == ignore
                    || seen[..n_seen.min(SEEN_CAP)].contains(&n.robot)
                {
                    continue;
                }
                if !self.separated(n.robot as usize, a, b, t0, t1, min_sep) {
                    return false;
                }
                if n_seen < SEEN_CAP {
                    seen[n_seen] = n.robot;
                    n_seen += 1;
                }
            }
        }
        true
    }

    /// Exact test against one reserved robot over `[t0, t1]`.
    fn separated(&self, robot: usize, a: Point, b: Point, t0: f64, t1: f64, min_sep: f64) -> bool {
        let traj = &self.trajectories[robot];
        let dt = t1 - t0;
        let v = if dt > 0.0 { ((b.x - a.x) / dt, (b.y - a.y) / dt) } else { (0.0, 0.0) };
        let mut t = t0;
        let mut k = traj.partition_point(|w| w.t <= t0);
        loop {
            let next = if k < traj.len() { traj[k].t.min(t1) } else { t1 };
            let (q, qv) = state_at(traj, t);
            let me = Point::new(a.x + v.0 * (t - t0), a.y + v.1 * (t - t0));
            let d0 = (me.x - q.x, me.y - q.y);
            if min_distance(d0, (v.0 - qv.0, v.1 - qv.1), (next - t).max(0.0)) < min_sep {
                return false;
            }
            if next >= t1 {
                return true;
            }
            t = next;
            k += 1;
        }
    }

    /// Whether a robot could stay at `p` forever from time `t` on.
    pub fn can_park(&self, p: Point, t: f64) -> bool {
        self.can_park_ignoring(p, t, None)
    }

    /// As [`Reservations::can_park`], leaving robot `ignore` out.
    pub fn can_park_ignoring(&self, p: Point, t: f64, ignore: Option<usize>) -> bool {
        self.is_free_ignoring(p, p, t, PARK_HORIZON, ignore)
    }

    /// The time after which every reserved robot is parked (0 without any): from then on
    /// the reservations no longer change.
    pub fn horizon(&self) -> f64 {
        self.trajectories.iter().filter_map(|t| t.last()).map(|w| w.t).fold(0.0, f64::max)
    }

    /// Replaces a planned robot's trajectory (its old index entries stay: they only cost
    /// extra exact tests, never a missed one).
    pub fn replace(&mut self, robot: usize, trajectory: Vec<Waypoint>) {
        self.add(robot, trajectory);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wp(t: f64, x: f64, y: f64) -> Waypoint {
        Waypoint { t, p: Point::new(x, y) }
    }

    #[test]
    fn head_on_and_following() {
        let grid = OccupancyGrid::from_rows(&["..........", ".........."]).unwrap();
        let mut r = Reservations::new(&grid, 0.5);
        r.add(0, vec![wp(0.0, 0.0, 0.0), wp(6.0, 6.0, 0.0)]);
        // head-on along the same row
        assert!(!r.is_free(Point::new(6.0, 0.0), Point::new(0.0, 0.0), 0.0, 6.0));
        // one row below: distance exactly 1 = 2r is fine
        assert!(r.is_free(Point::new(6.0, 1.0), Point::new(0.0, 1.0), 0.0, 6.0));
        // following one cell behind at the same speed
        assert!(r.is_free(Point::new(0.0, 0.0), Point::new(5.0, 0.0), 1.0, 6.0));
        // parked at (6, 0) forever after t = 6
        assert!(!r.can_park(Point::new(6.0, 0.0), 10.0));
        assert!(!r.is_free(Point::new(7.0, 0.0), Point::new(5.0, 0.0), 20.0, 22.0));
        assert!(r.can_park(Point::new(8.0, 0.0), 10.0));
    }
}
