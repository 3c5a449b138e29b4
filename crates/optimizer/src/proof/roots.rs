//! The test of a damping requirement through enclosures of the roots
//! themselves.
//!
//! On a box of the envelope the quartic's coefficients are enclosed in
//! intervals (with their gradients). Each root of the quartic at the box's
//! centre is then enclosed by Krawczyk's test ([`stability::complex_interval`])
//! in a rectangle that holds exactly one root of every quartic of the box;
//! rectangles that are pairwise disjoint, one per root (a complex root's
//! conjugate is its mirror image), account for all four. A root's damping
//! ratio `−Re λ/|λ|` is then enclosed over the box by the mean-value form: its value at the centre
//! (from a tight enclosure of the centre's root) plus its gradient over the
//! box, from `dλ/dx = −(∂p/∂x)(λ)/p'(λ)` evaluated on the rectangle. Roots
//! are well conditioned where the coefficients' expanded conditions
//! (resultants, Hurwitz determinants of rotated polynomials) are not: a
//! lightly damped quartic makes those tiny differences of large terms, but
//! moves its roots smoothly.

use stability::Complex;
use stability::complex_interval::{ComplexInterval, derivative, enclose_root_with, evaluate};
use stability::{Dual, Interval};

use super::QuarticSource;
use super::search::{BoxTest, Cell, Enclosure, PointVerdict};

/// The damping ratio's excess over `zeta` on a rectangle of roots.
fn excess(root: &ComplexInterval, zeta: f64) -> Interval {
    let modulus = root.norm_squared().sqrt();
    -root.re / modulus - Interval::point(zeta)
}

/// The damping ratio's gradient with respect to the root's real and
/// imaginary parts, over a rectangle: with `ζ = −x/r`, `∂ζ/∂x = −y²/r³`
/// and `∂ζ/∂y = x y/r³`.
fn slope(root: &ComplexInterval) -> (Interval, Interval) {
    let (x, y) = (root.re, root.im);
    let r2 = root.norm_squared();
    let r3 = r2 * r2.sqrt();
    (-(y.square()) / r3, x * y / r3)
}

/// The roots of a quartic with Im ≥ 0 (one of each conjugate pair), from
/// its midpoint coefficients.
fn approximate_roots(coeffs: &[Interval]) -> Option<Vec<Complex<f64>>> {
    let mid: Vec<f64> = coeffs.iter().map(|c| c.mid()).collect();
    let roots = stability::try_roots(&mid).ok()?;
    Some(
        roots
            .into_iter()
            .map(|r| r.value)
            .filter(|z| z.im >= 0.0)
            .collect(),
    )
}

/// One rectangle per root, pairwise disjoint with each other and with
/// every conjugate, or `None`. `value_at(z)` encloses the polynomials'
/// values at `z`; `radius(z)` is the first half-width tried.
fn enclose_all(
    degree: usize,
    guesses: &[Complex<f64>],
    value_at: impl Fn(Complex<f64>) -> ComplexInterval,
    slope: &dyn Fn(ComplexInterval) -> ComplexInterval,
    radius: impl Fn(Complex<f64>) -> f64,
) -> Option<Vec<ComplexInterval>> {
    let mut boxes = Vec::with_capacity(guesses.len());
    let mut count = 0;
    for &z in guesses {
        // A root within rounding of the real axis is taken as real: its
        // rectangle is symmetric about the axis, so its one root is real.
        let real = z.im.abs() <= 1e-9 * z.norm().max(f64::MIN_POSITIVE);
        let guess = if real { Complex::new(z.re, 0.0) } else { z };
        let b = enclose_root_with(slope, value_at(guess), guess, radius(guess))?;
        if !real && b.im.lo <= 0.0 {
            return None;
        }
        count += if real { 1 } else { 2 };
        boxes.push(b);
    }
    if count != degree {
        return None;
    }
    let conjugate = |b: &ComplexInterval| ComplexInterval {
        re: b.re,
        im: -b.im,
    };
    for i in 0..boxes.len() {
        for j in 0..i {
            if !boxes[i].disjoint(&boxes[j]) || !boxes[i].disjoint(&conjugate(&boxes[j])) {
                return None;
            }
        }
    }
    Some(boxes)
}

pub(crate) struct RootTest<'a, S: QuarticSource> {
    pub source: &'a S,
    /// The least damping ratio.
    pub zeta: f64,
}

impl<S: QuarticSource> BoxTest for RootTest<'_, S> {
    fn enclose(&mut self, cell: &Cell) -> Option<Enclosure> {
        let (cd, cu) = cell.centre();
        let centre: Vec<Interval> = self
            .source
            .quartic(Interval::point(cd), Interval::point(cu))
            .a
            .to_vec();
        let over: Vec<Dual<2>> = self
            .source
            .quartic(cell.delta, Dual::<2>::variable(1, cell.u))
            .a
            .to_vec();
        let gradient_coeffs: [Vec<Interval>; 2] =
            std::array::from_fn(|k| over.iter().map(|c| c.gradient[k]).collect());
        let offsets = [
            cell.delta - Interval::point(cd),
            cell.u - Interval::point(cu),
        ];
        let degree = centre.len() - 1;
        let guesses = approximate_roots(&centre)?;
        let tight = |z: Complex<f64>| 1e-12 * z.norm().max(1e-300);
        let centre_slope = derivative(&centre);
        let at_centre = enclose_all(
            degree,
            &guesses,
            |z| evaluate(&centre, ComplexInterval::point(z)),
            &|z| evaluate(&centre_slope, z),
            tight,
        )?;
        // The box's polynomials at z by the mean-value form in (δ, u):
        // p(z; c) + Σ (∂p/∂x_k)(z) (x_k − c_k).
        let value_at = |z: Complex<f64>| {
            let point = ComplexInterval::point(z);
            (0..2).fold(evaluate(&centre, point), |acc, k| {
                acc + evaluate(&gradient_coeffs[k], point).scale(offsets[k])
            })
        };
        // The box's derivatives over a rectangle, the same way:
        // p'(Λ; c) + Σ (∂p'/∂x_k)(Λ) (x_k − c_k).
        let gradient_slopes: [Vec<Interval>; 2] =
            std::array::from_fn(|k| derivative(&gradient_coeffs[k]));
        let slope_over = |z: ComplexInterval| {
            (0..2).fold(evaluate(&centre_slope, z), |acc, k| {
                acc + evaluate(&gradient_slopes[k], z).scale(offsets[k])
            })
        };
        // A first half-width: how far that value can move the root.
        let spread = |z: Complex<f64>| {
            let p = value_at(z);
            let size = p.re.lo.abs().max(p.re.hi.abs()) + p.im.lo.abs().max(p.im.hi.abs());
            let d = evaluate(&centre_slope, ComplexInterval::point(z))
                .mid()
                .norm();
            (2.0 * size / d).max(tight(z))
        };
        let guesses: Vec<Complex<f64>> = at_centre.iter().map(ComplexInterval::mid).collect();
        let over_box = enclose_all(degree, &guesses, value_at, &slope_over, spread)?;
        let mut e = Enclosure::new(0);
        for (root, point) in over_box.iter().zip(&at_centre) {
            // dλ/dx_k = −(∂p/∂x_k)(λ) / p'(λ) over the rectangle.
            let inverse_slope = slope_over(*root).recip();
            let (dx, dy) = slope(root);
            let gradient: [Interval; 2] = std::array::from_fn(|k| {
                let d = -(evaluate(&gradient_coeffs[k], *root) * inverse_slope);
                dx * d.re + dy * d.im
            });
            let natural = excess(root, self.zeta);
            let mean_value =
                excess(point, self.zeta) + gradient[0] * offsets[0] + gradient[1] * offsets[1];
            e.push(natural.intersect(mean_value).unwrap_or(natural), gradient);
        }
        Some(e)
    }

    fn at_point(&mut self, delta: f64, u: f64) -> PointVerdict {
        let coeffs: Vec<Interval> = self
            .source
            .quartic(Interval::point(delta), Interval::point(u))
            .a
            .to_vec();
        let Some(guesses) = approximate_roots(&coeffs) else {
            return PointVerdict::Unknown;
        };
        let tight = |z: Complex<f64>| 1e-12 * z.norm().max(1e-300);
        let value_at = |z: Complex<f64>| evaluate(&coeffs, ComplexInterval::point(z));
        let slope = derivative(&coeffs);
        let Some(roots) = enclose_all(
            coeffs.len() - 1,
            &guesses,
            value_at,
            &|z| evaluate(&slope, z),
            tight,
        ) else {
            return PointVerdict::Unknown;
        };
        let mut verdict = PointVerdict::Holds;
        for root in &roots {
            let e = excess(root, self.zeta);
            if e.hi < 0.0 {
                return PointVerdict::Fails;
            }
            if e.lo < 0.0 {
                verdict = PointVerdict::Unknown;
            }
        }
        verdict
    }
}
