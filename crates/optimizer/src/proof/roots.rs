//! The test of a damping requirement through enclosures of the roots
//! themselves.
//!
//! On a box of the envelope the quartic's coefficients are enclosed in
//! intervals (with their gradients). Each root of the quartic at the box's
//! centre is then enclosed by Krawczyk's test ([`stability::complex_interval`])
//! in a rectangle that holds exactly one root of every quartic of the box;
//! rectangles that are pairwise disjoint, one per root (a complex root's
//! conjugate is its mirror image), account for all four. A root's damping
//! ratio `−Re λ/|λ|` is then enclosed over the box by the mean-value form:
//! its value at the centre (from a tight enclosure of the centre's root)
//! plus its gradient over the box, from `dλ/dx = −(∂p/∂x)(λ)/p'(λ)`
//! evaluated on the rectangle. Roots are well conditioned where the
//! coefficients' expanded conditions (resultants, Hurwitz determinants of
//! rotated polynomials) are not: a lightly damped quartic makes those tiny
//! differences of large terms, but moves its roots smoothly.
//!
//! Every polynomial is evaluated on a rectangle through its expansion about
//! the root's approximation ([`Expansion`]), the mean-value form in
//! `(δ, u)` applied term by term, so that the near cancellation of the
//! terms of `p'` at a lightly damped root does not widen the result. Where
//! a root moves across a box by a fair part of its distance from the
//! others no enclosure is tried, and such a box is split across the
//! variable that moves the roots most in those terms.

use stability::Complex;
use stability::complex_interval::{ComplexInterval, Expansion, enclose_root_with};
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
/// every conjugate, or `None`. `expand(z)` expands the polynomials about
/// `z`; each root's rectangle comes with the expansion about its guess, and
/// holds `least(i, guess)` for the `i`-th guess.
fn enclose_all<X>(
    degree: usize,
    guesses: &[Complex<f64>],
    least: impl Fn(usize, Complex<f64>) -> ComplexInterval,
    expand: impl Fn(Complex<f64>) -> (Expansion, X),
) -> Option<Vec<(ComplexInterval, Expansion, X)>> {
    let mut boxes = Vec::with_capacity(guesses.len());
    let mut count = 0;
    for (i, &z) in guesses.iter().enumerate() {
        // A root within rounding of the real axis is taken as real: its
        // rectangle is symmetric about the axis, so its one root is real.
        let real = z.im.abs() <= 1e-9 * z.norm().max(f64::MIN_POSITIVE);
        let guess = if real { Complex::new(z.re, 0.0) } else { z };
        let (expansion, extra) = expand(guess);
        let b = enclose_root_with(&expansion, &least(i, guess))?;
        if !real && b.im.lo <= 0.0 {
            return None;
        }
        count += if real { 1 } else { 2 };
        boxes.push((b, expansion, extra));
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
            let (a, b) = (&boxes[i].0, &boxes[j].0);
            if !a.disjoint(b) || !a.disjoint(&conjugate(b)) {
                return None;
            }
        }
    }
    Some(boxes)
}

/// The largest first-order motion of a root across a box, relative to its
/// distance from the other roots and the mirror images, at which the
/// enclosure over the box is tried (none succeeded above 0.13 on the
/// shipped example).
const MOST_MOTION: f64 = 0.15;

/// The least rectangle about a root's guess: a few thousand ulps wide.
fn tight(_: usize, z: Complex<f64>) -> ComplexInterval {
    ComplexInterval::around(z, 1e-12 * z.norm().max(1e-300))
}

pub(crate) struct RootTest<'a, S: QuarticSource> {
    pub source: &'a S,
    /// The least damping ratio.
    pub zeta: f64,
    /// The roots' first-order motion across the last box enclosed, by
    /// variable, each root's relative to its distance from the others.
    pub motion: Option<[f64; 2]>,
    /// The verdict at the centre of the last box enclosed, by its bits.
    pub centre_verdict: Option<((u64, u64), PointVerdict)>,
}

/// The verdict on rectangles holding all of a quartic's roots.
fn verdict<'r>(roots: impl Iterator<Item = &'r ComplexInterval>, zeta: f64) -> PointVerdict {
    let mut verdict = PointVerdict::Holds;
    for root in roots {
        let e = excess(root, zeta);
        if e.hi < 0.0 {
            return PointVerdict::Fails;
        }
        if e.lo < 0.0 {
            verdict = PointVerdict::Unknown;
        }
    }
    verdict
}

impl<S: QuarticSource> BoxTest for RootTest<'_, S> {
    fn split_across(&self) -> Option<usize> {
        let [delta, u] = self.motion?;
        Some(if delta >= u { 0 } else { 1 })
    }

    fn enclose(&mut self, cell: &Cell) -> Option<Enclosure> {
        self.motion = None;
        self.centre_verdict = None;
        let (cd, cu) = cell.centre();
        let centre = self
            .source
            .quartic(Interval::point(cd), Interval::point(cu))
            .a;
        let over = self
            .source
            .quartic(cell.delta, Dual::<2>::variable(1, cell.u))
            .a;
        let gradient_coeffs: [[Interval; 5]; 2] =
            std::array::from_fn(|k| over.map(|c| c.gradient[k]));
        let offsets = [
            cell.delta - Interval::point(cd),
            cell.u - Interval::point(cu),
        ];
        let degree = centre.len() - 1;
        let guesses = approximate_roots(&centre)?;
        let at_centre = enclose_all(degree, &guesses, tight, |z| (Expansion::of(&centre, z), ()));
        // The search asks for the centre's verdict next when the box is
        // not proven.
        self.centre_verdict = Some((
            (cd.to_bits(), cu.to_bits()),
            at_centre.as_ref().map_or(PointVerdict::Unknown, |roots| {
                verdict(roots.iter().map(|(root, ..)| root), self.zeta)
            }),
        ));
        let at_centre = at_centre?;
        // How far each variable moves each root across the box, to first
        // order, `|dλ/dx_k| · (half-width)`, relative to the root's distance
        // from the others and from the mirror images of all (its own
        // included): a root that moves across the box by a fair part of
        // that distance cannot be enclosed over it (Krawczyk's contraction
        // fails), and the box is split across the variable that moves
        // some root most in those terms. (A fast mode's large motion means
        // nothing beside a slow one's separation.)
        let horner = |c: &[Interval], z: Complex<f64>| {
            c.iter()
                .fold(Complex::new(0.0, 0.0), |acc, x| acc * z + x.mid())
        };
        let mut motion = [0.0_f64; 2];
        for (i, (&z, (_, expansion, ()))) in guesses.iter().zip(&at_centre).enumerate() {
            let separation = guesses
                .iter()
                .enumerate()
                .flat_map(|(j, w)| {
                    let other = (j != i).then(|| (z - w).norm());
                    other.into_iter().chain([(z - w.conj()).norm()])
                })
                .filter(|&d| d > 0.0)
                .fold(f64::INFINITY, f64::min);
            let slope = expansion.slope_at_centre().mid().norm();
            for k in 0..2 {
                let d = horner(&gradient_coeffs[k], z).norm() / slope;
                motion[k] = motion[k].max(d * offsets[k].mag() / separation);
            }
        }
        self.motion = Some(motion);
        if motion[0] + motion[1] > MOST_MOTION {
            return None;
        }
        // The box's polynomials about z by the mean-value form in (δ, u),
        // term by term: p(z + h; c) + Σ (∂p/∂x_k)(z + h) (x_k − c_k); and
        // the ∂p/∂x_k themselves. All are first multiplied by Y = 1/p'(z; c)
        // (the same roots): rotated before each is scaled by its interval
        // offset, a term's rectangle follows the root's own motion, where
        // rotating the sum's rectangle afterwards would mix the root's
        // motion in frequency into its real part.
        let expand = |z: Complex<f64>| {
            let at_centre = Expansion::of(&centre, z);
            let y = Complex::new(1.0, 0.0) / at_centre.slope_at_centre().mid();
            let y = if y.norm().is_finite() && y.norm() > 0.0 {
                y
            } else {
                Complex::new(1.0, 0.0)
            };
            let gradients = gradient_coeffs
                .each_ref()
                .map(|g| Expansion::of(g, z).rotated(y));
            let mut e = at_centre.rotated(y);
            for (g, &offset) in gradients.iter().zip(&offsets) {
                e.add_scaled(g, offset);
            }
            (e, gradients)
        };
        let guesses: Vec<Complex<f64>> = at_centre.iter().map(|(b, ..)| b.mid()).collect();
        // Each rectangle over the box holds the centre's rectangle of the
        // same index, so the one root of the centre's quartic that it holds
        // is that one, whose value the mean-value form starts from below.
        let over_box = enclose_all(degree, &guesses, |i, _| at_centre[i].0, expand)?;
        let mut e = Enclosure::new(0);
        for ((root, family, gradients), (point, ..)) in over_box.iter().zip(&at_centre) {
            // dλ/dx_k = −(∂p/∂x_k)(λ) / p'(λ) over the rectangle.
            let inverse_slope = family.slope_over(*root).recip();
            let (dx, dy) = slope(root);
            let gradient: [Interval; 2] = std::array::from_fn(|k| {
                let d = -(gradients[k].value_over(*root) * inverse_slope);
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
        if let Some((at, verdict)) = self.centre_verdict
            && at == (delta.to_bits(), u.to_bits())
        {
            return verdict;
        }
        let coeffs = self
            .source
            .quartic(Interval::point(delta), Interval::point(u))
            .a;
        let Some(guesses) = approximate_roots(&coeffs) else {
            return PointVerdict::Unknown;
        };
        let Some(roots) = enclose_all(coeffs.len() - 1, &guesses, tight, |z| {
            (Expansion::of(&coeffs, z), ())
        }) else {
            return PointVerdict::Unknown;
        };
        verdict(roots.iter().map(|(root, ..)| root), self.zeta)
    }
}
