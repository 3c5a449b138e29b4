//! `modes`: the roots of both quartics at one flight condition.

use anyhow::Result;
use model::{Mode, Wheel};

use super::{Outcome, emit, flight_condition, load, optional_wheel};
use crate::cli::ModesArgs;

pub fn run(args: ModesArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    let wheel = optional_wheel(&problem, &args.wheel)?.unwrap_or_else(Wheel::none);
    let (delta, cable) = flight_condition(&problem, args.drag_to_weight, args.cable)?;
    let unit = problem.system.units.length();
    let flight = problem.system.flight(delta);
    let mut out = String::new();
    let mass = problem.system.mass(&wheel);
    push_line!(
        out,
        "flight: D/W {delta}, cable {cable} {unit}, speed U0 {:.4} {}, dynamic pressure {:.4} {}/{}²",
        flight.u0,
        problem.system.units.speed(),
        flight.dynamic_pressure,
        problem.system.units.force(),
        unit
    );
    for mode in Mode::ALL {
        let a = model::quartic(mode, &mass, &flight, cable);
        let margin = stability::margin::hurwitz_margin(&a);
        push_line!(out, "");
        push_line!(
            out,
            "{} quartic (seed Eq. {}): {:?}",
            mode.name(),
            if mode == Mode::Lateral { 4 } else { 3 },
            a
        );
        let verdict = if margin.eta > 0.0 {
            "stable"
        } else {
            "UNSTABLE"
        };
        match &margin.failed {
            Some(failure) => push_line!(
                out,
                "  hurwitz margin η = {} ({verdict}: {failure})",
                margin.eta
            ),
            None => push_line!(out, "  hurwitz margin η = {:.6} ({verdict})", margin.eta),
        }
        push_line!(
            out,
            "  decay rate σ = {:.6} 1/s, least damping ζ = {:.6}",
            stability::margin::decay_rate(&a),
            stability::margin::min_damping(&a)
        );
        push_line!(
            out,
            "  {:>26}  {:>9}  {:>12}  {:>10}",
            "root λ [1/s]",
            "damping ζ",
            "ωn [rad/s]",
            "period [s]"
        );
        for root in stability::roots::try_roots(&a)? {
            let value = format!("{:+.6} {:+.6}i", root.value.re, root.value.im);
            let period = root
                .period
                .map_or_else(|| "—".to_string(), |p| format!("{p:.4}"));
            push_line!(
                out,
                "  {value:>26}  {:>9.5}  {:>12.6}  {period:>10}",
                root.damping_ratio,
                root.natural_frequency
            );
        }
    }
    emit(&out)?;
    Ok(Outcome::Success)
}
