//! The multibody [`System`]: the model (nodes, beams, rigid bodies, joints, force elements,
//! super-elements, gravity), its builder and accessors, its layout of the unknowns, and the
//! solvers' [`SolverState`] (time, Lagrange multipliers, load factor).
//!
//! The solvers live in their modules and take the system as an argument:
//! [`super::integrator`], [`super::statics`], [`super::modal`]; the super-element's own
//! evaluation is in [`super::superelement`].
//!
//! # Unknowns
//! The global unknowns are 6 per node (`[dx; dphi]`, node order), then one multiplier per
//! constraint equation (joint order), then the super-elements' modal coordinates
//! ([`System::modal_base`]).

use super::assembly::element_outputs;
use super::rotation;
use super::superelement::{superelement_outputs, MountedSuperElement, SuperElement};
use super::{
    Beam, BeamBuilder, BeamId, BodyId, Force, ForceId, Joint, JointId, JointKind, NodeId,
    RigidBody, StructureError, V6,
};
use nalgebra::{DVector, Matrix3, UnitQuaternion, Vector3};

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

/// The solvers' state of a [`System`], apart from the model: the time, the Lagrange multipliers
/// and the load factor. The integrator, statics and the linearization read and advance it; the
/// configuration (node positions, orientations, velocities, the super-elements' modal
/// coordinates) stays on the nodes and super-elements.
#[derive(Debug, Clone, Default)]
pub struct SolverState {
    /// Current time (s).
    pub t: f64,
    /// Lagrange multipliers (physical units), one per constraint equation, in joint order
    /// ([`System::add_joint`] appends the joint's zeros).
    pub lambda: Vec<f64>,
    /// Factor on all external loads (point loads, line loads, gravity); statics ramps it.
    pub load_factor: f64,
}

/// The multibody system: the model (nodes and the elements acting on them, gravity) and the
/// solvers' [`SolverState`].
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
    /// Super-elements (reduced linear structures) with their modal states.
    pub superelements: Vec<MountedSuperElement>,
    /// The solvers' state (time, multipliers, load factor); see [`SolverState`].
    pub state: SolverState,
}

impl System {
    /// An empty system (no gravity, load factor 1).
    pub fn new() -> Self {
        Self {
            state: SolverState {
                load_factor: 1.0,
                ..Default::default()
            },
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
        self.state.lambda.extend(std::iter::repeat_n(0.0, n));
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

    /// Mount a super-element: its ties name existing nodes (distinct; the tie's
    /// `position_m` must be the node's reference position within 1e-6 of the model's length
    /// scale, at least 1e-6 m) and cover the boundary coordinates `0..n_boundary` in blocks of 6;
    /// M, C, K must be square, of size `n_boundary + n_modal`, finite, and M and K symmetric.
    /// The modal coordinates start at zero. Returns the super-element's index.
    pub fn add_superelement(&mut self, se: SuperElement) -> Result<usize, StructureError> {
        let mounted = MountedSuperElement::mount(self, se)?;
        self.superelements.push(mounted);
        Ok(self.superelements.len() - 1)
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

    /// Number of modal coordinates of all super-elements (extra unknowns).
    pub fn n_modal_unknowns(&self) -> usize {
        self.superelements.iter().map(|s| s.se.n_modal).sum()
    }

    /// Global index of the first modal coordinate (after the node DOFs and the multipliers).
    pub fn modal_base(&self) -> usize {
        6 * self.nodes.len() + self.n_constraints()
    }

    /// Add `d` (one value per modal coordinate, super-element order) to the modal coordinates.
    pub fn apply_modal_increment(&mut self, d: &[f64]) {
        let mut k = 0;
        for s in &mut self.superelements {
            for e in &mut s.eta {
                *e += d[k];
                k += 1;
            }
        }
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
        let lam = &self.state.lambda[off..off + jt.n_equations()];
        jt.reaction(self, lam)
    }

    /// Internal resultants (force N, moment N m, global components) at each stiffness Gauss point
    /// of beam `b`, with the point's position: the load the outboard part applies to the inboard
    /// one.
    pub fn beam_resultants(&self, b: BeamId) -> Vec<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
        self.beam(b).resultants(&self.nodes)
    }

    /// Kinetic energy (J) of beams, rigid bodies and super-elements at the current velocities.
    pub fn kinetic_energy(&self) -> f64 {
        let mut e = 0.0;
        for o in element_outputs(self) {
            let v: Vec<f64> = o
                .nodes
                .iter()
                .flat_map(|&n| self.nodes[n].v.iter().copied().collect::<Vec<_>>())
                .collect();
            let v = nalgebra::DVector::from_vec(v);
            e += 0.5 * v.dot(&(&o.m * &v));
        }
        for o in superelement_outputs(self) {
            let v =
                DVector::from_iterator(o.dofs.len(), o.dofs.iter().map(|&g| self.velocity_of(g)));
            e += 0.5 * v.dot(&(&o.m * &v));
        }
        e
    }

    /// Set every node's velocity to the rigid rotation `omega` (rad/s, global) about the origin
    /// plus the translation `vel` (m/s).
    pub fn set_rigid_velocity(&mut self, vel: Vector3<f64>, omega: Vector3<f64>) {
        for n in &mut self.nodes {
            let v = vel + omega.cross(&n.x);
            n.v.fixed_rows_mut::<3>(0).copy_from(&v);
            n.v.fixed_rows_mut::<3>(3).copy_from(&omega);
        }
    }

    /// Velocity of global unknown `g` (node DOF or modal coordinate).
    pub(crate) fn velocity_of(&self, g: usize) -> f64 {
        let nd = 6 * self.nodes.len();
        if g < nd {
            return self.nodes[g / 6].v[g % 6];
        }
        let mut k = g - self.modal_base();
        for s in &self.superelements {
            if k < s.eta_d.len() {
                return s.eta_d[k];
            }
            k -= s.eta_d.len();
        }
        0.0
    }
}
