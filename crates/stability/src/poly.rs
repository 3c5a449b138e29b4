//! Real polynomials with coefficients stored highest power first.

use nalgebra::Complex;

/// A real polynomial `c[0] λⁿ + c[1] λⁿ⁻¹ + … + c[n]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Poly {
    /// Coefficients, highest power first (the paper's `a0 … an`).
    pub coeffs: Vec<f64>,
}

impl Poly {
    /// The polynomial with these coefficients, highest power first.
    pub fn new(coeffs: Vec<f64>) -> Self {
        Self { coeffs }
    }

    /// The constant polynomial `c`.
    pub fn constant(c: f64) -> Self {
        Self { coeffs: vec![c] }
    }

    /// The monic polynomial `∏ (λ − rᵢ)` with the given roots.
    ///
    /// The product is formed in complex arithmetic and its imaginary parts
    /// are dropped, so non-real roots must come in conjugate pairs.
    ///
    /// # Panics
    /// If the imaginary parts do not cancel (to a rounding-error tolerance
    /// scaled by `∏ (λ + |rᵢ|)`): the roots were not conjugate pairs.
    #[track_caller]
    pub fn from_roots(roots: &[Complex<f64>]) -> Poly {
        let mut product = vec![Complex::new(1.0, 0.0)];
        // Coefficients of ∏ (λ + |rᵢ|) bound those of the product, so they
        // set the scale of its rounding error.
        let mut magnitude_bound = vec![1.0];
        for root in roots {
            product = multiply_by_linear(&product, *root);
            magnitude_bound = multiply_by_linear(&magnitude_bound, -root.norm());
        }
        let tolerance = 1e-10 * (roots.len() as f64 + 1.0);
        for (c, bound) in product.iter().zip(&magnitude_bound) {
            assert!(
                c.im.abs() <= tolerance * bound,
                "Poly::from_roots: non-real roots must come in conjugate pairs \
                 (a coefficient has imaginary part {:e})",
                c.im
            );
        }
        Poly::new(product.iter().map(|c| c.re).collect())
    }

    /// The degree, counting leading zeros as written (`coeffs.len() - 1`).
    pub fn degree(&self) -> usize {
        self.coeffs.len().saturating_sub(1)
    }

    /// Value at `x` by Horner's rule.
    pub fn eval(&self, x: f64) -> f64 {
        self.coeffs.iter().fold(0.0, |acc, &c| acc * x + c)
    }

    /// Value at the complex point `z` by Horner's rule.
    pub fn eval_complex(&self, z: Complex<f64>) -> Complex<f64> {
        self.coeffs
            .iter()
            .fold(Complex::new(0.0, 0.0), |acc, &c| acc * z + c)
    }

    /// Sum of two polynomials.
    pub fn add(&self, other: &Poly) -> Poly {
        let n = self.coeffs.len().max(other.coeffs.len());
        let mut out = vec![0.0; n];
        for (src, off) in [
            (&self.coeffs, n - self.coeffs.len()),
            (&other.coeffs, n - other.coeffs.len()),
        ] {
            for (i, &c) in src.iter().enumerate() {
                out[off + i] += c;
            }
        }
        Poly::new(out)
    }

    /// Product of two polynomials.
    pub fn mul(&self, other: &Poly) -> Poly {
        if self.coeffs.is_empty() || other.coeffs.is_empty() {
            return Poly::new(Vec::new());
        }
        let mut out = vec![0.0; self.coeffs.len() + other.coeffs.len() - 1];
        for (i, &a) in self.coeffs.iter().enumerate() {
            for (j, &b) in other.coeffs.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        Poly::new(out)
    }

    /// The polynomial times the scalar `k`.
    pub fn scale(&self, k: f64) -> Poly {
        Poly::new(self.coeffs.iter().map(|c| c * k).collect())
    }

    /// The derivative `dp/dλ`; a constant's derivative is the constant `0`.
    pub fn derivative(&self) -> Poly {
        let n = self.degree();
        if n == 0 {
            return Poly::constant(0.0);
        }
        Poly::new(
            self.coeffs[..n]
                .iter()
                .enumerate()
                .map(|(i, &c)| c * (n - i) as f64)
                .collect(),
        )
    }

    /// `q(λ) = p(λ − σ)`: every root moves by `+σ`.
    ///
    /// So all roots of `p` have `Re λ < −σ` exactly when `q` is Hurwitz,
    /// which is how the decay-rate margin is tested.
    pub fn shift(&self, sigma: f64) -> Poly {
        // Taylor shift by repeated synthetic division by (λ + σ): pass i
        // leaves the coefficient of λ^i (counted from the end) final.
        let mut c = self.coeffs.clone();
        let len = c.len();
        for pass in 0..len.saturating_sub(1) {
            for j in 1..len - pass {
                c[j] -= sigma * c[j - 1];
            }
        }
        Poly::new(c)
    }

    /// `q(λ) = p(sλ)`: the same dynamics in a time unit `1/s` times as long,
    /// with every root divided by `s`.
    pub fn time_scale(&self, s: f64) -> Poly {
        let mut power = 1.0;
        let mut c = self.coeffs.clone();
        // The constant term keeps s⁰; each step towards λⁿ gains a factor s.
        for coefficient in c.iter_mut().rev() {
            *coefficient *= power;
            power *= s;
        }
        Poly::new(c)
    }
}

/// `p(λ)·(λ − r)` for coefficients highest power first.
fn multiply_by_linear<T>(p: &[T], r: T) -> Vec<T>
where
    T: Copy + std::ops::Mul<Output = T> + std::ops::Sub<Output = T> + std::ops::Neg<Output = T>,
{
    let mut out = Vec::with_capacity(p.len() + 1);
    out.push(p[0]);
    out.extend(p.windows(2).map(|pair| pair[1] - r * pair[0]));
    out.push(-(r * p[p.len() - 1]));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (λ − 1)(λ + 2)(λ + 3) = λ³ + 4λ² + λ − 6.
    fn cubic() -> Poly {
        Poly::new(vec![1.0, 4.0, 1.0, -6.0])
    }

    #[test]
    fn add_and_mul_align_the_constant_terms() {
        let p = Poly::new(vec![1.0, 2.0]);
        let q = Poly::new(vec![3.0, 0.0, 5.0]);
        assert_eq!(p.add(&q).coeffs, [3.0, 1.0, 7.0]);
        assert_eq!(p.mul(&q).coeffs, [3.0, 6.0, 5.0, 10.0]);
        assert_eq!(p.scale(-2.0).coeffs, [-2.0, -4.0]);
    }

    #[test]
    fn eval_complex_agrees_with_eval_and_finds_imaginary_roots() {
        let p = cubic();
        for x in [-3.0, -0.5, 0.0, 2.5] {
            assert_eq!(
                p.eval_complex(Complex::new(x, 0.0)),
                Complex::new(p.eval(x), 0.0)
            );
        }
        let oscillator = Poly::new(vec![1.0, 0.0, 1.0]);
        assert_eq!(
            oscillator.eval_complex(Complex::i()),
            Complex::new(0.0, 0.0)
        );
    }

    #[test]
    fn derivative_lowers_each_power() {
        assert_eq!(cubic().derivative().coeffs, [3.0, 8.0, 1.0]);
        assert_eq!(Poly::constant(7.0).derivative().coeffs, [0.0]);
    }

    #[test]
    fn shift_moves_every_root_right_by_sigma() {
        let p = cubic();
        let sigma = 0.75;
        let q = p.shift(sigma);
        assert_eq!(q.degree(), 3);
        for x in [-4.0, -1.0, 0.3, 2.0] {
            assert!((q.eval(x + sigma) - p.eval(x)).abs() < 1e-12);
        }
        // Roots 1, −2, −3 become 1.75, −1.25, −2.25.
        for root in [1.75, -1.25, -2.25] {
            assert!(q.eval(root).abs() < 1e-12);
        }
        assert_eq!(
            Poly::new(vec![1.0, 0.0, 0.0]).shift(1.0).coeffs,
            [1.0, -2.0, 1.0]
        );
    }

    #[test]
    fn time_scale_evaluates_at_s_lambda() {
        let p = cubic();
        let q = p.time_scale(2.0);
        assert_eq!(q.coeffs, [8.0, 16.0, 2.0, -6.0]);
        for x in [-1.5, 0.2, 3.0] {
            assert_eq!(q.eval(x), p.eval(2.0 * x));
        }
    }

    #[test]
    fn from_roots_gives_real_coefficients_for_conjugate_pairs() {
        let roots = [
            Complex::new(1.0, 0.0),
            Complex::new(-1.0, 2.0),
            Complex::new(-1.0, -2.0),
        ];
        // (λ − 1)(λ² + 2λ + 5)
        assert_eq!(Poly::from_roots(&roots).coeffs, [1.0, 1.0, 3.0, -5.0]);
        assert_eq!(Poly::from_roots(&[]).coeffs, [1.0]);
    }

    #[test]
    #[should_panic(expected = "conjugate pairs")]
    fn from_roots_rejects_an_unpaired_complex_root() {
        Poly::from_roots(&[Complex::new(-1.0, 2.0), Complex::new(-1.0, 0.0)]);
    }
}
