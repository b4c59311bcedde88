//! Dijkstra distance fields on the 8-connected grid of free cell centres.
//!
//! The queue is a bucket queue with buckets one cell wide. Every move costs at least 1 (the
//! width of a bucket), so no cell of a bucket can improve another cell of the same bucket:
//! when a bucket is reached, the labels of its cells are final and they may be settled in any
//! order. That keeps Dijkstra exact at the cost of breadth-first search.

use crate::cell::Cell;
use crate::map::collision::{CollisionModel, DIRECTIONS};

/// Shortest 8-connected path length from the nearest of `sources` to every cell
/// (`f64::INFINITY` where unreachable or not free). Sources that are not free are ignored.
pub fn distance_field(model: &CollisionModel, sources: &[Cell]) -> Vec<f64> {
    distance_field_until(model, sources, &[])
}

/// As [`distance_field`], but stops as soon as every cell of `targets` (row-major indices)
/// is settled; cells further away may then be left infinite or not final. With no targets it
/// runs to the end.
pub fn distance_field_until(model: &CollisionModel, sources: &[Cell], targets: &[usize]) -> Vec<f64> {
    let mut field = DistanceField::new(model.grid().cell_count());
    field.run(model, sources, targets);
    field.dist
}

/// Buckets kept at once: a move costs less than 2, so the labels waiting while bucket `k` is
/// settled lie in buckets `k`, `k + 1` and `k + 2`, and three buckets used in turn hold them.
const RING: usize = 3;

/// No goal on a cell, in the `goal_of` map of [`DistanceField::run_nearest`].
pub const NO_GOAL: u32 = u32::MAX;

/// A distance field with its work arrays, reusable across runs: only the cells a run touched
/// are reset, so a worker that computes many fields does not clear the whole map each time.
#[derive(Debug, Clone)]
pub struct DistanceField {
    /// Distances of the last run (`f64::INFINITY` where not reached).
    pub dist: Vec<f64>,
    settled: Vec<bool>,
    target: Vec<bool>,
    touched: Vec<u32>,
    buckets: Vec<Vec<u32>>,
    /// Every cell not settled by the last run is at least this far from the sources
    /// (`f64::INFINITY` when the run settled every reachable cell).
    floor: f64,
}

impl DistanceField {
    /// Work arrays for grids of `cells` cells.
    pub fn new(cells: usize) -> Self {
        Self {
            dist: vec![f64::INFINITY; cells],
            settled: vec![false; cells],
            target: vec![false; cells],
            touched: Vec::new(),
            buckets: vec![Vec::new(); RING],
            floor: f64::INFINITY,
        }
    }

    /// Whether the last run settled cell `index`: its distance is then final.
    pub fn is_settled(&self, index: usize) -> bool {
        self.settled[index]
    }

    /// A lower bound of the distance of every cell the last run did not settle (infinite
    /// when it settled every reachable cell, so the others cannot be reached).
    pub fn floor(&self) -> f64 {
        self.floor
    }

    fn reset(&mut self) {
        for &i in &self.touched {
            self.dist[i as usize] = f64::INFINITY;
            self.settled[i as usize] = false;
        }
        self.touched.clear();
        self.buckets.iter_mut().for_each(Vec::clear);
    }

    fn relax(&mut self, j: usize, nd: f64) {
        if nd < self.dist[j] {
            if self.dist[j].is_infinite() {
                self.touched.push(j as u32);
            }
            self.dist[j] = nd;
            self.buckets[nd as usize % RING].push(j as u32);
        }
    }

    /// Computes the field from `sources`, stopping once every target (row-major index) is
    /// settled (no targets: the whole reachable map).
    pub fn run(&mut self, model: &CollisionModel, sources: &[Cell], targets: &[usize]) {
        let mut left = 0usize;
        for &t in targets {
            if !std::mem::replace(&mut self.target[t], true) {
                left += 1;
            }
        }
        let mut target = std::mem::take(&mut self.target);
        self.search(model, sources, |i, _| {
            if target[i] {
                left -= 1;
                return left == 0;
            }
            false
        });
        for &t in targets {
            target[t] = false;
        }
        self.target = target;
    }

    /// Runs from `source` until `count` goals other than the source's own are settled, or the
    /// reachable map is: `goal_of` maps every cell (row-major) to the goal on it, or
    /// [`NO_GOAL`]. Appends the goals settled, nearest first, with their distances, to
    /// `found`; every goal not among them is at least [`DistanceField::floor`] away.
    ///
    /// The cost is that of the region holding the `count` nearest goals, not of the map: the
    /// candidate lists of large goal sets (see [`crate::order::geodesic`]).
    pub fn run_nearest(
        &mut self,
        model: &CollisionModel,
        source: Cell,
        goal_of: &[u32],
        count: usize,
        found: &mut Vec<(u32, f64)>,
    ) {
        let grid = model.grid();
        let own = if grid.contains(source.x, source.y) { goal_of[grid.index(source)] } else { NO_GOAL };
        let mut left = count;
        if left == 0 {
            self.reset();
            self.floor = 0.0;
            return;
        }
        self.search(model, &[source], |i, d| {
            let g = goal_of[i];
            if g == NO_GOAL || g == own {
                return false;
            }
            found.push((g, d));
            left -= 1;
            left == 0
        });
    }

    /// Dijkstra from `sources`; `settle(cell, distance)` sees every cell once, when its
    /// distance is final, and ends the run by returning `true` ([`DistanceField::floor`] is
    /// then the bucket reached; otherwise infinite).
    fn search(&mut self, model: &CollisionModel, sources: &[Cell], mut settle: impl FnMut(usize, f64) -> bool) {
        self.reset();
        let grid = model.grid();
        for &s in sources {
            if model.is_free_cell(s) {
                self.relax(grid.index(s), 0.0);
            }
        }
        let width = grid.width() as isize;
        let offsets: [isize; 8] = DIRECTIONS.map(|(dx, dy)| dy as isize * width + dx as isize);
        let costs: [f64; 8] =
            DIRECTIONS.map(|(dx, dy)| if dx != 0 && dy != 0 { std::f64::consts::SQRT_2 } else { 1.0 });
        let mut k = 0;
        self.floor = f64::INFINITY;
        let mut empty_in_a_row = 0;
        'buckets: while empty_in_a_row < RING {
            let slot = k % RING;
            let bucket = std::mem::take(&mut self.buckets[slot]);
            empty_in_a_row = if bucket.is_empty() { empty_in_a_row + 1 } else { 0 };
            for &index in &bucket {
                let i = index as usize;
                if std::mem::replace(&mut self.settled[i], true) {
                    continue;
                }
                let d = self.dist[i];
                if settle(i, d) {
                    // the buckets below k are settled, so every other cell is at least k away
                    self.floor = k as f64;
                    self.buckets[slot] = bucket;
                    break 'buckets;
                }
                let mut mask = model.move_mask_of(i);
                while mask != 0 {
                    let dir = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    self.relax((i as isize + offsets[dir]) as usize, d + costs[dir]);
                }
            }
            self.buckets[slot] = bucket;
            self.buckets[slot].clear();
            k += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell::octile;
    use crate::map::grid::OccupancyGrid;
    use proptest::prelude::*;
    use std::collections::BinaryHeap;
    use std::sync::Arc;

    /// Textbook Dijkstra with a binary heap, for comparison.
    fn reference(model: &CollisionModel, s: Cell) -> Vec<f64> {
        let g = model.grid();
        let mut dist = vec![f64::INFINITY; g.cell_count()];
        let mut heap = BinaryHeap::new();
        dist[g.index(s)] = 0.0;
        heap.push((std::cmp::Reverse(0u64), g.index(s)));
        while let Some((std::cmp::Reverse(key), i)) = heap.pop() {
            let d = f64::from_bits(key);
            if d > dist[i] {
                continue;
            }
            for (j, c) in model.moves_from(i) {
                if d + c < dist[j] {
                    dist[j] = d + c;
                    heap.push((std::cmp::Reverse((d + c).to_bits()), j));
                }
            }
        }
        dist
    }

    #[test]
    fn empty_grid_gives_octile_distances() {
        let grid = Arc::new(OccupancyGrid::new(9, 7, vec![false; 63], 100).unwrap());
        let model = CollisionModel::new(grid.clone(), 0.5).unwrap();
        let field = distance_field(&model, &[Cell::new(2, 3)]);
        for (i, f) in field.iter().enumerate() {
            assert!((f - octile(Cell::new(2, 3), grid.cell(i))).abs() < 1e-12);
        }
    }

    proptest! {
        #[test]
        fn bucket_queue_equals_binary_heap(cells in proptest::collection::vec(proptest::bool::weighted(0.3), 400), s in 0usize..400, t in 0usize..400) {
            let grid = Arc::new(OccupancyGrid::new(20, 20, cells, 1000).unwrap());
            let model = CollisionModel::new(grid.clone(), 0.5).unwrap();
            let src = grid.cell(s);
            prop_assume!(model.is_free_cell(src));
            let field = distance_field(&model, &[src]);
            let expect = reference(&model, src);
            for (f, e) in field.iter().zip(&expect) {
                prop_assert!((f - e).abs() < 1e-9 || (f.is_infinite() && e.is_infinite()));
            }
            let partial = distance_field_until(&model, &[src], &[t]);
            prop_assert!((partial[t] - expect[t]).abs() < 1e-9 || (partial[t].is_infinite() && expect[t].is_infinite()));
        }
    }
}
