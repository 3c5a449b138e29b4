//! A design of the coupled sizing turned into a front point: the worst
//! decay rate and damping ratio of all eight roots over the envelope, with
//! where they occur, and the verdict on every coupled requirement.
//!
//! **Along the pitch axis** the coupled polynomial is the product of
//! Eqs. (3) and (4), its roots theirs, so a requirement on every root is
//! proven by proving it of both quartics over the continuous envelope
//! ([`crate::proof`]).
//!
//! **Off it** the requirement is *sampled*: met at every point of a grid
//! three times denser along each axis than the sizing's, the lowest local
//! minima of each margin refined locally (the lowest grid point alone
//! missed a valley at an interior D/W on the longest cable). No proof is
//! attempted there: the degree-8 polynomial's Hurwitz minors are some
//! `10⁻²⁴` of their terms (see [`stability::affine_family`]), and its
//! roots cannot be enclosed one by one over boxes of any affordable size,
//! because the longitudinal and lateral pendulum modes (both near
//! `√(g/l)`) stay within `10⁻³`–`10⁻²` of each other over the whole
//! envelope, and meet at isolated points.

use model::coupled::{CoupledMass, SpinAxis, coupled_polynomial};
use model::{FlightCondition, Mode, Wheel};
use stability::affine_family::RootRegion;

use crate::envelope::{self, EnvelopePoint};
use crate::proof::Outcome;
use crate::requirement::{Kind, Requirement};
use crate::solver::{
    Active, CoupledCheck, CoupledReport, CoupledVerdict, FrontPoint, ModeReport, PROOF_METHOD,
    Proof, RequirementCheck, SAMPLED_METHOD, Sampled, Verdict, active_limits, mode_reports,
};

use super::sizing::{CoupledSizing, Design};

/// How much denser along each axis than the sizing's grid the grid of a
/// sampled verdict is.
const CERTIFY_FACTOR: usize = 3;

/// How close to its bound a worst case must be to count as active,
/// relatively, plus [`ACTIVE_ABSOLUTE`].
const ACTIVE_TOLERANCE: f64 = 1e-5;

/// The absolute part of the active tolerance: ten times the absolute part
/// of the design margin (10⁻⁹ in the load's units, about 10⁻⁹ of a damping
/// ratio or a decay rate in 1/s), which alone puts a small requirement's
/// design further than [`ACTIVE_TOLERANCE`] from it.
const ACTIVE_ABSOLUTE: f64 = 1e-8;

/// A design that holds on the whole envelope (proven, or sampled off the
/// pitch axis), or where it fails (`Some((δ, l))`) or `None` when a proof
/// could neither succeed nor fail.
pub(crate) type Certified = Result<FrontPoint, Option<(f64, f64)>>;

/// A mode's report where the mode does not exist apart: off the pitch
/// axis the lateral and longitudinal motions are one.
pub(crate) fn undefined(mode: Mode) -> ModeReport {
    let nowhere = EnvelopePoint {
        value: f64::NAN,
        drag_to_weight: f64::NAN,
        cable_length: f64::NAN,
    };
    ModeReport {
        mode,
        eta: nowhere,
        decay_rate: nowhere,
        damping: nowhere,
        checks: Vec::new(),
    }
}

/// Whether `axis` is the pitch axis, however it is written.
pub(crate) fn along_pitch(axis: &SpinAxis) -> bool {
    axis.unit_vector().map(f64::abs) == [0.0, 1.0, 0.0]
}

/// Which of the two margins `(decay rate, damping ratio)` a requirement
/// reads.
type Pick = fn((f64, f64)) -> f64;

/// The worst decay rate and damping ratio found, and how many points it
/// took.
struct Worst {
    decay_rate: EnvelopePoint,
    damping: EnvelopePoint,
    points: u64,
}

impl CoupledSizing<'_> {
    /// The coupled motion's margins at `(δ, l)`: the decay rate in 1/s and
    /// the least damping ratio (`−∞` both where no roots could be found).
    fn margins_at(&self, mass: &CoupledMass, delta: f64, l: f64) -> (f64, f64) {
        let flight = FlightCondition::new(&self.aero, delta);
        let p = coupled_polynomial(mass, &flight, self.scales.length / l);
        let Ok(roots) = stability::try_roots(&p) else {
            return (f64::NEG_INFINITY, f64::NEG_INFINITY);
        };
        let least = |region: RootRegion| {
            roots
                .iter()
                .map(|r| region.margin(r.value))
                .fold(f64::INFINITY, f64::min)
        };
        (
            least(RootRegion::LeftOf { sigma: 0.0 }) / self.scales.time,
            least(RootRegion::Sector { zeta: 0.0 }),
        )
    }

    /// Both margins' worst cases on a grid `factor` times denser per axis
    /// than the sizing's (at least 2 × 2), from one pass of roots over it,
    /// each margin's lowest local minima then refined within their cells:
    /// a valley between grid points (an interior D/W on the longest cable)
    /// can sit below the lowest grid point's, elsewhere.
    fn worst(&self, mass: &CoupledMass, factor: usize) -> Worst {
        let env = &self.problem.envelope;
        let grid = self.settings.grid.denser(factor);
        let (deltas, cables) = envelope::grid_points(env, grid);
        let points = deltas.len() * cables.len();
        let (mut decay, mut damping) = (Vec::with_capacity(points), Vec::with_capacity(points));
        for &delta in &deltas {
            for &l in &cables {
                let (d, z) = self.margins_at(mass, delta, l);
                decay.push(d);
                damping.push(z);
            }
        }
        let refine = |values: &[f64], pick: fn((f64, f64)) -> f64| {
            let f = |delta: f64, l: f64| pick(self.margins_at(mass, delta, l));
            envelope::minimize_from_grid(env, grid, values, envelope::REFINED_MINIMA, &f)
        };
        let (decay, damping) = (refine(&decay, |m| m.0), refine(&damping, |m| m.1));
        let worst = Worst {
            decay_rate: decay.point,
            damping: damping.point,
            points: points as u64 + decay.evaluations + damping.evaluations,
        };
        self.count(worst.points);
        worst
    }

    /// The sampled worst decay rate and damping ratio of `wheel` about
    /// `axis` on the sizing's grid, for diagnoses.
    pub fn worst_cases(&self, wheel: &Wheel, axis: &SpinAxis) -> (EnvelopePoint, EnvelopePoint) {
        let mass = CoupledMass::in_units(
            &self.problem.system,
            wheel,
            axis.unit_vector(),
            &self.scales,
        );
        let worst = self.worst(&mass, 1);
        (worst.decay_rate, worst.damping)
    }

    /// A requirement proven of both quartics, Eqs. (3) and (4), of a
    /// pitch-axis wheel: of every root of the coupled motion.
    fn prove_along_pitch(
        &self,
        wheel: &Wheel,
        requirement: &Requirement,
        at: &dyn Fn(f64, f64) -> EnvelopePoint,
    ) -> CoupledVerdict {
        let design = self.prover.enclose(wheel);
        let region = requirement.region(&self.scales);
        let mut boxes = 0;
        for mode in Mode::ALL {
            let report = self.prover.prove(mode, &design, &region);
            self.record_proof(report.boxes);
            boxes += report.boxes;
            match report.outcome {
                Outcome::Proven => {}
                Outcome::Refuted {
                    drag_to_weight,
                    cable_length,
                } => return CoupledVerdict::Fails(at(drag_to_weight, cable_length)),
                Outcome::Undecided {
                    drag_to_weight,
                    cable_length,
                } => return CoupledVerdict::Unproven(at(drag_to_weight, cable_length)),
            }
        }
        CoupledVerdict::Proven(Proof {
            method: PROOF_METHOD,
            bound: requirement.value,
            boxes,
        })
    }

    /// The coupled report of `wheel` about `axis`: worst cases, and the
    /// verdict on every coupled requirement.
    pub fn coupled_report(&self, wheel: &Wheel, axis: &SpinAxis) -> CoupledReport {
        let e = axis.unit_vector();
        let (tilt_to_yaw, tilt_to_roll) = axis.tilt_angles();
        let mass = CoupledMass::in_units(&self.problem.system, wheel, e, &self.scales);
        let worst = self.worst(&mass, CERTIFY_FACTOR);
        let mut checks = Vec::new();
        for r in &self.requirements {
            let requirement = r.requirement;
            let (found, pick): (EnvelopePoint, Pick) = match requirement.kind {
                Kind::Damping => (worst.damping, |m| m.1),
                _ => (worst.decay_rate, |m| m.0),
            };
            let at = |delta: f64, l: f64| EnvelopePoint {
                value: requirement.express(pick(self.margins_at(&mass, delta, l))),
                drag_to_weight: delta,
                cable_length: l,
            };
            let sampled = EnvelopePoint {
                value: requirement.express(found.value),
                ..found
            };
            let sampled_verdict = CoupledVerdict::Sampled(Sampled {
                method: SAMPLED_METHOD,
                worst: sampled,
                points: worst.points,
            });
            let verdict = if !requirement.met_by(sampled.value) {
                CoupledVerdict::Fails(sampled)
            } else if along_pitch(axis) {
                // A proof that cannot decide within its budget (a design at
                // the very edge of a small damping ratio, where the roots
                // sit within 1e-12 of the sector's edge) leaves the
                // requirement as it is off the pitch axis: sampled, and
                // said so, rather than the design dropped.
                match self.prove_along_pitch(wheel, &requirement, &at) {
                    CoupledVerdict::Unproven(_) => sampled_verdict,
                    decided => decided,
                }
            } else {
                sampled_verdict
            };
            checks.push(CoupledCheck {
                requirement,
                verdict,
            });
        }
        CoupledReport {
            axis: e,
            tilt_to_yaw,
            tilt_to_roll,
            decay_rate: worst.decay_rate,
            damping: worst.damping,
            checks,
        }
    }

    /// The front point of a design: its coupled report and, along the
    /// pitch axis, the two modes' reports, every requirement proven. A
    /// requirement that fails gives the point where it does, to be
    /// learned; one neither proven nor refuted gives `Err(None)`.
    pub fn front_point(&self, d: &Design) -> Certified {
        let bounds = &self.problem.wheel;
        let wheel = d.wheel(bounds.shape);
        let coupled = self.coupled_report(&wheel, &d.axis);
        let (lateral, longitudinal) = if along_pitch(&d.axis) {
            let (lateral, longitudinal, _) = mode_reports(self.problem, &wheel);
            (lateral, longitudinal)
        } else {
            (undefined(Mode::Lateral), undefined(Mode::Longitudinal))
        };
        if let Some(check) = coupled.checks.iter().find(|check| !check.holds()) {
            return Err(match check.verdict {
                CoupledVerdict::Fails(at) => Some((at.drag_to_weight, at.cable_length)),
                _ => None,
            });
        }
        if let Some(check) = lateral
            .checks
            .iter()
            .chain(&longitudinal.checks)
            .find(|check| !check.met())
        {
            return Err(match check.verdict {
                Verdict::Fails(at) => Some((at.drag_to_weight, at.cable_length)),
                _ => None,
            });
        }
        let binding = |requirements: Vec<Requirement>, worst: &dyn Fn(Kind) -> f64| {
            requirements.iter().any(|r| {
                (worst(r.kind) - r.value).abs()
                    <= ACTIVE_TOLERANCE * r.value.abs() + ACTIVE_ABSOLUTE
            })
        };
        let of = |checks: &[RequirementCheck]| checks.iter().map(|c| c.requirement).collect();
        let mut active = Vec::new();
        let coupled_requirements = coupled.checks.iter().map(|c| c.requirement).collect();
        if binding(coupled_requirements, &|kind| {
            coupled.worst(kind).map_or(f64::NAN, |p| p.value)
        }) {
            active.push(Active::CoupledMargin);
        }
        if binding(of(&lateral.checks), &|kind| lateral.worst(kind).value) {
            active.push(Active::LateralMargin);
        }
        if binding(of(&longitudinal.checks), &|kind| {
            longitudinal.worst(kind).value
        }) {
            active.push(Active::LongitudinalMargin);
        }
        active.extend(active_limits(
            &wheel,
            bounds,
            d.radius_limit,
            self.settings.optimality_gap,
        ));
        let (yaw_limit, roll_limit) = self.space.at_limits(&d.coords);
        if yaw_limit {
            active.push(Active::TiltToYawLimit);
        }
        if roll_limit {
            active.push(Active::TiltToRollLimit);
        }
        let mass = self.problem.system.mass(&wheel);
        Ok(FrontPoint {
            wheel,
            wheel_weight: wheel.fraction * self.problem.system.load.weight,
            angular_momentum: mass.h,
            spin_energy: mass.spin_energy(),
            lateral,
            longitudinal,
            active,
            coupled: Some(coupled),
        })
    }
}
