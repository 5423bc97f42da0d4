//! What every element and constraint hands to the solvers (the data between the elements and
//! [`super::assembly`]).
//!
//! An element returns an [`ElemOut`]: its nodes, its contribution `f` to the residual
//! `r = f_inertia + f_internal - f_external`, and the analytic derivatives `M = dr/dvd`,
//! `C = dr/dv`, `K = dr/dq` (spatial rotation variations), each `6 n x 6 n`. The joints return
//! their constraint values, Jacobian rows and multiplier Hessian in a [`ConstraintOut`].

use nalgebra::{DMatrix, DVector};

/// One element's contribution.
#[derive(Debug, Clone)]
pub struct ElemOut {
    /// Global node ids, in the order of the element's blocks.
    pub nodes: Vec<usize>,
    /// Residual contribution (6 per node).
    pub f: DVector<f64>,
    /// dr/dvd.
    pub m: DMatrix<f64>,
    /// dr/dv.
    pub c: DMatrix<f64>,
    /// dr/dq.
    pub k: DMatrix<f64>,
    /// Material (elastic) part of `k`, for strain-energy fractions (beams only).
    pub k_elastic: Option<DMatrix<f64>>,
}

impl ElemOut {
    /// Zero contribution on `nodes`.
    pub fn new(nodes: Vec<usize>, _elastic: bool) -> Self {
        let nd = 6 * nodes.len();
        Self {
            nodes,
            f: DVector::zeros(nd),
            m: DMatrix::zeros(nd, nd),
            c: DMatrix::zeros(nd, nd),
            k: DMatrix::zeros(nd, nd),
            k_elastic: None,
        }
    }
}

/// Constraint values, Jacobian rows and the multiplier Hessian at the current state.
pub struct ConstraintOut {
    /// Phi (one per equation).
    pub phi: Vec<f64>,
    /// Jacobian entries (equation, global dof, value).
    pub jac: Vec<(usize, usize, f64)>,
    /// sum_i lambda_i d^2 Phi_i / dq^2 entries (dof, dof, value).
    pub hess: Vec<(usize, usize, f64)>,
}
