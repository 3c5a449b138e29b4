//! Why nothing is feasible: the requirement that no allowed wheel can meet,
//! and the best any reaches, in that requirement's own terms.

use model::{Mode, Wheel};

use crate::cable::stable_cable_lengths;
use crate::envelope::{self, EnvelopePoint, GridSize};
use crate::margins::DesignMargins;
use crate::requirement::{Kind, Requirement};

use super::design::{boundary, evenly_spaced};
use super::sizing::Sizing;
use super::solution::{Conflict, Diagnosis};

/// Spins scanned per radius before the best is refined.
const SPIN_SCAN: usize = 24;

/// Weight fractions scanned per radius for the heaviest wheel that meets
/// every longitudinal requirement.
const FRACTION_SCAN: usize = 16;

impl Sizing<'_> {
    /// The worst case over the envelope of the margin a requirement is
    /// written in (for a half time, of the decay rate it is proven as).
    fn worst_for(&self, requirement: &Requirement, mode: Mode, wheel: &Wheel) -> EnvelopePoint {
        let margins = DesignMargins::new(&self.problem.system, wheel);
        let (kind, grid) = match requirement.kind {
            Kind::Hurwitz => (Kind::Hurwitz, self.settings.grid),
            Kind::DecayRate | Kind::HalfTime => (Kind::DecayRate, coarse()),
            Kind::Damping => (Kind::Damping, coarse()),
        };
        let found = envelope::minimize(&self.problem.envelope, grid, &margins.along(mode, kind));
        self.count(found.evaluations);
        found.point
    }

    fn wheel_at(&self, fraction: f64, radius: f64, spin: f64) -> Wheel {
        Wheel {
            shape: self.problem.wheel.shape,
            fraction,
            radius,
            spin,
        }
    }

    /// The best worst case of `requirement` on the longitudinal mode over
    /// the allowed wheels: it depends on the wheel only through `B'`.
    fn best_longitudinal(&self, requirement: &Requirement) -> (EnvelopePoint, Wheel) {
        let w = self.problem.wheel.weight_fraction;
        [w.lo, w.hi]
            .iter()
            .flat_map(|&f| {
                self.radii(self.settings.radius_scan)
                    .into_iter()
                    .map(move |r| (f, r))
            })
            .map(|(f, r)| {
                let wheel = self.wheel_at(f, r, 0.0);
                (
                    self.worst_for(requirement, Mode::Longitudinal, &wheel),
                    wheel,
                )
            })
            .max_by(|a, b| a.0.value.total_cmp(&b.0.value))
            .expect("at least one candidate wheel")
    }

    /// The best lateral worst case of `requirement` over spins up to the
    /// tip-speed limit at `(w, r)`: a scan, then golden-section search on
    /// the best bracket (the worst case need not be unimodal in spin, so
    /// the scan comes first).
    fn best_lateral_at(
        &self,
        requirement: &Requirement,
        fraction: f64,
        radius: f64,
    ) -> (EnvelopePoint, Wheel) {
        let max_spin = self.problem.wheel.max_tip_speed / radius;
        let worst_at = |spin: f64| {
            let wheel = self.wheel_at(fraction, radius, spin);
            (self.worst_for(requirement, Mode::Lateral, &wheel), wheel)
        };
        let spins: Vec<f64> = (0..=SPIN_SCAN)
            .map(|k| max_spin * k as f64 / SPIN_SCAN as f64)
            .collect();
        let scan: Vec<_> = spins.iter().map(|&spin| worst_at(spin)).collect();
        let k = (0..scan.len())
            .max_by(|&a, &b| scan[a].0.value.total_cmp(&scan[b].0.value))
            .expect("spins scanned");
        let mut best = scan[k];
        let ratio = 0.5 * (5f64.sqrt() - 1.0);
        let (mut a, mut b) = (spins[k.saturating_sub(1)], spins[(k + 1).min(SPIN_SCAN)]);
        while b - a > 1e-9 * max_spin {
            let (x1, x2) = (b - ratio * (b - a), a + ratio * (b - a));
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

    /// Whether a value in `requirement`'s terms fails it as sized: a
    /// Hurwitz bound of 0 is sized as `η ≥ slack` (see
    /// `Requirement::tightened`), so a mode stable by less than that is one
    /// the solver keeps away from.
    fn unmet(&self, requirement: &Requirement, value: f64) -> bool {
        !requirement.met_by(value)
            || (requirement.kind == Kind::Hurwitz
                && requirement.value == 0.0
                && value < self.settings.requirement_slack)
    }

    /// The first longitudinal requirement `wheel` fails, with where and by
    /// how much (in the requirement's terms); `None` when it meets them all.
    fn longitudinal_failure(&self, wheel: &Wheel) -> Option<(Requirement, EnvelopePoint)> {
        self.problem
            .stability
            .longitudinal
            .list
            .iter()
            .find_map(|requirement| {
                let worst = self.worst_for(requirement, Mode::Longitudinal, wheel);
                let value = requirement.express(worst.value);
                self.unmet(requirement, value)
                    .then_some((*requirement, EnvelopePoint { value, ..worst }))
            })
    }

    /// The best lateral worst case of `requirement` over the wheels that
    /// meet every longitudinal requirement, with the longitudinal
    /// requirement that binds there: at each scanned radius, the heaviest
    /// weight fraction that meets them (the longitudinal mode sees the
    /// wheel only through `B'`, so not its spin). That fraction is
    /// bracketed on a scan and found by bisection, and the requirement
    /// that binds is the one a slightly heavier wheel fails. `None` when no
    /// scanned wheel meets every longitudinal requirement.
    fn best_lateral_meeting_longitudinal(
        &self,
        requirement: &Requirement,
    ) -> Option<(EnvelopePoint, Wheel, Option<Requirement>)> {
        let w = self.problem.wheel.weight_fraction;
        let fractions = evenly_spaced(w.lo, w.hi, FRACTION_SCAN);
        let failure = |f: f64, r: f64| self.longitudinal_failure(&self.wheel_at(f, r, 0.0));
        self.radii(self.settings.radius_scan)
            .iter()
            .filter_map(|&r| {
                let k = (0..=FRACTION_SCAN)
                    .rev()
                    .find(|&k| failure(fractions[k], r).is_none())?;
                let (mut meets, mut fails) = (fractions[k], None);
                if k < FRACTION_SCAN {
                    let above = fractions[k + 1];
                    let first = failure(above, r).map(|(failed, _)| failed);
                    let (edge, last) = boundary(meets, above, 1e-9 * (w.hi - w.lo), |f| {
                        failure(f, r).map(|(failed, _)| failed)
                    });
                    (meets, fails) = (edge, last.or(first));
                }
                let (best, wheel) = self.best_lateral_at(requirement, meets, r);
                Some((best, wheel, fails))
            })
            .max_by(|a, b| a.0.value.total_cmp(&b.0.value))
    }

    /// The best longitudinal worst case of `requirement` over the wheels
    /// that meet `other` (another longitudinal requirement): on a scan of
    /// weight fractions at each scanned radius, and at each end of the
    /// wheels meeting `other` between two scanned fractions, found by
    /// bisection. `None` when no scanned wheel meets `other`.
    fn best_longitudinal_meeting(
        &self,
        requirement: &Requirement,
        other: &Requirement,
    ) -> Option<(EnvelopePoint, Wheel)> {
        let w = self.problem.wheel.weight_fraction;
        let fractions = evenly_spaced(w.lo, w.hi, FRACTION_SCAN);
        let meets = |f: f64, r: f64| {
            let worst = self.worst_for(other, Mode::Longitudinal, &self.wheel_at(f, r, 0.0));
            !self.unmet(other, other.express(worst.value))
        };
        let mut best: Option<(EnvelopePoint, Wheel)> = None;
        for r in self.radii(self.settings.radius_scan) {
            let scan: Vec<(f64, bool)> = fractions.iter().map(|&f| (f, meets(f, r))).collect();
            let mut candidates: Vec<f64> = scan.iter().filter(|s| s.1).map(|s| s.0).collect();
            for pair in scan.windows(2) {
                let [(f0, m0), (f1, m1)] = [pair[0], pair[1]];
                if m0 == m1 {
                    continue;
                }
                let (inside, outside) = if m0 { (f0, f1) } else { (f1, f0) };
                let (edge, _) = boundary(inside, outside, 1e-9 * (w.hi - w.lo), |f| {
                    (!meets(f, r)).then_some(())
                });
                candidates.push(edge);
            }
            for f in candidates {
                let wheel = self.wheel_at(f, r, 0.0);
                let worst = self.worst_for(requirement, Mode::Longitudinal, &wheel);
                if best.is_none_or(|b| worst.value > b.0.value) {
                    best = Some((worst, wheel));
                }
            }
        }
        best
    }

    /// The best lateral worst case of `requirement` over the allowed
    /// wheels: the heaviest (more mass, more angular momentum per unit of
    /// tip speed), each scanned radius, each spin.
    fn best_lateral(&self, requirement: &Requirement) -> (EnvelopePoint, Wheel) {
        let w = self.problem.wheel.weight_fraction.hi;
        self.radii(self.settings.radius_scan)
            .iter()
            .map(|&r| self.best_lateral_at(requirement, w, r))
            .max_by(|a, b| a.0.value.total_cmp(&b.0.value))
            .expect("at least one radius")
    }

    fn diagnosis(
        &self,
        mode: Mode,
        requirement: &Requirement,
        best: EnvelopePoint,
        wheel: Wheel,
    ) -> Diagnosis {
        let express = |p: EnvelopePoint| EnvelopePoint {
            value: requirement.express(p.value),
            ..p
        };
        let stable_cables = if mode == Mode::Longitudinal {
            let d = &self.problem.envelope.drag_to_weight;
            // One entry when the range is a single D/W.
            let ends: &[f64] = if d.lo == d.hi { &[d.lo] } else { &[d.lo, d.hi] };
            ends.iter()
                .map(|&delta| {
                    let cables = stable_cable_lengths(
                        &self.problem.system,
                        &wheel,
                        mode,
                        delta,
                        requirement,
                    );
                    (delta, cables)
                })
                .collect()
        } else {
            Vec::new()
        };
        Diagnosis {
            mode,
            requirement: *requirement,
            worst: express(best),
            best_value: requirement.express(best.value),
            best_wheel: wheel,
            stable_cables,
            coupled_axis: None,
            conflict: None,
        }
    }

    /// The diagnosis of `requirement` in `conflict`: `best` and its wheel
    /// are the best over the wheels that meet the conflicting requirement.
    fn in_conflict(
        &self,
        mode: Mode,
        requirement: &Requirement,
        (best, wheel): (EnvelopePoint, Wheel),
        conflict: Conflict,
    ) -> Diagnosis {
        Diagnosis {
            conflict: Some(Box::new(conflict)),
            ..self.diagnosis(mode, requirement, best, wheel)
        }
    }

    /// Why nothing is feasible: a longitudinal requirement no allowed `B'`
    /// meets, else one that only wheels failing another longitudinal one
    /// meet, else a lateral one no allowed wheel meets, else a lateral one
    /// that only wheels failing a longitudinal requirement meet, else the
    /// lateral requirement that comes closest to failing (each alone can be
    /// met, but not all of them together with the tip-speed limit).
    pub fn diagnose(&self) -> Diagnosis {
        let longitudinal = &self.problem.stability.longitudinal.list;
        let mut bests = Vec::new();
        for requirement in longitudinal {
            let (best, wheel) = self.best_longitudinal(requirement);
            if self.unmet(requirement, requirement.express(best.value)) {
                return self.diagnosis(Mode::Longitudinal, requirement, best, wheel);
            }
            bests.push((requirement, wheel));
        }
        // Longitudinal requirements each met by some wheel, but not by one
        // wheel together.
        for (requirement, wheel) in bests {
            let Some((other, worst)) = self.longitudinal_failure(&wheel) else {
                continue;
            };
            if let Some((within, within_wheel)) =
                self.best_longitudinal_meeting(requirement, &other)
                && self.unmet(requirement, requirement.express(within.value))
            {
                let conflict = Conflict {
                    requirement: other,
                    wheel,
                    worst,
                };
                return self.in_conflict(
                    Mode::Longitudinal,
                    requirement,
                    (within, within_wheel),
                    conflict,
                );
            }
        }
        // Every requirement no allowed wheel meets alone comes first; then
        // those that only wheels failing a longitudinal one meet.
        let lateral: Vec<(Requirement, EnvelopePoint, Wheel)> = self
            .problem
            .stability
            .lateral
            .list
            .iter()
            .map(|requirement| {
                let (best, wheel) = self.best_lateral(requirement);
                (*requirement, best, wheel)
            })
            .collect();
        if let Some((requirement, best, wheel)) = lateral
            .iter()
            .find(|(requirement, best, _)| self.unmet(requirement, requirement.express(best.value)))
        {
            return self.diagnosis(Mode::Lateral, requirement, *best, *wheel);
        }
        let mut closest: Option<(f64, Requirement, EnvelopePoint, Wheel)> = None;
        for (requirement, mut best, mut wheel) in lateral {
            let requirement = &requirement;
            if let Some((first_failed, first_worst)) = self.longitudinal_failure(&wheel) {
                // `None` only when no scanned wheel meets all the
                // longitudinal requirements together (each alone can be
                // met); the lateral best then stays as found.
                if let Some((within, within_wheel, binding)) =
                    self.best_lateral_meeting_longitudinal(requirement)
                {
                    if self.unmet(requirement, requirement.express(within.value)) {
                        // The requirement that binds where the wheels that
                        // meet them all end, when the best lateral wheel
                        // fails it too; else the first it fails.
                        let (failed, worst) = binding
                            .and_then(|binding| {
                                let worst = self.worst_for(&binding, Mode::Longitudinal, &wheel);
                                let value = binding.express(worst.value);
                                self.unmet(&binding, value)
                                    .then_some((binding, EnvelopePoint { value, ..worst }))
                            })
                            .unwrap_or((first_failed, first_worst));
                        let conflict = Conflict {
                            requirement: failed,
                            wheel,
                            worst,
                        };
                        return self.in_conflict(
                            Mode::Lateral,
                            requirement,
                            (within, within_wheel),
                            conflict,
                        );
                    }
                    (best, wheel) = (within, within_wheel);
                }
            }
            let value = requirement.express(best.value);
            // How far beyond its bound the best is, relative to the bound.
            let room = if requirement.kind.larger_is_better() {
                value / requirement.value.max(f64::MIN_POSITIVE)
            } else {
                requirement.value / value
            };
            if closest.is_none_or(|c| room < c.0) {
                closest = Some((room, *requirement, best, wheel));
            }
        }
        let (_, requirement, best, wheel) = match closest {
            Some(c) => c,
            None => {
                let requirement = longitudinal[0];
                let (best, wheel) = self.best_longitudinal(&requirement);
                (0.0, requirement, best, wheel)
            }
        };
        let mode = if self.problem.stability.lateral.list.contains(&requirement) {
            Mode::Lateral
        } else {
            Mode::Longitudinal
        };
        self.diagnosis(mode, &requirement, best, wheel)
    }
}

/// The grid of the root-based margins, which cost more than `η`.
fn coarse() -> GridSize {
    GridSize {
        drag_to_weight: 9,
        cable_length: 5,
    }
}

#[cfg(test)]
mod tests {
    use crate::solver::design::boundary;

    #[test]
    fn bisection_finds_the_edge_and_why_beyond_it_fails() {
        let edge = 0.3;
        let (found, why) = boundary(0.0, 1.0, 1e-9, |f| (f > edge).then_some(f));
        assert!(found <= edge && edge - found <= 1e-9, "{found}");
        assert!(why.is_some_and(|f| f > edge && f - edge <= 2e-9));
        // Either way round.
        let (found, _) = boundary(1.0, 0.0, 1e-9, |f| (f < edge).then_some(()));
        assert!(found >= edge && found - edge <= 1e-9, "{found}");
    }

    #[test]
    fn bisection_between_adjacent_doubles_ends() {
        // A range so narrow that 1e-9 of it is below the spacing of the
        // doubles there: it once looped for ever.
        let (lo, hi) = (0.15336891, 0.15336892);
        let mut calls = 0;
        let (found, _) = boundary(lo, hi, 1e-9 * (hi - lo), |f| {
            calls += 1;
            (f > lo).then_some(())
        });
        assert_eq!(found, lo);
        assert!(calls <= 64, "{calls} tests");
        let (found, why) = boundary(lo, lo.next_up(), 1e-39, |_| Some(()));
        assert_eq!((found, why), (lo, None));
    }
}
