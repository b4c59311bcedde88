//! Point-to-point grid searches on shared MovingAI maps, with their answers checked: A* and
//! jump point search over the same scenario queries (20 evenly spread over each scenario
//! file), every length asserted equal to the scenario's optimum before anything is timed.
//! Skipped with a note when the shared data are absent.
//!
//! Run with `cargo bench -p multigoal-core --bench search`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};

use multigoal_core::cell::Cell;
use multigoal_core::segment::astar::AStar;
use multigoal_core::segment::jps::Jps;
use multigoal_core::termination::Termination;

#[path = "common/movingai.rs"]
mod movingai;
use movingai::{data, movingai};

/// Maps of the benchmark: a city (256 x 256) and random obstacles (512 x 512).
const MAPS: [&str; 2] = ["Berlin_1_256", "random512-10-0"];

/// Queries per map, evenly spread over its scenario file (short to long).
const QUERIES: usize = 20;

/// `QUERIES` scenario queries (start, goal, optimal length), start != goal.
fn scenario(name: &str) -> Option<Vec<(Cell, Cell, f64)>> {
    let text = std::fs::read_to_string(data().join("scen").join(format!("{name}.map.scen"))).ok()?;
    let all: Vec<(Cell, Cell, f64)> = text
        .lines()
        .filter_map(|line| {
            let f: Vec<&str> = line.split_whitespace().collect();
            if f.len() < 9 {
                return None;
            }
            let n = |k: usize| f[k].parse::<i64>().ok();
            let (start, goal) = (Cell::new(n(4)?, n(5)?), Cell::new(n(6)?, n(7)?));
            (start != goal).then_some((start, goal, f[8].parse().ok()?))
        })
        .collect();
    (all.len() >= QUERIES).then(|| (0..QUERIES).map(|k| all[k * (all.len() - 1) / (QUERIES - 1)]).collect())
}

/// The scenario files print 6 to 8 significant digits: 2436.82 for 2436.8246.
fn is_optimal(length: f64, optimal: f64) -> bool {
    (length - optimal).abs() <= 1e-3_f64.max(1e-5 * optimal)
}

#[allow(clippy::print_stderr, reason = "a bench says why it measured nothing")]
fn searches(c: &mut Criterion) {
    let never = Termination::never();
    for name in MAPS {
        let (Some(model), Some(queries)) = (movingai(name), scenario(name)) else {
            eprintln!("search benches skipped for {name}: shared data not found beside the project");
            continue;
        };
        let mut astar = AStar::new(model.grid().cell_count());
        let mut jps = Jps::new(&model);
        assert!(jps.prunes(), "clearance 0.5 has the uniform moves");
        for &(start, goal, optimal) in &queries {
            let a = astar.find_path(&model, start, goal, &never).length;
            let j = jps.find_path(&model, start, goal, &never).length;
            assert!(is_optimal(a, optimal) && is_optimal(j, optimal), "{name} {start:?} {goal:?}: {a} {j} {optimal}");
        }
        let mut group = c.benchmark_group(format!("{name} {QUERIES} scenario queries"));
        group.sample_size(10);
        group.bench_function("astar", |b| {
            b.iter(|| {
                queries.iter().map(|&(s, t, _)| astar.find_path(&model, black_box(s), t, &never).length).sum::<f64>()
            });
        });
        group.bench_function("jps", |b| {
            b.iter(|| {
                queries.iter().map(|&(s, t, _)| jps.find_path(&model, black_box(s), t, &never).length).sum::<f64>()
            });
        });
        group.finish();
    }
}

criterion_group!(benches, searches);
criterion_main!(benches);
