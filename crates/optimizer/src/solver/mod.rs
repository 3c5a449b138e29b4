//! The Pareto front between wheel weight and spin energy.
//!
//! * The lightest feasible wheel is found first ([`lightest`]), globally
//!   by branch and bound where the problem allows it.
//! * The front is an ε-constraint sweep of wheel weight from it to the
//!   heaviest allowed; each point is the minimum-energy design at its
//!   weight ([`design`]), started from its neighbour's radius.
//! * Worst cases over the envelope are tracked by the exchange method
//!   ([`exchange`]): the searches see only the envelope points found
//!   critical so far, each answer is checked over the whole continuous
//!   envelope by sampling and then by proof, and any point it fails at is
//!   learned and the answer sought again.
//! * Every front point is then certified ([`certify`]): each mode's worst
//!   cases of every margin, and each requirement proven with the tightest
//!   bound the proof reaches, on another thread while the sweep goes on.
//! * An infeasible problem is diagnosed ([`diagnose`]).

mod certify;
pub(crate) use certify::active_limits;
mod design;
mod diagnose;
mod exchange;
mod lightest;
pub mod settings;
mod sizing;
pub mod solution;

use std::sync::Mutex;
use std::sync::atomic::Ordering;
use std::time::Instant;

use crate::problem::Problem;

pub use settings::{SettingsError, SolveSettings};
use sizing::{Sizing, Tilings};
pub use solution::{
    Active, Conflict, CoupledCheck, CoupledReport, CoupledVerdict, Diagnosis, FrontPoint, Info,
    ModeReport, Optimality, PROOF_METHOD, Proof, RequirementCheck, SAMPLED_METHOD, Sampled,
    Solution, Status, Verdict,
};

/// The solver could not start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// A setting is out of range.
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// A problem with `wheel.axis` off the pitch axis or
    /// `stability.coupled`, given to a function that sizes pitch-axis
    /// wheels only; [`solve`] sizes it.
    #[error(
        "wheel.axis or stability.coupled: only a full solve sizes a wheel off the pitch axis or \
         against the coupled motion, not a single weight or the lightest wheel alone"
    )]
    PitchAxisOnly,
}

/// Told how far a solve has got.
pub trait Progress: Sync {
    /// `done` of `total` steps are finished (a step is a front point's
    /// design or its certificate).
    fn step(&self, done: usize, total: usize);
}

impl<F: Fn(usize, usize) + Sync> Progress for F {
    fn step(&self, done: usize, total: usize) {
        self(done, total)
    }
}

/// Fractions from `lightest` to `hi`, `n` of them, both ends included.
pub(crate) fn sweep(lightest: f64, hi: f64, n: usize) -> Vec<f64> {
    if n == 1 || lightest >= hi {
        return vec![lightest];
    }
    (0..n)
        .map(|i| {
            if i + 1 == n {
                hi
            } else {
                lightest + (hi - lightest) * i as f64 / (n - 1) as f64
            }
        })
        .collect()
}

fn info(sizing: &Sizing, started: Instant, critical_points: usize) -> Info {
    Info {
        seconds: started.elapsed().as_secs_f64(),
        margin_evaluations: sizing.evaluations.load(Ordering::Relaxed),
        proof_boxes: sizing.proof_boxes.load(Ordering::Relaxed),
        proofs: sizing.proofs.load(Ordering::Relaxed),
        critical_points: critical_points as u64,
    }
}

/// Computes the Pareto front of `problem`.
pub fn solve(
    problem: &Problem,
    settings: &SolveSettings,
    progress: &dyn Progress,
) -> Result<Solution, SolveError> {
    settings.validate()?;
    // A spin axis to choose, or requirements on the coupled motion: the
    // degree-8 sizing of `crate::coupled`.
    if crate::coupled::applies(problem) {
        return Ok(crate::coupled::solve(problem, settings, progress));
    }
    let started = Instant::now();
    let sizing = Sizing::new(problem, settings);
    let mut set = sizing.corners();
    let Some(lightest) = sizing.lightest(&mut set) else {
        let diagnosis = sizing.diagnose();
        return Ok(Solution {
            status: Status::Infeasible(diagnosis),
            points: Vec::new(),
            optimality: Optimality::Searched,
            info: info(&sizing, started, set.len()),
        });
    };

    let n = settings.points;
    let fractions = sweep(
        lightest.best.candidate.fraction,
        problem.wheel.weight_fraction.hi,
        n,
    );
    let total = 2 * fractions.len();
    let steps = Mutex::new(0usize);
    let step = || {
        let mut done = steps.lock().expect("no panics hold the lock");
        *done += 1;
        progress.step(*done, total);
    };
    // The sweep runs in order, each design started from its neighbour's
    // radius and checked on the sampling grid; each is then proven on
    // another thread while the sweep goes on. A proof that finds a point
    // the grid missed sends its weight back to be solved again, after the
    // sweep, with that point learned.
    let proven: Mutex<Vec<(usize, certify::Certified)>> =
        Mutex::new(vec![(0, Ok(lightest.point.clone()))]);
    // Each proof starts from the boxes of the lightest design's (proven
    // one at a time before the sweep): the sweep's proofs run in any
    // order, so none keeps its own for another.
    let tilings = sizing.tilings.frozen();
    let mut designs: Vec<(usize, f64, sizing::Candidate)> = Vec::new();
    let mut gaps: Vec<Option<f64>> = vec![lightest.best.gap];
    step();
    step();
    rayon::scope(|scope| {
        let mut hint = Some(lightest.best.candidate.radius);
        let mut last_energy = lightest.best.candidate.energy;
        for (index, &w) in fractions.iter().enumerate().skip(1) {
            let design = sizing.min_energy_sampled(&mut set, w, hint);
            step();
            let Some(best) = design else {
                step();
                continue;
            };
            gaps.push(best.gap);
            let c = best.candidate;
            hint = Some(c.radius);
            // ε-constraint: a heavier wheel that needs no less energy is
            // dominated.
            if c.energy >= last_energy {
                step();
                continue;
            }
            last_energy = c.energy;
            designs.push((index, w, c));
            let (sizing, proven, step, tilings) = (&sizing, &proven, &step, &tilings);
            scope.spawn(move |_| {
                let point = sizing.front_point(&c, tilings);
                proven
                    .lock()
                    .expect("no panics hold the lock")
                    .push((index, point));
                step();
            });
        }
    });
    let mut points: Vec<(usize, FrontPoint)> = Vec::new();
    // Repaired in the sweep's order, not the order the threads finished
    // in: each repair's proofs keep their boxes for the next.
    let mut proven = proven.into_inner().expect("no panics hold the lock");
    proven.sort_by_key(|&(index, _)| index);
    for (index, result) in proven {
        match result {
            Ok(point) => points.push((index, point)),
            Err(at) => {
                if let Some((delta, l)) = at {
                    sizing.learn(&mut set, sizing.point_at_length(delta, l));
                }
                let Some(&(_, w, c)) = designs.iter().find(|d| d.0 == index) else {
                    continue;
                };
                if let Some((_, point)) = sizing.min_energy_verified(&mut set, w, Some(c.radius)) {
                    points.push((index, point));
                }
            }
        }
    }
    points.sort_by_key(|&(index, _)| index);
    // A repaired point that needs more energy than a heavier one is
    // dominated after all.
    let mut kept: Vec<FrontPoint> = Vec::new();
    for (_, point) in points.into_iter().rev() {
        if kept
            .last()
            .is_none_or(|heavier| point.spin_energy > heavier.spin_energy)
        {
            kept.push(point);
        }
    }
    kept.reverse();
    let optimality = match (sizing.monotone, lightest.lower_bound) {
        (true, Some(bound)) if gaps.iter().all(Option::is_some) => {
            let weight_gap = 1.0 - bound / lightest.best.candidate.fraction.max(f64::MIN_POSITIVE);
            let energy_gap = gaps.iter().flatten().fold(0.0_f64, |a, &g| a.max(g));
            Optimality::Proven {
                gap: weight_gap.max(energy_gap).max(0.0),
            }
        }
        _ => Optimality::Searched,
    };
    Ok(Solution {
        status: Status::Optimal,
        points: kept,
        optimality,
        info: info(&sizing, started, set.len()),
    })
}

/// The minimum-energy design at one wheel weight fraction `w`, certified
/// like a front point; `None` when no allowed radius and spin meets the
/// requirements at that weight.
pub fn design_at_weight(
    problem: &Problem,
    settings: &SolveSettings,
    fraction: f64,
) -> Result<Option<FrontPoint>, SolveError> {
    settings.validate()?;
    if crate::coupled::applies(problem) {
        return Err(SolveError::PitchAxisOnly);
    }
    let sizing = Sizing::new(problem, settings);
    let mut set = sizing.corners();
    Ok(sizing
        .min_energy_verified(&mut set, fraction, None)
        .map(|(_, point)| point))
}

/// The lightest feasible wheel, certified like a front point, or the
/// diagnosis of why there is none.
pub fn lightest_design(
    problem: &Problem,
    settings: &SolveSettings,
) -> Result<Result<FrontPoint, Diagnosis>, SolveError> {
    settings.validate()?;
    if crate::coupled::applies(problem) {
        return Err(SolveError::PitchAxisOnly);
    }
    let sizing = Sizing::new(problem, settings);
    let mut set = sizing.corners();
    Ok(match sizing.lightest(&mut set) {
        Some(l) => Ok(l.point),
        None => Err(sizing.diagnose()),
    })
}

/// Both modes' worst cases and verdicts for one wheel, and what they cost.
pub(crate) fn mode_reports(
    problem: &Problem,
    wheel: &model::Wheel,
) -> (ModeReport, ModeReport, Info) {
    let started = Instant::now();
    let settings = SolveSettings::for_problem(problem);
    let sizing = Sizing::new(problem, &settings);
    let inertias = sizing.inertias(wheel.fraction, wheel.radius);
    let h = inertias.polar * wheel.spin * sizing.scales.time;
    let s = if inertias.roll > 0.0 {
        h * h / inertias.roll
    } else {
        0.0
    };
    let tilings = Tilings::default();
    let lateral = sizing.mode_report(model::Mode::Lateral, wheel, &inertias, s, &tilings);
    let longitudinal = sizing.mode_report(model::Mode::Longitudinal, wheel, &inertias, s, &tilings);
    (lateral, longitudinal, info(&sizing, started, 0))
}
