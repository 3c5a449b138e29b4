//! Routh–Hurwitz stability for any degree, and the quartic's Eq. (5).
//!
//! A real polynomial is *Hurwitz* when every root has `Re λ < 0`. Two
//! independent tests live here: the Hurwitz matrix and its leading
//! principal minors `Δ1 … Δn` (used by the margin), and the Routh array
//! (used by [`is_hurwitz`]), so each can check the other.

use nalgebra::DMatrix;

use crate::error::check_coefficients;

/// The `n × n` Hurwitz matrix of `a0 λⁿ + … + an`, exactly as written
/// (no sign normalisation).
///
/// With 0-based `i, j`, `H[i][j] = a[2j − i + 1]`, zero outside `a0 … an`:
/// the first row is `a1 a3 a5 …`, the second `a0 a2 a4 …`, and each
/// further pair of rows repeats them shifted one column right. Its
/// diagonal is `a1, a2, …, an`.
pub fn hurwitz_matrix(a: &[f64]) -> DMatrix<f64> {
    let n = a.len().saturating_sub(1);
    DMatrix::from_fn(n, n, |i, j| {
        (2 * j + 1)
            .checked_sub(i)
            .and_then(|index| a.get(index))
            .copied()
            .unwrap_or(0.0)
    })
}

/// The Hurwitz determinants `[Δ1, …, Δn]`: the leading principal minors of
/// [`hurwitz_matrix`], for the coefficients exactly as written.
///
/// With `a0 > 0`, the polynomial is Hurwitz iff every `Δk > 0`.
pub fn hurwitz_minors(a: &[f64]) -> Vec<f64> {
    let h = hurwitz_matrix(a);
    (1..=h.nrows()).map(|k| leading_minor(&h, k)).collect()
}

/// `Δk`, the determinant of the top-left `k × k` block of `h`.
pub(crate) fn leading_minor(h: &DMatrix<f64>, k: usize) -> f64 {
    h.view((0, 0), (k, k)).determinant()
}

/// Whether every root of `a0 λⁿ + … + an` has `Re λ < 0`, by the Routh
/// array (independent of [`hurwitz_minors`]).
///
/// The sign of the whole polynomial does not matter: `a0 < 0` is negated
/// first. A polynomial that cannot be judged, because `a0 = 0` (its degree
/// is lower than written, with a root gone to infinity on an unknown side)
/// or a coefficient is not finite, is reported as **not** Hurwitz. A root
/// on the imaginary axis is not Hurwitz either. A nonzero constant has no
/// roots and is Hurwitz.
///
/// # Panics
/// If `a` is empty.
#[track_caller]
pub fn is_hurwitz(a: &[f64]) -> bool {
    if check_coefficients(a).is_err() {
        return false;
    }
    let sign = a[0].signum();
    // The Routh array starts from the even- and odd-indexed coefficients;
    // each new row eliminates the leading entry of the row two above it.
    // Hurwitz ⇔ all n + 1 leading entries are positive (given a0 > 0).
    let mut upper: Vec<f64> = a.iter().step_by(2).map(|c| sign * c).collect();
    let mut lower: Vec<f64> = a.iter().skip(1).step_by(2).map(|c| sign * c).collect();
    for _ in 1..a.len() {
        let pivot = lower[0];
        // A NaN or infinity means the array overflowed: no verdict, so not
        // stable.
        if !(pivot.is_finite() && pivot > 0.0) {
            return false;
        }
        let ratio = upper[0] / pivot;
        let next = (0..upper.len() - 1)
            .map(|j| upper[j + 1] - ratio * lower.get(j + 1).copied().unwrap_or(0.0))
            .collect();
        upper = std::mem::replace(&mut lower, next);
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::poly::Poly;
    use crate::regions::quartic_delta3;
    use proptest::prelude::*;

    #[test]
    fn hurwitz_matrix_layout_for_a_quintic() {
        let a = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let expected = DMatrix::from_row_slice(
            5,
            5,
            &[
                2.0, 4.0, 6.0, 0.0, 0.0, //
                1.0, 3.0, 5.0, 0.0, 0.0, //
                0.0, 2.0, 4.0, 6.0, 0.0, //
                0.0, 1.0, 3.0, 5.0, 0.0, //
                0.0, 0.0, 2.0, 4.0, 6.0,
            ],
        );
        assert_eq!(hurwitz_matrix(&a), expected);
        assert_eq!(hurwitz_matrix(&[3.0]).nrows(), 0);
    }

    #[test]
    fn minors_of_a_cubic_match_their_closed_forms() {
        let [a0, a1, a2, a3] = [2.0, 3.0, 5.0, 7.0];
        let minors = hurwitz_minors(&[a0, a1, a2, a3]);
        let expected = [a1, a1 * a2 - a0 * a3, a3 * (a1 * a2 - a0 * a3)];
        for (m, e) in minors.iter().zip(expected) {
            assert!((m - e).abs() < 1e-12 * e.abs());
        }
    }

    proptest! {
        #[test]
        fn quartic_delta3_is_the_third_hurwitz_minor(
            a in prop::array::uniform5(-10.0f64..10.0)
        ) {
            let minors = hurwitz_minors(&a);
            let delta3 = quartic_delta3(&a);
            let size = a.iter().map(|c| c.abs()).fold(1.0, f64::max).powi(4);
            prop_assert!((minors[2] - delta3).abs() <= 1e-12 * size);
        }
    }

    /// (λ + 1)ⁿ for n = 0 … 8.
    fn binomials() -> impl Iterator<Item = Poly> {
        (0..=8).map(|n| {
            (0..n).fold(Poly::constant(1.0), |p, _| {
                p.mul(&Poly::new(vec![1.0, 1.0]))
            })
        })
    }

    #[test]
    fn routh_and_minors_accept_stable_polynomials() {
        for p in binomials() {
            assert!(is_hurwitz(&p.coeffs), "{:?}", p.coeffs);
            assert!(hurwitz_minors(&p.coeffs).iter().all(|&d| d > 0.0));
            // The sign of the whole polynomial does not matter.
            assert!(is_hurwitz(&p.scale(-3.0).coeffs));
        }
    }

    #[test]
    fn routh_rejects_unstable_and_marginal_polynomials() {
        let unstable: [&[f64]; 6] = [
            &[1.0, -1.0],               // λ − 1
            &[1.0, 0.0, 1.0],           // λ² + 1: on the axis
            &[1.0, 1.0, 1.0, 1.0],      // (λ + 1)(λ² + 1)
            &[1.0, 1.0, 1.0, 2.0],      // all ai > 0 but Δ2 < 0
            &[1.0, 1.0, 2.0, 2.0, 3.0], // all ai > 0 but Δ3 < 0
            &[1.0, 2.0, 3.0, 4.0, 0.0], // a root at 0
        ];
        for a in unstable {
            assert!(!is_hurwitz(a), "{a:?}");
        }
    }

    #[test]
    fn routh_refuses_polynomials_it_cannot_judge() {
        assert!(!is_hurwitz(&[0.0, 1.0, 2.0]));
        assert!(!is_hurwitz(&[1.0, f64::NAN, 2.0]));
        assert!(!is_hurwitz(&[1.0, f64::INFINITY, 2.0]));
        assert!(is_hurwitz(&[-2.0]));
    }
}
