//! LQG weight tuning: the GA of [`super`] over `log10(alpha_1..6, beta_1..6)` with the batched
//! fitness of [`crate::compute::ga_fitness`] (GPU shader or f32 CPU twin), then the best
//! `resynthesize` distinct candidates of the final population designed again in f64 with
//! `src/control` ([`lqg::design`]) and ranked by their exact closed-loop steady state
//! ([`steady_fitness`]); only the winner's f64 gains are returned.

use super::{minimize, GaOptions, GaResult};
use crate::compute::ga_fitness::{self, Eval, FitnessParams, GENES};
use crate::compute::{Backend, ComputeError};
use crate::hhc::lqg::{self, Estimator, LqgDesign, LqgError, LqgProblem, Weights};

/// Errors of the tuning.
#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    /// Design error (bad input or a failed synthesis).
    #[error(transparent)]
    Lqg(#[from] LqgError),
    /// The fitness backend failed.
    #[error("GA fitness: {0}")]
    Compute(#[from] ComputeError),
    /// No re-synthesized candidate gave a stable loop.
    #[error("no GA candidate survived the f64 re-synthesis: {0}")]
    NoCandidate(String),
}

/// Tuning settings.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneOptions {
    /// GA settings (12 genes).
    pub ga: GaOptions,
    /// Fitness definition.
    pub fitness: FitnessParams,
    /// Candidates re-synthesized in f64 that must succeed (>= 1): the final population is
    /// gone through in fitness order until this many designs passed (f64 synthesis, stable
    /// loop, the check plant's loop stable) or it is exhausted.
    pub resynthesize: usize,
    /// Where the batched fitness runs.
    pub backend: Backend,
}

impl TuneOptions {
    /// Defaults: genes in [-3, 3], population 64, 40 generations, seed 1, 2 deg limit,
    /// 8 re-syntheses, backend auto.
    pub fn new() -> Self {
        Self {
            ga: GaOptions::new(GENES, -3.0, 3.0),
            fitness: FitnessParams::default(),
            resynthesize: 8,
            backend: Backend::Auto,
        }
    }
}

impl Default for TuneOptions {
    fn default() -> Self {
        Self::new()
    }
}

/// One re-synthesized candidate.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// Its weights.
    pub weights: Weights,
    /// Fitness from the batched (f32) kernel.
    pub ga_fitness: f64,
    /// Exact f64 steady-state fitness, or why the f64 design failed.
    pub exact: Result<Eval, String>,
}

/// Result of the tuning.
#[derive(Debug, Clone)]
pub struct TuneResult {
    /// The chosen f64 design.
    pub design: LqgDesign,
    /// Its exact steady-state fitness.
    pub eval: Eval,
    /// The GA run (history, final population).
    pub ga: GaResult,
    /// Every re-synthesized candidate, in GA order.
    pub candidates: Vec<Candidate>,
}

/// Exact fitness of a design from the closed-loop steady state (same definition as the kernel's
/// with the window at infinity): residual `sum (y_ss/y_max)^2 / sum (y0/y_max)^2` plus the
/// amplitude penalty of `u_ss`; an unstable loop is an error.
pub fn steady_fitness(
    problem: &LqgProblem,
    design: &LqgDesign,
    prm: &FitnessParams,
) -> Result<Eval, LqgError> {
    let (y, u) = lqg::steady_state(problem, &design.compensator)?;
    let norm = |v: &[f64; 6]| -> f64 {
        v.iter()
            .zip(&problem.y_max)
            .map(|(a, s)| (a / s).powi(2))
            .sum()
    };
    let residual = norm(&y) / norm(&problem.y0);
    let mut max_amp = 0.0f64;
    let mut pen = 0.0;
    for j in 0..3 {
        let a = u[2 * j].hypot(u[2 * j + 1]);
        max_amp = max_amp.max(a);
        pen += (a / prm.amp_limit_rad - 1.0).max(0.0);
    }
    Ok(Eval {
        fitness: residual + prm.amp_penalty * pen,
        residual,
        max_amp_rad: max_amp,
        ok: true,
    })
}

/// Run the GA on `problem` and return the best f64 design. With `check` (the identified full
/// model of a design made on its reduced plant) the batched fitness simulates each candidate's
/// loop on the check plant (the gains still come from `problem`; CPU kernels only), so that the
/// GA is steered by the loop with the dynamics the reduction dropped, and a re-synthesized
/// candidate whose loop with the check plant is unstable is rejected.
pub fn tune(
    problem: &LqgProblem,
    est: &Estimator,
    opts: &TuneOptions,
    check: Option<&LqgProblem>,
) -> Result<TuneResult, TuneError> {
    opts.ga.validate("GA options").map_err(LqgError::Input)?;
    if opts.ga.lower.len() != GENES {
        return Err(LqgError::Input(crate::error::InputError(format!(
            "GA options: {} gene bounds given, the LQG weights have {GENES}",
            opts.ga.lower.len()
        )))
        .into());
    }
    opts.fitness
        .validate()
        .map_err(|m| LqgError::Input(crate::error::InputError(format!("GA fitness: {m}"))))?;
    let data = lqg::fitness_plant(problem, est, check)?;
    let ga = minimize(
        &opts.ga,
        |batch: &[Vec<f64>]| -> Result<Vec<f64>, ComputeError> {
            let genes: Vec<[f64; GENES]> = batch.iter().map(|g| to_array(g)).collect();
            let ev = ga_fitness::evaluate(opts.backend, &data, &opts.fitness, &genes)?;
            Ok(ev.into_iter().map(|e| e.fitness).collect())
        },
    )?;
    let mut candidates = Vec::new();
    let mut seen: Vec<&Vec<f64>> = Vec::new();
    let mut best: Option<(LqgDesign, Eval)> = None;
    let mut passed = 0;
    for (genes, f) in &ga.population {
        if passed >= opts.resynthesize.max(1) {
            break;
        }
        if seen.contains(&genes) {
            continue;
        }
        seen.push(genes);
        let w = Weights::from_genes(&to_array(genes));
        let exact = lqg::design(problem, est, &w)
            .and_then(|d| steady_fitness(problem, &d, &opts.fitness).map(|e| (d, e)))
            .and_then(|(d, e)| match check {
                None => Ok((d, e)),
                Some(c) => {
                    let cl = lqg::closed_loop(c, &d.compensator)?;
                    let rho = cl
                        .poles()
                        .map_err(|e| LqgError::NoSteadyState(format!("check-plant poles: {e}")))?
                        .iter()
                        .map(|z| z.norm())
                        .fold(0.0, f64::max);
                    if rho < 1.0 {
                        Ok((d, e))
                    } else {
                        Err(LqgError::NoSteadyState(format!(
                            "the loop with the check plant ({} states) is unstable (spectral \
                             radius {rho:.4})",
                            c.sys.nstates()
                        )))
                    }
                }
            });
        match exact {
            Ok((d, e)) => {
                passed += 1;
                if best.as_ref().is_none_or(|(_, b)| e.fitness < b.fitness) {
                    best = Some((d, e));
                }
                candidates.push(Candidate {
                    weights: w,
                    ga_fitness: *f,
                    exact: Ok(e),
                });
            }
            Err(err) => candidates.push(Candidate {
                weights: w,
                ga_fitness: *f,
                exact: Err(err.to_string()),
            }),
        }
    }
    let Some((design, eval)) = best else {
        let why = candidates
            .first()
            .and_then(|c| c.exact.clone().err())
            .unwrap_or_else(|| "empty population".into());
        return Err(TuneError::NoCandidate(why));
    };
    Ok(TuneResult {
        design,
        eval,
        ga,
        candidates,
    })
}

fn to_array(g: &[f64]) -> [f64; GENES] {
    let mut a = [0.0; GENES];
    a.copy_from_slice(&g[..GENES]);
    a
}
