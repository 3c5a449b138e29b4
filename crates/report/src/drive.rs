//! Reports of a drive sizing (a problem with `[drive]`): `front.json` and
//! `front.csv` are the rim front's files with the installed drive added to
//! every point, the table breaks each design's installed weight down, and
//! `front.svg` shows installed weight against spin-up time.
//!
//! The rim's keys and columns come from [`crate::front`] itself, so the
//! two kinds of front stay one format: a drive point is a rim point with
//! `installed: {rim_weight, motor_weight, storage_weight, housing_weight,
//! total_weight}`, `torque`, `power`, `spin_up_time`, `rim_stress`,
//! `bearing_moment` and `thickness` added, and its `active` naming the
//! drive's limits too.

use std::ops::Range;

use model::Units;
use optimizer::drive::{
    DriveDesign, DriveDiagnosis, DrivePoint, DriveSolution, DriveStatus, Limit, LimitsDiagnosis,
    Stage, Stall,
};
use optimizer::problem::Problem;
use optimizer::{Active, FrontPoint, Optimality, Solution, Status};
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use serde_json::{Value, json};

use crate::ReportError;
use crate::diagnosis::diagnosis_message;
use crate::front::{front_csv_header, front_csv_of_run, front_json_of_run};
use crate::plot::{
    CAPTION_SIZE, FIGURE_SIZE, FONT, LABEL_SIZE, draw_message, front_svg_of_run, log_axis, padded,
};
use crate::run::{RunId, stamp_svg};
use crate::table::{MESSAGE_WIDTH, aligned_table, table_number};
use crate::text::{prose, significant, wrap};

/// The columns `front.csv` gains with `[drive]`, after the rim's.
pub const DRIVE_CSV_COLUMNS: [&str; 11] = [
    "rim_weight",
    "motor_weight",
    "storage_weight",
    "housing_weight",
    "total_weight",
    "torque",
    "power",
    "spin_up_time",
    "rim_stress",
    "bearing_moment",
    "thickness",
];

/// Spin-up times spanning more than this ratio get a logarithmic axis.
const LOG_AXIS_RATIO: f64 = 10.0;

/// The drive's units, which [`Units`] has no names for.
struct DriveUnits {
    torque: &'static str,
    power: &'static str,
    stress: &'static str,
}

fn drive_units(units: Units) -> DriveUnits {
    match units {
        Units::Imperial => DriveUnits {
            torque: "ft·lbf",
            power: "ft·lbf/s",
            stress: "lbf/ft²",
        },
        Units::Si => DriveUnits {
            torque: "N·m",
            power: "W",
            stress: "Pa",
        },
    }
}

/// The values of [`DRIVE_CSV_COLUMNS`], in order.
fn drive_values(design: &DriveDesign) -> [f64; 11] {
    [
        design.rim_weight,
        design.motor_weight,
        design.storage_weight,
        design.housing_weight,
        design.total_weight(),
        design.torque,
        design.power,
        design.spin_up_time,
        design.rim_stress,
        design.bearing_moment,
        design.thickness,
    ]
}

/// The rim's limits in the rim front's own words.
fn rim_active(limit: Limit) -> Option<Active> {
    match limit {
        Limit::StabilityMinSpin => Some(Active::LateralMargin),
        Limit::MinFraction => Some(Active::MinFraction),
        Limit::MaxFraction => Some(Active::MaxFraction),
        Limit::MinRadius => Some(Active::MinRadius),
        Limit::MaxRadius => Some(Active::MaxRadius),
        Limit::MaxTipSpeed => Some(Active::MaxTipSpeed),
        _ => None,
    }
}

/// The drive front as the rim front it contains.
fn rim_solution(solution: &DriveSolution) -> Solution {
    let status = match &solution.status {
        DriveStatus::Infeasible(DriveDiagnosis::Stability(diagnosis)) => {
            Status::Infeasible(diagnosis.clone())
        }
        _ => Status::Optimal,
    };
    let points = solution
        .points
        .iter()
        .map(|point: &DrivePoint| FrontPoint {
            wheel: point.design.wheel,
            wheel_weight: point.design.rim_weight,
            angular_momentum: point.design.angular_momentum,
            spin_energy: point.design.spin_energy,
            lateral: point.lateral.clone(),
            longitudinal: point.longitudinal.clone(),
            coupled: None,
            active: point
                .active
                .iter()
                .copied()
                .filter_map(rim_active)
                .collect(),
        })
        .collect();
    Solution {
        status,
        points,
        // The drive front is no rim front's global optimum.
        optimality: Optimality::Searched,
        info: solution.info,
    }
}

/// A limit as the problem file sets it, for messages.
fn limit_in_words(limit: Limit) -> String {
    let qualifier = match limit {
        Limit::MinFraction | Limit::MinRadius => " (low end)",
        Limit::MaxFraction | Limit::MaxRadius => " (high end)",
        Limit::BoxWidth => " (the rim's thickness)",
        Limit::StabilityMinSpin => " (the lowest spin that meets it)",
        Limit::StabilityMaxSpin => " (the highest spin that meets it)",
        _ => "",
    };
    format!("{}{qualifier}", limit.key())
}

/// Why no drive meets the limits, in words.
pub fn limits_message(problem: &Problem, diagnosis: &LimitsDiagnosis) -> String {
    let words = |relaxable: bool| -> Vec<String> {
        diagnosis
            .limiting
            .iter()
            .copied()
            .filter(|limit| limit.relaxable() == relaxable && limit.key() != "stability")
            .map(limit_in_words)
            .collect()
    };
    let (relaxable, fixed) = (words(true), words(false));
    let stability = diagnosis.limiting.iter().any(|l| l.key() == "stability");
    let mut within: Vec<String> = fixed;
    if stability {
        within.push("the stability requirements".to_owned());
    }
    let mut text = format!(
        "infeasible: no drive meets {}",
        if relaxable.is_empty() {
            "the limits".to_owned()
        } else {
            relaxable.join(", ")
        }
    );
    if !within.is_empty() {
        text.push_str(&format!(" within {}", and_list(&within)));
    }
    if let Some(factor) = diagnosis.factor {
        let (subject, together) = if relaxable.len() == 1 {
            ("it", "")
        } else {
            ("they", " together")
        };
        text.push_str(&format!(
            "; {subject} would have to be relaxed by a factor of {}{together}",
            prose(factor)
        ));
    }
    if let Some(closest) = &diagnosis.closest {
        let units = problem.system.units;
        text.push_str(&format!(
            ". The design closest to meeting them: rim {} {}, radius {} {}, {} rad/s, \
             spin-up {} s at {} {}",
            prose(closest.rim_weight),
            units.force(),
            prose(closest.wheel.radius),
            units.length(),
            prose(closest.wheel.spin),
            prose(closest.spin_up_time),
            prose(closest.power),
            drive_units(units).power
        ));
    }
    text.push('.');
    text
}

/// `a`, `a and b`, `a, b and c`.
fn and_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [only] => only.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

/// Why the sizing stopped, in words.
pub fn stall_message(stage: Stage, stall: Stall) -> String {
    let at = match stage {
        Stage::Feasibility => "looking for any drive within the limits".to_owned(),
        Stage::Lightest => "sizing the lightest drive".to_owned(),
        Stage::Fastest => "sizing the shortest spin-up".to_owned(),
        Stage::Point(k) => format!("sizing front point {k}"),
        Stage::Verification(limit) => format!("checking a design against {}", limit.name()),
    };
    let why = match stall {
        Stall::Solver(failure) => format!("clarabel stopped with status {}", failure.status()),
        Stall::Rounds(rounds) => format!("no fixed point after {rounds} geometric programs"),
        Stall::TrustRegion => {
            "the trust region shrank to nothing (the window's local fits never held)".to_owned()
        }
        Stall::LostFeasibility => {
            "a program continued from a feasible design was infeasible".to_owned()
        }
        Stall::Unverified => "the converged design misses that limit".to_owned(),
    };
    format!("the drive sizing did not converge while {at}: {why}")
}

/// The text of a diagnosis, whichever kind.
fn drive_diagnosis_message(problem: &Problem, diagnosis: &DriveDiagnosis) -> String {
    match diagnosis {
        DriveDiagnosis::Stability(diagnosis) => diagnosis_message(problem, diagnosis),
        DriveDiagnosis::Limits(diagnosis) => limits_message(problem, diagnosis),
    }
}

/// `front.json` of a drive sizing, of the run `run_id`.
pub fn drive_json(problem: &Problem, solution: &DriveSolution, run_id: &RunId) -> Vec<u8> {
    let rim = front_json_of_run(problem, &rim_solution(solution), run_id);
    let mut doc: Value = serde_json::from_slice(&rim).expect("front_json writes valid JSON");
    if let Some(points) = doc["points"].as_array_mut() {
        for (record, point) in points.iter_mut().zip(&solution.points) {
            let d = &point.design;
            let names: Vec<&str> = point.active.iter().map(|limit| limit.name()).collect();
            record["installed"] = json!({
                "rim_weight": d.rim_weight,
                "motor_weight": d.motor_weight,
                "storage_weight": d.storage_weight,
                "housing_weight": d.housing_weight,
                "total_weight": d.total_weight(),
            });
            for (key, value) in DRIVE_CSV_COLUMNS.iter().zip(drive_values(d)).skip(5) {
                record[*key] = json!(value);
            }
            record["active"] = json!(names);
        }
    }
    let units = problem.system.units;
    let named = drive_units(units);
    for (key, unit) in [
        ("rim_weight", units.force()),
        ("motor_weight", units.force()),
        ("storage_weight", units.force()),
        ("housing_weight", units.force()),
        ("total_weight", units.force()),
        ("torque", named.torque),
        ("power", named.power),
        ("spin_up_time", "s"),
        ("rim_stress", named.stress),
        ("bearing_moment", named.torque),
        ("thickness", units.length()),
    ] {
        doc["units_of"][key] = json!(unit);
    }
    doc["solver"]["geometric_programs"] = json!(solution.programs);
    doc["solver"]["window_fits"] = json!(solution.window_fits);
    doc["solver"]["unproven_designs"] = json!(solution.unproven);
    match &solution.status {
        DriveStatus::Infeasible(DriveDiagnosis::Limits(diagnosis)) => {
            doc["status"] = json!("infeasible");
            doc["diagnosis"] = json!({
                "limiting": diagnosis.limiting.iter().map(|l| l.name()).collect::<Vec<_>>(),
                "keys": diagnosis.limiting.iter().map(|l| l.key()).collect::<Vec<_>>(),
                "factor": diagnosis.factor,
                "message": limits_message(problem, diagnosis),
            });
        }
        DriveStatus::Stalled(stage, stall) => {
            doc["status"] = json!("not_converged");
            doc["diagnosis"] = json!({ "message": stall_message(*stage, *stall) });
        }
        DriveStatus::Optimal | DriveStatus::Infeasible(DriveDiagnosis::Stability(_)) => {}
    }
    let mut json = serde_json::to_vec_pretty(&doc).expect("a JSON value serialises");
    json.push(b'\n');
    json
}

/// `front.csv` of a drive sizing, of the run `run_id`: the rim's columns
/// to `units`, then [`DRIVE_CSV_COLUMNS`], then the rim's spin axis and
/// coupled columns, `run_id` last as in every front.
pub fn drive_csv(problem: &Problem, solution: &DriveSolution, run_id: &RunId) -> Vec<u8> {
    let rim = front_csv_of_run(problem, &rim_solution(solution), run_id);
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(rim.as_slice());
    let mut writer = csv::Writer::from_writer(Vec::new());
    let extra = std::iter::once(DRIVE_CSV_COLUMNS.map(str::to_owned).to_vec()).chain(
        solution
            .points
            .iter()
            .map(|p| drive_values(&p.design).map(|x| x.to_string()).to_vec()),
    );
    let header = front_csv_header();
    let column = |name: &str| {
        header
            .split(',')
            .position(|column| column == name)
            .unwrap_or_else(|| panic!("front.csv has a {name} column"))
    };
    // `active` names the drive's limits, as front.json's does, not only
    // the rim's.
    let active_column = column("active");
    let mut active = std::iter::once(None).chain(solution.points.iter().map(|p| {
        let names: Vec<&str> = p.active.iter().map(|limit| limit.name()).collect();
        Some(names.join(";"))
    }));
    // The drive's columns keep the place they had before the spin axis's
    // were added: right after `units`.
    let at = column("units") + 1;
    for (record, extra) in reader.records().zip(extra) {
        let record = record.expect("front_csv writes valid CSV");
        let mut fields: Vec<String> = record.iter().map(str::to_owned).collect();
        if let Some(Some(names)) = active.next() {
            fields[active_column] = names;
        }
        fields.splice(at..at, extra);
        writer
            .write_record(&fields)
            .expect("writing CSV into memory cannot fail");
    }
    writer
        .into_inner()
        .expect("writing into memory cannot fail")
}

/// The drive front as a table, each design's installed weight broken
/// down (or the diagnosis), with a summary line; ends with a newline.
pub fn drive_table(problem: &Problem, solution: &DriveSolution) -> String {
    let units = problem.system.units;
    let named = drive_units(units);
    let mut out = format!("{} ({})\n", problem.name, units.name());
    let message = match &solution.status {
        DriveStatus::Optimal => None,
        DriveStatus::Infeasible(diagnosis) => Some(drive_diagnosis_message(problem, diagnosis)),
        DriveStatus::Stalled(stage, stall) => Some(stall_message(*stage, *stall)),
    };
    match message {
        None => {
            let force = units.force();
            let headers: Vec<String> = [
                format!("total [{force}]"),
                format!("rim [{force}]"),
                format!("motor [{force}]"),
                format!("storage [{force}]"),
                format!("housing [{force}]"),
                format!("r [{}]", units.length()),
                "ω1 [rad/s]".to_owned(),
                "spin-up [s]".to_owned(),
                format!("τ [{}]", named.torque),
                format!("P [{}]", named.power),
                format!("σ rim [{}]", named.stress),
                format!("M bearing [{}]", named.torque),
                format!("thickness [{}]", units.length()),
            ]
            .into();
            let rows: Vec<(Vec<String>, String)> = solution
                .points
                .iter()
                .map(|point| {
                    let d = &point.design;
                    let cells = [
                        d.total_weight(),
                        d.rim_weight,
                        d.motor_weight,
                        d.storage_weight,
                        d.housing_weight,
                        d.wheel.radius,
                        d.wheel.spin,
                        d.spin_up_time,
                        d.torque,
                        d.power,
                        d.rim_stress,
                        d.bearing_moment,
                        d.thickness,
                    ]
                    .map(table_number)
                    .to_vec();
                    let names: Vec<&str> = point.active.iter().map(|l| l.name()).collect();
                    (cells, names.join(", "))
                })
                .collect();
            out.push_str(&aligned_table(&headers, &rows));
        }
        Some(message) => {
            for line in wrap(&message, MESSAGE_WIDTH) {
                out.push_str(&line);
                out.push('\n');
            }
        }
    }
    let outcome = match (&solution.status, solution.points.len()) {
        (DriveStatus::Optimal, 1) => "1 drive design".to_owned(),
        (DriveStatus::Optimal, n) => format!("{n} drive designs"),
        (DriveStatus::Infeasible(_), _) => "infeasible".to_owned(),
        (DriveStatus::Stalled(..), _) => "not converged".to_owned(),
    };
    let left_out = match solution.unproven {
        0 => String::new(),
        n => format!(" · {n} left out: their rims could not be proven"),
    };
    out.push_str(&format!(
        "{outcome} · solver {} s · {} geometric programs · {} window fits{left_out}\n",
        significant(solution.info.seconds, 3),
        solution.programs,
        solution.window_fits
    ));
    out
}

/// `front.svg` of a drive sizing, of the run `run_id`: installed and rim
/// weight against spin-up time, or the diagnosis in words.
pub fn drive_svg(
    problem: &Problem,
    solution: &DriveSolution,
    run_id: &RunId,
) -> Result<String, ReportError> {
    if let DriveStatus::Infeasible(DriveDiagnosis::Stability(_)) = solution.status {
        return front_svg_of_run(problem, &rim_solution(solution), run_id);
    }
    let mut svg = String::new();
    {
        let figure = SVGBackend::with_string(&mut svg, FIGURE_SIZE).into_drawing_area();
        figure.fill(&WHITE)?;
        match (&solution.status, solution.points.as_slice()) {
            (DriveStatus::Infeasible(diagnosis), _) => draw_message(
                &figure,
                &problem.name,
                "infeasible",
                &drive_diagnosis_message(problem, diagnosis),
            )?,
            (DriveStatus::Stalled(stage, stall), _) => draw_message(
                &figure,
                &problem.name,
                "not converged",
                &stall_message(*stage, *stall),
            )?,
            (DriveStatus::Optimal, []) => draw_message(
                &figure,
                &problem.name,
                "no designs",
                "the drive sizing reported an empty front",
            )?,
            (DriveStatus::Optimal, points) => {
                let times = points.iter().map(|p| p.design.spin_up_time);
                let (lo, hi) = (
                    times.clone().fold(f64::INFINITY, f64::min),
                    times.fold(f64::NEG_INFINITY, f64::max),
                );
                if hi > LOG_AXIS_RATIO * lo {
                    draw_drive(&figure, problem, points, log_axis(lo / 1.2..hi * 1.2))?
                } else {
                    let range: Range<f64> = padded(lo, hi);
                    draw_drive(&figure, problem, points, RangedCoordf64::from(range))?
                }
            }
        }
        figure.present()?;
    }
    Ok(stamp_svg(&svg, run_id))
}

/// A line of the plot: its legend, colour and the weight it draws.
type Series = (&'static str, RGBColor, fn(&DriveDesign) -> f64);

/// Generic in the time axis, which is linear or logarithmic.
fn draw_drive<Time>(
    figure: &crate::plot::Figure,
    problem: &Problem,
    points: &[DrivePoint],
    time_axis: Time,
) -> Result<(), ReportError>
where
    Time: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let units = problem.system.units;
    let highest = points
        .iter()
        .map(|p| p.design.total_weight())
        .fold(0.0, f64::max);
    let mut chart = ChartBuilder::on(figure)
        .caption(
            format!("{}: installed weight against spin-up time", problem.name),
            (FONT, CAPTION_SIZE),
        )
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(90)
        .build_cartesian_2d(time_axis, 0.0..1.05 * highest)?;
    chart
        .configure_mesh()
        .x_desc("spin-up time [s]")
        .y_desc(format!("weight [{}]", units.force()))
        .x_label_formatter(&|t| significant(*t, 3))
        .y_label_formatter(&|w| significant(*w, 3))
        .axis_desc_style((FONT, LABEL_SIZE))
        .draw()?;
    let series: [Series; 2] = [
        ("installed (rim, motor, storage, housing)", BLUE, |d| {
            d.total_weight()
        }),
        ("rim", RGBColor(120, 120, 120), |d| d.rim_weight),
    ];
    for (label, colour, weight) in series {
        let at = |p: &DrivePoint| (p.design.spin_up_time, weight(&p.design));
        chart
            .draw_series(LineSeries::new(
                points.iter().map(at),
                colour.stroke_width(2),
            ))?
            .label(label)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2)));
        chart.draw_series(
            points
                .iter()
                .map(|p| Circle::new(at(p), 4, colour.filled())),
        )?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font((FONT, LABEL_SIZE))
        .draw()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::front_point;
    use optimizer::Info;
    use optimizer::drive::DriveModel;
    use std::path::Path;

    fn problem() -> Problem {
        let path =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../problems/container-drive.toml");
        Problem::from_file(&path).unwrap()
    }

    fn point(problem: &Problem, rim_mass: f64, torque: f64, active: Vec<Limit>) -> DrivePoint {
        let spec = problem.drive.as_ref().unwrap();
        let model = DriveModel { problem, spec };
        let design = model.design(rim_mass, 3.5, 160.0, torque);
        let rim = front_point(problem, design.wheel.fraction, 160.0, Vec::new());
        DrivePoint {
            design,
            active,
            lateral: rim.lateral,
            longitudinal: rim.longitudinal,
        }
    }

    fn optimal(problem: &Problem) -> DriveSolution {
        DriveSolution {
            status: DriveStatus::Optimal,
            points: vec![
                point(
                    problem,
                    4.5,
                    8.0,
                    vec![Limit::MaxRadius, Limit::MaxSpinUpTime],
                ),
                point(
                    problem,
                    5.0,
                    40.0,
                    vec![Limit::StabilityMinSpin, Limit::MotorPower],
                ),
            ],
            unproven: 0,
            programs: 12,
            window_fits: 7,
            info: Info {
                seconds: 0.02,
                ..Info::default()
            },
        }
    }

    #[test]
    fn json_points_gain_the_installed_drive_with_units() {
        let problem = problem();
        let solution = optimal(&problem);
        let doc: Value =
            serde_json::from_slice(&drive_json(&problem, &solution, &RunId::new())).unwrap();
        assert_eq!(doc["status"], "optimal");
        let first = &doc["points"][0];
        let design = &solution.points[0].design;
        assert_eq!(
            first["installed"]["total_weight"].as_f64(),
            Some(design.total_weight())
        );
        assert_eq!(
            first["installed"]["motor_weight"].as_f64(),
            Some(design.motor_weight)
        );
        assert_eq!(first["spin_up_time"].as_f64(), Some(design.spin_up_time));
        assert_eq!(first["wheel_weight"].as_f64(), Some(design.rim_weight));
        assert_eq!(first["active"], json!(["max_radius", "max_spin_up_time"]));
        for key in DRIVE_CSV_COLUMNS {
            assert!(doc["units_of"][key].is_string(), "units_of.{key}");
        }
        assert_eq!(doc["units_of"]["torque"], "ft·lbf");
        assert_eq!(doc["units_of"]["rim_stress"], "lbf/ft²");
        assert_eq!(doc["solver"]["geometric_programs"], 12);
    }

    #[test]
    fn csv_puts_the_drive_columns_after_units_in_every_row() {
        let problem = problem();
        let solution = optimal(&problem);
        let csv = String::from_utf8(drive_csv(&problem, &solution, &RunId::new())).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 3);
        assert!(lines[0].starts_with("wheel_weight,"));
        assert!(lines[0].contains(&format!(",units,{},axis_x,", DRIVE_CSV_COLUMNS.join(","))));
        assert!(lines[0].ends_with(",run_id"));
        // The rim's columns may hold empty cells; the drive's are numbers.
        let header: Vec<&str> = lines[0].split(',').collect();
        let first = header.iter().position(|h| *h == "rim_weight").unwrap();
        let fields: Vec<&str> = lines[2].split(',').collect();
        assert_eq!(fields.len(), header.len());
        let drive: Vec<f64> = fields[first..first + DRIVE_CSV_COLUMNS.len()]
            .iter()
            .map(|f| f.parse().unwrap())
            .collect();
        assert_eq!(drive[5], solution.points[1].design.torque);
        assert_eq!(drive[10], solution.points[1].design.thickness);
    }

    #[test]
    fn table_breaks_the_weight_down() {
        let problem = problem();
        let table = drive_table(&problem, &optimal(&problem));
        let lines: Vec<&str> = table.lines().collect();
        for header in [
            "total [lbf]",
            "motor [lbf]",
            "spin-up [s]",
            "P [ft·lbf/s]",
            "active",
        ] {
            assert!(lines[1].contains(header), "{header} in {}", lines[1]);
        }
        assert!(lines[3].ends_with("stability_min_spin, motor_max_power"));
        assert_eq!(
            lines[4],
            "2 drive designs · solver 0.02 s · 12 geometric programs · 7 window fits"
        );
    }

    #[test]
    fn infeasible_limits_are_named_by_key() {
        let problem = problem();
        let solution = DriveSolution {
            status: DriveStatus::Infeasible(DriveDiagnosis::Limits(LimitsDiagnosis {
                limiting: vec![Limit::MaxSpinUpTime, Limit::MotorPower, Limit::MaxRadius],
                factor: Some(2.5),
                closest: None,
            })),
            points: Vec::new(),
            unproven: 0,
            programs: 3,
            window_fits: 2,
            info: Info {
                seconds: 0.01,
                ..Info::default()
            },
        };
        let doc: Value =
            serde_json::from_slice(&drive_json(&problem, &solution, &RunId::new())).unwrap();
        assert_eq!(doc["status"], "infeasible");
        assert_eq!(doc["points"], json!([]));
        assert_eq!(
            doc["diagnosis"]["keys"],
            json!([
                "drive.max_spin_up_time",
                "drive.motor_max_power",
                "wheel.radius"
            ])
        );
        let message = doc["diagnosis"]["message"].as_str().unwrap();
        let named = "no drive meets drive.max_spin_up_time, drive.motor_max_power \
                     within wheel.radius (high end);";
        assert!(message.contains(named), "{message}");
        assert!(message.contains("relaxed by a factor of 2.5 together"));
        assert!(
            drive_svg(&problem, &solution, &RunId::new())
                .unwrap()
                .contains("infeasible")
        );
    }

    #[test]
    fn the_plot_has_both_weights_against_spin_up_time() {
        let problem = problem();
        let svg = drive_svg(&problem, &optimal(&problem), &RunId::new()).unwrap();
        assert!(svg.contains("spin-up time [s]") && svg.contains("weight [lbf]"));
        assert!(svg.contains("installed (rim, motor, storage, housing)"));
    }
}
