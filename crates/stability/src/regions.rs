//! The conditions under which every root of a quartic lies in the region
//! a requirement asks for, each written once for any [`Ring`] so that the
//! solver (`f64`), the proofs ([`crate::Interval`], [`crate::Dual`]) and
//! the spin search ([`crate::SpinPoly`]) use the same expressions.
//!
//! A quartic is `a0 λ⁴ + a1 λ³ + a2 λ² + a3 λ + a4`, stored `[a0, …, a4]`.
//!
//! * Hurwitz margin `η ≥ c` ([`hurwitz_conditions`]): every `ai > 0` and
//!   `Δ3 − c a1 a2 a3 ≥ 0`, with `Δ3 = a3(a1a2 − a0a3) − a1²a4` (Eq. 5).
//!   Since `η = Δ3/(a1a2a3)`, this is `η ≥ c`. With every coefficient
//!   strictly positive, `Δ3 = 0` still puts a pair of roots on the
//!   imaginary axis, so a requirement of 0 asks for `Δ3 > 0` (asymptotic
//!   stability, Eq. 5) and the boundary itself fails.
//! * Decay rate `σ` ([`decay_conditions`]): every root has `Re λ ≤ −σ`
//!   exactly when `q(μ) = p(μ − σ)` has its roots in the closed left
//!   half-plane: the same conditions on `q` ([`shift`]).
//! * Damping ratio `ζ` ([`damping_conditions`]): every root in the sector
//!   `|arg(−λ)| < θ`, `cos θ = ζ`. A root leaves that sector only by
//!   crossing one of its two edges (the other is the mirror image, as the
//!   roots of a real polynomial come in conjugate pairs) or by passing
//!   through `λ = 0`. A root on the edge `λ = ρ e^{jψ}`, `ψ = π − θ`, makes
//!   `A(ρ) = Re p(ρe^{jψ})` and `B(ρ)/ρ = Im p(ρe^{jψ})/ρ` share the root
//!   `ρ`, so their resultant vanishes. [`damping_discriminant`] is that
//!   resultant divided by the positive factor `a0 (1 − ζ²)²`; at `ζ = 0` it
//!   is `Δ3²`. For a quartic with every root inside the sector it is
//!   positive (a pair of roots mirrored in the edge's line would also make
//!   it vanish, but one of such a pair lies outside the sector). So, over
//!   a connected set of quartics with `a0 > 0`: if `a4 > 0` and the
//!   discriminant is positive throughout, and the roots are in the sector
//!   at one member, they are in it at every member. The one member is
//!   checked with [`sector_polynomial`], whose roots are those of `p`
//!   rotated by `±φ` (`φ = arcsin ζ`): it is Hurwitz exactly when `p`'s
//!   roots lie in the sector.

use crate::scalar::{Real, Ring};

/// One condition: `value > 0` when `strict`, else `value ≥ 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Condition<T> {
    /// The quantity whose sign decides.
    pub value: T,
    /// Whether 0 itself fails.
    pub strict: bool,
    /// A quantity that is positive wherever the other conditions hold and
    /// of the same size as `value`'s parts, so that `value / scale` is a
    /// dimensionless margin that varies little over the envelope (`η − c`
    /// for the Hurwitz condition). Proofs bound the quotient, which needs
    /// far fewer boxes than `value` itself when `value` spans decades.
    pub scale: Option<T>,
}

impl<T> Condition<T> {
    /// `value > 0`.
    pub fn positive(value: T) -> Self {
        Condition {
            value,
            strict: true,
            scale: None,
        }
    }

    /// `value ≥ 0`.
    pub fn non_negative(value: T) -> Self {
        Condition {
            value,
            strict: false,
            scale: None,
        }
    }

    /// The same condition, with a scale for proofs.
    pub fn scaled_by(self, scale: T) -> Self {
        Condition {
            scale: Some(scale),
            ..self
        }
    }
}

impl Condition<f64> {
    /// Whether the condition holds (NaN never does).
    pub fn holds(&self) -> bool {
        if self.strict {
            self.value > 0.0
        } else {
            self.value >= 0.0
        }
    }
}

/// The quartic's third Hurwitz determinant, Eq. (5):
/// `Δ3 = a3(a1a2 − a0a3) − a1²a4`.
///
/// With `a0 > 0`, the quartic is stable iff every `ai > 0` and `Δ3 > 0`.
#[inline]
pub fn quartic_delta3<T: Ring>(a: &[T; 5]) -> T {
    let [a0, a1, a2, a3, a4] = *a;
    a3 * (a1 * a2 - a0 * a3) - a1 * a1 * a4
}

/// `η ≥ c` for a quartic whose `Δ3` is given: `a0 … a4 > 0` and
/// `Δ3 − c a1 a2 a3 ≥ 0`, or `> 0` when `strict`. A margin of 0 is asked
/// for strictly: `Δ3 = 0` is a pair of roots on the imaginary axis, stable
/// only in the sense of not growing, and Eq. (5) asks `Δ3 > 0`.
///
/// `delta3` is passed in, not computed from `a`, so that a caller who
/// knows it in factored form can keep exact zeros exact (a box whose
/// `Cnβ = 0` has `Δ3 = 0` identically, and rounding must not turn that
/// into a small negative number).
#[inline]
pub fn hurwitz_conditions<T: Ring>(a: &[T; 5], delta3: T, c: T, strict: bool) -> [Condition<T>; 6] {
    let [a0, a1, a2, a3, a4] = *a;
    let margin = delta3 - c * a1 * a2 * a3;
    let margin = if strict {
        Condition::positive(margin)
    } else {
        Condition::non_negative(margin)
    };
    [
        Condition::positive(a0),
        Condition::positive(a1),
        Condition::positive(a2),
        Condition::positive(a3),
        Condition::positive(a4),
        margin.scaled_by(a1 * a2 * a3),
    ]
}

/// `q(μ) = p(μ − σ)`: every root moves right by `σ`.
#[inline]
pub fn shift<T: Ring>(a: &[T; 5], sigma: T) -> [T; 5] {
    let [a0, a1, a2, a3, a4] = *a;
    let k = T::from_f64;
    let (s2, s3) = (sigma * sigma, sigma * sigma * sigma);
    [
        a0,
        a1 - k(4.0) * a0 * sigma,
        a2 - k(3.0) * a1 * sigma + k(6.0) * a0 * s2,
        a3 - k(2.0) * a2 * sigma + k(3.0) * a1 * s2 - k(4.0) * a0 * s3,
        a4 - a3 * sigma + a2 * s2 - a1 * s3 + a0 * s3 * sigma,
    ]
}

/// `Δ3` of the shifted quartic `p(μ − σ)`, as a polynomial in `σ` around
/// `Δ3` of `p` itself (given, as in [`hurwitz_conditions`]):
///
/// `Δ3 + 2σ a1(4a0a4 − a1a3 − a2²) − 4σ²(4a0²a4 − a0a1a3 − a0a2² − 2a1²a2)
///  − 8σ³ a1(4a0a2 + a1²) + 16σ⁴ a0(2a0a2 + 3a1²) − 96σ⁵ a0²a1 + 64σ⁶ a0³`.
///
/// For a lightly damped mode `Δ3` is a tiny difference of large products,
/// and expanding it again from the shifted coefficients would bury a small
/// decay rate's effect in that cancellation; written this way, with `Δ3`
/// in factored form, the cancellation stays out, and what `σ` adds is a
/// small correction.
#[inline]
pub fn shifted_delta3<T: Ring>(a: &[T; 5], delta3: T, sigma: T) -> T {
    let [a0, a1, a2, a3, a4] = *a;
    let k = T::from_f64;
    let c1 = k(2.0) * a1 * (k(4.0) * a0 * a4 - a1 * a3 - a2 * a2);
    let c2 =
        k(-4.0) * (k(4.0) * a0 * a0 * a4 - a0 * a1 * a3 - a0 * a2 * a2 - k(2.0) * a1 * a1 * a2);
    let c3 = k(-8.0) * a1 * (k(4.0) * a0 * a2 + a1 * a1);
    let c4 = k(16.0) * a0 * (k(2.0) * a0 * a2 + k(3.0) * a1 * a1);
    let c5 = k(-96.0) * a0 * a0 * a1;
    let c6 = k(64.0) * a0 * a0 * a0;
    delta3 + sigma * (c1 + sigma * (c2 + sigma * (c3 + sigma * (c4 + sigma * (c5 + sigma * c6)))))
}

/// Every root has `Re λ ≤ −σ` (`< 0` when `σ = 0`): the conditions of
/// [`hurwitz_conditions`] at `c = 0` for `p(μ − σ)`, its `Δ3` from
/// [`shifted_delta3`].
#[inline]
pub fn decay_conditions<T: Ring>(
    a: &[T; 5],
    delta3: T,
    sigma: T,
    strict: bool,
) -> [Condition<T>; 6] {
    let q = shift(a, sigma);
    hurwitz_conditions(
        &q,
        shifted_delta3(a, delta3, sigma),
        T::from_f64(0.0),
        strict,
    )
}

/// The resultant of `Re p(ρe^{jψ})` and `Im p(ρe^{jψ})/ρ` in `ρ`, with
/// `cos ψ = −ζ`, divided by `a0 (1 − ζ²)²`: zero exactly when a root lies
/// on an edge of the damping sector (or a mirrored pair straddles it).
/// Expanded once by computer algebra and checked against a Sylvester
/// determinant in the tests.
///
/// It is a polynomial in `ζ²` whose constant term is `Δ3²`:
/// `Δ3² + Σ_{k=1..6} (−4ζ²)^k F_k(a)`. For a lightly damped quartic `Δ3`
/// is small beside the products of coefficients it is made of, and the
/// discriminant smaller still; written this way, with `Δ3` given in a
/// factored form (`delta3`), the cancellation is confined to the `F_k`,
/// whose weight `ζ^2k` keeps it from swamping the result.
pub fn damping_discriminant<T: Ring>(a: &[T; 5], delta3: T, zeta: T) -> T {
    let [a0, a1, a2, a3, a4] = *a;
    let k = T::from_f64;
    let (a0_2, a1_2, a2_2, a3_2, a4_2) = (a0 * a0, a1 * a1, a2 * a2, a3 * a3, a4 * a4);
    let (a0_3, a1_3, a2_3, a3_3, a4_3) = (a0_2 * a0, a1_2 * a1, a2_2 * a2, a3_2 * a3, a4_2 * a4);
    let (a1_4, a3_4) = (a1_2 * a1_2, a3_2 * a3_2);
    let f1 = k(16.0) * a0_2 * a1 * a3 * a4_2 - k(4.0) * a0_2 * a2 * a3_2 * a4
        + k(3.0) * a0_2 * a3_4
        - k(4.0) * a0 * a1_2 * a2 * a4_2
        - k(2.0) * a0 * a1_2 * a3_2 * a4
        - k(4.0) * a0 * a1 * a2_2 * a3 * a4
        - a0 * a1 * a2 * a3_3
        + a0 * a2_3 * a3_2
        + k(3.0) * a1_4 * a4_2
        - a1_3 * a2 * a3 * a4
        + a1_3 * a3_3
        + a1_2 * a2_3 * a4;
    let f2 = k(16.0) * a0_3 * a4_3 + k(24.0) * a0_2 * a1 * a3 * a4_2
        - k(8.0) * a0_2 * a2_2 * a4_2
        - k(4.0) * a0_2 * a2 * a3_2 * a4
        + k(3.0) * a0_2 * a3_4
        - k(4.0) * a0 * a1_2 * a2 * a4_2
        - a0 * a1_2 * a3_2 * a4
        - k(2.0) * a0 * a1 * a2_2 * a3 * a4
        + a0 * a1 * a2 * a3_3
        + a0 * a2_2 * a2_2 * a4
        + k(3.0) * a1_4 * a4_2
        + a1_3 * a2 * a3 * a4;
    let f3 = k(32.0) * a0_3 * a4_3 + k(16.0) * a0_2 * a1 * a3 * a4_2 - k(8.0) * a0_2 * a2_2 * a4_2
        + a0_2 * a2 * a3_2 * a4
        + a0_2 * a3_4
        + a0 * a1_2 * a2 * a4_2
        + a0 * a1 * a2_2 * a3 * a4
        + a1_4 * a4_2;
    let f4 = a0
        * a4
        * (k(24.0) * a0_2 * a4_2 + k(6.0) * a0 * a1 * a3 * a4 - k(2.0) * a0 * a2_2 * a4
            + a0 * a2 * a3_2
            + a1_2 * a2 * a4);
    let f5 = a0_2 * a4_2 * (k(8.0) * a0 * a4 + a1 * a3);
    let f6 = a0_3 * a4_3;
    // Horner in w = −4ζ².
    let w = k(-4.0) * zeta * zeta;
    let tail = ((((f6 * w + f5) * w + f4) * w + f3) * w + f2) * w + f1;
    delta3 * delta3 + w * tail
}

/// The conditions on a connected set of quartics that keep every root in
/// the damping sector of `ζ` throughout, once it holds at one member:
/// `a0 > 0`, `a4 > 0` and [`damping_discriminant`] `> 0`, with `Δ3` given
/// (see [`hurwitz_conditions`] for why).
pub fn damping_conditions<T: Ring>(a: &[T; 5], delta3: T, zeta: T) -> [Condition<T>; 3] {
    let [_, a1, a2, a3, _] = *a;
    let product = a1 * a2 * a3;
    [
        Condition::positive(a[0]),
        Condition::positive(a[4]),
        // The discriminant is about Δ3² ≈ (η a1 a2 a3)².
        Condition::positive(damping_discriminant(a, delta3, zeta)).scaled_by(product * product),
    ]
}

/// `r(λ) = p(λe^{jφ}) p(λe^{−jφ})` with `cos φ = cos_phi` (`φ = arcsin ζ`),
/// degree 8, highest power first: its roots are those of `p` rotated by
/// `±φ`, so it is Hurwitz exactly when every root of `p` has damping
/// ratio above `ζ`.
pub fn sector_polynomial<T: Ring>(a: &[T; 5], cos_phi: T) -> [T; 9] {
    let k = T::from_f64;
    // cos(mφ) by the Chebyshev recurrence.
    let mut cos_m = [k(1.0), cos_phi, k(0.0), k(0.0), k(0.0)];
    for m in 2..5 {
        cos_m[m] = k(2.0) * cos_phi * cos_m[m - 1] - cos_m[m - 2];
    }
    std::array::from_fn(|n| {
        // r_n = Σ_{i+j=n} a_i a_j cos((j − i)φ).
        let mut sum = k(0.0);
        for i in 0..5 {
            if let Some(j) = n.checked_sub(i).filter(|&j| j < 5) {
                sum = sum + a[i] * a[j] * cos_m[i.abs_diff(j)];
            }
        }
        sum
    })
}

/// The first column of the Routh array of `c[0] λⁿ + … + c[n]`: with
/// `c[0] > 0`, the polynomial is Hurwitz iff every entry is positive.
///
/// # Panics
/// If `c` is empty.
#[track_caller]
pub fn routh_column<T: Real>(c: &[T]) -> Vec<T> {
    assert!(!c.is_empty(), "a polynomial needs a coefficient");
    let mut upper: Vec<T> = c.iter().step_by(2).copied().collect();
    let mut lower: Vec<T> = c.iter().skip(1).step_by(2).copied().collect();
    let mut column = vec![upper[0]];
    while let Some(&pivot) = lower.first() {
        column.push(pivot);
        let ratio = upper[0] / pivot;
        let next: Vec<T> = (0..upper.len() - 1)
            .map(|j| upper[j + 1] - ratio * lower.get(j + 1).copied().unwrap_or(T::from_f64(0.0)))
            .collect();
        upper = std::mem::replace(&mut lower, next);
    }
    column
}

/// Whether every entry of [`routh_column`] of `c` is positive (so, with
/// `c[0] > 0`, whether the polynomial is Hurwitz), without allocating for
/// degrees up to 8: the same entries, in the same arithmetic, stopping at
/// the first that is not positive.
pub fn routh_positive(c: &[f64]) -> bool {
    const MOST: usize = 5;
    if c.len() > 2 * MOST || c.is_empty() {
        return routh_column(c).iter().all(|&x| x > 0.0);
    }
    let row = |offset: usize| {
        let mut r = [0.0; MOST];
        for (slot, &x) in r.iter_mut().zip(c.iter().skip(offset).step_by(2)) {
            *slot = x;
        }
        r
    };
    let (mut upper, mut lower) = (row(0), row(1));
    let (mut upper_len, mut lower_len) = (c.len().div_ceil(2), c.len() / 2);
    // `> 0` is false for NaN too (a zero pivot's ratio).
    let positive = |x: f64| x > 0.0;
    if !positive(upper[0]) {
        return false;
    }
    while lower_len > 0 {
        let pivot = lower[0];
        if !positive(pivot) {
            return false;
        }
        let ratio = upper[0] / pivot;
        let next_len = upper_len - 1;
        let mut next = [0.0; MOST];
        for (j, slot) in next[..next_len].iter_mut().enumerate() {
            let below = if j + 1 < lower_len { lower[j + 1] } else { 0.0 };
            *slot = upper[j + 1] - ratio * below;
        }
        (upper, upper_len) = (lower, lower_len);
        (lower, lower_len) = (next, next_len);
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::poly::Poly;
    use crate::roots::roots;
    use nalgebra::{Complex, DMatrix};
    use proptest::prelude::*;

    /// A quartic from two conjugate pairs given by damping ratio and
    /// natural frequency.
    fn quartic(pairs: [(f64, f64); 2]) -> [f64; 5] {
        let roots: Vec<Complex<f64>> = pairs
            .iter()
            .flat_map(|&(zeta, wn)| {
                let (re, im) = (-zeta * wn, wn * (1.0 - zeta * zeta).sqrt());
                [Complex::new(re, im), Complex::new(re, -im)]
            })
            .collect();
        Poly::from_roots(&roots).coeffs.try_into().unwrap()
    }

    proptest! {
        #[test]
        fn routh_positive_agrees_with_the_whole_column(
            c in proptest::collection::vec(-3.0_f64..3.0, 1..=9),
        ) {
            let column = routh_column(&c);
            prop_assert_eq!(routh_positive(&c), column.iter().all(|&x| x > 0.0));
        }
    }

    #[test]
    fn routh_positive_agrees_on_hurwitz_products_of_every_degree() {
        // (λ + 1)(λ + 2)…: Hurwitz; with one factor (λ − 0.5): not.
        for n in 1..=8 {
            let stable = Poly::from_roots(
                &(1..=n)
                    .map(|k| Complex::new(-(k as f64), 0.0))
                    .collect::<Vec<_>>(),
            );
            assert!(routh_positive(&stable.coeffs), "degree {n}");
            let mut roots: Vec<Complex<f64>> =
                (1..n).map(|k| Complex::new(-(k as f64), 0.0)).collect();
            roots.push(Complex::new(0.5, 0.0));
            assert!(
                !routh_positive(&Poly::from_roots(&roots).coeffs),
                "degree {n}"
            );
        }
    }

    fn min_damping(a: &[f64; 5]) -> f64 {
        roots(a)
            .iter()
            .map(|r| r.damping_ratio)
            .fold(f64::INFINITY, f64::min)
    }

    /// The Sylvester resultant of Re p(ρe^{jψ}) and Im p(ρe^{jψ})/ρ, by
    /// nalgebra's LU: an independent computation of the discriminant.
    fn sylvester(a: &[f64; 5], zeta: f64) -> f64 {
        let psi = std::f64::consts::PI - zeta.acos();
        // Real part: Σ a_{4−k} cos(kψ) ρ^k; imaginary part over ρ.
        let re: Vec<f64> = (0..5)
            .rev()
            .map(|k| a[4 - k] * (k as f64 * psi).cos())
            .collect();
        let im: Vec<f64> = (1..5)
            .rev()
            .map(|k| a[4 - k] * (k as f64 * psi).sin())
            .collect();
        let mut m = DMatrix::zeros(7, 7);
        for row in 0..3 {
            for (j, &c) in re.iter().enumerate() {
                m[(row, row + j)] = c;
            }
        }
        for row in 0..4 {
            for (j, &c) in im.iter().enumerate() {
                m[(3 + row, row + j)] = c;
            }
        }
        m.determinant()
    }

    proptest! {
        #[test]
        fn the_discriminant_is_the_sylvester_resultant(
            a in prop::array::uniform5(0.2f64..3.0),
            zeta in 0.01f64..0.95,
        ) {
            let d = damping_discriminant(&a, quartic_delta3(&a), zeta);
            let s = sylvester(&a, zeta) / (a[0] * (1.0 - zeta * zeta).powi(2));
            let scale = 1.0 + d.abs().max(s.abs());
            prop_assert!((d - s).abs() <= 1e-9 * scale, "{d} vs {s}");
        }

        #[test]
        fn the_sector_polynomial_is_hurwitz_exactly_inside_the_sector(
            z1 in 0.02f64..0.98, w1 in 0.1f64..5.0, z2 in 0.02f64..0.98, w2 in 0.1f64..5.0,
            zeta in 0.01f64..0.95,
        ) {
            let a = quartic([(z1, w1), (z2, w2)]);
            let inside = z1.min(z2) > zeta;
            // Away from the edge, so that rounding cannot decide.
            prop_assume!((z1.min(z2) - zeta).abs() > 1e-6);
            let r = sector_polynomial(&a, (1.0 - zeta * zeta).sqrt());
            let hurwitz = routh_column(&r).iter().all(|&x| x > 0.0);
            prop_assert_eq!(hurwitz, inside);
            // Inside the sector the discriminant is positive.
            if inside {
                prop_assert!(damping_discriminant(&a, quartic_delta3(&a), zeta) > 0.0);
            }
        }

        #[test]
        fn decay_conditions_hold_exactly_when_the_roots_are_left_of_minus_sigma(
            z1 in 0.02f64..0.98, w1 in 0.1f64..5.0, z2 in 0.02f64..0.98, w2 in 0.1f64..5.0,
            sigma in 0.0f64..2.0,
        ) {
            let a = quartic([(z1, w1), (z2, w2)]);
            let slowest = (z1 * w1).min(z2 * w2);
            prop_assume!((slowest - sigma).abs() > 1e-6);
            let holds = decay_conditions(&a, quartic_delta3(&a), sigma, sigma == 0.0)
                .iter()
                .all(Condition::holds);
            prop_assert_eq!(holds, slowest > sigma);
        }
    }

    #[test]
    fn the_shifted_delta3_is_delta3_of_the_shifted_quartic() {
        for (a, sigma) in [
            ([1.0, 2.0, 4.0, 2.0, 3.0], 0.3),
            ([0.7, 1.3, 5.1, 0.9, 2.2], -0.8),
            ([2.0, 0.01, 3.0, 0.02, 1.0], 1e-3),
        ] {
            let expanded = quartic_delta3(&shift(&a, sigma));
            let around = shifted_delta3(&a, quartic_delta3(&a), sigma);
            let size: f64 = a.iter().map(|x| x.abs()).sum::<f64>().powi(4);
            assert!((expanded - around).abs() <= 1e-13 * size, "{a:?} {sigma}");
        }
    }

    #[test]
    fn the_discriminant_vanishes_on_the_sector_edge_and_is_delta3_squared_at_zero() {
        let a = quartic([(0.3, 1.7), (0.6, 0.8)]);
        let d3 = quartic_delta3(&a);
        assert!(damping_discriminant(&a, d3, 0.3).abs() < 1e-12);
        assert!(damping_discriminant(&a, d3, 0.29) > 0.0);
        assert!(damping_discriminant(&a, d3, 0.31) < 0.0);
        assert!((min_damping(&a) - 0.3).abs() < 1e-12);
        assert!((damping_discriminant(&a, d3, 0.0) - d3 * d3).abs() < 1e-12 * d3 * d3);
    }

    #[test]
    fn a_margin_of_zero_refuses_a_pair_on_the_imaginary_axis() {
        // (λ² + 1)(λ² + 2λ + 3): a pair on the imaginary axis, Δ3 = 0.
        let a = [1.0, 2.0, 4.0, 2.0, 3.0];
        assert_eq!(quartic_delta3(&a), 0.0);
        let holds = |c: f64, strict: bool| {
            hurwitz_conditions(&a, 0.0, c, strict)
                .iter()
                .all(Condition::holds)
        };
        assert!(!holds(0.0, true));
        assert!(holds(0.0, false));
        assert!(!holds(1e-9, false));
        // Moved left, the same pair meets η > 0.
        let left = shift(&a, -1e-3);
        assert!(
            hurwitz_conditions(&left, quartic_delta3(&left), 0.0, true)
                .iter()
                .all(Condition::holds)
        );
        // λ⁴ + 1 has Δ3 = 0 too but zero coefficients: refused either way.
        let b = [1.0, 0.0, 0.0, 0.0, 1.0];
        assert!(
            !hurwitz_conditions(&b, quartic_delta3(&b), 0.0, false)
                .iter()
                .all(Condition::holds)
        );
    }

    #[test]
    fn routh_column_of_a_known_polynomial() {
        // (λ+1)(λ+2)(λ+3) = λ³ + 6λ² + 11λ + 6: column 1, 6, 10, 6.
        let column = routh_column(&[1.0, 6.0, 11.0, 6.0]);
        assert_eq!(column.len(), 4);
        for (c, e) in column.iter().zip([1.0, 6.0, 10.0, 6.0]) {
            assert!((c - e).abs() < 1e-12);
        }
    }
}
