//! The potential field of the paper (Eq. 2-3) for one segment g1 -> g2.
//!
//! Eq. 2 defines, for every point p, the distance to the goal `d_p(p) = |p g2|` and the
//! distance to the straight line through g1 and g2, `d_l(p)`. The line is kept in the general
//! form `a x + b y + c = 0`, so vertical and horizontal lines need no special case (the paper's
//! slope form breaks on vertical lines). When g1 = g2 (D = 0) there is no line and `d_l = 0`.

use crate::cell::Point;
use crate::settings::PotentialKind;

/// The potential of one segment, ready to evaluate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Potential {
    kind: PotentialKind,
    goal: Point,
    a: f64,
    b: f64,
    c: f64,
    norm: f64,
    length: f64,
}

impl Potential {
    /// The potential that leads from `g1` to `g2`.
    pub fn new(kind: PotentialKind, g1: Point, g2: Point) -> Self {
        let (a, b) = (g1.y - g2.y, g2.x - g1.x);
        let c = g1.x * g2.y - g2.x * g1.y;
        let norm = a.hypot(b);
        Self { kind, goal: g2, a, b, c, norm, length: g1.distance(g2) }
    }

    /// Distance from `p` to the goal g2.
    pub fn goal_distance(&self, p: Point) -> f64 {
        p.distance(self.goal)
    }

    /// Distance from `p` to the line through g1 and g2 (0 if g1 = g2).
    pub fn line_distance(&self, p: Point) -> f64 {
        if self.norm == 0.0 {
            0.0
        } else {
            (self.a * p.x + self.b * p.y + self.c).abs() / self.norm
        }
    }

    /// The potential at `p`.
    ///
    /// ```
    /// use multigoal_core::cell::Point;
    /// use multigoal_core::segment::potential::Potential;
    /// use multigoal_core::settings::PotentialKind;
    /// let e = Potential::new(PotentialKind::DEFAULT, Point::new(0.0, 0.0), Point::new(4.0, 0.0));
    /// assert_eq!(e.at(Point::new(4.0, 0.0)), 0.0);
    /// assert_eq!(e.at(Point::new(4.0, 2.0)), 2.0 + 0.5 * 2.0);
    /// ```
    pub fn at(&self, p: Point) -> f64 {
        let dp = self.goal_distance(p);
        match self.kind {
            PotentialKind::Euclidean => dp,
            PotentialKind::Paper { weight } => dp + weight * self.line_distance(p),
            PotentialKind::Literal => {
                let dl = self.line_distance(p);
                if self.length == 0.0 {
                    return dp;
                }
                let s = (dp * dp - dl * dl).max(0.0).sqrt();
                ((s / self.length).powi(2) + dl * dl).sqrt()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn pt(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    #[test]
    fn vertical_and_horizontal_lines_work() {
        let v = Potential::new(PotentialKind::DEFAULT, pt(3.0, 0.0), pt(3.0, 10.0));
        assert!((v.line_distance(pt(5.0, 4.0)) - 2.0).abs() < 1e-12);
        let h = Potential::new(PotentialKind::DEFAULT, pt(0.0, 2.0), pt(9.0, 2.0));
        assert!((h.line_distance(pt(4.0, -1.0)) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn empty_segment_is_plain_distance() {
        let e = Potential::new(PotentialKind::DEFAULT, pt(1.0, 1.0), pt(1.0, 1.0));
        assert_eq!(e.at(pt(4.0, 5.0)), 5.0);
        let l = Potential::new(PotentialKind::Literal, pt(1.0, 1.0), pt(1.0, 1.0));
        assert_eq!(l.at(pt(4.0, 5.0)), 5.0);
    }

    /// SPEC's measured fact: `literal` has a free-space local minimum at (5, 13) for
    /// g1 = (1, 11), g2 = (7, 14) on the 8-connected grid.
    #[test]
    fn literal_has_a_local_minimum_off_the_goal() {
        let e = Potential::new(PotentialKind::Literal, pt(1.0, 11.0), pt(7.0, 14.0));
        let here = e.at(pt(5.0, 13.0));
        for (dx, dy) in crate::map::collision::DIRECTIONS {
            assert!(e.at(pt(5.0 + dx as f64, 13.0 + dy as f64)) > here);
        }
    }

    proptest! {
        #[test]
        fn paper_potential_shape(x1 in -20.0f64..20.0, y1 in -20.0f64..20.0, x2 in -20.0f64..20.0, y2 in -20.0f64..20.0,
                                 px in -30.0f64..30.0, py in -30.0f64..30.0, t in 0.05f64..3.0) {
            let (g1, g2, p) = (pt(x1, y1), pt(x2, y2), pt(px, py));
            let e = Potential::new(PotentialKind::DEFAULT, g1, g2);
            // minimum 0 at g2, positive elsewhere
            prop_assert!(e.at(g2).abs() < 1e-9);
            prop_assert!(p.distance(g2) < 1e-6 || e.at(p) > e.at(g2));
            let d = g1.distance(g2);
            prop_assume!(d > 1e-3);
            let (ux, uy) = ((x2 - x1) / d, (y2 - y1) / d);
            // symmetric about the g1-g2 line: reflect p across it
            let (qx, qy) = (px - x1, py - y1);
            let along = qx * ux + qy * uy;
            let mirror = pt(x1 + 2.0 * along * ux - qx, y1 + 2.0 * along * uy - qy);
            prop_assert!((e.at(p) - e.at(mirror)).abs() < 1e-9 * (1.0 + e.at(p)));
            // along the line, increasing away from g2 (both directions)
            let on = |s: f64| pt(x2 + s * ux, y2 + s * uy);
            prop_assert!(e.at(on(t + 0.5)) > e.at(on(t)));
            prop_assert!(e.at(on(-t - 0.5)) > e.at(on(-t)));
            // away from the line, at the same foot point, increasing
            let (nx, ny) = (-uy, ux);
            let foot = on(-along + d);
            let off = |s: f64| pt(foot.x + s * nx, foot.y + s * ny);
            prop_assert!(e.at(off(t + 0.5)) > e.at(off(t)));
        }
    }
}
