//! Jump point search (JPS): A* over jump points of the 8-connected grid without corner
//! cutting, with the same optimal lengths as [`AStar`] and far fewer expansions.
//!
//! The graph searched is the standard one: a straight move joins two free cells, a diagonal
//! move needs the two cells beside it free too (the MovingAI rule, which is the collision
//! model's at clearance 0.5). On that graph the pruning rules of Harabor and Grastien's JPS
//! for grids without corner cutting hold:
//!
//! * a straight step in direction `d` keeps going in `d`; the side cell `n + s` (`s`
//!   perpendicular to `d`) is a *forced* neighbour, and with it the diagonal `d + s`, when it
//!   is free while the cell behind it, `n - d + s`, is blocked (otherwise `n + s` is reached
//!   from behind by a diagonal move at least as short);
//! * a diagonal step `(dx, dy)` continues in `dx`, `dy` and `(dx, dy)`; without corner cutting
//!   it has no forced neighbours (the cells beside a diagonal move are free);
//! * a straight jump stops at the goal, at a blocked cell (nothing found) or at a cell with a
//!   forced neighbour; a diagonal jump stops at the goal or at a cell from which a straight
//!   jump in either of its two components finds something.
//!
//! Straight jumps are table lookups: per cell and straight direction, the steps to the next
//! jump point or to the wall (the straight half of JPS+), each row or column filled the first
//! time a search looks along it. The path is expanded between jump points into the usual
//! chain of unit moves, so the rest of the pipeline (enhancement, checker) sees an ordinary
//! cell path.
//!
//! A model whose free moves are not this graph (clearance 0, which lets a diagonal touch a
//! corner, or a clearance whose move masks differ from the rule above anywhere) is searched by
//! plain A* instead: the pruning rules assume the uniform moves, and [`Jps::prunes`] tells
//! which case a model is.

use super::astar::{index_deltas, AStar};
use super::{GridPath, SearchStatus};
use crate::cell::{cell_path_length, Cell};
use crate::map::collision::{CollisionModel, DIRECTIONS};
use crate::queue::{GridQueue, Octile};
use crate::termination::{Termination, POLL_EVERY};

/// The parent of the start cell: no cell.
const NONE: u32 = u32::MAX;

/// The direction of the start cell: every move is a successor.
const ANY: u8 = 8;

/// What a search knows of one jump point, as five words (zero: never touched, as in A*):
/// the cost so far (straight and diagonal moves), the parent, the stamp and the direction of
/// the jump that reached the cell (an index into [`DIRECTIONS`], or [`ANY`]).
type Record = [u32; 5];

/// The fields of a [`Record`].
const PARENT: usize = 2;
const STAMP: usize = 3;
const DIR: usize = 4;

fn record(g: Octile, parent: u32, stamp: u32, dir: u8) -> Record {
    [g.straight, g.diagonal, parent, stamp, u32::from(dir)]
}

fn cost(r: &Record) -> Octile {
    Octile { straight: r[0], diagonal: r[1] }
}

/// A jump-distance entry with this bit set: a jump point lies that many steps ahead.
const FOUND: u16 = 1 << 15;

/// The longest run one entry describes; the entry `LIMIT` (without [`FOUND`]) means `LIMIT`
/// free steps without a stop, the lookup continuing at the cell that far ahead.
const LIMIT: u16 = FOUND - 1;

/// The straight jumps of the free cells (the straight half of JPS+): per cell and straight
/// direction (east, south, west, north: [`DIRECTIONS`] index `k / 2`), the steps to the first
/// cell with a forced neighbour (with [`FOUND`]) or the free steps before a blocked cell
/// (without). A jump is then a lookup and a check whether the goal lies on the run; a diagonal
/// jump makes two per step. Each line (a row for east and west, a column for south and north)
/// is filled the first time a search looks along it, so a one-off query pays for the lines it
/// crosses, not for the map.
#[derive(Debug, Clone)]
struct Jumps {
    width: usize,
    height: usize,
    table: Vec<u16>,
    /// Per row, bit `q` set when the row's entries of direction `q` (0 or 2) are filled.
    rows: Vec<u8>,
    /// Per column, the same for directions 1 and 3.
    columns: Vec<u8>,
}

impl Jumps {
    fn new(width: usize, height: usize) -> Self {
        Self { width, height, table: vec![0; 4 * width * height], rows: vec![0; height], columns: vec![0; width] }
    }

    /// Fills the entries of direction `q` along the line through `(x, y)` unless done.
    #[inline]
    fn ensure(&mut self, model: &CollisionModel, q: usize, x: usize, y: usize) {
        let (done, line) = if q % 2 == 0 { (&mut self.rows[y], y) } else { (&mut self.columns[x], x) };
        if *done & (1 << q) == 0 {
            *done |= 1 << q;
            self.fill(model, q, line);
        }
    }

    /// The entries of direction `q` along row or column `line`, each cell after the one ahead.
    fn fill(&mut self, model: &CollisionModel, q: usize, line: usize) {
        let (w, h) = (self.width, self.height);
        let (dx, dy) = DIRECTIONS[2 * q];
        let (sx, sy) = (-dy, dx);
        let free = |x: i64, y: i64| model.is_free_cell(Cell::new(x, y));
        let len = if dx == 0 { h } else { w };
        for t in 0..len {
            // the first cell visited is the last one in the direction of travel
            let along = if dx + dy > 0 { len - 1 - t } else { t };
            let (x, y) = if dx == 0 { (line, along) } else { (along, line) };
            let (cx, cy) = (x as i64, y as i64);
            let (nx, ny) = (cx + dx, cy + dy);
            let entry = if !free(cx, cy) || !free(nx, ny) {
                0
            } else if (free(nx + sx, ny + sy) && !free(cx + sx, cy + sy))
                || (free(nx - sx, ny - sy) && !free(cx - sx, cy - sy))
            {
                FOUND | 1
            } else {
                // one step more than the cell ahead, or a run too long for one entry
                let ahead = self.table[4 * (ny as usize * w + nx as usize) + q];
                let steps = ahead & LIMIT;
                if steps == LIMIT || (ahead & FOUND == 0 && steps + 1 == LIMIT) {
                    LIMIT
                } else {
                    ahead + 1
                }
            };
            self.table[4 * (y * w + x) + q] = entry;
        }
    }

    /// The next jump point from cell `i` at `(x, y)` in straight direction `k`: its distance
    /// in cells (the goal counts as one), `None` if a blocked cell comes first.
    #[inline]
    fn straight(
        &mut self,
        model: &CollisionModel,
        i: usize,
        x: usize,
        y: usize,
        k: usize,
        goal: (usize, usize),
    ) -> Option<usize> {
        let goal_at = match k {
            0 => (goal.1 == y && goal.0 > x).then(|| goal.0 - x),
            2 => (goal.0 == x && goal.1 > y).then(|| goal.1 - y),
            4 => (goal.1 == y && goal.0 < x).then(|| x - goal.0),
            _ => (goal.0 == x && goal.1 < y).then(|| y - goal.1),
        };
        let q = k / 2;
        self.ensure(model, q, x, y);
        let mut entry = self.table[4 * i + q];
        let mut base = 0;
        loop {
            let steps = base + usize::from(entry & LIMIT);
            if let Some(m) = goal_at {
                if m <= steps {
                    return Some(m);
                }
            }
            if entry & FOUND != 0 {
                return Some(steps);
            }
            if entry != LIMIT {
                return None;
            }
            base = steps;
            let (dx, dy) = DIRECTIONS[k];
            let (ax, ay) = (x as i64 + dx * base as i64, y as i64 + dy * base as i64);
            entry = self.table[4 * (ay as usize * self.width + ax as usize) + q];
        }
    }
}

/// Reusable jump point search over one collision model: the jump tables of its free cells and
/// the search records, built once ([`Jps::new`]) and reused across queries.
#[derive(Debug, Clone)]
pub struct Jps {
    /// `None` when the model's moves are not the uniform graph: A* answers then.
    scans: Option<Jumps>,
    nodes: Vec<Record>,
    open: GridQueue,
    generation: u32,
    astar: Option<AStar>,
}

/// Whether every free-move mask of the model is the standard no-corner-cutting one of its
/// free cells: straight moves between free cells, diagonal moves whose 2x2 block is free.
///
/// At clearance 0.5 it always is, without looking: a cell centre is free iff its cell is not
/// blocked (the nearest blocked square is at least 0.5 away), a straight move between free
/// cells stays 0.5 from every blocked square, and a diagonal move passes through the corner
/// shared by its two side cells (so needs both free) and otherwise stays at least
/// sqrt(0.5) > 0.5 from every square outside its 2x2 block.
fn uniform_moves(model: &CollisionModel) -> bool {
    model.clearance() == 0.5 || masks_are_uniform(model)
}

/// [`uniform_moves`] by looking at every cell.
fn masks_are_uniform(model: &CollisionModel) -> bool {
    let grid = model.grid();
    (0..grid.cell_count()).all(|i| {
        let c = grid.cell(i);
        let free = |dx: i64, dy: i64| model.is_free_cell(Cell::new(c.x + dx, c.y + dy));
        let mut mask = 0u8;
        if free(0, 0) {
            for (k, &(dx, dy)) in DIRECTIONS.iter().enumerate() {
                if free(dx, dy) && (dx == 0 || dy == 0 || (free(dx, 0) && free(0, dy))) {
                    mask |= 1 << k;
                }
            }
        }
        mask == model.move_mask_of(i)
    })
}

impl Jps {
    /// Search state for `model`: the uniform-move check (none at clearance 0.5, O(cells)
    /// otherwise) and zeroed records and jump tables, filled as searches need them.
    pub fn new(model: &CollisionModel) -> Self {
        let (w, h) = (model.grid().width(), model.grid().height());
        let scans = uniform_moves(model).then(|| Jumps::new(w, h));
        let nodes = if scans.is_some() { vec![[0; 5]; model.grid().cell_count()] } else { Vec::new() };
        Self { scans, nodes, open: GridQueue::default(), generation: 0, astar: None }
    }

    /// Whether the model's moves are the uniform graph, so that the search prunes by jump
    /// points; `false` means every query is answered by A*.
    pub fn prunes(&self) -> bool {
        self.scans.is_some()
    }

    fn next_generation(&mut self) -> u32 {
        if self.generation >= u32::MAX - 2 {
            for node in &mut self.nodes {
                node[STAMP] = 0;
            }
            self.generation = 0;
        }
        self.generation += 2;
        self.generation
    }

    /// Shortest 8-connected path from `start` to `goal` on `model` (the model this state was
    /// built for), expanded into unit moves; the same length as [`AStar::find_path`]. Both
    /// cells must be free; otherwise the answer is [`SearchStatus::NoPath`]. When `stop` ends
    /// the run first the answer is [`SearchStatus::Stopped`].
    ///
    /// # Panics
    /// If `model` is not the size of the model the state was built for.
    pub fn find_path(&mut self, model: &CollisionModel, start: Cell, goal: Cell, stop: &Termination) -> GridPath {
        let Some(scans) = &self.scans else {
            let cells = model.grid().cell_count();
            return self.astar.get_or_insert_with(|| AStar::new(cells)).find_path(model, start, goal, stop);
        };
        let grid = model.grid();
        assert!(grid.width() == scans.width && grid.height() == scans.height, "JPS state built for another grid");
        let none = |status, expanded| GridPath { status, cells: vec![], length: f64::INFINITY, expanded };
        if !model.is_free_cell(start) || !model.is_free_cell(goal) {
            return none(SearchStatus::NoPath, 0);
        }
        let open_stamp = self.next_generation();
        let closed_stamp = open_stamp + 1;
        let Some(scans) = self.scans.as_mut() else { unreachable!("checked above") };
        let width = grid.width();
        let deltas = index_deltas(width);
        let target = (goal.x as usize, goal.y as usize);
        let (s, t) = (grid.index(start), grid.index(goal));
        let nodes = &mut self.nodes;
        let open = &mut self.open;
        open.clear();
        nodes[s] = record(Octile::default(), NONE, open_stamp, ANY);
        let h = |x: usize, y: usize| Octile::between(x.abs_diff(target.0) as u32, y.abs_diff(target.1) as u32);
        open.push(h(start.x as usize, start.y as usize).value(), 0.0, s as u32);
        let mut expanded = 0;
        while let Some(index) = open.pop() {
            let i = index as usize;
            let node = nodes[i];
            if node[STAMP] == closed_stamp {
                continue;
            }
            if expanded % POLL_EVERY == 0 {
                if let Some(why) = stop.reason() {
                    return none(SearchStatus::Stopped(why), expanded);
                }
            }
            nodes[i][STAMP] = closed_stamp;
            expanded += 1;
            if i == t {
                let cells = trace(nodes, width, t);
                return GridPath { status: SearchStatus::Found, length: cell_path_length(&cells), cells, expanded };
            }
            let (x, y) = (i % width, i / width);
            let mut dirs = successors(model, &deltas, i, node[DIR] as u8) & model.move_mask_of(i);
            while dirs != 0 {
                let k = dirs.trailing_zeros() as usize;
                dirs &= dirs - 1;
                let (dx, dy) = DIRECTIONS[k];
                let steps = if k % 2 == 0 {
                    scans.straight(model, i, x, y, k, target)
                } else {
                    diagonal_jump(model, scans, &deltas, (i, x, y), k, target)
                };
                let Some(steps) = steps else { continue };
                let j = i.wrapping_add_signed(deltas[k] * steps as isize);
                let next = &mut nodes[j];
                if next[STAMP] == closed_stamp {
                    continue;
                }
                let step = if k % 2 == 0 {
                    Octile { straight: steps as u32, diagonal: 0 }
                } else {
                    Octile { straight: 0, diagonal: steps as u32 }
                };
                let ng = cost(&node).plus(step);
                let g = ng.value();
                if next[STAMP] == open_stamp && g >= cost(next).value() {
                    continue;
                }
                *next = record(ng, index, open_stamp, k as u8);
                let (nx, ny) = (
                    x.wrapping_add_signed(dx as isize * steps as isize),
                    y.wrapping_add_signed(dy as isize * steps as isize),
                );
                open.push(ng.plus(h(nx, ny)).value(), g, j as u32);
            }
        }
        none(SearchStatus::NoPath, expanded)
    }
}

/// The directions worth jumping in from cell `i` reached in direction `dir` (before the
/// cell's own move mask): natural and forced neighbours, as a mask over [`DIRECTIONS`].
///
/// A side cell `i + s` of a straight arrival is forced when it is free (the move `s` from
/// `i` is free) while the cell behind it is blocked; the cell behind `i`, `i - d`, is free
/// (the jump ran over it), so that is: the move `s` from `i - d` is not free.
#[inline]
fn successors(model: &CollisionModel, deltas: &[isize; 8], i: usize, dir: u8) -> u8 {
    if dir == ANY {
        return 0xff;
    }
    let k = dir as usize;
    if k % 2 == 1 {
        // diagonal: straight on, and its two components (the neighbouring directions)
        return (1 << k) | (1 << ((k + 1) % 8)) | (1 << ((k + 7) % 8));
    }
    let here = model.move_mask_of(i);
    let behind = model.move_mask_of(i.wrapping_add_signed(-deltas[k]));
    let mut dirs = 1u8 << k;
    // the two perpendicular directions, k + 2 and k - 2, with the diagonals between
    for (side, diagonal) in [((k + 2) % 8, (k + 1) % 8), ((k + 6) % 8, (k + 7) % 8)] {
        if here & !behind & (1 << side) != 0 {
            dirs |= (1 << side) | (1 << diagonal);
        }
    }
    dirs
}

/// The next jump point from cell `i` in diagonal direction `k`: its distance in diagonal
/// steps, `None` if the diagonal runs into a wall first.
#[inline]
fn diagonal_jump(
    model: &CollisionModel,
    scans: &mut Jumps,
    deltas: &[isize; 8],
    (i, x, y): (usize, usize, usize),
    k: usize,
    goal: (usize, usize),
) -> Option<usize> {
    let (dx, dy) = DIRECTIONS[k];
    let (horizontal, vertical) = (if dx > 0 { 0 } else { 4 }, if dy > 0 { 2 } else { 6 });
    let (mut x, mut y) = (x, y);
    let mut at = i;
    let mut steps = 0;
    while model.can_move(at, k) {
        at = at.wrapping_add_signed(deltas[k]);
        x = x.wrapping_add_signed(dx as isize);
        y = y.wrapping_add_signed(dy as isize);
        steps += 1;
        if (x, y) == goal
            || scans.straight(model, at, x, y, horizontal, goal).is_some()
            || scans.straight(model, at, x, y, vertical, goal).is_some()
        {
            return Some(steps);
        }
    }
    None
}

/// The cells from the start to `goal`: the jump points, with the unit moves between them.
fn trace(nodes: &[Record], width: usize, goal: usize) -> Vec<Cell> {
    let cell = |i: usize| Cell::new((i % width) as i64, (i / width) as i64);
    let mut points = vec![cell(goal)];
    let mut i = goal;
    while nodes[i][PARENT] != NONE {
        i = nodes[i][PARENT] as usize;
        points.push(cell(i));
    }
    points.reverse();
    let mut cells = Vec::with_capacity(points.len());
    cells.push(points[0]);
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (sx, sy) = ((b.x - a.x).signum(), (b.y - a.y).signum());
        let mut c = a;
        while c != b {
            c = Cell::new(c.x + sx, c.y + sy);
            cells.push(c);
        }
    }
    cells
}

/// One-off jump point search that runs to the end; see [`Jps::find_path`].
///
/// ```
/// use multigoal_core::{map::collision::CollisionModel, segment::jps::jps, Cell, OccupancyGrid};
/// let grid = OccupancyGrid::from_rows(&["....", ".@@.", "...."]).unwrap();
/// let model = CollisionModel::new(std::sync::Arc::new(grid.clone()), 0.5).unwrap();
/// let path = jps(&model, Cell::new(0, 1), Cell::new(3, 1));
/// // No corner cutting at clearance 0.5: up, three cells across, down.
/// assert!((path.length - 5.0).abs() < 1e-12);
/// assert_eq!(path.cells.len(), 6);
/// ```
pub fn jps(model: &CollisionModel, start: Cell, goal: Cell) -> GridPath {
    Jps::new(model).find_path(model, start, goal, &Termination::never())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::distance_field::distance_field;
    use crate::map::grid::OccupancyGrid;
    use crate::segment::astar::astar;
    use proptest::prelude::*;
    use std::sync::Arc;

    /// Whether consecutive cells are free unit moves of the model.
    fn is_move_chain(model: &CollisionModel, cells: &[Cell]) -> bool {
        let grid = model.grid();
        cells.windows(2).all(|w| {
            let d = (w[1].x - w[0].x, w[1].y - w[0].y);
            DIRECTIONS.iter().position(|&k| k == d).is_some_and(|k| model.can_move(grid.index(w[0]), k))
        })
    }

    fn model(rows: &[&str], clearance: f64) -> CollisionModel {
        CollisionModel::new(Arc::new(OccupancyGrid::from_rows(rows).unwrap()), clearance).unwrap()
    }

    #[test]
    fn detour_around_a_wall_expanded_into_unit_moves() {
        let m = model(&["....", ".@@.", "...."], 0.5);
        let path = jps(&m, Cell::new(0, 1), Cell::new(3, 1));
        assert!((path.length - 5.0).abs() < 1e-12, "{}", path.length);
        assert_eq!(path.cells.first(), Some(&Cell::new(0, 1)));
        assert_eq!(path.cells.last(), Some(&Cell::new(3, 1)));
        assert!(is_move_chain(&m, &path.cells));
    }

    #[test]
    fn start_equals_goal_and_walled_off_goal() {
        let m = model(&[".@.", ".@.", ".@."], 0.5);
        let same = jps(&m, Cell::new(0, 0), Cell::new(0, 0));
        assert_eq!((same.status, same.cells.len(), same.length), (SearchStatus::Found, 1, 0.0));
        let path = jps(&m, Cell::new(0, 0), Cell::new(2, 2));
        assert_eq!(path.status, SearchStatus::NoPath);
        assert!(path.cells.is_empty());
        assert_eq!(jps(&m, Cell::new(1, 0), Cell::new(0, 0)).status, SearchStatus::NoPath);
    }

    #[test]
    fn long_open_rows_cross_word_boundaries() {
        // 150 columns: long straight runs and a wall end in the middle
        let open = ".".repeat(150);
        let mut wall = ".".repeat(150);
        wall.replace_range(70..71, "@");
        let rows = [open.as_str(), wall.as_str(), open.as_str()];
        let m = model(&rows, 0.5);
        for (a, b) in [((0, 1), (149, 1)), ((149, 2), (0, 0)), ((69, 1), (71, 1)), ((0, 0), (149, 0))] {
            let (a, b) = (Cell::new(a.0, a.1), Cell::new(b.0, b.1));
            let (fast, plain) = (jps(&m, a, b), astar(&m, a, b));
            assert!((fast.length - plain.length).abs() < 1e-9, "{a:?} {b:?}: {} vs {}", fast.length, plain.length);
            assert!(is_move_chain(&m, &fast.cells));
        }
    }

    #[test]
    fn runs_longer_than_one_table_entry() {
        // 40 000 columns: straight runs beyond LIMIT cells chain several entries; a forced
        // neighbour at column 39 000 (the wall below ends there) and the goal past the run
        let w = 40_000;
        let mut blocked = vec![false; 2 * w];
        for x in 0..39_000 {
            blocked[w + x] = true;
        }
        let grid = OccupancyGrid::new(w, 2, blocked, 2 * w).unwrap();
        let m = CollisionModel::new(Arc::new(grid), 0.5).unwrap();
        for (a, b) in [((0, 0), (39_999, 0)), ((0, 0), (39_999, 1)), ((39_999, 1), (0, 0)), ((5, 0), (39_000, 1))] {
            let (a, b) = (Cell::new(a.0, a.1), Cell::new(b.0, b.1));
            let (fast, plain) = (jps(&m, a, b), astar(&m, a, b));
            assert!((fast.length - plain.length).abs() < 1e-9, "{a:?} {b:?}: {} vs {}", fast.length, plain.length);
            assert!(is_move_chain(&m, &fast.cells));
        }
    }

    #[test]
    fn clearance_zero_is_searched_by_astar() {
        // at clearance 0 a diagonal may touch a corner: not the uniform graph
        let m = model(&["..", "@."], 0.0);
        assert!(!Jps::new(&m).prunes());
        let path = jps(&m, Cell::new(0, 0), Cell::new(1, 1));
        assert!((path.length - std::f64::consts::SQRT_2).abs() < 1e-12);
        assert!(Jps::new(&model(&["..", "@."], 0.5)).prunes());
    }

    #[test]
    fn a_stopped_run_reports_it() {
        let m = model(&["....", "....", "...."], 0.5);
        let stop = Termination::within_seconds(Some(0.0));
        let found = Jps::new(&m).find_path(&m, Cell::new(0, 0), Cell::new(3, 2), &stop);
        assert!(matches!(found.status, SearchStatus::Stopped(_)));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]
        /// The reason clearance 0.5 needs no look at the masks.
        #[test]
        fn half_cell_clearance_has_uniform_moves(
            (w, h, cells) in (1usize..12, 1usize..12).prop_flat_map(|(w, h)| (
                Just(w), Just(h), proptest::collection::vec(proptest::bool::weighted(0.35), w * h),
            )),
        ) {
            let m = CollisionModel::new(Arc::new(OccupancyGrid::new(w, h, cells, 1000).unwrap()), 0.5).unwrap();
            prop_assert!(masks_are_uniform(&m));
        }

        #[test]
        fn jps_lengths_equal_the_distance_field(
            (w, h, cells, s, t) in (1usize..20, 1usize..20).prop_flat_map(|(w, h)| (
                Just(w), Just(h),
                proptest::collection::vec(proptest::bool::weighted(0.3), w * h),
                0..w * h, 0..w * h,
            )),
        ) {
            let m = CollisionModel::new(Arc::new(OccupancyGrid::new(w, h, cells, 1000).unwrap()), 0.5).unwrap();
            let grid = m.grid();
            let (a, b) = (grid.cell(s), grid.cell(t));
            let path = jps(&m, a, b);
            let field = distance_field(&m, &[a]);
            if m.is_free_cell(a) && m.is_free_cell(b) && field[t].is_finite() {
                prop_assert_eq!(path.status, SearchStatus::Found);
                prop_assert!((path.length - field[t]).abs() < 1e-9, "{} vs {}", path.length, field[t]);
                prop_assert_eq!(path.cells.first(), Some(&a));
                prop_assert_eq!(path.cells.last(), Some(&b));
                prop_assert!(is_move_chain(&m, &path.cells));
                prop_assert!((cell_path_length(&path.cells) - path.length).abs() < 1e-12);
            } else {
                prop_assert_eq!(path.status, SearchStatus::NoPath);
            }
        }

        #[test]
        fn jps_equals_astar_at_any_clearance(
            cells in proptest::collection::vec(proptest::bool::weighted(0.2), 144),
            c in prop_oneof![Just(0.0), Just(0.5), 0.3f64..1.2],
            s in 0usize..144, t in 0usize..144,
        ) {
            let m = CollisionModel::new(Arc::new(OccupancyGrid::new(12, 12, cells, 1000).unwrap()), c).unwrap();
            let (a, b) = (m.grid().cell(s), m.grid().cell(t));
            let (fast, plain) = (jps(&m, a, b), astar(&m, a, b));
            prop_assert_eq!(fast.status, plain.status);
            if plain.status == SearchStatus::Found {
                prop_assert!((fast.length - plain.length).abs() < 1e-9);
                prop_assert!(is_move_chain(&m, &fast.cells));
            }
        }
    }
}
