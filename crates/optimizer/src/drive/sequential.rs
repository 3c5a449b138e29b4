//! Sequential geometric programming: the stability window's ends are not
//! monomials of the rim, so each round replaces them by local monomials
//! about the current rim ([`SpinWindow::local_window`]), solves that
//! geometric program within a trust region in `(ln m1, ln r)`, and moves
//! there — the local monomial approximation GPkit uses for signomial
//! programs (Hoburg & Abbeel, "Geometric programming for aircraft design
//! optimization", AIAA J. 52, 2014).
//!
//! A step is taken only where the window exists and its fitted ends
//! predicted the true ones to within a tenth of the step's length (in the
//! logarithms), where the local monomial is still a good model; otherwise
//! the trust region shrinks to a quarter of the step. A step that used the
//! whole trust region doubles it. When a step is shorter than the
//! tolerance the fit is at a fixed point: the window's ends and slopes are
//! exact there, so the program's optimality conditions are the true
//! problem's, and the fit, exact to first order, misses the window at the
//! design's rim by the square of a step that short — far inside the design
//! margin. The caller checks the design against the window at its rim.

use std::cell::Cell;

use super::formulation::{Goal, Tag, formulate};
use super::gp::{Failure, Outcome};
use super::model::{DriveDesign, DriveModel, Limit};
use super::window::{EndFit, LocalWindow, SpinWindow};

/// How the sequence of programs runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SequentialSettings {
    /// Rounds (programs solved) before giving up, at least 1.
    pub max_rounds: usize,
    /// Trust-region radius in `ln m1` and `ln r` of a cold start, `> 0`.
    pub initial_trust: f64,
    /// Trust-region radius when continuing from a neighbouring front point, `> 0`.
    pub warm_trust: f64,
    /// A step shorter than this in `ln m1` and `ln r` ends the sequence, `> 0`.
    pub tolerance: f64,
}

impl Default for SequentialSettings {
    fn default() -> Self {
        SequentialSettings {
            max_rounds: 60,
            initial_trust: 1.0,
            warm_trust: 0.25,
            tolerance: 1e-6,
        }
    }
}

/// The trust region never grows past a factor of e per step.
const MAX_TRUST: f64 = 1.0;
/// A step is taken when the fit missed the window's ends by at most this
/// share of the step.
const ACCEPTED_FIT_ERROR: f64 = 0.1;
/// Below this the trust region has collapsed.
const MIN_TRUST: f64 = 1e-12;
/// Phase 1 stops as soon as every limit holds with this much room …
const FEASIBLE_SCALE: f64 = 0.999;
/// … and the window's fit was this close at the new rim.
const FEASIBLE_FIT_ERROR: f64 = 1e-4;

/// A sequence that reached a fixed point.
#[derive(Debug, Clone)]
pub(crate) struct Converged {
    /// The design at the fixed point.
    pub design: DriveDesign,
    /// The window about its rim.
    pub fit: LocalWindow,
    /// The program's objective there.
    pub objective: f64,
    /// Each limit's multiplier in the last program.
    pub multipliers: Vec<(Limit, f64)>,
}

/// Why a sequence stopped without a fixed point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stall {
    /// clarabel gave no answer.
    Solver(Failure),
    /// No fixed point within [`SequentialSettings::max_rounds`].
    Rounds(usize),
    /// The trust region shrank to nothing: the window's fits never
    /// predicted its ends.
    TrustRegion,
    /// A program continued from a feasible design was infeasible.
    LostFeasibility,
    /// A converged design missed a limit as it is (the stage names it).
    Unverified,
}

/// How a sequence ended.
#[derive(Debug, Clone)]
pub(crate) enum Ending {
    Converged(Box<Converged>),
    /// A program was infeasible; the limits its certificate involves.
    Infeasible(Vec<Limit>),
    Stalled(Stall),
}

/// Counts of the work done, over all sequences.
#[derive(Debug, Default)]
pub(crate) struct Work {
    pub programs: Cell<u64>,
    pub window_fits: Cell<u64>,
}

impl Work {
    fn add(counter: &Cell<u64>) {
        counter.set(counter.get() + 1);
    }
}

/// The sequences of one sizing.
pub(crate) struct Sequences<'a, W: SpinWindow + ?Sized> {
    pub model: DriveModel<'a>,
    pub window: &'a W,
    pub settings: SequentialSettings,
    pub work: Work,
}

/// `|ln(predicted/true)|` of one end, 0 when either is not positive.
fn end_error(fit: &EndFit, centre: &LocalWindow, truth: &EndFit, at: &LocalWindow) -> f64 {
    if fit.value <= 0.0 || truth.value <= 0.0 {
        return 0.0;
    }
    let predicted = fit.value.ln()
        + fit.fraction_exponent * (at.fraction / centre.fraction).ln()
        + fit.radius_exponent * (at.radius / centre.radius).ln();
    (predicted - truth.value.ln()).abs()
}

/// How far the fit about `centre` missed the window's ends at `at`.
fn fit_error(centre: &LocalWindow, at: &LocalWindow) -> f64 {
    let lo = end_error(&centre.lo, centre, &at.lo, at);
    let hi = match (&centre.hi, &at.hi) {
        (Some(fit), Some(truth)) => end_error(fit, centre, truth, at),
        (Some(_), None) | (None, Some(_)) => f64::INFINITY,
        (None, None) => 0.0,
    };
    lo.max(hi)
}

impl<W: SpinWindow + ?Sized> Sequences<'_, W> {
    /// The window fitted about `(fraction, radius)`.
    pub fn fit(&self, fraction: f64, radius: f64) -> Option<LocalWindow> {
        Work::add(&self.work.window_fits);
        self.window.local_window(fraction, radius)
    }

    /// Minimises `goal` from the rim of `start`, with trust region `trust`.
    pub fn run(&self, goal: Goal, start: LocalWindow, trust: f64) -> Ending {
        let m = self.model.total_mass();
        let mut centre = start;
        let mut trust = trust;
        for _ in 0..self.settings.max_rounds {
            let formulation = formulate(&self.model, goal, &centre, trust);
            Work::add(&self.work.programs);
            let optimum = match formulation.program.solve() {
                Outcome::Solved(optimum) => optimum,
                Outcome::Infeasible(tags) => {
                    return Ending::Infeasible(
                        tags.into_iter()
                            .filter_map(|tag| match tag {
                                Tag::Limit(limit) => Some(limit),
                                Tag::Trust => None,
                            })
                            .collect(),
                    );
                }
                Outcome::Failed(failure) => return Ending::Stalled(Stall::Solver(failure)),
            };
            let eq = &formulation.equations;
            let (m1, r) = (optimum.value(eq.m1), optimum.value(eq.r));
            let converged = |centre: LocalWindow| {
                Ending::Converged(Box::new(Converged {
                    design: self.model.design(
                        m1,
                        r,
                        optimum.value(eq.omega),
                        optimum.value(eq.tau),
                    ),
                    fit: centre,
                    objective: optimum.objective,
                    multipliers: optimum
                        .multipliers
                        .iter()
                        .filter_map(|&(tag, multiplier)| match tag {
                            Tag::Limit(limit) => Some((limit, multiplier)),
                            Tag::Trust => None,
                        })
                        .collect(),
                }))
            };
            let fraction = m1 / m;
            let step = (fraction / centre.fraction)
                .ln()
                .abs()
                .max((r / centre.radius).ln().abs());
            if step <= self.settings.tolerance {
                return converged(centre);
            }
            let Some(next) = self.fit(fraction, r) else {
                trust = step / 4.0;
                continue;
            };
            let error = fit_error(&centre, &next);
            if goal == Goal::Feasibility
                && optimum.objective <= FEASIBLE_SCALE
                && error <= FEASIBLE_FIT_ERROR
            {
                return converged(next);
            }
            if error > ACCEPTED_FIT_ERROR * step {
                trust = step / 4.0;
                if trust < MIN_TRUST {
                    return Ending::Stalled(Stall::TrustRegion);
                }
                continue;
            }
            if step >= 0.9 * trust {
                trust = (2.0 * trust).min(MAX_TRUST);
            }
            centre = next;
        }
        Ending::Stalled(Stall::Rounds(self.settings.max_rounds))
    }
}
