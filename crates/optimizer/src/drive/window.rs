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

use crate::envelope::{self, GridSize};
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
        let h = SLOPE_STEP;
        let side = |dw: f64, dr: f64| self.spin_window(fraction * dw.exp(), radius * dr.exp());
        let (w_up, w_down) = (side(h, 0.0), side(-h, 0.0));
        let (r_up, r_down) = (side(0.0, h), side(0.0, -h));
        let fit = |end: fn((f64, f64)) -> f64, value: f64| EndFit {
            value,
            fraction_exponent: log_slope(value, end, w_up, w_down, h),
            radius_exponent: log_slope(value, end, r_up, r_down, h),
        };
        Some(LocalWindow {
            fraction,
            radius,
            lo: fit(|(lo, _)| lo, lo),
            hi: hi.is_finite().then(|| fit(|(_, hi)| hi, hi)),
        })
    }
}

/// Step in `ln w` and `ln r` of the default slopes: central differences
/// are then exact to ~1e-8 relative for a smooth end, and rounding in a
/// window computed to ~1e-13 costs about as much.
pub const SLOPE_STEP: f64 = 1e-4;

/// `d ln(end)/d ln(x)` from the neighbours `up` (at `+h`) and `down` (at
/// `−h`); 0 where neither has a positive finite end.
fn log_slope(
    value: f64,
    end: fn((f64, f64)) -> f64,
    up: Option<(f64, f64)>,
    down: Option<(f64, f64)>,
    h: f64,
) -> f64 {
    let usable = |w: Option<(f64, f64)>| {
        w.map(end)
            .filter(|v| *v > 0.0 && v.is_finite())
            .map(f64::ln)
    };
    let centre = (value > 0.0 && value.is_finite()).then(|| value.ln());
    match (usable(up), centre, usable(down)) {
        (Some(u), _, Some(d)) => (u - d) / (2.0 * h),
        (Some(u), Some(c), None) => (u - c) / h,
        (None, Some(c), Some(d)) => (c - d) / h,
        _ => 0.0,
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
        spins.intervals.first().copied()
    }
}

impl SpinWindow for SampledWindow<'_> {
    /// At fixed inertias each lateral requirement holds on a set of
    /// `s = H²/A'` at each envelope point; the window is the intersection
    /// of their first intervals, `ω = sqrt(s·A')/C1`. Spin does not enter
    /// Eq. (3), so the longitudinal requirements hold for every spin or
    /// for none.
    fn spin_window(&self, fraction: f64, radius: f64) -> Option<(f64, f64)> {
        let (system, env) = (&self.problem.system, &self.problem.envelope);
        let inertias: Inertias<f64> = family::inertias(
            system,
            self.problem.wheel.shape,
            fraction,
            radius,
            &self.scales,
        );
        if inertias.polar <= 0.0 {
            return None;
        }
        let margins = DesignMargins::from_parts(system, inertias, 0.0);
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
        let s_lo = -envelope::minimize(env, self.grid, &|delta: f64, l: f64| {
            self.first_interval(&inertias, delta, l)
                .map_or(f64::NEG_INFINITY, |iv| -iv.0)
        })
        .point
        .value;
        let s_hi = envelope::minimize(env, self.grid, &|delta: f64, l: f64| {
            self.first_interval(&inertias, delta, l)
                .map_or(f64::NEG_INFINITY, |iv| iv.1)
        })
        .point
        .value;
        if !(s_lo.is_finite() && s_lo <= s_hi) {
            return None;
        }
        let spin = |s: f64| (s.max(0.0) * inertias.roll).sqrt() / inertias.polar / self.scales.time;
        Some((spin(s_lo), spin(s_hi)))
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
}
