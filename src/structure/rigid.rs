//! Rigid bodies and the inertia kernel shared with the beams.
//!
//! A body at a reference point `x` (its node) with orientation `R`, mass `m`, c.g. offset `c_b`
//! (body frame) and inertia `J_cg` about the c.g. (body frame). With the spatial first moment
//! `s = m R c_b` and the spatial inertia about the node `rho = R (J_cg + m (c_b.c_b I - c_b c_b^T)) R^T`,
//! the inertia force (Newton-Euler about the node, spatial angular velocity `w`) is
//!
//! ```text
//! f_x = m xdd + wd x s + w x (w x s)
//! f_r = s x xdd + rho wd + w x (rho w)
//! ```
//!
//! and [`inertia`] returns it with its exact derivatives with respect to the accelerations
//! (mass matrix), the velocities (gyroscopic matrix) and the rotation (through `s` and `rho`).

use super::rotation::skew;
use super::{NodeId, StructureError, V6};
use nalgebra::{Matrix3, Matrix6, Vector3};

/// Inertia force and its derivatives at one point.
pub struct InertiaOut {
    /// `[f_x; f_r]`.
    pub f: V6,
    /// d f / d [xdd; wd].
    pub m: Matrix6<f64>,
    /// d f / d [xd; w].
    pub g: Matrix6<f64>,
    /// d f / d [x; phi] (spatial rotation variation).
    pub k: Matrix6<f64>,
}

/// Inertia force of mass `m` (kg), spatial first moment `s` (kg m) and spatial inertia `rho`
/// about the point (kg m^2) for acceleration `xdd`, angular velocity `w` and acceleration `wd`.
pub fn inertia(
    m: f64,
    s: &Vector3<f64>,
    rho: &Matrix3<f64>,
    xdd: &Vector3<f64>,
    w: &Vector3<f64>,
    wd: &Vector3<f64>,
) -> InertiaOut {
    let sk_s = skew(s);
    let sk_w = skew(w);
    let sk_wd = skew(wd);
    let rw = rho * w;
    let f1 = xdd * m + wd.cross(s) + w.cross(&w.cross(s));
    let f2 = s.cross(xdd) + rho * wd + w.cross(&rw);
    let mut f = V6::zeros();
    f.fixed_rows_mut::<3>(0).copy_from(&f1);
    f.fixed_rows_mut::<3>(3).copy_from(&f2);
    let mut mm = Matrix6::zeros();
    mm.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * m));
    mm.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-sk_s));
    mm.fixed_view_mut::<3, 3>(3, 0).copy_from(&sk_s);
    mm.fixed_view_mut::<3, 3>(3, 3).copy_from(rho);
    let mut g = Matrix6::zeros();
    g.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&(-skew(&w.cross(s)) - sk_w * sk_s));
    g.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(sk_w * rho - skew(&rw)));
    let mut k = Matrix6::zeros();
    k.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&(-(sk_wd + sk_w * sk_w) * sk_s));
    let krr =
        skew(xdd) * sk_s + (rho * sk_wd - skew(&(rho * wd))) + sk_w * (rho * sk_w - skew(&rw));
    k.fixed_view_mut::<3, 3>(3, 3).copy_from(&krr);
    InertiaOut { f, m: mm, g, k }
}

/// A rigid body attached to a node.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidBody {
    /// The node (the body's reference point).
    pub node: NodeId,
    /// Mass (kg).
    pub mass: f64,
    /// C.g. offset from the node, body frame (m).
    pub cg: Vector3<f64>,
    /// Inertia tensor about the c.g., body frame (kg m^2).
    pub inertia_cg: Matrix3<f64>,
}

impl RigidBody {
    /// Validate mass >= 0 and a symmetric positive semi-definite inertia.
    pub fn validate(&self) -> Result<(), StructureError> {
        if !(self.mass >= 0.0 && self.mass.is_finite()) {
            return Err(StructureError::Invalid(format!(
                "rigid body mass {} kg (must be finite and >= 0)",
                self.mass
            )));
        }
        let j = &self.inertia_cg;
        if (j - j.transpose()).norm() > 1e-12 * j.norm().max(1e-300)
            || j.iter().any(|v| !v.is_finite())
        {
            return Err(StructureError::Invalid(
                "rigid body inertia tensor is not symmetric and finite".into(),
            ));
        }
        let e = j.symmetric_eigenvalues();
        if e.min() < -1e-12 * e.max().abs() {
            return Err(StructureError::Invalid(format!(
                "rigid body inertia has a negative principal moment {}",
                e.min()
            )));
        }
        Ok(())
    }

    /// Spatial first moment `s` (kg m) and inertia about the node `rho` (kg m^2) for rotation `r`.
    pub fn spatial(&self, r: &Matrix3<f64>) -> (Vector3<f64>, Matrix3<f64>) {
        let c = self.cg;
        let j = self.inertia_cg
            + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * self.mass;
        (r * c * self.mass, r * j * r.transpose())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::rotation;

    /// The analytic derivatives of the inertia force match central differences.
    #[test]
    fn inertia_derivatives_match_finite_differences() {
        let m = 2.5;
        let c_b = Vector3::new(0.3, -0.1, 0.2);
        let j_b = Matrix3::new(1.0, 0.1, 0.0, 0.1, 2.0, -0.2, 0.0, -0.2, 1.5);
        let body = RigidBody {
            node: NodeId::from_index(0),
            mass: m,
            cg: c_b,
            inertia_cg: j_b,
        };
        let r0 = rotation::exp(&Vector3::new(0.3, 0.5, -0.4));
        let xdd = Vector3::new(0.5, -1.0, 2.0);
        let w = Vector3::new(1.0, -2.0, 0.7);
        let wd = Vector3::new(-0.3, 0.4, 1.1);
        let eval = |r: &Matrix3<f64>, xdd: &Vector3<f64>, w: &Vector3<f64>, wd: &Vector3<f64>| {
            let (s, rho) = body.spatial(r);
            inertia(m, &s, &rho, xdd, w, wd)
        };
        let base = eval(&r0, &xdd, &w, &wd);
        let h = 1e-6;
        for j in 0..3 {
            let mut e = Vector3::zeros();
            e[j] = h;
            let kp = eval(&(rotation::exp(&e) * r0), &xdd, &w, &wd).f;
            let km = eval(&(rotation::exp(&-e) * r0), &xdd, &w, &wd).f;
            let col = (kp - km) / (2.0 * h);
            assert!((col - base.k.column(3 + j)).norm() < 1e-7, "K col {j}");
            let gp = eval(&r0, &xdd, &(w + e), &wd).f;
            let gm = eval(&r0, &xdd, &(w - e), &wd).f;
            assert!(
                ((gp - gm) / (2.0 * h) - base.g.column(3 + j)).norm() < 1e-7,
                "G col {j}"
            );
            let mp = eval(&r0, &(xdd + e), &w, &(wd + e)).f;
            let mm = eval(&r0, &(xdd - e), &w, &(wd - e)).f;
            let want = base.m.column(j) + base.m.column(3 + j);
            assert!(((mp - mm) / (2.0 * h) - want).norm() < 1e-7, "M col {j}");
        }
    }
}
