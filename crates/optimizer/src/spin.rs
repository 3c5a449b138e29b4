//! The wheel spins that meet a lateral requirement at one flight
//! condition, found exactly rather than searched.
//!
//! At fixed inertias, flight condition and cable, every coefficient of the
//! lateral quartic (Eq. 4) is affine in the gyroscopic stiffness
//! `s = H²/A'`: `a2`, `a3` and `a4` grow with it, `a0` and `a1` do not. Each
//! condition of a requirement ([`crate::requirement::Region`]) is then a
//! polynomial in `s`: of degree 2 for the Hurwitz margin and the decay
//! rate, 5 for the damping sector. Expanding the conditions once in `s`
//! ([`stability::SpinPoly`]) and taking their real roots gives the spins
//! that meet the requirement as a finite union of intervals.
//!
//! For the Hurwitz margin the quantity `a1a2 − a0a3` does not depend on `s`
//! (`d a2/ds : d a3/ds = a0 : a1`), so `Δ3` is affine in `s` and
//! `Δ3 − c a1 a2 a3` is a concave quadratic for `c > 0`: one interval — `η`
//! rises with spin, peaks and falls back to 0 as the nutation mode loses
//! its damping, and a wheel can spin too fast.

use model::FlightCondition;
use model::family::{self, Inertias};
use stability::{Poly, Ring, SpinPoly};

use crate::requirement::Region;

/// A finite union of closed intervals of `s ≥ 0`, disjoint and increasing.
#[derive(Debug, Clone, PartialEq)]
pub struct SpinSet {
    /// The intervals `[lo, hi]`; `hi` may be `∞`.
    pub intervals: Vec<(f64, f64)>,
}

impl SpinSet {
    /// Every `s ≥ 0`.
    pub fn all() -> Self {
        SpinSet {
            intervals: vec![(0.0, f64::INFINITY)],
        }
    }

    /// No spin at all.
    pub fn empty() -> Self {
        SpinSet {
            intervals: Vec::new(),
        }
    }

    /// `[0, hi]`.
    pub fn up_to(hi: f64) -> Self {
        if hi >= 0.0 {
            SpinSet {
                intervals: vec![(0.0, hi)],
            }
        } else {
            SpinSet::empty()
        }
    }

    /// Whether no spin is in the set.
    pub fn is_empty(&self) -> bool {
        self.intervals.is_empty()
    }

    /// The smallest member.
    pub fn min(&self) -> Option<f64> {
        self.intervals.first().map(|iv| iv.0)
    }

    /// The interval holding `s`, if any.
    pub fn interval_of(&self, s: f64) -> Option<(f64, f64)> {
        self.intervals
            .iter()
            .copied()
            .find(|&(lo, hi)| lo <= s && s <= hi)
    }

    /// The spins in both sets.
    pub fn intersect(&self, other: &SpinSet) -> SpinSet {
        let mut out = Vec::new();
        let (mut i, mut j) = (0, 0);
        while i < self.intervals.len() && j < other.intervals.len() {
            let (a, b) = (self.intervals[i], other.intervals[j]);
            let (lo, hi) = (a.0.max(b.0), a.1.min(b.1));
            if lo <= hi {
                out.push((lo, hi));
            }
            if a.1 < b.1 {
                i += 1;
            } else {
                j += 1;
            }
        }
        SpinSet { intervals: out }
    }
}

/// The spins `s ≥ 0` at which the lateral quartic of `inertias` at this
/// flight condition and inverse cable length `u` meets `region`.
pub fn feasible_spins(
    inertias: &Inertias<f64>,
    flight: &FlightCondition,
    u: f64,
    region: &Region,
) -> SpinSet {
    match region {
        Region::Hurwitz { .. } | Region::Decay { .. } => {
            spins_meeting::<3>(inertias, flight, u, region, false)
        }
        // The sector's conditions also hold where the roots are outside
        // the sector without touching its edge; each candidate interval
        // is classified by one member.
        Region::Sector { .. } => spins_meeting::<6>(inertias, flight, u, region, true),
    }
}

fn spins_meeting<const N: usize>(
    inertias: &Inertias<f64>,
    flight: &FlightCondition,
    u: f64,
    region: &Region,
    classify: bool,
) -> SpinSet {
    let lift = |x: f64| SpinPoly::<N>::affine(x, 0.0);
    let q = family::lateral(
        &inertias.map(lift),
        &flight.map(lift),
        lift(u),
        SpinPoly::affine(0.0, 1.0),
    );
    let mut set = SpinSet::all();
    for condition in region.conditions(&q).as_slice() {
        set = set.intersect(&positive_part(&condition.value, condition.strict));
        if set.is_empty() {
            return set;
        }
    }
    if classify {
        let quartic_at = |s: f64| family::lateral(inertias, flight, u, s);
        set.intervals.retain(|&(lo, hi)| {
            let inside = if hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                2.0 * lo + 1.0
            };
            region.contains(&quartic_at(inside))
        });
    }
    set
}

/// `{s ≥ 0 : p(s) > 0}` (or `≥ 0`), from the real roots of `p`.
fn positive_part<const N: usize>(p: &SpinPoly<N>, strict: bool) -> SpinSet {
    let holds = |s: f64| {
        let v = p.eval(s);
        if strict { v > 0.0 } else { v >= 0.0 }
    };
    let mut cuts: Vec<f64> = real_roots(p).into_iter().filter(|&r| r > 0.0).collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let mut intervals: Vec<(f64, f64)> = Vec::new();
    let mut from = 0.0;
    for end in cuts.iter().copied().chain([f64::INFINITY]) {
        let inside = if end.is_finite() {
            0.5 * (from + end)
        } else {
            2.0 * from + 1.0
        };
        if holds(inside) {
            match intervals.last_mut() {
                Some(last) if last.1 == from => last.1 = end,
                _ => intervals.push((from, end)),
            }
        }
        from = end;
    }
    // A root at 0 with the condition holding just above it: s = 0 itself
    // belongs only where the condition holds there.
    if let Some(first) = intervals.first_mut()
        && first.0 == 0.0
        && !holds(0.0)
    {
        first.0 = f64::MIN_POSITIVE;
    }
    SpinSet { intervals }
}

/// The real roots of `p` (with repetition possible), by the stable
/// quadratic formula up to degree 2 and from the companion matrix above.
fn real_roots<const N: usize>(p: &SpinPoly<N>) -> Vec<f64> {
    let c = &p.coeffs;
    match p.degree() {
        0 => Vec::new(),
        1 => vec![-c[0] / c[1]],
        2 => {
            let (a, b, k) = (c[2], c[1], c[0]);
            let disc = b * b - 4.0 * a * k;
            if disc < 0.0 {
                return Vec::new();
            }
            let q = -0.5 * (b + b.signum() * disc.sqrt());
            if q == 0.0 {
                return vec![0.0];
            }
            vec![q / a, k / q]
        }
        _ => {
            let coeffs = p.highest_first();
            let Ok(roots) = stability::try_roots(&coeffs) else {
                return Vec::new();
            };
            let poly = Poly::new(coeffs);
            let slope = poly.derivative();
            roots
                .iter()
                .filter(|r| r.value.im.abs() <= 1e-7 * r.value.norm().max(1e-300))
                .map(|r| {
                    // Newton on the real polynomial sharpens the real part.
                    let mut x = r.value.re;
                    for _ in 0..3 {
                        let d = slope.eval(x);
                        if d == 0.0 {
                            break;
                        }
                        x -= poly.eval(x) / d;
                    }
                    x
                })
                .collect()
        }
    }
}

/// Lifts a number into the ring of spin polynomials (for callers that
/// build conditions themselves).
pub fn constant<const N: usize>(x: f64) -> SpinPoly<N> {
    SpinPoly::from_f64(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::requirement::{Kind, Requirement};
    use model::{Scales, SlungLoad, WheelShape};

    fn setup(delta: f64, l: f64) -> (Inertias<f64>, FlightCondition, f64, Scales) {
        let system = SlungLoad::seed_container();
        let scales = Scales::natural(&system);
        let aero = model::AeroConstants::new(&system, &scales);
        let inertias = family::inertias(&system, WheelShape::Disk, 0.05, 3.0, &scales);
        (
            inertias,
            FlightCondition::new(&aero, delta),
            scales.length / l,
            scales,
        )
    }

    /// Whether the requirement holds at `s`, from the roots or margins of
    /// the quartic itself.
    fn holds(
        inertias: &Inertias<f64>,
        f: &FlightCondition,
        u: f64,
        region: &Region,
        s: f64,
    ) -> bool {
        let q = family::lateral(inertias, f, u, s);
        match *region {
            Region::Hurwitz { eta } => {
                q.a.iter().all(|&a| a > 0.0) && stability::quartic_eta(&q.a) >= eta
            }
            Region::Decay { sigma } => stability::decay_rate(&q.a) >= sigma,
            Region::Sector { zeta } => stability::min_damping(&q.a) >= zeta,
        }
    }

    #[test]
    fn every_kind_matches_its_root_based_verdict_on_a_fine_scan_of_spins() {
        for (delta, l) in [(0.03, 60.0), (0.1, 40.0), (0.06, 150.0)] {
            let (inertias, f, u, scales) = setup(delta, l);
            for (kind, value) in [
                (Kind::Hurwitz, 0.01),
                (Kind::Hurwitz, 0.0),
                (Kind::DecayRate, 0.002),
                (Kind::HalfTime, 400.0),
                (Kind::Damping, 0.002),
            ] {
                let region = Requirement { kind, value }.region(&scales);
                let set = feasible_spins(&inertias, &f, u, &region);
                // Away from the set's ends (where rounding may decide),
                // membership must agree with the direct verdict.
                let top = set
                    .intervals
                    .iter()
                    .map(|iv| if iv.1.is_finite() { iv.1 } else { iv.0 })
                    .fold(1.0_f64, f64::max)
                    * 3.0;
                for k in 0..=600 {
                    let s = top * k as f64 / 600.0;
                    let near_end = set.intervals.iter().any(|&(lo, hi)| {
                        (s - lo).abs() <= 1e-6 * top || (s - hi).abs() <= 1e-6 * top
                    });
                    if near_end {
                        continue;
                    }
                    let inside = set.interval_of(s).is_some();
                    assert_eq!(
                        inside,
                        holds(&inertias, &f, u, &region, s),
                        "{kind} {value} at δ {delta}, l {l}, s {s}: set {set:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_hurwitz_window_is_one_interval_whose_ends_meet_the_margin() {
        let (inertias, f, u, scales) = setup(0.03, 60.0);
        let region = Requirement {
            kind: Kind::Hurwitz,
            value: 0.01,
        }
        .region(&scales);
        let set = feasible_spins(&inertias, &f, u, &region);
        assert_eq!(set.intervals.len(), 1, "{set:?}");
        let (lo, hi) = set.intervals[0];
        assert!(lo > 0.0 && hi.is_finite());
        for s in [lo, hi] {
            let eta = stability::quartic_eta(&family::lateral(&inertias, &f, u, s).a);
            assert!((eta - 0.01).abs() < 1e-9, "η({s}) = {eta}");
        }
    }

    #[test]
    fn sets_intersect_interval_by_interval() {
        let a = SpinSet {
            intervals: vec![(0.0, 1.0), (2.0, 5.0)],
        };
        let b = SpinSet {
            intervals: vec![(0.5, 3.0), (4.0, f64::INFINITY)],
        };
        assert_eq!(
            a.intersect(&b).intervals,
            vec![(0.5, 1.0), (2.0, 3.0), (4.0, 5.0)]
        );
        assert!(a.intersect(&SpinSet::empty()).is_empty());
        assert_eq!(SpinSet::up_to(2.0).intersect(&a).min(), Some(0.0));
    }
}
