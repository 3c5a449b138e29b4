//! The lightest feasible wheel.
//!
//! When the requirements are monotone in the inertias
//! ([`Sizing::monotone`]), a branch and bound over boxes of weight fraction
//! and radius finds it globally. Over a box `[wa, wb] × [ra, rb]`:
//!
//! * `C' = m((1 − w)kz² + kt w r²)` grows with `r` and is affine in `w`,
//!   so its least value is at `ra` and one of `wa`, `wb`; likewise `B'`;
//! * the tip-speed limit on `s = H²/A'`, `(kp w m r v)²/A'`, grows with
//!   both `w` and `r`, so it is loosest at `(wb, rb)`.
//!
//! If the lateral requirements have no spin under that loosest limit at
//! the least `C'`, or the longitudinal ones fail at the least `B'`, no
//! design in the box is feasible. Boxes are examined lightest first; a
//! feasible design at a box's heavy edge is a candidate; the search ends
//! when every box left is within the optimality gap of the lightest
//! candidate, which is then polished by bisection in weight. Without that
//! monotonicity the weight range is scanned upwards and the first feasible
//! step bisected; where no step is feasible, the weights where the
//! longitudinal requirements stop holding are tried, since the weights
//! that meet both modes can be a band narrower than a step.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use model::family::Inertias;

use super::design::{BestAtWeight, boundary, evenly_spaced};
use super::exchange::{Check, EXCHANGE_ROUNDS};
use super::sizing::{CriticalPoint, Sizing};
use super::solution::FrontPoint;

/// Boxes the branch and bound may split before it settles for the gap it
/// reached.
const BOX_BUDGET: usize = 20_000;

/// The lightest design and how far it is shown to be the lightest.
#[derive(Debug, Clone)]
pub(crate) struct Lightest {
    /// The minimum-energy design at the lightest feasible weight.
    pub best: BestAtWeight,
    /// Its front point.
    pub point: FrontPoint,
    /// A weight fraction below which no design is feasible (proven by the
    /// branch and bound), when it ran.
    pub lower_bound: Option<f64>,
}

#[derive(Debug, Clone, Copy)]
struct WeightBox {
    w: (f64, f64),
    r: (f64, f64),
}

impl PartialEq for WeightBox {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for WeightBox {}
impl PartialOrd for WeightBox {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for WeightBox {
    /// Reversed, so that the heap pops the lightest box first.
    fn cmp(&self, other: &Self) -> Ordering {
        other.w.0.total_cmp(&self.w.0)
    }
}

impl Sizing<'_> {
    /// Whether some design in the box may meet the requirements at `set`
    /// (false only when none can).
    fn box_may_be_feasible(&self, set: &[CriticalPoint], b: &WeightBox) -> bool {
        let (at_light, at_heavy) = (self.inertias(b.w.0, b.r.0), self.inertias(b.w.1, b.r.0));
        let least = Inertias {
            yaw: at_light.yaw.min(at_heavy.yaw),
            pitch: at_light.pitch.min(at_heavy.pitch),
            ..at_light
        };
        if !self.longitudinal_holds(set, &least) {
            return false;
        }
        let loosest_tip = self.tip_limit(&self.inertias(b.w.1, b.r.1), b.r.1);
        !self.lateral_spins(set, &least, loosest_tip).is_empty()
    }

    /// Whether some radius is feasible at `w` within `set`.
    fn feasible_at(&self, set: &[CriticalPoint], fraction: f64) -> bool {
        self.best_over_radius(set, fraction, None).is_some()
    }

    /// The lightest fraction feasible within `set`, at least `from`, and a
    /// proven lower bound of it when the branch and bound applies.
    fn lightest_within(&self, set: &[CriticalPoint], from: f64) -> Option<(f64, Option<f64>)> {
        let hi = self.problem.wheel.weight_fraction.hi;
        if self.feasible_at(set, from) {
            return Some((from, Some(from)));
        }
        if self.monotone && from < hi {
            let (found, radius, bound) = self.bound_lightest(set, from)?;
            // Within the proven gap, polish at the radius found feasible:
            // a lighter design found this way is exact, and one missed
            // only costs the polish, not the bound.
            let feasible_at_radius = |w: f64| self.candidate(set, w, radius).is_some();
            let polished = self.bisect(bound.max(from), found, feasible_at_radius);
            return Some((polished, Some(bound)));
        }
        const STEPS: usize = 16;
        let mut below = from;
        for i in 1..=STEPS {
            let w = from + (hi - from) * i as f64 / STEPS as f64;
            if self.feasible_at(set, w) {
                return Some((self.bisect(below, w, |w| self.feasible_at(set, w)), None));
            }
            below = w;
        }
        // The fractions that meet both modes can be a band narrower than
        // a step: a lateral mode that needs a heavy wheel below a pitch
        // mode that cannot take one. Its heaviest end is where the
        // longitudinal requirements stop holding, at some radius.
        let step = (hi - from) / STEPS as f64;
        self.longitudinal_edges(set, from, hi)
            .into_iter()
            .find(|&w| self.feasible_at(set, w))
            .map(|w| {
                let below = (w - step).max(from);
                let below = if self.feasible_at(set, below) {
                    from
                } else {
                    below
                };
                (self.bisect(below, w, |w| self.feasible_at(set, w)), None)
            })
    }

    /// For each scanned radius, each fraction in `[from, hi]` where the
    /// longitudinal requirements at `set` stop holding as the wheel gets
    /// heavier: the heaviest that holds, bracketed on a scan and bisected.
    fn longitudinal_edges(&self, set: &[CriticalPoint], from: f64, hi: f64) -> Vec<f64> {
        const SCAN: usize = 16;
        let holds = |w: f64, r: f64| self.longitudinal_holds(set, &self.inertias(w, r));
        let mut edges = Vec::new();
        for r in self.radii(self.settings.radius_scan) {
            for pair in evenly_spaced(from, hi, SCAN).windows(2) {
                let (lo, up) = (pair[0], pair[1]);
                if !holds(lo, r) || holds(up, r) {
                    continue;
                }
                // To the weight tolerance relative to the lighter end (no
                // looser than relative to the edge).
                let tolerance = self.settings.weight_tolerance * lo;
                let (edge, _) = boundary(lo, up, tolerance, |w| (!holds(w, r)).then_some(()));
                edges.push(edge);
            }
        }
        edges
    }

    /// Bisection between an infeasible (or unknown) fraction and a feasible
    /// one, to the weight tolerance.
    fn bisect(&self, below: f64, feasible: f64, is_feasible: impl Fn(f64) -> bool) -> f64 {
        let (mut lo, mut up) = (below, feasible);
        for _ in 0..200 {
            if up - lo <= self.settings.weight_tolerance * up {
                break;
            }
            let mid = 0.5 * (lo + up);
            if is_feasible(mid) {
                up = mid;
            } else {
                lo = mid;
            }
        }
        up
    }

    /// Branch and bound over weight and radius: the lightest fraction found
    /// feasible within `set`, a radius where it is, and a fraction below
    /// which nothing is.
    fn bound_lightest(&self, set: &[CriticalPoint], from: f64) -> Option<(f64, f64, f64)> {
        let gap = self.settings.optimality_gap;
        let w_hi = self.problem.wheel.weight_fraction.hi;
        let radii = self.radii(self.settings.radius_scan);
        let r_span =
            (self.problem.wheel.radius.hi - self.problem.wheel.radius.lo).max(f64::MIN_POSITIVE);
        let w_span = (w_hi - from).max(f64::MIN_POSITIVE);
        let mut heap: BinaryHeap<WeightBox> = radii
            .windows(2)
            .map(|pair| WeightBox {
                w: (from, w_hi),
                r: (pair[0], pair[1]),
            })
            .collect();
        if radii.len() == 1 {
            heap.push(WeightBox {
                w: (from, w_hi),
                r: (radii[0], radii[0]),
            });
        }
        let mut lightest = f64::INFINITY;
        let mut at_radius = self.problem.wheel.radius.hi;
        let mut unresolved = f64::INFINITY;
        let mut splits = 0;
        while let Some(b) = heap.pop() {
            if b.w.0 >= lightest * (1.0 - gap) {
                heap.push(b);
                break;
            }
            if !self.box_may_be_feasible(set, &b) {
                continue;
            }
            let mid_r = 0.5 * (b.r.0 + b.r.1);
            if b.w.1 < lightest
                && let Some(&r) = [b.r.1, mid_r, b.r.0]
                    .iter()
                    .find(|&&r| self.candidate(set, b.w.1, r).is_some())
            {
                lightest = b.w.1;
                at_radius = r;
            }
            let (dw, dr) = ((b.w.1 - b.w.0) / w_span, (b.r.1 - b.r.0) / r_span);
            if splits >= BOX_BUDGET || dw.max(dr) <= 1e-13 {
                unresolved = unresolved.min(b.w.0);
                continue;
            }
            splits += 1;
            let halves = if dw >= dr {
                let m = 0.5 * (b.w.0 + b.w.1);
                [
                    WeightBox { w: (b.w.0, m), ..b },
                    WeightBox { w: (m, b.w.1), ..b },
                ]
            } else {
                [
                    WeightBox {
                        r: (b.r.0, mid_r),
                        ..b
                    },
                    WeightBox {
                        r: (mid_r, b.r.1),
                        ..b
                    },
                ]
            };
            heap.extend(halves);
        }
        if !lightest.is_finite() {
            return None;
        }
        let left = heap.peek().map_or(lightest, |b| b.w.0);
        Some((lightest, at_radius, left.min(unresolved).min(lightest)))
    }

    /// The lightest feasible wheel over the whole envelope, by the exchange
    /// method: the lightest within the points found critical so far can
    /// only be lighter than the true one, so when it is feasible over the
    /// whole envelope it is the answer.
    pub fn lightest(&self, set: &mut Vec<CriticalPoint>) -> Option<Lightest> {
        let bounds = self.problem.wheel.weight_fraction;
        let mut from = bounds.lo;
        let mut proven_below: Option<f64> = None;
        // Each weight found uncertifiable in a row moves the search up four
        // times further than the last: at the lightest weights the spin
        // window can be too narrow to place a design inside by the slack.
        let mut step = self.settings.weight_tolerance;
        for _ in 0..EXCHANGE_ROUNDS {
            let (w, lower_bound) = self.lightest_within(set, from)?;
            // Bounds within a subset of the envelope hold for all of it.
            if let Some(b) = lower_bound {
                proven_below = Some(proven_below.map_or(b, |p: f64| p.max(b)));
            }
            let best = self.best_over_radius(set, w, None)?;
            match self.verify(set, &best.candidate) {
                Check::Holds(point) => {
                    return Some(Lightest {
                        best,
                        point: *point,
                        lower_bound: proven_below.filter(|_| self.monotone),
                    });
                }
                Check::Learned => from = from.max(proven_below.unwrap_or(from)),
                // Not certifiable at this weight: look above it.
                Check::Unprovable => {
                    from = w * (1.0 + step);
                    step *= 4.0;
                }
            }
            if from > bounds.hi {
                return None;
            }
        }
        None
    }
}
