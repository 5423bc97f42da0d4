//! LQG design of the HHC compensator with the baseline vibration as a disturbance state
//! (thesis sec. 3.2, eqs. 3.9-3.11; derivation in `docs/hhc.md`, section "LQG design").
//!
//! **Plant.** The reduced plant of a plant folder, discrete at the compensator's sample time
//! (zero-order hold, [`StateSpace::c2d`], when the folder's model is continuous):
//! `x[k+1] = A x + B u`, `y = C x + D u + d`, with the N/rev baseline `d` modelled as a random
//! walk `d[k+1] = d[k] + w_d` (so a constant `d = y0` is what the estimator locks on to).
//!
//! **Cost** (eq. 3.9) `J = sum_k (y'Q y + u'R u)`, `Q = diag(alpha_i^2 / y_max_i^2)`,
//! `R = diag(beta_i^2 / u_max_i^2)` (eqs. 3.10-3.11).
//!
//! **Regulator** `u = -K_x x - K_d d`. `K_x` is the LQR gain of the plant without disturbance:
//! the DARE for `(A, B, C'QC, R + D'QD, S = C'QD)` ([`dare`], SDA + Newton, f64). The `d` mode
//! (eigenvalue 1, uncontrollable) makes the augmented Riccati equation unstabilizable, so `K_d`
//! is chosen so that the closed loop settles on the static optimum of the cost for constant `d`:
//! `u* = -M d`, `M = (G0'QG0 + R)^-1 G0'Q`, `G0 = C (I - A)^-1 B + D` (the dc gain), which a
//! feedback `u = u* - K_x (x - x*)`, `x* = P u*`, `P = (I - A)^-1 B` reaches; hence
//! `K_d = (I + K_x P) M`. This is the limit of the discounted augmented design as the discount
//! tends to 1 (the stationary cost dominates the transient).
//!
//! **Estimator**: the Kalman predictor ([`dlqe`]) of the augmented state `z = [x; d]`,
//! `A_a = diag(A, I)`, `C_a = [C I]`, process noise through `[B 0; 0 I]` with covariance
//! `diag((s_u u_max)^2, (s_d y_max)^2)` (input noise and disturbance random walk per sample),
//! measurement noise `diag((s_v y_max)^2)` ([`NoiseOptions`]).
//!
//! **Compensator** (predictor form, no feedthrough): `u[k] = -K z^[k]`,
//! `z^[k+1] = (A_a - B_a K - L (C_a - D K)) z^[k] + L y[k]`, `K = [K_x K_d]` ([`Compensator`]).

pub mod examples;
mod folder;

pub use folder::{read_design, write_design, DesignFile};

use crate::control::{check_finite, dare, dlqe, ControlError, StateSpace};
use crate::error::InputError;
use crate::hhc::plant::Plant;
use nalgebra::{DMatrix, DVector};

/// Errors of the LQG design.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LqgError {
    /// Bad input (weights, options, plant shape).
    #[error("{0}")]
    Input(#[source] InputError),
    /// A Riccati equation has no stabilizing solution (or another synthesis step failed).
    #[error("{stage}: {source}")]
    Synthesis {
        /// Which equation (`regulator DARE`, `Kalman filter DARE`).
        stage: String,
        /// The toolbox's error.
        #[source]
        source: ControlError,
    },
    /// No steady state to regulate to (a plant pole at z = 1, a singular `G0'QG0 + R`).
    #[error("no steady-state optimum: {0}")]
    NoSteadyState(String),
}

impl From<InputError> for LqgError {
    fn from(e: InputError) -> Self {
        LqgError::Input(e)
    }
}

fn synth(stage: &str) -> impl FnOnce(ControlError) -> LqgError + '_ {
    move |source| {
        if source.is_input() {
            LqgError::Input(InputError(format!("{stage}: {source}")))
        } else {
            LqgError::Synthesis {
                stage: stage.into(),
                source,
            }
        }
    }
}

/// Penalty coefficients of eqs. 3.10-3.11 (dimensionless, > 0).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Weights {
    /// Output penalties alpha_1..6 (docs/architecture.md output order).
    pub alpha: [f64; 6],
    /// Input penalties beta_1..6 (docs/architecture.md input order).
    pub beta: [f64; 6],
}

impl Weights {
    /// Check that every coefficient is finite and > 0 (`label` names the source).
    pub fn validate(&self, label: &str) -> Result<(), InputError> {
        for (name, v) in [("alpha", &self.alpha), ("beta", &self.beta)] {
            if let Some((i, x)) = v
                .iter()
                .enumerate()
                .find(|(_, x)| !(x.is_finite() && **x > 0.0))
            {
                return Err(InputError(format!(
                    "{label}: {name}[{}] = {x}: weights must be finite and > 0",
                    i + 1
                )));
            }
        }
        Ok(())
    }

    /// From the GA genes `log10(alpha_1..6, beta_1..6)`.
    pub fn from_genes(g: &[f64; 12]) -> Self {
        let mut w = Weights {
            alpha: [0.0; 6],
            beta: [0.0; 6],
        };
        for i in 0..6 {
            w.alpha[i] = 10f64.powf(g[i]);
            w.beta[i] = 10f64.powf(g[6 + i]);
        }
        w
    }

    /// The GA genes `log10(alpha_1..6, beta_1..6)`.
    pub fn to_genes(&self) -> [f64; 12] {
        let mut g = [0.0; 12];
        for i in 0..6 {
            g[i] = self.alpha[i].log10();
            g[6 + i] = self.beta[i].log10();
        }
        g
    }
}

/// Noise model of the Kalman filter, each a standard deviation per sample relative to the
/// channel's normalization (`y_max` or `u_max`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseOptions {
    /// Measurement noise on the harmonics, fraction of `y_max` (default 0.02).
    pub meas_noise_rel: f64,
    /// Random-walk step of the disturbance `d`, fraction of `y_max` (default 0.005: the
    /// disturbance estimate, the loop's integral action, then moves over several revolutions,
    /// as the T-matrix's relaxed update does; at 0.05 every GA design on the UH-60A's 12-state
    /// reduced plant destabilized its 144-state full model, spectral radius 1.16).
    pub dist_walk_rel: f64,
    /// Process noise entering with the inputs, fraction of `u_max` (default 0.01).
    pub input_noise_rel: f64,
}

impl Default for NoiseOptions {
    fn default() -> Self {
        Self {
            meas_noise_rel: 0.02,
            dist_walk_rel: 0.005,
            input_noise_rel: 0.01,
        }
    }
}

impl NoiseOptions {
    /// Check that every level is finite and > 0.
    pub fn validate(&self, label: &str) -> Result<(), InputError> {
        for (name, v) in [
            ("meas_noise_rel", self.meas_noise_rel),
            ("dist_walk_rel", self.dist_walk_rel),
            ("input_noise_rel", self.input_noise_rel),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(InputError(format!(
                    "{label}: {name} = {v} must be finite and > 0"
                )));
            }
        }
        Ok(())
    }
}

/// The discrete design plant with its normalizations.
#[derive(Debug, Clone, PartialEq)]
pub struct LqgProblem {
    /// Discrete plant (6 inputs in rad, 6 outputs in N and N m), sample time = compensator's.
    pub sys: StateSpace,
    /// Baseline `y0` (N, N m).
    pub y0: [f64; 6],
    /// Output normalization `y_max` (N, N m).
    pub y_max: [f64; 6],
    /// Input normalization `u_max` (rad).
    pub u_max_rad: [f64; 6],
}

impl LqgProblem {
    /// The reduced plant of a plant folder, discretized at `sample_time_s` if it is continuous
    /// (for a discrete plant `sample_time_s` must be its own sample time or `None`).
    pub fn from_plant(plant: &Plant, sample_time_s: f64) -> Result<Self, LqgError> {
        Self::of_model(plant, &plant.reduced, "reduced", sample_time_s)
    }

    /// The same for the plant folder's full model: the check model of a design made on the
    /// reduced one ([`crate::hhc::ga::tune::tune`]).
    pub fn from_plant_full(plant: &Plant, sample_time_s: f64) -> Result<Self, LqgError> {
        Self::of_model(plant, &plant.full, "full", sample_time_s)
    }

    /// The check model of [`Self::from_plant_full`] when it can be built at `sample_time_s`:
    /// None for a full model that is discrete at another sample time (ERA at the data's rate;
    /// resampling a discrete model is not done).
    pub fn check_of(plant: &Plant, sample_time_s: f64) -> Result<Option<Self>, LqgError> {
        match plant.full.dt {
            Some(dt) if (dt - sample_time_s).abs() > 1e-9 * dt => Ok(None),
            _ => Self::from_plant_full(plant, sample_time_s).map(Some),
        }
    }

    fn of_model(
        plant: &Plant,
        model: &StateSpace,
        which: &str,
        sample_time_s: f64,
    ) -> Result<Self, LqgError> {
        if !(sample_time_s.is_finite() && sample_time_s > 0.0) {
            return Err(InputError(format!(
                "sample time {sample_time_s} s must be finite and > 0"
            ))
            .into());
        }
        let sys = match model.dt {
            None => model
                .c2d(sample_time_s)
                .map_err(synth(&format!("c2d of the {which} plant")))?,
            Some(dt) if (dt - sample_time_s).abs() <= 1e-9 * dt => model.clone(),
            Some(dt) => {
                return Err(InputError(format!(
                    "the plant is discrete with dt = {dt} s; the compensator's sample time \
                     {sample_time_s} s must equal it (resampling a discrete plant is not done)"
                ))
                .into())
            }
        };
        Self::new(
            sys,
            plant.meta.baseline_y,
            plant.meta.y_max,
            plant.meta.u_max_rad,
        )
    }

    /// Check and build (discrete, 6 x 6, finite, positive normalizations).
    pub fn new(
        sys: StateSpace,
        y0: [f64; 6],
        y_max: [f64; 6],
        u_max_rad: [f64; 6],
    ) -> Result<Self, LqgError> {
        if !sys.is_discrete() || sys.ninputs() != 6 || sys.noutputs() != 6 {
            return Err(InputError(format!(
                "LQG design plant: a discrete model with 6 inputs and 6 outputs is required \
                 (got {} inputs, {} outputs, dt = {:?})",
                sys.ninputs(),
                sys.noutputs(),
                sys.dt
            ))
            .into());
        }
        if y0.iter().any(|v| !v.is_finite())
            || y_max
                .iter()
                .chain(&u_max_rad)
                .any(|v| !(v.is_finite() && *v > 0.0))
        {
            return Err(InputError(
                "LQG design: y0 must be finite, y_max and u_max_rad finite and > 0".into(),
            )
            .into());
        }
        Ok(Self {
            sys,
            y0,
            y_max,
            u_max_rad,
        })
    }

    /// Sample time (s).
    pub fn dt_s(&self) -> f64 {
        self.sys.dt.unwrap_or(0.0)
    }

    /// `P = (I - A)^-1 B` and the dc gain `G0 = C P + D`.
    pub fn dc(&self) -> Result<(DMatrix<f64>, DMatrix<f64>), LqgError> {
        let n = self.sys.nstates();
        let p = (DMatrix::identity(n, n) - &self.sys.a)
            .lu()
            .solve(&self.sys.b)
            .ok_or_else(|| {
                LqgError::NoSteadyState("I - A is singular (the plant has a pole at z = 1)".into())
            })?;
        let g0 = &self.sys.c * &p + &self.sys.d;
        check_finite("G0", &g0).map_err(|e| LqgError::NoSteadyState(e.to_string()))?;
        Ok((p, g0))
    }

    /// The augmented model `(A_a, B_a, C_a)` of `z = [x; d]`.
    pub fn augmented(&self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let n = self.sys.nstates();
        let mut aa = DMatrix::identity(n + 6, n + 6);
        aa.view_mut((0, 0), (n, n)).copy_from(&self.sys.a);
        let mut ba = DMatrix::zeros(n + 6, 6);
        ba.view_mut((0, 0), (n, 6)).copy_from(&self.sys.b);
        let mut ca = DMatrix::zeros(6, n + 6);
        ca.view_mut((0, 0), (6, n)).copy_from(&self.sys.c);
        ca.view_mut((0, n), (6, 6)).fill_with_identity();
        (aa, ba, ca)
    }

    /// `Q` and `R` of eqs. 3.10-3.11.
    pub fn weights(&self, w: &Weights) -> (DMatrix<f64>, DMatrix<f64>) {
        let q = DMatrix::from_fn(6, 6, |i, j| {
            if i == j {
                (w.alpha[i] / self.y_max[i]).powi(2)
            } else {
                0.0
            }
        });
        let r = DMatrix::from_fn(6, 6, |i, j| {
            if i == j {
                (w.beta[i] / self.u_max_rad[i]).powi(2)
            } else {
                0.0
            }
        });
        (q, r)
    }
}

/// The Kalman predictor of the augmented state.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimator {
    /// Predictor gain `L`, (n + 6) x 6.
    pub l: DMatrix<f64>,
    /// A-priori error covariance (solution of the filter DARE), (n + 6) x (n + 6).
    pub p: DMatrix<f64>,
}

/// The Kalman predictor for the noise model (independent of the weights).
pub fn kalman(problem: &LqgProblem, noise: &NoiseOptions) -> Result<Estimator, LqgError> {
    noise.validate("LQG noise options")?;
    let n = problem.sys.nstates();
    let (aa, _, ca) = problem.augmented();
    let mut g = DMatrix::zeros(n + 6, 12);
    g.view_mut((0, 0), (n, 6)).copy_from(&problem.sys.b);
    g.view_mut((n, 6), (6, 6)).fill_with_identity();
    let qn = DMatrix::from_fn(12, 12, |i, j| match (i == j, i < 6) {
        (false, _) => 0.0,
        (true, true) => (noise.input_noise_rel * problem.u_max_rad[i]).powi(2),
        (true, false) => (noise.dist_walk_rel * problem.y_max[i - 6]).powi(2),
    });
    let rn = DMatrix::from_fn(6, 6, |i, j| {
        if i == j {
            (noise.meas_noise_rel * problem.y_max[i]).powi(2)
        } else {
            0.0
        }
    });
    let (l, p, _) = dlqe(&aa, &g, &ca, &qn, &rn, None).map_err(synth("Kalman filter DARE"))?;
    Ok(Estimator { l, p })
}

/// A discrete compensator `u[k] = C_k s[k] + D_k y[k]`, `s[k+1] = A_k s[k] + B_k y[k]` that runs
/// sample by sample (input: the measured harmonics y in N and N m; output: u in rad).
#[derive(Debug, Clone, PartialEq)]
pub struct Compensator {
    /// `A_k`, nk x nk.
    pub a: DMatrix<f64>,
    /// `B_k`, nk x 6.
    pub b: DMatrix<f64>,
    /// `C_k`, 6 x nk.
    pub c: DMatrix<f64>,
    /// `D_k`, 6 x 6.
    pub d: DMatrix<f64>,
    /// Sample time (s).
    pub dt_s: f64,
    state: DVector<f64>,
}

impl Compensator {
    /// Check the shapes (6 inputs, 6 outputs) and entries; the state starts at zero.
    pub fn new(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
        dt_s: f64,
    ) -> Result<Self, ControlError> {
        let sys = StateSpace::new(a, b, c, d, Some(dt_s))?;
        if sys.ninputs() != 6 || sys.noutputs() != 6 {
            return Err(ControlError::Shape {
                name: "compensator".into(),
                found: format!("{} inputs, {} outputs", sys.ninputs(), sys.noutputs()),
                expected: "6 inputs and 6 outputs".into(),
            });
        }
        let state = DVector::zeros(sys.nstates());
        Ok(Self {
            a: sys.a,
            b: sys.b,
            c: sys.c,
            d: sys.d,
            dt_s,
            state,
        })
    }

    /// One sample: the command for this sample from the measurement `y` (N, N m), then the
    /// state update.
    pub fn step(&mut self, y: &[f64; 6]) -> [f64; 6] {
        let yv = DVector::from_column_slice(y);
        let u = &self.c * &self.state + &self.d * &yv;
        self.state = &self.a * &self.state + &self.b * &yv;
        let mut out = [0.0; 6];
        out.copy_from_slice(u.as_slice());
        out
    }

    /// The internal state (for the LQG compensator: the predicted `[x; d]`).
    pub fn state(&self) -> &DVector<f64> {
        &self.state
    }

    /// Reset the state to zero.
    pub fn reset(&mut self) {
        self.state.fill(0.0);
    }

    /// The compensator as a state-space model (input y, output u).
    pub fn to_state_space(&self) -> StateSpace {
        StateSpace {
            a: self.a.clone(),
            b: self.b.clone(),
            c: self.c.clone(),
            d: self.d.clone(),
            dt: Some(self.dt_s),
        }
    }
}

/// A finished LQG design.
#[derive(Debug, Clone, PartialEq)]
pub struct LqgDesign {
    /// The weights it was designed with.
    pub weights: Weights,
    /// `Q` (1/(N^2) or 1/(N m)^2 on the diagonal).
    pub q: DMatrix<f64>,
    /// `R` (1/rad^2).
    pub r: DMatrix<f64>,
    /// Regulator DARE solution.
    pub x: DMatrix<f64>,
    /// State gain `K_x`, 6 x n (rad per state unit).
    pub k_x: DMatrix<f64>,
    /// Disturbance gain `K_d`, 6 x 6 (rad per N or N m).
    pub k_d: DMatrix<f64>,
    /// Kalman predictor gain `L`, (n + 6) x 6.
    pub l: DMatrix<f64>,
    /// Static optimum `u* = -(G0'QG0 + R)^-1 G0'Q y0` (rad).
    pub u_opt: [f64; 6],
    /// Residual harmonics at the optimum `G0 u* + y0` (N, N m).
    pub y_opt: [f64; 6],
    /// The discrete compensator.
    pub compensator: Compensator,
}

/// Design the LQG compensator for the weights (f64, [`dare`] for the regulator).
pub fn design(problem: &LqgProblem, est: &Estimator, w: &Weights) -> Result<LqgDesign, LqgError> {
    w.validate("LQG weights")?;
    let sys = &problem.sys;
    let n = sys.nstates();
    let (q, r) = problem.weights(w);
    let qx = crate::control::sym(&(sys.c.transpose() * &q * &sys.c));
    let ru = crate::control::sym(&(&r + sys.d.transpose() * &q * &sys.d));
    let s = sys.c.transpose() * &q * &sys.d;
    let (x, _, k_x) = dare(&sys.a, &sys.b, &qx, &ru, Some(&s)).map_err(synth("regulator DARE"))?;
    let (p, g0) = problem.dc()?;
    let lhs = g0.transpose() * &q * &g0 + &r;
    let m = lhs
        .lu()
        .solve(&(g0.transpose() * &q))
        .ok_or_else(|| LqgError::NoSteadyState("G0'QG0 + R is singular".into()))?;
    let k_d = (DMatrix::identity(6, 6) + &k_x * &p) * &m;
    let y0 = DVector::from_column_slice(&problem.y0);
    let u_opt = -(&m * &y0);
    let y_opt = &g0 * &u_opt + &y0;
    let mut k = DMatrix::zeros(6, n + 6);
    k.view_mut((0, 0), (6, n)).copy_from(&k_x);
    k.view_mut((0, n), (6, 6)).copy_from(&k_d);
    let (aa, ba, ca) = problem.augmented();
    let ak = &aa - &ba * &k - &est.l * (&ca - &sys.d * &k);
    let compensator = Compensator::new(ak, est.l.clone(), -k, DMatrix::zeros(6, 6), problem.dt_s())
        .map_err(synth("compensator"))?;
    let arr = |v: &DVector<f64>| {
        let mut a = [0.0; 6];
        a.copy_from_slice(v.as_slice());
        a
    };
    Ok(LqgDesign {
        weights: *w,
        q,
        r,
        x,
        k_x,
        k_d,
        l: est.l.clone(),
        u_opt: arr(&u_opt),
        y_opt: arr(&y_opt),
        compensator,
    })
}

/// The loop of the exact plant and a compensator as one model: input the disturbance `d`
/// (N, N m), outputs `[y; u]` (N, N m; rad), state `[x; s]`.
pub fn closed_loop(problem: &LqgProblem, comp: &Compensator) -> Result<StateSpace, LqgError> {
    let sys = &problem.sys;
    let (n, nk) = (sys.nstates(), comp.a.nrows());
    // u = Ck s + Dk y, y = C x + D u + d  =>  (I - D Dk) y = C x + D Ck s + d.
    let e = (DMatrix::identity(6, 6) - &sys.d * &comp.d)
        .try_inverse()
        .ok_or_else(|| LqgError::NoSteadyState("I - D D_k is singular (algebraic loop)".into()))?;
    let ycx = &e * &sys.c;
    let ycs = &e * &sys.d * &comp.c;
    let ucx = &comp.d * &ycx;
    let ucs = &comp.c + &comp.d * &ycs;
    let ud = &comp.d * &e;
    let mut a = DMatrix::zeros(n + nk, n + nk);
    a.view_mut((0, 0), (n, n))
        .copy_from(&(&sys.a + &sys.b * &ucx));
    a.view_mut((0, n), (n, nk)).copy_from(&(&sys.b * &ucs));
    a.view_mut((n, 0), (nk, n)).copy_from(&(&comp.b * &ycx));
    a.view_mut((n, n), (nk, nk))
        .copy_from(&(&comp.a + &comp.b * &ycs));
    let mut b = DMatrix::zeros(n + nk, 6);
    b.view_mut((0, 0), (n, 6)).copy_from(&(&sys.b * &ud));
    b.view_mut((n, 0), (nk, 6)).copy_from(&(&comp.b * &e));
    let mut c = DMatrix::zeros(12, n + nk);
    c.view_mut((0, 0), (6, n)).copy_from(&ycx);
    c.view_mut((0, n), (6, nk)).copy_from(&ycs);
    c.view_mut((6, 0), (6, n)).copy_from(&ucx);
    c.view_mut((6, n), (6, nk)).copy_from(&ucs);
    let mut d = DMatrix::zeros(12, 6);
    d.view_mut((0, 0), (6, 6)).copy_from(&e);
    d.view_mut((6, 0), (6, 6)).copy_from(&ud);
    StateSpace::new(a, b, c, d, sys.dt).map_err(synth("closed loop"))
}

/// Closed-loop steady state for the constant disturbance `y0`: `(y_ss, u_ss)` (N, N m; rad),
/// after checking that the loop is stable.
pub fn steady_state(
    problem: &LqgProblem,
    comp: &Compensator,
) -> Result<([f64; 6], [f64; 6]), LqgError> {
    let cl = closed_loop(problem, comp)?;
    if !cl.is_stable().map_err(synth("closed-loop poles"))? {
        return Err(LqgError::NoSteadyState(
            "the closed loop is unstable".into(),
        ));
    }
    let g = cl.dcgain().map_err(synth("closed-loop dc gain"))?;
    let ss = g * DVector::from_column_slice(&problem.y0);
    let mut y = [0.0; 6];
    let mut u = [0.0; 6];
    y.copy_from_slice(&ss.as_slice()[..6]);
    u.copy_from_slice(&ss.as_slice()[6..]);
    Ok((y, u))
}

/// The kernel data of `compute::ga_fitness` for this problem and estimator; with `truth` (a
/// plant of the same inputs, outputs and sample time, e.g. [`LqgProblem::check_of`]) the closed
/// loop of the fitness runs on it.
pub fn fitness_plant(
    problem: &LqgProblem,
    est: &Estimator,
    truth: Option<&LqgProblem>,
) -> Result<crate::compute::ga_fitness::PlantData<f64>, LqgError> {
    let (p, g0) = problem.dc()?;
    let rows = |m: &DMatrix<f64>| m.transpose().as_slice().to_vec();
    let sys = &problem.sys;
    Ok(crate::compute::ga_fitness::PlantData {
        n: sys.nstates(),
        a: rows(&sys.a),
        b: rows(&sys.b),
        c: rows(&sys.c),
        d: rows(&sys.d),
        l: rows(&est.l),
        pdc: rows(&p),
        gdc: rows(&g0),
        y0: problem.y0,
        y_scale: problem.y_max,
        u_scale: problem.u_max_rad,
        truth: truth.map(|t| {
            crate::compute::ga_fitness::TruthPlant::from_dense(
                t.sys.nstates(),
                &rows(&t.sys.a),
                rows(&t.sys.b),
                rows(&t.sys.c),
                rows(&t.sys.d),
            )
        }),
    })
}

/// The GA's fitness data of a plant folder as `hhc design` sets it up: the design problem of
/// the reduced model at the folder's sample time ([`Plant::sample_time_s`]), the Kalman gain for
/// the default noise, and with `check` the full model as the plant the loop is closed on (when its
/// sample time matches). What `hhc bench ga` and `benches/ga.rs` time.
pub fn plant_folder_fitness(
    plant: &Plant,
    check: bool,
) -> Result<crate::compute::ga_fitness::PlantData<f64>, LqgError> {
    let dt = plant.sample_time_s();
    let problem = LqgProblem::from_plant(plant, dt)?;
    let est = kalman(&problem, &NoiseOptions::default())?;
    let truth = if check {
        LqgProblem::check_of(plant, dt)?
    } else {
        None
    };
    fitness_plant(&problem, &est, truth.as_ref())
}
