//! Sizing a wheel whose spin axis is a design variable, against
//! requirements on the coupled motion (`stability.coupled`): Eqs. (1) and
//! (2) together, one polynomial of degree 8 ([`model::coupled`]).
//!
//! The front is an ε-constraint sweep over the wheel's weight, as for the
//! pitch axis ([`crate::solver`]). At each weight:
//!
//! * **spin**, exactly: at fixed radius and axis the polynomial is affine
//!   in `H²`, so the spins meeting each requirement at an envelope point
//!   are a finite union of intervals, from the boundary crossings of its
//!   roots ([`stability::affine_family`]); the least spin in their
//!   intersection is the cheapest ([`sizing`]);
//! * **radius and tilt angles**, searched: a grid of the free angles, then
//!   Nelder–Mead and a compass search, continued from the neighbouring
//!   weight ([`search`]). The front is therefore reported as searched, not
//!   proven globally optimal ([`crate::solver::Optimality::Searched`]);
//! * **envelope**, by the exchange method: the searches see the points
//!   found critical so far, each answer is checked on a grid and every
//!   point it misses learned;
//! * **certificate** ([`certify`]), on other threads while the sweep goes
//!   on: along the pitch axis every coupled requirement is proven over the
//!   continuous envelope, of both quartics; off it, it is only sampled, on
//!   a denser grid. A design whose certificate finds a failing point is
//!   solved again once the sweep is done, with every point any
//!   certificate found failing learned; one that cannot be decided is
//!   left out.
//!
//! The lightest wheel is the least weight at which some radius and axis
//! needs no more than the tip speed's spin, found by a scan upward from
//! the lightest allowed and bisection.

mod axes;
mod certify;

pub(crate) use certify::along_pitch;
mod search;
mod sizing;

use std::sync::Mutex;
use std::sync::atomic::Ordering;
use std::time::Instant;

use model::{Mode, SpinAxis, Wheel};
use rayon::prelude::*;

use crate::envelope::EnvelopePoint;
use crate::problem::Problem;
use crate::requirement::Kind;
use crate::solver::{
    CoupledReport, Diagnosis, FrontPoint, Info, ModeReport, Optimality, Progress, Solution,
    SolveSettings, Status,
};

use search::Objective;
use sizing::{CoupledSizing, Design};

/// Times the lightest wheel is sought again after its certificate found a
/// point the sizing had missed.
const LIGHTEST_ROUNDS: usize = 8;

/// Rounds of solving again the designs whose certificates failed, each
/// with the points the last round's certificates found failing learned.
const REPAIR_ROUNDS: usize = 3;

/// Spins at which the diagnosis of an infeasible problem tries the
/// heaviest wheel, evenly in `x = (ω1/ω_tip)²`.
const DIAGNOSIS_SPINS: usize = 16;

/// Whether a problem is sized here: its axis is not the pitch axis, or it
/// states requirements on the coupled motion.
pub fn applies(problem: &Problem) -> bool {
    !problem.wheel.axis.is_pitch() || problem.stability.coupled.is_some()
}

fn info(sizing: &CoupledSizing, started: Instant, critical_points: usize) -> Info {
    Info {
        seconds: started.elapsed().as_secs_f64(),
        margin_evaluations: sizing.evaluations.load(Ordering::Relaxed),
        proof_boxes: sizing.proof_boxes.load(Ordering::Relaxed),
        proofs: sizing.proofs.load(Ordering::Relaxed),
        critical_points: critical_points as u64,
    }
}

/// The Pareto front of a problem with a free or tilted spin axis, or
/// coupled requirements.
pub(crate) fn solve(
    problem: &Problem,
    settings: &SolveSettings,
    progress: &dyn Progress,
) -> Solution {
    let started = Instant::now();
    let sizing = CoupledSizing::new(problem, settings);
    let mut set = sizing.corners();
    // The lightest wheel's certificate is checked at once: a point its
    // dense check finds failing raises the lightest weight.
    let mut first = None;
    for _ in 0..LIGHTEST_ROUNDS {
        let Some(lightest) = sizing.lightest(&mut set) else {
            break;
        };
        match sizing.front_point(&lightest) {
            Ok(point) => {
                first = Some((lightest, point));
                break;
            }
            Err(Some((delta, l))) => {
                if !sizing.learn(&mut set, sizing.point(delta, sizing.scales.length / l)) {
                    // A point the sizing already met: its spin set there was
                    // not exact enough. A slightly faster spin may do.
                    first = nudged(&sizing, &lightest);
                    break;
                }
            }
            Err(None) => break,
        }
    }
    let Some((lightest, lightest_point)) = first else {
        let diagnosis = diagnose(&sizing, &set);
        return Solution {
            status: Status::Infeasible(diagnosis),
            points: Vec::new(),
            optimality: Optimality::Searched,
            info: info(&sizing, started, set.len()),
        };
    };
    let fractions = crate::solver::sweep(
        lightest.fraction,
        problem.wheel.weight_fraction.hi,
        settings.points,
    );
    let total = 2 * fractions.len();
    let steps = Mutex::new(0usize);
    let step = || {
        let mut done = steps.lock().expect("no panics hold the lock");
        *done += 1;
        progress.step(*done, total);
    };
    let proven: Mutex<Vec<(usize, certify::Certified)>> = Mutex::new(vec![(0, Ok(lightest_point))]);
    let mut designs: Vec<(usize, Design)> = vec![(0, lightest)];
    step();
    step();
    // Each weight is searched on the points that decided its neighbour.
    let mut deciding = sizing.deciding(&set, &lightest);
    rayon::scope(|scope| {
        let mut last = Some(lightest);
        for (index, &w) in fractions.iter().enumerate().skip(1) {
            let design = sizing.design_at(&mut deciding, w, last.map(|d| d.coords));
            for &p in &deciding {
                sizing.learn(&mut set, p);
            }
            if let Some(d) = &design {
                deciding = sizing.deciding(&deciding, d);
            }
            step();
            let Some(d) = design else {
                step();
                continue;
            };
            // ε-constraint: a heavier wheel that needs no less energy is
            // dominated.
            if last.is_some_and(|l| d.energy() >= l.energy()) {
                step();
                continue;
            }
            last = Some(d);
            designs.push((index, d));
            let (sizing, proven, step) = (&sizing, &proven, &step);
            scope.spawn(move |_| {
                let point = sizing.front_point(&d);
                proven
                    .lock()
                    .expect("no panics hold the lock")
                    .push((index, point));
                step();
            });
        }
    });
    let mut points: Vec<(usize, FrontPoint)> = Vec::new();
    let mut failed: Vec<(usize, Design)> = Vec::new();
    for (index, result) in proven.into_inner().expect("no panics hold the lock") {
        match result {
            Ok(point) => points.push((index, point)),
            Err(at) => {
                if let Some((delta, l)) = at {
                    sizing.learn(&mut set, sizing.point(delta, sizing.scales.length / l));
                }
                failed.extend(designs.iter().find(|(i, _)| *i == index));
            }
        }
    }
    // Every point a certificate found failing is learned before any design
    // is solved again (neighbouring weights tend to fail near each other),
    // so the repairs of a round are independent and run in parallel; one
    // whose certificate fails again is tried in the next round.
    for _ in 0..REPAIR_ROUNDS {
        if failed.is_empty() {
            break;
        }
        let repaired: Vec<(usize, Design, certify::Certified)> = failed
            .par_iter()
            .filter_map(|&(index, d)| {
                let mut learned = set.clone();
                let repaired = sizing.design_at(&mut learned, d.fraction, Some(d.coords))?;
                Some((index, repaired, sizing.front_point(&repaired)))
            })
            .collect();
        failed.clear();
        for (index, repaired, result) in repaired {
            match result {
                Ok(point) => points.push((index, point)),
                Err(Some((delta, l))) => {
                    if sizing.learn(&mut set, sizing.point(delta, sizing.scales.length / l)) {
                        failed.push((index, repaired));
                    } else if let Some((_, point)) = nudged(&sizing, &repaired) {
                        points.push((index, point));
                    }
                }
                Err(None) => {}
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
    Solution {
        status: Status::Optimal,
        points: kept,
        optimality: Optimality::Searched,
        info: info(&sizing, started, set.len()),
    }
}

/// The design with its spin raised, by 10⁻⁹ of `x = (ω1/ω_tip)²` and then
/// fourfold steps up to [`MAX_NUDGE`], until its certificate holds; `None`
/// when none does within the tip speed. For a design whose certificate
/// fails at a point its sizing already met: there the spin set's edge was
/// not exact, and the design sits just outside it.
fn nudged(sizing: &CoupledSizing, d: &Design) -> Option<(Design, FrontPoint)> {
    let mut step = 1e-9;
    while step <= MAX_NUDGE {
        let x_min = d.x_min * (1.0 + step);
        if x_min > 1.0 {
            return None;
        }
        let raised = Design { x_min, ..*d };
        if let Ok(point) = sizing.front_point(&raised) {
            return Some((raised, point));
        }
        step *= 4.0;
    }
    None
}

/// The largest relative rise of `x` a nudge tries (its energy costs as
/// much, relatively).
const MAX_NUDGE: f64 = 1e-3;

/// Why no design exists: the heaviest wheel at the radius and axis that
/// came closest to the tip speed, at the spin where its worst failing
/// requirement comes closest to being met (sampled).
fn diagnose(sizing: &CoupledSizing, set: &[sizing::Point]) -> Diagnosis {
    let w = sizing.problem.wheel.weight_fraction.hi;
    let closest = sizing
        .search(set, w, Objective::SpinRatio, None)
        .or_else(|| sizing.evaluate(set, w, [1.0, 0.0, 0.0]));
    let shape = sizing.problem.wheel.shape;
    let requirement = sizing.requirements[0].requirement;
    let mut best: Option<(f64, EnvelopePoint, Wheel, SpinAxis, Kind)> = None;
    if let Some(d) = closest {
        for k in 0..=DIAGNOSIS_SPINS {
            let x = k as f64 / DIAGNOSIS_SPINS as f64;
            let wheel = Design { x_min: x, ..d }.wheel(shape);
            let (decay, damping) = sizing.worst_cases(&wheel, &d.axis);
            for r in &sizing.requirements {
                let required = r.requirement;
                let worst = if required.kind == Kind::Damping {
                    damping
                } else {
                    decay
                };
                let value = required.express(worst.value);
                if required.met_by(value) {
                    continue;
                }
                // Shortfall relative to the requirement, larger is better.
                let score = if required.kind.larger_is_better() {
                    value / required.value.max(f64::MIN_POSITIVE)
                } else {
                    required.value / value
                };
                if best.is_none_or(|b| score > b.0) {
                    best = Some((
                        score,
                        EnvelopePoint { value, ..worst },
                        wheel,
                        d.axis,
                        required.kind,
                    ));
                }
            }
        }
    }
    let (worst, wheel, axis, kind) = match best {
        Some((_, worst, wheel, axis, kind)) => (worst, wheel, axis, kind),
        None => (
            EnvelopePoint {
                value: f64::NAN,
                drag_to_weight: f64::NAN,
                cable_length: f64::NAN,
            },
            Wheel::none(),
            SpinAxis::Pitch,
            requirement.kind,
        ),
    };
    let requirement = sizing
        .requirements
        .iter()
        .map(|r| r.requirement)
        .find(|r| r.kind == kind)
        .unwrap_or(requirement);
    Diagnosis {
        mode: Mode::Lateral,
        requirement,
        worst,
        best_value: worst.value,
        best_wheel: wheel,
        stable_cables: Vec::new(),
        coupled_axis: Some(axis.unit_vector()),
        conflict: None,
    }
}

/// The coupled report of one wheel about one axis, for `check`: worst
/// cases and a verdict on every coupled requirement of the problem.
pub fn check_coupled(problem: &Problem, wheel: &Wheel, axis: &SpinAxis) -> (CoupledReport, Info) {
    let started = Instant::now();
    let settings = SolveSettings::for_problem(problem);
    let sizing = CoupledSizing::new(problem, &settings);
    let report = sizing.coupled_report(wheel, axis);
    (report, info(&sizing, started, 0))
}

/// Both modes' reports off the pitch axis, where neither exists apart.
pub(crate) fn undefined_modes() -> (ModeReport, ModeReport) {
    (
        certify::undefined(Mode::Lateral),
        certify::undefined(Mode::Longitudinal),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_design_just_outside_its_spin_set_is_nudged_inside_it() {
        let problem =
            Problem::from_toml_str(include_str!("../../../../problems/container-tilted.toml"))
                .unwrap();
        let settings = SolveSettings::for_problem(&problem);
        let sizing = CoupledSizing::new(&problem, &settings);
        let mut set = sizing.corners();
        let w = 0.5 * (problem.wheel.weight_fraction.lo + problem.wheel.weight_fraction.hi);
        let d = sizing
            .design_at(&mut set, w, None)
            .expect("a design at mid weight");
        assert!(d.x_min < 0.5, "well inside the tip speed: {}", d.x_min);
        // 1e-4 too slow: its certificate fails where the spin set's edge is.
        let slow = Design {
            x_min: d.x_min * (1.0 - 1e-4),
            ..d
        };
        assert!(sizing.front_point(&slow).is_err());
        let (raised, point) = nudged(&sizing, &slow).expect("a faster spin holds");
        assert!(raised.x_min > slow.x_min && raised.x_min <= slow.x_min * (1.0 + MAX_NUDGE));
        assert!(point.coupled.as_ref().unwrap().holds());
        // A design that holds is raised by the first step only.
        if sizing.front_point(&d).is_ok() {
            let (same, _) = nudged(&sizing, &d).unwrap();
            assert_eq!(same.x_min, d.x_min * (1.0 + 1e-9));
        }
    }
}
