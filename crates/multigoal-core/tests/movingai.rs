//! A* and jump point search on the MovingAI scenario queries of the shared benchmark data
//! (beside the project): every length equals the scenario's optimum, every JPS path is a chain
//! of free unit moves of the model. Skipped, saying so, when the data are absent.

use multigoal_core::map::collision::{CollisionModel, DIRECTIONS};
use multigoal_core::segment::astar::AStar;
use multigoal_core::segment::jps::Jps;
use multigoal_core::segment::SearchStatus;
use multigoal_core::termination::Termination;
use multigoal_core::Cell;

#[path = "../benches/common/movingai.rs"]
mod movingai;
use movingai::{data, movingai as model};

/// Every map of the data with a scenario file of point queries.
const MAPS: [&str; 6] = ["arena", "den312d", "Berlin_1_256", "32room_000", "random512-10-0", "maze512-8-0"];

/// Queries per map, evenly spread over its scenario file (short to long).
const QUERIES: usize = 25;

fn queries(name: &str) -> Vec<(Cell, Cell, f64)> {
    let text = std::fs::read_to_string(data().join("scen").join(format!("{name}.map.scen"))).expect("a scenario");
    let all: Vec<(Cell, Cell, f64)> = text
        .lines()
        .filter_map(|line| {
            let f: Vec<&str> = line.split_whitespace().collect();
            let n = |k: usize| f.get(k)?.parse::<i64>().ok();
            Some((Cell::new(n(4)?, n(5)?), Cell::new(n(6)?, n(7)?), f.get(8)?.parse().ok()?))
        })
        .collect();
    (0..QUERIES).map(|k| all[k * (all.len() - 1) / (QUERIES - 1)]).collect()
}

/// The scenario files print 6 to 8 significant digits.
fn is_optimal(length: f64, optimal: f64) -> bool {
    (length - optimal).abs() <= 1e-3_f64.max(1e-5 * optimal)
}

fn is_move_chain(model: &CollisionModel, cells: &[Cell]) -> bool {
    cells.windows(2).all(|w| {
        let d = (w[1].x - w[0].x, w[1].y - w[0].y);
        DIRECTIONS.iter().position(|&k| k == d).is_some_and(|k| model.can_move(model.grid().index(w[0]), k))
    })
}

#[test]
#[allow(clippy::print_stderr, reason = "a skipped test says why")]
fn astar_and_jps_lengths_are_the_scenario_optima() {
    let never = Termination::never();
    for name in MAPS {
        let Some(model) = model(name) else {
            eprintln!("{name}: shared MovingAI data not found beside the project; skipped");
            continue;
        };
        let mut astar = AStar::new(model.grid().cell_count());
        let mut jps = Jps::new(&model);
        assert!(jps.prunes(), "{name}: clearance 0.5 has the uniform moves");
        for (start, goal, optimal) in queries(name) {
            let a = astar.find_path(&model, start, goal, &never);
            let j = jps.find_path(&model, start, goal, &never);
            let what = format!("{name} {start:?} -> {goal:?}");
            assert_eq!((a.status, j.status), (SearchStatus::Found, SearchStatus::Found), "{what}");
            assert!(is_optimal(a.length, optimal), "{what}: A* {} vs {optimal}", a.length);
            assert!(is_optimal(j.length, optimal), "{what}: JPS {} vs {optimal}", j.length);
            assert_eq!((j.cells.first(), j.cells.last()), (Some(&start), Some(&goal)), "{what}");
            assert!(is_move_chain(&model, &j.cells), "{what}: not a chain of free unit moves");
        }
    }
}
