//! Proofs that a design meets a requirement everywhere in the continuous
//! envelope `[δlo, δhi] × [llo, lhi]`, not only at sampled points.
//!
//! A requirement is a set of conditions `g_j > 0` (or `≥ 0`) on the
//! mode's quartic ([`crate::requirement::Region`]); each `g_j` is a smooth
//! function of the drag-to-weight ratio δ and of `u = L/l` (the inverse
//! cable length in the load's units). A condition is proven on a box of
//! `(δ, u)` when a rigorous enclosure of its range lies above 0. The
//! enclosures come from interval arithmetic with outward rounding
//! ([`stability::Interval`]) applied to the one expansion of the quartics
//! ([`model::family`]), with every constant recomputed from the problem
//! file's numbers in interval arithmetic:
//!
//! * the natural enclosure `G(X)`, evaluating `g` over the box `X`;
//! * the mean-value enclosure `g(c) + Σ G'_k(X) (X_k − c_k)` at the box's
//!   centre `c`, with the gradient enclosed by forward differentiation in
//!   interval arithmetic ([`stability::Dual`]); its excess over the true
//!   range shrinks with the square of the box's width;
//! * the monotonicity test: where `G'_k(X)` has one sign, the minimum lies
//!   on one face, and the condition is proven on that face instead (for
//!   the Hurwitz margin every condition is affine in `u`, so it is decided
//!   on the two cable limits; where `g` is monotone in both variables, at a
//!   single corner, exactly).
//!
//! A box that is not proven is split in two across its wider side
//! (measured relative to the envelope). A condition found below 0 at a
//! point (evaluated in interval arithmetic, so the sign is certain) refutes
//! the requirement there. A box budget, and a floor on box widths, end a
//! proof that can neither succeed nor fail — a margin within rounding of
//! its requirement — as undecided; an undecided design is never reported
//! as meeting its requirement.
//!
//! For the damping sector the conditions exclude a root crossing the
//! sector's edge; together with one point of the envelope where the roots
//! are shown to be inside the sector (the Routh array of the rotated
//! polynomial in interval arithmetic), they prove the sector everywhere,
//! because the envelope is connected.

use model::family::{self, AeroConstants, Inertias, Quartic};
use model::{FlightCondition, Mode, Scales, SlungLoad, Wheel};
use stability::regions::{routh_column, sector_polynomial};
use stability::{Dual, Interval, Real};

use crate::problem::Envelope;
use crate::requirement::Region;

/// Boxes a single proof may examine before it is declared undecided.
pub const BOX_BUDGET: u64 = 20_000;

/// How a proof ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// The requirement holds everywhere in the envelope.
    Proven,
    /// It fails at this envelope point (δ, l): a certain counterexample.
    Refuted {
        /// δ of the counterexample.
        drag_to_weight: f64,
        /// Cable length of the counterexample, in the problem's units.
        cable_length: f64,
    },
    /// Neither could be shown within the budget: the margin is within
    /// rounding of the requirement near this point.
    Undecided {
        /// δ where the proof stalled.
        drag_to_weight: f64,
        /// Cable length where it stalled.
        cable_length: f64,
    },
}

/// A proof's outcome and its cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProofReport {
    /// How it ended.
    pub outcome: Outcome,
    /// Boxes examined (each one interval and one gradient evaluation).
    pub boxes: u64,
}

impl ProofReport {
    /// Whether the requirement was proven.
    pub fn proven(&self) -> bool {
        self.outcome == Outcome::Proven
    }
}

/// Everything a proof needs about the problem, enclosed once.
#[derive(Debug, Clone)]
pub struct Prover {
    system: SlungLoad,
    scales: Scales,
    aero: AeroConstants<Interval>,
    /// δ range, exact.
    delta: Interval,
    /// `u = L/l` range, rounded outwards.
    inverse_length: Interval,
}

/// A design's inertias and gyroscopic stiffness, enclosed.
#[derive(Debug, Clone, Copy)]
pub struct EnclosedDesign {
    inertias: Inertias<Interval>,
    /// `s = H²/A'` in the load's units.
    spin: Interval,
}

/// Each condition's value, divided by its scale where it has one (the
/// scale is positive wherever the other conditions hold; where it is not
/// shown positive the quotient is unbounded and proves nothing).
fn normalised<T: Real>(conditions: &crate::requirement::Conditions<T>) -> Vec<T> {
    conditions
        .as_slice()
        .iter()
        .map(|c| match c.scale {
            Some(scale) => c.value / scale,
            None => c.value,
        })
        .collect()
}

/// A box of the envelope in `(δ, u)`.
#[derive(Debug, Clone, Copy)]
struct BoxXY {
    delta: Interval,
    u: Interval,
}

impl Prover {
    /// The prover for a problem's system and envelope.
    pub fn new(system: &SlungLoad, envelope: &Envelope) -> Self {
        let scales = Scales::natural(system);
        let length = Interval::point(scales.length);
        let u_lo = (length / Interval::point(envelope.cable_length.hi)).lo;
        let u_hi = (length / Interval::point(envelope.cable_length.lo)).hi;
        Prover {
            system: *system,
            scales,
            aero: AeroConstants::new(system, &scales),
            delta: Interval::new(envelope.drag_to_weight.lo, envelope.drag_to_weight.hi),
            inverse_length: Interval::new(u_lo, u_hi),
        }
    }

    /// The units the proof works in.
    pub fn scales(&self) -> &Scales {
        &self.scales
    }

    /// The wheel's inertias and `s = H²/A'`, enclosed from its numbers.
    pub fn enclose(&self, wheel: &Wheel) -> EnclosedDesign {
        let inertias = family::inertias::<Interval>(
            &self.system,
            wheel.shape,
            wheel.fraction,
            wheel.radius,
            &self.scales,
        );
        let omega = Interval::point(wheel.spin) * Interval::point(self.scales.time);
        let h = inertias.polar * omega;
        EnclosedDesign {
            inertias,
            spin: h.square() / inertias.roll,
        }
    }

    /// Proves that `mode` of the design keeps its roots in `region`
    /// everywhere in the envelope.
    pub fn prove(&self, mode: Mode, design: &EnclosedDesign, region: &Region) -> ProofReport {
        let zero = Quartic {
            a: [0.0; 5],
            delta3: 0.0,
        };
        let strict =
            region
                .conditions(&zero)
                .as_slice()
                .iter()
                .enumerate()
                .fold(
                    0,
                    |bits, (j, c)| if c.strict { bits | 1 << j } else { bits },
                );
        let mut search = Search {
            prover: self,
            mode,
            design,
            region,
            boxes: 0,
            stalled: None,
            strict,
        };
        let whole = BoxXY {
            delta: self.delta,
            u: self.inverse_length,
        };
        if let Region::Sector { zeta } = *region {
            // One point inside the sector, then no crossing anywhere.
            search.boxes += 1;
            let corner = BoxXY {
                delta: Interval::point(self.delta.lo),
                u: Interval::point(self.inverse_length.lo),
            };
            let q = search.quartic::<Interval>(corner.delta, corner.u);
            let cos_phi = (Interval::point(1.0) - Interval::point(zeta).square()).sqrt();
            let column = routh_column(&sector_polynomial(&q.a, cos_phi));
            if !column.iter().all(|x| x.lo > 0.0) {
                let outcome = if column.iter().any(|x| x.hi < 0.0) {
                    self.refuted(corner)
                } else {
                    self.undecided(corner)
                };
                return ProofReport {
                    outcome,
                    boxes: search.boxes,
                };
            }
        }
        let pending = (1u32 << region_conditions(region)) - 1;
        let outcome = match search.prove_box(whole, pending) {
            Verdict::Proven => Outcome::Proven,
            Verdict::Refuted(at) => self.refuted(at),
            Verdict::Undecided(at) => self.undecided(at),
        };
        ProofReport {
            outcome,
            boxes: search.boxes,
        }
    }

    fn point_of(&self, at: BoxXY) -> (f64, f64) {
        (at.delta.mid(), self.scales.length / at.u.mid())
    }

    fn refuted(&self, at: BoxXY) -> Outcome {
        let (drag_to_weight, cable_length) = self.point_of(at);
        Outcome::Refuted {
            drag_to_weight,
            cable_length,
        }
    }

    fn undecided(&self, at: BoxXY) -> Outcome {
        let (drag_to_weight, cable_length) = self.point_of(at);
        Outcome::Undecided {
            drag_to_weight,
            cable_length,
        }
    }
}

fn region_conditions(region: &Region) -> usize {
    match region {
        Region::Hurwitz { .. } | Region::Decay { .. } => 6,
        Region::Sector { .. } => 3,
    }
}

enum Verdict {
    Proven,
    Refuted(BoxXY),
    Undecided(BoxXY),
}

/// Splits stop below this width relative to the envelope's: a condition
/// still undecided there sits within rounding of zero.
const MIN_RELATIVE_WIDTH: f64 = 1e-13;

struct Search<'a> {
    prover: &'a Prover,
    mode: Mode,
    design: &'a EnclosedDesign,
    region: &'a Region,
    boxes: u64,
    stalled: Option<BoxXY>,
    /// Bit `j` set when condition `j` must be positive, not only non-negative.
    strict: u32,
}

impl Search<'_> {
    /// The mode's quartic with δ and `u` in any interval number type.
    fn quartic<T: Real + From<Interval>>(&self, delta: T, u: T) -> Quartic<T> {
        let lift = |x: Interval| T::from(x);
        let aero = self.prover.aero.map(lift);
        let flight = FlightCondition::new(&aero, delta);
        let inertias = self.design.inertias.map(lift);
        match self.mode {
            Mode::Lateral => family::lateral(&inertias, &flight, u, lift(self.design.spin)),
            Mode::Longitudinal => family::longitudinal(&inertias, &flight, u),
        }
    }

    /// Enclosures of every condition on the box: the natural one
    /// intersected with the mean-value one, plus the gradient enclosures.
    fn enclose(&mut self, b: BoxXY) -> ([Interval; 6], [[Interval; 2]; 6], usize) {
        self.boxes += 1;
        let centre = (b.delta.mid(), b.u.mid());
        let at_centre =
            self.quartic::<Interval>(Interval::point(centre.0), Interval::point(centre.1));
        let over_box = self.quartic::<Dual<2>>(Dual::variable(0, b.delta), Dual::variable(1, b.u));
        let c_centre = normalised(&self.region.conditions(&at_centre));
        let c_box = normalised(&self.region.conditions(&over_box));
        let n = c_box.len();
        let offsets = [
            b.delta - Interval::point(centre.0),
            b.u - Interval::point(centre.1),
        ];
        let mut ranges = [Interval::point(0.0); 6];
        let mut gradients = [[Interval::point(0.0); 2]; 6];
        for j in 0..n {
            let natural = c_box[j];
            let g = natural.gradient;
            let mean_value = c_centre[j] + g[0] * offsets[0] + g[1] * offsets[1];
            ranges[j] = natural.value.intersect(mean_value).unwrap_or(natural.value);
            gradients[j] = g;
        }
        (ranges, gradients, n)
    }

    /// The conditions at one point, in interval arithmetic.
    fn at_point(&mut self, delta: f64, u: f64) -> [Interval; 6] {
        self.boxes += 1;
        let q = self.quartic::<Interval>(Interval::point(delta), Interval::point(u));
        let c = normalised(&self.region.conditions(&q));
        let mut out = [Interval::point(0.0); 6];
        out[..c.len()].copy_from_slice(&c);
        out
    }

    fn strict(&self, j: usize) -> bool {
        self.strict & (1 << j) != 0
    }

    fn proves(&self, j: usize, range: Interval) -> bool {
        if self.strict(j) {
            range.lo > 0.0
        } else {
            range.lo >= 0.0
        }
    }

    fn refutes(&self, j: usize, value: Interval) -> bool {
        if self.strict(j) {
            value.hi <= 0.0
        } else {
            value.hi < 0.0
        }
    }

    /// Proves the conditions in the bit set `pending` on box `b`.
    fn prove_box(&mut self, b: BoxXY, pending: u32) -> Verdict {
        if self.boxes >= BOX_BUDGET {
            return Verdict::Undecided(self.stalled.unwrap_or(b));
        }
        let (ranges, gradients, n) = self.enclose(b);
        let mut open = 0u32;
        for (j, &range) in ranges.iter().enumerate().take(n) {
            if pending & (1 << j) != 0 && !self.proves(j, range) {
                open |= 1 << j;
            }
        }
        if open == 0 {
            return Verdict::Proven;
        }
        // A certain counterexample at the centre?
        let centre = (b.delta.mid(), b.u.mid());
        let values = self.at_point(centre.0, centre.1);
        for (j, &value) in values.iter().enumerate().take(n) {
            if open & (1 << j) != 0 && self.refutes(j, value) {
                return Verdict::Refuted(BoxXY {
                    delta: Interval::point(centre.0),
                    u: Interval::point(centre.1),
                });
            }
        }
        // Conditions monotone in a variable are proven on one face.
        let mut rest = 0u32;
        for (j, &gradient) in gradients.iter().enumerate().take(n) {
            if open & (1 << j) == 0 {
                continue;
            }
            let face = self.monotone_face(b, gradient);
            match face {
                Some(face) => match self.prove_box(face, 1 << j) {
                    Verdict::Proven => {}
                    other => return other,
                },
                None => rest |= 1 << j,
            }
        }
        if rest == 0 {
            return Verdict::Proven;
        }
        let envelope = (
            self.prover.delta.width(),
            self.prover.inverse_length.width(),
        );
        let relative = |w: f64, whole: f64| if whole > 0.0 { w / whole } else { 0.0 };
        let (rd, ru) = (
            relative(b.delta.width(), envelope.0),
            relative(b.u.width(), envelope.1),
        );
        if rd.max(ru) < MIN_RELATIVE_WIDTH {
            self.stalled = Some(b);
            return Verdict::Undecided(b);
        }
        let halves = if rd >= ru {
            let m = b.delta.mid();
            [
                BoxXY {
                    delta: Interval::new(b.delta.lo, m),
                    u: b.u,
                },
                BoxXY {
                    delta: Interval::new(m, b.delta.hi),
                    u: b.u,
                },
            ]
        } else {
            let m = b.u.mid();
            [
                BoxXY {
                    delta: b.delta,
                    u: Interval::new(b.u.lo, m),
                },
                BoxXY {
                    delta: b.delta,
                    u: Interval::new(m, b.u.hi),
                },
            ]
        };
        for half in halves {
            match self.prove_box(half, rest) {
                Verdict::Proven => {}
                other => return other,
            }
        }
        Verdict::Proven
    }

    /// The face of `b` on which a condition with gradient enclosure `g`
    /// takes its minimum, when it is monotone in some variable of positive
    /// width; `None` otherwise.
    fn monotone_face(&self, b: BoxXY, g: [Interval; 2]) -> Option<BoxXY> {
        let mut face = b;
        let mut reduced = false;
        if b.delta.width() > 0.0 {
            if g[0].lo > 0.0 {
                face.delta = Interval::point(b.delta.lo);
                reduced = true;
            } else if g[0].hi < 0.0 {
                face.delta = Interval::point(b.delta.hi);
                reduced = true;
            }
        }
        if b.u.width() > 0.0 {
            if g[1].lo > 0.0 {
                face.u = Interval::point(b.u.lo);
                reduced = true;
            } else if g[1].hi < 0.0 {
                face.u = Interval::point(b.u.hi);
                reduced = true;
            }
        }
        reduced.then_some(face)
    }
}
