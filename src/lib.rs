//! # hhc — rotorcraft higher harmonic control, physics-based
//!
//! A multibody rotor simulator (elastic blades, hinges, dampers, pitch links, swashplate, servos),
//! rotor aerodynamics (blade elements, dynamic inflow, dynamic stall, free-vortex wake), the HHC
//! control chain (identification, balanced reduction, LQG, T-matrix, genetic tuning) and a
//! parametric sweep engine. See `docs/architecture.md` for the architecture.
//!
//! Modules:
//! - [`aero`]: airfoil tables, blade-element sections, dynamic inflow, dynamic stall, free wake.
//! - [`cms`]: fuselage component mode synthesis (Herting, Craig-Bampton), shell FE box beam, Newmark.
//! - [`control`]: state space, Lyapunov, Riccati, LQR/LQE/LQG, Hankel singular values, balanced
//!   reduction (python-control/MATLAB names).
//! - [`compute`]: GPU (wgpu) and CPU (rayon) backends and their kernels (Biot-Savart).
//! - [`structure`]: flexible multibody solver (geometrically exact beams, rigid bodies, joints,
//!   force elements, generalized-alpha, statics, modal analysis).
//! - [`rotor`]: the rotor system built from its parts: coupled aeroelastic step, hub loads,
//!   harmonics, trim.
//! - [`hhc`]: the HHC chain: plant folders, identification, LQG, genetic tuning, T-matrix.
//! - [`sweep`]: the sweep engine: sweep files, parallel resumable sharded runs, summary, report.
//! - [`verify`]: the verification table's types (`hhc verify`); [`registry`] lists every case.
//! - [`io`]: atomic output files, numeric CSV, Matrix Market.
//! - [`model`]: input data types (TOML) shared by the physics modules.
//! - [`report`]: plots (SVG line charts).
//! - [`error`]: the error kinds the binary maps to exit codes.

pub mod aero;
pub mod cms;
pub mod compute;
pub mod control;
pub mod error;
pub mod hhc;
pub mod io;
pub mod model;
pub mod registry;
pub mod report;
pub mod rotor;
pub mod structure;
pub mod sweep;
pub mod verify;
