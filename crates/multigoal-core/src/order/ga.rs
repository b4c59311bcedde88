//! Goal ordering by a genetic algorithm, as in the paper: straight-line distances (obstacles
//! ignored), a closed tour that starts and ends at goal 0.
//!
//! Encoding: a chromosome is a permutation of the goals 1..n (goal 0 is fixed first). Each
//! generation keeps the `elitism` best, then fills the population with children of parents
//! chosen by tournament: order crossover (OX1) with probability `crossover_rate`, then, with
//! probability `mutation_rate`, an inversion (half the time) or a swap mutation. The run stops
//! after `generations` generations or `stall` generations without improvement; 0 for either
//! means a budget that grows with the number of goals (see [`GaSettings::budget`]).

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::Result;
use crate::order::matrix::DistanceMatrix;
use crate::settings::GaSettings;
use crate::termination::Termination;

/// Smallest shortening of the best length that resets the stall count: below it a change is
/// rounding noise.
const IMPROVEMENT_EPS: f64 = 1e-12;

/// Probability that a mutation is an inversion (else a swap).
const INVERSION_RATE: f64 = 0.5;

/// The population: `size` chromosomes of `m` genes each, stored flat, with their lengths.
struct Population {
    genes: Vec<usize>,
    lengths: Vec<f64>,
    m: usize,
}

impl Population {
    fn chromosome(&self, i: usize) -> &[usize] {
        &self.genes[i * self.m..(i + 1) * self.m]
    }

    /// Indices sorted by length, shortest first.
    fn ranking(&self) -> Vec<usize> {
        let mut idx: Vec<usize> = (0..self.lengths.len()).collect();
        idx.sort_by(|&a, &b| self.lengths[a].total_cmp(&self.lengths[b]).then(a.cmp(&b)));
        idx
    }
}

/// Closed-tour length of a chromosome (goal 0 fixed first, not stored) on the distance matrix.
/// Not [`crate::order::tour_length`]: the sum runs in its own order (leg from goal 0 plus the
/// chromosome's own legs), and the rounding of that sum decides ties between equal tours, so
/// changing it would change the tours the GA returns.
fn length_of(genes: &[usize], d: &[f64], n: usize) -> f64 {
    let (Some(&first), Some(&last)) = (genes.first(), genes.last()) else { return 0.0 };
    d[first] + genes.windows(2).map(|w| d[w[0] * n + w[1]]).sum::<f64>() + d[last * n]
}

/// Order crossover (OX1): a random slice of `a` stays in place, the other slots take the
/// remaining goals in `b`'s order.
fn order_crossover(a: &[usize], b: &[usize], rng: &mut ChaCha8Rng, taken: &mut [bool], child: &mut [usize]) {
    let m = a.len();
    let (mut i, mut j) = (rng.random_range(0..m), rng.random_range(0..m));
    if i > j {
        std::mem::swap(&mut i, &mut j);
    }
    taken.fill(false);
    for k in i..=j {
        child[k] = a[k];
        taken[a[k]] = true;
    }
    let mut fill = b.iter().copied().filter(|&g| !taken[g]);
    for k in (0..i).chain(j + 1..m) {
        child[k] = fill.next().unwrap_or(0);
    }
}

fn mutate(genes: &mut [usize], rng: &mut ChaCha8Rng) {
    let m = genes.len();
    let (mut i, mut j) = (rng.random_range(0..m), rng.random_range(0..m));
    if rng.random_bool(INVERSION_RATE) {
        if i > j {
            std::mem::swap(&mut i, &mut j);
        }
        genes[i..=j].reverse();
    } else {
        genes.swap(i, j);
    }
}

fn tournament(pop: &Population, size: usize, rng: &mut ChaCha8Rng) -> usize {
    let mut best = rng.random_range(0..pop.lengths.len());
    for _ in 1..size {
        let other = rng.random_range(0..pop.lengths.len());
        if pop.lengths[other] < pop.lengths[best] {
            best = other;
        }
    }
    best
}

fn random_population(n: usize, size: usize, d: &[f64], rng: &mut ChaCha8Rng) -> Population {
    let m = n - 1;
    let mut genes = Vec::with_capacity(size * m);
    for _ in 0..size {
        let start = genes.len();
        genes.extend(1..n);
        let chromosome = &mut genes[start..];
        for k in (1..m).rev() {
            chromosome.swap(k, rng.random_range(0..=k));
        }
    }
    let lengths = (0..size).map(|i| length_of(&genes[i * m..(i + 1) * m], d, n)).collect();
    Population { genes, lengths, m }
}

/// One generation: elites copied, the rest bred by tournament, crossover and mutation.
fn breed(
    pop: &Population,
    next: &mut Population,
    s: &GaSettings,
    d: &[f64],
    n: usize,
    rng: &mut ChaCha8Rng,
    taken: &mut [bool],
) {
    let m = pop.m;
    let rank = pop.ranking();
    for (slot, &e) in rank.iter().take(s.elitism).enumerate() {
        next.genes[slot * m..(slot + 1) * m].copy_from_slice(pop.chromosome(e));
        next.lengths[slot] = pop.lengths[e];
    }
    for slot in s.elitism..s.population {
        let a = tournament(pop, s.tournament, rng);
        let b = tournament(pop, s.tournament, rng);
        let child = &mut next.genes[slot * m..(slot + 1) * m];
        if rng.random_bool(s.crossover_rate) {
            order_crossover(pop.chromosome(a), pop.chromosome(b), rng, taken, child);
        } else {
            child.copy_from_slice(pop.chromosome(a));
        }
        if rng.random_bool(s.mutation_rate) {
            mutate(child, rng);
        }
        next.lengths[slot] = length_of(child, d, n);
    }
}

/// The GA tour over the goals of `d`, starting at goal 0; seeded and deterministic. `stop` is
/// polled once per generation; a stopped run returns the best tour of its last generation.
///
/// # Errors
/// [`PlanError::InvalidParameter`] for invalid settings.
///
/// [`PlanError::InvalidParameter`]: crate::error::PlanError::InvalidParameter
pub fn ga_tour(d: &DistanceMatrix, settings: &GaSettings, seed: u64, stop: &Termination) -> Result<Vec<usize>> {
    settings.validate()?;
    let n = d.len();
    if n <= 3 {
        return Ok((0..n).collect());
    }
    let d = d.as_slice();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut pop = random_population(n, settings.population, d, &mut rng);
    let mut next = Population { genes: pop.genes.clone(), lengths: pop.lengths.clone(), m: pop.m };
    let mut taken = vec![false; n];
    let mut best = pop.lengths.iter().copied().fold(f64::INFINITY, f64::min);
    let mut since = 0;
    let (generations, stall) = settings.budget(n);
    for _ in 0..generations {
        if stop.stopped() {
            break;
        }
        breed(&pop, &mut next, settings, d, n, &mut rng, &mut taken);
        std::mem::swap(&mut pop, &mut next);
        let gen_best = pop.lengths.iter().copied().fold(f64::INFINITY, f64::min);
        if gen_best < best - IMPROVEMENT_EPS {
            best = gen_best;
            since = 0;
        } else {
            since += 1;
            if since >= stall {
                break;
            }
        }
    }
    let winner = pop.ranking()[0];
    let mut tour = vec![0];
    tour.extend_from_slice(pop.chromosome(winner));
    Ok(tour)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::order::tour_length;
    use rand::RngExt;

    fn matrix(n: usize, dist: impl Fn(usize, usize) -> f64) -> DistanceMatrix {
        DistanceMatrix::new((0..n * n).map(|k| dist(k / n, k % n)).collect(), n).unwrap()
    }

    fn ga(n: usize, dist: impl Fn(usize, usize) -> f64, s: &GaSettings, seed: u64) -> Vec<usize> {
        ga_tour(&matrix(n, dist), s, seed, &Termination::never()).unwrap()
    }

    #[test]
    fn ga_finds_the_optimum_on_small_instances() {
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        for trial in 0..200 {
            let n = 4 + trial % 5;
            let pts: Vec<(f64, f64)> =
                (0..n).map(|_| (rng.random_range(0.0..100.0), rng.random_range(0.0..100.0))).collect();
            let dist = |a: usize, b: usize| (pts[a].0 - pts[b].0).hypot(pts[a].1 - pts[b].1);
            let tour = ga(n, dist, &GaSettings::default(), trial as u64);
            let mut sorted = tour.clone();
            sorted.sort_unstable();
            assert_eq!(sorted, (0..n).collect::<Vec<_>>());
            assert_eq!(tour[0], 0);
            let matrix: Vec<f64> = (0..n * n).map(|k| dist(k / n, k % n)).collect();
            let opt = crate::order::testing::brute_force(&matrix, n);
            assert!(
                (tour_length(&tour, dist) - opt).abs() < 1e-9,
                "trial {trial}: n={n} {} vs {opt}",
                tour_length(&tour, dist)
            );
        }
    }

    #[test]
    fn same_seed_same_tour() {
        let dist = |a: usize, b: usize| ((a * 7 % 11) as f64 - (b * 7 % 11) as f64).abs() + 1.0;
        let s = GaSettings::default();
        assert_eq!(ga(10, dist, &s, 5), ga(10, dist, &s, 5));
    }

    #[test]
    fn bad_settings_are_refused() {
        let dist = |_: usize, _: usize| 1.0;
        let bad = GaSettings { population: 1, ..GaSettings::default() };
        assert!(ga_tour(&matrix(5, dist), &bad, 0, &Termination::never()).is_err());
        let bad = GaSettings { mutation_rate: 1.5, ..GaSettings::default() };
        assert!(ga_tour(&matrix(5, dist), &bad, 0, &Termination::never()).is_err());
    }
}
