//! OpenRocket's motor digest: the `<digest>` an .ork stores for each motor, which names the
//! very thrust curve OpenRocket simulated with (several data files often share a designation).
//!
//! The method, as OpenRocket's `MotorDigest` and its RASP and RockSim loaders apply it: an MD5
//! over, for each data kind in order, its kind number, its count and its values, each a 32-bit
//! big-endian integer. The kinds used for a curve whose masses are computed (every RASP file,
//! and RockSim files with `auto-calc-mass`, as all of ours are): the times (kind 0, × 1000), the
//! loaded and empty mass in kg (kind 1, × 10000) and the thrusts (kind 5, × 1000), the times and
//! thrusts with the `(0, 0)` start RASP implies. A value is nudged by 1e-11 away from zero before
//! and after the scaling, then rounded half up.

use tipoff_estimator::motor::Motor;

/// Appends one data kind to the digest input.
fn update(
    input: &mut Vec<u8>,
    kind: i32,
    multiplier: f64,
    values: impl ExactSizeIterator<Item = f64>,
) {
    const NUDGE: f64 = 1e-11;
    let nudge = |v: f64| if v == 0.0 { v } else { v + v.signum() * NUDGE };
    input.extend_from_slice(&kind.to_be_bytes());
    let count = i32::try_from(values.len()).unwrap_or(i32::MAX);
    input.extend_from_slice(&count.to_be_bytes());
    for v in values {
        // Java's `(int) Math.round(x)`: floor(x + 0.5), then the low 32 bits.
        let n = (nudge(nudge(v) * multiplier) + 0.5).floor() as i64 as i32;
        input.extend_from_slice(&n.to_be_bytes());
    }
}

/// OpenRocket's digest of `motor`'s thrust curve and masses, as 32 lower-case hex digits.
pub fn openrocket_digest(motor: &Motor) -> String {
    let points = motor.curve.points();
    let mut input = Vec::with_capacity(16 + 8 * points.len() + 8);
    update(&mut input, 0, 1000.0, points.iter().map(|p| p.0));
    update(
        &mut input,
        1,
        10000.0,
        [
            motor.total_mass_kg,
            motor.total_mass_kg - motor.propellant_mass_kg,
        ]
        .into_iter(),
    );
    update(&mut input, 5, 1000.0, points.iter().map(|p| p.1));
    format!("{:x}", md5::compute(&input))
}

#[cfg(test)]
mod tests {
    use super::*;
    use tipoff_estimator::Catalog;

    /// The digests OpenRocket's example files store for their motors (`<motor>` → `<digest>` in
    /// `core/src/main/resources/datafiles/examples` of OpenRocket), and the bundled file each
    /// names: the reason the catalog holds these files (`SOURCES.md`).
    const EXAMPLE_DIGESTS: &[(&str, &str)] = &[
        (
            "A8_5f4294d20002e900000004e3.eng",
            "22aec01287ea1e3b8c6f66b26fe5fea6",
        ),
        (
            "B4_5f4294d20002e900000004e5.eng",
            "c15b9b96bf06e0ab896394787da3c47e",
        ),
        (
            "B6_5f4294d20002e9000000036b.rse",
            "524787762ca4da7db6dbfb7e43b4cd09",
        ),
        (
            "B6_5f4294d20002e90000000414.eng",
            "ebc2af7f8c6f8665d1bec720ddc2b5e1",
        ),
        (
            "C6_69eb2379c7d63000021d8c29.eng",
            "c8743ef3fa99e14a89885cbe0ead47b2",
        ),
        (
            "C11_5f4294d20002e900000004e8.eng",
            "4f0059c416964ba2528c83551e6a6839",
        ),
        (
            "D12_5f4294d20002e900000004ea.eng",
            "ec683e131a2b32950561abfe011b0afc",
        ),
        (
            "E12_5f4294d20002e900000007ad.eng",
            "27575268e95ac6983801956efb389764",
        ),
        (
            "F50_5f4294d20002e9000000045b.eng",
            "019164167fce99d0709c22dc0e410ad7",
        ),
        (
            "G40_5f4294d20002e90000000463.eng",
            "96f84e3d549cb6ae6e52df6732fe1bfc",
        ),
        (
            "G64_5f4294d20002e9000000081a.eng",
            "d72e5f01400ce95e40c3f4f4990a67f8",
        ),
        (
            "G80_5f4294d20002e9000000044a.eng",
            "bc77ef06b0e4f9471985fe24e1d7fbd6",
        ),
        (
            "H242_5f4294d20002e9000000001b.eng",
            "e49249080ef9c1671ec2a86418848af9",
        ),
        (
            "H669_5f4294d20002e9000000026a.eng",
            "dfeac53db6e18bc3583856fb9f06272e",
        ),
        (
            "H999_5f4294d20002e9000000026b.eng",
            "e8c8cdd09c63c4fc3d6790252de6049a",
        ),
        (
            "I1299_5f4294d20002e90000000273.eng",
            "6b4aebccc355196a4e289ce84d517b0e",
        ),
        (
            "J570_5f4294d20002e9000000005d.eng",
            "14373c65485521035497b1db20e110d3",
        ),
        (
            "L540_5f4294d20002e900000000ed.eng",
            "08bbc968cab39e437cf3721ae4fac3f1",
        ),
    ];

    #[test]
    fn bundled_files_have_the_digests_openrocket_stores() {
        for (file, digest) in EXAMPLE_DIGESTS {
            let text = tipoff_estimator::motor::BUNDLED_FILES
                .iter()
                .find(|(n, _)| n == file)
                .map(|(_, t)| *t)
                .unwrap_or_else(|| panic!("{file} bundled"));
            let motor = &tipoff_estimator::motor::parse_file(text, file).expect("parses")[0];
            assert_eq!(openrocket_digest(motor), *digest, "{file}");
        }
        // The RockSim file of the D12 holds the same curve and masses as the RASP one, so
        // OpenRocket gives both one digest.
        let d12 = Catalog::bundled().find("D12", None).expect("D12").clone();
        assert_eq!(openrocket_digest(&d12), "ec683e131a2b32950561abfe011b0afc");
        // Any change to the curve or the masses changes it.
        let mut other = d12.clone();
        other.total_mass_kg += 1e-4;
        assert_ne!(openrocket_digest(&other), openrocket_digest(&d12));
    }
}
