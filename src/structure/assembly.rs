//! Assembly of element contributions ([`super::contrib`]) into residuals; the sparse matrices
//! and their solve are in [`super::sparse`].
//!
//! Every element returns an [`ElemOut`]: its nodes, its contribution `f` to the residual
//! `r = f_inertia + f_internal - f_external`, and the analytic derivatives `M = dr/dvd`,
//! `C = dr/dv`, `K = dr/dq` (spatial rotation variations), each `6 n x 6 n`. The solvers combine
//! them: the generalized-alpha iteration matrix `K + (gamma' C + beta' M) T^-1`, the static
//! tangent `K`, or the separate matrices of a linearization. Constraints add `B^T lambda` to the
//! residual and `Phi` rows (see [`super::joints`]). The global unknown vector is 6 per node
//! (node order) followed by one multiplier per constraint equation (joint order).

use super::contrib::{ConstraintOut, ElemOut};
use super::System;

/// Evaluate every element of the system (beams, bodies, force elements) at the current state.
pub fn element_outputs(sys: &System) -> Vec<ElemOut> {
    element_outputs_with(sys, true)
}

/// As [`element_outputs`]; `elastic = false` skips the beams' separate elastic stiffness
/// (`k_elastic`, needed only for modal energy fractions).
pub fn element_outputs_with(sys: &System, elastic: bool) -> Vec<ElemOut> {
    let mut out = Vec::new();
    for b in &sys.beams {
        b.eval(
            &sys.nodes,
            &sys.gravity,
            sys.state.load_factor,
            elastic,
            &mut out,
        );
    }
    for body in &sys.bodies {
        out.push(super::forces::body_out(sys, body));
    }
    for f in &sys.forces {
        out.extend(f.eval(sys));
    }
    for j in &sys.joints {
        if let Some(o) = j.spring_out(sys) {
            out.push(o);
        }
    }
    out
}

/// Evaluate all constraints at time `t` with multipliers `lambda` (physical).
pub fn constraint_outputs(sys: &System, t: f64, lambda: &[f64]) -> ConstraintOut {
    let mut c = ConstraintOut {
        phi: Vec::new(),
        jac: Vec::new(),
        hess: Vec::new(),
    };
    let mut row = 0;
    for j in &sys.joints {
        let n = j.n_equations();
        j.eval(sys, t, &lambda[row..row + n], row, &mut c);
        row += n;
    }
    c
}

/// Add the residual contributions of `outs` into `r` (length >= 6 n_nodes).
pub fn add_residual(outs: &[ElemOut], r: &mut [f64]) {
    for o in outs {
        for (a, &ia) in o.nodes.iter().enumerate() {
            for i in 0..6 {
                r[6 * ia + i] += o.f[6 * a + i];
            }
        }
    }
}

/// The full residual of length `n`: element forces, super-element forces, the constraint forces
/// `J^T lambda` (physical multipliers `lambda`, unknowns after the `6 nn` node DOFs) and the
/// constraint equations scaled by `s` in the multiplier rows (the form the Newton iterations of
/// both the time integrator and the statics solve).
pub fn full_residual(
    n: usize,
    nn: usize,
    s: f64,
    outs: &[ElemOut],
    seo: &[super::superelement::SeOut],
    cons: &ConstraintOut,
    lambda: &[f64],
) -> Vec<f64> {
    let mut r = vec![0.0; n];
    add_residual(outs, &mut r);
    for o in seo {
        o.add_residual(&mut r);
    }
    for &(i, d, v) in &cons.jac {
        r[d] += v * lambda[i - 6 * nn];
    }
    for (i, p) in cons.phi.iter().enumerate() {
        r[6 * nn + i] = s * p;
    }
    r
}
