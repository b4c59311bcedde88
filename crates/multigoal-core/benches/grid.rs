//! Grid benchmarks that also check their answers: the Dijkstra distance field and the
//! geodesic matrix of 250 cells on the shared `maze512-8-0` MovingAI map (skipped with a note
//! when the shared data are absent), each field checked against A* lengths.
//!
//! Run with `cargo bench -p multigoal-core --bench grid`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use multigoal_core::cell::Cell;
use multigoal_core::map::collision::CollisionModel;
use multigoal_core::map::distance_field::distance_field;
use multigoal_core::order::geodesic::geodesic_matrix;
use multigoal_core::segment::astar::astar;
use multigoal_core::termination::Termination;

#[path = "common/movingai.rs"]
mod movingai;

/// Cells of the geodesic matrix: 50 robots and 200 goals, the fleet scale of the split mode.
const MATRIX_CELLS: usize = 250;

/// Starts of the fleet matrix benchmark (the first cells).
const FLEET_STARTS: usize = 50;

fn free_cells(model: &CollisionModel, n: usize, seed: u64) -> Vec<Cell> {
    let grid = model.grid();
    let free: Vec<Cell> = (0..grid.cell_count()).map(|i| grid.cell(i)).filter(|&c| model.is_free_cell(c)).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| free[rng.random_range(0..free.len())]).collect()
}

#[allow(clippy::print_stderr, reason = "a bench says why it measured nothing")]
fn fields(c: &mut Criterion) {
    let Some(model) = movingai::movingai("maze512-8-0") else {
        eprintln!("grid benches skipped: shared data not found beside the project");
        return;
    };
    let cells = free_cells(&model, MATRIX_CELLS, 1);
    let never = Termination::never();
    let field = distance_field(&model, &cells[..1]);
    let d = geodesic_matrix(&model, &cells, 0, &never);
    for j in 1..4 {
        let a_star = astar(&model, cells[0], cells[j]).length;
        assert!((field[model.grid().index(cells[j])] - a_star).abs() < 1e-9, "field against A*");
        assert!((d[j] - a_star).abs() < 1e-9, "matrix against A*");
    }
    c.bench_function("distance_field maze512", |b| b.iter(|| distance_field(&model, black_box(&cells[..1]))));
    let mut group = c.benchmark_group("geodesic_matrix");
    group.sample_size(10);
    group.bench_function("maze512 250 cells", |b| b.iter(|| geodesic_matrix(&model, black_box(&cells), 0, &never)));
    // a fleet's matrix: 50 starts never paired among themselves, 200 goals
    group.bench_function("maze512 50 starts 200 goals", |b| {
        b.iter(|| geodesic_matrix(&model, black_box(&cells), FLEET_STARTS, &never));
    });
    group.finish();
}

criterion_group!(benches, fields);
criterion_main!(benches);
