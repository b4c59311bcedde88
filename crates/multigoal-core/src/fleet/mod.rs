//! Fleets: several robots planned together, never closer than twice their radius.
//!
//! Motion model: robots are disks of radius `r` moving along their polylines at speed at most 1
//! cell per time unit (a straight cell move takes 1, a diagonal sqrt 2), or waiting; a robot
//! that has finished stays parked at its last position. Two modes:
//!
//! * `visit-all` (the paper): every robot visits every goal once, in its own tour from its
//!   start (the tour's order and distances as for one robot), and returns. Each leg first
//!   follows the robot's segment path (the BNM path by default), waiting or backing up when
//!   another robot is in the way; when that does not resolve it, the leg is re-planned in
//!   space-time on the whole grid (yielding, side-stepping).
//! * `split`: the goals are allocated among the robots (min-makespan or min-sum), each robot's
//!   tour from its start and back (or open, ending at its last goal), planned in space-time.
//!
//! Then PEM that keeps every arrival time (see [`enhance`]). Every plan is meant to pass the
//! independent checker `verify_fleet`; robots that cannot be planned stay at their starts and
//! are reported.

pub mod enhance;
pub mod joint;
pub mod prioritized;
pub mod reservations;
pub mod spacetime;
pub mod spacing;

use std::collections::HashSet;
use std::time::Instant;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::collision::CollisionModel;
use crate::error::{PlanError, PointProblem, Result};
use crate::goals::{point_problem, validate_goals, MAX_GOALS};
use crate::grid::{polyline_length, total, Cell, Point};
use crate::ordering::{distance_matrix, order_matrix};
use crate::pipeline::{ms, Enhance, Planner, TourSettings};
use crate::search::components::{components, NOT_FREE};
use crate::segment::SegmentPlanners;
use crate::solution::{PlanStatus, RobotPlan, Segment, SegmentStatus, Timings, TourPlan};
use crate::tour::allocate::{allocate, AllocateSettings, Objective};
use prioritized::{flatten, plan_fleet, FleetBudget, RobotTask, Schedule};
use reservations::{Reservations, Waypoint};
use spacing::StartSpacing;

/// How the goals are shared.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FleetMode {
    /// Every robot visits every goal (the paper).
    VisitAll,
    /// Every goal is visited by one robot.
    Split,
}

impl FleetMode {
    /// Parses `visit-all` or `split`.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for another name.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "visit-all" => Ok(Self::VisitAll),
            "split" => Ok(Self::Split),
            _ => Err(PlanError::InvalidParameter {
                name: "mode",
                message: format!("unknown value {name:?} (choose from visit-all, split)"),
            }),
        }
    }
}

/// Settings of a fleet plan.
#[derive(Debug, Clone, Copy)]
pub struct FleetSettings {
    /// Mode.
    pub mode: FleetMode,
    /// Allocation objective (split).
    pub objective: Objective,
    /// Open tours end at the last goal instead of returning to the start.
    pub open: bool,
    /// Robot radius in cells.
    pub radius: f64,
    /// Ordering, segment planner (the guide paths of visit-all), enhancement, seed.
    pub tour: TourSettings,
    /// Search budgets.
    pub budget: FleetBudget,
}

/// Checks the starts: free at the clearance, in the goals' component, pairwise at least 2 r apart.
///
/// # Errors
/// [`PlanError::InvalidPoint`] naming the start.
pub fn validate_starts(model: &CollisionModel, starts: &[Cell], goals: &[Cell], radius: f64) -> Result<()> {
    let (label, _) = components(model);
    let grid = model.grid();
    let mut spacing = StartSpacing::new(radius);
    for (i, &s) in starts.iter().enumerate() {
        if let Some(problem) = point_problem(model, s) {
            return Err(PlanError::InvalidPoint { role: "start", cell: s, problem });
        }
        if let Some(&g) = goals.first() {
            if label[grid.index(s)] != label[grid.index(g)] {
                return Err(PlanError::InvalidPoint {
                    role: "start",
                    cell: s,
                    problem: PointProblem::Unreachable { from: vec![0] },
                });
            }
        }
        if let Some(o) = spacing.conflict(s) {
            let j = starts[..i].iter().position(|&p| p == o).unwrap_or(0);
            return Err(PlanError::InvalidParameter {
                name: "starts",
                message: format!(
                    "robots {j} and {i} start at ({}, {}) and ({}, {}), closer than twice the robot radius {radius}",
                    o.x, o.y, s.x, s.y
                ),
            });
        }
        spacing.insert(s);
    }
    Ok(())
}

/// Default starts: `m` distinct free cells of the goals' component, no goal among them,
/// pairwise at least 2 r apart, drawn with the seed.
///
/// # Errors
/// Invalid goals (as [`validate_goals`]); [`PlanError::NotEnoughFreeCells`] for more robots
/// than free cells; [`PlanError::InvalidParameter`] if they cannot be spaced.
pub fn default_starts(model: &CollisionModel, goals: &[Cell], m: usize, radius: f64, seed: u64) -> Result<Vec<Cell>> {
    // the starts are drawn in the goals' region: the goals must be valid first
    validate_goals(model, goals, 1)?;
    let grid = model.grid();
    let (label, _) = components(model);
    let home = goals.first().map_or(NOT_FREE, |&g| label[grid.index(g)]);
    let goal_cells: HashSet<Cell> = goals.iter().copied().collect();
    let mut cells: Vec<usize> = (0..grid.cell_count())
        .filter(|&i| label[i] != NOT_FREE && label[i] == home && !goal_cells.contains(&grid.cell(i)))
        .collect();
    let available = cells.len();
    // each start takes a cell of its own: refuse an impossible count before any drawing
    if m > available {
        return Err(PlanError::NotEnoughFreeCells { what: "robot starts", requested: m, available });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_57a7);
    let mut out: Vec<Cell> = Vec::with_capacity(m);
    let mut spacing = StartSpacing::new(radius);
    while out.len() < m && !cells.is_empty() {
        let k = rng.random_range(0..cells.len());
        let c = grid.cell(cells.swap_remove(k));
        if spacing.conflict(c).is_none() {
            spacing.insert(c);
            out.push(c);
        }
    }
    if out.len() < m {
        return Err(PlanError::InvalidParameter {
            name: "robots",
            message: format!(
                "{m} (only {} robot starts fit pairwise 2 x robot radius = {} cells apart in the free region of {available} cells; give fewer robots, a smaller robot radius, or the starts)",
                out.len(),
                2.0 * radius
            ),
        });
    }
    Ok(out)
}

/// The goal routes of every robot (goal indices in visiting order).
fn routes(
    model: &CollisionModel,
    goals: &[Cell],
    starts: &[Cell],
    settings: &FleetSettings,
) -> Result<Vec<Vec<usize>>> {
    let (m, n) = (starts.len(), goals.len());
    let nodes: Vec<Cell> = starts.iter().chain(goals).copied().collect();
    let d = distance_matrix(model, &nodes, settings.tour.distance);
    match settings.mode {
        FleetMode::VisitAll => (0..m)
            .map(|r| {
                let idx: Vec<usize> = std::iter::once(r).chain(m..m + n).collect();
                let sub: Vec<f64> = idx
                    .iter()
                    .flat_map(|&a| idx.iter().map(move |&b| (a, b)))
                    .map(|(a, b)| d[a * (m + n) + b])
                    .collect();
                let tour = order_matrix(
                    &sub,
                    n + 1,
                    &TourSettings { seed: settings.tour.seed.wrapping_add(r as u64), ..settings.tour },
                )?;
                Ok(tour[1..].iter().map(|&k| k - 1).collect())
            })
            .collect(),
        FleetMode::Split => {
            let alloc = AllocateSettings {
                objective: settings.objective,
                open: settings.open,
                seed: settings.tour.seed,
                ..AllocateSettings::default()
            };
            Ok(allocate(&d, m, n, &alloc)?.routes)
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
) -> RobotTask {
    let mut targets: Vec<Cell> = route.iter().map(|&g| goals[g]).collect();
    if !settings.open || settings.mode == FleetMode::VisitAll {
        targets.push(start);
    }
    let mut guides = Vec::with_capacity(targets.len());
    let mut at = start;
    for &to in &targets {
        let guide = (settings.mode == FleetMode::VisitAll && at != to)
            .then(|| guide_path(model, planners, settings, at, to))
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
) -> Option<Vec<Cell>> {
    let planner = match settings.tour.planner {
        Planner::Bnm => Planner::Bnm,
        Planner::AStar | Planner::Theta | Planner::Exact => Planner::AStar,
    };
    let raw = planners.run(planner, &settings.tour, a, b).ok()?;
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
            crate::collision::DIRECTIONS
                .iter()
                .position(|&d| d == (dx, dy))
                .is_some_and(|k| model.can_move(grid.index(w[0]), k))
        })
}

/// Plans a fleet through `goals` from `starts`.
///
/// # Errors
/// Invalid goals, starts or settings.
pub fn plan_fleet_tours(
    model: &CollisionModel,
    goals: &[Cell],
    starts: &[Cell],
    settings: &FleetSettings,
) -> Result<TourPlan> {
    let t0 = Instant::now();
    if starts.is_empty() {
        return Err(PlanError::InvalidParameter {
            name: "robots",
            message: "a fleet needs at least one robot".to_string(),
        });
    }
    validate_goals(model, goals, 1)?;
    if starts.len() + goals.len() > MAX_GOALS {
        // starts and goals share one distance matrix
        return Err(PlanError::InvalidParameter {
            name: "robots",
            message: format!("{} robots and {} goals exceed the limit of {MAX_GOALS} starts and goals together (one distance matrix holds them all)", starts.len(), goals.len()),
        });
    }
    validate_starts(model, starts, goals, settings.radius)?;
    let t_order = Instant::now();
    let routes = routes(model, goals, starts, settings)?;
    let order_ms = ms(t_order);
    let t_paths = Instant::now();
    let mut planners = SegmentPlanners::new(model);
    let tasks: Vec<RobotTask> =
        starts.iter().zip(&routes).map(|(&s, r)| task_of(model, &mut planners, settings, s, r, goals)).collect();
    let mut order: Vec<usize> = (0..starts.len()).collect();
    order.sort_by_key(|&r| std::cmp::Reverse(tasks[r].targets.len()));
    let schedules = plan_fleet(model, &tasks, order, settings.radius, &settings.budget);
    let paths_ms = ms(t_paths);
    let t_enh = Instant::now();
    let enhanced = if settings.tour.enhance == Enhance::None {
        schedules.iter().map(|s| s.legs.clone()).collect()
    } else {
        enhance_all(model, &tasks, &schedules, settings.radius)
    };
    let enhance_ms = ms(t_enh);
    let robots: Vec<RobotPlan> =
        (0..starts.len()).map(|r| robot_plan(r, &tasks[r], &routes[r], &schedules[r], &enhanced[r])).collect();
    let segments: Vec<&Segment> = robots.iter().flat_map(|r| &r.segments).collect();
    let status = PlanStatus::from_segments(segments);
    let length = total(robots.iter().map(|r| r.length));
    let timings = Timings { distances_ms: 0.0, order_ms, paths_ms, enhance_ms, total_ms: ms(t0) };
    Ok(TourPlan { status, goals: goals.to_vec(), robots, length, timings })
}

/// Timing-preserving PEM over every robot, each against the final trajectories of the others.
fn enhance_all(
    model: &CollisionModel,
    tasks: &[RobotTask],
    schedules: &[Schedule],
    radius: f64,
) -> Vec<Vec<Vec<Waypoint>>> {
    let mut res = Reservations::new(model.grid(), radius);
    for (r, s) in schedules.iter().enumerate() {
        res.add(r, flatten(tasks[r].start, &s.legs));
    }
    let mut out = Vec::with_capacity(schedules.len());
    for (r, s) in schedules.iter().enumerate() {
        let legs: Vec<Vec<Waypoint>> = s.legs.iter().map(|leg| enhance::enhance_leg(model, &res, r, leg)).collect();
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
            initial_path: None,
            path: vec![],
            length: 0.0,
            optimal_length: None,
        };
        if let Some(why) = &schedule.failure {
            seg.status = SegmentStatus::Failed;
            seg.message.clone_from(why);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::OccupancyGrid;
    use std::sync::Arc;

    fn open_model(side: usize) -> CollisionModel {
        let grid = OccupancyGrid::new(side, side, vec![false; side * side], side * side).unwrap();
        CollisionModel::new(Arc::new(grid), 0.5).unwrap()
    }

    /// More robots than cells is refused before any start is drawn (it used to take minutes
    /// on a 512x512 map, quadratic in the map).
    #[test]
    fn an_impossible_robot_count_is_refused_at_once() {
        let model = open_model(512);
        let goals = [Cell::new(0, 0), Cell::new(10, 10)];
        let err = default_starts(&model, &goals, 1_000_000, 0.5, 1).unwrap_err();
        assert!(
            matches!(err, PlanError::NotEnoughFreeCells { requested: 1_000_000, available, .. } if available == 512 * 512 - 2),
            "{err}"
        );
    }

    /// Filling a map with starts is linear: every free cell but the goals gets one.
    #[test]
    fn starts_fill_every_free_cell_when_asked() {
        let model = open_model(128);
        let goals = [Cell::new(0, 0), Cell::new(10, 10)];
        let starts = default_starts(&model, &goals, 128 * 128 - 2, 0.5, 7).unwrap();
        let distinct: HashSet<Cell> = starts.iter().copied().collect();
        assert_eq!(distinct.len(), 128 * 128 - 2);
        assert!(!goals.iter().any(|g| distinct.contains(g)));
        validate_starts(&model, &starts, &goals, 0.5).unwrap();
    }

    #[test]
    fn robots_and_goals_share_the_matrix_limit() {
        let model = open_model(160);
        let goals = [Cell::new(0, 0), Cell::new(10, 10)];
        let starts = default_starts(&model, &goals, MAX_GOALS - 1, 0.5, 1).unwrap();
        let settings = FleetSettings {
            mode: FleetMode::Split,
            objective: Objective::Makespan,
            open: false,
            radius: 0.5,
            tour: TourSettings::default(),
            budget: FleetBudget::default(),
        };
        let err = plan_fleet_tours(&model, &goals, &starts, &settings).unwrap_err();
        assert!(matches!(err, PlanError::InvalidParameter { name: "robots", .. }), "{err}");
    }

    #[test]
    fn starts_keep_twice_the_radius() {
        let model = open_model(40);
        let goals = [Cell::new(0, 0), Cell::new(10, 10)];
        let starts = default_starts(&model, &goals, 30, 1.5, 3).unwrap();
        for (i, a) in starts.iter().enumerate() {
            for b in &starts[..i] {
                assert!(a.centre().distance(b.centre()) >= 3.0 - 1e-9);
            }
        }
        let err = default_starts(&model, &goals, 400, 1.5, 3).unwrap_err();
        assert!(err.to_string().contains("robot starts fit pairwise 2 x robot radius = 3 cells apart"), "{err}");
        let close = [Cell::new(20, 20), Cell::new(22, 20)];
        assert!(validate_starts(&model, &close, &goals, 1.5).is_err());
    }
}
