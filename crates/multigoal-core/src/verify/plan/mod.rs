//! The independent plan checker.
//!
//! It re-derives every fact a plan claims from the map alone and shares no collision code with
//! the planners: its segment test splits a segment at the lines of each obstacle square's edges
//! and measures each piece against the one feature (edge or corner) of the square nearest to it.

use crate::cell::Point;
use crate::map::grid::OccupancyGrid;
use crate::solution::{SegmentStatus, TourPlan};

const TOL: f64 = 1e-9;

/// One thing wrong with a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Robot concerned, if any.
    pub robot: Option<usize>,
    /// Segment of that robot, if any.
    pub segment: Option<usize>,
    /// Short machine-readable kind (`collision`, `gap`, `length`, `goal`, `failed`, `tour`).
    pub kind: &'static str,
    /// Human-readable explanation with coordinates.
    pub message: String,
}

/// The checker's verdict.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CheckReport {
    /// Every problem found (empty: the plan is valid).
    pub problems: Vec<Problem>,
    /// Number of straight pieces checked for collisions.
    pub pieces_checked: usize,
}

impl CheckReport {
    /// Whether no problem was found.
    pub fn is_valid(&self) -> bool {
        self.problems.is_empty()
    }

    fn add(&mut self, robot: Option<usize>, segment: Option<usize>, kind: &'static str, message: String) {
        self.problems.push(Problem { robot, segment, kind, message });
    }
}

/// Distance from segment `a`-`b` to the closed square `[x0, x1] x [y0, y1]`, and whether the
/// segment runs through its open interior.
fn piece_square(a: Point, b: Point, x0: f64, x1: f64, y0: f64, y1: f64) -> (f64, bool) {
    let at = |t: f64| Point::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
    let mut cuts = vec![0.0, 1.0];
    for (p, q, v) in [(a.x, b.x, x0), (a.x, b.x, x1), (a.y, b.y, y0), (a.y, b.y, y1)] {
        if p != q {
            let t = (v - p) / (q - p);
            if t > 0.0 && t < 1.0 {
                cuts.push(t);
            }
        }
    }
    cuts.sort_by(f64::total_cmp);
    let (mut best, mut inside) = (f64::INFINITY, false);
    for w in cuts.windows(2) {
        let (p, q, m) = (at(w[0]), at(w[1]), at(0.5 * (w[0] + w[1])));
        let side_x = if m.x < x0 {
            Some(x0)
        } else if m.x > x1 {
            Some(x1)
        } else {
            None
        };
        let side_y = if m.y < y0 {
            Some(y0)
        } else if m.y > y1 {
            Some(y1)
        } else {
            None
        };
        let d = match (side_x, side_y) {
            (None, None) => {
                inside |= m.x > x0 + TOL && m.x < x1 - TOL && m.y > y0 + TOL && m.y < y1 - TOL;
                0.0
            }
            (Some(ex), None) => (p.x - ex).abs().min((q.x - ex).abs()),
            (None, Some(ey)) => (p.y - ey).abs().min((q.y - ey).abs()),
            (Some(ex), Some(ey)) => dist_to_piece(Point::new(ex, ey), p, q),
        };
        best = best.min(d);
    }
    (best, inside)
}

fn dist_to_piece(c: Point, p: Point, q: Point) -> f64 {
    let (ux, uy) = (q.x - p.x, q.y - p.y);
    let l2 = ux * ux + uy * uy;
    let t = if l2 > 0.0 { (((c.x - p.x) * ux + (c.y - p.y) * uy) / l2).clamp(0.0, 1.0) } else { 0.0 };
    (c.x - p.x - t * ux).hypot(c.y - p.y - t * uy)
}

/// Whether distance `d` keeps `clearance`. A positive clearance is never kept at distance 0,
/// whatever its size: the tolerance for rounding is at most a thousandth of the clearance
/// (and at most `TOL`), so no small clearance can let a piece touch or cross an obstacle. At
/// clearance 0, `-TOL` suffices.
fn keeps(d: f64, clearance: f64) -> bool {
    if clearance > 0.0 {
        d > 0.0 && d >= clearance - TOL.min(clearance / 1000.0)
    } else {
        d >= -TOL
    }
}

/// Whether the straight piece `a`-`b` keeps `clearance` from every obstacle square and the map
/// border (at clearance 0: stays inside, enters no square, crosses no diagonal pinch corner).
pub fn piece_is_free(grid: &OccupancyGrid, clearance: f64, a: Point, b: Point) -> bool {
    let (w, h) = (grid.width() as f64, grid.height() as f64);
    for p in [a, b] {
        let margin = (p.x + 0.5).min(p.y + 0.5).min(w - 0.5 - p.x).min(h - 0.5 - p.y);
        if !(margin.is_finite() && keeps(margin, clearance)) {
            return false;
        }
    }
    let r = clearance.ceil() as i64 + 1;
    let xs = (a.x.min(b.x).floor() as i64 - r).max(0)..=(a.x.max(b.x).ceil() as i64 + r).min(grid.width() as i64 - 1);
    let ys = (a.y.min(b.y).floor() as i64 - r).max(0)..=(a.y.max(b.y).ceil() as i64 + r).min(grid.height() as i64 - 1);
    for y in ys {
        for x in xs.clone() {
            if !grid.is_blocked(x, y) {
                continue;
            }
            let (xf, yf) = (x as f64, y as f64);
            let (d, inside) = piece_square(a, b, xf - 0.5, xf + 0.5, yf - 0.5, yf + 0.5);
            let hit = if clearance > 0.0 {
                !keeps(d, clearance)
            } else {
                inside || crosses_pinch(grid, a, b, x, y) || along_inner_edge(grid, a, b, x, y)
            };
            if hit {
                return false;
            }
        }
    }
    true
}

/// At clearance 0, an edge between two blocked cells lies inside the obstacle: a piece that
/// runs along it over a positive length is not free.
fn along_inner_edge(grid: &OccupancyGrid, a: Point, b: Point, x: i64, y: i64) -> bool {
    let vertical = (a.x - b.x).abs() < TOL;
    let horizontal = (a.y - b.y).abs() < TOL;
    let (xf, yf) = (x as f64, y as f64);
    let span = |lo: f64, hi: f64, c: f64| hi.min(c + 0.5) - lo.max(c - 0.5) > TOL;
    (vertical && grid.is_blocked(x + 1, y) && (a.x - (xf + 0.5)).abs() < TOL && span(a.y.min(b.y), a.y.max(b.y), yf))
        || (vertical
            && grid.is_blocked(x - 1, y)
            && (a.x - (xf - 0.5)).abs() < TOL
            && span(a.y.min(b.y), a.y.max(b.y), yf))
        || (horizontal
            && grid.is_blocked(x, y + 1)
            && (a.y - (yf + 0.5)).abs() < TOL
            && span(a.x.min(b.x), a.x.max(b.x), xf))
        || (horizontal
            && grid.is_blocked(x, y - 1)
            && (a.y - (yf - 0.5)).abs() < TOL
            && span(a.x.min(b.x), a.x.max(b.x), xf))
}

/// At clearance 0, a corner shared by two diagonal blocked cells with the other two cells free
/// (`x, y` is the upper-left blocked one of a pair) is not a passage.
fn crosses_pinch(grid: &OccupancyGrid, a: Point, b: Point, x: i64, y: i64) -> bool {
    let free = |cx: i64, cy: i64| !grid.is_blocked(cx, cy);
    let corners = [
        (grid.is_blocked(x + 1, y + 1) && free(x + 1, y) && free(x, y + 1), x as f64 + 0.5, y as f64 + 0.5),
        (grid.is_blocked(x - 1, y + 1) && free(x - 1, y) && free(x, y + 1), x as f64 - 0.5, y as f64 + 0.5),
    ];
    corners.iter().any(|&(pinch, cx, cy)| pinch && dist_to_piece(Point::new(cx, cy), a, b) < TOL)
}

/// Checks a polyline: free pieces, starts at `from`, ends at `to`. Returns the problems.
fn check_polyline(
    grid: &OccupancyGrid,
    clearance: f64,
    path: &[Point],
    from: Point,
    to: Point,
    report: &mut CheckReport,
) -> Vec<String> {
    let mut out = Vec::new();
    let same = |p: Point, q: Point| (p.x - q.x).abs() < 1e-6 && (p.y - q.y).abs() < 1e-6;
    match (path.first(), path.last()) {
        (Some(&first), Some(&last)) => {
            if !same(first, from) || !same(last, to) {
                out.push(format!(
                    "path runs ({}, {}) -> ({}, {}), expected ({}, {}) -> ({}, {})",
                    first.x, first.y, last.x, last.y, from.x, from.y, to.x, to.y
                ));
            }
        }
        _ => out.push("path is empty".to_string()),
    }
    for w in path.windows(2) {
        report.pieces_checked += 1;
        if !piece_is_free(grid, clearance, w[0], w[1]) {
            out.push(format!(
                "piece ({}, {}) -> ({}, {}) comes closer than {clearance} to an obstacle",
                w[0].x, w[0].y, w[1].x, w[1].y
            ));
            break;
        }
    }
    if path.len() == 1 && !piece_is_free(grid, clearance, path[0], path[0]) {
        out.push(format!("point ({}, {}) is not free", path[0].x, path[0].y));
    }
    out
}

fn true_length(path: &[Point]) -> f64 {
    path.windows(2).map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y)).sum()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1.0)
}

/// Checks a tour plan against the map: every segment and initial path collision-free at
/// `clearance`, segments contiguous, reported lengths true, every goal visited, tours closed.
/// With `visit_all`, every robot must visit every goal; otherwise every goal must be visited by
/// some robot. With `closed`, every robot's route must end where it started.
pub fn check_plan(grid: &OccupancyGrid, clearance: f64, plan: &TourPlan, visit_all: bool, closed: bool) -> CheckReport {
    let mut report = CheckReport::default();
    let goals: Vec<Point> = plan.goals.iter().map(|g| g.centre()).collect();
    for (i, g) in goals.iter().enumerate() {
        if !piece_is_free(grid, clearance, *g, *g) {
            report.add(
                None,
                None,
                "goal",
                format!("goal {i} at ({}, {}) is not free at clearance {clearance}", g.x, g.y),
            );
        }
    }
    let mut visits = vec![0usize; goals.len()];
    for robot in &plan.robots {
        check_robot(grid, clearance, robot, &goals, &mut visits, (visit_all, closed), &mut report);
    }
    for (i, &v) in visits.iter().enumerate() {
        if v == 0 {
            report.add(None, None, "goal", format!("goal {i} at ({}, {}) is never reached", goals[i].x, goals[i].y));
        }
    }
    let sum: f64 = plan.robots.iter().map(|r| r.length).sum();
    if !close(sum, plan.length) {
        report.add(
            None,
            None,
            "length",
            format!("plan length {} differs from the sum of robot lengths {sum}", plan.length),
        );
    }
    report
}

fn check_robot(
    grid: &OccupancyGrid,
    clearance: f64,
    robot: &crate::solution::RobotPlan,
    goals: &[Point],
    visits: &mut [usize],
    (visit_all, closed): (bool, bool),
    report: &mut CheckReport,
) {
    let r = Some(robot.id);
    let mut at = robot.start;
    let mut reached = Vec::new();
    for (j, seg) in robot.segments.iter().enumerate() {
        let s = Some(j);
        if (seg.from.x - at.x).abs() > 1e-6 || (seg.from.y - at.y).abs() > 1e-6 {
            report.add(
                r,
                s,
                "gap",
                format!("segment starts at ({}, {}) but the robot is at ({}, {})", seg.from.x, seg.from.y, at.x, at.y),
            );
        }
        at = seg.to;
        if let Some(g) = seg.to_goal {
            match goals.get(g) {
                Some(p) if (p.x - seg.to.x).abs() < 1e-6 && (p.y - seg.to.y).abs() < 1e-6 => {}
                _ => report.add(
                    r,
                    s,
                    "goal",
                    format!("segment claims to reach goal {g} but ends at ({}, {})", seg.to.x, seg.to.y),
                ),
            }
        }
        if seg.status == SegmentStatus::Failed {
            report.add(r, s, "failed", format!("segment failed: {}", seg.message));
            continue;
        }
        if let Some(g) = seg.to_goal.filter(|&g| g < goals.len()) {
            visits[g] += 1;
            reached.push(g);
        }
        for m in check_polyline(grid, clearance, &seg.path, seg.from, seg.to, report) {
            report.add(r, s, "collision", m);
        }
        if let Some(initial) = &seg.initial_path {
            for m in check_polyline(grid, clearance, initial, seg.from, seg.to, report) {
                report.add(r, s, "collision", format!("initial path: {m}"));
            }
        }
        let len = true_length(&seg.path);
        if !close(len, seg.length) {
            report.add(r, s, "length", format!("reported length {} but the path is {len} long", seg.length));
        }
    }
    if closed && ((at.x - robot.start.x).abs() > 1e-6 || (at.y - robot.start.y).abs() > 1e-6) {
        report.add(
            r,
            None,
            "tour",
            format!("tour ends at ({}, {}), not back at the start ({}, {})", at.x, at.y, robot.start.x, robot.start.y),
        );
    }
    check_tour_visits(robot, goals.len(), &reached, visit_all, report);
}

fn check_tour_visits(
    robot: &crate::solution::RobotPlan,
    n_goals: usize,
    reached: &[usize],
    visit_all: bool,
    report: &mut CheckReport,
) {
    let r = Some(robot.id);
    let mut seen = vec![false; n_goals];
    for &g in &robot.tour {
        if g >= n_goals || std::mem::replace(&mut seen[g], true) {
            report.add(r, None, "tour", format!("tour lists goal {g} twice or out of range"));
        }
    }
    if visit_all && seen.iter().any(|s| !s) {
        report.add(r, None, "tour", "tour does not include every goal".to_string());
    }
    let mut sorted_tour = robot.tour.clone();
    sorted_tour.sort_unstable();
    let mut sorted_reached = reached.to_vec();
    sorted_reached.sort_unstable();
    sorted_reached.dedup();
    let failed = robot.segments.iter().any(|s| s.status == SegmentStatus::Failed);
    if !failed && sorted_tour != sorted_reached {
        report.add(r, None, "tour", "the goals the segments reach differ from the tour".to_string());
    }
    let sum: f64 = robot.segments.iter().map(|s| s.length).sum();
    if !close(sum, robot.length) {
        report.add(
            r,
            None,
            "length",
            format!("robot length {} differs from the sum of its segments {sum}", robot.length),
        );
    }
}

#[cfg(test)]
mod tests;
