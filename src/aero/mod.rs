//! Rotor aerodynamics: airfoil tables, blade-element sections, dynamic inflow and dynamic stall.
//!
//! - [`airfoil`]: static section coefficients c_l, c_d, c_m(alpha, M) as C81 tables ([`c81`]),
//!   bilinear interpolation, the built-in NACA 0012 / SC1095 / SC1094R8 tables (`data/airfoils/`).
//! - [`section`]: blade-element kinematics (relative air velocity in the deformed section frame,
//!   angle of attack, Mach number, reverse flow) and loads per unit span about a reference point,
//!   Prandtl tip loss.
//! - [`blade`]: the one blade-element path of every rotor driver: section motion (prescribed
//!   rigid blade or an elastic beam's load point) + air velocity -> flow -> stateful section
//!   model (static table or ONERA-EDLIN, constants per airfoil) -> loads; the airfoil of a span
//!   station.
//! - [`stall`]: ONERA-EDLIN dynamic stall (Petot 1989; NASA TP-2399 constants), which also carries
//!   the unsteady attached-flow terms (non-circulatory and circulatory lag) of each section.
//! - [`inflow`]: uniform momentum (Glauert), Pitt-Peters 3-state and Peters-He finite-state inflow.
//! - [`rotor`]: the isolated-rotor driver of `hhc aero rotor` (rigid blades, prescribed motion).
//! - [`wake`]: the Bhagwat-Leishman free-vortex wake (lifting line + vortex lattice, PC2B).
//! - [`verify`]: the module's `hhc verify` cases.
//!
//! Time-domain models (inflow, stall, blade sections) follow docs/architecture.md: `Params`,
//! `State`, `Input`, `Output`, `init`, `update_states`, `calc_output`. SI units inside; degrees
//! only in `_deg` names.

pub mod airfoil;
pub mod blade;
pub mod c81;
pub mod inflow;
pub mod isolated;
pub mod rotor;
pub mod section;
pub mod stall;
pub mod verify;
pub mod wake;

/// Errors of the aerodynamics module. `Input` errors are bad input (exit code 2 in the CLI).
#[derive(Debug, thiserror::Error)]
pub enum AeroError {
    /// Malformed table, unknown name, value out of its limits.
    #[error("{0}")]
    Input(String),
    /// A computation that did not converge or produced a non-finite value.
    #[error("{0}")]
    Numerical(String),
}

impl AeroError {
    /// Convert to an `anyhow::Error` that keeps bad input recognisable (exit code 2).
    pub fn into_anyhow(self) -> anyhow::Error {
        match self {
            AeroError::Input(m) => crate::error::bad_input(m),
            e => anyhow::Error::new(e),
        }
    }
}

impl From<crate::error::InputError> for AeroError {
    fn from(e: crate::error::InputError) -> Self {
        AeroError::Input(e.0)
    }
}
