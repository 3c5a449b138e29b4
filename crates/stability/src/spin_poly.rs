//! Polynomials of low degree in one variable, as a [`Ring`], so that a
//! stability condition written once can be expanded in the wheel's spin
//! variable: with every coefficient of a characteristic polynomial affine
//! in `s`, each condition is a polynomial in `s`, and the spins meeting it
//! lie between its real roots.

use std::ops::{Add, Mul, Neg, Sub};

use crate::scalar::Ring;

/// `c[0] + c[1] s + … + c[N−1] s^(N−1)`, lowest power first: at most `N`
/// terms, so that each condition pays only for the degree it needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpinPoly<const N: usize> {
    /// Coefficients, lowest power first; unused ones are 0.
    pub coeffs: [f64; N],
}

impl<const N: usize> SpinPoly<N> {
    /// `c0 + c1 s`.
    ///
    /// # Panics
    /// If `N < 2` and `c1 ≠ 0`.
    #[track_caller]
    pub fn affine(c0: f64, c1: f64) -> Self {
        let mut coeffs = [0.0; N];
        coeffs[0] = c0;
        if c1 != 0.0 {
            coeffs[1] = c1;
        }
        SpinPoly { coeffs }
    }

    /// The degree, ignoring zero leading terms (0 for the zero polynomial).
    pub fn degree(&self) -> usize {
        self.coeffs.iter().rposition(|&c| c != 0.0).unwrap_or(0)
    }

    /// Value at `s` (Horner).
    pub fn eval(&self, s: f64) -> f64 {
        self.coeffs.iter().rev().fold(0.0, |acc, &c| acc * s + c)
    }

    /// Coefficients highest power first, as [`crate::Poly`] stores them.
    pub fn highest_first(&self) -> Vec<f64> {
        self.coeffs[..=self.degree()]
            .iter()
            .rev()
            .copied()
            .collect()
    }
}

impl<const N: usize> Ring for SpinPoly<N> {
    fn from_f64(x: f64) -> Self {
        SpinPoly::affine(x, 0.0)
    }
}

impl<const N: usize> Add for SpinPoly<N> {
    type Output = Self;
    fn add(self, b: Self) -> Self {
        SpinPoly {
            coeffs: std::array::from_fn(|i| self.coeffs[i] + b.coeffs[i]),
        }
    }
}

impl<const N: usize> Sub for SpinPoly<N> {
    type Output = Self;
    fn sub(self, b: Self) -> Self {
        SpinPoly {
            coeffs: std::array::from_fn(|i| self.coeffs[i] - b.coeffs[i]),
        }
    }
}

impl<const N: usize> Neg for SpinPoly<N> {
    type Output = Self;
    fn neg(self) -> Self {
        SpinPoly {
            coeffs: self.coeffs.map(|c| -c),
        }
    }
}

impl<const N: usize> Mul for SpinPoly<N> {
    type Output = Self;
    /// # Panics
    /// If the product has more than `N` terms: each condition states the
    /// degree it needs, so this is a programming error.
    #[track_caller]
    fn mul(self, b: Self) -> Self {
        let mut coeffs = [0.0; N];
        // No test for zero terms: the loops are short and fixed, and the
        // compiler unrolls them only without branches.
        for i in 0..N {
            for j in 0..N - i {
                coeffs[i + j] += self.coeffs[i] * b.coeffs[j];
            }
            // Terms beyond degree N − 1 would be dropped: a programming
            // error, since each condition states the degree it needs.
            debug_assert!(
                self.coeffs[i] == 0.0 || (N - i..N).all(|j| b.coeffs[j] == 0.0),
                "SpinPoly product exceeds degree {}",
                N - 1
            );
        }
        SpinPoly { coeffs }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_matches_evaluation() {
        let p = SpinPoly::<4>::affine(1.0, 2.0);
        let q = SpinPoly::affine(-3.0, 0.5);
        let r = p * q * p - q + SpinPoly::from_f64(4.0);
        for s in [-2.0, 0.0, 0.7, 3.0] {
            let (ps, qs) = (1.0 + 2.0 * s, -3.0 + 0.5 * s);
            assert!((r.eval(s) - (ps * qs * ps - qs + 4.0)).abs() < 1e-12);
        }
        assert_eq!(r.degree(), 3);
        assert_eq!(r.highest_first().len(), 4);
    }
}
