//! Component mode synthesis (thesis chapter 4): reduction of a structural FE model (sparse
//! symmetric M, K) onto boundary DOFs plus modal coordinates, the sparse eigen solver it needs,
//! the shell FE model of the thesis's box-beam verification case, Newmark transients of the full
//! and reduced models, and the super-element data type that carries a reduced fuselage into the
//! multibody model.
//!
//! - [`sparse`]: CSC storage and the sparse Cholesky factorization (faer).
//! - [`lanczos`]: shift-invert block Lanczos for the lowest modes (free structures included).
//! - [`reduce`](mod@reduce): Guyan, Craig-Bampton and Herting transformations.
//! - [`shell`]: the 4-node flat shell (MITC4 bending/shear, incompatible-mode membrane, drilling).
//! - [`boxbeam`]: the thesis's 10 m hollow box beam, rigid end cap, corner supports.
//! - [`newmark`]: average-acceleration Newmark on sparse or dense models.
//! - [`superelement`]: the reduced model as a multibody super-element.
//! - [`verify`]: `hhc verify` cases `box_beam_*`.
//!
//! Units: SI (m, kg, s, N, rad); eigenvalues lambda = omega^2 in rad^2/s^2, frequencies in Hz.

pub mod boxbeam;
pub mod lanczos;
pub mod newmark;
pub mod reduce;
pub mod shell;
pub mod sparse;
pub mod superelement;
pub mod verify;

pub use lanczos::{dense_lowest, lowest_modes, EigenOptions, Modes};
pub use reduce::{reduce, Method, ModeKind, Reduction};
pub use sparse::Csc;

/// Errors of this module.
#[derive(Debug, thiserror::Error)]
pub enum CmsError {
    /// Bad input (dimensions, indices, mode counts, singular constrained stiffness).
    #[error("{0}")]
    Input(String),
    /// A matrix that must be positive definite is not.
    #[error("matrix not positive definite: {0}")]
    NotPositiveDefinite(String),
    /// A numerical failure (no convergence, NaN).
    #[error("{0}")]
    Numerical(String),
}

impl CmsError {
    /// True for errors caused by the user's input (the CLI exits 2 on these).
    pub fn is_input(&self) -> bool {
        matches!(self, CmsError::Input(_) | CmsError::NotPositiveDefinite(_))
    }

    /// Convert into an `anyhow::Error`, wrapping input errors so that the binary exits 2.
    pub fn into_anyhow(self) -> anyhow::Error {
        if self.is_input() {
            crate::error::bad_input(self.to_string())
        } else {
            anyhow::Error::new(self)
        }
    }
}

/// Eigenvalue (rad^2/s^2) below which a mode counts as a rigid-body (zero-energy) mode: 1e-9 of
/// max(K_ii) / max(M_ii), far above round-off (~1e-16 of that ratio) and far below the first
/// elastic eigenvalue of any sensible structural model.
pub fn rigid_threshold(k: &Csc, m: &Csc) -> f64 {
    let kmax = k.diag().iter().fold(0f64, |a, &b| a.max(b.abs()));
    let mmax = m.diag().iter().fold(0f64, |a, &b| a.max(b.abs()));
    if mmax > 0.0 {
        1e-9 * kmax / mmax
    } else {
        0.0
    }
}

/// Convert lambda = omega^2 (rad^2/s^2) to Hz.
pub fn hz(lambda: f64) -> f64 {
    lambda.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
}
