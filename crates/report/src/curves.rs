//! The shortest stable cable against the drag-to-weight ratio, for each
//! mode, with and without a wheel: `curves.csv` and `curves.svg`, Figs.
//! 2–6 of Micale and Poli; and the shortest cable meeting each requirement
//! of the problem file.

use model::{Mode, SlungLoad, Wheel};
use optimizer::cable::{StableCables, stable_cable_lengths};
use optimizer::problem::Problem;
use optimizer::requirement::{Kind, Requirement};
use optimizer::sensitivity::requirement_name;
use plotters::prelude::*;
use serde::Serialize;

use crate::ReportError;
use crate::plot::{CAPTION_SIZE, FIGURE_SIZE, FONT, LABEL_SIZE, log_axis, padded};
use crate::text::significant;

/// The first columns of `curves.csv`, in order: D/W and each mode's
/// shortest stable cable (the original three), the upper end of each
/// mode's first stable interval, and the airspeed `U0` at that D/W. Then
/// come two columns per requirement of the file ([`curves_csv_header`]).
pub const CURVES_CSV_HEADER: &str = "drag_to_weight,lateral_cable_min,longitudinal_cable_min,\
lateral_cable_max,longitudinal_cable_max,airspeed";

/// The stable cable lengths of both modes at one drag-to-weight ratio,
/// and the lengths meeting each requirement of the problem.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveRow {
    /// δ = D/W.
    pub drag_to_weight: f64,
    /// `U0` at δ, kt or m/s.
    pub airspeed: f64,
    /// Lateral quartic, Eq. (4), plain stability.
    pub lateral: StableCables,
    /// Longitudinal quartic, Eq. (3), plain stability.
    pub longitudinal: StableCables,
    /// The cable lengths meeting each requirement, in the order of
    /// [`requirements_of`].
    pub required: Vec<StableCables>,
}

/// Every requirement of `problem`, lateral first, each with its mode.
pub fn requirements_of(problem: &Problem) -> Vec<(Mode, Requirement)> {
    Mode::ALL
        .into_iter()
        .flat_map(|mode| {
            problem
                .stability
                .of(mode)
                .list
                .iter()
                .map(move |r| (mode, *r))
        })
        .collect()
}

impl CurveRow {
    /// Plain stability (Hurwitz margin above 0), as in Figs. 2–6, of
    /// `wheel` on `system` at δ = `drag_to_weight`, and each of
    /// `requirements`.
    pub fn compute(
        system: &SlungLoad,
        wheel: &Wheel,
        drag_to_weight: f64,
        requirements: &[(Mode, Requirement)],
    ) -> CurveRow {
        let stability = Requirement {
            kind: Kind::Hurwitz,
            value: 0.0,
        };
        let meeting = |mode, requirement: &Requirement| {
            stable_cable_lengths(system, wheel, mode, drag_to_weight, requirement)
        };
        CurveRow {
            drag_to_weight,
            airspeed: system.airspeed(drag_to_weight),
            lateral: meeting(Mode::Lateral, &stability),
            longitudinal: meeting(Mode::Longitudinal, &stability),
            required: requirements
                .iter()
                .map(|(mode, requirement)| meeting(*mode, requirement))
                .collect(),
        }
    }
}

/// The header of `curves.csv`: [`CURVES_CSV_HEADER`], then for each
/// requirement `<mode>_<kind>_cable_min` and `<mode>_<kind>_cable_max`.
pub fn curves_csv_header(requirements: &[(Mode, Requirement)]) -> String {
    let mut header = CURVES_CSV_HEADER.to_owned();
    for (mode, requirement) in requirements {
        let name = requirement_name(*mode, requirement.kind);
        header.push_str(&format!(",{name}_cable_min,{name}_cable_max"));
    }
    header
}

/// A cable length for the CSV: an empty cell for no stable length (or an
/// unbounded interval), never `inf` (which spreadsheets read as text) nor
/// `NaN`.
fn cable_field(length: f64) -> String {
    if length.is_finite() {
        length.to_string()
    } else {
        String::new()
    }
}

/// `curves.csv`: the header, then one row per D/W.
pub fn curves_csv(requirements: &[(Mode, Requirement)], rows: &[CurveRow]) -> Vec<u8> {
    let mut csv = curves_csv_header(requirements) + "\n";
    for row in rows {
        let mut fields = vec![
            row.drag_to_weight.to_string(),
            cable_field(row.lateral.shortest()),
            cable_field(row.longitudinal.shortest()),
            cable_field(row.lateral.first_upper()),
            cable_field(row.longitudinal.first_upper()),
            row.airspeed.to_string(),
        ];
        for cables in &row.required {
            fields.push(cable_field(cables.shortest()));
            fields.push(cable_field(cables.first_upper()));
        }
        csv.push_str(&fields.join(","));
        csv.push('\n');
    }
    csv.into_bytes()
}

/// One mode's or requirement's cable lengths in `curves --json`: `null`
/// for no stable length (`cable_min`) or no upper end (`cable_max`).
#[derive(Serialize)]
struct CablesRecord {
    cable_min: Option<f64>,
    cable_max: Option<f64>,
    /// Every interval `[low, high]`, `high` `null` when unbounded.
    intervals: Vec<(f64, Option<f64>)>,
}

impl CablesRecord {
    fn new(cables: &StableCables) -> Self {
        let finite = |x: f64| x.is_finite().then_some(x);
        CablesRecord {
            cable_min: finite(cables.shortest()),
            cable_max: finite(cables.first_upper()),
            intervals: cables
                .intervals
                .iter()
                .map(|&(lo, hi)| (lo, finite(hi)))
                .collect(),
        }
    }
}

#[derive(Serialize)]
struct CurveRecord {
    drag_to_weight: f64,
    airspeed: f64,
    lateral: CablesRecord,
    longitudinal: CablesRecord,
    /// By `<mode>_<kind>`.
    required: std::collections::BTreeMap<String, CablesRecord>,
}

#[derive(Serialize)]
struct CurvesFile {
    problem: String,
    units: &'static str,
    /// `null` for the box alone.
    wheel: Option<crate::front::WheelRecord>,
    rows: Vec<CurveRecord>,
    units_of: CurvesUnits,
}

#[derive(Serialize)]
struct CurvesUnits {
    cable_length: &'static str,
    airspeed: &'static str,
}

/// `curves --json`: the rows of `curves.csv` with every stable interval.
pub fn curves_json(
    problem: &Problem,
    wheel: Option<&Wheel>,
    requirements: &[(Mode, Requirement)],
    rows: &[CurveRow],
) -> Vec<u8> {
    let units = problem.system.units;
    let file = CurvesFile {
        problem: problem.name.clone(),
        units: units.name(),
        wheel: wheel.map(|w| crate::front::WheelRecord::new(problem, w)),
        rows: rows
            .iter()
            .map(|row| CurveRecord {
                drag_to_weight: row.drag_to_weight,
                airspeed: row.airspeed,
                lateral: CablesRecord::new(&row.lateral),
                longitudinal: CablesRecord::new(&row.longitudinal),
                required: requirements
                    .iter()
                    .zip(&row.required)
                    .map(|((mode, r), cables)| {
                        (requirement_name(*mode, r.kind), CablesRecord::new(cables))
                    })
                    .collect(),
            })
            .collect(),
        units_of: CurvesUnits {
            cable_length: units.length(),
            airspeed: units.airspeed(),
        },
    };
    let mut json = serde_json::to_vec_pretty(&file).expect("plain structs serialise to JSON");
    json.push(b'\n');
    json
}

/// One plotted curve: which rows, which mode, how it looks.
struct Curve<'a> {
    rows: &'a [CurveRow],
    mode: Mode,
    label: String,
    color: RGBColor,
    dashed: bool,
}

impl Curve<'_> {
    fn shortest(&self, row: &CurveRow) -> f64 {
        match self.mode {
            Mode::Lateral => row.lateral.shortest(),
            Mode::Longitudinal => row.longitudinal.shortest(),
        }
    }

    /// Runs of consecutive plottable points: a D/W with no stable cable (or
    /// a zero length, which a log axis cannot show) breaks the line rather
    /// than being bridged.
    fn segments(&self) -> Vec<Vec<(f64, f64)>> {
        let mut segments: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for row in self.rows {
            let length = self.shortest(row);
            if length.is_finite() && length > 0.0 {
                segments
                    .last_mut()
                    .expect("never empty")
                    .push((row.drag_to_weight, length));
            } else if !segments.last().expect("never empty").is_empty() {
                segments.push(Vec::new());
            }
        }
        segments.retain(|segment| !segment.is_empty());
        segments
    }

    fn style(&self) -> ShapeStyle {
        self.color.stroke_width(2)
    }
}

const LATERAL_COLOR: RGBColor = RGBColor(31, 119, 180);
const LONGITUDINAL_COLOR: RGBColor = RGBColor(214, 39, 40);
const DASH: u32 = 8;
const DASH_GAP: u32 = 5;

/// `curves.svg`: shortest stable cable (log axis) against D/W for both
/// modes, without a wheel (dashed) and, when given, with a wheel (solid),
/// over the shaded flown envelope. `wheel_label` describes that wheel in
/// the caption, e.g. `W1/W 0.05, r 3.5 ft, 171 rad/s`.
pub fn curves_svg(
    problem: &Problem,
    without_wheel: &[CurveRow],
    with_wheel: Option<&[CurveRow]>,
    wheel_label: Option<&str>,
) -> Result<String, ReportError> {
    let units = problem.system.units;
    let mut curves = Vec::new();
    for (mode, color) in [
        (Mode::Lateral, LATERAL_COLOR),
        (Mode::Longitudinal, LONGITUDINAL_COLOR),
    ] {
        curves.push(Curve {
            rows: without_wheel,
            mode,
            label: format!("{}, no wheel", mode.name()),
            color,
            dashed: true,
        });
        if let Some(rows) = with_wheel {
            curves.push(Curve {
                rows,
                mode,
                label: format!("{}, with wheel", mode.name()),
                color,
                dashed: false,
            });
        }
    }

    let envelope = &problem.envelope;
    let points: Vec<(f64, f64)> = curves.iter().flat_map(Curve::segments).flatten().collect();
    let drags = points
        .iter()
        .map(|point| point.0)
        .chain([envelope.drag_to_weight.lo, envelope.drag_to_weight.hi]);
    let lengths = points
        .iter()
        .map(|point| point.1)
        .chain([envelope.cable_length.lo, envelope.cable_length.hi]);
    let drag_axis = padded(
        drags.clone().fold(f64::INFINITY, f64::min),
        drags.fold(f64::NEG_INFINITY, f64::max),
    );
    // The envelope's lengths are positive, so the log axis is never empty.
    let length_axis = lengths.clone().fold(f64::INFINITY, f64::min) / 1.5
        ..lengths.fold(f64::NEG_INFINITY, f64::max) * 1.5;

    let mut svg = String::new();
    {
        let figure = SVGBackend::with_string(&mut svg, FIGURE_SIZE).into_drawing_area();
        figure.fill(&WHITE)?;
        let caption = match (with_wheel, wheel_label) {
            (Some(_), Some(label)) => {
                format!("shortest stable cable without a wheel and with {label}")
            }
            (Some(_), None) => "shortest stable cable without and with the wheel".to_owned(),
            (None, _) => "shortest stable cable without a wheel".to_owned(),
        };
        // The problem's name and the wheel would not fit on one line.
        let body = figure.titled(&problem.name, (FONT, CAPTION_SIZE))?;
        let mut chart = ChartBuilder::on(&body)
            .caption(caption, (FONT, LABEL_SIZE))
            .margin(20)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(drag_axis, log_axis(length_axis))?;
        chart
            .configure_mesh()
            .x_desc("drag-to-weight ratio D/W")
            .y_desc(format!("shortest stable cable [{}]", units.length()))
            .x_label_formatter(&|drag| significant(*drag, 3))
            .y_label_formatter(&|length| significant(*length, 3))
            .axis_desc_style((FONT, LABEL_SIZE))
            .draw()?;

        let shade = BLACK.mix(0.08).filled();
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [
                    (envelope.drag_to_weight.lo, envelope.cable_length.lo),
                    (envelope.drag_to_weight.hi, envelope.cable_length.hi),
                ],
                shade,
            )))?
            .label("flown envelope")
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], shade));

        for curve in &curves {
            let (style, dashed) = (curve.style(), curve.dashed);
            // Labelled on an empty series, so that a curve with no stable
            // cable anywhere still has its legend entry.
            chart
                .draw_series(LineSeries::new(std::iter::empty(), style))?
                .label(curve.label.as_str())
                .legend(move |(x, y)| {
                    // Two dashes, touching for a solid curve.
                    let (dash, gap) = (DASH as i32, DASH_GAP as i32);
                    let second = if dashed { dash + gap } else { dash };
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (dash, 0)], style)
                        + PathElement::new(vec![(second, 0), (2 * dash + gap, 0)], style)
                });
            for segment in curve.segments() {
                if curve.dashed {
                    chart.draw_series(DashedLineSeries::new(segment, DASH, DASH_GAP, style))?;
                } else {
                    chart.draw_series(LineSeries::new(segment, style))?;
                }
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font((FONT, LABEL_SIZE))
            .draw()?;
        figure.present()?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::container;
    use model::WheelShape;

    fn cables(intervals: &[(f64, f64)]) -> StableCables {
        StableCables {
            intervals: intervals.to_vec(),
        }
    }

    fn row(drag_to_weight: f64, lateral: StableCables, longitudinal: StableCables) -> CurveRow {
        CurveRow {
            drag_to_weight,
            airspeed: 40.0,
            lateral,
            longitudinal,
            required: Vec::new(),
        }
    }

    fn hand_made_rows() -> Vec<CurveRow> {
        vec![
            row(0.03, cables(&[(51.5, f64::INFINITY)]), cables(&[])),
            row(
                0.1,
                cables(&[(15.25, 400.0), (900.0, f64::INFINITY)]),
                cables(&[(0.0, f64::INFINITY)]),
            ),
        ]
    }

    #[test]
    fn csv_has_the_original_columns_first_and_empty_cells_for_no_length() {
        let mut rows = hand_made_rows();
        rows[0].required = vec![cables(&[(80.0, f64::INFINITY)])];
        rows[1].required = vec![cables(&[])];
        let damping = Requirement {
            kind: Kind::Damping,
            value: 0.003,
        };
        let csv = String::from_utf8(curves_csv(&[(Mode::Lateral, damping)], &rows)).unwrap();
        assert_eq!(
            csv,
            "drag_to_weight,lateral_cable_min,longitudinal_cable_min,\
             lateral_cable_max,longitudinal_cable_max,airspeed,\
             lateral_damping_cable_min,lateral_damping_cable_max\n\
             0.03,51.5,,,,40,80,\n\
             0.1,15.25,0,400,,40,,\n"
        );
        assert!(!csv.to_lowercase().contains("nan") && !csv.contains("inf"));
    }

    #[test]
    fn json_says_null_where_the_csv_is_empty() {
        let problem = container();
        let json: serde_json::Value =
            serde_json::from_slice(&curves_json(&problem, None, &[], &hand_made_rows())).unwrap();
        let first = &json["rows"][0];
        assert_eq!(first["lateral"]["cable_min"], 51.5);
        assert_eq!(first["lateral"]["cable_max"], serde_json::Value::Null);
        assert_eq!(first["longitudinal"]["cable_min"], serde_json::Value::Null);
        assert_eq!(
            json["rows"][1]["lateral"]["intervals"],
            serde_json::json!([[15.25, 400.0], [900.0, null]])
        );
        assert_eq!(json["wheel"], serde_json::Value::Null);
        assert_eq!(json["units_of"]["airspeed"], "kt");
    }

    #[test]
    fn computed_rows_match_the_cable_module() {
        let problem = container();
        let requirements = requirements_of(&problem);
        let row = CurveRow::compute(&problem.system, &Wheel::none(), 0.05, &requirements);
        let plain = Requirement {
            kind: Kind::Hurwitz,
            value: 0.0,
        };
        let expected =
            stable_cable_lengths(&problem.system, &Wheel::none(), Mode::Lateral, 0.05, &plain);
        assert_eq!(row.lateral, expected);
        assert_eq!(row.drag_to_weight, 0.05);
        assert_eq!(row.airspeed, problem.system.airspeed(0.05));
        // The file's lateral η ≥ 0.01 needs a longer cable than η > 0.
        assert_eq!(requirements.len(), 2);
        assert_eq!(
            row.required[0],
            stable_cable_lengths(
                &problem.system,
                &Wheel::none(),
                Mode::Lateral,
                0.05,
                &requirements[0].1
            )
        );
        assert!(row.required[0].shortest() > row.lateral.shortest());
    }

    #[test]
    fn svg_has_the_axes_the_legend_and_no_infinite_values() {
        let problem = container();
        let wheel = Wheel {
            shape: WheelShape::Disk,
            fraction: 0.05,
            radius: 3.5,
            spin: 100.0,
        };
        let rows = hand_made_rows();
        let with_wheel: Vec<CurveRow> = [0.03, 0.06, 0.1]
            .iter()
            .map(|&drag_to_weight| CurveRow::compute(&problem.system, &wheel, drag_to_weight, &[]))
            .collect();
        let label = "wheel W1/W 0.05, r 3.5 ft, 100 rad/s";
        let svg = curves_svg(&problem, &rows, Some(&with_wheel), Some(label)).unwrap();
        for text in [
            "drag-to-weight ratio D/W",
            "shortest stable cable [ft]",
            "lateral, no wheel",
            "longitudinal, no wheel",
            "lateral, with wheel",
            "longitudinal, with wheel",
            "flown envelope",
            "without a wheel and with wheel W1/W 0.05, r 3.5 ft, 100 rad/s",
        ] {
            assert!(svg.contains(text), "{text} missing");
        }
        assert!(!svg.contains("NaN") && !svg.contains("inf"));

        let without = curves_svg(&problem, &rows, None, Some(label)).unwrap();
        assert!(without.contains("without a wheel"));
        assert!(!without.contains("with wheel"));
    }

    #[test]
    fn segments_break_at_missing_lengths() {
        let rows = vec![
            row(0.01, cables(&[(40.0, f64::INFINITY)]), cables(&[])),
            row(0.02, cables(&[]), cables(&[])),
            row(0.03, cables(&[(30.0, f64::INFINITY)]), cables(&[])),
            row(0.04, cables(&[(20.0, f64::INFINITY)]), cables(&[])),
        ];
        let curve = |mode| Curve {
            rows: &rows,
            mode,
            label: String::new(),
            color: BLACK,
            dashed: false,
        };
        assert_eq!(
            curve(Mode::Lateral).segments(),
            vec![vec![(0.01, 40.0)], vec![(0.03, 30.0), (0.04, 20.0)]]
        );
        assert!(curve(Mode::Longitudinal).segments().is_empty());
    }
}
