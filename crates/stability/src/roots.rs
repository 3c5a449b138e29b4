//! Roots of a real polynomial, from the eigenvalues of its companion matrix.
//!
//! nalgebra's QR iteration neither balances nor refines, so a polynomial
//! whose coefficients span many decades would lose its small roots. Two
//! steps make up for it: a Parlett–Reinsch balancing (a diagonal similarity
//! by powers of 2, so it is exact) before the eigen solve, and a few Newton
//! steps on the polynomial itself after it.

use std::f64::consts::TAU;

use nalgebra::{Complex, DMatrix};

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
    let reduced = Poly::new(a[..nonzero_len].to_vec());
    let eigenvalues = eigenvalues(&reduced).ok_or(StabilityError::NoConvergence {
        degree: a.len() - 1,
    })?;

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

/// Shifts of the polynomial tried in turn, as fractions of its root scale.
/// nalgebra's QR has no exceptional shifts and stalls when the roots are
/// symmetric about 0 (λ⁴ − 1, λ⁶ + 1, …); moving them off-centre breaks
/// the symmetry, and the Newton polish on the unshifted polynomial then
/// removes the rounding the shift added.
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
        let shifted = companion_eigenvalues(&p.shift(sigma).coeffs)?;
        Some(shifted.into_iter().map(|z| z - sigma).collect())
    })
}

/// Eigenvalues of the balanced companion matrix of `a` (degree ≥ 1,
/// `a0 ≠ 0`), or `None` if the QR iteration fails.
fn companion_eigenvalues(a: &[f64]) -> Option<Vec<Complex<f64>>> {
    let n = a.len() - 1;
    let mut companion = companion_matrix(a);
    balance(&mut companion);
    // LAPACK's budget: 30 QR sweeps per eigenvalue.
    let schur = companion.try_schur(f64::EPSILON, 30 * n.max(10))?;
    let eigenvalues: Vec<_> = schur.complex_eigenvalues().iter().copied().collect();
    eigenvalues
        .iter()
        .all(|z| z.re.is_finite() && z.im.is_finite())
        .then_some(eigenvalues)
}

/// The companion matrix of `a0 λⁿ + … + an`: first row `−a1/a0 … −an/a0`,
/// ones on the subdiagonal. Its characteristic polynomial is `p/a0`.
fn companion_matrix(a: &[f64]) -> DMatrix<f64> {
    let n = a.len() - 1;
    DMatrix::from_fn(n, n, |i, j| match i {
        0 => -a[j + 1] / a[0],
        _ if i == j + 1 => 1.0,
        _ => 0.0,
    })
}

/// Parlett–Reinsch balancing: a diagonal similarity `D⁻¹ M D`, with `D` made
/// of powers of 2, that brings each row's and column's off-diagonal norms
/// close. It changes no eigenvalue and, being exact in binary, adds no
/// rounding error, but it lets QR resolve roots of very different sizes.
fn balance(m: &mut DMatrix<f64>) {
    const RADIX: f64 = 2.0;
    // Rescale only when it cuts the row + column norm by at least 5 %, so
    // the sweeps stop.
    const WORTHWHILE: f64 = 0.95;
    let n = m.nrows();
    let mut converged = false;
    while !converged {
        converged = true;
        for i in 0..n {
            let off_diagonal = |v: f64, k: usize| if k == i { 0.0 } else { v.abs() };
            let column: f64 = m.column(i).iter().enumerate().map(|(k, &v)| off_diagonal(v, k)).sum();
            let row: f64 = m.row(i).iter().enumerate().map(|(k, &v)| off_diagonal(v, k)).sum();
            if column == 0.0 || row == 0.0 {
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
                m.row_mut(i).scale_mut(1.0 / f);
                m.column_mut(i).scale_mut(f);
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
        if value.norm() == 0.0 || derivative.norm() == 0.0 {
            break;
        }
        let candidate = z - value / derivative;
        let candidate_value = p.eval_complex(candidate);
        if !(candidate_value.norm() < value.norm()) {
            break;
        }
        z = candidate;
        value = candidate_value;
    }
    z
}
