//! Fleets executed by their dependency graph: crossing, following in a corridor, a swap at a
//! passing place, each under adversarial delays, checked by the independent fleet checker.

use super::dependencies::{derive, derive_rounds, order, orient, Blocked, Dependencies, Dependency};
use super::schedule::{poses, timings};
use super::*;
use crate::map::grid::OccupancyGrid;
use crate::verify::fleet::{check_fleet, FleetTrajectory};

/// A robot whose lengths are cells: 1 cell/s, radius `r`.
fn robot(r: f64) -> DiffDrive {
    DiffDrive { wheel_radius: 0.5, axle_length: 1.0, max_wheel_speed: 2.0, radius: r }
}

fn input(id: usize, points: &[(f64, f64, f64)]) -> RobotInput {
    RobotInput { id, trajectory: points.iter().map(|&(t, x, y)| TimedPoint::new(t, x, y)).collect(), goals: vec![] }
}

/// Executes with the given delays per robot and original waypoint (not random ones) and checks
/// the result; returns the makespan.
fn run_checked(robots: &[RobotInput], r: f64, delays: &[Vec<f64>]) -> f64 {
    let body = robot(r);
    let routes: Vec<Route> =
        robots.iter().map(|x| Route::from_trajectory(x.id, &x.trajectory, &x.goals).unwrap()).collect();
    let (routes, deps, events) = derive(&routes, |rs| vec![r; rs.len()]).unwrap();
    let motions: Vec<RouteMotion> = routes.iter().map(|x| turn_then_drive::motion(&body, x)).collect();
    let times = timings(&routes, &motions, &deps, &events, delays);
    // an open square with room for the fleet (shifted by 10 cells) and its delays
    let far = robots.iter().flat_map(|x| &x.trajectory).map(|p| p.p.x.max(p.p.y)).fold(20.0, f64::max);
    let side = far.ceil() as usize + 20;
    let grid = OccupancyGrid::new(side, side, vec![false; side * side], side * side).unwrap();
    let trajs: Vec<FleetTrajectory> = motions
        .iter()
        .zip(&times)
        .enumerate()
        .map(|(k, (m, t))| FleetTrajectory {
            robot: k,
            points: poses(m, t).iter().map(|p| TimedPoint::new(p.t, p.x + 10.0, p.y + 10.0)).collect(),
        })
        .collect();
    let report = check_fleet(&grid, 0.0, r, body.max_linear_speed(), &trajs, &[]);
    assert!(report.is_valid(), "{:?} {:?}", report.problems, report.conflicts);
    trajs.iter().map(|t| t.points.last().unwrap().t).fold(0.0, f64::max)
}

/// Delay patterns that favour each robot in turn: long waits at the start of one robot, at
/// every waypoint of another, none.
fn adversarial(robots: usize, waypoints: usize) -> Vec<Vec<Vec<f64>>> {
    let mut out = vec![vec![]];
    for r in 0..robots {
        let mut start = vec![vec![]; robots];
        start[r] = vec![50.0];
        out.push(start);
        let mut every = vec![vec![]; robots];
        every[r] = vec![7.0; waypoints];
        out.push(every);
    }
    out
}

#[test]
fn two_robots_crossing() {
    // robot 0 drives east through (5, 5); robot 1 waits, then drives south through it
    let robots = [
        input(0, &[(0.0, 0.0, 5.0), (10.0, 10.0, 5.0)]),
        input(1, &[(0.0, 5.0, 0.0), (8.0, 5.0, 0.0), (18.0, 5.0, 10.0)]),
    ];
    for delays in adversarial(2, 3) {
        run_checked(&robots, 0.5, &delays);
    }
}

#[test]
fn following_in_a_corridor() {
    // robot 1 follows robot 0 two cells behind along a row
    let robots = [
        input(0, &[(0.0, 2.0, 0.0), (10.0, 12.0, 0.0), (14.0, 12.0, 4.0)]),
        input(1, &[(0.0, 0.0, 0.0), (10.0, 10.0, 0.0), (12.0, 12.0, 0.0)]),
    ];
    for delays in adversarial(2, 3) {
        run_checked(&robots, 0.5, &delays);
    }
}

#[test]
fn a_swap_with_a_passing_place() {
    // a corridor along y = 0 with a bay at (5, 1): robot 1 steps into it and lets robot 0 pass
    let s = 2f64.sqrt();
    let robots = [
        input(0, &[(0.0, 0.0, 0.0), (8.0, 0.0, 0.0), (18.0, 10.0, 0.0)]),
        input(
            1,
            &[
                (0.0, 10.0, 0.0),
                (4.0, 6.0, 0.0),
                (4.0 + s, 5.0, 1.0),
                (16.0, 5.0, 1.0),
                (16.0 + s, 4.0, 0.0),
                (20.0 + s, 0.0, 0.0),
            ],
        ),
    ];
    // the plan itself keeps them apart
    let grid = OccupancyGrid::new(40, 40, vec![false; 1600], 1600).unwrap();
    let plan: Vec<FleetTrajectory> = robots
        .iter()
        .map(|r| FleetTrajectory {
            robot: r.id,
            points: r.trajectory.iter().map(|p| TimedPoint::new(p.t, p.p.x + 10.0, p.p.y + 10.0)).collect(),
        })
        .collect();
    assert!(check_fleet(&grid, 0.0, 0.5, 1.0, &plan, &[]).is_valid());
    for delays in adversarial(2, 6) {
        run_checked(&robots, 0.5, &delays);
    }
    // robot 0 waits for robot 1 to reach the bay, whatever delays robot 1 there
    let mut late = vec![vec![], vec![0.0, 30.0, 0.0, 0.0, 0.0]];
    let slow = run_checked(&robots, 0.5, &late);
    late[1] = vec![];
    assert!(slow > run_checked(&robots, 0.5, &late) + 29.0);
}

#[test]
fn a_robot_that_starts_as_its_leader_arrives_follows_it() {
    // robot 1 comes down to (6, 0) and turns west; robot 0, waiting at (7, 0), follows it one
    // cell (twice the radius) behind from the moment it arrives: every piece pair the plan holds
    // at once, each of which the plan order alone would orient the wrong way
    let robots = [
        input(0, &[(0.0, 7.0, 0.0), (6.0, 7.0, 0.0), (10.0, 3.0, 0.0)]),
        input(1, &[(0.0, 6.0, 6.0), (6.0, 6.0, 0.0), (10.0, 2.0, 0.0)]),
    ];
    for delays in adversarial(2, 3) {
        run_checked(&robots, 0.5, &delays);
    }
}

#[test]
fn robots_that_start_too_close_or_wait_on_a_parked_robot_are_refused() {
    let starts = [input(0, &[(0.0, 0.0, 0.0), (5.0, 5.0, 0.0)]), input(1, &[(0.0, 0.5, 0.0), (5.0, 0.5, 5.0)])];
    let err = execute(&Request {
        robots: &starts,
        robot: robot(0.5),
        metres_per_cell: 1.0,
        controller: Controller::TurnThenDrive,
        delays: None,
        stored: None,
    })
    .unwrap_err();
    assert!(matches!(err, crate::PlanError::NotExecutable { ref robots, .. } if robots == &[0, 1]), "{err}");
    // robot 1 parks on robot 0's later route
    let parked = [
        input(0, &[(0.0, 0.0, 0.0), (2.0, 0.0, 0.0), (12.0, 10.0, 0.0)]),
        input(1, &[(0.0, 5.0, 5.0), (5.0, 5.0, 0.0)]),
    ];
    let err = fleet_dependencies(&parked, 0.5).unwrap_err();
    assert!(err.to_string().contains("wait for ever"), "{err}");
}

#[test]
fn a_cycle_is_found_and_named() {
    let a = input(0, &[(0.0, 0.0, 0.0), (1.0, 1.0, 0.0)]);
    let b = input(1, &[(0.0, 5.0, 5.0), (1.0, 6.0, 5.0)]);
    let routes: Vec<Route> = [a, b].iter().map(|x| Route::from_trajectory(x.id, &x.trajectory, &[]).unwrap()).collect();
    // each robot enters its segment only after the other has left its segment
    let deps = Dependencies {
        halvings: 0,
        of_robot: vec![
            vec![Dependency { piece: 1, other: 1, other_piece: 1 }],
            vec![Dependency { piece: 1, other: 0, other_piece: 1 }],
        ],
    };
    assert!(matches!(order(&routes, &deps), Err(Blocked::Cycle { robots, .. }) if robots == [0, 1]));
}

#[test]
fn stored_dependencies_are_used_when_they_cover_every_conflict() {
    let robots = [
        input(0, &[(0.0, 0.0, 5.0), (10.0, 10.0, 5.0)]),
        input(1, &[(0.0, 5.0, 0.0), (8.0, 5.0, 0.0), (18.0, 5.0, 10.0)]),
    ];
    let named = fleet_dependencies(&robots, 0.5).unwrap();
    assert_eq!(named[1], vec![("S0-1".to_string(), 0, "S0-1".to_string())]);
    assert!(named[0].is_empty());
    let request = |stored| Request {
        robots: &robots,
        robot: robot(0.5),
        metres_per_cell: 1.0,
        controller: Controller::TurnThenDrive,
        delays: Some(Delays { seed: 3, max_s: 5.0 }),
        stored,
    };
    let used = execute(&request(Some(&named))).unwrap();
    assert_eq!(used.source, Source::Stored);
    assert_eq!(used.dependencies, named);
    // none stored for robot 1: they do not order the crossing, so they are derived anew
    let empty = vec![vec![], vec![]];
    let replaced = execute(&request(Some(&empty))).unwrap();
    assert_eq!(replaced.source, Source::Replaced);
    assert_eq!(replaced.dependencies, named);
    assert_eq!(execute(&request(None)).unwrap().source, Source::Derived);
}

#[test]
fn a_single_robot_runs_its_legs_in_the_closed_form_time() {
    let one = [input(0, &[(0.0, 0.0, 0.0), (3.0, 3.0, 0.0), (7.0, 3.0, 4.0)])];
    let run = execute(&Request {
        robots: &one,
        robot: DiffDrive::epuck(),
        metres_per_cell: 0.01,
        controller: Controller::TurnThenDrive,
        delays: None,
        stored: None,
    })
    .unwrap();
    let e = DiffDrive::epuck();
    let legs = &run.robots[0].legs;
    assert_eq!(legs.len(), 2);
    assert!((legs[0].time - 0.03 / e.max_linear_speed()).abs() < 1e-12);
    let turn = std::f64::consts::FRAC_PI_2 * e.axle_length / 2.0 / e.max_linear_speed();
    assert!((legs[1].time - (turn + 0.04 / e.max_linear_speed())).abs() < 1e-12);
    assert!((legs[1].rotation - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    assert!((run.makespan() - legs[0].time - legs[1].time).abs() < 1e-12);
}

/// Two robots, ids `id` and `id + 1`, whose diagonals cross at `(dx, dy)` plus about (4, 2.5) as
/// both start: the first ends its segment closer than twice the radius to where the second
/// stands at the start, so each enters its segment only after the other has left its own, a
/// cycle that halving breaks.
fn crossing(id: usize, dx: f64, dy: f64) -> [RobotInput; 2] {
    [
        input(id, &[(0.0, 3.0 + dx, 5.0 + dy), (6.4, 5.0 + dx, dy)]),
        input(id + 1, &[(0.0, 4.0 + dx, dy), (6.4, dx, 5.0 + dy)]),
    ]
}

/// Robot `id` drives from `from` plus 1.5 `dir` along `dir` (a unit vector) through `steps`
/// waypoints one cell apart, one a second; robot `id + 1` follows it from `from`, one and a half
/// cells behind: every piece of the follower conflicts with the leader's pieces it is about to
/// hold, most of them held at once in the plan.
fn file(id: usize, from: (f64, f64), dir: (f64, f64), steps: usize) -> [RobotInput; 2] {
    let line = |ahead: f64| -> Vec<(f64, f64, f64)> {
        (0..=steps)
            .map(|k| (k as f64, from.0 + (ahead + k as f64) * dir.0, from.1 + (ahead + k as f64) * dir.1))
            .collect()
    };
    [input(id, &line(1.5)), input(id + 1, &line(0.0))]
}

fn routes_of(robots: &[RobotInput]) -> Vec<Route> {
    robots.iter().map(|x| Route::from_trajectory(x.id, &x.trajectory, &x.goals).unwrap()).collect()
}

#[test]
fn a_cycle_early_in_a_long_fleet_leaves_the_later_searches_short() {
    // a cycle at the start, then a long file of two robots whose conflicts are oriented by
    // searches: they stay within the events between their ends instead of covering the rest of
    // the follower's route each, which made orienting a long fleet quadratic
    let steps = 300;
    let robots: Vec<RobotInput> =
        crossing(0, 0.0, 0.0).into_iter().chain(file(2, (0.0, 10.0), (1.0, 0.0), steps)).collect();
    let routes = routes_of(&robots);
    let events: usize = routes.iter().map(Route::piece_count).sum();
    let oriented = orient(&routes, &[0.5; 4]);
    assert!(!oriented.cycles.is_empty(), "the crossing closes a cycle");
    assert!(oriented.visits <= 4 * events, "{} events visited for {events} events", oriented.visits);
}

#[test]
fn the_cycles_of_a_fleet_are_halved_together() {
    // eight crossings far apart: one round halves them all, and the next finds no cycle
    let robots: Vec<RobotInput> =
        (0..8).flat_map(|k| crossing(2 * k, 12.0 * (k % 4) as f64, 12.0 * (k / 4) as f64)).collect();
    let routes = routes_of(&robots);
    assert_eq!(orient(&routes, &[0.5; 16]).cycles.len(), 8);
    let (_, deps, _, rounds) = derive_rounds(&routes, |rs| vec![0.5; rs.len()]).unwrap();
    assert!(deps.halvings >= 8, "{}", deps.halvings);
    assert_eq!(rounds, 2);
}

#[test]
fn a_long_fleet_with_cycles_stays_apart_under_delays() {
    // crossings, a long file and a file crossed by another, every robot delayed in turn
    let steps = 40;
    let mut robots: Vec<RobotInput> = (0..3).flat_map(|k| crossing(2 * k, 12.0 * k as f64, 0.0)).collect();
    robots.extend(file(6, (0.0, 10.0), (1.0, 0.0), steps));
    // the second file comes up across the first as the first passes
    robots.extend(file(8, (25.0, -8.0), (0.0, 1.0), steps));
    let (_, deps, _) = derive(&routes_of(&robots), |rs| vec![0.5; rs.len()]).unwrap();
    assert!(deps.halvings >= 3 && deps.of_robot[6].iter().any(|d| d.other >= 8), "{deps:?}");
    for delays in adversarial(robots.len(), steps + 1) {
        run_checked(&robots, 0.5, &delays);
    }
}
