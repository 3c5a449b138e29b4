//! Polynomials of low degree in one variable, as a [`Ring`], so that a
//! stability condition written once can be expanded in the wheel's spin
//! variable: with every coefficient of a characteristic polynomial affine
//! in `s`, each condition is a polynomial in `s`, and the spins meeting it
//! lie between its real roots.

use std::ops::{Add, Mul, Neg, Sub};

use crate::scalar::Ring;

/// Most terms a [`SpinPoly`] holds: degree 8.
pub const SPIN_POLY_TERMS: usize = 9;

/// `c[0] + c[1] s + … + c[8] s⁸`, lowest power first.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpinPoly {
    /// Coefficients, lowest power first; unused ones are 0.
    pub coeffs: [f64; SPIN_POLY_TERMS],
}

impl SpinPoly {
    /// `c0 + c1 s`.
    pub fn affine(c0: f64, c1: f64) -> Self {
        let mut coeffs = [0.0; SPIN_POLY_TERMS];
        coeffs[0] = c0;
        coeffs[1] = c1;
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

impl Ring for SpinPoly {
    fn from_f64(x: f64) -> Self {
        SpinPoly::affine(x, 0.0)
    }
}

impl Add for SpinPoly {
    type Output = Self;
    fn add(self, b: Self) -> Self {
        SpinPoly {
            coeffs: std::array::from_fn(|i| self.coeffs[i] + b.coeffs[i]),
        }
    }
}

impl Sub for SpinPoly {
    type Output = Self;
    fn sub(self, b: Self) -> Self {
        SpinPoly {
            coeffs: std::array::from_fn(|i| self.coeffs[i] - b.coeffs[i]),
        }
    }
}

impl Neg for SpinPoly {
    type Output = Self;
    fn neg(self) -> Self {
        SpinPoly {
            coeffs: self.coeffs.map(|c| -c),
        }
    }
}

impl Mul for SpinPoly {
    type Output = Self;
    /// # Panics
    /// If the product's degree exceeds 8: the conditions here never need more.
    #[track_caller]
    fn mul(self, b: Self) -> Self {
        let (da, db) = (self.degree(), b.degree());
        assert!(
            da + db < SPIN_POLY_TERMS,
            "SpinPoly product of degree {} exceeds {}",
            da + db,
            SPIN_POLY_TERMS - 1
        );
        let mut coeffs = [0.0; SPIN_POLY_TERMS];
        for i in 0..=da {
            for j in 0..=db {
                coeffs[i + j] += self.coeffs[i] * b.coeffs[j];
            }
        }
        SpinPoly { coeffs }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_matches_evaluation() {
        let p = SpinPoly::affine(1.0, 2.0);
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
