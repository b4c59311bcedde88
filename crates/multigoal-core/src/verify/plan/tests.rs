//! Tests of the plan checker.
use super::*;
use crate::map::collision::CollisionModel;
use crate::map::geometry::segment_square_distance;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(5000))]
    /// The checker's distance and the planners' distance are two methods for one quantity.
    #[test]
    fn piece_distance_matches_planner_geometry(ax in -3.0f64..3.0, ay in -3.0f64..3.0, bx in -3.0f64..3.0, by in -3.0f64..3.0) {
        let (a, b) = (Point::new(ax, ay), Point::new(bx, by));
        let (d, _) = piece_square(a, b, -0.5, 0.5, -0.5, 0.5);
        prop_assert!((d - segment_square_distance(a, b, Point::new(0.0, 0.0))).abs() < 1e-9);
    }

    #[test]
    fn checker_agrees_with_the_collision_model(cells in proptest::collection::vec(proptest::bool::weighted(0.3), 64), c in prop_oneof![Just(0.0), Just(crate::map::geometry::MIN_CLEARANCE), Just(0.5), (0.0f64..1.2).prop_map(|c| if c < 1e-6 { 0.0 } else { c })],
                                               ax in -1.0f64..8.0, ay in -1.0f64..8.0, bx in -1.0f64..8.0, by in -1.0f64..8.0) {
        let grid = OccupancyGrid::new(8, 8, cells, 100).unwrap();
        let model = CollisionModel::new(std::sync::Arc::new(grid.clone()), c).unwrap();
        let (a, b) = (Point::new(ax, ay), Point::new(bx, by));
        prop_assert_eq!(piece_is_free(&grid, c, a, b), model.is_free_segment(a, b));
    }
}

/// A plan may declare any clearance; however small, a positive one never lets a piece
/// through a wall or along its face (the planners refuse such clearances; the checker
/// must not be fooled by a plan file that claims one).
#[test]
fn tiny_clearances_do_not_open_walls() {
    let grid = OccupancyGrid::from_rows(&["...@...", "...@...", "...@...", "...@...", "...@..."]).unwrap();
    for c in [1e-300, 1e-12, 1e-9, 1e-7, 1e-6, 1e-3] {
        assert!(!piece_is_free(&grid, c, Point::new(0.0, 2.0), Point::new(6.0, 2.0)), "c = {c}");
        assert!(!piece_is_free(&grid, c, Point::new(2.5, 0.0), Point::new(2.5, 4.0)), "c = {c}: along the face");
        assert!(!piece_is_free(&grid, c, Point::new(3.0, 2.0), Point::new(3.0, 2.0)), "c = {c}: inside");
        assert!(!piece_is_free(&grid, c, Point::new(-0.5, 2.0), Point::new(-0.5, 2.0)), "c = {c}: on the border");
        assert!(piece_is_free(&grid, c, Point::new(0.0, 0.0), Point::new(2.0, 4.0)), "c = {c}: free space");
    }
    assert!(piece_is_free(&grid, 0.0, Point::new(2.5, 0.0), Point::new(2.5, 4.0)), "touching at 0");
}
