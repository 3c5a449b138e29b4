//! Certifying a drive design's rim against the stability requirements:
//! the one call site of the solver's proofs for the drive. Each mode's
//! worst cases are sampled, and each requirement is proven over the
//! continuous envelope by interval branch and bound
//! ([`crate::check::check_design`]).

use model::Wheel;

use crate::check::check_design;
use crate::problem::Problem;
use crate::{Info, ModeReport};

/// Each mode's worst cases and the verdict on each of its requirements,
/// for `wheel`, and what the proofs cost.
pub fn certify(problem: &Problem, wheel: &Wheel) -> (ModeReport, ModeReport, Info) {
    let report = check_design(problem, wheel);
    (report.lateral, report.longitudinal, report.info)
}
