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
