//! Checks one design against a problem: each requirement of each mode
//! proven (or refuted) over the continuous envelope, each margin's sampled
//! worst case and where it occurs, and every limit of the file's `[wheel]`
//! section: the `check` command.

use model::{SpinAxis, Wheel};

use crate::problem::{AxisBounds, Problem};
use crate::solver::{CoupledReport, Info, ModeReport, mode_reports};

/// How far, in degrees, a checked axis may lie from a fixed `wheel.axis`
/// (or the pitch axis): room for an axis typed to six digits, far below
/// any installation tolerance.
pub const FIXED_AXIS_TOLERANCE_DEGREES: f64 = 0.01;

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
    /// The spin axis and the coupled motion, for a problem with
    /// `wheel.axis` or `stability.coupled` ([`check_coupled_design`]).
    /// Off the pitch axis `lateral` and `longitudinal` then hold no values
    /// (NaN) and no requirements.
    pub coupled: Option<CoupledReport>,
    /// What the check cost.
    pub info: Info,
}

impl CheckReport {
    /// Whether every requirement is proven and every limit kept.
    pub fn pass(&self) -> bool {
        self.lateral.met()
            && self.longitudinal.met()
            && self.limits.is_empty()
            && self.coupled.as_ref().is_none_or(CoupledReport::holds)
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
        coupled: None,
        info,
    }
}

/// Checks one design spinning about `axis`, for a problem with
/// `wheel.axis` or `stability.coupled`: every coupled requirement proven
/// (along the pitch axis) or sampled (off it), the coupled worst cases,
/// along the pitch axis also both modes as [`check_design`] does, and the
/// limits, with the radius that fits in the box about `axis` and the
/// file's tilt ranges.
pub fn check_coupled_design(problem: &Problem, wheel: &Wheel, axis: &SpinAxis) -> CheckReport {
    let (report, coupled_info) = crate::coupled::check_coupled(problem, wheel, axis);
    let pitch = crate::coupled::along_pitch(axis);
    let (lateral, longitudinal, info) = if pitch {
        mode_reports(problem, wheel)
    } else {
        let (lateral, longitudinal) = crate::coupled::undefined_modes();
        (lateral, longitudinal, coupled_info)
    };
    let info = if pitch {
        Info {
            seconds: info.seconds + coupled_info.seconds,
            margin_evaluations: info.margin_evaluations + coupled_info.margin_evaluations,
            proof_boxes: info.proof_boxes + coupled_info.proof_boxes,
            proofs: info.proofs + coupled_info.proofs,
            critical_points: info.critical_points,
        }
    } else {
        info
    };
    let mut limits = limit_violations(problem, wheel);
    let fits = problem
        .system
        .load
        .max_wheel_radius_about(axis.unit_vector());
    if wheel.radius > fits && !limits.iter().any(|l| l.key == "wheel.radius") {
        limits.push(LimitViolation {
            key: "wheel.radius",
            value: wheel.radius,
            bound: fits,
            upper: true,
        });
    }
    let fixed = match problem.wheel.axis {
        AxisBounds::Pitch => Some(SpinAxis::Pitch),
        AxisBounds::Fixed(fixed) => Some(fixed),
        AxisBounds::Tilt { .. } => None,
    };
    if let Some(fixed) = fixed {
        // The sign of the axis changes nothing: the motion depends on `h`
        // only through products of two of its components.
        let (e, f) = (axis.unit_vector(), fixed.unit_vector());
        let cosine: f64 = e.iter().zip(f).map(|(a, b)| a * b).sum();
        let angle = cosine.abs().min(1.0).acos().to_degrees();
        if angle > FIXED_AXIS_TOLERANCE_DEGREES {
            limits.push(LimitViolation {
                key: "wheel.axis",
                value: angle,
                bound: FIXED_AXIS_TOLERANCE_DEGREES,
                upper: true,
            });
        }
    }
    if let AxisBounds::Tilt {
        tilt_to_yaw,
        tilt_to_roll,
    } = problem.wheel.axis
    {
        let broken = |(a, b): (f64, f64)| {
            let mut broken = Vec::new();
            for (key, angle, range) in [
                ("wheel.axis.tilt_to_yaw", a, tilt_to_yaw),
                ("wheel.axis.tilt_to_roll", b, tilt_to_roll),
            ] {
                if angle < range.lo || angle > range.hi {
                    let upper = angle > range.hi;
                    broken.push(LimitViolation {
                        key,
                        value: angle,
                        bound: if upper { range.hi } else { range.lo },
                        upper,
                    });
                }
            }
            broken
        };
        // The axis reversed is the same motion: it is within the ranges if
        // either sign is, and the sign breaking fewer limits is reported.
        let as_given = broken(axis.tilt_angles());
        let reversed = SpinAxis::vector(axis.unit_vector().map(|c| -c))
            .map(|reversed| broken(reversed.tilt_angles()));
        match reversed {
            Ok(reversed) if reversed.len() < as_given.len() => limits.extend(reversed),
            _ => limits.extend(as_given),
        }
    }
    CheckReport {
        lateral,
        longitudinal,
        limits,
        coupled: Some(report),
        info,
    }
}
