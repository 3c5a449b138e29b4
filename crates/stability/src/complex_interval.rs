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
    #[inline]
    pub fn point(z: Complex<f64>) -> Self {
        ComplexInterval {
            re: Interval::point(z.re),
            im: Interval::point(z.im),
        }
    }

    /// The real interval `x`.
    #[inline]
    pub fn real(x: Interval) -> Self {
        ComplexInterval {
            re: x,
            im: Interval::point(0.0),
        }
    }

    /// The square `|re − z.re| ≤ r`, `|im − z.im| ≤ r`.
    pub fn around(z: Complex<f64>, r: f64) -> Self {
        ComplexInterval::around_with(z, r, r)
    }

    /// The rectangle `|re − z.re| ≤ rx`, `|im − z.im| ≤ ry`.
    pub fn around_with(z: Complex<f64>, rx: f64, ry: f64) -> Self {
        let side = |c: f64, r: f64| Interval::new((c - r).min(c), (c + r).max(c));
        ComplexInterval {
            re: side(z.re, rx),
            im: side(z.im, ry),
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

    /// `|z|` over the rectangle.
    pub fn modulus(&self) -> Interval {
        self.norm_squared().sqrt()
    }

    /// `1/z` over the rectangle (the whole plane when it holds 0).
    pub fn recip(&self) -> ComplexInterval {
        let n = self.norm_squared();
        ComplexInterval {
            re: self.re / n,
            im: -self.im / n,
        }
    }

    /// The rectangle times the complex number `z`.
    #[inline]
    pub fn times_point(&self, z: Complex<f64>) -> ComplexInterval {
        ComplexInterval {
            re: self.re.times(z.re) - self.im.times(z.im),
            im: self.re.times(z.im) + self.im.times(z.re),
        }
    }

    /// The rectangle times a real interval.
    #[inline]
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
    #[inline]
    fn add(self, b: Self) -> Self {
        ComplexInterval {
            re: self.re + b.re,
            im: self.im + b.im,
        }
    }
}

impl Sub for ComplexInterval {
    type Output = Self;
    #[inline]
    fn sub(self, b: Self) -> Self {
        ComplexInterval {
            re: self.re - b.re,
            im: self.im - b.im,
        }
    }
}

impl Neg for ComplexInterval {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        ComplexInterval {
            re: -self.re,
            im: -self.im,
        }
    }
}

impl Mul for ComplexInterval {
    type Output = Self;
    #[inline]
    fn mul(self, b: Self) -> Self {
        ComplexInterval {
            re: self.re * b.re - self.im * b.im,
            im: self.re * b.im + self.im * b.re,
        }
    }
}

/// Most terms of an [`Expansion`]: polynomials of degree up to 8.
pub const EXPANSION_TERMS: usize = 9;

/// Polynomials expanded about a point `z`: enclosures of `p(z)`, `p'(z)`,
/// `p''(z)/2`, … (Taylor's coefficients, lowest order first), for every
/// polynomial of a family.
///
/// On a rectangle about `z` the expansion's terms carry the true size of
/// each derivative at `z`, where Horner's rule on the rectangle itself
/// carries the sum of the magnitudes of the terms that make it up: near a
/// lightly damped root those nearly cancel.
#[derive(Debug, Clone, Copy)]
pub struct Expansion {
    centre: Complex<f64>,
    terms: [ComplexInterval; EXPANSION_TERMS],
    len: usize,
}

impl Expansion {
    /// The polynomial with coefficients (highest power first) in `coeffs`
    /// about `z`, by repeated synthetic division.
    ///
    /// # Panics
    /// If the degree exceeds 8.
    pub fn of(coeffs: &[Interval], z: Complex<f64>) -> Self {
        let len = coeffs.len();
        assert!(len <= EXPANSION_TERMS, "degree {} > 8", len - 1);
        let zero = ComplexInterval::real(Interval::point(0.0));
        // Highest power first while dividing, reversed at the end.
        let mut c = [zero; EXPANSION_TERMS];
        for (slot, &x) in c.iter_mut().zip(coeffs) {
            *slot = ComplexInterval::real(x);
        }
        let n = len.saturating_sub(1);
        for i in 0..n {
            for j in 1..=(n - i) {
                c[j] = c[j] + c[j - 1].times_point(z);
            }
        }
        c[..len].reverse();
        Expansion {
            centre: z,
            terms: c,
            len,
        }
    }

    /// The polynomials times the complex number `y` (the same roots).
    pub fn rotated(&self, y: Complex<f64>) -> Expansion {
        let mut e = *self;
        for t in &mut e.terms[..e.len] {
            *t = t.times_point(y);
        }
        e
    }

    /// Adds `other` (about the same point) times the real interval `k`,
    /// term by term: `p + k q` for every `k` in it.
    pub fn add_scaled(&mut self, other: &Expansion, k: Interval) {
        debug_assert_eq!(self.centre, other.centre);
        self.len = self.len.max(other.len);
        for (t, o) in self.terms.iter_mut().zip(&other.terms[..other.len]) {
            *t = *t + o.scale(k);
        }
    }

    /// `p(z)`.
    pub fn value(&self) -> ComplexInterval {
        self.terms[0]
    }

    /// `p'(z)`.
    pub fn slope_at_centre(&self) -> ComplexInterval {
        self.terms[1]
    }

    /// Whether every polynomial of the family has exactly `k` roots,
    /// counted with multiplicity, in the open disc `|λ − centre| < r`:
    /// Pellet's test, `|t_k| r^k > Σ_{j≠k} |t_j| r^j` for the Taylor
    /// coefficients `t_j` about the centre. On the circle the term
    /// `t_k h^k` then outweighs all the others, so by Rouché's theorem the
    /// polynomial has as many roots inside as that term: `k`, at the centre.
    /// Unlike Krawczyk's test this holds a cluster of roots (a double root,
    /// a pair about to split) in one disc.
    pub fn holds_roots_within(&self, k: usize, r: f64) -> bool {
        if k >= self.len || !(r > 0.0 && r.is_finite()) {
            return false;
        }
        let radius = Interval::point(r);
        let mut power = Interval::point(1.0);
        let mut own = Interval::point(0.0);
        let mut others = Interval::point(0.0);
        for (j, term) in self.terms[..self.len].iter().enumerate() {
            let size = term.modulus() * power;
            if j == k {
                own = size;
            } else {
                others = others + size;
            }
            power = power * radius;
        }
        own.lo > others.hi
    }

    /// The polynomials' Taylor coefficients about the centre, lowest order
    /// first.
    pub fn terms(&self) -> &[ComplexInterval] {
        &self.terms[..self.len]
    }

    /// `p(Λ)` for a rectangle `Λ` holding the centre.
    pub fn value_over(&self, lambda: ComplexInterval) -> ComplexInterval {
        let h = lambda - ComplexInterval::point(self.centre);
        self.terms[..self.len]
            .iter()
            .rev()
            .fold(ComplexInterval::real(Interval::point(0.0)), |acc, &t| {
                acc * h + t
            })
    }

    /// `p'(Λ)` for a rectangle `Λ` holding the centre.
    pub fn slope_over(&self, lambda: ComplexInterval) -> ComplexInterval {
        let h = lambda - ComplexInterval::point(self.centre);
        self.terms[..self.len]
            .iter()
            .enumerate()
            .skip(1)
            .rev()
            .fold(
                ComplexInterval::real(Interval::point(0.0)),
                |acc, (j, &t)| acc * h + t.scale(Interval::point(j as f64)),
            )
    }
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
    enclose_root_with(
        &Expansion::of(coeffs, guess),
        &ComplexInterval::around(guess, radius.max(f64::MIN_POSITIVE)),
    )
}

/// [`enclose_root`] for a family of polynomials given by their expansion
/// about the approximate root (`at_guess`): the family's values are often correlated,
/// and a mean-value form encloses them far more tightly than evaluating
/// with each coefficient's interval; those enclosures set the rectangle's
/// size and whether the test succeeds.
///
/// The rectangle's two half-widths grow separately, from the Newton step's
/// own spread, towards where the operator points: a lightly damped root
/// moves mostly along the imaginary axis, and a square as tall as that
/// motion would be as wide, blurring the real part, which is what a damping
/// ratio depends on. Every rectangle tried holds `least` (and the guess):
/// a root known to lie in `least` is then the one root the result holds.
pub fn enclose_root_with(at_guess: &Expansion, least: &ComplexInterval) -> Option<ComplexInterval> {
    let guess = at_guess.centre;
    let slope_at_guess = at_guess.slope_at_centre().mid();
    if slope_at_guess.norm() == 0.0 || !slope_at_guess.norm().is_finite() {
        return None;
    }
    let y = Complex::new(1.0, 0.0) / slope_at_guess;
    let point = ComplexInterval::point(guess);
    let one = ComplexInterval::real(Interval::point(1.0));
    // The Newton step `z − Y p(z)` over the family: Krawczyk's operator
    // starts from it, and its spread sizes the first rectangle.
    let step = point - at_guess.value().times_point(y);
    // Krawczyk's operator on `lambda`, with a bound on its contraction
    // factor `|1 − Y p'(Λ)|`.
    let krawczyk = |lambda: ComplexInterval| {
        let contraction = one - at_guess.slope_over(lambda).times_point(y);
        let factor = contraction.re.mag() + contraction.im.mag();
        (step + contraction * (lambda - point), factor)
    };
    let reach = |i: Interval, c: f64| (i.lo - c).abs().max((i.hi - c).abs());
    let mut rx = 1.5 * reach(step.re, guess.re);
    let mut ry = 1.5 * reach(step.im, guess.im);
    for _ in 0..8 {
        let lambda = ComplexInterval::around_with(guess, rx, ry).hull(least);
        let (k, factor) = krawczyk(lambda);
        if k.inside(&lambda) {
            return Some(k);
        }
        let (sx, sy) = (reach(k.re, guess.re), reach(k.im, guess.im));
        // A larger rectangle only loosens the bound on the contraction:
        // once it reaches 1 the test is given up (it can only fail to
        // prove, never claim falsely).
        if !(sx.is_finite() && sy.is_finite()) || factor >= 1.0 {
            return None;
        }
        // Grow each side the operator overran; both when neither did (a
        // tie at the boundary).
        let (over_x, over_y) = (sx >= rx, sy >= ry);
        if over_x || !over_y {
            rx = (1.5 * rx).max(1.5 * sx);
        }
        if over_y || !over_x {
            ry = (1.5 * ry).max(1.5 * sy);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::poly::Poly;

    /// `Σ c[i] z^(n−i)` (coefficients highest power first) by Horner's rule.
    fn evaluate(coeffs: &[Interval], z: ComplexInterval) -> ComplexInterval {
        coeffs
            .iter()
            .fold(ComplexInterval::real(Interval::point(0.0)), |acc, &c| {
                acc * z + ComplexInterval::real(c)
            })
    }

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
    fn one_disc_holds_a_pair_of_roots_that_turns_from_complex_to_real() {
        // (λ² + 2λ + k)(λ² + λ + 4), k ∈ [0.999, 1.001]: two real roots near
        // −1 for k < 1, a double root at k = 1, a complex pair above.
        let quadratic = |k: f64| Poly::new(vec![1.0, 2.0, k]).mul(&Poly::new(vec![1.0, 1.0, 4.0]));
        let (lo, hi) = (quadratic(0.999).coeffs, quadratic(1.001).coeffs);
        let coeffs: Vec<Interval> = lo
            .iter()
            .zip(&hi)
            .map(|(&a, &b)| Interval::new(a.min(b), a.max(b)))
            .collect();
        let about = Expansion::of(&coeffs, Complex::new(-1.0, 0.0));
        // The pair lies within √0.001 ≈ 0.032 of −1, the other roots
        // −0.5 ± j 1.94 far outside.
        assert!(about.holds_roots_within(2, 0.1));
        assert!(about.holds_roots_within(2, 0.5));
        // Too small a disc, or the count of one root, is never claimed.
        assert!(!about.holds_roots_within(2, 0.01));
        assert!(!about.holds_roots_within(1, 0.1));
        assert!(!about.holds_roots_within(3, 0.1));
        // Krawczyk cannot isolate either root of the pair.
        assert!(enclose_root(&coeffs, Complex::new(-1.0, 0.0), 0.05).is_none());
    }

    proptest::proptest! {
        /// Whenever Pellet's test claims `k` roots in a disc, the disc
        /// holds exactly `k` of the roots the polynomial was built from.
        #[test]
        fn pellet_claims_only_the_true_count(
            pairs in proptest::collection::vec((-3.0..-0.01_f64, 0.0..3.0_f64), 2),
            real in proptest::bool::ANY,
            pick in 0usize..4,
            offset in (-0.5..0.5_f64, -0.5..0.5_f64),
            log_radius in -4.0..1.0_f64,
            k in 0usize..5,
        ) {
            // Two conjugate pairs, or (`real`) the first pair as two real roots.
            let mut roots = Vec::new();
            for (i, &(re, im)) in pairs.iter().enumerate() {
                if real && i == 0 {
                    roots.push(Complex::new(re, 0.0));
                    roots.push(Complex::new(re - im, 0.0));
                } else {
                    roots.push(Complex::new(re, im));
                    roots.push(Complex::new(re, -im));
                }
            }
            let p = Poly::from_roots(&roots).coeffs;
            // The exact polynomial lies within a few ulps of the rounded
            // coefficients of ∏(λ + |rᵢ|).
            let absolute: Vec<Complex<f64>> =
                roots.iter().map(|r| Complex::new(-r.norm(), 0.0)).collect();
            let scale = Poly::from_roots(&absolute).coeffs;
            let coeffs: Vec<Interval> = p
                .iter()
                .zip(&scale)
                .map(|(&c, &s)| Interval::new(c - 1e-12 * s, c + 1e-12 * s))
                .collect();
            let centre = roots[pick] + Complex::new(offset.0, offset.1);
            let r = 10f64.powf(log_radius);
            if Expansion::of(&coeffs, centre).holds_roots_within(k, r) {
                let inside = roots.iter().filter(|z| (*z - centre).norm() < r).count();
                proptest::prop_assert_eq!(inside, k, "roots {:?}, disc {} r {}", roots, centre, r);
            }
        }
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

    #[test]
    fn an_expansion_reproduces_the_polynomial_exactly_on_dyadic_data() {
        // 2λ⁴ − 3λ³ + 5λ − 7 about z = 0.5 + 0.25j: every product and sum
        // is exact in f64, so each enclosure must hold the exact value, to
        // within the ulps that products are rounded outwards by.
        let coeffs = [2.0, -3.0, 0.0, 5.0, -7.0].map(Interval::point);
        let z = Complex::new(0.5, 0.25);
        let p = |x: Complex<f64>| {
            [2.0, -3.0, 0.0, 5.0, -7.0]
                .iter()
                .fold(Complex::new(0.0, 0.0), |acc, &c| acc * x + c)
        };
        let slope = |x: Complex<f64>| {
            [8.0, -9.0, 0.0, 5.0]
                .iter()
                .fold(Complex::new(0.0, 0.0), |acc, &c| acc * x + c)
        };
        let holds = |i: ComplexInterval, x: Complex<f64>| {
            i.re.contains(x.re) && i.im.contains(x.im) && i.radius() < 1e-13
        };
        let e = Expansion::of(&coeffs, z);
        assert!(holds(e.value(), p(z)), "{:?} vs {}", e.value(), p(z));
        assert!(holds(e.slope_at_centre(), slope(z)));
        for h in [
            Complex::new(0.125, 0.0),
            Complex::new(-0.25, 0.5),
            Complex::new(0.0, -0.375),
        ] {
            let at = ComplexInterval::point(z + h);
            let (value, derivative) = (e.value_over(at), e.slope_over(at));
            assert!(holds(value, p(z + h)), "{value:?} vs {}", p(z + h));
            assert!(holds(derivative, slope(z + h)));
            // Plain Horner on the same point agrees.
            assert!(holds(evaluate(&coeffs, at), p(z + h)));
        }
    }

    #[test]
    fn a_family_whose_roots_move_along_the_imaginary_axis_gets_a_flat_rectangle() {
        // λ² + 0.02 λ + k, k ∈ [0.9, 1.1]: the roots −0.01 ± j√(k − 10⁻⁴)
        // move by about ±0.05 in frequency and not at all in real part.
        let coeffs = [
            Interval::point(1.0),
            Interval::point(0.02),
            Interval::new(0.9, 1.1),
        ];
        let guess = Complex::new(-0.01, 1.0);
        let b = enclose_root_with(
            &Expansion::of(&coeffs, guess),
            &ComplexInterval::around(guess, 1e-12),
        )
        .expect("an enclosure");
        for k in [0.9, 0.95, 1.0, 1.05, 1.1] {
            let im = (k - 1e-4_f64).sqrt();
            assert!(
                b.re.contains(-0.01) && b.im.contains(im),
                "{b:?} misses k = {k}"
            );
        }
        // The real part stays sharp: a square as tall as the motion would
        // leave every damping ratio from −5 % to 5 % possible.
        assert!(b.im.width() > 0.09, "{b:?}");
        assert!(b.re.width() < 0.2 * b.im.width(), "{b:?}");
        assert!(b.im.lo > 0.0);
    }
}
