//! `report.html`: one self-contained page for people to look at. Inline
//! SVG drawn here, inline CSS and a few lines of hand-written JavaScript;
//! nothing is fetched, so it opens straight from the file system.
//!
//! It shows the problem with its units, the Pareto front (hovering over a
//! point previews its design, clicking selects it), and for the selected
//! design each required margin as a heat map over D/W × cable length with
//! the worst point marked, the roots of both quartics against spin at the
//! worst flight condition, and the response to a side gust with and
//! without the wheel ([`crate::simulate`]). A design whose wheel may tilt
//! (a problem with `wheel.axis` or `stability.coupled`) also shows its
//! coupled margins against each tilt angle at their worst flight
//! conditions ([`tilt`]); off the pitch axis those are its only figures,
//! the two modes being one. An infeasible problem shows
//! its diagnosis and the shortest stable cable against D/W instead.
//!
//! Every front point is an SVG element with `data-point="N"`, N counted
//! from 1 in `front.json`'s order; its design is the element with
//! `data-design="N"`.
//!
//! The page is built from a [`ReportInput`] of its own, filled from the
//! solver's types by [`from_solution`] (or [`from_check`] for one design)
//! and nowhere else, so a change in the solver's types touches one function.
//!
//! Cost: the figures of the first [`DETAILED_DESIGNS`] designs chosen
//! evenly along the front are drawn (the others show their numbers and
//! point to those), each heat map on [`HEAT_MAP_GRID`] cells and each
//! root locus at [`LOCUS_SPINS`] spins, each gust response in
//! [`RESPONSE_STEPS`] steps, each tilt sweep at [`TILT_SAMPLES`] angles.

mod figures;
mod page;
mod svg;
mod tilt;

use model::{Mode, Wheel};
use optimizer::check::CheckReport;
use optimizer::envelope::EnvelopePoint;
use optimizer::problem::Problem;
use optimizer::requirement::Kind;
use optimizer::{ModeReport, Solution, Status};

pub use figures::{DETAILED_DESIGNS, HEAT_MAP_GRID, LOCUS_SPINS, RESPONSE_STEPS};
pub use page::report_html;
pub use tilt::{FIXED_SWEEP, TILT_SAMPLES};

use crate::diagnosis::diagnosis_message;

/// Everything the page shows, in the problem's units.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportInput<'a> {
    /// The problem: summary, envelope, requirements' context.
    pub problem: &'a Problem,
    /// What the run found.
    pub outcome: Outcome,
    /// The designs, in `front.json`'s order (one for a check).
    pub designs: Vec<Design>,
    /// The margins each mode must keep, drawn as heat maps.
    pub requirements: Vec<Requirement>,
    /// Wall time and margin evaluations of the solver, when it ran.
    pub solver: Option<(f64, u64)>,
}

/// How the run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// A Pareto front.
    Front,
    /// No allowed design works: why, and the best wheel tried.
    Infeasible {
        /// The diagnosis in words.
        message: String,
        /// The wheel that came closest.
        best_wheel: Wheel,
    },
    /// One design checked, and whether it passes.
    Check {
        /// Both modes meet their requirements everywhere.
        pass: bool,
    },
}

/// One design and what is known about it.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// The wheel.
    pub wheel: Wheel,
    /// `W1`.
    pub wheel_weight: f64,
    /// `H = C1 ω1`.
    pub angular_momentum: f64,
    /// `E = ½ C1 ω1²`.
    pub spin_energy: f64,
    /// Each mode's margins, lateral first.
    pub modes: Vec<ModeSummary>,
    /// Names of the constraints that hold with equality.
    pub active: Vec<&'static str>,
    /// The spin axis and the coupled motion's worst cases, when the
    /// problem has `wheel.axis` or `stability.coupled`.
    pub coupled: Option<CoupledSummary>,
}

/// A design's spin axis and the worst cases of its coupled motion.
#[derive(Debug, Clone, PartialEq)]
pub struct CoupledSummary {
    /// The unit vector in body axes.
    pub axis: [f64; 3],
    /// Tilt toward yaw and toward roll, degrees.
    pub tilts: (f64, f64),
    /// Each kind's sampled worst case, what is required of it, and how it
    /// was met: `"proven"` or `"sampled"` (`None` when not required).
    pub margins: Vec<(Kind, EnvelopePoint, Option<f64>, Option<&'static str>)>,
}

/// Whether a design spins off the pitch axis, where its two modes are one.
pub(crate) fn off_pitch(coupled: Option<&optimizer::CoupledReport>) -> bool {
    coupled.is_some_and(|c| c.axis != [0.0, 1.0, 0.0])
}

fn coupled_summary(report: &optimizer::CoupledReport) -> CoupledSummary {
    let margins = [Kind::DecayRate, Kind::HalfTime, Kind::Damping]
        .into_iter()
        .filter_map(|kind| {
            let worst = report.worst(kind)?;
            let check = report.check_of(kind);
            let method = check.and_then(|c| match c.verdict {
                optimizer::CoupledVerdict::Proven(_) => Some("proven"),
                optimizer::CoupledVerdict::Sampled(s) => Some(s.method),
                _ => None,
            });
            Some((kind, worst, check.map(|c| c.requirement.value), method))
        })
        .collect();
    CoupledSummary {
        axis: report.axis,
        tilts: (report.tilt_to_yaw, report.tilt_to_roll),
        margins,
    }
}

impl Design {
    /// The summary of `mode`, if known.
    pub fn mode(&self, mode: Mode) -> Option<&ModeSummary> {
        self.modes.iter().find(|summary| summary.mode == mode)
    }
}

/// One mode's worst cases over the envelope, each with its proof where one ran.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeSummary {
    /// Which mode.
    pub mode: Mode,
    /// Worst values found, the first one the mode's headline margin (`η`).
    pub margins: Vec<WorstMargin>,
}

/// A margin's sampled worst value over the envelope, where it occurs, and
/// the proven bound when the margin was required and proven.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorstMargin {
    /// Which margin.
    pub kind: Kind,
    /// Its worst value and where.
    pub worst: EnvelopePoint,
    /// The proof, if one ran and held.
    pub proof: Option<Proof>,
}

/// A rigorous bound of a margin over the whole continuous envelope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Proof {
    /// How it was proven.
    pub method: &'static str,
    /// The bound: a lower bound, or for `half_time` an upper bound.
    pub bound: f64,
    /// Boxes the envelope was cut into.
    pub boxes: u64,
}

/// A margin a mode must keep everywhere in the envelope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Requirement {
    /// Which mode.
    pub mode: Mode,
    /// The kind and its bound.
    pub required: optimizer::requirement::Requirement,
}

fn requirements(problem: &Problem) -> Vec<Requirement> {
    Mode::ALL
        .iter()
        .flat_map(|&mode| {
            problem
                .stability
                .of(mode)
                .list
                .iter()
                .map(move |&required| Requirement { mode, required })
        })
        .collect()
}

/// Every kind's worst case of one mode, with the proofs.
fn mode_summary(report: &ModeReport) -> ModeSummary {
    ModeSummary {
        mode: report.mode,
        margins: Kind::ALL
            .iter()
            .map(|&kind| WorstMargin {
                kind,
                worst: report.worst(kind),
                proof: report
                    .check_of(kind)
                    .and_then(|check| check.proof())
                    .map(|proof| Proof {
                        method: proof.method,
                        bound: proof.bound,
                        boxes: proof.boxes,
                    }),
            })
            .collect(),
    }
}

/// The page's input from a solve: the one place that reads the solver's
/// [`Solution`] and [`optimizer::FrontPoint`].
pub fn from_solution<'a>(problem: &'a Problem, solution: &Solution) -> ReportInput<'a> {
    let outcome = match &solution.status {
        Status::Optimal => Outcome::Front,
        Status::Infeasible(diagnosis) => Outcome::Infeasible {
            message: diagnosis_message(problem, diagnosis),
            best_wheel: diagnosis.best_wheel,
        },
    };
    let designs = solution
        .points
        .iter()
        .map(|point| Design {
            wheel: point.wheel,
            wheel_weight: point.wheel_weight,
            angular_momentum: point.angular_momentum,
            spin_energy: point.spin_energy,
            // Off the pitch axis the two modes are one: only the coupled
            // motion has margins.
            modes: if off_pitch(point.coupled.as_ref()) {
                Vec::new()
            } else {
                Mode::ALL
                    .iter()
                    .map(|&mode| mode_summary(point.mode(mode)))
                    .collect()
            },
            active: point.active.iter().map(|active| active.name()).collect(),
            coupled: point.coupled.as_ref().map(coupled_summary),
        })
        .collect();
    ReportInput {
        problem,
        outcome,
        designs,
        requirements: requirements(problem),
        solver: Some((solution.info.seconds, solution.info.margin_evaluations)),
    }
}

/// The page's input from `check`: one design and its verdict.
pub fn from_check<'a>(
    problem: &'a Problem,
    wheel: &Wheel,
    report: &CheckReport,
) -> ReportInput<'a> {
    let mass = problem.system.mass(wheel);
    let modes = if off_pitch(report.coupled.as_ref()) {
        Vec::new()
    } else {
        [&report.lateral, &report.longitudinal]
            .into_iter()
            .map(mode_summary)
            .collect()
    };
    ReportInput {
        problem,
        outcome: Outcome::Check {
            pass: report.pass(),
        },
        designs: vec![Design {
            wheel: *wheel,
            wheel_weight: wheel.fraction * problem.system.load.weight,
            angular_momentum: mass.h,
            spin_energy: mass.spin_energy(),
            modes,
            active: Vec::new(),
            coupled: report.coupled.as_ref().map(coupled_summary),
        }],
        requirements: requirements(problem),
        solver: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{container, container_si, infeasible, longitudinal_diagnosis, optimal};

    #[test]
    fn the_adapter_keeps_the_front_order_and_the_certificates() {
        let problem = container();
        let solution = optimal(&problem);
        let input = from_solution(&problem, &solution);
        assert_eq!(input.outcome, Outcome::Front);
        assert_eq!(input.designs.len(), solution.points.len());
        for (design, point) in input.designs.iter().zip(&solution.points) {
            assert_eq!(design.wheel, point.wheel);
            for mode in Mode::ALL {
                let summary = design.mode(mode).unwrap();
                assert_eq!(summary.margins.len(), Kind::ALL.len());
                for margin in &summary.margins {
                    assert_eq!(margin.worst, point.mode(mode).worst(margin.kind));
                    let proof = point
                        .mode(mode)
                        .check_of(margin.kind)
                        .and_then(|c| c.proof());
                    assert_eq!(margin.proof.map(|p| p.bound), proof.map(|p| p.bound));
                }
            }
            let names: Vec<&str> = point.active.iter().map(|a| a.name()).collect();
            assert_eq!(design.active, names);
        }
        let lateral = &input.requirements[0];
        assert_eq!(lateral.mode, Mode::Lateral);
        assert_eq!(lateral.required, problem.stability.lateral.list[0]);
    }

    #[test]
    fn every_point_carries_its_number_from_one_and_its_design_panel() {
        let problem = container();
        let page = report_html(&from_solution(&problem, &optimal(&problem))).unwrap();
        for n in 1..=3 {
            assert_eq!(page.matches(&format!("data-point=\"{n}\"")).count(), 1);
            assert_eq!(page.matches(&format!("data-design=\"{n}\"")).count(), 1);
        }
        assert!(!page.contains("data-point=\"0\"") && !page.contains("data-point=\"4\""));
        // Three designs, all detailed: two heat maps and two loci each.
        assert_eq!(page.matches("<svg class=\"heat\"").count(), 6);
        assert_eq!(page.matches("<svg class=\"locus\"").count(), 6);
        for text in [
            "wheel weight W1 [lbf]",
            "spin energy E [ft·lbf]",
            "cable length [ft]",
        ] {
            assert!(page.contains(text), "{text} missing");
        }
        assert!(!page.contains("http"), "nothing that looks like an address");
    }

    #[test]
    fn large_fronts_draw_figures_for_a_few_designs_only() {
        let problem = container_si();
        let mut solution = optimal(&problem);
        let first = solution.points[0].clone();
        solution.points = vec![first; 11];
        let page = report_html(&from_solution(&problem, &solution)).unwrap();
        assert_eq!(page.matches("data-point=").count(), 11);
        assert_eq!(
            page.matches("class=\"point detailed\"").count(),
            DETAILED_DESIGNS
        );
        assert_eq!(
            page.matches("<svg class=\"heat\"").count(),
            2 * DETAILED_DESIGNS
        );
        assert_eq!(figures::detailed(11), [0, 5, 10]);
        assert!(page.contains("cable length [m]"));
    }

    #[test]
    fn an_infeasible_page_shows_the_diagnosis_and_the_shortest_cables() {
        let problem = container();
        let solution = infeasible(longitudinal_diagnosis());
        let page = report_html(&from_solution(&problem, &solution)).unwrap();
        assert!(page.contains("Infeasible"));
        assert!(page.contains("the longitudinal mode cannot be stabilised"));
        assert!(page.contains("shortest stable cable [ft]"));
        assert!(page.contains("the best wheel tried"));
        assert!(!page.contains("data-point="));
        assert!(
            !page.contains("http"),
            "the inlined plot lost its namespace"
        );
    }

    #[test]
    fn markup_in_the_problem_name_is_escaped() {
        let mut problem = container();
        problem.name = "box <b>&</b>".to_owned();
        let page = report_html(&from_solution(&problem, &optimal(&problem))).unwrap();
        assert!(page.contains("box &lt;b&gt;&amp;&lt;/b&gt;"));
        assert!(!page.contains("<b>&</b>"));
    }
}
