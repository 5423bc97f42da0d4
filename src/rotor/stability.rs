//! Stability of linear periodic systems (Floquet theory) and the rigid-blade models it is verified
//! on.
//!
//! # Equation and method
//! For `x' = A(psi) x` with `A(psi + T) = A(psi)` (here psi is the azimuth, rad, and `T = 2 pi`
//! one revolution), the monodromy matrix `Phi(T)` solves `Phi' = A Phi`, `Phi(0) = I` over one
//! period; it is integrated with the classical fourth-order Runge-Kutta scheme in `steps` equal
//! steps ([`monodromy`]). Its eigenvalues are the characteristic multipliers `z_k`; the
//! characteristic exponents `s_k = ln(z_k) / T` ([`characteristic_exponents`]) give the modal
//! damping (`Re s`, per rev when psi is the azimuth) and the frequency modulo the rotor speed
//! (`Im s`, defined up to a multiple of `2 pi / T`, here 1/rev). A periodic system is stable when
//! every `|z_k| < 1`, i.e. every `Re s_k < 0`. Liouville's formula `det Phi(T) = exp(int_0^T tr A)`
//! checks the integration (Peters and Hohenemser, "Application of the Floquet transition matrix to
//! problems of lifting rotor stability", JAHS 16(2), 1971; Johnson, *Helicopter Theory*, 1980,
//! ch. 8 and 12).
//!
//! # Rigid flapping blade in forward flight
//! [`rigid_flap_matrix`]: a rigid blade hinged at the centre (no offset, no root cut-out, no
//! reverse-flow region), uniform inflow, quasi-steady thin-airfoil lift, Lock number `gamma`,
//! advance ratio `mu`, rotating flap frequency `nu` (per rev):
//!
//! ```text
//! beta'' + (gamma/8) (1 + 4/3 mu sin psi) beta'
//!        + (nu^2 + (gamma/8) (4/3 mu cos psi + mu^2 sin 2 psi)) beta = 0.
//! ```
//!
//! In hover its exponents are `-gamma/16 +- i sqrt(nu^2 - (gamma/16)^2)`; at every `mu` their
//! real parts add up to `-gamma/8` (Liouville: `tr A` averages to `-gamma/8`); where the
//! frequency locks to 1/2 rev the two multipliers are real and negative and the real parts split
//! about `-gamma/16` (Peters and Hohenemser 1971).

use nalgebra::{Complex, DMatrix, Matrix2};

/// One characteristic exponent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exponent {
    /// Characteristic multiplier `z` (eigenvalue of the monodromy matrix).
    pub multiplier: Complex<f64>,
    /// Exponent `ln(z) / T` (per unit of the independent variable: per rad of azimuth when the
    /// period is `2 pi`); principal branch, so `|Im| <= pi / T`.
    pub exponent: Complex<f64>,
}

impl Exponent {
    /// Damping ratio of the exponent's mode, `-Re s / |s|` (NaN for a zero exponent).
    pub fn damping_ratio(&self) -> f64 {
        -self.exponent.re / self.exponent.norm()
    }
}

/// The monodromy matrix of `x' = a(psi) x` over `[0, period]`: classical RK4 in `steps` steps.
pub fn monodromy(
    n: usize,
    period: f64,
    steps: usize,
    a: impl Fn(f64) -> DMatrix<f64>,
) -> DMatrix<f64> {
    let h = period / steps.max(1) as f64;
    let mut phi = DMatrix::<f64>::identity(n, n);
    for k in 0..steps.max(1) {
        let t = k as f64 * h;
        let (a0, am, a1) = (a(t), a(t + 0.5 * h), a(t + h));
        let k1 = &a0 * &phi;
        let k2 = &am * (&phi + &k1 * (0.5 * h));
        let k3 = &am * (&phi + &k2 * (0.5 * h));
        let k4 = &a1 * (&phi + &k3 * h);
        phi += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    phi
}

/// The characteristic exponents of a monodromy matrix over `period`, sorted by decreasing real
/// part (the least stable first).
pub fn characteristic_exponents(phi: &DMatrix<f64>, period: f64) -> Vec<Exponent> {
    let mut out: Vec<Exponent> = phi
        .complex_eigenvalues()
        .iter()
        .map(|z| Exponent {
            multiplier: *z,
            exponent: z.ln() / period,
        })
        .collect();
    out.sort_by(|a, b| b.exponent.re.total_cmp(&a.exponent.re));
    out
}

/// The first-order system matrix `[beta, beta']' = A(psi) [beta, beta']` of the rigid flapping
/// blade in forward flight (module docs) at azimuth `psi` (rad).
pub fn rigid_flap_matrix(gamma: f64, mu: f64, nu: f64, psi: f64) -> Matrix2<f64> {
    let c = gamma / 8.0 * (1.0 + 4.0 / 3.0 * mu * psi.sin());
    let k = nu * nu + gamma / 8.0 * (4.0 / 3.0 * mu * psi.cos() + mu * mu * (2.0 * psi).sin());
    Matrix2::new(0.0, 1.0, -k, -c)
}

/// The characteristic exponents (per rev) of the rigid flapping blade (module docs), from the
/// monodromy over one revolution in `steps` RK4 steps.
pub fn rigid_flap_exponents(gamma: f64, mu: f64, nu: f64, steps: usize) -> Vec<Exponent> {
    let t = 2.0 * std::f64::consts::PI;
    let phi = monodromy(2, t, steps, |psi| {
        let m = rigid_flap_matrix(gamma, mu, nu, psi);
        DMatrix::from_iterator(2, 2, m.iter().copied())
    });
    // exponents per rad of azimuth are per rev in units of Omega: s / Omega
    characteristic_exponents(&phi, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_system_exponents_are_its_eigenvalues() {
        // x'' + 0.2 x' + 4 x = 0: s = -0.1 +- i sqrt(3.99); over T = 0.5 (Im within pi/T)
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, -0.2]);
        let phi = monodromy(2, 0.5, 200, |_| a.clone());
        let e = characteristic_exponents(&phi, 0.5);
        for x in &e {
            assert!((x.exponent.re + 0.1).abs() < 1e-9, "{:?}", x);
            assert!(
                (x.exponent.im.abs() - 3.99f64.sqrt()).abs() < 1e-9,
                "{:?}",
                x
            );
        }
    }
}
