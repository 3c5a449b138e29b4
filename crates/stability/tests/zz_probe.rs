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


use std::cell::Cell;
use proptest::test_runner::{TestRunner, Config};
#[test]
fn probe() {
    let worst_k = Cell::new(0.0f64);
    let worst_s = Cell::new(0.0f64);
    let mut runner = TestRunner::new(Config::with_cases(5000));
    runner.run(&(prop_oneof![polynomial_from_coefficients(), polynomial_from_roots().prop_map(|(p, _)| p)], decades(-6.0, 6.0), decades(-2.0, 2.0)), |(p, k, s)| {
        let eta = hurwitz_margin(&p.coeffs).eta;
        if eta.is_finite() {
            let a = (hurwitz_margin(&p.scale(k).coeffs).eta - eta).abs() / eta.abs().max(1.0);
            let b = (hurwitz_margin(&p.time_scale(s).coeffs).eta - eta).abs() / eta.abs().max(1.0);
            worst_k.set(worst_k.get().max(a));
            if b > worst_s.get() { println!("{b:e} s={s} eta={eta} {:?}", p.coeffs); }
            worst_s.set(worst_s.get().max(b));
        }
        Ok(())
    }).unwrap();
    println!("worst scale {:e} worst time {:e}", worst_k.get(), worst_s.get());
    let worst_gap = Cell::new(0.0f64);
    runner.run(&polynomial_from_roots(), |(p, truth)| {
        let (_, scale) = rightmost_and_scale(&truth);
        let truth_rate = -rightmost_and_scale(&truth).0;
        if scale < 0.5 { println!("case {truth_rate} {} {scale}", decay_rate(&p.coeffs)); }
        let e = (decay_rate(&p.coeffs) - truth_rate).abs() / scale;
        if e > worst_gap.get() { println!("gap {e:e} {truth_rate} {}", decay_rate(&p.coeffs)); }
        worst_gap.set(worst_gap.get().max(e));
        Ok(())
    }).unwrap();
    println!("worst decay-rate error / scale {:e}", worst_gap.get());
}
