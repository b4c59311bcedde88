//! Ordering benchmarks that also check their answers: the exact order and the GA against brute
//! force on small instances, the local search against the known optima of the TSPLIB instances
//! bundled under `tests/data/tsplib`, and the allocation of 200 goals to 50 robots.
//!
//! Run with `cargo bench -p multigoal-core --bench ordering`.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use multigoal_core::options::Objective;
use multigoal_core::order::allocate::{allocate, AllocateSettings};
use multigoal_core::order::ga::ga_tour;
use multigoal_core::order::held_karp::held_karp;
use multigoal_core::order::local_search::improve_tour;
use multigoal_core::order::matrix::DistanceMatrix;
use multigoal_core::order::tour_length;
use multigoal_core::settings::{GaSettings, LocalSearchSettings, DEFAULT_EXACT_LIMIT};
use multigoal_core::termination::Termination;

/// Goals of the brute-forced instances: 8! orders, a few milliseconds to enumerate.
const BRUTE_FORCE_GOALS: usize = 9;

/// Goals of the exact ordering benchmark.
const EXACT_GOALS: usize = 14;

/// Largest gap (relative) to the TSPLIB optimum the local search may leave with default
/// settings; it usually finds the optimum itself.
const TSPLIB_GAP: f64 = 0.02;

fn random_points(n: usize, rng: &mut ChaCha8Rng) -> Vec<(f64, f64)> {
    (0..n).map(|_| (rng.random_range(0.0..100.0), rng.random_range(0.0..100.0))).collect()
}

fn euclidean(pts: &[(f64, f64)]) -> Vec<f64> {
    let n = pts.len();
    (0..n * n).map(|k| (pts[k / n].0 - pts[k % n].0).hypot(pts[k / n].1 - pts[k % n].1)).collect()
}

fn length(tour: &[usize], d: &DistanceMatrix) -> f64 {
    tour_length(tour, |a, b| d.get(a, b))
}

#[path = "common/brute_force.rs"]
mod brute_force;
use brute_force::brute_force;

fn assert_tour(tour: &[usize], n: usize) {
    let mut sorted = tour.to_vec();
    sorted.sort_unstable();
    assert_eq!(sorted, (0..n).collect::<Vec<_>>());
    assert_eq!(tour[0], 0);
}

/// A TSPLIB EUC_2D instance of `tests/data/tsplib`: nint-rounded distances and the optimal
/// tour length; `None` when the folder is missing (a copy of the crate without the data).
fn tsplib(name: &str) -> Option<(DistanceMatrix, f64)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/tsplib");
    let text = std::fs::read_to_string(dir.join(format!("{name}.tsp"))).ok()?;
    let pts: Vec<(f64, f64)> = text
        .lines()
        .skip_while(|l| !l.starts_with("NODE_COORD_SECTION"))
        .skip(1)
        .take_while(|l| !l.trim().is_empty() && !l.starts_with("EOF"))
        .map(|l| {
            let f: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            (f[1], f[2])
        })
        .collect();
    let n = pts.len();
    let d = DistanceMatrix::new(euclidean(&pts).into_iter().map(|x| (x + 0.5).floor()).collect(), n).unwrap();
    let tour_text = std::fs::read_to_string(dir.join(format!("{name}.opt.tour"))).ok()?;
    let opt: Vec<usize> = tour_text
        .lines()
        .skip_while(|l| !l.starts_with("TOUR_SECTION"))
        .skip(1)
        .map_while(|l| l.trim().parse::<i64>().ok().filter(|&v| v > 0))
        .map(|v| v as usize - 1)
        .collect();
    assert_eq!(opt.len(), n, "{name}: optimal tour");
    let optimum = length(&opt, &d);
    Some((d, optimum))
}

fn exact_and_ga(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let never = Termination::never();
    for trial in 0..5u64 {
        let d = DistanceMatrix::new(euclidean(&random_points(BRUTE_FORCE_GOALS, &mut rng)), BRUTE_FORCE_GOALS).unwrap();
        let opt = brute_force(&d);
        let exact = held_karp(&d, DEFAULT_EXACT_LIMIT, &never).unwrap();
        assert_tour(&exact, BRUTE_FORCE_GOALS);
        assert!((length(&exact, &d) - opt).abs() < 1e-9, "held_karp, trial {trial}");
        let ga = ga_tour(&d, &GaSettings::default(), trial, &never).unwrap();
        assert!((length(&ga, &d) - opt).abs() < 1e-9, "ga_tour, trial {trial}");
        let ls = LocalSearchSettings { max_kicks: Some(200), seed: trial, ..LocalSearchSettings::default() };
        let best = improve_tour(&d, &ls, &never).unwrap();
        assert!((length(&best, &d) - opt).abs() < 1e-9, "improve_tour, trial {trial}");
    }
    let d = DistanceMatrix::new(euclidean(&random_points(EXACT_GOALS, &mut rng)), EXACT_GOALS).unwrap();
    c.bench_function("held_karp 14 goals", |b| b.iter(|| held_karp(black_box(&d), DEFAULT_EXACT_LIMIT, &never)));
    let d = DistanceMatrix::new(euclidean(&random_points(30, &mut rng)), 30).unwrap();
    c.bench_function("ga_tour 30 goals", |b| b.iter(|| ga_tour(black_box(&d), &GaSettings::default(), 0, &never)));
}

fn local_search(c: &mut Criterion) {
    let never = Termination::never();
    for name in ["eil51", "berlin52"] {
        let Some((d, optimum)) = tsplib(name) else { continue };
        for seed in 0..3 {
            let s = LocalSearchSettings { seed, ..LocalSearchSettings::default() };
            let tour = improve_tour(&d, &s, &never).unwrap();
            assert_tour(&tour, d.len());
            let got = length(&tour, &d);
            assert!(got >= optimum - 1e-9, "{name}: {got} below the optimum {optimum}");
            assert!(got <= optimum * (1.0 + TSPLIB_GAP), "{name} seed {seed}: {got} vs optimum {optimum}");
        }
        let s = LocalSearchSettings { max_kicks: Some(2000), ..LocalSearchSettings::default() };
        c.bench_function(&format!("improve_tour {name} 2000 kicks"), |b| {
            b.iter(|| improve_tour(black_box(&d), &s, &never));
        });
    }
}

fn allocation(c: &mut Criterion) {
    let (m, n) = (50, 200);
    let mut rng = ChaCha8Rng::seed_from_u64(100);
    let pts: Vec<(f64, f64)> =
        (0..m + n).map(|_| (rng.random_range(0.0..256.0), rng.random_range(0.0..256.0))).collect();
    let d = euclidean(&pts);
    let never = Termination::never();
    for objective in [Objective::Makespan, Objective::Sum] {
        for open in [false, true] {
            let s = AllocateSettings { objective, open, time_limit_ms: 60_000.0, ..AllocateSettings::default() };
            let a = allocate(&d, m, n, &s, &never).unwrap();
            let mut seen = vec![0; n];
            a.routes.iter().flatten().for_each(|&g| seen[g] += 1);
            assert!(seen.iter().all(|&k| k == 1));
            let name = format!("allocate 50 robots 200 goals {} open={open}", objective.name());
            c.bench_function(&name, |b| b.iter(|| allocate(black_box(&d), m, n, &s, &never)));
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = exact_and_ga, local_search, allocation
}
criterion_main!(benches);
