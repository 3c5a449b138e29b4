//! The crate's error type and the checks that produce it.

/// Why a coefficient list could not be analysed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StabilityError {
    /// `a0 = 0`: the polynomial's degree is lower than written, so one root
    /// has gone to infinity on an unknown side.
    #[error("the leading coefficient a0 is zero")]
    LeadingZero,
    /// A coefficient is NaN or infinite.
    #[error("coefficient a{index} is not finite ({value})")]
    NotFinite {
        /// Position `i` of `ai`, highest power first.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// Some `ak/a0` is beyond the largest double, so the companion matrix
    /// cannot be formed (the roots themselves may still be representable).
    #[error(
        "the coefficients of this degree-{degree} polynomial span more than floating point \
         can hold (a{index}/a0 overflows)"
    )]
    CoefficientRatioOverflow {
        /// Degree of the polynomial.
        degree: usize,
        /// Position `i` of the `ai` that overflows, highest power first.
        index: usize,
    },
    /// The QR iteration for the companion matrix's eigenvalues stalled.
    #[error("the eigenvalue iteration did not converge for a degree-{degree} polynomial")]
    NoConvergence {
        /// Degree of the polynomial.
        degree: usize,
    },
    /// A margin name that is not one of `hurwitz`, `decay_rate`, `damping`.
    #[error("unknown margin {name:?} (expected hurwitz, decay_rate or damping)")]
    UnknownMargin {
        /// The name as given.
        name: String,
    },
}

/// Checks that `a` is a polynomial of the degree written: finite
/// coefficients and `a0 ≠ 0`.
///
/// # Panics
/// If `a` is empty: that is not a polynomial, and only code builds one.
#[track_caller]
pub(crate) fn check_coefficients(a: &[f64]) -> Result<(), StabilityError> {
    assert!(!a.is_empty(), "a polynomial needs at least one coefficient");
    if let Some((index, &value)) = a.iter().enumerate().find(|(_, c)| !c.is_finite()) {
        return Err(StabilityError::NotFinite { index, value });
    }
    if a[0] == 0.0 {
        return Err(StabilityError::LeadingZero);
    }
    Ok(())
}
