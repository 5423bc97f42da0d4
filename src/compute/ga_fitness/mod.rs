//! Batched fitness of LQG weight candidates for the genetic algorithm of `hhc::ga`: the kernel
//! behind `shaders/ga_fitness.wgsl`, on plain arrays (it knows nothing of rotors).
//!
//! **Problem.** A discrete plant `x[k+1] = A x + B u`, `y = C x + D u + d` (n states, 6 inputs,
//! 6 outputs) with a constant output disturbance `d = y0`. A candidate is 12 genes
//! `log10(alpha_1..6, beta_1..6)`; its weights are `Q = diag(alpha_i^2 / y_max_i^2)`,
//! `R = diag(beta_i^2 / u_max_i^2)` (thesis eqs. 3.10-3.11). For each candidate the kernel
//!
//! 1. solves the regulator DARE for `(A, B, C'QC, R + D'QD, S = C'QD)` by a fixed number of
//!    structure-preserving doubling steps (SDA: Chu, Fan & Lin, Linear Algebra Appl. 396, 2005;
//!    Chiang, Fan & Lin, 2010) on the `S`-free form `F = A - B Ru^-1 S'`, `G = B Ru^-1 B'`,
//!    `H = C'QC - S Ru^-1 S'`, and forms `K_x = (Ru + B'XB)^-1 (B'XA + S')`;
//! 2. forms the disturbance gain `K_d = (I + K_x P) M`, `P = (I - A)^-1 B`,
//!    `M = (G0'QG0 + R)^-1 G0'Q`, `G0 = C P + D` (so the closed-loop steady state is the static
//!    optimum `u* = -M y0`; derivation in `docs/hhc.md`);
//! 3. runs the closed loop of the plant and the LQG compensator (Kalman predictor gain `L` on the
//!    augmented state `[x; d]`, shared by all candidates because it does not depend on the
//!    weights) from rest for `steps` samples — on the design plant, or, when
//!    [`PlantData::truth`] is given, on that plant (the compensator's predictor still runs on the
//!    design plant: a design on the reduced model judged on the full one);
//! 4. reduces it to the fitness
//!    `J = mean_window(sum_i (y_i / y_max_i)^2) / sum_i (y0_i / y_max_i)^2
//!         + amp_penalty * sum_pairs max(0, a_j / a_lim - 1)`,
//!    `a_j = max_window sqrt(u_2j^2 + u_2j+1^2)` the HHC amplitude of each harmonic pair (rad),
//!    over the last `window` samples. A failed synthesis, a non-finite value or a residual above
//!    `diverged_ratio` (default 1e6: the loop diverges) gives `fail_fitness`. A stable loop with
//!    poorly chosen weights may well leave a residual above 1 (a channel with a small alpha is
//!    sacrificed for the others); that is a bad fitness, not a failure.
//!
//! **Implementations**: [`evaluate_cpu_f32`] (f32, the same arithmetic as the shader;
//! lane-batched: [`lanes::LANES`] candidates at once, one per SIMD lane, AVX where the CPU has
//! it, rayon over the batches; each result bit-identical to the per-candidate
//! `kernel::evaluate::<f32>`), [`evaluate_f64`] (the reference, same code in f64, per
//! candidate), and [`gpu::evaluate`] (one invocation per candidate). [`evaluate`] picks by
//! backend. The kernel ([`kernel`]) is written once over a number type with per-lane
//! comparisons and selects, so that the scalar and the lane-batched versions are the same code.

pub mod gpu;
pub mod kernel;
pub mod lanes;
mod num;

use crate::compute::{Backend, ComputeError, Resolved};
use kernel::Num;
use rayon::prelude::*;

/// Number of genes: `log10(alpha_1..6)` then `log10(beta_1..6)`.
pub const GENES: usize = 12;
/// Number of plant inputs.
pub const NU: usize = 6;
/// Number of plant outputs.
pub const NY: usize = 6;

/// The plant data of the kernel, row-major plain arrays in precision `T`.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantData<T> {
    /// Number of states n.
    pub n: usize,
    /// `A`, n x n.
    pub a: Vec<T>,
    /// `B`, n x 6 (state units per rad).
    pub b: Vec<T>,
    /// `C`, 6 x n (N or N m per state unit).
    pub c: Vec<T>,
    /// `D`, 6 x 6 (N or N m per rad).
    pub d: Vec<T>,
    /// Kalman predictor gain on the augmented state `[x; d]`, (n + 6) x 6.
    pub l: Vec<T>,
    /// `P = (I - A)^-1 B`, n x 6.
    pub pdc: Vec<T>,
    /// dc gain `G0 = C P + D`, 6 x 6 (N or N m per rad).
    pub gdc: Vec<T>,
    /// Baseline harmonics `y0` (N, N m).
    pub y0: [T; NY],
    /// Output normalization `y_max` (N, N m), > 0.
    pub y_scale: [T; NY],
    /// Input normalization `u_max` (rad), > 0.
    pub u_scale: [T; NU],
    /// The plant the closed loop is simulated on, when it is not the design plant (the
    /// identified full model of a design made on its reduction); `None`: the design plant.
    pub truth: Option<TruthPlant<T>>,
}

/// A simulation ("truth") plant `x[k+1] = A x + B u`, `y = C x + D u + y0` with `A` sparse (CSR:
/// the identified full model is block-diagonal, 4 x 4 blocks per channel), `B`, `C`, `D` dense
/// row-major (the CPU kernels use `B` and `C` in compressed rows too; build with
/// [`TruthPlant::from_dense`]). The f32 CPU kernel, the f64 reference and the shader simulate it.
#[derive(Debug, Clone, PartialEq)]
pub struct TruthPlant<T> {
    /// Number of states.
    pub n: usize,
    /// Row pointers of `A` (n + 1 entries, from 0 to the number of nonzeros).
    pub a_rows: Vec<usize>,
    /// Column of each nonzero of `A`.
    pub a_cols: Vec<usize>,
    /// Value of each nonzero of `A`.
    pub a_vals: Vec<T>,
    /// `B`, n x 6.
    pub b: Vec<T>,
    /// `C`, 6 x n.
    pub c: Vec<T>,
    /// `D`, 6 x 6.
    pub d: Vec<T>,
    /// `B` in compressed rows (the identified full model drives each 4-state block from one
    /// input: one nonzero per row), derived from `b` by [`TruthPlant::from_dense`].
    pub(crate) b_csr: Csr<T>,
    /// `C` in compressed rows (each block feeds one output), derived from `c`.
    pub(crate) c_csr: Csr<T>,
}

/// A sparse matrix in compressed rows: the nonzeros of row `i` are `vals[rows[i]..rows[i + 1]]`
/// in the columns `cols[..]`, column order.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Csr<T> {
    pub(crate) rows: Vec<usize>,
    pub(crate) cols: Vec<usize>,
    pub(crate) vals: Vec<T>,
}

impl Csr<f64> {
    /// The nonzeros of the dense row-major `r` x `c` matrix `v` (missing entries read as NaN, so
    /// that a short array fails validation instead of vanishing).
    fn from_dense(r: usize, c: usize, v: &[f64]) -> Self {
        let mut rows = Vec::with_capacity(r + 1);
        let (mut cols, mut vals) = (Vec::new(), Vec::new());
        rows.push(0);
        for i in 0..r {
            for j in 0..c {
                let x = v.get(i * c + j).copied().unwrap_or(f64::NAN);
                if x != 0.0 {
                    cols.push(j);
                    vals.push(x);
                }
            }
            rows.push(cols.len());
        }
        Self { rows, cols, vals }
    }

    fn cast<T: Num>(&self) -> Csr<T> {
        Csr {
            rows: self.rows.clone(),
            cols: self.cols.clone(),
            vals: self.vals.iter().map(|&x| T::from_f64(x)).collect(),
        }
    }
}

impl TruthPlant<f64> {
    /// From dense row-major `A` (n x n), `B`, `C`, `D`: the exact zeros of `A` are dropped.
    pub fn from_dense(n: usize, a: &[f64], b: Vec<f64>, c: Vec<f64>, d: Vec<f64>) -> Self {
        let Csr { rows, cols, vals } = Csr::from_dense(n, n, a);
        let (b_csr, c_csr) = (Csr::from_dense(n, NU, &b), Csr::from_dense(NY, n, &c));
        Self {
            n,
            a_rows: rows,
            a_cols: cols,
            a_vals: vals,
            b,
            c,
            d,
            b_csr,
            c_csr,
        }
    }

    fn cast<T: Num>(&self) -> TruthPlant<T> {
        let v = |x: &[f64]| x.iter().map(|&e| T::from_f64(e)).collect::<Vec<T>>();
        TruthPlant {
            n: self.n,
            a_rows: self.a_rows.clone(),
            a_cols: self.a_cols.clone(),
            a_vals: v(&self.a_vals),
            b: v(&self.b),
            c: v(&self.c),
            d: v(&self.d),
            b_csr: self.b_csr.cast(),
            c_csr: self.c_csr.cast(),
        }
    }

    fn validate(&self) -> Result<(), String> {
        let n = self.n;
        let nnz = self.a_vals.len();
        let rows_ok = self.a_rows.len() == n + 1
            && self.a_rows.first() == Some(&0)
            && self.a_rows.last() == Some(&nnz)
            && self.a_rows.windows(2).all(|w| w[0] <= w[1]);
        if !rows_ok || self.a_cols.len() != nnz || self.a_cols.iter().any(|&j| j >= n) {
            return Err(format!(
                "truth plant: the sparse A is not a valid {n} x {n} CSR matrix"
            ));
        }
        for (name, v, len) in [
            ("truth B", &self.b, n * NU),
            ("truth C", &self.c, NY * n),
            ("truth D", &self.d, NY * NU),
        ] {
            if v.len() != len {
                return Err(format!("{name}: {} entries, {len} expected", v.len()));
            }
        }
        if self
            .a_vals
            .iter()
            .chain(&self.b)
            .chain(&self.c)
            .chain(&self.d)
            .any(|x| !x.is_finite())
        {
            return Err("truth plant: an entry is not finite".into());
        }
        Ok(())
    }
}

impl PlantData<f64> {
    /// The same data rounded to another precision.
    pub fn cast<T: Num>(&self) -> PlantData<T> {
        let v = |x: &[f64]| x.iter().map(|&e| T::from_f64(e)).collect::<Vec<T>>();
        let a6 = |x: &[f64; 6]| x.map(T::from_f64);
        PlantData {
            n: self.n,
            a: v(&self.a),
            b: v(&self.b),
            c: v(&self.c),
            d: v(&self.d),
            l: v(&self.l),
            pdc: v(&self.pdc),
            gdc: v(&self.gdc),
            y0: a6(&self.y0),
            y_scale: a6(&self.y_scale),
            u_scale: a6(&self.u_scale),
            truth: self.truth.as_ref().map(|t| t.cast()),
        }
    }

    /// Check the array lengths against `n` and that every entry is finite.
    pub fn validate(&self) -> Result<(), String> {
        let n = self.n;
        for (name, v, len) in [
            ("A", &self.a, n * n),
            ("B", &self.b, n * NU),
            ("C", &self.c, NY * n),
            ("D", &self.d, NY * NU),
            ("L", &self.l, (n + NY) * NY),
            ("P", &self.pdc, n * NU),
            ("G0", &self.gdc, NY * NU),
        ] {
            if v.len() != len {
                return Err(format!("{name}: {} entries, {len} expected", v.len()));
            }
            if v.iter().any(|x| !x.is_finite()) {
                return Err(format!("{name}: an entry is not finite"));
            }
        }
        if self.y0.iter().any(|x| !x.is_finite()) {
            return Err("y0: an entry is not finite".into());
        }
        if self
            .y_scale
            .iter()
            .chain(&self.u_scale)
            .any(|x| !(x.is_finite() && *x > 0.0))
        {
            return Err("y_max and u_max entries must be finite and > 0".into());
        }
        match &self.truth {
            Some(t) => t.validate(),
            None => Ok(()),
        }
    }
}

/// Fixed sizes and penalties of the fitness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitnessParams {
    /// Closed-loop samples simulated from rest.
    pub steps: u32,
    /// Last samples averaged into the residual (1..=steps).
    pub window: u32,
    /// SDA doubling steps (each doubles the horizon: 10 steps = 1024 samples).
    pub sda_iters: u32,
    /// HHC amplitude limit per harmonic pair (rad), > 0.
    pub amp_limit_rad: f64,
    /// Weight of the amplitude penalty (per unit of relative excess).
    pub amp_penalty: f64,
    /// Residual ratio above which the loop counts as unstable.
    pub diverged_ratio: f64,
    /// Fitness of a failed or unstable candidate.
    pub fail_fitness: f64,
}

impl Default for FitnessParams {
    /// 200 samples, window 40, 10 SDA steps (VALIDATION.md: 8-10 converge at n = 12), 2 deg,
    /// penalty 10, divergence at 1e6 times the baseline, failure fitness 1e3.
    fn default() -> Self {
        Self {
            steps: 200,
            window: 40,
            sda_iters: 10,
            amp_limit_rad: 2f64.to_radians(),
            amp_penalty: 10.0,
            diverged_ratio: 1e6,
            fail_fitness: 1e3,
        }
    }
}

impl FitnessParams {
    /// Check the sizes and limits.
    pub fn validate(&self) -> Result<(), String> {
        if self.steps == 0 || self.window == 0 || self.window > self.steps {
            return Err(format!(
                "steps = {} and window = {} must satisfy 1 <= window <= steps",
                self.steps, self.window
            ));
        }
        if !(self.amp_limit_rad.is_finite() && self.amp_limit_rad > 0.0) {
            return Err(format!(
                "amplitude limit {} rad must be finite and > 0",
                self.amp_limit_rad
            ));
        }
        for (name, v) in [
            ("amp_penalty", self.amp_penalty),
            ("diverged_ratio", self.diverged_ratio),
            ("fail_fitness", self.fail_fitness),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} = {v} must be finite and >= 0"));
            }
        }
        Ok(())
    }
}

/// Result for one candidate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eval {
    /// Fitness (dimensionless, lower is better).
    pub fitness: f64,
    /// Normalized residual vibration (dimensionless; NaN on failure).
    pub residual: f64,
    /// Largest HHC amplitude over the harmonic pairs (rad; NaN on failure).
    pub max_amp_rad: f64,
    /// False when the synthesis failed or the loop diverged.
    pub ok: bool,
}

/// `count` candidates with every gene uniform in [-3, 3] (weights within 1e-3..1e3), seeded: the
/// benchmarks' population.
pub fn seeded_candidates(count: usize, seed: u64) -> Vec<[f64; GENES]> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| std::array::from_fn(|_| rng.random_range(-3.0..3.0)))
        .collect()
}

/// f32 CPU evaluation of every candidate (the same arithmetic as the shader): batches of
/// [`lanes::LANES`] candidates, one per lane, over rayon; each result is bit-identical to the
/// per-candidate `kernel::evaluate::<f32>`.
pub fn evaluate_cpu_f32(
    plant: &PlantData<f64>,
    prm: &FitnessParams,
    genes: &[[f64; GENES]],
) -> Vec<Eval> {
    lanes::evaluate(plant, prm, genes)
}

/// f64 reference evaluation (rayon).
pub fn evaluate_f64(
    plant: &PlantData<f64>,
    prm: &FitnessParams,
    genes: &[[f64; GENES]],
) -> Vec<Eval> {
    genes
        .par_iter()
        .map(|g| kernel::evaluate(plant, prm, g))
        .collect()
}

/// Evaluate on the backend: the shader when a GPU is resolved and the design plant fits it
/// ([`gpu::MAX_STATES`]; a truth plant of any size), else the f32 CPU kernel. `auto` falls back
/// to the CPU on a GPU failure (with a warning); `gpu` reports it.
pub fn evaluate(
    backend: Backend,
    plant: &PlantData<f64>,
    prm: &FitnessParams,
    genes: &[[f64; GENES]],
) -> Result<Vec<Eval>, ComputeError> {
    match crate::compute::resolve(backend)? {
        Resolved::Gpu(ctx) if plant.n <= gpu::MAX_STATES => {
            match gpu::evaluate(ctx, plant, prm, genes) {
                Ok(v) => Ok(v),
                Err(e) if backend == Backend::Auto => {
                    crate::compute::warn_fallback(&e);
                    Ok(evaluate_cpu_f32(plant, prm, genes))
                }
                Err(e) => Err(e),
            }
        }
        Resolved::Gpu(_) if backend == Backend::Gpu => Err(ComputeError::Gpu(format!(
            "the GA fitness shader takes at most {} design-plant states, the plant has {}",
            gpu::MAX_STATES,
            plant.n
        ))),
        _ => Ok(evaluate_cpu_f32(plant, prm, genes)),
    }
}
