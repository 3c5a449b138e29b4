//! The report's figures, each an inline `<svg>`: the front, a margin's
//! heat map, the root loci, the gust response and the infeasible
//! problem's shortest stable cables.

use std::fmt::Write as _;

use model::{Mode, Wheel};
use optimizer::problem::Problem;
use stability::Root;

use super::svg::{Axis, Frame, escape, pixel};
use optimizer::margins::DesignMargins;

use super::{Design, ReportInput, Requirement};
use crate::ReportError;
use crate::curves::{CurveRow, curves_svg};
use crate::simulate::{PLOTTED, Simulation, display_unit, run_title};
use crate::text::{prose, significant};

/// Designs whose figures are drawn (the lightest, the middle one, the
/// heaviest): a solve of the shipped example takes a few milliseconds, the
/// figures of one design about half a millisecond, so drawing every one
/// of its 30 designs would take longer than the solve.
pub const DETAILED_DESIGNS: usize = 3;
/// Cells of each heat map: along D/W, along the cable length.
pub const HEAT_MAP_GRID: (usize, usize) = (24, 12);
/// Spins at which the lateral roots are drawn.
pub const LOCUS_SPINS: usize = 30;
/// Fronts whose energies spread wider than this ratio get a logarithmic
/// energy axis.
const LOG_AXIS_RATIO: f64 = 10.0;
/// Samples of each gust response: enough for the eye, where `simulate`
/// follows the fastest mode with up to [`crate::simulate::MAX_STEPS`].
pub const RESPONSE_STEPS: usize = 300;
/// D/W values of the infeasible problem's cable curves.
const CURVE_POINTS: usize = 15;

const FRONT_SIZE: (u32, u32) = (620, 420);
const HEAT_SIZE: (u32, u32) = (460, 300);
const LOCUS_SIZE: (u32, u32) = (460, 340);
const RESPONSE_SIZE: (u32, u32) = (320, 230);

/// The indices of the designs whose figures are drawn: all of them when
/// there are at most [`DETAILED_DESIGNS`], else that many spread evenly
/// from the first to the last.
pub(crate) fn detailed(count: usize) -> Vec<usize> {
    if count <= DETAILED_DESIGNS {
        return (0..count).collect();
    }
    let last = (count - 1) as f64;
    let mut chosen: Vec<usize> = (0..DETAILED_DESIGNS)
        .map(|k| (last * k as f64 / (DETAILED_DESIGNS - 1) as f64).round() as usize)
        .collect();
    chosen.dedup();
    chosen
}

/// The front: wheel weight against spin energy, one circle per design
/// carrying `data-point` (from 1); detailed designs are ringed.
pub(crate) fn front(input: &ReportInput, detailed: &[usize]) -> String {
    let units = input.problem.system.units;
    let (w, h) = FRONT_SIZE;
    let (left, right, bottom, top) = Frame::area(w, h);
    let weights = input.designs.iter().map(|d| d.wheel_weight);
    let energies = input.designs.iter().map(|d| d.spin_energy);
    let (w_lo, w_hi) = (
        weights.clone().fold(f64::INFINITY, f64::min),
        weights.fold(f64::NEG_INFINITY, f64::max),
    );
    let (e_lo, e_hi) = (
        energies.clone().fold(f64::INFINITY, f64::min),
        energies.fold(f64::NEG_INFINITY, f64::max),
    );
    let pad = 0.05 * (w_hi - w_lo);
    let x = Axis::linear(w_lo - pad, w_hi + pad, left, right);
    let y = if e_lo > 0.0 && e_hi / e_lo > LOG_AXIS_RATIO {
        Axis::logarithmic(e_lo / 1.5, e_hi * 1.5, bottom, top)
    } else {
        Axis::linear(0.0, e_hi.max(0.0) * 1.1, bottom, top)
    };
    let frame = Frame {
        width: w,
        height: h,
        x,
        y,
    };
    let mut svg = frame.open(
        "front",
        "Pareto front: hover to preview a design, click to select it",
        &format!("wheel weight W1 [{}]", units.force()),
        &format!("spin energy E [{}]", units.energy()),
    );
    let path: Vec<String> = input
        .designs
        .iter()
        .map(|d| {
            let (px, py) = frame.at(d.wheel_weight, d.spin_energy);
            format!("{px},{py}")
        })
        .collect();
    let _ = write!(
        svg,
        "<polyline class=\"line\" points=\"{}\"/>",
        path.join(" ")
    );
    for (i, design) in input.designs.iter().enumerate() {
        let (px, py) = frame.at(design.wheel_weight, design.spin_energy);
        let ring = if detailed.contains(&i) {
            " detailed"
        } else {
            ""
        };
        let _ = write!(
            svg,
            "<circle class=\"point{ring}\" data-point=\"{}\" cx=\"{px}\" cy=\"{py}\" r=\"6\">\
             <title>design {}: W1 {} {}, E {} {}</title></circle>",
            i + 1,
            i + 1,
            significant(design.wheel_weight, 4),
            units.force(),
            significant(design.spin_energy, 4),
            units.energy()
        );
    }
    svg.push_str("</svg>");
    svg
}

/// Sequential colours from dark to light (viridis' ends and quartiles).
const PALETTE: [(f64, f64, f64); 5] = [
    (68.0, 1.0, 84.0),
    (59.0, 82.0, 139.0),
    (33.0, 145.0, 140.0),
    (94.0, 201.0, 98.0),
    (253.0, 231.0, 37.0),
];
/// Cells below the requirement.
const FAILING: &str = "#d62728";
/// Cells where a coefficient is not even positive (margin −∞).
const UNSTABLE: &str = "#67000d";

fn palette(t: f64) -> String {
    let t = t.clamp(0.0, 1.0) * (PALETTE.len() - 1) as f64;
    let k = (t.floor() as usize).min(PALETTE.len() - 2);
    let f = t - k as f64;
    let (a, b) = (PALETTE[k], PALETTE[k + 1]);
    let mix = |x: f64, y: f64| (x + f * (y - x)).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

/// `requirement`'s margin for `design` over the envelope, one cell per
/// [`HEAT_MAP_GRID`] point (values at the cell centres), with the
/// design's worst point marked when it is known.
pub(crate) fn heat_map(problem: &Problem, design: &Design, requirement: &Requirement) -> String {
    let units = problem.system.units;
    let envelope = &problem.envelope;
    let (d, l) = (&envelope.drag_to_weight, &envelope.cable_length);
    let (n, m) = HEAT_MAP_GRID;
    let (mode, required) = (requirement.mode, requirement.required);
    let margins = DesignMargins::new(&problem.system, &design.wheel);
    let cell =
        |lo: f64, hi: f64, count: usize, k: usize| lo + (hi - lo) * (k as f64 + 0.5) / count as f64;
    let mut values = Vec::with_capacity(n * m);
    for i in 0..n {
        let flight = margins.flight(cell(d.lo, d.hi, n, i));
        for j in 0..m {
            let quartic = margins.quartic(mode, &flight, cell(l.lo, l.hi, m, j));
            values.push(margins.margin_of(required.kind, &quartic));
        }
    }
    let passing = values
        .iter()
        .copied()
        .filter(|v| v.is_finite() && required.met_by(*v));
    let lowest = passing.clone().fold(f64::INFINITY, f64::min);
    let highest = passing.fold(f64::NEG_INFINITY, f64::max);

    let (w, h) = HEAT_SIZE;
    let (left, right, bottom, top) = Frame::area(w, h);
    let frame = Frame {
        width: w,
        height: h,
        x: Axis::linear(d.lo, d.hi, left, right),
        y: Axis::linear(l.lo, l.hi, bottom, top),
    };
    let unit = required.kind.unit();
    let title = format!(
        "{} {}, required {} {}{}",
        mode.name(),
        required.kind.name(),
        if required.kind.larger_is_better() {
            "≥"
        } else {
            "≤"
        },
        prose(required.value),
        if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        }
    );
    let mut svg = frame.open(
        "heat",
        &title,
        "drag-to-weight ratio D/W",
        &format!("cable length [{}]", units.length()),
    );
    // Whole-pixel cell edges, so that neighbours meet without seams.
    let column_edge = |i: usize| pixel(left + (right - left) * i as f64 / n as f64);
    let row_edge = |j: usize| pixel(bottom - (bottom - top) * j as f64 / m as f64);
    for i in 0..n {
        let (x, width) = (column_edge(i), column_edge(i + 1) - column_edge(i));
        for j in 0..m {
            let value = values[i * m + j];
            // Light is better: high margins, short half times.
            let better = if required.kind.larger_is_better() {
                (value - lowest) / (highest - lowest)
            } else {
                (highest - value) / (highest - lowest)
            };
            let fill = if !value.is_finite() {
                UNSTABLE.to_owned()
            } else if !required.met_by(value) {
                FAILING.to_owned()
            } else if highest > lowest {
                palette(better)
            } else {
                palette(0.5)
            };
            let (y, height) = (row_edge(j + 1), row_edge(j) - row_edge(j + 1));
            let _ = write!(
                svg,
                "<rect x=\"{x}\" y=\"{y}\" width=\"{width}\" height=\"{height}\" fill=\"{fill}\"/>"
            );
        }
    }
    let worst = design
        .mode(mode)
        .and_then(|summary| summary.margins.iter().find(|m| m.kind == required.kind));
    if let Some(worst) = worst {
        let (x, y) = frame.at(worst.worst.drag_to_weight, worst.worst.cable_length);
        let _ = write!(
            svg,
            "<circle class=\"worst-halo\" cx=\"{x}\" cy=\"{y}\" r=\"9\"/>\
             <path class=\"worst\" d=\"M{},{}l12,12m0,-12l-12,12\"/>\
             <circle class=\"worst\" cx=\"{x}\" cy=\"{y}\" r=\"9\">\
             <title>worst {} at D/W {}, cable {} {}</title></circle>",
            x - 6,
            y - 6,
            significant(worst.worst.value, 4),
            significant(worst.worst.drag_to_weight, 4),
            significant(worst.worst.cable_length, 4),
            units.length()
        );
    }
    let (worst_value, best_value) = if required.kind.larger_is_better() {
        (lowest, highest)
    } else {
        (highest, lowest)
    };
    let legend = if lowest <= highest {
        format!(
            "colour from worst {} (dark) to best {} (light); red: misses the requirement; \
             ring: the worst point found",
            significant(worst_value, 3),
            significant(best_value, 3)
        )
    } else {
        "red: misses the requirement everywhere".to_owned()
    };
    captioned(svg, &legend)
}

/// A figure with its caption under it.
fn captioned(svg: String, caption: &str) -> String {
    format!(
        "<figure>{svg}</svg><figcaption class=\"note\">{}</figcaption></figure>",
        escape(caption)
    )
}

/// Where each mode's root locus is drawn: the worst point of the mode's
/// headline margin, or the envelope's first corner if none is known.
fn worst_condition(problem: &Problem, design: &Design, mode: Mode) -> (f64, f64) {
    design
        .mode(mode)
        .and_then(|summary| summary.margins.first())
        .map_or(
            (
                problem.envelope.drag_to_weight.lo,
                problem.envelope.cable_length.lo,
            ),
            |margin| (margin.worst.drag_to_weight, margin.worst.cable_length),
        )
}

fn roots_at(problem: &Problem, wheel: &Wheel, mode: Mode, condition: (f64, f64)) -> Vec<Root> {
    let mass = problem.system.mass(wheel);
    let flight = problem.system.flight(condition.0);
    // A design too extreme to solve for (a NaN coefficient) draws no roots.
    stability::try_roots(&model::quartic(mode, &mass, &flight, condition.1)).unwrap_or_default()
}

/// The roots of `mode`'s quartic at its worst flight condition, in the
/// complex plane: the lateral ones at [`LOCUS_SPINS`] spins from 0 to the
/// tip-speed limit (shaded light to dark), the design's spin ringed; the
/// longitudinal ones do not move with spin (spin does not enter Eq. (3)).
pub(crate) fn root_locus(problem: &Problem, design: &Design, mode: Mode) -> String {
    let condition = worst_condition(problem, design, mode);
    let wheel = design.wheel;
    let top_spin = if wheel.radius > 0.0 {
        (problem.wheel.max_tip_speed / wheel.radius).max(1.25 * wheel.spin)
    } else {
        0.0
    };
    let spins: Vec<f64> = match mode {
        Mode::Lateral if top_spin > 0.0 => (0..LOCUS_SPINS)
            .map(|k| top_spin * k as f64 / (LOCUS_SPINS - 1) as f64)
            .collect(),
        _ => Vec::new(),
    };
    let sweep: Vec<(f64, Vec<Root>)> = spins
        .iter()
        .map(|&spin| {
            (
                spin,
                roots_at(problem, &Wheel { spin, ..wheel }, mode, condition),
            )
        })
        .collect();
    let design_roots = roots_at(problem, &wheel, mode, condition);

    let all = sweep
        .iter()
        .flat_map(|(_, roots)| roots)
        .chain(&design_roots);
    let re_lo = all.clone().map(|r| r.value.re).fold(0.0, f64::min);
    let re_hi = all.clone().map(|r| r.value.re).fold(0.0, f64::max);
    let im = all.map(|r| r.value.im.abs()).fold(0.0, f64::max);
    let re_pad = 0.08 * (re_hi - re_lo).max(1e-3 * im);
    let (w, h) = LOCUS_SIZE;
    let (left, right, bottom, top) = Frame::area(w, h);
    let frame = Frame {
        width: w,
        height: h,
        x: Axis::linear(re_lo - re_pad, re_hi + re_pad, left, right),
        y: Axis::linear(-1.1 * im, 1.1 * im, bottom, top),
    };
    let title = format!(
        "{} roots at D/W {}, cable {} {}",
        mode.name(),
        significant(condition.0, 3),
        significant(condition.1, 4),
        problem.system.units.length()
    );
    let mut svg = frame.open("locus", &title, "Re λ [1/s]", "Im λ [1/s]");
    let (zero, _) = frame.at(0.0, 0.0);
    let _ = write!(
        svg,
        "<rect class=\"unstable\" x=\"{zero}\" y=\"{top}\" width=\"{}\" height=\"{}\"/>\
         <line class=\"axis0\" x1=\"{zero}\" y1=\"{top}\" x2=\"{zero}\" y2=\"{bottom}\"/>",
        (pixel(right) - zero).max(0),
        bottom - top
    );
    for (k, (spin, roots)) in sweep.iter().enumerate() {
        let shade = palette(1.0 - k as f64 / LOCUS_SPINS.max(2) as f64);
        for root in roots {
            let (x, y) = frame.at(root.value.re, root.value.im);
            let _ = write!(
                svg,
                "<circle cx=\"{x}\" cy=\"{y}\" r=\"2.5\" fill=\"{shade}\">\
                 <title>ω1 {} rad/s</title></circle>",
                significant(*spin, 3)
            );
        }
    }
    for root in &design_roots {
        let (x, y) = frame.at(root.value.re, root.value.im);
        let _ = write!(
            svg,
            "<circle class=\"design-root\" cx=\"{x}\" cy=\"{y}\" r=\"6\">\
             <title>λ = {} {} {}i 1/s at the design's ω1 {} rad/s</title></circle>",
            significant(root.value.re, 4),
            if root.value.im < 0.0 { "−" } else { "+" },
            significant(root.value.im.abs(), 4),
            significant(wheel.spin, 4)
        );
    }
    let note = match mode {
        Mode::Lateral if !sweep.is_empty() => format!(
            "dots: ω1 from 0 (light) to {} rad/s (dark); rings: the design",
            significant(top_spin, 3)
        ),
        Mode::Lateral => "rings: the design (no wheel spin to vary)".to_owned(),
        Mode::Longitudinal => "spin does not enter Eq. (3): these roots stay put".to_owned(),
    };
    captioned(svg, &note)
}

/// An SVG written by plotters, made fit to sit inside HTML: without the
/// XML namespace (which HTML does not need) and scaled to its container.
fn inline(svg: &str) -> String {
    svg.replacen(" xmlns=\"http://www.w3.org/2000/svg\"", "", 1)
        .replacen("<svg ", "<svg class=\"plotters\" ", 1)
}

/// The gust response at the lateral worst flight condition: one panel per
/// plotted state, the design's wheel (blue) and the box alone (red) on
/// the same axes ([`crate::simulate`]). Drawn here rather than by plotters,
/// whose axes cost more than everything else on the page.
pub(crate) fn response(problem: &Problem, design: &Design) -> String {
    let units = problem.system.units;
    let (delta, cable) = worst_condition(problem, design, Mode::Lateral);
    let wheel = (design.wheel.fraction > 0.0).then_some(&design.wheel);
    let simulation = Simulation::new(&problem.system, wheel, delta, cable, None, RESPONSE_STEPS);
    let mut out = String::new();
    for state in PLOTTED {
        let variable = model::state_space::LATERAL_STATES[state];
        let (unit, _) = display_unit(units, variable.quantity);
        let runs: Vec<Vec<(f64, f64)>> = (0..simulation.runs.len())
            .map(|run| simulation.series(run, state))
            .collect();
        let values = runs.iter().flatten().map(|point| point.1);
        let lowest = values.clone().fold(f64::INFINITY, f64::min);
        let highest = values.fold(f64::NEG_INFINITY, f64::max);
        let pad = 0.05 * (highest - lowest);
        let (w, h) = RESPONSE_SIZE;
        let (left, right, bottom, top) = Frame::area(w, h);
        let frame = Frame {
            width: w,
            height: h,
            x: Axis::linear(0.0, simulation.duration(), left, right),
            y: Axis::linear(lowest - pad, highest + pad, bottom, top),
        };
        let mut svg = frame.open(
            "response",
            &variable.name.replace('_', " "),
            "time [s]",
            &format!("{} [{unit}]", variable.symbol),
        );
        for (run, points) in simulation.runs.iter().zip(&runs) {
            let class = if run.wheel.fraction > 0.0 {
                "wheel"
            } else {
                "bare"
            };
            let _ = write!(svg, "<polyline class=\"{class}\" points=\"");
            for &(t, v) in points {
                let (x, y) = frame.at(t, v);
                let _ = write!(svg, "{x},{y} ");
            }
            let _ = write!(
                svg,
                "\"><title>{}</title></polyline>",
                escape(&run_title(units, run))
            );
        }
        svg.push_str("</svg>");
        out.push_str(&svg);
    }
    let legend: Vec<String> = simulation
        .runs
        .iter()
        .map(|run| {
            let class = if run.wheel.fraction > 0.0 {
                "wheel"
            } else {
                "bare"
            };
            format!(
                "<span class=\"{class}\">■</span> {}",
                escape(&run_title(units, run))
            )
        })
        .collect();
    format!(
        "<p class=\"note\">At D/W {}, cable {} {}, over {} s. {}</p><div class=\"figures\">{out}</div>",
        significant(delta, 4),
        significant(cable, 4),
        units.length(),
        significant(simulation.duration(), 3),
        legend.join(" &nbsp; ")
    )
}

/// The shortest stable cable against D/W over the envelope, without a
/// wheel and with the best wheel the solver found.
pub(crate) fn infeasible_cables(
    problem: &Problem,
    best_wheel: &Wheel,
) -> Result<String, ReportError> {
    let range = &problem.envelope.drag_to_weight;
    let deltas: Vec<f64> = (0..CURVE_POINTS)
        .map(|k| range.lo + (range.hi - range.lo) * k as f64 / (CURVE_POINTS - 1) as f64)
        .collect();
    let rows = |wheel: &Wheel| -> Vec<CurveRow> {
        deltas
            .iter()
            .map(|&delta| CurveRow::compute(&problem.system, wheel, delta, &[]))
            .collect()
    };
    let bare = rows(&Wheel::none());
    let best = rows(best_wheel);
    let label = format!(
        "the best wheel tried (W1/W {}, r {} {}, {} rad/s)",
        prose(best_wheel.fraction),
        prose(best_wheel.radius),
        problem.system.units.length(),
        prose(best_wheel.spin)
    );
    Ok(inline(&curves_svg(
        problem,
        &bare,
        Some(&best),
        Some(&label),
    )?))
}
