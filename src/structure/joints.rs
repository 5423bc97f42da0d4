//! Joints: holonomic constraints between two nodes (or a node and the ground).
//!
//! A joint has a point and a frame (axes 1, 2, 3) fixed in each of its two nodes' body frames
//! (for the ground, global). Its equations are built from three primitives, with spatial rotation
//! variations and exact first and second derivatives:
//!
//! - position along a global axis `e`: `Phi = e . (p_B - p_A)`, `p = x + R d`;
//! - dot of two body-fixed directions: `Phi = a . b`, `a = R_A F_A u`, `b = R_B F_B w`,
//!   `dPhi = (a x b) . dphi_A + (b x a) . dphi_B`;
//! - distance along a direction of A: `Phi = a . (p_B - p_A) - s(t)`.
//!
//! | kind | equations |
//! |---|---|
//! | clamp | 3 positions, `a2.b3`, `a3.b1`, `a1.b2` |
//! | revolute (axis 3) | 3 positions, `a1.b3`, `a2.b3`; prescribed angle: `b1 . (cos th a2 - sin th a1) = 0` |
//! | prismatic (axis 3) | `a1.d`, `a2.d`, the 3 rotation locks; prescribed: `a3.d = d0 + s(t)` |
//! | spherical | 3 positions |
//! | universal (axes 1 of A and 2 of B) | 3 positions, `a1.b2` |
//! | constant velocity (axis 3 of each the shaft) | 3 positions, `a2.b1 - a1.b2` |
//!
//! The constant-velocity (homokinetic) joint allows the relative rotations without twist about
//! axis 3: `a2.b1 - a1.b2` is `R_21 - R_12` of the relative rotation `R = F_A^T R_A^T R_B F_B`,
//! four times the axis-3 component of its quaternion's vector part times its scalar part, so it
//! vanishes exactly for the rotations about an axis perpendicular to axis 3 (and, by symmetry,
//! to B's axis 3): the bend of a Rzeppa joint. A shaft turning at a constant rate then turns the
//! tilted output at the same constant rate about its own axis 3, where the universal joint
//! (Cardan) makes it fluctuate at twice the shaft frequency, `w_B / w_A = cos b / (1 - sin^2 b
//! cos^2 psi)` for a bend b (valid for bends below 180 deg).
//!
//! The multipliers enter the residual as `B^T lambda` and, in the Newton matrices, as scaled
//! multipliers (Bottasso, Bauchau & Cardona 2007). A revolute joint may carry a torsional spring
//! and linear damper on the relative angle `alpha = atan2(b1.a2, b1.a1)` (no unwrapping beyond
//! +-pi); its tangent keeps `k g g^T` (g = d alpha / d phi) and drops the torque times dg term.

use super::contrib::{ConstraintOut, ElemOut};
use super::forces::TimeFn;
use super::rotation::skew;
use super::{NodeId, StructureError, System};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// Kind of joint.
#[derive(Debug, Clone, PartialEq)]
pub enum JointKind {
    /// All six relative motions locked.
    Clamp,
    /// Rotation about joint axis 3 free (or prescribed), with an optional spring/damper.
    Revolute {
        /// Torsional stiffness (N m/rad).
        stiffness: f64,
        /// Torsional damping (N m s/rad).
        damping: f64,
        /// Prescribed relative angle (rad) as a function of time.
        angle: Option<TimeFn>,
    },
    /// Translation along joint axis 3 free (or prescribed as `initial + s(t)`, m).
    Prismatic {
        /// Prescribed displacement (m) as a function of time.
        displacement: Option<TimeFn>,
    },
    /// Relative rotation free, points coincide.
    Spherical,
    /// Points coincide, axis 1 of A stays perpendicular to axis 2 of B.
    Universal,
    /// Points coincide, no relative twist about axis 3 (a homokinetic joint: the bend is free,
    /// the output turns at the input's rate).
    ConstantVelocity,
}

impl JointKind {
    /// A revolute joint with no spring, damper or prescribed angle (a free hinge).
    pub fn free_revolute() -> Self {
        JointKind::Revolute {
            stiffness: 0.0,
            damping: 0.0,
            angle: None,
        }
    }

    /// A revolute joint whose angle is prescribed as `omega_rad_s t` (a rotor drive).
    pub fn driven_revolute(omega_rad_s: f64) -> Self {
        JointKind::Revolute {
            stiffness: 0.0,
            damping: 0.0,
            angle: Some(TimeFn::Linear {
                offset: 0.0,
                rate: omega_rad_s,
            }),
        }
    }
}

/// A joint between node A (or the ground) and node B.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Kind.
    pub kind: JointKind,
    /// Node A (`None`: the ground).
    pub node_a: Option<NodeId>,
    /// Node B.
    pub node_b: NodeId,
    /// Joint point in A's body frame (ground: global), m.
    pub offset_a: Vector3<f64>,
    /// Joint point in B's body frame, m.
    pub offset_b: Vector3<f64>,
    /// Joint axes (columns) in A's body frame (ground: global).
    pub frame_a: Matrix3<f64>,
    /// Joint axes (columns) in B's body frame.
    pub frame_b: Matrix3<f64>,
    /// Initial separation along axis 3 (prismatic), m.
    pub d0: f64,
}

type V12 = SVector<f64, 12>;
type M12 = SMatrix<f64, 12, 12>;

struct Kin {
    xa: Vector3<f64>,
    ra: Matrix3<f64>,
    xb: Vector3<f64>,
    rb: Matrix3<f64>,
    poa: Vector3<f64>,
    pob: Vector3<f64>,
}

impl Joint {
    /// A joint at global point `p` with global axes `axes` (columns), built from the nodes'
    /// reference configurations.
    pub fn new(
        sys: &System,
        kind: JointKind,
        node_a: Option<NodeId>,
        node_b: NodeId,
        p: Vector3<f64>,
        axes: Matrix3<f64>,
    ) -> Result<Self, StructureError> {
        if node_b.index() >= sys.nodes.len() || node_a.is_some_and(|a| a.index() >= sys.nodes.len())
        {
            return Err(StructureError::Invalid(format!(
                "joint: node {node_b} or {node_a:?} does not exist"
            )));
        }
        if (axes.transpose() * axes - Matrix3::identity()).norm() > 1e-9 || axes.determinant() < 0.0
        {
            return Err(StructureError::Invalid(
                "joint: axes must be a right-handed orthonormal frame".into(),
            ));
        }
        let (offset_a, frame_a) = match node_a {
            None => (p, axes),
            Some(a) => {
                let r = sys.node(a).q0.to_rotation_matrix().into_inner();
                (r.transpose() * (p - sys.node(a).x0), r.transpose() * axes)
            }
        };
        let rb = sys.node(node_b).q0.to_rotation_matrix().into_inner();
        Ok(Self {
            kind,
            node_a,
            node_b,
            offset_a,
            offset_b: rb.transpose() * (p - sys.node(node_b).x0),
            frame_a,
            frame_b: rb.transpose() * axes,
            d0: 0.0,
        })
    }

    /// Number of constraint equations.
    pub fn n_equations(&self) -> usize {
        match &self.kind {
            JointKind::Clamp => 6,
            JointKind::Revolute { angle, .. } => 5 + usize::from(angle.is_some()),
            JointKind::Prismatic { displacement } => 5 + usize::from(displacement.is_some()),
            JointKind::Spherical => 3,
            JointKind::Universal | JointKind::ConstantVelocity => 4,
        }
    }

    pub(crate) fn validate(&self) -> Result<(), StructureError> {
        if self.node_a == Some(self.node_b) {
            return Err(StructureError::Invalid(format!(
                "joint connects node {} to itself",
                self.node_b
            )));
        }
        match &self.kind {
            JointKind::Revolute {
                stiffness,
                damping,
                angle,
            } => {
                if !(stiffness.is_finite()
                    && damping.is_finite()
                    && *stiffness >= 0.0
                    && *damping >= 0.0)
                {
                    return Err(StructureError::Invalid(format!(
                        "revolute joint: stiffness {stiffness} and damping {damping} must be finite and >= 0"
                    )));
                }
                if let Some(a) = angle {
                    a.validate("revolute joint angle")?;
                }
            }
            JointKind::Prismatic {
                displacement: Some(d),
            } => d.validate("prismatic joint displacement")?,
            _ => {}
        }
        Ok(())
    }

    fn kin(&self, sys: &System) -> Kin {
        let (xa, ra) = match self.node_a {
            None => (Vector3::zeros(), Matrix3::identity()),
            Some(a) => (sys.node(a).x, sys.node(a).r()),
        };
        let nb = sys.node(self.node_b);
        let rb = nb.r();
        Kin {
            xa,
            ra,
            xb: nb.x,
            rb,
            poa: ra * self.offset_a,
            pob: rb * self.offset_b,
        }
    }

    /// Global axes of the joint on A's and B's side.
    fn axes(&self, k: &Kin) -> (Matrix3<f64>, Matrix3<f64>) {
        (k.ra * self.frame_a, k.rb * self.frame_b)
    }

    /// Evaluate the equations: values, Jacobian rows (global rows `6 N + row0 + i`), Hessian.
    pub(crate) fn eval(
        &self,
        sys: &System,
        t: f64,
        lam: &[f64],
        row0: usize,
        out: &mut ConstraintOut,
    ) {
        let k = self.kin(sys);
        let (fa, fb) = self.axes(&k);
        let col = |m: &Matrix3<f64>, i: usize| m.column(i).into_owned();
        let mut eqs: Vec<(f64, V12, M12)> = Vec::with_capacity(6);
        let pos = |eqs: &mut Vec<(f64, V12, M12)>| {
            for i in 0..3 {
                let e = Vector3::ith(i, 1.0);
                eqs.push(dist(&k, &e, false, 0.0));
            }
        };
        let locks = |eqs: &mut Vec<(f64, V12, M12)>| {
            eqs.push(dot(&col(&fa, 1), &col(&fb, 2)));
            eqs.push(dot(&col(&fa, 2), &col(&fb, 0)));
            eqs.push(dot(&col(&fa, 0), &col(&fb, 1)));
        };
        match &self.kind {
            JointKind::Clamp => {
                pos(&mut eqs);
                locks(&mut eqs);
            }
            JointKind::Spherical => pos(&mut eqs),
            JointKind::Universal => {
                pos(&mut eqs);
                eqs.push(dot(&col(&fa, 0), &col(&fb, 1)));
            }
            JointKind::ConstantVelocity => {
                pos(&mut eqs);
                let (p1, j1, h1) = dot(&col(&fa, 1), &col(&fb, 0));
                let (p2, j2, h2) = dot(&col(&fa, 0), &col(&fb, 1));
                eqs.push((p1 - p2, j1 - j2, h1 - h2));
            }
            JointKind::Revolute { angle, .. } => {
                pos(&mut eqs);
                eqs.push(dot(&col(&fa, 0), &col(&fb, 2)));
                eqs.push(dot(&col(&fa, 1), &col(&fb, 2)));
                if let Some(a) = angle {
                    let th = a.value(t);
                    let u = col(&fa, 1) * th.cos() - col(&fa, 0) * th.sin();
                    eqs.push(dot(&u, &col(&fb, 0)));
                }
            }
            JointKind::Prismatic { displacement } => {
                let on_a = self.node_a.is_some();
                eqs.push(dist(&k, &col(&fa, 0), on_a, 0.0));
                eqs.push(dist(&k, &col(&fa, 1), on_a, 0.0));
                locks(&mut eqs);
                if let Some(d) = displacement {
                    eqs.push(dist(&k, &col(&fa, 2), on_a, self.d0 + d.value(t)));
                }
            }
        }
        let nn = sys.nodes.len();
        let dof = |blk: usize, i: usize| -> Option<usize> {
            // blk: 0 = x_A, 1 = phi_A, 2 = x_B, 3 = phi_B
            if blk < 2 {
                self.node_a.map(|a| 6 * a.index() + 3 * blk + i)
            } else {
                Some(6 * self.node_b.index() + 3 * (blk - 2) + i)
            }
        };
        for (i, (phi, j, h)) in eqs.into_iter().enumerate() {
            out.phi.push(phi);
            let r = 6 * nn + row0 + i;
            for c in 0..12 {
                if let Some(d) = dof(c / 3, c % 3) {
                    out.jac.push((r, d, j[c]));
                }
            }
            for a in 0..12 {
                let Some(da) = dof(a / 3, a % 3) else {
                    continue;
                };
                for b in 0..12 {
                    let Some(db) = dof(b / 3, b % 3) else {
                        continue;
                    };
                    out.hess.push((da, db, lam[i] * h[(a, b)]));
                }
            }
        }
    }

    /// Relative angle about axis 3 (rad) and `g = d alpha / d(phi_B - phi_A)`.
    fn angle(&self, k: &Kin) -> (f64, Vector3<f64>) {
        let (fa, fb) = self.axes(k);
        let (a1, a2, b1) = (
            fa.column(0).into_owned(),
            fa.column(1).into_owned(),
            fb.column(0).into_owned(),
        );
        let (s, c) = (b1.dot(&a2), b1.dot(&a1));
        let g = (b1.cross(&a2) * c - b1.cross(&a1) * s) / (s * s + c * c);
        (s.atan2(c), g)
    }

    /// Relative rotation angle (rad) and rate (rad/s) of a revolute joint.
    pub fn revolute_angle(&self, sys: &System) -> (f64, f64) {
        let k = self.kin(sys);
        let (al, g) = self.angle(&k);
        let wa = self
            .node_a
            .map(|a| sys.node(a).v.fixed_rows::<3>(3).into_owned())
            .unwrap_or_default();
        let wb = sys.node(self.node_b).v.fixed_rows::<3>(3).into_owned();
        (al, g.dot(&(wb - wa)))
    }

    fn spring_moment(&self, sys: &System) -> Option<(f64, Vector3<f64>, f64, f64)> {
        if let JointKind::Revolute {
            stiffness, damping, ..
        } = &self.kind
        {
            if *stiffness == 0.0 && *damping == 0.0 {
                return None;
            }
            let (al, ald) = self.revolute_angle(sys);
            let (_, g) = self.angle(&self.kin(sys));
            Some((stiffness * al + damping * ald, g, *stiffness, *damping))
        } else {
            None
        }
    }

    /// The torsional spring/damper's element contribution, if any.
    pub(crate) fn spring_out(&self, sys: &System) -> Option<ElemOut> {
        let (tq, g, ks, cs) = self.spring_moment(sys)?;
        let mut nodes = Vec::new();
        let mut sg = Vec::new();
        if let Some(a) = self.node_a {
            nodes.push(a.index());
            sg.push(-1.0);
        }
        nodes.push(self.node_b.index());
        sg.push(1.0);
        let mut o = ElemOut::new(nodes, false);
        let ggt = g * g.transpose();
        for (ia, sa) in sg.iter().enumerate() {
            for i in 0..3 {
                o.f[6 * ia + 3 + i] = sa * tq * g[i];
            }
            for (ib, sb) in sg.iter().enumerate() {
                o.k.view_mut((6 * ia + 3, 6 * ib + 3), (3, 3))
                    .copy_from(&(ggt * (ks * sa * sb)));
                o.c.view_mut((6 * ia + 3, 6 * ib + 3), (3, 3))
                    .copy_from(&(ggt * (cs * sa * sb)));
            }
        }
        Some(o)
    }

    /// Force (N) and moment (N m, about the joint point) applied to node B through the joint,
    /// global components, for multipliers `lam` (plus the spring/damper).
    pub fn reaction(&self, sys: &System, lam: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
        let mut c = ConstraintOut {
            phi: vec![],
            jac: vec![],
            hess: vec![],
        };
        self.eval(sys, sys.state.t, &vec![0.0; lam.len()], 0, &mut c);
        let nn = sys.nodes.len();
        let b0 = 6 * self.node_b.index();
        let mut f = Vector3::zeros();
        let mut m = Vector3::zeros();
        for &(r, d, v) in &c.jac {
            let i = r - 6 * nn;
            if d >= b0 && d < b0 + 3 {
                f[d - b0] -= lam[i] * v;
            } else if d >= b0 + 3 && d < b0 + 6 {
                m[d - b0 - 3] -= lam[i] * v;
            }
        }
        if let Some((tq, g, _, _)) = self.spring_moment(sys) {
            m -= g * tq;
        }
        let k = self.kin(sys);
        (f, m - k.pob.cross(&f))
    }
}

/// `Phi = a . b` for spatial directions fixed in A (`a`) and B (`b`).
fn dot(a: &Vector3<f64>, b: &Vector3<f64>) -> (f64, V12, M12) {
    let mut j = V12::zeros();
    j.fixed_rows_mut::<3>(3).copy_from(&a.cross(b));
    j.fixed_rows_mut::<3>(9).copy_from(&b.cross(a));
    let (sa, sb) = (skew(a), skew(b));
    let mut h = M12::zeros();
    h.fixed_view_mut::<3, 3>(3, 3).copy_from(&(sb * sa));
    h.fixed_view_mut::<3, 3>(3, 9).copy_from(&(-sa * sb));
    h.fixed_view_mut::<3, 3>(9, 3).copy_from(&(-sb * sa));
    h.fixed_view_mut::<3, 3>(9, 9).copy_from(&(sa * sb));
    (a.dot(b), j, h)
}

/// `Phi = a . (p_B - p_A) - target`; `a` fixed in A when `on_a`, else fixed in space.
fn dist(k: &Kin, a: &Vector3<f64>, on_a: bool, target: f64) -> (f64, V12, M12) {
    let e = k.xb + k.pob - k.xa - k.poa;
    let mut j = V12::zeros();
    let mut h = M12::zeros();
    let (sa, spa, spb) = (skew(a), skew(&k.poa), skew(&k.pob));
    j.fixed_rows_mut::<3>(0).copy_from(&(-a));
    j.fixed_rows_mut::<3>(6).copy_from(a);
    j.fixed_rows_mut::<3>(9).copy_from(&k.pob.cross(a));
    // row phi_B: d/dphi_B
    h.fixed_view_mut::<3, 3>(9, 9).copy_from(&(sa * spb));
    if on_a {
        let w = e + k.poa;
        j.fixed_rows_mut::<3>(3).copy_from(&a.cross(&w));
        // row x_A (g = -a) and x_B (g = a): derivatives through a
        h.fixed_view_mut::<3, 3>(0, 3).copy_from(&sa);
        h.fixed_view_mut::<3, 3>(6, 3).copy_from(&(-sa));
        // row phi_A: g = a x (x_B + p_oB - x_A)
        h.fixed_view_mut::<3, 3>(3, 3).copy_from(&(skew(&w) * sa));
        h.fixed_view_mut::<3, 3>(3, 6).copy_from(&sa);
        h.fixed_view_mut::<3, 3>(3, 9).copy_from(&(-sa * spb));
        h.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-sa));
        // row phi_B: g = p_oB x a, through a
        h.fixed_view_mut::<3, 3>(9, 3).copy_from(&(-spb * sa));
    } else {
        j.fixed_rows_mut::<3>(3).copy_from(&a.cross(&k.poa));
        h.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-sa * spa));
    }
    (a.dot(&e) - target, j, h)
}
