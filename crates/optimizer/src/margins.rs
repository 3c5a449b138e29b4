//! A design's margins at points of the envelope, in every requirement
//! kind's own terms, computed in the load's units (so that no weight
//! overflows them) and reported in the problem's.

use model::family::{self, AeroConstants, Inertias, Quartic};
use model::{FlightCondition, Mode, Scales, SlungLoad, Wheel};

use crate::envelope::EnvelopeFn;
use crate::requirement::{Kind, half_time};

/// One design of one system, ready to be evaluated anywhere in the
/// envelope.
#[derive(Debug, Clone, Copy)]
pub struct DesignMargins {
    scales: Scales,
    aero: AeroConstants<f64>,
    inertias: Inertias<f64>,
    /// `s = H²/A'`, load units.
    spin: f64,
}

impl DesignMargins {
    /// The margins of `wheel` on `system`.
    pub fn new(system: &SlungLoad, wheel: &Wheel) -> Self {
        let scales = Scales::natural(system);
        let inertias: Inertias<f64> =
            family::inertias(system, wheel.shape, wheel.fraction, wheel.radius, &scales);
        let h = inertias.polar * wheel.spin * scales.time;
        Self::from_parts(system, inertias, h * h / inertias.roll)
    }

    /// From inertias and `s = H²/A'` already in the load's units.
    pub fn from_parts(system: &SlungLoad, inertias: Inertias<f64>, spin: f64) -> Self {
        let scales = Scales::natural(system);
        DesignMargins {
            scales,
            aero: AeroConstants::new(system, &scales),
            inertias,
            spin: if spin.is_finite() { spin } else { 0.0 },
        }
    }

    /// The flight condition at δ, in the load's units.
    pub fn flight(&self, drag_to_weight: f64) -> FlightCondition {
        FlightCondition::new(&self.aero, drag_to_weight)
    }

    /// The quartic of `mode` at a flight condition and cable length `l`
    /// (problem units), in the load's units.
    pub fn quartic(&self, mode: Mode, flight: &FlightCondition, l: f64) -> Quartic<f64> {
        let u = self.scales.length / l;
        match mode {
            Mode::Lateral => family::lateral(&self.inertias, flight, u, self.spin),
            Mode::Longitudinal => family::longitudinal(&self.inertias, flight, u),
        }
    }

    /// The margin of `kind` of a quartic computed by [`Self::quartic`]:
    /// `η` (`−∞` when a coefficient is not positive), `σ` in 1/s, `t½` in
    /// s, `ζ`. Never NaN.
    pub fn margin_of(&self, kind: Kind, q: &Quartic<f64>) -> f64 {
        let value = match kind {
            Kind::Hurwitz => {
                let a = &q.a;
                if a.iter().all(|&x| x > 0.0) {
                    q.delta3 / (a[1] * a[2] * a[3])
                } else {
                    f64::NEG_INFINITY
                }
            }
            Kind::DecayRate => stability::decay_rate(&q.a) / self.scales.time,
            Kind::HalfTime => half_time(stability::decay_rate(&q.a) / self.scales.time),
            Kind::Damping => stability::min_damping(&q.a),
        };
        if value.is_nan() {
            // A margin that cannot be computed is never safe.
            if kind.larger_is_better() {
                f64::NEG_INFINITY
            } else {
                f64::INFINITY
            }
        } else {
            value
        }
    }

    /// The margin of `kind` of `mode` at δ and `l`.
    pub fn margin(&self, mode: Mode, kind: Kind, drag_to_weight: f64, l: f64) -> f64 {
        self.margin_of(kind, &self.quartic(mode, &self.flight(drag_to_weight), l))
    }

    /// The margin as an [`EnvelopeFn`] to minimise (for `half_time`, which
    /// is best when small, its negative is minimised: use
    /// [`Kind::DecayRate`] instead to find its worst case).
    pub fn along(&self, mode: Mode, kind: Kind) -> MarginAlong<'_> {
        MarginAlong {
            margins: self,
            mode,
            kind,
        }
    }
}

/// One margin of one mode of a design, along lines of constant δ.
#[derive(Debug, Clone, Copy)]
pub struct MarginAlong<'a> {
    margins: &'a DesignMargins,
    mode: Mode,
    kind: Kind,
}

impl EnvelopeFn for MarginAlong<'_> {
    fn along(&self, drag_to_weight: f64) -> impl Fn(f64) -> f64 {
        let flight = self.margins.flight(drag_to_weight);
        move |l| {
            let q = self.margins.quartic(self.mode, &flight, l);
            self.margins.margin_of(self.kind, &q)
        }
    }
}
