//! Test helpers that hold a figure to a tolerance **relative to the expected value**:
//! `|got − want| / |want| ≤ tol`. (approx's `max_relative` divides by the larger of the two, so
//! `assert_relative_eq!(got, 11.0, max_relative = 0.6)` accepts anything from 4.4 to 27.5.)
//! Every failure prints both values, the tolerance and the relative error.

/// `Ok` when `|got − want| / |want| ≤ tol` (`want` non-zero and finite), else the message.
pub(crate) fn check_rel(what: &str, got: f64, want: f64, tol: f64) -> Result<(), String> {
    if want == 0.0 || !want.is_finite() {
        return Err(format!(
            "{what}: the expected value must be non-zero, got {want}"
        ));
    }
    let rel = ((got - want) / want).abs();
    if rel <= tol {
        Ok(())
    } else {
        Err(format!(
            "{what}: got {got}, expected {want} within {tol:e} of it (relative error {rel:.3e})"
        ))
    }
}

/// The relative tolerance of a figure as a document prints it ("19.81", "0.30", "-1.14"):
/// half a unit of its last printed digit over its value (plus 1e-12 for the binary
/// representation), and the value.
pub(crate) fn printed_tolerance(what: &str, printed: &str) -> (f64, f64) {
    let want: f64 = printed
        .parse()
        .unwrap_or_else(|e| panic!("{what}: bad printed figure {printed:?}: {e}"));
    let decimals = printed.split_once('.').map_or(0, |(_, d)| d.len());
    let half_unit = 0.5 * 10f64.powi(-i32::try_from(decimals).expect("a short figure"));
    (want, half_unit / want.abs() + 1e-12)
}

/// Asserts `|got − want| / |want| ≤ tol` (`want` must be non-zero and finite).
#[track_caller]
pub(crate) fn assert_rel(what: &str, got: f64, want: f64, tol: f64) {
    if let Err(e) = check_rel(what, got, want, tol) {
        panic!("{e}");
    }
}

/// Asserts that `got` rounds to `printed`, a figure as a document prints it: `assert_rel`
/// with the tolerance of [`printed_tolerance`].
#[track_caller]
pub(crate) fn assert_printed(what: &str, got: f64, printed: &str) {
    let (want, tol) = printed_tolerance(what, printed);
    assert_rel(what, got, want, tol);
}

/// A table of figures checked together: every one that is off is listed when [`Pins::check`]
/// fails, not just the first.
#[derive(Debug, Default)]
pub(crate) struct Pins {
    held: usize,
    failures: Vec<String>,
}

impl Pins {
    /// As [`assert_rel`].
    pub(crate) fn rel(&mut self, what: &str, got: f64, want: f64, tol: f64) {
        self.held += 1;
        if let Err(e) = check_rel(what, got, want, tol) {
            self.failures.push(e);
        }
    }

    /// As [`assert_printed`].
    pub(crate) fn printed(&mut self, what: &str, got: f64, printed: &str) {
        let (want, tol) = printed_tolerance(what, printed);
        self.rel(what, got, want, tol);
    }

    /// Fails listing every figure that is off.
    #[track_caller]
    pub(crate) fn check(self) {
        assert!(
            self.failures.is_empty(),
            "{} of {} figures are off:\n{}",
            self.failures.len(),
            self.held,
            self.failures.join("\n")
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_to_the_expected_value_not_the_larger() {
        assert_rel("ok", 10.5, 10.0, 0.05);
        // max_relative = 0.6 against 11 would accept 27.5; relative to 11 it does not.
        assert!(std::panic::catch_unwind(|| assert_rel("far", 27.5, 11.0, 0.6)).is_err());
        assert!(std::panic::catch_unwind(|| assert_rel("zero", 1.0, 0.0, 1.0)).is_err());
        assert!(std::panic::catch_unwind(|| assert_rel("nan", f64::NAN, 1.0, 1.0)).is_err());
    }

    #[test]
    fn printed_figures_hold_to_their_last_digit() {
        assert_printed("a", 19.8149, "19.81");
        assert_printed("b", -1.1449, "-1.14");
        assert_printed("c", 973.0, "973");
        assert!(std::panic::catch_unwind(|| assert_printed("d", 19.816, "19.81")).is_err());
        assert!(std::panic::catch_unwind(|| assert_printed("e", 0.3051, "0.30")).is_err());
        let mut p = Pins::default();
        p.printed("f", 1.0, "1.0");
        p.rel("g", 2.0, 1.0, 0.5);
        p.rel("h", 3.0, 1.0, 0.5);
        let msg = std::panic::catch_unwind(|| p.check()).expect_err("two are off");
        let msg = msg.downcast_ref::<String>().expect("a message");
        assert!(
            msg.starts_with("2 of 3 figures are off") && msg.contains("h: got 3"),
            "{msg}"
        );
    }
}
