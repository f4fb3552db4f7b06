//! Checks of the thrust-curve readers (`tipoff_estimator::motor::read_file`: RASP `.eng`/`.rasp`
//! and RockSim `.rse`, with the repair of repeated times), for the `motor_files` fuzz target
//! (`fuzz/motors/`) and the bounded proptest of `tests/tests/integration/fuzz.rs`.

use tipoff_estimator::Error;
use tipoff_estimator::motor::read_file;

/// Reads `bytes` (as text, invalid UTF-8 replaced) as a RASP and as a RockSim file. Never a
/// panic; a file read gives at least one motor, each valid (propellant lighter than the motor,
/// positive sizes), its curve from t = 0 with strictly increasing times and a finite positive
/// impulse, and no more repairs than points read; a file refused is a parse error naming this
/// file, a line of the text (0: the whole file) and a reason bounded by the text's size.
pub fn check_motor_bytes(bytes: &[u8]) {
    let text = String::from_utf8_lossy(bytes);
    let lines = text.lines().count().max(1);
    for name in ["fuzz.eng", "fuzz.rse"] {
        match read_file(&text, name) {
            Ok(parsed) => {
                assert!(!parsed.motors.is_empty(), "{name}: a file read has a motor");
                let mut points = 0;
                for m in &parsed.motors {
                    m.validate()
                        .unwrap_or_else(|e| panic!("{name}: an invalid motor read: {e}"));
                    let p = m.curve.points();
                    points += p.len();
                    assert_eq!(p[0].0, 0.0, "{name}: the curve starts at 0");
                    assert!(
                        p.windows(2).all(|w| w[1].0 > w[0].0),
                        "{name}: times strictly increase: {p:?}"
                    );
                    assert!(
                        p.iter()
                            .all(|&(t, f)| t.is_finite() && f.is_finite() && f >= 0.0),
                        "{name}: finite points"
                    );
                    let i = m.total_impulse_ns();
                    assert!(i.is_finite() && i > 0.0, "{name}: impulse {i}");
                    assert!(m.propellant_mass_kg < m.total_mass_kg);
                }
                // Each repair drops or moves a point read; the curve adds at most a (0, 0).
                assert!(
                    parsed.repairs.total() <= points + text.len(),
                    "{name}: {:?}",
                    parsed.repairs
                );
            }
            Err(Error::Parse {
                file,
                line,
                message,
            }) => {
                assert_eq!(file, name);
                assert!(line <= lines + 1, "{name}: line {line} of {lines}");
                assert!(!message.trim().is_empty(), "{name}: an empty reason");
                assert!(
                    message.len() <= text.len() + 600,
                    "{name}: a reason of {} bytes for {} bytes of text",
                    message.len(),
                    text.len()
                );
            }
            Err(other) => panic!("{name}: not a parse error naming the line: {other}"),
        }
    }
}
