//! Local-search moves on a path with fixed ends: 2-opt (reverse a stretch) and Or-opt (move a
//! segment of up to [`MAX_OR_SEGMENT`] nodes elsewhere, in either orientation).
//!
//! A path is `seq` = first node, inner nodes, last node; only the inner nodes move. A closed
//! tour from node 0 is the path `0, .., 0`; an open route ends at a node at distance 0 from
//! every other. `improve_path` tries every move (O(k^2) per pass), `improve_path_near`
//! only moves that put a node next to one of its nearest nodes (O(k K) per pass). Both apply
//! moves as soon as found, until no move shortens the path by more than `eps`.

/// Longest segment an Or-opt move relocates.
pub const MAX_OR_SEGMENT: usize = 3;

/// Candidate lists of [`improve_path_near`]: node `v` of a path has index `v - offset` in
/// `0..count`, and its nearest nodes (as indices) are `lists[index * k..(index + 1) * k]`.
pub(crate) struct Candidates<'a> {
    /// The lists, flat.
    pub lists: &'a [usize],
    /// Entries per list.
    pub k: usize,
    /// Node of index 0.
    pub offset: usize,
    /// Number of indices.
    pub count: usize,
}

impl Candidates<'_> {
    fn of(&self, v: usize) -> &[usize] {
        let i = v - self.offset;
        &self.lists[i * self.k..(i + 1) * self.k]
    }
}

/// A move found by [`best_near_move`] for the node at position `p`.
#[derive(Debug, Clone, Copy)]
enum NearMove {
    /// New edges (a, c) and (b, d): b and d follow a and c (`forward`) or precede them.
    TwoOpt { forward: bool, q: usize },
    /// The segment `lo..=hi` (one end a) goes next to c at `q`, after it or before it.
    OrOpt { lo: usize, hi: usize, q: usize, after: bool, a_at_lo: bool },
}

/// Every 2-opt and Or-opt move on `seq` under `dd`, first improvement, until none shortens the
/// path by more than `eps`. `seq` must have at least three nodes.
pub(crate) fn improve_path(seq: &mut Vec<usize>, dd: impl Fn(usize, usize) -> f64, eps: f64) {
    let k = seq.len() - 2;
    let mut segment = Vec::with_capacity(MAX_OR_SEGMENT);
    loop {
        let mut improved = false;
        for i in 1..k {
            for j in i + 1..=k {
                let delta =
                    dd(seq[i - 1], seq[j]) + dd(seq[i], seq[j + 1]) - dd(seq[i - 1], seq[i]) - dd(seq[j], seq[j + 1]);
                if delta < -eps {
                    seq[i..=j].reverse();
                    improved = true;
                }
            }
        }
        for len in 1..=MAX_OR_SEGMENT.min(k - 1) {
            let mut i = 1;
            while i + len - 1 <= k {
                let e = i + len - 1;
                let removed = dd(seq[i - 1], seq[i]) + dd(seq[e], seq[e + 1]) - dd(seq[i - 1], seq[e + 1]);
                let mut best: Option<(f64, usize, bool)> = None;
                let mut best_gain = eps;
                for j in (0..i.saturating_sub(1)).chain(e + 1..=k) {
                    let base = dd(seq[j], seq[j + 1]);
                    let forward = dd(seq[j], seq[i]) + dd(seq[e], seq[j + 1]) - base;
                    let backward = dd(seq[j], seq[e]) + dd(seq[i], seq[j + 1]) - base;
                    let (add, rev) = if backward < forward { (backward, true) } else { (forward, false) };
                    if removed - add > best_gain {
                        best_gain = removed - add;
                        best = Some((best_gain, j, rev));
                    }
                }
                if let Some((_, j, rev)) = best {
                    segment.clear();
                    segment.extend(seq.drain(i..=e));
                    if rev {
                        segment.reverse();
                    }
                    let at = if j < i { j + 1 } else { j + 1 - len };
                    seq.splice(at..at, segment.iter().copied());
                    improved = true;
                }
                i += 1;
            }
        }
        if !improved {
            break;
        }
    }
}

/// 2-opt and Or-opt as in [`improve_path`], but only moves that put an inner node next to one
/// of its candidates (those on the path): O(k K) per pass instead of O(k^2).
pub(crate) fn improve_path_near(
    seq: &mut Vec<usize>,
    dd: impl Fn(usize, usize) -> f64,
    eps: f64,
    near: &Candidates<'_>,
) {
    let k = seq.len() - 2;
    let mut pos = vec![usize::MAX; near.count];
    for (i, &v) in seq.iter().enumerate().take(k + 1).skip(1) {
        pos[v - near.offset] = i;
    }
    let mut segment: Vec<usize> = Vec::with_capacity(MAX_OR_SEGMENT);
    loop {
        let mut improved = false;
        for p in 1..=k {
            let (from, to) = match best_near_move(seq, &pos, p, &dd, eps, near) {
                None => continue,
                Some(NearMove::TwoOpt { forward, q }) => {
                    let (i, j) = match (forward, q > p) {
                        (true, true) => (p + 1, q),
                        (true, false) => (q + 1, p),
                        (false, false) => (q, p - 1),
                        (false, true) => (p, q - 1),
                    };
                    seq[i..=j].reverse();
                    (i, j)
                }
                Some(NearMove::OrOpt { lo, hi, q, after, a_at_lo }) => {
                    segment.clear();
                    segment.extend(seq.drain(lo..=hi));
                    // Next to c the segment shows its end a: first when inserted after c,
                    // last when inserted before it.
                    if after != a_at_lo {
                        segment.reverse();
                    }
                    let mut at = if after { q + 1 } else { q };
                    if at > hi {
                        at -= hi + 1 - lo;
                    }
                    seq.splice(at..at, segment.iter().copied());
                    (lo.min(at), (hi.max(at + hi - lo)).min(k))
                }
            };
            for i in from..=to {
                pos[seq[i] - near.offset] = i;
            }
            improved = true;
        }
        if !improved {
            break;
        }
    }
}

/// The best improving move of [`improve_path_near`] that puts the node a at position `p` of
/// `seq` next to one of its candidates; `pos` is the position of every candidate index on the
/// path (`usize::MAX` for the others).
fn best_near_move(
    seq: &[usize],
    pos: &[usize],
    p: usize,
    dd: &impl Fn(usize, usize) -> f64,
    eps: f64,
    near: &Candidates<'_>,
) -> Option<NearMove> {
    let k = seq.len() - 2;
    let a = seq[p];
    let near = near.of(a);
    let mut best_gain = eps;
    let mut best: Option<NearMove> = None;
    for forward in [true, false] {
        let pb = if forward { p + 1 } else { p - 1 };
        let d_ab = dd(a, seq[pb]);
        for &cg in near {
            let q = pos[cg];
            if q == usize::MAX {
                continue;
            }
            let g1 = d_ab - dd(a, seq[q]);
            if g1 <= eps {
                break;
            }
            let qd = if forward { q + 1 } else { q - 1 };
            if q == pb || qd == p {
                continue;
            }
            let gain = g1 + dd(seq[q], seq[qd]) - dd(seq[pb], seq[qd]);
            if gain > best_gain {
                best_gain = gain;
                best = Some(NearMove::TwoOpt { forward, q });
            }
        }
    }
    for len in 1..=MAX_OR_SEGMENT.min(k - 1) {
        for forward in [true, false] {
            if len == 1 && !forward {
                continue;
            }
            let (lo, hi) = if forward { (p, p + len - 1) } else { (p + 1 - len.min(p), p) };
            if hi > k || hi + 1 - lo != len {
                continue;
            }
            let (prev, next) = (seq[lo - 1], seq[hi + 1]);
            let other = if seq[lo] == a { seq[hi] } else { seq[lo] };
            let removed = dd(prev, seq[lo]) + dd(seq[hi], next) - dd(prev, next);
            if removed <= best_gain {
                continue;
            }
            for &cg in near {
                let q = pos[cg];
                if q == usize::MAX {
                    continue;
                }
                let d_ca = dd(seq[q], a);
                if d_ca >= removed {
                    break;
                }
                if (lo..=hi).contains(&q) {
                    continue;
                }
                for qy in [q - 1, q + 1] {
                    if (lo..=hi).contains(&qy) {
                        continue;
                    }
                    let gain = removed - d_ca - dd(other, seq[qy]) + dd(seq[q], seq[qy]);
                    if gain > best_gain {
                        best_gain = gain;
                        best = Some(NearMove::OrOpt { lo, hi, q, after: qy == q + 1, a_at_lo: seq[lo] == a });
                    }
                }
            }
        }
    }
    best
}
