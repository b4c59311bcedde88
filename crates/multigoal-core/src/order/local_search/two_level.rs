//! The two-level doubly-linked list tour (Fredman, Johnson, McGeoch & Ostheimer 1995, the
//! representation of LKH and Concorde's linkern): the tour is cut into about sqrt(n)
//! segments, each a doubly-linked list of goals with a reversed bit. Neighbours and order
//! queries stay O(1), and a reversal costs O(sqrt n) instead of the O(n) of an array: a
//! path is cut at its ends into whole segments, which are turned by flipping their bits and
//! reordering the short list of segments.
//!
//! Inside a segment the goals carry consecutive sequence numbers that increase along the raw
//! links; the segment's bit says whether the tour walks them up or down. Links between
//! segments are not stored in the goals but read from the segment order, so that flipping a
//! segment never touches its goals.
//!
//! A reversal turns whichever side of the cycle spans fewer segments. A path inside one
//! segment is relinked goal by goal; otherwise the smaller side of each cut moves onto the
//! neighbouring segment when it has room (the segment order then stays as it is) or into a
//! new segment, and afterwards segments below sqrt(n)/2 goals are merged with a neighbour
//! and those above 2 sqrt(n) halved, so that there stay about sqrt(n) of them.

use super::cyclic::CyclicTour;

/// How far sequence numbers may drift from 0 before a segment is numbered afresh: far from
/// the limits of `i32`, and seldom reached.
const ID_DRIFT: i32 = 1 << 30;

/// One goal: its place in its segment and its raw neighbours there. Stored in 32 bits a
/// field, so that the goals of 100,000-goal tours stay in a core's cache.
#[derive(Debug, Clone, Copy, Default)]
struct Node {
    /// The segment the goal is in.
    seg: u32,
    /// Sequence number inside the segment, one more than that of `prev`.
    id: i32,
    /// Raw successor inside the segment; stale at the segment's `last`.
    next: u32,
    /// Raw predecessor inside the segment; stale at the segment's `first`.
    prev: u32,
}

impl Node {
    /// A goal of segment `seg` from `usize` fields (each below 2^32).
    fn new(seg: usize, id: isize, next: usize, prev: usize) -> Self {
        Self { seg: seg as u32, id: id as i32, next: next as u32, prev: prev as u32 }
    }

    /// The segment as an index.
    fn seg(self) -> usize {
        self.seg as usize
    }

    /// The sequence number, widened for arithmetic.
    fn id(self) -> isize {
        self.id as isize
    }

    /// The raw successor as an index.
    fn next(self) -> usize {
        self.next as usize
    }

    /// The raw predecessor as an index.
    fn prev(self) -> usize {
        self.prev as usize
    }
}

/// A run of goals of the tour.
#[derive(Debug, Clone, Copy, Default)]
struct Segment {
    /// The goal with the smallest sequence number.
    first: usize,
    /// The goal with the largest sequence number.
    last: usize,
    /// The number of goals; 0 for a free slot.
    size: usize,
    /// Position in the tour's order of segments.
    rank: usize,
    /// Whether the tour walks the segment from `last` to `first`.
    reversed: bool,
}

/// A tour as a two-level doubly-linked list; see the module documentation.
#[derive(Debug, Clone)]
pub(super) struct TwoLevelTour {
    nodes: Vec<Node>,
    segs: Vec<Segment>,
    /// The segments in tour order: `segs[order[r]].rank == r`.
    order: Vec<usize>,
    /// Segment slots freed by merges, reused by splits.
    free: Vec<usize>,
    /// Segments smaller than this are merged with a neighbour after a reversal.
    min_size: usize,
    /// Merges that would exceed this split the result in halves instead.
    max_size: usize,
    /// A buffer for the goals moved between segments, kept to avoid an allocation per move.
    scratch: Vec<usize>,
}

impl CyclicTour for TwoLevelTour {
    fn from_order(order: &[usize]) -> Self {
        let n = order.len();
        assert!(u32::try_from(n).is_ok(), "a two-level tour holds fewer than 2^32 goals");
        let target = ((n as f64).sqrt().ceil() as usize).max(1);
        let mut tour = Self {
            nodes: vec![Node::default(); n],
            segs: Vec::new(),
            order: Vec::new(),
            free: Vec::new(),
            min_size: (target / 2).max(1),
            max_size: 2 * target,
            scratch: Vec::new(),
        };
        let m = n.div_ceil(target);
        for k in 0..m {
            let s = tour.new_segment(&order[k * n / m..(k + 1) * n / m]);
            tour.segs[s].rank = k;
            tour.order.push(s);
        }
        tour
    }

    fn len(&self) -> usize {
        self.nodes.len()
    }

    #[inline]
    fn succ(&self, g: usize) -> usize {
        let node = &self.nodes[g];
        let s = &self.segs[node.seg()];
        if s.reversed {
            if g != s.first {
                return node.prev();
            }
        } else if g != s.last {
            return node.next();
        }
        let r = s.rank + 1;
        self.head(self.order[if r == self.order.len() { 0 } else { r }])
    }

    #[inline]
    fn pred(&self, g: usize) -> usize {
        let node = &self.nodes[g];
        let s = &self.segs[node.seg()];
        if s.reversed {
            if g != s.last {
                return node.next();
            }
        } else if g != s.first {
            return node.prev();
        }
        let r = if s.rank == 0 { self.order.len() } else { s.rank };
        self.tail(self.order[r - 1])
    }

    #[inline]
    fn between(&self, a: usize, b: usize, c: usize) -> bool {
        let (a, b, c) = (self.key(a), self.key(b), self.key(c));
        if a <= c {
            a <= b && b <= c
        } else {
            b >= a || b <= c
        }
    }

    fn reverse_path(&mut self, from: usize, to: usize) {
        // Turning the whole cycle (or a single goal) leaves the cycle as it is.
        if from == to || self.succ(to) == from {
            return;
        }
        let (sf, st) = (self.nodes[from].seg(), self.nodes[to].seg());
        if sf == st {
            self.reverse_within(from, to);
            return;
        }
        // The side over fewer segments is the cheaper one to turn.
        let m = self.order.len();
        let (rf, rt) = (self.segs[sf].rank, self.segs[st].rank);
        let (p, q) = if (rt + m - rf) % m <= (rf + m - rt) % m { (from, to) } else { (self.succ(to), self.pred(from)) };
        if self.nodes[p].seg() == self.nodes[q].seg() {
            self.reverse_within(p, q);
        } else {
            self.reverse_segments(p, q);
        }
    }

    fn write_order(&self, start: usize, out: &mut [usize]) {
        let mut g = start;
        for slot in out.iter_mut() {
            *slot = g;
            g = self.succ(g);
        }
    }
}

impl TwoLevelTour {
    /// The first goal of segment `s` in tour order.
    #[inline]
    fn head(&self, s: usize) -> usize {
        let seg = &self.segs[s];
        if seg.reversed {
            seg.last
        } else {
            seg.first
        }
    }

    /// The last goal of segment `s` in tour order.
    #[inline]
    fn tail(&self, s: usize) -> usize {
        let seg = &self.segs[s];
        if seg.reversed {
            seg.first
        } else {
            seg.last
        }
    }

    /// The next goal inside the segment of `g` in tour order; meaningless at its tail.
    fn inner_succ(&self, g: usize) -> usize {
        let node = &self.nodes[g];
        if self.segs[node.seg()].reversed {
            node.prev()
        } else {
            node.next()
        }
    }

    /// The previous goal inside the segment of `g` in tour order; meaningless at its head.
    fn inner_pred(&self, g: usize) -> usize {
        let node = &self.nodes[g];
        if self.segs[node.seg()].reversed {
            node.next()
        } else {
            node.prev()
        }
    }

    /// The sequence number of `g` counted in tour direction, which grows along the segment.
    #[inline]
    fn oriented_id(&self, g: usize) -> isize {
        let node = &self.nodes[g];
        if self.segs[node.seg()].reversed {
            -node.id()
        } else {
            node.id()
        }
    }

    /// A key that grows along the tour from the head of the first segment: the cycle's
    /// order, cut once.
    #[inline]
    fn key(&self, g: usize) -> (usize, isize) {
        (self.segs[self.nodes[g].seg()].rank, self.oriented_id(g))
    }

    /// How many goals of its segment come before `g` in tour order.
    fn index_in_segment(&self, g: usize) -> usize {
        let head = self.head(self.nodes[g].seg());
        (self.oriented_id(g) - self.oriented_id(head)) as usize
    }

    /// Reverses the forward path from `u` to `w`, two goals of one segment with
    /// `succ(w) != u`: the path itself when it stays in the segment, else the rest of the
    /// tour, which then does.
    fn reverse_within(&mut self, u: usize, w: usize) {
        if self.oriented_id(u) <= self.oriented_id(w) {
            self.reverse_inside(u, w);
        } else {
            self.reverse_inside(self.inner_succ(w), self.inner_pred(u));
        }
    }

    /// Reverses the goals from `u` to `w` of one segment, `u` not after `w`, by relinking
    /// them one by one: cheaper than splitting for a path no longer than a segment.
    fn reverse_inside(&mut self, u: usize, w: usize) {
        let s = self.nodes[u].seg();
        let Segment { first, last, reversed, .. } = self.segs[s];
        let (x, y) = if reversed { (w, u) } else { (u, w) };
        let (before, after) = (self.nodes[x].prev(), self.nodes[y].next());
        let mut id = self.nodes[y].id();
        let mut g = x;
        loop {
            let node = &mut self.nodes[g];
            let next = node.next();
            std::mem::swap(&mut node.next, &mut node.prev);
            node.id = id as i32;
            if g == y {
                break;
            }
            id -= 1;
            g = next;
        }
        self.nodes[y].prev = before as u32;
        self.nodes[x].next = after as u32;
        if x == first {
            self.segs[s].first = y;
        } else {
            self.nodes[before].next = y as u32;
        }
        if y == last {
            self.segs[s].last = x;
        } else {
            self.nodes[after].prev = x as u32;
        }
    }

    /// Reverses the forward path from `p` to `q`, which lie in different segments: cuts
    /// the path into whole segments, turns them, and restores the segment sizes the cuts
    /// upset.
    fn reverse_segments(&mut self, p: usize, q: usize) {
        let cut_p = self.split_before(p, true, None);
        // The cut before `p` only moved goals of the segment of `p`; `q` may have received
        // them, and then the path lies in one segment.
        let mut cut_q = None;
        if self.nodes[p].seg() != self.nodes[q].seg() && q != self.tail(self.nodes[q].seg()) {
            cut_q = self.split_before(self.inner_succ(q), true, Some(self.nodes[p].seg()));
        }
        let (sp, sq) = (self.nodes[p].seg(), self.nodes[q].seg());
        if sp == sq {
            self.reverse_within(p, q);
        } else {
            self.flip_run(self.segs[sp].rank, self.segs[sq].rank);
        }
        for s in cut_p.into_iter().chain(cut_q).flatten() {
            self.fix_size(s);
        }
    }

    /// Reverses the run of segments of ranks `r1` to `r2` (cyclic, both included).
    fn flip_run(&mut self, r1: usize, r2: usize) {
        let m = self.order.len();
        let k = (r2 + m - r1) % m + 1;
        for step in 0..k {
            let s = self.order[(r1 + step) % m];
            self.segs[s].reversed ^= true;
        }
        let (mut i, mut j) = (r1, r2);
        for _ in 0..k / 2 {
            self.order.swap(i, j);
            self.segs[self.order[i]].rank = i;
            self.segs[self.order[j]].rank = j;
            i = if i + 1 == m { 0 } else { i + 1 };
            j = if j == 0 { m - 1 } else { j - 1 };
        }
    }

    /// Makes `p` the head of its segment by moving the smaller side of the cut out: into a
    /// new segment, or with `to_neighbour` onto the adjacent segment, which is cheaper (the
    /// order of segments stays) unless that would put goals before the head of `keep_head`.
    /// Returns the two segments whose sizes changed, or `None` when `p` already was a head.
    fn split_before(&mut self, p: usize, to_neighbour: bool, keep_head: Option<usize>) -> Option<[usize; 2]> {
        let s = self.nodes[p].seg();
        let head = self.head(s);
        if p == head {
            return None;
        }
        let before = self.index_in_segment(p);
        let Segment { size, rank, reversed, .. } = self.segs[s];
        let m = self.order.len();
        let take_front = before <= size - before;
        let moved = if take_front {
            let moved = self.gather(head, before);
            if reversed {
                self.segs[s].last = p;
            } else {
                self.segs[s].first = p;
            }
            moved
        } else {
            let new_tail = self.inner_pred(p);
            let moved = self.gather(p, size - before);
            if reversed {
                self.segs[s].first = new_tail;
            } else {
                self.segs[s].last = new_tail;
            }
            moved
        };
        self.segs[s].size -= moved.len();
        let neighbour = self.order[if take_front { (rank + m - 1) % m } else { (rank + 1) % m }];
        let room = self.segs[neighbour].size + moved.len() <= self.max_size;
        let other = if to_neighbour && room && neighbour != s && (take_front || keep_head != Some(neighbour)) {
            self.attach(neighbour, &moved, take_front);
            neighbour
        } else {
            let t = self.new_segment(&moved);
            self.insert_segment(if take_front { rank } else { rank + 1 }, t);
            t
        };
        self.scratch = moved;
        Some([s, other])
    }

    /// Brings segment `s` back within the size bounds: halves it when too big, merges it
    /// with its smaller neighbour while too small (halving a merge that overshoots).
    fn fix_size(&mut self, mut s: usize) {
        loop {
            let size = self.segs[s].size;
            if size > self.max_size {
                let mut mid = self.head(s);
                for _ in 0..size / 2 {
                    mid = self.inner_succ(mid);
                }
                self.split_before(mid, false, None);
                return;
            }
            if size == 0 || size >= self.min_size || self.order.len() < 2 {
                return;
            }
            let m = self.order.len();
            let r = self.segs[s].rank;
            let prev = self.order[(r + m - 1) % m];
            let next = self.order[(r + 1) % m];
            s = if self.segs[prev].size <= self.segs[next].size { self.merge(prev, s) } else { self.merge(s, next) };
        }
    }

    /// Merges segment `b` into segment `a` it follows, or `a` into `b` when that moves fewer
    /// goals; returns the segment that remains.
    fn merge(&mut self, a: usize, b: usize) -> usize {
        let (keep, gone) = if self.segs[a].size >= self.segs[b].size { (a, b) } else { (b, a) };
        let moved = self.gather(self.head(gone), self.segs[gone].size);
        self.attach(keep, &moved, keep == a);
        self.scratch = moved;
        self.remove_segment(gone);
        keep
    }

    /// Adds `goals` (in tour order) to the non-empty segment `s`, after its tail when
    /// `at_tail`, else before its head.
    fn attach(&mut self, s: usize, goals: &[usize], at_tail: bool) {
        let reversed = self.segs[s].reversed;
        if at_tail {
            for &g in goals {
                self.push_raw(s, g, !reversed);
            }
        } else {
            for &g in goals.iter().rev() {
                self.push_raw(s, g, reversed);
            }
        }
        // Goals joining at one end and leaving at the other let the numbers drift.
        let Segment { first, last, .. } = self.segs[s];
        if self.nodes[first].id < -ID_DRIFT || self.nodes[last].id > ID_DRIFT {
            self.renumber_segment(s);
        }
    }

    /// Numbers the goals of segment `s` from 0 again.
    fn renumber_segment(&mut self, s: usize) {
        let mut g = self.segs[s].first;
        for id in 0..self.segs[s].size {
            self.nodes[g].id = id as i32;
            g = self.nodes[g].next();
        }
    }

    /// Adds goal `g` to the non-empty segment `s` after its raw last goal (`at_end`) or
    /// before its raw first.
    fn push_raw(&mut self, s: usize, g: usize, at_end: bool) {
        let seg = &mut self.segs[s];
        seg.size += 1;
        if at_end {
            let last = seg.last;
            seg.last = g;
            self.nodes[last].next = g as u32;
            self.nodes[g] = Node::new(s, self.nodes[last].id() + 1, g, last);
        } else {
            let first = seg.first;
            seg.first = g;
            self.nodes[first].prev = g as u32;
            self.nodes[g] = Node::new(s, self.nodes[first].id() - 1, first, g);
        }
    }

    /// `count` goals of one segment in tour order from `start`, in the scratch buffer taken
    /// out of `self` (so that it can be read while `self` changes; put it back after).
    fn gather(&mut self, start: usize, count: usize) -> Vec<usize> {
        let mut buf = std::mem::take(&mut self.scratch);
        buf.clear();
        let mut g = start;
        for _ in 0..count {
            buf.push(g);
            g = self.inner_succ(g);
        }
        buf
    }

    /// A new segment over `goals` (in tour order, at least one) in a free slot; its rank is
    /// left to the caller.
    fn new_segment(&mut self, goals: &[usize]) -> usize {
        let s = self.free.pop().unwrap_or_else(|| {
            self.segs.push(Segment::default());
            self.segs.len() - 1
        });
        for (i, &g) in goals.iter().enumerate() {
            let prev = if i == 0 { g } else { goals[i - 1] };
            let next = goals.get(i + 1).copied().unwrap_or(g);
            self.nodes[g] = Node::new(s, i as isize, next, prev);
        }
        self.segs[s] =
            Segment { first: goals[0], last: goals[goals.len() - 1], size: goals.len(), rank: 0, reversed: false };
        s
    }

    /// Puts segment `s` at position `rank` of the segment order.
    fn insert_segment(&mut self, rank: usize, s: usize) {
        self.order.insert(rank, s);
        self.renumber_from(rank);
    }

    /// Takes the emptied segment `s` out of the order and frees its slot.
    fn remove_segment(&mut self, s: usize) {
        let rank = self.segs[s].rank;
        self.order.remove(rank);
        self.renumber_from(rank);
        self.segs[s].size = 0;
        self.free.push(s);
    }

    /// Restores `rank` of the segments from position `rank` on after the order shifted.
    fn renumber_from(&mut self, rank: usize) {
        for r in rank..self.order.len() {
            let s = self.order[r];
            self.segs[s].rank = r;
        }
    }
}

#[cfg(test)]
mod tests {
    use std::time::Instant;

    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::super::array_tour::ArrayTour;
    use super::*;

    const SIZES: [usize; 12] = [1, 2, 3, 4, 5, 6, 7, 8, 10, 37, 100, 1000];

    fn random_order(n: usize, rng: &mut ChaCha8Rng) -> Vec<usize> {
        let mut order: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            order.swap(i, rng.random_range(0..=i));
        }
        order
    }

    /// The unordered neighbour pair of every goal: the cycle, whatever its direction.
    fn neighbours<T: CyclicTour>(t: &T) -> Vec<(usize, usize)> {
        (0..t.len())
            .map(|g| {
                let (a, b) = (t.succ(g), t.pred(g));
                (a.min(b), a.max(b))
            })
            .collect()
    }

    /// Whether `b` is met walking `succ` from `a` to `c`.
    fn walk_between<T: CyclicTour>(t: &T, a: usize, b: usize, c: usize) -> bool {
        let mut g = a;
        loop {
            if g == b {
                return true;
            }
            if g == c {
                return false;
            }
            g = t.succ(g);
        }
    }

    /// The segment structure is consistent and its sizes are within bounds.
    fn check_invariants(t: &TwoLevelTour) {
        let mut seen = 0;
        for (r, &s) in t.order.iter().enumerate() {
            let seg = t.segs[s];
            assert_eq!(seg.rank, r);
            if t.order.len() > 1 {
                assert!((t.min_size..=t.max_size).contains(&seg.size), "segment size {}", seg.size);
            }
            let mut g = seg.first;
            for k in 0..seg.size {
                assert_eq!(t.nodes[g].seg(), s);
                assert_eq!(t.nodes[g].id(), t.nodes[seg.first].id() + k as isize);
                if k + 1 < seg.size {
                    assert_eq!(t.nodes[t.nodes[g].next()].prev(), g);
                    g = t.nodes[g].next();
                }
            }
            assert_eq!(g, seg.last);
            seen += seg.size;
        }
        assert_eq!(seen, t.len());
    }

    /// Both tours describe one cycle, and the two-level one answers its queries by that
    /// cycle.
    fn check_same(two: &TwoLevelTour, array: &ArrayTour, rng: &mut ChaCha8Rng) {
        let n = two.len();
        assert_eq!(neighbours(two), neighbours(array));
        for g in 0..n {
            assert_eq!(two.pred(two.succ(g)), g);
            assert_eq!(two.step(g, false), two.pred(g));
        }
        let start = rng.random_range(0..n);
        let mut out = vec![usize::MAX; n];
        two.write_order(start, &mut out);
        assert_eq!(out[0], start);
        assert!(out.windows(2).all(|w| two.succ(w[0]) == w[1]));
        assert_eq!(two.succ(out[n - 1]), start);
        for _ in 0..8 {
            let (a, b, c) = (rng.random_range(0..n), rng.random_range(0..n), rng.random_range(0..n));
            assert_eq!(two.between(a, b, c), walk_between(two, a, b, c), "between({a}, {b}, {c})");
        }
    }

    /// The goal `k` steps after `g`.
    fn ahead<T: CyclicTour>(t: &T, mut g: usize, k: usize) -> usize {
        for _ in 0..k {
            g = t.succ(g);
        }
        g
    }

    /// Reverses the forward path of `two` from `from` to `to` on both tours; `array` may walk
    /// the cycle the other way, and then the same goals run from `to` to `from`.
    fn reverse_both(two: &mut TwoLevelTour, array: &mut ArrayTour, from: usize, to: usize) {
        if two.succ(0) == array.succ(0) {
            array.reverse_path(from, to);
        } else {
            array.reverse_path(to, from);
        }
        two.reverse_path(from, to);
    }

    /// A 2-opt move on both tours, then its undo, then the move again.
    fn two_opt_both(two: &mut TwoLevelTour, array: &mut ArrayTour, rng: &mut ChaCha8Rng) {
        let n = two.len();
        let a = rng.random_range(0..n);
        let c = ahead(two, a, rng.random_range(2..n - 1));
        let (b, d) = (two.succ(a), two.succ(c));
        let before = neighbours(two);
        two.two_opt_move(a, b, c, d);
        array.two_opt_move(a, b, c, d);
        assert_eq!(neighbours(two), neighbours(array));
        two.two_opt_move(a, c, b, d);
        array.two_opt_move(a, c, b, d);
        assert_eq!(neighbours(two), before);
        assert_eq!(neighbours(array), before);
        two.two_opt_move(a, b, c, d);
        array.two_opt_move(a, b, c, d);
    }

    #[test]
    fn two_level_matches_array_tour_under_random_moves() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for n in SIZES {
            let order = random_order(n, &mut rng);
            let mut two = TwoLevelTour::from_order(&order);
            let mut array = ArrayTour::from_order(&order);
            check_invariants(&two);
            check_same(&two, &array, &mut rng);
            let steps = if n >= 1000 { 1500 } else { 4000 };
            for _ in 0..steps {
                let from = rng.random_range(0..n);
                match rng.random_range(0..4) {
                    0 if n >= 4 => two_opt_both(&mut two, &mut array, &mut rng),
                    1 => {
                        let to = ahead(&two, from, rng.random_range(0..n.min(60)));
                        reverse_both(&mut two, &mut array, from, to);
                    }
                    _ => {
                        let to = rng.random_range(0..n);
                        reverse_both(&mut two, &mut array, from, to);
                    }
                }
                check_invariants(&two);
                check_same(&two, &array, &mut rng);
            }
        }
    }

    #[test]
    fn two_level_every_path_of_small_tours() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for n in 1..=9 {
            let order = random_order(n, &mut rng);
            let mut two = TwoLevelTour::from_order(&order);
            let mut array = ArrayTour::from_order(&order);
            for _ in 0..30 {
                // Every path, from one goal (from == to) to the whole tour (to == pred(from)).
                for from in 0..n {
                    for k in 0..n {
                        let to = ahead(&two, from, k);
                        let (mut t2, mut ta) = (two.clone(), array.clone());
                        reverse_both(&mut t2, &mut ta, from, to);
                        check_invariants(&t2);
                        check_same(&t2, &ta, &mut rng);
                    }
                }
                let (from, to) = (rng.random_range(0..n), rng.random_range(0..n));
                reverse_both(&mut two, &mut array, from, to);
            }
        }
    }

    #[test]
    fn two_level_whole_tour_and_single_goal_keep_the_cycle() {
        let order: Vec<usize> = (0..37).rev().collect();
        let mut two = TwoLevelTour::from_order(&order);
        let before = neighbours(&two);
        for g in 0..37 {
            two.reverse_path(g, g);
            two.reverse_path(g, two.pred(g));
        }
        assert_eq!(neighbours(&two), before);
        let mut out = vec![0; 37];
        two.write_order(5, &mut out);
        let expected: Vec<usize> = (0..37).map(|i| (5 + 37 - i) % 37).collect();
        assert!(out == expected || out[1..].iter().rev().eq(&expected[1..]));
    }

    #[test]
    fn two_level_cuts_next_to_full_segments() {
        // Five full segments of 20 goals: the cuts at 4 and 36 leave pieces of 4 and 3 goals
        // that the full neighbours cannot take, so they become segments and are merged.
        let order: Vec<usize> = (0..100).collect();
        let mut two = TwoLevelTour::from_order(&order);
        let mut array = ArrayTour::from_order(&order);
        for r in 0..5 {
            let (a, b) = (two.order[r], two.order[r + 1]);
            two.merge(a, b);
        }
        assert_eq!((two.order.len(), two.max_size), (5, 20));
        check_invariants(&two);
        reverse_both(&mut two, &mut array, 4, 36);
        check_invariants(&two);
        check_same(&two, &array, &mut ChaCha8Rng::seed_from_u64(1));
    }

    #[test]
    fn two_level_renumbers_drifting_segments() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let order = random_order(200, &mut rng);
        let mut two = TwoLevelTour::from_order(&order);
        let mut array = ArrayTour::from_order(&order);
        // Every segment numbered just below the drift limit, as after a long run.
        for node in &mut two.nodes {
            node.id += ID_DRIFT - 10;
        }
        for _ in 0..500 {
            let (from, to) = (rng.random_range(0..200), rng.random_range(0..200));
            reverse_both(&mut two, &mut array, from, to);
            check_invariants(&two);
            check_same(&two, &array, &mut rng);
        }
        let limit = ID_DRIFT as isize + two.max_size as isize;
        assert!(two.nodes.iter().all(|node| node.id().abs() <= limit));
        assert!(two.nodes.iter().any(|node| node.id().abs() < 1000));
    }

    /// Mean nanoseconds per call of `op` over `calls` calls.
    fn time_per_call(calls: usize, mut op: impl FnMut()) -> f64 {
        let start = Instant::now();
        for _ in 0..calls {
            op();
        }
        start.elapsed().as_nanos() as f64 / calls as f64
    }

    /// ns per call of random and of local reversals (from a goal to the one 1..=50 steps
    /// on, net of that walk) on tour `T`.
    fn reversal_costs<T: CyclicTour>(n: usize, calls: usize, seed: u64) -> (f64, f64) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut t = T::from_order(&random_order(n, &mut rng));
        let random = time_per_call(calls, || {
            let (a, b) = (rng.random_range(0..n), rng.random_range(0..n));
            t.reverse_path(a, b);
        });
        let mut walk_rng = ChaCha8Rng::seed_from_u64(seed + 1);
        let walk = time_per_call(calls, || {
            let a = walk_rng.random_range(0..n);
            std::hint::black_box(ahead(&t, a, walk_rng.random_range(1..=50)));
        });
        let mut local_rng = ChaCha8Rng::seed_from_u64(seed + 1);
        let local = time_per_call(calls, || {
            let a = local_rng.random_range(0..n);
            let b = ahead(&t, a, local_rng.random_range(1..=50));
            t.reverse_path(a, b);
        });
        (random, local - walk)
    }

    #[test]
    #[ignore = "a measurement: run with --release --ignored --nocapture"]
    #[allow(clippy::print_stdout)]
    fn reversal_cost() {
        const CALLS: usize = 200_000;
        println!("ns per reverse_path call ({CALLS} calls): random paths | local paths (1..=50 goals)");
        for n in [1000, 5000, 20_000, 100_000] {
            let (two_random, two_local) = reversal_costs::<TwoLevelTour>(n, CALLS, 3);
            let (array_random, array_local) = reversal_costs::<ArrayTour>(n, CALLS, 3);
            println!(
                "n = {n:>6}: two-level {two_random:>8.0} | {two_local:>6.0}   array {array_random:>8.0} | {array_local:>6.0}"
            );
        }
    }
}
