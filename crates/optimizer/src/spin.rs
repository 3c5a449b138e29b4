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
use stability::SpinPoly;

use crate::requirement::Region;

/// Most intervals a [`SpinSet`] holds. A Hurwitz or decay-rate condition
/// gives at most two, a damping condition (degree 5) three, and their
/// intersections rarely more. Beyond this many the highest spins are
/// dropped, which can only cost a design, never admit a wrong one.
pub const MAX_INTERVALS: usize = 8;

/// A finite union of closed intervals of `s ≥ 0`, disjoint and increasing,
/// stored inline (the solver builds millions of them).
#[derive(Clone, Copy, PartialEq)]
pub struct SpinSet {
    ends: [(f64, f64); MAX_INTERVALS],
    len: usize,
}

impl std::fmt::Debug for SpinSet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.intervals()).finish()
    }
}

impl SpinSet {
    /// Every `s ≥ 0`.
    pub fn all() -> Self {
        SpinSet::up_to(f64::INFINITY)
    }

    /// No spin at all.
    pub fn empty() -> Self {
        SpinSet {
            ends: [(0.0, 0.0); MAX_INTERVALS],
            len: 0,
        }
    }

    /// `[0, hi]`.
    pub fn up_to(hi: f64) -> Self {
        let mut set = SpinSet::empty();
        if hi >= 0.0 {
            set.push(0.0, hi);
        }
        set
    }

    /// The union of `intervals`, given disjoint and increasing; beyond
    /// [`MAX_INTERVALS`] the highest are dropped.
    pub fn from_intervals(intervals: impl IntoIterator<Item = (f64, f64)>) -> Self {
        let mut set = SpinSet::empty();
        for (lo, hi) in intervals {
            set.push(lo, hi);
        }
        set
    }

    /// The intervals `[lo, hi]`; `hi` may be `∞`.
    pub fn intervals(&self) -> &[(f64, f64)] {
        &self.ends[..self.len]
    }

    /// Appends `[lo, hi]` above the others, merging it with the last when
    /// they touch.
    fn push(&mut self, lo: f64, hi: f64) {
        match self.len.checked_sub(1).map(|k| &mut self.ends[k]) {
            Some(last) if last.1 >= lo => last.1 = last.1.max(hi),
            _ if self.len < MAX_INTERVALS => {
                self.ends[self.len] = (lo, hi);
                self.len += 1;
            }
            _ => {}
        }
    }

    /// Whether no spin is in the set.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The smallest member.
    pub fn min(&self) -> Option<f64> {
        self.intervals().first().map(|iv| iv.0)
    }

    /// The interval holding `s`, if any.
    pub fn interval_of(&self, s: f64) -> Option<(f64, f64)> {
        self.intervals()
            .iter()
            .copied()
            .find(|&(lo, hi)| lo <= s && s <= hi)
    }

    /// The spins in both sets.
    pub fn intersect(&self, other: &SpinSet) -> SpinSet {
        let mut out = *self;
        out.intersect_with(other);
        out
    }

    /// Keeps only the spins also in `other`.
    pub fn intersect_with(&mut self, other: &SpinSet) {
        // The common case in the solver's loops, one interval each, is
        // done in place: these sets are built millions of times.
        if self.len == 1 && other.len == 1 {
            let (x, y) = (self.ends[0], other.ends[0]);
            let (lo, hi) = (x.0.max(y.0), x.1.min(y.1));
            if lo <= hi {
                self.ends[0] = (lo, hi);
            } else {
                self.len = 0;
            }
            return;
        }
        *self = self.merged_with(other);
    }

    fn merged_with(&self, other: &SpinSet) -> SpinSet {
        let mut out = SpinSet::empty();
        let (a, b) = (self.intervals(), other.intervals());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            let (x, y) = (a[i], b[j]);
            let (lo, hi) = (x.0.max(y.0), x.1.min(y.1));
            if lo <= hi {
                out.push(lo, hi);
            }
            if x.1 < y.1 {
                i += 1;
            } else {
                j += 1;
            }
        }
        out
    }

    /// Keeps the intervals for which `keep` holds.
    fn retain(&mut self, mut keep: impl FnMut(&(f64, f64)) -> bool) {
        let mut kept = SpinSet::empty();
        for iv in self.intervals() {
            if keep(iv) {
                kept.ends[kept.len] = *iv;
                kept.len += 1;
            }
        }
        *self = kept;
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
        let p = &condition.value;
        // Conditions that do not depend on spin (`a0`, `a1`) hold for all
        // spins or none: no roots to take.
        if p.degree() == 0 {
            let v = p.coeffs[0];
            let holds = if condition.strict { v > 0.0 } else { v >= 0.0 };
            if !holds {
                return SpinSet::empty();
            }
            continue;
        }
        set.intersect_with(&positive_part(p, condition.strict));
        if set.is_empty() {
            return set;
        }
    }
    if classify {
        let quartic_at = |s: f64| family::lateral(inertias, flight, u, s);
        set.retain(|&(lo, hi)| {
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
    let (mut cuts, count) = real_roots(p);
    let cuts = &mut cuts[..count];
    cuts.sort_by(f64::total_cmp);
    let mut set = SpinSet::empty();
    let mut from = 0.0;
    for end in cuts
        .iter()
        .copied()
        .filter(|&r| r > 0.0)
        .chain([f64::INFINITY])
    {
        if end <= from {
            continue;
        }
        let inside = if end.is_finite() {
            0.5 * (from + end)
        } else {
            2.0 * from + 1.0
        };
        if holds(inside) {
            set.push(from, end);
        }
        from = end;
    }
    // A root at 0 with the condition holding just above it: s = 0 itself
    // belongs only where the condition holds there.
    if set.len > 0 && set.ends[0].0 == 0.0 && !holds(0.0) {
        set.ends[0].0 = f64::MIN_POSITIVE;
    }
    set
}

/// The real roots of `p` that are `≥ 0` (and some negative ones for degree
/// ≤ 2), at most `N − 1`: by the stable quadratic formula up to degree 2,
/// and above it by isolation between the roots of the derivative.
fn real_roots<const N: usize>(p: &SpinPoly<N>) -> ([f64; N], usize) {
    let mut out = [0.0; N];
    let c = &p.coeffs;
    let count = match p.degree() {
        0 => 0,
        1 => {
            out[0] = -c[0] / c[1];
            1
        }
        2 => {
            let (a, b, k) = (c[2], c[1], c[0]);
            let disc = b * b - 4.0 * a * k;
            if disc < 0.0 {
                0
            } else {
                let q = -0.5 * (b + b.signum() * disc.sqrt());
                if q == 0.0 {
                    1
                } else {
                    out[0] = q / a;
                    out[1] = k / q;
                    2
                }
            }
        }
        degree => {
            // Every root lies within Fujiwara's bound,
            // 2 max(|c_{d−k}/c_d|^{1/k}, the last term halved): unlike
            // Cauchy's 1 + max |c_k/c_d| it scales with the roots, and a
            // bracket ending far beyond the largest root costs Newton's
            // iteration a step for each halving of the distance.
            let lead = c[degree].abs();
            let bound = 2.0
                * (1..=degree).fold(0.0_f64, |m, k| {
                    let ratio = c[degree - k].abs() / lead;
                    let ratio = if k == degree { 0.5 * ratio } else { ratio };
                    m.max(ratio.powf(1.0 / k as f64))
                });
            // Rounding in the powers: a little beyond, never short of it.
            let bound = bound * (1.0 + 1e-12) + f64::MIN_POSITIVE;
            let mut coeffs = [0.0; MAX_DEGREE + 1];
            coeffs[..=degree].copy_from_slice(&c[..=degree]);
            let mut roots = [0.0; MAX_DEGREE];
            let n = roots_between(&coeffs[..=degree], 0.0, bound, &mut roots);
            out[..n].copy_from_slice(&roots[..n]);
            n
        }
    };
    (out, count)
}

/// Highest degree [`roots_between`] handles (the damping conditions are of
/// degree 5).
const MAX_DEGREE: usize = 7;

/// Horner's rule, coefficients lowest power first.
fn horner(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * x + k)
}

/// The roots of `c` (lowest power first, nonzero leading coefficient) in
/// `[lo, hi]`, increasing, into `out`; their count. Between consecutive
/// roots of the derivative (found the same way) `c` is monotone, so each
/// such piece holds at most one root, found by a safeguarded Newton
/// iteration on its bracket. A root of even multiplicity, where `c` touches
/// zero without changing sign, is not reported: it splits no interval of
/// positive values.
fn roots_between(c: &[f64], lo: f64, hi: f64, out: &mut [f64; MAX_DEGREE]) -> usize {
    let degree = c.len() - 1;
    if degree == 0 {
        return 0;
    }
    if degree == 1 {
        let x = -c[0] / c[1];
        return if (lo..=hi).contains(&x) {
            out[0] = x;
            1
        } else {
            0
        };
    }
    let mut slope = [0.0; MAX_DEGREE];
    for (k, d) in slope[..degree].iter_mut().enumerate() {
        *d = (k + 1) as f64 * c[k + 1];
    }
    let slope = &slope[..degree];
    let mut ends = [0.0; MAX_DEGREE + 1];
    let mut cuts = [0.0; MAX_DEGREE];
    let inner = roots_between(slope, lo, hi, &mut cuts);
    ends[0] = lo;
    ends[1..=inner].copy_from_slice(&cuts[..inner]);
    ends[inner + 1] = hi;
    let mut count = 0;
    for piece in ends[..inner + 2].windows(2) {
        let (a, b) = (piece[0], piece[1]);
        let (fa, fb) = (horner(c, a), horner(c, b));
        let root = if fa == 0.0 {
            Some(a)
        } else if fb == 0.0 && b == hi {
            Some(b)
        } else if (fa < 0.0) != (fb < 0.0) && fb != 0.0 {
            Some(bracketed_root(c, slope, a, b, fa))
        } else {
            None
        };
        if let Some(x) = root
            && (count == 0 || x > out[count - 1])
        {
            out[count] = x;
            count += 1;
        }
    }
    count
}

/// The root of `c` in `[a, b]`, where `c` changes sign once (`c(a) = fa`):
/// Newton steps, replaced by bisection whenever they leave the bracket.
fn bracketed_root(c: &[f64], slope: &[f64], mut a: f64, mut b: f64, fa: f64) -> f64 {
    let rising = fa < 0.0;
    let mut x = 0.5 * (a + b);
    for _ in 0..200 {
        let fx = horner(c, x);
        if fx == 0.0 {
            return x;
        }
        if (fx < 0.0) == rising {
            a = x;
        } else {
            b = x;
        }
        if b - a <= 4.0 * f64::EPSILON * x.abs().max(f64::MIN_POSITIVE) {
            break;
        }
        let d = horner(slope, x);
        let newton = x - fx / d;
        // Newton converges from one side of a root, so the bracket need
        // not shrink to rounding: a step within rounding of x ends it
        // (without this the far end was bisected down, ~40 more steps).
        if (newton - x).abs() <= 4.0 * f64::EPSILON * x.abs().max(f64::MIN_POSITIVE) {
            return x;
        }
        x = if newton > a && newton < b {
            newton
        } else {
            0.5 * (a + b)
        };
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::requirement::{Kind, Requirement};
    use model::{Scales, SlungLoad, WheelShape};

    proptest::proptest! {
        /// The real roots of a polynomial built from its roots (spread
        /// over five decades, as spin boundaries are, with a leading
        /// coefficient of any size and sign) are each found to 1e-9
        /// relative (the rounded coefficients' own roots are no closer
        /// for roots that far apart), and no others: Newton's iteration
        /// ends on a step within rounding however far the bracket's other
        /// end.
        #[test]
        fn every_real_root_is_found_to_full_precision(
            exponents in proptest::collection::vec(-4.0..1.0_f64, 1..=5),
            lead in -20.0..20.0_f64,
            negative in proptest::bool::ANY,
        ) {
            let mut roots: Vec<f64> = exponents.iter().map(|e| 10f64.powf(*e)).collect();
            roots.sort_by(f64::total_cmp);
            // Distinct roots: a double root splits no interval and is not
            // reported.
            proptest::prop_assume!(roots.windows(2).all(|w| w[1] > w[0] * (1.0 + 1e-3)));
            let scale = if negative { -(10f64.powf(lead)) } else { 10f64.powf(lead) };
            // Coefficients lowest power first of scale · Π (s − r).
            let mut c = vec![scale];
            for &r in &roots {
                let mut next = vec![0.0; c.len() + 1];
                for (k, &x) in c.iter().enumerate() {
                    next[k + 1] += x;
                    next[k] -= r * x;
                }
                c = next;
            }
            let mut out = [0.0; MAX_DEGREE];
            let count = roots_between(&c, 0.0, 100.0, &mut out);
            proptest::prop_assert_eq!(count, roots.len(), "{:?} from {:?}", &out[..count], roots);
            for (found, &r) in out[..count].iter().zip(&roots) {
                proptest::prop_assert!(
                    (found - r).abs() <= 1e-9 * r,
                    "{found} for the root {r} of {c:?}"
                );
            }
            // The same through the bound on every root's size, above
            // degree 2 (below it the closed forms answer).
            if roots.len() > 2 {
                let mut coeffs = [0.0; 6];
                coeffs[..c.len()].copy_from_slice(&c);
                let (found, count) = real_roots(&SpinPoly::<6> { coeffs });
                let mut found = found[..count].to_vec();
                found.sort_by(f64::total_cmp);
                proptest::prop_assert_eq!(found.len(), roots.len(), "{:?} from {:?}", found, roots);
                for (found, &r) in found.iter().zip(&roots) {
                    proptest::prop_assert!((found - r).abs() <= 1e-9 * r, "{found} for {r} of {c:?}");
                }
            }
        }
    }

    fn setup(delta: f64, l: f64) -> (Inertias<f64>, FlightCondition, f64, Scales) {
        let system = SlungLoad::container_8x8x20();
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
                    .intervals()
                    .iter()
                    .map(|iv| if iv.1.is_finite() { iv.1 } else { iv.0 })
                    .fold(1.0_f64, f64::max)
                    * 3.0;
                for k in 0..=600 {
                    let s = top * k as f64 / 600.0;
                    let near_end = set.intervals().iter().any(|&(lo, hi)| {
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
        assert_eq!(set.intervals().len(), 1, "{set:?}");
        let (lo, hi) = set.intervals()[0];
        assert!(lo > 0.0 && hi.is_finite());
        for s in [lo, hi] {
            let eta = stability::quartic_eta(&family::lateral(&inertias, &f, u, s).a);
            assert!((eta - 0.01).abs() < 1e-9, "η({s}) = {eta}");
        }
    }

    #[test]
    fn sets_intersect_interval_by_interval() {
        let set = |ivs: &[(f64, f64)]| {
            let mut s = SpinSet::empty();
            for &(lo, hi) in ivs {
                s.push(lo, hi);
            }
            s
        };
        let a = set(&[(0.0, 1.0), (2.0, 5.0)]);
        let b = set(&[(0.5, 3.0), (4.0, f64::INFINITY)]);
        assert_eq!(
            a.intersect(&b).intervals(),
            &[(0.5, 1.0), (2.0, 3.0), (4.0, 5.0)]
        );
        assert!(a.intersect(&SpinSet::empty()).is_empty());
        assert_eq!(SpinSet::up_to(2.0).intersect(&a).min(), Some(0.0));
    }
}
