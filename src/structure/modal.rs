//! Linearization and eigen analysis.
//!
//! # Equations
//! About the current state (usually a static or steady-spin equilibrium from
//! [`super::statics`]) the perturbation `dq` obeys `M dq'' + C dq' + K dq + B^T dlambda = 0`,
//! `B dq = 0`, with `M = dr/dvd`, `C = dr/dv` (gyroscopic terms included),
//! `K = dr/dq + sum lambda_i Phi_i,qq`. With a steady spin `Omega` the perturbation is written in
//! the co-rotating frame (valid when every node turns with the spin): `C += M G`,
//! `G = blockdiag(2 Omega~, Omega~)` (Coriolis), `K += C_x Omega~ + M_x Omega~^2` (centrifugal
//! softening, plus the stiffening from the prestress already in `K`).
//!
//! # Method
//! The constraints are eliminated with an orthonormal null-space basis `N` of `B` (eigenvectors
//! of `B^T B` with zero eigenvalue), and the reduced quadratic problem is solved in first-order
//! form, shift-inverted (`[-K^-1 C, -K^-1 M; I, 0]`, whose largest eigenvalues `1/s` are the
//! lowest modes) with faer's dense nonsymmetric eigensolver; massless degrees of freedom are
//! allowed. Each mode is
//! classified by the distribution of its kinetic energy over the nodes' local (section) axes:
//! translation along axis 1 and rotation about axis 1 are `axial` and `torsion`, translation along
//! 3 and rotation about 2 are `flap`, translation along 2 and rotation about 3 are `lag`; a mode
//! whose beam strain energy is below 5 % of its kinetic energy is `rigid`.
//!
//! **Tracking over a parameter** ([`track_branches`], the fan diagram of `hhc mbd fan`): the
//! modes at consecutive parameter values are paired by the modal assurance criterion
//! `MAC(a, b) = |a^H b|^2 / (|a|^2 |b|^2)` (Allemang & Brown 1982), greedily from the largest
//! MAC down, one-to-one, accepting pairs with MAC >= [`MAC_MIN`]; a mode left unpaired starts a new
//! branch. Crossing modes of different shape (an uncoupled flap and lag mode) so stay on their
//! branches where sorting by frequency would swap them.
//!
//! With super-elements ([`super::superelement`]) the matrices have `6 n_nodes + n_modal` rows:
//! the node DOFs, then the modal coordinates; their constant M, C, K enter as they are (rotation
//! columns times `T(theta)^-1`, the identity at the reference), K also into `k_elastic`; mode
//! shapes carry the modal coordinates after the node DOFs. With `spin` the super-element's
//! matrices get no spin terms (it does not rotate).

use super::assembly::{constraint_outputs, element_outputs};
use super::rotation::skew;
use super::statics::spin_tangent;
use super::superelement::superelement_outputs;
use super::{StructureError, System};
use faer::Mat;
use nalgebra::{Complex, DMatrix, DVector, Vector3};

/// Linearized matrices (6 per node) and the constraint Jacobian.
#[derive(Debug, Clone)]
pub struct Linearization {
    /// Mass matrix.
    pub m: DMatrix<f64>,
    /// Damping matrix (gyroscopic and Coriolis terms included).
    pub c: DMatrix<f64>,
    /// Stiffness matrix (geometric, centrifugal and constraint terms included).
    pub k: DMatrix<f64>,
    /// Elastic (material) stiffness of the beams.
    pub k_elastic: DMatrix<f64>,
    /// Constraint Jacobian (rows: equations).
    pub b: DMatrix<f64>,
}

/// Linearize about the current state; `spin` (rad/s) writes it in the co-rotating frame.
pub fn linearize(sys: &System, spin: Option<Vector3<f64>>) -> Linearization {
    let nn6 = 6 * sys.nodes.len();
    let nd = nn6 + sys.n_modal_unknowns();
    let nc = sys.n_constraints();
    let mut m = DMatrix::zeros(nd, nd);
    let mut c = DMatrix::zeros(nd, nd);
    let mut k = DMatrix::zeros(nd, nd);
    let mut ke = DMatrix::zeros(nd, nd);
    for o in element_outputs(sys) {
        let kt = spin_tangent(&o, spin);
        let mut cc = o.c.clone();
        if let Some(w) = spin {
            let sw = skew(&w);
            for b in 0..o.nodes.len() {
                let t = o.m.columns(6 * b, 3) * (sw * 2.0);
                let mut col = cc.columns_mut(6 * b, 3);
                col += t;
                let r = o.m.columns(6 * b + 3, 3) * sw;
                let mut col = cc.columns_mut(6 * b + 3, 3);
                col += r;
            }
        }
        for (a, &ia) in o.nodes.iter().enumerate() {
            for (b, &ib) in o.nodes.iter().enumerate() {
                let (ra, rb) = ((6 * a, 6 * b), (6 * ia, 6 * ib));
                let mut v = m.view_mut(rb, (6, 6));
                v += o.m.view(ra, (6, 6));
                let mut v = c.view_mut(rb, (6, 6));
                v += cc.view(ra, (6, 6));
                let mut v = k.view_mut(rb, (6, 6));
                v += kt.view(ra, (6, 6));
                if let Some(e) = &o.k_elastic {
                    let mut v = ke.view_mut(rb, (6, 6));
                    v += e.view(ra, (6, 6));
                }
            }
        }
    }
    // super-element coordinates: node DOFs as they are, modal ones shifted past the multipliers
    let shift = sys.modal_base() - nn6;
    for o in superelement_outputs(sys) {
        let idx: Vec<usize> = o
            .dofs
            .iter()
            .map(|&g| if g < nn6 { g } else { g - shift })
            .collect();
        for (i, &gi) in idx.iter().enumerate() {
            for (j, &gj) in idx.iter().enumerate() {
                m[(gi, gj)] += o.m[(i, j)];
                c[(gi, gj)] += o.c[(i, j)];
                k[(gi, gj)] += o.k[(i, j)];
                ke[(gi, gj)] += o.k_elastic[(i, j)];
            }
        }
    }
    let cons = constraint_outputs(sys, sys.state.t, &sys.state.lambda);
    for &(a, b, v) in &cons.hess {
        k[(a, b)] += v;
    }
    let mut bm = DMatrix::zeros(nc, nd);
    for &(i, d, v) in &cons.jac {
        bm[(i - nn6, d)] += v;
    }
    Linearization {
        m,
        c,
        k,
        k_elastic: ke,
        b: bm,
    }
}

/// Class of a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModeKind {
    /// Out-of-plane bending (local axis 3).
    Flap,
    /// In-plane bending (local axis 2).
    Lag,
    /// Twist about local axis 1.
    Torsion,
    /// Extension along local axis 1.
    Axial,
    /// Little beam strain energy (rigid-body or hinge mode).
    Rigid,
}

impl ModeKind {
    /// Lower-case name.
    pub fn name(&self) -> &'static str {
        match self {
            ModeKind::Flap => "flap",
            ModeKind::Lag => "lag",
            ModeKind::Torsion => "torsion",
            ModeKind::Axial => "axial",
            ModeKind::Rigid => "rigid",
        }
    }
}

/// One mode.
#[derive(Debug, Clone)]
pub struct Mode {
    /// Undamped natural frequency |s| / 2 pi (Hz).
    pub frequency_hz: f64,
    /// Damping ratio -Re(s)/|s|.
    pub damping_ratio: f64,
    /// Frequency per rev (`frequency / reference`), NaN without a reference speed.
    pub per_rev: f64,
    /// Class.
    pub kind: ModeKind,
    /// Kinetic-energy fractions: flap, lag, torsion, axial.
    pub fractions: [f64; 4],
    /// Beam strain energy over kinetic energy.
    pub strain_fraction: f64,
    /// Mode shape (6 per node, complex, max-normalised).
    pub shape: Vec<Complex<f64>>,
}

/// The `n_modes` lowest modes of `lin`; `rev_hz` (Hz) gives the per-rev column.
pub fn modes(
    sys: &System,
    lin: &Linearization,
    n_modes: usize,
    rev_hz: Option<f64>,
) -> Result<Vec<Mode>, StructureError> {
    let nd = lin.m.nrows();
    // null-space basis of B
    let nb = if lin.b.nrows() == 0 {
        DMatrix::identity(nd, nd)
    } else {
        let btb = lin.b.transpose() * &lin.b;
        let eig = btb.symmetric_eigen();
        let emax = eig.eigenvalues.amax().max(1e-300);
        let cols: Vec<usize> = (0..nd)
            .filter(|&i| eig.eigenvalues[i].abs() < 1e-10 * emax)
            .collect();
        let mut n = DMatrix::zeros(nd, cols.len());
        for (j, &i) in cols.iter().enumerate() {
            n.set_column(j, &eig.eigenvectors.column(i));
        }
        n
    };
    let r = nb.ncols();
    if r == 0 {
        return Ok(vec![]);
    }
    let mr = nb.transpose() * &lin.m * &nb;
    let cr = nb.transpose() * &lin.c * &nb;
    let kr = nb.transpose() * &lin.k * &nb;
    // shift-invert: s = sigma + 1/mu, mu eigenvalues of [[-K'^-1 C', -K'^-1 M], [I, 0]] with
    // C' = C + 2 sigma M, K' = K + sigma C + sigma^2 M. The lowest modes dominate the spectrum of
    // the inverse, so they are accurate however stiff the highest ones are; sigma = 0 unless K is
    // singular (free rigid-body motion), where a small negative shift is used (its scale from K/M,
    // or from the reference frequency when K is zero).
    let diag_mean = |m: &DMatrix<f64>| (0..r).map(|i| m[(i, i)].abs()).sum::<f64>() / r as f64;
    let lu0 = kr.clone().lu();
    let udiag: Vec<f64> = (0..r).map(|i| lu0.u()[(i, i)].abs()).collect();
    let umax = udiag.iter().cloned().fold(0.0, f64::max);
    let umin = udiag.iter().cloned().fold(f64::INFINITY, f64::min);
    let sigma = if umin > 1e-13 * umax {
        0.0
    } else {
        // Frequency scale of the shift: sqrt(K/M) from the diagonals; with no stiffness at all
        // (a mechanism at rest: every mode rigid) the reference frequency, else 1 rad/s.
        let w = (diag_mean(&kr) / diag_mean(&mr).max(1e-300)).sqrt();
        let w = if w > 0.0 && w.is_finite() {
            w
        } else {
            rev_hz.map_or(1.0, |f| 2.0 * std::f64::consts::PI * f)
        };
        -1e-3 * w
    };
    let c1 = &cr + &mr * (2.0 * sigma);
    let k1 = &kr + &cr * sigma + &mr * (sigma * sigma);
    let lu = k1.lu();
    let kc = lu
        .solve(&c1)
        .ok_or_else(|| StructureError::Singular("shifted stiffness matrix".into()))?;
    let km = lu
        .solve(&mr)
        .ok_or_else(|| StructureError::Singular("shifted stiffness matrix".into()))?;
    let a = Mat::<f64>::from_fn(2 * r, 2 * r, |i, j| {
        if i < r {
            if j < r {
                -kc[(i, j)]
            } else {
                -km[(i, j - r)]
            }
        } else if j == i - r {
            1.0
        } else {
            0.0
        }
    });
    let eig = a
        .eigen()
        .map_err(|e| StructureError::Singular(format!("eigen solver: {e:?}")))?;
    let mu = eig.S();
    let u = eig.U();
    let mumax = (0..2 * r).map(|i| mu[i].norm()).fold(0.0, f64::max);
    let s: Vec<Complex<f64>> = (0..2 * r)
        .map(|i| {
            let m = Complex::new(mu[i].re, mu[i].im);
            if m.norm() <= 1e-12 * mumax {
                Complex::new(f64::INFINITY, 0.0)
            } else {
                Complex::new(sigma, 0.0) + Complex::new(1.0, 0.0) / m
            }
        })
        .collect();
    let mut idx: Vec<usize> = (0..2 * r).filter(|&i| s[i].re.is_finite()).collect();
    // keep one of each conjugate pair: im > 0, or real eigenvalues (overdamped / zero)
    idx.retain(|&i| s[i].im > 0.0 || s[i].im.abs() <= 1e-9 * (s[i].re.abs() + 1e-300));
    idx.sort_by(|&a, &b| {
        s[a].norm()
            .partial_cmp(&s[b].norm())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    // the eigenvector of the inverse problem is [nu u; u] (nu = 1/mu): take the lower half
    let mut out = Vec::new();
    for &i in idx.iter() {
        if out.len() >= n_modes {
            break;
        }
        let lam = s[i];
        let y = DVector::from_fn(r, |k, _| Complex::new(u[(k + r, i)].re, u[(k + r, i)].im));
        let full: DVector<Complex<f64>> = nb.map(|v| Complex::new(v, 0.0)) * y;
        out.push(classify(sys, lin, lam, full, rev_hz));
    }
    Ok(out)
}

fn classify(
    sys: &System,
    lin: &Linearization,
    lam: Complex<f64>,
    mut u: DVector<Complex<f64>>,
    rev_hz: Option<f64>,
) -> Mode {
    let amax = u.iter().fold(0.0f64, |m, z| m.max(z.norm())).max(1e-300);
    u /= Complex::new(amax, 0.0);
    let mc = lin.m.map(|v| Complex::new(v, 0.0));
    let kc = lin.k_elastic.map(|v| Complex::new(v, 0.0));
    let mu = &mc * &u;
    let ku = &kc * &u;
    let mut f = [0.0f64; 4]; // flap, lag, torsion, axial
    for (i, n) in sys.nodes.iter().enumerate() {
        let rt = n.r().transpose().map(|v| Complex::new(v, 0.0));
        let ut = rt * nalgebra::Vector3::new(u[6 * i], u[6 * i + 1], u[6 * i + 2]);
        let ur = rt * nalgebra::Vector3::new(u[6 * i + 3], u[6 * i + 4], u[6 * i + 5]);
        let mt = rt * nalgebra::Vector3::new(mu[6 * i], mu[6 * i + 1], mu[6 * i + 2]);
        let mr = rt * nalgebra::Vector3::new(mu[6 * i + 3], mu[6 * i + 4], mu[6 * i + 5]);
        let e = |a: Complex<f64>, b: Complex<f64>| (a.conj() * b).re.abs();
        f[3] += e(ut[0], mt[0]);
        f[1] += e(ut[1], mt[1]) + e(ur[2], mr[2]);
        f[0] += e(ut[2], mt[2]) + e(ur[1], mr[1]);
        f[2] += e(ur[0], mr[0]);
    }
    let tot: f64 = f.iter().sum::<f64>().max(1e-300);
    for v in &mut f {
        *v /= tot;
    }
    let kin = u
        .iter()
        .zip(mu.iter())
        .map(|(a, b)| (a.conj() * b).re)
        .sum::<f64>()
        * lam.norm_sqr();
    let strain = u
        .iter()
        .zip(ku.iter())
        .map(|(a, b)| (a.conj() * b).re)
        .sum::<f64>();
    let strain_fraction = if kin > 0.0 { strain / kin } else { 0.0 };
    let kind = if strain_fraction < 0.05 {
        ModeKind::Rigid
    } else {
        let k = (0..4)
            .max_by(|&a, &b| f[a].partial_cmp(&f[b]).unwrap_or(std::cmp::Ordering::Equal))
            .unwrap_or(0);
        [
            ModeKind::Flap,
            ModeKind::Lag,
            ModeKind::Torsion,
            ModeKind::Axial,
        ][k]
    };
    let w = lam.norm();
    let hz = w / (2.0 * std::f64::consts::PI);
    Mode {
        frequency_hz: hz,
        damping_ratio: if w > 0.0 { -lam.re / w } else { 0.0 },
        per_rev: rev_hz.map(|r| hz / r).unwrap_or(f64::NAN),
        kind,
        fractions: f,
        strain_fraction,
        shape: u.iter().copied().collect(),
    }
}

/// Smallest MAC accepted as the continuation of a branch.
pub const MAC_MIN: f64 = 0.5;

/// Modal assurance criterion of two shapes, in [0, 1] (0 when either is zero).
pub fn mac(a: &[Complex<f64>], b: &[Complex<f64>]) -> f64 {
    let (mut ab, mut aa, mut bb) = (Complex::new(0.0, 0.0), 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        ab += x.conj() * y;
        aa += x.norm_sqr();
        bb += y.norm_sqr();
    }
    if aa > 0.0 && bb > 0.0 {
        ab.norm_sqr() / (aa * bb)
    } else {
        0.0
    }
}

/// Branch numbers (0-based) of the modes of each parameter step `steps[i]`: the first step's
/// modes start branches 0, 1, ...; each later mode continues the branch of the previous step's
/// mode it pairs with (module docs), or starts the next new branch.
pub fn track_branches(steps: &[Vec<Mode>]) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = Vec::with_capacity(steps.len());
    let mut next_branch = 0;
    for (i, modes) in steps.iter().enumerate() {
        let mut ids: Vec<Option<usize>> = vec![None; modes.len()];
        if i > 0 {
            let prev = &steps[i - 1];
            let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
            for (a, pa) in prev.iter().enumerate() {
                for (b, pb) in modes.iter().enumerate() {
                    let m = mac(&pa.shape, &pb.shape);
                    if m >= MAC_MIN {
                        pairs.push((m, a, b));
                    }
                }
            }
            pairs.sort_by(|x, y| y.0.total_cmp(&x.0));
            let mut used = vec![false; prev.len()];
            for (_, a, b) in pairs {
                if !used[a] && ids[b].is_none() {
                    used[a] = true;
                    ids[b] = Some(out[i - 1][a]);
                }
            }
        }
        let row = ids
            .into_iter()
            .map(|id| {
                id.unwrap_or_else(|| {
                    next_branch += 1;
                    next_branch - 1
                })
            })
            .collect();
        out.push(row);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mode(f: f64, shape: &[f64]) -> Mode {
        Mode {
            frequency_hz: f,
            damping_ratio: 0.0,
            per_rev: f,
            kind: ModeKind::Rigid,
            fractions: [0.0; 4],
            strain_fraction: 0.0,
            shape: shape.iter().map(|&x| Complex::new(x, 0.0)).collect(),
        }
    }

    #[test]
    fn mac_is_one_for_scaled_shapes_and_zero_for_orthogonal() {
        let a = [Complex::new(1.0, 0.0), Complex::new(0.0, 2.0)];
        let b: Vec<Complex<f64>> = a.iter().map(|z| z * Complex::new(0.0, -3.0)).collect();
        assert!((mac(&a, &b) - 1.0).abs() < 1e-15);
        let c = [Complex::new(0.0, 2.0), Complex::new(1.0, 0.0)]; // a^H c = 2i - 2i
        assert!(mac(&a, &c).abs() < 1e-15, "{}", mac(&a, &c));
        assert_eq!(mac(&a, &[Complex::new(0.0, 0.0); 2]), 0.0);
    }

    #[test]
    fn branches_follow_shapes_through_a_crossing() {
        // Two shapes whose frequencies cross between steps 1 and 2 (sorted by frequency the
        // order swaps); a third shape appears at step 2 and starts a new branch.
        let (x, y, z) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
        let steps = vec![
            vec![mode(1.0, &x), mode(2.0, &y)],
            vec![mode(1.6, &x), mode(2.1, &[0.1, 1.0, 0.0])],
            vec![mode(2.2, &[0.0, 1.0, 0.1]), mode(2.4, &x), mode(3.0, &z)],
        ];
        let b = track_branches(&steps);
        assert_eq!(b, vec![vec![0, 1], vec![0, 1], vec![1, 0, 2]]);
    }
}
