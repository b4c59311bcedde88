//! A fleet plan: order or allocate the goals, time the robots in space-time, enhance, assemble.

use std::time::Instant;

use crate::cell::{polyline_length, total, Cell, Point};
use crate::error::Result;
use crate::fleet::enhance::enhance_leg;
use crate::fleet::prioritized::{flatten, plan_fleet, RobotTask, Schedule};
use crate::fleet::reservations::{Reservations, Waypoint};
use crate::map::collision::CollisionModel;
use crate::options::{Enhance, FleetMode, Order, Planner};
use crate::order::allocate::{allocate, AllocateSettings};
use crate::order::{distance_matrix, order_matrix};
use crate::pipeline::tour::ORDER_SHARE;
use crate::problem::FleetProblem;
use crate::segment::planners::SegmentPlanners;
use crate::settings::{FleetBudget, FleetSettings, TourSettings};
use crate::solution::{elapsed_ms, stop_of, PlanStatus, RobotPlan, Segment, SegmentStatus, Timings, TourPlan};
use crate::termination::Termination;

/// The goal routes of every robot (goal indices in visiting order).
fn routes(problem: &FleetProblem, stop: &Termination) -> Result<Vec<Vec<usize>>> {
    let (model, goals, starts, settings) = (problem.model(), problem.goals(), problem.starts(), problem.settings());
    let (m, n) = (starts.len(), goals.len());
    let nodes: Vec<Cell> = starts.iter().chain(goals).copied().collect();
    let d = distance_matrix(model, &nodes, settings.tour.distance, stop);
    let d = &d;
    // robot r's tour over its start and `own` goals, ordered like a single tour from the start
    let tour_of = &|r: usize, own: &[usize]| -> Result<Vec<usize>> {
        if own.len() < 2 || settings.tour.order == Order::Given {
            return Ok(own.to_vec());
        }
        let idx: Vec<usize> = std::iter::once(r).chain(own.iter().map(|&g| m + g)).collect();
        let sub: Vec<f64> = idx.iter().flat_map(|&a| idx.iter().map(move |&b| d[a * (m + n) + b])).collect();
        // each robot's ordering gets an equal part of what is left for ordering
        let tour = order_matrix(
            &sub,
            own.len() + 1,
            &TourSettings { seed: settings.tour.seed.wrapping_add(r as u64), ..settings.tour },
            &stop.share(1.0 / (m - r) as f64),
        )?;
        Ok(tour[1..].iter().map(|&k| own[k - 1]).collect())
    };
    match settings.mode {
        FleetMode::VisitAll => (0..m).map(|r| tour_of(r, &(0..n).collect::<Vec<_>>())).collect(),
        FleetMode::Assigned => {
            let assigned = problem.assigned_routes().unwrap_or_default();
            assigned.iter().enumerate().map(|(r, own)| tour_of(r, own)).collect()
        }
        FleetMode::Split => {
            let alloc = AllocateSettings {
                objective: settings.objective,
                open: settings.open,
                seed: settings.tour.seed,
                ..AllocateSettings::default()
            };
            Ok(allocate(d, m, n, &alloc, stop)?.routes)
        }
    }
}

fn task_of(
    model: &CollisionModel,
    planners: &mut SegmentPlanners<'_>,
    settings: &FleetSettings,
    start: Cell,
    route: &[usize],
    goals: &[Cell],
    stop: &Termination,
) -> RobotTask {
    let mut targets: Vec<Cell> = route.iter().map(|&g| goals[g]).collect();
    if !settings.open || settings.mode == FleetMode::VisitAll {
        targets.push(start);
    }
    let mut guides = Vec::with_capacity(targets.len());
    let mut at = start;
    for &to in &targets {
        let guide = (settings.mode == FleetMode::VisitAll && at != to)
            .then(|| guide_path(model, planners, settings, at, to, stop))
            .flatten();
        guides.push(guide);
        at = to;
    }
    RobotTask { start, targets, guides }
}

/// The cell path a visit-all leg follows: the segment planner's path when it is one (BNM,
/// A*); any-angle planners (Theta*, exact) bend between cell corners, so their grid
/// counterpart, the A* path, is followed instead. A guide is followed without further
/// collision tests, so only a chain of free unit moves of the model is accepted.
fn guide_path(
    model: &CollisionModel,
    planners: &mut SegmentPlanners<'_>,
    settings: &FleetSettings,
    a: Cell,
    b: Cell,
    stop: &Termination,
) -> Option<Vec<Cell>> {
    let planner = match settings.tour.planner {
        Planner::Bnm => Planner::Bnm,
        Planner::AStar | Planner::Theta | Planner::Exact => Planner::AStar,
    };
    let raw = planners.run(planner, &settings.tour, a, b, stop).ok()?;
    let cells: Vec<Cell> = raw.points.iter().map(|p| Cell::new(p.x.round() as i64, p.y.round() as i64)).collect();
    let on_cells = raw.points.iter().zip(&cells).all(|(p, c)| p.x == c.x as f64 && p.y == c.y as f64);
    (on_cells && is_move_chain(model, &cells)).then_some(cells)
}

/// Whether consecutive cells are joined by free unit moves of the model.
fn is_move_chain(model: &CollisionModel, cells: &[Cell]) -> bool {
    let grid = model.grid();
    cells.iter().all(|&c| model.is_free_cell(c))
        && cells.windows(2).all(|w| {
            let (dx, dy) = (w[1].x - w[0].x, w[1].y - w[0].y);
            crate::map::collision::DIRECTIONS
                .iter()
                .position(|&d| d == (dx, dy))
                .is_some_and(|k| model.can_move(grid.index(w[0]), k))
        })
}

/// Plans a fleet (see [`crate::fleet`] for the motion model). Robots that cannot be planned
/// stay at their starts and are reported; the others are kept.
///
/// # Errors
/// Settings the ordering or allocation refuses.
pub fn plan_fleet_tours(problem: &FleetProblem, stop: &Termination) -> Result<TourPlan> {
    let t0 = Instant::now();
    let (model, goals, starts, settings) = (problem.model(), problem.goals(), problem.starts(), problem.settings());
    let radius = problem.radius();
    let t_order = Instant::now();
    let routes = routes(problem, &stop.share(ORDER_SHARE))?;
    let order_ms = elapsed_ms(t_order);
    let t_paths = Instant::now();
    let mut planners = SegmentPlanners::new(model);
    let mut tasks: Vec<RobotTask> =
        starts.iter().zip(&routes).map(|(&s, r)| task_of(model, &mut planners, settings, s, r, goals, stop)).collect();
    let mut order: Vec<usize> = (0..starts.len()).collect();
    order.sort_by_key(|&r| std::cmp::Reverse(tasks[r].targets.len()));
    // orders that promise a sequence of their own (given, nearest) are never reversed
    let budget =
        FleetBudget { reorder: !matches!(settings.tour.order, Order::Given | Order::Nearest), ..settings.budget };
    let schedules = plan_fleet(model, &tasks, order, radius, &budget, stop);
    let mut routes = routes;
    for (r, s) in schedules.iter().enumerate() {
        // a reordered robot runs its closed tour the other way round
        if s.reordered {
            tasks[r] = tasks[r].reversed();
            routes[r].reverse();
        }
    }
    let paths_ms = elapsed_ms(t_paths);
    let t_enh = Instant::now();
    let enhanced = if settings.tour.enhance == Enhance::None {
        schedules.iter().map(|s| s.legs.clone()).collect()
    } else {
        enhance_all(model, &tasks, &schedules, radius, stop)
    };
    let enhance_ms = elapsed_ms(t_enh);
    let robots: Vec<RobotPlan> =
        (0..starts.len()).map(|r| robot_plan(r, &tasks[r], &routes[r], &schedules[r], &enhanced[r])).collect();
    let segments: Vec<&Segment> = robots.iter().flat_map(|r| &r.segments).collect();
    let status = PlanStatus::from_segments(segments);
    let length = total(robots.iter().map(|r| r.length));
    let timings = Timings { distances_ms: 0.0, order_ms, paths_ms, enhance_ms, total_ms: elapsed_ms(t0) };
    let stopped = stop_of(robots.iter().flat_map(|r| &r.segments));
    Ok(TourPlan { status, goals: goals.to_vec(), robots, length, timings, stopped })
}

/// Timing-preserving PEM over every robot, each against the final trajectories of the others.
fn enhance_all(
    model: &CollisionModel,
    tasks: &[RobotTask],
    schedules: &[Schedule],
    radius: f64,
    stop: &Termination,
) -> Vec<Vec<Vec<Waypoint>>> {
    let mut res = Reservations::new(model.grid(), radius);
    for (r, s) in schedules.iter().enumerate() {
        res.add(r, flatten(tasks[r].start, &s.legs));
    }
    let mut out = Vec::with_capacity(schedules.len());
    for (r, s) in schedules.iter().enumerate() {
        let legs: Vec<Vec<Waypoint>> = s.legs.iter().map(|leg| enhance_leg(model, &res, r, leg, stop)).collect();
        res.replace(r, flatten(tasks[r].start, &legs));
        out.push(legs);
    }
    out
}

fn spatial(points: &[Waypoint]) -> Vec<Point> {
    let mut out: Vec<Point> = Vec::with_capacity(points.len());
    for w in points {
        if out.last() != Some(&w.p) {
            out.push(w.p);
        }
    }
    out
}

fn robot_plan(id: usize, task: &RobotTask, route: &[usize], schedule: &Schedule, legs: &[Vec<Waypoint>]) -> RobotPlan {
    let mut segments = Vec::with_capacity(task.targets.len());
    let mut from = task.start;
    for (k, &to) in task.targets.iter().enumerate() {
        let to_goal = route.get(k).copied();
        let mut seg = Segment {
            from: from.centre(),
            to: to.centre(),
            to_goal,
            planner: "spacetime".to_string(),
            status: SegmentStatus::Ok,
            message: String::new(),
            failure: None,
            initial_path: None,
            path: vec![],
            length: 0.0,
            optimal_length: None,
        };
        if let Some(why) = &schedule.failure {
            seg.status = SegmentStatus::Failed;
            seg.message = why.to_string();
            seg.failure = Some(why.clone());
        } else {
            if schedule.guided.get(k) == Some(&true) {
                seg.planner = "guided".to_string();
            }
            seg.initial_path = Some(spatial(&schedule.legs[k]));
            seg.path = spatial(&legs[k]);
            seg.length = polyline_length(&seg.path);
        }
        segments.push(seg);
        from = to;
    }
    let done: &[Vec<Waypoint>] = if schedule.failure.is_some() { &[] } else { legs };
    let trajectory = flatten(task.start, done).iter().map(|w| (w.t, w.p)).collect();
    let length = total(segments.iter().map(|s| s.length));
    RobotPlan { id, start: task.start.centre(), tour: route.to_vec(), segments, length, trajectory: Some(trajectory) }
}
