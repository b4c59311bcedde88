//! The single-robot pipeline end to end: every planner and enhancement on maps built in code,
//! every plan checked by the independent checker; a stopped run fails its segments as stopped.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use multigoal_core::map::collision::CollisionModel;
use multigoal_core::options::{Enhance, Order, Planner};
use multigoal_core::pipeline::tour::plan_tour;
use multigoal_core::problem::TourProblem;
use multigoal_core::settings::TourSettings;
use multigoal_core::solution::{Failure, PlanStatus, SegmentStatus, Timings, TourPlan};
use multigoal_core::termination::{Stop, Termination};
use multigoal_core::verify::plan::check_plan;
use multigoal_core::{Cell, OccupancyGrid};

const PLANNERS: [Planner; 5] = [Planner::Bnm, Planner::AStar, Planner::Jps, Planner::Theta, Planner::Exact];
const ENHANCEMENTS: [Enhance; 3] = [Enhance::None, Enhance::Pem, Enhance::Taut];

/// A map and goals on it (free at every clearance tested).
struct Case {
    name: &'static str,
    rows: &'static [&'static str],
    goals: &'static [(i64, i64)],
}

const CASES: &[Case] = &[
    Case {
        name: "open room with pillars",
        rows: &[
            "............",
            "............",
            "...@@.......",
            "...@@....@..",
            ".........@..",
            "............",
            "......@.....",
            "............",
            "............",
            "............",
        ],
        goals: &[(1, 1), (10, 1), (10, 8), (1, 8), (6, 4)],
    },
    Case {
        name: "wall with a gap",
        rows: &[
            "..............",
            "......@.......",
            "......@.......",
            "......@.......",
            "..............",
            "......@.......",
            "......@.......",
            "......@.......",
        ],
        goals: &[(1, 1), (12, 2), (12, 6), (2, 6)],
    },
    Case {
        name: "cup",
        rows: &[
            "..............",
            "..............",
            "...@@@@@@@....",
            ".........@....",
            ".........@....",
            ".........@....",
            "...@@@@@@@....",
            "..............",
            "..............",
        ],
        goals: &[(5, 4), (12, 4), (1, 8), (12, 0)],
    },
];

fn problem(case: &Case, clearance: f64, settings: TourSettings) -> (Arc<OccupancyGrid>, TourProblem) {
    let grid = Arc::new(OccupancyGrid::from_rows(case.rows).expect("a valid map"));
    let model = Arc::new(CollisionModel::new(grid.clone(), clearance).expect("a valid clearance"));
    let goals = case.goals.iter().map(|&(x, y)| Cell::new(x, y)).collect();
    (grid, TourProblem::new(model, goals, settings).expect("a valid problem"))
}

fn assert_checked(grid: &OccupancyGrid, clearance: f64, plan: &TourPlan, what: &str) {
    let report = check_plan(grid, clearance, plan, true, true);
    assert!(report.problems.is_empty(), "{what}: {:?}", report.problems);
    assert!(report.pieces_checked > 0, "{what}: nothing checked");
}

#[test]
fn every_planner_and_enhancement_gives_a_checked_plan() {
    for case in CASES {
        for clearance in [0.0, 0.5] {
            for planner in PLANNERS {
                for enhance in ENHANCEMENTS {
                    let settings = TourSettings { order: Order::Best, planner, enhance, ..TourSettings::default() };
                    let (grid, problem) = problem(case, clearance, settings);
                    let plan = plan_tour(&problem, &Termination::never()).expect("a plan");
                    let what = format!("{}, clearance {clearance}, {planner:?} + {enhance:?}", case.name);
                    assert_eq!(plan.status, PlanStatus::Ok, "{what}");
                    assert_eq!(plan.stopped, None, "{what}");
                    assert_eq!(plan.robots.len(), 1, "{what}");
                    assert_eq!(plan.robots[0].segments.len(), case.goals.len(), "{what}");
                    assert_checked(&grid, clearance, &plan, &what);
                }
            }
        }
    }
}

#[test]
fn without_a_fallback_every_segment_is_planned_by_the_planner_asked_for() {
    // A*, JPS, Theta* and the exact planner are complete: on connected goals they never fail.
    for case in CASES {
        for planner in [Planner::AStar, Planner::Jps, Planner::Theta, Planner::Exact] {
            let settings = TourSettings { planner, fallback: None, ..TourSettings::default() };
            let (grid, problem) = problem(case, 0.5, settings);
            let plan = plan_tour(&problem, &Termination::never()).expect("a plan");
            let what = format!("{}, {planner:?}", case.name);
            for s in &plan.robots[0].segments {
                assert_eq!(s.status, SegmentStatus::Ok, "{what}: {}", s.message);
                assert_eq!(s.planner, planner.name(), "{what}");
            }
            assert_checked(&grid, 0.5, &plan, &what);
        }
    }
}

#[test]
fn jps_segments_are_as_long_as_astar_segments() {
    for case in CASES {
        for clearance in [0.0, 0.5] {
            let plan = |planner| {
                let settings =
                    TourSettings { order: Order::Given, planner, enhance: Enhance::None, ..TourSettings::default() };
                let (grid, problem) = problem(case, clearance, settings);
                let plan = plan_tour(&problem, &Termination::never()).expect("a plan");
                assert_checked(&grid, clearance, &plan, &format!("{}, clearance {clearance}, {planner:?}", case.name));
                plan
            };
            let (a, j) = (plan(Planner::AStar), plan(Planner::Jps));
            for (sa, sj) in a.robots[0].segments.iter().zip(&j.robots[0].segments) {
                assert_eq!(sa.status, sj.status, "{}, clearance {clearance}", case.name);
                assert!((sa.length - sj.length).abs() < 1e-9, "{}: {} vs {}", case.name, sa.length, sj.length);
            }
        }
    }
}

#[test]
fn the_same_problem_gives_the_same_plan() {
    for planner in PLANNERS {
        let settings = TourSettings { planner, ..TourSettings::default() };
        let (_, problem) = problem(&CASES[2], 0.5, settings);
        let mut a = plan_tour(&problem, &Termination::never()).expect("a plan");
        let mut b = plan_tour(&problem, &Termination::never()).expect("a plan");
        // only the timings may differ
        a.timings = Timings::default();
        b.timings = Timings::default();
        assert_eq!(a, b, "{planner:?}");
    }
}

fn assert_all_stopped(plan: &TourPlan, why: Stop) {
    assert_eq!(plan.stopped, Some(why));
    assert_eq!(plan.status, PlanStatus::Failed);
    for s in &plan.robots[0].segments {
        assert_eq!(s.status, SegmentStatus::Failed);
        assert_eq!(s.failure, Some(Failure::Stopped(why)), "{}", s.message);
        assert!(s.path.is_empty());
    }
}

#[test]
fn a_stopped_run_fails_every_segment_as_stopped() {
    for planner in PLANNERS {
        let settings = TourSettings { planner, ..TourSettings::default() };
        let (_, problem) = problem(&CASES[0], 0.5, settings);
        let plan = plan_tour(&problem, &Termination::within_seconds(Some(0.0))).expect("a plan");
        assert_all_stopped(&plan, Stop::TimeLimit);
        let cancelled = Termination::never().with_cancel(Arc::new(AtomicBool::new(true)));
        let plan = plan_tour(&problem, &cancelled).expect("a plan");
        assert_all_stopped(&plan, Stop::Cancelled);
    }
}
