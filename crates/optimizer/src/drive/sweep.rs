//! The front of installed weight against spin-up time, by ε-constraint
//! on the spin-up time.
//!
//! 1. The lightest installed drive with spin-up within `max_spin_up_time`.
//!    If its program is infeasible, phase 1 minimises the factor `s` by
//!    which every limit but stability must be scaled for a design to
//!    exist: `s ≤ 1` gives a feasible start and the lightest drive is
//!    sought again from there; `s > 1` proves (for the fitted window) that
//!    none exists and names the limits whose multipliers bind.
//! 2. The shortest spin-up any allowed drive reaches, `t_min`.
//! 3. Budgets `ε` from the lightest drive's spin-up time down to
//!    `t_min·e^(2·DESIGN_MARGIN)`, evenly spaced in `ln ε`, each the
//!    lightest drive within it, continued from its neighbour.

use super::formulation::{DESIGN_MARGIN, Goal, SPIN_FLOOR};
use super::model::{DriveDesign, DriveModel, Limit};
use super::sequential::{Converged, Ending, Sequences, SequentialSettings, Stall, Work};
use super::spec::DriveSpec;
use super::window::{LocalWindow, SpinWindow};
use crate::problem::Problem;

/// How the drive front is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveSettings {
    /// Points on the front, at least 1.
    pub points: usize,
    /// The sequential geometric programs.
    pub sequential: SequentialSettings,
}

impl DriveSettings {
    /// The problem file's `front.points`, defaults otherwise.
    pub fn for_problem(problem: &Problem) -> Self {
        DriveSettings {
            points: problem.front.points,
            sequential: SequentialSettings::default(),
        }
    }
}

/// A limit holds with equality when its slack (`ln(bound/value)`) is below this.
pub const ACTIVE_SLACK: f64 = 1e-6;
/// A multiplier below this share of the largest does not bind.
const BINDING_SHARE: f64 = 1e-6;
/// Weight fractions of the scan for a start …
const START_FRACTIONS: usize = 5;
/// … and radii.
const START_RADII: usize = 3;

/// Which computation a stall happened in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Phase 1, looking for any design within the limits.
    Feasibility,
    /// The lightest drive.
    Lightest,
    /// The shortest spin-up.
    Fastest,
    /// Front point `k` (from 1).
    Point(usize),
    /// Checking a converged design against the limits as they are.
    Verification(Limit),
}

/// One design of the front.
#[derive(Debug, Clone, PartialEq)]
pub struct SizedDrive {
    /// The design.
    pub design: DriveDesign,
    /// The limits it meets with equality.
    pub active: Vec<Limit>,
}

/// Why no drive meets the limits.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitsDiagnosis {
    /// The limits that bind in phase 1, most binding first.
    pub limiting: Vec<Limit>,
    /// The factor by which all of them together would have to be relaxed
    /// (`> 1`); `None` when phase 1 itself was infeasible.
    pub factor: Option<f64>,
    /// The design phase 1 ended at: closest to meeting every limit.
    pub closest: Option<DriveDesign>,
}

/// How the sizing ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Sizing {
    /// The front, lightest first.
    Front(Vec<SizedDrive>),
    /// No design meets the limits.
    Infeasible(LimitsDiagnosis),
    /// No rim tried has a stability window at all.
    NoStableRim,
    /// A sequence did not converge.
    Stalled(Stage, Stall),
}

/// What [`size_drive`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveFront {
    /// How it ended.
    pub sizing: Sizing,
    /// Geometric programs solved.
    pub programs: u64,
    /// Window fits computed.
    pub window_fits: u64,
}

/// Sizes the installed drive of `problem` against the stability window
/// `window`; `start` is a rim `(w, r)` known to have a window, if any.
pub fn size_drive<W: SpinWindow + ?Sized>(
    problem: &Problem,
    spec: &DriveSpec,
    window: &W,
    settings: &DriveSettings,
    start: Option<(f64, f64)>,
) -> DriveFront {
    let sequences = Sequences {
        model: DriveModel { problem, spec },
        window,
        settings: settings.sequential,
        work: Work::default(),
    };
    let sizing = front(&sequences, settings.points, start);
    DriveFront {
        sizing,
        programs: sequences.work.programs.get(),
        window_fits: sequences.work.window_fits.get(),
    }
}

fn front<W: SpinWindow + ?Sized>(
    seq: &Sequences<W>,
    points: usize,
    start: Option<(f64, f64)>,
) -> Sizing {
    let start = match start {
        Some((w, r)) => seq.fit(w, r),
        None => find_start(seq),
    };
    let Some(start) = start else {
        return Sizing::NoStableRim;
    };
    let spec = seq.model.spec;
    let settings = seq.settings;
    let lightest_goal = Goal::InstalledMass {
        budget: spec.max_spin_up_time,
    };
    let lightest = match feasibly(seq, lightest_goal, start) {
        Ok(found) => found,
        Err(sizing) => return *sizing,
    };
    let fastest = match seq.run(Goal::SpinUpTime, lightest.fit, settings.warm_trust) {
        Ending::Converged(found) => found,
        Ending::Infeasible(_) => return Sizing::Stalled(Stage::Fastest, Stall::LostFeasibility),
        Ending::Stalled(stall) => return Sizing::Stalled(Stage::Fastest, stall),
    };
    let longest = lightest.design.spin_up_time;
    let shortest = fastest.design.spin_up_time * (2.0 * DESIGN_MARGIN).exp();
    let mut designs = vec![(lightest, spec.max_spin_up_time)];
    if points > 1 && shortest < longest {
        for k in 1..points {
            let budget = if k + 1 == points {
                shortest
            } else {
                longest * (shortest / longest).powf(k as f64 / (points - 1) as f64)
            };
            let goal = Goal::InstalledMass { budget };
            let from = designs.last().map_or(start, |(d, _)| d.fit);
            // Near the short end the neighbour's trust region may not reach
            // a fast enough rim; the fastest design meets every budget.
            let ending = match seq.run(goal, from, settings.warm_trust) {
                Ending::Infeasible(_) => seq.run(goal, fastest.fit, settings.initial_trust),
                ending => ending,
            };
            match ending {
                Ending::Converged(found) => designs.push((found, budget)),
                Ending::Infeasible(_) => {
                    return Sizing::Stalled(Stage::Point(k + 1), Stall::LostFeasibility);
                }
                Ending::Stalled(stall) => return Sizing::Stalled(Stage::Point(k + 1), stall),
            }
        }
    }
    let mut front = Vec::with_capacity(designs.len());
    for (found, budget) in designs {
        match verified(seq, &found, budget) {
            Ok(active) => front.push(SizedDrive {
                design: found.design,
                active,
            }),
            Err(limit) => return Sizing::Stalled(Stage::Verification(limit), Stall::Unverified),
        }
    }
    Sizing::Front(front)
}

/// The best rim of a scan (geometric in `w` and `r`, [`START_FRACTIONS`] ×
/// [`START_RADII`] rims): each with a window is given its lowest spin and
/// the weakest motor that spins it up in `max_spin_up_time`; the lightest
/// such design that meets every limit wins, or, when none does, the one
/// that misses its worst limit by least (phase 1 starts there). `None`
/// when no rim scanned has a window.
fn find_start<W: SpinWindow + ?Sized>(seq: &Sequences<W>) -> Option<LocalWindow> {
    let model = &seq.model;
    let bounds = &model.problem.wheel;
    let (w, r) = (bounds.weight_fraction, bounds.radius);
    let lightest = w.lo.max(1e-3 * w.hi);
    let along = |lo: f64, hi: f64, k: usize, n: usize| {
        hi * (lo / hi).powf(k as f64 / (n - 1).max(1) as f64)
    };
    let floor = SPIN_FLOOR * model.spin_scale();
    let m = model.total_mass();
    let kp = bounds.shape.polar_factor();
    let max_spin_up_time = model.spec.max_spin_up_time;
    // (meets every limit, −weight or worst slack, rim)
    let mut best: Option<(bool, f64, (f64, f64))> = None;
    for i in 0..START_FRACTIONS {
        for j in 0..START_RADII {
            let (fraction, radius) = (
                along(lightest, w.hi, i, START_FRACTIONS),
                along(r.lo, r.hi, j, START_RADII),
            );
            let Some((lo, hi)) = seq.window.spin_window(fraction, radius) else {
                continue;
            };
            let spin = (lo * (2.0 * DESIGN_MARGIN).exp()).max(floor).min(hi);
            let rim_mass = fraction * m;
            let torque = kp * rim_mass * radius * radius * spin / max_spin_up_time;
            let design = model.design(rim_mass, radius, spin, torque);
            let worst = model
                .slacks(&design, Some((lo, hi)), max_spin_up_time)
                .iter()
                .map(|(_, slack)| *slack)
                .fold(f64::INFINITY, f64::min);
            let candidate = if worst >= 0.0 {
                (true, -design.total_weight(), (fraction, radius))
            } else {
                (false, worst, (fraction, radius))
            };
            let better = best.is_none_or(|b| (candidate.0, candidate.1) > (b.0, b.1));
            if better {
                best = Some(candidate);
            }
        }
    }
    let (_, _, (fraction, radius)) = best?;
    seq.fit(fraction, radius)
}

/// `goal` from `start`, through phase 1 when its first program is
/// infeasible; `Err` is how the sizing ends instead.
fn feasibly<W: SpinWindow + ?Sized>(
    seq: &Sequences<W>,
    goal: Goal,
    start: LocalWindow,
) -> Result<Box<Converged>, Box<Sizing>> {
    let trust = seq.settings.initial_trust;
    match seq.run(goal, start, trust) {
        Ending::Converged(found) => return Ok(found),
        Ending::Infeasible(_) => {}
        Ending::Stalled(stall) => return Err(Box::new(Sizing::Stalled(Stage::Lightest, stall))),
    }
    let phase_one = match seq.run(Goal::Feasibility, start, trust) {
        Ending::Converged(found) => found,
        Ending::Infeasible(limiting) => {
            return Err(Box::new(Sizing::Infeasible(LimitsDiagnosis {
                limiting,
                factor: None,
                closest: None,
            })));
        }
        Ending::Stalled(stall) => {
            return Err(Box::new(Sizing::Stalled(Stage::Feasibility, stall)));
        }
    };
    let scale = phase_one.scale.unwrap_or(f64::INFINITY);
    if scale > 1.0 {
        let largest = phase_one
            .multipliers
            .iter()
            .map(|m| m.1)
            .fold(0.0, f64::max);
        let mut binding: Vec<(Limit, f64)> = phase_one
            .multipliers
            .iter()
            .copied()
            .filter(|m| m.1 > BINDING_SHARE * largest)
            .collect();
        binding.sort_by(|a, b| b.1.total_cmp(&a.1));
        return Err(Box::new(Sizing::Infeasible(LimitsDiagnosis {
            limiting: binding.into_iter().map(|m| m.0).collect(),
            factor: Some(scale),
            closest: Some(phase_one.design),
        })));
    }
    match seq.run(goal, phase_one.fit, trust) {
        Ending::Converged(found) => Ok(found),
        Ending::Infeasible(_) => Err(Box::new(Sizing::Stalled(
            Stage::Lightest,
            Stall::LostFeasibility,
        ))),
        Ending::Stalled(stall) => Err(Box::new(Sizing::Stalled(Stage::Lightest, stall))),
    }
}

/// The limits a converged design meets with equality, after checking that
/// it meets every limit as it is, and the window: computed at the fit's
/// rim and extended to the design's (at most the sequence's tolerance
/// away) by its slopes, which misses the window there by about the square
/// of that distance, far inside the design margin. `Err` names a limit it
/// misses.
fn verified<W: SpinWindow + ?Sized>(
    seq: &Sequences<W>,
    found: &Converged,
    budget: f64,
) -> Result<Vec<Limit>, Limit> {
    let (design, wheel) = (&found.design, &found.design.wheel);
    let window = found.fit.at(wheel.fraction, wheel.radius);
    let slacks = seq.model.slacks(design, Some(window), budget);
    if let Some((limit, _)) = slacks
        .iter()
        .find(|(_, slack)| slack.is_nan() || *slack < 0.0)
    {
        return Err(*limit);
    }
    let mut active: Vec<Limit> = slacks
        .into_iter()
        .filter(|(_, slack)| *slack <= ACTIVE_SLACK)
        .map(|(limit, _)| limit)
        .collect();
    active.sort();
    Ok(active)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::drive::window::SampledWindow;

    #[test]
    fn a_sequence_cut_short_is_a_stall_that_says_where() {
        let text = include_str!("../../../../problems/container-drive.toml");
        let problem = Problem::from_toml_str(text).unwrap();
        let spec = problem.drive.unwrap();
        let window = SampledWindow::new(&problem);
        let settings = DriveSettings {
            points: 3,
            sequential: SequentialSettings {
                max_rounds: 1,
                ..SequentialSettings::default()
            },
        };
        let front = size_drive(&problem, &spec, &window, &settings, None);
        assert_eq!(
            front.sizing,
            Sizing::Stalled(Stage::Lightest, Stall::Rounds(1))
        );
        assert_eq!(front.programs, 1);
    }
}
