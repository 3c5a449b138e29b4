//! The wheel spins that meet a lateral Hurwitz margin, found exactly.
//!
//! At fixed inertias, flight condition and cable, every coefficient of the
//! lateral quartic (seed Eq. 4) is affine in `s = H²/A'`:
//! `ai(s) = bi + di s` with `d0 = d1 = 0`, `d2 = m`, `d3 = −Yv`, `d4 = −X0/a`
//! ([`model::quartic::lateral_quartic_split`]). The quantity `a1a2 − a0a3`
//! does not depend on `s` at all, because `d2/d3 = a0/a1 = −m/Yv`; so
//! `Δ3 = a3(a1a2 − a0a3) − a1²a4` is affine in `s`, and
//! `η ≥ c ⇔ g(s) = Δ3(s) − c a1 a2(s) a3(s) ≥ 0` is a quadratic inequality
//! whose leading coefficient `−c a1 m (−Yv)` is negative for `c > 0`.
//! The spins that meet the margin at one point of the envelope therefore
//! form one interval of `s`, given in closed form; over the envelope they
//! are the intersection of those intervals — `η` rises with spin, peaks
//! and falls back to 0 (DESIGN §2), and a wheel can spin too fast.

use model::quartic::lateral_quartic_split;
use model::{FlightCondition, MassProperties};

/// The values of `s = H²/A'` at which the lateral margin is at least `c`
/// at one envelope point: `[lo, hi]`, empty when `lo > hi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpinInterval {
    /// Smallest `s` that meets the margin (0 when no spin is needed).
    pub lo: f64,
    /// Largest `s` that meets it (`∞` when unbounded).
    pub hi: f64,
}

impl SpinInterval {
    /// No spin meets the margin.
    pub const EMPTY: SpinInterval = SpinInterval {
        lo: f64::INFINITY,
        hi: f64::NEG_INFINITY,
    };

    /// Whether no spin meets the margin.
    pub fn is_empty(&self) -> bool {
        self.lo.is_nan() || self.hi.is_nan() || self.lo > self.hi
    }
}

/// The interval of `s = H²/A'` meeting `η_lat ≥ c` at one point of the
/// envelope, for the inertias in `mass` (its `h` is ignored).
///
/// # Panics
/// If `c < 0`: below zero the margin's superlevel set is not one interval.
#[track_caller]
pub fn lateral_spin_interval(
    mass: &MassProperties,
    flight: &FlightCondition,
    cable_length: f64,
    c: f64,
) -> SpinInterval {
    assert!(c >= 0.0, "a margin requirement is at least 0, not {c}");
    let (b, d) = lateral_quartic_split(mass, flight, cable_length);
    let (a0, a1) = (b[0], b[1]);
    // A side force that does not oppose sideslip (CYβ ≥ 0) makes a1 ≤ 0:
    // no spin can help.
    if !(a0 > 0.0 && a1 > 0.0 && d[2] > 0.0 && d[3] > 0.0 && d[4] > 0.0) {
        return SpinInterval::EMPTY;
    }
    // Every ai(s) must be positive; with di > 0 each is a lower bound on s.
    let positive_from = (2..5).map(|i| -b[i] / d[i]).fold(0.0_f64, f64::max);

    let p0 = a1 * b[2] - a0 * b[3]; // a1a2 − a0a3, independent of s
    let qa = -c * a1 * d[2] * d[3];
    let qb = d[3] * p0 - a1 * a1 * d[4] - c * a1 * (b[2] * d[3] + d[2] * b[3]);
    let qc = b[3] * p0 - a1 * a1 * b[4] - c * a1 * b[2] * b[3];

    let (root_lo, root_hi) = if qa == 0.0 {
        // c = 0: g is affine.
        if qb > 0.0 {
            (-qc / qb, f64::INFINITY)
        } else if qb < 0.0 {
            (f64::NEG_INFINITY, -qc / qb)
        } else if qc >= 0.0 {
            (f64::NEG_INFINITY, f64::INFINITY)
        } else {
            return SpinInterval::EMPTY;
        }
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            return SpinInterval::EMPTY;
        }
        // The form that avoids cancellation between −qb and √disc.
        let q = -0.5 * (qb + qb.signum() * disc.sqrt());
        if q == 0.0 {
            // qb = 0 and disc = 0: a double root at 0.
            (0.0, 0.0)
        } else {
            let (r1, r2) = (q / qa, qc / q);
            (r1.min(r2), r1.max(r2))
        }
    };
    // Where a coefficient's positivity decides, the end is open (that
    // coefficient is 0 there: with Cnβ < 0, a4 = 0 is a root at λ = 0), so
    // step just inside it.
    let lo = if root_lo > positive_from {
        root_lo
    } else if positive_from > 0.0 {
        positive_from * (1.0 + 1e-12)
    } else {
        positive_from
    };
    if lo > root_hi {
        return SpinInterval::EMPTY;
    }
    SpinInterval { lo, hi: root_hi }
}

#[cfg(test)]
mod tests {
    use super::*;
    use model::{SlungLoad, Wheel, WheelShape};
    use stability::quartic_eta;

    fn container() -> SlungLoad {
        SlungLoad::seed_container()
    }

    /// A 500 lbf, 3 ft disk at rest (its spin is what the tests vary).
    fn disk_of_500_lbf() -> Wheel {
        Wheel {
            shape: WheelShape::Disk,
            fraction: 0.05,
            radius: 3.0,
            spin: 0.0,
        }
    }

    /// η at `s`, through the model's own quartic rather than the split.
    fn eta_at(system: &SlungLoad, wheel: Wheel, delta: f64, l: f64, s: f64) -> f64 {
        let mut mass = system.mass(&wheel);
        mass.h = (s * mass.a_roll).sqrt();
        quartic_eta(&model::lateral_quartic(&mass, &system.flight(delta), l))
    }

    #[test]
    fn interval_ends_meet_the_margin_exactly_and_the_inside_exceeds_it() {
        let system = container();
        let wheel = disk_of_500_lbf();
        let mass = system.mass(&wheel);
        for &(delta, l, c) in &[(0.03, 60.0, 0.01), (0.1, 40.0, 0.05), (0.05, 40.0, 0.02)] {
            let iv = lateral_spin_interval(&mass, &system.flight(delta), l, c);
            assert!(
                !iv.is_empty() && iv.lo > 0.0 && iv.hi.is_finite(),
                "{iv:?} at δ {delta}, l {l}, c {c}"
            );
            for s in [iv.lo, iv.hi] {
                let eta = eta_at(&system, wheel, delta, l, s);
                assert!((eta - c).abs() < 1e-9, "η({s}) = {eta}, wanted {c}");
            }
            let mid = (iv.lo * iv.hi).sqrt();
            assert!(eta_at(&system, wheel, delta, l, mid) > c);
            assert!(eta_at(&system, wheel, delta, l, 0.9 * iv.lo) < c);
            assert!(eta_at(&system, wheel, delta, l, 1.1 * iv.hi) < c);
        }
    }

    #[test]
    fn no_spin_is_needed_where_the_box_alone_meets_the_margin() {
        let system = container();
        let wheel = disk_of_500_lbf();
        let mass = system.mass(&wheel);
        let iv = lateral_spin_interval(&mass, &system.flight(0.1), 150.0, 0.05);
        assert_eq!(iv.lo, 0.0);
        assert!(eta_at(&system, wheel, 0.1, 150.0, 0.0) >= 0.05);
        assert!((eta_at(&system, wheel, 0.1, 150.0, iv.hi) - 0.05).abs() < 1e-9);
    }

    #[test]
    fn a_margin_above_the_peak_has_no_spin() {
        let system = container();
        let mass = system.mass(&disk_of_500_lbf());
        let iv = lateral_spin_interval(&mass, &system.flight(0.03), 60.0, 0.9);
        assert!(iv.is_empty());
    }
}
