//! Flexible multibody dynamics: geometrically exact beams, rigid bodies, joints, force elements,
//! generalized-alpha time integration, statics and linearized (modal) analysis.
//!
//! # Equations
//! The unknowns are the node configurations (position `x`, orientation `R`, see [`rotation`]) and
//! the Lagrange multipliers `lambda` of the holonomic constraints `Phi(q, t) = 0`. The residual
//!
//! ```text
//! r = f_inertia(q, v, vd) + f_internal(q, v) - f_external(q, t) + B(q)^T lambda = 0,
//! Phi(q, t) = 0,                                    B = dPhi/dq
//! ```
//!
//! is an index-3 DAE. Velocities `v = [xdot; omega]` use the spatial angular velocity `omega`
//! (global components); every variation of a rotation is a spatial rotation vector
//! (`dR = dphi~ R`). Each element returns its contribution to `r` and the three analytic
//! derivatives `M = dr/dvd`, `C = dr/dv`, `K = dr/dq` (see [`assembly`]).
//!
//! # Parts
//! - [`rotation`]: quaternion storage, rotation-vector increments, tangent operator.
//! - [`beam`]: Simo-Reissner geometrically exact beams (Lagrange elements on Gauss-Lobatto nodes,
//!   full 6x6 stiffness and mass, curved and twisted reference lines, section tables).
//! - [`rigid`]: rigid bodies (mass, c.g. offset, inertia tensor) and the shared inertia kernel.
//! - [`joints`]: clamp, revolute (spring/damper, prescribed angle), prismatic (prescribed
//!   displacement), spherical, universal; reactions.
//! - [`forces`]: nonlinear spring-dampers, point loads (fixed or follower), beam line loads, gravity.
//! - [`integrator`]: generalized-alpha (Arnold & Bruls 2007 form on the rotation group).
//! - [`statics`]: Newton static equilibrium, optionally in steady rotation (centrifugal stiffening).
//! - [`modal`]: linearization (M, C incl. gyroscopic, K) and eigen analysis with classification.
//! - [`superelement`]: a CMS-reduced linear structure (fuselage) tied to multibody nodes, its
//!   modal coordinates extra unknowns after the multipliers.
//! - [`model_toml`]: the TOML model format (`docs/multibody.md`).
//! - [`handle`]: the typed handles [`NodeId`], [`BeamId`], [`BodyId`], [`JointId`], [`ForceId`].
//!
//! The programmatic builder is [`System`]: [`System::add_node`], [`System::add_beam`],
//! [`System::add_body`], [`System::add_joint`], [`System::add_force`] (and
//! [`System::clamp_to_ground`]) return typed handles; [`System::node`], [`System::beam`],
//! [`System::body`], [`System::joint`], [`System::force`] (and the `_mut` forms) read the items
//! back. The elements name their nodes by [`NodeId`]. Then [`integrator::Integrator::step`],
//! [`System::joint_reaction`], [`System::beam_resultants`]. The storage stays the public `Vec`s
//! (`System::nodes`, ...), which the solvers walk by position.

pub mod assembly;
pub mod beam;
pub mod contrib;
pub mod forces;
pub mod handle;
pub mod integrator;
pub mod joints;
pub mod modal;
pub mod model_toml;
pub mod rigid;
pub mod rotation;
pub mod sparse;
pub mod spin;
pub mod statics;
pub mod superelement;
pub mod verify;

use nalgebra::{Matrix3, SVector, UnitQuaternion, Vector3};

pub use beam::{Beam, BeamBuilder, Section, SectionTable};
pub use forces::{DamperLaw, Force, TimeFn};
pub use handle::{BeamId, BodyId, ForceId, JointId, NodeId};
pub use joints::{Joint, JointKind};
pub use rigid::RigidBody;

/// 6-vector `[translation; rotation]`.
pub type V6 = SVector<f64, 6>;

/// Errors of the multibody solver.
#[derive(Debug, thiserror::Error)]
pub enum StructureError {
    /// The model is inconsistent (names the item and the limit).
    #[error("invalid model: {0}")]
    Invalid(String),
    /// Newton's method did not converge.
    #[error("Newton did not converge at t = {t_s} s (step {step}, dt = {dt_s} s) after {iterations} iterations: residual {residual:.3e}, last correction {correction:.3e}")]
    NewtonFailed {
        /// Time at the end of the attempted step (s).
        t_s: f64,
        /// Step number (0-based).
        step: usize,
        /// Step size (s).
        dt_s: f64,
        /// Iterations performed.
        iterations: usize,
        /// Final residual norm.
        residual: f64,
        /// Final correction norm.
        correction: f64,
    },
    /// The iteration matrix is singular (e.g. an unconstrained massless node).
    #[error("singular system matrix: {0}")]
    Singular(String),
    /// A computed value is not finite.
    #[error("non-finite value: {0}")]
    NonFinite(String),
}

/// A node: 6 degrees of freedom (position and orientation) with velocities and accelerations.
#[derive(Debug, Clone)]
pub struct Node {
    /// Reference position (m).
    pub x0: Vector3<f64>,
    /// Reference orientation (body to global).
    pub q0: UnitQuaternion<f64>,
    /// Current position (m).
    pub x: Vector3<f64>,
    /// Current orientation.
    pub q: UnitQuaternion<f64>,
    /// Velocity `[xdot (m/s); omega (rad/s, spatial)]`.
    pub v: V6,
    /// Acceleration `[xddot; omegadot]`.
    pub vd: V6,
    /// Generalized-alpha pseudo-acceleration.
    pub a: V6,
}

impl Node {
    /// Rotation matrix (body to global).
    pub fn r(&self) -> Matrix3<f64> {
        self.q.to_rotation_matrix().into_inner()
    }
    /// Displacement from the reference position (m).
    pub fn displacement(&self) -> Vector3<f64> {
        self.x - self.x0
    }
}

/// The multibody system: nodes and the elements acting on them.
#[derive(Debug, Clone, Default)]
pub struct System {
    /// Nodes.
    pub nodes: Vec<Node>,
    /// Beams.
    pub beams: Vec<Beam>,
    /// Rigid bodies.
    pub bodies: Vec<RigidBody>,
    /// Joints (constraints).
    pub joints: Vec<Joint>,
    /// Force elements.
    pub forces: Vec<Force>,
    /// Gravity acceleration (m/s^2, global).
    pub gravity: Vector3<f64>,
    /// Factor on all external loads (point loads, line loads, gravity); statics ramps it.
    pub load_factor: f64,
    /// Current time (s).
    pub t: f64,
    /// Lagrange multipliers (physical units), one per constraint equation.
    pub lambda: Vec<f64>,
    /// Super-elements (reduced linear structures) with their modal states.
    pub superelements: Vec<superelement::MountedSuperElement>,
}

impl System {
    /// An empty system (no gravity, load factor 1).
    pub fn new() -> Self {
        Self {
            load_factor: 1.0,
            ..Default::default()
        }
    }

    /// Add a node at `x` (m) with orientation `r` (body to global); returns its id.
    pub fn add_node(&mut self, x: Vector3<f64>, r: Matrix3<f64>) -> NodeId {
        let q = UnitQuaternion::from_matrix(&r);
        self.nodes.push(Node {
            x0: x,
            q0: q,
            x,
            q,
            v: V6::zeros(),
            vd: V6::zeros(),
            a: V6::zeros(),
        });
        NodeId::from_index(self.nodes.len() - 1)
    }

    /// Build a beam from `b` (its nodes are created, the first may be an existing node);
    /// returns its handle.
    pub fn add_beam(&mut self, b: BeamBuilder) -> Result<BeamId, StructureError> {
        let beam = b.build(self)?;
        self.beams.push(beam);
        Ok(BeamId::from_index(self.beams.len() - 1))
    }

    /// Add a rigid body; returns its handle.
    pub fn add_body(&mut self, body: RigidBody) -> Result<BodyId, StructureError> {
        self.check_node(body.node, "rigid body node")?;
        body.validate()?;
        self.bodies.push(body);
        Ok(BodyId::from_index(self.bodies.len() - 1))
    }

    /// Add a joint; returns its handle.
    pub fn add_joint(&mut self, j: Joint) -> Result<JointId, StructureError> {
        if let Some(a) = j.node_a {
            self.check_node(a, "joint node_a")?;
        }
        self.check_node(j.node_b, "joint node_b")?;
        j.validate()?;
        let n = j.n_equations();
        self.joints.push(j);
        self.lambda.extend(std::iter::repeat_n(0.0, n));
        Ok(JointId::from_index(self.joints.len() - 1))
    }

    /// Clamp `node` to the ground at its reference position (a [`JointKind::Clamp`] with the
    /// identity frame); returns the joint's handle.
    pub fn clamp_to_ground(&mut self, node: NodeId) -> Result<JointId, StructureError> {
        self.check_node(node, "clamped node")?;
        let p = self.node(node).x0;
        let j = Joint::new(self, JointKind::Clamp, None, node, p, Matrix3::identity())?;
        self.add_joint(j)
    }

    /// Add a force element; returns its handle.
    pub fn add_force(&mut self, f: Force) -> Result<ForceId, StructureError> {
        for n in f.nodes() {
            self.check_node(n, "force node")?;
        }
        f.validate(self)?;
        self.forces.push(f);
        Ok(ForceId::from_index(self.forces.len() - 1))
    }

    /// Node `id`. Panics if the node does not exist (handles come from [`System::add_node`]).
    pub fn node(&self, id: NodeId) -> &Node {
        &self.nodes[id.index()]
    }
    /// Node `id`, mutable.
    pub fn node_mut(&mut self, id: NodeId) -> &mut Node {
        &mut self.nodes[id.index()]
    }
    /// Beam `id`.
    pub fn beam(&self, id: BeamId) -> &Beam {
        &self.beams[id.index()]
    }
    /// Beam `id`, mutable.
    pub fn beam_mut(&mut self, id: BeamId) -> &mut Beam {
        &mut self.beams[id.index()]
    }
    /// Rigid body `id`.
    pub fn body(&self, id: BodyId) -> &RigidBody {
        &self.bodies[id.index()]
    }
    /// Rigid body `id`, mutable.
    pub fn body_mut(&mut self, id: BodyId) -> &mut RigidBody {
        &mut self.bodies[id.index()]
    }
    /// Joint `id`.
    pub fn joint(&self, id: JointId) -> &Joint {
        &self.joints[id.index()]
    }
    /// Joint `id`, mutable.
    pub fn joint_mut(&mut self, id: JointId) -> &mut Joint {
        &mut self.joints[id.index()]
    }
    /// Force element `id`.
    pub fn force(&self, id: ForceId) -> &Force {
        &self.forces[id.index()]
    }
    /// Force element `id`, mutable.
    pub fn force_mut(&mut self, id: ForceId) -> &mut Force {
        &mut self.forces[id.index()]
    }
    /// Handles of all nodes, in order.
    pub fn node_ids(&self) -> impl ExactSizeIterator<Item = NodeId> {
        (0..self.nodes.len()).map(NodeId::from_index)
    }
    /// Handles of all joints, in order.
    pub fn joint_ids(&self) -> impl ExactSizeIterator<Item = JointId> {
        (0..self.joints.len()).map(JointId::from_index)
    }
    /// Handles of all beams, in order.
    pub fn beam_ids(&self) -> impl ExactSizeIterator<Item = BeamId> {
        (0..self.beams.len()).map(BeamId::from_index)
    }

    pub(crate) fn check_node(&self, n: NodeId, what: &str) -> Result<(), StructureError> {
        if n.index() >= self.nodes.len() {
            return Err(StructureError::Invalid(format!(
                "{what} {n} does not exist (the system has {} nodes)",
                self.nodes.len()
            )));
        }
        Ok(())
    }

    /// Number of constraint equations.
    pub fn n_constraints(&self) -> usize {
        self.joints.iter().map(|j| j.n_equations()).sum()
    }

    /// Number of unknowns (6 per node, the multipliers, the super-elements' modal coordinates).
    pub fn n_unknowns(&self) -> usize {
        6 * self.nodes.len() + self.n_constraints() + self.n_modal_unknowns()
    }

    /// Apply a configuration increment (6 per node: `dx`, spatial `dphi`) to the nodes and to the
    /// beams' Gauss-point histories.
    pub fn apply_increment(&mut self, dq: &[f64]) {
        for (i, n) in self.nodes.iter_mut().enumerate() {
            let d = &dq[6 * i..6 * i + 6];
            n.x += Vector3::new(d[0], d[1], d[2]);
            n.q = rotation::update(&n.q, &Vector3::new(d[3], d[4], d[5]));
        }
        for b in &mut self.beams {
            b.apply_increment(dq);
        }
    }

    /// Length scale of the model (m): the size of the nodes' bounding box (at least 1e-3 m).
    pub fn length_scale(&self) -> f64 {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for n in &self.nodes {
            lo = lo.inf(&n.x0);
            hi = hi.sup(&n.x0);
        }
        if self.nodes.is_empty() {
            return 1.0;
        }
        (hi - lo).norm().max(1e-3)
    }

    /// Reaction of joint `j`: force (N) and moment (N m, about the joint point on node B) that
    /// the joint applies to node B's side, global components, from the current multipliers plus
    /// the joint's spring/damper. The load on node A's side is equal and opposite.
    pub fn joint_reaction(&self, j: JointId) -> (Vector3<f64>, Vector3<f64>) {
        let off: usize = self.joints[..j.index()]
            .iter()
            .map(|jj| jj.n_equations())
            .sum();
        let jt = self.joint(j);
        let lam = &self.lambda[off..off + jt.n_equations()];
        jt.reaction(self, lam)
    }

    /// Internal resultants (force N, moment N m, global components) at each stiffness Gauss point
    /// of beam `b`, with the point's position: the load the outboard part applies to the inboard one.
    pub fn beam_resultants(&self, b: BeamId) -> Vec<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
        self.beam(b).resultants(&self.nodes)
    }
}
