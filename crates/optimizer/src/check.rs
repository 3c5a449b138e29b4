//! Checks one design against a problem: each requirement of each mode
//! proven (or refuted) over the continuous envelope, each margin's sampled
//! worst case and where it occurs, and every limit of the file's `[wheel]`
//! section: the `check` command.

use model::Wheel;

use crate::problem::Problem;
use crate::solver::{Info, ModeReport, mode_reports};

/// A limit of the problem's `[wheel]` section that a design breaks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitViolation {
    /// The key, e.g. `"wheel.max_tip_speed"`.
    pub key: &'static str,
    /// The design's value.
    pub value: f64,
    /// The bound it breaks.
    pub bound: f64,
    /// Whether the bound is an upper one.
    pub upper: bool,
}

/// Both modes' verdicts and the limits broken, for one design.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    /// Lateral mode.
    pub lateral: ModeReport,
    /// Longitudinal mode.
    pub longitudinal: ModeReport,
    /// Limits of the file's `[wheel]` section the design breaks.
    pub limits: Vec<LimitViolation>,
    /// What the check cost.
    pub info: Info,
}

impl CheckReport {
    /// Whether every requirement is proven and every limit kept.
    pub fn pass(&self) -> bool {
        self.lateral.met() && self.longitudinal.met() && self.limits.is_empty()
    }
}

/// The limits of `problem.wheel` that `wheel` breaks.
pub fn limit_violations(problem: &Problem, wheel: &Wheel) -> Vec<LimitViolation> {
    let bounds = &problem.wheel;
    let mut out = Vec::new();
    let mut range = |key, value: f64, lo: f64, hi: f64| {
        if value < lo {
            out.push(LimitViolation {
                key,
                value,
                bound: lo,
                upper: false,
            });
        } else if value > hi {
            out.push(LimitViolation {
                key,
                value,
                bound: hi,
                upper: true,
            });
        }
    };
    range(
        "wheel.weight_fraction",
        wheel.fraction,
        bounds.weight_fraction.lo,
        bounds.weight_fraction.hi,
    );
    range(
        "wheel.radius",
        wheel.radius,
        bounds.radius.lo,
        bounds.radius.hi,
    );
    range(
        "wheel.max_tip_speed",
        wheel.tip_speed(),
        f64::NEG_INFINITY,
        bounds.max_tip_speed,
    );
    out
}

/// Checks one design: proofs of every requirement, sampled worst cases,
/// and the limits.
pub fn check_design(problem: &Problem, wheel: &Wheel) -> CheckReport {
    let (lateral, longitudinal, info) = mode_reports(problem, wheel);
    CheckReport {
        lateral,
        longitudinal,
        limits: limit_violations(problem, wheel),
        info,
    }
}
