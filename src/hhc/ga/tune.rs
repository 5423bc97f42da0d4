//! LQG weight tuning: the GA of [`super`] over `log10(alpha_1..6, beta_1..6)` with the batched
//! fitness of [`crate::compute::ga_fitness`] (GPU shader or f32 CPU twin), then the best
//! `resynthesize` distinct candidates of the final population designed again in f64 with
//! `src/control` ([`lqg::design`]) and ranked by their exact closed-loop steady state
//! ([`steady_fitness`]); only the winner's f64 gains are returned.
//!
//! **Objective.** The batched kernel's fitness (the residual ratio of the loop for the
//! identified baseline `y0`, plus the amplitude penalty) plus `sensitivity_weight` times the
//! design's **dc sensitivity** ([`DcSensitivity`]): the mean residual ratio of the steady loop
//! for a disturbance of random direction, `|S_n|_F^2 / 6` with
//! `S_n = Y^-1 (I - G0 M) Y`, `M = (G0'QG0 + R)^-1 G0'Q`, `Y = diag(y_max)`. Without it a plant
//! whose baseline the model cancels exactly with a few inputs leaves the GA free to switch the
//! other inputs off (large beta) and to starve outputs of weight (small alpha): a perfect score
//! on the model, and on the rotor, whose baseline is not the model's, the residual lands in the
//! directions left uncontrolled (the UH-60A main job: mx at 87 % with alpha = 0.007 on mx_s).
//! The term is cheap (6 x 6, f64, on the CPU for every backend) and rewards designs that reject
//! a disturbance in every output direction.
//!
//! **The measured steady state** ([`MeasuredSteadyState`], on by default whenever the plant
//! folder has a measured quasi-static gain `T`, weight `measured_weight` [1]): the fitness of the
//! design's steady state on the *measured* plant `y = y0 + T u` instead of the model. The
//! compensator's disturbance estimate makes its steady state the point where the model's dc gain
//! `G0` and the measured outputs balance, `G0'Q y + R u = 0`; on `y = y0 + T u` that is
//! `u = -(G0'Q T + R)^-1 G0'Q y0`. The term is that point's residual ratio and amplitude penalty
//! (as the kernel's). Where the model and the measurement disagree it shows what the weights do
//! with the difference: a design that starves an output of weight leaves the difference there,
//! and is charged for it.

//!
//! **An ensemble of plants** ([`TuneOptions::ensemble`]): the design is still synthesized on the
//! one design problem, but every candidate is also scored on other plants (identified at other
//! flight conditions or from other noise realizations), each as a truth plant of the batched
//! fitness (the loop of the candidate's gains closed on that plant's full model, with that
//! plant's baseline as the disturbance) plus its own measured-steady-state term. The candidate's
//! objective is the worst or the mean over the design plant and the members
//! ([`EnsembleScore`]); the f64 re-synthesis scores the exact steady states the same way and
//! rejects a candidate whose loop is unstable on any member.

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
    /// Weight of the dc sensitivity in the objective (module docs), >= 0 [0: off; 1 counts the
    /// baseline's residual ratio and that of a random direction alike].
    pub sensitivity_weight: f64,
    /// Measured quasi-static gain `T` (6 x 6, N or N m per rad; the plant folder's
    /// `quasi_static_gain.mtx`) for the measured-steady-state term ([`MeasuredSteadyState`]).
    pub measured_gain: Option<nalgebra::DMatrix<f64>>,
    /// Weight of the measured-steady-state term, >= 0 [1; 0: off]; used when `measured_gain`
    /// is given.
    pub measured_weight: f64,
    /// Further plants every candidate is scored on (module docs) [none].
    pub ensemble: Vec<EnsemblePlant>,
    /// How the scores over the design plant and the ensemble combine [worst].
    pub ensemble_score: EnsembleScore,
}

/// A plant of the ensemble.
#[derive(Debug, Clone, PartialEq)]
pub struct EnsemblePlant {
    /// Its label (e.g. the flight condition).
    pub label: String,
    /// Its model as a design problem ([`LqgProblem::check_of`] of its plant: the full
    /// identified model, its baseline `y0`), on which the candidates' loops are closed.
    pub problem: LqgProblem,
    /// Its measured quasi-static gain, for its measured-steady-state term.
    pub measured_gain: Option<nalgebra::DMatrix<f64>>,
}

/// How an ensemble's scores combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EnsembleScore {
    /// The largest (a design for the worst plant).
    #[default]
    Worst,
    /// The mean.
    Mean,
}

impl EnsembleScore {
    /// Parse `worst` or `mean`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "worst" => Some(Self::Worst),
            "mean" => Some(Self::Mean),
            _ => None,
        }
    }

    /// Combine per-plant objectives (none: infinite).
    pub fn combine(self, v: &[f64]) -> f64 {
        if v.is_empty() {
            return f64::INFINITY;
        }
        match self {
            Self::Worst => v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            Self::Mean => v.iter().sum::<f64>() / v.len() as f64,
        }
    }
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
            sensitivity_weight: 0.0,
            measured_gain: None,
            measured_weight: 1.0,
            ensemble: Vec::new(),
            ensemble_score: EnsembleScore::Worst,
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

/// The dc sensitivity of the weights' steady loop on a plant (module docs): the mean over
/// random unit disturbance directions (normalized by `y_max`) of the squared residual ratio,
/// `|Y^-1 (I - G0 M) Y|_F^2 / 6`, 0 when every direction is cancelled, 1 when none is.
#[derive(Debug, Clone)]
pub struct DcSensitivity {
    /// Normalized dc gain `Y^-1 G0 U` (`U = diag(u_max)`), 6 x 6.
    g0_n: nalgebra::Matrix6<f64>,
}

impl DcSensitivity {
    /// From a design problem (its dc gain and normalizations).
    pub fn new(problem: &LqgProblem) -> Result<Self, LqgError> {
        let (_, g0) = problem.dc()?;
        Ok(Self::from_dc(&g0, &problem.y_max, &problem.u_max_rad))
    }

    /// From a dc gain `g0` (6 x 6, N or N m per rad) and the normalizations.
    pub fn from_dc(g0: &nalgebra::DMatrix<f64>, y_max: &[f64; 6], u_max: &[f64; 6]) -> Self {
        Self {
            g0_n: normalized(g0, y_max, u_max),
        }
    }

    /// `|S_n|_F^2 / 6` for weights `w`; infinite when `G0'QG0 + R` is singular. In normalized
    /// units `Q = diag(alpha^2)`, `R = diag(beta^2)`, so `S_n = I - G (G'QG + R)^-1 G'Q`.
    pub fn of(&self, w: &Weights) -> f64 {
        let g = &self.g0_n;
        let (q, r) = normalized_weights(w);
        let gtq = g.transpose() * q;
        let Some(m) = (gtq * g + r).lu().solve(&gtq) else {
            return f64::INFINITY;
        };
        let s = nalgebra::Matrix6::identity() - g * m;
        let v = s.norm_squared() / 6.0;
        if v.is_finite() {
            v
        } else {
            f64::INFINITY
        }
    }
}

/// The steady state of a design's loop on the measured quasi-static plant `y = y0 + T u`
/// (module docs): `u = -(G0'Q T + R)^-1 G0'Q y0`, its residual ratio
/// `sum (y/y_max)^2 / sum (y0/y_max)^2` and the kernel's amplitude penalty.
#[derive(Debug, Clone)]
pub struct MeasuredSteadyState {
    /// Normalized model dc gain `Y^-1 G0 U`.
    g0_n: nalgebra::Matrix6<f64>,
    /// Normalized measured gain `Y^-1 T U`.
    t_n: nalgebra::Matrix6<f64>,
    /// Baseline `y0` (N, N m).
    y0: [f64; 6],
    /// Output normalization `y_max` (N, N m).
    y_max: [f64; 6],
    /// Input normalization `u_max` (rad).
    u_max: [f64; 6],
}

impl MeasuredSteadyState {
    /// From a design problem (its dc gain, baseline and normalizations) and the measured gain
    /// `t` (6 x 6, N or N m per rad).
    pub fn new(problem: &LqgProblem, t: &nalgebra::DMatrix<f64>) -> Result<Self, LqgError> {
        if t.shape() != (6, 6) || t.iter().any(|v| !v.is_finite()) {
            return Err(LqgError::Input(crate::error::InputError(format!(
                "measured quasi-static gain: {} x {} (must be 6 x 6 and finite)",
                t.nrows(),
                t.ncols()
            ))));
        }
        let (_, g0) = problem.dc()?;
        let (y, u) = (&problem.y_max, &problem.u_max_rad);
        Ok(Self {
            g0_n: normalized(&g0, y, u),
            t_n: normalized(t, y, u),
            y0: problem.y0,
            y_max: *y,
            u_max: *u,
        })
    }

    /// The same on a plant whose baseline is `y0` (N, N m) and whose measured gain is `t`: an
    /// ensemble member's term, in the design problem's normalization.
    pub fn for_member(
        problem: &LqgProblem,
        t: &nalgebra::DMatrix<f64>,
        y0: [f64; 6],
    ) -> Result<Self, LqgError> {
        let mut m = Self::new(problem, t)?;
        m.y0 = y0;
        Ok(m)
    }

    /// Steady state for weights `w`: `(y, u)` in N / N m and rad, `None` when
    /// `G0'Q T + R` is singular.
    pub fn steady(&self, w: &Weights) -> Option<([f64; 6], [f64; 6])> {
        let (q, r) = normalized_weights(w);
        let y0_n = nalgebra::Vector6::from_fn(|i, _| self.y0[i] / self.y_max[i]);
        let gtq = self.g0_n.transpose() * q;
        let u_n = -(gtq * self.t_n + r).lu().solve(&(gtq * y0_n))?;
        let y_n = y0_n + self.t_n * u_n;
        let ok = u_n.iter().chain(y_n.iter()).all(|v| v.is_finite());
        ok.then(|| {
            (
                std::array::from_fn(|i| y_n[i] * self.y_max[i]),
                std::array::from_fn(|j| u_n[j] * self.u_max[j]),
            )
        })
    }

    /// Residual ratio plus amplitude penalty (`prm`'s limit and factor) of the steady state;
    /// infinite when there is none.
    pub fn of(&self, w: &Weights, prm: &FitnessParams) -> f64 {
        let Some((y, u)) = self.steady(w) else {
            return f64::INFINITY;
        };
        let v = steady_eval(&y, &u, &self.y0, &self.y_max, prm).fitness;
        if v.is_finite() {
            v
        } else {
            f64::INFINITY
        }
    }
}

/// Gene bounds `(lower, upper)` for the 12 genes `log10(alpha_1..6, beta_1..6)`: every gene in
/// `[gene_min, gene_max]`, the alpha genes at most `alpha_max` and the beta genes at least
/// `beta_min`, so that `alpha / beta <= 10^(alpha_max - beta_min)` caps how aggressive a design
/// can be. The error says which limit (the caller names the flags or fields).
pub fn gene_bounds(
    gene_min: f64,
    gene_max: f64,
    alpha_max: f64,
    beta_min: f64,
) -> Result<(Vec<f64>, Vec<f64>), &'static str> {
    let finite = [gene_min, gene_max, alpha_max, beta_min]
        .iter()
        .all(|v| v.is_finite());
    if !(finite && gene_min < gene_max) {
        return Err("need finite gene bounds with min < max");
    }
    if !(alpha_max > gene_min
        && alpha_max <= gene_max
        && beta_min >= gene_min
        && beta_min < gene_max)
    {
        return Err("the alpha and beta bounds must lie inside (gene min, gene max]");
    }
    Ok((
        [[gene_min; 6], [beta_min; 6]].concat(),
        [[alpha_max; 6], [gene_max; 6]].concat(),
    ))
}

/// Check the weight of an objective term ([`TuneOptions::sensitivity_weight`],
/// [`TuneOptions::measured_weight`]): finite and >= 0; the error says which limit (the caller
/// names the flag or field).
pub fn check_term_weight(w: f64) -> Result<(), &'static str> {
    if w.is_finite() && w >= 0.0 {
        Ok(())
    } else {
        Err("must be finite and >= 0")
    }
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
    Ok(steady_eval(&y, &u, &problem.y0, &problem.y_max, prm))
}

/// The kernel's fitness of a steady point `(y, u)` (N / N m, rad): residual ratio
/// `sum (y/y_max)^2 / sum (y0/y_max)^2` plus the amplitude penalty of the harmonic pairs of `u`.
fn steady_eval(
    y: &[f64; 6],
    u: &[f64; 6],
    y0: &[f64; 6],
    y_max: &[f64; 6],
    prm: &FitnessParams,
) -> Eval {
    let norm = |v: &[f64; 6]| -> f64 { v.iter().zip(y_max).map(|(a, s)| (a / s).powi(2)).sum() };
    let residual = norm(y) / norm(y0);
    let mut max_amp = 0.0f64;
    let mut pen = 0.0;
    for j in 0..3 {
        let a = u[2 * j].hypot(u[2 * j + 1]);
        max_amp = max_amp.max(a);
        pen += (a / prm.amp_limit_rad - 1.0).max(0.0);
    }
    Eval {
        fitness: residual + prm.amp_penalty * pen,
        residual,
        max_amp_rad: max_amp,
        ok: true,
    }
}

/// A gain (N or N m per rad) in the units of the weights: `Y^-1 G U`, `Y = diag(y_max)`,
/// `U = diag(u_max)`.
fn normalized(
    g: &nalgebra::DMatrix<f64>,
    y_max: &[f64; 6],
    u_max: &[f64; 6],
) -> nalgebra::Matrix6<f64> {
    nalgebra::Matrix6::from_fn(|i, j| g[(i, j)] * u_max[j] / y_max[i])
}

/// `Q = diag(alpha^2)`, `R = diag(beta^2)`: eqs. 3.10-3.11 in normalized units.
fn normalized_weights(w: &Weights) -> (nalgebra::Matrix6<f64>, nalgebra::Matrix6<f64>) {
    let sq = |v: &[f64; 6]| {
        nalgebra::Matrix6::from_diagonal(&nalgebra::Vector6::from_fn(|i, _| v[i] * v[i]))
    };
    (sq(&w.alpha), sq(&w.beta))
}

/// Run the GA on `problem` and return the best f64 design. With `check` (the identified full
/// model of a design made on its reduced plant) the batched fitness simulates each candidate's
/// loop on the check plant (the gains still come from `problem`; the shader or the CPU kernel), so that the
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
    check_term_weight(opts.sensitivity_weight).map_err(|m| {
        LqgError::Input(crate::error::InputError(format!(
            "sensitivity_weight = {}: {m}",
            opts.sensitivity_weight
        )))
    })?;
    let mut plants = vec![lqg::fitness_plant(problem, est, check)?];
    for e in &opts.ensemble {
        let mut d = lqg::fitness_plant(problem, est, Some(&e.problem)).map_err(|err| {
            LqgError::Input(crate::error::InputError(format!(
                "ensemble plant {}: {err}",
                e.label
            )))
        })?;
        d.y0 = e.problem.y0;
        plants.push(d);
    }
    check_term_weight(opts.measured_weight).map_err(|m| {
        LqgError::Input(crate::error::InputError(format!(
            "measured_weight = {}: {m}",
            opts.measured_weight
        )))
    })?;
    let sens = DcSensitivity::new(problem)?;
    // the measured-steady-state term of each plant: the design plant's, then the members'
    let mut measured = vec![match &opts.measured_gain {
        Some(t) if opts.measured_weight > 0.0 => Some(MeasuredSteadyState::new(problem, t)?),
        _ => None,
    }];
    for e in &opts.ensemble {
        measured.push(match &e.measured_gain {
            Some(t) if opts.measured_weight > 0.0 => {
                Some(MeasuredSteadyState::for_member(problem, t, e.problem.y0)?)
            }
            _ => None,
        });
    }
    // the objective of a candidate on plant `p`
    let objective_on = |p: usize, e: &Eval, w: &Weights| -> f64 {
        if !e.ok {
            return e.fitness;
        }
        let s = if opts.sensitivity_weight == 0.0 {
            0.0
        } else {
            opts.sensitivity_weight * sens.of(w)
        };
        let m = measured[p]
            .as_ref()
            .map_or(0.0, |m| opts.measured_weight * m.of(w, &opts.fitness));
        let v = e.fitness + s + m;
        if v.is_finite() {
            v
        } else {
            opts.fitness.fail_fitness
        }
    };
    // over the plants
    let objective = |evals: &[Eval], w: &Weights| -> f64 {
        let v: Vec<f64> = evals
            .iter()
            .enumerate()
            .map(|(p, e)| objective_on(p, e, w))
            .collect();
        opts.ensemble_score.combine(&v)
    };
    let ga = minimize(
        &opts.ga,
        |batch: &[Vec<f64>]| -> Result<Vec<f64>, ComputeError> {
            let genes: Vec<[f64; GENES]> = batch.iter().map(|g| to_array(g)).collect();
            let ev = plants
                .iter()
                .map(|d| ga_fitness::evaluate(opts.backend, d, &opts.fitness, &genes))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(genes
                .iter()
                .enumerate()
                .map(|(i, g)| {
                    let per: Vec<Eval> = ev.iter().map(|e| e[i]).collect();
                    objective(&per, &Weights::from_genes(g))
                })
                .collect())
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
            .and_then(|d| {
                let mut evals = vec![steady_fitness(problem, &d, &opts.fitness)?];
                for m in &opts.ensemble {
                    let (y, u) = lqg::steady_state(&m.problem, &d.compensator).map_err(|e| {
                        LqgError::NoSteadyState(format!("on ensemble plant {}: {e}", m.label))
                    })?;
                    evals.push(steady_eval(
                        &y,
                        &u,
                        &m.problem.y0,
                        &problem.y_max,
                        &opts.fitness,
                    ));
                }
                Ok((d, evals))
            })
            .map(|(d, evals)| {
                let fitness = objective(&evals, &w);
                (
                    d,
                    Eval {
                        fitness,
                        ..evals[0]
                    },
                )
            })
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

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    const Y_MAX: [f64; 6] = [1500.0, 900.0, 1300.0, 700.0, 1100.0, 500.0];
    const U_MAX: [f64; 6] = [0.01; 6];

    /// A plant whose normalized dc gain is the identity: `S_n = diag(beta^2 / (alpha^2 +
    /// beta^2))` exactly, so the sensitivity is the mean of its squares.
    #[test]
    fn dc_sensitivity_of_a_decoupled_plant_is_analytic() {
        let g0 = DMatrix::from_fn(6, 6, |i, j| if i == j { Y_MAX[i] / U_MAX[j] } else { 0.0 });
        let s = DcSensitivity::from_dc(&g0, &Y_MAX, &U_MAX);
        let w = Weights {
            alpha: [1.0, 2.0, 0.5, 1.0, 3.0, 1.0],
            beta: [0.1, 0.3, 1.0, 0.01, 2.0, 0.5],
        };
        let exact = (0..6)
            .map(|i| {
                let (a2, b2) = (w.alpha[i].powi(2), w.beta[i].powi(2));
                (b2 / (a2 + b2)).powi(2)
            })
            .sum::<f64>()
            / 6.0;
        assert!((s.of(&w) - exact).abs() < 1e-14, "{} vs {exact}", s.of(&w));
    }

    /// On a coupled plant: inputs switched off (beta large) leave as many output directions
    /// uncancelled (the sensitivity tends to k / 6 for k inputs off), an output starved of
    /// weight is left too, and small input weights with every output weighted cancel every
    /// direction (tends to 0).
    #[test]
    fn dc_sensitivity_counts_the_directions_left_uncontrolled() {
        let g0 = DMatrix::from_fn(6, 6, |i, j| {
            let c = if i == j {
                1.0
            } else {
                0.3 * ((1 + i + 2 * j) as f64).sin()
            };
            c * Y_MAX[i] / U_MAX[j]
        });
        let s = DcSensitivity::from_dc(&g0, &Y_MAX, &U_MAX);
        let all = Weights {
            alpha: [1.0; 6],
            beta: [1e-4; 6],
        };
        assert!(s.of(&all) < 1e-12, "{}", s.of(&all));
        let two_off = Weights {
            alpha: [1.0; 6],
            beta: [1e-4, 1e-4, 1e4, 1e4, 1e-4, 1e-4],
        };
        assert!(
            (s.of(&two_off) - 2.0 / 6.0).abs() < 1e-6,
            "{}",
            s.of(&two_off)
        );
        let starved = Weights {
            alpha: [1.0, 1.0, 1.0, 1e-4, 1.0, 1.0],
            beta: [1e-2; 6],
        };
        // every input on, but the input weight dominates the starved output's: about one
        // direction (1/6) stays uncancelled
        let lo = s.of(&starved);
        assert!(lo > 0.1 && lo < 1.0, "{lo}");
    }

    /// Group bounds: alpha genes capped above, beta genes below, the rest of the range kept;
    /// bounds outside the genes' range, inverted or non-finite are refused.
    #[test]
    fn gene_bounds_cap_alpha_and_floor_beta() {
        let (lo, hi) = gene_bounds(-3.0, 3.0, 0.0, -2.0).unwrap();
        assert_eq!(lo, [[-3.0; 6], [-2.0; 6]].concat());
        assert_eq!(hi, [[0.0; 6], [3.0; 6]].concat());
        assert!(gene_bounds(-3.0, 3.0, -3.0, -2.0).is_err());
        assert!(gene_bounds(-3.0, 3.0, 0.0, 3.0).is_err());
        assert!(gene_bounds(-3.0, 3.0, 4.0, -2.0).is_err());
        assert!(gene_bounds(3.0, -3.0, 0.0, 0.0).is_err());
        assert!(gene_bounds(-3.0, 3.0, f64::NAN, -2.0).is_err());
    }
}
