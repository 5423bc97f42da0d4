//! Free-vortex rotor wake: Bhagwat-Leishman time marching of Lagrangian markers on the compute
//! backend's Biot-Savart kernel, coupled to a lifting line on rigid blades.
//!
//! **Model.** Each blade carries a lifting line (bound vortex on the quarter-chord line) split
//! into panels between `trailers` filament stations (cosine-clustered at the tip). Each step the
//! section inflow at the panel midpoints (collocation points) gives the angle of attack, the
//! section polar ([`polar::SectionPolar`]: by default the aero module's airfoil tables of the
//! sections, [`polar::TablePolar`]; or linear lift with a stall clip) gives `c_l`, and Kutta-Joukowski gives the bound circulation
//! `Gamma = U c c_l / 2`, solved each step with the blade's own newest wake implicit
//! ([`lifting`]: Newton, Weissinger-type near-wake coupling). The wake is a vortex lattice of
//! rings released at the blade each step; at wake age `rollup_age_deg` (default 30 deg) ring
//! strengths outboard of the circulation peak are set to the peak (roll-up: the tip vortex
//! carries the peak bound circulation, Bhagwat & Leishman, JAHS 46(1) 2001; Johnson,
//! *Rotorcraft Aeromechanics* 2013, ch. 8), so trailed filament `m` carries
//! `Gamma_{m-1} - Gamma_m` and, with `shed = true`, spanwise segments carry the change of ring
//! strength with age (full-span wake). `trailers = 2` is the tip + root vortex model.
//!
//! **Cores.** Vatistas n = 2 (or another [`crate::compute::biot_savart::CoreModel`]) with initial
//! radius `core_radius_over_c` x chord, Squire's diffusive growth
//! `r_c^2 = r_c0^2 + 4 alpha delta nu zeta / Omega` (alpha = 1.25643, delta = 1 + a1 Gamma / nu;
//! Bhagwat & Leishman, "Generalized viscous vortex model", JAHS 47(2) 2002) applied incrementally,
//! and the filament-strain correction `r_c <- r_c sqrt(l_old / l_new)` each step.
//!
//! **Marching.** `dr/dpsi + dr/dzeta = V(r)/Omega` by PC2B or the explicit scheme
//! ([`march`]); velocities at all wake nodes and all collocation points come from one batched call
//! per step ([`eval::Evaluator`]: `induce_f32` on the GPU or CPU, the f64 reference, or the
//! treecode [`tree`]). The free wake is `revs` revolutions long; an optional far wake
//! (`far_wake_revs`) continues the tip vortex and a root vortex of opposite strength (the inboard
//! sheet rolls up into it where the free wake ends, so no vortex line ends in the fluid),
//! convected with the velocity of their last free nodes (or, `far_wake_motion = "axial"` /
//! `"momentum"`, as a rigid helix along the shaft); older nodes are dropped. The start is
//! impulsive or a prescribed full-length hover wake ([`initial`]); the tip vortex's
//! self-induced velocity can be corrected to Kelvin's ([`curvature`]).
//!
//! **Guard against blow-up.** Velocities are bounded by the viscous cores (no singular kernel),
//! the induced speed at a node is clipped to `max_induced_over_tip_speed` x Omega R (default 1,
//! counted in [`rotor::Counters::clipped`]); more than 1 % of the nodes clipped in one evaluation
//! (at least 10) stops the run with [`WakeError::Diverged`], non-finite velocities with an error,
//! and the wake length is fixed.
//!
//! **Blade symmetry** (optional, hover, [`symmetry`]): every blade's wake kept the rotation of
//! blade 0's, velocities evaluated at blade 0's points only (a periodic sector).
//!
//! **Near-field blend** (optional, [`blend`]): the lifting line's inflow can be blended with
//! Peters-He finite-state inflow driven by the same loads (`peters_he_blend`).
//!
//! The blade-element rotor of `aero` uses this wake as its inflow (`aero.inflow = "free-wake"`,
//! [`coupled`]). The elastic rotor of `rotor` drives the same wake with its deformed blades
//! ([`driven`]: [`FreeWake::start_driven`], [`FreeWake::step_driven`]; the caller supplies the
//! lifting-line nodes and the bound circulation; one march for both drivers).
//!
//! State: [`rotor::FreeWake`] (its fields private, read through its accessors; the counters of a
//! run grouped in [`Counters`]), the lifting-line stations [`span`].
//!
//! Treecode: [`tree`] (barycentric Lagrange treecode with a bound on the core error);
//! [`prescribed`] is the prescribed hover wake of its tests and benchmarks.
//!
//! Outputs: [`output`] (VTK PolyData, tip-vortex trajectory CSV, disk inflow CSV) and the time
//! averages of [`average`] (mean tip-vortex trajectory with Landgrebe's at the mean C_T). Reference
//! models for verification: [`bemt`] (blade element + uniform momentum inflow), [`landgrebe`].

pub mod average;
pub mod bemt;
pub mod blend;
pub mod coupled;
pub mod curvature;
pub mod driven;
pub mod eval;
pub mod initial;
pub mod landgrebe;
pub mod lifting;
pub mod march;
pub mod output;
pub mod polar;
pub mod prescribed;
pub mod rotor;
pub mod run;
pub mod span;
pub mod study;
pub mod symmetry;
pub mod verify;
pub mod vtp;

pub use eval::Evaluator;
pub use rotor::{Counters, FreeWake, Loads};

/// Failure of a wake run.
#[derive(Debug, thiserror::Error)]
pub enum WakeError {
    /// Bad model or options (exit 2 in the CLI).
    #[error(transparent)]
    Input(#[from] crate::error::InputError),
    /// The compute backend failed.
    #[error(transparent)]
    Compute(#[from] crate::compute::ComputeError),
    /// A non-finite value appeared.
    #[error("wake diverged: non-finite {0}")]
    NonFinite(String),
    /// The blow-up guard clipped more than 1 % of the node velocities in one evaluation.
    #[error("wake diverged {0}")]
    Diverged(String),
}
