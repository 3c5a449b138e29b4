//! `front.json` and `front.csv`: the Pareto front with full precision, keys
//! and columns as FORMATS.md names them.

use model::{Mode, Units};
use optimizer::envelope::EnvelopePoint;
use optimizer::problem::Problem;
use optimizer::{Diagnosis, FrontPoint, Solution, Status};
use serde::Serialize;

pub use crate::diagnosis::diagnosis_message;

/// The columns of `front.csv`, in order.
pub const FRONT_CSV_HEADER: &str = "wheel_weight,wheel_fraction,radius,spin_rate,tip_speed,\
angular_momentum,spin_energy,lateral_margin,lateral_drag_to_weight,lateral_cable_length,\
longitudinal_margin,longitudinal_drag_to_weight,longitudinal_cable_length";

#[derive(Serialize)]
struct FrontFile<'a> {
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
    lateral: WorstCaseRecord,
    longitudinal: WorstCaseRecord,
    active: Vec<&'static str>,
}

/// A mode's worst-case margin over the envelope and where it occurs.
#[derive(Serialize)]
struct WorstCaseRecord {
    margin: f64,
    drag_to_weight: f64,
    cable_length: f64,
}

impl From<EnvelopePoint> for WorstCaseRecord {
    fn from(point: EnvelopePoint) -> Self {
        WorstCaseRecord {
            margin: point.value,
            drag_to_weight: point.drag_to_weight,
            cable_length: point.cable_length,
        }
    }
}

#[derive(Serialize)]
struct SolverRecord {
    seconds: f64,
    margin_evaluations: u64,
}

#[derive(Serialize)]
struct DiagnosisRecord {
    mode: &'static str,
    drag_to_weight: f64,
    cable_length: f64,
    margin: f64,
    best_margin: f64,
    required: f64,
    message: String,
    best_wheel: BestWheelRecord,
    /// Only for the longitudinal floor, where spin cannot help and the
    /// shortest stable cable is what the user can act on.
    #[serde(skip_serializing_if = "Option::is_none")]
    shortest_cable: Option<Vec<ShortestCableRecord>>,
}

#[derive(Serialize)]
struct BestWheelRecord {
    wheel_fraction: f64,
    wheel_weight: f64,
    radius: f64,
    spin_rate: f64,
    tip_speed: f64,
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
struct UnitsOf {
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
    fn new(units: Units) -> Self {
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
            lateral: point.certificate.lateral.into(),
            longitudinal: point.certificate.longitudinal.into(),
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
            drag_to_weight: diagnosis.worst.drag_to_weight,
            cable_length: diagnosis.worst.cable_length,
            margin: diagnosis.worst.value,
            best_margin: diagnosis.best_margin,
            required: diagnosis.required,
            message: diagnosis_message(problem, diagnosis),
            best_wheel: BestWheelRecord {
                wheel_fraction: wheel.fraction,
                wheel_weight: wheel.fraction * problem.system.load.weight,
                radius: wheel.radius,
                spin_rate: wheel.spin,
                tip_speed: wheel.tip_speed(),
            },
            shortest_cable,
        }
    }
}

/// `front.json`, pretty-printed, numbers with full precision (a non-finite
/// number, which no valid design has, is written as `null`).
pub fn front_json(problem: &Problem, solution: &Solution) -> Vec<u8> {
    let (status, diagnosis) = match &solution.status {
        Status::Optimal => ("optimal", None),
        Status::Infeasible(diagnosis) => {
            ("infeasible", Some(DiagnosisRecord::new(problem, diagnosis)))
        }
    };
    let file = FrontFile {
        problem: &problem.name,
        units: problem.system.units.name(),
        status,
        points: solution.points.iter().map(PointRecord::new).collect(),
        diagnosis,
        solver: SolverRecord {
            seconds: solution.seconds,
            margin_evaluations: solution.margin_evaluations,
        },
        units_of: UnitsOf::new(problem.system.units),
    };
    let mut json = serde_json::to_vec_pretty(&file)
        .expect("plain structs with string keys always serialise to JSON");
    json.push(b'\n');
    json
}

/// One row of `front.csv`; the field names are the header.
#[derive(Serialize)]
struct CsvRow {
    wheel_weight: f64,
    wheel_fraction: f64,
    radius: f64,
    spin_rate: f64,
    tip_speed: f64,
    angular_momentum: f64,
    spin_energy: f64,
    lateral_margin: f64,
    lateral_drag_to_weight: f64,
    lateral_cable_length: f64,
    longitudinal_margin: f64,
    longitudinal_drag_to_weight: f64,
    longitudinal_cable_length: f64,
}

impl CsvRow {
    fn new(point: &FrontPoint) -> Self {
        let (lateral, longitudinal) = (point.certificate.lateral, point.certificate.longitudinal);
        CsvRow {
            wheel_weight: point.wheel_weight,
            wheel_fraction: point.wheel.fraction,
            radius: point.wheel.radius,
            spin_rate: point.wheel.spin,
            tip_speed: point.wheel.tip_speed(),
            angular_momentum: point.angular_momentum,
            spin_energy: point.spin_energy,
            lateral_margin: lateral.value,
            lateral_drag_to_weight: lateral.drag_to_weight,
            lateral_cable_length: lateral.cable_length,
            longitudinal_margin: longitudinal.value,
            longitudinal_drag_to_weight: longitudinal.drag_to_weight,
            longitudinal_cable_length: longitudinal.cable_length,
        }
    }
}

/// `front.csv`: the header, then one row per front point, lightest first;
/// just the header when the problem is infeasible.
pub fn front_csv(solution: &Solution) -> Vec<u8> {
    // The header is written by hand so that an empty front still has one.
    let header = format!("{FRONT_CSV_HEADER}\n").into_bytes();
    let mut writer = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(header);
    for point in &solution.points {
        writer
            .serialize(CsvRow::new(point))
            .expect("numbers always serialise to CSV in memory");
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

    const WORST_CASE_KEYS: [&str; 3] = ["margin", "drag_to_weight", "cable_length"];

    #[test]
    fn json_has_exactly_the_formats_keys() {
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
            set(&["seconds", "margin_evaluations"])
        );
        assert_eq!(json["solver"]["margin_evaluations"], 123_456);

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
            assert_eq!(keys(&point["lateral"]), set(&WORST_CASE_KEYS));
            assert_eq!(keys(&point["longitudinal"]), set(&WORST_CASE_KEYS));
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
    fn csv_has_the_exact_header_and_one_row_per_point() {
        let problem = container();
        let solution = optimal(&problem);
        let csv = String::from_utf8(front_csv(&solution)).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(
            lines[0],
            "wheel_weight,wheel_fraction,radius,spin_rate,tip_speed,angular_momentum,spin_energy,\
             lateral_margin,lateral_drag_to_weight,lateral_cable_length,longitudinal_margin,\
             longitudinal_drag_to_weight,longitudinal_cable_length"
        );
        assert_eq!(lines.len(), 1 + solution.points.len());

        let mut reader = csv::Reader::from_reader(csv.as_bytes());
        let rows: Vec<Vec<f64>> = reader
            .records()
            .map(|record| {
                record
                    .unwrap()
                    .iter()
                    .map(|field| field.parse().unwrap())
                    .collect()
            })
            .collect();
        assert_eq!(rows[0][0], solution.points[0].wheel_weight);
        assert_eq!(rows[0][6], solution.points[0].spin_energy);
        assert!(rows.iter().all(|row| row.len() == 13));
    }

    #[test]
    fn infeasible_csv_is_only_the_header() {
        let csv = front_csv(&infeasible(lateral_diagnosis()));
        assert_eq!(
            String::from_utf8(csv).unwrap(),
            format!("{FRONT_CSV_HEADER}\n")
        );
    }
}
