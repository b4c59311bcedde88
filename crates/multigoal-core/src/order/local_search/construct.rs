//! The starting tour of the local search: greedy-edge construction.

use crate::order::matrix::DistanceMatrix;

/// No goal: a free side in [`greedy_edge`].
const NONE: usize = usize::MAX;

/// Union-find root of `x`, halving the path on the way.
fn find(root: &mut [usize], mut x: usize) -> usize {
    while root[x] != x {
        root[x] = root[root[x]];
        x = root[x];
    }
    x
}

/// Greedy-edge construction: candidate edges shortest first, each taken when both ends still
/// have a free side and it closes no cycle; the fragments are then chained, each to the nearest
/// free end of another. Usually some 15-20 % above the optimum, against about 25 % for the
/// nearest-neighbour tour, which leaves the local search less to do.
pub(super) fn greedy_edge(w: &DistanceMatrix, neigh: &[usize], k: usize) -> Vec<usize> {
    let n = w.len();
    let mut edges: Vec<(usize, usize)> = Vec::with_capacity(n * k);
    for i in 0..n {
        for &j in &neigh[i * k..(i + 1) * k] {
            edges.push((i.min(j), i.max(j)));
        }
    }
    edges.sort_unstable_by(|a, b| w.get(a.0, a.1).total_cmp(&w.get(b.0, b.1)).then(a.cmp(b)));
    edges.dedup();
    let mut adj = vec![[NONE; 2]; n];
    let mut root: Vec<usize> = (0..n).collect();
    for (a, b) in edges {
        if adj[a][1] != NONE || adj[b][1] != NONE {
            continue;
        }
        let (ra, rb) = (find(&mut root, a), find(&mut root, b));
        if ra == rb {
            continue;
        }
        root[ra] = rb;
        let (side_a, side_b) = (usize::from(adj[a][0] != NONE), usize::from(adj[b][0] != NONE));
        adj[a][side_a] = b;
        adj[b][side_b] = a;
    }
    // Chain the fragments: walk one to its far end, jump to the nearest free end elsewhere.
    let mut visited = vec![false; n];
    let mut order = Vec::with_capacity(n);
    let mut end = (0..n).find(|&g| adj[g][1] == NONE).unwrap_or(0);
    loop {
        let (mut prev, mut cur) = (NONE, end);
        loop {
            visited[cur] = true;
            order.push(cur);
            let next = adj[cur].into_iter().find(|&g| g != NONE && g != prev && !visited[g]);
            match next {
                Some(g) => (prev, cur) = (cur, g),
                None => break,
            }
        }
        let row = w.row(cur);
        let free = (0..n).filter(|&g| !visited[g] && adj[g][1] == NONE).min_by(|&a, &b| row[a].total_cmp(&row[b]));
        match free {
            Some(g) => end = g,
            None => break,
        }
    }
    order
}
