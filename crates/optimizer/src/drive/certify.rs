//! Certifying a drive design's rim against the stability requirements:
//! the one call site where the exact solver's proof will go.
//!
//! For now each mode's worst-case margin comes from the envelope search
//! of [`crate::check::check_design`] (a grid, local refinement and a grid
//! ten times denser): **sampled**, like the window the designs were sized
//! with.

use model::Wheel;

use crate::Certificate;
use crate::check::check_design;
use crate::envelope::GridSize;
use crate::problem::Problem;

/// Each mode's worst-case margin over the envelope for `wheel`.
pub fn certify(problem: &Problem, wheel: &Wheel) -> Certificate {
    let report = check_design(problem, wheel, GridSize::default());
    Certificate {
        lateral: report.lateral.worst,
        longitudinal: report.longitudinal.worst,
    }
}
