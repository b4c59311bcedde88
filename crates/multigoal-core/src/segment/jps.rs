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
//! Straight jumps read 64 cells per step from bit rows of the free cells (padded by a blocked
//! border, and kept mirrored and transposed so that every direction is a scan toward higher
//! bits). The path is expanded between jump points into the usual chain of unit moves, so the
//! rest of the pipeline (enhancement, checker) sees an ordinary cell path.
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

/// What a search knows of one jump point (see the A* record).
#[derive(Debug, Clone, Copy, Default)]
struct Node {
    g: Octile,
    parent: u32,
    stamp: u32,
    /// The direction of the jump that reached the cell (index into [`DIRECTIONS`]).
    dir: u8,
}

/// Free cells as bit lines (rows, or columns when transposed) padded by one blocked line and
/// column on every side: position `p` of line `l` is cell `p - 1` of line `l - 1`.
#[derive(Debug, Clone)]
struct BitLines {
    words: usize,
    bits: Vec<u64>,
}

impl BitLines {
    /// `lines` lines of `len` cells; `free(line, position)` on the unpadded cells.
    fn new(lines: usize, len: usize, free: impl Fn(usize, usize) -> bool) -> Self {
        // one spare word so that a 64-bit window may start at any position up to `len + 1`
        let words = (len + 2).div_ceil(64) + 1;
        let mut bits = vec![0u64; (lines + 2) * words];
        for l in 0..lines {
            for p in 0..len {
                if free(l, p) {
                    let (line, pos) = (l + 1, p + 1);
                    bits[line * words + pos / 64] |= 1 << (pos % 64);
                }
            }
        }
        Self { words, bits }
    }

    /// Bits `pos .. pos + 64` of padded line `line`, bit 0 = `pos`.
    #[inline]
    fn window(&self, line: usize, pos: usize) -> u64 {
        let base = line * self.words + pos / 64;
        let shift = pos % 64;
        let lo = self.bits[base] >> shift;
        if shift == 0 {
            lo
        } else {
            lo | (self.bits[base + 1] << (64 - shift))
        }
    }

    /// The first stop of a straight jump along padded line `line` from padded position `from`
    /// toward higher positions: the position of the goal (`goal`, a padded position on this
    /// line) or of a cell with a forced neighbour, `None` if a blocked cell comes first.
    #[inline]
    fn jump(&self, line: usize, from: usize, goal: Option<usize>) -> Option<usize> {
        let mut pos = from + 1;
        loop {
            let here = self.window(line, pos);
            let (above, above_behind) = (self.window(line - 1, pos), self.window(line - 1, pos - 1));
            let (below, below_behind) = (self.window(line + 1, pos), self.window(line + 1, pos - 1));
            let mut stops = !here | (above & !above_behind) | (below & !below_behind);
            if let Some(g) = goal {
                if g >= pos && g - pos < 64 {
                    stops |= 1 << (g - pos);
                }
            }
            if stops != 0 {
                let offset = stops.trailing_zeros() as usize;
                return ((here >> offset) & 1 == 1).then_some(pos + offset);
            }
            pos += 64;
        }
    }
}

/// The four scan orientations of the straight jumps.
#[derive(Debug, Clone)]
struct Scans {
    width: usize,
    height: usize,
    /// Rows, +x toward higher bits.
    east: BitLines,
    /// Rows mirrored, -x toward higher bits.
    west: BitLines,
    /// Columns, +y toward higher bits.
    south: BitLines,
    /// Columns mirrored, -y toward higher bits.
    north: BitLines,
}

impl Scans {
    fn new(model: &CollisionModel) -> Self {
        let (w, h) = (model.grid().width(), model.grid().height());
        let free = |x: usize, y: usize| model.is_free_cell(Cell::new(x as i64, y as i64));
        Self {
            width: w,
            height: h,
            east: BitLines::new(h, w, |y, x| free(x, y)),
            west: BitLines::new(h, w, |y, x| free(w - 1 - x, y)),
            south: BitLines::new(w, h, |x, y| free(x, y)),
            north: BitLines::new(w, h, |x, y| free(x, h - 1 - y)),
        }
    }

    /// The next jump point from `(x, y)` in straight direction `(dx, dy)`: its distance in
    /// cells, `None` if there is none before a blocked cell.
    #[inline]
    fn straight(&self, x: usize, y: usize, dx: i64, dy: i64, goal: (usize, usize)) -> Option<usize> {
        let (w, h) = (self.width, self.height);
        match (dx, dy) {
            (1, 0) => self.east.jump(y + 1, x + 1, (goal.1 == y).then_some(goal.0 + 1)).map(|p| p - (x + 1)),
            (-1, 0) => self.west.jump(y + 1, w - x, (goal.1 == y).then_some(w - goal.0)).map(|p| p - (w - x)),
            (0, 1) => self.south.jump(x + 1, y + 1, (goal.0 == x).then_some(goal.1 + 1)).map(|p| p - (y + 1)),
            _ => self.north.jump(x + 1, h - y, (goal.0 == x).then_some(h - goal.1)).map(|p| p - (h - y)),
        }
    }

    /// Whether a straight jump from `(x, y)` in `(dx, dy)` finds anything.
    #[inline]
    fn finds(&self, x: usize, y: usize, dx: i64, dy: i64, goal: (usize, usize)) -> bool {
        self.straight(x, y, dx, dy, goal).is_some()
    }
}

/// Reusable jump point search over one collision model: the bit rows of its free cells and
/// the search records, built once ([`Jps::new`]) and reused across queries.
#[derive(Debug, Clone)]
pub struct Jps {
    /// `None` when the model's moves are not the uniform graph: A* answers then.
    scans: Option<Scans>,
    nodes: Vec<Node>,
    open: GridQueue,
    generation: u32,
    astar: Option<AStar>,
}

/// Whether every free-move mask of the model is the standard no-corner-cutting one of its
/// free cells: straight moves between free cells, diagonal moves whose 2x2 block is free.
fn uniform_moves(model: &CollisionModel) -> bool {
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
    /// Search state for `model`: the uniform-move check and the bit rows, O(cells) once.
    pub fn new(model: &CollisionModel) -> Self {
        let scans = uniform_moves(model).then(|| Scans::new(model));
        let nodes = if scans.is_some() { vec![Node::default(); model.grid().cell_count()] } else { Vec::new() };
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
                node.stamp = 0;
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
        let Some(scans) = &self.scans else { unreachable!("checked above") };
        let width = grid.width();
        let deltas = index_deltas(width);
        let target = (goal.x as usize, goal.y as usize);
        let (s, t) = (grid.index(start), grid.index(goal));
        let nodes = &mut self.nodes;
        let open = &mut self.open;
        open.clear();
        nodes[s] = Node { g: Octile::default(), parent: NONE, stamp: open_stamp, dir: ANY };
        let h = |x: usize, y: usize| Octile::between(x.abs_diff(target.0) as u32, y.abs_diff(target.1) as u32);
        open.push(h(start.x as usize, start.y as usize).value(), 0.0, s as u32);
        let mut expanded = 0;
        while let Some(index) = open.pop() {
            let i = index as usize;
            let node = nodes[i];
            if node.stamp == closed_stamp {
                continue;
            }
            if expanded % POLL_EVERY == 0 {
                if let Some(why) = stop.reason() {
                    return none(SearchStatus::Stopped(why), expanded);
                }
            }
            nodes[i].stamp = closed_stamp;
            expanded += 1;
            if i == t {
                let cells = trace(nodes, width, t);
                return GridPath { status: SearchStatus::Found, length: cell_path_length(&cells), cells, expanded };
            }
            let (x, y) = (i % width, i / width);
            let mut dirs = successors(model, i, node.dir) & model.move_mask_of(i);
            while dirs != 0 {
                let k = dirs.trailing_zeros() as usize;
                dirs &= dirs - 1;
                let (dx, dy) = DIRECTIONS[k];
                let steps = if k % 2 == 0 {
                    scans.straight(x, y, dx, dy, target)
                } else {
                    diagonal_jump(model, scans, &deltas, i, k, target)
                };
                let Some(steps) = steps else { continue };
                let j = i.wrapping_add_signed(deltas[k] * steps as isize);
                let next = &mut nodes[j];
                if next.stamp == closed_stamp {
                    continue;
                }
                let step = if k % 2 == 0 {
                    Octile { straight: steps as u32, diagonal: 0 }
                } else {
                    Octile { straight: 0, diagonal: steps as u32 }
                };
                let ng = node.g.plus(step);
                let g = ng.value();
                if next.stamp == open_stamp && g >= next.g.value() {
                    continue;
                }
                *next = Node { g: ng, parent: index, stamp: open_stamp, dir: k as u8 };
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
#[inline]
fn successors(model: &CollisionModel, i: usize, dir: u8) -> u8 {
    if dir == ANY {
        return 0xff;
    }
    let k = dir as usize;
    if k % 2 == 1 {
        // diagonal: straight on, and its two components (the neighbouring directions)
        return (1 << k) | (1 << ((k + 1) % 8)) | (1 << ((k + 7) % 8));
    }
    let grid = model.grid();
    let c = grid.cell(i);
    let (dx, dy) = DIRECTIONS[k];
    let mut dirs = 1u8 << k;
    // the two perpendicular directions, k + 2 and k - 2, with the diagonals between
    for (side, diagonal) in [((k + 2) % 8, (k + 1) % 8), ((k + 6) % 8, (k + 7) % 8)] {
        let (sx, sy) = DIRECTIONS[side];
        let beside = Cell::new(c.x + sx, c.y + sy);
        let behind = Cell::new(c.x + sx - dx, c.y + sy - dy);
        if model.is_free_cell(beside) && !model.is_free_cell(behind) {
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
    scans: &Scans,
    deltas: &[isize; 8],
    i: usize,
    k: usize,
    goal: (usize, usize),
) -> Option<usize> {
    let (dx, dy) = DIRECTIONS[k];
    let width = scans.width;
    let (mut x, mut y) = (i % width, i / width);
    let mut at = i;
    let mut steps = 0;
    while model.can_move(at, k) {
        at = at.wrapping_add_signed(deltas[k]);
        x = x.wrapping_add_signed(dx as isize);
        y = y.wrapping_add_signed(dy as isize);
        steps += 1;
        if (x, y) == goal || scans.finds(x, y, dx, 0, goal) || scans.finds(x, y, 0, dy, goal) {
            return Some(steps);
        }
    }
    None
}

/// The cells from the start to `goal`: the jump points, with the unit moves between them.
fn trace(nodes: &[Node], width: usize, goal: usize) -> Vec<Cell> {
    let cell = |i: usize| Cell::new((i % width) as i64, (i / width) as i64);
    let mut points = vec![cell(goal)];
    let mut i = goal;
    while nodes[i].parent != NONE {
        i = nodes[i].parent as usize;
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
        // 150 columns: the straight scans read several 64-bit words per row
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
