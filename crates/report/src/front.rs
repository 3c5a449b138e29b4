//! `front.json` and `front.csv`: the Pareto front with full precision.
//! Every key and column is listed, with its unit, in docs/formats.md.

use std::collections::BTreeMap;

use model::{Mode, SlungLoad, SpinAxis, Units};
use optimizer::envelope::EnvelopePoint;
use optimizer::problem::Problem;
use optimizer::requirement::Kind;
use optimizer::sensitivity::{CONSTRAINTS, front_slopes, requirement_name, slacks};
use optimizer::{
    Active, Conflict, CoupledReport, CoupledVerdict, Diagnosis, FrontPoint, ModeReport, Optimality,
    Solution, Status,
};
use serde::Serialize;

pub use crate::diagnosis::diagnosis_message;
use crate::input::InputRecord;
use crate::run::RunId;

/// The version of slungwheel that wrote a file.
pub const TOOL_VERSION: &str = env!("CARGO_PKG_VERSION");

/// The margins whose worst case `front.csv` gives with where it occurs,
/// in order, for each mode and for the coupled motion (η has its own
/// columns, from the original 13).
const WORST_CASE_KINDS: [Kind; 3] = [Kind::Damping, Kind::DecayRate, Kind::HalfTime];

/// The columns of `front.csv`, in order: the design and both modes' worst
/// `η` with where it occurs (the 13 original columns, names and order
/// kept for users' scripts), the airspeeds of those worst cases, then for
/// each mode the worst `ζ`, `σ` and `t½` with where each occurs, each
/// mode's proven bound of every requirement kind (empty when not
/// required), the active constraints, `dE/dW1` and the unit system; then
/// the spin axis and its tilt angles, and the coupled motion's worst `ζ`,
/// `σ` and `t½`, where each occurs and how its requirement was met (empty
/// when the problem states no coupled requirement). Columns are only ever
/// added at the end, before `run_id`.
pub fn front_csv_header() -> String {
    let mut columns: Vec<String> = [
        "wheel_weight",
        "wheel_fraction",
        "radius",
        "spin_rate",
        "tip_speed",
        "angular_momentum",
        "spin_energy",
        "lateral_margin",
        "lateral_drag_to_weight",
        "lateral_cable_length",
        "longitudinal_margin",
        "longitudinal_drag_to_weight",
        "longitudinal_cable_length",
        "lateral_airspeed",
        "longitudinal_airspeed",
    ]
    .map(String::from)
    .to_vec();
    for mode in Mode::ALL {
        for kind in WORST_CASE_KINDS {
            let name = requirement_name(mode, kind);
            columns.push(name.clone());
            columns.push(format!("{name}_drag_to_weight"));
            columns.push(format!("{name}_airspeed"));
            columns.push(format!("{name}_cable_length"));
        }
    }
    for mode in Mode::ALL {
        for kind in Kind::ALL {
            columns.push(format!("{}_proven", requirement_name(mode, kind)));
        }
    }
    columns.extend(["active", "de_dw1", "units"].map(String::from));
    columns.extend(["axis_x", "axis_y", "axis_z", "tilt_to_yaw", "tilt_to_roll"].map(String::from));
    for kind in WORST_CASE_KINDS {
        let name = format!("coupled_{}", kind.name());
        columns.push(name.clone());
        columns.push(format!("{name}_drag_to_weight"));
        columns.push(format!("{name}_airspeed"));
        columns.push(format!("{name}_cable_length"));
        columns.push(format!("{name}_method"));
    }
    columns.join(",")
}

#[derive(Serialize)]
struct FrontFile<'a> {
    /// The run's identity, the same in all its files.
    #[serde(skip_serializing_if = "Option::is_none")]
    run_id: Option<&'a str>,
    problem: &'a str,
    units: &'static str,
    tool_version: &'static str,
    problem_sha256: &'a str,
    status: &'static str,
    points: Vec<PointRecord>,
    #[serde(skip_serializing_if = "Option::is_none")]
    diagnosis: Option<DiagnosisRecord>,
    solver: SolverRecord,
    units_of: UnitsOf,
    input: InputRecord,
}

#[derive(Serialize)]
struct PointRecord {
    wheel_weight: f64,
    wheel_fraction: f64,
    radius: f64,
    spin_rate: f64,
    tip_speed: f64,
    angular_momentum: f64,
    spin_energy: f64,
    lateral: ModeRecord,
    longitudinal: ModeRecord,
    active: Vec<&'static str>,
    /// Each inactive constraint's slack, by name.
    slack: BTreeMap<String, f64>,
    /// The front's local slope `dE/dW1` (`null` for a one-point front).
    de_dw1: Option<f64>,
    /// The spin axis, a unit vector in body axes (x forward, y starboard,
    /// z down); only when the problem has `wheel.axis` or
    /// `stability.coupled`, like the three fields after it.
    #[serde(skip_serializing_if = "Option::is_none")]
    axis: Option<[f64; 3]>,
    /// Its tilt from the pitch axis toward yaw, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    tilt_to_yaw: Option<f64>,
    /// Its tilt toward roll, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    tilt_to_roll: Option<f64>,
    /// The coupled motion's worst cases and the verdicts on its
    /// requirements.
    #[serde(skip_serializing_if = "Option::is_none")]
    coupled: Option<CoupledRecord>,
}

/// The worst cases of all eight roots of the coupled motion over the
/// envelope, sampled, each with how its requirement was met.
#[derive(Serialize)]
pub(crate) struct CoupledRecord {
    damping: CoupledKindRecord,
    decay_rate: CoupledKindRecord,
    half_time: CoupledKindRecord,
    /// The requirements on the coupled motion, by kind.
    required: BTreeMap<&'static str, f64>,
}

/// One worst case of the coupled motion, and how its requirement was met
/// when it was required: `"proven"` (along the pitch axis, of both
/// quartics over the continuous envelope, with its bound) or `"sampled"`
/// (met at every point evaluated, not proven).
#[derive(Serialize)]
struct CoupledKindRecord {
    value: f64,
    drag_to_weight: f64,
    airspeed: f64,
    cable_length: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    method: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    proof: Option<ProofRecord>,
    /// Envelope points evaluated by a sampled verdict.
    #[serde(skip_serializing_if = "Option::is_none")]
    points: Option<u64>,
}

impl CoupledRecord {
    /// The worst case of `kind` (the coupled motion has no η).
    fn of(&self, kind: Kind) -> Option<&CoupledKindRecord> {
        match kind {
            Kind::Damping => Some(&self.damping),
            Kind::DecayRate => Some(&self.decay_rate),
            Kind::HalfTime => Some(&self.half_time),
            Kind::Hurwitz => None,
        }
    }

    pub(crate) fn new(system: &SlungLoad, report: &CoupledReport) -> Self {
        let kind_record = |kind: Kind| {
            let worst = report
                .worst(kind)
                .expect("the coupled motion has every kind but hurwitz");
            let (method, proof, points) = match report.check_of(kind).map(|c| c.verdict) {
                Some(CoupledVerdict::Proven(proof)) => {
                    let (lower_bound, upper_bound) = if kind.larger_is_better() {
                        (Some(proof.bound), None)
                    } else {
                        (None, Some(proof.bound))
                    };
                    let record = ProofRecord {
                        method: proof.method,
                        lower_bound,
                        upper_bound,
                        boxes: proof.boxes,
                    };
                    (Some("proven"), Some(record), None)
                }
                Some(CoupledVerdict::Sampled(sampled)) => {
                    (Some(sampled.method), None, Some(sampled.points))
                }
                _ => (None, None, None),
            };
            CoupledKindRecord {
                value: worst.value,
                drag_to_weight: worst.drag_to_weight,
                airspeed: system.airspeed(worst.drag_to_weight),
                cable_length: worst.cable_length,
                method,
                proof,
                points,
            }
        };
        CoupledRecord {
            damping: kind_record(Kind::Damping),
            decay_rate: kind_record(Kind::DecayRate),
            half_time: kind_record(Kind::HalfTime),
            required: report
                .checks
                .iter()
                .map(|c| (c.requirement.kind.name(), c.requirement.value))
                .collect(),
        }
    }
}

/// A mode's worst cases over the envelope and the proofs of its
/// requirements. `margin` and its location are the Hurwitz margin `η`.
#[derive(Serialize)]
pub(crate) struct ModeRecord {
    margin: f64,
    drag_to_weight: f64,
    airspeed: f64,
    cable_length: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    proof: Option<ProofRecord>,
    damping: KindRecord,
    decay_rate: KindRecord,
    half_time: KindRecord,
    /// The requirements on the mode, by kind.
    required: std::collections::BTreeMap<&'static str, f64>,
}

/// One margin's worst case, and its proof when it was required.
#[derive(Serialize)]
struct KindRecord {
    value: f64,
    drag_to_weight: f64,
    airspeed: f64,
    cable_length: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    proof: Option<ProofRecord>,
}

/// How a requirement was proven over the continuous envelope. `t½` is
/// bounded from above, every other margin from below.
#[derive(Serialize)]
struct ProofRecord {
    method: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    lower_bound: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    upper_bound: Option<f64>,
    boxes: u64,
}

fn proof_record(report: &ModeReport, kind: Kind) -> Option<ProofRecord> {
    let proof = report.check_of(kind)?.proof()?;
    let (lower_bound, upper_bound) = if kind.larger_is_better() {
        (Some(proof.bound), None)
    } else {
        (None, Some(proof.bound))
    };
    Some(ProofRecord {
        method: proof.method,
        lower_bound,
        upper_bound,
        boxes: proof.boxes,
    })
}

impl ModeRecord {
    pub(crate) fn new(system: &SlungLoad, report: &ModeReport) -> Self {
        let kind_record = |kind: Kind| {
            let worst = report.worst(kind);
            KindRecord {
                value: worst.value,
                drag_to_weight: worst.drag_to_weight,
                airspeed: system.airspeed(worst.drag_to_weight),
                cable_length: worst.cable_length,
                proof: proof_record(report, kind),
            }
        };
        ModeRecord {
            margin: report.eta.value,
            drag_to_weight: report.eta.drag_to_weight,
            airspeed: system.airspeed(report.eta.drag_to_weight),
            cable_length: report.eta.cable_length,
            proof: proof_record(report, Kind::Hurwitz),
            damping: kind_record(Kind::Damping),
            decay_rate: kind_record(Kind::DecayRate),
            half_time: kind_record(Kind::HalfTime),
            required: report
                .checks
                .iter()
                .map(|c| (c.requirement.kind.name(), c.requirement.value))
                .collect(),
        }
    }
}

#[derive(Serialize)]
struct SolverRecord {
    seconds: f64,
    margin_evaluations: u64,
    proofs: u64,
    proof_boxes: u64,
    critical_points: u64,
    /// `"proven"` (branch and bound) or `"searched"` (scans, not proven).
    global_optimality: &'static str,
    /// The relative gap to which the front is proven globally optimal.
    #[serde(skip_serializing_if = "Option::is_none")]
    optimality_gap: Option<f64>,
}

impl SolverRecord {
    fn new(solution: &Solution) -> Self {
        let info = &solution.info;
        let (global_optimality, optimality_gap) = match solution.optimality {
            Optimality::Proven { gap } => ("proven", Some(gap)),
            Optimality::Searched => ("searched", None),
        };
        SolverRecord {
            seconds: info.seconds,
            margin_evaluations: info.margin_evaluations,
            proofs: info.proofs,
            proof_boxes: info.proof_boxes,
            critical_points: info.critical_points,
            global_optimality,
            optimality_gap,
        }
    }
}

#[derive(Serialize)]
struct DiagnosisRecord {
    mode: &'static str,
    /// The requirement kind that fails.
    kind: &'static str,
    drag_to_weight: f64,
    airspeed: f64,
    cable_length: f64,
    margin: f64,
    best_margin: f64,
    required: f64,
    message: String,
    best_wheel: WheelRecord,
    /// Only for the longitudinal floor, where spin cannot help and the
    /// shortest stable cable is what the user can act on.
    #[serde(skip_serializing_if = "Option::is_none")]
    shortest_cable: Option<Vec<ShortestCableRecord>>,
    /// Only when the lateral requirement is met by wheels that fail a
    /// longitudinal one; `best_wheel` is then the best of those that do not.
    #[serde(skip_serializing_if = "Option::is_none")]
    conflict: Option<ConflictRecord>,
}

/// The longitudinal requirement the best lateral wheel fails, and where.
#[derive(Serialize)]
struct ConflictRecord {
    mode: &'static str,
    kind: &'static str,
    required: f64,
    margin: f64,
    drag_to_weight: f64,
    airspeed: f64,
    cable_length: f64,
    wheel: WheelRecord,
}

impl ConflictRecord {
    fn new(problem: &Problem, conflict: &Conflict) -> Self {
        ConflictRecord {
            mode: Mode::Longitudinal.name(),
            kind: conflict.requirement.kind.name(),
            required: conflict.requirement.value,
            margin: conflict.worst.value,
            drag_to_weight: conflict.worst.drag_to_weight,
            airspeed: problem.system.airspeed(conflict.worst.drag_to_weight),
            cable_length: conflict.worst.cable_length,
            wheel: WheelRecord::new(problem, &conflict.wheel),
        }
    }
}

/// A wheel with its weight and tip speed.
#[derive(Serialize)]
pub(crate) struct WheelRecord {
    shape: &'static str,
    wheel_fraction: f64,
    wheel_weight: f64,
    radius: f64,
    spin_rate: f64,
    tip_speed: f64,
}

impl WheelRecord {
    pub(crate) fn new(problem: &Problem, wheel: &model::Wheel) -> Self {
        WheelRecord {
            shape: wheel.shape.name(),
            wheel_fraction: wheel.fraction,
            wheel_weight: wheel.fraction * problem.system.load.weight,
            radius: wheel.radius,
            spin_rate: wheel.spin,
            tip_speed: wheel.tip_speed(),
        }
    }
}

#[derive(Serialize)]
struct ShortestCableRecord {
    drag_to_weight: f64,
    airspeed: f64,
    /// `None` (JSON `null`) when no cable length is stable.
    cable_length: Option<f64>,
    /// Every stable interval `[low, high]`, `high` `null` when unbounded.
    stable_intervals: Vec<(f64, Option<f64>)>,
}

/// The unit of every dimensional quantity in the file, so that it explains
/// itself; margins, fractions and `D/W` are pure numbers.
#[derive(Serialize)]
pub(crate) struct UnitsOf {
    wheel_weight: &'static str,
    radius: &'static str,
    spin_rate: &'static str,
    tip_speed: &'static str,
    angular_momentum: &'static str,
    spin_energy: &'static str,
    cable_length: &'static str,
    airspeed: &'static str,
    decay_rate: &'static str,
    half_time: &'static str,
    de_dw1: String,
    seconds: &'static str,
    /// The unit of each slack, by name.
    slack: BTreeMap<String, &'static str>,
}

impl UnitsOf {
    pub(crate) fn new(units: Units) -> Self {
        UnitsOf {
            wheel_weight: units.force(),
            radius: units.length(),
            spin_rate: "rad/s",
            tip_speed: units.speed(),
            angular_momentum: units.angular_momentum(),
            spin_energy: units.energy(),
            cable_length: units.length(),
            airspeed: units.airspeed(),
            decay_rate: Kind::DecayRate.unit(),
            half_time: Kind::HalfTime.unit(),
            de_dw1: format!("{}/{}", units.energy(), units.force()),
            seconds: "s",
            slack: slack_units(units),
        }
    }
}

/// The unit of a constraint's quantity (`""` when dimensionless).
pub(crate) fn constraint_unit(units: Units, constraint: Active) -> &'static str {
    match constraint {
        Active::MaxRadius | Active::MinRadius => units.length(),
        Active::MaxTipSpeed => units.speed(),
        Active::TiltToYawLimit | Active::TiltToRollLimit => "deg",
        Active::MaxFraction
        | Active::MinFraction
        | Active::LateralMargin
        | Active::LongitudinalMargin
        | Active::CoupledMargin => "",
    }
}

/// The unit of every slack a point can have: the limits', and each
/// requirement kind's on each mode.
fn slack_units(units: Units) -> BTreeMap<String, &'static str> {
    let limits = CONSTRAINTS
        .into_iter()
        .filter(|c| {
            !matches!(
                c,
                Active::LateralMargin
                    | Active::LongitudinalMargin
                    | Active::CoupledMargin
                    | Active::TiltToYawLimit
                    | Active::TiltToRollLimit
            )
        })
        .map(|c| (c.name().to_owned(), constraint_unit(units, c)));
    let requirements = Mode::ALL.into_iter().flat_map(|mode| {
        Kind::ALL
            .into_iter()
            .map(move |kind| (requirement_name(mode, kind), kind.unit()))
    });
    limits.chain(requirements).collect()
}

impl PointRecord {
    fn new(problem: &Problem, point: &FrontPoint, de_dw1: Option<f64>) -> Self {
        let system = &problem.system;
        PointRecord {
            wheel_weight: point.wheel_weight,
            wheel_fraction: point.wheel.fraction,
            radius: point.wheel.radius,
            spin_rate: point.wheel.spin,
            tip_speed: point.wheel.tip_speed(),
            angular_momentum: point.angular_momentum,
            spin_energy: point.spin_energy,
            lateral: ModeRecord::new(system, &point.lateral),
            longitudinal: ModeRecord::new(system, &point.longitudinal),
            active: point.active.iter().map(|active| active.name()).collect(),
            slack: slacks(
                problem,
                &point.wheel,
                &[&point.lateral, &point.longitudinal],
                &point.active,
            )
            .into_iter()
            .map(|slack| (slack.name, slack.value))
            .collect(),
            de_dw1,
            axis: point.coupled.as_ref().map(|c| c.axis),
            tilt_to_yaw: point.coupled.as_ref().map(|c| c.tilt_to_yaw),
            tilt_to_roll: point.coupled.as_ref().map(|c| c.tilt_to_roll),
            coupled: point
                .coupled
                .as_ref()
                .map(|c| CoupledRecord::new(system, c)),
        }
    }
}

impl DiagnosisRecord {
    fn new(problem: &Problem, diagnosis: &Diagnosis) -> Self {
        let wheel = &diagnosis.best_wheel;
        let shortest_cable = (diagnosis.mode == Mode::Longitudinal).then(|| {
            diagnosis
                .stable_cables
                .iter()
                .map(|(drag_to_weight, cables)| {
                    let length = cables.shortest();
                    ShortestCableRecord {
                        drag_to_weight: *drag_to_weight,
                        airspeed: problem.system.airspeed(*drag_to_weight),
                        cable_length: length.is_finite().then_some(length),
                        stable_intervals: cables
                            .intervals
                            .iter()
                            .map(|&(lo, hi)| (lo, hi.is_finite().then_some(hi)))
                            .collect(),
                    }
                })
                .collect()
        });
        DiagnosisRecord {
            mode: if diagnosis.coupled_axis.is_some() {
                "coupled"
            } else {
                diagnosis.mode.name()
            },
            kind: diagnosis.requirement.kind.name(),
            drag_to_weight: diagnosis.worst.drag_to_weight,
            airspeed: problem.system.airspeed(diagnosis.worst.drag_to_weight),
            cable_length: diagnosis.worst.cable_length,
            margin: diagnosis.worst.value,
            best_margin: diagnosis.best_value,
            required: diagnosis.requirement.value,
            message: diagnosis_message(problem, diagnosis),
            best_wheel: WheelRecord::new(problem, wheel),
            shortest_cable,
            conflict: diagnosis
                .conflict
                .as_ref()
                .map(|c| ConflictRecord::new(problem, c)),
        }
    }
}

/// `front.json`, pretty-printed, numbers with full precision (a non-finite
/// number, which no valid design has, is written as `null`).
pub fn front_json(problem: &Problem, solution: &Solution) -> Vec<u8> {
    render_json(problem, solution, None)
}

/// [`front_json`] of the run `run_id`, which leads the file as `run_id`.
pub fn front_json_of_run(problem: &Problem, solution: &Solution, run_id: &RunId) -> Vec<u8> {
    render_json(problem, solution, Some(run_id))
}

fn render_json(problem: &Problem, solution: &Solution, run_id: Option<&RunId>) -> Vec<u8> {
    let (status, diagnosis) = match &solution.status {
        Status::Optimal => ("optimal", None),
        Status::Infeasible(diagnosis) => {
            ("infeasible", Some(DiagnosisRecord::new(problem, diagnosis)))
        }
    };
    let slopes = front_slopes(&solution.points);
    let file = FrontFile {
        run_id: run_id.map(RunId::as_str),
        problem: &problem.name,
        units: problem.system.units.name(),
        tool_version: TOOL_VERSION,
        problem_sha256: &problem.sha256,
        status,
        points: solution
            .points
            .iter()
            .zip(slopes)
            .map(|(point, slope)| PointRecord::new(problem, point, slope))
            .collect(),
        diagnosis,
        solver: SolverRecord::new(solution),
        units_of: UnitsOf::new(problem.system.units),
        input: InputRecord::new(problem),
    };
    let mut json = serde_json::to_vec_pretty(&file)
        .expect("plain structs with string keys always serialise to JSON");
    json.push(b'\n');
    json
}

/// One row of `front.csv`, in the order of [`front_csv_header`]; a kind
/// not required of a mode has an empty proven bound.
fn csv_row(problem: &Problem, point: &FrontPoint, de_dw1: Option<f64>) -> Vec<String> {
    let system = &problem.system;
    let number = |x: f64| x.to_string();
    let mut row: Vec<String> = [
        point.wheel_weight,
        point.wheel.fraction,
        point.wheel.radius,
        point.wheel.spin,
        point.wheel.tip_speed(),
        point.angular_momentum,
        point.spin_energy,
    ]
    .map(number)
    .to_vec();
    let located = |p: EnvelopePoint| [p.value, p.drag_to_weight, p.cable_length].map(number);
    for report in [&point.lateral, &point.longitudinal] {
        row.extend(located(report.eta));
    }
    for report in [&point.lateral, &point.longitudinal] {
        row.push(number(system.airspeed(report.eta.drag_to_weight)));
    }
    for report in [&point.lateral, &point.longitudinal] {
        for kind in WORST_CASE_KINDS {
            let p = report.worst(kind);
            let airspeed = system.airspeed(p.drag_to_weight);
            row.extend([p.value, p.drag_to_weight, airspeed, p.cable_length].map(number));
        }
    }
    for report in [&point.lateral, &point.longitudinal] {
        for kind in Kind::ALL {
            row.push(
                report
                    .check_of(kind)
                    .and_then(|c| c.proof())
                    .map_or_else(String::new, |p| number(p.bound)),
            );
        }
    }
    let active: Vec<&str> = point.active.iter().map(|a| a.name()).collect();
    row.push(active.join(";"));
    row.push(de_dw1.map_or_else(String::new, number));
    row.push(system.units.name().to_owned());
    let (axis, tilt_to_yaw, tilt_to_roll) = match &point.coupled {
        Some(c) => (c.axis, c.tilt_to_yaw, c.tilt_to_roll),
        None => (SpinAxis::Pitch.unit_vector(), 0.0, 0.0),
    };
    row.extend(axis.map(number));
    row.extend([tilt_to_yaw, tilt_to_roll].map(number));
    // As front.json's `coupled`: the same record, so the same numbers and
    // the same method.
    let coupled = point
        .coupled
        .as_ref()
        .map(|c| CoupledRecord::new(system, c));
    for kind in WORST_CASE_KINDS {
        match coupled.as_ref().and_then(|c| c.of(kind)) {
            Some(k) => {
                row.extend([k.value, k.drag_to_weight, k.airspeed, k.cable_length].map(number));
                row.push(k.method.unwrap_or_default().to_owned());
            }
            None => row.extend(std::iter::repeat_n(String::new(), 5)),
        }
    }
    row
}

/// `front.csv`: the header, then one row per front point, lightest first;
/// just the header when the problem is infeasible. A number that is not
/// finite (a mode that does not decay has `t½ = inf`) is written as an
/// empty cell.
pub fn front_csv(problem: &Problem, solution: &Solution) -> Vec<u8> {
    render_csv(problem, solution, None)
}

/// [`front_csv`] of the run `run_id`, in a last column `run_id`.
pub fn front_csv_of_run(problem: &Problem, solution: &Solution, run_id: &RunId) -> Vec<u8> {
    render_csv(problem, solution, Some(run_id))
}

fn render_csv(problem: &Problem, solution: &Solution, run_id: Option<&RunId>) -> Vec<u8> {
    let mut writer = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    let mut header: Vec<String> = front_csv_header().split(',').map(str::to_owned).collect();
    header.extend(run_id.map(|_| "run_id".to_owned()));
    writer
        .write_record(&header)
        .expect("writing into memory cannot fail");
    for (point, slope) in solution.points.iter().zip(front_slopes(&solution.points)) {
        let mut row: Vec<String> = csv_row(problem, point, slope)
            .into_iter()
            .map(|cell| {
                if cell.parse::<f64>().is_ok_and(|x| !x.is_finite()) {
                    String::new()
                } else {
                    cell
                }
            })
            .collect();
        row.extend(run_id.map(|run_id| run_id.as_str().to_owned()));
        writer
            .write_record(&row)
            .expect("writing into memory cannot fail");
    }
    writer
        .into_inner()
        .expect("writing into memory cannot fail")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{
        container, container_si, infeasible, lateral_diagnosis, longitudinal_diagnosis, optimal,
    };
    use serde_json::Value;
    use std::collections::BTreeSet;

    fn keys(value: &Value) -> BTreeSet<&str> {
        value
            .as_object()
            .expect("an object")
            .keys()
            .map(String::as_str)
            .collect()
    }

    fn set<'a>(names: &[&'a str]) -> BTreeSet<&'a str> {
        names.iter().copied().collect()
    }

    fn parse(bytes: &[u8]) -> Value {
        serde_json::from_slice(bytes).unwrap()
    }

    const MODE_KEYS: [&str; 9] = [
        "margin",
        "drag_to_weight",
        "airspeed",
        "cable_length",
        "proof",
        "damping",
        "decay_rate",
        "half_time",
        "required",
    ];
    const KIND_KEYS: [&str; 4] = ["value", "drag_to_weight", "airspeed", "cable_length"];
    const FILE_KEYS: [&str; 9] = [
        "problem",
        "units",
        "tool_version",
        "problem_sha256",
        "status",
        "points",
        "solver",
        "units_of",
        "input",
    ];

    #[test]
    fn json_has_the_documented_keys() {
        let problem = container();
        let solution = optimal(&problem);
        let json = parse(&front_json(&problem, &solution));
        assert_eq!(keys(&json), set(&FILE_KEYS));
        assert_eq!(json["tool_version"], TOOL_VERSION);
        assert_eq!(json["problem_sha256"], problem.sha256.as_str());
        assert_eq!(json["input"], crate::input::input_json(&problem));
        assert_eq!(json["problem"], problem.name.as_str());
        assert_eq!(json["units"], "imperial");
        assert_eq!(json["status"], "optimal");
        assert_eq!(
            keys(&json["solver"]),
            set(&[
                "seconds",
                "margin_evaluations",
                "proofs",
                "proof_boxes",
                "critical_points",
                "global_optimality",
                "optimality_gap",
            ])
        );
        assert_eq!(json["solver"]["margin_evaluations"], 123_456);
        assert_eq!(json["solver"]["global_optimality"], "proven");

        let points = json["points"].as_array().unwrap();
        assert_eq!(points.len(), solution.points.len());
        for point in points {
            assert_eq!(
                keys(point),
                set(&[
                    "wheel_weight",
                    "wheel_fraction",
                    "radius",
                    "spin_rate",
                    "tip_speed",
                    "angular_momentum",
                    "spin_energy",
                    "lateral",
                    "longitudinal",
                    "active",
                    "slack",
                    "de_dw1",
                ])
            );
            for mode in ["lateral", "longitudinal"] {
                assert_eq!(keys(&point[mode]), set(&MODE_KEYS));
                assert_eq!(
                    keys(&point[mode]["proof"]),
                    set(&["method", "lower_bound", "boxes"])
                );
                for kind in ["damping", "decay_rate", "half_time"] {
                    // Not required, so no proof.
                    assert_eq!(keys(&point[mode][kind]), set(&KIND_KEYS));
                }
            }
            assert_eq!(
                point["lateral"]["required"],
                serde_json::json!({ "hurwitz": 0.01 })
            );
            assert_eq!(
                point["lateral"]["proof"]["method"],
                "interval-branch-and-bound"
            );
        }
        assert_eq!(
            points[0]["active"],
            serde_json::json!(["lateral_margin", "max_radius", "max_tip_speed"])
        );
        assert_eq!(json["units_of"]["wheel_weight"], "lbf");
        assert_eq!(json["units_of"]["spin_energy"], "ft·lbf");
    }

    #[test]
    fn si_problems_say_si_units() {
        let problem = container_si();
        let json = parse(&front_json(&problem, &optimal(&problem)));
        assert_eq!(json["units"], "si");
        assert_eq!(json["units_of"]["wheel_weight"], "N");
        assert_eq!(json["units_of"]["spin_energy"], "J");
        assert_eq!(json["units_of"]["cable_length"], "m");
    }

    #[test]
    fn json_numbers_keep_full_precision() {
        let problem = container();
        let solution = optimal(&problem);
        let json = parse(&front_json(&problem, &solution));
        let first = &solution.points[0];
        assert_eq!(
            json["points"][0]["spin_energy"].as_f64(),
            Some(first.spin_energy)
        );
        assert_eq!(
            json["points"][0]["spin_rate"].as_f64(),
            Some(first.wheel.spin)
        );
        assert_eq!(
            json["points"][0]["tip_speed"].as_f64(),
            Some(first.wheel.tip_speed())
        );
    }

    #[test]
    fn infeasible_json_has_the_diagnosis_keys() {
        let problem = container();
        let json = parse(&front_json(&problem, &infeasible(longitudinal_diagnosis())));
        let mut expected = set(&FILE_KEYS);
        expected.insert("diagnosis");
        assert_eq!(keys(&json), expected);
        assert_eq!(json["status"], "infeasible");
        assert_eq!(json["points"], serde_json::json!([]));
        let diagnosis = &json["diagnosis"];
        assert_eq!(
            keys(diagnosis),
            set(&[
                "mode",
                "kind",
                "drag_to_weight",
                "airspeed",
                "cable_length",
                "margin",
                "best_margin",
                "required",
                "message",
                "best_wheel",
                "shortest_cable",
            ])
        );
        assert_eq!(diagnosis["mode"], "longitudinal");
        assert_eq!(diagnosis["margin"], -0.5312);
        assert!(
            diagnosis["message"]
                .as_str()
                .unwrap()
                .starts_with("infeasible: the longitudinal")
        );
        assert_eq!(
            keys(&diagnosis["best_wheel"]),
            set(&[
                "shape",
                "wheel_fraction",
                "wheel_weight",
                "radius",
                "spin_rate",
                "tip_speed"
            ])
        );
        assert_eq!(diagnosis["best_wheel"]["wheel_weight"], 2000.0);
        assert_eq!(
            diagnosis["shortest_cable"],
            serde_json::json!([
                {
                    "drag_to_weight": 0.03,
                    "airspeed": problem.system.airspeed(0.03),
                    "cable_length": 51.62,
                    "stable_intervals": [[51.62, null]]
                },
                {
                    "drag_to_weight": 0.1,
                    "airspeed": problem.system.airspeed(0.1),
                    "cable_length": null,
                    "stable_intervals": []
                },
            ])
        );
    }

    #[test]
    fn lateral_diagnosis_has_no_shortest_cable() {
        let problem = container();
        let json = parse(&front_json(&problem, &infeasible(lateral_diagnosis())));
        assert_eq!(json["diagnosis"]["mode"], "lateral");
        assert!(json["diagnosis"].get("shortest_cable").is_none());
    }

    #[test]
    fn csv_starts_with_the_original_columns_and_has_one_row_per_point() {
        let problem = container();
        let solution = optimal(&problem);
        let csv = String::from_utf8(front_csv(&problem, &solution)).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert!(lines[0].starts_with(
            "wheel_weight,wheel_fraction,radius,spin_rate,tip_speed,angular_momentum,spin_energy,\
             lateral_margin,lateral_drag_to_weight,lateral_cable_length,longitudinal_margin,\
             longitudinal_drag_to_weight,longitudinal_cable_length,"
        ));
        assert_eq!(lines.len(), 1 + solution.points.len());
        let mut reader = csv::Reader::from_reader(csv.as_bytes());
        let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
        let column = |name: &str| header.iter().position(|h| h == name).unwrap();
        let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
        assert!(rows.iter().all(|row| row.len() == header.len()));
        let first = &rows[0];
        assert_eq!(
            first[0].parse::<f64>().unwrap(),
            solution.points[0].wheel_weight
        );
        assert_eq!(
            first[6].parse::<f64>().unwrap(),
            solution.points[0].spin_energy
        );
        assert_eq!(
            first[column("lateral_damping")].parse::<f64>().unwrap(),
            0.003
        );
        assert_eq!(
            first[column("lateral_hurwitz_proven")]
                .parse::<f64>()
                .unwrap(),
            0.01
        );
        // Not required: an empty cell.
        assert_eq!(&first[column("lateral_damping_proven")], "");
        // The pitch axis, and no coupled motion to report.
        let cells = |names: &[&str]| {
            names
                .iter()
                .map(|n| first[column(n)].to_owned())
                .collect::<Vec<_>>()
        };
        assert_eq!(
            cells(&["axis_x", "axis_y", "axis_z", "tilt_to_yaw", "tilt_to_roll"]),
            ["0", "1", "0", "0", "0"]
        );
        assert_eq!(
            cells(&["coupled_decay_rate", "coupled_decay_rate_method"]),
            ["", ""]
        );
        // Columns are added at the end: `units` keeps its place after
        // `active` and `de_dw1`.
        assert_eq!(column("units"), column("active") + 2);
    }

    #[test]
    fn a_runs_json_and_csv_carry_its_id() {
        let problem = container();
        let solution = optimal(&problem);
        let run = RunId::new();
        let json = front_json_of_run(&problem, &solution, &run);
        let text = String::from_utf8(json.clone()).unwrap();
        assert!(
            text.starts_with(&format!("{{\n  \"run_id\": \"{run}\",\n  \"problem\"")),
            "{text}"
        );
        // The same document as without the id, but for the id.
        let mut with = parse(&json);
        with.as_object_mut().unwrap().remove("run_id");
        assert_eq!(with, parse(&front_json(&problem, &solution)));

        let csv = String::from_utf8(front_csv_of_run(&problem, &solution, &run)).unwrap();
        let plain = String::from_utf8(front_csv(&problem, &solution)).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], format!("{},run_id", front_csv_header()));
        assert_eq!(lines.len(), 1 + solution.points.len());
        for (line, plain_line) in lines[1..].iter().zip(plain.lines().skip(1)) {
            assert_eq!(*line, format!("{plain_line},{run}"));
        }
    }

    #[test]
    fn each_point_has_the_slack_of_its_inactive_constraints() {
        let problem = container();
        let solution = optimal(&problem);
        let json = parse(&front_json(&problem, &solution));
        let slack = |k: usize| json["points"][k]["slack"].clone();
        // Radius and tip speed active: only the others have slack.
        assert_eq!(
            keys(&slack(0)),
            set(&[
                "min_radius",
                "min_fraction",
                "max_fraction",
                "longitudinal_hurwitz"
            ])
        );
        let close = |a: &Value, b: f64| (a.as_f64().unwrap() - b).abs() <= 1e-12;
        assert!(close(&slack(0)["min_radius"], 3.5 - 0.3));
        assert!(close(&slack(0)["max_fraction"], 0.2 - 0.01));
        assert!(close(&slack(0)["min_fraction"], 0.01 - 0.002));
        // The fixture's longitudinal η is 0.2 against a requirement of 0.
        assert!(close(&slack(0)["longitudinal_hurwitz"], 0.2));
        assert!(close(&slack(1)["max_tip_speed"], 600.0 - 30.0 * 3.5));
        assert!(slack(2).get("max_fraction").is_none());
        assert_eq!(json["units_of"]["slack"]["max_tip_speed"], "ft/s");
        assert_eq!(json["units_of"]["slack"]["lateral_half_time"], "s");
        assert_eq!(json["units_of"]["de_dw1"], "ft·lbf/lbf");
    }

    /// The slope of the parabola through three points, from its
    /// coefficients solved by Cramer's rule (the code uses Lagrange's form).
    fn parabola_slope(p: [(f64, f64); 3], at: f64) -> f64 {
        let det3 = |m: [[f64; 3]; 3]| {
            m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
        };
        let rows = p.map(|(x, _)| [x * x, x, 1.0]);
        let d = det3(rows);
        let with = |column: usize| {
            let mut m = rows;
            for (row, &(_, y)) in m.iter_mut().zip(&p) {
                row[column] = y;
            }
            det3(m) / d
        };
        2.0 * with(0) * at + with(1)
    }

    #[test]
    fn the_local_slope_is_the_parabola_through_the_neighbours() {
        let problem = container();
        let solution = optimal(&problem);
        let json = parse(&front_json(&problem, &solution));
        let p: Vec<(f64, f64)> = solution
            .points
            .iter()
            .map(|p| (p.wheel_weight, p.spin_energy))
            .collect();
        let slope = |k: usize| json["points"][k]["de_dw1"].as_f64().unwrap();
        let near = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
        assert!(near(slope(0), (p[1].1 - p[0].1) / (p[1].0 - p[0].0)));
        assert!(near(slope(1), parabola_slope([p[0], p[1], p[2]], p[1].0)));
        assert!(near(slope(2), (p[2].1 - p[1].1) / (p[2].0 - p[1].0)));
        assert!(slope(0) < 0.0, "more wheel, less energy");

        let csv = String::from_utf8(front_csv(&problem, &solution)).unwrap();
        let mut reader = csv::Reader::from_reader(csv.as_bytes());
        let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
        let column = |name: &str| header.iter().position(|h| h == name).unwrap();
        let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
        assert_eq!(rows[1][column("de_dw1")].parse::<f64>().unwrap(), slope(1));
        assert_eq!(
            &rows[0][column("active")],
            "lateral_margin;max_radius;max_tip_speed"
        );
        assert_eq!(&rows[0][column("units")], "imperial");
        assert_eq!(
            rows[0][column("lateral_airspeed")].parse::<f64>().unwrap(),
            problem.system.airspeed(0.03)
        );
    }

    #[test]
    fn infeasible_csv_is_only_the_header() {
        let csv = front_csv(&container(), &infeasible(lateral_diagnosis()));
        assert_eq!(
            String::from_utf8(csv).unwrap(),
            format!("{}\n", front_csv_header())
        );
    }
}
