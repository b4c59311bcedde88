//! The single-robot pipeline: order the goals, plan each segment, enhance, assemble.

use std::sync::{Arc, Mutex};
use std::time::Instant;

use crate::cell::total;
use crate::error::Result;
use crate::map::collision::CollisionModel;
use crate::options::{Distance, Order};
use crate::order::geodesic::{geodesic_candidates, GEODESIC_CANDIDATES, GEODESIC_FULL_LIMIT};
use crate::order::local_search::improve_tour_sparse;
use crate::order::{distance_matrix, order_matrix};
use crate::pipeline::segment::plan_segment;
use crate::problem::{PointQuery, TourProblem};
use crate::segment::astar::astar;
use crate::segment::planners::{PlannerState, SegmentPlanners};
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
    find_path_with(SegmentPlanners::new(query.model()), query, stop).0
}

fn find_path_with<'m>(
    mut planners: SegmentPlanners<'m>,
    query: &PointQuery,
    stop: &Termination,
) -> (Segment, SegmentPlanners<'m>) {
    let (a, b) = query.ends();
    let mut timings = Timings::default();
    let mut segment = plan_segment(&mut planners, query.settings(), &[a, b], (0, 1), &mut timings, stop);
    segment.to_goal = None;
    (segment, planners)
}

/// Point queries over one model that reuse the planners' search state from query to query: a
/// search state is sized to the whole grid (and JPS fills jump tables as it goes), which costs
/// more than a short query itself. Safe to share between threads; each query takes an idle
/// state (or makes one) and gives it back, and at most one state per core is kept.
pub struct PlannerPool {
    model: Arc<CollisionModel>,
    idle: Mutex<Vec<PlannerState>>,
    keep: usize,
}

impl PlannerPool {
    /// An empty pool for queries over `model`.
    pub fn new(model: Arc<CollisionModel>) -> Self {
        let keep = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
        Self { model, idle: Mutex::new(Vec::new()), keep }
    }

    /// [`find_path`] with a kept search state. A query over another model than the pool's is
    /// planned with a fresh state.
    pub fn find_path(&self, query: &PointQuery, stop: &Termination) -> Segment {
        if !Arc::ptr_eq(query.model_arc(), &self.model) {
            return find_path(query, stop);
        }
        let state = self.idle.lock().map(|mut idle| idle.pop()).unwrap_or_default().unwrap_or_default();
        let (segment, planners) = find_path_with(SegmentPlanners::with_state(query.model(), state), query, stop);
        if let Ok(mut idle) = self.idle.lock() {
            if idle.len() < self.keep {
                idle.push(planners.into_state());
            }
        }
        segment
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell::Cell;
    use crate::map::grid::OccupancyGrid;
    use crate::options::{Enhance, Planner};
    use crate::settings::TourSettings;

    /// Every planner, its state kept from query to query (JPS's jump tables filled by earlier
    /// queries, BNM's and A*'s stamps), answers each query as a fresh one does; a query over
    /// another model is answered with a state of its own.
    #[test]
    fn a_pooled_query_equals_a_fresh_one() {
        let grid = OccupancyGrid::from_rows(&[
            "......@.........",
            "..@...@...@@@...",
            "..@...@.....@...",
            "..@.........@...",
            "@@@@@@@@@.@@@...",
            "...@............",
            "...@....@@@@@@..",
            "................",
        ])
        .unwrap();
        let model = Arc::new(CollisionModel::new(Arc::new(grid), 0.5).unwrap());
        let pool = PlannerPool::new(model.clone());
        let cells: Vec<Cell> =
            (0..model.grid().cell_count()).map(|i| model.grid().cell(i)).filter(|&c| model.is_free_cell(c)).collect();
        for planner in [Planner::AStar, Planner::Jps, Planner::Bnm, Planner::Theta, Planner::Exact] {
            let settings = TourSettings { planner, enhance: Enhance::Pem, ..TourSettings::default() };
            for k in 0..40 {
                let (a, b) = (cells[(k * 7) % cells.len()], cells[(k * 13 + 5) % cells.len()]);
                let query = PointQuery::new(model.clone(), a, b, settings).unwrap();
                assert_eq!(pool.find_path(&query, &Termination::never()), find_path(&query, &Termination::never()));
            }
        }
        let other = Arc::new(CollisionModel::new(model.grid_arc().clone(), 0.5).unwrap());
        let query = PointQuery::new(other, cells[0], cells[9], TourSettings::default()).unwrap();
        assert_eq!(pool.find_path(&query, &Termination::never()), find_path(&query, &Termination::never()));
    }
}
