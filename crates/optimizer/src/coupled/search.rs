//! The search over the radius and the tilt angles at one weight, the
//! exchange method around it, and the lightest feasible wheel.
//!
//! Over the spin the design is exact (the least `x` of the sets); over
//! the other coordinates it is searched: a grid of the free angles at the
//! largest radius, then Nelder–Mead from the best point, or from the
//! neighbouring weight's optimum, and a compass search to finish (each
//! free coordinate stepped both ways, the step halved when nothing
//! improves). The energy has kinks where the worst case moves from one
//! envelope point to another, and its valleys run along them, obliquely
//! to the coordinates; the simplex follows them where the compass alone
//! stalls. The objective is the energy
//! within the tip speed, or, while the lightest wheel is sought, the spin
//! needed as a fraction of the tip speed's, which is continuous where the
//! energy is infinite. Neither is convex in the angles (a tilt too far
//! destabilises a mode outright), so the optimum is a searched one.

use std::cell::RefCell;

use argmin::core::{CostFunction, Executor};
use argmin::solver::neldermead::NelderMead;

use super::axes::{Coords, RADIUS};
use super::sizing::{CoupledSizing, Design, Point};

/// Points of the grid along each free angle.
const ANGLE_GRID: usize = 7;
/// The compass search stops at this step, in coordinates of `[0, 1]`.
const FINEST_STEP: f64 = 1e-4;
/// Its first step from a neighbour's optimum.
const NEIGHBOUR_STEP: f64 = 1.0 / 32.0;
/// Iterations of Nelder–Mead.
const SIMPLEX_ITERATIONS: u64 = 100;
/// Nelder–Mead stops when its values differ by this much, relatively.
const SIMPLEX_TOLERANCE: f64 = 1e-9;
/// Rounds of the exchange method before a weight is given up.
const EXCHANGE_ROUNDS: usize = 30;
/// Relative accuracy of the lightest feasible weight.
const WEIGHT_TOLERANCE: f64 = 1e-6;
/// Weights scanned upwards for the first feasible one.
const WEIGHT_SCAN: usize = 16;

/// What a search minimises.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Objective {
    /// The spin energy, `∞` beyond the tip speed.
    Energy,
    /// The least `x = (ω1/ω_tip)²`: at most 1 when feasible.
    SpinRatio,
}

impl Objective {
    /// A value at which the search may stop: a feasible spin is all a
    /// feasibility question needs.
    fn enough(self) -> f64 {
        match self {
            Objective::Energy => f64::NEG_INFINITY,
            Objective::SpinRatio => 1.0,
        }
    }

    fn of(self, d: &Option<Design>) -> f64 {
        match (self, d) {
            (_, None) => f64::INFINITY,
            (Objective::Energy, Some(d)) => d.energy(),
            (Objective::SpinRatio, Some(d)) => d.x_min,
        }
    }
}

/// The best design found and its objective.
type Found = (Option<Design>, f64);

impl CoupledSizing<'_> {
    /// The design minimising `objective` at `fraction` over the free
    /// coordinates, on the points of `set`: from `start` when given (and
    /// anything finite is found from it), else from a grid.
    pub fn search(
        &self,
        set: &[Point],
        fraction: f64,
        objective: Objective,
        start: Option<Coords>,
    ) -> Option<Design> {
        let eval = |c: Coords| {
            let d = self.evaluate(set, fraction, c);
            let v = objective.of(&d);
            (d, v)
        };
        if let Some(start) = start {
            let found = self.refine(&eval, start, eval(start), NEIGHBOUR_STEP, objective);
            if found.1.is_finite() {
                return found.0;
            }
        }
        let (best, step) = self.grid(&eval);
        let start = best.0.map(|d| d.coords)?;
        let found = self.refine(&eval, start, best, step, objective);
        found.0.filter(|_| found.1.is_finite())
    }

    /// Nelder–Mead from `start` over the free coordinates, with a simplex
    /// of size `step`, then the compass search from its best point.
    fn refine(
        &self,
        eval: &dyn Fn(Coords) -> Found,
        start: Coords,
        value: Found,
        step: f64,
        objective: Objective,
    ) -> Found {
        let free = self.space.free();
        let best = RefCell::new(value);
        let problem = Simplexed {
            eval,
            start,
            free: &free,
            best: &best,
        };
        let x0: Vec<f64> = free.iter().map(|&k| start[k]).collect();
        let simplex: Vec<Vec<f64>> = std::iter::once(x0.clone())
            .chain((0..free.len()).map(|i| {
                let mut x = x0.clone();
                // Step into the unit box, so that the simplex is not flat.
                x[i] += if x[i] + step <= 1.0 { step } else { -step };
                x
            }))
            .collect();
        if objective.enough() < value.1
            && let Ok(solver) =
                NelderMead::new(simplex).with_sd_tolerance(SIMPLEX_TOLERANCE * value.1.abs())
        {
            // Whatever it ends with, the best point seen is kept.
            let _ = Executor::new(problem, solver)
                .configure(|state| {
                    state
                        .max_iters(SIMPLEX_ITERATIONS)
                        .target_cost(objective.enough())
                })
                .run();
        }
        let found = best.into_inner();
        match found.0 {
            Some(d) => self.compass(eval, d.coords, found, step / 8.0, objective),
            None => found,
        }
    }

    /// The best of a grid of the free angles at the largest radius, or of
    /// radii when no angle is free, and the grid's spacing.
    fn grid(&self, eval: &dyn Fn(Coords) -> Found) -> (Found, f64) {
        let free = self.space.free();
        let angles: Vec<usize> = free.iter().copied().filter(|&k| k != RADIUS).collect();
        let mut best: Found = (None, f64::INFINITY);
        let mut keep = |found: Found| {
            if found.1 < best.1 || best.0.is_none() {
                best = found;
            }
        };
        let spacing = if angles.is_empty() {
            let n = self.settings.radius_scan;
            for i in 0..=n {
                keep(eval([i as f64 / n as f64, 0.0, 0.0]));
            }
            1.0 / n as f64
        } else {
            let steps = ANGLE_GRID - 1;
            let along = |i: usize| i as f64 / steps as f64;
            let other = if angles.len() == 2 { ANGLE_GRID } else { 1 };
            for i in 0..ANGLE_GRID {
                for j in 0..other {
                    let mut c = [1.0, 0.0, 0.0];
                    c[angles[0]] = along(i);
                    if angles.len() == 2 {
                        c[angles[1]] = along(j);
                    }
                    keep(eval(c));
                }
            }
            1.0 / steps as f64
        };
        (best, 0.5 * spacing)
    }

    /// A compass search from `start` (whose value is `value`), first step
    /// `step`.
    fn compass(
        &self,
        eval: &dyn Fn(Coords) -> Found,
        start: Coords,
        value: Found,
        mut step: f64,
        objective: Objective,
    ) -> Found {
        let free = self.space.free();
        let mut at = start;
        let mut best = value;
        while step >= FINEST_STEP && best.1 > objective.enough() {
            let mut improved = false;
            for &k in &free {
                for direction in [1.0, -1.0] {
                    let mut c = at;
                    c[k] = (c[k] + direction * step).clamp(0.0, 1.0);
                    if c[k] == at[k] {
                        continue;
                    }
                    let found = eval(c);
                    if found.1 < best.1 {
                        at = c;
                        best = found;
                        improved = true;
                        break;
                    }
                }
            }
            if !improved {
                step *= 0.5;
            }
        }
        best
    }

    /// The minimum-energy design at `fraction`, checked on the grid: the
    /// search sees only the points of `set`, and any grid point the answer
    /// misses is learned and the search repeated from it.
    pub fn design_at(
        &self,
        set: &mut Vec<Point>,
        fraction: f64,
        start: Option<Coords>,
    ) -> Option<Design> {
        let mut start = start;
        for _ in 0..EXCHANGE_ROUNDS {
            let d = self.search(set, fraction, Objective::Energy, start)?;
            if !self.sampled_check(set, &d) {
                return Some(d);
            }
            start = Some(d.coords);
        }
        None
    }

    /// Whether some design at `fraction` is within the tip speed on the
    /// points of `set`, and the best found.
    fn feasible_at(
        &self,
        set: &[Point],
        fraction: f64,
        start: Option<Coords>,
    ) -> (bool, Option<Design>) {
        let d = self.search(set, fraction, Objective::SpinRatio, start);
        (d.is_some_and(|d| d.feasible()), d)
    }

    /// The lightest weight fraction with a design within the tip speed, to
    /// [`WEIGHT_TOLERANCE`], and its minimum-energy design, checked on the
    /// grid; `None` when no allowed weight has one.
    pub fn lightest(&self, set: &mut Vec<Point>) -> Option<Design> {
        let range = self.problem.wheel.weight_fraction;
        let mut below: Option<f64> = None;
        let mut feasible: Option<(f64, Coords)> = None;
        for k in 0..=WEIGHT_SCAN {
            let w = range.lo + (range.hi - range.lo) * k as f64 / WEIGHT_SCAN as f64;
            if let (true, Some(d)) = self.feasible_at(set, w, None) {
                feasible = Some((w, d.coords));
                break;
            }
            below = Some(w);
            if range.hi <= range.lo {
                break;
            }
        }
        let (mut hi, mut coords) = feasible?;
        for _ in 0..EXCHANGE_ROUNDS {
            if let Some(mut lo) = below {
                while hi - lo > WEIGHT_TOLERANCE * hi {
                    let mid = 0.5 * (lo + hi);
                    match self.feasible_at(set, mid, Some(coords)) {
                        (true, Some(d)) => {
                            hi = mid;
                            coords = d.coords;
                        }
                        _ => lo = mid,
                    }
                }
                below = Some(lo);
            }
            // The cheapest design at the lightest weight, over the whole grid.
            let d = self.search(set, hi, Objective::Energy, Some(coords))?;
            if !self.sampled_check(set, &d) {
                return Some(d);
            }
            // Points were learned: the lightest weight can only rise.
            match self.feasible_at(set, hi, Some(d.coords)) {
                (true, Some(again)) => coords = again.coords,
                _ => {
                    let (ok, again) = self.raise(set, hi, &mut below)?;
                    hi = ok;
                    coords = again;
                }
            }
        }
        None
    }

    /// The first weight above `from` (scanning to the heaviest allowed)
    /// with a design within the tip speed on `set`; `below` becomes the
    /// last weight without one.
    fn raise(&self, set: &[Point], from: f64, below: &mut Option<f64>) -> Option<(f64, Coords)> {
        let top = self.problem.wheel.weight_fraction.hi;
        *below = Some(from);
        for k in 1..=WEIGHT_SCAN {
            let w = from + (top - from) * k as f64 / WEIGHT_SCAN as f64;
            if let (true, Some(d)) = self.feasible_at(set, w, None) {
                return Some((w, d.coords));
            }
            *below = Some(w);
        }
        None
    }
}

/// The objective over the free coordinates, for Nelder–Mead, keeping the
/// best design seen.
struct Simplexed<'a> {
    eval: &'a dyn Fn(Coords) -> Found,
    start: Coords,
    free: &'a [usize],
    best: &'a RefCell<Found>,
}

impl CostFunction for Simplexed<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        let mut c = self.start;
        for (&k, &v) in self.free.iter().zip(x) {
            c[k] = if v.is_finite() {
                v.clamp(0.0, 1.0)
            } else {
                0.0
            };
        }
        let found = (self.eval)(c);
        let value = found.1;
        let mut best = self.best.borrow_mut();
        if value < best.1 || best.0.is_none() && found.0.is_some() {
            *best = found;
        }
        // Nelder–Mead compares values; an infinite one would stall it.
        Ok(value.min(f64::MAX))
    }
}
