//! Continuous-time transfer-function estimation from step responses (after MATLAB `tfest`),
//! one transfer function `G_ij(s) = B(s) / A(s)` per input-output pair, assembled into one MIMO
//! model.
//!
//! # Method (per channel)
//! Time is scaled as `tau = t / T` with `T = t_end / 10` so that the coefficients are of order 1.
//! 1. **Start**: the poles of a single-channel ERA realization ([`super::era`]) of the step
//!    response itself (order `n_p + 1`: the plant's poles and one at `z = 1`, which is dropped),
//!    mapped by `s = ln(z) / dtau` and reflected into the left half plane.
//! 2. **SRIVC** (simplified refined instrumental variable method for continuous-time models;
//!    Young & Jakeman, Int. J. Control 31, 1980; Garnier & Wang, *Identification of
//!    continuous-time models from sampled data*, 2008): with the current `A^(s)` as the
//!    prefilter `1/A^(s)`, the filtered derivatives `w_f^(i)` of the input and the output are
//!    the states of a state-variable filter (simulated by zero-order hold for the step input and
//!    with a mid-point hold for the sampled output); the linear-in-parameters relation
//!    `y_f^(n) = -sum a_i y_f^(i) + sum b_i u_f^(i)` is solved with instruments from the
//!    auxiliary model output `x^ = B^/A^ u` (filtered alike), and the prefilter updated, until
//!    the parameters settle. A step that makes `A` unstable is not taken.
//! 3. **Output-error refinement** (prediction-error minimization for an output-error model):
//!    Levenberg-Marquardt on the simulated output error `||y - G u||^2`. The numerator enters
//!    linearly and is eliminated by least squares at every evaluation (variable projection;
//!    Golub & Pereyra 1973), so the iteration runs on the poles only. The denominator is a
//!    product of quadratics `s^2 + e^q1 s + e^q2` (and one `s + e^q` for odd `n_p`), which is
//!    Hurwitz for every parameter value: stable poles are enforced by construction.
//!
//! The unit-step response of `s^i / A(s)` is state `i` of the controllable canonical form of
//! `1/A(s)`, so one simulation gives every numerator basis function. The channel is realized as
//! that canonical form in `tau`, rescaled to seconds (`A = A_tau / T`, `B = B_tau / T`).

use super::era::{era, EraOptions, EraOrder};
use super::{IdentError, StepData};
use crate::control::StateSpace;
use nalgebra::{Complex, DMatrix, DVector};

/// Options of [`tfest`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TfestOptions {
    /// Poles per channel `n_p` (>= 1); the thesis used 4 (36 x 4 = 144 states).
    pub poles: usize,
    /// Zeros per channel `n_z` (<= `n_p`; `n_z = n_p` adds a feedthrough).
    pub zeros: usize,
    /// Most SRIVC iterations.
    pub srivc_iterations: usize,
    /// Most Levenberg-Marquardt iterations.
    pub max_iterations: usize,
}

impl Default for TfestOptions {
    fn default() -> Self {
        Self {
            poles: 4,
            zeros: 3,
            srivc_iterations: 20,
            max_iterations: 200,
        }
    }
}

/// One fitted channel `G(s) = (sum b_i s^i) / (s^n + sum a_i s^i)`, stored in scaled time.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelTf {
    /// Time scale `T` (s).
    pub t_scale_s: f64,
    /// Denominator `a_0 .. a_{n-1}` in `sigma = s T` (monic).
    pub den_tau: Vec<f64>,
    /// Numerator `b_0 .. b_nz` in `sigma = s T`.
    pub num_tau: Vec<f64>,
    /// Output-error cost `||y - y^||^2` of the fit (output units squared).
    pub cost: f64,
    /// Levenberg-Marquardt iterations used.
    pub iterations: usize,
}

impl ChannelTf {
    /// Poles (rad/s).
    pub fn poles(&self) -> Vec<Complex<f64>> {
        roots(&self.den_tau)
            .iter()
            .map(|p| p / self.t_scale_s)
            .collect()
    }
    /// Steady-state gain `b_0 / a_0` (output per input unit).
    pub fn dc_gain(&self) -> f64 {
        self.num_tau[0] / self.den_tau[0]
    }
    /// Denominator coefficients in `s` (monic, ascending powers, s^-n+i units).
    pub fn den_s(&self) -> Vec<f64> {
        let n = self.den_tau.len() as i32;
        let t = self.t_scale_s;
        (0..n)
            .map(|i| self.den_tau[i as usize] * t.powi(i - n))
            .collect()
    }
    /// Numerator coefficients in `s` (ascending powers).
    pub fn num_s(&self) -> Vec<f64> {
        let n = self.den_tau.len() as i32;
        let t = self.t_scale_s;
        (0..self.num_tau.len())
            .map(|i| self.num_tau[i] * t.powi(i as i32 - n))
            .collect()
    }
    /// `(A, B, C, D)` in seconds: the controllable canonical form in `tau`, rescaled.
    pub fn realize(&self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, f64) {
        let n = self.den_tau.len();
        let (a, b) = companion(&self.den_tau);
        let mut c = DMatrix::zeros(1, n);
        let mut d = 0.0;
        for (i, &bi) in self.num_tau.iter().enumerate() {
            if i < n {
                c[(0, i)] += bi;
            } else {
                // s^n / A(s) = 1 - sum a_i s^i / A(s)
                d += bi;
                for k in 0..n {
                    c[(0, k)] -= bi * self.den_tau[k];
                }
            }
        }
        (a / self.t_scale_s, b / self.t_scale_s, c, d)
    }
}

/// Result of [`tfest`].
#[derive(Debug, Clone)]
pub struct Tfest {
    /// Block-diagonal MIMO model (continuous), `n_p` states per channel, channel `(i, j)` at
    /// block `j * p + i`.
    pub sys: StateSpace,
    /// Channels, index `j * p + i` (input `j`, output `i`).
    pub channels: Vec<ChannelTf>,
}

/// Companion (controllable canonical) pair of the monic `s^n + sum a_i s^i`: states
/// `x_i = s^i / A(s) u`.
fn companion(den: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = den.len();
    let mut a = DMatrix::zeros(n, n);
    for i in 0..n.saturating_sub(1) {
        a[(i, i + 1)] = 1.0;
    }
    for k in 0..n {
        a[(n - 1, k)] = -den[k];
    }
    let mut b = DMatrix::zeros(n, 1);
    b[(n - 1, 0)] = 1.0;
    (a, b)
}

/// Roots of the monic polynomial `s^n + sum a_i s^i`.
fn roots(den: &[f64]) -> Vec<Complex<f64>> {
    companion(den)
        .0
        .complex_eigenvalues()
        .iter()
        .copied()
        .collect()
}

/// Monic denominator from the stable parameterization (quadratics `[e^q2, e^q1, 1]`, then a
/// linear `[e^q, 1]` for odd `n`).
fn den_from_params(q: &[f64], n: usize) -> Vec<f64> {
    let mut poly = vec![1.0];
    let mul = |p: &[f64], f: &[f64]| {
        let mut r = vec![0.0; p.len() + f.len() - 1];
        for (i, a) in p.iter().enumerate() {
            for (j, b) in f.iter().enumerate() {
                r[i + j] += a * b;
            }
        }
        r
    };
    for k in 0..n / 2 {
        poly = mul(&poly, &[q[2 * k + 1].exp(), q[2 * k].exp(), 1.0]);
    }
    if n % 2 == 1 {
        poly = mul(&poly, &[q[n - 1].exp(), 1.0]);
    }
    poly.truncate(n);
    poly
}

/// Project the parameters `q` (factors `s^2 + e^q0 s + e^q1`, and `s + e^q` for odd `n`) onto
/// denominators whose poles, in scaled time, decay at least at `slow` and are at most `fast` in
/// magnitude: for a quadratic factor `s^2 + a s + b`, `2 slow <= a <= 2 fast` (complex roots'
/// real part), `b >= a slow - slow^2` (the slower real root at most `-slow`) and `b <= fast^2`
/// (complex roots' magnitude); for a linear factor `slow <= e^q <= fast`. Poles slower than a
/// record or faster than the sampling cannot be identified; left free, the output-error search
/// drifts there on channels of weak response and the realization puts eigenvalues on the
/// imaginary axis (a factor of 1e17 beside one of 1e-2 loses every digit of the small root).
fn project_poles(q: &mut [f64], n: usize, slow: f64, fast: f64) {
    let d = slow;
    for k in 0..n / 2 {
        let a = q[2 * k].exp().clamp(2.0 * d, 2.0 * fast);
        let b = q[2 * k + 1]
            .exp()
            .clamp(a * d - d * d, fast * fast)
            .max(a * d - d * d);
        q[2 * k] = a.ln();
        q[2 * k + 1] = b.ln();
    }
    if n % 2 == 1 {
        q[n - 1] = q[n - 1].clamp(d.ln(), fast.ln());
    }
}

/// Stable parameters from poles (reflected into the left half plane, minimum decay `min_decay`).
fn params_from_poles(poles: &[Complex<f64>], n: usize, min_decay: f64) -> Vec<f64> {
    let mut cplx: Vec<Complex<f64>> = Vec::new();
    let mut reals: Vec<f64> = Vec::new();
    let mut rest: Vec<Complex<f64>> = poles.to_vec();
    rest.sort_by(|a, b| b.im.total_cmp(&a.im));
    for p in &rest {
        let re = -(p.re.abs().max(min_decay));
        if p.im > 1e-9 * p.norm() {
            cplx.push(Complex::new(re, p.im));
        } else if p.im >= -1e-9 * p.norm() {
            reals.push(re);
        }
    }
    reals.sort_by(f64::total_cmp);
    let mut q = Vec::with_capacity(n);
    for c in cplx.iter().take(n / 2) {
        q.push((-2.0 * c.re).ln());
        q.push(c.norm_sqr().ln());
    }
    let mut ri = reals.into_iter();
    while q.len() + 1 < n || (q.len() < n && n.is_multiple_of(2)) {
        let p1 = ri.next().unwrap_or(-1.0);
        let p2 = ri.next().unwrap_or(-2.0);
        q.push((-(p1 + p2)).ln());
        q.push((p1 * p2).ln());
    }
    if q.len() < n {
        q.push((-ri.next().unwrap_or(-1.0)).ln());
    }
    q.truncate(n);
    q
}

/// Unit-step responses of `s^i / A(s)`, i = 0..n-1, at `k dtau` (columns), plus the input-side
/// `s^n / A(s)` column: K x (n + 1).
fn step_basis(den: &[f64], dtau: f64, k: usize) -> Result<DMatrix<f64>, IdentError> {
    let n = den.len();
    let (a, b) = companion(den);
    let sd = StateSpace::new_no_d(a, b, DMatrix::identity(n, n), None)?.c2d(dtau)?;
    let mut x = DVector::zeros(n);
    let mut out = DMatrix::zeros(k, n + 1);
    let bd = sd.b.column(0).clone_owned();
    for row in 0..k {
        for i in 0..n {
            out[(row, i)] = x[i];
        }
        out[(row, n)] = 1.0 - (0..n).map(|i| den[i] * x[i]).sum::<f64>();
        x = &sd.a * &x + &bd;
    }
    Ok(out)
}

/// Filter the sampled `w` by `1/A(s)` (state-variable filter, mid-point hold): K x (n + 1)
/// columns `w_f^(0..n)`.
fn svf(den: &[f64], dtau: f64, w: &[f64]) -> Result<DMatrix<f64>, IdentError> {
    let n = den.len();
    let (a, b) = companion(den);
    let sd = StateSpace::new_no_d(a, b, DMatrix::identity(n, n), None)?.c2d(dtau)?;
    let bd = sd.b.column(0).clone_owned();
    let k = w.len();
    let mut x = DVector::zeros(n);
    let mut out = DMatrix::zeros(k, n + 1);
    for row in 0..k {
        for i in 0..n {
            out[(row, i)] = x[i];
        }
        out[(row, n)] = w[row] - (0..n).map(|i| den[i] * x[i]).sum::<f64>();
        let next = if row + 1 < k { w[row + 1] } else { w[row] };
        x = &sd.a * &x + &bd * (0.5 * (w[row] + next));
    }
    Ok(out)
}

/// Numerator by least squares on the basis for the given denominator; returns `(b, residual)`.
fn numerator(
    basis: &DMatrix<f64>,
    n: usize,
    nz: usize,
    y: &DVector<f64>,
) -> (DVector<f64>, DVector<f64>) {
    let cols: Vec<usize> = (0..=nz).map(|i| if i < n { i } else { n }).collect();
    let x = DMatrix::from_fn(basis.nrows(), cols.len(), |r, c| basis[(r, cols[c])]);
    let b = least_squares(&x, y).unwrap_or_else(|| DVector::zeros(cols.len()));
    let r = y - &x * &b;
    (b, r)
}

/// Least-squares solution of `x b = y` for a tall `x` of few columns: Householder QR of the
/// column-scaled `x` (a few hundred times cheaper than the SVD on the output-error fit's
/// 900 x 4 bases, where it is called thousands of times per channel), and the SVD with a
/// relative cut-off of 1e-14 when `R` is numerically singular (at most 1000 SVD sweeps: on a
/// non-finite matrix nalgebra's unbounded SVD never returns). None when neither solves or the
/// data are not finite (a trial denominator whose basis overflows).
fn least_squares(x: &DMatrix<f64>, y: &DVector<f64>) -> Option<DVector<f64>> {
    if !(x.iter().all(|v| v.is_finite()) && y.iter().all(|v| v.is_finite())) {
        return None;
    }
    let nc = x.ncols();
    let scale: Vec<f64> = (0..nc)
        .map(|c| {
            let n = x.column(c).norm();
            if n > 0.0 {
                1.0 / n
            } else {
                1.0
            }
        })
        .collect();
    let xs = DMatrix::from_fn(x.nrows(), nc, |r, c| x[(r, c)] * scale[c]);
    let qr = xs.clone().qr();
    let rr = qr.r();
    let dmax = (0..nc).map(|i| rr[(i, i)].abs()).fold(0.0, f64::max);
    let regular = dmax > 0.0 && (0..nc).all(|i| rr[(i, i)].abs() > 1e-12 * dmax);
    let bs = if regular {
        let qty = qr.q().tr_mul(y);
        rr.solve_upper_triangular(&qty)?
    } else {
        xs.try_svd(true, true, f64::EPSILON, 1000)?
            .solve(y, 1e-14)
            .ok()?
    };
    Some(DVector::from_fn(nc, |c, _| bs[c] * scale[c]))
}

fn is_hurwitz(den: &[f64]) -> bool {
    den.iter().all(|v| v.is_finite()) && roots(den).iter().all(|p| p.re < 0.0)
}

/// SRIVC from `den0`; returns the last stable denominator.
fn srivc(
    den0: &[f64],
    nz: usize,
    dtau: f64,
    y: &DVector<f64>,
    iters: usize,
) -> Result<Vec<f64>, IdentError> {
    let n = den0.len();
    let k = y.len();
    let mut den = den0.to_vec();
    for _ in 0..iters {
        let ub = step_basis(&den, dtau, k)?;
        let (b, _) = numerator(&ub, n, nz, y);
        let cols: Vec<usize> = (0..=nz).map(|i| if i < n { i } else { n }).collect();
        let xhat: Vec<f64> = (0..k)
            .map(|r| {
                cols.iter()
                    .zip(b.iter())
                    .map(|(&c, bi)| ub[(r, c)] * bi)
                    .sum()
            })
            .collect();
        let yf = svf(&den, dtau, y.as_slice())?;
        let xf = svf(&den, dtau, &xhat)?;
        // Filtered step input derivatives: u_f^(i) = ub column i (the unit step filtered by 1/A).
        let np = n + nz + 1;
        let mut zphi = DMatrix::zeros(np, np);
        let mut zy = DVector::zeros(np);
        let mut phi = DVector::zeros(np);
        let mut zeta = DVector::zeros(np);
        for r in 0..k {
            for i in 0..n {
                phi[i] = -yf[(r, i)];
                zeta[i] = -xf[(r, i)];
            }
            for (c, &col) in cols.iter().enumerate() {
                phi[n + c] = ub[(r, col)];
                zeta[n + c] = ub[(r, col)];
            }
            zphi += &zeta * phi.transpose();
            zy += &zeta * yf[(r, n)];
        }
        let Some(theta) = zphi.lu().solve(&zy) else {
            break;
        };
        let new: Vec<f64> = theta.iter().take(n).copied().collect();
        if !is_hurwitz(&new) {
            break;
        }
        let change = new
            .iter()
            .zip(&den)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        let size = new.iter().map(|a| a * a).sum::<f64>().sqrt();
        den = new;
        if change <= 1e-12 * size.max(1e-300) {
            break;
        }
    }
    Ok(den)
}

/// Levenberg-Marquardt on the pole parameters `q` of the output error (numerator eliminated by
/// least squares); returns `(q, cost, iterations)`.
fn refine(
    mut q: Vec<f64>,
    n: usize,
    nz: usize,
    dtau: f64,
    y: &DVector<f64>,
    max_iterations: usize,
    (min_decay, max_speed): (f64, f64),
) -> Result<(Vec<f64>, f64, usize), IdentError> {
    let k = y.len();
    let ynorm = y.norm();
    let eval = |q: &[f64]| -> Result<DVector<f64>, IdentError> {
        let den = den_from_params(q, n);
        let basis = step_basis(&den, dtau, k)?;
        Ok(numerator(&basis, n, nz, y).1)
    };
    project_poles(&mut q, n, min_decay, max_speed);
    let mut r = eval(&q)?;
    let mut cost = r.norm_squared();
    let mut lambda = 1e-3;
    let mut it = 0;
    while it < max_iterations && cost > 1e-30 * ynorm * ynorm {
        it += 1;
        let mut jac = DMatrix::zeros(k, n);
        for c in 0..n {
            let h = 1e-7 * (1.0 + q[c].abs());
            let mut qp = q.clone();
            qp[c] += h;
            jac.set_column(c, &((eval(&qp)? - &r) / h));
        }
        let jtj = jac.transpose() * &jac;
        let g = jac.transpose() * &r;
        let mut improved = false;
        for _ in 0..12 {
            let mut m = jtj.clone();
            for i in 0..n {
                m[(i, i)] += lambda * jtj[(i, i)].max(1e-12);
            }
            let Some(step) = m.lu().solve(&(-&g)) else {
                lambda *= 10.0;
                continue;
            };
            let mut qn: Vec<f64> = q
                .iter()
                .zip(step.iter())
                .map(|(a, b)| (a + b).clamp(-40.0, 40.0))
                .collect();
            project_poles(&mut qn, n, min_decay, max_speed);
            let rn = eval(&qn)?;
            let cn = rn.norm_squared();
            if cn.is_finite() && cn < cost {
                let rel = (cost - cn) / cost;
                q = qn;
                r = rn;
                cost = cn;
                lambda = (lambda / 3.0).max(1e-12);
                improved = rel > 1e-14;
                break;
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
    }
    Ok((q, cost, it))
}

/// Fit one channel: the unit-step response `y_unit` (output per input unit) sampled at `dt_s`.
pub fn tfest_channel(
    y_unit: &[f64],
    dt_s: f64,
    opts: &TfestOptions,
) -> Result<ChannelTf, IdentError> {
    let (n, nz) = (opts.poles, opts.zeros);
    if n == 0 || nz > n {
        return Err(IdentError::Option {
            name: "poles/zeros",
            value: format!("{n}/{nz}"),
            limit: "need poles >= 1 and zeros <= poles (a proper model)".into(),
        });
    }
    let k = y_unit.len();
    if k < 2 * (n + nz + 1) + 2 {
        return Err(IdentError::Data(format!(
            "{k} samples are too few for {n} poles and {nz} zeros (need {})",
            2 * (n + nz + 1) + 2
        )));
    }
    let t_scale = (k - 1) as f64 * dt_s / 10.0;
    let dtau = dt_s / t_scale;
    let y = DVector::from_column_slice(y_unit);
    let ynorm = y.norm();
    // slowest decay (1 / scaled time) of a fitted pole: a time constant of 5 records; fastest
    // pole: the Nyquist frequency of the sampling
    let min_decay = 0.02;
    let max_speed = std::f64::consts::PI / dtau;
    // Start: ERA on the step response itself. For k >= 1, y[k] = D + C (I - A)^-1 (I - A^k) B
    // is the Markov sequence of an (n + 1)-state system with the poles of A and one at z = 1;
    // realizing it (rather than the noise-amplifying step differences) and dropping the pole
    // nearest z = 1 gives the start poles.
    let markov: Vec<DMatrix<f64>> = (0..k).map(|i| DMatrix::from_element(1, 1, y[i])).collect();
    let start_poles: Vec<Complex<f64>> = if ynorm > 0.0 {
        let opts = EraOptions {
            order: EraOrder::Fixed(n + 1),
            rows: None,
            cols: None,
        };
        match era(&markov, dtau, &opts).and_then(|e| Ok(e.sys.poles()?)) {
            Ok(mut z) => {
                if let Some(i1) = (0..z.len())
                    .min_by(|&a, &b| (z[a] - 1.0).norm().total_cmp(&(z[b] - 1.0).norm()))
                {
                    z.remove(i1);
                }
                z.iter()
                    .map(|z| {
                        let z = if z.norm() < 1e-8 {
                            Complex::new(1e-8, 0.0)
                        } else {
                            *z
                        };
                        z.ln() / dtau
                    })
                    .collect()
            }
            Err(_) => Vec::new(),
        }
    } else {
        Vec::new()
    };
    let q0 = params_from_poles(&start_poles, n, min_decay);
    let den0 = den_from_params(&q0, n);
    if ynorm == 0.0 {
        return Ok(ChannelTf {
            t_scale_s: t_scale,
            den_tau: den0,
            num_tau: vec![0.0; nz + 1],
            cost: 0.0,
            iterations: 0,
        });
    }
    let den1 = srivc(&den0, nz, dtau, &y, opts.srivc_iterations)?;
    // Refine from the SRIVC estimate and, as a second start, from the ERA poles; keep the
    // lower output-error cost (the SRIVC estimate is biased by noise and can sit in another
    // basin of the output-error cost).
    let mut best: Option<(Vec<f64>, f64, usize)> = None;
    for q0 in [params_from_poles(&roots(&den1), n, min_decay), q0] {
        let cand = refine(
            q0,
            n,
            nz,
            dtau,
            &y,
            opts.max_iterations,
            (min_decay, max_speed),
        )?;
        if best.as_ref().is_none_or(|b| cand.1 < b.1) {
            best = Some(cand);
        }
    }
    let Some((q, _, it)) = best else {
        return Err(IdentError::Numerical("tfest: no start".into()));
    };
    let den = den_from_params(&q, n);
    let basis = step_basis(&den, dtau, k)?;
    let (b, r) = numerator(&basis, n, nz, &y);
    if !b.iter().all(|v| v.is_finite()) {
        return Err(IdentError::Numerical(
            "tfest: the numerator fit is not finite".into(),
        ));
    }
    Ok(ChannelTf {
        t_scale_s: t_scale,
        den_tau: den,
        num_tau: b.iter().copied().collect(),
        cost: r.norm_squared(),
        iterations: it,
    })
}

/// Fit every channel of `data` and assemble the block-diagonal MIMO model
/// (`p m n_p` states; 144 for the 6 x 6 HHC plant with 4 poles per channel).
pub fn tfest(data: &StepData, opts: &TfestOptions) -> Result<Tfest, IdentError> {
    data.validate(2 * (opts.poles + opts.zeros + 1) + 2)?;
    let (p, m, n) = (data.noutputs(), data.ninputs(), opts.poles);
    let jobs: Vec<(usize, usize)> = (0..m).flat_map(|j| (0..p).map(move |i| (j, i))).collect();
    let channels: Vec<ChannelTf> = {
        use rayon::prelude::*;
        jobs.par_iter()
            .map(|&(j, i)| {
                let y: Vec<f64> = data.y[j]
                    .column(i)
                    .iter()
                    .map(|v| v / data.amplitude[j])
                    .collect();
                tfest_channel(&y, data.dt_s, opts).map_err(|e| {
                    IdentError::Numerical(format!("channel input {j} output {i}: {e}"))
                })
            })
            .collect::<Result<_, _>>()?
    };
    let ns = p * m * n;
    let mut a = DMatrix::zeros(ns, ns);
    let mut b = DMatrix::zeros(ns, m);
    let mut c = DMatrix::zeros(p, ns);
    let mut d = DMatrix::zeros(p, m);
    for (idx, &(j, i)) in jobs.iter().enumerate() {
        let (ac, bc, cc, dc) = channels[idx].realize();
        let o = idx * n;
        a.view_mut((o, o), (n, n)).copy_from(&ac);
        b.view_mut((o, j), (n, 1)).copy_from(&bc);
        c.view_mut((i, o), (1, n)).copy_from(&cc);
        d[(i, j)] = dc;
    }
    Ok(Tfest {
        sys: StateSpace::new(a, b, c, d, None)?,
        channels,
    })
}

#[cfg(test)]
#[path = "tfest_tests.rs"]
mod tests;
