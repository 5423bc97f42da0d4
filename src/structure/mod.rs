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
//! - [`system`]: the [`System`] (the model, its builder and accessors, the layout of the
//!   unknowns) and the solvers' [`SolverState`] (time, multipliers, load factor).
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
pub mod system;
pub mod verify;

use nalgebra::SVector;

pub use beam::{Beam, BeamBuilder, BladeTable, Section, SectionTable};
pub use forces::{DamperLaw, Force, TimeFn};
pub use handle::{BeamId, BodyId, ForceId, JointId, NodeId};
pub use joints::{Joint, JointKind};
pub use rigid::RigidBody;
pub use system::{Node, SolverState, System};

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
