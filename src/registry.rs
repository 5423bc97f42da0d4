//! Registries that list every module's entries: the verification cases of `hhc verify`. They sit
//! at the top of the crate so that the modules below need not know each other; nothing in the
//! library imports this module (the CLI and the tests do).

use crate::verify::Case;

/// Every verification case of every module, in table order.
pub fn verify_cases() -> Vec<Case> {
    let mut v = Vec::new();
    v.extend(crate::compute::biot_savart::verify::cases());
    v.extend(crate::aero::verify::cases());
    v.extend(crate::cms::verify::cases());
    v.extend(crate::control::verify::cases());
    v.extend(crate::aero::wake::verify::cases());
    v.extend(crate::structure::verify::cases());
    v.extend(crate::rotor::verify::cases());
    v.extend(crate::hhc::verify::cases());
    v
}
