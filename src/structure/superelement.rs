//! The CMS super-element ([`SuperElement`], built by `crate::cms::superelement`) as an element of the
//! multibody [`System`]: a reduced (Guyan, Craig-Bampton or Herting) linear structure, e.g. a
//! flexible fuselage, whose boundary nodes are tied to multibody nodes (the shaft base).
//!
//! # Equations
//! The super-element's coordinates are `q = [u_1, theta_1, ..., u_nb, theta_nb, eta]`:
//! - `u_k = x - x0` of the tied multibody node (m, global axes);
//! - `theta_k = log(R R0^T)`, the spatial rotation vector from the node's reference orientation
//!   to its current one (rad, global axes). For small rotations this is the usual FE rotation
//!   DOF; its variation is `dtheta = T(theta)^-1 dphi` for the solver's spatial rotation
//!   variation `dphi` ([`super::rotation::tangent_inv`]);
//! - the modal coordinates `eta` (m, columns of T scaled to unit largest displacement): extra
//!   unknowns of the system, stored after the node DOFs and the Lagrange multipliers
//!   (global index `6 n_nodes + n_constraints + offset + j`), with their own velocities,
//!   accelerations and generalized-alpha pseudo-accelerations.
//!
//! The super-element adds to the residual of its coordinates
//!
//! ```text
//! f = M qdd + C qd + K q - lf M g_r,     qd_b = [xdot; omega],  qdd_b = [xddot; omegadot]
//! ```
//!
//! (small-rotation linearization: the boundary rates are the node's translational velocity and
//! spatial angular velocity; `g_r` puts the gravity vector on every boundary translation, zero
//! elsewhere, which is the gravity load `T' M_full g` when the boundary restrains the rigid-body
//! motion so that T maps a uniform boundary translation to the exact rigid translation; `lf` is
//! [`super::SolverState::load_factor`]). Its derivatives are the constant `M = df/dqdd`,
//! `C = df/dqd` and `K = df/dq` with the columns of each boundary rotation multiplied by
//! `T(theta_k)^-1`; the
//! solvers combine them exactly as for the other elements (the iteration matrix
//! `K + (gamma' C + beta' M) T^-1` of [`super::integrator`], the static tangent of
//! [`super::statics`], the linearization of [`super::modal`]). About the reference the
//! contributions are the reduced `M`, `C`, `K` themselves, so the multibody modal analysis of the
//! super-element reproduces the reduced model's frequencies.
//!
//! The model is linear about a fixed reference (small fuselage motion, no floating frame). The
//! steady-spin options of statics and the co-rotating linearization assume every node spins: they
//! do not apply to a model with a super-element (statics reports an error; the linearization adds
//! the super-element's matrices without spin terms).
//!
//! Dependency direction (docs/architecture.md: `cms -> structure`): the data type [`SuperElement`]
//! and its construction from reduced matrices with modal damping ([`SuperElement::from_matrices`])
//! live here; `crate::cms::superelement` re-exports them and adds `SuperElement::from_reduction`
//! from a `cms::Reduction`. `structure` does not use `cms`.
//!
//! Modal damping: with `(K_mm, M_mm)` the modal block and `Psi` its M_mm-normalized
//! eigenvectors (`Psi' K_mm Psi = diag(omega^2)`), `C_mm = M_mm Psi diag(2 zeta_j omega_j) Psi'
//! M_mm`, so each interior mode of the clamped-boundary super-element has the damping ratio
//! zeta_j; boundary rows and columns of C are zero.

use super::rotation::{log_quat, tangent_inv};
use super::sparse::Triplets;
use super::{NodeId, StructureError, System};
use nalgebra::{DMatrix, DVector, SymmetricEigen, Vector3};

/// A boundary node tied to a multibody node.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryTie {
    /// The multibody node.
    pub mb_node: NodeId,
    /// Index of the first of this node's six coordinates in `q` (u_x, u_y, u_z, theta_x,
    /// theta_y, theta_z).
    pub first: usize,
    /// Reference position of the node (m).
    pub position_m: [f64; 3],
}

/// A linear super-element.
#[derive(Debug, Clone)]
pub struct SuperElement {
    /// Boundary ties.
    pub ties: Vec<BoundaryTie>,
    /// Number of boundary coordinates (6 per tie).
    pub n_boundary: usize,
    /// Number of modal coordinates.
    pub n_modal: usize,
    /// Mass matrix (kg, kg m, kg m^2 blocks).
    pub mass: DMatrix<f64>,
    /// Stiffness matrix.
    pub stiffness: DMatrix<f64>,
    /// Damping matrix (zero without modal damping).
    pub damping: DMatrix<f64>,
    /// Frequencies (Hz) of the clamped-boundary modal block, ascending.
    pub interior_frequencies_hz: Vec<f64>,
}

impl SuperElement {
    /// Build from reduced matrices (e.g. the `M.mtx`, `K.mtx` written by `hhc cms reduce`) whose
    /// first `6 * ties.len()` coordinates are the boundary DOFs node by node and the rest modal
    /// coordinates; `ties` and `zeta` as in `SuperElement::from_reduction` (in `crate::cms::superelement`).
    pub fn from_matrices(
        mass: DMatrix<f64>,
        stiffness: DMatrix<f64>,
        ties: &[(NodeId, [f64; 3])],
        zeta: &[f64],
    ) -> Result<Self, StructureError> {
        let n = mass.nrows();
        let nb = 6 * ties.len();
        if mass.ncols() != n || stiffness.nrows() != n || stiffness.ncols() != n {
            return Err(StructureError::Invalid(format!(
                "reduced M is {} x {} and K is {} x {} (both must be the same square size)",
                mass.nrows(),
                mass.ncols(),
                stiffness.nrows(),
                stiffness.ncols()
            )));
        }
        if nb == 0 || nb > n {
            return Err(StructureError::Invalid(format!(
                "{} tied nodes need {nb} boundary DOFs; the reduced model has {n} (1..={} nodes)",
                ties.len(),
                n / 6
            )));
        }
        let nm = n - nb;
        let mmm = mass.view((nb, nb), (nm, nm)).clone_owned();
        let kmm = stiffness.view((nb, nb), (nm, nm)).clone_owned();
        let (freqs, psi) = if nm > 0 {
            // M_mm-orthonormal eigenvectors of the modal block
            let chol = nalgebra::Cholesky::new(mmm.clone()).ok_or_else(|| {
                StructureError::Singular(
                    "the modal block of the reduced mass is not positive definite".into(),
                )
            })?;
            let l = chol.l();
            let li = l
                .clone()
                .try_inverse()
                .ok_or_else(|| StructureError::Singular("singular modal mass factor".into()))?;
            let a = &li * &kmm * li.transpose();
            let eig = SymmetricEigen::new((&a + a.transpose()) * 0.5);
            let mut order: Vec<usize> = (0..nm).collect();
            order.sort_by(|&x, &y| eig.eigenvalues[x].total_cmp(&eig.eigenvalues[y]));
            let mut psi = DMatrix::zeros(nm, nm);
            let mut f = Vec::new();
            for (c, &i) in order.iter().enumerate() {
                psi.column_mut(c)
                    .copy_from(&(li.transpose() * eig.eigenvectors.column(i)));
                f.push(eig.eigenvalues[i].max(0.0).sqrt() / (2.0 * std::f64::consts::PI));
            }
            (f, psi)
        } else {
            (Vec::new(), DMatrix::zeros(0, 0))
        };
        let n = nb + nm;
        let mut damping = DMatrix::zeros(n, n);
        if !zeta.is_empty() && nm > 0 {
            if zeta.len() != 1 && zeta.len() != nm {
                return Err(StructureError::Invalid(format!(
                    "{} damping ratios given for {nm} modes (give 1 or {nm})",
                    zeta.len()
                )));
            }
            if let Some(z) = zeta.iter().find(|z| !(**z >= 0.0 && z.is_finite())) {
                return Err(StructureError::Invalid(format!(
                    "modal damping ratio {z} must be finite and >= 0"
                )));
            }
            let d = DVector::from_fn(nm, |j, _| {
                let z = if zeta.len() == 1 { zeta[0] } else { zeta[j] };
                2.0 * z * 2.0 * std::f64::consts::PI * freqs[j]
            });
            let mp = &mmm * &psi;
            let cmm = &mp * DMatrix::from_diagonal(&d) * mp.transpose();
            damping.view_mut((nb, nb), (nm, nm)).copy_from(&cmm);
        }
        Ok(Self {
            ties: ties
                .iter()
                .enumerate()
                .map(|(k, &(mb_node, position_m))| BoundaryTie {
                    mb_node,
                    first: 6 * k,
                    position_m,
                })
                .collect(),
            n_boundary: nb,
            n_modal: nm,
            mass,
            stiffness,
            damping,
            interior_frequencies_hz: freqs,
        })
    }

    /// Number of coordinates.
    pub fn n(&self) -> usize {
        self.n_boundary + self.n_modal
    }
}

/// A super-element mounted in a [`System`] with the state of its modal coordinates.
#[derive(Debug, Clone)]
pub struct MountedSuperElement {
    /// The reduced model (ties name the multibody nodes).
    pub se: SuperElement,
    /// Modal coordinates eta (m).
    pub eta: Vec<f64>,
    /// Modal velocities (m/s).
    pub eta_d: Vec<f64>,
    /// Modal accelerations (m/s^2).
    pub eta_dd: Vec<f64>,
    /// Generalized-alpha pseudo-accelerations of the modal coordinates.
    pub eta_a: Vec<f64>,
}

/// A super-element's contribution at the current state.
#[derive(Debug, Clone)]
pub struct SeOut {
    /// Global unknown index of each super-element coordinate.
    pub dofs: Vec<usize>,
    /// Residual contribution `M qdd + C qd + K q - lf M g_r`.
    pub f: DVector<f64>,
    /// df/dvd.
    pub m: DMatrix<f64>,
    /// df/dv.
    pub c: DMatrix<f64>,
    /// df/dq (rotation columns times `T(theta)^-1`).
    pub k: DMatrix<f64>,
    /// Constant reduced stiffness (for strain energies).
    pub k_elastic: DMatrix<f64>,
    /// (first column of a boundary rotation, multibody node).
    pub rot_cols: Vec<(usize, usize)>,
}

impl SeOut {
    /// Add `a` scattered to the global unknowns.
    pub fn scatter(&self, tr: &mut Triplets, a: &DMatrix<f64>) {
        for (i, &gi) in self.dofs.iter().enumerate() {
            for (j, &gj) in self.dofs.iter().enumerate() {
                tr.add(gi, gj, a[(i, j)]);
            }
        }
    }
    /// Add `f` to the global residual.
    pub fn add_residual(&self, r: &mut [f64]) {
        for (i, &gi) in self.dofs.iter().enumerate() {
            r[gi] += self.f[i];
        }
    }
    /// `(gamma' C + beta' M)` with the rotation columns times `tinv[node]`, plus `K`: the
    /// generalized-alpha iteration-matrix block.
    pub fn iteration_matrix(
        &self,
        gp: f64,
        bp: f64,
        tinv: &[nalgebra::Matrix3<f64>],
    ) -> DMatrix<f64> {
        let mut m = &self.c * gp + &self.m * bp;
        for &(col, node) in &self.rot_cols {
            let cols = m.columns(col, 3) * tinv[node];
            m.columns_mut(col, 3).copy_from(&cols);
        }
        m + &self.k
    }
}

impl MountedSuperElement {
    /// Check `se` against the nodes of `sys` and mount it ([`System::add_superelement`]): its
    /// ties name existing nodes (distinct; the tie's `position_m` must be the node's reference
    /// position within 1e-6 of the model's length scale, at least 1e-6 m) and cover the boundary
    /// coordinates `0..n_boundary` in blocks of 6; M, C, K must be square, of size
    /// `n_boundary + n_modal`, finite, and M and K symmetric. The modal coordinates start at zero.
    pub(crate) fn mount(sys: &System, se: SuperElement) -> Result<Self, StructureError> {
        let n = se.n();
        let bad = |m: String| Err(StructureError::Invalid(format!("super-element: {m}")));
        for (name, a) in [
            ("mass", &se.mass),
            ("stiffness", &se.stiffness),
            ("damping", &se.damping),
        ] {
            if a.nrows() != n || a.ncols() != n {
                return bad(format!(
                    "{name} matrix is {} x {}; the super-element has {n} coordinates ({} boundary + {} modal)",
                    a.nrows(),
                    a.ncols(),
                    se.n_boundary,
                    se.n_modal
                ));
            }
            if a.iter().any(|v| !v.is_finite()) {
                return bad(format!("{name} matrix has a non-finite entry"));
            }
        }
        for (name, a) in [("mass", &se.mass), ("stiffness", &se.stiffness)] {
            let amax = a.amax().max(1e-300);
            let asym = (a - a.transpose()).amax();
            if asym > 1e-8 * amax {
                return bad(format!(
                    "{name} matrix is not symmetric (max |A - A'| = {asym:.3e}, max |A| = {amax:.3e})"
                ));
            }
        }
        if se.n_boundary != 6 * se.ties.len() {
            return bad(format!(
                "{} boundary coordinates but {} ties (6 each)",
                se.n_boundary,
                se.ties.len()
            ));
        }
        let mut covered = vec![false; se.n_boundary];
        let mut nodes = Vec::new();
        let tol = 1e-6 * sys.length_scale().max(1.0);
        for (k, t) in se.ties.iter().enumerate() {
            sys.check_node(t.mb_node, "super-element tie node")?;
            if nodes.contains(&t.mb_node) {
                return bad(format!("tie {k}: node {} is tied twice", t.mb_node));
            }
            nodes.push(t.mb_node);
            if t.first % 6 != 0 || t.first + 6 > se.n_boundary || covered[t.first] {
                return bad(format!(
                    "tie {k}: first coordinate {} must be a free multiple of 6 below {}",
                    t.first, se.n_boundary
                ));
            }
            covered[t.first..t.first + 6].fill(true);
            let x0 = sys.node(t.mb_node).x0;
            let p = Vector3::from(t.position_m);
            if (x0 - p).norm() > tol {
                return bad(format!(
                    "tie {k}: boundary node at {:?} m but multibody node {} is at [{}, {}, {}] m (limit {tol:.1e} m)",
                    t.position_m, t.mb_node, x0[0], x0[1], x0[2]
                ));
            }
        }
        let nm = se.n_modal;
        Ok(Self {
            se,
            eta: vec![0.0; nm],
            eta_d: vec![0.0; nm],
            eta_dd: vec![0.0; nm],
            eta_a: vec![0.0; nm],
        })
    }
}

/// Elastic energy `q' K q / 2` (J) of the super-elements of `sys`.
pub fn strain_energy(sys: &System) -> f64 {
    superelement_outputs(sys)
        .iter()
        .map(|o| {
            let q = se_coordinates(sys, o);
            0.5 * q.dot(&(&o.k_elastic * &q))
        })
        .sum()
}

/// Coordinates `q` of a super-element output (see the module doc).
fn se_coordinates(sys: &System, o: &SeOut) -> DVector<f64> {
    let mut q = DVector::zeros(o.dofs.len());
    let base = sys.modal_base();
    for (i, &g) in o.dofs.iter().enumerate() {
        if g < 6 * sys.nodes.len() {
            let n = &sys.nodes[g / 6];
            let c = g % 6;
            q[i] = if c < 3 {
                n.x[c] - n.x0[c]
            } else {
                log_quat(&(n.q * n.q0.inverse()))[c - 3]
            };
        } else {
            q[i] = modal_value(sys, g - base, |s| &s.eta);
        }
    }
    q
}

fn modal_value(sys: &System, mut k: usize, f: impl Fn(&MountedSuperElement) -> &Vec<f64>) -> f64 {
    for s in &sys.superelements {
        let v = f(s);
        if k < v.len() {
            return v[k];
        }
        k -= v.len();
    }
    0.0
}

/// Evaluate every super-element at the current state.
pub fn superelement_outputs(sys: &System) -> Vec<SeOut> {
    let base = sys.modal_base();
    let mut off = 0;
    let mut out = Vec::with_capacity(sys.superelements.len());
    for s in &sys.superelements {
        let se = &s.se;
        let n = se.n();
        let nb = se.n_boundary;
        let mut dofs = vec![0; n];
        let (mut q, mut qd, mut qdd) = (DVector::zeros(n), DVector::zeros(n), DVector::zeros(n));
        let mut g = DVector::zeros(n);
        let mut rot_cols = Vec::new();
        let mut k = se.stiffness.clone();
        for t in &se.ties {
            let node = sys.node(t.mb_node);
            let theta = log_quat(&(node.q * node.q0.inverse()));
            let u = node.x - node.x0;
            for c in 0..6 {
                dofs[t.first + c] = 6 * t.mb_node.index() + c;
                q[t.first + c] = if c < 3 { u[c] } else { theta[c - 3] };
                qd[t.first + c] = node.v[c];
                qdd[t.first + c] = node.vd[c];
            }
            for c in 0..3 {
                g[t.first + c] = sys.gravity[c];
            }
            let ti = tangent_inv(&theta);
            let cols = se.stiffness.columns(t.first + 3, 3) * ti;
            k.columns_mut(t.first + 3, 3).copy_from(&cols);
            rot_cols.push((t.first + 3, t.mb_node.index()));
        }
        for j in 0..se.n_modal {
            dofs[nb + j] = base + off + j;
            q[nb + j] = s.eta[j];
            qd[nb + j] = s.eta_d[j];
            qdd[nb + j] = s.eta_dd[j];
        }
        off += se.n_modal;
        let f = &se.mass * (qdd - g * sys.state.load_factor) + &se.damping * qd + &se.stiffness * q;
        out.push(SeOut {
            dofs,
            f,
            m: se.mass.clone(),
            c: se.damping.clone(),
            k,
            k_elastic: se.stiffness.clone(),
            rot_cols,
        });
    }
    out
}
