//! Connected components of the free cells under the model's moves.

use std::collections::VecDeque;

use crate::collision::{CollisionModel, DIRECTIONS};

/// Label of cells that are not free.
pub const NOT_FREE: u32 = u32::MAX;

/// Component labels of all cells (row-major) and the size of each component.
///
/// Moves are symmetric (a free segment is free both ways), so the move graph is undirected and
/// a breadth-first flood labels it exactly.
pub fn components(model: &CollisionModel) -> (Vec<u32>, Vec<usize>) {
    let grid = model.grid();
    let width = grid.width() as i64;
    let mut label = vec![NOT_FREE; grid.cell_count()];
    let mut sizes = Vec::new();
    let mut queue = VecDeque::new();
    for seed in 0..grid.cell_count() {
        if label[seed] != NOT_FREE || !model.is_free_cell(grid.cell(seed)) {
            continue;
        }
        let id = sizes.len() as u32;
        label[seed] = id;
        queue.push_back(seed);
        let mut size = 0;
        while let Some(i) = queue.pop_front() {
            size += 1;
            let mask = model.move_mask_of(i);
            for (k, (dx, dy)) in DIRECTIONS.iter().enumerate() {
                if mask & (1 << k) != 0 {
                    let j = (i as i64 + dy * width + dx) as usize;
                    if label[j] == NOT_FREE {
                        label[j] = id;
                        queue.push_back(j);
                    }
                }
            }
        }
        sizes.push(size);
    }
    (label, sizes)
}
