//! Straight-line distances computed on demand, and the nearest points of every point from a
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

/// The `k` nearest other points of every point (all of them if fewer), nearest first, ties to
/// the lower index: `n * k` entries, point by point. Each search visits rings of buckets
/// around its point until the ring is farther than the k-th point found.
pub(super) fn nearest_points(points: &[Point], k: usize) -> Vec<usize> {
    let n = points.len();
    let k = k.min(n.saturating_sub(1));
    if k == 0 {
        return Vec::new();
    }
    let grid = BucketGrid::new(points);
    let mut lists = Vec::with_capacity(n * k);
    let mut found: Vec<(f64, usize)> = Vec::new();
    for (i, &p) in points.iter().enumerate() {
        found.clear();
        let (cx, cy) = grid.bucket_of(p);
        let mut ring = 0usize;
        loop {
            grid.for_ring(cx, cy, ring, |j| {
                if j != i {
                    found.push((p.distance(points[j]), j));
                }
            });
            // Every point beyond this ring is at least `ring * size` away.
            let reach = ring as f64 * grid.size;
            if found.len() >= k {
                found.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                found.truncate(k);
                if found[k - 1].0 < reach {
                    break;
                }
            }
            if ring > grid.cols.max(grid.rows) {
                break;
            }
            ring += 1;
        }
        found.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        lists.extend(found.iter().take(k).map(|&(_, j)| j));
    }
    lists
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
            let lists = nearest_points(&points, k);
            let kk = k.min(n - 1);
            let mut scratch = Vec::new();
            for i in 0..n {
                let row: Vec<f64> = points.iter().map(|&q| points[i].distance(q)).collect();
                let expected = nearest(&row, (0..n).filter(|&j| j != i), kk, &mut scratch);
                assert_eq!(&lists[i * kk..(i + 1) * kk], expected, "n = {n}, point {i}");
            }
        }
    }
}
