//! The shortest stable cable against the drag-to-weight ratio, for each
//! mode, with and without a wheel: `curves.csv` and `curves.svg`, the
//! seed's Figs. 2–6.

use model::{Mode, SlungLoad, Wheel};
use optimizer::cable::{StableCables, stable_cable_lengths};
use optimizer::problem::Problem;
use optimizer::requirement::{Kind, Requirement};
use plotters::prelude::*;

use crate::ReportError;
use crate::plot::{CAPTION_SIZE, FIGURE_SIZE, FONT, LABEL_SIZE, log_axis, padded};
use crate::text::significant;

/// The columns of `curves.csv`, in order: the three of FORMATS.md, then the
/// upper end of each mode's first stable interval (`inf` when unbounded).
pub const CURVES_CSV_HEADER: &str = "drag_to_weight,lateral_cable_min,longitudinal_cable_min,\
lateral_cable_max,longitudinal_cable_max";

/// The stable cable lengths of both modes at one drag-to-weight ratio.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveRow {
    /// δ = D/W.
    pub drag_to_weight: f64,
    /// Lateral quartic, seed Eq. (4).
    pub lateral: StableCables,
    /// Longitudinal quartic, seed Eq. (3).
    pub longitudinal: StableCables,
}

impl CurveRow {
    /// Plain stability (Hurwitz margin above 0), as in the seed's figures,
    /// of `wheel` on `system` at δ = `drag_to_weight`.
    pub fn compute(system: &SlungLoad, wheel: &Wheel, drag_to_weight: f64) -> CurveRow {
        let stability = Requirement {
            kind: Kind::Hurwitz,
            value: 0.0,
        };
        let stable = |mode| stable_cable_lengths(system, wheel, mode, drag_to_weight, &stability);
        CurveRow {
            drag_to_weight,
            lateral: stable(Mode::Lateral),
            longitudinal: stable(Mode::Longitudinal),
        }
    }
}

/// A cable length for the CSV: `inf` for no stable length (or an unbounded
/// interval), never `NaN`.
fn cable_field(length: f64) -> String {
    if length.is_finite() {
        length.to_string()
    } else {
        "inf".to_owned()
    }
}

/// `curves.csv`: the header, then one row per D/W.
pub fn curves_csv(rows: &[CurveRow]) -> Vec<u8> {
    let mut csv = format!("{CURVES_CSV_HEADER}\n");
    for row in rows {
        let fields = [
            row.drag_to_weight.to_string(),
            cable_field(row.lateral.shortest()),
            cable_field(row.longitudinal.shortest()),
            cable_field(row.lateral.first_upper()),
            cable_field(row.longitudinal.first_upper()),
        ];
        csv.push_str(&fields.join(","));
        csv.push('\n');
    }
    csv.into_bytes()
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

    fn hand_made_rows() -> Vec<CurveRow> {
        vec![
            CurveRow {
                drag_to_weight: 0.03,
                lateral: cables(&[(51.5, f64::INFINITY)]),
                longitudinal: cables(&[]),
            },
            CurveRow {
                drag_to_weight: 0.1,
                lateral: cables(&[(15.25, 400.0), (900.0, f64::INFINITY)]),
                longitudinal: cables(&[(0.0, f64::INFINITY)]),
            },
        ]
    }

    #[test]
    fn csv_has_the_formats_columns_first_and_writes_inf() {
        let csv = String::from_utf8(curves_csv(&hand_made_rows())).unwrap();
        assert_eq!(
            csv,
            "drag_to_weight,lateral_cable_min,longitudinal_cable_min,\
             lateral_cable_max,longitudinal_cable_max\n\
             0.03,51.5,inf,inf,inf\n\
             0.1,15.25,0,400,inf\n"
        );
        assert!(!csv.to_lowercase().contains("nan"));
    }

    #[test]
    fn computed_rows_match_the_cable_module() {
        let problem = container();
        let row = CurveRow::compute(&problem.system, &Wheel::none(), 0.05);
        let plain = Requirement {
            kind: Kind::Hurwitz,
            value: 0.0,
        };
        let expected =
            stable_cable_lengths(&problem.system, &Wheel::none(), Mode::Lateral, 0.05, &plain);
        assert_eq!(row.lateral, expected);
        assert_eq!(row.drag_to_weight, 0.05);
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
            .map(|&drag_to_weight| CurveRow::compute(&problem.system, &wheel, drag_to_weight))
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
            CurveRow {
                drag_to_weight: 0.01,
                lateral: cables(&[(40.0, f64::INFINITY)]),
                longitudinal: cables(&[]),
            },
            CurveRow {
                drag_to_weight: 0.02,
                lateral: cables(&[]),
                longitudinal: cables(&[]),
            },
            CurveRow {
                drag_to_weight: 0.03,
                lateral: cables(&[(30.0, f64::INFINITY)]),
                longitudinal: cables(&[]),
            },
            CurveRow {
                drag_to_weight: 0.04,
                lateral: cables(&[(20.0, f64::INFINITY)]),
                longitudinal: cables(&[]),
            },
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
