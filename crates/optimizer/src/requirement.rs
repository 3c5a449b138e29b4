//! What a mode must satisfy everywhere in the envelope: one or more
//! requirements, each a kind of margin and its least acceptable value.
//!
//! | kind | value | every root λ of the mode's quartic must… |
//! |---|---|---|
//! | `hurwitz` | `η`, in `[0, 1)` | keep `η = Δ3/(a1a2a3) ≥ η` (Eq. 5 with a margin) |
//! | `decay_rate` | `σ`, 1/s, `≥ 0` | have `Re λ ≤ −σ` |
//! | `half_time` | `t½`, s, `> 0` | have `Re λ ≤ −ln 2/t½` (amplitudes halve within `t½`) |
//! | `damping` | `ζ`, in `[0, 1)` | lie in the sector `|arg(−λ)| ≤ arccos ζ` (a real negative root counts as `ζ = 1`) |
//!
//! Every kind is a Hurwitz test of a transformed quartic
//! ([`stability::regions`]): `η` of the quartic itself, the decay rate of
//! `p(λ − σ)`, the damping ratio through the resultant that vanishes when a
//! root reaches the edge of the sector. [`Region`] is a requirement in
//! the solver's units with the conditions that decide it; written once
//! for any number type, they serve sampling, the spin search and the
//! proofs alike.

use std::fmt;

use model::Scales;
use model::family::Quartic;
use stability::regions::{self, Condition};
use stability::{Interval, Ring};

/// The kinds of margin a requirement can be written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// The normalised Hurwitz margin `η = Δ3/(a1a2a3)`.
    Hurwitz,
    /// The decay rate `σ = −max Re λ`, 1/s.
    DecayRate,
    /// The time to half amplitude `t½ = ln 2/σ`, s.
    HalfTime,
    /// The least damping ratio `ζ = min −Re λ/|λ|`.
    Damping,
}

impl Kind {
    /// Every kind, in the order files and reports list them.
    pub const ALL: [Kind; 4] = [
        Kind::Hurwitz,
        Kind::DecayRate,
        Kind::HalfTime,
        Kind::Damping,
    ];

    /// The key in problem files and reports.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Hurwitz => "hurwitz",
            Kind::DecayRate => "decay_rate",
            Kind::HalfTime => "half_time",
            Kind::Damping => "damping",
        }
    }

    /// The unit of its value: `""` when dimensionless.
    pub fn unit(self) -> &'static str {
        match self {
            Kind::Hurwitz | Kind::Damping => "",
            Kind::DecayRate => "1/s",
            Kind::HalfTime => "s",
        }
    }

    /// What the value means, in words, for messages.
    pub fn describe(self) -> &'static str {
        match self {
            Kind::Hurwitz => "Hurwitz margin η",
            Kind::DecayRate => "decay rate",
            Kind::HalfTime => "time to half amplitude",
            Kind::Damping => "damping ratio",
        }
    }

    /// Whether a larger value is better (all but the half time).
    pub fn larger_is_better(self) -> bool {
        self != Kind::HalfTime
    }
}

impl fmt::Display for Kind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One requirement: a kind and its least (for `half_time`: greatest)
/// acceptable value, in the problem's units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Requirement {
    /// The kind of margin.
    pub kind: Kind,
    /// Its bound, as the file gives it.
    pub value: f64,
}

impl Requirement {
    /// The region of the complex plane the roots must stay in, in the
    /// solver's units of time `scales.time`.
    pub fn region(&self, scales: &Scales) -> Region {
        match self.kind {
            Kind::Hurwitz => Region::Hurwitz { eta: self.value },
            // A decay rate or damping of 0 is plain stability, which the
            // factored Δ3 decides exactly.
            Kind::DecayRate | Kind::HalfTime | Kind::Damping if self.value == 0.0 => {
                Region::Hurwitz { eta: 0.0 }
            }
            // σ in the solver's units is rounded up, so that a proof for it
            // holds for the exact σ too.
            Kind::DecayRate => Region::Decay {
                sigma: (Interval::point(self.value) * Interval::point(scales.time)).hi,
            },
            Kind::HalfTime => {
                let ln2 = std::f64::consts::LN_2;
                let ln2 = Interval::new(ln2.next_down(), ln2.next_up());
                Region::Decay {
                    sigma: (ln2 / Interval::point(self.value) * Interval::point(scales.time)).hi,
                }
            }
            Kind::Damping => Region::Sector { zeta: self.value },
        }
    }

    /// The requirement moved inwards by the relative `slack`: what the
    /// solver sizes for, so that the design it places meets the
    /// requirement by more than rounding, and its proof does not have to
    /// resolve a margin of zero. A bound of 0 of any kind is plain
    /// stability, proven as `Δ3 > 0` ([`Requirement::region`]); it is
    /// sized as `η ≥ slack`, so that a mode at the edge of stability (η
    /// within rounding of 0, as a nearly neutral pitch mode can be) is
    /// sized away from it instead of being placed where no proof can tell.
    /// (As `ζ ≥ slack` it left a sector test no proof could resolve: a
    /// front of 3 points where 30 exist.)
    pub fn tightened(&self, slack: f64) -> Requirement {
        if self.value == 0.0 && self.kind.larger_is_better() {
            return Requirement {
                kind: Kind::Hurwitz,
                value: slack,
            };
        }
        let value = if self.kind.larger_is_better() {
            self.value * (1.0 + slack)
        } else {
            self.value / (1.0 + slack)
        };
        Requirement { value, ..*self }
    }

    /// `value` of a margin in this requirement's terms: `σ` (1/s) becomes
    /// `t½` for a `half_time` requirement; the others are as they are.
    pub fn express(&self, margin: f64) -> f64 {
        match self.kind {
            Kind::HalfTime => half_time(margin),
            _ => margin,
        }
    }

    /// Whether a margin, in this requirement's terms, meets it. NaN never
    /// does.
    pub fn met_by(&self, value: f64) -> bool {
        if self.kind.larger_is_better() {
            value >= self.value
        } else {
            // A half time: the smaller the better; a decaying mode has a
            // finite positive one.
            value <= self.value && value > 0.0
        }
    }
}

/// `t½ = ln 2/σ` for a decay rate `σ` (1/s); `∞` for `σ ≤ 0`.
pub fn half_time(sigma: f64) -> f64 {
    if sigma > 0.0 {
        std::f64::consts::LN_2 / sigma
    } else {
        f64::INFINITY
    }
}

/// The requirements on one mode; all must hold.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeRequirements {
    /// At least one; each kind at most once, in [`Kind::ALL`] order.
    pub list: Vec<Requirement>,
}

impl ModeRequirements {
    /// A single requirement.
    pub fn one(kind: Kind, value: f64) -> Self {
        ModeRequirements {
            list: vec![Requirement { kind, value }],
        }
    }

    /// The requirement of `kind`, if any.
    pub fn get(&self, kind: Kind) -> Option<Requirement> {
        self.list.iter().copied().find(|r| r.kind == kind)
    }

    /// Each requirement's region in the solver's units.
    pub fn regions(&self, scales: &Scales) -> Vec<Region> {
        self.list.iter().map(|r| r.region(scales)).collect()
    }

    /// Each requirement's region, [`Requirement::tightened`] by `slack`.
    pub fn regions_within(&self, scales: &Scales, slack: f64) -> Vec<Region> {
        self.list
            .iter()
            .map(|r| r.tightened(slack).region(scales))
            .collect()
    }
}

/// A requirement as the solver sees it: where every root must lie, in
/// units of time `Scales::time`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Region {
    /// `η ≥ eta`.
    Hurwitz {
        /// The least normalised Hurwitz margin.
        eta: f64,
    },
    /// `Re λ ≤ −sigma`.
    Decay {
        /// The least decay rate, in the solver's units.
        sigma: f64,
    },
    /// Every root in the sector of damping ratio `zeta`.
    Sector {
        /// The least damping ratio, in `(0, 1)`.
        zeta: f64,
    },
}

/// Most conditions a region has.
pub const MAX_CONDITIONS: usize = 6;

/// A region's conditions on one quartic: all must hold.
#[derive(Debug, Clone, Copy)]
pub struct Conditions<T> {
    items: [Condition<T>; MAX_CONDITIONS],
    len: usize,
}

impl<T: Copy> Conditions<T> {
    fn from_slice(items: &[Condition<T>]) -> Self {
        let mut all = [items[0]; MAX_CONDITIONS];
        all[..items.len()].copy_from_slice(items);
        Conditions {
            items: all,
            len: items.len(),
        }
    }

    /// The conditions.
    pub fn as_slice(&self) -> &[Condition<T>] {
        &self.items[..self.len]
    }
}

impl Conditions<f64> {
    /// Whether every condition holds.
    pub fn hold(&self) -> bool {
        self.as_slice().iter().all(Condition::holds)
    }
}

impl Region {
    /// The conditions on `quartic` that decide this region, for any number
    /// type. For [`Region::Sector`] they decide it only together with one
    /// member of a connected set known to be inside ([`Region::contains`]).
    pub fn conditions<T: Ring>(&self, quartic: &Quartic<T>) -> Conditions<T> {
        let k = T::from_f64;
        match *self {
            // A requirement of 0 asks for asymptotic stability: the
            // boundary itself fails.
            Region::Hurwitz { eta } => Conditions::from_slice(&regions::hurwitz_conditions(
                &quartic.a,
                quartic.delta3,
                k(eta),
                eta == 0.0,
            )),
            Region::Decay { sigma } => Conditions::from_slice(&regions::decay_conditions(
                &quartic.a,
                quartic.delta3,
                k(sigma),
                sigma == 0.0,
            )),
            Region::Sector { zeta } => Conditions::from_slice(&regions::damping_conditions(
                &quartic.a,
                quartic.delta3,
                k(zeta),
            )),
        }
    }

    /// Whether every root of the quartic lies in the region, judged in `f64`
    /// (for sampling and for classifying spins; proofs do not use it).
    pub fn contains(&self, quartic: &Quartic<f64>) -> bool {
        match *self {
            Region::Sector { zeta } => {
                let r = regions::sector_polynomial(&quartic.a, (1.0 - zeta * zeta).sqrt());
                regions::routh_positive(&r)
            }
            _ => self.conditions(quartic).hold(),
        }
    }

    /// The degree in the spin variable `s` of the region's conditions on
    /// the lateral quartic (whose coefficients are affine in `s`).
    pub fn spin_degree(&self) -> usize {
        match self {
            Region::Hurwitz { .. } | Region::Decay { .. } => 2,
            Region::Sector { .. } => 5,
        }
    }
}
