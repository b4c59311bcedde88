//! Goal ordering by a genetic algorithm, as in the paper: straight-line distances (obstacles
//! ignored), a closed tour that starts and ends at goal 0.
//!
//! Encoding: a chromosome is a permutation of the goals 1..n (goal 0 is fixed first). Each
//! generation keeps the `elitism` best, then fills the population with children of parents
//! chosen by tournament: order crossover (OX1) with probability `crossover_rate`, then, with
//! probability `mutation_rate`, an inversion (half the time) or a swap mutation. The run stops
//! after `generations` generations or `stall` generations without improvement.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{PlanError, Result};

/// Parameters of the genetic algorithm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaSettings {
    /// Individuals per generation.
    pub population: usize,
    /// Upper bound on generations.
    pub generations: usize,
    /// Stop after this many generations without improvement.
    pub stall: usize,
    /// Tournament size of parent selection.
    pub tournament: usize,
    /// Individuals copied unchanged into the next generation.
    pub elitism: usize,
    /// Probability that two parents are recombined (else the first is copied).
    pub crossover_rate: f64,
    /// Probability that a child is mutated.
    pub mutation_rate: f64,
}

impl Default for GaSettings {
    /// Defaults that reach the brute-force optimum on small instances in well under a
    /// millisecond (see the tests and the benchmarks).
    fn default() -> Self {
        Self { population: 60, generations: 600, stall: 150, tournament: 3, elitism: 2, crossover_rate: 0.9, mutation_rate: 0.4 }
    }
}

impl GaSettings {
    /// Checks the ranges.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for a population under 2, a tournament of 0, an elitism
    /// not below the population, or a rate outside [0, 1].
    pub fn validate(&self) -> Result<()> {
        let bad = |name: &'static str, message: String| Err(PlanError::InvalidParameter { name, message });
        if self.population < 2 || self.population > 100_000 {
            return bad("ga_population", format!("{} (must be 2 to 100000)", self.population));
        }
        if self.tournament == 0 || self.tournament > self.population {
            return bad("ga_tournament", format!("{} (must be 1 to the population)", self.tournament));
        }
        if self.elitism >= self.population {
            return bad("ga_elitism", format!("{} (must be below the population)", self.elitism));
        }
        for (name, v) in [("ga_crossover", self.crossover_rate), ("ga_mutation", self.mutation_rate)] {
            if !(0.0..=1.0).contains(&v) {
                return bad(name, format!("{v} (must be a probability in [0, 1])"));
            }
        }
        Ok(())
    }
}

/// A tour with its length.
#[derive(Debug, Clone)]
struct Individual {
    genes: Vec<usize>,
    length: f64,
}

fn length_of(genes: &[usize], dist: &dyn Fn(usize, usize) -> f64) -> f64 {
    let Some((&first, &last)) = genes.first().zip(genes.last()) else { return 0.0 };
    dist(0, first) + genes.windows(2).map(|w| dist(w[0], w[1])).sum::<f64>() + dist(last, 0)
}

/// Order crossover: a slice of `a` stays in place, the rest is filled in `b`'s order.
fn order_crossover(a: &[usize], b: &[usize], rng: &mut ChaCha8Rng, n_goals: usize) -> Vec<usize> {
    let m = a.len();
    let (mut i, mut j) = (rng.random_range(0..m), rng.random_range(0..m));
    if i > j {
        std::mem::swap(&mut i, &mut j);
    }
    let mut taken = vec![false; n_goals];
    let mut child = vec![usize::MAX; m];
    for k in i..=j {
        child[k] = a[k];
        taken[a[k]] = true;
    }
    let mut fill = b.iter().copied().filter(|&g| !taken[g]);
    for slot in child.iter_mut().filter(|s| **s == usize::MAX) {
        *slot = fill.next().unwrap_or(0);
    }
    child
}

fn mutate(genes: &mut [usize], rng: &mut ChaCha8Rng) {
    let m = genes.len();
    let (mut i, mut j) = (rng.random_range(0..m), rng.random_range(0..m));
    if rng.random_bool(0.5) {
        if i > j {
            std::mem::swap(&mut i, &mut j);
        }
        genes[i..=j].reverse();
    } else {
        genes.swap(i, j);
    }
}

fn tournament<'p>(pop: &'p [Individual], size: usize, rng: &mut ChaCha8Rng) -> &'p Individual {
    let mut best = &pop[rng.random_range(0..pop.len())];
    for _ in 1..size {
        let other = &pop[rng.random_range(0..pop.len())];
        if other.length < best.length {
            best = other;
        }
    }
    best
}

/// The GA tour over `n` goals under `dist`, starting at goal 0; seeded and deterministic.
///
/// # Errors
/// [`PlanError::InvalidParameter`] for invalid settings.
pub fn ga_tour(n: usize, dist: &dyn Fn(usize, usize) -> f64, settings: &GaSettings, seed: u64) -> Result<Vec<usize>> {
    settings.validate()?;
    if n <= 3 {
        return Ok((0..n).collect());
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut pop: Vec<Individual> = (0..settings.population)
        .map(|_| {
            let mut genes: Vec<usize> = (1..n).collect();
            for k in (1..genes.len()).rev() {
                genes.swap(k, rng.random_range(0..=k));
            }
            let length = length_of(&genes, dist);
            Individual { genes, length }
        })
        .collect();
    let by_length = |a: &Individual, b: &Individual| a.length.total_cmp(&b.length);
    pop.sort_by(by_length);
    let (mut best, mut since) = (pop[0].length, 0);
    for _ in 0..settings.generations {
        let mut next: Vec<Individual> = pop[..settings.elitism].to_vec();
        while next.len() < settings.population {
            let a = tournament(&pop, settings.tournament, &mut rng);
            let b = tournament(&pop, settings.tournament, &mut rng);
            let mut genes = if rng.random_bool(settings.crossover_rate) { order_crossover(&a.genes, &b.genes, &mut rng, n) } else { a.genes.clone() };
            if rng.random_bool(settings.mutation_rate) {
                mutate(&mut genes, &mut rng);
            }
            let length = length_of(&genes, dist);
            next.push(Individual { genes, length });
        }
        next.sort_by(by_length);
        pop = next;
        if pop[0].length < best - 1e-12 {
            best = pop[0].length;
            since = 0;
        } else {
            since += 1;
            if since >= settings.stall {
                break;
            }
        }
    }
    let mut tour = vec![0];
    tour.extend_from_slice(&pop[0].genes);
    Ok(tour)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tour::tour_length;
    use rand::RngExt;

    fn brute_force(n: usize, dist: &dyn Fn(usize, usize) -> f64) -> f64 {
        fn permute(rest: &mut Vec<usize>, k: usize, dist: &dyn Fn(usize, usize) -> f64, best: &mut f64) {
            if k == rest.len() {
                let mut t = vec![0];
                t.extend_from_slice(rest);
                *best = best.min(tour_length(&t, dist));
                return;
            }
            for i in k..rest.len() {
                rest.swap(k, i);
                permute(rest, k + 1, dist, best);
                rest.swap(k, i);
            }
        }
        let mut rest: Vec<usize> = (1..n).collect();
        let mut best = f64::INFINITY;
        permute(&mut rest, 0, dist, &mut best);
        best
    }

    #[test]
    fn ga_finds_the_optimum_on_small_instances() {
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        for trial in 0..200 {
            let n = 4 + trial % 5;
            let pts: Vec<(f64, f64)> = (0..n).map(|_| (rng.random_range(0.0..100.0), rng.random_range(0.0..100.0))).collect();
            let dist = |a: usize, b: usize| (pts[a].0 - pts[b].0).hypot(pts[a].1 - pts[b].1);
            let tour = ga_tour(n, &dist, &GaSettings::default(), trial as u64).unwrap();
            let mut sorted = tour.clone();
            sorted.sort_unstable();
            assert_eq!(sorted, (0..n).collect::<Vec<_>>());
            assert_eq!(tour[0], 0);
            let opt = brute_force(n, &dist);
            assert!((tour_length(&tour, dist) - opt).abs() < 1e-9, "trial {trial}: n={n} {} vs {opt}", tour_length(&tour, dist));
        }
    }

    #[test]
    fn same_seed_same_tour() {
        let dist = |a: usize, b: usize| ((a * 7 % 11) as f64 - (b * 7 % 11) as f64).abs() + 1.0;
        let s = GaSettings::default();
        assert_eq!(ga_tour(10, &dist, &s, 5).unwrap(), ga_tour(10, &dist, &s, 5).unwrap());
    }

    #[test]
    fn bad_settings_are_refused() {
        let dist = |_: usize, _: usize| 1.0;
        let bad = GaSettings { population: 1, ..GaSettings::default() };
        assert!(ga_tour(5, &dist, &bad, 0).is_err());
        let bad = GaSettings { mutation_rate: 1.5, ..GaSettings::default() };
        assert!(ga_tour(5, &dist, &bad, 0).is_err());
    }
}
