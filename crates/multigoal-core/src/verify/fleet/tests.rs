//! Tests of the fleet checker.
use super::*;
use proptest::prelude::*;
use std::f64::consts::SQRT_2;

fn traj(robot: usize, pts: &[(f64, f64, f64)]) -> FleetTrajectory {
    FleetTrajectory { robot, points: pts.iter().map(|&(t, x, y)| TimedPoint::new(t, x, y)).collect() }
}

fn open(w: usize, h: usize) -> OccupancyGrid {
    OccupancyGrid::new(w, h, vec![false; w * h], 1 << 20).unwrap()
}

fn kinds(r: &FleetReport) -> Vec<&'static str> {
    r.problems.iter().map(|p| p.kind).collect()
}

/// Reference position: linear scan, wait before the start and after the end.
fn position(tr: &FleetTrajectory, t: f64) -> Point {
    let p = &tr.points;
    if t <= p[0].t {
        return p[0].p;
    }
    for w in p.windows(2) {
        if t <= w[1].t && w[1].t > w[0].t {
            let s = (t - w[0].t) / (w[1].t - w[0].t);
            return Point::new(w[0].p.x + s * (w[1].p.x - w[0].p.x), w[0].p.y + s * (w[1].p.y - w[0].p.y));
        }
    }
    p[p.len() - 1].p
}

fn close_pt(p: Point, x: f64, y: f64) -> bool {
    (p.x - x).abs() < 1e-9 && (p.y - y).abs() < 1e-9
}

#[test]
fn head_on_swap_in_a_corridor() {
    let grid = OccupancyGrid::from_rows(&["@@@@@", ".....", "@@@@@"]).unwrap();
    let a = traj(0, &[(0.0, 0.0, 1.0), (4.0, 4.0, 1.0)]);
    let b = traj(1, &[(0.0, 4.0, 1.0), (4.0, 0.0, 1.0)]);
    let r = check_fleet(&grid, 0.5, 0.5, 1.0, &[a, b], &[]);
    assert_eq!(r.conflicts.len(), 1, "{r:?}");
    let c = r.conflicts[0];
    assert_eq!((c.a, c.b), (0, 1));
    assert!((c.t - 2.0).abs() < 1e-12 && c.distance.abs() < 1e-12);
    assert!(close_pt(c.at_a, 2.0, 1.0) && close_pt(c.at_b, 2.0, 1.0));
    assert_eq!(kinds(&r), vec!["conflict"]);
    assert!(!r.is_valid());
    assert_eq!(r.pairs_checked, 1);
}

#[test]
fn right_angle_crossing_depends_on_timing() {
    let grid = open(5, 5);
    let a = traj(0, &[(0.0, 0.0, 2.0), (4.0, 4.0, 2.0)]);
    // Without waiting both are at (2, 2) at t = 2.
    let b = traj(1, &[(0.0, 2.0, 0.0), (4.0, 2.0, 4.0)]);
    let r = check_fleet(&grid, 0.0, 0.5, 1.0, &[a.clone(), b], &[]);
    assert_eq!(r.conflicts.len(), 1);
    assert!((r.conflicts[0].t - 2.0).abs() < 1e-12 && r.conflicts[0].distance < 1e-12);
    // Waiting 2: A = (t, 2), B = (2, t - 2) on [2, 4]; |d|^2 = (t-2)^2 + (t-4)^2, minimum
    // sqrt 2 at t = 3; before and after, the distance stays >= 2.
    let b = traj(1, &[(0.0, 2.0, 0.0), (2.0, 2.0, 0.0), (6.0, 2.0, 4.0)]);
    let fine = check_fleet(&grid, 0.0, SQRT_2 / 2.0, 1.0, &[a.clone(), b.clone()], &[]);
    // disks of this radius touch the map border from row 2 of a 5-row map: only the
    // separation is asked here
    assert!(fine.problems.iter().all(|p| p.kind == "collision") && fine.conflicts.is_empty(), "{fine:?}");
    assert!(fine.intervals_checked >= 2, "the crossing needs the exact solve");
    let r = check_fleet(&grid, 0.0, SQRT_2 / 2.0 + 1e-6, 1.0, &[a, b], &[]);
    assert_eq!(r.conflicts.len(), 1);
    let c = r.conflicts[0];
    assert!((c.t - 3.0).abs() < 1e-9 && (c.distance - SQRT_2).abs() < 1e-12);
    assert!(close_pt(c.at_a, 3.0, 2.0) && close_pt(c.at_b, 2.0, 1.0));
}

#[test]
fn a_disk_keeps_its_radius_from_walls() {
    let grid = open(9, 9);
    let a = traj(0, &[(0.0, 1.0, 4.0), (6.0, 7.0, 4.0)]);
    // 1.5 from the left and right borders at its ends: free for a disk of radius 1.5, not 2
    assert!(check_fleet(&grid, 0.5, 1.5, 1.0, std::slice::from_ref(&a), &[]).is_valid());
    let r = check_fleet(&grid, 0.5, 2.0, 1.0, &[a], &[]);
    assert_eq!(kinds(&r), vec!["collision"], "{r:?}");
    assert!(r.problems[0].message.contains("closer than 2"), "{r:?}");
}

#[test]
fn passing_at_exactly_two_radii_is_fine() {
    let grid = open(5, 2);
    let a = traj(0, &[(0.0, 0.0, 0.0), (4.0, 4.0, 0.0)]);
    let b = traj(1, &[(0.0, 4.0, 1.0), (4.0, 0.0, 1.0)]);
    let r = check_fleet(&grid, 0.0, 0.5, 1.0, &[a.clone(), b.clone()], &[]);
    assert!(r.is_valid(), "{r:?}");
    let r = check_fleet(&grid, 0.0, 0.5 + 1e-6, 1.0, &[a, b], &[]);
    assert_eq!(r.conflicts.len(), 1);
    assert!((r.conflicts[0].t - 2.0).abs() < 1e-12 && (r.conflicts[0].distance - 1.0).abs() < 1e-12);
}

#[test]
fn parked_robot_on_a_path_is_detected() {
    let grid = open(7, 3);
    // A finishes at t = 2 on (3, 0) and stays there; B reaches x = 3 at t = 3.
    let a = traj(0, &[(0.0, 3.0, 2.0), (2.0, 3.0, 0.0)]);
    let b = traj(1, &[(0.0, 0.0, 0.0), (6.0, 6.0, 0.0)]);
    let r = check_fleet(&grid, 0.0, 0.5, 1.0, &[a, b], &[]);
    assert_eq!(r.conflicts.len(), 1, "{r:?}");
    let c = r.conflicts[0];
    assert!((c.t - 3.0).abs() < 1e-12 && c.distance < 1e-12);
    assert!(close_pt(c.at_a, 3.0, 0.0) && close_pt(c.at_b, 3.0, 0.0));
}

#[test]
fn waiting_before_the_first_time_is_checked_and_reported() {
    let grid = open(7, 3);
    let a = traj(0, &[(3.0, 3.0, 0.0), (5.0, 3.0, 2.0)]);
    let b = traj(1, &[(0.0, 0.0, 0.0), (6.0, 6.0, 0.0)]);
    let r = check_fleet(&grid, 0.0, 0.5, 1.0, &[a, b], &[]);
    assert!(kinds(&r).contains(&"time"));
    assert_eq!(r.conflicts.len(), 1);
    assert!((r.conflicts[0].t - 3.0).abs() < 1e-12);
}

#[test]
fn speed_limit() {
    let grid = open(3, 3);
    let fast = traj(0, &[(0.0, 0.0, 0.0), (1.0, 1.0, 1.0)]);
    let r = check_fleet(&grid, 0.0, 0.5, 1.0, &[fast], &[]);
    assert_eq!(kinds(&r), vec!["speed"]);
    assert_eq!(r.problems[0].robot, Some(0));
    let ok = traj(0, &[(0.0, 0.0, 0.0), (SQRT_2, 1.0, 1.0)]);
    assert!(check_fleet(&grid, 0.0, 0.5, 1.0, &[ok], &[]).is_valid());
}

#[test]
fn time_problems() {
    let grid = open(3, 3);
    let back = traj(0, &[(0.0, 0.0, 0.0), (2.0, 1.0, 0.0), (1.0, 2.0, 0.0)]);
    let jump = traj(1, &[(0.0, 0.0, 2.0), (1.0, 0.0, 2.0), (1.0, 2.0, 2.0)]);
    let wait = traj(2, &[(0.0, 1.0, 1.0), (1.0, 1.0, 1.0), (1.0, 1.0, 1.0)]);
    let r = check_fleet(&grid, 0.0, 0.1, 10.0, &[back, jump, wait, traj(3, &[])], &[]);
    let robots: Vec<_> = r.problems.iter().map(|p| (p.robot, p.kind)).collect();
    assert_eq!(robots, vec![(Some(0), "time"), (Some(1), "time"), (Some(3), "time")]);
    assert_eq!(r.pairs_checked, 0);
}

#[test]
fn piece_through_an_obstacle_is_a_collision() {
    let grid = OccupancyGrid::from_rows(&["...", ".@.", "..."]).unwrap();
    let t = traj(0, &[(0.0, 0.0, 1.0), (2.0, 2.0, 1.0)]);
    let r = check_fleet(&grid, 0.0, 0.5, 1.0, &[t], &[]);
    assert_eq!(kinds(&r), vec!["collision"]);
    let around = traj(0, &[(0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (2.0, 1.0, 0.0), (3.0, 2.0, 0.0), (4.0, 2.0, 1.0)]);
    assert!(check_fleet(&grid, 0.0, 0.5, 1.0, &[around], &[]).is_valid());
}

#[test]
fn goals_must_be_passed() {
    let grid = open(5, 2);
    let t = traj(0, &[(0.0, 0.0, 0.0), (4.0, 4.0, 0.0)]);
    let visits =
        [(0, Point::new(2.0, 0.0)), (0, Point::new(4.0, 0.0)), (0, Point::new(2.0, 1.0)), (5, Point::new(0.0, 0.0))];
    let r = check_fleet(&grid, 0.0, 0.5, 1.0, &[t], &visits);
    let got: Vec<_> = r.problems.iter().map(|p| (p.robot, p.kind)).collect();
    assert_eq!(got, vec![(Some(0), "goal"), (Some(5), "goal")]);
    assert!(r.problems[0].message.contains("(2, 1)"));
}

#[test]
fn fifty_robots_with_two_thousand_breakpoints() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let grid = open(300, 300);
    let fleet: Vec<FleetTrajectory> = (0..50)
        .map(|i| {
            let (mut x, mut y, mut t) = ((i % 10) as f64 * 20.0 + 50.0, (i / 10) as f64 * 40.0 + 50.0, 0.0);
            let mut pts = vec![TimedPoint::new(t, x, y)];
            for _ in 0..2000 {
                x = (x + rng.random_range(-1.0..1.0)).clamp(0.0, 299.0);
                y = (y + rng.random_range(-1.0..1.0)).clamp(0.0, 299.0);
                t += 2.0;
                pts.push(TimedPoint::new(t, x, y));
            }
            FleetTrajectory { robot: i, points: pts }
        })
        .collect();
    let r = check_fleet(&grid, 0.0, 0.3, 1.0, &fleet, &[]);
    assert_eq!(r.pairs_checked, 50 * 49 / 2);
    assert!(r.intervals_checked * 10 < unpruned_intervals(&fleet), "windows should skip most intervals");
    let tracks = build_tracks(&fleet.iter().collect::<Vec<_>>(), usize::MAX);
    let mut one_window = FleetReport::default();
    check_pairs(&tracks, 0.3, &mut one_window);
    assert_eq!(r.conflicts, one_window.conflicts);
    assert!(!r.conflicts.is_empty(), "walks that cross should meet somewhere");
}

/// Upper bound on the intervals a sweep without pruning would solve (merged breakpoints).
fn unpruned_intervals(fleet: &[FleetTrajectory]) -> usize {
    let n = fleet.len();
    fleet.iter().map(|t| t.points.len() - 1).sum::<usize>() * (n - 1)
}

fn arb_trajectory() -> impl Strategy<Value = Vec<(f64, f64, f64)>> {
    proptest::collection::vec((prop_oneof![Just(0.0), 0.05f64..2.0], 0.0f64..6.0, 0.0f64..6.0), 1..8).prop_map(|v| {
        let mut t = 0.0;
        v.into_iter()
            .enumerate()
            .map(|(k, (dt, x, y))| {
                if k > 0 {
                    t += dt.max(0.05);
                }
                (t, x, y)
            })
            .collect()
    })
}

/// Dense sampled minimum distance of two trajectories over `[0, end]`.
fn sampled_min(a: &FleetTrajectory, b: &FleetTrajectory, end: f64) -> f64 {
    let n = 20_000;
    (0..=n)
        .map(|k| end * f64::from(k) / f64::from(n))
        .map(|t| position(a, t).distance(position(b, t)))
        .fold(f64::INFINITY, f64::min)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    /// With a huge radius the whole span is one violating interval, so the reported conflict
    /// is the exact minimum distance of the pair.
    #[test]
    fn exact_minimum_matches_dense_sampling(pa in arb_trajectory(), pb in arb_trajectory(), waits in 0usize..2) {
        let (a, mut b) = (traj(0, &pa), traj(1, &pb));
        if waits == 1 {
            b.points.insert(0, TimedPoint::new(0.0, b.points[0].p.x, b.points[0].p.y));
        }
        let end = a.points.last().unwrap().t.max(b.points.last().unwrap().t);
        let r = check_fleet(&open(7, 7), 0.0, 1e6, 1e9, &[a.clone(), b.clone()], &[]);
        // disks of radius 1e6 overlap every wall ("collision"): only the separation is asked
        prop_assert!(r.problems.iter().all(|p| p.kind == "conflict" || p.kind == "collision"), "{:?}", r.problems);
        prop_assert_eq!(r.conflicts.len(), 1);
        let c = r.conflicts[0];
        let sampled = sampled_min(&a, &b, end);
        prop_assert!(sampled >= c.distance - 1e-9, "sampled {} below exact {}", sampled, c.distance);
        let at = (position(&a, c.t), position(&b, c.t));
        prop_assert!((at.0.distance(at.1) - c.distance).abs() < 1e-6);
        prop_assert!(at.0.distance(c.at_a) < 1e-6 && at.1.distance(c.at_b) < 1e-6);
    }

    /// At a moderate radius, the pruned sweep finds a conflict exactly when sampling sees one
    /// clearly, and every reported conflict is real.
    #[test]
    fn conflicts_agree_with_sampling(pa in arb_trajectory(), pb in arb_trajectory(), pc in arb_trajectory(), radius in 0.05f64..1.5) {
        let fleet = [traj(0, &pa), traj(1, &pb), traj(2, &pc)];
        let end = fleet.iter().map(|t| t.points.last().unwrap().t).fold(0.0, f64::max);
        let r = check_fleet(&open(7, 7), 0.0, radius, 1e9, &fleet, &[]);
        for (i, j) in [(0, 1), (0, 2), (1, 2)] {
            let found: Vec<_> = r.conflicts.iter().filter(|c| (c.a, c.b) == (i, j)).collect();
            let sampled = sampled_min(&fleet[i], &fleet[j], end);
            if sampled < 2.0 * radius - 1e-9 {
                prop_assert!(!found.is_empty());
            }
            for c in found {
                let d = position(&fleet[i], c.t).distance(position(&fleet[j], c.t));
                prop_assert!(c.distance < 2.0 * radius - 1e-9 && (d - c.distance).abs() < 1e-6);
            }
        }
    }
}
