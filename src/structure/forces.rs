//! Force elements and time functions.
//!
//! - [`Force::PointLoad`]: a force and moment at a node, fixed in the global frame or following
//!   the node (`follower`: body-frame components), scaled by a [`TimeFn`].
//! - [`Force::SpringDamper`]: an axial spring-damper between two points (node + body offset, or
//!   a ground point). Force along the line `F = k (l - l0) + preload + D(ldot)` with a nonlinear
//!   force-velocity law [`DamperLaw`] (linear, power law `c sign(v)|v|^n`, or a table): the lag
//!   damper. Tangent: `d(F e)/dp = k e e^T + F (I - e e^T)/l + D'(ldot) e ((I - e e^T) dv / l)^T`
//!   plus the offset-rotation terms, including the damper rate's dependence on the offsets'
//!   rotation (`d(w x p_o) = -w~ p_o~ dphi`).
//! - [`Force::LineLoad`]: a uniform distributed force/moment per unit length on a beam (global
//!   frame); per-point loads (aerodynamics) are set with [`super::Beam::set_line_load`].
//! - Gravity ([`super::System::gravity`]) acts on beams and rigid bodies.
//!
//! External loads are multiplied by [`super::SolverState::load_factor`] (load stepping in statics).

use super::contrib::ElemOut;
use super::rigid::{inertia, RigidBody};
use super::rotation::skew;
use super::{BeamId, NodeId, StructureError, System, V6};
use nalgebra::{Matrix3, Vector3};

/// A scalar function of time.
#[derive(Debug, Clone, PartialEq)]
pub enum TimeFn {
    /// Constant value.
    Constant(f64),
    /// `offset + rate t` (e.g. a rotor drive angle, rad, with rate = Omega rad/s).
    Linear {
        /// Value at t = 0.
        offset: f64,
        /// Rate (per s).
        rate: f64,
    },
    /// 0 before `t0`, `value` after `t1`, linear in between.
    Ramp {
        /// Start (s).
        t0: f64,
        /// End (s).
        t1: f64,
        /// Final value.
        value: f64,
    },
    /// `offset + amplitude sin(2 pi freq_hz t + phase_rad)`.
    Sine {
        /// Mean.
        offset: f64,
        /// Amplitude.
        amplitude: f64,
        /// Frequency (Hz).
        freq_hz: f64,
        /// Phase (rad).
        phase_rad: f64,
    },
    /// Piecewise linear through (t, value) points, held constant outside.
    Table(Vec<(f64, f64)>),
}

impl TimeFn {
    /// Value at `t` (s).
    pub fn value(&self, t: f64) -> f64 {
        match self {
            TimeFn::Constant(v) => *v,
            TimeFn::Linear { offset, rate } => offset + rate * t,
            TimeFn::Ramp { t0, t1, value } => {
                if t <= *t0 {
                    0.0
                } else if t >= *t1 {
                    *value
                } else {
                    value * (t - t0) / (t1 - t0)
                }
            }
            TimeFn::Sine {
                offset,
                amplitude,
                freq_hz,
                phase_rad,
            } => offset + amplitude * (2.0 * std::f64::consts::PI * freq_hz * t + phase_rad).sin(),
            TimeFn::Table(p) => table(p, t).0,
        }
    }

    /// Time derivative at `t` (per s).
    pub fn rate(&self, t: f64) -> f64 {
        match self {
            TimeFn::Constant(_) => 0.0,
            TimeFn::Linear { rate, .. } => *rate,
            TimeFn::Ramp { t0, t1, value } => {
                if t <= *t0 || t >= *t1 {
                    0.0
                } else {
                    value / (t1 - t0)
                }
            }
            TimeFn::Sine {
                amplitude,
                freq_hz,
                phase_rad,
                ..
            } => {
                let w = 2.0 * std::f64::consts::PI * freq_hz;
                amplitude * w * (w * t + phase_rad).cos()
            }
            TimeFn::Table(p) => table(p, t).1,
        }
    }

    /// Validate (finite values, table times increasing, ramp t1 > t0).
    pub fn validate(&self, what: &str) -> Result<(), StructureError> {
        let bad = |m: String| Err(StructureError::Invalid(format!("{what}: {m}")));
        match self {
            TimeFn::Ramp { t0, t1, .. } if t1 <= t0 => {
                bad(format!("ramp t1 = {t1} s must exceed t0 = {t0} s"))
            }
            TimeFn::Table(p) if p.is_empty() => bad("empty table".into()),
            TimeFn::Table(p) if p.windows(2).any(|w| w[1].0 <= w[0].0) => {
                bad("table times must increase".into())
            }
            _ => Ok(()),
        }
    }
}

/// Piecewise-linear interpolation (value, slope) through points, held constant outside.
fn table(p: &[(f64, f64)], x: f64) -> (f64, f64) {
    if p.len() == 1 || x <= p[0].0 {
        return (p[0].1, 0.0);
    }
    let n = p.len();
    if x >= p[n - 1].0 {
        return (p[n - 1].1, 0.0);
    }
    let k = p.partition_point(|q| q.0 <= x) - 1;
    let s = (p[k + 1].1 - p[k].1) / (p[k + 1].0 - p[k].0);
    (p[k].1 + s * (x - p[k].0), s)
}

/// Force-velocity law of a damper: force (N) as a function of the extension rate (m/s).
#[derive(Debug, Clone, PartialEq)]
pub enum DamperLaw {
    /// No damping.
    None,
    /// `c v`.
    Linear {
        /// N s/m.
        c: f64,
    },
    /// `c sign(v) |v|^n`, smoothed below `v_eps` (linear through zero with the slope at `v_eps`).
    Power {
        /// N (s/m)^n.
        c: f64,
        /// Exponent (> 0).
        n: f64,
        /// Smoothing speed (m/s, > 0).
        v_eps: f64,
    },
    /// Piecewise linear through (v m/s, F N), extrapolated with the end slopes.
    Table(Vec<(f64, f64)>),
}

impl DamperLaw {
    /// Force (N) and its derivative (N s/m) at extension rate `v` (m/s).
    pub fn force(&self, v: f64) -> (f64, f64) {
        match self {
            DamperLaw::None => (0.0, 0.0),
            DamperLaw::Linear { c } => (c * v, *c),
            DamperLaw::Power { c, n, v_eps } => {
                if v.abs() >= *v_eps {
                    (
                        c * v.signum() * v.abs().powf(*n),
                        c * n * v.abs().powf(n - 1.0),
                    )
                } else {
                    let s = c * v_eps.powf(n - 1.0);
                    (s * v, s)
                }
            }
            DamperLaw::Table(p) => {
                let n = p.len();
                if n == 1 {
                    return (p[0].1, 0.0);
                }
                let (k, x) = if v <= p[0].0 {
                    (0, v)
                } else if v >= p[n - 1].0 {
                    (n - 2, v)
                } else {
                    (p.partition_point(|q| q.0 <= v) - 1, v)
                };
                let s = (p[k + 1].1 - p[k].1) / (p[k + 1].0 - p[k].0);
                (p[k].1 + s * (x - p[k].0), s)
            }
        }
    }

    fn validate(&self) -> Result<(), StructureError> {
        match self {
            DamperLaw::Power { n, v_eps, .. } if !(*n > 0.0 && *v_eps > 0.0) => {
                Err(StructureError::Invalid(format!(
                    "damper power law: exponent {n} and v_eps {v_eps} must be > 0"
                )))
            }
            DamperLaw::Table(p) if p.is_empty() || p.windows(2).any(|w| w[1].0 <= w[0].0) => {
                Err(StructureError::Invalid(
                    "damper table: velocities must increase (at least one row)".into(),
                ))
            }
            _ => Ok(()),
        }
    }
}

/// A force element.
#[derive(Debug, Clone, PartialEq)]
pub enum Force {
    /// Force (N) and moment (N m) at a node, times `scale(t)`.
    PointLoad {
        /// Node.
        node: NodeId,
        /// Force (global, or body frame when `follower`).
        force: Vector3<f64>,
        /// Moment (global, or body frame when `follower`).
        moment: Vector3<f64>,
        /// Components rotate with the node.
        follower: bool,
        /// Time scaling.
        scale: TimeFn,
    },
    /// Spring-damper between two points.
    SpringDamper {
        /// First node (`None`: ground; `offset_a` is then a global position).
        node_a: Option<NodeId>,
        /// Point on A (body frame of A, m).
        offset_a: Vector3<f64>,
        /// Second node.
        node_b: NodeId,
        /// Point on B (body frame of B, m).
        offset_b: Vector3<f64>,
        /// Stiffness (N/m).
        k: f64,
        /// Free length (m); `None`: the initial distance.
        length0: Option<f64>,
        /// Constant force (N, positive = tension).
        preload: f64,
        /// Damper law.
        damper: DamperLaw,
    },
    /// Uniform line load on a beam (global, per unit length), times `scale(t)`.
    LineLoad {
        /// Beam index.
        beam: BeamId,
        /// `[force N/m; moment N m/m]`.
        load: V6,
        /// Time scaling.
        scale: TimeFn,
    },
}

fn point(
    sys: &System,
    node: Option<NodeId>,
    off: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    match node {
        None => (*off, Vector3::zeros(), Vector3::zeros()),
        Some(n) => {
            let nd = sys.node(n);
            let po = nd.r() * off;
            let w = nd.v.fixed_rows::<3>(3).into_owned();
            (nd.x + po, po, nd.v.fixed_rows::<3>(0) + w.cross(&po))
        }
    }
}

impl Force {
    /// The nodes it acts on.
    pub fn nodes(&self) -> Vec<NodeId> {
        match self {
            Force::PointLoad { node, .. } => vec![*node],
            Force::SpringDamper { node_a, node_b, .. } => {
                node_a.iter().copied().chain([*node_b]).collect()
            }
            Force::LineLoad { .. } => vec![],
        }
    }

    pub(crate) fn validate(&self, sys: &System) -> Result<(), StructureError> {
        match self {
            Force::PointLoad { scale, .. } => scale.validate("point load scale"),
            Force::LineLoad { beam, scale, .. } => {
                if beam.index() >= sys.beams.len() {
                    return Err(StructureError::Invalid(format!(
                        "line load: beam {beam} does not exist"
                    )));
                }
                scale.validate("line load scale")
            }
            Force::SpringDamper { k, damper, .. } => {
                if !k.is_finite() {
                    return Err(StructureError::Invalid(
                        "spring stiffness is not finite".into(),
                    ));
                }
                damper.validate()
            }
        }
    }

    /// Current length (m) and extension rate (m/s) of a spring-damper, or `None`.
    pub fn spring_state(&self, sys: &System) -> Option<(f64, f64)> {
        if let Force::SpringDamper {
            node_a,
            offset_a,
            node_b,
            offset_b,
            ..
        } = self
        {
            let (pa, _, va) = point(sys, *node_a, offset_a);
            let (pb, _, vb) = point(sys, Some(*node_b), offset_b);
            let d = pb - pa;
            let l = d.norm();
            Some((l, d.dot(&(vb - va)) / l.max(1e-300)))
        } else {
            None
        }
    }

    /// Axial force (N, tension positive) of a spring-damper at the current state.
    pub fn spring_force(&self, sys: &System) -> Option<f64> {
        if let Force::SpringDamper {
            k,
            length0,
            preload,
            damper,
            node_a,
            offset_a,
            node_b,
            offset_b,
        } = self
        {
            let (l, ld) = self.spring_state(sys)?;
            let l0 =
                length0.unwrap_or_else(|| rest_length(sys, *node_a, offset_a, *node_b, offset_b));
            Some(k * (l - l0) + preload + damper.force(ld).0)
        } else {
            None
        }
    }

    /// Contributions to the residual and tangent.
    pub fn eval(&self, sys: &System) -> Vec<ElemOut> {
        let lf = sys.state.load_factor;
        match self {
            Force::PointLoad {
                node,
                force,
                moment,
                follower,
                scale,
            } => {
                let s = scale.value(sys.state.t) * lf;
                let mut o = ElemOut::new(vec![node.index()], false);
                let r = sys.node(*node).r();
                let (f, m) = if *follower {
                    (r * force * s, r * moment * s)
                } else {
                    (force * s, moment * s)
                };
                for i in 0..3 {
                    o.f[i] = -f[i];
                    o.f[3 + i] = -m[i];
                }
                if *follower {
                    o.k.view_mut((0, 3), (3, 3)).copy_from(&skew(&f));
                    o.k.view_mut((3, 3), (3, 3)).copy_from(&skew(&m));
                }
                vec![o]
            }
            Force::LineLoad { beam, load, scale } => {
                let q = load * (scale.value(sys.state.t) * lf);
                sys.beam(*beam).uniform_load(&q)
            }
            Force::SpringDamper {
                node_a,
                offset_a,
                node_b,
                offset_b,
                k,
                length0,
                preload,
                damper,
            } => {
                let (pa, poa, va) = point(sys, *node_a, offset_a);
                let (pb, pob, vb) = point(sys, Some(*node_b), offset_b);
                let d = pb - pa;
                let l = d.norm().max(1e-300);
                let e = d / l;
                let dv = vb - va;
                let ld = e.dot(&dv);
                let l0 = length0
                    .unwrap_or_else(|| rest_length(sys, *node_a, offset_a, *node_b, offset_b));
                let (fd, dfd) = damper.force(ld);
                let fmag = k * (l - l0) + preload + fd;
                let fv = e * fmag;
                let pe = Matrix3::identity() - e * e.transpose();
                let kp =
                    e * e.transpose() * *k + pe * (fmag / l) + e * (pe * dv / l).transpose() * dfd;
                let cp = e * e.transpose() * dfd;
                // node list and the point Jacobians G = [I, -p_o~] with sign, and the nodes'
                // angular velocities (the offset point's velocity w x p_o turns with the node)
                let mut nodes = Vec::new();
                let mut g: Vec<(f64, Vector3<f64>)> = Vec::new();
                let mut w: Vec<Vector3<f64>> = Vec::new();
                if let Some(a) = node_a {
                    nodes.push(a.index());
                    g.push((-1.0, poa));
                    w.push(sys.node(*a).v.fixed_rows::<3>(3).into_owned());
                }
                nodes.push(node_b.index());
                g.push((1.0, pob));
                w.push(sys.node(*node_b).v.fixed_rows::<3>(3).into_owned());
                let mut o = ElemOut::new(nodes, false);
                let gm = |po: &Vector3<f64>| {
                    let mut m = nalgebra::Matrix3x6::zeros();
                    m.fixed_view_mut::<3, 3>(0, 0)
                        .copy_from(&Matrix3::identity());
                    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew(po)));
                    m
                };
                for (ia, (sa, pa_o)) in g.iter().enumerate() {
                    let ga = gm(pa_o);
                    let fa = ga.transpose() * fv * *sa;
                    for i in 0..6 {
                        o.f[6 * ia + i] = fa[i];
                    }
                    for (ib, (sb, pb_o)) in g.iter().enumerate() {
                        let gb = gm(pb_o);
                        let kk = ga.transpose() * kp * gb * (sa * sb);
                        let cc = ga.transpose() * cp * gb * (sa * sb);
                        let mut blk = o.k.view_mut((6 * ia, 6 * ib), (6, 6));
                        blk += kk;
                        o.c.view_mut((6 * ia, 6 * ib), (6, 6)).copy_from(&cc);
                        // d(w x p_o)/dphi = -w~ p_o~: the damper rate's dependence on the
                        // offset's rotation (at fixed node velocities)
                        let kr = ga.transpose() * cp * (-skew(&w[ib]) * skew(pb_o)) * (sa * sb);
                        let mut blk = o.k.view_mut((6 * ia, 6 * ib + 3), (6, 3));
                        blk += kr;
                    }
                    let mut blk = o.k.view_mut((6 * ia + 3, 6 * ia + 3), (3, 3));
                    blk += skew(&fv) * skew(pa_o) * *sa;
                }
                vec![o]
            }
        }
    }
}

fn rest_length(
    sys: &System,
    na: Option<NodeId>,
    oa: &Vector3<f64>,
    nb: NodeId,
    ob: &Vector3<f64>,
) -> f64 {
    let pa = match na {
        None => *oa,
        Some(n) => sys.node(n).x0 + sys.node(n).q0.to_rotation_matrix() * oa,
    };
    let pb = sys.node(nb).x0 + sys.node(nb).q0.to_rotation_matrix() * ob;
    (pb - pa).norm()
}

/// Inertia and gravity of a rigid body.
pub fn body_out(sys: &System, b: &RigidBody) -> ElemOut {
    let nd = sys.node(b.node);
    let (s, rho) = b.spatial(&nd.r());
    let io = inertia(
        b.mass,
        &s,
        &rho,
        &nd.vd.fixed_rows::<3>(0).into_owned(),
        &nd.v.fixed_rows::<3>(3).into_owned(),
        &nd.vd.fixed_rows::<3>(3).into_owned(),
    );
    let mut o = ElemOut::new(vec![b.node.index()], false);
    let g = sys.gravity * sys.state.load_factor;
    let mut f = io.f;
    let fg = g * b.mass;
    let mg = s.cross(&g);
    for i in 0..3 {
        f[i] -= fg[i];
        f[3 + i] -= mg[i];
    }
    let mut k = io.k;
    let mut kb = k.fixed_view_mut::<3, 3>(3, 3);
    kb -= skew(&g) * skew(&s);
    o.f.copy_from(&f);
    o.m.copy_from(&io.m);
    o.c.copy_from(&io.g);
    o.k.copy_from(&k);
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damper_laws_and_time_functions() {
        let p = DamperLaw::Power {
            c: 2.0,
            n: 0.5,
            v_eps: 1e-3,
        };
        let (f, d) = p.force(4.0);
        assert!((f - 4.0).abs() < 1e-14 && (d - 0.5).abs() < 1e-14);
        assert_eq!(p.force(-4.0).0, -4.0);
        let t = DamperLaw::Table(vec![(-1.0, -10.0), (0.0, 0.0), (1.0, 5.0)]);
        assert_eq!(t.force(0.5), (2.5, 5.0));
        assert_eq!(t.force(2.0), (10.0, 5.0));
        assert_eq!(t.force(-2.0), (-20.0, 10.0));
        let r = TimeFn::Ramp {
            t0: 1.0,
            t1: 3.0,
            value: 4.0,
        };
        assert_eq!(r.value(2.0), 2.0);
        assert_eq!(r.rate(2.0), 2.0);
        assert!(TimeFn::Table(vec![(1.0, 0.0), (0.5, 1.0)])
            .validate("x")
            .is_err());
    }
}
