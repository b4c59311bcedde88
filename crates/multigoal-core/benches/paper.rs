//! The paper's settings in process, each answer checked: Table 1 (environments 1-3, 67x109,
//! 20 random goals; the GA alone and the whole pipeline GA + BNM + PEM) and Table 3 (the 48x44
//! workspace, the first scenario's 4 goals visited by each of 6 robots, both fleet methods).
//!
//! Before the criterion samples, each setting prints its mean milliseconds per call over a
//! fixed set of instances (the figure the targets name): Table 1 over 50 seeds per
//! environment, as `multigoal bench table1 --instances 50` draws them (`core_ms` there is the
//! pipeline figure here), Table 3 over 20 seeds.
//!
//! Run with `cargo bench -p multigoal-core --bench paper`.

use std::hint::black_box;
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use criterion::{criterion_group, criterion_main, Criterion};

use multigoal_core::cell::Cell;
use multigoal_core::map::collision::CollisionModel;
use multigoal_core::map::grid::OccupancyGrid;
use multigoal_core::options::FleetMethod;
use multigoal_core::order::ga::ga_tour;
use multigoal_core::order::matrix::DistanceMatrix;
use multigoal_core::order::{euclidean_matrix, tour_length};
use multigoal_core::pipeline::fleet::plan_fleet_tours;
use multigoal_core::pipeline::tour::plan_tour;
use multigoal_core::problem::goals::random_goals;
use multigoal_core::problem::{FleetProblem, Starts, TourProblem};
use multigoal_core::settings::{FleetSettings, GaSettings, TourSettings};
use multigoal_core::solution::{PlanStatus, TourPlan};
use multigoal_core::termination::Termination;
use multigoal_core::verify::plan::check_plan;

/// Goals of the Table 1 figure.
const TABLE1_GOALS: usize = 20;

/// Instances per environment of the Table 1 figure (seeds 0..).
const TABLE1_SEEDS: u64 = 50;

/// Robots of the Table 3 figure.
const TABLE3_ROBOTS: usize = 6;

/// Runs per method of the Table 3 figure (seeds 0..).
const TABLE3_SEEDS: u64 = 20;

/// The first scenario of the paper's Table 2, 0-based cells.
const TABLE2_FIRST: [(i64, i64); 4] = [(13, 4), (36, 19), (28, 40), (18, 22)];

/// Clearance of the paper's settings (the Python API's default).
const CLEARANCE: f64 = 0.5;

/// Repetitions of each figure: the best mean is printed (the machine may be shared).
const FIGURE_REPEATS: usize = 5;

/// A bundled map of the Python package at the clearance.
fn bundled(name: &str) -> Arc<CollisionModel> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../python/multigoal/data").join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let rows: Vec<&str> = text.lines().skip_while(|l| l.trim() != "map").skip(1).collect();
    let (w, h) = (rows[0].len(), rows.len());
    let blocked = rows.iter().flat_map(|r| r.chars().map(|c| !matches!(c, '.' | 'G' | 'S'))).collect();
    let grid = OccupancyGrid::new(w, h, blocked, w * h).unwrap();
    Arc::new(CollisionModel::new(Arc::new(grid), CLEARANCE).unwrap())
}

fn assert_permutation(tour: &[usize], n: usize) {
    let mut sorted = tour.to_vec();
    sorted.sort_unstable();
    assert_eq!(sorted, (0..n).collect::<Vec<_>>(), "not a permutation: {tour:?}");
}

#[path = "common/brute_force.rs"]
mod brute_force;
use brute_force::brute_force;

/// Mean milliseconds of `run` over `count` calls, the best of [`FIGURE_REPEATS`] rounds.
fn mean_ms(count: usize, mut run: impl FnMut(usize)) -> f64 {
    (0..FIGURE_REPEATS)
        .map(|_| {
            let t = Instant::now();
            (0..count).for_each(&mut run);
            t.elapsed().as_secs_f64() * 1e3 / count as f64
        })
        .fold(f64::INFINITY, f64::min)
}

#[allow(clippy::print_stdout, reason = "a bench prints the figure it measured")]
fn print_figure(what: &str, ms: f64) {
    println!("{what}: {ms:.3} ms mean per call (best of {FIGURE_REPEATS} rounds)");
}

/// The Table 1 instances at `n` goals: (model, goals, seed) for each environment and seed.
fn table1_instances(n: usize) -> Vec<(Arc<CollisionModel>, Vec<Cell>, u64)> {
    let mut out = Vec::new();
    for env in 1..=3 {
        let model = bundled(&format!("paper-env{env}.map"));
        for seed in 0..TABLE1_SEEDS {
            out.push((model.clone(), random_goals(&model, n, seed).unwrap(), seed));
        }
    }
    out
}

fn table1_plan(model: &Arc<CollisionModel>, goals: &[Cell], seed: u64) -> TourPlan {
    let settings = TourSettings { seed, ..TourSettings::default() };
    plan_tour(&TourProblem::new(model.clone(), goals.to_vec(), settings).unwrap(), &Termination::never()).unwrap()
}

fn ga_of(goals: &[Cell], seed: u64) -> Vec<usize> {
    let d = DistanceMatrix::new(euclidean_matrix(&goals.iter().map(|g| g.centre()).collect::<Vec<_>>()), goals.len());
    ga_tour(&d.unwrap(), &GaSettings::default(), seed, &Termination::never()).unwrap()
}

fn table1(c: &mut Criterion) {
    // the GA reaches the optimum on the small cells of the table
    for (_, goals, seed) in table1_instances(8).iter().step_by(5) {
        let pts: Vec<_> = goals.iter().map(|g| g.centre()).collect();
        let d = DistanceMatrix::new(euclidean_matrix(&pts), pts.len()).unwrap();
        let tour = ga_tour(&d, &GaSettings::default(), *seed, &Termination::never()).unwrap();
        assert_permutation(&tour, pts.len());
        let got = tour_length(&tour, |a, b| d.get(a, b));
        assert!((got - brute_force(&d)).abs() < 1e-9, "GA above the optimum, seed {seed}");
    }
    let instances = table1_instances(TABLE1_GOALS);
    for (model, goals, seed) in &instances {
        assert_permutation(&ga_of(goals, *seed), TABLE1_GOALS);
        let plan = table1_plan(model, goals, *seed);
        assert_eq!(plan.status, PlanStatus::Ok, "seed {seed}");
        assert_permutation(&plan.robots[0].tour, TABLE1_GOALS);
        let report = check_plan(model.grid(), CLEARANCE, &plan, true, true);
        assert!(report.is_valid(), "seed {seed}: {:?}", report.problems);
    }
    let k = instances.len();
    print_figure(&format!("table1 {TABLE1_GOALS} goals, GA alone, {k} instances"), {
        mean_ms(k, |i| drop(black_box(ga_of(&instances[i].1, instances[i].2))))
    });
    print_figure(&format!("table1 {TABLE1_GOALS} goals, GA + BNM + PEM, {k} instances"), {
        mean_ms(k, |i| drop(black_box(table1_plan(&instances[i].0, &instances[i].1, instances[i].2))))
    });
    let (model, goals, seed) = &instances[0];
    c.bench_function("table1 env1 20 goals GA", |b| b.iter(|| ga_of(black_box(goals), *seed)));
    c.bench_function("table1 env1 20 goals plan", |b| b.iter(|| table1_plan(model, black_box(goals), *seed)));
}

fn table3_plan(model: &Arc<CollisionModel>, method: FleetMethod, seed: u64) -> TourPlan {
    let goals: Vec<Cell> = TABLE2_FIRST.iter().map(|&(x, y)| Cell::new(x, y)).collect();
    let settings =
        FleetSettings { method, tour: TourSettings { seed, ..TourSettings::default() }, ..Default::default() };
    let problem = FleetProblem::new(model.clone(), goals, Starts::Random(TABLE3_ROBOTS), settings).unwrap();
    plan_fleet_tours(&problem, &Termination::never()).unwrap()
}

fn table3(c: &mut Criterion) {
    let model = bundled("paper-48x44.map");
    for method in [FleetMethod::Planned, FleetMethod::Reactive] {
        for seed in 0..TABLE3_SEEDS {
            let plan = table3_plan(&model, method, seed);
            assert_eq!(plan.status, PlanStatus::Ok, "{method:?} seed {seed}");
            assert!(plan.unvisited.is_empty());
            assert_eq!(plan.robots.len(), TABLE3_ROBOTS);
            for r in &plan.robots {
                assert_permutation(&r.tour, TABLE2_FIRST.len());
                assert!(r.trajectory.as_ref().is_some_and(|t| !t.is_empty()));
            }
        }
        let k = TABLE3_SEEDS as usize;
        print_figure(&format!("table3 {TABLE3_ROBOTS} robots x 4 goals, {method:?}, {k} seeds"), {
            mean_ms(k, |i| drop(black_box(table3_plan(&model, method, i as u64))))
        });
        c.bench_function(&format!("table3 6x4 {method:?}"), |b| b.iter(|| table3_plan(&model, method, black_box(0))));
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = table1, table3
}
criterion_main!(benches);
