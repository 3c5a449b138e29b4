//! The `select` command's one-page summary of one design picked from a
//! front: the design, every requirement with its proof and where its
//! margin is worst, each mode's sampled worst cases, the active
//! constraints with their multipliers, the slack of the inactive ones,
//! and the marginal energy `dE/dW1`; as text and as JSON.

use std::collections::BTreeMap;

use model::Wheel;
use optimizer::Active;
use optimizer::check::CheckReport;
use optimizer::problem::Problem;
use optimizer::requirement::Kind;
use optimizer::sensitivity::{Derivative, Multiplier, Slack, constraint_named};
use serde::Serialize;

use crate::check::check_text;
use crate::front::{WheelRecord, constraint_unit};
use crate::text::significant;

/// Significant digits of the summary's numbers.
const DIGITS: u32 = 5;

/// One design picked from a front, and what is known about it.
pub struct Selection<'a> {
    /// The problem.
    pub problem: &'a Problem,
    /// The `front.json` it was picked from.
    pub source: &'a str,
    /// Its number in `front.json`, from 1.
    pub point: usize,
    /// The front's number of points.
    pub of: usize,
    /// Why this point, in words.
    pub rule: String,
    /// The design, to full precision.
    pub wheel: Wheel,
    /// Its requirements proven again and its limits checked.
    pub check: &'a CheckReport,
    /// Its active constraints, as `front.json` lists them.
    pub active: &'a [Active],
    /// The slack of each inactive constraint.
    pub slacks: &'a [Slack],
    /// `dE/dW1` by solving again at `W1 (1 ± h)`.
    pub slope: Option<Derivative>,
    /// `dE/dW1` read off the front's neighbouring points.
    pub front_slope: Option<f64>,
    /// The multiplier of each active constraint.
    pub multipliers: &'a [Multiplier],
}

/// The unit of a slack or multiplier's quantity, by the constraint's name.
fn quantity_unit(problem: &Problem, name: &str) -> &'static str {
    let units = problem.system.units;
    if let Some(constraint) = constraint_named(name) {
        return constraint_unit(units, constraint);
    }
    Kind::ALL
        .into_iter()
        .find(|kind| name.ends_with(kind.name()))
        .map_or("", Kind::unit)
}

fn number(x: f64) -> String {
    significant(x, DIGITS)
}

fn with_unit(x: f64, unit: &str) -> String {
    if unit.is_empty() {
        number(x)
    } else {
        format!("{} {unit}", number(x))
    }
}

/// `ft·lbf per ft`, or `ft·lbf per unit` for a dimensionless bound.
fn per(problem: &Problem, unit: &str) -> String {
    let energy = problem.system.units.energy();
    if unit.is_empty() {
        format!("{energy} per unit")
    } else {
        format!("{energy} per {unit}")
    }
}

/// `ft·lbf less per ft`, or `per unit` for a dimensionless bound.
fn less_per(problem: &Problem, unit: &str) -> String {
    let energy = problem.system.units.energy();
    if unit.is_empty() {
        format!("{energy} less per unit")
    } else {
        format!("{energy} less per {unit}")
    }
}

/// `select`'s text.
pub fn select_text(s: &Selection) -> String {
    let problem = s.problem;
    let units = problem.system.units;
    let mut out = format!(
        "selected point {} of {} of {}: {}\n",
        s.point, s.of, s.source, s.rule
    );
    out += &check_text(problem, &s.wheel, s.check);
    let active: Vec<&str> = s.active.iter().map(|a| a.name()).collect();
    out += &format!(
        "active constraints: {}\n",
        if active.is_empty() {
            "none".to_owned()
        } else {
            active.join(", ")
        }
    );
    for m in s.multipliers {
        let unit = quantity_unit(problem, &m.name);
        let value = match &m.value {
            Ok(d) => format!(
                "{} {} of relaxation ({} difference, step {})",
                number(d.value),
                less_per(problem, unit),
                d.difference.name(),
                with_unit(d.step, unit)
            ),
            Err(why) => format!("no multiplier: {why}"),
        };
        out += &format!("  {}: {value}\n", m.name);
    }
    out +=
        "slack of the inactive constraints (requirements: sampled worst case beyond the bound):\n";
    if s.slacks.is_empty() {
        out += "  none\n";
    }
    for slack in s.slacks {
        let unit = quantity_unit(problem, &slack.name);
        out += &format!("  {}: {}\n", slack.name, with_unit(slack.value, unit));
    }
    let slope_unit = format!("{} per {}", units.energy(), units.force());
    out += &match &s.slope {
        Some(d) => format!(
            "marginal energy dE/dW1: {} {slope_unit} by solving again at W1 ± {} ({} difference)",
            number(d.value),
            with_unit(d.step, units.force()),
            d.difference.name()
        ),
        None => "marginal energy dE/dW1: none (no design on either side)".to_owned(),
    };
    if let Some(front) = s.front_slope {
        out += &format!("; {} from the front's neighbouring points", number(front));
    }
    out.push('\n');
    out
}

#[derive(Serialize)]
struct DerivativeRecord {
    value: f64,
    step: f64,
    difference: &'static str,
}

impl DerivativeRecord {
    fn new(d: &Derivative) -> Self {
        DerivativeRecord {
            value: d.value,
            step: d.step,
            difference: d.difference.name(),
        }
    }
}

#[derive(Serialize)]
struct MultiplierRecord {
    #[serde(flatten)]
    #[serde(skip_serializing_if = "Option::is_none")]
    derivative: Option<DerivativeRecord>,
    /// Why there is none.
    #[serde(skip_serializing_if = "Option::is_none")]
    none: Option<&'static str>,
    /// Energy per unit of the bound.
    unit: String,
}

#[derive(Serialize)]
struct SelectFile<'a> {
    source: &'a str,
    point: usize,
    points: usize,
    rule: &'a str,
    wheel: WheelRecord,
    spin_energy: f64,
    pass: bool,
    active: Vec<&'static str>,
    multipliers: BTreeMap<String, MultiplierRecord>,
    slack: BTreeMap<String, f64>,
    de_dw1: Option<DerivativeRecord>,
    front_de_dw1: Option<f64>,
    /// The same record as `check --json`.
    check: serde_json::Value,
}

/// `select --json`.
pub fn select_json(s: &Selection) -> Vec<u8> {
    let problem = s.problem;
    let check: serde_json::Value =
        serde_json::from_slice(&crate::check_json(problem, &s.wheel, s.check))
            .expect("check_json writes JSON");
    let file = SelectFile {
        source: s.source,
        point: s.point,
        points: s.of,
        rule: &s.rule,
        wheel: WheelRecord::new(problem, &s.wheel),
        spin_energy: problem.system.mass(&s.wheel).spin_energy(),
        pass: s.check.pass(),
        active: s.active.iter().map(|a| a.name()).collect(),
        multipliers: s
            .multipliers
            .iter()
            .map(|m| {
                let unit = per(problem, quantity_unit(problem, &m.name));
                let record = match &m.value {
                    Ok(d) => MultiplierRecord {
                        derivative: Some(DerivativeRecord::new(d)),
                        none: None,
                        unit,
                    },
                    Err(why) => MultiplierRecord {
                        derivative: None,
                        none: Some(why),
                        unit,
                    },
                };
                (m.name.clone(), record)
            })
            .collect(),
        slack: s
            .slacks
            .iter()
            .map(|slack| (slack.name.clone(), slack.value))
            .collect(),
        de_dw1: s.slope.as_ref().map(DerivativeRecord::new),
        front_de_dw1: s.front_slope,
        check,
    };
    let mut json = serde_json::to_vec_pretty(&file).expect("plain structs serialise to JSON");
    json.push(b'\n');
    json
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{container, optimal};
    use optimizer::check::CheckReport;
    use optimizer::sensitivity::Difference;

    #[test]
    fn the_summary_has_every_part() {
        let problem = container();
        let solution = optimal(&problem);
        let point = &solution.points[1];
        let check = CheckReport {
            lateral: point.lateral.clone(),
            longitudinal: point.longitudinal.clone(),
            limits: Vec::new(),
            coupled: None,
            info: optimizer::Info::default(),
        };
        let slacks = vec![Slack {
            name: "max_tip_speed".to_owned(),
            value: 495.0,
        }];
        let multipliers = vec![
            Multiplier {
                name: "max_radius".to_owned(),
                value: Ok(Derivative {
                    value: 51_234.5,
                    step: 3.5e-4,
                    difference: Difference::Central,
                }),
            },
            Multiplier {
                name: "lateral_hurwitz".to_owned(),
                value: Err("why not"),
            },
        ];
        let selection = Selection {
            problem: &problem,
            source: "out/x/front.json",
            point: 2,
            of: 3,
            rule: "the knee".to_owned(),
            wheel: point.wheel,
            check: &check,
            active: &point.active,
            slacks: &slacks,
            slope: Some(Derivative {
                value: -42.0,
                step: 0.05,
                difference: Difference::Central,
            }),
            front_slope: Some(-41.5),
            multipliers: &multipliers,
        };
        let text = select_text(&selection);
        for part in [
            "selected point 2 of 3 of out/x/front.json: the knee",
            "lateral       hurwitz ≥ 0.01: pass, proven",
            "active constraints: lateral_margin, max_radius",
            "max_radius: 51235 ft·lbf less per ft of relaxation (central difference, step 0.00035 ft)",
            "lateral_hurwitz: no multiplier: why not",
            "max_tip_speed: 495 ft/s",
            "marginal energy dE/dW1: -42 ft·lbf per lbf",
            "-41.5 from the front's neighbouring points",
        ] {
            assert!(text.contains(part), "{part} missing from\n{text}");
        }
        assert!(
            text.contains("at D/W 0.03 (U0 41.6 kt), cable 60 ft"),
            "{text}"
        );
        let json: serde_json::Value = serde_json::from_slice(&select_json(&selection)).unwrap();
        assert_eq!(json["multipliers"]["max_radius"]["value"], 51_234.5);
        assert_eq!(json["multipliers"]["max_radius"]["unit"], "ft·lbf per ft");
        assert_eq!(json["multipliers"]["lateral_hurwitz"]["none"], "why not");
        assert_eq!(json["slack"]["max_tip_speed"], 495.0);
        assert_eq!(json["de_dw1"]["difference"], "central");
        assert_eq!(json["check"]["pass"], true);
    }
}
