//! Large goal sets ordered by `best` on geodesic distances: the full matrix against the
//! nearest-goal candidates of `order::geodesic`, on the same goals of the shared 512 x 512
//! MovingAI maps (skipped with a note when the shared data are absent).
//!
//! Per map and goal count: the time of the distances and of the ordering, the memory of the
//! distances (the full path holds the n x n matrix and the local search's symmetrised copy),
//! and the geodesic length of the tour found (every edge by A*), with the ratios. The full path
//! runs up to `FULL_MAX` goals.
//!
//! Run with `cargo bench -p multigoal-core --bench large_goals` (`-- 1000 5000` for other goal
//! counts); `-- --test` runs one small case and checks that both paths give valid tours of
//! nearly the same length.

use std::time::Instant;

use multigoal_core::cell::Cell;
use multigoal_core::map::collision::CollisionModel;
use multigoal_core::order::geodesic::{geodesic_candidates, geodesic_matrix, GEODESIC_CANDIDATES};
use multigoal_core::order::local_search::{improve_tour, improve_tour_sparse};
use multigoal_core::order::matrix::DistanceMatrix;
use multigoal_core::problem::goals::random_goals;
use multigoal_core::segment::astar::astar;
use multigoal_core::settings::LocalSearchSettings;
use multigoal_core::termination::Termination;

#[path = "common/movingai.rs"]
mod movingai;
use movingai::movingai;

/// Most goals of the full-matrix path (5000 goals take minutes and 400 MB).
const FULL_MAX: usize = 2000;

/// The tour's length with every edge measured by A*.
fn geodesic_length(model: &CollisionModel, goals: &[Cell], tour: &[usize]) -> f64 {
    (0..tour.len()).map(|i| astar(model, goals[tour[i]], goals[tour[(i + 1) % tour.len()]]).length).sum()
}

fn check_tour(tour: &[usize], n: usize) {
    let mut sorted = tour.to_vec();
    sorted.sort_unstable();
    assert!(sorted.iter().copied().eq(0..n) && tour[0] == 0, "not a tour from goal 0");
}

struct Run {
    distances_ms: f64,
    order_ms: f64,
    memory_mb: f64,
    length: f64,
}

fn sparse(model: &CollisionModel, goals: &[Cell], ls: &LocalSearchSettings) -> Run {
    let never = Termination::never();
    let t = Instant::now();
    let d = geodesic_candidates(model, goals, GEODESIC_CANDIDATES, &never);
    let distances_ms = t.elapsed().as_secs_f64() * 1e3;
    // lists of (u32, f64), a floor and the landmark distances per goal
    let memory_mb = (goals.len() * (GEODESIC_CANDIDATES * 12 + 8 + 16 * 8)) as f64 / 1e6;
    let t = Instant::now();
    let exact = |a: usize, b: usize| astar(model, goals[a], goals[b]).length;
    let tour = improve_tour_sparse(d, ls, &exact, &never).unwrap();
    let order_ms = t.elapsed().as_secs_f64() * 1e3;
    check_tour(&tour, goals.len());
    Run { distances_ms, order_ms, memory_mb, length: geodesic_length(model, goals, &tour) }
}

fn full(model: &CollisionModel, goals: &[Cell], ls: &LocalSearchSettings) -> Run {
    let n = goals.len();
    let never = Termination::never();
    let t = Instant::now();
    let d = geodesic_matrix(model, goals, 0, &never);
    let distances_ms = t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    let tour = improve_tour(&DistanceMatrix::new(d, n).unwrap(), ls, &never).unwrap();
    let order_ms = t.elapsed().as_secs_f64() * 1e3;
    check_tour(&tour, n);
    Run {
        distances_ms,
        order_ms,
        memory_mb: (2 * n * n * 8) as f64 / 1e6,
        length: geodesic_length(model, goals, &tour),
    }
}

#[allow(clippy::print_stdout, clippy::print_stderr, reason = "a bench prints its figures")]
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let test = args.iter().any(|a| a == "--test");
    let mut counts: Vec<usize> = args.iter().filter_map(|a| a.parse().ok()).collect();
    if counts.is_empty() {
        counts = if test { vec![300] } else { vec![1000, 5000] };
    }
    let maps: &[&str] = if test { &["maze512-8-0"] } else { &["random512-10-0", "maze512-8-0"] };
    // the kicks of both paths stop on a count, so that they do the same work on any machine
    let ls = LocalSearchSettings { max_kicks: Some(2000), time_limit_ms: 60_000.0, ..LocalSearchSettings::default() };
    println!("| map | goals | path | distances ms | order ms | distance memory MB | tour length (A*) |");
    println!("|---|---|---|---|---|---|---|");
    for name in maps {
        let Some(model) = movingai(name) else {
            eprintln!("large_goals bench skipped: shared data not found beside the project");
            return;
        };
        for &n in &counts {
            let goals = random_goals(&model, n, 0).unwrap();
            let s = sparse(&model, &goals, &ls);
            let row = |path: &str, r: &Run| {
                println!(
                    "| {name} | {n} | {path} | {:.0} | {:.0} | {:.1} | {:.1} |",
                    r.distances_ms, r.order_ms, r.memory_mb, r.length
                );
            };
            row("candidates", &s);
            if n <= FULL_MAX {
                let f = full(&model, &goals, &ls);
                row("full matrix", &f);
                println!(
                    "| {name} | {n} | ratio full / candidates | {:.1} | {:.2} | {:.0} | {:.4} |",
                    f.distances_ms / s.distances_ms,
                    f.order_ms / s.order_ms,
                    f.memory_mb / s.memory_mb,
                    f.length / s.length
                );
                if test {
                    assert!(
                        s.length <= 1.05 * f.length,
                        "candidates {} against the full matrix {}",
                        s.length,
                        f.length
                    );
                }
            }
        }
    }
}
