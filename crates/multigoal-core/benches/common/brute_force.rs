//! The optimal tour length of a small instance by enumeration, for the benches that assert an
//! optimum (included with `#[path]`: a bench target is its own crate).

use multigoal_core::order::matrix::DistanceMatrix;
use multigoal_core::order::tour_length;

/// The optimal closed-tour length from goal 0, by enumerating every order (small n).
pub fn brute_force(d: &DistanceMatrix) -> f64 {
    fn permute(rest: &mut Vec<usize>, k: usize, d: &DistanceMatrix, best: &mut f64) {
        if k == rest.len() {
            *best = best.min(tour_length(rest, |a, b| d.get(a, b)));
            return;
        }
        for i in k..rest.len() {
            rest.swap(k, i);
            permute(rest, k + 1, d, best);
            rest.swap(k, i);
        }
    }
    let mut rest: Vec<usize> = (0..d.len()).collect();
    let mut best = f64::INFINITY;
    permute(&mut rest, 1, d, &mut best);
    best
}
