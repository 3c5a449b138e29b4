//! How a front point sits among its constraints, and what relaxing them
//! is worth: the slack of each inactive constraint, the front's local
//! slope `dE/dW1`, and the multiplier of each active constraint (the fall
//! of the least spin energy per unit relaxation), each measured by solving
//! again with the constraint moved a little ([`design_at_weight`]), not
//! read off the solver's internals.
//!
//! Differences are central where both sides can be solved, one-sided
//! otherwise (the lightest point cannot get lighter, a radius at the box's
//! limit cannot grow); [`Derivative::difference`] says which. The step is
//! [`RELATIVE_STEP`] of the quantity moved.

use model::Mode;

use crate::problem::Problem;
use crate::requirement::{Kind, Requirement};
use crate::solver::{Active, FrontPoint, SolveError, SolveSettings, design_at_weight};

/// The step of every difference, relative to the quantity moved: the
/// solver's energies are good to about 1e-10 relative, so a step of 1e-4
/// keeps rounding below 1e-6 of the derivative, and the truncation of a
/// central difference is of order 1e-8.
pub const RELATIVE_STEP: f64 = 1e-4;

/// How a derivative was taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Difference {
    /// `(f(x + h) − f(x − h)) / 2h`.
    Central,
    /// `(f(x + h) − f(x)) / h`: the other side cannot be solved.
    Forward,
    /// `(f(x) − f(x − h)) / h`.
    Backward,
}

impl Difference {
    /// `"central"`, `"forward"` or `"backward"`.
    pub fn name(self) -> &'static str {
        match self {
            Difference::Central => "central",
            Difference::Forward => "forward",
            Difference::Backward => "backward",
        }
    }
}

/// A derivative measured by solving again.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derivative {
    /// The value.
    pub value: f64,
    /// The step `h`, in the unit of the quantity moved.
    pub step: f64,
    /// Which difference.
    pub difference: Difference,
}

/// The derivative at `x` of `f`, which is `None` where it cannot be
/// evaluated, with step `h`; `f(x)` is `at_x`. `None` when neither side
/// can be evaluated.
fn derivative(
    x: f64,
    h: f64,
    at_x: f64,
    f: &dyn Fn(f64) -> Result<Option<f64>, SolveError>,
) -> Result<Option<Derivative>, SolveError> {
    let (up, down) = (f(x + h)?, f(x - h)?);
    let made = |value, difference| {
        Some(Derivative {
            value,
            step: h,
            difference,
        })
    };
    Ok(match (up, down) {
        (Some(up), Some(down)) => made((up - down) / (2.0 * h), Difference::Central),
        (Some(up), None) => made((up - at_x) / h, Difference::Forward),
        (None, Some(down)) => made((at_x - down) / h, Difference::Backward),
        (None, None) => None,
    })
}

/// The least spin energy of `problem` at wheel weight fraction `w`, `None`
/// when no design meets its requirements there or `w` is outside its
/// bounds.
fn energy_at(problem: &Problem, fraction: f64) -> Result<Option<f64>, SolveError> {
    let bounds = &problem.wheel.weight_fraction;
    if !(bounds.lo..=bounds.hi).contains(&fraction) {
        return Ok(None);
    }
    let settings = SolveSettings::for_problem(problem);
    Ok(design_at_weight(problem, &settings, fraction)?.map(|point| point.spin_energy))
}

/// `dE/dW1` at the front's design of wheel fraction `fraction` and
/// energy `energy`, in energy per unit weight, by solving at `W1 (1 ± h)`.
pub fn energy_slope(
    problem: &Problem,
    fraction: f64,
    energy: f64,
) -> Result<Option<Derivative>, SolveError> {
    let w = fraction;
    let weight = problem.system.load.weight;
    let slope = derivative(w, w * RELATIVE_STEP, energy, &|w| energy_at(problem, w))?;
    // Per unit of wheel weight W1 = w W, not of fraction.
    Ok(slope.map(|d| Derivative {
        value: d.value / weight,
        step: d.step * weight,
        difference: d.difference,
    }))
}

/// `dE/dW1` along a front from its points alone, lightest first: the
/// slope at each point of the parabola through it and its two neighbours,
/// the secant to the neighbour at either end; `None` for a front of one
/// point. Cheap, and exact for a front that is locally quadratic; where
/// the active constraints change between neighbours it blends the two
/// sides, which [`energy_slope`] does not.
pub fn front_slopes(points: &[FrontPoint]) -> Vec<Option<f64>> {
    let pairs: Vec<(f64, f64)> = points
        .iter()
        .map(|p| (p.wheel_weight, p.spin_energy))
        .collect();
    front_slopes_of(&pairs)
}

/// [`front_slopes`] of `(W1, E)` pairs, lightest first.
pub fn front_slopes_of(points: &[(f64, f64)]) -> Vec<Option<f64>> {
    let at = |k: usize| points[k];
    let n = points.len();
    (0..n)
        .map(|k| {
            if n < 2 {
                return None;
            }
            if k == 0 || k + 1 == n {
                let (a, b) = if k == 0 { (0, 1) } else { (n - 2, n - 1) };
                let ((x0, y0), (x1, y1)) = (at(a), at(b));
                return Some((y1 - y0) / (x1 - x0));
            }
            let ((x0, y0), (x1, y1), (x2, y2)) = (at(k - 1), at(k), at(k + 1));
            Some(
                y0 * (x1 - x2) / ((x0 - x1) * (x0 - x2))
                    + y1 * (2.0 * x1 - x0 - x2) / ((x1 - x0) * (x1 - x2))
                    + y2 * (x1 - x0) / ((x2 - x0) * (x2 - x1)),
            )
        })
        .collect()
}

/// Every constraint a front point can have active, by its name in files.
pub const CONSTRAINTS: [Active; 10] = [
    Active::LateralMargin,
    Active::LongitudinalMargin,
    Active::CoupledMargin,
    Active::TiltToYawLimit,
    Active::TiltToRollLimit,
    Active::MaxRadius,
    Active::MinRadius,
    Active::MaxTipSpeed,
    Active::MinFraction,
    Active::MaxFraction,
];

/// The constraint named `name` (`"max_radius"`, …), as `front.json`'s
/// `active` lists it.
pub fn constraint_named(name: &str) -> Option<Active> {
    CONSTRAINTS.into_iter().find(|c| c.name() == name)
}

/// How far a point is from a constraint it does not touch, in the unit of
/// the constrained quantity: positive when it is kept.
#[derive(Debug, Clone, PartialEq)]
pub struct Slack {
    /// A limit's name (`"max_radius"`, …), or `<mode>_<kind>` for a
    /// requirement (`"lateral_hurwitz"`).
    pub name: String,
    /// The distance: `bound − value` for an upper bound, `value − bound`
    /// for a lower one; for a requirement, the sampled worst case beyond
    /// its bound, in the requirement's terms.
    pub value: f64,
}

/// The slack of every constraint not in `active`: each limit of the
/// `[wheel]` section, and each requirement of a mode whose margin is not
/// active (a requirement's slack is sampled, an upper bound of the true
/// slack).
pub fn slacks(
    problem: &Problem,
    wheel: &model::Wheel,
    reports: &[&crate::ModeReport],
    active: &[Active],
) -> Vec<Slack> {
    let bounds = &problem.wheel;
    let mut out = Vec::new();
    let mut limit = |constraint: Active, value: f64| {
        if !active.contains(&constraint) {
            out.push(Slack {
                name: constraint.name().to_owned(),
                value,
            });
        }
    };
    limit(Active::MaxRadius, bounds.radius.hi - wheel.radius);
    limit(Active::MinRadius, wheel.radius - bounds.radius.lo);
    limit(
        Active::MaxTipSpeed,
        bounds.max_tip_speed - wheel.tip_speed(),
    );
    limit(
        Active::MaxFraction,
        bounds.weight_fraction.hi - wheel.fraction,
    );
    limit(
        Active::MinFraction,
        wheel.fraction - bounds.weight_fraction.lo,
    );
    for report in reports {
        if active.contains(&margin_constraint(report.mode)) {
            continue;
        }
        for check in &report.checks {
            let required = check.requirement;
            out.push(Slack {
                name: requirement_name(report.mode, required.kind),
                value: beyond(&required, report.worst(required.kind).value),
            });
        }
    }
    out
}

/// `<mode>_<kind>`, e.g. `lateral_damping`.
pub fn requirement_name(mode: Mode, kind: Kind) -> String {
    format!("{}_{}", mode.name(), kind.name())
}

/// How far `value` is beyond the requirement's bound, on its good side.
fn beyond(requirement: &Requirement, value: f64) -> f64 {
    if requirement.kind.larger_is_better() {
        value - requirement.value
    } else {
        requirement.value - value
    }
}

/// The constraint that a mode's requirements form.
pub fn margin_constraint(mode: Mode) -> Active {
    match mode {
        Mode::Lateral => Active::LateralMargin,
        Mode::Longitudinal => Active::LongitudinalMargin,
    }
}

/// What relaxing one active constraint is worth.
#[derive(Debug, Clone, PartialEq)]
pub struct Multiplier {
    /// The limit's name, or `<mode>_<kind>` for a requirement.
    pub name: String,
    /// The fall of the least spin energy per unit relaxation of the bound
    /// (energy per unit of the bound's quantity), or why there is none.
    pub value: Result<Derivative, &'static str>,
}

/// A limit of the `[wheel]` section as a bound to move.
struct Limit {
    value: f64,
    allowed: (f64, f64),
    relax_up: bool,
    set: fn(&mut Problem, f64),
}

/// The multiplier of every constraint in `active` at the design of weight
/// fraction `fraction` (energy `energy`): the bound moved by
/// [`RELATIVE_STEP`] of itself both ways and the design at that weight
/// solved again. For a mode's margin, one multiplier per requirement on
/// the mode.
pub fn multipliers(
    problem: &Problem,
    fraction: f64,
    energy: f64,
    active: &[Active],
) -> Result<Vec<Multiplier>, SolveError> {
    let mut out = Vec::new();
    let box_radius = problem.system.load.max_wheel_radius();
    for &constraint in active {
        let bounds = problem.wheel;
        // A limit: its value, the interval it may move in, whether
        // relaxing raises it, and how to set it.
        let limit = |value, allowed, relax_up, set: fn(&mut Problem, f64)| Limit {
            value,
            allowed,
            relax_up,
            set,
        };
        let limit = match constraint {
            Active::MaxRadius => limit(
                bounds.radius.hi,
                (bounds.radius.lo, box_radius),
                true,
                |p, x| p.wheel.radius.hi = x,
            ),
            Active::MinRadius => limit(bounds.radius.lo, (0.0, bounds.radius.hi), false, |p, x| {
                p.wheel.radius.lo = x
            }),
            Active::MaxTipSpeed => {
                limit(bounds.max_tip_speed, (0.0, f64::INFINITY), true, |p, x| {
                    p.wheel.max_tip_speed = x
                })
            }
            Active::MaxFraction | Active::MinFraction => {
                let slope = weight_bound_multiplier(problem, constraint, fraction, energy)?;
                out.push(Multiplier {
                    name: constraint.name().to_owned(),
                    value: slope,
                });
                continue;
            }
            Active::CoupledMargin | Active::TiltToYawLimit | Active::TiltToRollLimit => {
                out.push(Multiplier {
                    name: constraint.name().to_owned(),
                    value: Err("not measured for a design of the coupled sizing"),
                });
                continue;
            }
            Active::LateralMargin | Active::LongitudinalMargin => {
                let mode = if constraint == Active::LateralMargin {
                    Mode::Lateral
                } else {
                    Mode::Longitudinal
                };
                for (k, requirement) in problem.stability.of(mode).list.iter().enumerate() {
                    let set = move |p: &mut Problem, x: f64| {
                        let list = match mode {
                            Mode::Lateral => &mut p.stability.lateral.list,
                            Mode::Longitudinal => &mut p.stability.longitudinal.list,
                        };
                        list[k].value = x;
                    };
                    let allowed = match requirement.kind {
                        Kind::Hurwitz | Kind::Damping => (0.0, 1.0),
                        Kind::DecayRate | Kind::HalfTime => (0.0, f64::INFINITY),
                    };
                    out.push(Multiplier {
                        name: requirement_name(mode, requirement.kind),
                        value: bound_multiplier(
                            problem,
                            fraction,
                            energy,
                            requirement.value,
                            allowed,
                            !requirement.kind.larger_is_better(),
                            &set,
                        )?,
                    });
                }
                continue;
            }
        };
        out.push(Multiplier {
            name: constraint.name().to_owned(),
            value: bound_multiplier(
                problem,
                fraction,
                energy,
                limit.value,
                limit.allowed,
                limit.relax_up,
                &limit.set,
            )?,
        });
    }
    Ok(out)
}

/// The fall of energy per unit relaxation of a bound at value `bound`,
/// which may move within the open interval `allowed`; relaxing raises it
/// when `relax_up`. The design stays at weight fraction `fraction`.
fn bound_multiplier(
    problem: &Problem,
    fraction: f64,
    energy: f64,
    bound: f64,
    allowed: (f64, f64),
    relax_up: bool,
    set: &dyn Fn(&mut Problem, f64),
) -> Result<Result<Derivative, &'static str>, SolveError> {
    if bound == 0.0 {
        return Ok(Err(
            "a bound of 0 has no relative step; it is plain stability or no limit",
        ));
    }
    let h = bound.abs() * RELATIVE_STEP;
    let solve_at = |x: f64| -> Result<Option<f64>, SolveError> {
        if !(x > allowed.0 && x <= allowed.1) {
            return Ok(None);
        }
        let mut moved = problem.clone();
        set(&mut moved, x);
        energy_at(&moved, fraction)
    };
    let Some(d) = derivative(bound, h, energy, &solve_at)? else {
        return Ok(Err("the bound can be moved neither way"));
    };
    if relax_up && d.difference == Difference::Backward {
        return Ok(Err(
            "the bound cannot be relaxed (the box or the range ends there)",
        ));
    }
    if !relax_up && d.difference == Difference::Forward {
        return Ok(Err("the bound cannot be relaxed (the range ends there)"));
    }
    // Energy falls as an upper bound rises: −dE/dbound; the other way for
    // a lower bound.
    Ok(Ok(Derivative {
        value: if relax_up { -d.value } else { d.value },
        ..d
    }))
}

/// The multiplier of the weight bound a design sits on: relaxing it lets
/// the design's own weight move, so it is `∓dE/dw` there, per unit of
/// wheel fraction, taken on the side the relaxation opens.
fn weight_bound_multiplier(
    problem: &Problem,
    constraint: Active,
    fraction: f64,
    energy: f64,
) -> Result<Result<Derivative, &'static str>, SolveError> {
    let up = constraint == Active::MaxFraction;
    let h = fraction.abs().max(f64::MIN_POSITIVE) * RELATIVE_STEP;
    let moved = if up { fraction + h } else { fraction - h };
    if !(0.0..1.0).contains(&moved) {
        return Ok(Err("the wheel fraction cannot move past 0 or 1"));
    }
    let mut relaxed = problem.clone();
    if up {
        relaxed.wheel.weight_fraction.hi = moved;
    } else {
        relaxed.wheel.weight_fraction.lo = moved;
    }
    Ok(match energy_at(&relaxed, moved)? {
        Some(at) => Ok(Derivative {
            value: (energy - at) / h,
            step: h,
            difference: if up {
                Difference::Forward
            } else {
                Difference::Backward
            },
        }),
        None => Err("no design meets the requirements past the bound"),
    })
}
