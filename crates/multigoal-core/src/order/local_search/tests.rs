//! Tests of the local search: brute force on small instances, TSPLIB optima, the stop.
use super::*;
use crate::cell::Point;
use crate::error::PlanError;
use cyclic::CyclicTour;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use search::{NARROW, WIDE};

/// [`improve_tour`] on a raw matrix, checked as [`crate::order::order_matrix`] does.
fn ls(d: &[f64], n: usize, s: &LocalSearchSettings) -> Result<Vec<usize>> {
    s.validate()?;
    improve_tour(&DistanceMatrix::new(d.to_vec(), n)?, s, &Termination::never())
}

fn euclidean(pts: &[(f64, f64)]) -> Vec<f64> {
    let n = pts.len();
    (0..n * n).map(|k| (pts[k / n].0 - pts[k % n].0).hypot(pts[k / n].1 - pts[k % n].1)).collect()
}

fn random_points(n: usize, rng: &mut ChaCha8Rng) -> Vec<(f64, f64)> {
    (0..n).map(|_| (rng.random_range(0.0..100.0), rng.random_range(0.0..100.0))).collect()
}

fn length(tour: &[usize], d: &[f64], n: usize) -> f64 {
    tour_length(tour, |a, b| d[a * n + b])
}

fn assert_tour(tour: &[usize], n: usize) {
    let mut sorted = tour.to_vec();
    sorted.sort_unstable();
    assert_eq!(sorted, (0..n).collect::<Vec<_>>());
    if n > 0 {
        assert_eq!(tour[0], 0);
    }
}

fn settings(kicks: usize, seed: u64) -> LocalSearchSettings {
    LocalSearchSettings { time_limit_ms: 60_000.0, max_kicks: Some(kicks), seed, ..LocalSearchSettings::default() }
}

#[test]
fn tours_are_valid_and_not_longer_than_nearest_neighbour() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for n in (0..12).chain([20, 57, 120]) {
        let d = euclidean(&random_points(n, &mut rng));
        let tour = ls(&d, n, &settings(300, n as u64)).unwrap();
        assert_tour(&tour, n);
        let nn = nearest_neighbour(n, |a, b| d[a * n + b]);
        assert!(length(&tour, &d, n) <= length(&nn, &d, n) + 1e-9, "n = {n}");
    }
}

#[test]
fn local_optimum_alone_is_valid() {
    // No kicks at all: construction plus one local search.
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let n = 200;
    let d = euclidean(&random_points(n, &mut rng));
    let tour = ls(&d, n, &settings(0, 0)).unwrap();
    assert_tour(&tour, n);
    let nn = nearest_neighbour(n, |a, b| d[a * n + b]);
    assert!(length(&tour, &d, n) < 0.95 * length(&nn, &d, n));
}

#[test]
fn finds_the_brute_force_optimum_on_small_instances() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for trial in 0..150 {
        let n = 4 + trial % 6;
        let d = euclidean(&random_points(n, &mut rng));
        let tour = ls(&d, n, &settings(200, trial as u64)).unwrap();
        assert_tour(&tour, n);
        let opt = crate::order::testing::brute_force(&d, n);
        let got = length(&tour, &d, n);
        assert!((got - opt).abs() < 1e-9, "trial {trial}, n = {n}: {got} vs {opt}");
    }
}

#[test]
fn same_seed_same_tour() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let n = 80;
    let d = euclidean(&random_points(n, &mut rng));
    let s = settings(2000, 9);
    let first = ls(&d, n, &s).unwrap();
    assert_eq!(first, ls(&d, n, &s).unwrap());
}

#[test]
fn points_on_a_circle_are_visited_in_circle_order() {
    let n = 60;
    // Scrambled listing: goal i sits at angle step (i * 7 mod n).
    let at: Vec<usize> = (0..n).map(|i| i * 7 % n).collect();
    let pts: Vec<(f64, f64)> = at
        .iter()
        .map(|&k| {
            let t = std::f64::consts::TAU * k as f64 / n as f64;
            (100.0 * t.cos(), 100.0 * t.sin())
        })
        .collect();
    let d = euclidean(&pts);
    let tour = ls(&d, n, &settings(2000, 5)).unwrap();
    assert_tour(&tour, n);
    for w in tour.windows(2) {
        let step = (at[w[1]] + n - at[w[0]]) % n;
        assert!(step == 1 || step == n - 1, "{tour:?}");
    }
}

#[test]
fn unit_grid_of_36_points_has_length_36() {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let mut pts: Vec<(f64, f64)> = (0..36).map(|i| ((i % 6) as f64, (i / 6) as f64)).collect();
    // Shuffle the listing so that the construction does not start from the answer.
    for i in (1..pts.len()).rev() {
        pts.swap(i, rng.random_range(0..=i));
    }
    let d = euclidean(&pts);
    for seed in 0..3 {
        let tour = ls(&d, 36, &settings(3000, seed)).unwrap();
        assert_tour(&tour, 36);
        assert!((length(&tour, &d, 36) - 36.0).abs() < 1e-9, "seed {seed}: {}", length(&tour, &d, 36));
    }
}

#[test]
fn degenerate_instances_terminate() {
    // All goals in one place, and goals stacked two by two on a line.
    let n = 12;
    let zero = vec![0.0; n * n];
    let tour = ls(&zero, n, &settings(500, 0)).unwrap();
    assert_tour(&tour, n);
    let pts: Vec<(f64, f64)> = (0..n).map(|i| ((i / 2) as f64, 0.0)).collect();
    let d = euclidean(&pts);
    let tour = ls(&d, n, &settings(500, 0)).unwrap();
    assert_tour(&tour, n);
    assert!((length(&tour, &d, n) - 10.0).abs() < 1e-9);
}

#[test]
fn bad_inputs_are_refused() {
    let n = 6;
    let mut d = vec![1.0; n * n];
    d[n + 4] = f64::INFINITY;
    let err = ls(&d, n, &LocalSearchSettings::default()).unwrap_err();
    match err {
        PlanError::InvalidParameter { name, message } => {
            assert_eq!(name, "distances");
            assert!(message.contains("distance from goal 1 to goal 4 is not finite"), "{message}");
        }
        other => panic!("unexpected error {other:?}"),
    }
    d[n + 4] = f64::NAN;
    assert!(ls(&d, n, &LocalSearchSettings::default()).is_err());
    let d = vec![1.0; n * n];
    for bad in [
        LocalSearchSettings { time_limit_ms: 0.0, ..LocalSearchSettings::default() },
        LocalSearchSettings { time_limit_ms: f64::NAN, ..LocalSearchSettings::default() },
        LocalSearchSettings { neighbours: 0, ..LocalSearchSettings::default() },
        LocalSearchSettings { walk_deviation: -0.5, ..LocalSearchSettings::default() },
        LocalSearchSettings { walk_deviation: f64::INFINITY, ..LocalSearchSettings::default() },
        LocalSearchSettings { runs: 0, ..LocalSearchSettings::default() },
        LocalSearchSettings { runs: crate::settings::MAX_RUNS + 1, ..LocalSearchSettings::default() },
    ] {
        assert!(matches!(ls(&d, n, &bad), Err(PlanError::InvalidParameter { .. })), "{bad:?}");
    }
}

/// Lin-Kernighan moves (and their alternate first step), Or-opt moves and kicks on small
/// rings, each checked against a recomputed length, and the journal undoing all of them.
fn check_moves<T: CyclicTour>() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let mut alternates = 0;
    for n in (4..12).chain([40, 150]) {
        let d = euclidean(&random_points(n, &mut rng));
        let k = (n - 1).min(8);
        let dm = DistanceMatrix::new(d.clone(), n).unwrap();
        let neigh = dm.neighbour_lists(k);
        let mut s: Search<_, T> = Search::new(dm.clone(), neigh, k, (0..n).collect());
        let start = s.length();
        for _ in 0..200 {
            let a = rng.random_range(0..n);
            let before = s.length();
            let gain = s.lk_move(a);
            assert!((before - s.length() - gain).abs() < 1e-9, "n = {n}: Lin-Kernighan");
            assert!(gain == 0.0 || gain > s.eps);
            let (before, mark) = (s.length(), s.journal.len());
            let t2 = if rng.random_range(0..2) == 0 { s.tour.succ(a) } else { s.tour.pred(a) };
            match s.lk_alternate(a, t2, mark) {
                Some(delta) => {
                    alternates += 1;
                    assert!(delta < 0.0 && (s.length() - before - delta).abs() < 1e-9, "n = {n}: alternate step");
                }
                None => assert!((s.length() - before).abs() < 1e-9 && s.journal.len() == mark),
            }
            let before = s.length();
            if let Some((mv, gain)) = s.best_or_move(a) {
                s.apply_or_move(mv);
                assert!((before - s.length() - gain).abs() < 1e-9, "n = {n}, {mv:?}");
            }
            let before = s.length();
            let delta = s.kick(&mut rng);
            assert!((s.length() - before - delta).abs() < 1e-9, "n = {n}: kick");
        }
        s.undo_to(0);
        assert!((s.length() - start).abs() < 1e-9, "n = {n}: undo");
        let mut order = vec![0; n];
        s.tour.write_order(0, &mut order);
        assert!(order == (0..n).collect::<Vec<_>>() || order[1..].iter().eq((1..n).rev().collect::<Vec<_>>().iter()));
    }
    assert!(alternates > 10, "the alternate step improved only {alternates} times");
}

#[test]
fn moves_and_kicks_keep_the_array_tour_consistent() {
    check_moves::<ArrayTour>();
}

#[test]
fn moves_and_kicks_keep_the_two_level_tour_consistent() {
    check_moves::<two_level::TwoLevelTour>();
}

#[test]
fn more_kicks_never_give_a_longer_tour() {
    // The run with more kicks continues the one with fewer (same seed, one start below
    // TWO_STARTS_FROM), and its best tour is never longer; on 450 points the extra kicks
    // shorten it.
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let points: Vec<Point> = random_points(450, &mut rng).into_iter().map(|(x, y)| Point { x, y }).collect();
    let lengths: Vec<f64> = [0, 30, 100, 3000]
        .iter()
        .map(|&kicks| {
            let tour = improve_tour_points(&points, &settings(kicks, 3), &Termination::never()).unwrap();
            tour_length(&tour, |a, b| points[a].distance(points[b]))
        })
        .collect();
    assert!(lengths.windows(2).all(|w| w[1] <= w[0]) && lengths[3] < lengths[1], "{lengths:?}");
}

#[test]
fn a_stalled_large_search_restarts_until_its_budget() {
    // A search over 500 goals or more that stalls restarts from a perturbed tour and goes on
    // until its budget (here kicks): the same walk up to the first restart, and shorter after.
    let mut rng = ChaCha8Rng::seed_from_u64(18);
    let n = 600;
    let dm = DistanceMatrix::new(euclidean(&random_points(n, &mut rng)), n).unwrap();
    let run = |max_kicks: usize| {
        let s = LocalSearchSettings {
            max_stall_kicks: 40,
            stall_kicks_per_goal: 0,
            max_kicks: Some(max_kicks),
            time_limit_ms: 60_000.0,
            ..LocalSearchSettings::default()
        };
        let mut search: Search<_, ArrayTour> = Search::new(&dm, dm.neighbour_lists(10), 10, (0..n).collect());
        search.run(&s, &Termination::never());
        (tour_length(&search.best, |a, b| dm.get(a, b)), search.first_restart)
    };
    let (restarted, first) = run(3000);
    let first = first.expect("no restart in 3000 kicks with a stall limit of 40");
    let (before, none) = run(first);
    assert_eq!(none, None);
    assert!(restarted < before, "{restarted} after restarts against {before} at the first");
}

#[test]
fn the_two_level_tour_gives_a_search_of_the_same_quality() {
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let n = 400;
    let dm = DistanceMatrix::new(euclidean(&random_points(n, &mut rng)), n).unwrap();
    let k = 10;
    let run = |search: &mut dyn FnMut() -> Vec<usize>| {
        let tour = search();
        let mut rotated = tour.clone();
        let zero = rotated.iter().position(|&g| g == 0).unwrap();
        rotated.rotate_left(zero);
        assert_tour(&rotated, n);
        tour_length(&tour, |a, b| dm.get(a, b))
    };
    let s = settings(2000, 1);
    let array = run(&mut || {
        let mut search: Search<_, ArrayTour> = Search::new(&dm, dm.neighbour_lists(k), k, (0..n).collect());
        search.run(&s, &Termination::never());
        search.best
    });
    let listed = run(&mut || {
        let mut search: Search<_, two_level::TwoLevelTour> =
            Search::new(&dm, dm.neighbour_lists(k), k, (0..n).collect());
        search.run(&s, &Termination::never());
        search.best
    });
    assert!((listed / array - 1.0).abs() < 0.01, "array {array}, two-level {listed}");
}

#[test]
fn points_give_tours_as_short_as_their_matrix() {
    // The same search; distances computed when read may differ from the matrix's in the last
    // bit, which can only change ties.
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for n in [4, 9, 60, 300] {
        let pts = random_points(n, &mut rng);
        let points: Vec<Point> = pts.iter().map(|&(x, y)| Point { x, y }).collect();
        let s = settings(300, n as u64);
        let from_points = improve_tour_points(&points, &s, &Termination::never()).unwrap();
        assert_tour(&from_points, n);
        let d = euclidean(&pts);
        let (a, b) = (length(&from_points, &d, n), length(&ls(&d, n, &s).unwrap(), &d, n));
        assert!((a / b - 1.0).abs() < 0.005, "n = {n}: {a} against {b}");
    }
}

#[test]
fn a_stopped_run_returns_a_valid_tour() {
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    let n = 300;
    let d = DistanceMatrix::new(euclidean(&random_points(n, &mut rng)), n).unwrap();
    let tour = improve_tour(&d, &settings(1000, 0), &Termination::within_seconds(Some(0.0))).unwrap();
    assert_tour(&tour, n);
    let nn = nearest_neighbour(n, |a, b| d.get(a, b));
    assert!(tour_length(&tour, |a, b| d.get(a, b)) <= tour_length(&nn, |a, b| d.get(a, b)) + 1e-9);
}

#[test]
fn candidate_lists_of_clustered_points_hold_their_spanning_tree() {
    // Regression: lists of the nearest points alone stay inside each cluster; the edges of a
    // minimum spanning tree between clusters (where short tours cross) must be candidates.
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let centres: Vec<(f64, f64)> =
        (0..15).map(|_| (rng.random_range(0.0..1000.0), rng.random_range(0.0..1000.0))).collect();
    let points: Vec<Point> = (0..600)
        .map(|i| {
            let (cx, cy) = centres[i % 15];
            Point { x: cx + rng.random_range(-25.0..25.0), y: cy + rng.random_range(-25.0..25.0) }
        })
        .collect();
    let n = points.len();
    let (lists, first) = points::quadrant_points(&points, 10, PER_QUADRANT);
    let listed =
        |a: usize, b: usize| lists[first[a]..first[a + 1]].contains(&b) || lists[first[b]..first[b + 1]].contains(&a);
    // Prim's tree
    let (mut inside, mut best, mut from) = (vec![false; n], vec![f64::INFINITY; n], vec![0; n]);
    best[0] = 0.0;
    let mut missing = 0;
    for _ in 0..n {
        let u = (0..n).filter(|&v| !inside[v]).min_by(|&a, &b| best[a].total_cmp(&best[b])).unwrap();
        inside[u] = true;
        if u != 0 && !listed(u, from[u]) {
            missing += 1;
        }
        for v in 0..n {
            let d = points[u].distance(points[v]);
            if !inside[v] && d < best[v] {
                (best[v], from[v]) = (d, u);
            }
        }
    }
    assert_eq!(missing, 0);
}

#[test]
fn candidate_lists_are_sorted_nearest_first() {
    // Moves stop reading a list at the first candidate too far to gain: only sound if the
    // search sorts every list, whatever order it was given in.
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let n = 50;
    let dm = DistanceMatrix::new(euclidean(&random_points(n, &mut rng)), n).unwrap();
    let mut neigh = dm.neighbour_lists(8);
    for list in neigh.chunks_mut(8) {
        list.reverse();
    }
    let search: Search<_, ArrayTour> = Search::new(&dm, neigh, 8, (0..n).collect());
    for g in 0..n {
        let listed: Vec<(usize, f64)> = search.candidates(g).collect();
        assert_eq!(listed.len(), 8);
        for w in listed.windows(2) {
            assert!(w[0].1 <= w[1].1, "goal {g}: {listed:?}");
        }
        for &(c, d) in &listed {
            assert_eq!(d, dm.get(g, c));
        }
    }
}

#[test]
fn a_stalled_search_widens_its_moves_and_ends_at_their_local_optimum() {
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    let n = 300;
    let dm = DistanceMatrix::new(euclidean(&random_points(n, &mut rng)), n).unwrap();
    let mut search: Search<_, ArrayTour> = Search::new(&dm, dm.neighbour_lists(10), 10, (0..n).collect());
    assert_eq!(search.breadth, NARROW);
    search.run(&settings(2000, 3), &Termination::never());
    assert_eq!(search.breadth, WIDE, "2000 kicks on 300 goals never stalled for 90");
    // the walk's tour is a local optimum of the wide moves (made so when they widened, kept so
    // by every kick's local search since): a search from every goal gains nothing
    let before = search.length();
    for g in 0..n {
        search.push(g);
    }
    let gain = search.local_search(&Termination::never());
    assert!(gain <= 1e-9 * before, "gain {gain} from the walk's tour");
}

#[test]
fn a_stalled_search_walks_within_its_deviation_and_returns_the_best_tour() {
    let (n, deviation) = (300, 1.0);
    let (mut with_walk, mut without) = (0.0, 0.0);
    for seed in 0..6 {
        let mut rng = ChaCha8Rng::seed_from_u64(40 + seed);
        let dm = DistanceMatrix::new(euclidean(&random_points(n, &mut rng)), n).unwrap();
        let run = |walk_deviation: f64| {
            let s = LocalSearchSettings { walk_deviation, ..settings(3000, seed) };
            let mut search: Search<_, ArrayTour> = Search::new(&dm, dm.neighbour_lists(10), 10, (0..n).collect());
            search.run(&s, &Termination::never());
            search
        };
        let walked = run(deviation);
        assert!(walked.walked > 0, "3000 kicks on 300 goals never walked");
        let best = tour_length(&walked.best, |a, b| dm.get(a, b));
        // the walk's tour is at most the deviation (mean edges of the best) longer than the
        // best, plus the plateau tolerance of each kick
        assert!(walked.length() <= best * (1.0 + deviation / n as f64) + 1e-6, "seed {seed}");
        assert!(best <= walked.length() + 1e-9, "seed {seed}: the best tour is not the shortest seen");
        let strict = run(0.0);
        assert_eq!(strict.walked, 0);
        with_walk += best;
        without += tour_length(&strict.best, |a, b| dm.get(a, b));
    }
    assert!(with_walk <= without, "with the walk {with_walk}, without {without}");
}

#[test]
fn a_small_stalled_search_restarts_and_ends_no_longer() {
    // Below 500 goals a stalled search restarts a few times before it stops: never longer (the
    // best tour is kept), and shorter where the first stall was short of the optimum.
    let mut shorter = 0;
    for seed in 0..6 {
        let mut rng = ChaCha8Rng::seed_from_u64(30 + seed);
        let n = 120;
        let dm = DistanceMatrix::new(euclidean(&random_points(n, &mut rng)), n).unwrap();
        let run = |idle_restarts: usize| {
            let s = LocalSearchSettings {
                max_stall_kicks: 60,
                stall_kicks_per_goal: 0,
                idle_restarts,
                time_limit_ms: 60_000.0,
                seed,
                ..LocalSearchSettings::default()
            };
            let mut search: Search<_, ArrayTour> = Search::new(&dm, dm.neighbour_lists(10), 10, (0..n).collect());
            search.run(&s, &Termination::never());
            (tour_length(&search.best, |a, b| dm.get(a, b)), search.first_restart)
        };
        let ((once, none), (restarted, first)) = (run(0), run(3));
        assert_eq!(none, None, "seed {seed}: restarted with idle_restarts = 0");
        assert!(first.is_some(), "seed {seed}: no restart");
        assert!(restarted <= once + 1e-9, "seed {seed}: {restarted} after restarts against {once}");
        shorter += usize::from(restarted < once - 1e-9);
    }
    assert!(shorter > 0, "restarts never found a shorter tour");
}

#[test]
fn more_runs_keep_the_shortest_tour_and_stay_deterministic() {
    // Run 0 of several is the single run of the same seed: the shortest of them is never
    // longer, and on some instance the other runs find a shorter tour. Each run has its own
    // kicks, so the result depends on the seed, not on which thread ends first.
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut shorter = 0;
    for (k, n) in [30, 120, 300, 600].into_iter().enumerate() {
        let points: Vec<Point> = random_points(n, &mut rng).into_iter().map(|(x, y)| Point { x, y }).collect();
        let len = |t: &[usize]| tour_length(t, |a, b| points[a].distance(points[b]));
        let with = |runs: usize| {
            let s = LocalSearchSettings { runs, ..settings(150, k as u64) };
            improve_tour_points(&points, &s, &Termination::never()).unwrap()
        };
        let one = with(1);
        let three = with(3);
        assert_tour(&three, n);
        assert_eq!(three, with(3), "n = {n}: the same seed gave another tour");
        assert!(len(&three) <= len(&one), "n = {n}: {} against {}", len(&three), len(&one));
        shorter += usize::from(len(&three) < len(&one) - 1e-9);
        // the matrix search keeps its runs too
        let d = euclidean(&points.iter().map(|p| (p.x, p.y)).collect::<Vec<_>>());
        let s = LocalSearchSettings { runs: 3, ..settings(150, k as u64) };
        assert!(
            length(&ls(&d, n, &s).unwrap(), &d, n)
                <= length(&ls(&d, n, &LocalSearchSettings { runs: 1, ..s }).unwrap(), &d, n) + 1e-9
        );
    }
    assert!(shorter > 0, "the other runs never found a shorter tour");
}
