//! Small copyable ids handed to the user instead of references.
//!
//! An id is a slot index plus the slot's generation; destroying an object bumps the generation,
//! so a stale id is rejected with [`PhysicsError::InvalidId`](crate::PhysicsError::InvalidId)
//! instead of reaching whatever reused the slot.

macro_rules! define_id {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name {
            pub(crate) index: u32,
            pub(crate) generation: u32,
        }

        impl $name {
            /// The slot index (stable while the object lives; reused after it is destroyed).
            #[must_use]
            pub fn index(self) -> u32 {
                self.index
            }
        }
    };
}

define_id!(
    /// Names a body of a [`World`](crate::World).
    BodyId
);
define_id!(
    /// Names a shape of a [`World`](crate::World).
    ShapeId
);
define_id!(
    /// Names a joint of a [`World`](crate::World).
    JointId
);
