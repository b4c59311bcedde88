//! Goal ordering by a genetic algorithm, as in the paper: straight-line distances (obstacles
//! ignored), a closed tour that starts and ends at goal 0.
//!
//! Encoding: a chromosome is a permutation of the goals 1..n (goal 0 is fixed first). Each
//! generation keeps the `elitism` best, then fills the population with children of parents
//! chosen by tournament: order crossover (OX1) with probability `crossover_rate`, then, with
//! probability `mutation_rate`, an inversion (half the time) or a swap mutation. The run stops
//! after `generations` generations or `stall` generations without improvement; 0 for either
//! means a budget that grows with the number of goals (see [`GaSettings::budget`]).

use rand::distr::{Bernoulli, Distribution};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{PlanError, Result};
use crate::order::matrix::DistanceMatrix;
use crate::settings::GaSettings;
use crate::termination::Termination;

/// Smallest shortening of the best length that resets the stall count: below it a change is
/// rounding noise.
const IMPROVEMENT_EPS: f64 = 1e-12;

/// Probability that a mutation is an inversion (else a swap).
const INVERSION_RATE: f64 = 0.5;

/// Most genes (goals after goal 0) for which the shortest length a chromosome can have is
/// found by enumeration before the run, so that the run can end as soon as it is reached (see
/// [`shortest_length`]); 8! orders at most, pruned, well under the cost of the stall rule.
const ENUMERATED_GENES: usize = 8;

/// Elites up to this many are picked by insertion; more by a partial selection.
const INSERTION_ELITES: usize = 8;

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

    /// Whether individual `a` ranks before `b`: shorter, or as long with the lower index.
    fn before(&self, a: usize, b: usize) -> bool {
        self.lengths[a].total_cmp(&self.lengths[b]).then(a.cmp(&b)).is_lt()
    }

    /// The first `k` individuals by rank (shortest first, ties to the lower index) into
    /// `out`, which holds `0..size` or any arrangement of it on return; no allocation.
    fn best_into(&self, k: usize, out: &mut [usize]) {
        if k <= INSERTION_ELITES {
            let mut filled = 0;
            for i in 0..self.lengths.len() {
                if filled == k && !self.before(i, out[k - 1]) {
                    continue;
                }
                let mut at = filled.min(k - 1);
                while at > 0 && self.before(i, out[at - 1]) {
                    out[at] = out[at - 1];
                    at -= 1;
                }
                out[at] = i;
                filled = (filled + 1).min(k);
            }
        } else {
            for (i, slot) in out.iter_mut().enumerate() {
                *slot = i;
            }
            let cmp = |&a: &usize, &b: &usize| self.lengths[a].total_cmp(&self.lengths[b]).then(a.cmp(&b));
            out.select_nth_unstable_by(k - 1, cmp);
            out[..k].sort_unstable_by(cmp);
        }
    }

    /// The best individual: shortest, ties to the lower index.
    fn best(&self) -> usize {
        (1..self.lengths.len()).fold(0, |best, i| if self.before(i, best) { i } else { best })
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

/// The shortest [`length_of`] over every chromosome of `m = n - 1` genes, rounding included,
/// by a pruned enumeration; `None` when it is not found cheaply: more than
/// [`ENUMERATED_GENES`] genes, or a distance that is negative or NaN (the pruning needs sums
/// that never decrease).
///
/// The sums are formed exactly as [`length_of`] forms them, so a chromosome whose length
/// equals this value is as short as any can be: no later child can rank before it.
fn shortest_length(d: &[f64], n: usize) -> Option<f64> {
    /// Extends `genes[..k]` (legs summed in `inner`, the first leg from goal 0 in `head`).
    fn extend(genes: &mut [usize], k: usize, head: f64, inner: f64, d: &[f64], n: usize, best: &mut f64) {
        let m = genes.len();
        let last = genes[k - 1];
        if k == m {
            *best = best.min(head + inner + d[last * n]);
            return;
        }
        for i in k..m {
            genes.swap(k, i);
            let next = inner + d[last * n + genes[k]];
            // sums of non-negative legs never decrease, rounding included
            if head + next < *best {
                extend(genes, k + 1, head, next, d, n, best);
            }
            genes.swap(k, i);
        }
    }
    let m = n.checked_sub(1)?;
    if m == 0 || m > ENUMERATED_GENES || d.iter().any(|x| x.is_nan() || *x < 0.0) {
        return None;
    }
    // the empty sum, as `length_of` starts its own
    let zero = std::iter::empty::<f64>().sum::<f64>();
    let mut genes: Vec<usize> = (1..n).collect();
    let mut best = f64::INFINITY;
    for i in 0..m {
        genes.swap(0, i);
        let head = d[genes[0]];
        extend(&mut genes, 1, head, zero, d, n, &mut best);
        genes.swap(0, i);
    }
    Some(best)
}

/// Order crossover (OX1) of `a` and `b` on the slice `i..=j`: the slice of `a` stays in place,
/// the other slots take the remaining goals in `b`'s order. `taken` has a flag per goal and
/// `rest` room for `m` genes.
fn order_crossover(
    a: &[usize],
    b: &[usize],
    (i, j): (usize, usize),
    taken: &mut [bool],
    rest: &mut [usize],
    child: &mut [usize],
) {
    let m = a.len();
    taken.fill(false);
    child[i..=j].copy_from_slice(&a[i..=j]);
    for &g in &a[i..=j] {
        taken[g] = true;
    }
    // the goals of b outside the slice, in b's order, without a branch per goal
    let mut count = 0;
    for &g in b {
        rest[count] = g;
        count += usize::from(!taken[g]);
    }
    debug_assert_eq!(count, m - (j + 1 - i));
    child[..i].copy_from_slice(&rest[..i]);
    child[j + 1..].copy_from_slice(&rest[i..count]);
}

/// The random draws of one generation, each a distribution made once per run.
struct Draws {
    crossover: Bernoulli,
    mutation: Bernoulli,
    inversion: Bernoulli,
}

impl Draws {
    fn new(s: &GaSettings) -> Result<Self> {
        let bernoulli = |name: &'static str, p: f64| {
            Bernoulli::new(p)
                .map_err(|_| PlanError::InvalidParameter { name, message: format!("{p} is not a probability") })
        };
        Ok(Self {
            crossover: bernoulli("ga_crossover", s.crossover_rate)?,
            mutation: bernoulli("ga_mutation", s.mutation_rate)?,
            inversion: bernoulli("ga_mutation", INVERSION_RATE)?,
        })
    }
}

fn mutate(genes: &mut [usize], rng: &mut ChaCha8Rng, draws: &Draws) {
    let m = genes.len();
    let (mut i, mut j) = (rng.random_range(0..m), rng.random_range(0..m));
    if draws.inversion.sample(rng) {
        if i > j {
            std::mem::swap(&mut i, &mut j);
        }
        genes[i..=j].reverse();
    } else {
        genes.swap(i, j);
    }
}

fn tournament(lengths: &[f64], size: usize, rng: &mut ChaCha8Rng) -> usize {
    let mut best = rng.random_range(0..lengths.len());
    for _ in 1..size {
        let other = rng.random_range(0..lengths.len());
        if lengths[other] < lengths[best] {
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

/// Buffers a run reuses every generation.
struct Scratch {
    /// A flag per goal (order crossover).
    taken: Vec<bool>,
    /// Genes of the second parent left for the child (order crossover).
    rest: Vec<usize>,
    /// Individuals by rank (the elites first).
    rank: Vec<usize>,
}

/// One generation: elites copied, the rest bred by tournament, crossover and mutation. A
/// child that is a copy of a parent, gene for gene, takes the parent's length (the same sum).
#[allow(clippy::too_many_arguments, reason = "one generation's inputs, outputs and buffers")]
fn breed(
    pop: &Population,
    next: &mut Population,
    s: &GaSettings,
    draws: &Draws,
    d: &[f64],
    n: usize,
    rng: &mut ChaCha8Rng,
    scratch: &mut Scratch,
) {
    let m = pop.m;
    if s.elitism > 0 {
        pop.best_into(s.elitism, &mut scratch.rank);
    }
    for (slot, &e) in scratch.rank.iter().take(s.elitism).enumerate() {
        next.genes[slot * m..(slot + 1) * m].copy_from_slice(pop.chromosome(e));
        next.lengths[slot] = pop.lengths[e];
    }
    for slot in s.elitism..s.population {
        let a = tournament(&pop.lengths, s.tournament, rng);
        let b = tournament(&pop.lengths, s.tournament, rng);
        let child = &mut next.genes[slot * m..(slot + 1) * m];
        let (pa, pb) = (pop.chromosome(a), pop.chromosome(b));
        let mut known = if draws.crossover.sample(rng) {
            let (mut i, mut j) = (rng.random_range(0..m), rng.random_range(0..m));
            if i > j {
                std::mem::swap(&mut i, &mut j);
            }
            order_crossover(pa, pb, (i, j), &mut scratch.taken, &mut scratch.rest, child);
            if child == pa {
                Some(pop.lengths[a])
            } else if child == pb {
                Some(pop.lengths[b])
            } else {
                None
            }
        } else {
            child.copy_from_slice(pa);
            Some(pop.lengths[a])
        };
        if draws.mutation.sample(rng) {
            mutate(child, rng, draws);
            known = None;
        }
        next.lengths[slot] = known.unwrap_or_else(|| length_of(child, d, n));
    }
}

/// The GA tour over the goals of `d`, starting at goal 0; seeded and deterministic. `stop` is
/// polled once per generation; a stopped run returns the best tour of its last generation.
///
/// On at most [`ENUMERATED_GENES`] + 1 goals the run also ends once its best tour is as short
/// as any tour can be (found by enumeration): from then on no generation changes the best
/// tour, so the tour returned is the one the full run would return.
///
/// # Errors
/// [`PlanError::InvalidParameter`] for invalid settings.
pub fn ga_tour(d: &DistanceMatrix, settings: &GaSettings, seed: u64, stop: &Termination) -> Result<Vec<usize>> {
    settings.validate()?;
    let n = d.len();
    if n <= 3 {
        return Ok((0..n).collect());
    }
    let draws = Draws::new(settings)?;
    let d = d.as_slice();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut pop = random_population(n, settings.population, d, &mut rng);
    let mut next = Population { genes: pop.genes.clone(), lengths: pop.lengths.clone(), m: pop.m };
    let mut scratch = Scratch { taken: vec![false; n], rest: vec![0; n], rank: vec![0; settings.population] };
    // an elite keeps the best tour from one generation to the next, so reaching the shortest
    // length settles the result
    let shortest = if settings.elitism > 0 { shortest_length(d, n) } else { None };
    let mut best = pop.lengths.iter().copied().fold(f64::INFINITY, f64::min);
    let mut gen_best = best;
    let mut since = 0;
    let (generations, stall) = settings.budget(n);
    for _ in 0..generations {
        if stop.stopped() || shortest.is_some_and(|s| gen_best <= s) {
            break;
        }
        breed(&pop, &mut next, settings, &draws, d, n, &mut rng, &mut scratch);
        std::mem::swap(&mut pop, &mut next);
        gen_best = pop.lengths.iter().copied().fold(f64::INFINITY, f64::min);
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
    let mut tour = vec![0];
    tour.extend_from_slice(pop.chromosome(pop.best()));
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
