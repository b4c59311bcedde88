//! The starting tour of the local search: greedy-edge construction.

use super::sparse::Metric;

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
/// nearest-neighbour tour, which leaves the local search less to do. The candidates of node i
/// are `neigh[first[i]..first[i + 1]]`.
pub(super) fn greedy_edge<M: Metric>(w: &M, neigh: &[usize], first: &[usize]) -> Vec<usize> {
    let n = w.size();
    let mut edges: Vec<(usize, usize)> = Vec::with_capacity(neigh.len());
    for i in 0..n {
        for &j in &neigh[first[i]..first[i + 1]] {
            edges.push((i.min(j), i.max(j)));
        }
    }
    edges.sort_unstable_by(|a, b| w.dist(a.0, a.1).total_cmp(&w.dist(b.0, b.1)).then(a.cmp(b)));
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
        let free = (0..n)
            .filter(|&g| !visited[g] && adj[g][1] == NONE)
            .min_by(|&a, &b| w.dist(cur, a).total_cmp(&w.dist(cur, b)));
        match free {
            Some(g) => end = g,
            None => break,
        }
    }
    order
}
