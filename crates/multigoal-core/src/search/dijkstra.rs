//! Dijkstra distance fields on the 8-connected grid of free cell centres.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::collision::CollisionModel;
use crate::grid::Cell;

#[derive(Clone, Copy, PartialEq)]
struct Entry {
    d: f64,
    index: u32,
}

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other.d.total_cmp(&self.d).then(other.index.cmp(&self.index))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Shortest 8-connected path length from the nearest of `sources` to every cell
/// (`f64::INFINITY` where unreachable or not free). Sources that are not free are ignored.
pub fn distance_field(model: &CollisionModel, sources: &[Cell]) -> Vec<f64> {
    let grid = model.grid();
    let mut dist = vec![f64::INFINITY; grid.cell_count()];
    let mut open = BinaryHeap::new();
    for &s in sources {
        if model.is_free_cell(s) {
            let i = grid.index(s);
            dist[i] = 0.0;
            open.push(Entry { d: 0.0, index: i as u32 });
        }
    }
    while let Some(Entry { d, index }) = open.pop() {
        let i = index as usize;
        if d > dist[i] {
            continue;
        }
        for (j, cost) in model.moves_from(i) {
            let nd = d + cost;
            if nd < dist[j] {
                dist[j] = nd;
                open.push(Entry { d: nd, index: j as u32 });
            }
        }
    }
    dist
}
