//! Connected components of the free cells under the model's moves.

use std::collections::VecDeque;

use crate::map::collision::CollisionModel;

/// Label of cells that are not free.
pub const NOT_FREE: u32 = u32::MAX;

/// Component labels of all cells (row-major) and the size of each component, computed once per
/// model and kept with it (every problem checks its goals against them).
pub fn components(model: &CollisionModel) -> &(Vec<u32>, Vec<usize>) {
    model.components_slot().get_or_init(|| label_components(model))
}

/// Labels the components by a breadth-first flood.
///
/// Moves are symmetric (a free segment is free both ways), so the move graph is undirected and
/// a breadth-first flood labels it exactly.
fn label_components(model: &CollisionModel) -> (Vec<u32>, Vec<usize>) {
    let grid = model.grid();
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
            for (j, _) in model.moves_from(i) {
                if label[j] == NOT_FREE {
                    label[j] = id;
                    queue.push_back(j);
                }
            }
        }
        sizes.push(size);
    }
    (label, sizes)
}
