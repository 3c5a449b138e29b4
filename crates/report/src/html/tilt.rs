//! The coupled motion against the tilt of the spin axis: for a design
//! whose wheel may leave the pitch axis, each margin its coupled
//! requirements read (the decay rate `σ = −max Re λ` over the eight roots
//! of the coupled polynomial, or the least damping ratio `−Re λ/|λ|`) at
//! the design's worst flight condition for that margin, as one tilt angle
//! sweeps its range and everything else of the design (wheel, spin, the
//! other angle) is held.
//!
//! The angles swept are those the problem file leaves free; with a fixed
//! axis, or angles fixed at one value, both sweep ±[`FIXED_SWEEP`]°, so
//! that the page still shows what tilting would change. The roots are the
//! eigenvalues of the polynomial's companion matrix
//! ([`stability::try_roots`]), in the problem's units.

use std::fmt::Write as _;

use model::coupled::{CoupledMass, SpinAxis, coupled_characteristic};
use optimizer::envelope::EnvelopePoint;
use optimizer::problem::{AxisBounds, Problem, Range};
use optimizer::requirement::Kind;
use stability::affine_family::RootRegion;

use super::svg::{Axis, Frame, escape};
use super::{CoupledSummary, Design};
use crate::text::significant;

/// Angles at which each sweep evaluates the roots.
pub const TILT_SAMPLES: usize = 61;
/// The half-width in degrees of the sweep of an angle the file fixes.
pub const FIXED_SWEEP: f64 = 45.0;
const TILT_SIZE: (u32, u32) = (460, 300);

/// Which tilt angle a panel sweeps.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Tilt {
    ToYaw,
    ToRoll,
}

impl Tilt {
    fn name(self) -> &'static str {
        match self {
            Tilt::ToYaw => "tilt_to_yaw",
            Tilt::ToRoll => "tilt_to_roll",
        }
    }

    /// This angle's value among `(tilt_to_yaw, tilt_to_roll)`.
    fn of(self, tilts: (f64, f64)) -> f64 {
        match self {
            Tilt::ToYaw => tilts.0,
            Tilt::ToRoll => tilts.1,
        }
    }

    /// The axis with this angle set to `angle` and the other at the
    /// design's value.
    fn axis(self, design: (f64, f64), angle: f64) -> SpinAxis {
        let (tilt_to_yaw, tilt_to_roll) = match self {
            Tilt::ToYaw => (angle, design.1),
            Tilt::ToRoll => (design.0, angle),
        };
        SpinAxis::Tilt {
            tilt_to_yaw,
            tilt_to_roll,
        }
    }
}

/// The two margins of the coupled motion a panel can plot.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Margin {
    DecayRate,
    Damping,
}

impl Margin {
    fn region(self) -> RootRegion {
        match self {
            Margin::DecayRate => RootRegion::LeftOf { sigma: 0.0 },
            Margin::Damping => RootRegion::Sector { zeta: 0.0 },
        }
    }

    fn label(self) -> &'static str {
        match self {
            Margin::DecayRate => "decay rate σ = −max Re λ [1/s]",
            Margin::Damping => "least damping ratio −Re λ/|λ|",
        }
    }

    fn kind(self) -> Kind {
        match self {
            Margin::DecayRate => Kind::DecayRate,
            Margin::Damping => Kind::Damping,
        }
    }
}

/// The margin of every root of the coupled polynomial of `design`'s wheel
/// about `axis` at `(D/W, l)`, in the problem's units (`−∞` where no roots
/// could be found).
fn margin_at(
    problem: &Problem,
    design: &Design,
    axis: &SpinAxis,
    at: &EnvelopePoint,
    margin: Margin,
) -> f64 {
    let mass = CoupledMass::new(&problem.system, &design.wheel, axis);
    let flight = problem.system.flight(at.drag_to_weight);
    margin
        .region()
        .margin_of(&coupled_characteristic(&mass, &flight, at.cable_length))
}

/// The range each angle sweeps, widened to hold the design's own angle.
fn sweeps(problem: &Problem, tilts: (f64, f64)) -> Vec<(Tilt, Range)> {
    let fixed = |own: f64| Range {
        lo: (-FIXED_SWEEP).min(own),
        hi: FIXED_SWEEP.max(own),
    };
    let free = |range: Range| range.hi > range.lo;
    match problem.wheel.axis {
        AxisBounds::Tilt {
            tilt_to_yaw,
            tilt_to_roll,
        } if free(tilt_to_yaw) || free(tilt_to_roll) => {
            [(Tilt::ToYaw, tilt_to_yaw), (Tilt::ToRoll, tilt_to_roll)]
                .into_iter()
                .filter(|(_, range)| free(*range))
                .collect()
        }
        _ => vec![
            (Tilt::ToYaw, fixed(tilts.0)),
            (Tilt::ToRoll, fixed(tilts.1)),
        ],
    }
}

/// The margins the coupled requirements read, each with the levels it
/// must keep (a half time `T` as the decay rate `ln 2 / T`); the decay
/// rate alone, with no level, when nothing is required.
fn plotted(coupled: &CoupledSummary) -> Vec<(Margin, Vec<(Kind, f64)>)> {
    let mut out: Vec<(Margin, Vec<(Kind, f64)>)> = Vec::new();
    for &(kind, _, required, _) in &coupled.margins {
        let Some(value) = required else { continue };
        let (margin, level) = match kind {
            Kind::Damping => (Margin::Damping, value),
            Kind::HalfTime => (Margin::DecayRate, std::f64::consts::LN_2 / value),
            _ => (Margin::DecayRate, value),
        };
        match out.iter_mut().find(|(m, _)| *m == margin) {
            Some((_, levels)) => levels.push((kind, level)),
            None => out.push((margin, vec![(kind, level)])),
        }
    }
    if out.is_empty() {
        out.push((Margin::DecayRate, Vec::new()));
    }
    out.sort_by_key(|(margin, _)| *margin == Margin::Damping);
    out
}

/// One panel's data: a margin against one angle.
struct Sweep {
    margin: Margin,
    tilt: Tilt,
    range: Range,
    /// `(angle, margin)` at [`TILT_SAMPLES`] angles.
    curve: Vec<(f64, f64)>,
    /// What each requirement on the margin asks, in its terms.
    levels: Vec<(Kind, f64)>,
    /// The flight condition, the design's worst for the margin.
    worst: EnvelopePoint,
    /// The design's own angle and its margin there.
    own: (f64, f64),
}

/// The figures of the coupled margins against the tilt angles: one panel
/// per plotted margin and swept angle, the design's angle marked and each
/// requirement drawn as a dashed line.
pub(crate) fn tilt_figures(problem: &Problem, design: &Design, coupled: &CoupledSummary) -> String {
    let own_axis = SpinAxis::Vector(coupled.axis);
    let mut out = String::new();
    for (margin, levels) in plotted(coupled) {
        let Some(&(_, worst, _, _)) = coupled.margins.iter().find(|m| m.0 == margin.kind()) else {
            continue;
        };
        let own = margin_at(problem, design, &own_axis, &worst, margin);
        for (tilt, range) in sweeps(problem, coupled.tilts) {
            let curve = (0..TILT_SAMPLES)
                .map(|k| {
                    let angle =
                        range.lo + (range.hi - range.lo) * k as f64 / (TILT_SAMPLES - 1) as f64;
                    let axis = tilt.axis(coupled.tilts, angle);
                    (angle, margin_at(problem, design, &axis, &worst, margin))
                })
                .collect();
            let sweep = Sweep {
                margin,
                tilt,
                range,
                curve,
                levels: levels.clone(),
                worst,
                own: (tilt.of(coupled.tilts), own),
            };
            out.push_str(&panel(problem, &sweep));
        }
    }
    out
}

/// One panel: the curve, the requirement lines, the design's point.
fn panel(problem: &Problem, sweep: &Sweep) -> String {
    let Sweep {
        margin,
        tilt,
        range,
        ref curve,
        ref levels,
        worst,
        own,
    } = *sweep;
    let values = curve
        .iter()
        .map(|p| p.1)
        .chain(levels.iter().map(|l| l.1))
        .chain([own.1, 0.0])
        .filter(|v| v.is_finite());
    let lowest = values.clone().fold(f64::INFINITY, f64::min);
    let highest = values.fold(f64::NEG_INFINITY, f64::max);
    let pad = 0.06 * (highest - lowest);
    let (w, h) = TILT_SIZE;
    let (left, right, bottom, top) = Frame::area(w, h);
    let frame = Frame {
        width: w,
        height: h,
        x: Axis::linear(range.lo, range.hi, left, right),
        y: Axis::linear(lowest - pad, highest + pad, bottom, top),
    };
    let title = format!(
        "coupled {} against {}, D/W {}, cable {} {}",
        margin.kind().name(),
        tilt.name(),
        significant(worst.drag_to_weight, 3),
        significant(worst.cable_length, 4),
        problem.system.units.length()
    );
    let mut svg = frame.open(
        "tilt",
        &title,
        &format!("{} [°]", tilt.name()),
        margin.label(),
    );
    let _ = write!(
        svg,
        "<g data-margin=\"{}\" data-tilt=\"{}\">",
        margin.kind().name(),
        tilt.name()
    );
    for &(kind, level) in levels {
        let (_, y) = frame.at(range.lo, level);
        let _ = write!(
            svg,
            "<line class=\"required\" x1=\"{left}\" y1=\"{y}\" x2=\"{right}\" y2=\"{y}\">\
             <title>required by {kind}: {}</title></line>",
            significant(level, 4)
        );
    }
    svg.push_str("<polyline class=\"line\" points=\"");
    for &(angle, value) in curve.iter().filter(|p| p.1.is_finite()) {
        let (x, y) = frame.at(angle, value);
        let _ = write!(svg, "{x},{y} ");
    }
    svg.push_str("\"/>");
    let (x, y) = frame.at(own.0, own.1);
    let _ = write!(
        svg,
        "<line class=\"axis0\" x1=\"{x}\" y1=\"{top}\" x2=\"{x}\" y2=\"{bottom}\"/>\
         <circle class=\"design-root\" cx=\"{x}\" cy=\"{y}\" r=\"6\" data-angle=\"{:e}\" \
         data-value=\"{:e}\"><title>the design: {} at {} = {}°</title></circle></g></svg>",
        own.0,
        own.1,
        significant(own.1, 4),
        tilt.name(),
        significant(own.0, 4),
    );
    let caption = format!(
        "the wheel, its spin and the other angle held at the design's; ring and dotted line: \
         the design's angle; dashed: the requirement{}. At this flight condition only: at \
         other angles the envelope's worst case may lie elsewhere, and whether the wheel \
         fits is not checked",
        if levels.iter().any(|l| l.0 == Kind::HalfTime) {
            " (a half time T as σ = ln 2 / T)"
        } else {
            ""
        }
    );
    format!(
        "<figure>{svg}<figcaption class=\"note\">{}</figcaption></figure>",
        escape(&caption)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_half_time_joins_the_decay_rate_panel_as_ln2_over_t() {
        let nowhere = EnvelopePoint {
            value: 0.0,
            drag_to_weight: 0.05,
            cable_length: 100.0,
        };
        let coupled = CoupledSummary {
            axis: [0.0, 1.0, 0.0],
            tilts: (0.0, 0.0),
            margins: vec![
                (Kind::DecayRate, nowhere, Some(2e-4), Some("sampled")),
                (Kind::HalfTime, nowhere, Some(1000.0), Some("sampled")),
                (Kind::Damping, nowhere, Some(1e-3), Some("sampled")),
            ],
        };
        let panels = plotted(&coupled);
        assert_eq!(panels.len(), 2);
        assert_eq!(panels[0].0, Margin::DecayRate);
        assert_eq!(panels[0].1[0], (Kind::DecayRate, 2e-4));
        assert!((panels[0].1[1].1 - 0.693_147_180_559_945_3e-3).abs() < 1e-18);
        assert_eq!(panels[1], (Margin::Damping, vec![(Kind::Damping, 1e-3)]));
    }
}
