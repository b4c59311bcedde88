//! Fleets end to end on random small instances, with the independent continuous-time checker
//! as the oracle, and a success rate: the planner must not give up on easy instances.

use std::sync::Arc;

use multigoal_core::map::collision::CollisionModel;
use multigoal_core::options::{FleetMode, Order, Planner};
use multigoal_core::pipeline::fleet::plan_fleet_tours;
use multigoal_core::problem::{FleetProblem, Starts};
use multigoal_core::settings::{FleetSettings, TourSettings};
use multigoal_core::solution::{Failure, PlanStatus, SegmentStatus, TourPlan};
use multigoal_core::termination::{Stop, Termination};
use multigoal_core::verify::fleet::{check_fleet, FleetTrajectory, TimedPoint};
use multigoal_core::{Cell, OccupancyGrid, Point};

/// Instances drawn per mode on open maps.
const INSTANCES: usize = 100;

/// Fully planned instances required on open maps (spaced robots, roomy free space).
const MIN_SUCCESS_RATE: f64 = 0.95;

/// Instances drawn per mode on cluttered maps (slower: failing searches use their budgets).
const CLUTTERED_INSTANCES: usize = 40;

/// Fully planned instances required on cluttered maps, where some robots may truly be stuck.
const MIN_CLUTTERED_RATE: f64 = 0.8;

/// Blocked cells of an open map (of 14 x 12).
const OPEN: usize = 12;

/// Blocked cells of a cluttered map (of 14 x 12).
const CLUTTERED: usize = 45;

/// The speed limit of the motion model, in cells per time unit.
const V_MAX: f64 = 1.0;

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

/// A map of single blocked cells, none on the two outer rows and columns, so a ring of free
/// space always connects it (few cells: open and roomy).
fn open_map(rng: &mut Rng, width: usize, height: usize, obstacles: usize) -> OccupancyGrid {
    let mut blocked = vec![false; width * height];
    for _ in 0..obstacles {
        let (x, y) = (2 + rng.below(width - 4), 2 + rng.below(height - 4));
        blocked[y * width + x] = true;
    }
    OccupancyGrid::new(width, height, blocked, width * height).expect("a valid map")
}

/// Distinct free goals, at least two cells from each other.
fn goals(rng: &mut Rng, model: &CollisionModel, n: usize) -> Vec<Cell> {
    let grid = model.grid();
    let mut out: Vec<Cell> = Vec::new();
    while out.len() < n {
        let c = Cell::new(rng.below(grid.width()) as i64, rng.below(grid.height()) as i64);
        let far = out.iter().all(|g| (g.x - c.x).abs().max((g.y - c.y).abs()) >= 2);
        if model.is_free_cell(c) && far {
            out.push(c);
        }
    }
    out
}

/// A random instance: 2 to 5 goals, 2 to 4 robots at random spaced starts, a random guide
/// planner. Draws again (deterministically) until the problem is valid (goals connected).
fn instance(seed: u64, mode: FleetMode, obstacles: usize) -> (Arc<OccupancyGrid>, FleetProblem) {
    let mut rng = Rng(seed);
    loop {
        let grid = Arc::new(open_map(&mut rng, 14, 12, obstacles));
        let model = Arc::new(CollisionModel::new(grid.clone(), 0.5).expect("a valid clearance"));
        let n = 2 + rng.below(4);
        let goals = goals(&mut rng, &model, n);
        let robots = 2 + rng.below(3);
        let planner = [Planner::Bnm, Planner::AStar, Planner::Theta][rng.below(3)];
        let tour = TourSettings { order: Order::Best, planner, seed, ..TourSettings::default() };
        let settings = FleetSettings { mode, tour, ..FleetSettings::default() };
        if let Ok(problem) = FleetProblem::new(model, goals, Starts::Random(robots), settings) {
            return (grid, problem);
        }
    }
}

/// The plan's trajectories and the goal visits its segments claim, as the checker takes them.
fn trajectories(plan: &TourPlan) -> (Vec<FleetTrajectory>, Vec<(usize, Point)>) {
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
    (trajs, visits)
}

/// Checks a plan with the independent checker; returns whether every robot was planned.
fn check(grid: &OccupancyGrid, problem: &FleetProblem, plan: &TourPlan, what: &str) -> bool {
    let (trajs, visits) = trajectories(plan);
    let report = check_fleet(grid, problem.model().clearance(), problem.radius(), V_MAX, &trajs, &visits);
    assert!(report.is_valid(), "{what}: {:?} {:?}", report.problems, report.conflicts);
    assert_eq!(plan.robots.len(), problem.starts().len(), "{what}");
    for (r, robot) in plan.robots.iter().enumerate() {
        assert_eq!(robot.start, problem.starts()[r].centre(), "{what}: robot {r} starts elsewhere");
        for s in &robot.segments {
            if s.status == SegmentStatus::Failed {
                assert!(matches!(s.failure, Some(Failure::FleetBlocked { robot, .. }) if robot == r), "{what}");
                assert!(!s.message.is_empty(), "{what}");
            }
        }
    }
    if plan.status != PlanStatus::Ok {
        return false;
    }
    // every goal is visited: by every robot (visit-all) or by some robot (split)
    let n = problem.goals().len();
    let visited = |r: &multigoal_core::solution::RobotPlan| {
        let mut seen = vec![false; n];
        for s in &r.segments {
            if let Some(g) = s.to_goal {
                seen[g] = true;
            }
        }
        seen
    };
    match problem.settings().mode {
        FleetMode::VisitAll => {
            for r in &plan.robots {
                assert!(visited(r).iter().all(|&v| v), "{what}: robot {} misses a goal", r.id);
            }
        }
        FleetMode::Split | FleetMode::Assigned => {
            let mut any = vec![false; n];
            for r in &plan.robots {
                for (g, v) in visited(r).into_iter().enumerate() {
                    any[g] |= v;
                }
            }
            assert!(any.iter().all(|&v| v), "{what}: a goal is not visited");
        }
    }
    true
}

/// Plans `instances` random fleets, checks each; returns how many were fully planned.
fn planned(mode: FleetMode, obstacles: usize, instances: usize) -> usize {
    let mut planned = 0;
    for k in 0..instances {
        let seed = 1000 * (mode as u64 + 1) + 100_000 * obstacles as u64 + k as u64;
        let (grid, problem) = instance(seed, mode, obstacles);
        let plan = plan_fleet_tours(&problem, &Termination::never()).expect("a plan");
        assert_eq!(plan.stopped, None);
        if check(&grid, &problem, &plan, &format!("{mode:?} seed {seed}")) {
            planned += 1;
        }
    }
    planned
}

fn success_rate(mode: FleetMode, obstacles: usize, instances: usize, min_rate: f64) {
    let planned = planned(mode, obstacles, instances);
    let rate = planned as f64 / instances as f64;
    assert!(rate >= min_rate, "{mode:?}: only {planned} of {instances} instances fully planned");
}

#[test]
fn random_visit_all_fleets_are_valid_and_planned() {
    success_rate(FleetMode::VisitAll, OPEN, INSTANCES, MIN_SUCCESS_RATE);
}

#[test]
fn random_split_fleets_are_valid_and_planned() {
    success_rate(FleetMode::Split, OPEN, INSTANCES, MIN_SUCCESS_RATE);
}

#[test]
fn random_cluttered_fleets_are_valid_even_when_partial() {
    for mode in [FleetMode::VisitAll, FleetMode::Split] {
        success_rate(mode, CLUTTERED, CLUTTERED_INSTANCES, MIN_CLUTTERED_RATE);
    }
}

#[test]
fn a_stopped_fleet_keeps_every_robot_at_its_start() {
    for mode in [FleetMode::VisitAll, FleetMode::Split] {
        let (grid, problem) = instance(7, mode, OPEN);
        let plan = plan_fleet_tours(&problem, &Termination::within_seconds(Some(0.0))).expect("a plan");
        assert_eq!(plan.stopped, Some(Stop::TimeLimit));
        assert_ne!(plan.status, PlanStatus::Ok);
        for r in &plan.robots {
            for s in &r.segments {
                // a robot without goals (split) stays where it is: nothing to plan, nothing stopped
                let stays = s.from == s.to && s.to_goal.is_none() && s.status == SegmentStatus::Ok;
                assert!(stays || s.failure == Some(Failure::Stopped(Stop::TimeLimit)), "{mode:?}: {}", s.message);
            }
        }
        let (trajs, visits) = trajectories(&plan);
        assert!(visits.is_empty());
        let report = check_fleet(&grid, problem.model().clearance(), problem.radius(), V_MAX, &trajs, &visits);
        assert!(report.is_valid(), "{:?}", report.problems);
    }
}
