//! Riccati solvers (`care`, `dare`, `lqr`, `lqe`): residuals on seeded random stabilisable
//! systems, the published Benner-Laub-Mehrmann benchmark answers (CAREX: SPC 95_22, 1995;
//! DAREX: SPC 95_23, 1995; example numbers as in the MATLAB `carex`/`darex` generators), and
//! rejection of problems without a stabilising solution.

use hhc::control::{care, dare, dlqe, dlqr, lqe, lqr, riccati_residual, ControlError};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};

fn m(r: usize, c: usize, v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_row_slice(r, c, v)
}

fn rel_res(res: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
    res.norm() / x.norm().max(1.0)
}

fn asym(x: &DMatrix<f64>) -> f64 {
    (x - x.transpose()).norm() / x.norm().max(1.0)
}

struct Rand(rand_chacha::ChaCha8Rng);
impl Rand {
    fn new(seed: u64) -> Self {
        Self(rand_chacha::ChaCha8Rng::seed_from_u64(seed))
    }
    fn mat(&mut self, r: usize, c: usize) -> DMatrix<f64> {
        DMatrix::from_fn(r, c, |_, _| self.0.random_range(-1.0..1.0))
    }
    fn spd(&mut self, k: usize) -> DMatrix<f64> {
        let g = self.mat(k, k);
        &g * g.transpose() + DMatrix::identity(k, k) * 0.5
    }
}

/// Random (A, B, Q, R, S) with unstable modes; generic B and C give stabilisability and
/// detectability with probability one. Q = C'C + S R^-1 S' so that Q - S R^-1 S' = C'C >= 0.
#[allow(clippy::type_complexity)]
fn random_problem(
    n: usize,
    seed: u64,
    cross: bool,
    spectral_radius: Option<f64>,
) -> (
    DMatrix<f64>,
    DMatrix<f64>,
    DMatrix<f64>,
    DMatrix<f64>,
    Option<DMatrix<f64>>,
) {
    let mut rg = Rand::new(seed);
    // Two or three inputs and outputs (one input on 14 states with unstable modes is often
    // nearly uncontrollable: ||X|| ~ 1e7, whose residual cannot be evaluated below
    // eps ||X|| ||G|| ~ 1e-9).
    // Many unstable modes driven by two inputs are nearly uncontrollable as well, so the
    // input count grows with n and A is shifted left to keep a few unstable modes (spectrum of
    // the random part: radius ~0.58, shifted by -0.35).
    let mi = (2 + (seed as usize) % 2 + n / 10).min(n);
    let p = (2 + (seed as usize + 1) % 2 + n / 10).min(n);
    let mut a = rg.mat(n, n) * (1.0 / (n as f64).sqrt()) - DMatrix::identity(n, n) * 0.35;
    if let Some(rho) = spectral_radius {
        let r = hhc::control::StateSpace::new_no_d(
            a.clone(),
            DMatrix::zeros(n, 0),
            DMatrix::zeros(0, n),
            None,
        )
        .unwrap()
        .poles()
        .unwrap()
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max);
        a *= rho / r;
    }
    let b = rg.mat(n, mi);
    let c = rg.mat(p, n);
    let r = rg.spd(mi);
    let mut q = c.transpose() * &c;
    let s = if cross {
        let s = rg.mat(n, mi) * 0.3;
        q += &s * r.clone().try_inverse().unwrap() * s.transpose();
        Some(s)
    } else {
        None
    };
    let q = (&q + q.transpose()) * 0.5;
    (a, b, q, r, s)
}

fn check_care(n: usize, seed: u64, cross: bool) {
    let (a, b, q, r, s) = random_problem(n, seed, cross, None);
    let (x, eig, k) = care(&a, &b, &q, &r, s.as_ref()).unwrap_or_else(|e| panic!("n={n}: {e}"));
    let res = riccati_residual(&a, &b, &q, &r, s.as_ref(), &x, false).unwrap();
    let rr = rel_res(&res, &x);
    assert!(
        rr <= 1e-10,
        "care n={n} seed={seed}: residual {rr:.3e}, ||X|| = {:.3e}",
        x.norm()
    );
    assert!(asym(&x) <= 1e-14, "care n={n}: X not symmetric");
    assert!(
        eig.iter().all(|z| z.re < 0.0),
        "care n={n}: closed loop unstable"
    );
    // K = R^-1 (B'X + S') and the returned eigenvalues are those of A - B K.
    let sref = s.clone().unwrap_or_else(|| DMatrix::zeros(n, b.ncols()));
    let kref = r
        .clone()
        .lu()
        .solve(&(b.transpose() * &x + sref.transpose()))
        .unwrap();
    assert!((&k - &kref).norm() <= 1e-10 * kref.norm().max(1.0));
    let acl = &a - &b * &k;
    let ev = acl.complex_eigenvalues();
    let sum_ref: f64 = ev.iter().map(|z| z.re).sum();
    let sum: f64 = eig.iter().map(|z| z.re).sum();
    assert!((sum - sum_ref).abs() <= 1e-8 * sum_ref.abs().max(1.0));
}

fn check_dare(n: usize, seed: u64, cross: bool) {
    let (a, b, q, r, s) = random_problem(n, seed, cross, Some(1.3));
    let (x, eig, _k) = dare(&a, &b, &q, &r, s.as_ref()).unwrap_or_else(|e| panic!("n={n}: {e}"));
    let res = riccati_residual(&a, &b, &q, &r, s.as_ref(), &x, true).unwrap();
    let rr = rel_res(&res, &x);
    assert!(rr <= 1e-10, "dare n={n} seed={seed}: residual {rr:.3e}");
    assert!(asym(&x) <= 1e-14, "dare n={n}: X not symmetric");
    assert!(
        eig.iter().all(|z| z.norm() < 1.0),
        "dare n={n}: closed loop unstable"
    );
}

/// `check(n, seed, cross)` on the small and medium sizes: seeds `base + k` without the cross
/// term, `base + 100 + k` with it.
fn small_and_medium(base: u64, check: fn(usize, u64, bool)) {
    for (k, &n) in [2usize, 3, 4, 6, 9, 14, 25, 40].iter().enumerate() {
        check(n, base + k as u64, false);
        check(n, base + 100 + k as u64, true);
    }
}

#[test]
fn care_random_stabilizable_small_and_medium() {
    small_and_medium(100, check_care);
}

#[test]
fn care_random_stabilizable_n150() {
    check_care(150, 31, false);
}

#[test]
fn dare_random_stabilizable_small_and_medium() {
    small_and_medium(300, check_dare);
}

#[test]
fn dare_random_stabilizable_n150() {
    check_dare(150, 37, false);
}

fn assert_close(x: &DMatrix<f64>, xref: &DMatrix<f64>, tol: f64, what: &str) {
    let e = (x - xref).norm() / xref.norm();
    assert!(
        e <= tol,
        "{what}: relative error {e:.3e} > {tol:.0e}\nX = {x}\nXref = {xref}"
    );
}

/// Every entry of `x` within `tol` of `xref`'s, relative to that entry.
fn assert_close_entrywise(x: &DMatrix<f64>, xref: &DMatrix<f64>, tol: f64, what: &str) {
    assert_eq!(x.shape(), xref.shape(), "{what}");
    for i in 0..xref.nrows() {
        for j in 0..xref.ncols() {
            let e = (x[(i, j)] - xref[(i, j)]).abs() / xref[(i, j)].abs();
            assert!(
                e <= tol,
                "{what} X[{i},{j}] = {}: rel error {e:.3e}",
                x[(i, j)]
            );
        }
    }
}

/// (A, B) of the double integrator (the shift of CAREX 1.1 and DAREX 1.5): A = [0 1; 0 0],
/// B = [0; 1].
fn double_integrator() -> (DMatrix<f64>, DMatrix<f64>) {
    (m(2, 2, &[0.0, 1.0, 0.0, 0.0]), m(2, 1, &[0.0, 1.0]))
}

/// CAREX 1.1 (Kenney, Laub, Wette 1990): X = [2 1; 1 2].
#[test]
fn carex_1_1_published_solution() {
    let (a, b) = double_integrator();
    let q = m(2, 2, &[1.0, 0.0, 0.0, 2.0]);
    let (x, _, k) = care(&a, &b, &q, &m(1, 1, &[1.0]), None).unwrap();
    assert_close_entrywise(&x, &m(2, 2, &[2.0, 1.0, 1.0, 2.0]), 1e-12, "CAREX 1.1");
    assert!((k - m(1, 2, &[1.0, 2.0])).norm() < 1e-12);
}

/// (A, B, Q, R) of CAREX 1.2 and DAREX 1.1 (Arnold & Laub 1984): A = [4 3; -4.5 -3.5],
/// B = [1; -1], Q = [9 6; 6 4], R = 1.
fn arnold_laub() -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    (
        m(2, 2, &[4.0, 3.0, -4.5, -3.5]),
        m(2, 1, &[1.0, -1.0]),
        m(2, 2, &[9.0, 6.0, 6.0, 4.0]),
        m(1, 1, &[1.0]),
    )
}

/// CAREX 1.2 (Arnold & Laub 1984): X = (1 + sqrt 2) [9 6; 6 4].
#[test]
fn carex_1_2_published_solution() {
    let (a, b, q, r) = arnold_laub();
    let (x, _, _) = care(&a, &b, &q, &r, None).unwrap();
    let xref = &q * (1.0 + 2f64.sqrt());
    assert_close_entrywise(&x, &xref, 1e-12, "CAREX 1.2");
}

/// CAREX 2.1 (carex #7): A = [1 0; 0 -2], B = [eps; 0], Q = ones(2), R = 1. As eps -> 0 the
/// unstable mode becomes uncontrollable and X_11 = (1 + sqrt(1 + eps^2)) / eps^2 blows up.
/// eps = 1e-3 and 1e-6 (the collection's default, X_11 = 2e12): every entry to 1e-10 relative
/// (measured: rounding level); eps = 0: not stabilisable, rejected.
#[test]
fn carex_2_1_small_epsilon() {
    let run = |d: f64| {
        care(
            &m(2, 2, &[1.0, 0.0, 0.0, -2.0]),
            &m(2, 1, &[d, 0.0]),
            &DMatrix::from_element(2, 2, 1.0),
            &m(1, 1, &[1.0]),
            None,
        )
    };
    for d in [1e-3f64, 1e-6] {
        let s = (1.0 + d * d).sqrt();
        let s2 = 2.0 + s;
        let xref = m(
            2,
            2,
            &[
                (1.0 + s) / (d * d),
                1.0 / s2,
                1.0 / s2,
                (1.0 - d * d / (s2 * s2)) / 4.0,
            ],
        );
        let (x, _, _) = run(d).unwrap();
        assert_close_entrywise(&x, &xref, 1e-10, &format!("CAREX 2.1 eps={d}"));
    }
    let e = run(0.0).unwrap_err();
    assert!(matches!(e, ControlError::NoStabilizingSolution(_)), "{e}");
}

/// (A, B, Q, R) of CAREX 2.3 and DAREX 2.1: A = [0 eps; 0 0], B = [0; 1], Q = I, R = 1.
fn scaled_shift(eps: f64) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    (
        m(2, 2, &[0.0, eps, 0.0, 0.0]),
        m(2, 1, &[0.0, 1.0]),
        DMatrix::identity(2, 2),
        m(1, 1, &[1.0]),
    )
}

/// CAREX 2.3 (carex #9): A = [0 eps; 0 0], B = [0; 1], Q = I, R = 1,
/// X = [s/eps 1; 1 s], s = sqrt(1 + 2 eps); eps = 1e6 (huge).
#[test]
fn carex_2_3_huge_epsilon() {
    for d in [1e2f64, 1e6] {
        let (a, b, q, r) = scaled_shift(d);
        let (x, _, _) = care(&a, &b, &q, &r, None).unwrap();
        let s = (1.0 + 2.0 * d).sqrt();
        let xref = m(2, 2, &[s / d, 1.0, 1.0, s]);
        assert_close_entrywise(&x, &xref, 1e-10, &format!("CAREX 2.3 eps={d}"));
    }
}

/// CAREX 2.4 (carex #10): A = [1+eps 1; 1 1+eps], G = I, Q = eps^2 I; analytic X. The
/// Hamiltonian eigenvalues approach the imaginary axis as eps -> 0 (eps = 1e-7 default), the
/// conditioning grows like 1/eps: at eps = 1e-2 X is exact to 1e-12; at eps = 1e-7 to within
/// 10 eps_mach / eps = 2.2e-8 (measured 1.8e-9, i.e. eps_mach times the conditioning).
#[test]
fn carex_2_4_near_imaginary_axis() {
    for (d, tol) in [(1e-2f64, 1e-12), (1e-7, 10.0 * f64::EPSILON / 1e-7)] {
        let (x, _, _) = care(
            &m(2, 2, &[d + 1.0, 1.0, 1.0, d + 1.0]),
            &DMatrix::identity(2, 2),
            &(DMatrix::identity(2, 2) * (d * d)),
            &DMatrix::identity(2, 2),
            None,
        )
        .unwrap();
        let d1 = d + 1.0;
        let x1 = (2.0 * d1 + (2.0 * d1 * d1 + 2.0).sqrt() + 2f64.sqrt() * d) / 2.0;
        let x2 = x1 / (x1 - d1);
        assert_close(&x, &m(2, 2, &[x1, x2, x2, x1]), tol, "CAREX 2.4");
    }
}

/// CAREX 2.5 (carex #11): A = [3-eps 1; 4 2-eps], B = [1; 1], R = 1, indefinite
/// Q = [4 eps - 11, 2 eps - 5; 2 eps - 5, 2 eps - 2]; X = [2 1; 1 1] for every eps, with closed
/// loop eigenvalues -eps +- i. eps = 1 and 1e-2: solved; eps = 0 (the collection's default):
/// the closed loop sits on the imaginary axis, there is no stabilising solution, rejected.
#[test]
fn carex_2_5_indefinite_q() {
    let run = |d: f64| {
        care(
            &m(2, 2, &[3.0 - d, 1.0, 4.0, 2.0 - d]),
            &m(2, 1, &[1.0, 1.0]),
            &m(
                2,
                2,
                &[4.0 * d - 11.0, 2.0 * d - 5.0, 2.0 * d - 5.0, 2.0 * d - 2.0],
            ),
            &m(1, 1, &[1.0]),
            None,
        )
    };
    for d in [1.0, 1e-2] {
        let (x, eig, _) = run(d).unwrap();
        assert_close(&x, &m(2, 2, &[2.0, 1.0, 1.0, 1.0]), 1e-12, "CAREX 2.5");
        for z in &eig {
            assert!(
                (z.re + d).abs() < 1e-10 && (z.im.abs() - 1.0).abs() < 1e-10,
                "{z}"
            );
        }
    }
    let e = run(0.0).unwrap_err();
    assert!(matches!(e, ControlError::NoStabilizingSolution(_)), "{e}");
}

/// CAREX 2.6 (carex #12): A = eps C diag(1,2,3) C, G = I/eps, Q = C diag(1/eps, 1, eps) C with
/// C = I - (2/3) ones; eps = 1e6 spreads X over 1e12. Solved to 1e-10 relative in the norm.
#[test]
fn carex_2_6_badly_scaled() {
    let d: f64 = 1e6;
    let c = DMatrix::identity(3, 3) - DMatrix::from_element(3, 3, 2.0 / 3.0);
    let diag = |v: [f64; 3]| DMatrix::from_diagonal(&nalgebra::DVector::from_vec(v.to_vec()));
    let a = (&c * diag([1.0, 2.0, 3.0]) * &c) * d;
    let q = &c * diag([1.0 / d, 1.0, d]) * &c;
    let q = (&q + q.transpose()) * 0.5;
    let (x, _, _) = care(
        &a,
        &DMatrix::identity(3, 3),
        &q,
        &(DMatrix::identity(3, 3) * d),
        None,
    )
    .unwrap();
    let dd = d * d;
    let xd = [
        dd + (1.0 + dd * dd).sqrt(),
        2.0 * dd + (d + 4.0 * dd * dd).sqrt(),
        3.0 * dd + d * (1.0 + 9.0 * dd).sqrt(),
    ];
    let xref = &c * diag(xd) * &c;
    assert_close(&x, &xref, 1e-10, "CAREX 2.6");
}

/// CAREX 2.2 (carex #8): R = [1+eps 1; 1 1] nearly singular (cond(R) ~ 4/eps); no analytic
/// solution. eps = 1e-4: residual <= 1e-10. eps = 1e-8 (the default): the residual cannot be
/// evaluated below eps_mach ||XB||^2 ||R^-1|| / ||X||; it must be within 1e3 times that floor
/// (or the problem rejected with a clear error). An exactly singular R is rejected naming R.
#[test]
fn carex_2_2_nearly_singular_r() {
    let a = m(2, 2, &[-0.1, 0.0, 0.0, -0.02]);
    let b = m(2, 2, &[0.1, 0.0, 0.001, 0.01]);
    let q = m(2, 2, &[100.0, 1000.0, 1000.0, 10000.0]);
    for eps in [1e-4, 1e-8] {
        let r = m(2, 2, &[1.0 + eps, 1.0, 1.0, 1.0]);
        match care(&a, &b, &q, &r, None) {
            Ok((x, eig, _)) => {
                let res = riccati_residual(&a, &b, &q, &r, None, &x, false).unwrap();
                let rinv = r.clone().try_inverse().unwrap().norm();
                let floor = f64::EPSILON * (&x * &b).norm_squared() * rinv / x.norm().max(1.0);
                let limit = if eps >= 1e-4 { 1e-10 } else { 1e3 * floor };
                assert!(
                    rel_res(&res, &x) <= limit,
                    "eps={eps}: residual {:.3e} > {limit:.3e}",
                    rel_res(&res, &x)
                );
                assert!(eig.iter().all(|z| z.re < 0.0));
            }
            Err(e) => {
                assert!(eps < 1e-4, "eps={eps}: {e}");
                assert!(matches!(e, ControlError::NoStabilizingSolution(_)), "{e}");
            }
        }
    }
    let r0 = m(2, 2, &[1.0, 1.0, 1.0, 1.0]);
    let e = care(&a, &b, &q, &r0, None).unwrap_err();
    assert!(matches!(e, ControlError::SingularR(_)), "{e}");
    assert!(e.to_string().contains("R must be positive definite"), "{e}");
}

/// CAREX 2.8 (carex #14) at eps = 0: A has the double eigenvalue pair +-i with one input, an
/// uncontrollable mode on the imaginary axis: no stabilising solution, rejected.
#[test]
fn carex_2_8_imaginary_axis_rejected() {
    let d: f64 = 0.0;
    let a = m(
        4,
        4,
        &[
            -d, 1.0, 0.0, 0.0, -1.0, -d, 0.0, 0.0, 0.0, 0.0, d, 1.0, 0.0, 0.0, -1.0, d,
        ],
    );
    let e = care(
        &a,
        &DMatrix::from_element(4, 1, 1.0),
        &DMatrix::from_element(4, 4, 1.0),
        &m(1, 1, &[1.0]),
        None,
    )
    .unwrap_err();
    assert!(matches!(e, ControlError::NoStabilizingSolution(_)), "{e}");
}

/// Unstabilisable: an unstable mode (eigenvalue +1) that B does not reach.
#[test]
fn unstabilizable_rejected_care_and_dare() {
    let a = m(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    let b = m(2, 1, &[0.0, 1.0]);
    let q = DMatrix::identity(2, 2);
    let r = m(1, 1, &[1.0]);
    let e = care(&a, &b, &q, &r, None).unwrap_err();
    assert!(matches!(e, ControlError::NoStabilizingSolution(_)), "{e}");
    let ad = m(2, 2, &[1.5, 0.0, 0.0, 0.5]);
    let e = dare(&ad, &b, &q, &r, None).unwrap_err();
    assert!(matches!(e, ControlError::NoStabilizingSolution(_)), "{e}");
}

/// Undetectable imaginary-axis mode: A = [0 1; -1 0] (undamped oscillator), Q = 0, B = [0; 1]:
/// the Hamiltonian has eigenvalues +-i, no stabilising solution.
#[test]
fn imaginary_axis_hamiltonian_rejected() {
    let a = m(2, 2, &[0.0, 1.0, -1.0, 0.0]);
    let (b, q, r) = (m(2, 1, &[0.0, 1.0]), DMatrix::zeros(2, 2), m(1, 1, &[1.0]));
    let e = care(&a, &b, &q, &r, None).unwrap_err();
    assert!(matches!(e, ControlError::NoStabilizingSolution(_)), "{e}");
    // Discrete analogue: a rotation (|z| = 1) that Q does not see.
    let (c, s): (f64, f64) = (0.6, 0.8);
    let e = dare(&m(2, 2, &[c, -s, s, c]), &b, &q, &r, None).unwrap_err();
    assert!(matches!(e, ControlError::NoStabilizingSolution(_)), "{e}");
}

/// DAREX 1.1: X = (1 + sqrt 5)/2 [9 6; 6 4]; DAREX 1.5: X = [1 2; 2 2 + sqrt 5].
#[test]
fn darex_1_1_and_1_5_published_solutions() {
    let (a, b, q, r) = arnold_laub();
    let (x, _, _) = dare(&a, &b, &q, &r, None).unwrap();
    assert_close(&x, &(&q * ((1.0 + 5f64.sqrt()) / 2.0)), 1e-12, "DAREX 1.1");
    let (a, b) = double_integrator();
    let q = m(2, 2, &[1.0, 2.0, 2.0, 4.0]);
    let (x, _, _) = dare(&a, &b, &q, &m(1, 1, &[1.0]), None).unwrap();
    assert_close(
        &x,
        &m(2, 2, &[1.0, 2.0, 2.0, 2.0 + 5f64.sqrt()]),
        1e-12,
        "DAREX 1.5",
    );
}

/// DAREX 1.3: singular R = 0 (allowed for the DARE since R + B'XB > 0): X = I.
#[test]
fn darex_1_3_singular_r_solved() {
    let (x, eig, _) = dare(
        &m(2, 2, &[2.0, -1.0, 1.0, 0.0]),
        &m(2, 1, &[1.0, 0.0]),
        &m(2, 2, &[0.0, 0.0, 0.0, 1.0]),
        &m(1, 1, &[0.0]),
        None,
    )
    .unwrap();
    assert_close(&x, &DMatrix::identity(2, 2), 1e-10, "DAREX 1.3");
    assert!(eig.iter().all(|z| z.norm() < 1.0));
}

/// DAREX 1.4: singular R = [9 3; 3 1], indefinite Q, cross term S. No analytic answer: the
/// residual of the exact equation must be at rounding level and the closed loop stable.
#[test]
fn darex_1_4_singular_r_indefinite_q_cross_term() {
    let d = -4.0 / 11.0;
    let a = m(2, 2, &[0.0, 1.0, 0.0, -1.0]);
    let b = m(2, 2, &[1.0, 0.0, 2.0, 1.0]);
    let r = m(2, 2, &[9.0, 3.0, 3.0, 1.0]);
    let q = m(2, 2, &[d, d, d, 7.0 / 11.0]);
    let s = m(2, 2, &[3.0, 1.0, -1.0, 7.0]);
    let (x, eig, _) = dare(&a, &b, &q, &r, Some(&s)).unwrap();
    let res = riccati_residual(&a, &b, &q, &r, Some(&s), &x, true).unwrap();
    assert!(
        rel_res(&res, &x) <= 1e-10,
        "residual {:.3e}",
        rel_res(&res, &x)
    );
    assert!(eig.iter().all(|z| z.norm() < 1.0));
    assert!(asym(&x) <= 1e-14);
}

/// DAREX 2.1 (darex #12): A = [0 eps; 0 0], eps = 1e6: X = [1 0; 0 1 + eps^2].
#[test]
fn darex_2_1_huge_epsilon() {
    let d: f64 = 1e6;
    let (a, b, q, r) = scaled_shift(d);
    let (x, _, _) = dare(&a, &b, &q, &r, None).unwrap();
    assert!((x[(0, 0)] - 1.0).abs() <= 1e-8, "X11 = {}", x[(0, 0)]);
    assert!(
        (x[(1, 1)] - (1.0 + d * d)).abs() <= 1e-12 * d * d,
        "X22 = {}",
        x[(1, 1)]
    );
    assert!(x[(0, 1)].abs() <= 1e-8 * d * d);
}

/// DAREX 2.3 (darex #14): alpha = 1 - D/tau approaches the unit circle as tau grows (tau = 1e8
/// is the collection's default) with the analytic X; the conditioning grows like tau, so the
/// tolerance is 10 eps_mach tau (measured: 7.5e-14, 2.3e-12, 5.6e-10 at tau = 1e4, 1e6, 1e8).
#[test]
fn darex_2_3_near_unit_circle() {
    for tau in [1e4f64, 1e6, 1e8] {
        let (rr, k, dd0): (f64, f64, f64) = (0.25, 1.0, 1.0);
        let alpha = 1.0 - dd0 / tau;
        let beta = k * dd0 / tau;
        let mut a = DMatrix::zeros(4, 4);
        a[(0, 0)] = alpha;
        for i in 1..4 {
            a[(i, i - 1)] = 1.0;
        }
        let mut b = DMatrix::zeros(4, 1);
        b[(0, 0)] = beta;
        let mut q = DMatrix::zeros(4, 4);
        q[(3, 3)] = 1.0;
        let (x, _, _) = dare(&a, &b, &q, &m(1, 1, &[rr]), None).unwrap();
        let d = (alpha + 1.0) * (alpha - 1.0);
        let dd = (rr * tau / k / dd0) * tau / k / dd0;
        let mut xref = DMatrix::identity(4, 4);
        xref[(0, 0)] = dd * d / 2.0 + 0.5 + (0.25 * (dd * d + 1.0).powi(2) + dd).sqrt();
        assert_close(&x, &xref, 10.0 * f64::EPSILON * tau, "DAREX 2.3");
    }
}

/// DAREX 2.4 (darex #15): shift matrix, n = 100: X = diag(1..n).
#[test]
fn darex_2_4_shift_n100() {
    let n = 100;
    let mut a = DMatrix::zeros(n, n);
    for i in 0..n - 1 {
        a[(i, i + 1)] = 1.0;
    }
    let mut b = DMatrix::zeros(n, 1);
    b[(n - 1, 0)] = 1.0;
    let (x, _, _) = dare(&a, &b, &DMatrix::identity(n, n), &m(1, 1, &[1.0]), None).unwrap();
    let xref = DMatrix::from_diagonal(&nalgebra::DVector::from_fn(n, |i, _| (i + 1) as f64));
    assert_close(&x, &xref, 1e-12, "DAREX 2.4");
}

/// Bad input: non-symmetric Q, wrong shapes, NaN.
#[test]
fn bad_input_is_an_input_error() {
    let (a, b) = double_integrator();
    let r = m(1, 1, &[1.0]);
    let e = care(&a, &b, &m(2, 2, &[1.0, 0.5, 0.0, 1.0]), &r, None).unwrap_err();
    assert!(
        e.is_input() && e.to_string().contains("Q: not symmetric"),
        "{e}"
    );
    let e = care(
        &a,
        &m(3, 1, &[0.0, 1.0, 0.0]),
        &DMatrix::identity(2, 2),
        &r,
        None,
    )
    .unwrap_err();
    assert!(e.is_input() && e.to_string().starts_with("B:"), "{e}");
    let e = dare(
        &a,
        &b,
        &DMatrix::identity(2, 2),
        &m(1, 1, &[f64::NAN]),
        None,
    )
    .unwrap_err();
    assert!(e.is_input() && e.to_string().starts_with("R:"), "{e}");
}

/// LQR/LQE duality and MATLAB return order; the double integrator with Q = I, R = 1 has the
/// textbook gain K = [1, sqrt 3].
#[test]
fn lqr_lqe_double_integrator() {
    let (a, b) = double_integrator();
    let (k, s, e) = lqr(&a, &b, &DMatrix::identity(2, 2), &m(1, 1, &[1.0]), None).unwrap();
    assert!(
        (k[(0, 0)] - 1.0).abs() < 1e-12 && (k[(0, 1)] - 3f64.sqrt()).abs() < 1e-12,
        "{k}"
    );
    assert!((s[(0, 0)] - 3f64.sqrt()).abs() < 1e-12);
    assert_eq!(e.len(), 2);
    // Kalman filter of the dual problem: L = K'.
    let (l, p, _) = lqe(
        &a.transpose(),
        &DMatrix::identity(2, 2),
        &b.transpose(),
        &DMatrix::identity(2, 2),
        &m(1, 1, &[1.0]),
        None,
    )
    .unwrap();
    assert!((l - k.transpose()).norm() < 1e-12);
    assert!((p - s).norm() < 1e-12);
    // Discrete: predictor gain L = A P C' (C P C' + R)^-1 and stable estimator.
    let ad = m(2, 2, &[1.0, 0.1, 0.0, 1.0]);
    let bd = m(2, 1, &[0.005, 0.1]);
    let (kd, _, ed) = dlqr(&ad, &bd, &DMatrix::identity(2, 2), &m(1, 1, &[1.0]), None).unwrap();
    assert!(ed.iter().all(|z| z.norm() < 1.0) && kd.ncols() == 2);
    let c = m(1, 2, &[1.0, 0.0]);
    let (ld, pd, eo) = dlqe(
        &ad,
        &DMatrix::identity(2, 2),
        &c,
        &(DMatrix::identity(2, 2) * 0.01),
        &m(1, 1, &[0.1]),
        None,
    )
    .unwrap();
    let lref = &ad * &pd * c.transpose() / ((&c * &pd * c.transpose())[(0, 0)] + 0.1);
    assert!((ld - lref).norm() < 1e-12);
    assert!(eo.iter().all(|z| z.norm() < 1.0));
}
