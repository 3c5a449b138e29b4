//! The front as a fixed-width text table for the terminal, with units in
//! the header, and a one-line summary of the solve.

use model::Mode;
use optimizer::problem::Problem;
use optimizer::requirement::Kind;
use optimizer::{FrontPoint, Optimality, Solution, Status};

use crate::diagnosis::diagnosis_message;
use crate::text::{prose, significant, wrap};

/// Significant digits in the table: enough to tell neighbouring points
/// apart; the files keep full precision.
const TABLE_DIGITS: u32 = 4;
/// Width a diagnosis is wrapped to.
pub(crate) const MESSAGE_WIDTH: usize = 100;
/// Spaces between columns.
const GAP: &str = "  ";

/// `TABLE_DIGITS` significant digits, but whole numbers keep every digit:
/// `279729`, not `279700`, which would look exact.
pub(crate) fn table_number(x: f64) -> String {
    let whole = 10f64.powi(TABLE_DIGITS as i32 - 1)..1e9;
    if whole.contains(&x.abs()) {
        format!("{x:.0}")
    } else {
        significant(x, TABLE_DIGITS)
    }
}

/// Rows a short table shows: this many from each end of the front.
pub const SHORT_TABLE_END_ROWS: usize = 10;

/// How much of a long front the table shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TableLength {
    /// The first and last [`SHORT_TABLE_END_ROWS`] points, and a line
    /// saying how many are left out, when there are more.
    #[default]
    Short,
    /// Every point.
    Full,
}

/// A numeric column: its header and how to read it off a point.
struct Column<'a> {
    header: String,
    value: Box<dyn Fn(&FrontPoint) -> f64 + 'a>,
}

fn column<'a>(header: impl Into<String>, value: impl Fn(&FrontPoint) -> f64 + 'a) -> Column<'a> {
    Column {
        header: header.into(),
        value: Box::new(value),
    }
}

/// The design, the lateral `η` with where it is worst (D/W, its airspeed
/// and the cable), the lateral `ζ` and `t½`, the longitudinal `η`, and a
/// column for every other kind a mode is required to meet.
fn columns(problem: &Problem) -> Vec<Column<'_>> {
    let system = &problem.system;
    let units = system.units;
    let mut columns = vec![
        column(format!("W1 [{}]", units.force()), |p| p.wheel_weight),
        column("W1/W", |p| p.wheel.fraction),
        column(format!("r [{}]", units.length()), |p| p.wheel.radius),
        column("ω1 [rad/s]", |p| p.wheel.spin),
        column(format!("tip [{}]", units.speed()), |p| p.wheel.tip_speed()),
        column(format!("E [{}]", units.energy()), |p| p.spin_energy),
    ];
    if !problem.wheel.axis.is_pitch() || problem.stability.coupled.is_some() {
        columns.extend(coupled_columns(problem));
        return columns;
    }
    columns.extend(vec![
        column("lateral η", |p| p.lateral.eta.value),
        column("at D/W", |p| p.lateral.eta.drag_to_weight),
        column(format!("U0 [{}]", units.airspeed()), move |p| {
            system.airspeed(p.lateral.eta.drag_to_weight)
        }),
        column(format!("l [{}]", units.length()), |p| {
            p.lateral.eta.cable_length
        }),
        column("lateral ζ", |p| p.lateral.damping.value),
        column("lateral t½ [s]", |p| p.lateral.half_time().value),
        column("longitudinal η", |p| p.longitudinal.eta.value),
    ]);
    let shown = [
        (Mode::Lateral, Kind::Hurwitz),
        (Mode::Lateral, Kind::Damping),
        (Mode::Lateral, Kind::HalfTime),
        (Mode::Longitudinal, Kind::Hurwitz),
    ];
    for mode in Mode::ALL {
        for requirement in &problem.stability.of(mode).list {
            let kind = requirement.kind;
            if shown.contains(&(mode, kind)) {
                continue;
            }
            let (name, unit) = (mode.name(), kind.unit());
            let header = match kind {
                Kind::Hurwitz => format!("{name} η"),
                Kind::Damping => format!("{name} ζ"),
                Kind::DecayRate => format!("{name} σ [{unit}]"),
                Kind::HalfTime => format!("{name} t½ [{unit}]"),
            };
            columns.push(column(header, move |p| p.mode(mode).worst(kind).value));
        }
    }
    columns
}

/// The columns of a coupled sizing: the tilt angles, and the coupled
/// motion's worst decay rate (with where) and damping ratio.
fn coupled_columns(problem: &Problem) -> Vec<Column<'_>> {
    let units = problem.system.units;
    fn coupled(p: &FrontPoint) -> Option<&optimizer::CoupledReport> {
        p.coupled.as_ref()
    }
    let nan = f64::NAN;
    vec![
        column("a [deg]", move |p| {
            coupled(p).map_or(nan, |c| c.tilt_to_yaw)
        }),
        column("b [deg]", move |p| {
            coupled(p).map_or(nan, |c| c.tilt_to_roll)
        }),
        column("coupled σ [1/s]", move |p| {
            coupled(p).map_or(nan, |c| c.decay_rate.value)
        }),
        column("at D/W", move |p| {
            coupled(p).map_or(nan, |c| c.decay_rate.drag_to_weight)
        }),
        column(format!("l [{}]", units.length()), move |p| {
            coupled(p).map_or(nan, |c| c.decay_rate.cable_length)
        }),
        column("coupled ζ", move |p| {
            coupled(p).map_or(nan, |c| c.damping.value)
        }),
    ]
}

/// The first line of a table: the problem's name and its unit system.
fn title(problem: &Problem) -> String {
    let units = problem.system.units;
    format!(
        "{} · units: {} ({}, {}, {}, s; airspeed {})\n",
        problem.name,
        units.name(),
        units.length(),
        units.force(),
        units.mass(),
        units.airspeed()
    )
}

/// The front as a table (or the diagnosis, when infeasible), a line naming
/// the problem above it and the solver summary below it; ends with a
/// newline. A [`TableLength::Short`] table of a long front leaves out its
/// middle points and says so.
pub fn front_table(problem: &Problem, solution: &Solution, length: TableLength) -> String {
    let mut out = title(problem);
    match &solution.status {
        Status::Optimal => {
            out.push_str(&points_table(problem, &solution.points, length));
            let unmet = unmet_requirements(problem, solution);
            for line in &unmet {
                out.push_str(&format!("warning: {line}\n"));
            }
            if let [only] = solution.points.as_slice()
                && only.spin_energy == 0.0
                && unmet.is_empty()
            {
                let note = format!(
                    "No spin is needed: the box meets both margins everywhere in the envelope \
                     with the lightest allowed wheel ({} {}) at rest, so the front collapses \
                     to that one design.",
                    significant(only.wheel_weight, 4),
                    problem.system.units.force()
                );
                for line in wrap(&note, MESSAGE_WIDTH) {
                    out.push_str(&line);
                    out.push('\n');
                }
            }
        }
        Status::Infeasible(diagnosis) => {
            for line in wrap(&diagnosis_message(problem, diagnosis), MESSAGE_WIDTH) {
                out.push_str(&line);
                out.push('\n');
            }
        }
    }
    out.push_str(&summary(solution));
    out.push('\n');
    out
}

/// The front points whose certified worst-case margins do not meet the
/// problem's requirements, one sentence each (none for a sound front). A
/// margin of −∞ or NaN never meets one: such a point is not a design, and
/// the front that holds it must not read as a success.
pub fn unmet_requirements(problem: &Problem, solution: &Solution) -> Vec<String> {
    let mut unmet = Vec::new();
    for (k, point) in solution.points.iter().enumerate() {
        for mode in Mode::ALL {
            let report = point.mode(mode);
            for check in &report.checks {
                let required = check.requirement;
                let worst = report.worst(required.kind);
                if check.met() && required.met_by(worst.value) {
                    continue;
                }
                let bound = if required.kind.larger_is_better() {
                    "≥"
                } else {
                    "≤"
                };
                unmet.push(format!(
                    "point {} (W1 {} {}) does not meet the {} {} requirement: its worst case \
                     is {} (required {bound} {}){}",
                    k + 1,
                    significant(point.wheel_weight, 4),
                    problem.system.units.force(),
                    mode.name(),
                    required.kind.name(),
                    prose(worst.value),
                    prose(required.value),
                    if check.met() {
                        ""
                    } else {
                        ", and it is not proven"
                    },
                ));
            }
        }
    }
    unmet
}

fn points_table(problem: &Problem, points: &[FrontPoint], length: TableLength) -> String {
    let columns = columns(problem);
    let headers: Vec<String> = columns.iter().map(|c| c.header.clone()).collect();
    let n = points.len();
    let left_out = match length {
        TableLength::Short if n > 2 * SHORT_TABLE_END_ROWS => {
            SHORT_TABLE_END_ROWS..n - SHORT_TABLE_END_ROWS
        }
        _ => 0..0,
    };
    let rows: Vec<(Vec<String>, String)> = points
        .iter()
        .enumerate()
        .filter(|(k, _)| !left_out.contains(k))
        .map(|(_, point)| {
            let cells = columns
                .iter()
                .map(|column| table_number((column.value)(point)))
                .collect();
            let active: Vec<&str> = point.active.iter().map(|active| active.name()).collect();
            (cells, active.join(", "))
        })
        .collect();
    let table = aligned_table(&headers, &rows);
    if left_out.is_empty() {
        return table;
    }
    // The header, the first rows, a line for those left out, the last rows.
    let mut lines: Vec<String> = table.lines().map(|line| format!("{line}\n")).collect();
    lines.insert(
        1 + SHORT_TABLE_END_ROWS,
        format!(
            "  … {} more points (points {}–{}); front.csv has every point, --table full prints them\n",
            left_out.len(),
            left_out.start + 1,
            left_out.end
        ),
    );
    lines.concat()
}

/// Numbers right-aligned under their headers, then an `active` column of
/// free text; one line per row, each ending in a newline.
pub(crate) fn aligned_table(headers: &[String], rows: &[(Vec<String>, String)]) -> String {
    // Widths in characters, not bytes: the headers hold `ω` and `·`.
    let widths: Vec<usize> = headers
        .iter()
        .enumerate()
        .map(|(k, header)| {
            rows.iter()
                .map(|(cells, _)| cells[k].chars().count())
                .chain([header.chars().count()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let line = |numbers: Vec<&str>, active: &str| {
        let aligned: Vec<String> = numbers
            .iter()
            .zip(&widths)
            .map(|(text, &width)| format!("{text:>width$}"))
            .collect();
        format!("{}{GAP}{active}", aligned.join(GAP))
            .trim_end()
            .to_owned()
            + "\n"
    };
    let mut table = line(headers.iter().map(String::as_str).collect(), "active");
    for (cells, active) in rows {
        table.push_str(&line(cells.iter().map(String::as_str).collect(), active));
    }
    table
}

/// `3 Pareto points · solver 4.25 s · 123456 margin evaluations · 90
/// proofs`, and how far the front is shown globally optimal.
fn summary(solution: &Solution) -> String {
    let outcome = match solution.status {
        Status::Optimal if solution.points.len() == 1 => "1 Pareto point".to_owned(),
        Status::Optimal => format!("{} Pareto points", solution.points.len()),
        Status::Infeasible(_) => "infeasible".to_owned(),
    };
    let global = match solution.optimality {
        Optimality::Proven { gap } => format!(" · globally optimal to {gap:.0e} (proven)"),
        Optimality::Searched => String::new(),
    };
    format!(
        "{outcome} · solver {} s · {} margin evaluations · {} proofs over the continuous envelope{global}",
        significant(solution.info.seconds, 3),
        solution.info.margin_evaluations,
        solution.info.proofs,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{container, infeasible, lateral_diagnosis, optimal};

    #[test]
    fn table_has_units_in_the_header_and_one_line_per_point() {
        let problem = container();
        let solution = optimal(&problem);
        let table = front_table(&problem, &solution, TableLength::Full);
        let lines: Vec<&str> = table.lines().collect();
        assert_eq!(
            lines[0],
            "8x8x20 ft container, single-point suspension · units: imperial (ft, lbf, slug, s; \
             airspeed kt)"
        );
        for header in [
            "W1 [lbf]",
            "W1/W",
            "U0 [kt]",
            "r [ft]",
            "ω1 [rad/s]",
            "tip [ft/s]",
            "E [ft·lbf]",
            "lateral η",
            "at D/W",
            "lateral ζ",
            "lateral t½ [s]",
            "longitudinal η",
            "l [ft]",
            "active",
        ] {
            assert!(
                lines[1].contains(header),
                "{header} missing from {}",
                lines[1]
            );
        }
        assert_eq!(lines.len(), 2 + solution.points.len() + 1);
        assert!(lines[2].ends_with("lateral_margin, max_radius, max_tip_speed"));
        assert_eq!(
            lines.last().unwrap(),
            &"3 Pareto points · solver 4.25 s · 123456 margin evaluations · 6 proofs over the \
             continuous envelope · globally optimal to 1e-6 (proven)"
        );
    }

    #[test]
    fn an_si_table_names_its_units_once() {
        let problem = crate::fixtures::container_si();
        let table = front_table(&problem, &optimal(&problem), TableLength::Full);
        let first = table.lines().next().unwrap();
        assert_eq!(first.matches("(SI)").count(), 1, "{first}");
        assert!(
            first.ends_with("units: si (m, N, kg, s; airspeed m/s)"),
            "{first}"
        );
        assert!(!first.contains("(si)"), "{first}");
    }

    #[test]
    fn a_long_front_is_cut_to_its_ends_unless_full() {
        let problem = container();
        let mut solution = optimal(&problem);
        let template = solution.points[1].clone();
        solution.points = (0..25)
            .map(|k| {
                let mut point = template.clone();
                point.wheel_weight = 100.0 + k as f64;
                point
            })
            .collect();
        let short = front_table(&problem, &solution, TableLength::Short);
        let rows = |table: &str| {
            table
                .lines()
                .filter(|line| line.ends_with("lateral_margin, max_radius"))
                .map(|line| line.split_whitespace().next().unwrap().to_owned())
                .collect::<Vec<_>>()
        };
        let shown = rows(&short);
        assert_eq!(shown.len(), 2 * SHORT_TABLE_END_ROWS, "{short}");
        assert_eq!(shown[0], "100");
        assert_eq!(shown[SHORT_TABLE_END_ROWS - 1], "109");
        assert_eq!(shown[SHORT_TABLE_END_ROWS], "115");
        assert_eq!(shown.last().unwrap(), "124");
        assert!(short.contains("… 5 more points (points 11–15)"), "{short}");
        let full = front_table(&problem, &solution, TableLength::Full);
        assert_eq!(rows(&full).len(), 25);
        assert!(!full.contains("more points"));
        // A front that fits is never cut.
        solution.points.truncate(2 * SHORT_TABLE_END_ROWS);
        assert_eq!(
            front_table(&problem, &solution, TableLength::Short),
            front_table(&problem, &solution, TableLength::Full)
        );
    }

    #[test]
    fn a_required_kind_gets_its_column() {
        let mut problem = container();
        problem.stability.longitudinal =
            optimizer::requirement::ModeRequirements::one(Kind::DecayRate, 1e-6);
        let table = front_table(&problem, &optimal(&problem), TableLength::Full);
        let header = table.lines().nth(1).unwrap();
        assert!(header.contains("longitudinal σ [1/s]"), "{header}");
        assert!(
            !front_table(&container(), &optimal(&container()), TableLength::Full).contains("σ [")
        );
    }

    #[test]
    fn table_numbers_keep_whole_digits() {
        assert_eq!(table_number(279_728.97), "279729");
        assert_eq!(table_number(-1234.5), "-1234");
        assert_eq!(table_number(171.428), "171.4");
        assert_eq!(table_number(0.012345), "0.01235");
        assert_eq!(table_number(2.5e12), "2.500e12");
    }

    #[test]
    fn numbers_are_right_aligned_under_their_headers() {
        let problem = container();
        let table = front_table(&problem, &optimal(&problem), TableLength::Full);
        let lines: Vec<Vec<char>> = table.lines().map(|line| line.chars().collect()).collect();
        let header: String = lines[1].iter().collect();
        for name in ["W1 [lbf]", "E [ft·lbf]", "l [ft]"] {
            let start = header[..header.find(name).unwrap()].chars().count();
            let end = start + name.chars().count();
            for line in &lines[2..5] {
                assert!(
                    line[end - 1].is_ascii_digit() && line[end] == ' ',
                    "{name}:\n{table}"
                );
            }
        }
    }

    #[test]
    fn a_point_with_an_infinite_or_nan_margin_is_flagged_not_certified() {
        let problem = container();
        let mut solution = optimal(&problem);
        assert!(unmet_requirements(&problem, &solution).is_empty());
        solution.points[0].lateral.eta.value = f64::NEG_INFINITY;
        solution.points[2].longitudinal.eta.value = f64::NAN;
        let unmet = unmet_requirements(&problem, &solution);
        assert_eq!(
            unmet,
            [
                "point 1 (W1 100 lbf) does not meet the lateral hurwitz requirement: its worst \
                 case is \u{2212}∞ (required ≥ 0.01)",
                "point 3 (W1 2000 lbf) does not meet the longitudinal hurwitz requirement: its \
                 worst case is NaN (required ≥ 0)",
            ]
        );
        let table = front_table(&problem, &solution, TableLength::Full);
        for line in &unmet {
            assert!(table.contains(&format!("warning: {line}\n")), "{table}");
        }
    }

    #[test]
    fn no_spin_is_needed_only_when_the_design_meets_the_margins() {
        // The container with cn_beta = 0 once came back as one design at
        // rest with a lateral margin of −∞, and the table said that the
        // box meets both margins.
        let problem = container();
        let mut solution = optimal(&problem);
        solution.points = vec![crate::fixtures::front_point(
            &problem,
            0.002,
            0.0,
            Vec::new(),
        )];
        assert!(front_table(&problem, &solution, TableLength::Full).contains("No spin is needed"));
        solution.points[0].lateral.eta.value = f64::NEG_INFINITY;
        let table = front_table(&problem, &solution, TableLength::Full);
        assert!(!table.contains("No spin is needed"), "{table}");
        assert!(table.contains("warning: point 1"), "{table}");
    }

    #[test]
    fn infeasible_table_gives_the_diagnosis() {
        let problem = container();
        let table = front_table(
            &problem,
            &infeasible(lateral_diagnosis()),
            TableLength::Full,
        );
        assert!(table.contains("infeasible: no allowed wheel reaches a lateral Hurwitz margin"));
        assert!(
            table
                .lines()
                .all(|line| line.chars().count() <= MESSAGE_WIDTH)
        );
        assert!(table.ends_with(
            "infeasible · solver 0.5 s · 789 margin evaluations · 6 proofs over the continuous envelope\n"
        ));
    }
}
