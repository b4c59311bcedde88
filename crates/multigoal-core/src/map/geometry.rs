//! Exact distances between points, segments and the unit obstacle squares of the grid.

use crate::cell::Point;

/// Tolerance for comparisons of distances that are exact in real arithmetic (a move along a
/// row next to a wall is at distance exactly 0.5; in floating point it may come out as
/// 0.49999999999999994).
pub const EPS: f64 = 1e-9;

/// The smallest positive clearance, in cells. Below it the rounding of the geometry (about
/// 1e-16 per coordinate) is no longer small against the clearance, so a "free" answer could
/// not be trusted; such clearances are refused and 0 (touching allowed) is the next choice.
pub const MIN_CLEARANCE: f64 = 1e-6;

/// The smallest distance that counts as keeping clearance `c`.
///
/// The tolerance `min(EPS, c / 1000)` absorbs rounding (0.49999999999999994 for an exact 0.5;
/// about 1e-15 in the coordinates of a path bent around a corner at the clearance) but never
/// reaches `c`: for every positive clearance the floor is positive, so a point on or inside an
/// obstacle (distance 0) is never free. Every accepted clearance (at least [`MIN_CLEARANCE`])
/// gets the full `EPS`. At `c = 0` it is `-EPS` (touching allowed, the same slack).
pub fn clearance_floor(c: f64) -> f64 {
    if c == 0.0 {
        -EPS
    } else {
        c - EPS.min(c * 1e-3)
    }
}

/// Half the side of an obstacle square.
const HALF: f64 = 0.5;

/// Distance from `p` to the closed unit square centred at `centre`.
pub fn point_square_distance(p: Point, centre: Point) -> f64 {
    let dx = ((p.x - centre.x).abs() - HALF).max(0.0);
    let dy = ((p.y - centre.y).abs() - HALF).max(0.0);
    dx.hypot(dy)
}

/// Distance from `p` to the segment `a`-`b`.
pub fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let len2 = dx * dx + dy * dy;
    if len2 == 0.0 {
        return p.distance(a);
    }
    let t = (((p.x - a.x) * dx + (p.y - a.y) * dy) / len2).clamp(0.0, 1.0);
    p.distance(Point::new(a.x + t * dx, a.y + t * dy))
}

/// The parameter interval `[t0, t1]` of the part of segment `a`-`b` inside the closed unit
/// square centred at `centre` (Liang-Barsky clipping), or `None` if they do not meet.
pub fn clip_to_square(a: Point, b: Point, centre: Point) -> Option<(f64, f64)> {
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    let d = [b.x - a.x, b.y - a.y];
    let lo = [centre.x - HALF - a.x, centre.y - HALF - a.y];
    let hi = [centre.x + HALF - a.x, centre.y + HALF - a.y];
    for axis in 0..2 {
        if d[axis] == 0.0 {
            if lo[axis] > 0.0 || hi[axis] < 0.0 {
                return None;
            }
            continue;
        }
        let (mut enter, mut leave) = (lo[axis] / d[axis], hi[axis] / d[axis]);
        if enter > leave {
            std::mem::swap(&mut enter, &mut leave);
        }
        t0 = t0.max(enter);
        t1 = t1.min(leave);
        if t0 > t1 {
            return None;
        }
    }
    Some((t0, t1))
}

/// Distance from segment `a`-`b` to the closed unit square centred at `centre`.
///
/// Two disjoint convex polygons are closest at a vertex of one of them, so it is the smallest
/// of the endpoint-to-square and corner-to-segment distances.
pub fn segment_square_distance(a: Point, b: Point, centre: Point) -> f64 {
    if clip_to_square(a, b, centre).is_some() {
        return 0.0;
    }
    let mut best = point_square_distance(a, centre).min(point_square_distance(b, centre));
    for (sx, sy) in [(-HALF, -HALF), (HALF, -HALF), (HALF, HALF), (-HALF, HALF)] {
        let corner = Point::new(centre.x + sx, centre.y + sy);
        best = best.min(point_segment_distance(corner, a, b));
    }
    best
}

/// Whether segment `a`-`b` passes through the open interior of the unit square at `centre`.
///
/// The part of a segment inside a convex set is a chord; if any point of the chord is interior
/// then its midpoint is, so testing the midpoint is exact.
pub fn segment_enters_square(a: Point, b: Point, centre: Point) -> bool {
    match clip_to_square(a, b, centre) {
        Some((t0, t1)) => {
            let t = 0.5 * (t0 + t1);
            let m = Point::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
            (m.x - centre.x).abs() < HALF - EPS && (m.y - centre.y).abs() < HALF - EPS
        }
        None => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clearance_floor_is_positive_for_every_positive_clearance() {
        for c in [1e-300, 1e-12, 1e-9, MIN_CLEARANCE, 0.3, 0.5, 1.0, 1.5, 100.0] {
            let f = clearance_floor(c);
            assert!(f > 0.0 && f < c, "c = {c}: floor {f}");
        }
        assert!(clearance_floor(0.0) < 0.0);
        // the rounding of an exact half-cell distance is absorbed
        assert!(0.5f64.next_down() >= clearance_floor(0.5));
    }

    #[test]
    fn diagonal_past_a_corner_touches_it() {
        let d = segment_square_distance(Point::new(0.0, 0.0), Point::new(1.0, 1.0), Point::new(1.0, 0.0));
        assert!(d.abs() < 1e-12);
        assert!(!segment_enters_square(Point::new(0.0, 0.0), Point::new(1.0, 1.0), Point::new(1.0, 0.0)));
    }

    #[test]
    fn move_along_a_wall_is_half_a_cell_away() {
        let d = segment_square_distance(Point::new(0.0, 0.0), Point::new(5.0, 0.0), Point::new(2.0, 1.0));
        assert!((d - 0.5).abs() < 1e-12);
    }

    #[test]
    fn corner_distance_to_a_far_diagonal() {
        let d = segment_square_distance(Point::new(0.0, 0.0), Point::new(1.0, 1.0), Point::new(2.0, 0.0));
        assert!((d - 1.0 / 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn crossing_segment_enters() {
        assert!(segment_enters_square(Point::new(-1.0, 0.2), Point::new(1.0, 0.1), Point::new(0.0, 0.0)));
        // along an edge: touches, does not enter
        assert!(!segment_enters_square(Point::new(-1.0, 0.5), Point::new(1.0, 0.5), Point::new(0.0, 0.0)));
    }
}
