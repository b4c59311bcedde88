//! `multigoal-astar-peer MAP REPEATS < queries`: for each query line `sx sy gx gy` (cells,
//! x = column), the best of REPEATS runs of multigoal-core's A* (search state reused across
//! queries, as the library does), of the `pathfinding` crate's `astar` (a successor closure
//! over the same grid, no corner cutting: MovingAI's rule, which is multigoal's clearance 0.5)
//! and of multigoal-core's jump point search. Prints one line per query:
//! `ours_seconds peer_seconds ours_length peer_length jps_seconds jps_length`.
//! The map is parsed, the collision model and the JPS bit rows built before any clock starts.

use std::io::{BufRead, Write};
use std::sync::Arc;
use std::time::Instant;

use multigoal_core::map::collision::CollisionModel;
use multigoal_core::segment::astar::AStar;
use multigoal_core::segment::jps::Jps;
use multigoal_core::termination::Termination;
use multigoal_core::{Cell, OccupancyGrid};

/// Costs of the `pathfinding` search in fixed point (its costs must be `Ord`): 1 = 10^9, so the
/// rounding of a diagonal (< 1e-9 per step) stays far below the scenario files' decimals.
const SCALE: f64 = 1e9;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 {
        return Err("usage: multigoal-astar-peer MAP REPEATS < queries".into());
    }
    let repeats: usize = args[2].parse()?;
    let (w, h, blocked) = read_movingai(&std::fs::read_to_string(&args[1])?)?;
    let grid = OccupancyGrid::new(w, h, blocked.clone(), w * h)?;
    let model = CollisionModel::new(Arc::new(grid), 0.5)?;
    let mut ours = AStar::new(w * h);
    let mut jps = Jps::new(&model);
    let never = Termination::never();
    let out = std::io::stdout();
    let mut out = out.lock();
    for line in std::io::stdin().lock().lines() {
        let v: Vec<i64> = line?.split_whitespace().map(str::parse).collect::<Result<_, _>>()?;
        let [sx, sy, gx, gy] = v[..] else { return Err("a query is four integers: sx sy gx gy".into()) };
        let (start, goal) = (Cell::new(sx, sy), Cell::new(gx, gy));
        let (mut best_ours, mut best_peer, mut best_jps) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
        let (mut len_ours, mut len_peer, mut len_jps) = (f64::NAN, f64::NAN, f64::NAN);
        for _ in 0..repeats {
            let t = Instant::now();
            let path = ours.find_path(&model, start, goal, &never);
            best_ours = best_ours.min(t.elapsed().as_secs_f64());
            len_ours = path.length;
            let t = Instant::now();
            let peer = peer_astar(w, h, &blocked, (sx, sy), (gx, gy));
            best_peer = best_peer.min(t.elapsed().as_secs_f64());
            len_peer = peer.map_or(f64::NAN, |c| c as f64 / SCALE);
            let t = Instant::now();
            let path = jps.find_path(&model, start, goal, &never);
            best_jps = best_jps.min(t.elapsed().as_secs_f64());
            len_jps = path.length;
        }
        writeln!(out, "{best_ours:.9} {best_peer:.9} {len_ours:.9} {len_peer:.9} {best_jps:.9} {len_jps:.9}")?;
    }
    Ok(())
}

/// The map's size and blocked cells; `.`, `G` and `S` are passable (MovingAI's format).
fn read_movingai(text: &str) -> Result<(usize, usize, Vec<bool>), Box<dyn std::error::Error>> {
    let rows: Vec<&str> = text.lines().skip_while(|l| l.trim() != "map").skip(1).collect();
    let (w, h) = (rows.first().ok_or("no map rows")?.len(), rows.len());
    if rows.iter().any(|r| r.len() != w) {
        return Err("map rows of unequal length".into());
    }
    Ok((w, h, rows.iter().flat_map(|r| r.chars().map(|c| !matches!(c, '.' | 'G' | 'S'))).collect()))
}

/// The generic crate's A* as its documentation shows it: a closure returning a fresh `Vec` of
/// successors per node, octile heuristic.
fn peer_astar(w: usize, h: usize, blocked: &[bool], start: (i64, i64), goal: (i64, i64)) -> Option<u64> {
    let free = |x: i64, y: i64| x >= 0 && y >= 0 && (x as usize) < w && (y as usize) < h && !blocked[y as usize * w + x as usize];
    let straight = SCALE as u64;
    let diagonal = (std::f64::consts::SQRT_2 * SCALE).round() as u64;
    let successors = |&(x, y): &(i64, i64)| {
        let mut next = Vec::with_capacity(8);
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
            let (nx, ny) = (x + dx, y + dy);
            let ok = free(nx, ny) && (dx == 0 || dy == 0 || (free(x + dx, y) && free(x, y + dy)));
            if ok {
                next.push(((nx, ny), if dx == 0 || dy == 0 { straight } else { diagonal }));
            }
        }
        next
    };
    // octile in the same fixed-point costs: exact for open ground, so admissible and consistent
    let heuristic = |&(x, y): &(i64, i64)| {
        let (dx, dy) = ((x - goal.0).unsigned_abs(), (y - goal.1).unsigned_abs());
        (dx.max(dy) - dx.min(dy)) * straight + dx.min(dy) * diagonal
    };
    if !free(start.0, start.1) || !free(goal.0, goal.1) {
        return None;
    }
    pathfinding::directed::astar::astar(&start, successors, heuristic, |&p| p == goal).map(|(_, cost)| cost)
}
