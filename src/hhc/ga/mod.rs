//! A real-coded genetic algorithm (minimization) and the LQG weight tuning built on it.
//!
//! **Operators** (the pymoo / DEAP defaults, VALIDATION.md): binary tournament selection (the
//! lower fitness wins, ties to the first drawn); simulated binary crossover SBX with its bounded
//! form (Deb & Agrawal, Complex Systems 9, 1995; Deb & Goyal 1996), distribution index
//! `eta_c` (default 15), crossover probability 0.9 per pair and 0.5 per gene; polynomial
//! mutation, bounded form (Deb & Goyal 1996), index `eta_m` (default 20), per-gene rate `1/n`;
//! elitist (mu + lambda) survival as pymoo's GA: each generation breeds `population` offspring,
//! and the best `population` of parents and offspring together survive (ties to the earlier
//! individual, parents first), so the best never gets lost. The first generation is uniform in
//! the bounds.
//!
//! **Determinism**: one ChaCha8 stream seeded by `seed` drives every random choice, on one
//! thread, in a fixed order; fitness batches may run in parallel but are returned in order, so
//! a seeded run is bit-reproducible for a given fitness function.
//!
//! - [`tune`]: the LQG weight search over `log10(alpha_1..6, beta_1..6)` with the batched
//!   fitness of `compute::ga_fitness` and the f64 re-synthesis of the best candidates.

pub mod output;
pub mod tune;

use crate::error::InputError;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// GA settings.
#[derive(Debug, Clone, PartialEq)]
pub struct GaOptions {
    /// Population size (>= 4).
    pub population: usize,
    /// Generations after the initial one (>= 0).
    pub generations: usize,
    /// Seed of the random stream.
    pub seed: u64,
    /// Lower bound of each gene.
    pub lower: Vec<f64>,
    /// Upper bound of each gene (> lower).
    pub upper: Vec<f64>,
    /// SBX distribution index (default 15).
    pub eta_c: f64,
    /// Crossover probability per pair (default 0.9).
    pub p_crossover: f64,
    /// Polynomial-mutation distribution index (default 20).
    pub eta_m: f64,
    /// Per-gene mutation probability (`None`: `1/n`).
    pub p_mutation: Option<f64>,
}

impl GaOptions {
    /// Defaults for `n` genes in `[lo, hi]`: population 64, 40 generations, seed 1.
    pub fn new(n: usize, lo: f64, hi: f64) -> Self {
        Self {
            population: 64,
            generations: 40,
            seed: 1,
            lower: vec![lo; n],
            upper: vec![hi; n],
            eta_c: 15.0,
            p_crossover: 0.9,
            eta_m: 20.0,
            p_mutation: None,
        }
    }

    /// Check the settings (`label` names the source: a flag or a file).
    pub fn validate(&self, label: &str) -> Result<(), InputError> {
        let bad = |m: String| Err(InputError(format!("{label}: {m}")));
        if self.population < 4 {
            return bad(format!("population {} must be >= 4", self.population));
        }
        if self.lower.is_empty() || self.lower.len() != self.upper.len() {
            return bad("gene bounds must be non-empty and of equal length".into());
        }
        for (i, (l, u)) in self.lower.iter().zip(&self.upper).enumerate() {
            if !(l.is_finite() && u.is_finite() && u > l) {
                return bad(format!(
                    "gene {}: bounds [{l}, {u}] need lower < upper, finite",
                    i + 1
                ));
            }
        }
        for (name, v) in [("eta_c", self.eta_c), ("eta_m", self.eta_m)] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(format!("{name} = {v} must be finite and >= 0"));
            }
        }
        let pm = self.p_mutation.unwrap_or(0.5);
        if !((0.0..=1.0).contains(&self.p_crossover) && (0.0..=1.0).contains(&pm)) {
            return bad("probabilities must lie in [0, 1]".into());
        }
        Ok(())
    }
}

/// One generation's statistics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GenerationStats {
    /// Generation (0 = the initial population).
    pub generation: usize,
    /// Best fitness so far.
    pub best: f64,
    /// Mean fitness of the generation's new candidates (the initial population for generation 0;
    /// failed candidates included).
    pub mean: f64,
    /// Fitness evaluations so far.
    pub evaluations: usize,
}

/// Result of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct GaResult {
    /// Best genes found.
    pub best: Vec<f64>,
    /// Their fitness.
    pub best_fitness: f64,
    /// Final population, sorted best first, with fitness.
    pub population: Vec<(Vec<f64>, f64)>,
    /// Statistics per generation.
    pub history: Vec<GenerationStats>,
}

fn order(f: &[f64]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..f.len()).collect();
    idx.sort_by(|&a, &b| f[a].total_cmp(&f[b]).then(a.cmp(&b)));
    idx
}

fn stats(generation: usize, best: f64, f: &[f64], evaluations: usize) -> GenerationStats {
    GenerationStats {
        generation,
        best,
        mean: f.iter().sum::<f64>() / f.len() as f64,
        evaluations,
    }
}

/// SBX on one gene pair within `[lo, hi]` (bounded form), `u` uniform in [0, 1).
fn sbx_gene(x1: f64, x2: f64, lo: f64, hi: f64, eta: f64, u: f64) -> (f64, f64) {
    if (x1 - x2).abs() <= 1e-14 {
        return (x1, x2);
    }
    let (y1, y2) = if x1 < x2 { (x1, x2) } else { (x2, x1) };
    let dy = y2 - y1;
    let betaq = |beta: f64| {
        let alpha = 2.0 - beta.powf(-(eta + 1.0));
        if u <= 1.0 / alpha {
            (u * alpha).powf(1.0 / (eta + 1.0))
        } else {
            (1.0 / (2.0 - u * alpha)).powf(1.0 / (eta + 1.0))
        }
    };
    let b1 = 1.0 + 2.0 * (y1 - lo) / dy;
    let c1 = 0.5 * ((y1 + y2) - betaq(b1) * dy);
    let b2 = 1.0 + 2.0 * (hi - y2) / dy;
    let c2 = 0.5 * ((y1 + y2) + betaq(b2) * dy);
    let (c1, c2) = (c1.clamp(lo, hi), c2.clamp(lo, hi));
    if x1 < x2 {
        (c1, c2)
    } else {
        (c2, c1)
    }
}

/// Polynomial mutation of one gene within `[lo, hi]` (bounded form), `u` uniform in [0, 1).
fn mutate_gene(x: f64, lo: f64, hi: f64, eta: f64, u: f64) -> f64 {
    let d = hi - lo;
    let (d1, d2) = ((x - lo) / d, (hi - x) / d);
    let p = 1.0 / (eta + 1.0);
    let dq = if u < 0.5 {
        let v = 2.0 * u + (1.0 - 2.0 * u) * (1.0 - d1).powf(eta + 1.0);
        v.powf(p) - 1.0
    } else {
        let v = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * (1.0 - d2).powf(eta + 1.0);
        1.0 - v.powf(p)
    };
    (x + dq * d).clamp(lo, hi)
}

fn tournament(rng: &mut ChaCha8Rng, f: &[f64]) -> usize {
    let a = rng.random_range(0..f.len());
    let b = rng.random_range(0..f.len());
    if f[b] < f[a] {
        b
    } else {
        a
    }
}

/// Minimize: `fitness` maps a batch of gene vectors to their fitness values (same order;
/// NaN counts as worst). Errors of `fitness` end the run.
pub fn minimize<E>(
    opts: &GaOptions,
    mut fitness: impl FnMut(&[Vec<f64>]) -> Result<Vec<f64>, E>,
) -> Result<GaResult, E> {
    let n = opts.lower.len();
    let pm = opts.p_mutation.unwrap_or(1.0 / n as f64);
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let clean = |v: Vec<f64>| -> Vec<f64> {
        v.into_iter()
            .map(|x| if x.is_nan() { f64::INFINITY } else { x })
            .collect()
    };
    let mut pop: Vec<Vec<f64>> = (0..opts.population)
        .map(|_| {
            (0..n)
                .map(|i| opts.lower[i] + rng.random::<f64>() * (opts.upper[i] - opts.lower[i]))
                .collect()
        })
        .collect();
    let mut fit = clean(fitness(&pop)?);
    let mut evals = pop.len();
    let mut ord = order(&fit);
    let mut best = (pop[ord[0]].clone(), fit[ord[0]]);
    let mut history = vec![stats(0, best.1, &fit, evals)];
    for gen in 1..=opts.generations {
        let mut children: Vec<Vec<f64>> = Vec::with_capacity(opts.population);
        while children.len() < opts.population {
            let p1 = &pop[tournament(&mut rng, &fit)];
            let p2 = &pop[tournament(&mut rng, &fit)];
            let (mut c1, mut c2) = (p1.clone(), p2.clone());
            if rng.random::<f64>() < opts.p_crossover {
                for i in 0..n {
                    let swap = rng.random::<f64>() < 0.5;
                    let u = rng.random::<f64>();
                    if swap {
                        let (a, b) =
                            sbx_gene(c1[i], c2[i], opts.lower[i], opts.upper[i], opts.eta_c, u);
                        c1[i] = a;
                        c2[i] = b;
                    }
                }
            }
            for c in [&mut c1, &mut c2] {
                for (i, x) in c.iter_mut().enumerate() {
                    let hit = rng.random::<f64>() < pm;
                    let u = rng.random::<f64>();
                    if hit {
                        *x = mutate_gene(*x, opts.lower[i], opts.upper[i], opts.eta_m, u);
                    }
                }
            }
            children.push(c1);
            if children.len() < opts.population {
                children.push(c2);
            }
        }
        let cf = clean(fitness(&children)?);
        evals += children.len();
        let gen_mean = cf.iter().sum::<f64>() / cf.len() as f64;
        pop.extend(children);
        fit.extend(cf);
        let merged = order(&fit);
        pop = merged[..opts.population]
            .iter()
            .map(|&i| pop[i].clone())
            .collect();
        fit = merged[..opts.population].iter().map(|&i| fit[i]).collect();
        ord = (0..opts.population).collect();
        if fit[0] < best.1 {
            best = (pop[0].clone(), fit[0]);
        }
        let mut st = stats(gen, best.1, &fit, evals);
        st.mean = gen_mean;
        history.push(st);
    }
    let population = ord.iter().map(|&i| (pop[i].clone(), fit[i])).collect();
    Ok(GaResult {
        best: best.0,
        best_fitness: best.1,
        population,
        history,
    })
}

/// Random search with `evaluations` uniform samples in the bounds (seeded, in batches of the
/// population size): the baseline the GA must beat. Returns `(best genes, best fitness)`.
pub fn random_search<E>(
    opts: &GaOptions,
    evaluations: usize,
    mut fitness: impl FnMut(&[Vec<f64>]) -> Result<Vec<f64>, E>,
) -> Result<(Vec<f64>, f64), E> {
    let n = opts.lower.len();
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let mut best = (Vec::new(), f64::INFINITY);
    let mut done = 0;
    while done < evaluations {
        let k = opts.population.min(evaluations - done);
        let batch: Vec<Vec<f64>> = (0..k)
            .map(|_| {
                (0..n)
                    .map(|i| opts.lower[i] + rng.random::<f64>() * (opts.upper[i] - opts.lower[i]))
                    .collect()
            })
            .collect();
        let f = fitness(&batch)?;
        for (g, v) in batch.into_iter().zip(f) {
            if v < best.1 {
                best = (g, v);
            }
        }
        done += k;
    }
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn operators_stay_in_bounds_and_sbx_preserves_the_mean() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..2000 {
            let (x1, x2) = (rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0));
            let u = rng.random::<f64>();
            let (c1, c2) = sbx_gene(x1, x2, -3.0, 3.0, 15.0, u);
            assert!((-3.0..=3.0).contains(&c1) && (-3.0..=3.0).contains(&c2));
            // Away from the bounds (no clamping, beta close to the unbounded one), SBX keeps
            // the parents' mean.
            if x1.abs() < 1.0 && x2.abs() < 1.0 && (x1 - x2).abs() < 0.1 {
                assert!(((c1 + c2) - (x1 + x2)).abs() < 1e-12);
            }
            let m = mutate_gene(x1, -3.0, 3.0, 20.0, u);
            assert!((-3.0..=3.0).contains(&m));
        }
    }
}
