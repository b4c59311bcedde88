//! Nearest-neighbour ordering: from goal 0, always go to the closest unvisited goal.

/// Nearest-neighbour tour over `n` goals from goal 0 (ties go to the lower index).
///
/// ```
/// use multigoal_core::order::nearest::nearest_neighbour;
/// let xs = [0.0, 10.0, 1.0, 2.0];
/// assert_eq!(nearest_neighbour(4, |a, b| (xs[a] - xs[b]) as f64), vec![0, 2, 3, 1]);
/// ```
pub fn nearest_neighbour(n: usize, dist: impl Fn(usize, usize) -> f64) -> Vec<usize> {
    if n == 0 {
        return vec![];
    }
    let mut visited = vec![false; n];
    let mut order = Vec::with_capacity(n);
    let mut current = 0;
    visited[0] = true;
    order.push(0);
    for _ in 1..n {
        let next = (0..n)
            .filter(|&j| !visited[j])
            .min_by(|&a, &b| dist(current, a).abs().total_cmp(&dist(current, b).abs()))
            .unwrap_or(0);
        visited[next] = true;
        order.push(next);
        current = next;
    }
    order
}
