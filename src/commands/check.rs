//! `check`: one design's worst-case margins over the envelope.

use anyhow::Result;
use model::Wheel;
use optimizer::check::{CheckReport, ModeCheck, check_design};
use optimizer::envelope::GridSize;
use optimizer::problem::Problem;
use serde_json::json;

use super::{Outcome, emit, load, required_wheel};
use crate::cli::CheckArgs;

fn mode_json(problem: &Problem, check: &ModeCheck) -> serde_json::Value {
    let kind = check.required.kind();
    json!({
        "margin": check.worst.value,
        "drag_to_weight": check.worst.drag_to_weight,
        "cable_length": check.worst.cable_length,
        "kind": kind.name(),
        "required": check.required.threshold(),
        "pass": check.pass(),
        "units": { "cable_length": problem.system.units.length(), "margin": kind.unit() },
    })
}

pub fn run(args: CheckArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    let wheel = required_wheel(&problem, &args.wheel)?;
    let report = check_design(&problem, &wheel, GridSize::default());
    if args.json {
        let doc = json!({
            "lateral": mode_json(&problem, &report.lateral),
            "longitudinal": mode_json(&problem, &report.longitudinal),
            "pass": report.pass(),
        });
        emit(&(serde_json::to_string_pretty(&doc)? + "\n"))?;
    } else {
        emit(&check_text(&problem, &wheel, &report))?;
    }
    Ok(if report.pass() {
        Outcome::Success
    } else {
        Outcome::Negative
    })
}

fn check_text(problem: &Problem, wheel: &Wheel, report: &CheckReport) -> String {
    let units = problem.system.units;
    let weight = wheel.fraction * problem.system.load.weight;
    let mass = problem.system.mass(wheel);
    let mut out = format!(
        "wheel: {} {:.6} of W = {:.6} {}, radius {} {}, spin {} rad/s (tip {:.6} {}), H {:.6} {}, E {:.6} {}\n",
        wheel.shape.name(),
        wheel.fraction,
        weight,
        units.force(),
        wheel.radius,
        units.length(),
        wheel.spin,
        wheel.tip_speed(),
        units.speed(),
        mass.h,
        units.angular_momentum(),
        mass.spin_energy(),
        units.energy(),
    );
    let d = &problem.envelope.drag_to_weight;
    let l = &problem.envelope.cable_length;
    out += &format!(
        "envelope: D/W {}–{}, cable {}–{} {}\n",
        d.lo,
        d.hi,
        l.lo,
        l.hi,
        units.length()
    );
    for check in [&report.lateral, &report.longitudinal] {
        let kind = check.required.kind();
        out += &format!(
            "{:<13} worst {} margin {:>12.6} at D/W {:.6}, cable {:.4} {}; required >= {} {} — {}\n",
            check.mode.name(),
            kind.name(),
            check.worst.value,
            check.worst.drag_to_weight,
            check.worst.cable_length,
            units.length(),
            check.required.threshold(),
            kind.unit(),
            if check.pass() { "pass" } else { "FAIL" }
        );
    }
    out += if report.pass() {
        "the design passes everywhere in the envelope\n"
    } else {
        "the design FAILS\n"
    };
    out
}
