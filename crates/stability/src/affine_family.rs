//! Polynomials affine in one parameter, `p(λ; x) = p0(λ) + x·p1(λ)`, and
//! the parameters `x` at which every root lies in a region of the complex
//! plane: left of `Re λ = −σ` (a decay rate), or inside the damping sector
//! `|arg(−λ)| ≤ arccos ζ`. The answer is a finite union of intervals,
//! found from polynomial roots rather than by searching over `x`.
//!
//! **Why not Hurwitz minors.** For the quartics the conditions of Eq. (5)
//! are polynomials in `x` ([`crate::regions`]); for degree `n` Liénard and
//! Chipart need the minors `Δn−1, Δn−3, …`. But `Δn−1 = a0^(n−1)·∏(λi + λj)`
//! over pairs of roots (up to sign), and every lightly damped pair
//! contributes its `λ + λ̄ = 2 Re λ`: with four pairs damped to `10⁻³`–`10⁻⁵`
//! (the coupled motion of a slung box) the minor is some `10⁻²⁴` of the
//! terms it is expanded from, far below what `f64` resolves.
//!
//! **Boundary crossings instead** (the D-decomposition of Neimark). The
//! region's boundary is the path `z(t) = z0 + t·d`, `t ≥ 0` ([`RootRegion::edge`]),
//! and its mirror image, which the conjugate roots cross at the same `x`.
//! As `x` moves, the number of roots outside the region changes only where
//! a root lies on the path:
//!
//! * at `z0` itself (a real root), where `p0(z0) + x p1(z0) = 0`: one `x`;
//! * at `z(t)`, `t > 0`, where `x = −p0(z)/p1(z)` is real, i.e. where
//!   `C(t) = Im[p0(z(t)) · conj p1(z(t))]` vanishes. `C` is a real
//!   polynomial in `t`, of degree `deg p0 + deg p1`, divisible by `t`; on
//!   the line `Re λ = −σ` (`d = j`) it is odd, a polynomial in `t²`.
//!
//! At each crossing the root moves with `dλ/dx = −p1(λ)/p'(λ)`, outwards
//! when this has a positive component along the outward normal `−j·d`: the
//! count of roots outside goes up by one (a real root) or two (a pair), or
//! down. Counting the roots outside at `x = 0` once, the sweep over the
//! sorted crossings gives the count everywhere, and the answer is where it
//! is zero. A count that would go negative means a crossing was misjudged
//! (a tangency within rounding); then each interval between crossings is
//! classified by the roots at its midpoint instead.
//!
//! The leading coefficient must not depend on `x` (`p1[0] = 0`), so that no
//! root escapes to infinity.
//!
//! ```
//! use slungwheel_stability::affine_family::{RootRegion, admissible_parameters};
//!
//! // (λ² + 0.1λ + 1)(λ + 1) − x·λ: the pair's damping falls as x grows,
//! // and it is unstable beyond x = 1.1 − 1/1.1.
//! let p0 = [1.0, 1.1, 1.1, 1.0];
//! let p1 = [0.0, 0.0, -1.0, 0.0];
//! let set = admissible_parameters(&p0, &p1, &RootRegion::LeftOf { sigma: 0.01 }, 10.0);
//! assert_eq!(set.len(), 1);
//! let (lo, hi) = set[0];
//! assert_eq!(lo, 0.0);
//! // At the upper end the slowest root has Re λ = −0.01.
//! let at = |x: f64| slungwheel_stability::decay_rate(&[1.0, 1.1, 1.1 - x, 1.0]);
//! assert!((at(hi) - 0.01).abs() < 1e-12 && hi < 1.1 - 1.0 / 1.1);
//! ```

use nalgebra::Complex;

use crate::poly::Poly;
use crate::roots::try_roots;

/// A closed region of the complex plane that every root must lie in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RootRegion {
    /// `Re λ ≤ −σ`: every mode decays at least as fast as `e^(−σt)`.
    LeftOf {
        /// The least decay rate `σ ≥ 0`, in the polynomial's units of 1/time.
        sigma: f64,
    },
    /// `−Re λ ≥ ζ|λ|`: every root has damping ratio at least `ζ`, a real
    /// negative root counting as 1 and `λ = 0` as 0.
    Sector {
        /// The least damping ratio, in `(0, 1)`.
        zeta: f64,
    },
}

impl RootRegion {
    /// How far inside the region `z` lies, in the region's own terms:
    /// `−Re z − σ`, or `ζ(z) − ζ`; negative outside.
    pub fn margin(&self, z: Complex<f64>) -> f64 {
        match *self {
            RootRegion::LeftOf { sigma } => -z.re - sigma,
            RootRegion::Sector { zeta } => {
                let modulus = z.norm();
                let damping = if modulus > 0.0 { -z.re / modulus } else { 0.0 };
                damping - zeta
            }
        }
    }

    /// Whether `z` lies in the region (its boundary included).
    pub fn contains(&self, z: Complex<f64>) -> bool {
        self.margin(z) >= 0.0
    }

    /// The upper edge of the region, `z(t) = z0 + t·d` for `t ≥ 0`, as
    /// `(z0, d)` with `|d| = 1`: the line up from `−σ`, or the ray from 0
    /// at the angle `π − arccos ζ`. The lower edge is its mirror image.
    pub fn edge(&self) -> (f64, Complex<f64>) {
        match *self {
            RootRegion::LeftOf { sigma } => (-sigma, Complex::new(0.0, 1.0)),
            RootRegion::Sector { zeta } => (0.0, Complex::new(-zeta, (1.0 - zeta * zeta).sqrt())),
        }
    }

    /// The least margin over the roots of `a` (highest power first): the
    /// decay rate's excess over `σ`, or the least damping ratio's over
    /// `ζ`; `−∞` when the roots cannot be found.
    pub fn margin_of(&self, a: &[f64]) -> f64 {
        match try_roots(a) {
            Ok(roots) => roots
                .iter()
                .map(|r| self.margin(r.value))
                .fold(f64::INFINITY, f64::min),
            Err(_) => f64::NEG_INFINITY,
        }
    }
}

/// The `x ∈ [0, x_max]` at which every root of `p0 + x·p1` lies in
/// `region`, as disjoint closed intervals in increasing order (see the
/// [module documentation](self)). `p0` and `p1` are given highest power
/// first, of equal length.
///
/// # Panics
/// If the lengths differ, `p1[0] ≠ 0`, or `p0[0] = 0`: the degree must not
/// depend on `x`.
#[track_caller]
pub fn admissible_parameters(
    p0: &[f64],
    p1: &[f64],
    region: &RootRegion,
    x_max: f64,
) -> Vec<(f64, f64)> {
    assert_eq!(p0.len(), p1.len(), "p0 and p1 need equal lengths");
    assert!(
        p0[0] != 0.0 && p1[0] == 0.0,
        "the leading coefficient must be nonzero and independent of x"
    );
    let family = Family::new(p0, p1);
    let crossings = family.crossings(region, x_max);
    let outside_at_zero = match try_roots(p0) {
        Ok(roots) => roots.iter().filter(|r| !region.contains(r.value)).count() as i64,
        Err(_) => return family.classified(region, &crossings, x_max),
    };
    let mut set = Vec::new();
    let mut outside = outside_at_zero;
    let mut open = (outside == 0).then_some(0.0);
    for &(x, change) in &crossings {
        outside += change;
        if outside < 0 {
            return family.classified(region, &crossings, x_max);
        }
        match open {
            Some(from) if outside > 0 => {
                set.push((from, x));
                open = None;
            }
            None if outside == 0 => open = Some(x),
            _ => {}
        }
    }
    if let Some(from) = open {
        set.push((from, x_max));
    }
    set
}

/// `p0 + x·p1` with the derivatives the crossings need.
struct Family {
    p0: Poly,
    p1: Poly,
    slope0: Poly,
    slope1: Poly,
}

impl Family {
    fn new(p0: &[f64], p1: &[f64]) -> Self {
        let (p0, p1) = (Poly::new(p0.to_vec()), Poly::new(p1.to_vec()));
        Family {
            slope0: p0.derivative(),
            slope1: p1.derivative(),
            p0,
            p1,
        }
    }

    /// `(x, change)` for every crossing with `0 ≤ x ≤ x_max`, sorted by
    /// `x`: `change` is how the count of roots outside the region changes
    /// as `x` increases through it.
    fn crossings(&self, region: &RootRegion, x_max: f64) -> Vec<(f64, i64)> {
        let (z0, d) = region.edge();
        let outward = Complex::new(0.0, -1.0) * d;
        let mut out = Vec::new();
        let mut push = |z: Complex<f64>, multiplicity: i64| {
            let (v0, v1) = (self.p0.eval_complex(z), self.p1.eval_complex(z));
            if v1.norm_sqr() == 0.0 {
                return;
            }
            let x = -(v0 / v1).re;
            if !(0.0..=x_max).contains(&x) {
                return;
            }
            let slope = self.slope0.eval_complex(z) + self.slope1.eval_complex(z) * x;
            let velocity = -v1 / slope;
            let speed = (velocity * outward.conj()).re;
            if speed.is_finite() && speed != 0.0 {
                out.push((x, multiplicity * speed.signum() as i64));
            }
        };
        push(Complex::new(z0, 0.0), 1);
        for t in self.edge_parameters(z0, d) {
            push(
                Complex::new(z0, 0.0) + d * self.refined_edge_parameter(z0, d, t),
                2,
            );
        }
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        out
    }

    /// `t` sharpened by Newton's method on `p0(z) + x·p1(z) = 0` itself,
    /// `z = z0 + t·d`, in the two real unknowns `t` and `x`: the roots of
    /// the crossing polynomial of [`Family::edge_parameters`] carry the
    /// rounding of its coefficients, sums of products that cancel, and
    /// where a root's real part moves fast with `x` that error is many
    /// times the design margin (a crossing some 6e-9 off in `x` put a
    /// tilted design below its decay rate). Steps are kept only while they
    /// reduce `|p0 + x·p1|`.
    fn refined_edge_parameter(&self, z0: f64, d: Complex<f64>, t: f64) -> f64 {
        const STEPS: usize = 2;
        let at = |t: f64| Complex::new(z0, 0.0) + d * t;
        // `p0(z) + x·p1(z)` at `z(t)`, and `p1(z)`, its derivative in `x`.
        let evaluate = |t: f64, x: f64| {
            let z = at(t);
            let along_x = self.p1.eval_complex(z);
            (self.p0.eval_complex(z) + along_x * x, along_x)
        };
        let mut t = t;
        let (v0, mut along_x) = (self.p0.eval_complex(at(t)), self.p1.eval_complex(at(t)));
        let mut x = -(v0 / along_x).re;
        let mut value = v0 + along_x * x;
        for _ in 0..STEPS {
            let r = value.norm();
            if r == 0.0 || !r.is_finite() {
                break;
            }
            let z = at(t);
            let along_t = (self.slope0.eval_complex(z) + self.slope1.eval_complex(z) * x) * d;
            // [Re ∂x, Re ∂t; Im ∂x, Im ∂t] (dx, dt) = −(Re F, Im F).
            let det = along_x.re * along_t.im - along_t.re * along_x.im;
            if det == 0.0 || !det.is_finite() {
                break;
            }
            let dx = (-value.re * along_t.im + value.im * along_t.re) / det;
            let dt = (-along_x.re * value.im + along_x.im * value.re) / det;
            let (t_next, x_next) = (t + dt, x + dx);
            let (value_next, along_x_next) = evaluate(t_next, x_next);
            // A NaN residual is no improvement either.
            let improved = value_next.norm().partial_cmp(&r) == Some(std::cmp::Ordering::Less);
            if !improved || t_next <= 0.0 {
                break;
            }
            (t, x, value, along_x) = (t_next, x_next, value_next, along_x_next);
        }
        t
    }

    /// The `t > 0` at which `x = −p0(z(t))/p1(z(t))` is real.
    fn edge_parameters(&self, z0: f64, d: Complex<f64>) -> Vec<f64> {
        // Coefficients of t^k in p(z0 + t d): the Taylor coefficients at z0
        // (lowest power first) times d^k, whose angle is k·ψ.
        let taylor = |p: &Poly| -> Vec<f64> {
            let mut c = p.shift(-z0).coeffs;
            c.reverse();
            c
        };
        let (q0, q1) = (taylor(&self.p0), taylor(&self.p1));
        let n = q0.len();
        // sin(kψ) for k in −(n−1)…(n−1), by the angle-addition recurrence,
        // so that ψ = π/2 gives exact zeros.
        let (cos_psi, sin_psi) = (d.re, d.im);
        let mut sines = vec![0.0; n];
        let mut cosines = vec![1.0; n];
        for k in 1..n {
            sines[k] = sines[k - 1] * cos_psi + cosines[k - 1] * sin_psi;
            cosines[k] = cosines[k - 1] * cos_psi - sines[k - 1] * sin_psi;
        }
        let sine = |k: i64| {
            if k >= 0 {
                sines[k as usize]
            } else {
                -sines[(-k) as usize]
            }
        };
        // C(t) = Σ q0_i q1_j sin((i − j)ψ) t^(i+j), lowest power first.
        let mut c = vec![0.0; 2 * n - 1];
        for (i, &a) in q0.iter().enumerate() {
            for (j, &b) in q1.iter().enumerate() {
                c[i + j] += a * b * sine(i as i64 - j as i64);
            }
        }
        // C(0) = 0; on the line Re λ = −σ every even power vanishes too.
        let odd_only = cos_psi == 0.0;
        let reduced: Vec<f64> = if odd_only {
            c.iter().skip(1).step_by(2).copied().collect()
        } else {
            c[1..].to_vec()
        };
        positive_real_roots(&reduced)
            .into_iter()
            .map(|r| if odd_only { r.sqrt() } else { r })
            .collect()
    }

    /// The intervals between consecutive crossings whose midpoint has
    /// every root in the region, merged: the slow, sure way.
    fn classified(
        &self,
        region: &RootRegion,
        crossings: &[(f64, i64)],
        x_max: f64,
    ) -> Vec<(f64, f64)> {
        let mut ends: Vec<f64> = std::iter::once(0.0)
            .chain(crossings.iter().map(|c| c.0))
            .chain([x_max])
            .collect();
        ends.dedup();
        let mut set: Vec<(f64, f64)> = Vec::new();
        for pair in ends.windows(2) {
            let middle = 0.5 * (pair[0] + pair[1]);
            let coeffs: Vec<f64> = self
                .p0
                .coeffs
                .iter()
                .zip(&self.p1.coeffs)
                .map(|(a, b)| a + middle * b)
                .collect();
            if region.margin_of(&coeffs) < 0.0 {
                continue;
            }
            match set.last_mut() {
                Some(last) if last.1 == pair[0] => last.1 = pair[1],
                _ => set.push((pair[0], pair[1])),
            }
        }
        set
    }
}

/// The positive real roots of `Σ c[k] t^k` (lowest power first), each
/// sharpened by Newton's method on the real polynomial.
fn positive_real_roots(c: &[f64]) -> Vec<f64> {
    let Some(top) = c.iter().rposition(|&x| x != 0.0) else {
        return Vec::new();
    };
    // Zero roots carry no crossing; split them off.
    let bottom = c.iter().position(|&x| x != 0.0).unwrap_or(top);
    if top == bottom {
        return Vec::new();
    }
    let highest_first: Vec<f64> = c[bottom..=top].iter().rev().copied().collect();
    let Ok(roots) = try_roots(&highest_first) else {
        return Vec::new();
    };
    let poly = Poly::new(highest_first);
    let slope = poly.derivative();
    roots
        .iter()
        .map(|r| r.value)
        .filter(|z| z.im == 0.0 || z.im.abs() <= 1e-7 * z.norm())
        .filter(|z| z.re > 0.0)
        .map(|z| {
            let mut t = z.re;
            for _ in 0..3 {
                let d = slope.eval(t);
                if d == 0.0 {
                    break;
                }
                let next = t - poly.eval(t) / d;
                // A step to zero, below it or to NaN leaves the last root.
                if next.is_nan() || next <= 0.0 {
                    break;
                }
                t = next;
            }
            t
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Membership by the roots themselves on a fine scan of `x`, away
    /// from the set's ends.
    fn agrees_with_a_scan(p0: &[f64], p1: &[f64], region: &RootRegion, x_max: f64) {
        let set = admissible_parameters(p0, p1, region, x_max);
        for w in set.windows(2) {
            assert!(w[0].1 < w[1].0, "not disjoint and increasing: {set:?}");
        }
        for k in 0..=400 {
            let x = x_max * k as f64 / 400.0;
            let near_end = set
                .iter()
                .any(|&(lo, hi)| (x - lo).abs() < 1e-6 * x_max || (x - hi).abs() < 1e-6 * x_max);
            if near_end {
                continue;
            }
            let coeffs: Vec<f64> = p0.iter().zip(p1).map(|(a, b)| a + x * b).collect();
            let inside = region.margin_of(&coeffs) >= 0.0;
            let member = set.iter().any(|&(lo, hi)| lo <= x && x <= hi);
            assert_eq!(member, inside, "x = {x}: set {set:?}, region {region:?}");
        }
    }

    fn from_pairs(pairs: &[(f64, f64)]) -> Vec<f64> {
        let roots: Vec<Complex<f64>> = pairs
            .iter()
            .flat_map(|&(zeta, wn)| {
                let (re, im) = (-zeta * wn, wn * (1.0 - zeta * zeta).sqrt());
                [Complex::new(re, im), Complex::new(re, -im)]
            })
            .collect();
        Poly::from_roots(&roots).coeffs
    }

    proptest! {
        #[test]
        fn decay_sets_match_the_roots_of_random_octics(
            pairs in prop::collection::vec((0.002f64..0.5, 0.3f64..2.0), 4),
            spin in prop::collection::vec(-1.0f64..1.0, 7),
            sigma in 0.0f64..0.05,
        ) {
            let p0 = from_pairs(&pairs);
            // An x-part of degree 6, as the wheel's spin brings.
            let mut p1 = vec![0.0, 0.0];
            p1.extend(spin);
            agrees_with_a_scan(&p0, &p1, &RootRegion::LeftOf { sigma }, 3.0);
        }

        #[test]
        fn sector_sets_match_the_roots_of_random_octics(
            pairs in prop::collection::vec((0.002f64..0.5, 0.3f64..2.0), 4),
            spin in prop::collection::vec(-1.0f64..1.0, 7),
            zeta in 0.001f64..0.3,
        ) {
            let p0 = from_pairs(&pairs);
            let mut p1 = vec![0.0, 0.0];
            p1.extend(spin);
            agrees_with_a_scan(&p0, &p1, &RootRegion::Sector { zeta }, 3.0);
        }
    }

    #[test]
    fn a_real_root_crossing_minus_sigma_opens_the_set() {
        // (λ + 1)(λ + 2) + x has roots −3/2 ± √(1/4 − x): the slower real
        // root passes −1.2 at x = 1/4 − 0.3² = 0.16, and beyond x = 1/4 the
        // pair keeps Re λ = −3/2.
        let set = admissible_parameters(
            &[1.0, 3.0, 2.0],
            &[0.0, 0.0, 1.0],
            &RootRegion::LeftOf { sigma: 1.2 },
            5.0,
        );
        assert_eq!(set.len(), 1);
        assert!((set[0].0 - 0.16).abs() < 1e-14, "{set:?}");
        assert_eq!(set[0].1, 5.0);
    }

    #[test]
    fn the_edges_are_the_boundaries() {
        let (z0, d) = RootRegion::Sector { zeta: 0.6 }.edge();
        assert_eq!(z0, 0.0);
        let on_edge = d * 2.5;
        assert!(RootRegion::Sector { zeta: 0.6 }.margin(on_edge).abs() < 1e-15);
        let (z0, d) = RootRegion::LeftOf { sigma: 0.3 }.edge();
        assert_eq!(RootRegion::LeftOf { sigma: 0.3 }.margin(d * 7.0 + z0), 0.0);
    }
}
