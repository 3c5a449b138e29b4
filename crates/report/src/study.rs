//! `study.csv` and `study.svg`: one row per case of a trade study, and
//! the lightest feasible wheel weight plotted against each axis.
//!
//! The CSV's columns: `case`, each axis column (its key, or `key[0]`,
//! `key[1]` for a range-valued key), `status` (`feasible` or
//! `infeasible`), the lightest wheel's `lightest_wheel_weight`,
//! `lightest_radius`, `lightest_spin_rate`, `lightest_spin_energy`, the
//! minimum spin energy at each requested wheel weight
//! (`spin_energy_at_500`, at 500 in the force unit), and for an infeasible case the diagnosis'
//! `infeasible_mode`, `infeasible_requirement` (its kind),
//! `infeasible_required` (its bound) and `infeasible_best` (the best
//! worst-case value any allowed wheel reaches, in the requirement's
//! terms), and `units` (`imperial` or `si`). As in `front.csv`, units are
//! not in the column names: each row's unit system is in its `units`
//! column, and each column's unit follows from it (an axis column has the
//! unit of its key in a problem file, docs/formats.md). Numbers are
//! written with full precision; a cell with nothing to say is empty. The
//! CSV has no run id: its bytes depend only on the study, so that a
//! resumed run and merged shards can be compared byte
//! for byte; the run id is in `study.json` and `study.svg`.

use std::ops::Range;

use model::Units;
use optimizer::shown::Shown;
use plotters::prelude::*;
use study::Outcome;

use crate::ReportError;
use crate::plot::{FONT, LABEL_SIZE, padded};
use crate::run::{RunId, stamp_svg};
use crate::text::significant;

/// The name of the column of the energy at wheel weight `weight` (in
/// the force unit).
fn energy_column(weight: f64) -> String {
    format!("spin_energy_at_{}", Shown(weight))
}

/// The CSV header (without its line end): `axis_columns` are the axes'
/// columns in order, `weights` the wheel weights of `[output] weights`.
pub fn study_csv_header(axis_columns: &[String], weights: &[f64]) -> String {
    let mut header = vec!["case".to_owned()];
    header.extend(axis_columns.iter().cloned());
    header.extend(
        [
            "status",
            "lightest_wheel_weight",
            "lightest_radius",
            "lightest_spin_rate",
            "lightest_spin_energy",
        ]
        .map(String::from),
    );
    header.extend(weights.iter().map(|&w| energy_column(w)));
    header.extend(
        [
            "infeasible_mode",
            "infeasible_requirement",
            "infeasible_required",
            "infeasible_best",
            "units",
        ]
        .map(String::from),
    );
    line(&header)
}

/// A number with full precision, or an empty cell when it is not finite.
fn number(x: f64) -> String {
    if x.is_finite() {
        x.to_string()
    } else {
        String::new()
    }
}

/// One case's row (without its line end): `cells` are its axis cells,
/// `weights` the number of requested wheel weights.
pub fn study_csv_row(
    case: u64,
    cells: &[String],
    outcome: &Outcome,
    weights: usize,
    units: Units,
) -> String {
    let mut row = vec![case.to_string()];
    row.extend(cells.iter().cloned());
    match outcome {
        Outcome::Feasible { lightest, energies } => {
            row.push("feasible".to_owned());
            row.extend(
                [
                    lightest.wheel_weight,
                    lightest.radius,
                    lightest.spin_rate,
                    lightest.spin_energy,
                ]
                .map(number),
            );
            debug_assert_eq!(energies.len(), weights);
            row.extend(energies.iter().map(|e| e.map_or_else(String::new, number)));
            row.extend(std::iter::repeat_n(String::new(), 4));
        }
        Outcome::Infeasible {
            mode,
            requirement,
            best_value,
        } => {
            row.push("infeasible".to_owned());
            // The lightest wheel's four columns, then the energies'.
            row.extend(std::iter::repeat_n(String::new(), 4 + weights));
            row.push(mode.name().to_owned());
            row.push(requirement.kind.name().to_owned());
            row.push(number(requirement.value));
            row.push(number(*best_value));
        }
    }
    row.push(units.name().to_owned());
    line(&row)
}

/// The cells as one CSV line, quoted where needed, without its line end.
fn line(cells: &[String]) -> String {
    let mut writer = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    writer
        .write_record(cells)
        .expect("writing into memory cannot fail");
    let mut bytes = writer
        .into_inner()
        .expect("writing into memory cannot fail");
    bytes.pop();
    String::from_utf8(bytes).expect("the cells are text")
}

/// The CSV: the header line, then each row, each with its line end.
pub fn study_csv<'a>(header: &'a str, rows: impl IntoIterator<Item = &'a str>) -> Vec<u8> {
    let mut csv = Vec::new();
    for line in std::iter::once(header).chain(rows) {
        csv.extend_from_slice(line.as_bytes());
        csv.push(b'\n');
    }
    csv
}

/// Panels drawn at most: the first this many axis columns that vary.
const MAX_PANELS: usize = 12;
const PANEL_SIZE: (u32, u32) = (480, 360);
const FEASIBLE_COLOR: RGBColor = RGBColor(31, 119, 180);
const INFEASIBLE_COLOR: RGBColor = RGBColor(214, 39, 40);

/// One axis column's values as positions on a plot.
struct Column {
    name: String,
    positions: Vec<f64>,
    /// The labels of a column of text, by position; empty for numbers.
    categories: Vec<String>,
}

impl Column {
    fn new(name: &str, cells: &[&str]) -> Column {
        if let Ok(positions) = cells.iter().map(|c| c.parse::<f64>()).collect() {
            return Column {
                name: name.to_owned(),
                positions,
                categories: Vec::new(),
            };
        }
        let mut categories: Vec<String> = Vec::new();
        let positions = cells
            .iter()
            .map(|&cell| {
                let index = categories
                    .iter()
                    .position(|c| c == cell)
                    .unwrap_or_else(|| {
                        categories.push(cell.to_owned());
                        categories.len() - 1
                    });
                index as f64
            })
            .collect();
        Column {
            name: name.to_owned(),
            positions,
            categories,
        }
    }

    fn range(&self) -> Range<f64> {
        if self.categories.is_empty() {
            let lo = self.positions.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = self
                .positions
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max);
            padded(lo, hi)
        } else {
            -0.5..self.categories.len() as f64 - 0.5
        }
    }

    fn label(&self, x: f64) -> String {
        if self.categories.is_empty() {
            significant(x, 3)
        } else {
            let index = x.round();
            if (x - index).abs() < 1e-9 && index >= 0.0 {
                self.categories
                    .get(index as usize)
                    .cloned()
                    .unwrap_or_default()
            } else {
                String::new()
            }
        }
    }
}

/// `study.svg` of the run `run_id`: the lightest feasible wheel weight
/// of every case against each axis column of `csv` (a study.csv), one
/// panel per column; an infeasible case is a cross on the panel's floor.
/// `units` are the study's (the CSV's `units` column).
pub fn study_svg_of_run(
    title: &str,
    csv: &[u8],
    units: Units,
    run_id: &RunId,
) -> Result<String, ReportError> {
    Ok(stamp_svg(&study_svg(title, csv, units)?, run_id))
}

fn study_svg(title: &str, csv: &[u8], units: Units) -> Result<String, ReportError> {
    let mut reader = csv::ReaderBuilder::new().from_reader(csv);
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| ReportError::Plot(e.to_string()))?
        .iter()
        .map(str::to_owned)
        .collect();
    let records: Vec<csv::StringRecord> = reader
        .records()
        .collect::<Result<_, _>>()
        .map_err(|e| ReportError::Plot(e.to_string()))?;
    let find = |prefix: &str| {
        header
            .iter()
            .position(|name| name.starts_with(prefix))
            .ok_or_else(|| ReportError::Plot(format!("no column {prefix} in the study's CSV")))
    };
    let status = find("status")?;
    let weight = find("lightest_wheel_weight")?;
    let weight_name = format!("lightest wheel weight W1 [{}]", units.force());
    // A column that holds one value throughout (the fixed end of a
    // range-valued key) has nothing to show.
    let columns: Vec<Column> = (1..status)
        .filter_map(|i| {
            let cells: Vec<&str> = records.iter().map(|r| &r[i]).collect();
            let varies = cells.iter().any(|cell| *cell != cells[0]);
            (varies || status == 2).then(|| Column::new(&header[i], &cells))
        })
        .take(MAX_PANELS)
        .collect();
    let weights: Vec<Option<f64>> = records
        .iter()
        .map(|r| {
            (&r[status] == "feasible")
                .then(|| r[weight].parse().ok())
                .flatten()
        })
        .collect();

    let across = if columns.len() > 1 { 2 } else { 1 };
    let down = columns.len().div_ceil(across).max(1);
    let size = (
        PANEL_SIZE.0 * across as u32,
        PANEL_SIZE.1 * down as u32 + 60,
    );
    let feasible: Vec<f64> = weights.iter().flatten().copied().collect();
    let y_range = if feasible.is_empty() {
        0.0..1.0
    } else {
        let hi = feasible.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let lo = feasible.iter().copied().fold(f64::INFINITY, f64::min);
        let padded = padded(lo, hi);
        padded.start.min(0.0)..padded.end
    };
    let floor = y_range.start;
    let infeasible = weights.iter().filter(|w| w.is_none()).count();

    let mut svg = String::new();
    {
        let figure = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        figure.fill(&WHITE)?;
        let subtitle = format!(
            "lightest feasible wheel against each axis: {} cases, {} feasible, {infeasible} \
             infeasible (× on the floor)",
            records.len(),
            feasible.len()
        );
        let body = figure.titled(&format!("{title}: {subtitle}"), (FONT, LABEL_SIZE))?;
        let panels = body.split_evenly((down, across));
        for (column, panel) in columns.iter().zip(&panels) {
            let mut chart = ChartBuilder::on(panel)
                .caption(&column.name, (FONT, LABEL_SIZE))
                .margin(12)
                .x_label_area_size(36)
                .y_label_area_size(64)
                .build_cartesian_2d(column.range(), y_range.clone())?;
            chart
                .configure_mesh()
                .y_desc(&weight_name)
                .x_label_formatter(&|x| column.label(*x))
                .y_label_formatter(&|y| significant(*y, 3))
                .x_labels(if column.categories.is_empty() {
                    6
                } else {
                    column.categories.len().max(2)
                })
                .axis_desc_style((FONT, LABEL_SIZE))
                .draw()?;
            let points = column.positions.iter().zip(&weights);
            chart.draw_series(points.clone().filter_map(|(&x, w)| {
                w.map(|y| Circle::new((x, y), 3, FEASIBLE_COLOR.filled()))
            }))?;
            chart.draw_series(
                points
                    .filter(|(_, w)| w.is_none())
                    .map(|(&x, _)| Cross::new((x, floor), 4, INFEASIBLE_COLOR.stroke_width(2))),
            )?;
        }
        figure.present()?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use model::Mode;
    use optimizer::requirement::{Kind, Requirement};
    use study::Lightest;

    fn feasible(energies: Vec<Option<f64>>) -> Outcome {
        Outcome::Feasible {
            lightest: Lightest {
                wheel_weight: 138.5,
                radius: 3.5,
                spin_rate: 171.25,
                spin_energy: f64::INFINITY,
            },
            energies,
        }
    }

    #[test]
    fn rows_line_up_with_the_header() {
        let columns = [
            "load.weight".to_owned(),
            "envelope.cable_length[0]".to_owned(),
        ];
        let header = study_csv_header(&columns, &[500.0, 1000.0]);
        assert_eq!(
            header,
            "case,load.weight,envelope.cable_length[0],status,lightest_wheel_weight,\
             lightest_radius,lightest_spin_rate,lightest_spin_energy,spin_energy_at_500,\
             spin_energy_at_1000,infeasible_mode,infeasible_requirement,infeasible_required,\
             infeasible_best,units"
        );
        let cells = ["5000".to_owned(), "60".to_owned()];
        let good = study_csv_row(
            3,
            &cells,
            &feasible(vec![Some(1.5), None]),
            2,
            Units::Imperial,
        );
        assert_eq!(
            good,
            "3,5000,60,feasible,138.5,3.5,171.25,,1.5,,,,,,imperial"
        );
        let bad = study_csv_row(
            4,
            &cells,
            &Outcome::Infeasible {
                mode: Mode::Lateral,
                requirement: Requirement {
                    kind: Kind::Hurwitz,
                    value: 0.01,
                },
                best_value: 0.004,
            },
            2,
            Units::Si,
        );
        let width = header.split(',').count();
        assert_eq!(good.split(',').count(), width);
        assert_eq!(
            bad,
            "4,5000,60,infeasible,,,,,,,lateral,hurwitz,0.01,0.004,si"
        );
        assert_eq!(bad.split(',').count(), width);
    }

    #[test]
    fn the_plot_has_a_point_per_feasible_case_and_a_cross_per_other() {
        let csv = "case,load.weight,wheel.shape,status,lightest_wheel_weight\n\
                   0,5000,disk,feasible,70\n1,10000,ring,feasible,140\n2,20000,disk,infeasible,\n";
        let svg = study_svg("t", csv.as_bytes(), Units::Si).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let circles = doc
            .descendants()
            .filter(|n| n.has_tag_name("circle"))
            .count();
        assert_eq!(circles, 2 * 2, "two feasible cases in each of two panels");
        assert!(svg.contains("ring") && svg.contains("disk"));
        assert!(svg.contains("lightest wheel weight W1 [N]"));
    }
}
