//! Certifying a drive design's rim against the stability requirements:
//! the one call site where the exact solver's proof will go.
//!
//! For now each mode's worst-case Hurwitz margin comes from the envelope
//! search the rim front certifies with ([`envelope::minimize_certified`]:
//! a grid, local refinement, and a grid ten times denser): **sampled**,
//! like the window the designs were sized with.

use model::{Mode, Wheel};

use crate::Certificate;
use crate::envelope::{self, GridSize, QuarticEta};
use crate::problem::Problem;

/// Each mode's worst-case Hurwitz margin over the envelope for `wheel`.
pub fn certify(problem: &Problem, wheel: &Wheel) -> Certificate {
    let mass = problem.system.mass(wheel);
    let worst = |mode| {
        envelope::minimize_certified(
            &problem.system,
            &problem.envelope,
            GridSize::default(),
            &QuarticEta { mode, mass },
        )
        .point
    };
    Certificate {
        lateral: worst(Mode::Lateral),
        longitudinal: worst(Mode::Longitudinal),
    }
}
