//! `front.svg`: wheel weight `W1` against spin energy `E`, the front's
//! designs joined by a line, the lightest and the heaviest annotated; for
//! an infeasible problem, the diagnosis in words.

use std::ops::Range;

use optimizer::problem::Problem;
use optimizer::{FrontPoint, Solution, Status};
use plotters::coord::Shift;
use plotters::coord::combinators::WithKeyPoints;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::ReportError;
use crate::diagnosis::diagnosis_message;
use crate::run::{RunId, stamp_svg};
use crate::text::{significant, wheel_geometry, wrap};

/// Width and height of every figure, in pixels.
pub(crate) const FIGURE_SIZE: (u32, u32) = (960, 640);
pub(crate) const FONT: &str = "sans-serif";
pub(crate) const CAPTION_SIZE: u32 = 22;
pub(crate) const LABEL_SIZE: u32 = 16;
const ANNOTATION_SIZE: u32 = 14;
/// Energies spanning more than this ratio get a logarithmic axis: on a
/// linear one the heavy wheels' energies would sit flat on the axis.
const LOG_AXIS_RATIO: f64 = 10.0;
/// Characters per line of a message; the built-in font estimate puts 90
/// characters of `LABEL_SIZE` well inside the figure.
const MESSAGE_WIDTH: usize = 90;

/// The figure area the plots draw on.
pub(crate) type Figure<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// [`front_svg`] of the run `run_id`, which its `<metadata>` names.
pub fn front_svg_of_run(
    problem: &Problem,
    solution: &Solution,
    run_id: &RunId,
) -> Result<String, ReportError> {
    Ok(stamp_svg(&front_svg(problem, solution)?, run_id))
}

/// `front.svg` as text.
pub fn front_svg(problem: &Problem, solution: &Solution) -> Result<String, ReportError> {
    let mut svg = String::new();
    {
        let figure = SVGBackend::with_string(&mut svg, FIGURE_SIZE).into_drawing_area();
        figure.fill(&WHITE)?;
        match (&solution.status, solution.points.as_slice()) {
            (Status::Infeasible(diagnosis), _) => draw_message(
                &figure,
                &problem.name,
                "infeasible",
                &diagnosis_message(problem, diagnosis),
            )?,
            (Status::Optimal, []) => draw_message(
                &figure,
                &problem.name,
                "no Pareto points",
                "the solver reported an empty front",
            )?,
            (Status::Optimal, points) => match energy_axis(points) {
                EnergyAxis::Linear(energies) => {
                    draw_front(&figure, problem, points, RangedCoordf64::from(energies))?
                }
                EnergyAxis::Log(energies) => {
                    draw_front(&figure, problem, points, log_axis(energies))?
                }
            },
        }
        figure.present()?;
    }
    Ok(svg)
}

/// How the energy axis is scaled, over which range.
#[derive(Debug, Clone, PartialEq)]
enum EnergyAxis {
    /// From zero, so that energies compare by length.
    Linear(Range<f64>),
    Log(Range<f64>),
}

fn energy_axis(points: &[FrontPoint]) -> EnergyAxis {
    let energies = points
        .iter()
        .map(|point| point.spin_energy)
        .filter(|energy| energy.is_finite());
    let lowest = energies.clone().fold(f64::INFINITY, f64::min);
    let highest = energies.fold(f64::NEG_INFINITY, f64::max);
    if lowest > 0.0 && highest / lowest > LOG_AXIS_RATIO {
        EnergyAxis::Log(lowest / 1.5..highest * 1.5)
    } else if highest > 0.0 {
        EnergyAxis::Linear(0.0..highest * 1.1)
    } else {
        EnergyAxis::Linear(0.0..1.0)
    }
}

/// `[lo, hi]` widened by a margin, and never empty.
pub(crate) fn padded(lo: f64, hi: f64) -> Range<f64> {
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else if lo != 0.0 {
        0.1 * lo.abs()
    } else {
        1.0
    };
    lo - pad..hi + pad
}

/// A logarithmic axis over `range` (positive) with ticks at 1, 2 and 5
/// times the powers of ten (every digit on a narrow range) and faint lines
/// at the other digits; plotters' own log ticks repeat labels.
pub(crate) fn log_axis(range: Range<f64>) -> WithKeyPoints<LogCoord<f64>> {
    let digit_multiples = |digits: &[f64]| -> Vec<f64> {
        // Clamped to the powers of ten an f64 has, so that an infinite end
        // cannot make the loop run over every i32.
        let power = |x: f64| x.log10().clamp(-324.0, 309.0);
        let (lowest, highest) = (power(range.start).floor(), power(range.end).ceil());
        (lowest as i32..=highest as i32)
            .flat_map(|power| digits.iter().map(move |digit| digit * 10f64.powi(power)))
            .filter(|tick| range.contains(tick))
            .collect()
    };
    let all_digits = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0];
    let mut labelled = digit_multiples(&[1.0, 2.0, 5.0]);
    if labelled.len() < 3 {
        labelled = digit_multiples(&all_digits);
    }
    let faint: Vec<f64> = digit_multiples(&all_digits)
        .into_iter()
        .filter(|tick| !labelled.contains(tick))
        .collect();
    range
        .clone()
        .log_scale()
        .with_key_points(labelled)
        .with_light_points(faint)
}

/// Generic in the energy axis, which is linear or logarithmic.
fn draw_front<Energy>(
    figure: &Figure,
    problem: &Problem,
    points: &[FrontPoint],
    energy_axis: Energy,
) -> Result<(), ReportError>
where
    Energy: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let units = problem.system.units;
    let weights = points.iter().map(|point| point.wheel_weight);
    let weight_axis = padded(
        weights.clone().fold(f64::INFINITY, f64::min),
        weights.fold(f64::NEG_INFINITY, f64::max),
    );
    let mut chart = ChartBuilder::on(figure)
        .caption(
            format!("{}: Pareto front", problem.name),
            (FONT, CAPTION_SIZE),
        )
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(90)
        .build_cartesian_2d(weight_axis, energy_axis)?;
    chart
        .configure_mesh()
        .x_desc(format!("wheel weight W1 [{}]", units.force()))
        .y_desc(format!("spin energy E [{}]", units.energy()))
        .x_label_formatter(&|weight| significant(*weight, 3))
        .y_label_formatter(&|energy| significant(*energy, 3))
        .axis_desc_style((FONT, LABEL_SIZE))
        .draw()?;

    let at = |point: &FrontPoint| (point.wheel_weight, point.spin_energy);
    chart.draw_series(LineSeries::new(points.iter().map(at), BLUE.stroke_width(2)))?;
    chart.draw_series(
        points
            .iter()
            .map(|point| Circle::new(at(point), 4, BLUE.filled())),
    )?;

    let by_weight = |a: &&FrontPoint, b: &&FrontPoint| a.wheel_weight.total_cmp(&b.wheel_weight);
    let lightest = points.iter().min_by(by_weight).expect("a non-empty front");
    let heaviest = points.iter().max_by(by_weight).expect("a non-empty front");
    let describe = |role: &str, point: &FrontPoint| {
        [
            format!(
                "{role}: W1 {} {}, E {} {}",
                significant(point.wheel_weight, 3),
                units.force(),
                significant(point.spin_energy, 3),
                units.energy()
            ),
            wheel_geometry(units, &point.wheel),
        ]
    };
    if std::ptr::eq(lightest, heaviest) {
        annotate(
            &mut chart,
            at(lightest),
            describe("only design", lightest),
            NotePlace::AboveRight,
        )?;
    } else {
        // The front falls from the light wheel's high energy to the heavy
        // wheel's low one: the notes go where the line is not.
        annotate(
            &mut chart,
            at(lightest),
            describe("lightest", lightest),
            NotePlace::AboveRight,
        )?;
        annotate(
            &mut chart,
            at(heaviest),
            describe("heaviest", heaviest),
            NotePlace::BelowLeft,
        )?;
    }
    Ok(())
}

/// Where a note goes relative to its point.
#[derive(Clone, Copy)]
enum NotePlace {
    AboveRight,
    BelowLeft,
}

fn annotate<Energy>(
    chart: &mut ChartContext<SVGBackend, Cartesian2d<RangedCoordf64, Energy>>,
    at: (f64, f64),
    lines: [String; 2],
    place: NotePlace,
) -> Result<(), ReportError>
where
    Energy: Ranged<ValueType = f64>,
{
    let line_height = ANNOTATION_SIZE as i32 + 4;
    let (anchor, dx, top) = match place {
        NotePlace::AboveRight => (HPos::Left, 10, -8 - 2 * line_height),
        NotePlace::BelowLeft => (HPos::Right, -10, 8),
    };
    let style =
        TextStyle::from((FONT, ANNOTATION_SIZE).into_font()).pos(Pos::new(anchor, VPos::Top));
    let [first, second] = lines;
    let note = EmptyElement::at(at)
        + Text::new(first, (dx, top), style.clone())
        + Text::new(second, (dx, top + line_height), style);
    chart.draw_series(std::iter::once(note))?;
    Ok(())
}

/// A figure that has no data to show: the title, a headline and a message
/// wrapped into lines.
pub(crate) fn draw_message(
    figure: &Figure,
    title: &str,
    headline: &str,
    message: &str,
) -> Result<(), ReportError> {
    let body = figure.titled(title, (FONT, CAPTION_SIZE))?;
    body.draw(&Text::new(
        headline,
        (40, 40),
        (FONT, 2 * LABEL_SIZE).into_font().color(&RED),
    ))?;
    for (k, line) in wrap(message, MESSAGE_WIDTH).iter().enumerate() {
        let y = 100 + k as i32 * (LABEL_SIZE as i32 + 8);
        body.draw(&Text::new(line.as_str(), (40, y), (FONT, LABEL_SIZE)))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{container, front_point, infeasible, longitudinal_diagnosis, optimal};
    use optimizer::Active;

    #[test]
    fn front_plot_has_unit_labelled_axes_and_annotations() {
        let problem = container();
        let svg = front_svg(&problem, &optimal(&problem)).unwrap();
        assert!(svg.starts_with("<svg"));
        for text in [
            "wheel weight W1 [lbf]",
            "spin energy E [ft·lbf]",
            "8x8x20 ft container, single-point suspension",
            "lightest: W1 100 lbf",
            "heaviest: W1 2000 lbf",
            "r 3.5 ft, ω1 171 rad/s, tip 600 ft/s",
            "r 3.5 ft, ω1 8.2 rad/s, tip 28.7 ft/s",
        ] {
            assert!(svg.contains(text), "{text} missing");
        }
        assert_eq!(svg.matches("<circle").count(), 3);
    }

    #[test]
    fn wide_energy_spans_get_a_log_axis() {
        let problem = container();
        let solution = optimal(&problem);
        assert!(matches!(energy_axis(&solution.points), EnergyAxis::Log(_)));
        let narrow = &solution.points[1..];
        assert!(matches!(energy_axis(narrow), EnergyAxis::Linear(_)));
    }

    #[test]
    fn log_ticks_are_round_numbers() {
        let axis = log_axis(1.2e4..4.2e5);
        assert_eq!(axis.bold_points(), [2e4, 5e4, 1e5, 2e5]);
        assert_eq!(
            axis.light_points(),
            [3e4, 4e4, 6e4, 7e4, 8e4, 9e4, 3e5, 4e5]
        );
        // Less than a decade: every digit is labelled.
        assert_eq!(
            log_axis(73.0..285.0).bold_points(),
            [80.0, 90.0, 100.0, 200.0]
        );
    }

    #[test]
    fn one_point_or_zero_energy_draws_without_panicking() {
        let problem = container();
        let mut solution = optimal(&problem);
        solution.points = vec![front_point(&problem, 0.01, 0.0, vec![Active::MinFraction])];
        assert_eq!(energy_axis(&solution.points), EnergyAxis::Linear(0.0..1.0));
        let svg = front_svg(&problem, &solution).unwrap();
        assert!(svg.contains("only design: W1 100 lbf, E 0 ft·lbf"));

        solution
            .points
            .push(front_point(&problem, 0.02, 10.0, Vec::new()));
        assert!(matches!(
            energy_axis(&solution.points),
            EnergyAxis::Linear(_)
        ));
        front_svg(&problem, &solution).unwrap();
    }

    #[test]
    fn a_runs_svg_names_it_in_its_metadata() {
        let problem = container();
        let run = RunId::new();
        let svg = front_svg_of_run(&problem, &optimal(&problem), &run).unwrap();
        let document = roxmltree::Document::parse(&svg).unwrap();
        let metadata = document
            .root_element()
            .first_element_child()
            .expect("a first element");
        assert_eq!(metadata.tag_name().name(), "metadata");
        assert_eq!(metadata.attribute("data-run-id"), Some(run.as_str()));
    }

    /// Names are free text but for control characters (refused when the
    /// file is read): whatever XML gives a meaning to is escaped.
    #[test]
    fn every_figure_is_well_formed_xml_whatever_the_name() {
        let mut problem = container();
        for name in [
            "<script>alert('x')</script>",
            "a & b \"quoted\" 'single' ]]> <!-- -->",
            "ω1 ½ 𝛚 \u{200d} \u{fffd} &amp; &#27;",
        ] {
            problem.name = name.to_owned();
            let rows: Vec<crate::CurveRow> = [0.03, 0.1]
                .iter()
                .map(|&d| crate::CurveRow::compute(&problem.system, &model::Wheel::none(), d, &[]))
                .collect();
            for svg in [
                front_svg(&problem, &optimal(&problem)).unwrap(),
                front_svg(&problem, &infeasible(longitudinal_diagnosis())).unwrap(),
                crate::curves_svg(&problem, &rows, None, Some(name)).unwrap(),
            ] {
                let document = roxmltree::Document::parse(&svg)
                    .unwrap_or_else(|error| panic!("{name}: {error}\n{svg}"));
                let texts: String = document
                    .descendants()
                    .filter_map(|node| node.text())
                    .collect();
                assert!(texts.contains(name), "{name} not in the figure's text");
            }
        }
    }

    #[test]
    fn log_axes_of_extreme_ranges_stay_small() {
        for range in [1e-300..f64::MAX, 0.0..f64::INFINITY, 1.0..1e308] {
            let axis = log_axis(range.clone());
            assert!(axis.bold_points().len() + axis.light_points().len() <= 9 * 700);
        }
    }

    #[test]
    fn infeasible_plot_says_so() {
        let problem = container();
        let svg = front_svg(&problem, &infeasible(longitudinal_diagnosis())).unwrap();
        assert!(svg.lines().any(|line| line == "infeasible"));
        assert!(svg.contains("the longitudinal mode cannot be stabilised"));
    }
}
