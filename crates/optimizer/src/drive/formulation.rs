//! One geometric program of the drive sizing: the equations of
//! [`super::model`] bounded by the problem's limits, the stability window
//! as local monomials about the current rim, and a trust region around it.
//!
//! Every limit but the rim's bounds is tightened by the relative
//! [`DESIGN_MARGIN`], so that a design clarabel returns (feasible to
//! ~1e-10) meets the limits as they are, recomputed from its reported
//! numbers; the rim is clamped into its bounds instead.

use super::gp::{Monomial, Posynomial, Program, Variable};
use super::model::{DriveModel, Equations, Limit};
use super::window::{EndFit, LocalWindow};

/// Relative margin inside every limit (`ln` form), a hundred times
/// clarabel's tolerances (which are relative to the size of the program's
/// data, logarithms of up to ~30 here): it costs about as much in installed
/// weight, far below the accuracy any input has.
pub const DESIGN_MARGIN: f64 = 1e-8;
/// The lowest spin the program may choose, as a share of the tip-speed
/// spin at the largest radius: a rim that needs no spin at all gets this,
/// which keeps every logarithm finite.
pub const SPIN_FLOOR: f64 = 1e-6;

/// What a program minimises.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Goal {
    /// The installed mass, with spin-up within `budget` (at most
    /// `max_spin_up_time`).
    InstalledMass {
        /// Longest spin-up allowed, s.
        budget: f64,
    },
    /// The spin-up time, `max_spin_up_time` left out: the front's short end.
    SpinUpTime,
    /// The factor `s` by which every relaxable limit
    /// ([`Limit::relaxable`]) must be scaled for a design to exist (phase
    /// 1): `s ≤ 1` is feasible.
    Feasibility,
}

/// A constraint's tag: a limit of the problem or the trust region.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tag {
    /// A limit of the problem.
    Limit(Limit),
    /// The trust region.
    Trust,
}

/// The program and the handles to read its answer.
pub(crate) struct Formulation {
    pub program: Program<Tag>,
    pub equations: Equations,
    /// The scale factor of [`Goal::Feasibility`].
    pub elastic: Option<Variable>,
}

/// The program for `goal` with the window linearised at `fit` and the rim
/// kept within `e^±trust` of it.
pub(crate) fn formulate(
    model: &DriveModel,
    goal: Goal,
    fit: &LocalWindow,
    trust: f64,
) -> Formulation {
    let mut program = Program::new();
    let eq = model.equations(&mut program);
    let elastic = (goal == Goal::Feasibility).then(|| program.variable(1.0));
    let bounds = &model.problem.wheel;
    let spec = model.spec;
    let m = model.total_mass();
    let margin = (-DESIGN_MARGIN).exp();
    // A limit `lhs ≤ bound`, tightened, scaled by s in phase 1.
    let limit = |program: &mut Program<Tag>, tag: Limit, lhs: Posynomial, bound: f64| {
        let rhs = Monomial::constant(bound * margin);
        let rhs = match elastic {
            Some(s) if tag.relaxable() => rhs * s,
            _ => rhs,
        };
        program.constrain(Tag::Limit(tag), lhs, rhs);
    };

    // The rim's bounds as they are: a design margin would make a fixed
    // range (`lo = hi`) infeasible, and the rim is clamped into them after
    // each solve instead ([`DriveModel::clamped_rim`]).
    let range = |program: &mut Program<Tag>, (lo_tag, hi_tag), x: Monomial, lo: f64, hi: f64| {
        program.constrain(Tag::Limit(hi_tag), x.clone(), Monomial::constant(hi));
        if lo > 0.0 {
            program.constrain(Tag::Limit(lo_tag), Monomial::constant(lo), x);
        }
    };
    let fractions = bounds.weight_fraction;
    range(
        &mut program,
        (Limit::MinFraction, Limit::MaxFraction),
        eq.m1.into(),
        fractions.lo * m,
        fractions.hi * m,
    );
    range(
        &mut program,
        (Limit::MinRadius, Limit::MaxRadius),
        eq.r.into(),
        bounds.radius.lo,
        bounds.radius.hi,
    );
    limit(
        &mut program,
        Limit::MaxTipSpeed,
        eq.tip_speed.clone().into(),
        bounds.max_tip_speed,
    );
    limit(
        &mut program,
        Limit::RimStress,
        eq.rim_stress.clone().into(),
        spec.rim_allowable_stress,
    );
    limit(
        &mut program,
        Limit::MotorPower,
        eq.power.clone().into(),
        spec.motor_max_power,
    );
    limit(
        &mut program,
        Limit::BoxWidth,
        eq.thickness.clone().into(),
        model.problem.system.load.width,
    );
    if let Some(bound) = spec.max_bearing_moment {
        limit(
            &mut program,
            Limit::BearingMoment,
            eq.bearing_moment.clone().into(),
            bound,
        );
    }
    match goal {
        Goal::InstalledMass { budget } => {
            let tag = if budget < spec.max_spin_up_time {
                Limit::SpinUpTime
            } else {
                Limit::MaxSpinUpTime
            };
            let budget = budget.min(spec.max_spin_up_time);
            limit(&mut program, tag, eq.spin_up_time.clone().into(), budget);
        }
        Goal::Feasibility => limit(
            &mut program,
            Limit::MaxSpinUpTime,
            eq.spin_up_time.clone().into(),
            spec.max_spin_up_time,
        ),
        Goal::SpinUpTime => {}
    }

    // The stability window is never relaxed.
    let local = |end: &EndFit| {
        Monomial::constant(end.value)
            * (eq.m1 * (1.0 / (fit.fraction * m))).powf(end.fraction_exponent)
            * (eq.r * (1.0 / fit.radius)).powf(end.radius_exponent)
    };
    let floor = SPIN_FLOOR * model.spin_scale();
    let lowest = if fit.lo.value > floor {
        local(&fit.lo)
    } else {
        Monomial::constant(floor)
    };
    program.constrain(
        Tag::Limit(Limit::StabilityMinSpin),
        lowest * margin.recip(),
        eq.omega,
    );
    if let Some(hi) = &fit.hi {
        program.constrain(
            Tag::Limit(Limit::StabilityMaxSpin),
            eq.omega,
            local(hi) * margin,
        );
    }

    // The trust region, in ln m1 and ln r.
    let (centre_m1, centre_r) = (fit.fraction * m, fit.radius);
    let wide = trust.exp();
    program.constrain(Tag::Trust, eq.m1, Monomial::constant(centre_m1 * wide));
    program.constrain(Tag::Trust, Monomial::constant(centre_m1 / wide), eq.m1);
    program.constrain(Tag::Trust, eq.r, Monomial::constant(centre_r * wide));
    program.constrain(Tag::Trust, Monomial::constant(centre_r / wide), eq.r);

    let objective: Posynomial = match (goal, elastic) {
        (_, Some(s)) => s.into(),
        (Goal::SpinUpTime, None) => eq.spin_up_time.clone().into(),
        (_, None) => eq.installed_mass(),
    };
    program.minimize(objective);
    Formulation {
        program,
        equations: eq,
        elastic,
    }
}
