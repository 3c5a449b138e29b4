//! `front.json` and `front.csv`: the Pareto front with full precision.
//! Every key and column is listed, with its unit, in docs/formats.md.

use model::{Mode, Units};
use optimizer::envelope::EnvelopePoint;
use optimizer::problem::Problem;
use optimizer::requirement::Kind;
use optimizer::{Diagnosis, FrontPoint, ModeReport, Optimality, Solution, Status};
use serde::Serialize;

pub use crate::diagnosis::diagnosis_message;
use crate::run::RunId;

/// The columns of `front.csv`, in order: the design, then for each mode
/// the worst `η`, `ζ`, `σ` and `t½` with where each occurs, then each
/// mode's proven bound of every requirement kind (empty when not required).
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
    ]
    .map(String::from)
    .to_vec();
    for mode in Mode::ALL {
        for kind in [Kind::Damping, Kind::DecayRate, Kind::HalfTime] {
            let name = format!("{}_{}", mode.name(), kind.name());
            columns.push(name.clone());
            columns.push(format!("{name}_drag_to_weight"));
            columns.push(format!("{name}_cable_length"));
        }
    }
    for mode in Mode::ALL {
        for kind in Kind::ALL {
            columns.push(format!("{}_{}_proven", mode.name(), kind.name()));
        }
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
    status: &'static str,
    points: Vec<PointRecord>,
    #[serde(skip_serializing_if = "Option::is_none")]
    diagnosis: Option<DiagnosisRecord>,
    solver: SolverRecord,
    units_of: UnitsOf,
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
}

/// A mode's worst cases over the envelope and the proofs of its
/// requirements. `margin` and its location are the Hurwitz margin `η`.
#[derive(Serialize)]
pub(crate) struct ModeRecord {
    margin: f64,
    drag_to_weight: f64,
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
    pub(crate) fn new(report: &ModeReport) -> Self {
        let kind_record = |kind: Kind| {
            let worst = report.worst(kind);
            KindRecord {
                value: worst.value,
                drag_to_weight: worst.drag_to_weight,
                cable_length: worst.cable_length,
                proof: proof_record(report, kind),
            }
        };
        ModeRecord {
            margin: report.eta.value,
            drag_to_weight: report.eta.drag_to_weight,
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
    seconds: &'static str,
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
            seconds: "s",
        }
    }
}

impl PointRecord {
    fn new(point: &FrontPoint) -> Self {
        PointRecord {
            wheel_weight: point.wheel_weight,
            wheel_fraction: point.wheel.fraction,
            radius: point.wheel.radius,
            spin_rate: point.wheel.spin,
            tip_speed: point.wheel.tip_speed(),
            angular_momentum: point.angular_momentum,
            spin_energy: point.spin_energy,
            lateral: ModeRecord::new(&point.lateral),
            longitudinal: ModeRecord::new(&point.longitudinal),
            active: point.active.iter().map(|active| active.name()).collect(),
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
            mode: diagnosis.mode.name(),
            kind: diagnosis.requirement.kind.name(),
            drag_to_weight: diagnosis.worst.drag_to_weight,
            cable_length: diagnosis.worst.cable_length,
            margin: diagnosis.worst.value,
            best_margin: diagnosis.best_value,
            required: diagnosis.requirement.value,
            message: diagnosis_message(problem, diagnosis),
            best_wheel: WheelRecord::new(problem, wheel),
            shortest_cable,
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
    let file = FrontFile {
        run_id: run_id.map(RunId::as_str),
        problem: &problem.name,
        units: problem.system.units.name(),
        status,
        points: solution.points.iter().map(PointRecord::new).collect(),
        diagnosis,
        solver: SolverRecord::new(solution),
        units_of: UnitsOf::new(problem.system.units),
    };
    let mut json = serde_json::to_vec_pretty(&file)
        .expect("plain structs with string keys always serialise to JSON");
    json.push(b'\n');
    json
}

/// One row of `front.csv`, in the order of [`front_csv_header`]; a kind
/// not required of a mode has an empty proven bound.
fn csv_row(point: &FrontPoint) -> Vec<String> {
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
        for kind in [Kind::Damping, Kind::DecayRate, Kind::HalfTime] {
            row.extend(located(report.worst(kind)));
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
    row
}

/// `front.csv`: the header, then one row per front point, lightest first;
/// just the header when the problem is infeasible. A number that is not
/// finite (a mode that does not decay has `t½ = inf`) is written as an
/// empty cell.
pub fn front_csv(solution: &Solution) -> Vec<u8> {
    render_csv(solution, None)
}

/// [`front_csv`] of the run `run_id`, in a last column `run_id`.
pub fn front_csv_of_run(solution: &Solution, run_id: &RunId) -> Vec<u8> {
    render_csv(solution, Some(run_id))
}

fn render_csv(solution: &Solution, run_id: Option<&RunId>) -> Vec<u8> {
    let mut writer = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    let mut header: Vec<String> = front_csv_header().split(',').map(str::to_owned).collect();
    header.extend(run_id.map(|_| "run_id".to_owned()));
    writer
        .write_record(&header)
        .expect("writing into memory cannot fail");
    for point in &solution.points {
        let mut row: Vec<String> = csv_row(point)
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

    const MODE_KEYS: [&str; 8] = [
        "margin",
        "drag_to_weight",
        "cable_length",
        "proof",
        "damping",
        "decay_rate",
        "half_time",
        "required",
    ];
    const KIND_KEYS: [&str; 3] = ["value", "drag_to_weight", "cable_length"];

    #[test]
    fn json_has_the_documented_keys() {
        let problem = container();
        let solution = optimal(&problem);
        let json = parse(&front_json(&problem, &solution));
        assert_eq!(
            keys(&json),
            set(&["problem", "units", "status", "points", "solver", "units_of"])
        );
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
        assert_eq!(
            keys(&json),
            set(&[
                "problem",
                "units",
                "status",
                "points",
                "diagnosis",
                "solver",
                "units_of"
            ])
        );
        assert_eq!(json["status"], "infeasible");
        assert_eq!(json["points"], serde_json::json!([]));
        let diagnosis = &json["diagnosis"];
        assert_eq!(
            keys(diagnosis),
            set(&[
                "mode",
                "kind",
                "drag_to_weight",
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
                { "drag_to_weight": 0.03, "cable_length": 51.62, "stable_intervals": [[51.62, null]] },
                { "drag_to_weight": 0.1, "cable_length": null, "stable_intervals": [] },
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
        let csv = String::from_utf8(front_csv(&solution)).unwrap();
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

        let csv = String::from_utf8(front_csv_of_run(&solution, &run)).unwrap();
        let plain = String::from_utf8(front_csv(&solution)).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], format!("{},run_id", front_csv_header()));
        assert_eq!(lines.len(), 1 + solution.points.len());
        for (line, plain_line) in lines[1..].iter().zip(plain.lines().skip(1)) {
            assert_eq!(*line, format!("{plain_line},{run}"));
        }
    }

    #[test]
    fn infeasible_csv_is_only_the_header() {
        let csv = front_csv(&infeasible(lateral_diagnosis()));
        assert_eq!(
            String::from_utf8(csv).unwrap(),
            format!("{}\n", front_csv_header())
        );
    }
}
