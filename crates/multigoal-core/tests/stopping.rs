//! Every long search polls the run's termination: a stopped search says so (not "no path"),
//! and the exact planner's own time limit stays a distinct outcome.

use std::sync::Arc;

use multigoal_core::fleet::enhance::enhance_leg;
use multigoal_core::fleet::joint::plan_pair;
use multigoal_core::fleet::prioritized::{plan_fleet, RobotTask};
use multigoal_core::fleet::reservations::{min_distance, Reservations, Waypoint};
use multigoal_core::fleet::spacetime::{plan_leg, Leg, Space, Unplanned};
use multigoal_core::map::collision::CollisionModel;
use multigoal_core::options::Planner;
use multigoal_core::segment::astar::AStar;
use multigoal_core::segment::bnm::{Bnm, BnmStatus};
use multigoal_core::segment::exact::{exact_path_with, ExactStatus};
use multigoal_core::segment::jps::Jps;
use multigoal_core::segment::planners::SegmentPlanners;
use multigoal_core::segment::tangent::convex_corners;
use multigoal_core::segment::theta::theta_star_until;
use multigoal_core::segment::SearchStatus;
use multigoal_core::settings::{ExactSettings, FleetBudget, PotentialKind, TourSettings};
use multigoal_core::solution::Failure;
use multigoal_core::termination::{Stop, Termination};
use multigoal_core::{Cell, OccupancyGrid, Point};

/// A 30 x 30 map of single-cell pillars every third cell: many corners for the exact planner.
fn pillars() -> CollisionModel {
    let n = 30;
    let blocked = (0..n * n).map(|i| (i % n) % 3 == 1 && (i / n) % 3 == 1).collect();
    let grid = OccupancyGrid::new(n, n, blocked, n * n).expect("a valid map");
    CollisionModel::new(Arc::new(grid), 0.25).expect("a valid clearance")
}

fn stopped() -> Termination {
    Termination::within_seconds(Some(0.0))
}

const FROM: Cell = Cell { x: 0, y: 0 };
const TO: Cell = Cell { x: 29, y: 27 };

#[test]
fn stopped_grid_and_any_angle_searches_say_so() {
    let model = pillars();
    let n = model.grid().cell_count();
    let found = AStar::new(n).find_path(&model, FROM, TO, &stopped());
    assert_eq!(found.status, SearchStatus::Stopped(Stop::TimeLimit));
    assert!(found.cells.is_empty());
    assert_eq!(AStar::new(n).find_path(&model, FROM, TO, &Termination::never()).status, SearchStatus::Found);
    let found = Jps::new(&model).find_path(&model, FROM, TO, &stopped());
    assert_eq!(found.status, SearchStatus::Stopped(Stop::TimeLimit));
    assert_eq!(Jps::new(&model).find_path(&model, FROM, TO, &Termination::never()).status, SearchStatus::Found);
    assert_eq!(theta_star_until(&model, FROM, TO, &stopped()).status, SearchStatus::Stopped(Stop::TimeLimit));
    let bnm = Bnm::new(n).find_path(&model, FROM, TO, PotentialKind::DEFAULT, &stopped());
    assert_eq!(bnm.status, BnmStatus::Stopped(Stop::TimeLimit));
}

#[test]
fn the_exact_planner_tells_its_own_time_limit_from_a_stop() {
    let model = pillars();
    let corners = convex_corners(model.grid());
    let settings = ExactSettings::default();
    let found = exact_path_with(&model, &corners, FROM, TO, &settings, &stopped());
    assert_eq!(found.status, ExactStatus::Stopped(Stop::TimeLimit));
    let hurried = ExactSettings { time_limit_ms: 1e-9, ..settings };
    let found = exact_path_with(&model, &corners, FROM, TO, &hurried, &Termination::never());
    assert_eq!(found.status, ExactStatus::Timeout);

    let mut planners = SegmentPlanners::new(&model);
    let tour = TourSettings { exact: hurried, ..TourSettings::default() };
    let raw = planners.run(Planner::Exact, &tour, FROM, TO, &Termination::never());
    assert_eq!(raw, Err(Failure::PlannerTimeLimit { planner: Planner::Exact, limit_ms: 1e-9 }));
    for planner in [Planner::Bnm, Planner::AStar, Planner::Jps, Planner::Theta, Planner::Exact] {
        let raw = planners.run(planner, &TourSettings::default(), FROM, TO, &stopped());
        assert_eq!(raw, Err(Failure::Stopped(Stop::TimeLimit)), "{planner:?}");
    }
}

fn open_model() -> CollisionModel {
    let grid = OccupancyGrid::from_rows(&["..........", "..........", "..........", ".........."]).expect("a map");
    CollisionModel::new(Arc::new(grid), 0.5).expect("a valid clearance")
}

#[test]
fn stopped_fleet_searches_say_so() {
    let model = open_model();
    let res = Reservations::new(model.grid(), 0.5);
    let leg = Leg {
        from: Cell::new(0, 0),
        to: Cell::new(9, 3),
        t0: 0.0,
        park: true,
        space: Space::Grid,
        max_expansions: 10_000,
        to_target: None,
    };
    assert_eq!(plan_leg(&model, &res, &leg, None, &stopped()), Err(Unplanned::Stopped(Stop::TimeLimit)));
    assert!(plan_leg(&model, &res, &leg, None, &Termination::never()).is_ok());
    let tiny = Leg { max_expansions: 1, ..leg };
    assert_eq!(plan_leg(&model, &res, &tiny, None, &Termination::never()), Err(Unplanned::Exhausted));

    let tasks = vec![
        RobotTask { start: Cell::new(0, 0), targets: vec![Cell::new(9, 0)], guides: vec![None] },
        RobotTask { start: Cell::new(9, 3), targets: vec![Cell::new(0, 3)], guides: vec![None] },
    ];
    let pair = plan_pair(&model, &res, &tasks, (0, 1), 10_000, &stopped());
    assert_eq!(pair.err(), Some(Unplanned::Stopped(Stop::TimeLimit)));
    assert!(plan_pair(&model, &res, &tasks, (0, 1), 10_000, &Termination::never()).is_ok());

    let budget = FleetBudget::default();
    let schedules = plan_fleet(&model, &tasks, vec![0, 1], 0.5, &budget, &stopped());
    for s in &schedules {
        assert_eq!(s.failure, Some(Failure::Stopped(Stop::TimeLimit)));
    }
    let schedules = plan_fleet(&model, &tasks, vec![0, 1], 0.5, &budget, &Termination::never());
    assert!(schedules.iter().all(|s| s.failure.is_none()));
}

#[test]
fn a_stopped_fleet_enhancement_keeps_the_leg() {
    let model = open_model();
    let res = Reservations::new(model.grid(), 0.5);
    let leg: Vec<Waypoint> = (0..6).map(|k| Waypoint { t: k as f64, p: Point::new(k as f64, 0.0) }).collect();
    assert_eq!(enhance_leg(&model, &res, 0, &leg, &stopped()), leg);
    let short = enhance_leg(&model, &res, 0, &leg, &Termination::never());
    assert_eq!(short, vec![leg[0], leg[5]]);
}

#[test]
fn closest_approach_of_two_moving_robots() {
    // head-on along a line: they meet
    assert_eq!(min_distance((4.0, 0.0), (-2.0, 0.0), 10.0), 0.0);
    // passing one unit apart
    assert!((min_distance((4.0, 1.0), (-2.0, 0.0), 10.0) - 1.0).abs() < 1e-12);
    // not long enough to meet: the end of the window
    assert!((min_distance((4.0, 0.0), (-2.0, 0.0), 1.0) - 2.0).abs() < 1e-12);
    // moving apart: the start
    assert!((min_distance((1.0, 0.0), (1.0, 0.0), 5.0) - 1.0).abs() < 1e-12);
}
