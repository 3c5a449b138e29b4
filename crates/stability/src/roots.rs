//! Roots of a real polynomial: a quartic by Ferrari's method, anything
//! else from the eigenvalues of its companion matrix.
//!
//! The companion matrix is upper Hessenberg already, so its eigenvalues
//! come from Francis's double-shift QR iteration run on it directly, with
//! no Schur vectors accumulated. A QR iteration alone would lose the small
//! roots of a polynomial whose coefficients span many decades; two steps
//! make up for it: a Parlett–Reinsch balancing (a diagonal similarity by
//! powers of 2, so it is exact) before the iteration, and a few Newton
//! steps on the polynomial itself after it.

use std::cmp::Ordering;
use std::f64::consts::TAU;

use nalgebra::Complex;
#[cfg(test)]
use nalgebra::DMatrix;

use crate::error::{StabilityError, check_coefficients};
use crate::poly::Poly;

/// One root `λ` of a characteristic polynomial, with the quantities an
/// engineer reads off it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// The root `λ`, in 1/s when the polynomial's variable is in 1/s.
    pub value: Complex<f64>,
    /// `ζ = −Re λ / |λ|`: 1 for a decaying real root, −1 for a growing one,
    /// 0 on the imaginary axis (and, by convention, for `λ = 0`).
    pub damping_ratio: f64,
    /// `|λ|`, in rad/s.
    pub natural_frequency: f64,
    /// `2π / |Im λ|` for a non-real root; `None` for a real one.
    pub period: Option<f64>,
}

impl Root {
    /// The root `value` and the quantities derived from it.
    pub fn new(value: Complex<f64>) -> Self {
        let natural_frequency = value.norm();
        let damping_ratio = if natural_frequency > 0.0 {
            -value.re / natural_frequency
        } else {
            0.0
        };
        Self {
            value,
            damping_ratio,
            natural_frequency,
            period: (value.im != 0.0).then(|| TAU / value.im.abs()),
        }
    }
}

/// All `n` roots of `a0 λⁿ + … + an`, with multiplicity.
///
/// Sorted least stable first: by real part descending; roots with equal
/// real parts by `|Im λ|` ascending, each conjugate pair adjacent with the
/// positive imaginary part first. The members of a pair are exact
/// conjugates, and trailing zero coefficients give exact zero roots.
///
/// # Panics
/// If [`try_roots`] fails: `a` is empty, `a0 = 0`, a coefficient is not
/// finite, or the eigenvalue iteration did not converge.
#[track_caller]
pub fn roots(a: &[f64]) -> Vec<Root> {
    try_roots(a).unwrap_or_else(|error| panic!("roots: {error}"))
}

/// [`roots`], returning an error instead of panicking on a polynomial it
/// cannot solve.
///
/// # Panics
/// If `a` is empty.
#[track_caller]
pub fn try_roots(a: &[f64]) -> Result<Vec<Root>, StabilityError> {
    check_coefficients(a)?;
    // λ = 0 roots are split off so that they stay exactly zero. `a0 ≠ 0`
    // has been checked, so a nonzero coefficient exists.
    let nonzero_len = a.iter().rposition(|&c| c != 0.0).map_or(1, |last| last + 1);
    if let Some(index) = (1..nonzero_len).find(|&k| !(a[k] / a[0]).is_finite()) {
        return Err(StabilityError::CoefficientRatioOverflow {
            degree: a.len() - 1,
            index,
        });
    }
    let reduced = Poly::new(a[..nonzero_len].to_vec());
    // Quartics, by far the commonest here, first by Ferrari's method: some
    // twenty times faster than the eigenvalues, and checked.
    let eigenvalues = ferrari(&reduced).or_else(|| eigenvalues(&reduced)).ok_or(
        StabilityError::NoConvergence {
            degree: a.len() - 1,
        },
    )?;

    let slope = reduced.derivative();
    // One representative per real root or conjugate pair (the member with
    // Im λ > 0); the solver returns pairs as exact conjugates.
    let mut representatives: Vec<(Complex<f64>, bool)> = eigenvalues
        .into_iter()
        .filter(|z| z.im >= 0.0)
        .map(|z| {
            let polished = newton_polish(&reduced, &slope, z);
            (Complex::new(polished.re, polished.im.abs()), z.im > 0.0)
        })
        .collect();
    representatives.extend((nonzero_len..a.len()).map(|_| (Complex::new(0.0, 0.0), false)));
    representatives.sort_by(|(x, _), (y, _)| y.re.total_cmp(&x.re).then(x.im.total_cmp(&y.im)));

    let mut out = Vec::with_capacity(a.len() - 1);
    for (value, paired) in representatives {
        out.push(Root::new(value));
        if paired {
            out.push(Root::new(value.conj()));
        }
    }
    debug_assert_eq!(out.len(), a.len() - 1, "every root found once");
    Ok(out)
}

/// The four roots of a quartic by Ferrari's method, each real root exact
/// real and each complex pair exact conjugates, or `None` when the quartic
/// is not of degree 4 or the roots do not check out (their residual, after
/// a Newton polish, above a few ulps of the terms' size): then the
/// eigenvalues are used instead.
fn ferrari(p: &Poly) -> Option<Vec<Complex<f64>>> {
    let a = <[f64; 5]>::try_from(p.coeffs.as_slice()).ok()?;
    quartic_roots(&a).map(|roots| roots.to_vec())
}

/// The roots of `a0 λ⁴ + a1 λ³ + a2 λ² + a3 λ + a4` (`a0 ≠ 0`) by Ferrari's
/// method, without allocating, or `None` when they do not check out (see
/// [`try_roots`], which falls back on the companion matrix). Real roots
/// are exactly real, complex ones come in exact conjugate pairs.
pub fn quartic_roots(a: &[f64; 5]) -> Option<[Complex<f64>; 4]> {
    let [a0, a1, a2, a3, a4] = *a;
    if a0 == 0.0 || !a.iter().all(|c| c.is_finite()) {
        return None;
    }
    let (b, c, d, e) = (a1 / a0, a2 / a0, a3 / a0, a4 / a0);
    // x = y − b/4: y⁴ + p y² + q y + r.
    let shift = b / 4.0;
    let pp = c - 6.0 * shift * shift;
    let q = d - 2.0 * c * shift + 8.0 * shift * shift * shift;
    let r = e - d * shift + c * shift * shift - 3.0 * shift.powi(4);
    let scale = pp
        .abs()
        .max(q.abs().sqrt())
        .max(r.abs().sqrt())
        .max(f64::MIN_POSITIVE);
    let ys: [Complex<f64>; 4] = if q.abs() <= 1e-14 * scale.powf(1.5) {
        // Biquadratic: y² = (−p ± √(p² − 4r))/2.
        let [u, v] = quadratic(1.0, pp, r);
        let (u, v) = (u.sqrt(), v.sqrt());
        [u, -u, v, -v]
    } else {
        // (y² + p/2 + m)² = 2m (y − q/(4m))² for the resolvent's root m > 0:
        // m³ + p m² + (p²/4 − r) m − q²/8 = 0.
        let m = largest_cubic_root(pp, pp * pp / 4.0 - r, -q * q / 8.0)?;
        if m.is_nan() || m <= 0.0 {
            return None;
        }
        let s = (2.0 * m).sqrt();
        let [u1, u2] = quadratic(1.0, -s, pp / 2.0 + m + q / (2.0 * s));
        let [v1, v2] = quadratic(1.0, s, pp / 2.0 + m - q / (2.0 * s));
        [u1, u2, v1, v2]
    };
    let eval = |z: Complex<f64>| {
        let mut value = Complex::new(a0, 0.0);
        let mut slope = Complex::new(0.0, 0.0);
        for &coefficient in &a[1..] {
            slope = slope * z + value;
            value = value * z + coefficient;
        }
        (value, slope)
    };
    let size = |z: Complex<f64>| {
        let n = z.norm();
        a.iter().fold(0.0, |acc, &c| acc * n + c.abs())
    };
    let mut roots = [Complex::new(0.0, 0.0); 4];
    for (k, y) in ys.into_iter().enumerate() {
        let mut z = y - shift;
        // Two Newton steps, kept only while they improve the residual.
        let (mut value, _) = eval(z);
        for _ in 0..2 {
            let (_, slope) = eval(z);
            if slope.norm_sqr() == 0.0 || value.norm_sqr() == 0.0 {
                break;
            }
            let candidate = z - value / slope;
            let (candidate_value, _) = eval(candidate);
            // A NaN residual is no improvement either.
            if candidate_value.norm_sqr().partial_cmp(&value.norm_sqr()) != Some(Ordering::Less) {
                break;
            }
            z = candidate;
            value = candidate_value;
        }
        let tolerance = 64.0 * f64::EPSILON * size(z);
        // Rejected unless within tolerance, NaN included.
        if !matches!(
            value.norm().partial_cmp(&tolerance),
            Some(Ordering::Less | Ordering::Equal)
        ) {
            return None;
        }
        roots[k] = z;
    }
    // A real root stays real and a pair stays conjugate only if the
    // polish moved them together: restore the structure the quadratics
    // gave, from the polished values.
    for pair in [(0, 1), (2, 3)] {
        let (i, j) = pair;
        let (yi, yj) = (ys[i], ys[j]);
        if yi.im != 0.0 && yi.im == -yj.im {
            let z = Complex::new(roots[i].re, roots[i].im.abs());
            roots[i] = z;
            roots[j] = z.conj();
        } else if yi.im == 0.0 && yj.im == 0.0 {
            roots[i].im = 0.0;
            roots[j].im = 0.0;
        }
    }
    roots
        .iter()
        .all(|z| z.re.is_finite() && z.im.is_finite())
        .then_some(roots)
}

/// The roots of `a x² + b x + c` (real coefficients): two reals, or an
/// exact conjugate pair.
fn quadratic(a: f64, b: f64, c: f64) -> [Complex<f64>; 2] {
    let disc = b * b - 4.0 * a * c;
    if disc >= 0.0 {
        let q = -0.5 * (b + b.signum() * disc.sqrt());
        let (x1, x2) = if q == 0.0 { (0.0, 0.0) } else { (q / a, c / q) };
        [Complex::new(x1, 0.0), Complex::new(x2, 0.0)]
    } else {
        let (re, im) = (-b / (2.0 * a), (-disc).sqrt() / (2.0 * a));
        [Complex::new(re, im), Complex::new(re, -im)]
    }
}

/// The largest real root of `t³ + a t² + b t + c`, by Cardano's or the
/// trigonometric formula, polished by Newton's method.
fn largest_cubic_root(a: f64, b: f64, c: f64) -> Option<f64> {
    let third = a / 3.0;
    let pp = b - a * third;
    let q = 2.0 * third * third * third - third * b + c;
    let half_q = 0.5 * q;
    let disc = half_q * half_q + (pp / 3.0).powi(3);
    let z = if disc >= 0.0 {
        let root = disc.sqrt();
        // The larger cube root term without cancellation.
        let u = (-half_q - half_q.signum() * root).cbrt();
        if u == 0.0 { 0.0 } else { u - pp / (3.0 * u) }
    } else {
        let k = (-pp / 3.0).sqrt();
        let phi = (-half_q / (k * k * k)).clamp(-1.0, 1.0).acos();
        2.0 * k * (phi / 3.0).cos()
    };
    let mut t = z - third;
    for _ in 0..3 {
        let f = ((t + a) * t + b) * t + c;
        let df = (3.0 * t + 2.0 * a) * t + b;
        if df == 0.0 || !f.is_finite() {
            break;
        }
        t -= f / df;
    }
    t.is_finite().then_some(t)
}

/// Shifts of the polynomial tried in turn, as fractions of its root scale,
/// should the QR iteration exhaust its sweeps: moving the roots
/// off-centre breaks a symmetry about 0 (λ⁴ − 1, λ⁶ + 1, …) that can stall
/// a QR iteration even with exceptional shifts, and the Newton polish on
/// the unshifted polynomial then removes the rounding the shift added.
const RETRY_SHIFTS: [f64; 3] = [0.0, 0.5, -0.75];

/// The roots of `p` (with `a0, an ≠ 0`) as eigenvalues, unpolished, or
/// `None` if the QR iteration fails even on the shifted polynomials.
fn eigenvalues(p: &Poly) -> Option<Vec<Complex<f64>>> {
    let n = p.degree();
    if n == 0 {
        return Some(Vec::new());
    }
    // The geometric mean of the roots' moduli.
    let root_scale = (p.coeffs[n] / p.coeffs[0]).abs().powf(1.0 / n as f64);
    RETRY_SHIFTS.iter().find_map(|fraction| {
        // The roots of p(λ − σ) are those of p plus σ.
        let sigma = fraction * root_scale;
        if sigma == 0.0 {
            return companion_eigenvalues(&p.coeffs);
        }
        let shifted = companion_eigenvalues(&p.shift(sigma).coeffs)?;
        Some(shifted.into_iter().map(|z| z - sigma).collect())
    })
}

/// Eigenvalues of the balanced companion matrix of `a` (degree ≥ 1,
/// `a0 ≠ 0`), or `None` if the QR iteration fails.
fn companion_eigenvalues(a: &[f64]) -> Option<Vec<Complex<f64>>> {
    let n = a.len() - 1;
    let mut companion = companion_matrix(a);
    // −a_k/a0 beyond the largest double: no eigenvalue solver can start.
    if !companion.entries.iter().all(|v| v.is_finite()) {
        return None;
    }
    balance(&mut companion);
    // A diagonal similarity keeps the companion matrix upper Hessenberg.
    let eigenvalues = hessenberg_eigenvalues(companion)?;
    debug_assert_eq!(eigenvalues.len(), n);
    eigenvalues
        .iter()
        .all(|z| z.re.is_finite() && z.im.is_finite())
        .then_some(eigenvalues)
}

/// QR sweeps allowed per eigenvalue (of at least ten), as LAPACK allows.
const SWEEPS_PER_EIGENVALUE: usize = 30;

/// Sweeps without a deflation after which an exceptional shift is made.
const EXCEPTIONAL_EVERY: usize = 10;

/// Whether the subdiagonal entry `h[k][k−1]` of the active block ending at
/// row `last` (of an `n × n` row-major Hessenberg `h`) may be set to zero:
/// LAPACK's test (`dlahqr`), small against its diagonal neighbours (or,
/// where both are zero, as in a fresh companion matrix, its subdiagonal
/// neighbours; never against a norm of the whole matrix, which would split
/// off zero eigenvalues that are not), then the conservative criterion of
/// Ahues and Tisseur, which deflates only where the change to the
/// eigenvalues is within rounding.
fn negligible_subdiagonal(h: &[f64], n: usize, k: usize, last: usize) -> bool {
    let at = |i: usize, j: usize| h[i * n + j];
    let sub = at(k, k - 1).abs();
    if sub <= f64::MIN_POSITIVE * (n as f64 / f64::EPSILON) {
        return true;
    }
    let mut neighbours = at(k - 1, k - 1).abs() + at(k, k).abs();
    if neighbours == 0.0 {
        if k >= 2 {
            neighbours += at(k - 1, k - 2).abs();
        }
        if k < last {
            neighbours += at(k + 1, k).abs();
        }
    }
    if sub > f64::EPSILON * neighbours {
        return false;
    }
    let above = at(k - 1, k).abs();
    let (ab, ba) = (sub.max(above), sub.min(above));
    let difference = (at(k - 1, k - 1) - at(k, k)).abs();
    let (aa, bb) = (
        at(k, k).abs().max(difference),
        at(k, k).abs().min(difference),
    );
    let s = aa + ab;
    ba * (ab / s)
        <= (f64::MIN_POSITIVE * (n as f64 / f64::EPSILON)).max(f64::EPSILON * (bb * (aa / s)))
}

/// The eigenvalues of an upper Hessenberg matrix by Francis's implicitly
/// shifted double QR iteration (Golub and Van Loan, *Matrix Computations*,
/// §7.5), without accumulating the orthogonal factor: a companion matrix is
/// Hessenberg already, and only its eigenvalues are wanted, so neither the
/// Hessenberg reduction nor the Schur vectors of a general solver are
/// paid for. Complex eigenvalues come in exact conjugate pairs, real ones
/// with a zero imaginary part. `None` when the sweeps exceed
/// [`SWEEPS_PER_EIGENVALUE`] per eigenvalue.
fn hessenberg_eigenvalues(m: Square) -> Option<Vec<Complex<f64>>> {
    let n = m.n;
    let mut h = m.entries;
    let at = |i: usize, j: usize| i * n + j;
    let mut eigenvalues = Vec::with_capacity(n);
    // Exceptional shifts are applied to the matrix and added back here.
    let mut shift_total = 0.0;
    // The active block is rows and columns `low..=high`; eigenvalues are
    // split off at its bottom.
    let mut high = n;
    let mut budget = SWEEPS_PER_EIGENVALUE * n.max(10);
    while high > 0 {
        let last = high - 1;
        let mut sweeps = 0;
        loop {
            // The block's top: the lowest negligible subdiagonal entry.
            let mut low = last;
            while low > 0 {
                if negligible_subdiagonal(&h, n, low, last) {
                    h[at(low, low - 1)] = 0.0;
                    break;
                }
                low -= 1;
            }
            let x = h[at(last, last)];
            if low == last {
                // A 1 × 1 block: one real eigenvalue.
                eigenvalues.push(Complex::new(x + shift_total, 0.0));
                high -= 1;
                break;
            }
            let y = h[at(last - 1, last - 1)];
            let w = h[at(last, last - 1)] * h[at(last - 1, last)];
            if low == last - 1 {
                // A 2 × 2 block: two real eigenvalues or a conjugate pair,
                // from its characteristic quadratic without cancellation.
                // Scaled, so that neither p² nor the product w overflows.
                let (b, c) = (h[at(last - 1, last)], h[at(last, last - 1)]);
                let p = 0.5 * (y - x);
                let scale = p.abs().max(b.abs().sqrt() * c.abs().sqrt());
                let base = x + shift_total;
                if scale == 0.0 {
                    eigenvalues.extend([Complex::new(base, 0.0); 2]);
                    high -= 2;
                    break;
                }
                let q = (p / scale).powi(2) + (b / scale) * (c / scale);
                let z = q.abs().sqrt() * scale;
                if q >= 0.0 {
                    let z = p + z.copysign(p);
                    let first = base + z;
                    let second = if z != 0.0 { base - (b / z) * c } else { first };
                    eigenvalues.push(Complex::new(first, 0.0));
                    eigenvalues.push(Complex::new(second, 0.0));
                } else {
                    eigenvalues.push(Complex::new(base + p, z));
                    eigenvalues.push(Complex::new(base + p, -z));
                }
                high -= 2;
                break;
            }
            if budget == 0 {
                return None;
            }
            budget -= 1;
            let (mut x, mut y, mut w) = (x, y, w);
            if sweeps > 0 && sweeps % EXCEPTIONAL_EVERY == 0 {
                // An exceptional shift breaks the cycles a symmetric
                // spectrum (λ⁴ − 1, λ⁶ + 1) would otherwise settle into.
                shift_total += x;
                for i in 0..=last {
                    h[at(i, i)] -= x;
                }
                let s = h[at(last, last - 1)].abs() + h[at(last - 1, last - 2)].abs();
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            sweeps += 1;
            // The first column of (H − s1)(H − s2) for the two shifts (the
            // eigenvalues of the trailing 2 × 2 block), started where two
            // consecutive subdiagonal entries are small enough for the
            // sweep to begin there.
            let mut start = last - 2;
            let (mut p, mut q, mut r);
            loop {
                let z = h[at(start, start)];
                let (rr, ss) = (x - z, y - z);
                // (p, q, r) ∝ the column, scaled (as LAPACK's dlahqr does)
                // so that (z − x)(z − y) cannot overflow where the matrix
                // holds entries of some 1e160.
                let below = h[at(start + 1, start)];
                let column_scale = rr.abs() + ss.abs() + below.abs();
                let below = below / column_scale;
                p = below * h[at(start, start + 1)] + rr * (ss / column_scale) - w / column_scale;
                q = below * (h[at(start + 1, start + 1)] - z - rr - ss);
                r = below * h[at(start + 2, start + 1)];
                let size = p.abs() + q.abs() + r.abs();
                p /= size;
                q /= size;
                r /= size;
                if start == low {
                    break;
                }
                let coupling = h[at(start, start - 1)].abs() * (q.abs() + r.abs());
                let local = p.abs()
                    * (h[at(start - 1, start - 1)].abs()
                        + z.abs()
                        + h[at(start + 1, start + 1)].abs());
                if coupling <= f64::EPSILON * local {
                    break;
                }
                start -= 1;
            }
            for i in start + 2..=last {
                h[at(i, i - 2)] = 0.0;
                if i != start + 2 {
                    h[at(i, i - 3)] = 0.0;
                }
            }
            // Chase the bulge down with 3 × 3 Householder reflections.
            for k in start..last {
                let mut size = 1.0;
                if k != start {
                    p = h[at(k, k - 1)];
                    q = h[at(k + 1, k - 1)];
                    r = if k + 1 != last {
                        h[at(k + 2, k - 1)]
                    } else {
                        0.0
                    };
                    size = p.abs() + q.abs() + r.abs();
                    if size != 0.0 {
                        p /= size;
                        q /= size;
                        r /= size;
                    }
                }
                let s = (p * p + q * q + r * r).sqrt().copysign(p);
                if s == 0.0 {
                    continue;
                }
                if k == start {
                    if low != start {
                        h[at(k, k - 1)] = -h[at(k, k - 1)];
                    }
                } else {
                    h[at(k, k - 1)] = -s * size;
                }
                p += s;
                let (vx, vy, vz) = (p / s, q / s, r / s);
                let (q2, r2) = (q / p, r / p);
                let third = k + 1 != last;
                // From the left, on rows k..k+2 of the active columns.
                let (above, below) = h.split_at_mut((k + 1) * n);
                let row_k = &mut above[k * n + k..=k * n + last];
                let (next, further) = below.split_at_mut(n);
                let row_k1 = &mut next[k..=last];
                if third {
                    let row_k2 = &mut further[k..=last];
                    for ((a, b), c) in row_k.iter_mut().zip(row_k1).zip(row_k2) {
                        let t = *a + q2 * *b + r2 * *c;
                        *c -= t * vz;
                        *b -= t * vy;
                        *a -= t * vx;
                    }
                } else {
                    for (a, b) in row_k.iter_mut().zip(row_k1) {
                        let t = *a + q2 * *b;
                        *b -= t * vy;
                        *a -= t * vx;
                    }
                }
                // From the right, on columns k..k+2 of the active rows.
                for i in low..=last.min(k + 3) {
                    let row = &mut h[i * n + k..i * n + k + if third { 3 } else { 2 }];
                    let mut t = vx * row[0] + vy * row[1];
                    if third {
                        t += vz * row[2];
                        row[2] -= t * r2;
                    }
                    row[1] -= t * q2;
                    row[0] -= t;
                }
            }
        }
    }
    Some(eigenvalues)
}

/// A square matrix stored by rows: entry `(i, j)` is `entries[i * n + j]`.
#[derive(Debug, Clone, PartialEq)]
struct Square {
    n: usize,
    entries: Vec<f64>,
}

impl Square {
    fn get(&self, i: usize, j: usize) -> f64 {
        self.entries[i * self.n + j]
    }

    #[cfg(test)]
    fn to_dmatrix(&self) -> DMatrix<f64> {
        DMatrix::from_fn(self.n, self.n, |i, j| self.get(i, j))
    }
}

/// The companion matrix of `a0 λⁿ + … + an`: first row `−a1/a0 … −an/a0`,
/// ones on the subdiagonal. Its characteristic polynomial is `p/a0`.
fn companion_matrix(a: &[f64]) -> Square {
    let n = a.len() - 1;
    let mut entries = vec![0.0; n * n];
    for j in 0..n {
        entries[j] = -a[j + 1] / a[0];
    }
    for i in 1..n {
        entries[i * n + i - 1] = 1.0;
    }
    Square { n, entries }
}

/// Parlett–Reinsch balancing: a diagonal similarity `D⁻¹ M D`, with `D` made
/// of powers of 2, that brings each row's and column's off-diagonal norms
/// close. It changes no eigenvalue and, being exact in binary, adds no
/// rounding error, but it lets QR resolve roots of very different sizes.
fn balance(m: &mut Square) {
    const RADIX: f64 = 2.0;
    // Rescale only when it cuts the row + column norm by at least 5 %, so
    // the sweeps stop.
    const WORTHWHILE: f64 = 0.95;
    let n = m.n;
    let mut converged = false;
    while !converged {
        converged = true;
        for i in 0..n {
            let (mut column, mut row) = (0.0, 0.0);
            for k in (0..n).filter(|&k| k != i) {
                column += m.get(k, i).abs();
                row += m.get(i, k).abs();
            }
            // A sum that overflows has no power of 2 to balance it.
            if column == 0.0 || row == 0.0 || !(column + row).is_finite() {
                continue;
            }
            // Find the power of 2, f, that makes column·f and row/f closest;
            // `scaled` tracks column·f².
            let mut f = 1.0;
            let mut scaled = column;
            while scaled < row / RADIX {
                f *= RADIX;
                scaled *= RADIX * RADIX;
            }
            while scaled > row * RADIX {
                f /= RADIX;
                scaled /= RADIX * RADIX;
            }
            if (scaled + row) / f < WORTHWHILE * (column + row) {
                converged = false;
                for k in 0..n {
                    m.entries[i * n + k] /= f;
                    m.entries[k * n + i] *= f;
                }
            }
        }
    }
}

/// Refines `z` by Newton's method on `p` (whose derivative is `slope`),
/// keeping each step only while it reduces `|p(z)|`.
fn newton_polish(p: &Poly, slope: &Poly, mut z: Complex<f64>) -> Complex<f64> {
    const MAX_STEPS: usize = 5;
    let mut value = p.eval_complex(z);
    for _ in 0..MAX_STEPS {
        let derivative = slope.eval_complex(z);
        if value.norm_sqr() == 0.0 || derivative.norm_sqr() == 0.0 {
            break;
        }
        let candidate = z - value / derivative;
        let candidate_value = p.eval_complex(candidate);
        // Written so that a NaN residual also stops the polish.
        let improved = candidate_value.norm_sqr() < value.norm_sqr();
        if !improved {
            break;
        }
        z = candidate;
        value = candidate_value;
    }
    z
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex<f64> {
        Complex::new(re, im)
    }

    fn values(a: &[f64]) -> Vec<Complex<f64>> {
        roots(a).iter().map(|root| root.value).collect()
    }

    /// The largest error of `found` against `truth`, relative to each true
    /// root's modulus, pairing them in order.
    fn worst_relative_error(found: &[Complex<f64>], truth: &[Complex<f64>]) -> f64 {
        assert_eq!(found.len(), truth.len());
        found
            .iter()
            .zip(truth)
            .map(|(f, t)| (f - t).norm() / t.norm())
            .fold(0.0, f64::max)
    }

    #[test]
    fn oscillator_times_two_unstable_reals_sorted_least_stable_first() {
        // (λ² + 1)(λ − 1)(λ − 2)
        let p = Poly::new(vec![1.0, 0.0, 1.0]).mul(&Poly::new(vec![1.0, -3.0, 2.0]));
        let found = values(&p.coeffs);
        let truth = [c(2.0, 0.0), c(1.0, 0.0), c(0.0, 1.0), c(0.0, -1.0)];
        assert!(worst_relative_error(&found, &truth) < 1e-14, "{found:?}");
        assert_eq!(found[3], found[2].conj(), "pairs are exact conjugates");
    }

    #[test]
    fn quartic_with_coefficients_from_1e_minus_6_to_1e8() {
        let truth = [c(-1e-3, 0.0), c(-1.0, 0.0), c(-10.0, 1e7), c(-10.0, -1e7)];
        let p = Poly::from_roots(&truth).scale(1e-6);
        let magnitudes = p.coeffs.iter().map(|x| x.abs());
        let span =
            magnitudes.clone().fold(0.0, f64::max) / magnitudes.fold(f64::INFINITY, f64::min);
        assert!(span > 1e13, "coefficients span {span:e}: {:?}", p.coeffs);
        // Sorted order: −1e-3, −1, then the pair.
        assert!(worst_relative_error(&values(&p.coeffs), &truth) < 1e-9);
    }

    #[test]
    fn sextic_that_unbalanced_qr_gets_wrong_to_7e_8() {
        // Roots over nine decades; without balancing and polishing the
        // smallest comes out with a relative error of about 7e-8.
        let truth = [
            c(-1e-6, 0.0),
            c(-1e-3, 0.0),
            c(-1.0, 0.0),
            c(-10.0, 1e4),
            c(-10.0, -1e4),
            c(-1e3, 0.0),
        ];
        let p = Poly::from_roots(&truth).scale(1e-6);
        assert!(worst_relative_error(&values(&p.coeffs), &truth) < 1e-12);
    }

    #[test]
    fn degrees_one_to_eight() {
        let all = [
            c(-0.5, 0.0),
            c(-2.0, 3.0),
            c(-2.0, -3.0),
            c(1.5, 0.0),
            c(-0.1, 0.7),
            c(-0.1, -0.7),
            c(-40.0, 0.0),
            c(-4.0, 0.0),
        ];
        for degree in 1..=8 {
            let mut truth = all[..degree].to_vec();
            // Keep conjugate pairs whole: a pair cut in half loses its upper
            // member to a real root.
            if truth.last().is_some_and(|z| z.im > 0.0) {
                *truth.last_mut().unwrap() = c(-7.0, 0.0);
            }
            let found = values(&Poly::from_roots(&truth).coeffs);
            truth.sort_by(|x, y| y.re.total_cmp(&x.re).then(y.im.total_cmp(&x.im)));
            assert!(
                worst_relative_error(&found, &truth) < 1e-12,
                "degree {degree}: {found:?}"
            );
        }
    }

    #[test]
    fn roots_symmetric_about_zero_do_not_stall_the_qr() {
        // Symmetric about 0: a QR iteration without exceptional shifts
        // never converges on λ⁴ + 1 or λ⁸ − 1.
        for degree in [4, 6, 8, 10] {
            for constant in [1.0, -1.0, 1e6] {
                let mut a = vec![0.0; degree + 1];
                a[0] = 1.0;
                a[degree] = constant;
                let p = Poly::new(a);
                let found = values(&p.coeffs);
                let radius = constant.abs().powf(1.0 / degree as f64);
                assert_eq!(found.len(), degree);
                for z in found {
                    assert!((z.norm() - radius).abs() < 1e-13 * radius, "{z}");
                    assert!(p.eval_complex(z).norm() < 1e-14 * constant.abs() * degree as f64);
                }
            }
        }
    }

    #[test]
    fn the_double_shift_qr_alone_converges_on_symmetric_spectra() {
        // λⁿ ± 1: every eigenvalue on the unit circle, symmetric about 0,
        // where a QR without exceptional shifts cycles for ever.
        for degree in 2..=16 {
            for constant in [1.0, -1.0] {
                let mut a = vec![0.0; degree + 1];
                a[0] = 1.0;
                a[degree] = constant;
                let found = companion_eigenvalues(&a)
                    .unwrap_or_else(|| panic!("λ^{degree} + {constant} did not converge"));
                assert_eq!(found.len(), degree);
                for z in &found {
                    // zⁿ = −constant, to rounding.
                    let power = z.powu(degree as u32);
                    assert!(
                        (power + constant).norm() < 1e-13,
                        "λ^{degree} + {constant}: {z}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_double_shift_qr_has_exact_conjugate_pairs_and_real_roots() {
        // Roots −1 … −5 and −0.5 ± 3i, −2 ± 0.1i: degree 9.
        let roots: Vec<Complex<f64>> = (1..=5)
            .map(|k| c(-(k as f64), 0.0))
            .chain([c(-0.5, 3.0), c(-0.5, -3.0), c(-2.0, 0.1), c(-2.0, -0.1)])
            .collect();
        let p = Poly::from_roots(&roots);
        let found = companion_eigenvalues(&p.coeffs).expect("converges");
        let (real, complex): (Vec<Complex<f64>>, Vec<Complex<f64>>) =
            found.iter().partition(|z| z.im == 0.0);
        assert_eq!((real.len(), complex.len()), (5, 4), "{found:?}");
        for z in &complex {
            assert!(found.contains(&z.conj()), "{z} without its exact conjugate");
        }
        for truth in &roots {
            let nearest = found
                .iter()
                .map(|z| (z - truth).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(nearest < 1e-9, "{truth}: {found:?}");
        }
    }

    proptest::proptest! {
        #[test]
        fn the_double_shift_qr_agrees_with_nalgebras_schur(
            coefficients in proptest::collection::vec(-10.0f64..10.0, 5..=16),
            lead in 0.1f64..10.0,
        ) {
            // An independent eigenvalue solver: nalgebra's Schur
            // decomposition (Hessenberg reduction and its own QR), on the
            // same balanced companion matrix.
            let mut a = vec![lead];
            a.extend(coefficients);
            proptest::prop_assume!(*a.last().unwrap() != 0.0);
            let mut companion = companion_matrix(&a);
            balance(&mut companion);
            let theirs = companion.to_dmatrix().try_schur(f64::EPSILON, 3000);
            proptest::prop_assume!(theirs.is_some());
            let theirs: Vec<Complex<f64>> =
                theirs.unwrap().complex_eigenvalues().iter().copied().collect();
            let ours = hessenberg_eigenvalues(companion).expect("converges");
            proptest::prop_assert_eq!(ours.len(), theirs.len());
            // Each of ours near one of theirs, relative to the root size
            // and the separation from the others (a cluster of nearby
            // roots is ill-conditioned for both).
            for z in &ours {
                let mut distances: Vec<f64> = theirs.iter().map(|t| (z - t).norm()).collect();
                distances.sort_by(f64::total_cmp);
                let separation = distances.get(1).copied().unwrap_or(1.0);
                proptest::prop_assume!(separation > 1e-2 * (1.0 + z.norm()));
                proptest::prop_assert!(
                    distances[0] <= 1e-9 * (1.0 + z.norm()),
                    "{z}: ours {ours:?}, theirs {theirs:?}"
                );
            }
        }
    }

    /// Each of `truth` has a found root within `tolerance` of its modulus,
    /// and there are as many found as true.
    fn assert_found(found: &[Complex<f64>], truth: &[Complex<f64>], tolerance: f64) {
        assert_eq!(found.len(), truth.len(), "{found:?}");
        for t in truth {
            let nearest = found
                .iter()
                .map(|z| (z - t).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(nearest <= tolerance * t.norm(), "{t}: {found:?}");
        }
    }

    #[test]
    fn a_fresh_companion_matrix_splits_off_no_false_zero_roots() {
        // Its diagonal is zero below the first row: a deflation test
        // against the whole matrix's norm took the subdiagonal ones for
        // negligible and returned exact zeros (found by review).
        let found = values(&[1.0, 1e16, 1.0, 1.0]);
        assert!(found.iter().all(|z| z.norm() > 0.0), "{found:?}");
        assert_found(
            &found,
            &[c(-5e-17, 1e-8), c(-5e-17, -1e-8), c(-1e16, 0.0)],
            1e-6,
        );
        // A lightly damped octic whose λ⁸ term nearly vanishes: every mode
        // is kept, and the far root found.
        let modes = [
            c(-2e-4, 0.9),
            c(-2e-4, -0.9),
            c(-1e-3, 0.4),
            c(-1e-3, -0.4),
            c(-0.05, 1.7),
            c(-0.05, -1.7),
            c(-0.3, 0.0),
        ];
        let mut a = vec![1e-16];
        a.extend(Poly::from_roots(&modes).coeffs);
        let found = values(&a);
        let mut truth = modes.to_vec();
        truth.push(c(-1e16, 0.0));
        assert_found(&found, &truth, 1e-9);
        // A quartic that Ferrari's method declines.
        let a = [
            -2.935612935492806e-10,
            -506609936585.4261,
            -174.29788060269308,
            -0.04356362091514808,
            -121.57639418840951,
        ];
        let found = values(&a);
        assert!(found.iter().all(|z| z.norm() > 1e-4), "{found:?}");
        let p = Poly::new(a.to_vec());
        for z in found.iter().filter(|z| z.norm() < 1.0) {
            // Backward error: the residual against the terms' size.
            let size: f64 = a
                .iter()
                .enumerate()
                .map(|(k, ak)| ak.abs() * z.norm().powi(4 - k as i32))
                .sum();
            assert!(p.eval_complex(*z).norm() <= 1e-12 * size, "{z}: {found:?}");
        }
    }

    #[test]
    fn coefficients_that_span_beyond_floating_point_keep_their_roots_or_are_refused() {
        // The 2 × 2 formula and the first column of a sweep are scaled, so
        // that 1e200² does not overflow into a false root.
        assert_found(
            &values(&[1.0, 1e200, 1e200]),
            &[c(-1.0, 0.0), c(-1e200, 0.0)],
            1e-12,
        );
        assert_found(
            &values(&[1.0, 1e155, 1.0]),
            &[c(-1e-155, 0.0), c(-1e155, 0.0)],
            1e-12,
        );
        assert_found(
            &values(&[1.0, 1e160, 1.0, 1.0]),
            &[c(-5e-161, 1e-80), c(-5e-161, -1e-80), c(-1e160, 0.0)],
            1e-9,
        );
        // A ratio ak/a0 beyond the largest double: an error at once (the
        // balancing looped for ever on the infinite entries).
        for a in [
            vec![1e-300, 0.0, 1e300],
            vec![1e-200, 1.0, 1e200],
            vec![1e-300, 0.0, 0.0, 0.0, 1e300],
            vec![1e-310, 1.0, 1.0],
            vec![1e-200, 1e200, 1e200, 1e200, 1e200, 1e200],
        ] {
            assert!(
                matches!(
                    try_roots(&a),
                    Err(StabilityError::CoefficientRatioOverflow { .. })
                ),
                "{a:?}"
            );
        }
    }

    #[test]
    fn equal_real_parts_keep_pairs_together() {
        // (λ + 1)(λ² + 2λ + 2)(λ² + 2λ + 5): −1, −1 ± i, −1 ± 2i.
        let p = Poly::new(vec![1.0, 1.0])
            .mul(&Poly::new(vec![1.0, 2.0, 2.0]))
            .mul(&Poly::new(vec![1.0, 2.0, 5.0]));
        let found = values(&p.coeffs);
        // The values, to rounding (all real parts are −1).
        let mut by_imaginary = found.clone();
        by_imaginary.sort_by(|a, b| a.im.total_cmp(&b.im));
        let truth = [
            c(-1.0, -2.0),
            c(-1.0, -1.0),
            c(-1.0, 0.0),
            c(-1.0, 1.0),
            c(-1.0, 2.0),
        ];
        assert!(
            worst_relative_error(&by_imaginary, &truth) < 1e-14,
            "{found:?}"
        );
        // The order: real parts descending (as computed: they may differ
        // in the last bit); the same real part, |Im λ| ascending; each pair
        // adjacent, exact conjugates, the positive member first.
        for (k, pair) in found.windows(2).enumerate() {
            let (a, b) = (pair[0], pair[1]);
            assert!(
                a.re > b.re || a.re == b.re && a.im.abs() <= b.im.abs(),
                "{k}: {found:?}"
            );
        }
        let mut k = 0;
        while k < found.len() {
            if found[k].im == 0.0 {
                k += 1;
            } else {
                assert!(
                    found[k].im > 0.0 && found[k + 1] == found[k].conj(),
                    "{found:?}"
                );
                k += 2;
            }
        }
    }

    #[test]
    fn trailing_zero_coefficients_give_exact_zero_roots() {
        // λ²(λ + 3)
        let found = roots(&[2.0, 6.0, 0.0, 0.0]);
        assert_eq!(found[0].value, c(0.0, 0.0));
        assert_eq!(found[1].value, c(0.0, 0.0));
        assert_eq!(found[0].damping_ratio, 0.0);
        assert!((found[2].value.re + 3.0).abs() < 1e-15);
        assert!(roots(&[5.0]).is_empty());
    }

    #[test]
    fn root_reports_damping_frequency_and_period() {
        let root = Root::new(c(-3.0, 4.0));
        assert_eq!(root.natural_frequency, 5.0);
        assert_eq!(root.damping_ratio, 0.6);
        assert_eq!(root.period, Some(TAU / 4.0));
        let growing = Root::new(c(2.0, 0.0));
        assert_eq!((growing.damping_ratio, growing.period), (-1.0, None));
    }

    #[test]
    fn unsolvable_polynomials_are_errors() {
        assert_eq!(try_roots(&[0.0, 1.0]), Err(StabilityError::LeadingZero));
        assert_eq!(
            try_roots(&[1.0, f64::INFINITY]),
            Err(StabilityError::NotFinite {
                index: 1,
                value: f64::INFINITY
            })
        );
    }

    #[test]
    fn balancing_evens_out_rows_and_columns_without_moving_eigenvalues() {
        let a = [1e-6, 1e-3, 1e2, 1e5, 1e2];
        let plain = companion_matrix(&a);
        let mut balanced = plain.clone();
        balance(&mut balanced);
        let (plain, balanced) = (plain.to_dmatrix(), balanced.to_dmatrix());
        let spread = |m: &DMatrix<f64>| {
            m.abs().max()
                / m.iter()
                    .filter(|v| **v != 0.0)
                    .map(|v| v.abs())
                    .fold(f64::INFINITY, f64::min)
        };
        assert!(spread(&balanced) < 1e-3 * spread(&plain));
        // A diagonal similarity by powers of 2 is exact: same trace, same
        // characteristic polynomial up to rounding in the determinant.
        assert_eq!(balanced.trace(), plain.trace());
        let relative =
            (balanced.determinant() - plain.determinant()).abs() / plain.determinant().abs();
        assert!(relative < 1e-12);
    }

    proptest::proptest! {
        #[test]
        fn ferraris_roots_are_the_companion_matrixs(
            re in proptest::array::uniform4(-3.0f64..0.5),
            im in proptest::array::uniform2(0.0f64..4.0),
            real_pair in proptest::bool::ANY,
            lead in 0.01f64..100.0,
        ) {
            // One complex pair, and a second pair or two real roots.
            let mut roots = vec![c(re[0], im[0]), c(re[0], -im[0])];
            if real_pair {
                roots.extend([c(re[1], 0.0), c(re[2], 0.0)]);
            } else {
                roots.extend([c(re[3], im[1]), c(re[3], -im[1])]);
            }
            let p = Poly::from_roots(&roots).scale(lead);
            let by_ferrari = ferrari(&p);
            let by_eigenvalues = eigenvalues(&p).expect("eigenvalues");
            proptest::prop_assume!(by_ferrari.is_some());
            let sorted = |mut v: Vec<Complex<f64>>| {
                v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
                v
            };
            let (f, e) = (sorted(by_ferrari.unwrap()), sorted(by_eigenvalues));
            for (x, y) in f.iter().zip(&e) {
                proptest::prop_assert!((x - y).norm() <= 1e-6 * (1.0 + y.norm()), "{f:?} vs {e:?}");
            }
        }
    }

    #[test]
    fn ferrari_declines_what_is_not_a_quartic() {
        assert!(ferrari(&Poly::new(vec![1.0, 2.0, 3.0])).is_none());
    }
}
