//! `modes`: the roots of both quartics at one flight condition.

use anyhow::Result;
use model::{Mode, Wheel};
use optimizer::shown::{Rounded, Shown};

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
        "flight: D/W {}, cable {} {unit}, speed U0 {} {}, dynamic pressure {} {}/{}²",
        Shown(delta),
        Shown(cable),
        Rounded(flight.u0, 4),
        problem.system.units.speed(),
        Rounded(flight.dynamic_pressure, 4),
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
            None => push_line!(
                out,
                "  hurwitz margin η = {} ({verdict})",
                Rounded(margin.eta, 6)
            ),
        }
        push_line!(
            out,
            "  decay rate σ = {} 1/s, least damping ζ = {}",
            Rounded(stability::margin::decay_rate(&a), 6),
            Rounded(stability::margin::min_damping(&a), 6)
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
            let signed = |x: f64| {
                let text = Rounded(x, 6).to_string();
                if text.starts_with('-') {
                    text
                } else {
                    format!("+{text}")
                }
            };
            let value = format!("{} {}i", signed(root.value.re), signed(root.value.im));
            let period = root
                .period
                .map_or_else(|| "—".to_string(), |p| Rounded(p, 4).to_string());
            push_line!(
                out,
                "  {value:>26}  {:>9}  {:>12}  {period:>10}",
                Rounded(root.damping_ratio, 5),
                Rounded(root.natural_frequency, 6)
            );
        }
    }
    emit(&out)?;
    Ok(Outcome::Success)
}
