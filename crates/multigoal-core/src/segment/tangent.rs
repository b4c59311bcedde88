//! Tangent geometry for shortest paths of a disk among unit squares.
//!
//! A shortest path for a point that keeps clearance c from obstacle squares is made of straight
//! segments and arcs of radius c around *convex corners*: grid vertices with exactly one blocked
//! cell among the four around them (the outside of the map counts as blocked). Around such a
//! corner the path may only wrap inside the free quadrant opposite the blocked cell, turning by
//! at most 90 degrees.
//!
//! Everything is expressed in travel directions ψ (radians, `atan2(dy, dx)` in grid axes). A
//! wrap with orientation `o` (+1: ψ increases along the arc, -1: it decreases) touches the circle
//! at angle θ = ψ - o π/2; for c = 0 the circle is the corner point itself.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use crate::cell::Point;
use crate::map::grid::OccupancyGrid;

/// Angular tolerance of window and turn tests.
const ANGLE_EPS: f64 = 1e-9;

/// A turn (radians) at most this small draws no arc: the path only touches the circle.
const MIN_TURN: f64 = 1e-12;

/// A convex obstacle corner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corner {
    /// The grid vertex.
    pub at: Point,
    /// Start angle (radians) of the free quadrant opposite the blocked cell, whose 90 degrees
    /// hold the wrapping arc.
    pub arc_start: f64,
}

/// All convex corners of the grid (vertices at half-integer coordinates).
pub fn convex_corners(grid: &OccupancyGrid) -> Vec<Corner> {
    let mut out = Vec::new();
    for vy in 0..=grid.height() as i64 {
        for vx in 0..=grid.width() as i64 {
            // the four cells around vertex (vx - 0.5, vy - 0.5): (x, y) for x in vx-1..=vx
            let quads = [(vx, vy, PI), (vx - 1, vy, 1.5 * PI), (vx - 1, vy - 1, 0.0), (vx, vy - 1, FRAC_PI_2)];
            let blocked: Vec<f64> = quads.iter().filter(|q| grid.is_blocked(q.0, q.1)).map(|q| q.2).collect();
            if let [arc_start] = blocked[..] {
                out.push(Corner { at: Point::new(vx as f64 - 0.5, vy as f64 - 0.5), arc_start });
            }
        }
    }
    out
}

/// `a` normalised to [-π, π).
pub fn wrap_angle(a: f64) -> f64 {
    (a + PI).rem_euclid(TAU) - PI
}

/// Whether the travel direction ψ may touch corner `c` with orientation `o`.
pub fn in_window(corner: &Corner, o: f64, psi: f64) -> bool {
    let first = corner.arc_start + o * FRAC_PI_2; // directions along the arc start here
    let offset = (psi - first).rem_euclid(TAU);
    offset <= FRAC_PI_2 + ANGLE_EPS || offset >= TAU - ANGLE_EPS
}

/// The turn (radians, >= 0) from ψ_in to ψ_out around a corner with orientation `o`, or
/// `None` if it would turn the wrong way.
pub fn turn(o: f64, psi_in: f64, psi_out: f64) -> Option<f64> {
    let t = wrap_angle(o * (psi_out - psi_in));
    if t >= -ANGLE_EPS {
        Some(t.max(0.0))
    } else {
        None
    }
}

/// The point where direction ψ touches the circle of radius `c` around `at` with orientation `o`.
pub fn touch_point(at: Point, c: f64, o: f64, psi: f64) -> Point {
    let theta = psi - o * FRAC_PI_2;
    Point::new(at.x + c * theta.cos(), at.y + c * theta.sin())
}

/// Direction and length of the tangent segment leaving circle (u, o_u) toward circle (w, o_w),
/// both of radius `c`; `None` if the circles are too close for it.
pub fn circle_to_circle(u: Point, o_u: f64, w: Point, o_w: f64, c: f64) -> Option<(f64, f64)> {
    let (dx, dy) = (w.x - u.x, w.y - u.y);
    let d = (dx * dx + dy * dy).sqrt();
    if d <= 0.0 {
        return None;
    }
    let beta = dy.atan2(dx);
    if o_u == o_w || c == 0.0 {
        return Some((beta, d));
    }
    if d < 2.0 * c {
        return None;
    }
    Some((beta + o_u * (2.0 * c / d).asin(), (d * d - 4.0 * c * c).max(0.0).sqrt()))
}

/// Direction and length of the tangent from point `p` to circle (w, o_w) of radius `c`.
pub fn point_to_circle(p: Point, w: Point, o_w: f64, c: f64) -> Option<(f64, f64)> {
    let (dx, dy) = (w.x - p.x, w.y - p.y);
    let d = (dx * dx + dy * dy).sqrt();
    if d < c || d == 0.0 {
        return None;
    }
    Some((dy.atan2(dx) - o_w * (c / d).asin(), (d * d - c * c).max(0.0).sqrt()))
}

/// Direction and length of the tangent from circle (u, o_u) of radius `c` to point `p`.
pub fn circle_to_point(u: Point, o_u: f64, p: Point, c: f64) -> Option<(f64, f64)> {
    let (dx, dy) = (p.x - u.x, p.y - u.y);
    let d = (dx * dx + dy * dy).sqrt();
    if d < c || d == 0.0 {
        return None;
    }
    Some((dy.atan2(dx) + o_u * (c / d).asin(), (d * d - c * c).max(0.0).sqrt()))
}

/// The arc from direction ψ_in to ψ_out around `at` (orientation `o`, turn `t`) as a polyline
/// whose pieces are tangent to the circle, so that it never comes closer than `c` to `at`;
/// pieces turn by at most `max_step` radians. Starts and ends on the circle.
pub fn arc_polyline(at: Point, c: f64, o: f64, psi_in: f64, t: f64, max_step: f64) -> Vec<Point> {
    let start = touch_point(at, c, o, psi_in);
    if c == 0.0 || t <= MIN_TURN {
        return vec![start];
    }
    let k = (t / max_step).ceil().max(1.0) as usize;
    let step = t / k as f64;
    let r = c / (0.5 * step).cos();
    let mut out = vec![start];
    for j in 0..k {
        let theta = psi_in - o * FRAC_PI_2 + o * (j as f64 + 0.5) * step;
        out.push(Point::new(at.x + r * theta.cos(), at.y + r * theta.sin()));
    }
    out.push(touch_point(at, c, o, psi_in + o * t));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::geometry::point_segment_distance;

    fn dir(psi: f64) -> (f64, f64) {
        (psi.cos(), psi.sin())
    }

    /// The tangent segments really are tangent: direction ψ, touching both circles.
    #[test]
    fn tangents_touch_both_circles() {
        let c = 0.5;
        let (u, w) = (Point::new(0.0, 0.0), Point::new(3.0, 1.0));
        for o_u in [1.0, -1.0] {
            for o_w in [1.0, -1.0] {
                let (psi, len) = circle_to_circle(u, o_u, w, o_w, c).unwrap();
                let (a, b) = (touch_point(u, c, o_u, psi), touch_point(w, c, o_w, psi));
                let (ex, ey) = dir(psi);
                assert!(((b.x - a.x) - len * ex).abs() < 1e-12 && ((b.y - a.y) - len * ey).abs() < 1e-12);
                assert!((point_segment_distance(u, a, b) - c).abs() < 1e-12);
                assert!((point_segment_distance(w, a, b) - c).abs() < 1e-12);
            }
        }
        let p = Point::new(-2.0, 3.0);
        for o in [1.0, -1.0] {
            let (psi, len) = point_to_circle(p, w, o, c).unwrap();
            let b = touch_point(w, c, o, psi);
            assert!((p.distance(b) - len).abs() < 1e-12);
            assert!((point_segment_distance(w, p, b) - c).abs() < 1e-12);
            let (psi, len) = circle_to_point(u, o, p, c).unwrap();
            let a = touch_point(u, c, o, psi);
            assert!((p.distance(a) - len).abs() < 1e-12);
            assert!((point_segment_distance(u, a, p) - c).abs() < 1e-12);
        }
    }

    #[test]
    fn corner_windows() {
        let grid = OccupancyGrid::from_rows(&["...", ".@.", "..."]).unwrap();
        let corners = convex_corners(&grid);
        assert_eq!(corners.len(), 4);
        // The corner (0.5, 0.5) of the block at (1, 1): the arc lies on the side of smaller x
        // and y (angles π..3π/2). Moving -x along the block's y = 0 side, then turning to +y
        // along its x = 0 side, ψ decreases from π to π/2: orientation -1.
        let tl = corners.iter().find(|c| c.at == Point::new(0.5, 0.5)).unwrap();
        assert!(in_window(tl, -1.0, FRAC_PI_2) && in_window(tl, -1.0, PI));
        assert!(!in_window(tl, -1.0, 0.0));
        assert_eq!(turn(-1.0, PI, FRAC_PI_2), Some(FRAC_PI_2));
        assert_eq!(turn(-1.0, FRAC_PI_2, PI), None);
        // the same corner, wrapped the other way: -y then +x
        assert!(in_window(tl, 1.0, 1.5 * PI) && in_window(tl, 1.0, 0.0));
    }

    #[test]
    fn arc_polyline_stays_outside_the_circle() {
        let at = Point::new(1.0, 1.0);
        let pts = arc_polyline(at, 0.5, 1.0, 0.3, 1.2, 0.2);
        for w in pts.windows(2) {
            assert!(point_segment_distance(at, w[0], w[1]) >= 0.5 - 1e-12);
        }
        assert!((pts[0].distance(at) - 0.5).abs() < 1e-12 && (pts[pts.len() - 1].distance(at) - 0.5).abs() < 1e-12);
    }
}
