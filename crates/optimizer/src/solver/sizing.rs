//! The sizing problem as the solver sees it: the problem in the load's own
//! units, its requirements as regions, and the design at one weight
//! fraction and radius restricted to a set of envelope points.
//!
//! Every quantity here is in units of the load itself
//! ([`model::Scales::natural`]): mass `W/g`, length the box's largest
//! dimension, time `√(L/g)`. In them no weight or size a problem file
//! accepts makes a product of coefficients overflow.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use model::family::{self, AeroConstants, Inertias};
use model::{FlightCondition, Mode, Scales, Wheel};

use crate::problem::Problem;
use crate::proof::{Prover, Tiling};
use crate::requirement::Region;
use crate::spin::{SpinSet, feasible_spins};

use super::settings::SolveSettings;

/// A point of the envelope with its flight condition worked out.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CriticalPoint {
    /// δ.
    pub delta: f64,
    /// `u = L/l`.
    pub u: f64,
    /// The flight condition at δ.
    pub flight: FlightCondition,
}

/// A design at one weight fraction and radius, meeting the requirements
/// at a set of envelope points: the cheapest spin there, placed the
/// settings' slack inside the requirement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Candidate {
    /// `w`.
    pub fraction: f64,
    /// `r`, problem units.
    pub radius: f64,
    /// Inertias, load units.
    pub inertias: Inertias<f64>,
    /// The design's `s = H²/A'`, load units.
    pub s: f64,
    /// The cheapest `s` that meets the requirements at the points; `s` is
    /// this times `1 + slack` (or 0).
    pub s_min: f64,
    /// The largest `s` allowed by the tip speed.
    pub s_tip: f64,
    /// Spin energy, load units.
    pub energy: f64,
}

/// The sizing problem with its requirements unpacked.
pub(crate) struct Sizing<'a> {
    pub problem: &'a Problem,
    pub settings: &'a SolveSettings,
    pub scales: Scales,
    pub aero: AeroConstants<f64>,
    pub prover: Prover,
    pub lateral: Vec<Region>,
    pub longitudinal: Vec<Region>,
    /// δ range.
    pub delta: (f64, f64),
    /// `u = L/l` range.
    pub inverse_length: (f64, f64),
    /// Largest rim speed, load units.
    pub max_tip_speed: f64,
    /// Whether both modes' requirements only get harder as the yaw and
    /// pitch inertias grow (see [`Sizing::new`]), which makes the global
    /// search's bounds valid.
    pub monotone: bool,
    pub evaluations: AtomicU64,
    pub proof_boxes: AtomicU64,
    pub proofs: AtomicU64,
    /// The tilings the proofs of designs proven one at a time start from.
    pub tilings: Tilings,
}

/// For each mode and requirement (its index in the mode's list), the tree
/// of boxes of the last proof of it, where the next proof of it starts
/// ([`crate::proof::Prover::prove_from`]). Proofs that run in no fixed
/// order share a frozen copy, which keeps nothing, so that the boxes a
/// proof starts from, and with them the boxes it counts, do not depend on
/// how the threads ran.
#[derive(Debug, Default)]
pub(crate) struct Tilings {
    kept: Mutex<HashMap<(Mode, usize), Arc<Tiling>>>,
    frozen: bool,
}

impl Tilings {
    pub fn get(&self, key: (Mode, usize)) -> Option<Arc<Tiling>> {
        self.lock().get(&key).cloned()
    }

    /// Keeps `tiling` for the next proof of `key`, unless frozen.
    pub fn keep(&self, key: (Mode, usize), tiling: Tiling) {
        if !self.frozen {
            self.lock().insert(key, Arc::new(tiling));
        }
    }

    /// A copy of the tilings kept so far that keeps no more.
    pub fn frozen(&self) -> Tilings {
        Tilings {
            kept: Mutex::new(self.lock().clone()),
            frozen: true,
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<(Mode, usize), Arc<Tiling>>> {
        self.kept.lock().expect("no panics hold the lock")
    }
}

impl<'a> Sizing<'a> {
    pub fn new(problem: &'a Problem, settings: &'a SolveSettings) -> Self {
        let system = &problem.system;
        let scales = Scales::natural(system);
        let aero = AeroConstants::new(system, &scales);
        let env = &problem.envelope;
        // Sized a little inside each requirement; proven against it.
        let slack = settings.requirement_slack;
        let lateral = problem.stability.lateral.regions_within(&scales, slack);
        let longitudinal = problem
            .stability
            .longitudinal
            .regions_within(&scales, slack);
        let a = &system.aero;
        // With Cnβ > 0 and −CYβ > CD, the lateral Hurwitz condition divided
        // by C' decreases in C' at fixed spin, so the spins meeting it
        // shrink as C' grows; with CLα > 0 and Cmα < 0 the longitudinal
        // condition divided by B' decreases in B' (docs/physics.md,
        // "Global optimality").
        let hurwitz_only =
            |regions: &[Region]| regions.iter().all(|r| matches!(r, Region::Hurwitz { .. }));
        let monotone = a.cn_beta > 0.0
            && -a.cy_beta - a.cd > 0.0
            && a.cl_alpha > 0.0
            && a.cm_alpha < 0.0
            && hurwitz_only(&lateral)
            && hurwitz_only(&longitudinal);
        Sizing {
            problem,
            settings,
            scales,
            aero,
            prover: Prover::new(system, env),
            lateral,
            longitudinal,
            delta: (env.drag_to_weight.lo, env.drag_to_weight.hi),
            inverse_length: (
                scales.length / env.cable_length.hi,
                scales.length / env.cable_length.lo,
            ),
            max_tip_speed: problem.wheel.max_tip_speed * scales.time / scales.length,
            monotone,
            evaluations: AtomicU64::new(0),
            proof_boxes: AtomicU64::new(0),
            proofs: AtomicU64::new(0),
            tilings: Tilings::default(),
        }
    }

    pub fn count(&self, n: u64) {
        self.evaluations.fetch_add(n, Ordering::Relaxed);
    }

    /// The envelope point at δ and `u`.
    pub fn point(&self, delta: f64, u: f64) -> CriticalPoint {
        CriticalPoint {
            delta,
            u,
            flight: FlightCondition::new(&self.aero, delta),
        }
    }

    /// The point at δ and cable length `l` (problem units).
    pub fn point_at_length(&self, delta: f64, l: f64) -> CriticalPoint {
        self.point(delta, self.scales.length / l)
    }

    /// The four corners of the envelope: where the search starts.
    pub fn corners(&self) -> Vec<CriticalPoint> {
        let (d, u) = (self.delta, self.inverse_length);
        [d.0, d.1]
            .iter()
            .flat_map(|&delta| [u.0, u.1].map(|u| self.point(delta, u)))
            .collect()
    }

    /// Adds `p` to `set` unless it is there already; whether it was new.
    pub fn learn(&self, set: &mut Vec<CriticalPoint>, p: CriticalPoint) -> bool {
        if set.iter().any(|q| q.delta == p.delta && q.u == p.u) {
            return false;
        }
        set.push(p);
        true
    }

    /// Inertias at weight fraction `w` and radius `r`.
    pub fn inertias(&self, fraction: f64, radius: f64) -> Inertias<f64> {
        family::inertias(
            &self.problem.system,
            self.problem.wheel.shape,
            fraction,
            radius,
            &self.scales,
        )
    }

    /// The largest `s = H²/A'` the tip speed allows.
    pub fn tip_limit(&self, inertias: &Inertias<f64>, radius: f64) -> f64 {
        let r = radius / self.scales.length;
        let h = inertias.polar * self.max_tip_speed / r;
        h * h / inertias.roll
    }

    /// Energy per unit of `s`: `E = s A'/(2 C1)`.
    pub fn energy_per_s(&self, inertias: &Inertias<f64>) -> f64 {
        if inertias.polar > 0.0 {
            0.5 * inertias.roll / inertias.polar
        } else {
            f64::INFINITY
        }
    }

    /// Whether the longitudinal requirements hold at every point of `set`.
    pub fn longitudinal_holds(&self, set: &[CriticalPoint], inertias: &Inertias<f64>) -> bool {
        self.count(set.len() as u64);
        set.iter().all(|p| {
            let q = family::longitudinal(inertias, &p.flight, p.u);
            self.longitudinal.iter().all(|r| r.conditions(&q).hold())
        })
    }

    /// The spins meeting every lateral requirement at every point of `set`,
    /// and the tip speed.
    pub fn lateral_spins(
        &self,
        set: &[CriticalPoint],
        inertias: &Inertias<f64>,
        s_tip: f64,
    ) -> SpinSet {
        let mut spins = SpinSet::up_to(s_tip);
        for p in set {
            for region in &self.lateral {
                self.count(1);
                spins.intersect_with(&feasible_spins(inertias, &p.flight, p.u, region));
                if spins.is_empty() {
                    return spins;
                }
            }
        }
        spins
    }

    /// The cheapest design at `(w, r)` meeting the requirements at `set`.
    pub fn candidate(
        &self,
        set: &[CriticalPoint],
        fraction: f64,
        radius: f64,
    ) -> Option<Candidate> {
        let inertias = self.inertias(fraction, radius);
        if !self.longitudinal_holds(set, &inertias) {
            return None;
        }
        let s_tip = self.tip_limit(&inertias, radius);
        let spins = self.lateral_spins(set, &inertias, s_tip);
        self.cheapest(fraction, radius, inertias, s_tip, &spins)
    }

    /// The design at the smallest spin in `spins`, placed the slack inside.
    pub fn cheapest(
        &self,
        fraction: f64,
        radius: f64,
        inertias: Inertias<f64>,
        s_tip: f64,
        spins: &SpinSet,
    ) -> Option<Candidate> {
        let s_min = spins.min()?;
        let (_, hi) = spins.interval_of(s_min)?;
        // Off the window's lower end, so that a requirement of 0 is met by
        // more than rounding; in the middle of a window narrower than that
        // (where a lightest wheel's last window closes), which still meets
        // every requirement by the slack it was tightened with.
        let s = if s_min > 0.0 {
            (s_min * (1.0 + self.settings.spin_slack)).min(0.5 * (s_min + hi))
        } else {
            0.0
        };
        let energy = if s > 0.0 {
            s * self.energy_per_s(&inertias)
        } else {
            0.0
        };
        energy.is_finite().then_some(Candidate {
            fraction,
            radius,
            inertias,
            s,
            s_min,
            s_tip,
            energy,
        })
    }

    /// The wheel of a candidate, its spin in rad/s.
    pub fn wheel(&self, c: &Candidate) -> Wheel {
        let h = (c.s * c.inertias.roll).sqrt();
        let spin = if c.inertias.polar > 0.0 && h > 0.0 {
            (h / c.inertias.polar / self.scales.time)
                .min(self.problem.wheel.max_tip_speed / c.radius)
        } else {
            0.0
        };
        Wheel {
            shape: self.problem.wheel.shape,
            fraction: c.fraction,
            radius: c.radius,
            spin,
        }
    }
}
