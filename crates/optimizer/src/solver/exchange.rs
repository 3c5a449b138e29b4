//! The exchange method of semi-infinite programming: the searches see only
//! the envelope points found critical so far; each answer is then checked
//! over the whole continuous envelope, first on a grid and then by proof,
//! and any point where it fails is learned and the answer sought again.
//!
//! A design optimal over a subset of the envelope that meets the
//! requirements over all of it is optimal over all of it, because fewer
//! constraints can only lower the optimum.

use model::Mode;
use model::family;
use stability::quartic_delta3;

use crate::requirement::Region;

use super::sizing::{Candidate, CriticalPoint, Sizing};
use super::solution::FrontPoint;

/// Rounds of the exchange method before a weight is given up.
pub(crate) const EXCHANGE_ROUNDS: usize = 60;

/// What checking a candidate over the whole envelope found.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Check {
    /// Every requirement of both modes is proven: the front point.
    Holds(Box<FrontPoint>),
    /// It fails somewhere; the points where it does were learned.
    Learned,
    /// A proof could neither succeed nor fail (its budget spent, or a margin within rounding of
    /// its requirement): the candidate cannot be certified.
    Unprovable,
}

/// How far a quartic is inside a region, in `f64`: positive inside,
/// negative outside; used to pick the worst of the sampled violations.
fn inside_by(region: &Region, q: &family::Quartic<f64>) -> f64 {
    let eta = |a: &[f64; 5], delta3: f64| {
        if a.iter().all(|&x| x > 0.0) {
            delta3 / (a[1] * a[2] * a[3])
        } else {
            f64::NEG_INFINITY
        }
    };
    match *region {
        Region::Hurwitz { eta: c } => eta(&q.a, q.delta3) - c,
        Region::Decay { sigma } => {
            let shifted = stability::regions::shift(&q.a, sigma);
            eta(&shifted, quartic_delta3(&shifted))
        }
        Region::Sector { zeta } => {
            if region.contains(q) {
                1.0
            } else {
                stability::min_damping(&q.a) - zeta
            }
        }
    }
}

impl Sizing<'_> {
    /// Checks `c` on the sampling grid, learning the worst point of each
    /// requirement it fails there; whether any was learned.
    fn sampled_check(&self, set: &mut Vec<CriticalPoint>, c: &Candidate) -> bool {
        let grid = self.settings.grid;
        let (n, m) = (grid.drag_to_weight, grid.cable_length);
        let lerp = |(lo, hi): (f64, f64), i: usize, n: usize| {
            if i + 1 == n {
                hi
            } else {
                lo + (hi - lo) * i as f64 / (n - 1) as f64
            }
        };
        let regions: Vec<(Mode, &Region)> = self
            .lateral
            .iter()
            .map(|r| (Mode::Lateral, r))
            .chain(self.longitudinal.iter().map(|r| (Mode::Longitudinal, r)))
            .collect();
        let mut worst: Vec<Option<(f64, f64, f64)>> = vec![None; regions.len()];
        for i in 0..n {
            let delta = lerp(self.delta, i, n);
            let flight = model::FlightCondition::new(&self.aero, delta);
            for j in 0..m {
                let u = lerp(self.inverse_length, j, m);
                let lateral = family::lateral(&c.inertias, &flight, u, c.s);
                let longitudinal = family::longitudinal(&c.inertias, &flight, u);
                for (k, (mode, region)) in regions.iter().enumerate() {
                    let q = if *mode == Mode::Lateral {
                        &lateral
                    } else {
                        &longitudinal
                    };
                    if region.contains(q) {
                        continue;
                    }
                    let by = inside_by(region, q);
                    let by = if by.is_nan() { f64::NEG_INFINITY } else { by };
                    if worst[k].is_none_or(|w| by < w.0) {
                        worst[k] = Some((by, delta, u));
                    }
                }
            }
        }
        self.count((n * m * regions.len()) as u64);
        let mut learned = false;
        for (_, delta, u) in worst.into_iter().flatten() {
            learned |= self.learn(set, self.point(delta, u));
        }
        learned
    }

    /// Checks `c` over the whole envelope: the grid, then a proof of every
    /// requirement of both modes, which makes it a front point.
    pub fn verify(&self, set: &mut Vec<CriticalPoint>, c: &Candidate) -> Check {
        if self.sampled_check(set, c) {
            return Check::Learned;
        }
        match self.front_point(c, &self.tilings) {
            Ok(point) => Check::Holds(Box::new(point)),
            Err(Some((delta, l))) if self.learn(set, self.point_at_length(delta, l)) => {
                Check::Learned
            }
            Err(_) => Check::Unprovable,
        }
    }

    /// Checks `c` on the sampling grid only, learning what it misses there:
    /// whether it stands.
    pub fn stands_sampled(&self, set: &mut Vec<CriticalPoint>, c: &Candidate) -> bool {
        !self.sampled_check(set, c)
    }

    pub fn record_proof(&self, boxes: u64) {
        use std::sync::atomic::Ordering;
        self.proof_boxes.fetch_add(boxes, Ordering::Relaxed);
        self.proofs.fetch_add(1, Ordering::Relaxed);
    }
}
