//! The coupled sizing problem as the search sees it: the design at one
//! weight fraction and set of coordinates, meeting the requirements at a
//! set of envelope points with the least spin, and its check on a grid.
//!
//! Everything is computed in units of the load itself
//! ([`model::Scales::natural`]), like the pitch-axis solver.
//!
//! **The spin variable.** At fixed weight, radius and axis, every
//! coefficient of the coupled polynomial is affine in `H²`: its spin terms
//! are `hy²`, `hz²`, `β²` and `αγ`, each `H²` times a constant of the axis
//! and the inertia tensor. Written in `x = (H/H_tip)² = (ω1/ω_tip)²`, the
//! square of the spin as a fraction of the tip-speed limit,
//! `p(λ; x) = p0(λ) + x·(p_tip(λ) − p0(λ))` exactly, with `p0` at rest and
//! `p_tip` at the limit. The spins meeting a requirement at one envelope
//! point are then a finite union of intervals of `x`
//! ([`stability::affine_family`]), and the cheapest design, `E = x·E_tip`,
//! is the least `x` in their intersection over the points.

use std::sync::atomic::{AtomicU64, Ordering};

use model::coupled::{CoupledMass, SpinAxis, coupled_polynomial};
use model::family::{self, AeroConstants};
use model::{FlightCondition, Mode, Scales, Wheel};
use stability::affine_family::{RootRegion, admissible_parameters};

use crate::envelope::{self, GridSize};
use crate::problem::{Envelope, Problem, Range};
use crate::proof::Prover;
use crate::requirement::{Region, Requirement};
use crate::solver::SolveSettings;
use crate::spin::{SpinSet, feasible_spins};

use super::axes::{AxisSpace, Coords, RADIUS};

/// The largest `x = (ω1/ω_tip)²` the spin sets are computed up to: beyond
/// the tip speed, so that the lightest wheel's search sees how far a
/// design is from it.
pub(crate) const SPIN_CAP: f64 = 64.0;

/// How far inside each requirement designs are placed: relatively, on the
/// decay rate or damping ratio (plus this times 10⁻³ in the load's units,
/// so that a requirement of 0 gets a margin too). Proofs need a margin;
/// it costs about as much in energy. The sampled check asks half of it.
pub(crate) const DESIGN_MARGIN: f64 = 1e-6;

/// A point of the envelope with its flight condition worked out.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Point {
    pub delta: f64,
    /// `u = L/l`.
    pub u: f64,
    pub flight: FlightCondition,
}

/// A requirement on the coupled motion, as the sizing, the check and the
/// proof see it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CoupledRequirement {
    pub requirement: Requirement,
    /// Tightened by [`DESIGN_MARGIN`], for the sizing.
    pub sizing: RootRegion,
    /// Tightened by half of it, for the sampled check.
    pub check: RootRegion,
}

fn root_region(region: &Region) -> RootRegion {
    match *region {
        Region::Decay { sigma } => RootRegion::LeftOf { sigma },
        // A requirement of 0 is stability itself.
        Region::Hurwitz { .. } => RootRegion::LeftOf { sigma: 0.0 },
        Region::Sector { zeta } => RootRegion::Sector { zeta },
    }
}

fn tightened(region: RootRegion, by: f64) -> RootRegion {
    let more = |x: f64| x + by * (x + 1e-3);
    match region {
        RootRegion::LeftOf { sigma } => RootRegion::LeftOf { sigma: more(sigma) },
        RootRegion::Sector { zeta } => RootRegion::Sector { zeta: more(zeta) },
    }
}

/// A design at one weight fraction and set of coordinates: the least spin
/// meeting the requirements at a set of envelope points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Design {
    pub fraction: f64,
    pub coords: Coords,
    pub axis: SpinAxis,
    /// `r`, problem units.
    pub radius: f64,
    /// The largest radius at this axis: the file's, or the box's.
    pub radius_limit: f64,
    /// The least `x = (ω1/ω_tip)²` meeting the requirements at the points,
    /// `∞` when none up to [`SPIN_CAP`] does.
    pub x_min: f64,
    /// `ω_tip = v_tip/r`, rad/s.
    pub tip_spin: f64,
    /// `½ C1 ω_tip²`, problem units.
    pub tip_energy: f64,
}

impl Design {
    /// Whether the least spin is within the tip speed.
    pub fn feasible(&self) -> bool {
        self.x_min <= 1.0
    }

    /// `E = x·E_tip`, problem units; `∞` when infeasible.
    pub fn energy(&self) -> f64 {
        if self.feasible() {
            self.x_min * self.tip_energy
        } else {
            f64::INFINITY
        }
    }

    /// The wheel, its spin in rad/s (never beyond the tip speed).
    pub fn wheel(&self, shape: model::WheelShape) -> Wheel {
        Wheel {
            shape,
            fraction: self.fraction,
            radius: self.radius,
            spin: (self.x_min.max(0.0).sqrt() * self.tip_spin).min(self.tip_spin),
        }
    }
}

/// The sizing problem with its requirements unpacked.
pub(crate) struct CoupledSizing<'a> {
    pub problem: &'a Problem,
    pub settings: &'a SolveSettings,
    pub scales: Scales,
    pub aero: AeroConstants<f64>,
    pub prover: Prover,
    pub space: AxisSpace,
    pub requirements: Vec<CoupledRequirement>,
    /// Along the pitch axis, the lateral and longitudinal requirements
    /// the file also states.
    pub lateral: Vec<Region>,
    pub longitudinal: Vec<Region>,
    pub delta: (f64, f64),
    pub inverse_length: (f64, f64),
    pub evaluations: AtomicU64,
    pub proof_boxes: AtomicU64,
    pub proofs: AtomicU64,
}

impl<'a> CoupledSizing<'a> {
    pub fn new(problem: &'a Problem, settings: &'a SolveSettings) -> Self {
        let system = &problem.system;
        let scales = Scales::natural(system);
        let env = &problem.envelope;
        let requirements = problem
            .stability
            .coupled
            .iter()
            .flat_map(|c| &c.list)
            .map(|&requirement| {
                let region = root_region(&requirement.region(&scales));
                CoupledRequirement {
                    requirement,
                    sizing: tightened(region, DESIGN_MARGIN),
                    check: tightened(region, 0.5 * DESIGN_MARGIN),
                }
            })
            .collect();
        CoupledSizing {
            problem,
            settings,
            scales,
            aero: AeroConstants::new(system, &scales),
            prover: Prover::new(system, env),
            space: AxisSpace::new(&problem.wheel.axis),
            requirements,
            lateral: problem.stability.lateral.regions(&scales),
            longitudinal: problem.stability.longitudinal.regions(&scales),
            delta: (env.drag_to_weight.lo, env.drag_to_weight.hi),
            inverse_length: (
                scales.length / env.cable_length.hi,
                scales.length / env.cable_length.lo,
            ),
            evaluations: AtomicU64::new(0),
            proof_boxes: AtomicU64::new(0),
            proofs: AtomicU64::new(0),
        }
    }

    pub fn count(&self, n: u64) {
        self.evaluations.fetch_add(n, Ordering::Relaxed);
    }

    pub fn record_proof(&self, boxes: u64) {
        self.proof_boxes.fetch_add(boxes, Ordering::Relaxed);
        self.proofs.fetch_add(1, Ordering::Relaxed);
    }

    /// The envelope point at δ and `u`.
    pub fn point(&self, delta: f64, u: f64) -> Point {
        Point {
            delta,
            u,
            flight: FlightCondition::new(&self.aero, delta),
        }
    }

    /// The four corners of the envelope: where the search starts.
    pub fn corners(&self) -> Vec<Point> {
        let (d, u) = (self.delta, self.inverse_length);
        [d.0, d.1]
            .iter()
            .flat_map(|&delta| [u.0, u.1].map(|u| self.point(delta, u)))
            .collect()
    }

    /// Adds `p` to `set` unless it is there already; whether it was new.
    pub fn learn(&self, set: &mut Vec<Point>, p: Point) -> bool {
        if set.iter().any(|q| q.delta == p.delta && q.u == p.u) {
            return false;
        }
        set.push(p);
        true
    }

    /// The design at `fraction` and `coords` meeting the requirements at
    /// the points of `set` with the least spin; `None` when no radius the
    /// file allows fits in the box at that axis.
    pub fn evaluate(&self, set: &[Point], fraction: f64, coords: Coords) -> Option<Design> {
        let system = &self.problem.system;
        let bounds = &self.problem.wheel;
        let axis = self.space.axis(&coords);
        let e = axis.unit_vector();
        let radius_limit = bounds.radius.hi.min(system.load.max_wheel_radius_about(e));
        if radius_limit < bounds.radius.lo {
            return None;
        }
        let radius = bounds.radius.lo + coords[RADIUS] * (radius_limit - bounds.radius.lo);
        let tip_spin = bounds.max_tip_speed / radius;
        let at_tip = Wheel {
            shape: bounds.shape,
            fraction,
            radius,
            spin: tip_spin,
        };
        let tip = CoupledMass::in_units(system, &at_tip, e, &self.scales);
        let rest = CoupledMass { h: [0.0; 3], ..tip };
        let tip_momentum2: f64 = tip.h.iter().map(|c| c * c).sum();
        let pitch_modes =
            axis == SpinAxis::Pitch && !(self.lateral.is_empty() && self.longitudinal.is_empty());
        let inertias = family::inertias(system, bounds.shape, fraction, radius, &self.scales);
        let mut spins = SpinSet::up_to(SPIN_CAP);
        for p in set {
            self.count(1);
            let p0 = coupled_polynomial(&rest, &p.flight, p.u);
            let p_tip = coupled_polynomial(&tip, &p.flight, p.u);
            let p1: [f64; 9] = std::array::from_fn(|k| p_tip[k] - p0[k]);
            for r in &self.requirements {
                let meeting = admissible_parameters(&p0, &p1, &r.sizing, SPIN_CAP);
                spins.intersect_with(&SpinSet::from_intervals(meeting));
            }
            if pitch_modes {
                spins.intersect_with(&self.pitch_spins(p, &inertias, tip_momentum2));
            }
            if spins.is_empty() {
                break;
            }
        }
        Some(Design {
            fraction,
            coords,
            axis,
            radius,
            radius_limit,
            x_min: spins.min().unwrap_or(f64::INFINITY),
            tip_spin,
            tip_energy: system.mass(&at_tip).spin_energy(),
        })
    }

    /// The points of `set` that nearly decide `d`: where the least spin
    /// meeting the requirements is at least half of `d`'s. The next weight's
    /// search starts from them alone; any other point it then misses is
    /// learned again by the check on the grid.
    pub fn deciding(&self, set: &[Point], d: &Design) -> Vec<Point> {
        set.iter()
            .copied()
            .filter(|p| {
                self.evaluate(std::slice::from_ref(p), d.fraction, d.coords)
                    .is_some_and(|alone| alone.x_min >= 0.5 * d.x_min)
            })
            .collect()
    }

    /// Along the pitch axis, the `x` meeting the file's lateral and
    /// longitudinal requirements at `p`: the lateral spins come in
    /// `s = H²/A'`, which is `x·H_tip²/A'`.
    fn pitch_spins(
        &self,
        p: &Point,
        inertias: &family::Inertias<f64>,
        tip_momentum2: f64,
    ) -> SpinSet {
        let q = family::longitudinal(inertias, &p.flight, p.u);
        if !self.longitudinal.iter().all(|r| r.conditions(&q).hold()) {
            return SpinSet::empty();
        }
        let mut spins = SpinSet::up_to(SPIN_CAP);
        let per_x = tip_momentum2 / inertias.roll;
        for region in &self.lateral {
            let lateral = feasible_spins(inertias, &p.flight, p.u, region);
            let in_x = lateral.intervals().iter().map(|&(lo, hi)| {
                if per_x > 0.0 {
                    (lo / per_x, hi / per_x)
                } else {
                    // No spin is possible: only x = 0, if s = 0 is allowed.
                    (0.0, if lo == 0.0 { 0.0 } else { -1.0 })
                }
            });
            spins.intersect_with(&SpinSet::from_intervals(in_x.filter(|&(lo, hi)| lo <= hi)));
        }
        spins
    }

    /// Checks `d` on the sampling grid, learning the worst point of each
    /// requirement it misses there; whether any was learned. Each coupled
    /// margin's lowest grid point is refined within its neighbouring
    /// cells, as the certificate's denser search will (a minimum between
    /// grid points, on an edge of the envelope, is common).
    pub fn sampled_check(&self, set: &mut Vec<Point>, d: &Design) -> bool {
        let system = &self.problem.system;
        let wheel = d.wheel(self.problem.wheel.shape);
        let e = d.axis.unit_vector();
        let mass = CoupledMass::in_units(system, &wheel, e, &self.scales);
        let pitch = d.axis == SpinAxis::Pitch;
        let inertias = family::inertias(
            system,
            wheel.shape,
            wheel.fraction,
            wheel.radius,
            &self.scales,
        );
        let s = if inertias.roll > 0.0 {
            let h = inertias.polar * wheel.spin * self.scales.time;
            h * h / inertias.roll
        } else {
            0.0
        };
        let grid = self.settings.grid;
        let (n, m) = (grid.drag_to_weight, grid.cable_length);
        let lerp = |(lo, hi): (f64, f64), i: usize, n: usize| {
            if i + 1 == n {
                hi
            } else {
                lo + (hi - lo) * i as f64 / (n - 1) as f64
            }
        };
        let margins = |delta: f64, u: f64| -> Vec<f64> {
            let flight = FlightCondition::new(&self.aero, delta);
            let p = coupled_polynomial(&mass, &flight, u);
            let roots = stability::try_roots(&p).ok();
            self.requirements
                .iter()
                .map(|r| {
                    let margin = roots.as_ref().map_or(f64::NEG_INFINITY, |roots| {
                        roots
                            .iter()
                            .map(|root| r.check.margin(root.value))
                            .fold(f64::INFINITY, f64::min)
                    });
                    if margin.is_nan() {
                        f64::NEG_INFINITY
                    } else {
                        margin
                    }
                })
                .collect()
        };
        // For each coupled requirement, its lowest grid point (i, j).
        let mut lowest: Vec<(f64, usize, usize)> =
            vec![(f64::INFINITY, 0, 0); self.requirements.len()];
        let modes: Vec<(Mode, &Region)> = self
            .lateral
            .iter()
            .map(|r| (Mode::Lateral, r))
            .chain(self.longitudinal.iter().map(|r| (Mode::Longitudinal, r)))
            .collect();
        let mut missed: Vec<Option<(f64, f64)>> = vec![None; modes.len()];
        for i in 0..n {
            let delta = lerp(self.delta, i, n);
            let flight = FlightCondition::new(&self.aero, delta);
            for j in 0..m {
                let u = lerp(self.inverse_length, j, m);
                for (k, margin) in margins(delta, u).into_iter().enumerate() {
                    if margin < lowest[k].0 {
                        lowest[k] = (margin, i, j);
                    }
                }
                if pitch {
                    let lateral = family::lateral(&inertias, &flight, u, s);
                    let longitudinal = family::longitudinal(&inertias, &flight, u);
                    for (k, (mode, region)) in modes.iter().enumerate() {
                        let q = if *mode == Mode::Lateral {
                            &lateral
                        } else {
                            &longitudinal
                        };
                        if missed[k].is_none() && !region.contains(q) {
                            missed[k] = Some((delta, u));
                        }
                    }
                }
            }
        }
        self.count((n * m) as u64);
        let mut learned = false;
        for (k, &(margin, i, j)) in lowest.iter().enumerate() {
            let around = |range: (f64, f64), c: usize, n: usize| {
                let (a, b) = (
                    lerp(range, c.saturating_sub(1), n),
                    lerp(range, (c + 1).min(n - 1), n),
                );
                Range {
                    lo: a.min(b),
                    hi: a.max(b),
                }
            };
            let u_range = around(self.inverse_length, j, m);
            let cells = Envelope {
                drag_to_weight: around(self.delta, i, n),
                cable_length: Range {
                    lo: self.scales.length / u_range.hi,
                    hi: self.scales.length / u_range.lo,
                },
            };
            let f = |delta: f64, l: f64| margins(delta, self.scales.length / l)[k];
            let small = GridSize {
                drag_to_weight: 3,
                cable_length: 3,
            };
            let refined = envelope::minimize_refining(&cells, small, 1, &f);
            self.count(refined.evaluations);
            let at = refined.point;
            if at.value < 0.0 {
                learned |= self.learn(
                    set,
                    self.point(at.drag_to_weight, self.scales.length / at.cable_length),
                );
            } else if margin < 0.0 {
                learned |= self.learn(
                    set,
                    self.point(lerp(self.delta, i, n), lerp(self.inverse_length, j, m)),
                );
            }
        }
        for (delta, u) in missed.into_iter().flatten() {
            learned |= self.learn(set, self.point(delta, u));
        }
        learned
    }
}
