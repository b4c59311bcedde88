//! Validation of goal sets and seeded random goals.

use std::collections::HashMap;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::cell::Cell;
use crate::error::{PlanError, PointProblem, Result};
use crate::map::collision::CollisionModel;
use crate::map::components::{components, NOT_FREE};

/// What is wrong with a single point, if anything: off the map, in an obstacle, or closer than
/// the clearance to one.
pub fn point_problem(model: &CollisionModel, cell: Cell) -> Option<PointProblem> {
    let grid = model.grid();
    if !grid.contains(cell.x, cell.y) {
        return Some(PointProblem::OffMap { width: grid.width(), height: grid.height() });
    }
    if grid.is_blocked(cell.x, cell.y) {
        return Some(PointProblem::InObstacle);
    }
    if !model.is_free_cell(cell) {
        return Some(PointProblem::TooClose { clearance: model.clearance() });
    }
    None
}

/// Checks a start or goal of a single query.
///
/// # Errors
/// [`PlanError::InvalidPoint`] naming the role and the problem.
pub fn validate_point(model: &CollisionModel, role: &'static str, cell: Cell) -> Result<()> {
    match point_problem(model, cell) {
        Some(problem) => Err(PlanError::InvalidPoint { role, cell, problem }),
        None => Ok(()),
    }
}

/// The most goals a plan or an ordering accepts: the orderings keep an n x n matrix of
/// distances, 3.2 GB at this size; more would exhaust the memory of a usual machine.
pub const MAX_GOALS: usize = 20_000;

/// Refuses more than [`MAX_GOALS`] goals before any matrix is allocated.
///
/// # Errors
/// [`PlanError::TooManyGoals`].
pub fn check_goal_count(count: usize) -> Result<()> {
    if count > MAX_GOALS {
        return Err(PlanError::TooManyGoals { count, limit: MAX_GOALS });
    }
    Ok(())
}

/// Checks a goal set: at least `min_goals` and at most [`MAX_GOALS`] goals, each free at the
/// clearance, no duplicates, all mutually reachable.
///
/// # Errors
/// [`PlanError::TooFewGoals`], [`PlanError::TooManyGoals`] or [`PlanError::InvalidGoal`] for
/// the first offending goal.
pub fn validate_goals(model: &CollisionModel, goals: &[Cell], min_goals: usize) -> Result<()> {
    if goals.len() < min_goals {
        return Err(PlanError::TooFewGoals { count: goals.len(), needed: min_goals });
    }
    check_goal_count(goals.len())?;
    let mut seen: HashMap<Cell, usize> = HashMap::with_capacity(goals.len());
    for (index, &cell) in goals.iter().enumerate() {
        if let Some(problem) = point_problem(model, cell) {
            return Err(PlanError::InvalidGoal { index, cell, problem });
        }
        if let Some(&first) = seen.get(&cell) {
            return Err(PlanError::InvalidGoal { index, cell, problem: PointProblem::Duplicate { first } });
        }
        seen.insert(cell, index);
    }
    check_reachable(model, goals)
}

/// All goals must lie in one connected component; the group holding most goals (earliest goal
/// on ties) is taken as the intended one and the first goal outside it is reported.
fn check_reachable(model: &CollisionModel, goals: &[Cell]) -> Result<()> {
    let (label, _) = components(model);
    let labels: Vec<u32> = goals.iter().map(|&g| label[model.grid().index(g)]).collect();
    // groups in order of their first goal; a map from label to group keeps this linear
    let mut groups: Vec<(u32, Vec<usize>)> = Vec::new();
    let mut group_of: HashMap<u32, usize> = HashMap::new();
    for (i, &l) in labels.iter().enumerate() {
        let g = *group_of.entry(l).or_insert_with(|| {
            groups.push((l, Vec::new()));
            groups.len() - 1
        });
        groups[g].1.push(i);
    }
    if groups.len() <= 1 {
        return Ok(());
    }
    let main = groups.iter().max_by(|a, b| a.1.len().cmp(&b.1.len()).then(b.1[0].cmp(&a.1[0]))).map(|g| g.0);
    let index = (0..goals.len()).find(|&i| Some(labels[i]) != main).unwrap_or(0);
    let from = groups.iter().find(|g| Some(g.0) == main).map(|g| g.1.clone()).unwrap_or_default();
    Err(PlanError::InvalidGoal { index, cell: goals[index], problem: PointProblem::Unreachable { from } })
}

/// `count` distinct random goals, free at the clearance and all in the largest connected free
/// region, drawn with a seeded ChaCha8 generator (the same seed gives the same goals on every
/// platform).
///
/// # Errors
/// [`PlanError::NotEnoughFreeCells`] if the region is smaller than `count`.
pub fn random_goals(model: &CollisionModel, count: usize, seed: u64) -> Result<Vec<Cell>> {
    let (label, sizes) = components(model);
    let largest = (0..sizes.len()).max_by(|&a, &b| sizes[a].cmp(&sizes[b]).then(b.cmp(&a)));
    let available = largest.map_or(0, |l| sizes[l]);
    if count > available {
        return Err(PlanError::NotEnoughFreeCells { what: "goals", requested: count, available });
    }
    let Some(largest) = largest else { return Ok(vec![]) };
    let mut cells: Vec<usize> =
        (0..label.len()).filter(|&i| label[i] != NOT_FREE && label[i] as usize == largest).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for i in 0..count {
        let j = rng.random_range(i..cells.len());
        cells.swap(i, j);
    }
    Ok(cells[..count].iter().map(|&i| model.grid().cell(i)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::grid::OccupancyGrid;

    fn grid() -> OccupancyGrid {
        OccupancyGrid::from_rows(&["...@...", "...@...", "...@..."]).unwrap()
    }

    #[test]
    fn too_many_goals_are_refused_before_any_matrix() {
        let side = 150;
        let g = OccupancyGrid::new(side, side, vec![false; side * side], side * side).unwrap();
        let m = CollisionModel::new(std::sync::Arc::new(g), 0.5).unwrap();
        let goals: Vec<Cell> =
            (0..side * side).map(|i| Cell::new((i % side) as i64, (i / side) as i64)).take(MAX_GOALS + 1).collect();
        assert!(
            matches!(validate_goals(&m, &goals, 2), Err(PlanError::TooManyGoals { count, limit: MAX_GOALS }) if count == MAX_GOALS + 1)
        );
        assert!(validate_goals(&m, &goals[..MAX_GOALS], 2).is_ok());
    }

    /// Goals spread over many components are grouped in linear time, and the largest group wins.
    #[test]
    fn unreachable_goals_among_many_components() {
        // every other column blocked: 50 one-cell-wide corridors
        let rows: Vec<String> =
            (0..5).map(|_| (0..100).map(|x| if x % 2 == 0 { '.' } else { '@' }).collect()).collect();
        let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
        let g = OccupancyGrid::from_rows(&rows).unwrap();
        let m = CollisionModel::new(std::sync::Arc::new(g), 0.0).unwrap();
        let mut goals: Vec<Cell> = (0..50).map(|k| Cell::new(2 * k, 0)).collect();
        goals.extend([Cell::new(98, 1), Cell::new(98, 2)]);
        let err = validate_goals(&m, &goals, 2).unwrap_err();
        assert!(
            matches!(err, PlanError::InvalidGoal { index: 0, problem: PointProblem::Unreachable { ref from }, .. } if from == &vec![49, 50, 51]),
            "{err}"
        );
    }

    #[test]
    fn each_goal_problem_is_named() {
        let g = grid();
        let m = CollisionModel::new(std::sync::Arc::new(g.clone()), 0.5).unwrap();
        let err = |goals: &[Cell]| validate_goals(&m, goals, 2).unwrap_err();
        assert_eq!(err(&[Cell::new(0, 0)]), PlanError::TooFewGoals { count: 1, needed: 2 });
        assert!(matches!(
            err(&[Cell::new(0, 0), Cell::new(7, 0)]),
            PlanError::InvalidGoal { index: 1, problem: PointProblem::OffMap { .. }, .. }
        ));
        assert!(matches!(
            err(&[Cell::new(0, 0), Cell::new(3, 1)]),
            PlanError::InvalidGoal { index: 1, problem: PointProblem::InObstacle, .. }
        ));
        assert!(matches!(
            err(&[Cell::new(0, 0), Cell::new(1, 1), Cell::new(0, 0)]),
            PlanError::InvalidGoal { index: 2, problem: PointProblem::Duplicate { first: 0 }, .. }
        ));
        let unreachable = err(&[Cell::new(0, 0), Cell::new(1, 1), Cell::new(5, 1)]);
        assert_eq!(
            unreachable,
            PlanError::InvalidGoal {
                index: 2,
                cell: Cell::new(5, 1),
                problem: PointProblem::Unreachable { from: vec![0, 1] }
            }
        );
        let wide = CollisionModel::new(std::sync::Arc::new(g.clone()), 1.0).unwrap();
        assert!(matches!(
            validate_goals(&wide, &[Cell::new(1, 1), Cell::new(2, 1)], 2),
            Err(PlanError::InvalidGoal { index: 1, problem: PointProblem::TooClose { .. }, .. })
        ));
    }

    #[test]
    fn random_goals_are_seeded_distinct_and_connected() {
        let g = OccupancyGrid::from_rows(&["..@......", "..@......", "..@......"]).unwrap();
        let m = CollisionModel::new(std::sync::Arc::new(g.clone()), 0.5).unwrap();
        let a = random_goals(&m, 10, 7).unwrap();
        assert_eq!(a, random_goals(&m, 10, 7).unwrap());
        assert_ne!(a, random_goals(&m, 10, 8).unwrap());
        assert!(validate_goals(&m, &a, 2).is_ok());
        assert!(a.iter().all(|c| c.x > 2));
        assert_eq!(
            random_goals(&m, 19, 0).unwrap_err(),
            PlanError::NotEnoughFreeCells { what: "goals", requested: 19, available: 18 }
        );
    }
}
