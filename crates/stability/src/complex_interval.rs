//! Rectangles of the complex plane in interval arithmetic, and enclosures
//! of the roots of a polynomial whose coefficients are only known to lie
//! in intervals.
//!
//! [`enclose_root`] applies Krawczyk's test: for an approximate root `z̃`,
//! any `Y ≈ 1/p'(z̃)` and a rectangle `Λ ∋ z̃`, the rectangle
//! `K = z̃ − Y p(z̃) + (1 − Y p'(Λ)) (Λ − z̃)` (with every coefficient's
//! interval) lying inside `Λ` proves that every polynomial with
//! coefficients in those intervals has exactly one root in `Λ`. (This is
//! the interval Newton contraction applied to the real and imaginary parts
//! as a map of the plane; `1 − Y p'` bounds its derivative.)

use std::ops::{Add, Mul, Neg, Sub};

use nalgebra::Complex;

use crate::interval::Interval;

/// A rectangle `re × im` of the complex plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComplexInterval {
    /// Real part.
    pub re: Interval,
    /// Imaginary part.
    pub im: Interval,
}

impl ComplexInterval {
    /// The complex number `z`, exactly.
    pub fn point(z: Complex<f64>) -> Self {
        ComplexInterval {
            re: Interval::point(z.re),
            im: Interval::point(z.im),
        }
    }

    /// The real interval `x`.
    pub fn real(x: Interval) -> Self {
        ComplexInterval {
            re: x,
            im: Interval::point(0.0),
        }
    }

    /// The square `|re − z.re| ≤ r`, `|im − z.im| ≤ r`.
    pub fn around(z: Complex<f64>, r: f64) -> Self {
        let side = |c: f64| Interval::new((c - r).min(c), (c + r).max(c));
        ComplexInterval {
            re: side(z.re),
            im: side(z.im),
        }
    }

    /// Whether `self` lies strictly inside `other`.
    pub fn inside(&self, other: &ComplexInterval) -> bool {
        other.re.lo < self.re.lo
            && self.re.hi < other.re.hi
            && other.im.lo < self.im.lo
            && self.im.hi < other.im.hi
    }

    /// Whether the two rectangles share no point.
    pub fn disjoint(&self, other: &ComplexInterval) -> bool {
        self.re.intersect(other.re).is_none() || self.im.intersect(other.im).is_none()
    }

    /// `|z|²` over the rectangle.
    pub fn norm_squared(&self) -> Interval {
        self.re.square() + self.im.square()
    }

    /// `1/z` over the rectangle (the whole plane when it holds 0).
    pub fn recip(&self) -> ComplexInterval {
        let n = self.norm_squared();
        ComplexInterval {
            re: self.re / n,
            im: -self.im / n,
        }
    }

    /// The rectangle times a real interval.
    pub fn scale(&self, k: Interval) -> ComplexInterval {
        ComplexInterval {
            re: self.re * k,
            im: self.im * k,
        }
    }

    /// The smallest rectangle holding both.
    pub fn hull(&self, other: &ComplexInterval) -> ComplexInterval {
        ComplexInterval {
            re: self.re.hull(other.re),
            im: self.im.hull(other.im),
        }
    }

    /// The centre.
    pub fn mid(&self) -> Complex<f64> {
        Complex::new(self.re.mid(), self.im.mid())
    }

    /// The larger half-width.
    pub fn radius(&self) -> f64 {
        0.5 * self.re.width().max(self.im.width())
    }
}

impl Add for ComplexInterval {
    type Output = Self;
    fn add(self, b: Self) -> Self {
        ComplexInterval {
            re: self.re + b.re,
            im: self.im + b.im,
        }
    }
}

impl Sub for ComplexInterval {
    type Output = Self;
    fn sub(self, b: Self) -> Self {
        ComplexInterval {
            re: self.re - b.re,
            im: self.im - b.im,
        }
    }
}

impl Neg for ComplexInterval {
    type Output = Self;
    fn neg(self) -> Self {
        ComplexInterval {
            re: -self.re,
            im: -self.im,
        }
    }
}

impl Mul for ComplexInterval {
    type Output = Self;
    fn mul(self, b: Self) -> Self {
        ComplexInterval {
            re: self.re * b.re - self.im * b.im,
            im: self.re * b.im + self.im * b.re,
        }
    }
}

/// `Σ c[i] z^(n−i)` (coefficients highest power first) by Horner's rule.
pub fn evaluate(coeffs: &[Interval], z: ComplexInterval) -> ComplexInterval {
    coeffs
        .iter()
        .fold(ComplexInterval::real(Interval::point(0.0)), |acc, &c| {
            acc * z + ComplexInterval::real(c)
        })
}

/// The derivative's coefficients, highest power first.
pub fn derivative(coeffs: &[Interval]) -> Vec<Interval> {
    let n = coeffs.len().saturating_sub(1);
    coeffs[..n]
        .iter()
        .enumerate()
        .map(|(i, &c)| c * Interval::point((n - i) as f64))
        .collect()
}

/// A rectangle holding exactly one root of every polynomial with
/// coefficients (highest power first) in `coeffs`, near the approximate
/// root `guess`; `None` when Krawczyk's test does not succeed within a few
/// inflations starting from half-width `radius`.
pub fn enclose_root(
    coeffs: &[Interval],
    guess: Complex<f64>,
    radius: f64,
) -> Option<ComplexInterval> {
    let at_guess = evaluate(coeffs, ComplexInterval::point(guess));
    let slope = derivative(coeffs);
    enclose_root_with(&|z| evaluate(&slope, z), at_guess, guess, radius)
}

/// [`enclose_root`] for a family of polynomials given by enclosures of
/// their values at `guess` and of their derivatives over a rectangle
/// (`slope`): the family's values are often correlated, and a mean-value
/// form encloses them far more tightly than evaluating with each
/// coefficient's interval; those enclosures set the rectangle's size and
/// whether the test succeeds.
pub fn enclose_root_with(
    slope: &dyn Fn(ComplexInterval) -> ComplexInterval,
    at_guess: ComplexInterval,
    guess: Complex<f64>,
    radius: f64,
) -> Option<ComplexInterval> {
    let z = ComplexInterval::point(guess);
    let slope_at_guess = slope(z).mid();
    if slope_at_guess.norm() == 0.0 || !slope_at_guess.norm().is_finite() {
        return None;
    }
    let y = ComplexInterval::point(Complex::new(1.0, 0.0) / slope_at_guess);
    let one = ComplexInterval::real(Interval::point(1.0));
    let mut r = radius.max(f64::MIN_POSITIVE);
    for _ in 0..6 {
        let lambda = ComplexInterval::around(guess, r);
        let k = z - y * at_guess + (one - y * slope(lambda)) * (lambda - z);
        if k.inside(&lambda) {
            return Some(k);
        }
        // Inflate towards where the operator points, and retry.
        let spread = (k.re.lo - guess.re)
            .abs()
            .max((k.re.hi - guess.re).abs())
            .max((k.im.lo - guess.im).abs())
            .max((k.im.hi - guess.im).abs());
        if !spread.is_finite() {
            return None;
        }
        r = (2.0 * r).max(1.5 * spread);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::poly::Poly;

    #[test]
    fn encloses_each_root_of_a_quartic_with_uncertain_coefficients() {
        let roots = [
            Complex::new(-0.3, 1.2),
            Complex::new(-0.3, -1.2),
            Complex::new(-1.0, 0.4),
            Complex::new(-1.0, -0.4),
        ];
        let p = Poly::from_roots(&roots).coeffs;
        // Coefficients known to ±1e-9 relative.
        let coeffs: Vec<Interval> = p
            .iter()
            .map(|&c| Interval::new(c - 1e-9 * c.abs(), c + 1e-9 * c.abs()))
            .collect();
        let mut boxes = Vec::new();
        for root in roots {
            let guess = root + Complex::new(1e-7, -2e-7);
            let b = enclose_root(&coeffs, guess, 1e-8).expect("an enclosure");
            assert!(
                b.re.contains(root.re) && b.im.contains(root.im),
                "{b:?} misses {root}"
            );
            assert!(b.radius() < 1e-6);
            boxes.push(b);
        }
        for i in 0..4 {
            for j in 0..i {
                assert!(boxes[i].disjoint(&boxes[j]));
            }
        }
    }

    #[test]
    fn no_enclosure_near_a_double_root() {
        // (λ + 1)² (λ² + 1): the double root at −1 has p' = 0.
        let p = Poly::new(vec![1.0, 2.0, 1.0])
            .mul(&Poly::new(vec![1.0, 0.0, 1.0]))
            .coeffs;
        let coeffs: Vec<Interval> = p.iter().map(|&c| Interval::point(c)).collect();
        assert!(enclose_root(&coeffs, Complex::new(-1.0, 0.0), 1e-6).is_none());
    }

    #[test]
    fn arithmetic_encloses_exact_results() {
        let a = ComplexInterval::point(Complex::new(1.5, -2.0));
        let b = ComplexInterval::point(Complex::new(0.25, 4.0));
        let p = a * b;
        let exact = Complex::new(1.5, -2.0) * Complex::new(0.25, 4.0);
        assert!(p.re.contains(exact.re) && p.im.contains(exact.im));
        let q = b.recip();
        let exact = Complex::new(1.0, 0.0) / Complex::new(0.25, 4.0);
        assert!(q.re.contains(exact.re) && q.im.contains(exact.im));
    }
}
