//! The Pareto front between wheel weight and spin energy (DESIGN §3).
//!
//! For a fixed weight fraction `w` and radius `r`, the spins meeting the
//! lateral margin everywhere in the envelope form one interval of
//! `s = H²/A'` ([`crate::spin`]): its lower end, the largest over the
//! envelope of each point's lower end, is the cheapest spin, and the
//! energy is `E = s A'/(2 C1)`. Over `r` the energy is minimised by a scan
//! of the radius range, refined with Brent's method on the best bracket
//! and by bisection onto any feasibility boundary (tip speed, too fast a
//! spin, the longitudinal margin). Over `w` the lightest feasible wheel is
//! found by bisection, and the front is an ε-constraint sweep of wheel
//! weight from it to the heaviest allowed, each point started from its
//! neighbour's radius.
//!
//! Worst cases over the envelope are found by the exchange method: the
//! searches above see only the envelope points found critical so far, and
//! each answer is then checked over the whole continuous envelope (grid
//! and refinement, [`crate::envelope`]); a point it missed is learned and
//! the answer sought again. Every front point is finally certified — each
//! mode's worst margin over the continuous envelope, confirmed on a grid
//! ten times denser — on another thread while the sweep goes on.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use argmin::core::{CostFunction, Executor};
use argmin::solver::brent::BrentOpt;
use model::{MassProperties, Mode, Wheel};
use stability::quartic_eta;

use crate::cable::{StableCables, stable_cable_lengths};
use crate::envelope::{self, EnvelopePoint, GridSize};
use crate::problem::{MarginRequirement, Problem};
use crate::spin::lateral_spin_interval;

/// How the front is computed. Every field has a sensible default.
#[derive(Debug, Clone, PartialEq)]
pub struct SolveSettings {
    /// Pareto points to report (the problem file's `front.points` unless overridden).
    pub points: usize,
    /// Envelope grid of the solver; certificates use one ten times denser per axis.
    pub grid: GridSize,
    /// Radii scanned per weight before refining.
    pub radius_scan: usize,
    /// Relative accuracy of the lightest feasible wheel weight.
    pub weight_tolerance: f64,
}

impl Default for SolveSettings {
    fn default() -> Self {
        SolveSettings {
            points: 30,
            grid: GridSize::default(),
            radius_scan: 17,
            weight_tolerance: 1e-10,
        }
    }
}

impl SolveSettings {
    /// The settings for a problem: its `front.points`, defaults otherwise.
    pub fn for_problem(problem: &Problem) -> Self {
        SolveSettings {
            points: problem.front.points,
            ..SolveSettings::default()
        }
    }
}

/// A constraint that holds with equality at a design.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Active {
    /// The lateral margin's worst case equals its requirement.
    LateralMargin,
    /// The longitudinal margin's worst case equals its requirement.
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
        }
    }
}

/// Each mode's worst-case margin over the continuous envelope and where it
/// occurs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Certificate {
    /// Lateral worst case.
    pub lateral: EnvelopePoint,
    /// Longitudinal worst case.
    pub longitudinal: EnvelopePoint,
}

impl Certificate {
    /// The worst case of `mode`.
    pub fn of(&self, mode: Mode) -> EnvelopePoint {
        match mode {
            Mode::Lateral => self.lateral,
            Mode::Longitudinal => self.longitudinal,
        }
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
    /// Worst-case margins, certified on the dense grid.
    pub certificate: Certificate,
    /// The constraints that hold with equality.
    pub active: Vec<Active>,
}

/// Why a problem has no feasible design.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnosis {
    /// The mode that cannot be made to meet its requirement.
    pub mode: Mode,
    /// Where in the envelope the best design found still fails, with the
    /// margin there.
    pub worst: EnvelopePoint,
    /// The best worst-case margin any allowed wheel reaches.
    pub best_margin: f64,
    /// The margin required.
    pub required: f64,
    /// The wheel that reaches `best_margin`.
    pub best_wheel: Wheel,
    /// For the longitudinal mode: at each end of the D/W range, the cable
    /// lengths that meet the requirement with the best wheel; empty otherwise.
    pub stable_cables: Vec<(f64, StableCables)>,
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

/// What [`solve`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Optimal or infeasible, with a reason.
    pub status: Status,
    /// The front, lightest wheel first; empty when infeasible.
    pub points: Vec<FrontPoint>,
    /// Margin evaluations spent (one per quartic margin or spin interval).
    pub margin_evaluations: u64,
    /// Wall time of the solve.
    pub seconds: f64,
}

/// The solver could not start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// The requirement kind has no solver yet.
    #[error(
        "stability.{mode}: the solver supports only `hurwitz` requirements so far; `check`, `curves` and `modes` accept the others"
    )]
    UnsupportedRequirement {
        /// `"lateral"` or `"longitudinal"`.
        mode: &'static str,
    },
}

/// The minimum-energy design at one weight fraction and radius.
#[derive(Debug, Clone, Copy, PartialEq)]
struct AtRadius {
    radius: f64,
    /// Cheapest `s = H²/A'` meeting the lateral margin everywhere.
    s: f64,
    /// `min(s_tip, s_hi)/s − 1` and the longitudinal excess, as one number
    /// that is non-negative exactly when the design is feasible.
    slack: f64,
    energy: f64,
    mass: MassProperties,
    /// Where the envelope decided `s`, `s_hi` and the longitudinal margin.
    critical: [EnvelopePoint; 3],
}

impl AtRadius {
    fn feasible(&self) -> bool {
        self.slack >= 0.0
    }
}

/// A point of the envelope with its flight condition worked out.
#[derive(Debug, Clone, Copy)]
struct CriticalPoint {
    flight: model::FlightCondition,
    cable_length: f64,
}

/// Where the envelope's worst case is looked for: everywhere (grid and
/// refinement), or only at points known to have been critical. The
/// solver works with the second and checks with the first: the exchange
/// method of semi-infinite programming. A design optimal over a subset of
/// the envelope that is feasible over all of it, with the same energy, is
/// optimal over all of it, because fewer constraints can only lower the
/// optimum.
#[derive(Clone, Copy)]
enum Scope<'s> {
    Envelope,
    Points(&'s [CriticalPoint]),
}

/// The sizing problem with its requirements unpacked.
struct Sizing<'a> {
    problem: &'a Problem,
    settings: &'a SolveSettings,
    lateral_min: f64,
    longitudinal_min: f64,
    evaluations: AtomicU64,
}

fn hurwitz_threshold(req: &MarginRequirement, mode: &'static str) -> Result<f64, SolveError> {
    match req {
        MarginRequirement::Hurwitz(c) => Ok(*c),
        _ => Err(SolveError::UnsupportedRequirement { mode }),
    }
}

/// Rounds of the exchange method before giving up on a weight.
const EXCHANGE_ROUNDS: usize = 50;

impl<'a> Sizing<'a> {
    fn new(problem: &'a Problem, settings: &'a SolveSettings) -> Result<Self, SolveError> {
        Ok(Sizing {
            problem,
            settings,
            lateral_min: hurwitz_threshold(&problem.stability.lateral, "lateral")?,
            longitudinal_min: hurwitz_threshold(&problem.stability.longitudinal, "longitudinal")?,
            evaluations: AtomicU64::new(0),
        })
    }

    fn count(&self, n: u64) {
        self.evaluations.fetch_add(n, Ordering::Relaxed);
    }

    fn wheel(&self, fraction: f64, radius: f64, spin: f64) -> Wheel {
        Wheel {
            shape: self.problem.wheel.shape,
            fraction,
            radius,
            spin,
        }
    }

    fn minimize<F: envelope::EnvelopeFn>(&self, grid: GridSize, f: &F) -> EnvelopePoint {
        let found = envelope::minimize(&self.problem.system, &self.problem.envelope, grid, f);
        self.count(found.evaluations);
        found.point
    }

    /// The smallest value of `f` within `scope`.
    fn lowest<F: envelope::EnvelopeFn>(&self, scope: Scope, f: &F) -> EnvelopePoint {
        match scope {
            Scope::Envelope => self.minimize(self.settings.grid, f),
            Scope::Points(points) => {
                self.count(points.len() as u64);
                points
                    .iter()
                    .map(|p| EnvelopePoint {
                        value: f.along(p.flight)(p.cable_length),
                        drag_to_weight: p.flight.drag_to_weight,
                        cable_length: p.cable_length,
                    })
                    .min_by(|a, b| a.value.total_cmp(&b.value))
                    .expect("a scope holds at least one point")
            }
        }
    }

    /// The corners of the envelope: where the search for critical points starts.
    fn corners(&self) -> Vec<CriticalPoint> {
        let env = &self.problem.envelope;
        [env.drag_to_weight.lo, env.drag_to_weight.hi]
            .iter()
            .flat_map(|&delta| {
                let flight = self.problem.system.flight(delta);
                [env.cable_length.lo, env.cable_length.hi].map(|cable_length| CriticalPoint {
                    flight,
                    cable_length,
                })
            })
            .collect()
    }

    /// Adds the points that decided `truth` to `set`; whether any was new.
    fn learn(&self, set: &mut Vec<CriticalPoint>, truth: &AtRadius) -> bool {
        let mut added = false;
        for p in truth.critical {
            let known = set.iter().any(|q| {
                q.flight.drag_to_weight == p.drag_to_weight && q.cable_length == p.cable_length
            });
            if !known {
                set.push(CriticalPoint {
                    flight: self.problem.system.flight(p.drag_to_weight),
                    cable_length: p.cable_length,
                });
                added = true;
            }
        }
        added
    }

    /// Worst-case margin of `mode` for a wheel, certified on the dense grid.
    fn certified(&self, mode: Mode, wheel: &Wheel) -> EnvelopePoint {
        let mass = self.problem.system.mass(wheel);
        let (system, envelope, grid) = (
            &self.problem.system,
            &self.problem.envelope,
            self.settings.grid,
        );
        let found = envelope::minimize_certified(
            system,
            envelope,
            grid,
            &envelope::QuarticEta { mode, mass },
        );
        self.count(found.evaluations);
        found.point
    }

    /// The longitudinal worst case, which depends on the wheel only through `B'`.
    fn longitudinal_worst(&self, scope: Scope, mass: &MassProperties) -> EnvelopePoint {
        let margin = envelope::QuarticEta {
            mode: Mode::Longitudinal,
            mass: *mass,
        };
        self.lowest(scope, &margin)
    }

    /// The cheapest lateral spin at `(w, r)` and how feasible it is.
    fn at_radius(&self, scope: Scope, fraction: f64, radius: f64) -> AtRadius {
        let bounds = &self.problem.wheel;
        let mass = self.problem.system.mass(&self.wheel(fraction, radius, 0.0));
        let c = self.lateral_min;
        // Largest lower end over the envelope (a minimum of its negative) …
        let mut lo_at = self.lowest(scope, &|flight: &model::FlightCondition, l: f64| {
            -lateral_spin_interval(&mass, flight, l, c).lo
        });
        lo_at.value = -lo_at.value;
        // … and smallest upper end.
        let hi_at = self.lowest(scope, &|flight: &model::FlightCondition, l: f64| {
            lateral_spin_interval(&mass, flight, l, c).hi
        });
        let lon_at = self.longitudinal_worst(scope, &mass);
        let (s_lo, s_hi) = (lo_at.value, hi_at.value);
        let h_tip = mass.c1 * bounds.max_tip_speed / radius;
        let s_tip = h_tip * h_tip / mass.a_roll;
        let longitudinal = lon_at.value - self.longitudinal_min;
        let s = s_lo.max(0.0);
        let spin_slack = if s > 0.0 {
            s_tip.min(s_hi) / s - 1.0
        } else if s_hi >= 0.0 {
            1.0
        } else {
            -1.0
        };
        let slack = if s.is_finite() {
            spin_slack.min(longitudinal)
        } else {
            -1.0
        };
        let energy = if mass.c1 > 0.0 {
            0.5 * s * mass.a_roll / mass.c1
        } else if s > 0.0 {
            f64::INFINITY
        } else {
            0.0
        };
        AtRadius {
            radius,
            s,
            slack: if slack.is_nan() { -1.0 } else { slack },
            energy,
            mass,
            critical: [lo_at, hi_at, lon_at],
        }
    }

    fn radii(&self) -> Vec<f64> {
        let r = &self.problem.wheel.radius;
        let n = self.settings.radius_scan.max(2);
        (0..n)
            .map(|i| {
                if i + 1 == n {
                    r.hi
                } else {
                    r.lo + (r.hi - r.lo) * i as f64 / (n - 1) as f64
                }
            })
            .collect()
    }

    /// The most feasible radius at weight fraction `w`: the scan's best,
    /// refined by Brent on the slack.
    fn best_slack(&self, scope: Scope, fraction: f64) -> AtRadius {
        let scan: Vec<AtRadius> = self
            .radii()
            .iter()
            .map(|&r| self.at_radius(scope, fraction, r))
            .collect();
        let k = (0..scan.len())
            .max_by(|&a, &b| scan[a].slack.total_cmp(&scan[b].slack))
            .unwrap_or(0);
        let lo = scan[k.saturating_sub(1)].radius;
        let hi = scan[(k + 1).min(scan.len() - 1)].radius;
        let refined = self.brent_on_radius(scope, fraction, lo, hi, |d| -d.slack);
        match refined {
            Some(d) if d.slack > scan[k].slack => d,
            _ => scan[k],
        }
    }

    /// Minimises `objective` of the design over radii in `[lo, hi]` with
    /// Brent's method.
    fn brent_on_radius(
        &self,
        scope: Scope,
        fraction: f64,
        lo: f64,
        hi: f64,
        objective: impl Fn(&AtRadius) -> f64,
    ) -> Option<AtRadius> {
        if hi <= lo {
            return None;
        }
        struct OnRadius<'s, 'p, 'c, G> {
            sizing: &'s Sizing<'p>,
            scope: Scope<'c>,
            fraction: f64,
            objective: G,
        }
        impl<G: Fn(&AtRadius) -> f64> CostFunction for OnRadius<'_, '_, '_, G> {
            type Param = f64;
            type Output = f64;
            fn cost(&self, r: &f64) -> Result<f64, argmin::core::Error> {
                let v = (self.objective)(&self.sizing.at_radius(self.scope, self.fraction, *r));
                Ok(if v.is_nan() {
                    f64::MAX
                } else {
                    v.clamp(-f64::MAX, f64::MAX)
                })
            }
        }
        let solver = BrentOpt::new(lo, hi).set_tolerance(1e-10, 1e-12 * hi);
        let problem = OnRadius {
            sizing: self,
            scope,
            fraction,
            objective,
        };
        let result = Executor::new(problem, solver)
            .configure(|state| state.max_iters(100))
            .run()
            .ok()?;
        result
            .state
            .best_param
            .map(|r| self.at_radius(scope, fraction, r))
    }

    /// The feasibility boundary between a feasible and an infeasible radius.
    fn feasibility_boundary(
        &self,
        scope: Scope,
        fraction: f64,
        feasible: AtRadius,
        infeasible: f64,
    ) -> AtRadius {
        let (mut good, mut bad) = (feasible, infeasible);
        for _ in 0..100 {
            if (good.radius - bad).abs() <= 1e-13 * bad.abs().max(good.radius.abs()) {
                break;
            }
            let mid = self.at_radius(scope, fraction, 0.5 * (good.radius + bad));
            if mid.feasible() {
                good = mid;
            } else {
                bad = mid.radius;
            }
        }
        good
    }

    /// The minimum-energy feasible design at weight fraction `w` within
    /// `scope`, or `None`. `hint` is the neighbouring front point's radius
    /// (continuation): it joins the scan.
    fn min_energy(&self, scope: Scope, fraction: f64, hint: Option<f64>) -> Option<AtRadius> {
        let mut radii = self.radii();
        if let Some(r) = hint {
            let at = radii.partition_point(|&x| x < r);
            if radii.get(at) != Some(&r) {
                radii.insert(at, r);
            }
        }
        let scan: Vec<AtRadius> = radii
            .iter()
            .map(|&r| self.at_radius(scope, fraction, r))
            .collect();
        let best = (0..scan.len())
            .filter(|&k| scan[k].feasible())
            .min_by(|&a, &b| scan[a].energy.total_cmp(&scan[b].energy))?;
        if scan[best].energy == 0.0 {
            return Some(scan[best]);
        }
        let mut candidate = scan[best];
        let mut consider = |d: AtRadius| {
            if d.feasible() && d.energy < candidate.energy {
                candidate = d;
            }
        };
        // Each side of the best scan point: Brent inside the feasible part,
        // and the feasibility boundary itself when the side is infeasible.
        for side in [
            best.checked_sub(1),
            Some(best + 1).filter(|&k| k < scan.len()),
        ] {
            let Some(k) = side else { continue };
            let (near, far) = (scan[best].radius, scan[k].radius);
            let far = if scan[k].feasible() {
                far
            } else {
                let edge = self.feasibility_boundary(scope, fraction, scan[best], far);
                consider(edge);
                edge.radius
            };
            let (lo, hi) = if near < far { (near, far) } else { (far, near) };
            if let Some(d) = self.brent_on_radius(scope, fraction, lo, hi, |d| {
                if d.feasible() {
                    d.energy
                } else {
                    f64::INFINITY
                }
            }) {
                consider(d);
            }
        }
        Some(candidate)
    }

    /// Checks a design found within a subset of the envelope against the
    /// whole envelope: the true design when the subset's answer stands,
    /// `None` when the subset missed a critical point (now added to `set`).
    fn verify(
        &self,
        set: &mut Vec<CriticalPoint>,
        fraction: f64,
        found: &AtRadius,
    ) -> Option<AtRadius> {
        let mut truth = self.at_radius(Scope::Envelope, fraction, found.radius);
        // Both are values at points of the envelope, so the larger lower end
        // is the better estimate of its supremum.
        truth.s = truth.s.max(found.s);
        truth.energy = truth.energy.max(found.energy);
        let stands = truth.feasible() && truth.s <= found.s * (1.0 + 1e-12);
        let added = self.learn(set, &truth);
        (stands || !added).then_some(truth)
    }

    /// The minimum-energy design at weight fraction `w` over the whole
    /// envelope, by the exchange method.
    fn min_energy_verified(
        &self,
        set: &mut Vec<CriticalPoint>,
        fraction: f64,
        hint: Option<f64>,
    ) -> Option<AtRadius> {
        for _ in 0..EXCHANGE_ROUNDS {
            let found = self.min_energy(Scope::Points(set), fraction, hint)?;
            if let Some(truth) = self.verify(set, fraction, &found) {
                return truth.feasible().then_some(truth);
            }
        }
        self.min_energy(Scope::Envelope, fraction, hint)
    }

    /// The lightest weight fraction in `[from, hi]` that is feasible within
    /// `scope`: `from` itself, or a scan upwards for a feasible fraction and
    /// bisection below it; `None` when none of the scan is feasible.
    fn lightest_within(&self, scope: Scope, from: f64, hi: f64) -> Option<f64> {
        let feasible = |w: f64| self.best_slack(scope, w).feasible();
        if feasible(from) {
            return Some(from);
        }
        const STEPS: usize = 16;
        let mut below = from;
        for i in 1..=STEPS {
            let w = from + (hi - from) * i as f64 / STEPS as f64;
            if feasible(w) {
                let (mut lo, mut up) = (below, w);
                while up - lo > self.settings.weight_tolerance * up {
                    let mid = 0.5 * (lo + up);
                    if feasible(mid) { up = mid } else { lo = mid }
                }
                return Some(up);
            }
            below = w;
        }
        None
    }

    /// The lightest feasible weight fraction over the whole envelope, by the
    /// exchange method: the lightest within the critical points found so
    /// far can only be lighter than the true one, so when it is feasible
    /// over the whole envelope it is the answer; when not, the points it
    /// missed are learned and the search goes on above it.
    fn lightest(&self, set: &mut Vec<CriticalPoint>) -> Option<f64> {
        let bounds = self.problem.wheel.weight_fraction;
        let mut from = bounds.lo;
        for _ in 0..EXCHANGE_ROUNDS {
            let w = self.lightest_within(Scope::Points(set), from, bounds.hi)?;
            let found = self.best_slack(Scope::Points(set), w);
            match self.verify(set, w, &found) {
                Some(truth) if truth.feasible() => return Some(w),
                // Infeasible with nothing new to learn: step past it.
                Some(_) => from = w * (1.0 + self.settings.weight_tolerance),
                None => from = w,
            }
            if from > bounds.hi {
                return None;
            }
        }
        self.lightest_within(Scope::Envelope, from, bounds.hi)
    }

    fn front_point(&self, fraction: f64, design: &AtRadius) -> FrontPoint {
        let bounds = &self.problem.wheel;
        // A hair (1e-12) above the cheapest spin, so that rounding never
        // puts the certified margin below its requirement; never above
        // the tip-speed limit.
        let cheapest = (design.s * (1.0 + 1e-12) * design.mass.a_roll).sqrt();
        let spin = if design.mass.c1 > 0.0 {
            (cheapest / design.mass.c1).min(bounds.max_tip_speed / design.radius)
        } else {
            0.0
        };
        let h = design.mass.c1 * spin;
        let wheel = self.wheel(fraction, design.radius, spin);
        let certificate = Certificate {
            lateral: self.certified(Mode::Lateral, &wheel),
            longitudinal: self.certified(Mode::Longitudinal, &wheel),
        };
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-8 * a.abs().max(b.abs()).max(1e-300);
        let mut active = Vec::new();
        if design.s > 0.0 {
            active.push(Active::LateralMargin);
        }
        if (certificate.longitudinal.value - self.longitudinal_min).abs() <= 1e-9 {
            active.push(Active::LongitudinalMargin);
        }
        if close(design.radius, bounds.radius.hi) {
            active.push(Active::MaxRadius);
        } else if close(design.radius, bounds.radius.lo) {
            active.push(Active::MinRadius);
        }
        if spin > 0.0 && close(wheel.tip_speed(), bounds.max_tip_speed) {
            active.push(Active::MaxTipSpeed);
        }
        if close(fraction, bounds.weight_fraction.lo) {
            active.push(Active::MinFraction);
        } else if close(fraction, bounds.weight_fraction.hi) {
            active.push(Active::MaxFraction);
        }
        FrontPoint {
            wheel,
            wheel_weight: fraction * self.problem.system.load.weight,
            angular_momentum: h,
            spin_energy: 0.5 * h * spin,
            certificate,
            active,
        }
    }

    /// Why nothing is feasible: the longitudinal floor if no allowed `B'`
    /// meets its requirement, else the best lateral margin any allowed
    /// wheel reaches.
    fn diagnose(&self) -> Diagnosis {
        let bounds = &self.problem.wheel;
        let fractions = [bounds.weight_fraction.lo, bounds.weight_fraction.hi];
        let radii = self.radii();
        // The longitudinal margin depends on the wheel only through B'.
        let (best_lon, lon_wheel) = fractions
            .iter()
            .flat_map(|&w| radii.iter().map(move |&r| (w, r)))
            .map(|(w, r)| {
                let wheel = self.wheel(w, r, 0.0);
                let mass = self.problem.system.mass(&wheel);
                (self.longitudinal_worst(Scope::Envelope, &mass), wheel)
            })
            .max_by(|a, b| a.0.value.total_cmp(&b.0.value))
            .expect("at least one candidate wheel");
        if best_lon.value < self.longitudinal_min {
            let worst = self.certified(Mode::Longitudinal, &lon_wheel);
            let d = &self.problem.envelope.drag_to_weight;
            // One entry when the range is a single D/W.
            let ends: &[f64] = if d.lo == d.hi { &[d.lo] } else { &[d.lo, d.hi] };
            let stable_cables = ends
                .iter()
                .map(|&delta| {
                    let cables = stable_cable_lengths(
                        &self.problem.system,
                        &lon_wheel,
                        Mode::Longitudinal,
                        delta,
                        self.longitudinal_min,
                    );
                    (delta, cables)
                })
                .collect();
            return Diagnosis {
                mode: Mode::Longitudinal,
                worst,
                best_margin: worst.value,
                required: self.longitudinal_min,
                best_wheel: lon_wheel,
                stable_cables,
            };
        }
        // Lateral: the best worst-case margin over every allowed wheel, at
        // the heaviest wheel (more mass, more angular momentum per unit of
        // tip speed) and each scanned radius, maximised over spin. The
        // worst case is quasi-concave in spin, so the maximum is bracketed.
        let w = bounds.weight_fraction.hi;
        let (best, best_wheel) = radii
            .iter()
            .map(|&r| self.best_lateral_at(w, r))
            .max_by(|a, b| a.0.value.total_cmp(&b.0.value))
            .expect("at least one radius");
        let worst = self.certified(Mode::Lateral, &best_wheel);
        Diagnosis {
            mode: Mode::Lateral,
            worst,
            best_margin: best.value.min(worst.value),
            required: self.lateral_min,
            best_wheel,
            stable_cables: Vec::new(),
        }
    }

    /// The largest lateral worst-case margin over spins up to the tip-speed
    /// limit at `(w, r)`: a scan of spins, then golden-section search on the
    /// best bracket. (Quasi-concavity in spin is proven only for margins
    /// ≥ 0, and a diagnosis may be about negative ones, so it is not assumed.)
    fn best_lateral_at(&self, fraction: f64, radius: f64) -> (EnvelopePoint, Wheel) {
        let max_spin = self.problem.wheel.max_tip_speed / radius;
        let worst_at = |spin: f64| {
            let wheel = self.wheel(fraction, radius, spin);
            let mass = self.problem.system.mass(&wheel);
            let point = self.minimize(self.settings.grid, &|flight: &model::FlightCondition, l| {
                quartic_eta(&model::lateral_quartic(&mass, flight, l))
            });
            (point, wheel)
        };
        const SCAN: usize = 24;
        let spins: Vec<f64> = (0..=SCAN)
            .map(|k| max_spin * k as f64 / SCAN as f64)
            .collect();
        let scan: Vec<_> = spins.iter().map(|&spin| worst_at(spin)).collect();
        let k = (0..scan.len())
            .max_by(|&a, &b| scan[a].0.value.total_cmp(&scan[b].0.value))
            .expect("spins scanned");
        let mut best = scan[k];
        let ratio = 0.5 * (5f64.sqrt() - 1.0);
        let (mut a, mut b) = (spins[k.saturating_sub(1)], spins[(k + 1).min(SCAN)]);
        while b - a > 1e-9 * max_spin {
            let x1 = b - ratio * (b - a);
            let x2 = a + ratio * (b - a);
            let (f1, f2) = (worst_at(x1), worst_at(x2));
            for f in [f1, f2] {
                if f.0.value > best.0.value {
                    best = f;
                }
            }
            if f1.0.value < f2.0.value {
                a = x1;
            } else {
                b = x2;
            }
        }
        best
    }
}

/// The minimum-energy design at one wheel weight fraction `w`, certified
/// like a front point; `None` when no allowed radius and spin meets the
/// requirements at that weight.
pub fn design_at_weight(
    problem: &Problem,
    settings: &SolveSettings,
    fraction: f64,
) -> Result<Option<FrontPoint>, SolveError> {
    let sizing = Sizing::new(problem, settings)?;
    let mut set = sizing.corners();
    Ok(sizing
        .min_energy_verified(&mut set, fraction, None)
        .map(|design| sizing.front_point(fraction, &design)))
}

/// Computes the Pareto front of `problem`. `progress(done, total)` is
/// called as front points are finished.
pub fn solve(
    problem: &Problem,
    settings: &SolveSettings,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Solution, SolveError> {
    let started = Instant::now();
    let sizing = Sizing::new(problem, settings)?;
    let bounds = &problem.wheel.weight_fraction;
    let finish = |status: Status, points: Vec<FrontPoint>| Solution {
        status,
        points,
        margin_evaluations: sizing.evaluations.load(Ordering::Relaxed),
        seconds: started.elapsed().as_secs_f64(),
    };

    // Envelope points known to be critical, shared by every weight: the
    // worst case rarely moves along the front.
    let mut set = sizing.corners();
    let lightest = sizing.lightest(&mut set);
    let Some(lightest) = lightest else {
        return Ok(finish(Status::Infeasible(sizing.diagnose()), Vec::new()));
    };

    let n = settings.points.max(1);
    let fractions: Vec<f64> = if n == 1 || lightest >= bounds.hi {
        vec![lightest]
    } else {
        (0..n)
            .map(|i| {
                if i + 1 == n {
                    bounds.hi
                } else {
                    lightest + (bounds.hi - lightest) * i as f64 / (n - 1) as f64
                }
            })
            .collect()
    };
    // The designs follow one another (each starts from its neighbour's
    // radius); each is certified on another thread as soon as it is found.
    let certified: std::sync::Mutex<Vec<(usize, FrontPoint)>> = Default::default();
    let steps = AtomicU64::new(0);
    let step = || {
        let k = steps.fetch_add(1, Ordering::Relaxed) as usize + 1;
        progress(k, 2 * n);
    };
    rayon::scope(|scope| {
        let mut hint = None;
        let mut last_energy = f64::INFINITY;
        for (index, &w) in fractions.iter().enumerate() {
            let design = sizing.min_energy_verified(&mut set, w, hint);
            step();
            let Some(d) = design else { continue };
            hint = Some(d.radius);
            // ε-constraint: a heavier wheel that needs no less energy is dominated.
            if d.energy >= last_energy {
                continue;
            }
            last_energy = d.energy;
            let (sizing, certified, step) = (&sizing, &certified, &step);
            scope.spawn(move |_| {
                let point = sizing.front_point(w, &d);
                certified
                    .lock()
                    .expect("no panics hold the lock")
                    .push((index, point));
                step();
            });
        }
    });
    let mut points = certified.into_inner().expect("no panics hold the lock");
    points.sort_by_key(|&(index, _)| index);
    let points: Vec<FrontPoint> = points.into_iter().map(|(_, p)| p).collect();
    Ok(finish(Status::Optimal, points))
}
