//! Property tests: the Routh array, the Hurwitz margin and the companion
//! matrix roots must tell the same story, and the margins must not depend
//! on how the polynomial is scaled.

use nalgebra::Complex;
use proptest::prelude::*;
use slungwheel_stability::{Poly, decay_rate, hurwitz_margin, is_hurwitz, roots};

/// Cases per property: enough to cover degrees 2–8 in every mix of real
/// roots and pairs while keeping the crate's tests under a few seconds.
const CASES: u32 = 200;

/// `10^x` for `x` uniform in `[lo, hi]`.
fn decades(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..=hi).prop_map(|x| 10f64.powf(x))
}

/// A polynomial of degree 2–8 with its roots: moduli over three decades,
/// conjugate pairs with |ζ| in [0.05, 0.95], so no root is closer to the
/// imaginary axis than 5 % of its modulus. Half the cases are stable; the
/// rest have a random sign on each root's real part. An overall factor
/// over ±six decades exercises the `a0 < 0` normalisation.
fn polynomial_from_roots() -> impl Strategy<Value = (Poly, Vec<Complex<f64>>)> {
    (2usize..=8)
        .prop_flat_map(|degree| (Just(degree), 0..=degree / 2))
        .prop_flat_map(|(degree, pairs)| {
            (
                prop::collection::vec((decades(-1.0, 2.0), any::<bool>()), degree - 2 * pairs),
                prop::collection::vec((decades(-1.0, 2.0), 0.05f64..0.95, any::<bool>()), pairs),
                any::<bool>(),
                decades(-6.0, 6.0),
                any::<bool>(),
            )
        })
        .prop_map(|(reals, pairs, all_stable, factor, negate)| {
            let side = |grows: bool| if grows && !all_stable { 1.0 } else { -1.0 };
            let mut roots: Vec<Complex<f64>> = reals
                .iter()
                .map(|&(modulus, grows)| Complex::new(side(grows) * modulus, 0.0))
                .collect();
            for &(modulus, damping, grows) in &pairs {
                let root = Complex::new(
                    side(grows) * damping * modulus,
                    modulus * (1.0 - damping * damping).sqrt(),
                );
                roots.extend([root, root.conj()]);
            }
            let sign = if negate { -1.0 } else { 1.0 };
            (Poly::from_roots(&roots).scale(sign * factor), roots)
        })
}

/// A polynomial of degree 2–8 with coefficients over four decades, each
/// after `a0` negative one time in ten, times an overall ±1.
fn polynomial_from_coefficients() -> impl Strategy<Value = Poly> {
    (2usize..=8)
        .prop_flat_map(|degree| {
            (
                prop::collection::vec((decades(-2.0, 2.0), prop::bool::weighted(0.1)), degree + 1),
                any::<bool>(),
            )
        })
        .prop_map(|(terms, negate)| {
            let sign = if negate { -1.0 } else { 1.0 };
            Poly::new(
                terms
                    .iter()
                    .enumerate()
                    .map(|(i, &(magnitude, flip))| {
                        sign * if flip && i > 0 { -magnitude } else { magnitude }
                    })
                    .collect(),
            )
        })
}

/// The largest real part among `roots`, and the largest modulus (the scale
/// against which "close to the imaginary axis" is judged).
fn rightmost_and_scale(roots: &[Complex<f64>]) -> (f64, f64) {
    let rightmost = roots.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    let scale = roots.iter().map(|z| z.norm()).fold(0.0, f64::max);
    (rightmost, scale)
}

fn computed_roots(p: &Poly) -> Vec<Complex<f64>> {
    roots(&p.coeffs).iter().map(|root| root.value).collect()
}

/// `|x − y|` within `tol` of `max(1, |x|)`; two equal infinities agree.
fn close(x: f64, y: f64, tol: f64) -> bool {
    x == y || (x - y).abs() <= tol * x.abs().max(1.0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    #[test]
    fn routh_verdict_matches_the_generating_roots((p, truth) in polynomial_from_roots()) {
        let (rightmost, _) = rightmost_and_scale(&truth);
        let stable = is_hurwitz(&p.coeffs);
        prop_assert_eq!(stable, rightmost < 0.0, "{:?}", p.coeffs);
        prop_assert_eq!(hurwitz_margin(&p.coeffs).eta > 0.0, stable);
        let (computed, _) = rightmost_and_scale(&computed_roots(&p));
        prop_assert_eq!(computed < 0.0, stable);
    }

    #[test]
    fn routh_verdict_matches_the_computed_roots(p in polynomial_from_coefficients()) {
        let (rightmost, scale) = rightmost_and_scale(&computed_roots(&p));
        prop_assume!(rightmost.abs() > 1e-6 * scale);
        let stable = is_hurwitz(&p.coeffs);
        prop_assert_eq!(stable, rightmost < 0.0, "{:?}", p.coeffs);
        prop_assert_eq!(hurwitz_margin(&p.coeffs).eta > 0.0, stable);
    }

    #[test]
    fn hurwitz_margin_ignores_scale_and_time_unit(
        p in prop_oneof![polynomial_from_coefficients(), polynomial_from_roots().prop_map(|(p, _)| p)],
        factor in decades(-6.0, 6.0),
        time_unit in decades(-2.0, 2.0),
    ) {
        let eta = hurwitz_margin(&p.coeffs).eta;
        let scaled = hurwitz_margin(&p.scale(factor).coeffs).eta;
        let rescaled = hurwitz_margin(&p.time_scale(time_unit).coeffs).eta;
        prop_assert!(close(scaled, eta, 1e-9), "η {} became {} times {}", eta, scaled, factor);
        prop_assert!(close(rescaled, eta, 1e-9), "η {} became {} at λ → {}λ", eta, rescaled, time_unit);
    }

    #[test]
    fn decay_rate_is_where_the_shifted_polynomial_stops_being_hurwitz(
        (p, truth) in polynomial_from_roots()
    ) {
        let sigma = decay_rate(&p.coeffs);
        let (_, scale) = rightmost_and_scale(&truth);
        // The shifted polynomial's rightmost root then sits 1e-6·scale to
        // either side of the imaginary axis.
        let gap = 1e-6 * scale;
        prop_assert!(is_hurwitz(&p.shift(sigma - gap).coeffs), "σ = {} for {:?}", sigma, p.coeffs);
        prop_assert!(!is_hurwitz(&p.shift(sigma + gap).coeffs), "σ = {} for {:?}", sigma, p.coeffs);
    }
}
