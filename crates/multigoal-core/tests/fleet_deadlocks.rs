//! Fleets that prioritised planning alone cannot separate (rings, junctions, cyclic corridor
//! deadlocks), a large maze whose legs need more than a fixed budget, and a property: random
//! small dense instances solvable by construction. The independent checker is the oracle.

use std::path::PathBuf;
use std::sync::Arc;

use multigoal_core::fleet::prioritized::{flatten, plan_fleet, RobotTask};
use multigoal_core::map::collision::CollisionModel;
use multigoal_core::options::{FleetMode, Order};
use multigoal_core::pipeline::fleet::plan_fleet_tours;
use multigoal_core::problem::goals::random_goals;
use multigoal_core::problem::{FleetProblem, RobotGoals, Starts};
use multigoal_core::settings::{FleetBudget, FleetSettings, TourSettings};
use multigoal_core::solution::{PlanStatus, SegmentStatus, TourPlan};
use multigoal_core::termination::Termination;
use multigoal_core::verify::fleet::{check_fleet, FleetTrajectory, TimedPoint};
use multigoal_core::{Cell, OccupancyGrid};

/// The speed limit of the motion model, in cells per time unit.
const V_MAX: f64 = 1.0;

/// Checks a plan with the independent checker (it must always pass); returns whether every
/// robot was planned and every goal visited as the mode asks.
fn valid_and_complete(grid: &OccupancyGrid, problem: &FleetProblem, plan: &TourPlan) -> bool {
    let mut trajs = Vec::new();
    let mut visits = Vec::new();
    for r in &plan.robots {
        let points = r.trajectory.as_ref().expect("a fleet robot has a trajectory");
        trajs.push(FleetTrajectory { robot: r.id, points: points.iter().map(|&(t, p)| TimedPoint { t, p }).collect() });
        for s in &r.segments {
            if s.to_goal.is_some() && s.status != SegmentStatus::Failed {
                visits.push((r.id, s.to));
            }
        }
    }
    let report = check_fleet(grid, problem.model().clearance(), problem.radius(), V_MAX, &trajs, &visits);
    assert!(report.is_valid(), "{:?} {:?}", report.problems, report.conflicts);
    for (r, robot) in plan.robots.iter().enumerate() {
        assert_eq!(robot.start, problem.starts()[r].centre());
        // a segment's path ends where it says it goes
        for s in &robot.segments {
            if s.status != SegmentStatus::Failed {
                assert_eq!(s.path.last().copied(), Some(s.to), "robot {r}");
            }
        }
    }
    if plan.status != PlanStatus::Ok {
        return false;
    }
    let n = problem.goals().len();
    let seen = |r: &multigoal_core::solution::RobotPlan| {
        let mut seen = vec![false; n];
        for s in &r.segments {
            if let Some(g) = s.to_goal {
                seen[g] = true;
            }
        }
        seen
    };
    match problem.settings().mode {
        FleetMode::VisitAll => plan.robots.iter().all(|r| seen(r).iter().all(|&v| v)),
        FleetMode::Split | FleetMode::Assigned => (0..n).all(|g| plan.robots.iter().any(|r| seen(r)[g])),
    }
}

fn model(rows: &[&str]) -> (Arc<OccupancyGrid>, Arc<CollisionModel>) {
    let grid = Arc::new(OccupancyGrid::from_rows(rows).expect("a valid map"));
    let model = Arc::new(CollisionModel::new(grid.clone(), 0.5).expect("a valid clearance"));
    (grid, model)
}

fn cells(list: &[(i64, i64)]) -> Vec<Cell> {
    list.iter().map(|&(x, y)| Cell::new(x, y)).collect()
}

/// A robot's start and its one goal.
type Move = ((i64, i64), (i64, i64));

/// Robots that each go from their start to one goal (and park there).
fn assigned(rows: &[&str], moves: &[Move]) -> (Arc<OccupancyGrid>, FleetProblem) {
    let (grid, model) = model(rows);
    let robots: Vec<RobotGoals> = moves
        .iter()
        .map(|&(s, g)| RobotGoals { start: Cell::new(s.0, s.1), goals: vec![Cell::new(g.0, g.1)] })
        .collect();
    let settings = FleetSettings { mode: FleetMode::Assigned, open: true, ..FleetSettings::default() };
    let problem = FleetProblem::assigned(model, &robots, settings).expect("a valid problem");
    (grid, problem)
}

fn solved(grid: &OccupancyGrid, problem: &FleetProblem) -> TourPlan {
    let plan = plan_fleet_tours(problem, &Termination::within_seconds(Some(60.0))).expect("a plan");
    let failed: Vec<String> = plan
        .robots
        .iter()
        .flat_map(|r| &r.segments)
        .filter(|s| !s.message.is_empty())
        .map(|s| s.message.clone())
        .collect();
    assert!(valid_and_complete(grid, problem, &plan), "not solved: {failed:?}");
    plan
}

/// The 5 x 5 ring, four robots at its corners visiting the middles of its four sides: only
/// all four rotating the same way at once solves it (tours that run the other way round are
/// reversed).
#[test]
fn four_robots_rotate_round_a_ring() {
    let rows = [".....", ".###.", ".###.", ".###.", "....."];
    let (grid, model) = model(&rows);
    for seed in 0..4 {
        let goals = cells(&[(2, 0), (4, 2), (2, 4), (0, 2)]);
        let starts = Starts::Given(cells(&[(0, 0), (4, 0), (4, 4), (0, 4)]));
        let tour = TourSettings { seed, ..TourSettings::default() };
        let settings = FleetSettings { mode: FleetMode::VisitAll, tour, ..FleetSettings::default() };
        let problem = FleetProblem::new(model.clone(), goals, starts, settings).expect("a valid problem");
        solved(&grid, &problem);
    }
}

/// Two robots each going once round a ring, in opposite directions: waiting cannot let them
/// pass, so one of them runs its tour the other way round, and says so.
#[test]
fn opposite_tours_on_a_ring_are_reordered() {
    let rows = [".....", ".###.", ".###.", ".###.", "....."];
    let (grid, model) = model(&rows);
    // clockwise from (0, 0), and counter-clockwise from (4, 4) (y grows downwards)
    let robots = vec![
        RobotGoals { start: Cell::new(0, 0), goals: cells(&[(2, 0), (4, 2), (2, 4), (0, 2)]) },
        RobotGoals { start: Cell::new(4, 4), goals: cells(&[(4, 1), (1, 0), (0, 3), (3, 4)]) },
    ];
    let tour = TourSettings { order: Order::Given, ..TourSettings::default() };
    let settings = FleetSettings { mode: FleetMode::Assigned, tour, ..FleetSettings::default() };
    let problem = FleetProblem::assigned(model.clone(), &robots, settings).expect("a valid problem");
    let plan = solved(&grid, &problem);
    let given: Vec<Vec<usize>> = vec![vec![0, 1, 2, 3], vec![4, 5, 6, 7]];
    let tours: Vec<Vec<usize>> = plan.robots.iter().map(|r| r.tour.clone()).collect();
    for (tour, given) in tours.iter().zip(&given) {
        let back: Vec<usize> = given.iter().rev().copied().collect();
        assert!(tour == given || *tour == back, "{tour:?}");
    }
}

/// Four robots on the ring, two with clockwise tours and two counter-clockwise: prioritised
/// planning cannot rotate them (a robot that has finished parks in the others' way), so tours
/// are reversed, and the schedules say which.
#[test]
fn mixed_tours_on_a_ring_are_reordered() {
    let rows = [".....", ".###.", ".###.", ".###.", "....."];
    let (grid, model) = model(&rows);
    let (n, e, s, w) = ((2, 0), (4, 2), (2, 4), (0, 2));
    let tours = [((0, 0), [n, e, s, w]), ((4, 0), [n, w, s, e]), ((4, 4), [s, w, n, e]), ((0, 4), [s, e, n, w])];
    let tasks: Vec<RobotTask> = tours
        .iter()
        .map(|&(start, goals)| {
            let start = Cell::new(start.0, start.1);
            let mut targets = cells(&goals);
            targets.push(start);
            RobotTask { start, guides: vec![None; targets.len()], targets }
        })
        .collect();
    let schedules = plan_fleet(&model, &tasks, vec![0, 1, 2, 3], 0.5, &FleetBudget::default(), &Termination::never());
    assert!(
        schedules.iter().all(|s| s.failure.is_none()),
        "{:?}",
        schedules.iter().map(|s| &s.failure).collect::<Vec<_>>()
    );
    assert!(schedules.iter().any(|s| s.reordered));
    let trajs: Vec<FleetTrajectory> = schedules
        .iter()
        .enumerate()
        .map(|(r, sch)| {
            let task = if sch.reordered { tasks[r].reversed() } else { tasks[r].clone() };
            // each leg ends at its target
            for (leg, &to) in sch.legs.iter().zip(&task.targets) {
                assert_eq!(leg.last().map(|w| w.p), Some(to.centre()));
            }
            let points = flatten(task.start, &sch.legs).iter().map(|w| TimedPoint { t: w.t, p: w.p }).collect();
            FleetTrajectory { robot: r, points }
        })
        .collect();
    let report = check_fleet(&grid, 0.5, 0.5, V_MAX, &trajs, &[]);
    assert!(report.is_valid(), "{:?} {:?}", report.problems, report.conflicts);
}

/// A T-junction with single-width arms and a one-cell bay at the junction: the robots at the
/// three arm ends rotate (each to the next arm's end).
#[test]
fn three_robots_pass_at_a_t_junction() {
    let rows = ["###.###", ".......", "###.###", "###.###", "###.###"];
    let (grid, problem) = assigned(&rows, &[((0, 1), (6, 1)), ((6, 1), (3, 4)), ((3, 4), (0, 1))]);
    solved(&grid, &problem);
}

/// Four robots on a T-junction: two in the stem (one at its end), one at each end of the bar,
/// with a bay at the junction; they must all pass each other.
#[test]
fn four_robots_pass_at_a_t_junction() {
    let rows = ["###.###", ".......", "###.###", "###.###", "###.###", "###.###"];
    let (grid, problem) = assigned(&rows, &[((0, 1), (6, 1)), ((6, 1), (3, 5)), ((3, 5), (0, 1)), ((3, 3), (3, 0))]);
    solved(&grid, &problem);
}

/// A cyclic deadlock of three robots in a corridor with two passing places: each wants the
/// place of the next one.
#[test]
fn three_robots_resolve_a_cyclic_corridor_deadlock() {
    let rows = ["##.#####.##", "...........", "###########"];
    let (grid, problem) = assigned(&rows, &[((0, 1), (10, 1)), ((5, 1), (0, 1)), ((10, 1), (5, 1))]);
    solved(&grid, &problem);
}

/// A swap with no room at all has no plan: both robots are reported, with their numbers.
#[test]
fn an_impossible_swap_is_reported() {
    let rows = ["#####", ".....", "#####"];
    let (grid, problem) = assigned(&rows, &[((0, 1), (4, 1)), ((4, 1), (0, 1))]);
    let plan = plan_fleet_tours(&problem, &Termination::within_seconds(Some(60.0))).expect("a plan");
    assert!(!valid_and_complete(&grid, &problem, &plan));
    let messages: Vec<&str> =
        plan.robots.iter().flat_map(|r| &r.segments).map(|s| s.message.as_str()).filter(|m| !m.is_empty()).collect();
    assert_eq!(messages.len(), 2, "{messages:?}");
    assert!(messages[0].starts_with("robot 0") && messages[1].starts_with("robot 1"), "{messages:?}");
    assert!(messages.iter().all(|m| m.contains("robots [0, 1]") || m.contains("robots [1, 0]")), "{messages:?}");
    assert!(messages.iter().all(|m| m.contains("has no plan")), "{messages:?}");
}

/// A MovingAI map of the shared benchmark data (relative to the project root), if present.
fn movingai(name: &str) -> Option<Arc<OccupancyGrid>> {
    let path: PathBuf =
        [env!("CARGO_MANIFEST_DIR"), "..", "..", "..", "shared", "data", "movingai", "maps", name].iter().collect();
    let text = std::fs::read_to_string(path).ok()?;
    let rows: Vec<String> = text
        .lines()
        .skip_while(|l| l.trim() != "map")
        .skip(1)
        .map(|l| l.trim_end().chars().map(|c| if matches!(c, '.' | 'G' | 'S') { '.' } else { '@' }).collect())
        .collect();
    let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
    Some(Arc::new(OccupancyGrid::from_rows(&rows).expect("a valid map")))
}

/// The 512 x 512 maze: legs thousands of cells long need more than any fixed budget.
#[test]
fn long_maze_legs_get_the_budget_they_need() {
    // skipped when the shared benchmark data is absent
    let Some(grid) = movingai("maze512-8-0.map") else { return };
    let model = Arc::new(CollisionModel::new(grid.clone(), 0.5).expect("a valid clearance"));
    for (mode, robots, n, order) in [(FleetMode::Split, 2, 10, Order::Ga), (FleetMode::VisitAll, 3, 5, Order::Ga)] {
        let goals = random_goals(&model, n, 3).expect("goals");
        let tour = TourSettings { seed: 3, order, ..TourSettings::default() };
        let settings = FleetSettings { mode, tour, ..FleetSettings::default() };
        let problem = FleetProblem::new(model.clone(), goals, Starts::Random(robots), settings).expect("a problem");
        solved(&grid, &problem);
    }
}

/// A small deterministic generator (SplitMix64), so the instances never change.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Random instances drawn for the property.
const PROPERTY_INSTANCES: usize = 400;

/// Share of them that must be fully planned.
const PROPERTY_RATE: f64 = 0.99;

/// Side of the property's maps, and the share of their cells blocked (dense, corridors).
const SIDE: (usize, usize) = (10, 8);

/// Blocked cells of a property map, in percent.
const BLOCKED_PERCENT: usize = 30;

/// The cells reachable from `from` by straight moves, avoiding `occupied` (robots standing
/// there): a robot moving along straight moves between cell centres keeps distance 1 = 2 r
/// from every robot standing on another cell.
fn reachable(grid: &OccupancyGrid, from: Cell, occupied: &[Cell]) -> Vec<Cell> {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let mut seen = vec![false; grid.cell_count()];
    let mut out = vec![from];
    seen[(from.y * w + from.x) as usize] = true;
    let mut k = 0;
    while k < out.len() {
        let c = out[k];
        k += 1;
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            let n = Cell::new(c.x + dx, c.y + dy);
            if n.x < 0 || n.y < 0 || n.x >= w || n.y >= h {
                continue;
            }
            let i = (n.y * w + n.x) as usize;
            if seen[i] || grid.is_blocked(n.x, n.y) || occupied.contains(&n) {
                continue;
            }
            seen[i] = true;
            out.push(n);
        }
    }
    out
}

/// A dense random instance (2 to 4 robots, one goal each) solvable by construction: robot
/// `i`'s goal is drawn among the cells it reaches while robots `< i` stand at their goals and
/// robots `> i` at their starts, so moving the robots one after another is a valid plan.
fn dense_instance(rng: &mut Rng) -> (Arc<OccupancyGrid>, FleetProblem) {
    let (w, h) = SIDE;
    loop {
        let rows: Vec<String> = (0..h)
            .map(|_| (0..w).map(|_| if rng.below(100) < BLOCKED_PERCENT { '#' } else { '.' }).collect())
            .collect();
        let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
        let (grid, model) = model(&rows);
        let robots = 2 + rng.below(3);
        let free: Vec<Cell> = (0..h as i64)
            .flat_map(|y| (0..w as i64).map(move |x| Cell::new(x, y)))
            .filter(|&c| !grid.is_blocked(c.x, c.y))
            .collect();
        if free.len() < 2 * robots + 4 {
            continue;
        }
        let mut starts: Vec<Cell> = Vec::new();
        while starts.len() < robots {
            let c = free[rng.below(free.len())];
            if !starts.contains(&c) {
                starts.push(c);
            }
        }
        let mut goals: Vec<Cell> = Vec::new();
        for i in 0..robots {
            let occupied: Vec<Cell> = goals.iter().chain(&starts[i + 1..]).copied().collect();
            let options: Vec<Cell> =
                reachable(&grid, starts[i], &occupied).into_iter().filter(|&c| c != starts[i]).collect();
            if options.is_empty() {
                break;
            }
            goals.push(options[rng.below(options.len())]);
        }
        if goals.len() < robots {
            continue;
        }
        let robots: Vec<RobotGoals> =
            starts.iter().zip(&goals).map(|(&start, &g)| RobotGoals { start, goals: vec![g] }).collect();
        let settings = FleetSettings { mode: FleetMode::Assigned, open: true, ..FleetSettings::default() };
        if let Ok(problem) = FleetProblem::assigned(model, &robots, settings) {
            return (grid, problem);
        }
    }
}

#[test]
fn random_dense_solvable_fleets_are_planned() {
    let mut rng = Rng(20_251_215);
    let mut planned = 0;
    let mut unplanned = Vec::new();
    for k in 0..PROPERTY_INSTANCES {
        let (grid, problem) = dense_instance(&mut rng);
        let plan = plan_fleet_tours(&problem, &Termination::within_seconds(Some(30.0))).expect("a plan");
        if valid_and_complete(&grid, &problem, &plan) {
            planned += 1;
        } else {
            unplanned.push(k);
        }
    }
    let rate = planned as f64 / PROPERTY_INSTANCES as f64;
    assert!(rate >= PROPERTY_RATE, "only {planned} of {PROPERTY_INSTANCES} planned, not {unplanned:?}");
}

/// A robot without targets (split fleets with fewer goals than robots) stays at its start in
/// every plan, joint ones included: the others go round it.
#[test]
fn a_robot_without_targets_stays_put_in_a_joint_plan() {
    let rows = ["##.#####.##", "...........", "#####.#####", "#####.#####"];
    let (grid, model) = model(&rows);
    let task = |s: (i64, i64), g: &[(i64, i64)]| RobotTask {
        start: Cell::new(s.0, s.1),
        targets: cells(g),
        guides: vec![None; g.len()],
    };
    let tasks = vec![task((0, 1), &[(10, 1)]), task((5, 1), &[(0, 1)]), task((10, 1), &[(5, 1)]), task((5, 3), &[])];
    let schedules = plan_fleet(&model, &tasks, vec![0, 1, 2, 3], 0.5, &FleetBudget::default(), &Termination::never());
    assert!(schedules.iter().all(|s| s.failure.is_none()));
    assert!(schedules[3].legs.is_empty());
    let trajs: Vec<FleetTrajectory> = schedules
        .iter()
        .enumerate()
        .map(|(r, sch)| {
            let task = if sch.reordered { tasks[r].reversed() } else { tasks[r].clone() };
            let points = flatten(task.start, &sch.legs).iter().map(|w| TimedPoint { t: w.t, p: w.p }).collect();
            FleetTrajectory { robot: r, points }
        })
        .collect();
    let report = check_fleet(&grid, 0.5, 0.5, V_MAX, &trajs, &[]);
    assert!(report.is_valid(), "{:?} {:?}", report.problems, report.conflicts);
}
