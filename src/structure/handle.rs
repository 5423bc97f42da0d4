//! Typed handles of the items of a [`super::System`]: [`NodeId`], [`BeamId`], [`BodyId`],
//! [`JointId`], [`ForceId`].
//!
//! `System::add_node`, `add_beam`, `add_body`, `add_joint` and `add_force` return them, and the
//! elements name the nodes they act on by [`NodeId`]; a handle of one kind cannot be passed where
//! another is expected. A handle is the item's position in the system's storage (`index()`, the
//! number the TOML model files use and `Display` prints); [`NodeId::from_index`] etc. make one
//! from such a number.

use std::fmt;

macro_rules! handle {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(usize);

        impl $name {
            /// The handle of the item at position `i` of its list (0-based, in the order added).
            pub const fn from_index(i: usize) -> Self {
                Self(i)
            }
            /// Position of the item in its list (0-based, in the order added).
            pub const fn index(self) -> usize {
                self.0
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                fmt::Display::fmt(&self.0, f)
            }
        }
    };
}

handle!(
    /// Handle of a node of a [`super::System`].
    NodeId
);
handle!(
    /// Handle of a beam of a [`super::System`].
    BeamId
);
handle!(
    /// Handle of a rigid body of a [`super::System`].
    BodyId
);
handle!(
    /// Handle of a joint of a [`super::System`].
    JointId
);
handle!(
    /// Handle of a force element of a [`super::System`].
    ForceId
);
