//! Bytes into the OpenRocket importer: no panic, a bounded error with a message, and a rocket
//! that validates whenever the import succeeds (its drag finite at every Mach it flies).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    match tipoff_ork::import(data, "fuzz.ork") {
        Err(e) => {
            let m = e.to_string();
            assert!(!m.is_empty() && m.len() < 4096, "error message: {m:?}");
        }
        Ok(i) => {
            let r = &i.rocket;
            r.validate().expect("an imported rocket validates");
            let (m, cg, inertia) = r.airframe().expect("airframe");
            assert!(m > 0.0 && cg.is_finite() && inertia > 0.0);
            if let Some(b) = &r.aero.drag.buildup {
                for mach in [0.0, 0.3, 0.95, 1.05, 2.5] {
                    let c = b.coefficients(mach, 1e6, r.reference_area_m2());
                    assert!(c.total.is_finite(), "CD at Mach {mach}: {c:?}");
                }
            }
        }
    }
});
