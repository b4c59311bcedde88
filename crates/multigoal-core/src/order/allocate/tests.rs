//! Tests of the allocation: brute force on tiny instances, trade-offs of the objectives, and
//! the route improvements on their own.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::instance::{Instance, Key};
use super::*;
use crate::order::held_karp::held_karp;
use crate::order::local_search::improve_tour;
use crate::order::moves::{improve_path, improve_path_near, Candidates};

fn run(d: &[f64], m: usize, n: usize, s: &AllocateSettings) -> Result<Allocation> {
    allocate(d, m, n, s, &Termination::never())
}

fn instance<'a>(d: &'a DistanceMatrix, m: usize, s: &AllocateSettings) -> Instance<'a> {
    Instance::new(d, m, s, Termination::never())
}

/// Starts then goals, uniform in a `side` x `side` square.
fn random_instance(m: usize, n: usize, side: f64, rng: &mut ChaCha8Rng) -> Vec<(f64, f64)> {
    (0..m + n).map(|_| (rng.random_range(0.0..side), rng.random_range(0.0..side))).collect()
}

fn euclidean(pts: &[(f64, f64)]) -> Vec<f64> {
    let n = pts.len();
    (0..n * n).map(|k| (pts[k / n].0 - pts[k % n].0).hypot(pts[k / n].1 - pts[k % n].1)).collect()
}

fn route_length(d: &[f64], m: usize, n: usize, r: usize, goals: &[usize], open: bool) -> f64 {
    let size = m + n;
    if goals.is_empty() {
        return 0.0;
    }
    let mut prev = r;
    let mut total = 0.0;
    for &g in goals {
        total += d[prev * size + m + g];
        prev = m + g;
    }
    if !open {
        total += d[prev * size + r];
    }
    total
}

/// Every goal exactly once, and the reported lengths match the matrix.
fn check(a: &Allocation, d: &[f64], m: usize, n: usize, open: bool) {
    assert_eq!(a.routes.len(), m);
    assert_eq!(a.lengths.len(), m);
    let mut seen = vec![0; n];
    for route in &a.routes {
        for &g in route {
            seen[g] += 1;
        }
    }
    assert!(seen.iter().all(|&c| c == 1), "{seen:?}");
    let lengths: Vec<f64> = (0..m).map(|r| route_length(d, m, n, r, &a.routes[r], open)).collect();
    for (x, y) in lengths.iter().zip(&a.lengths) {
        assert!((x - y).abs() <= 1e-9 * (1.0 + x), "{lengths:?} vs {:?}", a.lengths);
    }
    let makespan = lengths.iter().copied().fold(0.0, f64::max);
    let sum: f64 = lengths.iter().sum();
    assert!((makespan - a.makespan).abs() <= 1e-9 * (1.0 + makespan));
    assert!((sum - a.sum).abs() <= 1e-9 * (1.0 + sum));
}

fn settings(objective: Objective, open: bool, seed: u64) -> AllocateSettings {
    AllocateSettings { objective, open, seed, time_limit_ms: 60_000.0, ..AllocateSettings::default() }
}

/// The optimal key by enumerating every assignment and every order per robot.
fn brute_force(d: &[f64], m: usize, n: usize, open: bool, objective: Objective) -> Key {
    fn best_order(d: &[f64], m: usize, n: usize, r: usize, open: bool, rest: &mut [usize], k: usize) -> f64 {
        if k == rest.len() {
            return route_length(d, m, n, r, rest, open);
        }
        let mut best = f64::INFINITY;
        for i in k..rest.len() {
            rest.swap(k, i);
            best = best.min(best_order(d, m, n, r, open, rest, k + 1));
            rest.swap(k, i);
        }
        best
    }
    // Shortest route of every robot over every subset of goals.
    let mut table = vec![0.0; m << n];
    for r in 0..m {
        for mask in 0..1usize << n {
            let mut goals: Vec<usize> = (0..n).filter(|&g| mask & (1 << g) != 0).collect();
            table[(r << n) | mask] = best_order(d, m, n, r, open, &mut goals, 0);
        }
    }
    let mut best: Key = (f64::INFINITY, f64::INFINITY);
    for code in 0..m.pow(n as u32) {
        let mut masks = vec![0usize; m];
        let mut c = code;
        for g in 0..n {
            masks[c % m] |= 1 << g;
            c /= m;
        }
        let lengths: Vec<f64> = (0..m).map(|r| table[(r << n) | masks[r]]).collect();
        let makespan = lengths.iter().copied().fold(0.0, f64::max);
        let sum: f64 = lengths.iter().sum();
        let key = match objective {
            Objective::Makespan => (makespan, sum),
            Objective::Sum => (sum, makespan),
        };
        if key.0 < best.0 - 1e-12 || (key.0 <= best.0 + 1e-12 && key.1 < best.1) {
            best = key;
        }
    }
    best
}

fn primary(a: &Allocation, objective: Objective) -> f64 {
    match objective {
        Objective::Makespan => a.makespan,
        Objective::Sum => a.sum,
    }
}

#[test]
fn allocate_matches_brute_force_on_tiny_instances() {
    for objective in [Objective::Makespan, Objective::Sum] {
        for open in [false, true] {
            let mut rng = ChaCha8Rng::seed_from_u64(11 + u64::from(open));
            let (mut exact, mut worst) = (0, 0.0f64);
            let trials = 40;
            for t in 0..trials {
                let m = 2 + t % 2;
                let n = 3 + (t / 2) % 4;
                let pts = random_instance(m, n, 100.0, &mut rng);
                let d = euclidean(&pts);
                let a = run(&d, m, n, &settings(objective, open, t as u64)).unwrap();
                check(&a, &d, m, n, open);
                let opt = brute_force(&d, m, n, open, objective);
                let got = primary(&a, objective);
                assert!(got >= opt.0 - 1e-9, "below the optimum?");
                if got <= opt.0 + 1e-9 {
                    exact += 1;
                }
                worst = worst.max(got / opt.0 - 1.0);
            }
            let case = format!("{} open={open}", objective.name());
            assert!(exact * 100 >= trials * 95, "{case}: optimum on {exact}/{trials}");
            assert!(worst <= 0.05, "{case}: worst gap {worst}");
        }
    }
}

#[test]
fn objectives_trade_off_on_tiny_instances() {
    // Each objective is at least as good as the other on its own measure.
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    for t in 0..30 {
        let (m, n) = (2 + t % 2, 4 + t % 3);
        let d = euclidean(&random_instance(m, n, 100.0, &mut rng));
        for open in [false, true] {
            let mk = run(&d, m, n, &settings(Objective::Makespan, open, 1)).unwrap();
            let sm = run(&d, m, n, &settings(Objective::Sum, open, 1)).unwrap();
            assert!(mk.makespan <= sm.makespan + 1e-9, "trial {t}: {} vs {}", mk.makespan, sm.makespan);
            assert!(sm.sum <= mk.sum + 1e-9, "trial {t}: {} vs {}", sm.sum, mk.sum);
        }
    }
}

#[test]
fn larger_instances_are_valid_and_trade_off() {
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    for (m, n) in [(3, 30), (5, 60), (10, 100), (2, 40), (2, 150)] {
        let d = euclidean(&random_instance(m, n, 256.0, &mut rng));
        for open in [false, true] {
            let mk = run(&d, m, n, &settings(Objective::Makespan, open, 2)).unwrap();
            let sm = run(&d, m, n, &settings(Objective::Sum, open, 2)).unwrap();
            check(&mk, &d, m, n, open);
            check(&sm, &d, m, n, open);
            // A heuristic: allow a tiny tolerance.
            assert!(mk.makespan <= sm.makespan * 1.001, "m {m} n {n}: {} vs {}", mk.makespan, sm.makespan);
            assert!(sm.sum <= mk.sum * 1.001, "m {m} n {n}: {} vs {}", sm.sum, mk.sum);
        }
    }
}

#[test]
fn two_clusters_split_by_cluster() {
    // Robots at (0, 0) and (100, 0), five goals around each, listed interleaved.
    let mut pts = vec![(0.0, 0.0), (100.0, 0.0)];
    let offsets = [(3.0, 1.0), (-2.0, 4.0), (1.0, -3.0), (4.0, 4.0), (-3.0, -2.0)];
    for &(dx, dy) in &offsets {
        pts.push((dx, dy));
        pts.push((100.0 - dx, dy));
    }
    let d = euclidean(&pts);
    for objective in [Objective::Makespan, Objective::Sum] {
        for open in [false, true] {
            let a = run(&d, 2, 10, &settings(objective, open, 0)).unwrap();
            check(&a, &d, 2, 10, open);
            let mut left = a.routes[0].clone();
            let mut right = a.routes[1].clone();
            left.sort_unstable();
            right.sort_unstable();
            assert_eq!(left, vec![0, 2, 4, 6, 8], "{objective:?} open={open}");
            assert_eq!(right, vec![1, 3, 5, 7, 9], "{objective:?} open={open}");
            assert!((a.lengths[0] - a.lengths[1]).abs() < 1e-9);
        }
    }
}

#[test]
fn one_robot_is_a_tsp() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    for n in [1, 2, 5, 8, 12, 40, 100] {
        let d = euclidean(&random_instance(1, n, 100.0, &mut rng));
        let s = settings(Objective::Makespan, false, 0);
        let a = run(&d, 1, n, &s).unwrap();
        check(&a, &d, 1, n, false);
        let dm = DistanceMatrix::new(d.clone(), n + 1).unwrap();
        let tour = if n < 15 {
            held_karp(&dm, 15, &Termination::never()).unwrap()
        } else {
            improve_tour(&dm, &s.local_search, &Termination::never()).unwrap()
        };
        let tsp = crate::order::tour_length(&tour, |x, y| d[x * (n + 1) + y]);
        assert!(a.sum <= tsp + 1e-9, "n = {n}: {} vs {tsp}", a.sum);
        if n < 15 {
            assert!((a.sum - tsp).abs() < 1e-9, "n = {n}: {} vs {tsp}", a.sum);
        }
    }
}

#[test]
fn one_robot_open_is_the_shortest_path_from_the_start() {
    // Exact open paths from held_karp on the matrix with a free return to the start; sizes
    // above EXACT_GOALS go through improve_tour with the dummy node.
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    for n in [3, 7, 10, 12, 14] {
        let size = n + 1;
        let d = euclidean(&random_instance(1, n, 100.0, &mut rng));
        let a = run(&d, 1, n, &settings(Objective::Sum, true, 0)).unwrap();
        check(&a, &d, 1, n, true);
        let mut free_return = d.clone();
        for i in 0..size {
            free_return[i * size] = 0.0;
        }
        let dm = DistanceMatrix::new(free_return.clone(), size).unwrap();
        let tour = held_karp(&dm, 15, &Termination::never()).unwrap();
        let opt = crate::order::tour_length(&tour, |x, y| free_return[x * size + y]);
        assert!((a.sum - opt).abs() < 1e-9, "n = {n}: {} vs {opt}", a.sum);
    }
}

#[test]
fn dummy_node_turns_the_tour_into_an_open_path() {
    // Goals on a line to one side of the start: the open route sweeps outwards.
    let xs: Vec<f64> = std::iter::once(0.0).chain((1..=20).map(|i| f64::from((i * 7) % 20 + 1))).collect();
    let size = xs.len();
    let d: Vec<f64> = (0..size * size).map(|k| (xs[k / size] - xs[k % size]).abs()).collect();
    let dm = DistanceMatrix::with_starts(d, 1, 20).unwrap();
    let inst = instance(&dm, 1, &settings(Objective::Sum, true, 0));
    let goals: Vec<usize> = (0..20).collect();
    let order = inst.deep(0, &goals).unwrap().unwrap();
    assert!((inst.length(0, &order) - 20.0).abs() < 1e-9, "{order:?}");
}

#[test]
fn improve_sequence_never_lengthens() {
    let mut rng = ChaCha8Rng::seed_from_u64(43);
    for open in [false, true] {
        let (m, n) = (2, 30);
        let d = euclidean(&random_instance(m, n, 100.0, &mut rng));
        let dm = DistanceMatrix::with_starts(d, m, n).unwrap();
        let inst = instance(&dm, m, &settings(Objective::Sum, open, 0));
        let goals: Vec<usize> = (0..n).collect();
        let mut seq: Vec<usize> = std::iter::once(1).chain(goals.iter().map(|&g| m + g)).collect();
        seq.push(inst.tail(1));
        improve_path(&mut seq, |a, b| inst.dist(a, b), inst.eps);
        let order: Vec<usize> = seq[1..=n].iter().map(|&v| v - m).collect();
        let mut sorted = order.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, goals);
        assert_eq!(*seq.last().unwrap(), inst.tail(1));
        assert!(inst.length(1, &order) < 0.5 * inst.length(1, &goals));
    }
}

#[test]
fn near_moves_keep_long_routes_consistent() {
    let mut rng = ChaCha8Rng::seed_from_u64(46);
    for open in [false, true] {
        let (m, n) = (2, 150);
        let d = euclidean(&random_instance(m, n, 100.0, &mut rng));
        let dm = DistanceMatrix::with_starts(d, m, n).unwrap();
        let inst = instance(&dm, m, &settings(Objective::Sum, open, 0));
        let mut goals: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            goals.swap(i, rng.random_range(0..=i));
        }
        let sequence = |goals: &[usize]| -> Vec<usize> {
            std::iter::once(0).chain(goals.iter().map(|&g| m + g)).chain(std::iter::once(inst.tail(0))).collect()
        };
        let (mut near, mut full) = (sequence(&goals), sequence(&goals));
        let cand = Candidates { lists: inst.near_all(), k: inst.kg, offset: m, count: n };
        improve_path_near(&mut near, |a, b| inst.dist(a, b), inst.eps, &cand);
        improve_path(&mut full, |a, b| inst.dist(a, b), inst.eps);
        let mut lengths = Vec::new();
        for seq in [&near, &full] {
            assert_eq!((seq[0], seq[n + 1]), (0, inst.tail(0)));
            let order: Vec<usize> = seq[1..=n].iter().map(|&v| v - m).collect();
            let mut sorted = order.clone();
            sorted.sort_unstable();
            assert_eq!(sorted, (0..n).collect::<Vec<_>>());
            lengths.push(inst.length(0, &order));
        }
        let before = inst.length(0, &goals);
        assert!(lengths[0] < 0.2 * before, "open={open}: {lengths:?} from {before}");
        assert!(lengths[0] < 1.15 * lengths[1], "open={open}: near {} vs full {}", lengths[0], lengths[1]);
    }
}

#[test]
fn degenerate_sizes() {
    // No goals: empty routes.
    let d = vec![0.0, 3.0, 3.0, 0.0];
    let a = run(&d, 2, 0, &AllocateSettings::default()).unwrap();
    assert_eq!(a.routes, vec![Vec::<usize>::new(), Vec::new()]);
    assert_eq!((a.makespan, a.sum), (0.0, 0.0));
    let a = run(&[], 0, 0, &AllocateSettings::default()).unwrap();
    assert!(a.routes.is_empty());
    // More robots than goals, all goals in one place.
    let mut rng = ChaCha8Rng::seed_from_u64(44);
    let d = euclidean(&random_instance(6, 3, 50.0, &mut rng));
    for objective in [Objective::Makespan, Objective::Sum] {
        let a = run(&d, 6, 3, &settings(objective, false, 0)).unwrap();
        check(&a, &d, 6, 3, false);
    }
    let zero = vec![0.0; 64];
    let a = run(&zero, 3, 5, &AllocateSettings::default()).unwrap();
    check(&a, &zero, 3, 5, false);
    assert_eq!(a.makespan, 0.0);
}

#[test]
fn same_seed_same_allocation() {
    let mut rng = ChaCha8Rng::seed_from_u64(45);
    let (m, n) = (6, 80);
    let d = euclidean(&random_instance(m, n, 256.0, &mut rng));
    for objective in [Objective::Makespan, Objective::Sum] {
        let s = settings(objective, false, 7);
        let first = run(&d, m, n, &s).unwrap();
        assert_eq!(first, run(&d, m, n, &s).unwrap());
    }
}

#[test]
fn bad_inputs_are_refused() {
    let s = AllocateSettings::default();
    let invalid = |r: Result<Allocation>, want: &str| match r {
        Err(PlanError::InvalidParameter { name, .. }) => assert_eq!(name, want),
        other => panic!("expected {want} error, got {other:?}"),
    };
    invalid(run(&[0.0; 4], 0, 2, &s), "robots");
    invalid(run(&[0.0; 8], 1, 2, &s), "distances");
    let mut d = vec![1.0; 9];
    d[5] = f64::NAN;
    invalid(run(&d, 1, 2, &s), "distances");
    d[5] = -1.0;
    invalid(run(&d, 1, 2, &s), "distances");
    d[5] = f64::INFINITY;
    invalid(run(&d, 1, 2, &s), "distances");
    d[5] = 2.0;
    match run(&d, 1, 2, &s) {
        Err(PlanError::InvalidParameter { name, message }) => {
            assert_eq!(name, "distances");
            assert!(message.contains("not symmetric") && message.contains("goal 0 to goal 1"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    let d = vec![1.0; 9];
    invalid(run(&d, 1, 2, &AllocateSettings { time_limit_ms: 0.0, ..s }), "time_limit_ms");
    let ls = LocalSearchSettings { neighbours: 0, ..s.local_search };
    invalid(run(&d, 1, 2, &AllocateSettings { local_search: ls, ..s }), "neighbours");
}

#[test]
fn objective_parse() {
    assert_eq!(Objective::parse("makespan").unwrap(), Objective::Makespan);
    assert!(Objective::parse(" Sum ").is_err(), "choices are exact, as for every option");
    for o in [Objective::Makespan, Objective::Sum] {
        assert_eq!(Objective::parse(o.name()).unwrap(), o);
    }
    match Objective::parse("max") {
        Err(PlanError::InvalidParameter { name, message }) => {
            assert_eq!(name, "objective");
            assert!(message.contains("makespan") && message.contains("sum"), "{message}");
        }
        other => panic!("{other:?}"),
    }
}
