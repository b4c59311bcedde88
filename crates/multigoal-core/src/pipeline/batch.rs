//! Many point-to-point queries at once, in parallel: one search state per worker, reused
//! across its queries; results in the order of the queries.

use rayon::prelude::*;

use crate::pipeline::segment::plan_segment;
use crate::problem::PointQueries;
use crate::segment::planners::SegmentPlanners;
use crate::solution::{Segment, Timings};
use crate::termination::Termination;

/// The path of every query (planner, fallback, enhancement), as [`find_path`] plans it, in
/// the order of [`PointQueries::pairs`]. A query without a path is a failed segment, the
/// others are kept; when `stop` ends the run, the queries not yet planned fail with its reason.
///
/// [`find_path`]: crate::pipeline::tour::find_path
pub fn find_paths(queries: &PointQueries, stop: &Termination) -> Vec<Segment> {
    let (model, settings) = (queries.model(), queries.settings());
    queries
        .pairs()
        .par_iter()
        .map_init(
            || (SegmentPlanners::new(model), Timings::default()),
            |(planners, timings), &(a, b)| {
                let mut segment = plan_segment(planners, settings, &[a, b], (0, 1), timings, stop);
                segment.to_goal = None;
                segment
            },
        )
        .collect()
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::cell::Cell;
    use crate::error::{PlanError, PointProblem};
    use crate::map::collision::CollisionModel;
    use crate::map::grid::OccupancyGrid;
    use crate::options::{Enhance, Planner};
    use crate::pipeline::tour::find_path;
    use crate::problem::PointQuery;
    use crate::settings::TourSettings;
    use crate::solution::SegmentStatus;

    fn model() -> Arc<CollisionModel> {
        let g = OccupancyGrid::from_rows(&[
            "......@...",
            "......@...",
            "......@...",
            "..........",
            "@@@@@@@@@.",
            "...@......",
        ])
        .unwrap();
        Arc::new(CollisionModel::new(Arc::new(g), 0.5).unwrap())
    }

    fn settings() -> TourSettings {
        TourSettings { planner: Planner::AStar, enhance: Enhance::None, fallback: None, ..TourSettings::default() }
    }

    #[test]
    fn a_batch_equals_its_queries_one_by_one_in_order() {
        let m = model();
        let cells: Vec<Cell> =
            (0..m.grid().cell_count()).map(|i| m.grid().cell(i)).filter(|&c| m.is_free_cell(c)).collect();
        let pairs: Vec<(Cell, Cell)> =
            (0..200).map(|k| (cells[(k * 7) % cells.len()], cells[(k * 13 + 5) % cells.len()])).collect();
        let batch = PointQueries::new(m.clone(), pairs.clone(), settings()).unwrap();
        let found = find_paths(&batch, &Termination::never());
        assert_eq!(found.len(), pairs.len());
        for (segment, &(a, b)) in found.iter().zip(&pairs) {
            let one = find_path(&PointQuery::new(m.clone(), a, b, settings()).unwrap(), &Termination::never());
            assert_eq!(segment, &one);
        }
    }

    #[test]
    fn a_query_without_a_path_fails_alone() {
        let m = model();
        let pairs = vec![
            (Cell::new(0, 0), Cell::new(9, 0)),
            (Cell::new(0, 0), Cell::new(0, 5)),
            (Cell::new(0, 5), Cell::new(1, 5)),
        ];
        let found = find_paths(&PointQueries::new(m, pairs, settings()).unwrap(), &Termination::never());
        let statuses: Vec<SegmentStatus> = found.iter().map(|s| s.status).collect();
        assert_eq!(statuses, [SegmentStatus::Ok, SegmentStatus::Failed, SegmentStatus::Ok]);
        assert!(found[1].path.is_empty());
    }

    #[test]
    fn the_first_bad_pair_is_named() {
        let m = model();
        let pairs = vec![
            (Cell::new(0, 0), Cell::new(1, 0)),
            (Cell::new(0, 0), Cell::new(6, 0)),
            (Cell::new(-1, 0), Cell::new(0, 0)),
        ];
        let err = PointQueries::new(m, pairs, settings()).unwrap_err();
        assert_eq!(err.index, Some(1));
        assert!(matches!(err.error, PlanError::InvalidPoint { role: "goal", problem: PointProblem::InObstacle, .. }));
    }

    #[test]
    fn an_empty_batch_has_no_results() {
        let batch = PointQueries::new(model(), vec![], settings()).unwrap();
        assert!(find_paths(&batch, &Termination::never()).is_empty());
    }
}
