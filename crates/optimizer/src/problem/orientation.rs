//! The wheel's spin axis (`[wheel] axis`) and the requirements on the
//! coupled motion (`[stability] coupled`).
//!
//! * `axis = "pitch"` (the default): the pitch-axis wheel of Eqs. (1)–(4),
//!   whose lateral and longitudinal motions are separate.
//! * `axis = [ex, ey, ez]`: a fixed direction in body axes (x forward,
//!   y starboard, z down), normalised; the zero vector has no direction.
//! * `axis = { tilt_to_yaw = [lo, hi], tilt_to_roll = [lo, hi] }`: angles
//!   `a` and `b` in degrees, each in `[−90, 90]` (either may be left out,
//!   meaning 0), for `e = (sin b, cos a cos b, sin a cos b)`; the solver
//!   chooses them.
//!
//! Off the pitch axis the two motions are one, of degree 8, and only
//! `stability.coupled` can state what it must meet: its `decay_rate`,
//! `half_time` and `damping` apply to every root. `lateral` and
//! `longitudinal` are refused there, and `hurwitz` is refused in
//! `coupled`: `η = Δ3/(a1a2a3)` is the quartic's margin, and the degree-8
//! analogue `min Δk/(a1⋯ak)` is neither mode's `η` even along the pitch
//! axis, where the coupled polynomial is the product of the two quartics.

use model::{Load, SpinAxis, Units};
use toml::Value;

use super::{Field, MARGIN_KINDS, Range, Section, child_path, field_error, read_margin};
use crate::error::ProblemError;
use crate::requirement::{Kind, ModeRequirements};
use crate::shown::Shown;

/// Where the wheel's spin axis may point (`wheel.axis`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum AxisBounds {
    /// Along the pitch axis y.
    #[default]
    Pitch,
    /// Along one fixed direction, other than the pitch axis.
    Fixed(SpinAxis),
    /// Tilted from the pitch axis by angles the solver chooses.
    Tilt {
        /// `a`, degrees, toward yaw (z).
        tilt_to_yaw: Range,
        /// `b`, degrees, toward roll (x).
        tilt_to_roll: Range,
    },
}

/// The largest tilt accepted, degrees: beyond it the axis is reversed,
/// which changes nothing (the motion depends on `h` only through products
/// of two of its components).
pub const MAX_TILT_DEGREES: f64 = 90.0;

/// Points per angle on which [`AxisBounds::largest_radius`] looks for the
/// best fit of a tilted wheel.
const FIT_SCAN: usize = 65;

impl AxisBounds {
    /// Whether the wheel spins about the pitch axis: the uncoupled model.
    pub fn is_pitch(&self) -> bool {
        *self == AxisBounds::Pitch
    }

    /// The largest wheel radius that fits in the box at some allowed axis
    /// (sampled on a grid of the tilt angles when they are free).
    pub fn largest_radius(&self, load: &Load) -> f64 {
        match *self {
            AxisBounds::Pitch => load.max_wheel_radius(),
            AxisBounds::Fixed(axis) => load.max_wheel_radius_about(axis.unit_vector()),
            AxisBounds::Tilt {
                tilt_to_yaw,
                tilt_to_roll,
            } => {
                let at = |range: Range, k: usize| {
                    range.lo + (range.hi - range.lo) * k as f64 / (FIT_SCAN - 1) as f64
                };
                let mut best = 0.0_f64;
                for i in 0..FIT_SCAN {
                    for j in 0..FIT_SCAN {
                        let axis = SpinAxis::Tilt {
                            tilt_to_yaw: at(tilt_to_yaw, i),
                            tilt_to_roll: at(tilt_to_roll, j),
                        };
                        best = best.max(load.max_wheel_radius_about(axis.unit_vector()));
                    }
                }
                best
            }
        }
    }
}

/// `wheel.axis`, [`AxisBounds::Pitch`] when absent. An axis that is the
/// pitch axis however it is written (`[0, 2, 0]`, tilts of zero) is
/// [`AxisBounds::Pitch`].
pub(super) fn read_axis(wheel: &Section) -> Result<AxisBounds, ProblemError> {
    let Some(field) = wheel.optional("axis") else {
        return Ok(AxisBounds::Pitch);
    };
    let expected = "\"pitch\", a direction [ex, ey, ez] or a table \
                    { tilt_to_yaw = [lo, hi], tilt_to_roll = [lo, hi] } (degrees)";
    let bounds = match field.value {
        Value::String(_) => field
            .one_of(&["pitch"], |name| name)
            .map(|_| AxisBounds::Pitch)?,
        Value::Array(_) => {
            let [ex, ey, ez] = field.elements("[ex, ey, ez]")?;
            let direction = [ex.number()?, ey.number()?, ez.number()?];
            let axis = SpinAxis::vector(direction).map_err(|_| {
                field.error(
                    "the zero vector has no direction; expected a direction [ex, ey, ez] in \
                     body axes (x forward, y starboard, z down), e.g. [0, 1, 0] for pitch",
                )
            })?;
            AxisBounds::Fixed(axis)
        }
        Value::Table(_) => {
            let tilt = Field {
                path: field.path.clone(),
                value: field.value,
            }
            .section(&["tilt_to_yaw", "tilt_to_roll"])?;
            let angle = |key: &str| match tilt.optional(key) {
                None => Ok(Range { lo: 0.0, hi: 0.0 }),
                Some(field) => {
                    let range = field.range()?;
                    if range.lo < -MAX_TILT_DEGREES || range.hi > MAX_TILT_DEGREES {
                        return Err(field.error(format!(
                            "[{}, {}] is out of range; expected degrees within \
                             [-{MAX_TILT_DEGREES}, {MAX_TILT_DEGREES}] (a larger tilt reverses \
                             the axis, which changes nothing)",
                            Shown(range.lo),
                            Shown(range.hi)
                        )));
                    }
                    Ok(range)
                }
            };
            if tilt.optional("tilt_to_yaw").is_none() && tilt.optional("tilt_to_roll").is_none() {
                return Err(
                    field.error("expected at least one of tilt_to_yaw, tilt_to_roll, found none")
                );
            }
            AxisBounds::Tilt {
                tilt_to_yaw: angle("tilt_to_yaw")?,
                tilt_to_roll: angle("tilt_to_roll")?,
            }
        }
        _ => return Err(field.wrong_type(expected)),
    };
    let pitch = [0.0, 1.0, 0.0];
    Ok(match bounds {
        AxisBounds::Fixed(axis) if axis.unit_vector().map(f64::abs) == pitch => AxisBounds::Pitch,
        AxisBounds::Tilt {
            tilt_to_yaw,
            tilt_to_roll,
        } if [tilt_to_yaw, tilt_to_roll]
            .iter()
            .all(|r| r.lo == 0.0 && r.hi == 0.0) =>
        {
            AxisBounds::Pitch
        }
        other => other,
    })
}

/// A wheel off the pitch axis must fit in the box: at its fixed axis the
/// whole radius range, at free tilts at least the smallest radius at some
/// allowed axis (larger ones are limited axis by axis as they are sized).
pub(super) fn check_radius(
    field: &Field,
    radius: Range,
    axis: &AxisBounds,
    load: &Load,
    units: Units,
) -> Result<(), ProblemError> {
    let unit = units.length();
    let largest = axis.largest_radius(load);
    match axis {
        AxisBounds::Pitch => Ok(()),
        AxisBounds::Fixed(spin_axis) if radius.hi > largest => {
            let e = spin_axis.unit_vector();
            Err(field.error(format!(
                "{} {unit} does not fit in the box: at most {} {unit} for a wheel spinning \
                 about wheel.axis = [{}, {}, {}]",
                Shown(radius.hi),
                Shown(largest),
                Shown(e[0]),
                Shown(e[1]),
                Shown(e[2]),
            )))
        }
        AxisBounds::Tilt { .. } if radius.lo > largest => Err(field.error(format!(
            "low end {} {unit} does not fit in the box at any axis wheel.axis allows: at most \
             {} {unit}",
            Shown(radius.lo),
            Shown(largest),
        ))),
        _ => Ok(()),
    }
}

/// `stability.coupled`, if given: `decay_rate`, `half_time` or `damping`.
pub(super) fn read_coupled(stability: &Section) -> Result<Option<ModeRequirements>, ProblemError> {
    let Some(field) = stability.optional("coupled") else {
        return Ok(None);
    };
    let path = field.path.clone();
    let others: Vec<&str> = MARGIN_KINDS
        .iter()
        .copied()
        .filter(|&k| k != "hurwitz")
        .collect();
    if matches!(&field.value, Value::Table(table) if table.is_empty()) {
        return Err(field.error(format!(
            "expected at least one of {}, found none",
            others.join(", ")
        )));
    }
    let requirements = read_margin(field)?;
    if requirements.get(Kind::Hurwitz).is_some() {
        return Err(field_error(
            format!("{path}.hurwitz"),
            format!(
                "not available for the coupled motion; expected {}. The Hurwitz margin \
                 η = Δ3/(a1a2a3) belongs to a quartic, and the coupled polynomial has degree 8: \
                 its normalised Hurwitz minors are neither mode's η, not even along the pitch \
                 axis, where it is the product of the two quartics",
                others.join(", ")
            ),
        ));
    }
    Ok(Some(requirements))
}

/// `stability.lateral` or `stability.longitudinal`: required unless
/// `stability.coupled` is given, and refused off the pitch axis.
pub(super) fn read_mode(
    stability: &Section,
    key: &str,
    axis: &AxisBounds,
    coupled: bool,
) -> Result<ModeRequirements, ProblemError> {
    let refused = |field: Field| {
        field.error(
            "applies only to a wheel about the pitch axis (wheel.axis = \"pitch\"): off it the \
             lateral and longitudinal motions are coupled; state the requirement in \
             stability.coupled = { decay_rate = …, half_time = …, damping = … }",
        )
    };
    match stability.optional(key) {
        Some(field) if !axis.is_pitch() => Err(refused(field)),
        Some(field) => read_margin(field),
        None if coupled => Ok(ModeRequirements { list: Vec::new() }),
        None if !axis.is_pitch() => {
            // The other mode's requirement, if stated, is the mistake to name.
            let other = if key == "lateral" {
                "longitudinal"
            } else {
                "lateral"
            };
            if let Some(field) = stability.optional(other) {
                return Err(refused(field));
            }
            Err(field_error(
                format!("{}.coupled", stability.path),
                "missing; a wheel off the pitch axis needs requirements on the coupled motion, \
                 e.g. coupled = { decay_rate = 0.0002 }",
            ))
        }
        None => Err(field_error(child_path(&stability.path, key), "missing")),
    }
}

/// `[drive]` sizes a pitch-axis wheel against the lateral and longitudinal
/// requirements; with any other axis, or coupled requirements, it is
/// refused.
pub(super) fn check_drive_axis(
    drive: &Field,
    axis: &AxisBounds,
    coupled: bool,
) -> Result<(), ProblemError> {
    if !axis.is_pitch() || coupled {
        return Err(drive.error(
            "sizes a wheel about the pitch axis against stability.lateral and \
             stability.longitudinal only; remove wheel.axis and stability.coupled to size a drive",
        ));
    }
    Ok(())
}
