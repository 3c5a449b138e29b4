//! The characteristic quartics, seed Eqs. (3) and (4).

use crate::system::{FlightCondition, MassProperties};

/// One of the two uncoupled motions of the slung load.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Mode {
    /// Sway, yaw and roll: seed Eq. (4); the wheel's spin enters here.
    Lateral,
    /// Surge, heave and pitch: seed Eq. (3); spin does not enter.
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

/// Longitudinal quartic, seed Eq. (3) with `B → B' = Bb + C1`, for cable
/// length `l`; coefficients `[a0, …, a4]`, highest power of λ first.
#[inline]
pub fn longitudinal_quartic(mass: &MassProperties, flight: &FlightCondition, l: f64) -> [f64; 5] {
    let f = flight;
    let b = mass.b_pitch;
    let a = l * f.sin_gamma;
    let h = l * f.cos_gamma;
    let (a2, h2, l2) = (a * a, h * h, l * l);
    let l2_over_a = l2 / a;
    [
        mass.m * b * l2,
        -(a2 * b * f.zw + h2 * b * f.xu),
        -(l2 * mass.m * f.u0 * f.mw + l2_over_a * b * f.x0),
        h2 * f.u0 * f.xu * f.mw + a2 * f.mw * f.x0,
        l2_over_a * f.x0 * f.u0 * f.mw,
    ]
}

/// Lateral quartic, seed Eq. (4), for cable length `l`; coefficients
/// `[a0, …, a4]`, highest power of λ first.
#[inline]
pub fn lateral_quartic(mass: &MassProperties, flight: &FlightCondition, l: f64) -> [f64; 5] {
    let (base, per_spin) = lateral_quartic_split(mass, flight, l);
    let s = mass.h * mass.h / mass.a_roll;
    std::array::from_fn(|i| base[i] + s * per_spin[i])
}

/// The lateral quartic split as `base + s · per_spin` with `s = H²/A'`:
/// every coefficient of Eq. (4) is affine in the wheel's `H²/A'` at fixed
/// inertias, flight condition and cable. The optimizer uses this to find
/// the spins that meet a margin without searching over them.
#[inline]
pub fn lateral_quartic_split(
    mass: &MassProperties,
    flight: &FlightCondition,
    l: f64,
) -> ([f64; 5], [f64; 5]) {
    let f = flight;
    let (m, c) = (mass.m, mass.c_yaw);
    // −X0/a = D/a, the cable's restoring stiffness per unit sway.
    let restoring = -f.x0 / (l * f.sin_gamma);
    let base = [
        m * c,
        -f.yv * c,
        restoring * c + f.nv * m * f.u0,
        -f.nv * f.x0,
        f.nv * f.u0 * restoring,
    ];
    let per_spin = [0.0, 0.0, m, -f.yv, restoring];
    (base, per_spin)
}

/// The quartic of `mode`.
#[inline]
pub fn quartic(mode: Mode, mass: &MassProperties, flight: &FlightCondition, l: f64) -> [f64; 5] {
    match mode {
        Mode::Lateral => lateral_quartic(mass, flight, l),
        Mode::Longitudinal => longitudinal_quartic(mass, flight, l),
    }
}
