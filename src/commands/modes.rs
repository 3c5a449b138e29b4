//! `modes`: the roots of both quartics at one flight condition, or with a
//! spin axis, the roots of the coupled motion.

use anyhow::Result;
use model::{CoupledMass, Mode, Wheel};
use optimizer::shown::{Rounded, Shown};

use super::{Outcome, emit, flight_condition, load, optional_wheel_about, spin_axis};
use crate::cli::ModesArgs;

pub fn run(args: ModesArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    let axis = spin_axis(&args.axis)?;
    let wheel = optional_wheel_about(&problem, &args.wheel, &axis.unwrap_or_default())?
        .unwrap_or_else(Wheel::none);
    let (delta, cable) = flight_condition(&problem, args.drag_to_weight, args.cable)?;
    let unit = problem.system.units.length();
    let flight = problem.system.flight(delta);
    let mut out = String::new();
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
    match axis {
        None => {
            let mass = problem.system.mass(&wheel);
            for mode in Mode::ALL {
                let title = format!(
                    "{} quartic (Eq. {})",
                    mode.name(),
                    if mode == Mode::Lateral { 4 } else { 3 }
                );
                push_polynomial(
                    &mut out,
                    &title,
                    &model::quartic(mode, &mass, &flight, cable),
                )?;
            }
        }
        Some(axis) => {
            let e = axis.unit_vector();
            let (tilt_to_yaw, tilt_to_roll) = axis.tilt_angles();
            let mass = CoupledMass::new(&problem.system, &wheel, &axis);
            push_line!(
                out,
                "spin axis e = ({:.6}, {:.6}, {:.6}): tilt to yaw {tilt_to_yaw:.4}°, \
                 tilt to roll {tilt_to_roll:.4}°; wheel angular momentum h = \
                 ({:.6}, {:.6}, {:.6}) {}",
                e[0],
                e[1],
                e[2],
                mass.h[0],
                mass.h[1],
                mass.h[2],
                problem.system.units.angular_momentum()
            );
            let p = model::coupled_characteristic(&mass, &flight, cable);
            push_polynomial(
                &mut out,
                "coupled motion, Eqs. (1) and (2) joined (degree 8, the two zero roots of roll removed)",
                &p,
            )?;
        }
    }
    emit(&out)?;
    Ok(Outcome::Success)
}

/// A characteristic polynomial's coefficients, margins and roots.
fn push_polynomial(out: &mut String, title: &str, a: &[f64]) -> Result<()> {
    let margin = stability::margin::hurwitz_margin(a);
    push_line!(out, "");
    push_line!(out, "{title}: {a:?}");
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
            readable(margin.eta)
        ),
    }
    push_line!(
        out,
        "  decay rate σ = {} 1/s, least damping ζ = {}",
        readable(stability::margin::decay_rate(a)),
        readable(stability::margin::min_damping(a))
    );
    push_line!(
        out,
        "  {:>26}  {:>9}  {:>12}  {:>10}",
        "root λ [1/s]",
        "damping ζ",
        "ωn [rad/s]",
        "period [s]"
    );
    for root in stability::roots::try_roots(a)? {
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
    Ok(())
}

/// Six decimals, or five significant digits where six decimals would hide
/// them: the margins of a lightly damped mode are often below 1e-3.
fn readable(x: f64) -> String {
    if x != 0.0 && x.abs() < 1e-3 {
        format!("{x:.4e}")
    } else {
        format!("{x:.6}")
    }
}
