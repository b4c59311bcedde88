//! A fleet plan: order or allocate the goals, time the robots in space-time, enhance, assemble.

use std::time::Instant;

use crate::cell::{polyline_length, total, Cell, Point};
use crate::error::Result;
use crate::fleet::enhance::enhance_leg;
use crate::fleet::prioritized::{flatten, plan_fleet, RobotTask, Schedule};
use crate::fleet::reactive::plan_reactive;
use crate::fleet::reservations::{Reservations, Waypoint};
use crate::map::collision::CollisionModel;
use crate::options::{Enhance, FleetMethod, FleetMode, Order, Planner};
use crate::order::allocate::{allocate, AllocateSettings};
use crate::order::{distance_matrix, order_matrix};
use crate::pipeline::tour::ORDER_SHARE;
use crate::problem::FleetProblem;
use crate::segment::planners::SegmentPlanners;
use crate::settings::{FleetBudget, FleetSettings, TourSettings};
use crate::solution::{
    elapsed_ms, stop_of, unvisited_goals, PlanStatus, RobotPlan, Segment, SegmentStatus, Timings, TourPlan,
};
use crate::termination::Termination;

/// The goal routes of every robot (goal indices in visiting order).
fn routes(problem: &FleetProblem, d: &[f64], stop: &Termination) -> Result<Vec<Vec<usize>>> {
    let (goals, starts, settings) = (problem.goals(), problem.starts(), problem.settings());
    let (m, n) = (starts.len(), goals.len());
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
        FleetMode::Split => allocate_among(d, settings, (m, n), &(0..m).collect::<Vec<_>>(), stop),
    }
}

/// The split allocation of all goals among the robots `keep` (the others get no goals), over
/// the (m + n) x (m + n) matrix `d` of starts then goals.
fn allocate_among(
    d: &[f64],
    settings: &FleetSettings,
    (m, n): (usize, usize),
    keep: &[usize],
    stop: &Termination,
) -> Result<Vec<Vec<usize>>> {
    let alloc = AllocateSettings {
        objective: settings.objective,
        open: settings.open,
        seed: settings.tour.seed,
        ..AllocateSettings::default()
    };
    let nodes: Vec<usize> = keep.iter().copied().chain(m..m + n).collect();
    let k = nodes.len();
    let sub: Vec<f64> = nodes.iter().flat_map(|&a| nodes.iter().map(move |&b| d[a * (m + n) + b])).collect();
    let kept = allocate(&sub, keep.len(), n, &alloc, stop)?.routes;
    debug_assert_eq!(k, keep.len() + n);
    let mut out = vec![Vec::new(); m];
    for (route, &robot) in kept.into_iter().zip(keep) {
        out[robot] = route;
    }
    Ok(out)
}

/// Times a fleet on `routes`: the tasks (with guide paths in visit-all) and their schedules. A
/// robot the planner re-ordered runs its closed tour the other way round: its task and route
/// are reversed to match.
fn time_fleet(
    problem: &FleetProblem,
    planners: &mut SegmentPlanners<'_>,
    mut routes: Vec<Vec<usize>>,
    stop: &Termination,
) -> Timed {
    let (model, goals, starts, settings) = (problem.model(), problem.goals(), problem.starts(), problem.settings());
    let mut tasks: Vec<RobotTask> =
        starts.iter().zip(&routes).map(|(&s, r)| task_of(model, planners, settings, s, r, goals, stop)).collect();
    let mut order: Vec<usize> = (0..starts.len()).collect();
    order.sort_by_key(|&r| std::cmp::Reverse(tasks[r].targets.len()));
    let schedules = match settings.method {
        FleetMethod::Planned => {
            // orders that promise a sequence of their own (given, nearest) are never reversed
            let reorder = !matches!(settings.tour.order, Order::Given | Order::Nearest);
            plan_fleet(model, &tasks, order, problem.radius(), &FleetBudget { reorder, ..settings.budget }, stop)
        }
        FleetMethod::Reactive => plan_reactive(model, &tasks, &order, problem.radius(), settings.tour.potential, stop),
    };
    for (r, s) in schedules.iter().enumerate() {
        if s.reordered {
            tasks[r] = tasks[r].reversed();
            routes[r].reverse();
        }
    }
    Timed { routes, tasks, schedules }
}

/// A timed fleet: each robot's goal route, its task and its schedule.
struct Timed {
    routes: Vec<Vec<usize>>,
    tasks: Vec<RobotTask>,
    schedules: Vec<Schedule>,
}

impl Timed {
    /// Goals of robots that could not be planned (they stay at their starts).
    fn unplanned_goals(&self) -> usize {
        (0..self.routes.len()).filter(|&r| self.schedules[r].failure.is_some()).map(|r| self.routes[r].len()).sum()
    }
}

/// How many times the goals of robots that could not be planned are handed to the others:
/// each round removes at least one robot, and few rounds settle what the first ones do not.
const MAX_REALLOCATIONS: usize = 4;

/// Split mode keeps every goal: the goals of robots that could not be planned are allocated
/// among the others and the fleet is timed again, while time remains and robots are left.
/// Returns the timed fleet kept and the robots whose goals went to others.
fn reallocate(
    problem: &FleetProblem,
    planners: &mut SegmentPlanners<'_>,
    d: &[f64],
    first: Timed,
    stop: &Termination,
) -> Result<(Timed, Vec<usize>)> {
    let (m, n) = (problem.starts().len(), problem.goals().len());
    let mut timed = first;
    let mut handed_over: Vec<usize> = Vec::new();
    for _ in 0..MAX_REALLOCATIONS {
        let failed: Vec<usize> =
            (0..m).filter(|&r| timed.schedules[r].failure.is_some() && !timed.routes[r].is_empty()).collect();
        if failed.is_empty() || stop.stopped() {
            break;
        }
        let mut out: Vec<usize> = handed_over.iter().chain(&failed).copied().collect();
        out.sort_unstable();
        out.dedup();
        let keep: Vec<usize> = (0..m).filter(|r| !out.contains(r)).collect();
        if keep.is_empty() {
            break;
        }
        let routes = allocate_among(d, problem.settings(), (m, n), &keep, stop)?;
        let next = time_fleet(problem, planners, routes, stop);
        // keep the new plan only when it leaves fewer goals unvisited
        if next.unplanned_goals() >= timed.unplanned_goals() {
            break;
        }
        (timed, handed_over) = (next, out);
    }
    Ok((timed, handed_over))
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
        // the reactive method steps with the BNM itself and follows no guide
        let guide = (settings.mode == FleetMode::VisitAll && settings.method == FleetMethod::Planned && at != to)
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
        Planner::Jps => Planner::Jps,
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
    let before_timing = stop.share(ORDER_SHARE);
    let nodes: Vec<Cell> = starts.iter().chain(goals).copied().collect();
    // no route goes from one start to another
    let d = distance_matrix(model, &nodes, settings.tour.distance, starts.len(), &before_timing);
    let routes = routes(problem, &d, &before_timing)?;
    let order_ms = elapsed_ms(t_order);
    let t_paths = Instant::now();
    let mut planners = SegmentPlanners::new(model);
    let timed = time_fleet(problem, &mut planners, routes, stop);
    let (timed, handed_over) = if settings.mode == FleetMode::Split {
        reallocate(problem, &mut planners, &d, timed, stop)?
    } else {
        (timed, Vec::new())
    };
    let Timed { routes, tasks, schedules } = timed;
    let label = match settings.method {
        FleetMethod::Planned => "guided",
        FleetMethod::Reactive => "reactive",
    };
    let paths_ms = elapsed_ms(t_paths);
    let t_enh = Instant::now();
    // timed PEM for both methods: it keeps every waypoint time and takes a shortcut only if it
    // keeps clear of obstacles and of every other robot's final trajectory
    let enhanced = if settings.tour.enhance == Enhance::None {
        schedules.iter().map(|s| s.legs.clone()).collect()
    } else {
        enhance_all(model, &tasks, &schedules, radius, stop)
    };
    let enhance_ms = elapsed_ms(t_enh);
    let robots: Vec<RobotPlan> =
        (0..starts.len()).map(|r| robot_plan(r, &tasks[r], &routes[r], &schedules[r], &enhanced[r], label)).collect();
    let segments: Vec<&Segment> = robots.iter().flat_map(|r| &r.segments).collect();
    let status = PlanStatus::from_segments(segments);
    let length = total(robots.iter().map(|r| r.length));
    let timings = Timings { distances_ms: 0.0, order_ms, paths_ms, enhance_ms, total_ms: elapsed_ms(t0) };
    let stopped = stop_of(robots.iter().flat_map(|r| &r.segments));
    let unvisited = unvisited_goals(goals.len(), &robots);
    let status = if status == PlanStatus::Ok && !unvisited.is_empty() { PlanStatus::Partial } else { status };
    Ok(TourPlan { status, goals: goals.to_vec(), robots, length, timings, stopped, unvisited, handed_over })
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

/// `label` names the planner of a leg whose schedule says it was guided (planned: its guide
/// was followed; reactive: every leg).
fn robot_plan(
    id: usize,
    task: &RobotTask,
    route: &[usize],
    schedule: &Schedule,
    legs: &[Vec<Waypoint>],
    label: &str,
) -> RobotPlan {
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
                seg.planner = label.to_string();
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
    RobotPlan {
        id,
        start: task.start.centre(),
        tour: route.to_vec(),
        segments,
        length,
        trajectory: Some(trajectory),
        reordered: schedule.reordered,
    }
}
