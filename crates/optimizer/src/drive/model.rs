//! The installed drive's equations, written once as monomials of the rim
//! mass `m1`, the radius `r`, the spin `ω` and the motor torque `τ`: the
//! geometric program constrains them and a design's numbers are their
//! values.
//!
//! With `I = kp·m1·r²` (`kp` = ½ for a disk, 1 for a ring), `H = I·ω` and
//! `E = ½·I·ω²`:
//! * rim stress `σ = k·ρ·ω²r²`, `k = (3+ν)/8` at a disk's centre, 1 in a thin ring;
//! * spin-up at constant torque takes `t = I·ω/τ` and ends at power `P = τ·ω`;
//! * motor mass `τ/motor_torque_density`; storage mass
//!   `E/(storage_specific_energy·drive_efficiency)`, none when the aircraft
//!   supplies the power; housing mass `housing_fraction·m1`;
//! * bearing moment `M = H·max_body_rate`;
//! * thickness: a disk's `m1/(ρπr²)`, or the side of a ring's square
//!   section, `sqrt(m1/(2πρr))`.

use model::{Wheel, WheelShape};

use super::gp::{Monomial, Posynomial, Program, Variable};
use super::spec::{DriveSpec, Supply};
use crate::problem::Problem;

/// A constraint of the drive sizing, as files and messages name it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Limit {
    /// `w ≥ w_lo`.
    MinFraction,
    /// `w ≤ w_hi`.
    MaxFraction,
    /// `r ≥ r_lo`.
    MinRadius,
    /// `r ≤ r_hi`.
    MaxRadius,
    /// `ω·r ≤ max_tip_speed`.
    MaxTipSpeed,
    /// `σ ≤ rim_allowable_stress`.
    RimStress,
    /// `t ≤ max_spin_up_time`.
    MaxSpinUpTime,
    /// `t ≤ ε`, the front's ε-constraint, below `max_spin_up_time`.
    SpinUpTime,
    /// `τ·ω ≤ motor_max_power`.
    MotorPower,
    /// `H·max_body_rate ≤ max_bearing_moment`.
    BearingMoment,
    /// The rim's thickness fits in the box's width.
    BoxWidth,
    /// `ω` at least the stability window's lower end.
    StabilityMinSpin,
    /// `ω` at most the stability window's upper end.
    StabilityMaxSpin,
}

impl Limit {
    /// The name written to files (`"motor_max_power"`, …).
    pub fn name(self) -> &'static str {
        match self {
            Limit::MinFraction => "min_fraction",
            Limit::MaxFraction => "max_fraction",
            Limit::MinRadius => "min_radius",
            Limit::MaxRadius => "max_radius",
            Limit::MaxTipSpeed => "max_tip_speed",
            Limit::RimStress => "rim_stress",
            Limit::MaxSpinUpTime => "max_spin_up_time",
            Limit::SpinUpTime => "spin_up_time",
            Limit::MotorPower => "motor_max_power",
            Limit::BearingMoment => "max_bearing_moment",
            Limit::BoxWidth => "box_width",
            Limit::StabilityMinSpin => "stability_min_spin",
            Limit::StabilityMaxSpin => "stability_max_spin",
        }
    }

    /// Whether phase 1 may scale it: the drive's limits and the rim's
    /// speed, but not the rim's bounds, outside which the rim is no longer
    /// the problem's (a weight fraction near 1 has no box left), nor
    /// stability.
    pub fn relaxable(self) -> bool {
        match self {
            Limit::MaxTipSpeed
            | Limit::RimStress
            | Limit::MaxSpinUpTime
            | Limit::SpinUpTime
            | Limit::MotorPower
            | Limit::BearingMoment
            | Limit::BoxWidth => true,
            Limit::MinFraction
            | Limit::MaxFraction
            | Limit::MinRadius
            | Limit::MaxRadius
            | Limit::StabilityMinSpin
            | Limit::StabilityMaxSpin => false,
        }
    }

    /// The problem-file key that sets it.
    pub fn key(self) -> &'static str {
        match self {
            Limit::MinFraction | Limit::MaxFraction => "wheel.weight_fraction",
            Limit::MinRadius | Limit::MaxRadius => "wheel.radius",
            Limit::MaxTipSpeed => "wheel.max_tip_speed",
            Limit::RimStress => "drive.rim_allowable_stress",
            Limit::MaxSpinUpTime | Limit::SpinUpTime => "drive.max_spin_up_time",
            Limit::MotorPower => "drive.motor_max_power",
            Limit::BearingMoment => "drive.max_bearing_moment",
            Limit::BoxWidth => "load.width",
            Limit::StabilityMinSpin | Limit::StabilityMaxSpin => "stability",
        }
    }
}

/// The problem and its drive, with what follows from them.
#[derive(Debug, Clone, Copy)]
pub struct DriveModel<'a> {
    /// The sizing problem.
    pub problem: &'a Problem,
    /// Its `[drive]`.
    pub spec: &'a DriveSpec,
}

/// The drive's quantities as monomials of its four variables.
#[derive(Debug, Clone)]
pub(crate) struct Equations {
    pub m1: Variable,
    pub r: Variable,
    pub omega: Variable,
    pub tau: Variable,
    pub rim_mass: Monomial,
    pub angular_momentum: Monomial,
    pub spin_energy: Monomial,
    pub spin_up_time: Monomial,
    pub power: Monomial,
    pub rim_stress: Monomial,
    pub tip_speed: Monomial,
    pub bearing_moment: Monomial,
    pub thickness: Monomial,
    pub motor_mass: Monomial,
    /// `None` when the aircraft supplies the power.
    pub storage_mass: Option<Monomial>,
    /// `None` for `housing_fraction = 0`.
    pub housing_mass: Option<Monomial>,
}

impl Equations {
    /// The installed mass: rim, motor, storage and housing.
    pub fn installed_mass(&self) -> Posynomial {
        [&self.storage_mass, &self.housing_mass]
            .into_iter()
            .flatten()
            .fold(self.rim_mass.clone() + self.motor_mass.clone(), |sum, m| {
                sum + m.clone()
            })
    }
}

impl DriveModel<'_> {
    /// Total slung mass `m = W/g`.
    pub fn total_mass(&self) -> f64 {
        self.problem.system.total_mass()
    }

    /// The largest spin the tip-speed limit allows at the largest radius:
    /// the spin's scale.
    pub(crate) fn spin_scale(&self) -> f64 {
        self.problem.wheel.max_tip_speed / self.problem.wheel.radius.hi
    }

    /// The equations, with their four variables created in `program`
    /// (typical sizes from the problem's bounds).
    pub(crate) fn equations<T: Copy>(&self, program: &mut Program<T>) -> Equations {
        let bounds = &self.problem.wheel;
        let spec = self.spec;
        let m1 = program.variable(bounds.weight_fraction.hi * self.total_mass());
        let r = program.variable(bounds.radius.hi);
        let omega = program.variable(self.spin_scale());
        let tau = program.variable(spec.motor_max_power / self.spin_scale());
        let shape = bounds.shape;
        let inertia = m1 * r.pow(2.0) * shape.polar_factor();
        let angular_momentum = inertia.clone() * omega;
        let thickness = match shape {
            WheelShape::Disk => m1 / (r.pow(2.0) * (spec.rim_density * std::f64::consts::PI)),
            WheelShape::Ring => {
                (m1 / (r * (2.0 * std::f64::consts::PI * spec.rim_density))).powf(0.5)
            }
        };
        let spin_energy = inertia.clone() * omega.pow(2.0) * 0.5;
        Equations {
            m1,
            r,
            omega,
            tau,
            rim_mass: m1.into(),
            spin_up_time: angular_momentum.clone() / tau,
            power: tau * omega,
            rim_stress: omega.pow(2.0)
                * r.pow(2.0)
                * (spec.stress_factor(shape) * spec.rim_density),
            tip_speed: omega * r,
            bearing_moment: angular_momentum.clone() * spec.max_body_rate,
            thickness,
            motor_mass: tau * (1.0 / spec.motor_torque_density),
            storage_mass: match spec.supply {
                Supply::Storage {
                    specific_energy,
                    efficiency,
                } => Some(spin_energy.clone() * (1.0 / (specific_energy * efficiency))),
                Supply::Aircraft => None,
            },
            housing_mass: (spec.housing_fraction > 0.0).then(|| m1 * spec.housing_fraction),
            angular_momentum,
            spin_energy,
        }
    }

    /// `(m1, r)` clamped into the rim's bounds: a solver's answer may lie
    /// a rounding error outside them.
    pub fn clamped_rim(&self, rim_mass: f64, radius: f64) -> (f64, f64) {
        let (w, r) = (
            self.problem.wheel.weight_fraction,
            self.problem.wheel.radius,
        );
        let m = self.total_mass();
        (rim_mass.clamp(w.lo * m, w.hi * m), radius.clamp(r.lo, r.hi))
    }

    /// A design's numbers: the rim of mass `rim_mass`, radius `radius`
    /// and spin `spin`, driven by a motor of torque `torque`.
    pub fn design(&self, rim_mass: f64, radius: f64, spin: f64, torque: f64) -> DriveDesign {
        let mut scratch = Program::<()>::new();
        let eq = self.equations(&mut scratch);
        let at = |v: Variable| {
            if v == eq.m1 {
                rim_mass
            } else if v == eq.r {
                radius
            } else if v == eq.omega {
                spin
            } else {
                torque
            }
        };
        let value = |m: &Monomial| m.value(&at);
        let g = self.problem.system.units.gravity();
        let zero_or = |m: &Option<Monomial>| m.as_ref().map_or(0.0, value);
        DriveDesign {
            wheel: Wheel {
                shape: self.problem.wheel.shape,
                fraction: rim_mass / self.total_mass(),
                radius,
                spin,
            },
            rim_weight: rim_mass * g,
            motor_weight: value(&eq.motor_mass) * g,
            storage_weight: zero_or(&eq.storage_mass) * g,
            housing_weight: zero_or(&eq.housing_mass) * g,
            torque,
            power: value(&eq.power),
            spin_up_time: value(&eq.spin_up_time),
            rim_stress: value(&eq.rim_stress),
            bearing_moment: value(&eq.bearing_moment),
            thickness: value(&eq.thickness),
            angular_momentum: value(&eq.angular_momentum),
            spin_energy: value(&eq.spin_energy),
        }
    }

    /// How far `design` is inside each limit, as `ln(bound/value)`
    /// (negative: violated), with `window` the stability window at its rim
    /// and `budget` the front's spin-up budget. Limits with nothing to
    /// compare (a zero lower bound, no bearing limit, no upper window end)
    /// are left out.
    pub fn slacks(
        &self,
        design: &DriveDesign,
        window: Option<(f64, f64)>,
        budget: f64,
    ) -> Vec<(Limit, f64)> {
        let bounds = &self.problem.wheel;
        let spec = self.spec;
        let wheel = &design.wheel;
        let at_most = |value: f64, bound: f64| (bound / value).ln();
        let mut slacks = vec![
            (
                Limit::MaxFraction,
                at_most(wheel.fraction, bounds.weight_fraction.hi),
            ),
            (Limit::MinRadius, at_most(bounds.radius.lo, wheel.radius)),
            (Limit::MaxRadius, at_most(wheel.radius, bounds.radius.hi)),
            (
                Limit::MaxTipSpeed,
                at_most(wheel.tip_speed(), bounds.max_tip_speed),
            ),
            (
                Limit::RimStress,
                at_most(design.rim_stress, spec.rim_allowable_stress),
            ),
            (
                Limit::MaxSpinUpTime,
                at_most(design.spin_up_time, spec.max_spin_up_time),
            ),
            (
                Limit::MotorPower,
                at_most(design.power, spec.motor_max_power),
            ),
            (
                Limit::BoxWidth,
                at_most(design.thickness, self.problem.system.load.width),
            ),
        ];
        if bounds.weight_fraction.lo > 0.0 {
            slacks.push((
                Limit::MinFraction,
                at_most(bounds.weight_fraction.lo, wheel.fraction),
            ));
        }
        if budget < spec.max_spin_up_time {
            slacks.push((Limit::SpinUpTime, at_most(design.spin_up_time, budget)));
        }
        if let Some(bound) = spec.max_bearing_moment {
            slacks.push((Limit::BearingMoment, at_most(design.bearing_moment, bound)));
        }
        match window {
            Some((lo, hi)) => {
                if lo > 0.0 {
                    slacks.push((Limit::StabilityMinSpin, at_most(lo, wheel.spin)));
                }
                if hi.is_finite() {
                    slacks.push((Limit::StabilityMaxSpin, at_most(wheel.spin, hi)));
                }
            }
            None => slacks.push((Limit::StabilityMinSpin, f64::NEG_INFINITY)),
        }
        slacks
    }
}

/// One installed design, in the problem's units; weights are masses
/// times `g`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveDesign {
    /// The rim.
    pub wheel: Wheel,
    /// Rim weight `W1 = m1·g`.
    pub rim_weight: f64,
    /// Motor weight.
    pub motor_weight: f64,
    /// Energy-store weight (0 with `supply = "aircraft"`).
    pub storage_weight: f64,
    /// Housing weight.
    pub housing_weight: f64,
    /// Motor torque `τ`.
    pub torque: f64,
    /// Power at the end of spin-up, `τ·ω`.
    pub power: f64,
    /// Spin-up time from rest at constant torque, `I·ω/τ`, s.
    pub spin_up_time: f64,
    /// Peak rim stress.
    pub rim_stress: f64,
    /// Bearing moment `H·max_body_rate`.
    pub bearing_moment: f64,
    /// Disk thickness or the side of a ring's square section.
    pub thickness: f64,
    /// `H = I·ω`.
    pub angular_momentum: f64,
    /// `E = ½·I·ω²`.
    pub spin_energy: f64,
}

impl DriveDesign {
    /// Rim, motor, storage and housing together.
    pub fn total_weight(&self) -> f64 {
        self.rim_weight + self.motor_weight + self.storage_weight + self.housing_weight
    }
}
