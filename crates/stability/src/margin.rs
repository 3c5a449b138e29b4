//! Stability margins that do not depend on how a polynomial is scaled.
//!
//! Three margins, each positive exactly when the polynomial is Hurwitz:
//! the normalised Hurwitz margin `η` (dimensionless, also independent of
//! the time unit), the decay rate `σ` (1/s) and the minimum damping ratio
//! `ζ` (dimensionless). docs/physics.md derives them.

use std::fmt;
use std::str::FromStr;

use crate::error::StabilityError;
use crate::hurwitz::{hurwitz_matrix, leading_minor};
use crate::roots::try_roots;

/// The normalised Hurwitz margin of a quartic, `η = Δ3/(a1 a2 a3)`
/// from Eq. (5) of Micale and Poli (1973).
///
/// Stable ⇔ `η > 0`. Returns `-∞` when a coefficient is not positive.
/// Written out so it allocates nothing: it is the solver's inner loop.
/// Equals [`hurwitz_margin`]`(a).eta`.
#[inline]
pub fn quartic_eta(a: &[f64; 5]) -> f64 {
    let [a0, a1, a2, a3, a4] = *a;
    // `x > 0` is false for NaN too. Combined with `&`, not `&&`, and
    // selected at the end, so that grid loops can vectorise.
    let positive = (a0 > 0.0) & (a1 > 0.0) & (a2 > 0.0) & (a3 > 0.0) & (a4 > 0.0);
    // 1 − a0a3/(a1a2) − a1a4/(a2a3) over one common denominator: one
    // division instead of two.
    let eta = 1.0 - (a0 * a3 * a3 + a1 * a1 * a4) / (a1 * a2 * a3);
    if positive { eta } else { f64::NEG_INFINITY }
}

/// The normalised Hurwitz margin of a polynomial of any degree, and what
/// made it fail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HurwitzMargin {
    /// `η ≤ 1`; stable ⇔ `η > 0`; `-∞` when a coefficient is not positive.
    pub eta: f64,
    /// Why `η ≤ 0`; `None` when stable.
    pub failed: Option<Failure>,
}

/// The Routh–Hurwitz condition that made `η ≤ 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Failure {
    /// Coefficient `a_index` is not positive (or not finite), after the
    /// polynomial was negated to make `a0 > 0`; `a0 = 0` is reported as
    /// index 0 with value 0.
    Coefficient {
        /// `i` in `ai`, highest power first.
        index: usize,
        /// `ai` after the sign normalisation.
        value: f64,
    },
    /// The Hurwitz determinant `Δ_order` is not positive; it is the one
    /// whose normalised value set `η`.
    Minor {
        /// `k` in `Δk`.
        order: usize,
        /// `Δk` after the sign normalisation (not divided by `a1 ⋯ ak`).
        value: f64,
    },
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::Coefficient { index, value } => {
                write!(f, "coefficient a{index} = {value:e} is not positive")
            }
            Failure::Minor { order, value } => {
                write!(
                    f,
                    "Hurwitz determinant Δ{order} = {value:e} is not positive"
                )
            }
        }
    }
}

/// The normalised Hurwitz margin of `a0 λⁿ + … + an`, for any degree.
///
/// After negating the polynomial if `a0 < 0`: if some `ai ≤ 0` (or is not
/// finite), `η = −∞` and [`Failure::Coefficient`] names the first one.
/// Otherwise, by the Liénard–Chipart criterion only every other Hurwitz
/// determinant matters, and
///
/// `η = min over k ∈ {n−1, n−3, …, ≥ 1} of Δk / (a1 a2 ⋯ ak)`,
///
/// dividing each `Δk` by the product of the Hurwitz matrix's diagonal. For
/// the quartic this is Eq. (5)'s `Δ3/(a1a2a3) = 1 − a0a3/(a1a2) −
/// a1a4/(a2a3)` ([`quartic_eta`]); for degree ≤ 2 it is 1. Stable ⇔ `η > 0`.
/// `η` is unchanged when the polynomial is multiplied by `k > 0` or time is
/// rescaled (`λ → sλ`, `s > 0`).
///
/// # Panics
/// If `a` is empty.
#[track_caller]
pub fn hurwitz_margin(a: &[f64]) -> HurwitzMargin {
    assert!(!a.is_empty(), "a polynomial needs at least one coefficient");
    // With no usable a0 there is no sign to normalise by; a0 itself then
    // fails the positivity check below.
    let sign = if a[0].is_finite() && a[0] != 0.0 {
        a[0].signum()
    } else {
        1.0
    };
    let normalised: Vec<f64> = a.iter().map(|c| sign * c).collect();
    if let Some((index, &value)) = normalised
        .iter()
        .enumerate()
        .find(|(_, c)| !(c.is_finite() && **c > 0.0))
    {
        return HurwitzMargin {
            eta: f64::NEG_INFINITY,
            failed: Some(Failure::Coefficient { index, value }),
        };
    }

    let n = a.len() - 1;
    if n <= 2 {
        return HurwitzMargin {
            eta: 1.0,
            failed: None,
        };
    }
    // η is the same for p(λ) and k·p(ρλ); computing it for the k, ρ that
    // make a0 = an = 1 makes the *computed* η the same too, since the LU
    // below would otherwise pivot differently as the rows change scale.
    let root_scale = (normalised[n] / normalised[0]).powf(1.0 / n as f64);
    let canonical: Vec<f64> = normalised
        .iter()
        .enumerate()
        .map(|(i, c)| c / normalised[0] / root_scale.powi(i as i32))
        .collect();
    // Dividing column j by its diagonal entry a_{j+1} turns each leading
    // minor into Δk/(a1⋯ak) directly, with no overflow of the product.
    let mut unit_diagonal = hurwitz_matrix(&canonical);
    for (j, mut column) in unit_diagonal.column_iter_mut().enumerate() {
        column /= canonical[j + 1];
    }
    let (eta, order) = (1..n)
        .rev()
        .step_by(2)
        .map(|k| (leading_minor(&unit_diagonal, k), k))
        .fold((1.0, None), |best, (ratio, k)| {
            if ratio < best.0 {
                (ratio, Some(k))
            } else {
                best
            }
        });
    let failed = match order {
        Some(order) if eta <= 0.0 => Some(Failure::Minor {
            order,
            value: leading_minor(&hurwitz_matrix(&normalised), order),
        }),
        _ => None,
    };
    HurwitzMargin { eta, failed }
}

/// The decay rate `σ = −max Re λ` over the roots, in 1/s: every root has
/// `Re λ ≤ −σ`, so the slowest mode's envelope falls as `e^(−σt)`.
///
/// Positive ⇔ stable. `+∞` for a constant (no roots); `−∞` when the roots
/// cannot be found ([`try_roots`] fails: `a0 = 0` or a coefficient not
/// finite), the same verdict [`hurwitz_margin`] gives.
///
/// # Panics
/// If `a` is empty.
#[track_caller]
pub fn decay_rate(a: &[f64]) -> f64 {
    if let Ok(quartic) = <&[f64; 5]>::try_from(a)
        && let Some(roots) = crate::roots::quartic_roots(quartic)
    {
        return -roots.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    }
    match try_roots(a) {
        // Roots come least stable first.
        Ok(roots) => roots.first().map_or(f64::INFINITY, |root| -root.value.re),
        Err(_) => f64::NEG_INFINITY,
    }
}

/// The smallest damping ratio `ζ = −Re λ / |λ|` over all roots.
///
/// A decaying real root has `ζ = 1` and a growing one `ζ = −1`; a root at
/// `λ = 0` counts as `ζ = 0` (it neither decays nor grows), as does any
/// root on the imaginary axis. Positive ⇔ stable. `+∞` for a constant (no
/// roots); `−∞` when the roots cannot be found, as for [`decay_rate`].
///
/// # Panics
/// If `a` is empty.
#[track_caller]
pub fn min_damping(a: &[f64]) -> f64 {
    if let Ok(quartic) = <&[f64; 5]>::try_from(a)
        && let Some(roots) = crate::roots::quartic_roots(quartic)
    {
        return roots
            .iter()
            .map(|z| crate::roots::Root::new(*z).damping_ratio)
            .fold(f64::INFINITY, f64::min);
    }
    match try_roots(a) {
        Ok(roots) => roots
            .iter()
            .map(|root| root.damping_ratio)
            .fold(f64::INFINITY, f64::min),
        Err(_) => f64::NEG_INFINITY,
    }
}

/// Which margin a constraint is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MarginKind {
    /// [`hurwitz_margin`]'s `η`, dimensionless.
    Hurwitz,
    /// [`decay_rate`]'s `σ`, in 1/s.
    DecayRate,
    /// [`min_damping`]'s `ζ`, dimensionless.
    Damping,
}

impl MarginKind {
    /// Every kind, in a fixed order.
    pub const ALL: [MarginKind; 3] = [
        MarginKind::Hurwitz,
        MarginKind::DecayRate,
        MarginKind::Damping,
    ];

    /// This margin of the polynomial `a` (highest power first).
    ///
    /// # Panics
    /// If `a` is empty.
    #[track_caller]
    pub fn evaluate(&self, a: &[f64]) -> f64 {
        match self {
            MarginKind::Hurwitz => hurwitz_margin(a).eta,
            MarginKind::DecayRate => decay_rate(a),
            MarginKind::Damping => min_damping(a),
        }
    }

    /// The name used in problem files and reports.
    pub fn name(&self) -> &'static str {
        match self {
            MarginKind::Hurwitz => "hurwitz",
            MarginKind::DecayRate => "decay_rate",
            MarginKind::Damping => "damping",
        }
    }

    /// The unit of [`evaluate`](Self::evaluate)'s value: `""` when
    /// dimensionless.
    pub fn unit(&self) -> &'static str {
        match self {
            MarginKind::Hurwitz | MarginKind::Damping => "",
            MarginKind::DecayRate => "1/s",
        }
    }
}

impl fmt::Display for MarginKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for MarginKind {
    type Err = StabilityError;

    /// Parses a [`name`](MarginKind::name).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        MarginKind::ALL
            .into_iter()
            .find(|kind| kind.name() == s)
            .ok_or_else(|| StabilityError::UnknownMargin { name: s.to_owned() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::poly::Poly;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn general_margin_matches_quartic_eta(
            a in prop::array::uniform5(0.01f64..100.0)
        ) {
            let general = hurwitz_margin(&a).eta;
            let quartic = quartic_eta(&a);
            prop_assert!((general - quartic).abs() <= 1e-12 * quartic.abs().max(1.0));
        }
    }

    #[test]
    fn cubic_margin_is_one_minus_a0a3_over_a1a2() {
        let a = [2.0, 3.0, 5.0, 7.0];
        let margin = hurwitz_margin(&a);
        assert!((margin.eta - (1.0 - 14.0 / 15.0)).abs() < 1e-15);
        assert_eq!(margin.failed, None);
    }

    #[test]
    fn low_degrees_with_positive_coefficients_have_margin_one() {
        for a in [
            &[4.0][..],
            &[1.0, 2.0],
            &[3.0, 1e-3, 7.0],
            &[-3.0, -1.0, -2.0],
        ] {
            assert_eq!(
                hurwitz_margin(a),
                HurwitzMargin {
                    eta: 1.0,
                    failed: None
                }
            );
        }
    }

    #[test]
    fn a_non_positive_coefficient_is_named() {
        let margin = hurwitz_margin(&[1.0, 2.0, -3.0, 4.0, 0.0]);
        assert_eq!(margin.eta, f64::NEG_INFINITY);
        assert_eq!(
            margin.failed,
            Some(Failure::Coefficient {
                index: 2,
                value: -3.0
            })
        );
        // Negated to a0 > 0 first: −λ² + λ − 1 becomes λ² − λ + 1.
        let negated = hurwitz_margin(&[-1.0, 1.0, -1.0]);
        assert_eq!(
            negated.failed,
            Some(Failure::Coefficient {
                index: 1,
                value: -1.0
            })
        );
        let degenerate = hurwitz_margin(&[0.0, 1.0, 1.0]);
        assert_eq!(
            degenerate.failed,
            Some(Failure::Coefficient {
                index: 0,
                value: 0.0
            })
        );
        assert!(matches!(
            hurwitz_margin(&[1.0, f64::NAN]).failed,
            Some(Failure::Coefficient { index: 1, .. })
        ));
    }

    #[test]
    fn a_non_positive_minor_is_named() {
        // λ³ + λ² + λ + 2: Δ2 = a1a2 − a0a3 = −1.
        let margin = hurwitz_margin(&[1.0, 1.0, 1.0, 2.0]);
        assert!((margin.eta + 1.0).abs() < 1e-15);
        let Some(Failure::Minor { order: 2, value }) = margin.failed else {
            panic!("{:?}", margin.failed);
        };
        assert!((value + 1.0).abs() < 1e-15);
        assert_eq!(
            Failure::Minor {
                order: 2,
                value: -1.0
            }
            .to_string(),
            "Hurwitz determinant Δ2 = -1e0 is not positive"
        );
    }

    #[test]
    fn time_rescaling_leaves_the_computed_margin_unchanged() {
        // Found by the property test: before the margin was computed for
        // a0 = an = 1, rescaling time by 98.5 moved this η by 5e-9.
        let a = [
            1.496116579218924e-6,
            3.623541348879563e-5,
            0.007946179189082183,
            0.019472860189267752,
            0.028990317688619628,
            0.012198125849653619,
            0.0032399496695743497,
            0.00034955827785428334,
            2.7744280861506484e-5,
        ];
        let eta = hurwitz_margin(&a).eta;
        let rescaled =
            hurwitz_margin(&Poly::new(a.to_vec()).time_scale(98.50125997803201).coeffs).eta;
        assert!((eta - 0.24795181704330727).abs() < 1e-12);
        assert!((rescaled - eta).abs() < 1e-12, "{eta} became {rescaled}");
    }

    #[test]
    fn decay_rate_and_damping_of_a_known_quartic() {
        // (λ + 1)(λ + 2)(λ² + λ + 4): slowest −1/2 ± i√15/2, ζ = 1/4.
        let a = [1.0, 4.0, 9.0, 14.0, 8.0];
        assert!((decay_rate(&a) - 0.5).abs() < 1e-14);
        assert!((min_damping(&a) - 0.25).abs() < 1e-14);
        // (λ − 1)(λ + 3): grows as e^t.
        assert!((decay_rate(&[1.0, 2.0, -3.0]) + 1.0).abs() < 1e-15);
        assert_eq!(min_damping(&[1.0, 2.0, -3.0]), -1.0);
    }

    #[test]
    fn root_free_and_unsolvable_polynomials() {
        assert_eq!(decay_rate(&[2.0]), f64::INFINITY);
        assert_eq!(min_damping(&[2.0]), f64::INFINITY);
        assert_eq!(decay_rate(&[0.0, 1.0]), f64::NEG_INFINITY);
        assert_eq!(min_damping(&[1.0, f64::NAN]), f64::NEG_INFINITY);
    }

    #[test]
    fn margin_kinds_evaluate_name_and_parse() {
        let a = [1.0, 4.0, 9.0, 14.0, 8.0];
        assert_eq!(MarginKind::Hurwitz.evaluate(&a), hurwitz_margin(&a).eta);
        assert_eq!(MarginKind::DecayRate.evaluate(&a), decay_rate(&a));
        assert_eq!(MarginKind::Damping.evaluate(&a), min_damping(&a));
        let names: Vec<String> = MarginKind::ALL.iter().map(ToString::to_string).collect();
        assert_eq!(names, ["hurwitz", "decay_rate", "damping"]);
        let units: Vec<&str> = MarginKind::ALL.iter().map(MarginKind::unit).collect();
        assert_eq!(units, ["", "1/s", ""]);
        for kind in MarginKind::ALL {
            assert_eq!(kind.name().parse::<MarginKind>(), Ok(kind));
        }
        assert_eq!(
            "zeta".parse::<MarginKind>(),
            Err(StabilityError::UnknownMargin {
                name: "zeta".into()
            })
        );
    }
}
