//! The `modes` command's output: at one flight condition, the roots of
//! both quartics (Eqs. 3 and 4), or with a spin axis off the pitch axis
//! the roots of the coupled motion, each with damping ratio, natural
//! frequency and period, and the margins; as text and as JSON.

use model::{CoupledMass, Mode, SpinAxis, Wheel};
use optimizer::problem::Problem;
use optimizer::shown::{Rounded, Shown};
use serde::Serialize;
use stability::StabilityError;

use crate::front::WheelRecord;
use crate::text::significant;

/// Significant digits of coefficients and margins in the text.
const DIGITS: u32 = 6;

/// One characteristic polynomial and what it says.
#[derive(Serialize)]
struct PolynomialRecord {
    /// `"lateral"`, `"longitudinal"` or `"coupled"`.
    mode: &'static str,
    /// Where it comes from, e.g. `"Eq. (4)"`.
    equation: &'static str,
    /// `a0 … an`, highest power of `λ` first: `a0 λⁿ + a1 λⁿ⁻¹ + … + an`.
    coefficients: Vec<f64>,
    hurwitz_margin: f64,
    stable: bool,
    /// Why it is not stable, in words; `null` when it is.
    failure: Option<String>,
    /// 1/s.
    decay_rate: f64,
    damping: f64,
    roots: Vec<RootRecord>,
}

#[derive(Serialize)]
struct RootRecord {
    re: f64,
    im: f64,
    damping_ratio: f64,
    natural_frequency: f64,
    /// `null` for a real root.
    period: Option<f64>,
}

#[derive(Serialize)]
struct AxisRecord {
    direction: [f64; 3],
    tilt_to_yaw: f64,
    tilt_to_roll: f64,
    angular_momentum: [f64; 3],
}

#[derive(Serialize)]
struct FlightRecord {
    drag_to_weight: f64,
    /// In kt (imperial) or m/s (SI).
    airspeed: f64,
    /// `U0` in the problem's speed unit (ft/s or m/s).
    speed: f64,
    dynamic_pressure: f64,
    cable_length: f64,
}

#[derive(Serialize)]
struct ModesFile {
    problem: String,
    units: &'static str,
    flight: FlightRecord,
    /// `null`: the box alone, no wheel.
    wheel: Option<WheelRecord>,
    /// `null`: the pitch axis, and the two quartics.
    spin_axis: Option<AxisRecord>,
    polynomials: Vec<PolynomialRecord>,
    units_of: ModesUnits,
}

#[derive(Serialize)]
struct ModesUnits {
    airspeed: &'static str,
    speed: &'static str,
    dynamic_pressure: String,
    cable_length: &'static str,
    roots: &'static str,
    natural_frequency: &'static str,
    period: &'static str,
    angular_momentum: &'static str,
}

/// The flight condition and the design whose modes are wanted.
pub struct ModesInput<'a> {
    /// The problem.
    pub problem: &'a Problem,
    /// The wheel, or `None` for the box alone.
    pub wheel: Option<&'a Wheel>,
    /// A spin axis off the pitch axis: the coupled motion.
    pub axis: Option<&'a SpinAxis>,
    /// δ = D/W.
    pub drag_to_weight: f64,
    /// Cable length.
    pub cable_length: f64,
}

fn polynomial(
    mode: &'static str,
    equation: &'static str,
    a: &[f64],
) -> Result<PolynomialRecord, StabilityError> {
    let margin = stability::margin::hurwitz_margin(a);
    let roots = stability::roots::try_roots(a)?
        .into_iter()
        .map(|root| RootRecord {
            re: root.value.re,
            im: root.value.im,
            damping_ratio: root.damping_ratio,
            natural_frequency: root.natural_frequency,
            period: root.period,
        })
        .collect();
    Ok(PolynomialRecord {
        mode,
        equation,
        coefficients: a.to_vec(),
        hurwitz_margin: margin.eta,
        stable: margin.eta > 0.0,
        failure: margin.failed.map(|failure| failure.to_string()),
        decay_rate: stability::margin::decay_rate(a),
        damping: stability::margin::min_damping(a),
        roots,
    })
}

fn modes_file(input: &ModesInput) -> Result<ModesFile, StabilityError> {
    let problem = input.problem;
    let system = &problem.system;
    let units = system.units;
    let wheel = input.wheel.copied().unwrap_or_else(Wheel::none);
    let flight = system.flight(input.drag_to_weight);
    let l = input.cable_length;
    let (spin_axis, polynomials) = match input.axis {
        None => {
            let mass = system.mass(&wheel);
            let quartic = |mode| model::quartic(mode, &mass, &flight, l);
            (
                None,
                vec![
                    polynomial("lateral", "Eq. (4)", &quartic(Mode::Lateral))?,
                    polynomial("longitudinal", "Eq. (3)", &quartic(Mode::Longitudinal))?,
                ],
            )
        }
        Some(axis) => {
            let mass = CoupledMass::new(system, &wheel, axis);
            let (tilt_to_yaw, tilt_to_roll) = axis.tilt_angles();
            let p = model::coupled_characteristic(&mass, &flight, l);
            (
                Some(AxisRecord {
                    direction: axis.unit_vector(),
                    tilt_to_yaw,
                    tilt_to_roll,
                    angular_momentum: mass.h,
                }),
                vec![polynomial(
                    "coupled",
                    "Eqs. (1) and (2) joined (degree 8, the two zero roots of roll removed)",
                    &p,
                )?],
            )
        }
    };
    Ok(ModesFile {
        problem: problem.name.clone(),
        units: units.name(),
        flight: FlightRecord {
            drag_to_weight: input.drag_to_weight,
            airspeed: system.airspeed(input.drag_to_weight),
            speed: flight.u0,
            dynamic_pressure: flight.dynamic_pressure,
            cable_length: l,
        },
        wheel: input.wheel.map(|w| WheelRecord::new(problem, w)),
        spin_axis,
        polynomials,
        units_of: ModesUnits {
            airspeed: units.airspeed(),
            speed: units.speed(),
            dynamic_pressure: format!("{}/{}²", units.force(), units.length()),
            cable_length: units.length(),
            roots: "1/s",
            natural_frequency: "rad/s",
            period: "s",
            angular_momentum: units.angular_momentum(),
        },
    })
}

/// `modes --json`.
pub fn modes_json(input: &ModesInput) -> Result<Vec<u8>, StabilityError> {
    let mut json =
        serde_json::to_vec_pretty(&modes_file(input)?).expect("plain structs serialise to JSON");
    json.push(b'\n');
    Ok(json)
}

fn number(x: f64) -> String {
    significant(x, DIGITS)
}

/// `λ⁴`, `λ³`, … for the power `n`.
fn power(n: usize) -> String {
    const SUPERSCRIPTS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    match n {
        0 => String::new(),
        1 => "λ".to_owned(),
        n => format!(
            "λ{}",
            n.to_string()
                .chars()
                .map(|d| SUPERSCRIPTS[d.to_digit(10).expect("a digit") as usize])
                .collect::<String>()
        ),
    }
}

/// `modes`' text: the flight condition, what is spinning, and for each
/// polynomial its coefficients (labelled by power), margins and roots.
pub fn modes_text(input: &ModesInput) -> Result<String, StabilityError> {
    let file = modes_file(input)?;
    let units = input.problem.system.units;
    let unit = units.length();
    let f = &file.flight;
    let mut out = format!(
        "flight: D/W {}, airspeed U0 {} {} ({} {}), cable {} {unit}, dynamic pressure {} {}\n",
        Shown(f.drag_to_weight),
        significant(f.airspeed, 4),
        units.airspeed(),
        significant(f.speed, 4),
        units.speed(),
        Shown(f.cable_length),
        significant(f.dynamic_pressure, 4),
        file.units_of.dynamic_pressure,
    );
    out += &match input.wheel {
        Some(w) => format!(
            "wheel: {} of {} {} (W1/W {}), radius {} {unit}, spin {} rad/s\n",
            w.shape.name(),
            significant(w.fraction * input.problem.system.load.weight, DIGITS),
            units.force(),
            Shown(w.fraction),
            Shown(w.radius),
            Shown(w.spin)
        ),
        None => "wheel: none (the box alone)\n".to_owned(),
    };
    if let Some(axis) = &file.spin_axis {
        let [ex, ey, ez] = axis.direction;
        let [hx, hy, hz] = axis.angular_momentum;
        out += &format!(
            "spin axis e = ({ex:.6}, {ey:.6}, {ez:.6}): tilt to yaw {:.4}°, tilt to roll {:.4}°; \
             wheel angular momentum h = ({}, {}, {}) {}\n",
            axis.tilt_to_yaw,
            axis.tilt_to_roll,
            number(hx),
            number(hy),
            number(hz),
            units.angular_momentum()
        );
    }
    for p in &file.polynomials {
        let degree = p.coefficients.len() - 1;
        let title = match p.mode {
            "coupled" => format!("coupled motion, {}", p.equation),
            mode => format!("{mode} quartic, {}", p.equation),
        };
        out += &format!("\n{title}:\n");
        let terms: Vec<String> = (0..=degree)
            .map(|i| format!("a{i} {}", power(degree - i)).trim_end().to_owned())
            .collect();
        out += &format!("  {} with\n", terms.join(" + "));
        let values: Vec<String> = p
            .coefficients
            .iter()
            .enumerate()
            .map(|(i, a)| format!("a{i} = {}", number(*a)))
            .collect();
        out += &format!("  {}\n", values.join(", "));
        let verdict = if p.stable { "stable" } else { "UNSTABLE" };
        let why = p
            .failure
            .as_ref()
            .map_or_else(String::new, |failure| format!(": {failure}"));
        out += &format!(
            "  hurwitz margin η = {} ({verdict}{why})\n",
            number(p.hurwitz_margin)
        );
        out += &format!(
            "  decay rate σ = {} 1/s, least damping ζ = {}\n",
            number(p.decay_rate),
            number(p.damping)
        );
        out += &format!(
            "  {:>26}  {:>9}  {:>12}  {:>10}\n",
            "root λ [1/s]", "damping ζ", "ωn [rad/s]", "period [s]"
        );
        for root in &p.roots {
            let signed = |x: f64| {
                let text = Rounded(x, 6).to_string();
                if text.starts_with('-') {
                    text
                } else {
                    format!("+{text}")
                }
            };
            let value = format!("{} {}i", signed(root.re), signed(root.im));
            let period = root
                .period
                .map_or_else(|| "—".to_string(), |p| Rounded(p, 4).to_string());
            out += &format!(
                "  {value:>26}  {:>9}  {:>12}  {period:>10}\n",
                Rounded(root.damping_ratio, 5),
                Rounded(root.natural_frequency, 6)
            );
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::container;

    fn input(problem: &Problem, wheel: Option<&Wheel>) -> String {
        modes_text(&ModesInput {
            problem,
            wheel,
            axis: None,
            drag_to_weight: 0.05,
            cable_length: 100.0,
        })
        .unwrap()
    }

    #[test]
    fn powers_are_labelled() {
        assert_eq!(power(4), "λ⁴");
        assert_eq!(power(12), "λ¹²");
        assert_eq!(power(1), "λ");
        assert_eq!(power(0), "");
    }

    #[test]
    fn the_text_says_what_spins_and_labels_the_coefficients() {
        let problem = container();
        let alone = input(&problem, None);
        assert!(alone.contains("wheel: none (the box alone)"), "{alone}");
        assert!(
            alone.contains("a0 λ⁴ + a1 λ³ + a2 λ² + a3 λ + a4 with"),
            "{alone}"
        );
        // Every margin is written with the same significant digits: no
        // 16-digit η next to a six-decimal one.
        for line in alone.lines().filter(|l| l.contains("η =")) {
            let value = line
                .split("η = ")
                .nth(1)
                .unwrap()
                .split(' ')
                .next()
                .unwrap();
            let mantissa = value.split('e').next().unwrap();
            let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
            let significant = digits.trim_start_matches('0').len();
            assert!(significant <= DIGITS as usize, "{line}");
        }
        let wheel = Wheel {
            shape: model::WheelShape::Disk,
            fraction: 0.05,
            radius: 3.0,
            spin: 60.0,
        };
        let with = input(&problem, Some(&wheel));
        assert!(
            with.contains("wheel: disk of 500 lbf (W1/W 0.05), radius 3 ft"),
            "{with}"
        );
        assert!(with.contains("airspeed U0"), "{with}");
    }

    #[test]
    fn json_has_the_roots_of_both_quartics() {
        let problem = container();
        let json: serde_json::Value = serde_json::from_slice(
            &modes_json(&ModesInput {
                problem: &problem,
                wheel: None,
                axis: None,
                drag_to_weight: 0.05,
                cable_length: 100.0,
            })
            .unwrap(),
        )
        .unwrap();
        assert_eq!(json["wheel"], serde_json::Value::Null);
        assert_eq!(json["flight"]["airspeed"], problem.system.airspeed(0.05));
        let polys = json["polynomials"].as_array().unwrap();
        assert_eq!(polys.len(), 2);
        for p in polys {
            assert_eq!(p["coefficients"].as_array().unwrap().len(), 5);
            assert_eq!(p["roots"].as_array().unwrap().len(), 4);
        }
        // Below the lateral bound (≈ 194 ft at D/W 0.05) without a wheel.
        assert_eq!(polys[0]["stable"], false);
    }
}
