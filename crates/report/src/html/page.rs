//! The page itself: head, problem summary, front or diagnosis, one panel
//! per design; the CSS and the script that switches panels.

use std::fmt::Write as _;

use rayon::prelude::*;

use model::Mode;

use super::figures::{self, detailed};
use super::svg::escape;
use super::tilt;
use super::{CoupledSummary, Design, ModeSummary, Outcome, ReportInput, Requirement};
use crate::ReportError;
use crate::text::{prose, significant, wheel_geometry};

const STYLE: &str = "\
body{font:14px/1.4 system-ui,sans-serif;margin:0 auto;max-width:1000px;padding:12px 20px;color:#222}\
h1{font-size:22px;margin:8px 0}h2{font-size:18px;margin:18px 0 6px}h3{font-size:15px;margin:12px 0 4px}\
table{border-collapse:collapse;margin:4px 0}td,th{padding:2px 10px 2px 0;text-align:left;vertical-align:top}\
th{font-weight:600;border-bottom:1px solid #bbb}td.n{text-align:right;font-variant-numeric:tabular-nums}\
.pass{color:#1a7f37;font-weight:600}.fail{color:#c62828;font-weight:600}.note{color:#555;font-size:12px}\
svg{max-width:100%;height:auto;display:block;margin:6px 0}svg text{font:12px sans-serif;fill:#222}\
svg .title{font-size:13px;font-weight:600}svg .note{fill:#444;font-size:11px}\
.area{fill:#fff;stroke:#888}.grid{stroke:#e3e3e3}.line{fill:none;stroke:#1f77b4;stroke-width:2}\
.point{fill:#1f77b4;stroke:#fff;stroke-width:1.5;cursor:pointer}.point.detailed{stroke:#222;stroke-width:2}\
.point.shown{fill:#ff7f0e;r:9px}.worst{fill:none;stroke:#fff;stroke-width:2}.worst-halo{fill:none;stroke:#000;stroke-width:4.5}\
figure{margin:0}figcaption{max-width:460px}\
.unstable{fill:#d62728;fill-opacity:.07}.axis0{stroke:#888;stroke-dasharray:4 3}\
.design-root{fill:none;stroke:#ff7f0e;stroke-width:2.5}.required{stroke:#d62728;stroke-width:1.5;stroke-dasharray:6 4}\
polyline.wheel{fill:none;stroke:#1f77b4;stroke-width:1.5}polyline.bare{fill:none;stroke:#d62728;stroke-width:1.2;stroke-dasharray:5 3}\
span.wheel{color:#1f77b4}span.bare{color:#d62728}.figures{display:flex;flex-wrap:wrap;gap:8px}\
";

/// Registered first, so that an error anywhere on the page is marked on
/// the `<html>` element, where a test (or a curious user) can read it.
const ERROR_HOOK: &str = "window.addEventListener('error',function(e){\
document.documentElement.setAttribute('data-error',String(e.message))});";

/// Hovering over a front point shows its design, leaving shows the
/// selected one again, clicking selects it.
const SCRIPT: &str = "(function(){\
var points=document.querySelectorAll('[data-point]'),chosen='1';\
function show(n){document.querySelectorAll('[data-design]').forEach(function(d){\
d.hidden=d.getAttribute('data-design')!==n});\
points.forEach(function(p){p.classList.toggle('shown',p.getAttribute('data-point')===n)})}\
points.forEach(function(p){var n=p.getAttribute('data-point');\
p.addEventListener('click',function(){chosen=n;show(n)});\
p.addEventListener('mouseenter',function(){show(n)});\
p.addEventListener('mouseleave',function(){show(chosen)})});\
if(points.length)show(chosen);document.documentElement.setAttribute('data-ready',String(points.length))})();";

/// `report.html`.
pub fn report_html(input: &ReportInput) -> Result<String, ReportError> {
    let problem = input.problem;
    let mut html = String::with_capacity(256 * 1024);
    let _ = write!(
        html,
        "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width,initial-scale=1\">\
         <title>{} — slungwheel report</title><style>{STYLE}</style>\
         <script>{ERROR_HOOK}</script></head><body><h1>{}</h1>",
        escape(&problem.name),
        escape(&problem.name)
    );
    html.push_str(&verdict(input));
    html.push_str(&problem_summary(input));
    match &input.outcome {
        Outcome::Front => {
            let chosen = detailed(input.designs.len());
            html.push_str("<h2>Pareto front</h2>");
            if input.designs.is_empty() {
                html.push_str("<p>The solver reported an empty front.</p>");
            } else {
                html.push_str(&figures::front(input, &chosen));
                let numbers: Vec<String> = chosen.iter().map(|i| (i + 1).to_string()).collect();
                let _ = write!(
                    html,
                    "<p class=\"note\">Ringed points ({}) have their figures drawn below; the others show their numbers \
                     (<code>slungwheel check</code> with a design's fraction, radius and spin \
                     writes a report with its figures).</p>",
                    numbers.join(", ")
                );
            }
            // The panels with figures cost most of the page (simulations,
            // heat maps): they are drawn in parallel.
            let panels: Vec<String> = input
                .designs
                .par_iter()
                .enumerate()
                .map(|(i, design)| design_panel(input, design, i, chosen.contains(&i)))
                .collect::<Result<_, _>>()?;
            for panel in panels {
                html.push_str(&panel);
            }
        }
        Outcome::Infeasible {
            message,
            best_wheel,
        } => {
            let _ = write!(
                html,
                "<h2>Diagnosis</h2><p>{}</p>{}",
                escape(message),
                figures::infeasible_cables(problem, best_wheel)?
            );
        }
        Outcome::Check { .. } => {
            for (i, design) in input.designs.iter().enumerate() {
                html.push_str(&design_panel(input, design, i, true)?);
            }
        }
    }
    let _ = writeln!(html, "<script>{SCRIPT}</script></body></html>");
    Ok(html)
}

fn verdict(input: &ReportInput) -> String {
    match &input.outcome {
        Outcome::Front => format!(
            "<p class=\"pass\">Optimal: {} Pareto designs, each certified over the whole envelope.</p>",
            input.designs.len()
        ),
        Outcome::Infeasible { .. } => {
            "<p class=\"fail\">Infeasible: no allowed wheel meets the requirements.</p>".to_owned()
        }
        Outcome::Check { pass: true } => {
            "<p class=\"pass\">The design passes everywhere in the envelope.</p>".to_owned()
        }
        Outcome::Check { pass: false } => "<p class=\"fail\">The design FAILS.</p>".to_owned(),
    }
}

fn row(out: &mut String, label: &str, value: &str) {
    let _ = write!(
        out,
        "<tr><th scope=\"row\">{label}</th><td>{value}</td></tr>"
    );
}

fn range(lo: f64, hi: f64, unit: &str) -> String {
    if lo == hi {
        format!("{} {unit}", prose(lo))
    } else {
        format!("{}–{} {unit}", prose(lo), prose(hi))
    }
}

fn requirement_text(requirement: &Requirement) -> String {
    let kind = requirement.required.kind;
    let unit = kind.unit();
    format!(
        "{} {} {}{}",
        kind.name(),
        if kind.larger_is_better() {
            "≥"
        } else {
            "≤"
        },
        prose(requirement.required.value),
        if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        }
    )
}

fn problem_summary(input: &ReportInput) -> String {
    let problem = input.problem;
    let units = problem.system.units;
    let (load, aero, envelope, wheel) = (
        &problem.system.load,
        &problem.system.aero,
        &problem.envelope,
        &problem.wheel,
    );
    let (ft, lbf) = (units.length(), units.force());
    let mut out = String::from("<h2>Problem</h2><table>");
    row(
        &mut out,
        "units",
        &format!(
            "{} ({ft}, {lbf}, {}, s); angles in rad unless marked deg",
            units.name(),
            units.mass()
        ),
    );
    row(
        &mut out,
        "load",
        &format!(
            "{} × {} × {} {ft} (length × width × height), weight W {} {lbf} with the wheel; {}",
            prose(load.length),
            prose(load.width),
            prose(load.height),
            prose(load.weight),
            if load.gyration.is_some() {
                "radii of gyration given"
            } else {
                "uniform solid box"
            }
        ),
    );
    row(
        &mut out,
        "aerodynamics",
        &format!(
            "S {} {ft}², b = c̄ {} {ft}, CD {}, CLα {}, Cmα {}, CYβ {}, Cnβ {} (per rad), ρ {} {}",
            prose(aero.reference_area),
            prose(aero.reference_length),
            prose(aero.cd),
            prose(aero.cl_alpha),
            prose(aero.cm_alpha),
            prose(aero.cy_beta),
            prose(aero.cn_beta),
            prose(aero.air_density),
            units.density()
        ),
    );
    let speed = |delta: f64| prose(problem.system.flight(delta).u0);
    row(
        &mut out,
        "envelope",
        &format!(
            "D/W {} (speed U0 {}–{} {}), cable {}",
            range(envelope.drag_to_weight.lo, envelope.drag_to_weight.hi, ""),
            speed(envelope.drag_to_weight.lo),
            speed(envelope.drag_to_weight.hi),
            units.speed(),
            range(envelope.cable_length.lo, envelope.cable_length.hi, ft)
        ),
    );
    row(
        &mut out,
        "wheel",
        &format!(
            "{}, radius {}, W1/W {} (W1 {}), tip speed ≤ {} {}",
            wheel.shape.name(),
            range(wheel.radius.lo, wheel.radius.hi, ft),
            range(wheel.weight_fraction.lo, wheel.weight_fraction.hi, ""),
            range(
                wheel.weight_fraction.lo * load.weight,
                wheel.weight_fraction.hi * load.weight,
                lbf
            ),
            prose(wheel.max_tip_speed),
            units.speed()
        ),
    );
    for requirement in &input.requirements {
        row(
            &mut out,
            &format!("{} requirement", requirement.mode.name()),
            &requirement_text(requirement),
        );
    }
    if let Some((seconds, evaluations)) = input.solver {
        row(
            &mut out,
            "solver",
            &format!(
                "{} s, {evaluations} margin evaluations",
                significant(seconds, 3)
            ),
        );
    }
    out.push_str("</table>");
    out
}

/// One mode's rows of a design's margin table: each margin's sampled
/// worst case and where, what is required, and the proof's bound where one
/// ran. The place to show further per-mode results.
fn mode_rows(input: &ReportInput, summary: &ModeSummary) -> String {
    let ft = input.problem.system.units.length();
    let mut out = String::new();
    for margin in &summary.margins {
        let requirement = input
            .requirements
            .iter()
            .find(|r| r.mode == summary.mode && r.required.kind == margin.kind);
        let verdict = match (requirement, &margin.proof) {
            (Some(r), Some(_)) => {
                format!("{} <span class=\"pass\">proven</span>", requirement_text(r))
            }
            (Some(r), None) if r.required.met_by(margin.worst.value) => format!(
                "{} <span class=\"fail\">not proven</span>",
                requirement_text(r)
            ),
            (Some(r), None) => format!("{} <span class=\"fail\">FAIL</span>", requirement_text(r)),
            (None, _) => "—".to_owned(),
        };
        let bound = margin.proof.map_or_else(
            || "sampled".to_owned(),
            |proof| {
                format!(
                    "{} {} over {} boxes ({})",
                    if margin.kind.larger_is_better() {
                        "≥"
                    } else {
                        "≤"
                    },
                    significant(proof.bound, 4),
                    proof.boxes,
                    escape(proof.method)
                )
            },
        );
        let unit = margin.kind.unit();
        let _ = write!(
            out,
            "<tr><td>{}</td><td>{}</td><td class=\"n\">{} {unit}</td><td>{verdict}</td>\
             <td class=\"n\">{}</td><td class=\"n\">{} {ft}</td><td>{bound}</td></tr>",
            summary.mode.name(),
            margin.kind.name(),
            significant(margin.worst.value, 4),
            significant(margin.worst.drag_to_weight, 4),
            significant(margin.worst.cable_length, 4),
        );
    }
    out
}

/// The coupled motion's rows of a design's margin table: each margin's
/// sampled worst case over all eight roots and where, what is required,
/// and whether it was proven or only sampled.
fn coupled_rows(input: &ReportInput, coupled: &CoupledSummary) -> String {
    let ft = input.problem.system.units.length();
    let mut out = String::new();
    for &(kind, worst, required, method) in &coupled.margins {
        let verdict = match (required, method) {
            (Some(value), Some(method)) => format!(
                "{} {} <span class=\"pass\">{}</span>",
                if kind.larger_is_better() {
                    "≥"
                } else {
                    "≤"
                },
                significant(value, 4),
                escape(method)
            ),
            (Some(value), None) => format!(
                "{} {} <span class=\"fail\">FAIL</span>",
                if kind.larger_is_better() {
                    "≥"
                } else {
                    "≤"
                },
                significant(value, 4)
            ),
            (None, _) => "—".to_owned(),
        };
        let _ = write!(
            out,
            "<tr><td>coupled</td><td>{}</td><td class=\"n\">{} {}</td><td>{verdict}</td>\
             <td class=\"n\">{}</td><td class=\"n\">{} {ft}</td><td>{}</td></tr>",
            kind.name(),
            significant(worst.value, 4),
            kind.unit(),
            significant(worst.drag_to_weight, 4),
            significant(worst.cable_length, 4),
            method.unwrap_or("sampled"),
        );
    }
    out
}

fn design_panel(
    input: &ReportInput,
    design: &Design,
    index: usize,
    with_figures: bool,
) -> Result<String, ReportError> {
    let problem = input.problem;
    let units = problem.system.units;
    let number = index + 1;
    let hidden = if index == 0 { "" } else { " hidden" };
    let mut out = format!("<section class=\"design\" data-design=\"{number}\"{hidden}>");
    let heading = match input.outcome {
        Outcome::Check { .. } => "The design checked".to_owned(),
        _ => format!("Design {number} of {}", input.designs.len()),
    };
    let _ = write!(
        out,
        "<h2>{heading}</h2><p>wheel W1 {} {} (W1/W {}), {} {}; \
         H {} {}, spin energy E {} {}</p>",
        significant(design.wheel_weight, 4),
        units.force(),
        significant(design.wheel.fraction, 4),
        design.wheel.shape.name(),
        escape(&wheel_geometry(units, &design.wheel)),
        significant(design.angular_momentum, 4),
        units.angular_momentum(),
        significant(design.spin_energy, 4),
        units.energy()
    );
    out.push_str(
        "<table><tr><th>mode</th><th>margin</th><th>worst</th><th>required</th>\
         <th>at D/W</th><th>at cable</th><th>bound</th></tr>",
    );
    for summary in &design.modes {
        out.push_str(&mode_rows(input, summary));
    }
    if let Some(coupled) = &design.coupled {
        out.push_str(&coupled_rows(input, coupled));
    }
    out.push_str("</table>");
    if !matches!(input.outcome, Outcome::Check { .. }) {
        let active = if design.active.is_empty() {
            "none".to_owned()
        } else {
            design.active.join(", ")
        };
        let _ = write!(out, "<p>Active constraints: {}</p>", escape(&active));
    }
    let off_pitch = design
        .coupled
        .as_ref()
        .filter(|c| c.axis != [0.0, 1.0, 0.0]);
    if let Some(coupled) = off_pitch {
        let [ex, ey, ez] = coupled.axis;
        let _ = write!(
            out,
            "<p>Spin axis e = ({}, {}, {}): tilted {}° toward yaw and {}° toward roll. \
             Off the pitch axis the lateral and longitudinal motions are one: the figures \
             are of the coupled motion.</p>",
            significant(ex, 4),
            significant(ey, 4),
            significant(ez, 4),
            significant(coupled.tilts.0, 4),
            significant(coupled.tilts.1, 4),
        );
    } else if with_figures {
        out.push_str("<h3>Required margins over the envelope</h3><div class=\"figures\">");
        for requirement in &input.requirements {
            out.push_str(&figures::heat_map(problem, design, requirement));
        }
        out.push_str("</div><h3>Roots against spin at the worst flight condition</h3><div class=\"figures\">");
        for mode in Mode::ALL {
            out.push_str(&figures::root_locus(problem, design, mode));
        }
        let _ = write!(
            out,
            "</div><h3>Response to a side gust at the lateral worst flight condition</h3>\
             <p class=\"note\">Linearised Eqs. (1)–(2), integrated exactly; initial sway \
             velocity U0·tan 1° and yaw rate 1°/s. The roll angle, which nothing restores, \
             settles at an offset.</p>{}",
            figures::response(problem, design)
        );
    }
    if let Some(coupled) = design.coupled.as_ref().filter(|_| with_figures) {
        let _ = write!(
            out,
            "<h3>Coupled roots against tilt angle</h3><p class=\"note\">The decay rate \
             (and damping ratio, when required) of all eight roots of the coupled \
             polynomial, each at the flight condition where the design's is worst, against \
             each tilt angle the problem file leaves free, over its range (both angles over \
             ±{}° when none is free).</p><div class=\"figures\">{}</div>",
            significant(super::FIXED_SWEEP, 3),
            tilt::tilt_figures(problem, design, coupled)
        );
    }
    out.push_str("</section>");
    Ok(out)
}
