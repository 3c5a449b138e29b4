//! Sizing the whole installed wheel — rim, motor, energy store, housing
//! and bearing load — as a geometric program (the `[drive]` section).
//!
//! The drive's relations ([`model`]) are monomials and posynomials of the
//! rim mass `m1`, radius `r`, spin `ω` and motor torque `τ`, so with the
//! stability window's ends written as local monomials of `(m1, r)` each
//! design is a geometric program, convex in the logarithms of the
//! variables, solved with clarabel's exponential cones ([`gp`]). The
//! window is refitted about each new rim until nothing moves
//! ([`sequential`]); the front of installed weight against spin-up time is
//! an ε-constraint sweep over the spin-up time ([`sweep`]).
//!
//! The drive's non-rim masses sit at the box's centre and are part of the
//! load's weight, so stability depends on the rim `(w, r, ω)` exactly as
//! without a drive. The window used here is **sampled**
//! ([`window::SampledWindow`]); every design's rim is then proven to meet
//! the requirements over the continuous envelope ([`certify`]), and a
//! design whose proof fails is not reported.
//!
//! ```
//! use slungwheel_optimizer::drive::{self, DriveSettings, DriveStatus};
//! use slungwheel_optimizer::problem::Problem;
//!
//! let text = include_str!("../../../../problems/container-drive.toml");
//! let problem = Problem::from_toml_str(text).unwrap();
//! let spec = problem.drive.unwrap();
//! let settings = DriveSettings { points: 3, ..DriveSettings::for_problem(&problem) };
//! let solution = drive::solve(&problem, &spec, &settings).unwrap();
//! assert_eq!(solution.status, DriveStatus::Optimal);
//! let lightest = &solution.points[0].design;
//! assert!(lightest.spin_up_time <= spec.max_spin_up_time);
//! assert!(lightest.total_weight() > lightest.rim_weight);
//! ```

pub mod certify;
pub mod formulation;
pub mod gp;
pub mod model;
pub mod sequential;
pub mod spec;
pub mod sweep;
pub mod window;

use std::time::Instant;

use rayon::prelude::*;

pub use model::{DriveDesign, DriveModel, Limit};
pub use sequential::{SequentialSettings, Stall};
pub use spec::{DriveSpec, Supply};
pub use sweep::{
    DriveFront, DriveSettings, LimitsDiagnosis, SizedDrive, Sizing, Stage, size_drive,
};
pub use window::{EndFit, LocalWindow, SampledWindow, SpinWindow};

use crate::problem::Problem;
use crate::{Diagnosis, Info, ModeReport, SolveError, SolveSettings, Status};

/// One design of the drive front with its rim's proofs.
#[derive(Debug, Clone, PartialEq)]
pub struct DrivePoint {
    /// The design.
    pub design: DriveDesign,
    /// The limits it meets with equality.
    pub active: Vec<Limit>,
    /// The lateral mode's worst cases and proofs.
    pub lateral: ModeReport,
    /// The longitudinal mode's.
    pub longitudinal: ModeReport,
}

/// Why no drive exists.
#[derive(Debug, Clone, PartialEq)]
pub enum DriveDiagnosis {
    /// No rim at all meets the stability requirements: the rim solver's diagnosis.
    Stability(Diagnosis),
    /// Rims that are stable exist, but none with a drive within the limits.
    Limits(LimitsDiagnosis),
}

/// How a drive sizing ended.
#[derive(Debug, Clone, PartialEq)]
pub enum DriveStatus {
    /// The front was found.
    Optimal,
    /// No design meets the requirements.
    Infeasible(DriveDiagnosis),
    /// A sequence of programs did not converge, or clarabel stopped
    /// without an answer: where, and why.
    Stalled(Stage, Stall),
}

/// What [`solve`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveSolution {
    /// How it ended.
    pub status: DriveStatus,
    /// The front, lightest installed weight first; empty unless optimal.
    pub points: Vec<DrivePoint>,
    /// Designs sized but left out because their rim's proof failed (the
    /// sampled window let through a rim the proof refutes or cannot decide).
    pub unproven: usize,
    /// Geometric programs solved.
    pub programs: u64,
    /// Window fits computed.
    pub window_fits: u64,
    /// What proving the rims cost (its `seconds` is the whole sizing's
    /// wall time).
    pub info: Info,
}

/// The drive front of `problem` with its `[drive]` `spec`, against the
/// sampled stability window, every design's rim proven.
pub fn solve(
    problem: &Problem,
    spec: &DriveSpec,
    settings: &DriveSettings,
) -> Result<DriveSolution, SolveError> {
    let started = Instant::now();
    let window = SampledWindow::new(problem);
    let mut sized = size_drive(problem, spec, &window, settings, None);
    let mut diagnosis = None;
    if sized.sizing == Sizing::NoStableRim {
        // The scan of rims found no window; the rim solver either finds
        // one to start from or says why there is none.
        let rims = crate::solve(
            problem,
            &SolveSettings::for_problem(problem),
            &|_: usize, _: usize| {},
        )?;
        match (rims.status, rims.points.first()) {
            (Status::Infeasible(why), _) => diagnosis = Some(why),
            (Status::Optimal, Some(rim)) => {
                let start = (rim.wheel.fraction, rim.wheel.radius);
                sized = size_drive(problem, spec, &window, settings, Some(start));
            }
            (Status::Optimal, None) => {}
        }
    }
    let mut unproven = 0;
    let mut info = Info::default();
    let (status, points) = match (sized.sizing, diagnosis) {
        (_, Some(why)) => (
            DriveStatus::Infeasible(DriveDiagnosis::Stability(why)),
            Vec::new(),
        ),
        (Sizing::Front(front), None) => {
            let certified: Vec<(Option<DrivePoint>, Info)> = front
                .into_par_iter()
                .map(|sized| {
                    let (lateral, longitudinal, cost) =
                        certify::certify(problem, &sized.design.wheel);
                    let proven = lateral.met() && longitudinal.met();
                    let point = proven.then_some(DrivePoint {
                        design: sized.design,
                        active: sized.active,
                        lateral,
                        longitudinal,
                    });
                    (point, cost)
                })
                .collect();
            for (_, cost) in &certified {
                info.margin_evaluations += cost.margin_evaluations;
                info.proofs += cost.proofs;
                info.proof_boxes += cost.proof_boxes;
            }
            unproven = certified.iter().filter(|(p, _)| p.is_none()).count();
            let points = certified.into_iter().filter_map(|(p, _)| p).collect();
            (DriveStatus::Optimal, points)
        }
        (Sizing::Infeasible(why), None) => (
            DriveStatus::Infeasible(DriveDiagnosis::Limits(why)),
            Vec::new(),
        ),
        (Sizing::NoStableRim, None) => (
            DriveStatus::Stalled(Stage::Feasibility, Stall::LostFeasibility),
            Vec::new(),
        ),
        (Sizing::Stalled(stage, stall), None) => (DriveStatus::Stalled(stage, stall), Vec::new()),
    };
    Ok(DriveSolution {
        status,
        points,
        unproven,
        programs: sized.programs,
        window_fits: sized.window_fits,
        info: Info {
            seconds: started.elapsed().as_secs_f64(),
            ..info
        },
    })
}
