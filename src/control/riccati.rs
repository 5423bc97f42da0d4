//! Algebraic Riccati equations: the stabilising solution.
//!
//! - [`care`]: `A'X + XA - (XB + S) R^-1 (B'X + S') + Q = 0`, `R > 0`; gain
//!   `K = R^-1 (B'X + S')`, closed loop `A - B K` with `Re(lambda) < 0`.
//!   Method: the cross term is eliminated (`F = A - B R^-1 S'`, `Qs = Q - S R^-1 S'`,
//!   `G = B R^-1 B'`); `X = rho Xs` with `rho = sqrt(||Qs|| / ||G||)` balances the Hamiltonian
//!   `H = [[F, -rho G], [-Qs / rho, -F']]`; `W = sign(H)` by scaled Newton
//!   ([`super::matrix_sign`]); `Xs` solves `[W12; W22 + I] Xs = -[W11 + I; W21]` in the least
//!   squares sense (QR) (Roberts 1971; Byers 1987; Gardiner & Laub, Int. J. Control 44, 1986);
//!   then Newton-Kleinman steps `(F - G X)' D + D (F - G X) + Res(X) = 0`, `X += D`, kept while the
//!   residual falls (Kleinman 1968; Benner & Byers, IEEE TAC 43, 1998).
//! - [`dare`]: `A'XA - X - (A'XB + S)(R + B'XB)^-1 (B'XA + S') + Q = 0`; gain
//!   `K = (R + B'XB)^-1 (B'XA + S')`, closed loop `|z| < 1`.
//!   Method: SDA, `A1 = A0 W^-1 A0`, `G1 = G0 + A0 W^-1 G0 A0'`, `H1 = H0 + A0' H0 W^-1 A0`,
//!   `W = I + G0 H0`, `H -> X` quadratically (Chu, Fan, Lin, Linear Algebra Appl. 396, 2005), then
//!   Hewer's Newton steps `Ac' D Ac - D + Res(X) = 0` (IEEE TAC 16, 1971). A singular positive
//!   semidefinite `R` is regularised to `R + delta I` for the doubling start and the exact
//!   equation is then solved by Hewer's iteration, which needs only `R + B'XB` nonsingular.
//!
//! Failure is an error, never a wrong `X`: `R` singular/indefinite for `care`, an eigenvalue of
//! the Hamiltonian on the imaginary axis (symplectic pencil on the unit circle), a system that is
//! not stabilisable/detectable, or a closed loop that is not strictly stable.

use super::{
    check_finite, check_shape, check_square, check_symmetric, eigenvalues, lyapunov, sign, sym,
    ControlError,
};
use nalgebra::{Complex, DMatrix};

/// `(X, closed-loop eigenvalues, K)` in MATLAB order.
pub type RiccatiResult = (DMatrix<f64>, Vec<Complex<f64>>, DMatrix<f64>);

/// Checked problem data.
struct Problem {
    n: usize,
    m: usize,
    s: DMatrix<f64>,
}

fn validate(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
) -> Result<Problem, ControlError> {
    let n = check_square("A", a)?;
    check_shape("B", b, n, b.ncols())?;
    let m = b.ncols();
    check_shape("Q", q, n, n)?;
    check_shape("R", r, m, m)?;
    for (name, x) in [("A", a), ("B", b), ("Q", q), ("R", r)] {
        check_finite(name, x)?;
    }
    check_symmetric("Q", q)?;
    check_symmetric("R", r)?;
    let s = match s {
        Some(s) => {
            check_shape("S", s, n, m)?;
            check_finite("S", s)?;
            s.clone()
        }
        None => DMatrix::zeros(n, m),
    };
    Ok(Problem { n, m, s })
}

/// Extreme eigenvalues of a symmetric matrix (min, max).
fn sym_eig_range(m: &DMatrix<f64>) -> (f64, f64) {
    if m.nrows() == 0 {
        return (1.0, 1.0);
    }
    let e = sym(m).symmetric_eigenvalues();
    let lo = e.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = e.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo, hi)
}

/// `R^-1 M` for positive definite `R` (checked by the caller).
fn r_solve(r: &DMatrix<f64>, m: &DMatrix<f64>) -> Result<DMatrix<f64>, ControlError> {
    let ch = sym(r)
        .cholesky()
        .ok_or_else(|| ControlError::SingularR("R is not positive definite".into()))?;
    Ok(ch.solve(m))
}

/// Residual of the CARE (`discrete = false`) or DARE (`true`) with cross term `S` (zero if `None`).
pub fn riccati_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
    x: &DMatrix<f64>,
    discrete: bool,
) -> Result<DMatrix<f64>, ControlError> {
    let s = match s {
        Some(s) => s.clone(),
        None => DMatrix::zeros(a.nrows(), b.ncols()),
    };
    if discrete {
        let rr = r + b.transpose() * x * b;
        let t = a.transpose() * x * b + &s;
        let k = rr
            .lu()
            .solve(&t.transpose())
            .ok_or_else(|| ControlError::SingularR("R + B'XB is singular".into()))?;
        Ok(a.transpose() * x * a - x - t * k + q)
    } else {
        let t = x * b + &s;
        let k = r
            .clone()
            .lu()
            .solve(&t.transpose())
            .ok_or_else(|| ControlError::SingularR("R is singular".into()))?;
        Ok(a.transpose() * x + x * a - t * k + q)
    }
}

fn rel_res(res: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
    res.norm() / x.norm().max(1.0)
}

/// Largest residual accepted as a solution (beyond it the problem is too ill-conditioned for
/// the computed `X` to be trusted).
const ACCEPT_RES: f64 = 1e-8;

/// `R^-1 B'`, `R^-1 S'` and the problem without cross term: `F = A - B R^-1 S'`,
/// `G = B R^-1 B'`, `Qs = Q - S R^-1 S'`.
struct Reduced {
    rinv_bt: DMatrix<f64>,
    rinv_st: DMatrix<f64>,
    f: DMatrix<f64>,
    g: DMatrix<f64>,
    qs: DMatrix<f64>,
}

fn reduce(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: &DMatrix<f64>,
) -> Result<Reduced, ControlError> {
    let rinv_bt = r_solve(r, &b.transpose())?;
    let rinv_st = r_solve(r, &s.transpose())?;
    let f = a - b * &rinv_st;
    let g = sym(&(b * &rinv_bt));
    let qs = sym(&(q - s * &rinv_st));
    Ok(Reduced {
        rinv_bt,
        rinv_st,
        f,
        g,
        qs,
    })
}

/// Newton refinement of the Riccati solution `x` (residual `res`): at most `max_steps` steps
/// `x + d`, `d = step(x, res)` (`None` ends it), each kept only while it lowers the relative
/// residual; it stops at rounding level (`4 eps n`) or, unless `persist`, once a step gains less
/// than a factor 1.5. `residual(x)` is `None` where it cannot be evaluated (that ends it too).
/// Returns the refined `x` and its relative residual.
fn newton(
    mut x: DMatrix<f64>,
    mut res: DMatrix<f64>,
    max_steps: usize,
    persist: bool,
    mut step: impl FnMut(&DMatrix<f64>, &DMatrix<f64>) -> Result<Option<DMatrix<f64>>, ControlError>,
    residual: impl Fn(&DMatrix<f64>) -> Option<DMatrix<f64>>,
) -> Result<(DMatrix<f64>, f64), ControlError> {
    let n = x.nrows();
    let mut rn = rel_res(&res, &x);
    for _ in 0..max_steps {
        if rn <= 4.0 * f64::EPSILON * (n as f64) {
            break;
        }
        let Some(d) = step(&x, &res)? else {
            break;
        };
        let xn = sym(&(&x + d));
        let Some(resn) = residual(&xn) else {
            break;
        };
        let rnn = rel_res(&resn, &xn);
        if !(rnn < rn) {
            break;
        }
        let gain = rn / rnn;
        x = xn;
        res = resn;
        rn = rnn;
        if gain < 1.5 && !persist {
            break;
        }
    }
    Ok((x, rn))
}

/// The error for a solution whose relative residual `rr` exceeds [`ACCEPT_RES`].
fn ill_conditioned(rr: f64) -> ControlError {
    ControlError::NoStabilizingSolution(format!(
        "residual ||res||_F / max(1, ||X||_F) = {rr:.3e} > {ACCEPT_RES:.0e}: the problem is \
         too ill-conditioned for a trustworthy solution"
    ))
}

/// Continuous algebraic Riccati equation (MATLAB `[X, L, G] = care(A, B, Q, R, S)`).
///
/// Returns `(X, closed-loop eigenvalues of A - B K, K = R^-1 (B'X + S'))`.
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
) -> Result<RiccatiResult, ControlError> {
    let p = validate(a, b, q, r, s)?;
    let (n, m) = (p.n, p.m);
    if m > 0 {
        let (lo, hi) = sym_eig_range(r);
        if lo <= (m as f64) * f64::EPSILON * hi.abs().max(f64::MIN_POSITIVE) || hi <= 0.0 {
            return Err(ControlError::SingularR(format!(
                "care: R must be positive definite; its eigenvalues span [{lo:.3e}, {hi:.3e}] \
                 (singular or indefinite R has no care solution; use the descriptor/dare form)"
            )));
        }
    }
    if n == 0 {
        return Ok((DMatrix::zeros(0, 0), Vec::new(), DMatrix::zeros(m, 0)));
    }
    let Reduced {
        rinv_bt,
        rinv_st,
        f,
        g,
        qs,
    } = reduce(a, b, q, r, &p.s)?;
    let (gn, qn) = (g.norm(), qs.norm());
    let rho = if gn > 0.0 && qn > 0.0 {
        (qn / gn).sqrt()
    } else {
        1.0
    };
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(&f);
    h.view_mut((0, n), (n, n)).copy_from(&(-&g * rho));
    h.view_mut((n, 0), (n, n)).copy_from(&(-&qs / rho));
    h.view_mut((n, n), (n, n)).copy_from(&(-f.transpose()));
    let w = sign::matrix_sign(&h).map_err(|e| {
        ControlError::NoStabilizingSolution(format!(
            "the Hamiltonian matrix has eigenvalues on or near the imaginary axis ({e})"
        ))
    })?;
    // [W12; W22 + I] Xs = -[W11 + I; W21]
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&w.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(w.view((n, n), (n, n)) + DMatrix::identity(n, n)));
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(w.view((0, 0), (n, n)) + DMatrix::identity(n, n))));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-w.view((n, 0), (n, n))));
    let qr = lhs.qr();
    let rdiag: Vec<f64> = qr.r().diagonal().iter().map(|v| v.abs()).collect();
    let (dmin, dmax) = rdiag.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
        (lo.min(v), hi.max(v))
    });
    if !(dmin > 1e-12 * dmax) {
        return Err(ControlError::NoStabilizingSolution(
            "the stable invariant subspace of the Hamiltonian is not the graph of a matrix \
             (system not stabilizable or not detectable)"
                .into(),
        ));
    }
    let mut qtb = rhs;
    qr.q_tr_mul(&mut qtb);
    let rtop = qr.r();
    let xs = rtop
        .solve_upper_triangular(&qtb.rows(0, n).clone_owned())
        .ok_or_else(|| ControlError::NoStabilizingSolution("singular subspace basis".into()))?;
    let x = sym(&(xs * rho));
    if !x.iter().all(|v| v.is_finite()) {
        return Err(ControlError::NoStabilizingSolution(
            "the Riccati solution is not finite".into(),
        ));
    }
    // Newton-Kleinman refinement on F'X + XF - XGX + Qs = 0.
    let res_of = |x: &DMatrix<f64>| -> DMatrix<f64> {
        sym(&(f.transpose() * x + x * &f - x * &g * x + &qs))
    };
    let res = res_of(&x);
    let (x, _) = newton(
        x,
        res,
        8,
        false,
        |x, res| Ok(lyapunov::lyap(&(&f - &g * x).transpose(), res).ok()),
        |xn| Some(res_of(xn)),
    )?;
    let k = &rinv_bt * &x + &rinv_st;
    let acl = a - b * &k;
    let eig = eigenvalues(&acl)?;
    let anorm = a.norm().max(1.0);
    if let Some(z) = eig.iter().find(|z| z.re >= -1e2 * f64::EPSILON * anorm) {
        return Err(ControlError::NoStabilizingSolution(format!(
            "closed-loop eigenvalue {:.6e}{:+.6e}i is not in the open left half plane \
             (not stabilizable/detectable, or Hamiltonian eigenvalues on the imaginary axis)",
            z.re, z.im
        )));
    }
    let full = riccati_residual(a, b, q, r, Some(&p.s), &x, false)?;
    let rr = rel_res(&full, &x);
    // Rounding level of the residual evaluation itself (it carries R^-1).
    let xb = &x * b + &p.s;
    let rinv_norm = 1.0 / sym_eig_range(r).0;
    let floor = f64::EPSILON
        * (2.0 * a.norm() * x.norm() + xb.norm_squared() * rinv_norm + q.norm())
        / x.norm().max(1.0);
    if !(rr <= ACCEPT_RES.max(1e3 * floor)) {
        return Err(ill_conditioned(rr));
    }
    Ok((x, eig, k))
}

/// SDA for `X = Qs + F' X (I + G X)^-1 F`.
fn sda(
    f: &DMatrix<f64>,
    g: &DMatrix<f64>,
    qs: &DMatrix<f64>,
) -> Result<DMatrix<f64>, ControlError> {
    let n = f.nrows();
    let id = DMatrix::<f64>::identity(n, n);
    let (mut ak, mut gk, mut hk) = (f.clone(), g.clone(), qs.clone());
    for _ in 0..50 {
        let w = &id + &gk * &hk;
        let lu = w.lu();
        let v1 = lu.solve(&ak).ok_or_else(|| {
            ControlError::NoStabilizingSolution(
                "doubling step I + G H is singular (no stabilizing solution)".into(),
            )
        })?;
        let v2 = lu.solve(&gk).ok_or_else(|| {
            ControlError::NoStabilizingSolution("doubling step I + G H is singular".into())
        })?;
        let hn = sym(&(&hk + ak.transpose() * &hk * &v1));
        let gn = sym(&(&gk + &ak * v2 * ak.transpose()));
        let an = &ak * v1;
        if !(hn.iter().all(|v| v.is_finite()) && gn.iter().all(|v| v.is_finite())) {
            return Err(ControlError::NoStabilizingSolution(
                "doubling iteration diverged (system not stabilizable or not detectable)".into(),
            ));
        }
        let change = (&hn - &hk).norm();
        let scale = hn.norm().max(f64::MIN_POSITIVE);
        hk = hn;
        gk = gn;
        ak = an;
        if change <= 1e-15 * scale.max(1.0) * (n as f64).sqrt() || ak.norm() <= 1e-300 {
            return Ok(hk);
        }
    }
    Err(ControlError::NoStabilizingSolution(
        "doubling did not converge in 50 steps (symplectic pencil has eigenvalues on the unit \
         circle, or the system is not stabilizable/detectable)"
            .into(),
    ))
}

/// Discrete algebraic Riccati equation (MATLAB `[X, L, G] = dare(A, B, Q, R, S)`).
///
/// Returns `(X, closed-loop eigenvalues of A - B K, K = (R + B'XB)^-1 (B'XA + S'))`.
pub fn dare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
) -> Result<RiccatiResult, ControlError> {
    let p = validate(a, b, q, r, s)?;
    let (n, m) = (p.n, p.m);
    if n == 0 {
        return Ok((DMatrix::zeros(0, 0), Vec::new(), DMatrix::zeros(m, 0)));
    }
    let (lo, hi) = sym_eig_range(r);
    let rscale = hi.abs().max(f64::MIN_POSITIVE);
    if lo < -1e2 * f64::EPSILON * rscale * m as f64 {
        return Err(ControlError::SingularR(format!(
            "dare: R must be positive semidefinite; its smallest eigenvalue is {lo:.3e}"
        )));
    }
    let singular_r = m > 0 && lo <= (m as f64) * 1e2 * f64::EPSILON * rscale;
    // Regularised R for the doubling start when R is singular.
    let r0 = if singular_r {
        let scale = (b.transpose() * b).norm().max(hi).max(1.0);
        r + DMatrix::identity(m, m) * (f64::EPSILON.sqrt() * scale)
    } else {
        r.clone()
    };
    let Reduced { f, g, qs, .. } = reduce(a, b, q, &r0, &p.s)?;
    let x = sda(&f, &g, &qs)?;
    // Hewer's Newton iteration on the exact equation.
    let gain_of = |x: &DMatrix<f64>| -> Result<DMatrix<f64>, ControlError> {
        let rr = r + b.transpose() * x * b;
        let t = b.transpose() * x * a + p.s.transpose();
        let ev = sym(&rr).symmetric_eigenvalues();
        let amin = ev.iter().map(|v| v.abs()).fold(f64::INFINITY, f64::min);
        let amax = ev.iter().map(|v| v.abs()).fold(0.0, f64::max);
        if m > 0 && amin <= 1e2 * f64::EPSILON * amax {
            return Err(ControlError::SingularR(
                "dare: R + B'XB is singular (no stabilizing solution with this R)".into(),
            ));
        }
        sym(&rr)
            .lu()
            .solve(&t)
            .ok_or_else(|| ControlError::SingularR("dare: R + B'XB is singular".into()))
    };
    let res = sym(&riccati_residual(a, b, q, r, Some(&p.s), &x, true)?);
    let max_newton = if singular_r { 40 } else { 8 };
    let (x, rn) = newton(
        x,
        res,
        max_newton,
        singular_r,
        |x, res| {
            let ac = a - b * &gain_of(x)?;
            Ok(lyapunov::dlyap(&ac.transpose(), res).ok())
        },
        |xn| {
            riccati_residual(a, b, q, r, Some(&p.s), xn, true)
                .ok()
                .map(|rs| sym(&rs))
        },
    )?;
    let k = gain_of(&x)?;
    let acl = a - b * &k;
    let eig = eigenvalues(&acl)?;
    if let Some(z) = eig.iter().find(|z| z.norm() >= 1.0 - 1e2 * f64::EPSILON) {
        return Err(ControlError::NoStabilizingSolution(format!(
            "closed-loop eigenvalue {:.6e}{:+.6e}i (|z| = {:.6}) is not inside the unit circle",
            z.re,
            z.im,
            z.norm()
        )));
    }
    if !(rn <= ACCEPT_RES) {
        return Err(ill_conditioned(rn));
    }
    Ok((x, eig, k))
}
