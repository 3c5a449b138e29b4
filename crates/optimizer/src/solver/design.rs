//! The minimum-energy design at one wheel weight: the global minimum over
//! radius and spin.
//!
//! Spin is exact: at a weight fraction `w` and radius `r` the cheapest spin
//! meeting the requirements at a set of envelope points is the smallest
//! member of a finite union of intervals ([`crate::spin`]). Radius is
//! searched by branch and bound when the problem's requirements are
//! monotone in the inertias ([`Sizing::monotone`]): on a radius interval
//! `[ra, rb]`,
//!
//! * the yaw inertia `C'` and the pitch inertia `B'` grow with `r`, and the
//!   requirements only get harder as they grow, so the spins meeting the
//!   lateral requirements at `ra` include those at every `r` of the
//!   interval, and a longitudinal failure at `ra` is a failure throughout;
//! * the tip-speed limit on `s = H²/A'` grows with `r`, so it is loosest at
//!   `rb`;
//! * the energy per unit of `s`, `A'/(2 C1)`, falls with `r`, so it is
//!   least at `rb`.
//!
//! The cheapest spin at `ra` under the tip limit at `rb`, times the energy
//! per `s` at `rb`, is therefore a lower bound of the energy over the
//! interval. Intervals whose bound is within the optimality gap of the
//! best design found are discarded, the others halved. Otherwise the radius
//! range is scanned and the best scan point refined with Brent's method.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use argmin::core::{CostFunction, Executor};
use argmin::solver::brent::BrentOpt;

use super::exchange::{Check, EXCHANGE_ROUNDS};
use super::sizing::{Candidate, CriticalPoint, Sizing};
use super::solution::FrontPoint;

/// Intervals a branch and bound may split before it stops with the gap it
/// reached.
const INTERVAL_BUDGET: usize = 4000;

/// A radius interval and the lower bound of the energy over it.
#[derive(Debug, Clone, Copy)]
struct RadiusInterval {
    bound: f64,
    lo: f64,
    hi: f64,
}

impl PartialEq for RadiusInterval {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for RadiusInterval {}
impl PartialOrd for RadiusInterval {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for RadiusInterval {
    /// Reversed, so that the heap pops the lowest bound first.
    fn cmp(&self, other: &Self) -> Ordering {
        other.bound.total_cmp(&self.bound)
    }
}

/// The best design at one weight and the gap to which it is shown optimal
/// over the points it was restricted to.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BestAtWeight {
    pub candidate: Candidate,
    /// `None` when radius was scanned rather than bounded.
    pub gap: Option<f64>,
}

impl Sizing<'_> {
    /// Evenly spaced radii over the allowed range, both ends included.
    pub fn radii(&self, n: usize) -> Vec<f64> {
        let r = &self.problem.wheel.radius;
        evenly_spaced(r.lo, r.hi, n)
    }

    /// A lower bound of the energy over radii `[lo, hi]` at weight fraction
    /// `w`, restricted to `set`; `None` when no radius there is feasible.
    /// Valid only when [`Sizing::monotone`].
    fn energy_bound(&self, set: &[CriticalPoint], fraction: f64, lo: f64, hi: f64) -> Option<f64> {
        let at_lo = self.inertias(fraction, lo);
        if !self.longitudinal_holds(set, &at_lo) {
            return None;
        }
        let at_hi = self.inertias(fraction, hi);
        let spins = self.lateral_spins(set, &at_lo, self.tip_limit(&at_hi, hi));
        let s = spins.min()?;
        Some(if s > 0.0 {
            s * self.energy_per_s(&at_hi)
        } else {
            0.0
        })
    }

    /// The minimum-energy design at `w` over all radii, restricted to
    /// `set`. `hint` is a radius likely to be near the optimum (the
    /// neighbouring front point's).
    pub fn best_over_radius(
        &self,
        set: &[CriticalPoint],
        fraction: f64,
        hint: Option<f64>,
    ) -> Option<BestAtWeight> {
        let range = self.problem.wheel.radius;
        if range.lo == range.hi {
            return self
                .candidate(set, fraction, range.lo)
                .map(|candidate| BestAtWeight {
                    candidate,
                    gap: Some(0.0),
                });
        }
        if self.monotone {
            self.bound_over_radius(set, fraction, hint)
        } else {
            self.scan_over_radius(set, fraction, hint)
                .map(|candidate| BestAtWeight {
                    candidate,
                    gap: None,
                })
        }
    }

    fn bound_over_radius(
        &self,
        set: &[CriticalPoint],
        fraction: f64,
        hint: Option<f64>,
    ) -> Option<BestAtWeight> {
        let gap = self.settings.optimality_gap;
        let radii = self.radii(self.settings.radius_scan);
        let mut best: Option<Candidate> = None;
        let consider = |best: &mut Option<Candidate>, c: Option<Candidate>| {
            if let Some(c) = c
                && best.is_none_or(|b| c.energy < b.energy)
            {
                *best = Some(c);
            }
        };
        for &r in radii.iter().chain(hint.iter()) {
            consider(&mut best, self.candidate(set, fraction, r));
        }
        let mut heap = BinaryHeap::new();
        for pair in radii.windows(2) {
            if let Some(bound) = self.energy_bound(set, fraction, pair[0], pair[1]) {
                heap.push(RadiusInterval {
                    bound,
                    lo: pair[0],
                    hi: pair[1],
                });
            }
        }
        let width_floor = 1e-13 * self.problem.wheel.radius.hi;
        let mut splits = 0;
        // The lowest bound of an interval left unresolved (budget spent or
        // too narrow to split): what the gap can be shown down to.
        let mut unresolved = f64::INFINITY;
        while let Some(iv) = heap.pop() {
            if let Some(b) = best
                && iv.bound >= b.energy * (1.0 - gap)
            {
                break;
            }
            if splits >= INTERVAL_BUDGET || iv.hi - iv.lo <= width_floor {
                unresolved = unresolved.min(iv.bound);
                continue;
            }
            splits += 1;
            let mid = 0.5 * (iv.lo + iv.hi);
            consider(&mut best, self.candidate(set, fraction, mid));
            for (lo, hi) in [(iv.lo, mid), (mid, iv.hi)] {
                if let Some(bound) = self.energy_bound(set, fraction, lo, hi)
                    && best.is_none_or(|b| bound < b.energy * (1.0 - gap))
                {
                    heap.push(RadiusInterval { bound, lo, hi });
                }
            }
        }
        best.map(|candidate| {
            let reached = if candidate.energy > 0.0 && unresolved.is_finite() {
                (1.0 - unresolved / candidate.energy).max(gap)
            } else {
                gap
            };
            BestAtWeight {
                candidate,
                gap: Some(reached),
            }
        })
    }

    /// A scan of radii refined with Brent's method around the best, and by
    /// bisection onto the feasibility boundary beside it.
    fn scan_over_radius(
        &self,
        set: &[CriticalPoint],
        fraction: f64,
        hint: Option<f64>,
    ) -> Option<Candidate> {
        let mut radii = self.radii(2 * self.settings.radius_scan);
        if let Some(r) = hint {
            radii.push(r);
            radii.sort_by(f64::total_cmp);
            radii.dedup();
        }
        let scan: Vec<Option<Candidate>> = radii
            .iter()
            .map(|&r| self.candidate(set, fraction, r))
            .collect();
        let k = (0..scan.len())
            .filter(|&k| scan[k].is_some())
            .min_by(|&a, &b| energy(&scan[a]).total_cmp(&energy(&scan[b])))?;
        let mut best = scan[k]?;
        if best.energy == 0.0 {
            return Some(best);
        }
        for side in [k.checked_sub(1), Some(k + 1).filter(|&j| j < radii.len())] {
            let Some(j) = side else { continue };
            let far = if scan[j].is_some() {
                radii[j]
            } else {
                let edge = self.feasible_edge(set, fraction, radii[k], radii[j]);
                if let Some(c) = self.candidate(set, fraction, edge)
                    && c.energy < best.energy
                {
                    best = c;
                }
                edge
            };
            let (lo, hi) = if radii[k] < far {
                (radii[k], far)
            } else {
                (far, radii[k])
            };
            if let Some(c) = self.brent_on_radius(set, fraction, lo, hi)
                && c.energy < best.energy
            {
                best = c;
            }
        }
        Some(best)
    }

    /// Bisection between a feasible and an infeasible radius.
    fn feasible_edge(&self, set: &[CriticalPoint], fraction: f64, good: f64, bad: f64) -> f64 {
        let (mut good, mut bad) = (good, bad);
        for _ in 0..100 {
            if (good - bad).abs() <= 1e-13 * good.abs().max(bad.abs()) {
                break;
            }
            let mid = 0.5 * (good + bad);
            if self.candidate(set, fraction, mid).is_some() {
                good = mid;
            } else {
                bad = mid;
            }
        }
        good
    }

    fn brent_on_radius(
        &self,
        set: &[CriticalPoint],
        fraction: f64,
        lo: f64,
        hi: f64,
    ) -> Option<Candidate> {
        if hi <= lo {
            return None;
        }
        struct OnRadius<'s, 'p, 'c> {
            sizing: &'s Sizing<'p>,
            set: &'c [CriticalPoint],
            fraction: f64,
        }
        impl CostFunction for OnRadius<'_, '_, '_> {
            type Param = f64;
            type Output = f64;
            fn cost(&self, r: &f64) -> Result<f64, argmin::core::Error> {
                let e = energy(&self.sizing.candidate(self.set, self.fraction, *r));
                Ok(e.min(f64::MAX))
            }
        }
        let solver = BrentOpt::new(lo, hi).set_tolerance(1e-10, 1e-12 * hi);
        let problem = OnRadius {
            sizing: self,
            set,
            fraction,
        };
        let result = Executor::new(problem, solver)
            .configure(|state| state.max_iters(100))
            .run()
            .ok()?;
        result
            .state
            .best_param
            .and_then(|r| self.candidate(set, fraction, r))
    }

    /// The minimum-energy design at `w` over the whole envelope, by the
    /// exchange method, with its front point; `None` when none is feasible
    /// (or provable).
    pub fn min_energy_verified(
        &self,
        set: &mut Vec<CriticalPoint>,
        fraction: f64,
        hint: Option<f64>,
    ) -> Option<(BestAtWeight, FrontPoint)> {
        for _ in 0..EXCHANGE_ROUNDS {
            let best = self.best_over_radius(set, fraction, hint)?;
            match self.verify(set, &best.candidate) {
                Check::Holds(point) => return Some((best, *point)),
                Check::Learned => continue,
                Check::Unprovable => return None,
            }
        }
        None
    }

    /// The minimum-energy design at `w` over the points of `set` and the
    /// sampling grid (learning the grid's critical points), not yet proven.
    pub fn min_energy_sampled(
        &self,
        set: &mut Vec<CriticalPoint>,
        fraction: f64,
        hint: Option<f64>,
    ) -> Option<BestAtWeight> {
        for _ in 0..EXCHANGE_ROUNDS {
            let best = self.best_over_radius(set, fraction, hint)?;
            if self.stands_sampled(set, &best.candidate) {
                return Some(best);
            }
        }
        None
    }
}

fn energy(c: &Option<Candidate>) -> f64 {
    c.map_or(f64::INFINITY, |c| c.energy)
}

/// `n + 1` evenly spaced values from `lo` to `hi`, both ends exact.
pub(crate) fn evenly_spaced(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..=n)
        .map(|i| {
            if i == n {
                hi
            } else {
                lo + (hi - lo) * i as f64 / n as f64
            }
        })
        .collect()
}

/// Bisects between `inside`, which meets a test, and `outside`, which
/// `fails` (`Some` of why) for, to within `tolerance` or to adjacent
/// doubles: the last point found to meet it, and why the last point found
/// not to failed (`None` when bisection found none).
pub(crate) fn boundary<F>(
    mut inside: f64,
    mut outside: f64,
    tolerance: f64,
    mut fails: impl FnMut(f64) -> Option<F>,
) -> (f64, Option<F>) {
    let mut why = None;
    // 64 halvings reach adjacent doubles from any two finite ones.
    for _ in 0..64 {
        let mid = 0.5 * (inside + outside);
        if (outside - inside).abs() <= tolerance || mid == inside || mid == outside {
            break;
        }
        match fails(mid) {
            None => inside = mid,
            Some(reason) => (outside, why) = (mid, Some(reason)),
        }
    }
    (inside, why)
}
