//! The single-robot pipeline: order the goals, plan each segment, enhance, assemble.

use std::time::Instant;

use crate::cell::total;
use crate::error::Result;
use crate::options::{Distance, Order};
use crate::order::geodesic::{geodesic_candidates, GEODESIC_CANDIDATES, GEODESIC_FULL_LIMIT};
use crate::order::local_search::improve_tour_sparse;
use crate::order::{distance_matrix, order_matrix};
use crate::pipeline::segment::plan_segment;
use crate::problem::{PointQuery, TourProblem};
use crate::segment::astar::astar;
use crate::segment::planners::SegmentPlanners;
use crate::settings::LocalSearchSettings;
use crate::solution::{elapsed_ms, stop_of, unvisited_goals, PlanStatus, RobotPlan, Segment, Timings, TourPlan};
use crate::termination::Termination;

/// The share of a time limit that goal distances and ordering may use; the segments get the
/// rest. Half: with a limit, a tour of thousands of goals then has both an order (the best the
/// GA found so far) and paths for the segments planned in the other half.
pub const ORDER_SHARE: f64 = 0.5;

/// Plans a closed tour for one robot that starts at the first goal of the tour, visits every
/// goal once and returns. A segment that cannot be planned is kept with status `failed`; the
/// others stay. When `stop` ends the run, the segments not yet planned fail with that reason
/// and [`TourPlan::stopped`] says why.
///
/// # Errors
/// Settings the ordering refuses (more goals than `exact_limit`).
pub fn plan_tour(problem: &TourProblem, stop: &Termination) -> Result<TourPlan> {
    let t0 = Instant::now();
    let (model, goals, settings) = (problem.model(), problem.goals(), problem.settings());
    let t_distances = Instant::now();
    // under a time limit, distances and ordering leave time for the segments
    let before_segments = stop.share(ORDER_SHARE);
    let (order, distances_ms, order_ms) = if settings.order == Order::Best
        && settings.distance == Distance::Geodesic
        && goals.len() > GEODESIC_FULL_LIMIT
    {
        // large goal sets: geodesic distances to the nearest goals only (order::geodesic)
        let d = geodesic_candidates(model, goals, GEODESIC_CANDIDATES, &before_segments);
        let distances_ms = elapsed_ms(t_distances);
        let t_order = Instant::now();
        let ls = LocalSearchSettings { seed: settings.seed, ..settings.local_search };
        let exact = |a: usize, b: usize| astar(model, goals[a], goals[b]).length;
        let order = improve_tour_sparse(d, &ls, &exact, &before_segments)?;
        (order, distances_ms, elapsed_ms(t_order))
    } else {
        let d = distance_matrix(model, goals, settings.distance, 0, &before_segments);
        let distances_ms = elapsed_ms(t_distances);
        let t_order = Instant::now();
        let order = order_matrix(&d, goals.len(), settings, &before_segments)?;
        (order, distances_ms, elapsed_ms(t_order))
    };
    let mut timings = Timings { distances_ms, order_ms, ..Timings::default() };
    let mut planners = SegmentPlanners::new(model);
    let mut segments = Vec::with_capacity(order.len());
    for (k, &from) in order.iter().enumerate() {
        let to = order[(k + 1) % order.len()];
        segments.push(plan_segment(&mut planners, settings, goals, (from, to), &mut timings, stop));
    }
    let length = total(segments.iter().map(|s| s.length));
    let status = PlanStatus::from_segments(&segments);
    let robot = RobotPlan {
        id: 0,
        start: goals[order[0]].centre(),
        tour: order,
        segments,
        length,
        trajectory: None,
        reordered: false,
    };
    timings.total_ms = elapsed_ms(t0);
    let stopped = stop_of(&robot.segments);
    let robots = vec![robot];
    let unvisited = unvisited_goals(goals.len(), &robots);
    Ok(TourPlan { status, goals: goals.to_vec(), robots, length, timings, stopped, unvisited, handed_over: vec![] })
}

/// The path of a point-to-point query (planner, fallback, enhancement), as one segment.
pub fn find_path(query: &PointQuery, stop: &Termination) -> Segment {
    let (a, b) = query.ends();
    let mut planners = SegmentPlanners::new(query.model());
    let mut timings = Timings::default();
    let mut segment = plan_segment(&mut planners, query.settings(), &[a, b], (0, 1), &mut timings, stop);
    segment.to_goal = None;
    segment
}
