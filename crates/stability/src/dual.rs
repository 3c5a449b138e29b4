//! Interval values with interval gradients (forward-mode differentiation
//! in interval arithmetic), for mean-value enclosures.
//!
//! Evaluated with its variables seeded by intervals `X`, a [`Dual`] holds
//! an enclosure `F(X)` of the function's range and an enclosure `F'(X)` of
//! every partial derivative over `X`. The mean-value theorem then gives the
//! tighter enclosure `f(c) + Σ F'_k(X) (X_k − c_k)` for any point `c` of
//! `X`, whose excess over the true range shrinks with the square of the
//! width of `X` rather than linearly.

use std::ops::{Add, Div, Mul, Neg, Sub};

use crate::interval::Interval;

/// A value and its gradient with respect to `N` variables, all enclosed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const N: usize> {
    /// Enclosure of the value.
    pub value: Interval,
    /// Enclosures of the partial derivatives.
    pub gradient: [Interval; N],
}

impl<const N: usize> Dual<N> {
    /// A quantity that does not depend on the variables.
    #[inline]
    pub fn constant(value: Interval) -> Self {
        Dual {
            value,
            gradient: [Interval::point(0.0); N],
        }
    }

    /// Variable `k`, ranging over `range`.
    #[inline]
    pub fn variable(k: usize, range: Interval) -> Self {
        let mut gradient = [Interval::point(0.0); N];
        gradient[k] = Interval::point(1.0);
        Dual {
            value: range,
            gradient,
        }
    }

    /// `√x`, with derivative `x'/(2√x)`.
    #[inline]
    pub fn sqrt(self) -> Self {
        let root = self.value.sqrt();
        let half_inverse = Interval::point(0.5) / root;
        Dual {
            value: root,
            gradient: self.gradient.map(|d| d * half_inverse),
        }
    }
}

impl<const N: usize> From<Interval> for Dual<N> {
    /// A constant.
    fn from(x: Interval) -> Self {
        Dual::constant(x)
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline]
    fn add(self, b: Self) -> Self {
        Dual {
            value: self.value + b.value,
            gradient: std::array::from_fn(|k| self.gradient[k] + b.gradient[k]),
        }
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline]
    fn sub(self, b: Self) -> Self {
        Dual {
            value: self.value - b.value,
            gradient: std::array::from_fn(|k| self.gradient[k] - b.gradient[k]),
        }
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Dual {
            value: -self.value,
            gradient: self.gradient.map(|d| -d),
        }
    }
}

// The product and quotient rules use + and − inside Mul and Div.
#[allow(clippy::suspicious_arithmetic_impl)]
impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline]
    fn mul(self, b: Self) -> Self {
        Dual {
            value: self.value * b.value,
            gradient: std::array::from_fn(|k| {
                self.gradient[k] * b.value + self.value * b.gradient[k]
            }),
        }
    }
}

#[allow(clippy::suspicious_arithmetic_impl)]
impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[inline]
    fn div(self, b: Self) -> Self {
        let quotient = self.value / b.value;
        Dual {
            value: quotient,
            // (a/b)' = (a' − (a/b) b')/b
            gradient: std::array::from_fn(|k| {
                (self.gradient[k] - quotient * b.gradient[k]) / b.value
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gradient_of_a_rational_function_encloses_its_derivative() {
        // f(x, y) = x²y/(1 + y) + √x at x ∈ [1, 2], y ∈ [0.5, 1].
        let f = |x: Dual<2>, y: Dual<2>| {
            x * x * y / (Dual::constant(Interval::point(1.0)) + y) + x.sqrt()
        };
        let x = Dual::variable(0, Interval::new(1.0, 2.0));
        let y = Dual::variable(1, Interval::new(0.5, 1.0));
        let d = f(x, y);
        // Sampled true partial derivatives lie in the enclosures.
        for i in 0..=10 {
            for j in 0..=10 {
                let (xv, yv) = (1.0 + 0.1 * i as f64, 0.5 + 0.05 * j as f64);
                let fx = 2.0 * xv * yv / (1.0 + yv) + 0.5 / xv.sqrt();
                let fy = xv * xv / (1.0 + yv).powi(2);
                let value = xv * xv * yv / (1.0 + yv) + xv.sqrt();
                assert!(d.gradient[0].contains(fx), "{fx} ∉ {:?}", d.gradient[0]);
                assert!(d.gradient[1].contains(fy), "{fy} ∉ {:?}", d.gradient[1]);
                assert!(d.value.contains(value));
            }
        }
    }
}
