//! The `check` command's output for one design: text for people and JSON
//! for scripts, with the same numbers as a front point of `front.json`.

use model::{SlungLoad, Units, Wheel};
use optimizer::check::CheckReport;
use optimizer::envelope::EnvelopePoint;
use optimizer::problem::Problem;
use optimizer::requirement::Kind;
use optimizer::shown::Shown;
use optimizer::{CoupledReport, CoupledVerdict, ModeReport, RequirementCheck, Verdict};
use serde::Serialize;

use crate::front::{ModeRecord, WheelRecord};
use crate::text::significant;

/// Digits of numbers in the text: enough to see a margin against its bound.
const DIGITS: u32 = 6;

#[derive(Serialize)]
struct CheckFile {
    wheel: WheelRecord,
    lateral: CheckedMode,
    longitudinal: CheckedMode,
    limits: Vec<LimitRecord>,
    pass: bool,
    units_of: crate::front::UnitsOf,
    /// The spin axis and the coupled motion, as in a `front.json` point,
    /// with the verdict on every coupled requirement.
    #[serde(skip_serializing_if = "Option::is_none")]
    axis: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    tilt_to_yaw: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    tilt_to_roll: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    coupled: Option<CheckedCoupled>,
}

#[derive(Serialize)]
struct CheckedCoupled {
    #[serde(flatten)]
    worst: crate::front::CoupledRecord,
    checks: Vec<CheckRecord>,
    pass: bool,
}

fn checked_coupled(system: &SlungLoad, report: &CoupledReport) -> CheckedCoupled {
    CheckedCoupled {
        worst: crate::front::CoupledRecord::new(system, report),
        checks: report
            .checks
            .iter()
            .map(|c| {
                let (verdict, at) = match &c.verdict {
                    CoupledVerdict::Proven(_) => ("proven", None),
                    CoupledVerdict::Sampled(_) => ("sampled", None),
                    CoupledVerdict::Fails(at) => ("fails", Some(point(system, at))),
                    CoupledVerdict::Unproven(at) => ("unproven", Some(point(system, at))),
                };
                CheckRecord {
                    kind: c.requirement.kind.name(),
                    required: c.requirement.value,
                    verdict,
                    at,
                }
            })
            .collect(),
        pass: report.holds(),
    }
}

#[derive(Serialize)]
struct CheckedMode {
    #[serde(flatten)]
    worst: ModeRecord,
    checks: Vec<CheckRecord>,
    pass: bool,
}

#[derive(Serialize)]
struct CheckRecord {
    kind: &'static str,
    required: f64,
    /// `"proven"`, `"sampled"` (a coupled requirement off the pitch axis),
    /// `"fails"` or `"unproven"`.
    verdict: &'static str,
    /// Where it fails or could not be decided, with the margin there.
    #[serde(skip_serializing_if = "Option::is_none")]
    at: Option<PointRecord>,
}

#[derive(Serialize)]
struct PointRecord {
    value: f64,
    drag_to_weight: f64,
    airspeed: f64,
    cable_length: f64,
}

/// A limit of the `[wheel]` section the design breaks: the key, the
/// design's value of the limited quantity, the bound, and its unit.
#[derive(Serialize)]
struct LimitRecord {
    key: &'static str,
    value: f64,
    bound: f64,
    upper: bool,
    unit: &'static str,
}

fn point(system: &SlungLoad, p: &EnvelopePoint) -> PointRecord {
    PointRecord {
        value: p.value,
        drag_to_weight: p.drag_to_weight,
        airspeed: system.airspeed(p.drag_to_weight),
        cable_length: p.cable_length,
    }
}

fn verdict_name(
    system: &SlungLoad,
    check: &RequirementCheck,
) -> (&'static str, Option<PointRecord>) {
    match &check.verdict {
        Verdict::Proven(_) => ("proven", None),
        Verdict::Fails(at) => ("fails", Some(point(system, at))),
        Verdict::Unproven(at) => ("unproven", Some(point(system, at))),
    }
}

fn checked_mode(system: &SlungLoad, report: &ModeReport) -> CheckedMode {
    CheckedMode {
        worst: ModeRecord::new(system, report),
        checks: report
            .checks
            .iter()
            .map(|c| {
                let (verdict, at) = verdict_name(system, c);
                CheckRecord {
                    kind: c.requirement.kind.name(),
                    required: c.requirement.value,
                    verdict,
                    at,
                }
            })
            .collect(),
        pass: report.met(),
    }
}

/// `check --json`: the wheel, each mode's worst cases, verdicts and proofs
/// (the keys of a `front.json` point, plus `checks`), the limits broken.
pub fn check_json(problem: &Problem, wheel: &Wheel, report: &CheckReport) -> Vec<u8> {
    let file = CheckFile {
        wheel: WheelRecord::new(problem, wheel),
        lateral: checked_mode(&problem.system, &report.lateral),
        longitudinal: checked_mode(&problem.system, &report.longitudinal),
        limits: report
            .limits
            .iter()
            .map(|l| LimitRecord {
                key: l.key,
                value: l.value,
                bound: l.bound,
                upper: l.upper,
                unit: limit_unit(problem.system.units, l.key),
            })
            .collect(),
        pass: report.pass(),
        units_of: crate::front::UnitsOf::new(problem.system.units),
        axis: report.coupled.as_ref().map(|c| c.axis),
        tilt_to_yaw: report.coupled.as_ref().map(|c| c.tilt_to_yaw),
        tilt_to_roll: report.coupled.as_ref().map(|c| c.tilt_to_roll),
        coupled: report
            .coupled
            .as_ref()
            .map(|c| checked_coupled(&problem.system, c)),
    };
    let mut json = serde_json::to_vec_pretty(&file).expect("plain structs serialise to JSON");
    json.push(b'\n');
    json
}

/// The unit of the quantity a `[wheel]` key limits.
fn limit_unit(units: Units, key: &str) -> &'static str {
    match key {
        "wheel.radius" => units.length(),
        "wheel.max_tip_speed" => units.speed(),
        "wheel.axis" | "wheel.axis.tilt_to_yaw" | "wheel.axis.tilt_to_roll" => "°",
        _ => "",
    }
}

/// What a `[wheel]` key limits, in words.
fn limited_quantity(key: &str) -> &'static str {
    match key {
        "wheel.radius" => "radius",
        "wheel.max_tip_speed" => "tip speed ω1·r",
        "wheel.axis" => "angle from the file's axis",
        "wheel.axis.tilt_to_yaw" => "tilt toward yaw",
        "wheel.axis.tilt_to_roll" => "tilt toward roll",
        _ => "wheel fraction W1/W",
    }
}

fn number(x: f64) -> String {
    significant(x, DIGITS)
}

fn with_unit(x: f64, unit: &str) -> String {
    if unit.is_empty() {
        number(x)
    } else {
        format!("{} {unit}", number(x))
    }
}

/// `check`'s text: the design, each requirement's verdict with its proof or
/// counterexample, each margin's sampled worst case, the limits, and the
/// verdict.
pub fn check_text(problem: &Problem, wheel: &Wheel, report: &CheckReport) -> String {
    let units = problem.system.units;
    let ft = units.length();
    let mass = problem.system.mass(wheel);
    let mut out = format!(
        "wheel: {} of {} (W1/W {}), radius {} {ft}, spin {} rad/s (tip {}), \
         angular momentum {}, spin energy {}\n",
        wheel.shape.name(),
        with_unit(wheel.fraction * problem.system.load.weight, units.force()),
        number(wheel.fraction),
        number(wheel.radius),
        number(wheel.spin),
        with_unit(wheel.tip_speed(), units.speed()),
        with_unit(mass.h, units.angular_momentum()),
        with_unit(mass.spin_energy(), units.energy()),
    );
    let (d, l) = (
        &problem.envelope.drag_to_weight,
        &problem.envelope.cable_length,
    );
    out += &format!(
        "envelope: D/W {}–{} (airspeed U0 {}–{} {}), cable {}–{} {ft}\n",
        number(d.lo),
        number(d.hi),
        significant(problem.system.airspeed(d.lo), 4),
        significant(problem.system.airspeed(d.hi), 4),
        units.airspeed(),
        number(l.lo),
        number(l.hi)
    );
    let at = |p: &EnvelopePoint| {
        format!(
            "at D/W {} (U0 {} {}), cable {} {ft}",
            number(p.drag_to_weight),
            significant(problem.system.airspeed(p.drag_to_weight), 4),
            units.airspeed(),
            number(p.cable_length)
        )
    };
    // Off the pitch axis neither mode exists apart: only the coupled
    // motion is reported.
    let modes = if crate::html::off_pitch(report.coupled.as_ref()) {
        Vec::new()
    } else {
        vec![&report.lateral, &report.longitudinal]
    };
    for report in modes {
        let mode = report.mode.name();
        for check in &report.checks {
            let r = &check.requirement;
            let sign = if r.kind.larger_is_better() {
                "≥"
            } else {
                "≤"
            };
            // The requirement as written: rounded, 0.9999999 would read 1.
            let unit = r.kind.unit();
            let required = format!(
                "{} {sign} {}{}{unit}",
                r.kind.name(),
                Shown(r.value),
                if unit.is_empty() { "" } else { " " }
            );
            let verdict = match &check.verdict {
                Verdict::Proven(proof) => format!(
                    "pass, proven over the continuous envelope ({} bound {}, {} boxes)",
                    if r.kind.larger_is_better() {
                        "lower"
                    } else {
                        "upper"
                    },
                    with_unit(proof.bound, r.kind.unit()),
                    proof.boxes
                ),
                Verdict::Fails(p) => {
                    format!("FAIL: {} {}", with_unit(p.value, r.kind.unit()), at(p))
                }
                Verdict::Unproven(p) => format!(
                    "FAIL: not proven, and not refuted either: the proof stopped \
                     undecided (its box budget spent: a margin within rounding \
                     of its bound, or roots too close together to hold apart) near {} {}",
                    with_unit(p.value, r.kind.unit()),
                    at(p)
                ),
            };
            out += &format!("{mode:<13} {required}: {verdict}\n");
        }
        out += &format!(
            "{mode:<13} worst (sampled): η {} {}\n",
            number(report.eta.value),
            at(&report.eta)
        );
        let indent = " ".repeat(13 + " worst (sampled):".len());
        out += &format!(
            "{indent} ζ {} {}\n",
            number(report.damping.value),
            at(&report.damping)
        );
        out += &format!(
            "{indent} σ {} (t½ {}) {}\n",
            with_unit(report.decay_rate.value, Kind::DecayRate.unit()),
            with_unit(report.half_time().value, Kind::HalfTime.unit()),
            at(&report.decay_rate),
        );
    }
    if let Some(coupled) = &report.coupled {
        out += &coupled_text(coupled, &at);
    }
    for limit in &report.limits {
        let unit = limit_unit(units, limit.key);
        out += &format!(
            "limit {}: {} {} is {} the allowed {} — FAIL\n",
            limit.key,
            limited_quantity(limit.key),
            with_unit(limit.value, unit),
            if limit.upper { "above" } else { "below" },
            with_unit(limit.bound, unit)
        );
    }
    let sampled = report.coupled.as_ref().is_some_and(|c| {
        c.checks
            .iter()
            .any(|check| matches!(check.verdict, CoupledVerdict::Sampled(_)))
    });
    out += if !report.pass() {
        "the design FAILS\n"
    } else if sampled {
        "the design passes: every requirement met (on the coupled motion sampled, not proven), \
         every limit kept\n"
    } else {
        "the design passes: every requirement proven over the continuous envelope, every limit kept\n"
    };
    out
}

/// The coupled motion's lines of `check`'s text: the axis, each coupled
/// requirement's verdict (proven, sampled or failing), the worst cases.
fn coupled_text(coupled: &CoupledReport, at: &dyn Fn(&EnvelopePoint) -> String) -> String {
    let [ex, ey, ez] = coupled.axis.map(number);
    let mut out = format!(
        "spin axis     ({ex}, {ey}, {ez}): tilted {}° toward yaw, {}° toward roll\n",
        number(coupled.tilt_to_yaw),
        number(coupled.tilt_to_roll)
    );
    for check in &coupled.checks {
        let r = &check.requirement;
        let sign = if r.kind.larger_is_better() {
            "≥"
        } else {
            "≤"
        };
        let required = format!(
            "{} {sign} {}",
            r.kind.name(),
            with_unit(r.value, r.kind.unit())
        );
        let verdict = match &check.verdict {
            CoupledVerdict::Proven(proof) => format!(
                "pass, proven over the continuous envelope of both quartics ({} bound {}, {} boxes)",
                if r.kind.larger_is_better() {
                    "lower"
                } else {
                    "upper"
                },
                with_unit(proof.bound, r.kind.unit()),
                proof.boxes
            ),
            CoupledVerdict::Sampled(sampled) => format!(
                "pass, sampled (not proven) at {} envelope points: worst {} {}",
                sampled.points,
                with_unit(sampled.worst.value, r.kind.unit()),
                at(&sampled.worst)
            ),
            CoupledVerdict::Fails(p) => {
                format!("FAIL: {} {}", with_unit(p.value, r.kind.unit()), at(p))
            }
            CoupledVerdict::Unproven(p) => format!(
                "FAIL: not proven, and not refuted either, near {} {}",
                with_unit(p.value, r.kind.unit()),
                at(p)
            ),
        };
        out += &format!("{:<13} {required}: {verdict}\n", "coupled");
    }
    out += &format!(
        "{:<13} worst (sampled): ζ {} {}\n",
        "coupled",
        number(coupled.damping.value),
        at(&coupled.damping)
    );
    let indent = " ".repeat(13 + " worst (sampled):".len());
    out += &format!(
        "{indent} σ {} (t½ {}) {}\n",
        with_unit(coupled.decay_rate.value, Kind::DecayRate.unit()),
        with_unit(coupled.half_time().value, Kind::HalfTime.unit()),
        at(&coupled.decay_rate),
    );
    out
}
