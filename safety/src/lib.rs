//! The independent safety oracle of tipoff: the check behind the fuzz targets, the property
//! tests and `tipoff replay` (the node re-exports it as `tipoff_node::safety`).
//!
//! The verdict is decided in one place, `tipoff_estimator::advice::verdict`; this crate decides
//! nothing and shares none of its arithmetic. It re-derives whether a GO could be wrong:
//! - [`violations`]: from the advice's own fields and the limits (a GO with a reason, a gust
//!   at the advice's critical wind, a non-finite number, ...);
//! - [`PadPhysics`]: from the rocket, the motor's thrust points, the launcher and the limits,
//!   by its own code path ([`physics`]), the tip-off velocity, the sign of the static margin
//!   and the critical wind speed; [`physics_violations`] flags a GO whose gust reaches that
//!   critical wind, whose tip-off velocity or critical wind disagree with the oracle's by more
//!   than [`PHYSICS_REL_TOL`], or whose margin the oracle finds not positive;
//! - [`WindOracle`]: from the wind the advisor was fed, kept by the oracle itself: a GO with
//!   stale wind or despite a gust of the window at a limit, a gust lost from the window;
//! - [`field_violations`]: from the recovery field, by its own geometry: a GO whose predicted
//!   landing is outside the field (or that the advice itself does not place inside).
//!
//! The invariants: never GO when
//! - the gust reaches the critical wind speed (the advice's or the oracle's), or the gust or the
//!   mean wind reaches the site limit;
//! - the wind data are stale (the newest valid sample is older than `staleness_s`);
//! - the wind window is too young for a gust: fewer than [`MIN_GO_SAMPLES`] samples, or less than
//!   [`MIN_GO_COVER_S`] from the oldest to the newest (counted by the oracle from the samples it
//!   was fed, within the span before the advice's stamp);
//! - no motor is selected;
//! - the static margin is not positive (the advice's or the oracle's);
//! - the tilt the wind calls for exceeds the site's maximum (and the tilt given exceeds it);
//! - the tip-off velocity is below the minimum (the advice's or the oracle's);
//! - any number of the advice is not finite;
//! - a recovery field is configured and the predicted landing is not inside it.
//!
//! Pure: no I/O, no clock, no async (every event carries its `now`).

mod check;
mod field;
pub mod physics;
mod wind;

pub use check::{PHYSICS_REL_TOL, physics_violations, violations};
pub use field::{field_violations, inside as inside_field};
pub use physics::PadPhysics;
pub use wind::{GUST_REL_TOL, MIN_GO_COVER_S, MIN_GO_SAMPLES, WINDOW_SLACK, WindOracle};
