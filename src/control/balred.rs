//! Hankel singular values and balanced model reduction.
//!
//! - [`stable_unstable_split`]: `G = G_s + G_u` with the spectral projector
//!   `P_s = (I - sign(A + alpha I)) / 2` (discrete: `sign` of the Cayley transform
//!   `(A' + I)^-1 (A' - I)`, `A' = A / (1 - alpha)`), `alpha = 1e-8`: modes with `Re < -alpha`
//!   (`|z| < 1 - alpha`) are stable, the rest (imaginary axis included) go to `G_u`. The ranges of
//!   `P_s` and `I - P_s` (orthonormal bases from SVDs) block-diagonalise `A` (Roberts 1980;
//!   the role of SLICOT TB01KD).
//! - [`hsvd`]: `sigma = svd(Ro Rc')` with `Wc = Rc' Rc`, `Wo = Ro' Ro` from Hammarling's method
//!   (square-root method: Laub, Heath, Paige, Ward, IEEE TAC 32, 1987). Unstable modes are
//!   reported as `inf`, first, as MATLAB `hsvd` does.
//! - [`balred`] `Truncate`: square-root balanced truncation (Tombs & Postlethwaite, Int. J.
//!   Control 46, 1987): `Tr = Rc' V_r S_r^-1/2`, `Tl = Ro' U_r S_r^-1/2`,
//!   `(Tl' A Tr, Tl' B, C Tr, D)`.
//!   `MatchDc`: singular perturbation of the minimal balanced realisation (Liu & Anderson, Int. J.
//!   Control 50, 1989): `A11 - A12 A22^-1 A21`, ... (discrete: `A11 + A12 (I - A22)^-1 A21`, ...),
//!   which keeps `G(0)` (`G(1)`) exactly.
//!   Both obey `sigma_(r+1) <= ||G - G_r||_inf <= 2 sum_(i > r) sigma_i` (Enns 1984; Glover,
//!   Int. J. Control 39, 1984; the sum over all discarded values, a valid upper bound also with
//!   repeated values). The unstable part is kept whole and added back (MATLAB `balred`, SLICOT
//!   AB09MD/AB09ND).

use super::{lyapunov::GramKind, ControlError, StateSpace};
use nalgebra::DMatrix;

/// Stability margin `alpha` of the stable/unstable split.
pub const SPLIT_MARGIN: f64 = 1e-8;

/// A model split as `G = stable + unstable` (`D` is in `stable`).
#[derive(Debug, Clone)]
pub struct Split {
    /// Strictly stable part (with the feedthrough `D`).
    pub stable: StateSpace,
    /// Part with the remaining modes (`D = 0`).
    pub unstable: StateSpace,
}

/// Reduction method of [`balred`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BalredMethod {
    /// Balanced truncation (matches at infinite frequency).
    Truncate,
    /// Singular perturbation approximation (matches the DC gain).
    MatchDc,
}

/// Result of [`balred`].
#[derive(Debug, Clone)]
pub struct Reduced {
    /// Reduced model (stable part reduced, unstable part added back).
    pub sys: StateSpace,
    /// Hankel singular values of the original model (`inf` for unstable modes, first).
    pub hsv: Vec<f64>,
    /// A-priori bound `2 sum(discarded HSVs)` on `||G - G_r||_inf`.
    pub bound: f64,
}

fn is_stable_mode(z: nalgebra::Complex<f64>, discrete: bool) -> bool {
    if discrete {
        z.norm() < 1.0 - SPLIT_MARGIN
    } else {
        z.re < -SPLIT_MARGIN
    }
}

/// The SVD of `m` with a bounded number of sweeps: a non-finite entry or no convergence is an
/// error naming `what` (nalgebra's plain `svd` iterates without limit and never returns on some
/// overflowed inputs).
fn bounded_svd(
    m: DMatrix<f64>,
    what: &str,
    u: bool,
    v: bool,
) -> Result<nalgebra::SVD<f64, nalgebra::Dyn, nalgebra::Dyn>, ControlError> {
    super::check_finite(what, &m)?;
    let sweeps = 1000 * m.nrows().max(m.ncols()).max(10);
    nalgebra::SVD::try_new(m, u, v, f64::EPSILON, sweeps).ok_or_else(|| {
        ControlError::NoConvergence(format!("{what}: SVD not converged in {sweeps} sweeps"))
    })
}

fn sub(m: &DMatrix<f64>, r0: usize, c0: usize, nr: usize, nc: usize) -> DMatrix<f64> {
    m.view((r0, c0), (nr, nc)).clone_owned()
}

/// Split `sys` into a strictly stable and an unstable (incl. marginal) part.
pub fn stable_unstable_split(sys: &StateSpace) -> Result<Split, ControlError> {
    let n = sys.nstates();
    let disc = sys.is_discrete();
    let eig = sys.poles()?;
    let ns = eig.iter().filter(|z| is_stable_mode(**z, disc)).count();
    let empty = |dt| StateSpace {
        a: DMatrix::zeros(0, 0),
        b: DMatrix::zeros(0, sys.ninputs()),
        c: DMatrix::zeros(sys.noutputs(), 0),
        d: DMatrix::zeros(sys.noutputs(), sys.ninputs()),
        dt,
    };
    if ns == n {
        return Ok(Split {
            stable: sys.clone(),
            unstable: empty(sys.dt),
        });
    }
    if ns == 0 {
        let mut u = sys.clone();
        u.d = DMatrix::zeros(sys.noutputs(), sys.ninputs());
        let mut s = empty(sys.dt);
        s.d = sys.d.clone();
        return Ok(Split {
            stable: s,
            unstable: u,
        });
    }
    let id = DMatrix::<f64>::identity(n, n);
    let m = if disc {
        let ap = &sys.a / (1.0 - SPLIT_MARGIN);
        (&ap + &id)
            .lu()
            .solve(&(&ap - &id))
            .ok_or_else(|| ControlError::Singular("split: A has an eigenvalue at -1".into()))?
    } else {
        &sys.a + &id * SPLIT_MARGIN
    };
    let z = super::matrix_sign(&m)?;
    let ps = (&id - &z) * 0.5;
    let pu = (&id + &z) * 0.5;
    let basis = |p: &DMatrix<f64>, k: usize| -> Result<DMatrix<f64>, ControlError> {
        let svd = bounded_svd(p.clone(), "split: spectral projector", true, false)?;
        let sv = &svd.singular_values;
        if sv[k - 1] < 0.5 || (k < n && sv[k] > 1e-6 * sv[0]) {
            return Err(ControlError::Singular(format!(
                "split: spectral projector has the wrong rank (expected {k}; singular values \
                 {:.3e} / {:.3e}): modes too close to the stability boundary",
                sv[k - 1],
                if k < n { sv[k] } else { 0.0 }
            )));
        }
        Ok(svd.u.unwrap().columns(0, k).clone_owned())
    };
    let vs = basis(&ps, ns)?;
    let vu = basis(&pu, n - ns)?;
    let mut t = DMatrix::zeros(n, n);
    t.view_mut((0, 0), (n, ns)).copy_from(&vs);
    t.view_mut((0, ns), (n, n - ns)).copy_from(&vu);
    let lu = t.clone().lu();
    let at = lu
        .solve(&(&sys.a * &t))
        .ok_or_else(|| ControlError::Singular("split: singular transformation".into()))?;
    let bt = lu
        .solve(&sys.b)
        .ok_or_else(|| ControlError::Singular("split: singular transformation".into()))?;
    let ct = &sys.c * &t;
    let nu = n - ns;
    let (m_in, p_out) = (sys.ninputs(), sys.noutputs());
    Ok(Split {
        stable: StateSpace {
            a: sub(&at, 0, 0, ns, ns),
            b: sub(&bt, 0, 0, ns, m_in),
            c: sub(&ct, 0, 0, p_out, ns),
            d: sys.d.clone(),
            dt: sys.dt,
        },
        unstable: StateSpace {
            a: sub(&at, ns, ns, nu, nu),
            b: sub(&bt, ns, 0, nu, m_in),
            c: sub(&ct, 0, ns, p_out, nu),
            d: DMatrix::zeros(p_out, m_in),
            dt: sys.dt,
        },
    })
}

/// Square-root data of a stable model: Gramian factors and the SVD of `Ro Rc'`.
struct SqrtBalance {
    rc: DMatrix<f64>,
    ro: DMatrix<f64>,
    u: DMatrix<f64>,
    v: DMatrix<f64>,
    sigma: Vec<f64>,
}

fn sqrt_balance(sys: &StateSpace) -> Result<SqrtBalance, ControlError> {
    let rc = super::gram_factor(sys, GramKind::Controllability)?;
    let ro = super::gram_factor(sys, GramKind::Observability)?;
    let svd = bounded_svd(
        &ro * rc.transpose(),
        "Ro Rc' (Hankel singular values)",
        true,
        true,
    )?;
    let sigma: Vec<f64> = svd.singular_values.iter().copied().collect();
    let u = svd.u.unwrap();
    let v = svd.v_t.unwrap().transpose();
    Ok(SqrtBalance {
        rc,
        ro,
        u,
        v,
        sigma,
    })
}

/// Hankel singular values (MATLAB `hsvd(sys)`): `inf` for each unstable mode, then the HSVs of
/// the stable part in decreasing order.
pub fn hsvd(sys: &StateSpace) -> Result<Vec<f64>, ControlError> {
    let split = stable_unstable_split(sys)?;
    let mut out = vec![f64::INFINITY; split.unstable.nstates()];
    if split.stable.nstates() > 0 {
        out.extend(sqrt_balance(&split.stable)?.sigma);
    }
    Ok(out)
}

/// Balanced realisation of order `r` from the square-root data: `(A, B, C)` transformed.
fn project(
    sys: &StateSpace,
    sb: &SqrtBalance,
    r: usize,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let inv_sqrt: Vec<f64> = sb.sigma[..r].iter().map(|s| 1.0 / s.sqrt()).collect();
    let scale = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(inv_sqrt));
    let tr = sb.rc.transpose() * sb.v.columns(0, r) * &scale;
    let tl = sb.ro.transpose() * sb.u.columns(0, r) * &scale;
    (
        tl.transpose() * &sys.a * &tr,
        tl.transpose() * &sys.b,
        &sys.c * tr,
    )
}

/// Balanced reduction to `order` states (MATLAB `balred(sys, order)` with
/// `StateElimMethod = 'Truncate' | 'MatchDC'`). The unstable part is kept, so `order` must be at
/// least the number of unstable modes. Where the stable part's minimal order is below the
/// requested one, the minimal realisation is returned (fewer states, same transfer function).
pub fn balred(
    sys: &StateSpace,
    order: usize,
    method: BalredMethod,
) -> Result<Reduced, ControlError> {
    let split = stable_unstable_split(sys)?;
    let nu = split.unstable.nstates();
    if order < nu {
        return Err(ControlError::Invalid(format!(
            "balred: order {order} is below the {nu} unstable modes, which are kept"
        )));
    }
    if order > sys.nstates() {
        return Err(ControlError::Invalid(format!(
            "balred: order {order} exceeds the {} states of the model",
            sys.nstates()
        )));
    }
    let st = &split.stable;
    let ns = st.nstates();
    let rs = order - nu;
    let mut hsv = vec![f64::INFINITY; nu];
    let (red, bound) = if ns == 0 || rs >= ns {
        if ns > 0 {
            hsv.extend(sqrt_balance(st)?.sigma);
        }
        (st.clone(), 0.0)
    } else {
        let sb = sqrt_balance(st)?;
        hsv.extend(sb.sigma.iter().copied());
        let s1 = sb.sigma[0];
        let nmin = sb
            .sigma
            .iter()
            .take_while(|&&s| s > (ns as f64) * f64::EPSILON * s1 && s > 0.0)
            .count();
        let bound = 2.0 * sb.sigma[rs..].iter().sum::<f64>();
        let r = rs.min(nmin);
        let red = match method {
            BalredMethod::Truncate => {
                let (a, b, c) = project(st, &sb, r);
                StateSpace {
                    a,
                    b,
                    c,
                    d: st.d.clone(),
                    dt: st.dt,
                }
            }
            BalredMethod::MatchDc => {
                let (a, b, c) = project(st, &sb, nmin);
                spa(&a, &b, &c, &st.d, r, st.dt)?
            }
        };
        (red, bound)
    };
    // Add the unstable part back (parallel connection).
    let u = &split.unstable;
    let (nr, m, p) = (red.nstates(), sys.ninputs(), sys.noutputs());
    let nt = nr + nu;
    let mut a = DMatrix::zeros(nt, nt);
    a.view_mut((0, 0), (nr, nr)).copy_from(&red.a);
    a.view_mut((nr, nr), (nu, nu)).copy_from(&u.a);
    let mut b = DMatrix::zeros(nt, m);
    b.view_mut((0, 0), (nr, m)).copy_from(&red.b);
    b.view_mut((nr, 0), (nu, m)).copy_from(&u.b);
    let mut c = DMatrix::zeros(p, nt);
    c.view_mut((0, 0), (p, nr)).copy_from(&red.c);
    c.view_mut((0, nr), (p, nu)).copy_from(&u.c);
    Ok(Reduced {
        sys: StateSpace {
            a,
            b,
            c,
            d: red.d,
            dt: sys.dt,
        },
        hsv,
        bound,
    })
}

/// Singular perturbation approximation of a balanced realisation, keeping the first `r` states.
fn spa(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
    d: &DMatrix<f64>,
    r: usize,
    dt: Option<f64>,
) -> Result<StateSpace, ControlError> {
    let n = a.nrows();
    let (m, p) = (b.ncols(), c.nrows());
    let k = n - r;
    let a11 = sub(a, 0, 0, r, r);
    let a12 = sub(a, 0, r, r, k);
    let a21 = sub(a, r, 0, k, r);
    let a22 = sub(a, r, r, k, k);
    let b1 = sub(b, 0, 0, r, m);
    let b2 = sub(b, r, 0, k, m);
    let c1 = sub(c, 0, 0, p, r);
    let c2 = sub(c, 0, r, p, k);
    if k == 0 {
        return Ok(StateSpace {
            a: a11,
            b: b1,
            c: c1,
            d: d.clone(),
            dt,
        });
    }
    // Continuous: eliminate x2 from 0 = A21 x1 + A22 x2 + B2 u; discrete: x2 = A21 x1 + A22 x2 + B2 u.
    let mat = if dt.is_some() {
        DMatrix::identity(k, k) - a22
    } else {
        -a22
    };
    let lu = mat.lu();
    let sol = |rhs: &DMatrix<f64>| {
        lu.solve(rhs).ok_or_else(|| {
            ControlError::Singular("matchdc: the eliminated block is singular".into())
        })
    };
    let x21 = sol(&a21)?;
    let xb2 = sol(&b2)?;
    Ok(StateSpace {
        a: &a11 + &a12 * &x21,
        b: &b1 + &a12 * &xb2,
        c: &c1 + &c2 * &x21,
        d: d + &c2 * &xb2,
        dt,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bounded SVD gives the singular values of a known matrix (a rotation times
    /// diag(3, 2, 1e-9)) and refuses a NaN entry with an error instead of iterating.
    #[test]
    fn bounded_svd_is_exact_and_refuses_nan() {
        let (c, s) = (0.6, 0.8);
        let r = DMatrix::from_row_slice(3, 3, &[c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0]);
        let m = &r * DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![3.0, 2.0, 1e-9]));
        let svd = bounded_svd(m, "test", true, true).unwrap();
        let sv = &svd.singular_values;
        for (got, want) in sv.iter().zip([3.0, 2.0, 1e-9]) {
            assert!((got - want).abs() < 1e-14 * 3.0, "{got} vs {want}");
        }
        let mut bad = DMatrix::<f64>::identity(4, 4);
        bad[(2, 1)] = f64::NAN;
        match bounded_svd(bad, "test", true, false) {
            Err(ControlError::NonFinite { row: 3, col: 2, .. }) => {}
            other => panic!(
                "not a non-finite error: {:?}",
                other.map(|s| s.singular_values)
            ),
        }
    }
}
