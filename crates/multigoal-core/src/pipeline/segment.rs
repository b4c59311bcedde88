//! One segment of a tour: the chosen planner, the fallback when it fails, then the enhancement.

use std::time::Instant;

use crate::cell::{polyline_length, Cell};
use crate::enhance::pem::enhance;
use crate::enhance::taut::taut_path;
use crate::map::collision::CollisionModel;
use crate::options::{Enhance, Planner};
use crate::segment::planners::{RawPath, SegmentPlanners};
use crate::settings::TourSettings;
use crate::solution::{elapsed_ms, Segment, SegmentStatus, Timings};
use crate::termination::Termination;

/// Plans and enhances the segment from goal `from` to goal `to`.
pub fn plan_segment(
    planners: &mut SegmentPlanners<'_>,
    settings: &TourSettings,
    goals: &[Cell],
    (from, to): (usize, usize),
    timings: &mut Timings,
    stop: &Termination,
) -> Segment {
    let (a, b) = (goals[from], goals[to]);
    let t = Instant::now();
    let mut planner = settings.planner;
    let mut status = SegmentStatus::Ok;
    let mut message = String::new();
    let mut failure = None;
    let mut raw = planners.run(planner, settings, a, b, stop);
    if let (Err(why), Some(fallback)) = (&raw, settings.fallback.filter(|&f| f != planner)) {
        if stop.reason().is_none() {
            message = format!("{why}; re-planned by {}", fallback.name());
            failure = Some(why.clone());
            planner = fallback;
            status = SegmentStatus::Fallback;
            raw = planners.run(fallback, settings, a, b, stop);
        }
    }
    timings.paths_ms += elapsed_ms(t);
    let mut segment = Segment {
        from: a.centre(),
        to: b.centre(),
        to_goal: Some(to),
        planner: planner.name().to_string(),
        status,
        message,
        failure,
        initial_path: None,
        path: Vec::new(),
        length: 0.0,
        optimal_length: None,
    };
    match raw {
        Ok(path) => {
            let t = Instant::now();
            enhance_into(planners.model(), &mut segment, settings, planner, path, stop);
            timings.enhance_ms += elapsed_ms(t);
        }
        Err(why) => {
            segment.status = SegmentStatus::Failed;
            let earlier = if segment.message.is_empty() { String::new() } else { format!("{}; ", segment.message) };
            segment.message =
                format!("{earlier}{why} (from goal {from} at ({}, {}) to goal {to} at ({}, {}))", a.x, a.y, b.x, b.y);
            segment.failure = Some(why);
        }
    }
    segment
}

fn enhance_into(
    model: &CollisionModel,
    segment: &mut Segment,
    settings: &TourSettings,
    planner: Planner,
    raw: RawPath,
    stop: &Termination,
) {
    let (path, exact) = match settings.enhance {
        Enhance::None => (raw.points.clone(), raw.exact_length),
        Enhance::Pem => (enhance(model, &raw.points), None),
        Enhance::Taut => match taut_path(model, &raw.points, &settings.exact, stop) {
            Some(t) => (t.points, Some(t.length)),
            None => (raw.points.clone(), raw.exact_length),
        },
    };
    let pem_of_exact = settings.enhance == Enhance::Pem && raw.exact_length.is_some();
    if settings.enhance != Enhance::None || planner == Planner::Bnm {
        segment.initial_path = Some(raw.points);
    }
    segment.length = polyline_length(&path);
    // PEM never makes a path longer; on an exact path it keeps the same curve points
    segment.optimal_length = if pem_of_exact { None } else { exact };
    segment.path = path;
}
