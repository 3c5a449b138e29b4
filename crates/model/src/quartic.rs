//! The characteristic quartics, Eqs. (3) and (4), in the problem's units,
//! from the one expansion in [`crate::family`].

use stability::SpinPoly;

use crate::family::{self, Inertias};
use crate::system::{FlightCondition, MassProperties};

/// One of the two uncoupled motions of the slung load.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Mode {
    /// Sway, yaw and roll: Eq. (4); the wheel's spin enters here.
    Lateral,
    /// Surge, heave and pitch: Eq. (3); spin does not enter.
    Longitudinal,
}

impl Mode {
    /// Both modes, lateral first.
    pub const ALL: [Mode; 2] = [Mode::Lateral, Mode::Longitudinal];

    /// `"lateral"` or `"longitudinal"`, as in files.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Lateral => "lateral",
            Mode::Longitudinal => "longitudinal",
        }
    }
}

/// `s = H²/A'` of the wheel in `mass`.
fn gyroscopic_stiffness(mass: &MassProperties) -> f64 {
    if mass.a_roll > 0.0 {
        mass.h * mass.h / mass.a_roll
    } else {
        0.0
    }
}

/// Longitudinal quartic, Eq. (3) with `B → B' = Bb + C1`, for cable
/// length `l`; coefficients `[a0, …, a4]`, highest power of λ first.
#[inline]
pub fn longitudinal_quartic(mass: &MassProperties, flight: &FlightCondition, l: f64) -> [f64; 5] {
    let q = family::longitudinal(&Inertias::from(mass), flight, 1.0 / l);
    q.a.map(|c| c * l * l)
}

/// Lateral quartic, Eq. (4), for cable length `l`; coefficients
/// `[a0, …, a4]`, highest power of λ first.
#[inline]
pub fn lateral_quartic(mass: &MassProperties, flight: &FlightCondition, l: f64) -> [f64; 5] {
    family::lateral(
        &Inertias::from(mass),
        flight,
        1.0 / l,
        gyroscopic_stiffness(mass),
    )
    .a
}

/// The lateral quartic split as `base + s · per_spin` with `s = H²/A'`:
/// every coefficient of Eq. (4) is affine in the wheel's `H²/A'` at fixed
/// inertias, flight condition and cable.
pub fn lateral_quartic_split(
    mass: &MassProperties,
    flight: &FlightCondition,
    l: f64,
) -> ([f64; 5], [f64; 5]) {
    let lift = |x: f64| SpinPoly::<2>::affine(x, 0.0);
    let q = family::lateral(
        &Inertias::from(mass).map(lift),
        &flight.map(lift),
        lift(1.0 / l),
        SpinPoly::affine(0.0, 1.0),
    );
    (q.a.map(|c| c.coeffs[0]), q.a.map(|c| c.coeffs[1]))
}

/// The quartic of `mode`.
#[inline]
pub fn quartic(mode: Mode, mass: &MassProperties, flight: &FlightCondition, l: f64) -> [f64; 5] {
    match mode {
        Mode::Lateral => lateral_quartic(mass, flight, l),
        Mode::Longitudinal => longitudinal_quartic(mass, flight, l),
    }
}

/// A mode's quartic along a line of constant δ, as a function of the cable
/// length: `base + per_inverse_length / l`, equal to Eq. (4) and to
/// Eq. (3) divided by `l²` (a positive factor, which no margin sees).
///
/// With `a = l sin γ` and `h = l cos γ`, every coefficient of either
/// quartic is, after that division, a constant plus a multiple of `1/l`.
/// Working the constants out once per δ makes each cable length cost five
/// multiply–adds, and shows that along such a line the Hurwitz margin
/// `1 − (a0a3² + a1²a4)/(a1a2a3)` is a ratio of two affine functions of
/// `1/l`, hence monotone in `l`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuarticInCable {
    /// The coefficients' constant parts.
    pub base: [f64; 5],
    /// Their parts proportional to `1/l`.
    pub per_inverse_length: [f64; 5],
}

impl QuarticInCable {
    /// The quartic of `mode` along δ = `flight.drag_to_weight`.
    pub fn new(mode: Mode, mass: &MassProperties, flight: &FlightCondition) -> Self {
        // Expanded in u = 1/l, in which every coefficient is affine.
        let lift = |x: f64| SpinPoly::<2>::affine(x, 0.0);
        let (i, f) = (Inertias::from(mass).map(lift), flight.map(lift));
        let u = SpinPoly::affine(0.0, 1.0);
        let q = match mode {
            Mode::Lateral => family::lateral(&i, &f, u, lift(gyroscopic_stiffness(mass))),
            Mode::Longitudinal => family::longitudinal(&i, &f, u),
        };
        QuarticInCable {
            base: q.a.map(|c| c.coeffs[0]),
            per_inverse_length: q.a.map(|c| c.coeffs[1]),
        }
    }

    /// The coefficients at cable length `l`.
    #[inline]
    pub fn at(&self, l: f64) -> [f64; 5] {
        let u = 1.0 / l;
        std::array::from_fn(|i| self.base[i] + self.per_inverse_length[i] * u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::{Aero, Load, SlungLoad, Units, Wheel, WheelShape};

    /// η of a quartic, written out here so the test leans on nothing else.
    fn eta(a: [f64; 5]) -> f64 {
        if a.iter().any(|&x| x <= 0.0) {
            return f64::NEG_INFINITY;
        }
        (a[3] * (a[1] * a[2] - a[0] * a[3]) - a[1] * a[1] * a[4]) / (a[1] * a[2] * a[3])
    }

    #[test]
    fn the_quartic_in_cable_is_the_quartic_up_to_a_positive_factor() {
        let system = SlungLoad {
            units: Units::Si,
            load: Load {
                length: 6.1,
                width: 2.4,
                height: 2.6,
                weight: 44_000.0,
                gyration: None,
            },
            aero: Aero {
                reference_area: 6.0,
                reference_length: 6.1,
                cd: 0.7,
                cl_alpha: 0.4,
                cm_alpha: -0.8,
                cy_beta: -1.3,
                cn_beta: 0.25,
                air_density: 1.2,
            },
        };
        for (shape, fraction, radius, spin) in [
            (WheelShape::Disk, 0.0, 0.0, 0.0),
            (WheelShape::Disk, 0.05, 1.0, 80.0),
            (WheelShape::Ring, 0.15, 1.2, 20.0),
        ] {
            let mass = system.mass(&Wheel {
                shape,
                fraction,
                radius,
                spin,
            });
            for delta in [0.005, 0.03, 0.1, 0.4] {
                let flight = system.flight(delta);
                for l in [3.0, 18.0, 45.0, 300.0, 5000.0] {
                    for (mode, factor) in [(Mode::Lateral, 1.0), (Mode::Longitudinal, l * l)] {
                        let direct = quartic(mode, &mass, &flight, l);
                        let row = QuarticInCable::new(mode, &mass, &flight).at(l);
                        for (d, r) in direct.iter().zip(row) {
                            assert!(
                                (d - factor * r).abs() <= 1e-12 * d.abs().max(1e-300),
                                "{mode:?} δ {delta} l {l}: {d} vs {}",
                                factor * r
                            );
                        }
                        let (e1, e2) = (eta(direct), eta(row));
                        assert!(e1 == e2 || (e1 - e2).abs() <= 1e-12, "{e1} vs {e2}");
                    }
                }
            }
        }
    }
}
