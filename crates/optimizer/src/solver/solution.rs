//! What a solve returns: the front with each design's worst cases and
//! proofs, or why there is none, and what it cost.

use model::{Mode, Wheel};

use crate::cable::StableCables;
use crate::envelope::EnvelopePoint;
use crate::requirement::{Kind, Requirement, half_time};

/// A constraint that holds with equality at a design.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Active {
    /// A lateral requirement's worst case equals its bound.
    LateralMargin,
    /// A longitudinal requirement's worst case equals its bound.
    LongitudinalMargin,
    /// `r = r_hi`.
    MaxRadius,
    /// `r = r_lo`.
    MinRadius,
    /// `ω1 r = v_tip`.
    MaxTipSpeed,
    /// `w = w_lo`.
    MinFraction,
    /// `w = w_hi`.
    MaxFraction,
    /// A requirement on the coupled motion (`stability.coupled`) has its
    /// worst case at its bound.
    CoupledMargin,
    /// The tilt toward yaw is at an end of its allowed range.
    TiltToYawLimit,
    /// The tilt toward roll is at an end of its allowed range.
    TiltToRollLimit,
}

impl Active {
    /// The name written to files (`"lateral_margin"`, …).
    pub fn name(self) -> &'static str {
        match self {
            Active::LateralMargin => "lateral_margin",
            Active::LongitudinalMargin => "longitudinal_margin",
            Active::MaxRadius => "max_radius",
            Active::MinRadius => "min_radius",
            Active::MaxTipSpeed => "max_tip_speed",
            Active::MinFraction => "min_fraction",
            Active::MaxFraction => "max_fraction",
            Active::CoupledMargin => "coupled_margin",
            Active::TiltToYawLimit => "tilt_to_yaw_limit",
            Active::TiltToRollLimit => "tilt_to_roll_limit",
        }
    }
}

/// How a requirement was shown to hold over the continuous envelope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Proof {
    /// `"interval-branch-and-bound"`: rigorous enclosures with outward
    /// rounding over boxes covering the envelope ([`crate::proof`]).
    pub method: &'static str,
    /// A proven bound of the margin over the whole envelope, in the
    /// requirement's terms: a lower bound of `η`, `σ` or `ζ`, an upper
    /// bound of `t½`. It meets the requirement and is never beyond the
    /// true worst case.
    pub bound: f64,
    /// Boxes the proof examined.
    pub boxes: u64,
}

/// The method name of every proof.
pub const PROOF_METHOD: &str = "interval-branch-and-bound";

/// What became of one requirement on one design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    /// Proven over the whole continuous envelope.
    Proven(Proof),
    /// It fails: the margin, in the requirement's terms, is beyond its bound
    /// at this point (found by sampling or as a proof's counterexample).
    Fails(EnvelopePoint),
    /// Neither a proof nor a counterexample could be found (the proof's box
    /// budget ran out, or the margin is within rounding of its bound) near
    /// this point: not met.
    Unproven(EnvelopePoint),
}

/// A requirement and its verdict.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RequirementCheck {
    /// What was required.
    pub requirement: Requirement,
    /// What became of it.
    pub verdict: Verdict,
}

impl RequirementCheck {
    /// The proof, when there is one.
    pub fn proof(&self) -> Option<&Proof> {
        match &self.verdict {
            Verdict::Proven(proof) => Some(proof),
            _ => None,
        }
    }

    /// Whether it was proven.
    pub fn met(&self) -> bool {
        self.proof().is_some()
    }
}

/// One mode's worst cases over the envelope, sampled (grid and local
/// refinement, so each is a real value at a real point, an upper bound of
/// the true minimum), with the proof of every requirement on the mode.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeReport {
    /// Which mode.
    pub mode: Mode,
    /// The worst normalised Hurwitz margin `η`, and where.
    pub eta: EnvelopePoint,
    /// The worst decay rate `σ`, 1/s, and where.
    pub decay_rate: EnvelopePoint,
    /// The worst damping ratio `ζ`, and where.
    pub damping: EnvelopePoint,
    /// Each requirement on the mode with its verdict (all proven on a
    /// front point).
    pub checks: Vec<RequirementCheck>,
}

impl ModeReport {
    /// The worst time to half amplitude, `ln 2/σ` at the worst decay rate.
    pub fn half_time(&self) -> EnvelopePoint {
        EnvelopePoint {
            value: half_time(self.decay_rate.value),
            ..self.decay_rate
        }
    }

    /// The sampled worst case of a kind, in that kind's terms.
    pub fn worst(&self, kind: Kind) -> EnvelopePoint {
        match kind {
            Kind::Hurwitz => self.eta,
            Kind::DecayRate => self.decay_rate,
            Kind::HalfTime => self.half_time(),
            Kind::Damping => self.damping,
        }
    }

    /// The verdict on the requirement of `kind`, if one was required.
    pub fn check_of(&self, kind: Kind) -> Option<&RequirementCheck> {
        self.checks.iter().find(|c| c.requirement.kind == kind)
    }

    /// Whether every requirement on the mode was proven.
    pub fn met(&self) -> bool {
        self.checks.iter().all(RequirementCheck::met)
    }
}

/// One design on the front.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontPoint {
    /// The wheel.
    pub wheel: Wheel,
    /// `W1 = w W`.
    pub wheel_weight: f64,
    /// `H = C1 ω1`.
    pub angular_momentum: f64,
    /// `E = ½ C1 ω1²`.
    pub spin_energy: f64,
    /// The lateral mode's worst cases and proofs.
    pub lateral: ModeReport,
    /// The longitudinal mode's.
    pub longitudinal: ModeReport,
    /// The constraints that hold with equality.
    pub active: Vec<Active>,
    /// The spin axis and the coupled motion, when the problem states
    /// requirements on it (`stability.coupled`) or the axis is not the
    /// pitch axis; `lateral` and `longitudinal` then hold no requirements
    /// and, off the pitch axis, no values (NaN): the two motions are one.
    pub coupled: Option<CoupledReport>,
}

/// A design's spin axis and the worst cases of its coupled motion (Eqs. (1)
/// and (2) together, degree 8) over the envelope, sampled, with the verdict
/// on every requirement of `stability.coupled`.
#[derive(Debug, Clone, PartialEq)]
pub struct CoupledReport {
    /// The spin axis `e`, a unit vector in body axes (x forward, y
    /// starboard, z down).
    pub axis: [f64; 3],
    /// Its tilt from the pitch axis toward yaw, `a`, degrees.
    pub tilt_to_yaw: f64,
    /// Its tilt toward roll, `b`, degrees: `e = (sin b, cos a cos b, sin a cos b)`.
    pub tilt_to_roll: f64,
    /// The worst decay rate `σ` of all eight roots, 1/s, and where.
    pub decay_rate: EnvelopePoint,
    /// The worst damping ratio `ζ`, and where.
    pub damping: EnvelopePoint,
    /// Each coupled requirement with its verdict.
    pub checks: Vec<CoupledCheck>,
}

/// The method name of a verdict reached by sampling alone.
pub const SAMPLED_METHOD: &str = "sampled";

/// A requirement met at every point of a dense grid of the envelope, its
/// worst case refined locally: sampled, not proven.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sampled {
    /// [`SAMPLED_METHOD`].
    pub method: &'static str,
    /// The worst value found, in the requirement's terms: an upper bound
    /// of the true worst `σ` or `ζ` (a lower one of `t½`), not a proven
    /// bound.
    pub worst: EnvelopePoint,
    /// Envelope points evaluated.
    pub points: u64,
}

/// What became of a requirement on the coupled motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CoupledVerdict {
    /// Proven over the whole continuous envelope: along the pitch axis,
    /// where the coupled polynomial is the product of Eqs. (3) and (4), by
    /// proving it of both.
    Proven(Proof),
    /// Met wherever it was sampled, off the pitch axis: not proven.
    Sampled(Sampled),
    /// It fails at this point.
    Fails(EnvelopePoint),
    /// Neither proven nor refuted near this point: not met.
    Unproven(EnvelopePoint),
}

/// A coupled requirement and its verdict.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoupledCheck {
    /// What was required.
    pub requirement: Requirement,
    /// What became of it.
    pub verdict: CoupledVerdict,
}

impl CoupledCheck {
    /// The proof, when there is one.
    pub fn proof(&self) -> Option<&Proof> {
        match &self.verdict {
            CoupledVerdict::Proven(proof) => Some(proof),
            _ => None,
        }
    }

    /// Whether it holds: proven, or met wherever it was sampled.
    pub fn holds(&self) -> bool {
        matches!(
            self.verdict,
            CoupledVerdict::Proven(_) | CoupledVerdict::Sampled(_)
        )
    }
}

impl CoupledReport {
    /// The worst time to half amplitude, `ln 2/σ` at the worst decay rate.
    pub fn half_time(&self) -> EnvelopePoint {
        EnvelopePoint {
            value: half_time(self.decay_rate.value),
            ..self.decay_rate
        }
    }

    /// The sampled worst case of a kind the coupled motion can be required
    /// to meet; `None` for [`Kind::Hurwitz`], which it cannot.
    pub fn worst(&self, kind: Kind) -> Option<EnvelopePoint> {
        match kind {
            Kind::Hurwitz => None,
            Kind::DecayRate => Some(self.decay_rate),
            Kind::HalfTime => Some(self.half_time()),
            Kind::Damping => Some(self.damping),
        }
    }

    /// The verdict on the requirement of `kind`, if one was required.
    pub fn check_of(&self, kind: Kind) -> Option<&CoupledCheck> {
        self.checks.iter().find(|c| c.requirement.kind == kind)
    }

    /// Whether every coupled requirement holds (proven or sampled).
    pub fn holds(&self) -> bool {
        self.checks.iter().all(CoupledCheck::holds)
    }
}

impl FrontPoint {
    /// The report of `mode`.
    pub fn mode(&self, mode: Mode) -> &ModeReport {
        match mode {
            Mode::Lateral => &self.lateral,
            Mode::Longitudinal => &self.longitudinal,
        }
    }
}

/// Why a problem has no feasible design.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnosis {
    /// The mode that cannot be made to meet its requirements.
    pub mode: Mode,
    /// The requirement that fails.
    pub requirement: Requirement,
    /// Where in the envelope the best wheel found still fails it, with its
    /// margin there in the requirement's terms.
    pub worst: EnvelopePoint,
    /// The best worst-case value of that margin any allowed wheel reaches
    /// (sampled), in the requirement's terms.
    pub best_value: f64,
    /// The wheel that reaches `best_value`.
    pub best_wheel: Wheel,
    /// For the longitudinal mode: at each end of the D/W range, the cable
    /// lengths that meet the requirement with the best wheel; empty
    /// otherwise.
    pub stable_cables: Vec<(f64, StableCables)>,
    /// When the requirement is on the coupled motion (`stability.coupled`,
    /// and `mode` means nothing): the spin axis of the best wheel, a unit
    /// vector in body axes.
    pub coupled_axis: Option<[f64; 3]>,
    /// When wheels that meet this lateral requirement exist but each found
    /// fails a longitudinal one: that requirement, and where the best of
    /// them fails it. `best_value` and `best_wheel` are then the best over
    /// the wheels that meet every longitudinal requirement.
    pub conflict: Option<Box<Conflict>>,
}

/// Two requirements on different modes that no one wheel meets together:
/// the lateral mode wants a wheel whose inertia the longitudinal mode,
/// through `B' = Bb + C1` (Eq. 3), cannot take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conflict {
    /// The longitudinal requirement that fails.
    pub requirement: Requirement,
    /// The best wheel for the lateral requirement over all allowed wheels
    /// (sampled).
    pub wheel: Wheel,
    /// Where in the envelope that wheel fails `requirement`, with its
    /// longitudinal margin there, in the requirement's terms (sampled).
    pub worst: EnvelopePoint,
}

impl Diagnosis {
    /// `(δ, shortest cable meeting the requirement)` at each end of the D/W
    /// range (`∞` when none does, `0` when every short one does).
    pub fn shortest_cables(&self) -> Vec<(f64, f64)> {
        self.stable_cables
            .iter()
            .map(|(delta, cables)| (*delta, cables.shortest()))
            .collect()
    }
}

/// How a solve ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// The front was found.
    Optimal,
    /// No allowed design meets the requirements.
    Infeasible(Diagnosis),
}

/// How far the front is shown to be globally optimal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Optimality {
    /// Branch and bound over wheel weight and radius, with bounds that
    /// follow from the monotonicity of both modes' requirements in the
    /// yaw and pitch inertias: no lighter feasible wheel exists than
    /// `(1 − gap)` times the lightest reported, and no design at a front
    /// point's weight needs less than `(1 − gap)` times its energy.
    Proven {
        /// The relative gap.
        gap: f64,
    },
    /// Those bounds do not hold for this problem's aerodynamics or
    /// requirement kinds, so radius and weight were searched by scans
    /// refined locally: each design is proven to meet its requirements,
    /// but not proven to be the global optimum.
    Searched,
}

/// What a solve cost.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Info {
    /// Wall time, seconds.
    pub seconds: f64,
    /// Margin and spin-set evaluations at single envelope points.
    pub margin_evaluations: u64,
    /// Boxes examined by every proof.
    pub proof_boxes: u64,
    /// Proofs run (including those that found a counterexample).
    pub proofs: u64,
    /// Envelope points learned as critical by the exchange method.
    pub critical_points: u64,
}

/// What [`crate::solve`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Optimal or infeasible, with a reason.
    pub status: Status,
    /// The front, lightest wheel first; empty when infeasible.
    pub points: Vec<FrontPoint>,
    /// How far the front is shown globally optimal.
    pub optimality: Optimality,
    /// Counts and times.
    pub info: Info,
}
