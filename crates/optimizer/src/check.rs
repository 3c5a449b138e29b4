//! Checks one design against a problem's requirements everywhere in the
//! envelope: the `check` command.

use model::{FlightCondition, Mode, Wheel};
use stability::margin::MarginKind;

use crate::envelope::{self, EnvelopePoint, GridSize};
use crate::problem::{MarginRequirement, Problem};

impl MarginRequirement {
    /// Which margin the requirement is written in.
    pub fn kind(&self) -> MarginKind {
        match self {
            MarginRequirement::Hurwitz(_) => MarginKind::Hurwitz,
            MarginRequirement::DecayRate(_) => MarginKind::DecayRate,
            MarginRequirement::Damping(_) => MarginKind::Damping,
        }
    }

    /// The least acceptable value of that margin.
    pub fn threshold(&self) -> f64 {
        match *self {
            MarginRequirement::Hurwitz(c)
            | MarginRequirement::DecayRate(c)
            | MarginRequirement::Damping(c) => c,
        }
    }
}

impl crate::problem::Requirements {
    /// The requirement on `mode`.
    pub fn of(&self, mode: Mode) -> MarginRequirement {
        match mode {
            Mode::Lateral => self.lateral,
            Mode::Longitudinal => self.longitudinal,
        }
    }
}

/// One mode's verdict.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeCheck {
    /// Which mode.
    pub mode: Mode,
    /// The requirement it is held to.
    pub required: MarginRequirement,
    /// The worst margin over the continuous envelope and where it occurs.
    pub worst: EnvelopePoint,
}

impl ModeCheck {
    /// Whether the worst case meets the requirement.
    pub fn pass(&self) -> bool {
        self.worst.value >= self.required.threshold()
    }
}

/// Both modes' verdicts for one design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckReport {
    /// Lateral mode.
    pub lateral: ModeCheck,
    /// Longitudinal mode.
    pub longitudinal: ModeCheck,
    /// Margin evaluations spent.
    pub evaluations: u64,
}

impl CheckReport {
    /// Whether both modes pass.
    pub fn pass(&self) -> bool {
        self.lateral.pass() && self.longitudinal.pass()
    }
}

/// Each mode's worst-case margin, in the kind its requirement is written
/// in, over the continuous envelope (certified on the dense grid).
pub fn check_design(problem: &Problem, wheel: &Wheel, grid: GridSize) -> CheckReport {
    let mass = problem.system.mass(wheel);
    let mut evaluations = 0;
    let mut check = |mode: Mode| {
        let required = problem.stability.of(mode);
        let kind = required.kind();
        let f = |flight: &FlightCondition, l: f64| {
            kind.evaluate(&model::quartic(mode, &mass, flight, l))
        };
        let found = envelope::minimize_certified(&problem.system, &problem.envelope, grid, &f);
        evaluations += found.evaluations;
        ModeCheck {
            mode,
            required,
            worst: found.point,
        }
    };
    let lateral = check(Mode::Lateral);
    let longitudinal = check(Mode::Longitudinal);
    CheckReport {
        lateral,
        longitudinal,
        evaluations,
    }
}
