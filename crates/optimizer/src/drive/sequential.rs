//! Sequential geometric programming: the stability window's ends are not
//! monomials of the rim, so each round replaces them by local monomials
//! about the current rim ([`SpinWindow::local_window`]), solves that
//! geometric program within a trust region in `(ln m1, ln r)`, and moves
//! there — the local monomial approximation GPkit uses for signomial
//! programs (Hoburg & Abbeel, "Geometric programming for aircraft design
//! optimization", AIAA J. 52, 2014).
//!
//! A step is taken only where the window exists and its fitted ends
//! predicted the true ones to within the step's length (in the
//! logarithms), and it is
//! kept only if the program about the new rim is feasible and reaches no
//! higher an objective; otherwise the trust region shrinks to a quarter of
//! the step. So the objectives fall monotonically and the fits cannot
//! cycle. A step that used the whole trust region doubles it; a step that
//! turns back along the last one (an overshoot across a narrow valley)
//! halves it instead of being taken. When a step is shorter than the
//! tolerance the fit is at a fixed point: the window's ends and slopes are
//! exact there, so the program's optimality conditions are the true
//! problem's, and the fit, exact to first order, misses the window at the
//! design's rim by about the square of a step that short (10⁻¹²), far
//! inside the design margin. The caller checks the design against the fit
//! extended to its rim.
//!
//! Where the optimum is flat — a kept step lowers the objective by no more
//! than rounding (10⁻¹²) while the rim still moves — the rim of the
//! current fit is kept: one more solve holds it there, and its design is
//! the answer.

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

/// An objective within this of the last, relative, has not risen.
const ROUNDING: f64 = 1e-12;
/// The objective has stalled when a kept step lowers it by no more than
/// this, relative.
const STALLED_OBJECTIVE: f64 = 1e-12;
/// How closely the last solve holds the rim to the fit's, in logarithms.
const POLISH_TRUST: f64 = 1e-10;
/// The trust region never grows past a factor of e per step.
const MAX_TRUST: f64 = 1.0;
/// A step is taken when the fit missed the window's ends by at most this
/// share of the step.
const ACCEPTED_FIT_ERROR: f64 = 1.0;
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
    /// Phase 1's scale factor `s` there ([`Goal::Feasibility`]).
    pub scale: Option<f64>,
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
        // A step not yet kept: the centre it left, the objective there and
        // the step's length.
        let mut tentative: Option<(LocalWindow, f64, f64)> = None;
        let mut polishing = false;
        // The last kept step, in (ln w, ln r).
        let mut last_step = (0.0, 0.0);
        for _ in 0..self.settings.max_rounds {
            let formulation = formulate(&self.model, goal, &centre, trust);
            Work::add(&self.work.programs);
            let outcome = formulation.program.solve();
            // A step is kept only if the program about its rim is feasible
            // and reaches no higher an objective than the one it left:
            // the objectives fall monotonically and the fits cannot cycle.
            if let Some((from, value, step)) = tentative.take() {
                let kept = match &outcome {
                    Outcome::Solved(optimum) => optimum.objective <= value * (1.0 + ROUNDING),
                    _ => false,
                };
                if !kept {
                    centre = from;
                    trust = step / 4.0;
                    if trust < MIN_TRUST {
                        return Ending::Stalled(Stall::TrustRegion);
                    }
                    continue;
                }
                if let Outcome::Solved(optimum) = &outcome {
                    // The objective no longer moves while the rim still
                    // does: a flat optimum. Any rim there is as good, so
                    // this one is kept, solved once more held there.
                    if (value - optimum.objective).abs() <= STALLED_OBJECTIVE * value.abs() {
                        polishing = true;
                        trust = POLISH_TRUST;
                        continue;
                    }
                }
            }
            let optimum = match outcome {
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
            let scale = formulation.elastic.map(|s| optimum.value(s));
            let eq = &formulation.equations;
            let (m1, r) = self
                .model
                .clamped_rim(optimum.value(eq.m1), optimum.value(eq.r));
            let converged = |centre: LocalWindow| {
                Ending::Converged(Box::new(Converged {
                    design: self.model.design(
                        m1,
                        r,
                        optimum.value(eq.omega),
                        optimum.value(eq.tau),
                    ),
                    fit: centre,
                    scale,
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
            if step <= self.settings.tolerance || polishing {
                return converged(centre);
            }
            let Some(next) = self.fit(fraction, r) else {
                trust = step / 4.0;
                continue;
            };
            let error = fit_error(&centre, &next);
            if goal == Goal::Feasibility
                && scale.is_some_and(|s| s <= FEASIBLE_SCALE)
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
            // A step back along the last one, about as long: the fits
            // overshoot across a narrow valley, so the step is halved
            // instead of taken.
            let direction = ((fraction / centre.fraction).ln(), (r / centre.radius).ln());
            let along = direction.0 * last_step.0 + direction.1 * last_step.1;
            let (now, before) = (
                direction.0.hypot(direction.1),
                last_step.0.hypot(last_step.1),
            );
            // A short correction back is how a fixed point is approached;
            // a turn back about as long as the last step is an overshoot.
            if along < -0.5 * now * before && now > 0.25 * before {
                trust = step / 2.0;
                last_step = (0.0, 0.0);
                continue;
            }
            if step >= 0.9 * trust {
                trust = (2.0 * trust).min(MAX_TRUST);
            }
            tentative = Some((centre, optimum.objective, step));
            last_step = direction;
            centre = next;
        }
        Ending::Stalled(Stall::Rounds(self.settings.max_rounds))
    }
}
