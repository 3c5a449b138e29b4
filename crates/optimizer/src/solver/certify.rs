//! A verified design turned into a front point: each mode's sampled worst
//! cases of every margin, with where they occur, and a proof of every
//! requirement with the tightest bound the proof can reach.

use model::family::Inertias;
use model::{Mode, Wheel};

use crate::envelope::{self, EnvelopePoint};
use crate::margins::DesignMargins;
use crate::problem::WheelBounds;
use crate::proof::{EnclosedDesign, Outcome};
use crate::requirement::{Kind, Requirement};

use super::sizing::{Candidate, Sizing, Tilings};
use super::solution::{
    Active, FrontPoint, ModeReport, PROOF_METHOD, Proof, RequirementCheck, Verdict,
};

/// How close to its bound a worst case must be to count as active.
const ACTIVE_TOLERANCE: f64 = 1e-7;

/// Steps below a sampled worst case `v` at which a proof is tried, tightest
/// first, before falling back to the requirement itself: relative to `|v|`,
/// and absolute ones for a `v` so small (a margin near 0) that relative
/// steps fall below rounding. A proof that fails for rounding alone fails
/// on its first box or two, so the ladder costs little where it climbs.
const RELATIVE_STEPS: [f64; 5] = [1e-10, 1e-9, 1e-8, 1e-7, 1e-6];
const ABSOLUTE_STEPS: [f64; 3] = [1e-14, 1e-13, 1e-12];
/// Boxes each of those tighter proofs may take: they only sharpen the
/// reported bound, so they give up sooner than a proof of the requirement.
/// One that spends them all is not rounding-limited, and the ladder jumps
/// to its last step.
const TIGHT_BUDGET: u64 = 2_000;

/// A design proven on the whole envelope, or where it fails (`Some((δ, l))`)
/// or `None` when it could be neither proven nor refuted.
pub type Certified = Result<FrontPoint, Option<(f64, f64)>>;

impl Sizing<'_> {
    /// Each margin's sampled worst case for one mode of a design: `η`, `σ`
    /// and `ζ`. `η` is monotone in the cable length along every line of
    /// constant δ (its conditions are affine in `1/l`), so its worst case
    /// lies on a cable limit and is sought there; the root-based margins
    /// on a coarse grid of the whole envelope, refined at its lowest point.
    pub fn mode_worst_cases(&self, mode: Mode, margins: &DesignMargins) -> [EnvelopePoint; 3] {
        let env = &self.problem.envelope;
        let count = |found: envelope::Minimum| {
            self.count(found.evaluations);
            found.point
        };
        let grid = self.settings.grid;
        let coarse = envelope::GridSize {
            drag_to_weight: grid.drag_to_weight.div_ceil(3).max(2),
            cable_length: grid.cable_length.div_ceil(3).max(2),
        };
        [
            count(envelope::minimize_on_cable_limits(
                env,
                grid.drag_to_weight,
                &margins.along(mode, Kind::Hurwitz),
            )),
            count(envelope::minimize_refining(
                env,
                coarse,
                1,
                &margins.along(mode, Kind::DecayRate),
            )),
            count(envelope::minimize_refining(
                env,
                coarse,
                1,
                &margins.along(mode, Kind::Damping),
            )),
        ]
    }

    /// The verdict on a requirement, with the tightest proven bound: proofs
    /// are tried just beyond the sampled worst case first, then at the
    /// requirement itself.
    ///
    /// Each proof starts on the tiling kept in `tilings` for the mode's
    /// requirement `index`, and a proven one keeps its own there.
    pub fn check_requirement(
        &self,
        mode: Mode,
        design: &EnclosedDesign,
        margins: &DesignMargins,
        (index, requirement): (usize, &Requirement),
        worst: EnvelopePoint,
        tilings: &Tilings,
    ) -> RequirementCheck {
        let verdict = |verdict| RequirementCheck {
            requirement: *requirement,
            verdict,
        };
        let sampled = EnvelopePoint {
            value: requirement.express(worst.value),
            ..worst
        };
        if !requirement.met_by(sampled.value) {
            return verdict(Verdict::Fails(sampled));
        }
        let mut tries: Vec<f64> = Vec::new();
        if sampled.value.is_finite() {
            let size = sampled.value.abs();
            let mut steps: Vec<f64> = RELATIVE_STEPS.iter().map(|r| r * size).collect();
            steps.extend(
                ABSOLUTE_STEPS
                    .iter()
                    .filter(|&&a| a > RELATIVE_STEPS[0] * size),
            );
            steps.sort_by(f64::total_cmp);
            for step in steps {
                let bound = if requirement.kind.larger_is_better() {
                    sampled.value - step
                } else {
                    sampled.value + step
                };
                if requirement.met_by(bound) && tries.last() != Some(&bound) {
                    tries.push(bound);
                }
            }
        }
        let tight = tries.len();
        tries.push(requirement.value);
        let key = (mode, index);
        let start = tilings.get(key);
        let mut boxes = 0;
        let mut last = None;
        let mut k = 0;
        while k < tries.len() {
            let bound = tries[k];
            // A bound on t½ is proven as one on σ = ln 2/t½, rounded up.
            let region = Requirement {
                kind: requirement.kind,
                value: bound,
            }
            .region(&self.scales);
            let budget = if k < tight {
                TIGHT_BUDGET
            } else {
                crate::proof::BOX_BUDGET
            };
            let (report, tiling) =
                self.prover
                    .prove_from(mode, design, &region, budget, start.as_deref());
            self.record_proof(report.boxes);
            boxes += report.boxes;
            if report.proven() {
                if let Some(tiling) = tiling {
                    tilings.keep(key, tiling);
                }
                return verdict(Verdict::Proven(Proof {
                    method: PROOF_METHOD,
                    bound,
                    boxes,
                }));
            }
            last = Some(report.outcome);
            k = match report.outcome {
                // Lower than sampled somewhere: only the requirement is left
                // (and after it, nothing).
                Outcome::Refuted { .. } => tight.max(k + 1),
                // Not rounding: the budget ran out. The loosest step next.
                Outcome::Undecided { .. } if k + 1 < tight && report.boxes >= TIGHT_BUDGET => {
                    tight - 1
                }
                _ => k + 1,
            };
        }
        // `margin` is in the requirement's own terms already (t½ for a
        // half time).
        let at = |drag_to_weight, cable_length| EnvelopePoint {
            value: margins.margin(mode, requirement.kind, drag_to_weight, cable_length),
            drag_to_weight,
            cable_length,
        };
        match last {
            Some(Outcome::Refuted {
                drag_to_weight,
                cable_length,
            }) => verdict(Verdict::Fails(at(drag_to_weight, cable_length))),
            Some(Outcome::Undecided {
                drag_to_weight,
                cable_length,
            }) => verdict(Verdict::Unproven(at(drag_to_weight, cable_length))),
            _ => verdict(Verdict::Unproven(sampled)),
        }
    }

    /// One mode's report for a wheel: worst cases and verdicts.
    pub fn mode_report(
        &self,
        mode: Mode,
        wheel: &Wheel,
        inertias: &Inertias<f64>,
        s: f64,
        tilings: &Tilings,
    ) -> ModeReport {
        let margins = DesignMargins::from_parts(&self.problem.system, *inertias, s);
        let [eta, decay_rate, damping] = self.mode_worst_cases(mode, &margins);
        let design = self.prover.enclose(wheel);
        let mut report = ModeReport {
            mode,
            eta,
            decay_rate,
            damping,
            checks: Vec::new(),
        };
        for (index, requirement) in self.problem.stability.of(mode).list.iter().enumerate() {
            // The worst case of t½ is that of σ.
            let worst = match requirement.kind {
                Kind::HalfTime => report.decay_rate,
                kind => report.worst(kind),
            };
            let check = self.check_requirement(
                mode,
                &design,
                &margins,
                (index, requirement),
                worst,
                tilings,
            );
            report.checks.push(check);
        }
        report
    }

    /// The front point of a design: its sampled worst cases and a proof of
    /// every requirement over the whole envelope. A requirement that fails
    /// gives the point where it does (`Err(Some(δ, l))`, to be learned); one
    /// that can neither be proven nor refuted gives `Err(None)`.
    pub fn front_point(&self, c: &Candidate, tilings: &Tilings) -> Certified {
        let wheel = self.wheel(c);
        let lateral = self.mode_report(Mode::Lateral, &wheel, &c.inertias, c.s, tilings);
        let longitudinal = self.mode_report(Mode::Longitudinal, &wheel, &c.inertias, c.s, tilings);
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
        let mass = self.problem.system.mass(&wheel);
        let bounds = &self.problem.wheel;
        let mut active = Vec::new();
        if c.s_min > 0.0 {
            active.push(Active::LateralMargin);
        }
        let binding = |report: &ModeReport| {
            report.checks.iter().any(|c| {
                let worst = report.worst(c.requirement.kind).value;
                let scale = c.requirement.value.abs().max(1.0);
                (worst - c.requirement.value).abs() <= ACTIVE_TOLERANCE * scale
            })
        };
        if binding(&longitudinal) {
            active.push(Active::LongitudinalMargin);
        }
        active.extend(active_limits(
            &wheel,
            bounds,
            bounds.radius.hi,
            self.settings.optimality_gap,
        ));
        Ok(FrontPoint {
            wheel,
            wheel_weight: wheel.fraction * self.problem.system.load.weight,
            angular_momentum: mass.h,
            spin_energy: mass.spin_energy(),
            lateral,
            longitudinal,
            active,
            coupled: None,
        })
    }
}

/// The wheel's limits a design is at: radius (`radius_limit` the largest
/// that fits, which a tilted axis can lower), tip speed and weight
/// fraction. A limit is active when the design is at it to within the gap
/// the design is optimal to: the lightest wheel polished to that gap can
/// stop 1e-7 short of the tip-speed limit that decides it.
pub(crate) fn active_limits(
    wheel: &Wheel,
    bounds: &WheelBounds,
    radius_limit: f64,
    optimality_gap: f64,
) -> Vec<Active> {
    let tolerance = optimality_gap.max(1e-8);
    let close = |a: f64, b: f64| (a - b).abs() <= tolerance * a.abs().max(b.abs()).max(1e-300);
    let mut active = Vec::new();
    if close(wheel.radius, radius_limit) {
        active.push(Active::MaxRadius);
    } else if close(wheel.radius, bounds.radius.lo) {
        active.push(Active::MinRadius);
    }
    if wheel.spin > 0.0 && close(wheel.tip_speed(), bounds.max_tip_speed) {
        active.push(Active::MaxTipSpeed);
    }
    if close(wheel.fraction, bounds.weight_fraction.lo) {
        active.push(Active::MinFraction);
    } else if close(wheel.fraction, bounds.weight_fraction.hi) {
        active.push(Active::MaxFraction);
    }
    active
}
