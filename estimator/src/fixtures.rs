//! The rockets the unit tests and the benches fly, defined once and not part of the public API:
//! the library compiles this file under `cfg(test)` only (`mod fixtures` in lib.rs); a bench
//! includes it with `#[path = "../src/fixtures.rs"] mod fixtures;`. Both name the library
//! `tipoff_estimator` (lib.rs gives the crate that name for its tests).

use tipoff_estimator::motor::{Catalog, Motor};
use tipoff_estimator::rocket::Rocket;

/// The Estes Alpha III (`config/rockets/estes-alpha-iii.toml`) on its reference motor, the
/// C6-5 of the bundled catalog, under its 30 cm parachute.
pub fn alpha_iii() -> (Rocket, Motor) {
    let r = Rocket::from_toml_str(
        include_str!("../../config/rockets/estes-alpha-iii.toml"),
        "estes-alpha-iii.toml",
    )
    .expect("Alpha III");
    let m = r
        .reference_motor(&Catalog::bundled())
        .expect("motor")
        .expect("reference motor");
    (r, m)
}

/// The design procedure's validation rocket (`config/rockets/report-validation.toml`) on its
/// reference motor (its own thrust curve: an empty catalog).
pub fn validation() -> (Rocket, Motor) {
    let r = Rocket::from_toml_str(
        include_str!("../../config/rockets/report-validation.toml"),
        "report-validation.toml",
    )
    .expect("validation rocket");
    let m = r
        .reference_motor(&Catalog::new())
        .expect("motor")
        .expect("reference motor");
    (r, m)
}
