//! Path enhancement for fleets that keeps the timing: PEM shortcuts a leg between two of its
//! timed waypoints only if the straight piece is free of obstacles and, travelled uniformly
//! over the same time window, of every other robot. Arrival times stay as planned, so nothing
//! else changes; a shortcut that would break separation is not taken (that is the repair).
//! Speeds never rise: the shortcut is not longer than the moves it replaces, in the same time.

use super::reservations::{Reservations, Waypoint};
use crate::map::collision::CollisionModel;
use crate::termination::{Termination, POLL_EVERY};

/// The enhanced leg of `robot` (a subsequence of `leg` with the same times). When `stop` ends
/// the run, the rest of the leg is kept as it was (every piece still tested, so still valid).
pub fn enhance_leg(
    model: &CollisionModel,
    res: &Reservations,
    robot: usize,
    leg: &[Waypoint],
    stop: &Termination,
) -> Vec<Waypoint> {
    if leg.len() <= 2 {
        return leg.to_vec();
    }
    let ok = |a: &Waypoint, b: &Waypoint| {
        model.is_free_segment(a.p, b.p) && res.is_free_ignoring(a.p, b.p, a.t, b.t, Some(robot))
    };
    let mut out = vec![leg[0]];
    let mut anchor = 0;
    let mut tests = 0usize;
    while anchor + 1 < leg.len() {
        let mut reach = anchor + 1;
        while reach + 1 < leg.len() {
            if tests % POLL_EVERY == 0 && stop.stopped() {
                out.extend_from_slice(&leg[anchor + 1..]);
                return out;
            }
            tests += 1;
            if !ok(&leg[anchor], &leg[reach + 1]) {
                break;
            }
            reach += 1;
        }
        out.push(leg[reach]);
        anchor = reach;
    }
    out
}
