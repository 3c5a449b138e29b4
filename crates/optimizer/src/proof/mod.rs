//! Proofs that a design meets a requirement everywhere in the continuous
//! envelope `[δlo, δhi] × [llo, lhi]`, not only at sampled points.
//!
//! The envelope is covered by boxes of `(δ, u)`, `u = L/l` the inverse
//! cable length in the load's units. On each box a test encloses, in
//! interval arithmetic with outward rounding ([`stability::Interval`]),
//! quantities that must be positive; every constant is recomputed from the
//! problem file's numbers in interval arithmetic, through the one expansion
//! of the quartics ([`model::family`]), so no rounding can turn a failing
//! design into a proven one. Two tests:
//!
//! * **Conditions** ([`conditions`]), for the Hurwitz margin: every
//!   coefficient positive and `η − c ≥ 0`, with `Δ3` in factored form.
//!   Each is enclosed by interval evaluation and by the mean-value form
//!   (centre value plus an interval gradient times the box's half-widths),
//!   whose excess shrinks with the square of the box's width. Every
//!   condition is affine in `u` (or, for `η − c`, a ratio of affine
//!   functions with a positive denominator), so it is decided on the two
//!   cable limits, one-dimensional problems in δ; where it is monotone in
//!   δ too, at a single corner, exactly.
//!   The decay rate is tested the same way on the shifted quartic
//!   `p(λ − σ)`.
//! * **Roots** ([`roots`]), for the damping ratio: each root enclosed by
//!   Krawczyk's test over the whole box, its margin by the mean-value form
//!   through `dλ/dx = −(∂p/∂x)(λ)/p'(λ)`; or one complex pair so, and the
//!   other pair through the quadratic Vieta's formulas leave; or a cluster
//!   of roots in one disc. The rotated quartic's expanded
//!   conditions are tiny differences of large terms for a lightly damped
//!   load; its roots are not.
//!
//! A box that is proven is done; a condition below zero at a box's centre
//! (certainly, in interval arithmetic) refutes the requirement there;
//! otherwise the box is reduced to a face where every open quantity is
//! monotone, or halved across the variable its open conditions vary most
//! along (or, for roots that could not be enclosed, the one that moves
//! them most; else its wider side relative to the envelope).
//! A box budget, and a floor on box widths, end a proof that can neither
//! succeed nor fail — a margin within rounding of its requirement — as
//! undecided; an undecided design is never reported as meeting its
//! requirement.

mod conditions;
mod roots;
mod search;

use model::family::{self, AeroConstants, Inertias, Quartic};
use model::{FlightCondition, Mode, Scales, SlungLoad, Wheel};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use stability::{Dual, Interval, Real};

use crate::problem::Envelope;
use crate::requirement::Region;

use conditions::ConditionTest;
use roots::RootTest;
use search::{Cell, Node, Search, Verdict};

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
    /// Boxes examined (each one enclosure and one point evaluation).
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
    /// The cable lengths flown, exact: where a point of `u` is reported
    /// as a length, the outward rounding is undone.
    cable_length: (f64, f64),
    flights: Arc<FlightCache>,
}

/// A design's inertias and gyroscopic stiffness, enclosed.
#[derive(Debug, Clone, Copy)]
pub struct EnclosedDesign {
    inertias: Inertias<Interval>,
    /// `s = H²/A'` in the load's units.
    spin: Interval,
}

/// The number types a proof evaluates the quartics in, all built from
/// intervals, in which δ is the first variable (or, for plain intervals, no
/// variable at all).
pub(crate) trait Enclosing: Real + From<Interval> {
    /// A function of δ alone, given with its derivative in δ.
    fn of_delta(x: Dual<1>) -> Self;
}

impl Enclosing for Interval {
    fn of_delta(x: Dual<1>) -> Self {
        x.value
    }
}

impl Enclosing for Dual<1> {
    fn of_delta(x: Dual<1>) -> Self {
        x
    }
}

impl Enclosing for Dual<2> {
    fn of_delta(x: Dual<1>) -> Self {
        Dual {
            value: x.value,
            gradient: [x.gradient[0], Interval::point(0.0)],
        }
    }
}

/// The mode's quartic of a design over `δ` and at `u`, in any
/// [`Enclosing`] type (δ its first variable).
pub(crate) trait QuarticSource {
    fn quartic<T: Enclosing>(&self, delta: Interval, u: T) -> Quartic<T>;
}

/// One mode of one design on one system.
struct DesignQuartic<'a> {
    prover: &'a Prover,
    design: &'a EnclosedDesign,
    mode: Mode,
}

impl QuarticSource for DesignQuartic<'_> {
    fn quartic<T: Enclosing>(&self, delta: Interval, u: T) -> Quartic<T> {
        let lift = |x: Interval| T::from(x);
        let flight = self.prover.flight(delta).map(T::of_delta);
        let inertias = self.design.inertias.map(lift);
        match self.mode {
            Mode::Lateral => family::lateral(&inertias, &flight, u, lift(self.design.spin)),
            Mode::Longitudinal => family::longitudinal(&inertias, &flight, u),
        }
    }
}

/// Flight conditions already enclosed, by δ interval: every design's proof
/// bisects the same δ range, so the same intervals recur across a front,
/// and a flight condition (square roots, quotients) costs more than the
/// quartic built from it.
#[derive(Debug, Default)]
struct FlightCache {
    entries: Mutex<HashMap<(u64, u64), FlightCondition<Dual<1>>>>,
}

/// Entries kept before the cache starts afresh (each is about 600 bytes).
const FLIGHT_CACHE_ENTRIES: usize = 8192;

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
            cable_length: (envelope.cable_length.lo, envelope.cable_length.hi),
            flights: Arc::default(),
        }
    }

    /// The flight condition over `delta`, with its derivative in δ.
    fn flight(&self, delta: Interval) -> FlightCondition<Dual<1>> {
        let key = (delta.lo.to_bits(), delta.hi.to_bits());
        let lock = || {
            self.flights
                .entries
                .lock()
                .expect("no panics hold the lock")
        };
        if let Some(flight) = lock().get(&key) {
            return *flight;
        }
        let flight = FlightCondition::new(&self.aero.map(Dual::from), Dual::variable(0, delta));
        let mut entries = lock();
        if entries.len() >= FLIGHT_CACHE_ENTRIES {
            entries.clear();
        }
        entries.insert(key, flight);
        flight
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
        self.prove_within(mode, design, region, BOX_BUDGET)
    }

    /// [`Prover::prove`] with at most `budget` boxes.
    pub fn prove_within(
        &self,
        mode: Mode,
        design: &EnclosedDesign,
        region: &Region,
        budget: u64,
    ) -> ProofReport {
        self.prove_from(mode, design, region, budget, None).0
    }

    /// [`Prover::prove_within`], started on the boxes of `start` (a tiling
    /// of this prover's envelope from an earlier proof) rather than on the
    /// whole envelope; with the tiling this proof was completed on, when
    /// it was proven on boxes of the whole envelope (not for `η`, which is
    /// proven on the cable limits).
    ///
    /// A proof of a like design needs boxes about as fine. Started on them
    /// it skips the coarser boxes above them, each of which failed after
    /// every enclosure was tried, and it halves any that are still too
    /// wide. Which boxes it starts on decides only its cost: it proves
    /// each of them, and together they cover the envelope.
    pub fn prove_from(
        &self,
        mode: Mode,
        design: &EnclosedDesign,
        region: &Region,
        budget: u64,
        start: Option<&Tiling>,
    ) -> (ProofReport, Option<Tiling>) {
        let source = DesignQuartic {
            prover: self,
            design,
            mode,
        };
        let whole = Cell {
            delta: self.delta,
            u: self.inverse_length,
        };
        let root = [Node {
            cell: whole,
            leaves: 1,
        }];
        let recorded: &[Node] = match start {
            Some(tiling) if tiling.whole == whole => &tiling.tree,
            _ => &root,
        };
        let mut tiling = None;
        let (verdict, boxes) = match *region {
            // Each Hurwitz condition is affine in u, or (η − c) a ratio of
            // affine functions of u whose denominator a1a2a3 is positive
            // wherever a2 is at both ends: its least value over a line of
            // constant δ is at one of the two cable limits. So the two
            // edges decide the whole envelope.
            Region::Hurwitz { .. } => {
                let mut test = ConditionTest::new(&source, *region);
                let edge = |u: f64| Cell {
                    delta: whole.delta,
                    u: Interval::point(u),
                };
                let (first, used) = run(&mut test, edge(whole.u.lo), budget);
                match first {
                    Verdict::Proven => {
                        let (second, more) =
                            run(&mut test, edge(whole.u.hi), budget.saturating_sub(used));
                        (second, used + more)
                    }
                    other => (other, used),
                }
            }
            // The shifted quartic's conditions, around the factored Δ3,
            // are cheaper to enclose than its roots, and as sharp.
            Region::Decay { .. } => {
                let mut test = ConditionTest::new(&source, *region);
                let (verdict, boxes, cells) = run_from(&mut test, whole, recorded, budget);
                tiling = cells;
                (verdict, boxes)
            }
            Region::Sector { zeta } => {
                let mut test = RootTest {
                    source: &source,
                    zeta,
                    motion: None,
                    centre_verdict: None,
                    hardest: None,
                    centre_roots: Vec::new(),
                };
                let (verdict, boxes, cells) = run_from(&mut test, whole, recorded, budget);
                tiling = cells;
                (verdict, boxes)
            }
        };
        let at = |cell: Cell| {
            let (delta, u) = cell.centre();
            let (shortest, longest) = self.cable_length;
            (delta, (self.scales.length / u).clamp(shortest, longest))
        };
        let outcome = match verdict {
            Verdict::Proven => Outcome::Proven,
            Verdict::Refuted(cell) => {
                let (drag_to_weight, cable_length) = at(cell);
                Outcome::Refuted {
                    drag_to_weight,
                    cable_length,
                }
            }
            Verdict::Undecided(cell) => {
                let (drag_to_weight, cable_length) = at(cell);
                Outcome::Undecided {
                    drag_to_weight,
                    cable_length,
                }
            }
        };
        let tiling = tiling
            .filter(|_| outcome == Outcome::Proven)
            .map(|tree| Tiling { whole, tree });
        (ProofReport { outcome, boxes }, tiling)
    }
}

/// The boxes of a completed proof, as the tree of its halvings: its leaves
/// tile the prover's envelope. Where a proof of a like design may start
/// ([`Prover::prove_from`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Tiling {
    /// The envelope they tile.
    whole: Cell,
    /// In preorder, its root first.
    tree: Vec<Node>,
}

/// Proves the test on `cell` within `budget` boxes; widths are measured
/// relative to `cell`.
fn run<T: search::BoxTest>(test: &mut T, cell: Cell, budget: u64) -> (Verdict, u64) {
    let mut search = Search::new(test, cell, budget, false);
    let verdict = search.prove(cell);
    (verdict, search.boxes)
}

/// Proves the test on `whole` within `budget` boxes, along the tree
/// `recorded` of an earlier proof on it (a single leaf: from scratch);
/// with the tree of this proof when it was proven.
fn run_from<T: search::BoxTest>(
    test: &mut T,
    whole: Cell,
    recorded: &[Node],
    budget: u64,
) -> (Verdict, u64, Option<Vec<Node>>) {
    let mut search = Search::new(test, whole, budget, true);
    match search.prove_along(recorded, &mut 0) {
        Verdict::Proven => (Verdict::Proven, search.boxes, search.tree),
        other => (other, search.boxes, None),
    }
}
