//! Fleet starts: given ones checked, default ones drawn.

use std::collections::HashSet;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::cell::Cell;
use crate::error::{PlanError, PointProblem, Result};
use crate::map::collision::CollisionModel;
use crate::map::components::{components, NOT_FREE};
use crate::problem::goals::point_problem;
use crate::problem::spacing::StartSpacing;

/// Checks the starts: free at the clearance, in the goals' component, pairwise at least 2 r apart.
///
/// # Errors
/// [`PlanError::InvalidPoint`] naming the start.
pub fn validate_starts(model: &CollisionModel, starts: &[Cell], goals: &[Cell], radius: f64) -> Result<()> {
    let (label, _) = components(model);
    let grid = model.grid();
    let mut spacing = StartSpacing::new(radius);
    for (i, &s) in starts.iter().enumerate() {
        if let Some(problem) = point_problem(model, s) {
            return Err(PlanError::InvalidPoint { role: "start", cell: s, problem });
        }
        if let Some(&g) = goals.first() {
            if label[grid.index(s)] != label[grid.index(g)] {
                return Err(PlanError::InvalidPoint {
                    role: "start",
                    cell: s,
                    problem: PointProblem::Unreachable { from: vec![0] },
                });
            }
        }
        if let Some(o) = spacing.conflict(s) {
            let j = starts[..i].iter().position(|&p| p == o).unwrap_or(0);
            return Err(PlanError::InvalidParameter {
                name: "starts",
                message: format!(
                    "robots {j} and {i} start at ({}, {}) and ({}, {}), closer than twice the robot radius {radius}",
                    o.x, o.y, s.x, s.y
                ),
            });
        }
        spacing.insert(s);
    }
    Ok(())
}

/// Default starts (the goals already checked): `m` distinct free cells of the goals' component, no goal among them,
/// pairwise at least 2 r apart, drawn with the seed.
///
/// # Errors
/// [`PlanError::NotEnoughFreeCells`] for more robots
/// than free cells; [`PlanError::InvalidParameter`] if they cannot be spaced.
pub fn default_starts(model: &CollisionModel, goals: &[Cell], m: usize, radius: f64, seed: u64) -> Result<Vec<Cell>> {
    let grid = model.grid();
    let (label, _) = components(model);
    let home = goals.first().map_or(NOT_FREE, |&g| label[grid.index(g)]);
    let goal_cells: HashSet<Cell> = goals.iter().copied().collect();
    let mut cells: Vec<usize> = (0..grid.cell_count())
        .filter(|&i| label[i] != NOT_FREE && label[i] == home && !goal_cells.contains(&grid.cell(i)))
        .collect();
    let available = cells.len();
    // each start takes a cell of its own: refuse an impossible count before any drawing
    if m > available {
        return Err(PlanError::NotEnoughFreeCells { what: "robot starts", requested: m, available });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_57a7);
    let mut out: Vec<Cell> = Vec::with_capacity(m);
    let mut spacing = StartSpacing::new(radius);
    while out.len() < m && !cells.is_empty() {
        let k = rng.random_range(0..cells.len());
        let c = grid.cell(cells.swap_remove(k));
        if spacing.conflict(c).is_none() {
            spacing.insert(c);
            out.push(c);
        }
    }
    if out.len() < m {
        return Err(PlanError::InvalidParameter {
            name: "robots",
            message: format!(
                "{m} (only {} robot starts fit pairwise 2 x robot radius = {} cells apart in the free region of {available} cells; give fewer robots, a smaller robot radius, or the starts)",
                out.len(),
                2.0 * radius
            ),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::grid::OccupancyGrid;
    use crate::options::FleetMode;
    use crate::problem::goals::MAX_GOALS;
    use crate::problem::{FleetProblem, Starts};
    use crate::settings::FleetSettings;
    use std::sync::Arc;

    fn open_model(side: usize) -> CollisionModel {
        let grid = OccupancyGrid::new(side, side, vec![false; side * side], side * side).unwrap();
        CollisionModel::new(Arc::new(grid), 0.5).unwrap()
    }

    /// More robots than cells is refused before any start is drawn (it used to take minutes
    /// on a 512x512 map, quadratic in the map).
    #[test]
    fn an_impossible_robot_count_is_refused_at_once() {
        let model = open_model(512);
        let goals = [Cell::new(0, 0), Cell::new(10, 10)];
        let err = default_starts(&model, &goals, 1_000_000, 0.5, 1).unwrap_err();
        assert!(
            matches!(err, PlanError::NotEnoughFreeCells { requested: 1_000_000, available, .. } if available == 512 * 512 - 2),
            "{err}"
        );
    }

    /// Filling a map with starts is linear: every free cell but the goals gets one.
    #[test]
    fn starts_fill_every_free_cell_when_asked() {
        let model = open_model(128);
        let goals = [Cell::new(0, 0), Cell::new(10, 10)];
        let starts = default_starts(&model, &goals, 128 * 128 - 2, 0.5, 7).unwrap();
        let distinct: HashSet<Cell> = starts.iter().copied().collect();
        assert_eq!(distinct.len(), 128 * 128 - 2);
        assert!(!goals.iter().any(|g| distinct.contains(g)));
        validate_starts(&model, &starts, &goals, 0.5).unwrap();
    }

    #[test]
    fn robots_and_goals_share_the_matrix_limit() {
        let model = open_model(160);
        let goals = [Cell::new(0, 0), Cell::new(10, 10)];
        let starts = default_starts(&model, &goals, MAX_GOALS - 1, 0.5, 1).unwrap();
        let settings = FleetSettings { mode: FleetMode::Split, radius: Some(0.5), ..FleetSettings::default() };
        let err = FleetProblem::new(Arc::new(model), goals.to_vec(), Starts::Given(starts), settings).unwrap_err();
        assert!(matches!(err, PlanError::InvalidParameter { name: "robots", .. }), "{err}");
    }

    #[test]
    fn starts_keep_twice_the_radius() {
        let model = open_model(40);
        let goals = [Cell::new(0, 0), Cell::new(10, 10)];
        let starts = default_starts(&model, &goals, 30, 1.5, 3).unwrap();
        for (i, a) in starts.iter().enumerate() {
            for b in &starts[..i] {
                assert!(a.centre().distance(b.centre()) >= 3.0 - 1e-9);
            }
        }
        let err = default_starts(&model, &goals, 400, 1.5, 3).unwrap_err();
        assert!(err.to_string().contains("robot starts fit pairwise 2 x robot radius = 3 cells apart"), "{err}");
        let close = [Cell::new(20, 20), Cell::new(22, 20)];
        assert!(validate_starts(&model, &close, &goals, 1.5).is_err());
    }
}
