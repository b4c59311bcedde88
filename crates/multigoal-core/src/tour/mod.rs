//! Goal ordering: which goal to visit next. A tour is a permutation of goal indices that starts
//! at goal 0 and returns to it.

pub mod allocate;
pub mod ga;
pub mod held_karp;
pub mod local_search;
pub mod nearest;

/// Length of the closed tour `order` under the distance `dist`.
pub fn tour_length(order: &[usize], dist: impl Fn(usize, usize) -> f64) -> f64 {
    if order.len() < 2 {
        return 0.0;
    }
    let closing = dist(order[order.len() - 1], order[0]);
    order.windows(2).map(|w| dist(w[0], w[1])).sum::<f64>() + closing
}

/// Test helpers shared by the ordering modules.
#[cfg(test)]
pub(crate) mod testing {
    /// The optimal closed-tour length from goal 0 over a row-major `n` x `n` matrix, by
    /// enumerating every order (small `n` only).
    pub fn brute_force(d: &[f64], n: usize) -> f64 {
        fn permute(rest: &mut [usize], k: usize, d: &[f64], n: usize, best: &mut f64) {
            if k == rest.len() {
                let mut t = vec![0];
                t.extend_from_slice(rest);
                *best = best.min(super::tour_length(&t, |a, b| d[a * n + b]));
                return;
            }
            for i in k..rest.len() {
                rest.swap(k, i);
                permute(rest, k + 1, d, n, best);
                rest.swap(k, i);
            }
        }
        if n < 2 {
            return 0.0;
        }
        let mut rest: Vec<usize> = (1..n).collect();
        let mut best = f64::INFINITY;
        permute(&mut rest, 0, d, n, &mut best);
        best
    }
}
