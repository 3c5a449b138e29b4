//! Which cable lengths meet a requirement at one drag-to-weight ratio,
//! found numerically from the quartics: the margin is scanned over a
//! logarithmic range of lengths to bracket every crossing, then each
//! crossing is solved with Brent's method. No closed form is used here;
//! the closed forms of docs/physics.md are the tests' oracles.

use argmin::core::{CostFunction, Executor};
use argmin::solver::brent::BrentRoot;
use model::{Mode, SlungLoad, Wheel};

use crate::margins::DesignMargins;
use crate::requirement::{Kind, Requirement};

/// Scan points per decade of cable length: a margin that crossed twice
/// within one step (a factor of 10^(1/32) ≈ 7.5 % in length) would be missed.
const SCAN_PER_DECADE: usize = 32;
/// Scanned range, as multiples of the box's largest dimension: nine
/// decades, from `10^SCAN_FROM_DECADE` box lengths.
const SCAN_FROM_DECADE: i32 = -3;
const SCAN_DECADES: usize = 9;
/// Scan steps: a constant, so that no box size can make the count
/// overflow (a count computed from `to / from` did, for a box of 1e303 ft).
const SCAN_STEPS: usize = SCAN_PER_DECADE * SCAN_DECADES;
/// Relative accuracy of each crossing.
const ROOT_TOLERANCE: f64 = 1e-13;
/// Halvings of a bracket before Brent takes over: 64 halve any bracket
/// within one binade far below [`ROOT_TOLERANCE`]; the bound only matters
/// for brackets whose ends are not finite numbers.
const MAX_BISECTIONS: usize = 200;

/// The cable lengths at which a mode meets a margin: a union of open
/// intervals `(lo, hi)`, shortest first. `lo = 0` means "however short",
/// `hi = ∞` "however long" (both judged at the ends of the scanned range).
#[derive(Debug, Clone, PartialEq)]
pub struct StableCables {
    /// The intervals, disjoint and increasing.
    pub intervals: Vec<(f64, f64)>,
}

impl StableCables {
    /// The shortest stable cable: `∞` when none is stable, `0` when every
    /// short cable is.
    pub fn shortest(&self) -> f64 {
        self.intervals.first().map_or(f64::INFINITY, |iv| iv.0)
    }

    /// The upper end of the first stable interval: finite when the mode is
    /// stable only below some length (e.g. lateral with `−CYβ < CD`), `∞`
    /// when every cable longer than [`Self::shortest`] is, and `∞` when
    /// none is stable.
    pub fn first_upper(&self) -> f64 {
        self.intervals.first().map_or(f64::INFINITY, |iv| iv.1)
    }

    /// Whether length `l` lies in a stable interval.
    pub fn contains(&self, l: f64) -> bool {
        self.intervals.iter().any(|&(lo, hi)| lo < l && l < hi)
    }
}

/// A requirement's excess as a function of cable length, at fixed δ and
/// wheel: positive where it is met.
struct MarginInLength<'a> {
    excess: &'a dyn Fn(f64) -> f64,
}

impl MarginInLength<'_> {
    fn excess(&self, l: f64) -> f64 {
        (self.excess)(l)
    }
}

impl CostFunction for MarginInLength<'_> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, l: &f64) -> Result<f64, argmin::core::Error> {
        Ok(self.excess(*l))
    }
}

/// The cable lengths at which `mode` of `wheel` meets `requirement` at
/// drag-to-weight ratio `drag_to_weight` (a Hurwitz requirement of 0 is
/// plain stability, Figs. 2–6 of the source paper).
pub fn stable_cable_lengths(
    system: &SlungLoad,
    wheel: &Wheel,
    mode: Mode,
    drag_to_weight: f64,
    requirement: &Requirement,
) -> StableCables {
    let margins = DesignMargins::new(system, wheel);
    let flight = margins.flight(drag_to_weight);
    let kind = requirement.kind;
    let excess = |l: f64| {
        let value = margins.margin_of(kind, &margins.quartic(mode, &flight, l));
        match kind {
            // Shorter is better for a half time; ∞ (not decaying) fails.
            Kind::HalfTime => requirement.value - value,
            _ => value - requirement.value,
        }
    };
    let load = &system.load;
    cables_where(&excess, load.length.max(load.width).max(load.height))
}

/// The lengths where `excess > 0`, scanned over `[1e-3, 1e6]` times `scale`.
fn cables_where(excess: &dyn Fn(f64) -> f64, scale: f64) -> StableCables {
    let margin = MarginInLength { excess };
    let from = scale * 10f64.powi(SCAN_FROM_DECADE);
    let length_at = |step: usize| {
        let decades = SCAN_FROM_DECADE as f64 + step as f64 / SCAN_PER_DECADE as f64;
        scale * 10f64.powf(decades)
    };

    let mut intervals = Vec::new();
    let mut prev_l = from;
    let mut prev_ok = margin.excess(from) > 0.0;
    let mut open_at = prev_ok.then_some(0.0);
    for i in 1..=SCAN_STEPS {
        let l = length_at(i);
        let ok = margin.excess(l) > 0.0;
        if ok != prev_ok {
            let crossing = crossing(&margin, prev_l, l);
            match open_at.take() {
                Some(lo) => intervals.push((lo, crossing)),
                None => open_at = Some(crossing),
            }
        }
        prev_l = l;
        prev_ok = ok;
    }
    if let Some(lo) = open_at {
        intervals.push((lo, f64::INFINITY));
    }
    StableCables { intervals }
}

/// The length in `(lo, hi)` where the margin's sign changes. Bisection
/// while an end has no finite margin (a coefficient changes sign there and
/// the margin jumps), then Brent.
fn crossing(margin: &MarginInLength, mut lo: f64, mut hi: f64) -> f64 {
    let lo_ok = margin.excess(lo) > 0.0;
    for bisection in 0..=MAX_BISECTIONS {
        let (f_lo, f_hi) = (margin.excess(lo), margin.excess(hi));
        if f_lo.is_finite() && f_hi.is_finite() {
            break;
        }
        if bisection == MAX_BISECTIONS || hi - lo <= ROOT_TOLERANCE * hi {
            return 0.5 * (lo + hi);
        }
        let mid = 0.5 * (lo + hi);
        if (margin.excess(mid) > 0.0) == lo_ok {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let solver = BrentRoot::new(lo, hi, ROOT_TOLERANCE);
    let result = Executor::new(
        MarginInLength {
            excess: margin.excess,
        },
        solver,
    )
    .configure(|state| state.max_iters(200))
    .run();
    match result {
        Ok(res) => res.state.best_param.unwrap_or(0.5 * (lo + hi)),
        Err(_) => 0.5 * (lo + hi),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn well_formed(cables: &StableCables) -> bool {
        let ends: Vec<f64> = cables
            .intervals
            .iter()
            .flat_map(|&(lo, hi)| [lo, hi])
            .collect();
        ends.iter().all(|end| !end.is_nan()) && ends.windows(2).all(|pair| pair[0] <= pair[1])
    }

    #[test]
    fn the_scan_has_a_fixed_number_of_steps() {
        assert_eq!(SCAN_STEPS, 288);
        let scanned = SCAN_STEPS as f64 / SCAN_PER_DECADE as f64;
        assert_eq!(scanned, SCAN_DECADES as f64);
    }

    /// A box of 1e303 ft made the step count overflow, and the scan ran
    /// for ever; now it ends, on every mode, even with lengths that are not
    /// finite numbers (problem files cannot say this; the scan must not
    /// depend on it).
    #[test]
    fn a_box_too_large_for_floating_point_ends_the_scan() {
        let mut system = SlungLoad::container_8x8x20();
        let plain = Requirement {
            kind: Kind::Hurwitz,
            value: 0.0,
        };
        for length in [1e303, f64::MAX, f64::INFINITY, f64::NAN] {
            system.load.length = length;
            for mode in [Mode::Lateral, Mode::Longitudinal] {
                let cables = stable_cable_lengths(&system, &Wheel::none(), mode, 0.05, &plain);
                assert!(well_formed(&cables), "{length:e} {mode:?}: {cables:?}");
            }
        }
    }
}
