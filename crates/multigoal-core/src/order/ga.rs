//! Goal ordering by a genetic algorithm, as in the paper: straight-line distances (obstacles
//! ignored), a closed tour that starts and ends at goal 0.
//!
//! Encoding: a chromosome is a permutation of the goals 1..n (goal 0 is fixed first). Each
//! generation keeps the `elitism` best, then fills the population with children of parents
//! chosen by tournament: order crossover (OX1) with probability `crossover_rate`, then, with
//! probability `mutation_rate`, an inversion (half the time) or a swap mutation. The run stops
//! after `generations` generations or `stall` generations without improvement; 0 for either
//! means a budget that grows with the number of goals (see [`GaSettings::budget`]).
//!
//! Cost per child: a child that is a parent gene for gene (no crossover, or a crossover of
//! alike parents) takes the parent's length, and a mutation of it updates that length from the
//! legs it changes (O(1) on a symmetric matrix and more than 9 goals: on fewer, every length
//! is a full sum, to be matched exactly against the enumerated optimum that ends the run
//! early); only other children are summed in full. No
//! buffer is allocated after the first generation, and the random draws come from a small
//! seeded generator (xoshiro256++).

use crate::error::Result;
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

/// The xoshiro256++ generator (Blackman and Vigna), its state seeded by SplitMix64: the same
/// seed gives the same draws on every platform. Small draws share a 64-bit output: each takes
/// [`SMALL_BITS`] bits of it.
struct Xoshiro {
    s: [u64; 4],
    /// Bits of the last output not yet used, lowest first.
    pool: u64,
    /// How many.
    left: u32,
}

/// Bits of a small draw: three to a 64-bit output.
const SMALL_BITS: u32 = 21;

/// Ranges up to this size are drawn from [`SMALL_BITS`] bits (a bias under `k / 2^21`, 0.05%);
/// larger ones from 32.
const SMALL_RANGE: usize = 1 << 10;

impl Xoshiro {
    fn new(seed: u64) -> Self {
        let mut x = seed;
        let mut split = || {
            x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        };
        Self { s: [split(), split(), split(), split()], pool: 0, left: 0 }
    }

    #[inline]
    fn next(&mut self) -> u64 {
        let s = &mut self.s;
        let out = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        out
    }

    /// [`SMALL_BITS`] random bits.
    #[inline]
    fn small(&mut self) -> u64 {
        if self.left < SMALL_BITS {
            self.pool = self.next();
            self.left = 64;
        }
        let bits = self.pool & ((1 << SMALL_BITS) - 1);
        self.pool >>= SMALL_BITS;
        self.left -= SMALL_BITS;
        bits
    }

    /// A draw from `0..k`, `k` below 2^32, by multiply and shift.
    #[inline]
    fn below(&mut self, k: usize) -> usize {
        if k <= SMALL_RANGE {
            ((self.small() * k as u64) >> SMALL_BITS) as usize
        } else {
            (((self.next() >> 32) * k as u64) >> 32) as usize
        }
    }

    /// True with the probability of `chance` (see [`Chance`]).
    fn hit(&mut self, chance: Chance) -> bool {
        self.small() < chance.0
    }
}

/// A probability as a threshold on [`SMALL_BITS`] random bits: 0 never hits, 1 always does.
#[derive(Clone, Copy)]
struct Chance(u64);

impl Chance {
    fn new(p: f64) -> Self {
        Self((p.clamp(0.0, 1.0) * (1u64 << SMALL_BITS) as f64).round() as u64)
    }
}

/// The population: `size` chromosomes of `m` genes each, stored flat, with their lengths and
/// tags: individuals with the same tag have the same genes (a copy keeps its parent's tag).
struct Population {
    genes: Vec<usize>,
    lengths: Vec<f64>,
    tags: Vec<u64>,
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
    /// `out[..k]`; `out` has a slot per individual. No allocation.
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

/// Whether `d` (n x n) is finite and symmetric: reversing a stretch of a tour then keeps its
/// inner legs, and a change of length is a finite difference (no infinity less infinity).
fn symmetric(d: &[f64], n: usize) -> bool {
    d.iter().all(|x| x.is_finite())
        && (0..n).all(|a| (a + 1..n).all(|b| d[a * n + b].to_bits() == d[b * n + a].to_bits()))
}

/// The change of the closed-tour length when `genes[i..=j]` is reversed (`i <= j`), on a
/// symmetric matrix: only the two legs at the ends of the stretch change.
fn inversion_delta(genes: &[usize], (i, j): (usize, usize), d: &[f64], n: usize) -> f64 {
    let m = genes.len();
    let before = if i == 0 { 0 } else { genes[i - 1] };
    let after = if j + 1 == m { 0 } else { genes[j + 1] };
    let (gi, gj) = (genes[i], genes[j]);
    d[before * n + gj] + d[gi * n + after] - d[before * n + gi] - d[gj * n + after]
}

/// The change of the closed-tour length when genes `i < j` are swapped: the legs into and out
/// of both positions (three legs when they are adjacent).
fn swap_delta(genes: &[usize], (i, j): (usize, usize), d: &[f64], n: usize) -> f64 {
    let m = genes.len();
    let at = |k: usize| if k == usize::MAX || k == m { 0 } else { genes[k] };
    let leg = |a: usize, b: usize| d[a * n + b];
    let (gi, gj) = (genes[i], genes[j]);
    let (pi, nj) = (at(i.wrapping_sub(1)), at(j + 1));
    if j == i + 1 {
        return leg(pi, gj) + leg(gj, gi) + leg(gi, nj) - leg(pi, gi) - leg(gi, gj) - leg(gj, nj);
    }
    let (ni, pj) = (genes[i + 1], genes[j - 1]);
    leg(pi, gj) + leg(gj, ni) + leg(pj, gi) + leg(gi, nj) - leg(pi, gi) - leg(gi, ni) - leg(pj, gj) - leg(gj, nj)
}

/// Order crossover (OX1) of `a` and `b` on the slice `i..=j`: the slice of `a` stays in place,
/// the other slots take the remaining goals in `b`'s order. `taken` has a flag per goal and
/// `rest` room for `m` genes. Returns whether the child is `a`, gene for gene.
fn order_crossover(
    a: &[usize],
    b: &[usize],
    (i, j): (usize, usize),
    taken: &mut [bool],
    rest: &mut [usize],
    child: &mut [usize],
) -> bool {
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
    let mut differ = 0;
    for ((c, &g), &x) in child[..i].iter_mut().zip(&rest[..i]).zip(&a[..i]) {
        *c = g;
        differ |= g ^ x;
    }
    for ((c, &g), &x) in child[j + 1..].iter_mut().zip(&rest[i..count]).zip(&a[j + 1..]) {
        *c = g;
        differ |= g ^ x;
    }
    differ == 0
}

/// The rates of a run as thresholds.
#[derive(Clone, Copy)]
struct Rates {
    crossover: Chance,
    mutation: Chance,
    inversion: Chance,
}

/// Mutates `genes`: `None` when the mutation left them as they were (one position drawn
/// twice), else the change of their length (0 without `delta`: the matrix is not symmetric
/// or the length is not kept up to date).
fn mutate(genes: &mut [usize], rng: &mut Xoshiro, rates: Rates, delta: Option<(&[f64], usize)>) -> Option<f64> {
    let m = genes.len();
    let (mut i, mut j) = (rng.below(m), rng.below(m));
    if i > j {
        std::mem::swap(&mut i, &mut j);
    }
    let inversion = rng.hit(rates.inversion);
    if i == j {
        return None;
    }
    let change = match delta {
        Some((d, n)) if inversion => inversion_delta(genes, (i, j), d, n),
        Some((d, n)) => swap_delta(genes, (i, j), d, n),
        None => 0.0,
    };
    if inversion {
        genes[i..=j].reverse();
    } else {
        genes.swap(i, j);
    }
    Some(change)
}

/// The index of the shortest of `size` individuals drawn at random (the first drawn on ties).
/// On a population up to [`SMALL_RANGE`] three draws share one output of the generator.
#[inline]
fn tournament(lengths: &[f64], size: usize, rng: &mut Xoshiro) -> usize {
    let k = lengths.len();
    if k > SMALL_RANGE {
        let mut best = rng.below(k);
        for _ in 1..size {
            let other = rng.below(k);
            if lengths[other] < lengths[best] {
                best = other;
            }
        }
        return best;
    }
    let mut bits = rng.next();
    let mut left = 64 / SMALL_BITS;
    let mut draw = || {
        if left == 0 {
            (bits, left) = (rng.next(), 64 / SMALL_BITS);
        }
        let i = (((bits & ((1 << SMALL_BITS) - 1)) * k as u64) >> SMALL_BITS) as usize;
        bits >>= SMALL_BITS;
        left -= 1;
        i
    };
    let mut best = draw();
    for _ in 1..size {
        let other = draw();
        if lengths[other] < lengths[best] {
            best = other;
        }
    }
    best
}

fn random_population(n: usize, size: usize, d: &[f64], rng: &mut Xoshiro) -> Population {
    let m = n - 1;
    let mut genes = Vec::with_capacity(size * m);
    for _ in 0..size {
        let start = genes.len();
        genes.extend(1..n);
        let chromosome = &mut genes[start..];
        for k in (1..m).rev() {
            chromosome.swap(k, rng.below(k + 1));
        }
    }
    let lengths = (0..size).map(|i| length_of(&genes[i * m..(i + 1) * m], d, n)).collect();
    Population { genes, lengths, tags: (0..size as u64).collect(), m }
}

/// What a run reuses every generation.
struct Breeder<'a> {
    settings: &'a GaSettings,
    rates: Rates,
    d: &'a [f64],
    n: usize,
    /// Mutations update a known length (a symmetric matrix, no enumerated optimum to match).
    incremental: bool,
    /// A flag per goal (order crossover).
    taken: Vec<bool>,
    /// Genes of the second parent left for the child (order crossover).
    rest: Vec<usize>,
    /// Individuals by rank (the elites first).
    rank: Vec<usize>,
    /// The tag of the next new chromosome.
    tag: u64,
}

impl Breeder<'_> {
    /// One generation from `pop` into `next`: elites copied, the rest bred by tournament,
    /// crossover and mutation. A child that is a parent gene for gene takes the parent's
    /// length; mutated, that length is updated when `incremental`, else summed again.
    fn breed(&mut self, pop: &Population, next: &mut Population, rng: &mut Xoshiro) {
        let (s, m, d, n) = (self.settings, pop.m, self.d, self.n);
        if s.elitism > 0 {
            pop.best_into(s.elitism, &mut self.rank);
        }
        for (slot, &e) in self.rank.iter().take(s.elitism).enumerate() {
            next.genes[slot * m..(slot + 1) * m].copy_from_slice(pop.chromosome(e));
            next.lengths[slot] = pop.lengths[e];
            next.tags[slot] = pop.tags[e];
        }
        for slot in s.elitism..s.population {
            let a = tournament(&pop.lengths, s.tournament, rng);
            let b = tournament(&pop.lengths, s.tournament, rng);
            let child = &mut next.genes[slot * m..(slot + 1) * m];
            let pa = pop.chromosome(a);
            // a crossover of a chromosome with itself gives it back (late in a run, most pairs)
            let copy = if rng.hit(self.rates.crossover) && pop.tags[a] != pop.tags[b] && pa != pop.chromosome(b) {
                let (mut i, mut j) = (rng.below(m), rng.below(m));
                if i > j {
                    std::mem::swap(&mut i, &mut j);
                }
                order_crossover(pa, pop.chromosome(b), (i, j), &mut self.taken, &mut self.rest, child)
            } else {
                child.copy_from_slice(pa);
                true
            };
            // the child's length when known without a full sum, and whether its genes are a's
            let (mut known, mut same) = (copy.then_some(pop.lengths[a]), copy);
            if rng.hit(self.rates.mutation) {
                let delta = (self.incremental && copy).then_some((d, n));
                if let Some(change) = mutate(child, rng, self.rates, delta) {
                    known = known.filter(|_| delta.is_some()).map(|l| l + change);
                    same = false;
                }
            }
            next.lengths[slot] = known.unwrap_or_else(|| length_of(child, d, n));
            next.tags[slot] = if same {
                pop.tags[a]
            } else {
                self.tag += 1;
                self.tag
            };
        }
    }
}

/// The GA tour over the goals of `d`, starting at goal 0; seeded and deterministic. `stop` is
/// polled once per generation; a stopped run returns the best tour of its last generation.
///
/// On at most 9 goals the run also ends once its best tour is as short
/// as any tour can be (found by enumeration, rounding included): from then on no generation
/// changes the best tour, so the tour returned is the one the full run would return.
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
    let mut rng = Xoshiro::new(seed);
    let mut pop = random_population(n, settings.population, d, &mut rng);
    let mut next =
        Population { genes: pop.genes.clone(), lengths: pop.lengths.clone(), tags: pop.tags.clone(), m: pop.m };
    // an elite keeps the best tour from one generation to the next, so reaching the shortest
    // length settles the result
    let shortest = if settings.elitism > 0 { shortest_length(d, n) } else { None };
    let mut breeder = Breeder {
        settings,
        rates: Rates {
            crossover: Chance::new(settings.crossover_rate),
            mutation: Chance::new(settings.mutation_rate),
            inversion: Chance::new(INVERSION_RATE),
        },
        d,
        n,
        incremental: shortest.is_none() && symmetric(d, n),
        taken: vec![false; n],
        rest: vec![0; n],
        rank: vec![0; settings.population],
        tag: settings.population as u64,
    };
    let mut best = pop.lengths.iter().copied().fold(f64::INFINITY, f64::min);
    let mut gen_best = best;
    let mut since = 0;
    let (generations, stall) = settings.budget(n);
    for _ in 0..generations {
        if stop.stopped() || shortest.is_some_and(|s| gen_best <= s) {
            break;
        }
        breeder.breed(&pop, &mut next, &mut rng);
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
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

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
    fn mutation_deltas_match_full_sums() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for trial in 0..500 {
            let n = 4 + trial % 9;
            let pts: Vec<(f64, f64)> =
                (0..n).map(|_| (rng.random_range(0.0..100.0), rng.random_range(0.0..100.0))).collect();
            let d: Vec<f64> =
                (0..n * n).map(|k| (pts[k / n].0 - pts[k % n].0).hypot(pts[k / n].1 - pts[k % n].1)).collect();
            let mut genes: Vec<usize> = (1..n).collect();
            genes.swap(0, rng.random_range(0..n - 1));
            let m = genes.len();
            let (mut i, mut j) = (rng.random_range(0..m), rng.random_range(0..m));
            if i > j {
                std::mem::swap(&mut i, &mut j);
            }
            let before = length_of(&genes, &d, n);
            let mut inverted = genes.clone();
            inverted[i..=j].reverse();
            let got = before + inversion_delta(&genes, (i, j), &d, n);
            assert!((got - length_of(&inverted, &d, n)).abs() < 1e-9, "inversion {i} {j} of {genes:?}");
            if i < j {
                let mut swapped = genes.clone();
                swapped.swap(i, j);
                let got = before + swap_delta(&genes, (i, j), &d, n);
                assert!((got - length_of(&swapped, &d, n)).abs() < 1e-9, "swap {i} {j} of {genes:?}");
            }
        }
    }

    #[test]
    fn enumeration_finds_the_shortest_length() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for n in 4..=ENUMERATED_GENES + 1 {
            let pts: Vec<(f64, f64)> =
                (0..n).map(|_| (rng.random_range(0.0..100.0), rng.random_range(0.0..100.0))).collect();
            let d: Vec<f64> =
                (0..n * n).map(|k| (pts[k / n].0 - pts[k % n].0).hypot(pts[k / n].1 - pts[k % n].1)).collect();
            let got = shortest_length(&d, n).unwrap();
            assert!((got - crate::order::testing::brute_force(&d, n)).abs() < 1e-9, "n={n}");
        }
        assert!(shortest_length(&vec![1.0; 100], 10).is_none());
        assert!(shortest_length(&[0.0, -1.0, 1.0, 0.0], 2).is_none());
    }

    #[test]
    fn unreachable_goals_keep_the_tour_a_permutation() {
        // goal 5 is unreachable from the others (a geodesic matrix of separate regions)
        let n = 12;
        let d = (0..n * n)
            .map(|k| {
                if (k / n == 5) == (k % n == 5) {
                    (k as f64 / n as f64).floor() - (k % n) as f64
                } else {
                    f64::INFINITY
                }
            })
            .map(f64::abs)
            .collect();
        let tour = ga_tour(&DistanceMatrix::square(d, n).unwrap(), &GaSettings::default(), 1, &Termination::never());
        let tour = tour.unwrap();
        let mut sorted = tour.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..n).collect::<Vec<_>>());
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
