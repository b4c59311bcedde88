//! Prioritised planning of a fleet: robots are planned one after another in space-time, each
//! avoiding the ones planned before it (and the unplanned ones, still standing at their
//! starts). A robot that cannot be planned is moved to the front and the fleet is planned
//! again; after the retry budget the best attempt is kept and its failures are reported.

use super::reservations::{Reservations, Waypoint};
use super::spacetime::{plan_leg, Leg, Space};
pub use super::task::{RobotTask, Schedule};
use crate::cell::Cell;
use crate::map::collision::CollisionModel;
use crate::settings::FleetBudget;

fn plan_robot(
    model: &CollisionModel,
    res: &Reservations,
    task: &RobotTask,
    robot: usize,
    budget: &FleetBudget,
) -> Result<(Vec<Vec<Waypoint>>, Vec<bool>), String> {
    let (mut at, mut t) = (task.start, 0.0);
    let (mut legs, mut guided) = (Vec::new(), Vec::new());
    for (k, &to) in task.targets.iter().enumerate() {
        let park = k + 1 == task.targets.len();
        let base = Leg { from: at, to, t0: t, park, space: Space::Grid, max_expansions: budget.leg_expansions };
        let guide = task.guides.get(k).and_then(Option::as_deref);
        let along = guide.and_then(|g| {
            plan_leg(
                model,
                res,
                &Leg { space: Space::Guide(g), max_expansions: budget.guide_expansions, ..base },
                Some(robot),
            )
        });
        guided.push(along.is_some());
        let Some(points) = along.or_else(|| plan_leg(model, res, &base, Some(robot))) else {
            return Err(format!("robot {robot}: no conflict-free path from ({}, {}) at t = {t:.2} to ({}, {}) within {} expansions (blocked by the robots planned before it)", at.x, at.y, to.x, to.y, budget.leg_expansions));
        };
        let last = points[points.len() - 1];
        t = last.t;
        at = to;
        legs.push(points);
    }
    Ok((legs, guided))
}

/// One robot's whole trajectory from its legs (each leg starts where the one before ended).
pub fn flatten(start: Cell, legs: &[Vec<Waypoint>]) -> Vec<Waypoint> {
    let mut out = vec![Waypoint { t: 0.0, p: start.centre() }];
    for leg in legs {
        out.extend_from_slice(&leg[1..]);
    }
    out
}

/// The unplanned robots whose start is in the way of `robot`: those near the route it finds
/// when robots that have not been planned are ignored. Planning them first frees the way.
fn blockers(
    model: &CollisionModel,
    res: &Reservations,
    waiting: &[(usize, crate::cell::Point)],
    task: &RobotTask,
    robot: usize,
    radius: f64,
    budget: &FleetBudget,
) -> Vec<usize> {
    let mut open = res.clone();
    open.set_waiting(Vec::new());
    let Ok((legs, _)) = plan_robot(model, &open, task, robot, budget) else { return vec![] };
    let route = flatten(task.start, &legs);
    waiting
        .iter()
        .filter(|&&(other, p)| {
            other != robot
                && route
                    .windows(2)
                    .any(|w| crate::map::geometry::point_segment_distance(p, w[0].p, w[1].p) < 2.0 * radius)
        })
        .map(|&(other, _)| other)
        .collect()
}

/// One attempt with a priority order: the schedules (indexed by robot), the failures, and
/// for the first failure the robots whose starts were in its way.
fn attempt(
    model: &CollisionModel,
    tasks: &[RobotTask],
    order: &[usize],
    radius: f64,
    budget: &FleetBudget,
) -> (Vec<Schedule>, Vec<usize>, Vec<usize>) {
    let mut res = Reservations::new(model.grid(), radius);
    res.set_waiting(tasks.iter().enumerate().map(|(i, t)| (i, t.start.centre())).collect());
    let mut schedules: Vec<Schedule> =
        tasks.iter().map(|_| Schedule { legs: vec![], guided: vec![], failure: None }).collect();
    let mut failed = Vec::new();
    let mut in_the_way = Vec::new();
    for (k, &robot) in order.iter().enumerate() {
        match plan_robot(model, &res, &tasks[robot], robot, budget) {
            Ok((legs, guided)) => {
                res.add(robot, flatten(tasks[robot].start, &legs));
                schedules[robot] = Schedule { legs, guided, failure: None };
            }
            Err(why) => {
                if failed.is_empty() {
                    let waiting: Vec<_> = order[k + 1..].iter().map(|&r| (r, tasks[r].start.centre())).collect();
                    in_the_way = blockers(model, &res, &waiting, &tasks[robot], robot, radius, budget);
                }
                // it stays where it is, for the rest of the plan
                res.add(robot, vec![Waypoint { t: 0.0, p: tasks[robot].start.centre() }]);
                schedules[robot].failure = Some(why);
                failed.push(robot);
            }
        }
    }
    (schedules, failed, in_the_way)
}

/// Plans the fleet. The first order is `order`; for the next attempt the robots whose starts
/// were in the way of the first failing robot move to the front, then that robot (priority
/// inheritance). Returns the schedules of the best attempt (fewest failures).
pub fn plan_fleet(
    model: &CollisionModel,
    tasks: &[RobotTask],
    order: Vec<usize>,
    radius: f64,
    budget: &FleetBudget,
) -> Vec<Schedule> {
    let mut order = order;
    let mut best: Option<(Vec<Schedule>, usize)> = None;
    let mut tried = Vec::new();
    for _ in 0..budget.attempts.max(1) {
        tried.push(order.clone());
        let (schedules, failed, in_the_way) = attempt(model, tasks, &order, radius, budget);
        let n_failed = failed.len();
        if best.as_ref().is_none_or(|(_, f)| n_failed < *f) {
            best = Some((schedules, n_failed));
        }
        if n_failed == 0 {
            break;
        }
        let first = failed[0];
        let mut next = in_the_way.clone();
        next.push(first);
        next.extend(order.iter().copied().filter(|r| *r != first && !in_the_way.contains(r)));
        if tried.contains(&next) {
            next.rotate_left(1);
            if tried.contains(&next) {
                break;
            }
        }
        order = next;
    }
    let mut schedules = best.map(|(s, _)| s).unwrap_or_default();
    repair_pairs(model, tasks, &mut schedules, radius, budget);
    schedules
}

/// The robots' reservations, leaving out `skip` (failed robots stay at their starts).
fn reservations_without(
    model: &CollisionModel,
    tasks: &[RobotTask],
    schedules: &[Schedule],
    radius: f64,
    skip: &[usize],
) -> Reservations {
    let mut res = Reservations::new(model.grid(), radius);
    for (r, s) in schedules.iter().enumerate() {
        if skip.contains(&r) {
            continue;
        }
        let traj = if s.failure.is_some() {
            vec![Waypoint { t: 0.0, p: tasks[r].start.centre() }]
        } else {
            flatten(tasks[r].start, &s.legs)
        };
        res.add(r, traj);
    }
    res
}

/// Joint planning for robots that prioritised planning left at their starts: each failed
/// robot is planned together with another failed robot, or else with one of the three
/// planned robots that start nearest to it (that one is re-planned), against all others.
fn repair_pairs(
    model: &CollisionModel,
    tasks: &[RobotTask],
    schedules: &mut [Schedule],
    radius: f64,
    budget: &FleetBudget,
) {
    let failed = |s: &[Schedule]| (0..s.len()).filter(|&r| s[r].failure.is_some()).collect::<Vec<_>>();
    let mut searches_left = budget.joint_searches;
    for f in failed(schedules) {
        if schedules[f].failure.is_none() {
            continue;
        }
        let mut partners: Vec<usize> = failed(schedules).into_iter().filter(|&r| r != f).collect();
        let mut planned: Vec<usize> = (0..schedules.len()).filter(|&r| schedules[r].failure.is_none()).collect();
        planned.sort_by(|&a, &b| {
            tasks[a]
                .start
                .centre()
                .distance(tasks[f].start.centre())
                .total_cmp(&tasks[b].start.centre().distance(tasks[f].start.centre()))
        });
        partners.extend(planned.into_iter().take(3));
        for p in partners {
            if searches_left == 0 {
                return;
            }
            searches_left -= 1;
            let res = reservations_without(model, tasks, schedules, radius, &[f, p]);
            if let Some((legs_f, legs_p)) =
                super::joint::plan_pair(model, &res, tasks, f, p, radius, budget.joint_expansions)
            {
                let n_f = legs_f.len();
                let n_p = legs_p.len();
                schedules[f] = Schedule { legs: legs_f, guided: vec![false; n_f], failure: None };
                schedules[p] = Schedule { legs: legs_p, guided: vec![false; n_p], failure: None };
                break;
            }
        }
    }
}
