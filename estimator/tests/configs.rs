//! Every rocket file under `config/rockets/` parses, validates and is stable with its motor.

use tipoff_estimator::motor::Catalog;
use tipoff_estimator::rocket::Rocket;
use tipoff_estimator::stability::stability;

#[test]
fn every_rocket_config_parses_and_is_stable() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../config/rockets");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).expect("config/rockets exists") {
        let path = entry.expect("entry").path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("readable");
        let rocket = Rocket::from_toml_str(&text, &path.display().to_string())
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let motor = rocket
            .reference_motor(&Catalog::bundled())
            .expect("motor resolves")
            .expect("every example names its motor");
        let st = stability(&rocket, &motor).expect("stability");
        assert!(
            st.static_margin_cal > 0.2 && st.static_margin_cal < 4.0,
            "{}: margin {}",
            path.display(),
            st.static_margin_cal
        );
        count += 1;
    }
    assert!(
        count >= 2,
        "expected the validation rocket and a real kit, found {count}"
    );
}

#[test]
fn alpha_iii_with_c6_by_hand() {
    // Barrowman by hand (docs/physics.md): nose CNα 2 at 0.466·0.070 = 0.0326 m; fins
    // CNα 21.30 at 0.2769 m; Cp = 0.2559 m. Loaded CG (34 g at 0.160 m, C6 23.1 g at 0.277 m)
    // ≈ 0.2073 m: margin ≈ 1.96 cal. Tolerance 2 % (the ogive's Cp is itself approximate).
    let text = include_str!("../../config/rockets/estes-alpha-iii.toml");
    let rocket = Rocket::from_toml_str(text, "estes-alpha-iii.toml").expect("parses");
    let motor = rocket
        .reference_motor(&Catalog::bundled())
        .expect("motor")
        .expect("C6");
    let st = stability(&rocket, &motor).expect("stability");
    assert!((st.cp_m - 0.2559).abs() / 0.2559 < 0.02, "cp {}", st.cp_m);
    assert!(
        (st.static_margin_cal - 1.96).abs() / 1.96 < 0.05,
        "margin {}",
        st.static_margin_cal
    );
}
