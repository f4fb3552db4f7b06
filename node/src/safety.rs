//! The independent check of the safety invariants on published advice: the oracle of the fuzz
//! targets, the property tests and `tipoff replay`. It lives in the pure crate `tipoff-safety`
//! (no zenoh, so mutation testing rebuilds it alone); see that crate's docs.

pub use tipoff_safety::*;
