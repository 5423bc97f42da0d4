//! Static equilibrium, optionally in steady rotation.
//!
//! Solves `r(q) + B^T lambda = 0`, `Phi(q, t) = 0` by Newton's method with the analytic tangent
//! `K + H(lambda)` and load stepping (the external loads are ramped by
//! [`super::SolverState::load_factor`] over `load_steps` equal increments). With a steady spin
//! `Omega` (rad/s, about an axis through the origin) every node moves rigidly with the spin,
//! `v = Omega x x`, `omega = Omega`, `vd = Omega x (Omega x x)`, so the inertia forces add the
//! centrifugal and gyroscopic loads and the tangent gains `C Omega~ + M Omega~^2` on the
//! translations (centrifugal stiffening and softening). The prescribed-angle constraints hold
//! their value at the current time. A state whose residual is zero to rounding (at most 1e-14 x
//! the tangent's mean diagonal x the model's length scale) is returned as it is, without a solve:
//! an unloaded mechanism at rest (a hinged blade at zero rotor speed) is in equilibrium, and its
//! tangent is singular.

use super::assembly::{constraint_outputs, element_outputs, full_residual};
use super::contrib::ElemOut;
use super::rotation::skew;
use super::sparse::Triplets;
use super::superelement::superelement_outputs;
use super::{StructureError, System};
use nalgebra::{DMatrix, Matrix3, Vector3};

/// Options of a static solve.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticOptions {
    /// Load increments (>= 1).
    pub load_steps: usize,
    /// Newton iterations per increment.
    pub max_iter: usize,
    /// Tolerance on the correction (|dx|/L, |dphi|).
    pub tol: f64,
    /// Steady spin vector (rad/s) about the origin, if any.
    pub spin: Option<Vector3<f64>>,
}

impl Default for StaticOptions {
    fn default() -> Self {
        Self {
            load_steps: 1,
            max_iter: 50,
            tol: 1e-11,
            spin: None,
        }
    }
}

/// Set the node velocities and accelerations of a steady spin (zero when `None`).
pub fn set_spin_kinematics(sys: &mut System, spin: Option<Vector3<f64>>) {
    let w = spin.unwrap_or_else(Vector3::zeros);
    for n in &mut sys.nodes {
        let v = w.cross(&n.x);
        n.v.fixed_rows_mut::<3>(0).copy_from(&v);
        n.v.fixed_rows_mut::<3>(3).copy_from(&w);
        n.vd.fixed_rows_mut::<3>(0).copy_from(&w.cross(&v));
        n.vd.fixed_rows_mut::<3>(3).copy_from(&Vector3::zeros());
    }
}

/// The element tangent `K + C W_v + M W_a` of the steady-spin kinematics.
pub(crate) fn spin_tangent(o: &ElemOut, spin: Option<Vector3<f64>>) -> DMatrix<f64> {
    let mut k = o.k.clone();
    if let Some(w) = spin {
        let sw = skew(&w);
        let sww: Matrix3<f64> = sw * sw;
        for b in 0..o.nodes.len() {
            let add = o.c.columns(6 * b, 3) * sw + o.m.columns(6 * b, 3) * sww;
            let mut cols = k.columns_mut(6 * b, 3);
            cols += add;
        }
    }
    k
}

/// The largest Newton increment of [`solve_static`] (rad, or m per length scale).
const MAX_STEP: f64 = 0.25;

/// Solve for static (or steady-spin) equilibrium; returns the total Newton iterations.
///
/// A steady spin of beams whose sections carry a c.g. offset is solved in two stages: first with
/// the offsets' inertia coupling removed, then with it, from that equilibrium. From the unstressed
/// shape the tangent lacks the centrifugal tension's stiffness, so a hinge that only the tension
/// holds (the lag hinge) looks nearly free, or unstable, to the first iterates, and the small
/// moment of a chordwise c.g. offset would throw it by radians; from the first stage's tensioned
/// shape the same moment moves it by what it really does.
pub fn solve_static(sys: &mut System, opt: &StaticOptions) -> Result<usize, StructureError> {
    let spinning = opt.spin.is_some_and(|w| w.norm() > 0.0);
    let saved: Vec<_> = sys.beams.iter().map(|b| b.mass_matrices()).collect();
    let offset = saved
        .iter()
        .flatten()
        .any(|m| m.fixed_view::<3, 3>(3, 0).iter().any(|v| *v != 0.0));
    if !(spinning && offset) {
        return solve_static_at(sys, opt);
    }
    for (b, ms) in sys.beams.iter_mut().zip(&saved) {
        let centred: Vec<_> = ms
            .iter()
            .map(|m| {
                let mut c = *m;
                c.fixed_view_mut::<3, 3>(3, 0).fill(0.0);
                c.fixed_view_mut::<3, 3>(0, 3).fill(0.0);
                c
            })
            .collect();
        b.set_mass_matrices(&centred);
    }
    let first = solve_static_at(sys, opt);
    for (b, ms) in sys.beams.iter_mut().zip(&saved) {
        b.set_mass_matrices(ms);
    }
    Ok(first? + solve_static_at(sys, opt)?)
}

/// [`solve_static`] from the current state, as the model is.
fn solve_static_at(sys: &mut System, opt: &StaticOptions) -> Result<usize, StructureError> {
    if opt.load_steps == 0 {
        return Err(StructureError::Invalid(
            "statics: load_steps must be >= 1".into(),
        ));
    }
    if opt.spin.is_some() && !sys.superelements.is_empty() {
        return Err(StructureError::Invalid(
            "statics: a steady spin spins every node; it does not apply to a model with a super-element (a non-rotating reduced structure)".into(),
        ));
    }
    let nn = sys.nodes.len();
    let n = sys.n_unknowns();
    let base = sys.modal_base();
    for s in &mut sys.superelements {
        s.eta_d.fill(0.0);
        s.eta_dd.fill(0.0);
    }
    let lscale = sys.length_scale();
    let mut total = 0;
    let mut scale = None;
    for step in 1..=opt.load_steps {
        sys.state.load_factor = step as f64 / opt.load_steps as f64;
        let mut ok = false;
        let mut last = (f64::INFINITY, f64::INFINITY);
        for _ in 0..opt.max_iter {
            set_spin_kinematics(sys, opt.spin);
            let outs = element_outputs(sys);
            let t = sys.state.t;
            let cons = constraint_outputs(sys, t, &sys.state.lambda);
            let mut tr = Triplets::new(n);
            for o in &outs {
                tr.add_block(&o.nodes, &spin_tangent(o, opt.spin), 1.0);
            }
            let seo = superelement_outputs(sys);
            for o in &seo {
                o.scatter(&mut tr, &o.k);
            }
            // multiplier scale: mean diagonal of the tangent, fixed for the whole solve
            let s = *scale.get_or_insert_with(|| {
                let d = tr.to_diag();
                let v: Vec<f64> = d.into_iter().filter(|v| *v != 0.0).collect();
                if v.is_empty() {
                    1.0
                } else {
                    v.iter().map(|x| x.abs()).sum::<f64>() / v.len() as f64
                }
            });
            let r = full_residual(n, nn, s, &outs, &seo, &cons, &sys.state.lambda);
            for &(a, b, v) in &cons.hess {
                tr.add(a, b, v);
            }
            for &(i, d, v) in &cons.jac {
                tr.add(d, i, s * v);
                tr.add(i, d, s * v);
            }
            // Already in equilibrium to rounding (e.g. an unloaded mechanism at rest, whose
            // tangent is singular): nothing to solve.
            let r_max = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if r_max <= 1e-14 * s * lscale {
                last = (r_max, 0.0);
                ok = true;
                break;
            }
            let rhs: Vec<f64> = r.iter().map(|v| -v).collect();
            let mut dx = tr.solve(&rhs)?;
            let mut corr: f64 = 0.0;
            for d in &dx[base..] {
                corr = corr.max(d.abs() / lscale);
            }
            for i in 0..nn {
                for c in 0..6 {
                    let v = dx[6 * i + c].abs();
                    corr = corr.max(if c < 3 { v / lscale } else { v });
                }
            }
            // Damped Newton: an increment larger than MAX_STEP (rad, or m per length scale) is
            // cut to it, so that a poor first tangent cannot throw the iterate by radians.
            if corr.is_finite() && corr > MAX_STEP {
                let f = MAX_STEP / corr;
                dx.iter_mut().for_each(|d| *d *= f);
            }
            sys.apply_increment(&dx[..6 * nn]);
            for (k, l) in sys.state.lambda.iter_mut().enumerate() {
                *l += s * dx[6 * nn + k];
            }
            sys.apply_modal_increment(&dx[base..]);
            total += 1;
            last = (r.iter().fold(0.0f64, |m, v| m.max(v.abs())), corr);
            if !corr.is_finite() {
                break;
            }
            if corr < opt.tol {
                ok = true;
                break;
            }
        }
        if !ok {
            return Err(StructureError::NewtonFailed {
                t_s: sys.state.t,
                step: step - 1,
                dt_s: 0.0,
                iterations: opt.max_iter,
                residual: last.0,
                correction: last.1,
            });
        }
    }
    set_spin_kinematics(sys, opt.spin);
    Ok(total)
}

impl Triplets {
    /// Diagonal entries (summed).
    pub fn to_diag(&self) -> Vec<f64> {
        let mut d = vec![0.0; self.n];
        for e in &self.t {
            if e.row == e.col {
                d[e.row] += e.val;
            }
        }
        d
    }
}
