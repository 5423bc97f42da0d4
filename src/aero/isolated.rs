//! The isolated rigid-blade rotor of `hhc aero rotor`: the one place that chooses its driver
//! from `aero.inflow`.
//!
//! - uniform, Pitt-Peters, Peters-He: the finite-state inflow march of
//!   [`super::rotor::run_finite_state`] (blade elements on rigid blades, [`super::rotor`]);
//! - free-wake: the free-vortex wake's lifting line ([`super::wake::coupled::run`]), with the
//!   evaluator of `[wake] velocity` on the compute backend of `HHC_BACKEND` (default auto).
//!
//! Both return the same [`RotorRun`]. The choice lives here, above both, so that the rotor module
//! does not import the wake whose coupling imports the rotor's result types.

use super::airfoil::AirfoilTable;
use super::rotor::{run_finite_state, RotorRun};
use super::AeroError;
use crate::model::rotor::{InflowModel, RotorModel};

/// Run the isolated rotor of `model` to its periodic state with the inflow of `aero.inflow`;
/// `resolve` gives the airfoil tables by name.
pub fn run(
    model: &RotorModel,
    resolve: &dyn Fn(&str) -> Result<AirfoilTable, AeroError>,
) -> Result<RotorRun, AeroError> {
    if let InflowModel::FreeWake = model.aero.inflow {
        let backend = crate::compute::Backend::from_env()?;
        let eval = super::wake::coupled::evaluator_of(model, backend);
        return super::wake::coupled::run(model, resolve, eval);
    }
    run_finite_state(model, resolve)
}
