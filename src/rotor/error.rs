//! The error of building or running the rotor structure (shared by every part of `rotor`).

use crate::error::InputError;
use crate::structure::StructureError;

/// Errors of building or running the rotor structure.
#[derive(Debug, thiserror::Error)]
pub enum RotorError {
    /// The rotor description is wrong (names the field).
    #[error("{0}")]
    Input(#[source] InputError),
    /// The multibody solver failed (Newton, singular matrix, non-finite value).
    #[error("rotor structure: {0}")]
    Structure(#[source] StructureError),
}

impl From<StructureError> for RotorError {
    fn from(e: StructureError) -> Self {
        match e {
            StructureError::Invalid(m) => {
                RotorError::Input(InputError(format!("rotor structure: {m}")))
            }
            o => RotorError::Structure(o),
        }
    }
}
