//! The reduced structure as a super-element of the multibody model (thesis ch. 4: DYMORE2's
//! "modal super element").
//!
//! Coordinates: `q = [u_1, theta_1, ..., u_nb, theta_nb, eta_1 .. eta_nm]`, where `u_k`, `theta_k`
//! are the displacement (m) and small rotation vector (rad) of boundary node k, in the global axes
//! of the FE model, measured from the reference (undeformed) configuration, and `eta_j` are the
//! modal coordinates (columns of T scaled to unit largest displacement, m). The physical field is
//! `x = T q`.
//!
//! Use in the multibody solver: `hhc::structure::System::add_superelement`. Following
//! docs/architecture.md's `cms -> structure` direction, the data type and its construction from
//! reduced matrices live in `crate::structure::superelement` (re-exported here); this module adds
//! [`SuperElement::from_reduction`], [`SuperElement::internal_force`] and
//! [`SuperElement::rigid_translation_mass`]:
//! - boundary node k is tied to multibody node `mb_node` (the shaft base): the node's
//!   displacement and rotation vector `log(R R0^T)` from the reference are `u_k`, `theta_k`
//!   (small rotations; the FE model's axes must be the multibody global axes);
//! - the modal coordinates `eta` are extra unknowns of the multibody system (after the node
//!   DOFs and the Lagrange multipliers);
//! - the super-element contributes the generalized inertia force `M q''` and the elastic and
//!   damping forces `f = K q + C q'` to the equations of its coordinates, and the tangent
//!   matrices `M`, `C`, `K` (constant) to the Jacobian of time integration, statics and the
//!   modal linearization;
//! - a force `F` applied at a full-model DOF d enters as `T[d, :]' F` (apply it at a boundary
//!   node to use it in the multibody model).
//!
//! The model is linear about a fixed reference: valid for small fuselage motion (the rotor on an
//! elastically supported airframe). Large rigid-body motion needs a floating-frame formulation,
//! which this data type does not provide.
//!
//! Modal damping: with `(K_mm, M_mm)` the modal block and `Psi` its M_mm-normalized eigenvectors
//! (`Psi' K_mm Psi = diag(omega^2)`), `C_mm = M_mm Psi diag(2 zeta_j omega_j) Psi' M_mm`, so
//! each interior mode of the clamped-boundary super-element has the damping ratio zeta_j;
//! boundary rows and columns of C are zero.

use super::reduce::Reduction;
use super::CmsError;
use crate::structure::{NodeId, StructureError};
use nalgebra::DVector;

pub use crate::structure::superelement::{BoundaryTie, SuperElement};

impl SuperElement {
    /// Build from a reduction whose boundary is `6 * ties.len()` DOFs ordered node by node
    /// (u_x, u_y, u_z, theta_x, theta_y, theta_z). `ties[k] = (mb_node, position)`.
    /// `zeta` is the modal damping ratio of each interior mode (empty: undamped; one value: the
    /// same for all).
    pub fn from_reduction(
        red: &Reduction,
        ties: &[(NodeId, [f64; 3])],
        zeta: &[f64],
    ) -> Result<Self, CmsError> {
        let nb = red.n_boundary();
        if nb != 6 * ties.len() {
            return Err(CmsError::Input(format!(
                "the reduction has {nb} boundary DOFs; {} tied nodes need {}",
                ties.len(),
                6 * ties.len()
            )));
        }
        Self::from_matrices(red.mass.clone(), red.stiffness.clone(), ties, zeta).map_err(
            |e| match e {
                StructureError::Invalid(m) => CmsError::Input(m),
                StructureError::Singular(m) => CmsError::NotPositiveDefinite(m),
                o => CmsError::Numerical(o.to_string()),
            },
        )
    }

    /// Elastic plus damping force `K q + C q'` (the super-element's internal force).
    pub fn internal_force(&self, q: &[f64], qd: &[f64]) -> Result<Vec<f64>, CmsError> {
        let n = self.n();
        if q.len() != n || qd.len() != n {
            return Err(CmsError::Input(format!(
                "q has {} and q' has {} entries; the super-element has {n} coordinates",
                q.len(),
                qd.len()
            )));
        }
        let f = &self.stiffness * DVector::from_column_slice(q)
            + &self.damping * DVector::from_column_slice(qd);
        Ok(f.as_slice().to_vec())
    }

    /// Mass (kg) seen by a unit rigid translation of every boundary node along `axis`
    /// (0 = x, 1 = y, 2 = z) with zero rotations and zero modal coordinates: the structure's total
    /// mass when the boundary restrains the rigid-body motion (T maps that vector to the exact
    /// rigid translation).
    pub fn rigid_translation_mass(&self, axis: usize) -> f64 {
        let mut x = DVector::zeros(self.n());
        for t in &self.ties {
            x[t.first + axis.min(2)] = 1.0;
        }
        x.dot(&(&self.mass * &x))
    }
}
