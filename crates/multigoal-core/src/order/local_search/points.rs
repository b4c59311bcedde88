//! Straight-line distances computed on demand, and the candidate lists of points from a
//! bucket grid: ordering thousands of points needs neither an n x n matrix nor n^2 work.

use super::sparse::Metric;
use crate::cell::Point;

/// Straight-line distances between points, computed when read.
pub(super) struct PointMetric<'p> {
    points: &'p [Point],
}

impl<'p> PointMetric<'p> {
    pub(super) fn new(points: &'p [Point]) -> Self {
        Self { points }
    }
}

impl Metric for PointMetric<'_> {
    fn size(&self) -> usize {
        self.points.len()
    }

    #[inline]
    fn dist(&self, a: usize, b: usize) -> f64 {
        // not `f64::hypot`, whose care for overflow costs more than the rest of a move; the
        // two agree to the last bit or so, far below the resolution of any goal set
        let (p, q) = (self.points[a], self.points[b]);
        let (dx, dy) = (p.x - q.x, p.y - q.y);
        (dx * dx + dy * dy).sqrt()
    }
}

/// Points per bucket of the grid, on average.
const PER_BUCKET: f64 = 2.0;

/// Points with their distance from a point, nearest first.
type Ranked = Vec<(f64, usize)>;

/// Candidate lists of points: the `k` nearest points of each point, and the nearest
/// `per_quadrant` in each quadrant around it however far (LKH's quadrant candidates) where
/// those are not among the nearest; nearest first, ties to the lower index, as `(lists,
/// first)` (the list of point i is `lists[first[i]..first[i + 1]]`). Goals in rooms or
/// clusters so keep candidates in the neighbouring clusters, which lists of nearest points
/// lose, and without those edges no move can mend how a tour links the clusters (measured on
/// 1000 points in 15 clusters: 2.9% above LKH-3 with nearest points alone, 0.3% with these,
/// in one second). On uniform points few lists grow.
pub(super) fn quadrant_points(points: &[Point], k: usize, per_quadrant: usize) -> (Vec<usize>, Vec<usize>) {
    let n = points.len();
    let k = k.min(n.saturating_sub(1));
    if k == 0 {
        return (Vec::new(), vec![0; n + 1]);
    }
    let grid = BucketGrid::new(points);
    let (mut lists, mut first) = (Vec::with_capacity(n * k), Vec::with_capacity(n + 1));
    first.push(0);
    let (mut near, mut quads): (Ranked, [Ranked; 4]) = Default::default();
    for i in 0..n {
        grid.search(points, i, k, per_quadrant, &mut near, &mut quads);
        let mut chosen = near.clone();
        for &c in quads.iter().flatten() {
            if !chosen.contains(&c) {
                chosen.push(c);
            }
        }
        chosen.sort_unstable_by(by_distance);
        lists.extend(chosen.iter().map(|&(_, j)| j));
        first.push(lists.len());
    }
    (lists, first)
}

/// Nearer first, ties to the lower index.
fn by_distance(a: &(f64, usize), b: &(f64, usize)) -> std::cmp::Ordering {
    a.0.total_cmp(&b.0).then(a.1.cmp(&b.1))
}

/// Points sorted into square buckets.
struct BucketGrid {
    x0: f64,
    y0: f64,
    size: f64,
    cols: usize,
    rows: usize,
    /// The points of bucket b are `members[start[b]..start[b + 1]]`.
    start: Vec<usize>,
    members: Vec<usize>,
}

impl BucketGrid {
    fn new(points: &[Point]) -> Self {
        let (mut x0, mut y0, mut x1, mut y1) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
        for p in points {
            (x0, y0, x1, y1) = (x0.min(p.x), y0.min(p.y), x1.max(p.x), y1.max(p.y));
        }
        let (w, h) = ((x1 - x0).max(0.0), (y1 - y0).max(0.0));
        let buckets = (points.len() as f64 / PER_BUCKET).max(1.0);
        let size = ((w * h / buckets).sqrt()).max(w.max(h) / buckets).max(f64::MIN_POSITIVE);
        let cols = ((w / size) as usize + 1).min(1 << 16);
        let rows = ((h / size) as usize + 1).min(1 << 16);
        let mut grid =
            Self { x0, y0, size, cols, rows, start: vec![0; cols * rows + 1], members: vec![0; points.len()] };
        let index: Vec<usize> = points.iter().map(|&p| grid.index(grid.bucket_of(p))).collect();
        for &b in &index {
            grid.start[b + 1] += 1;
        }
        for b in 0..cols * rows {
            grid.start[b + 1] += grid.start[b];
        }
        let mut fill = grid.start.clone();
        for (i, &b) in index.iter().enumerate() {
            grid.members[fill[b]] = i;
            fill[b] += 1;
        }
        grid
    }

    fn bucket_of(&self, p: Point) -> (usize, usize) {
        let cx = (((p.x - self.x0) / self.size) as usize).min(self.cols - 1);
        let cy = (((p.y - self.y0) / self.size) as usize).min(self.rows - 1);
        (cx, cy)
    }

    fn index(&self, (cx, cy): (usize, usize)) -> usize {
        cy * self.cols + cx
    }

    /// The `k` nearest other points of point `i` into `near` and the nearest `per_quadrant` in
    /// each quadrant around it into `quads`: rings of buckets around it until every list is
    /// full and nearer than anything beyond the ring (or the rings have covered the grid;
    /// quadrants without points stay short).
    fn search(
        &self,
        points: &[Point],
        i: usize,
        k: usize,
        per_quadrant: usize,
        near: &mut Ranked,
        quads: &mut [Ranked; 4],
    ) {
        let p = points[i];
        near.clear();
        quads.iter_mut().for_each(Vec::clear);
        let (cx, cy) = self.bucket_of(p);
        for ring in 0.. {
            self.for_ring(cx, cy, ring, |j| {
                if j != i {
                    let d = p.distance(points[j]);
                    near.push((d, j));
                    let (dx, dy) = (points[j].x - p.x, points[j].y - p.y);
                    quads[usize::from(dx < 0.0) * 2 + usize::from(dy < 0.0)].push((d, j));
                }
            });
            near.sort_unstable_by(by_distance);
            near.truncate(k);
            for q in quads.iter_mut() {
                q.sort_unstable_by(by_distance);
                q.truncate(per_quadrant);
            }
            // every point beyond this ring is at least `ring * size` away
            let reach = ring as f64 * self.size;
            let settled = |l: &Ranked, m: usize| m == 0 || (l.len() == m && l[m - 1].0 < reach);
            if (settled(near, k) && quads.iter().all(|q| settled(q, per_quadrant))) || ring > self.cols.max(self.rows) {
                break;
            }
        }
    }

    /// Calls `visit` on every point of the buckets at Chebyshev distance `ring` from (cx, cy).
    fn for_ring(&self, cx: usize, cy: usize, ring: usize, mut visit: impl FnMut(usize)) {
        let (cx, cy, r) = (cx as isize, cy as isize, ring as isize);
        for y in cy - r..=cy + r {
            if y < 0 || y >= self.rows as isize {
                continue;
            }
            let on_edge = y == cy - r || y == cy + r;
            let step = if on_edge || r == 0 { 1 } else { 2 * r };
            let mut x = cx - r;
            while x <= cx + r {
                if x >= 0 && x < self.cols as isize {
                    let b = self.index((x as usize, y as usize));
                    for &j in &self.members[self.start[b]..self.start[b + 1]] {
                        visit(j);
                    }
                }
                x += step;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::order::matrix::nearest;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn grid_neighbours_equal_brute_force() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for (n, k) in [(1, 5), (2, 5), (7, 10), (300, 10), (1000, 8)] {
            // Clustered and duplicated points as well as spread ones.
            let mut points: Vec<Point> = (0..n)
                .map(|i| {
                    if i % 7 == 3 {
                        Point { x: 5.0, y: 5.0 }
                    } else {
                        Point { x: rng.random_range(0.0..100.0), y: rng.random_range(0.0..3.0) }
                    }
                })
                .collect();
            points.rotate_left(n / 2);
            let kk = k.min(n - 1);
            let mut scratch = Vec::new();
            let (lists, first) = quadrant_points(&points, k, 0);
            let (extended, extended_first) = quadrant_points(&points, k, 1);
            for i in 0..n {
                let row: Vec<f64> = points.iter().map(|&q| points[i].distance(q)).collect();
                let expected = nearest(&row, (0..n).filter(|&j| j != i), kk, &mut scratch).to_vec();
                assert_eq!(&lists[first[i]..first[i + 1]], expected, "n = {n}, point {i}");
                // nearest first: the nearest points, then the quadrants' nearest beyond them
                let quadrant = |j: usize| {
                    let (dx, dy) = (points[j].x - points[i].x, points[j].y - points[i].y);
                    usize::from(dx < 0.0) * 2 + usize::from(dy < 0.0)
                };
                let mut want = expected.clone();
                for q in 0..4 {
                    let inside = (0..n).filter(|&j| j != i && quadrant(j) == q);
                    if let Some(&j) = nearest(&row, inside, 1, &mut scratch).first() {
                        if !want.contains(&j) {
                            want.push(j);
                        }
                    }
                }
                want.sort_by(|&a, &b| row[a].total_cmp(&row[b]).then(a.cmp(&b)));
                assert_eq!(&extended[extended_first[i]..extended_first[i + 1]], want, "n = {n}, point {i}");
            }
        }
    }
}
