//! The stability window: for a rim of weight fraction `w` and radius `r`,
//! the spin rates that meet the problem's stability requirements over the
//! whole envelope. The non-rim masses of the drive sit at the box's centre
//! inside the load's weight, so the window depends on the rim alone.
//!
//! The geometric program sees each end of the window as a local monomial
//! `ω_end ≈ c·(w/w0)^a·(r/r0)^b` about the current rim `(w0, r0)`, with
//! `a` and `b` the log–log slopes there ([`LocalWindow`]).

use model::family::{self, AeroConstants, Inertias};
use model::{FlightCondition, Mode, Scales};

use crate::envelope::{self, EnvelopePoint, GridSize};
use crate::margins::DesignMargins;
use crate::problem::Problem;
use crate::requirement::{Kind, Region};
use crate::spin::{SpinSet, feasible_spins};

/// The spin rates that meet the stability requirements everywhere.
pub trait SpinWindow {
    /// `(lo, hi)` in rad/s for weight fraction `fraction` and radius
    /// `radius` (`lo = 0`: no spin is needed; `hi = ∞`: no spin is too
    /// fast), or `None` when no spin works.
    fn spin_window(&self, fraction: f64, radius: f64) -> Option<(f64, f64)>;

    /// Each end of the window as a local monomial about `(fraction,
    /// radius)`; `None` when no spin works there. By default the slopes
    /// are central differences of [`Self::spin_window`] in `ln w` and
    /// `ln r` (one-sided where a neighbour has no window); a window that
    /// knows its derivatives may say so instead.
    fn local_window(&self, fraction: f64, radius: f64) -> Option<LocalWindow> {
        let (lo, hi) = self.spin_window(fraction, radius)?;
        let lo_at = |w: f64, r: f64| self.spin_window(w, r).map(|(lo, _)| lo);
        let hi_at = |w: f64, r: f64| self.spin_window(w, r).map(|(_, hi)| hi);
        Some(LocalWindow {
            fraction,
            radius,
            lo: end_fit(fraction, radius, lo, lo_at),
            hi: hi.is_finite().then(|| end_fit(fraction, radius, hi, hi_at)),
        })
    }
}

/// Step in `ln w` and `ln r` of the slopes: central differences are then
/// exact to ~1e-8 relative for a smooth end, and rounding in a window
/// computed to ~1e-13 costs about as much.
pub const SLOPE_STEP: f64 = 1e-4;

/// The fit of an end whose value at `(w0, r0)` is `value`, its slopes
/// central differences of `end_at` (one-sided where a neighbour has no
/// positive finite end, 0 where neither has).
fn end_fit(w0: f64, r0: f64, value: f64, end_at: impl Fn(f64, f64) -> Option<f64>) -> EndFit {
    let h = SLOPE_STEP;
    let ln = |v: Option<f64>| v.filter(|v| *v > 0.0 && v.is_finite()).map(f64::ln);
    let centre = ln(Some(value));
    let slope = |up: Option<f64>, down: Option<f64>| match (ln(up), centre, ln(down)) {
        (Some(u), _, Some(d)) => (u - d) / (2.0 * h),
        (Some(u), Some(c), None) => (u - c) / h,
        (None, Some(c), Some(d)) => (c - d) / h,
        _ => 0.0,
    };
    EndFit {
        value,
        fraction_exponent: slope(end_at(w0 * h.exp(), r0), end_at(w0 / h.exp(), r0)),
        radius_exponent: slope(end_at(w0, r0 * h.exp()), end_at(w0, r0 / h.exp())),
    }
}

/// One end of the window as `value·(w/w0)^fraction_exponent·(r/r0)^radius_exponent`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndFit {
    /// The end at `(w0, r0)`, rad/s.
    pub value: f64,
    /// `d ln ω_end / d ln w`.
    pub fraction_exponent: f64,
    /// `d ln ω_end / d ln r`.
    pub radius_exponent: f64,
}

/// Both ends of the window about one rim.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalWindow {
    /// `w0`.
    pub fraction: f64,
    /// `r0`.
    pub radius: f64,
    /// The lowest spin that works.
    pub lo: EndFit,
    /// The highest, `None` when unbounded.
    pub hi: Option<EndFit>,
}

impl EndFit {
    /// The fitted end at `(w, r)`, about `(w0, r0)`.
    fn at(&self, w0: f64, r0: f64, w: f64, r: f64) -> f64 {
        self.value * (w / w0).powf(self.fraction_exponent) * (r / r0).powf(self.radius_exponent)
    }
}

impl LocalWindow {
    /// The fitted window `(lo, hi)` at `(w, r)`: the window itself at the
    /// fit's own rim.
    pub fn at(&self, fraction: f64, radius: f64) -> (f64, f64) {
        let end = |fit: &EndFit| fit.at(self.fraction, self.radius, fraction, radius);
        (end(&self.lo), self.hi.as_ref().map_or(f64::INFINITY, end))
    }
}

/// A window computed from the exact spin sets of [`crate::spin`] at each
/// envelope point and the longitudinal requirements, each worst case over
/// the envelope found by the envelope search of [`crate::envelope`] (a
/// grid and local refinement): **sampled**, not proven. Where a spin set
/// is a union of intervals (the damping sector), its first interval is
/// taken. It stands in until a window proven over the envelope is
/// available; the designs it gives are certified separately
/// ([`super::certify`]).
#[derive(Debug, Clone)]
pub struct SampledWindow<'a> {
    problem: &'a Problem,
    scales: Scales,
    aero: AeroConstants<f64>,
    lateral: Vec<Region>,
    grid: GridSize,
}

impl<'a> SampledWindow<'a> {
    /// The window of `problem`, searched on the solver's default grid.
    pub fn new(problem: &'a Problem) -> Self {
        let scales = Scales::natural(&problem.system);
        SampledWindow {
            problem,
            scales,
            aero: AeroConstants::new(&problem.system, &scales),
            lateral: problem.stability.lateral.regions(&scales),
            grid: GridSize::default(),
        }
    }

    /// The first interval of `s = H²/A'` (load units) meeting every lateral
    /// requirement at one envelope point; `None` when none does.
    fn first_interval(&self, inertias: &Inertias<f64>, delta: f64, l: f64) -> Option<(f64, f64)> {
        let flight = FlightCondition::new(&self.aero, delta);
        let u = self.scales.length / l;
        let spins = self.lateral.iter().fold(SpinSet::all(), |set, region| {
            set.intersect(&feasible_spins(inertias, &flight, u, region))
        });
        spins.intervals().first().copied()
    }

    fn inertias(&self, fraction: f64, radius: f64) -> Inertias<f64> {
        family::inertias(
            &self.problem.system,
            self.problem.wheel.shape,
            fraction,
            radius,
            &self.scales,
        )
    }

    /// `ω = sqrt(s·A')/C1` in rad/s.
    fn spin(&self, inertias: &Inertias<f64>, s: f64) -> f64 {
        (s.max(0.0) * inertias.roll).sqrt() / inertias.polar / self.scales.time
    }

    /// The window's ends in `s` and the envelope points that decide them:
    /// at fixed inertias each lateral requirement holds on a set of `s` at
    /// each envelope point, and the window is the intersection of their
    /// first intervals. Spin does not enter Eq. (3), so the longitudinal
    /// requirements hold for every spin or for none.
    fn ends(&self, inertias: &Inertias<f64>) -> Option<(EnvelopePoint, EnvelopePoint)> {
        let (system, env) = (&self.problem.system, &self.problem.envelope);
        if inertias.polar <= 0.0 {
            return None;
        }
        let margins = DesignMargins::from_parts(system, *inertias, 0.0);
        for requirement in &self.problem.stability.longitudinal.list {
            // t½ is worst where σ is.
            let kind = match requirement.kind {
                Kind::HalfTime => Kind::DecayRate,
                kind => kind,
            };
            let worst =
                envelope::minimize(env, self.grid, &margins.along(Mode::Longitudinal, kind));
            if !requirement.met_by(requirement.express(worst.point.value)) {
                return None;
            }
        }
        let mut lo = envelope::minimize(env, self.grid, &|delta: f64, l: f64| {
            self.first_interval(inertias, delta, l)
                .map_or(f64::NEG_INFINITY, |iv| -iv.0)
        })
        .point;
        lo.value = -lo.value;
        let hi = envelope::minimize(env, self.grid, &|delta: f64, l: f64| {
            self.first_interval(inertias, delta, l)
                .map_or(f64::NEG_INFINITY, |iv| iv.1)
        })
        .point;
        (lo.value.is_finite() && lo.value <= hi.value).then_some((lo, hi))
    }
}

impl SpinWindow for SampledWindow<'_> {
    fn spin_window(&self, fraction: f64, radius: f64) -> Option<(f64, f64)> {
        let inertias = self.inertias(fraction, radius);
        let (lo, hi) = self.ends(&inertias)?;
        Some((
            self.spin(&inertias, lo.value),
            self.spin(&inertias, hi.value),
        ))
    }

    /// The slopes at the envelope points that decide each end: the
    /// derivative of a worst case over the envelope is that of the
    /// function at its worst point (where that point is unique), so the
    /// neighbours need one spin set each rather than a search.
    fn local_window(&self, fraction: f64, radius: f64) -> Option<LocalWindow> {
        let inertias = self.inertias(fraction, radius);
        let (lo, hi) = self.ends(&inertias)?;
        let at = |point: EnvelopePoint, end: fn((f64, f64)) -> f64| {
            move |w: f64, r: f64| {
                let inertias = self.inertias(w, r);
                self.first_interval(&inertias, point.drag_to_weight, point.cable_length)
                    .map(|iv| self.spin(&inertias, end(iv)))
            }
        };
        let (lo_spin, hi_spin) = (
            self.spin(&inertias, lo.value),
            self.spin(&inertias, hi.value),
        );
        Some(LocalWindow {
            fraction,
            radius,
            lo: end_fit(fraction, radius, lo_spin, at(lo, |iv| iv.0)),
            hi: hi_spin
                .is_finite()
                .then(|| end_fit(fraction, radius, hi_spin, at(hi, |iv| iv.1))),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `ω_lo = k·w^a·r^b·(1 + w)`, `ω_hi = 3·ω_lo`: slopes known in closed form.
    struct Known;

    impl SpinWindow for Known {
        fn spin_window(&self, w: f64, r: f64) -> Option<(f64, f64)> {
            let lo = 2.0 * w.powf(-0.5) * r.powf(-2.0) * (1.0 + w);
            Some((lo, 3.0 * lo))
        }
    }

    #[test]
    fn default_slopes_are_the_log_derivatives() {
        let (w, r) = (0.2, 1.5);
        let fit = Known.local_window(w, r).unwrap();
        let want_a = -0.5 + w / (1.0 + w);
        assert!((fit.lo.fraction_exponent - want_a).abs() < 1e-8);
        assert!((fit.lo.radius_exponent + 2.0).abs() < 1e-8);
        let hi = fit.hi.unwrap();
        assert!((hi.value / fit.lo.value - 3.0).abs() < 1e-15);
        assert!((hi.fraction_exponent - want_a).abs() < 1e-8);
    }

    #[test]
    fn the_sampled_window_ends_meet_the_lateral_margin() {
        let text = include_str!("../../../../problems/container-8x8x20.toml");
        let problem = Problem::from_toml_str(text).unwrap();
        let window = SampledWindow::new(&problem);
        let (w, r) = (0.05, 3.0);
        let (lo, hi) = window.spin_window(w, r).unwrap();
        assert!(lo > 0.0 && lo < hi);
        let worst = |spin: f64| {
            let wheel = model::Wheel {
                shape: problem.wheel.shape,
                fraction: w,
                radius: r,
                spin,
            };
            let margins = DesignMargins::new(&problem.system, &wheel);
            let grid = GridSize::default().denser(4);
            envelope::minimize(
                &problem.envelope,
                grid,
                &margins.along(Mode::Lateral, Kind::Hurwitz),
            )
            .point
            .value
        };
        // Inside the window the margin holds; a little outside it fails.
        assert!(worst(lo * 1.001) >= 0.01 && worst(hi * 0.999) >= 0.01);
        assert!(worst(lo * 0.99) < 0.01 && worst(hi * 1.01) < 0.01);
    }

    /// The sampled window through the trait's default fit alone.
    struct Searched<'a>(SampledWindow<'a>);

    impl SpinWindow for Searched<'_> {
        fn spin_window(&self, w: f64, r: f64) -> Option<(f64, f64)> {
            self.0.spin_window(w, r)
        }
    }

    #[test]
    fn slopes_at_the_deciding_points_equal_slopes_of_the_searched_window() {
        let text = include_str!("../../../../problems/container-8x8x20.toml");
        let problem = Problem::from_toml_str(text).unwrap();
        for (w, r) in [(0.05, 3.0), (0.15, 1.5), (0.02, 3.5)] {
            let fast = SampledWindow::new(&problem).local_window(w, r).unwrap();
            let slow = Searched(SampledWindow::new(&problem))
                .local_window(w, r)
                .unwrap();
            let ends = [(fast.lo, slow.lo), (fast.hi.unwrap(), slow.hi.unwrap())];
            for (a, b) in ends {
                assert_eq!(a.value, b.value);
                assert!(
                    (a.fraction_exponent - b.fraction_exponent).abs() < 1e-5,
                    "{a:?} {b:?}"
                );
                assert!(
                    (a.radius_exponent - b.radius_exponent).abs() < 1e-5,
                    "{a:?} {b:?}"
                );
            }
        }
    }
}
