//! The Boundary Node Method (BNM): the paper's initial feasible path.
//!
//! The robot is the centre node p5 of a nine-node 3x3 element; the eight boundary nodes sit at
//! unit offsets (Eq. 4, v_x = v_y = 1). Each iteration the robot moves to the free, unvisited
//! boundary node of lowest potential if it is lower than its own (ties: the first in
//! [`DIRECTIONS`] order). A node is free iff the unit move to it is a free segment of the
//! collision model (its cell keeps the clearance and the move cuts no corner).
//!
//! When no boundary node is lower (the paper's Figure 4) the robot follows the obstacle
//! boundary until it stands on a cell lower than the cell where it was blocked that has a lower
//! free boundary node; then it descends again. Which side to follow is the choice the paper
//! leaves open: both sides are followed (in thought) up to their leave points and the shorter
//! walk is taken, ties going to the side whose first move has the lower potential. Every
//! blocking cell is lower than the one before, so this ends. A boundary-following state (cell,
//! heading) seen twice means that side cannot pass; if both sides loop the segment fails. A step
//! budget guards against anything else; a returned path never collides.

use std::collections::HashSet;

use crate::cell::Cell;
use crate::map::collision::{CollisionModel, DIRECTIONS};
use crate::segment::potential::Potential;
use crate::settings::PotentialKind;
use crate::termination::{Stop, Termination, POLL_EVERY};

/// Moves of the step budget per cell of the grid. The budget only guards against a run that
/// does not end: a descent visits each cell at most once and each boundary-following phase
/// walks around an obstacle on both sides, so a run that ends stays well inside it.
const STEPS_PER_CELL: usize = 32;

/// Moves of the step budget on top of [`STEPS_PER_CELL`], for tiny grids.
const STEPS_MIN: usize = 1024;

/// Turns (in eighths, toward the obstacle side first) tried by a boundary-following move from
/// its heading: hug the obstacle (two eighths toward it), then turn outward up to the reverse.
const FOLLOW_TURNS: [i64; 7] = [2, 1, 0, -1, -2, -3, -4];

/// Outcome of a BNM run.
#[derive(Debug, Clone, PartialEq)]
pub enum BnmStatus {
    /// The goal was reached.
    Reached,
    /// The method gave up; the message says where and why.
    Failed(String),
    /// The run stopped the method before it was done.
    Stopped(Stop),
}

/// The initial feasible path of one segment.
#[derive(Debug, Clone, PartialEq)]
pub struct BnmPath {
    /// Whether the goal was reached.
    pub status: BnmStatus,
    /// The visited cells, start first (the goal last when reached).
    pub cells: Vec<Cell>,
    /// Number of boundary-following phases.
    pub detours: usize,
}

/// Reusable BNM state (visited marks by generation stamp).
#[derive(Debug, Clone)]
pub struct Bnm {
    visited: Vec<u32>,
    generation: u32,
}

/// One run: the model, the potential and the marks.
struct Run<'a> {
    model: &'a CollisionModel,
    potential: Potential,
    visited: &'a mut [u32],
    generation: u32,
    steps: usize,
    steps_left: usize,
    stop: &'a Termination,
    /// Why the run stopped, once it has.
    stopped: Option<Stop>,
}

impl Run<'_> {
    /// Whether another move may be taken: the budget is not spent and the run goes on
    /// (polled every [`POLL_EVERY`] moves). The caller then spends the move.
    fn may_step(&mut self) -> bool {
        if self.steps_left == 0 || self.stopped.is_some() {
            return false;
        }
        if (self.steps - self.steps_left) % POLL_EVERY == 0 {
            self.stopped = self.stop.reason();
        }
        self.stopped.is_none()
    }

    fn pot(&self, i: usize) -> f64 {
        self.potential.at(self.model.grid().cell(i).centre())
    }

    fn neighbour(&self, i: usize, k: usize) -> usize {
        let (dx, dy) = DIRECTIONS[k];
        (i as i64 + dy * self.model.grid().width() as i64 + dx) as usize
    }

    /// The free, unvisited boundary node of lowest potential below the robot's own.
    fn best_lower(&self, i: usize) -> Option<usize> {
        let mut best: Option<(f64, usize)> = None;
        let here = self.pot(i);
        for k in 0..8 {
            if !self.model.can_move(i, k) {
                continue;
            }
            let j = self.neighbour(i, k);
            let e = self.pot(j);
            if self.visited[j] != self.generation && e < here && best.is_none_or(|(b, _)| e < b) {
                best = Some((e, j));
            }
        }
        best.map(|(_, j)| j)
    }

    /// The direction the potential pulls toward, obstacles ignored.
    fn desired_heading(&self, i: usize) -> usize {
        let cell = self.model.grid().cell(i);
        let pot_at = |k: usize| {
            let (dx, dy) = DIRECTIONS[k];
            self.potential.at(Cell::new(cell.x + dx, cell.y + dy).centre())
        };
        (0..8).min_by(|&a, &b| pot_at(a).total_cmp(&pot_at(b))).unwrap_or(0)
    }

    /// The next boundary-following move: from heading `h`, with the obstacle on side `s`,
    /// the first free direction turning from the obstacle side outward.
    fn follow_step(&self, i: usize, h: usize, s: i64) -> Option<usize> {
        FOLLOW_TURNS.into_iter().map(|r| (h as i64 + s * r).rem_euclid(8) as usize).find(|&k| self.model.can_move(i, k))
    }

    /// Follows the boundary from the blocking cell `hit` on side `s`. Returns the walked cells
    /// (without `hit`) up to a leave cell or the goal, or `None` if a state repeats.
    fn follow(&mut self, hit: usize, goal: usize, s: i64) -> Option<Vec<usize>> {
        let blocked_at = self.pot(hit);
        let mut heading = (self.desired_heading(hit) as i64 - 2 * s).rem_euclid(8) as usize;
        let mut seen = HashSet::new();
        let mut walked = Vec::new();
        let mut i = hit;
        loop {
            if !self.may_step() || !seen.insert((i, heading)) {
                return None;
            }
            self.steps_left -= 1;
            let k = self.follow_step(i, heading, s)?;
            i = self.neighbour(i, k);
            heading = k;
            walked.push(i);
            if i == goal || (self.pot(i) < blocked_at && self.best_lower(i).is_some()) {
                return Some(walked);
            }
        }
    }

    /// The side whose first boundary-following move is lower (ties: +1).
    fn preferred_sides(&self, hit: usize) -> [i64; 2] {
        let first = |s: i64| {
            let h = (self.desired_heading(hit) as i64 - 2 * s).rem_euclid(8) as usize;
            self.follow_step(hit, h, s).map_or(f64::INFINITY, |k| self.pot(self.neighbour(hit, k)))
        };
        if first(-1) < first(1) {
            [-1, 1]
        } else {
            [1, -1]
        }
    }
}

impl Bnm {
    /// State for grids of `cells` cells.
    pub fn new(cells: usize) -> Self {
        Self { visited: vec![0; cells], generation: 0 }
    }

    /// The initial feasible path from `start` to `goal` under the potential `kind`. Both must
    /// be free cells of the model. When `stop` ends the run first the answer is
    /// [`BnmStatus::Stopped`] with the cells visited so far.
    pub fn find_path(
        &mut self,
        model: &CollisionModel,
        start: Cell,
        goal: Cell,
        kind: PotentialKind,
        stop: &Termination,
    ) -> BnmPath {
        let grid = model.grid();
        if !model.is_free_cell(start) || !model.is_free_cell(goal) {
            let msg = "start or goal is not a free cell".to_string();
            return BnmPath { status: BnmStatus::Failed(msg), cells: vec![], detours: 0 };
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.visited.fill(0);
            self.generation = 1;
        }
        let potential = Potential::new(kind, start.centre(), goal.centre());
        let steps = STEPS_PER_CELL * grid.cell_count() + STEPS_MIN;
        let mut run = Run {
            model,
            potential,
            visited: &mut self.visited,
            generation: self.generation,
            steps,
            steps_left: steps,
            stop,
            stopped: None,
        };
        let (s, t) = (grid.index(start), grid.index(goal));
        let mut path = vec![s];
        run.visited[s] = run.generation;
        let mut detours = 0;
        let mut i = s;
        while i != t {
            if !run.may_step() {
                if let Some(why) = run.stopped {
                    return BnmPath { status: BnmStatus::Stopped(why), ..failed(grid, &path, detours, String::new()) };
                }
                return failed(grid, &path, detours, format!("step budget of {steps} moves exhausted"));
            }
            run.steps_left -= 1;
            if let Some(j) = run.best_lower(i) {
                run.visited[j] = run.generation;
                path.push(j);
                i = j;
                continue;
            }
            detours += 1;
            // Both sides are followed (the robot "looks" before it moves) and the shorter walk
            // to a leave point is taken; ties go to the side the boundary nodes favour.
            let sides = run.preferred_sides(i);
            let walks: Vec<Vec<usize>> = sides.iter().filter_map(|&side| run.follow(i, t, side)).collect();
            if let Some(why) = run.stopped {
                return BnmPath { status: BnmStatus::Stopped(why), ..failed(grid, &path, detours, String::new()) };
            }
            let Some(walked) = walks.into_iter().min_by_key(Vec::len) else {
                let c = grid.cell(i);
                let msg = format!("blocked at ({}, {}): following the obstacle boundary on either side returns to a state already visited", c.x, c.y);
                return failed(grid, &path, detours, msg);
            };
            for &j in &walked {
                run.visited[j] = run.generation;
            }
            i = *walked.last().unwrap_or(&i);
            path.extend(walked);
        }
        BnmPath { status: BnmStatus::Reached, cells: path.iter().map(|&j| grid.cell(j)).collect(), detours }
    }
}

fn failed(grid: &crate::map::grid::OccupancyGrid, path: &[usize], detours: usize, message: String) -> BnmPath {
    BnmPath { status: BnmStatus::Failed(message), cells: path.iter().map(|&j| grid.cell(j)).collect(), detours }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::grid::OccupancyGrid;
    use std::sync::Arc;

    fn run(rows: &[&str], a: (i64, i64), b: (i64, i64)) -> (BnmPath, CollisionModel) {
        let grid = Arc::new(OccupancyGrid::from_rows(rows).unwrap());
        let model = CollisionModel::new(grid.clone(), 0.5).unwrap();
        let path = Bnm::new(grid.cell_count()).find_path(
            &model,
            Cell::new(a.0, a.1),
            Cell::new(b.0, b.1),
            PotentialKind::DEFAULT,
            &Termination::never(),
        );
        (path, model)
    }

    fn assert_valid(path: &BnmPath, model: &CollisionModel) {
        for w in path.cells.windows(2) {
            assert!(model.is_free_segment(w[0].centre(), w[1].centre()), "{:?} -> {:?}", w[0], w[1]);
            assert!((w[0].x - w[1].x).abs() <= 1 && (w[0].y - w[1].y).abs() <= 1);
        }
    }

    #[test]
    fn straight_line_in_free_space() {
        let (p, _) = run(&["........", "........", "........"], (0, 1), (7, 1));
        assert_eq!(p.status, BnmStatus::Reached);
        assert_eq!(p.cells.len(), 8);
        assert_eq!(p.detours, 0);
    }

    #[test]
    fn passes_a_vertical_wall() {
        let rows = ["..........", "....@.....", "....@.....", "....@.....", "....@.....", ".........."];
        let (p, m) = run(&rows, (1, 3), (8, 3));
        assert_eq!(p.status, BnmStatus::Reached);
        assert!(p.detours >= 1);
        assert_valid(&p, &m);
        assert_eq!(p.cells.last(), Some(&Cell::new(8, 3)));
    }

    #[test]
    fn escapes_a_cup() {
        let rows = ["............", "...@@@@@@...", "........@...", "........@...", "...@@@@@@...", "............"];
        let (p, m) = run(&rows, (5, 2), (11, 3));
        assert_eq!(p.status, BnmStatus::Reached, "{:?}", p.status);
        assert_valid(&p, &m);
    }

    #[test]
    fn walled_off_goal_fails_without_looping() {
        let rows = [".....@...", ".....@...", ".....@...", ".....@..."];
        let (p, m) = run(&rows, (1, 1), (8, 1));
        assert!(matches!(p.status, BnmStatus::Failed(_)));
        assert_valid(&p, &m);
    }
}
