//! The one expansion of the characteristic quartics, Eqs. (3) and (4),
//! written for any number type and any unit system.
//!
//! Everything else is derived from here: the `f64` quartics of
//! [`crate::quartic`] in the problem's units, the solver's quartics in
//! units of the load itself ([`Scales::natural`]), in which no weight from
//! a gram to a supertanker overflows a product of coefficients, and the
//! proofs' enclosures in interval arithmetic, which need every constant
//! computed from the problem file's exact numbers with outward rounding.
//!
//! With `K = T0/l` (the cable's restoring stiffness per unit sway) and
//! `s = H²/A'` (the wheel's gyroscopic stiffness):
//!
//! * lateral, Eq. (4): `a0 = mC'`, `a1 = −Yv C'`, `a2 = K C' + Nv m U0 + m s`,
//!   `a3 = Nv D − Yv s`, `a4 = K (Nv U0 + s)`;
//! * longitudinal, Eq. (3) divided by `l²`: `a0 = m B'`,
//!   `a1 = −B'(sin²γ Zw + cos²γ Xu)`, `a2 = −m U0 Mw + B' K`,
//!   `a3 = Mw (cos²γ U0 Xu + sin²γ X0)`, `a4 = −K U0 Mw`.
//!
//! Each quartic also carries its `Δ3 = a3(a1a2 − a0a3) − a1²a4` (Eq. 5) in
//! factored form, which keeps the factors that decide stability explicit:
//!
//! * lateral: `Δ3 = C' Nv (−Yv U0 − D)(m a3 + Yv K C')`;
//! * longitudinal: `Δ3 = B' (qS CLα/U0) Mw U0 sin²γ
//!   [B' K (qS/U0)(CLα sin²γ + CD (1 + cos²γ)) + (D/U0) Mw U0 m (1 + cos²γ)]`.
//!
//! A box with `Cnβ = 0`, `CYβ = −CD` or `CLα = 0` then has `Δ3 = 0`
//! exactly, in floating point too, rather than a rounding error of either
//! sign.

use stability::{Real, Ring};

use crate::system::{FlightCondition, SlungLoad, WheelShape};

/// Units of mass, length and time in which a quartic is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scales {
    /// Unit of mass, in the problem's units.
    pub mass: f64,
    /// Unit of length.
    pub length: f64,
    /// Unit of time, in seconds.
    pub time: f64,
}

impl Scales {
    /// The problem's own units.
    pub const PHYSICAL: Scales = Scales {
        mass: 1.0,
        length: 1.0,
        time: 1.0,
    };

    /// Units of the load itself: its mass `W/g`, its largest dimension `L`
    /// and the pendulum time `√(L/g)`. In them the weight and gravity are 1
    /// and every coefficient is of moderate size, whatever the load weighs.
    pub fn natural(system: &SlungLoad) -> Scales {
        let g = system.units.gravity();
        let load = &system.load;
        let length = load.length.max(load.width).max(load.height);
        Scales {
            mass: load.weight / g,
            length,
            time: (length / g).sqrt(),
        }
    }

    /// `x` in these units, for a quantity of dimension
    /// mass^`m` length^`l` time^`t` given in the problem's units.
    pub fn convert<T: Real>(&self, x: f64, m: i32, l: i32, t: i32) -> T {
        let k = T::from_f64;
        let power = |base: f64, e: i32| {
            let b = k(base);
            let mut p = k(1.0);
            for _ in 0..e.unsigned_abs() {
                p = p * b;
            }
            if e < 0 { k(1.0) / p } else { p }
        };
        k(x) / (power(self.mass, m) * power(self.length, l) * power(self.time, t))
    }
}

/// The load and its aerodynamics, in one unit system and number type:
/// what the flight condition at each δ is computed from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroConstants<T> {
    /// `W`.
    pub weight: T,
    /// `S CD`: dynamic pressure times it is the drag.
    pub area_drag: T,
    /// `2W/(ρ S CD)`: `U0² = δ` times it.
    pub speed_squared_per_drag_to_weight: T,
    /// `ρ S / 2`: `qS/U0` is `U0` times it.
    pub half_density_area: T,
    /// `b = c̄`.
    pub reference_length: T,
    /// `CD`.
    pub cd: T,
    /// `CLα`, per radian.
    pub cl_alpha: T,
    /// `Cmα`, per radian.
    pub cm_alpha: T,
    /// `CYβ`, per radian.
    pub cy_beta: T,
    /// `Cnβ`, per radian.
    pub cn_beta: T,
    /// `−CYβ − CD`, formed from the file's numbers directly so that it is
    /// exactly 0 when they cancel.
    pub side_minus_drag: T,
}

impl<T: Real> AeroConstants<T> {
    /// The constants of `system` in the units `scales`.
    pub fn new(system: &SlungLoad, scales: &Scales) -> Self {
        let a = &system.aero;
        let k = T::from_f64;
        // Force is mass·length/time².
        let weight: T = scales.convert(system.load.weight, 1, 1, -2);
        let area: T = scales.convert(a.reference_area, 0, 2, 0);
        let density: T = scales.convert(a.air_density, 1, -3, 0);
        let cd = k(a.cd);
        AeroConstants {
            weight,
            area_drag: area * cd,
            speed_squared_per_drag_to_weight: k(2.0) * weight / (density * area * cd),
            half_density_area: density * area / k(2.0),
            reference_length: scales.convert(a.reference_length, 0, 1, 0),
            cd,
            cl_alpha: k(a.cl_alpha),
            cm_alpha: k(a.cm_alpha),
            cy_beta: k(a.cy_beta),
            cn_beta: k(a.cn_beta),
            side_minus_drag: k(-a.cy_beta) - cd,
        }
    }
}

impl<T: Copy> AeroConstants<T> {
    /// The same constants converted by `f` (for instance into intervals
    /// with gradients).
    pub fn map<U>(&self, f: impl Fn(T) -> U) -> AeroConstants<U> {
        AeroConstants {
            weight: f(self.weight),
            area_drag: f(self.area_drag),
            speed_squared_per_drag_to_weight: f(self.speed_squared_per_drag_to_weight),
            half_density_area: f(self.half_density_area),
            reference_length: f(self.reference_length),
            cd: f(self.cd),
            cl_alpha: f(self.cl_alpha),
            cm_alpha: f(self.cm_alpha),
            cy_beta: f(self.cy_beta),
            cn_beta: f(self.cn_beta),
            side_minus_drag: f(self.side_minus_drag),
        }
    }
}

impl<T: Real> FlightCondition<T> {
    /// Steady flight and the stability derivatives at δ = `drag_to_weight`.
    pub fn new(aero: &AeroConstants<T>, drag_to_weight: T) -> Self {
        let k = T::from_f64;
        let delta = drag_to_weight;
        let drag = aero.weight * delta;
        let u0 = (aero.speed_squared_per_drag_to_weight * delta).sqrt();
        let g = aero.half_density_area * u0;
        let secant_squared = k(1.0) + delta * delta;
        let secant = secant_squared.sqrt();
        FlightCondition {
            drag_to_weight: delta,
            drag,
            dynamic_pressure: drag / aero.area_drag,
            u0,
            sin_gamma: delta / secant,
            cos_gamma: k(1.0) / secant,
            sin2_gamma: delta * delta / secant_squared,
            cos2_gamma: k(1.0) / secant_squared,
            tension: aero.weight * secant,
            drag_per_velocity: g * aero.cd,
            x0: -drag,
            xu: -(k(2.0) * g * aero.cd),
            zw: -(g * (aero.cl_alpha + aero.cd)),
            mw: g * aero.reference_length * aero.cm_alpha,
            yv: g * aero.cy_beta,
            nv: g * aero.reference_length * aero.cn_beta,
            lift: g * aero.cl_alpha,
            side_excess: g * u0 * aero.side_minus_drag,
        }
    }
}

impl<T: Copy> FlightCondition<T> {
    /// The same flight condition with every quantity converted by `f`
    /// (for instance lifted into a polynomial ring).
    pub fn map<U>(&self, f: impl Fn(T) -> U) -> FlightCondition<U> {
        FlightCondition {
            drag_to_weight: f(self.drag_to_weight),
            drag: f(self.drag),
            dynamic_pressure: f(self.dynamic_pressure),
            u0: f(self.u0),
            sin_gamma: f(self.sin_gamma),
            cos_gamma: f(self.cos_gamma),
            sin2_gamma: f(self.sin2_gamma),
            cos2_gamma: f(self.cos2_gamma),
            tension: f(self.tension),
            drag_per_velocity: f(self.drag_per_velocity),
            x0: f(self.x0),
            xu: f(self.xu),
            zw: f(self.zw),
            mw: f(self.mw),
            yv: f(self.yv),
            nv: f(self.nv),
            lift: f(self.lift),
            side_excess: f(self.side_excess),
        }
    }
}

/// Mass and the inertias of box plus wheel that enter Eqs. (3) and (4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertias<T> {
    /// Total mass `m = W/g`.
    pub mass: T,
    /// Wheel polar inertia `C1 = kp m1 r²`.
    pub polar: T,
    /// `A' = Ab + A1` (roll).
    pub roll: T,
    /// `B' = Bb + C1` (pitch; the source paper drops `C1`, it is kept here).
    pub pitch: T,
    /// `C' = Cb + A1` (yaw).
    pub yaw: T,
}

impl<T: Copy> Inertias<T> {
    /// The same inertias converted by `f`.
    pub fn map<U>(&self, f: impl Fn(T) -> U) -> Inertias<U> {
        Inertias {
            mass: f(self.mass),
            polar: f(self.polar),
            roll: f(self.roll),
            pitch: f(self.pitch),
            yaw: f(self.yaw),
        }
    }
}

impl From<&crate::system::MassProperties> for Inertias<f64> {
    fn from(m: &crate::system::MassProperties) -> Self {
        Inertias {
            mass: m.m,
            polar: m.c1,
            roll: m.a_roll,
            pitch: m.b_pitch,
            yaw: m.c_yaw,
        }
    }
}

/// The mass of box plus wheel and the parts its inertias are made of,
/// whatever the wheel's axis: what [`inertias`] adds up for the pitch axis
/// and [`crate::coupled`] for any other.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassParts<T> {
    /// Total mass `m = W/g`.
    pub mass: T,
    /// Principal inertias `(Ab, Bb, Cb)` of the box without its wheel,
    /// `mb k²` with the box's radii of gyration and `mb = m − m1`.
    pub box_principal: [T; 3],
    /// Wheel polar inertia `C1 = kp m1 r²`, about its spin axis.
    pub polar: T,
    /// Wheel transverse inertia `A1 = kt m1 r²`, about any axis across it.
    pub transverse: T,
}

/// The mass parts of `system` with a wheel of the given shape, weight
/// fraction `w` and radius `r`, in the units `scales`.
pub fn mass_parts<T: Real>(
    system: &SlungLoad,
    shape: WheelShape,
    fraction: f64,
    radius: f64,
    scales: &Scales,
) -> MassParts<T> {
    let k = T::from_f64;
    let mass = k(system.load.weight) / k(system.units.gravity());
    let mass: T = mass / k(scales.mass);
    let wheel_mass = k(fraction) * mass;
    let box_mass = mass - wheel_mass;
    let gyration = system.load.gyration_squared_in::<T>();
    let length2 = k(scales.length) * k(scales.length);
    let r: T = scales.convert(radius, 0, 1, 0);
    let r2 = r * r;
    MassParts {
        mass,
        box_principal: gyration.map(|k2| box_mass * k2 / length2),
        polar: k(shape.polar_factor()) * wheel_mass * r2,
        transverse: k(shape.transverse_factor()) * wheel_mass * r2,
    }
}

/// The inertias of `system` with a wheel of the given shape, weight
/// fraction `w` and radius `r` about the pitch axis, in the units `scales`.
/// Box inertias are `mb k²` with the box's radii of gyration; the wheel
/// adds `A1 = kt m1 r²` about roll and yaw and `C1 = kp m1 r²` about pitch.
pub fn inertias<T: Real>(
    system: &SlungLoad,
    shape: WheelShape,
    fraction: f64,
    radius: f64,
    scales: &Scales,
) -> Inertias<T> {
    let parts = mass_parts::<T>(system, shape, fraction, radius, scales);
    let [ab, bb, cb] = parts.box_principal;
    Inertias {
        mass: parts.mass,
        polar: parts.polar,
        roll: ab + parts.transverse,
        pitch: bb + parts.polar,
        yaw: cb + parts.transverse,
    }
}

/// A characteristic quartic with its `Δ3` in factored form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quartic<T> {
    /// `[a0, …, a4]`, highest power of λ first.
    pub a: [T; 5],
    /// `Δ3 = a3(a1a2 − a0a3) − a1²a4`, factored.
    pub delta3: T,
}

/// The lateral quartic, Eq. (4), at inverse cable length `1/l` and
/// gyroscopic stiffness `s = H²/A'`.
#[inline]
pub fn lateral<T: Ring>(
    i: &Inertias<T>,
    f: &FlightCondition<T>,
    inverse_length: T,
    s: T,
) -> Quartic<T> {
    let (m, c) = (i.mass, i.yaw);
    let stiffness = f.tension * inverse_length;
    let a3 = f.nv * f.drag - f.yv * s;
    Quartic {
        a: [
            m * c,
            -(f.yv * c),
            stiffness * c + f.nv * m * f.u0 + m * s,
            a3,
            stiffness * (f.nv * f.u0 + s),
        ],
        delta3: c * f.nv * f.side_excess * (m * a3 + f.yv * stiffness * c),
    }
}

/// The longitudinal quartic, Eq. (3) divided by `l²` (a positive factor
/// that no margin sees), at inverse cable length `1/l`. The wheel enters
/// only through `B'`.
#[inline]
pub fn longitudinal<T: Ring>(
    i: &Inertias<T>,
    f: &FlightCondition<T>,
    inverse_length: T,
) -> Quartic<T> {
    let k = T::from_f64;
    let (m, b) = (i.mass, i.pitch);
    let stiffness = f.tension * inverse_length;
    let (sin2, cos2) = (f.sin2_gamma, f.cos2_gamma);
    let one_plus_cos2 = k(1.0) + cos2;
    // The bracket of the factored Δ3 times qS/U0.
    let bracket = b * stiffness * (f.lift * sin2 + f.drag_per_velocity * one_plus_cos2)
        + f.drag_per_velocity * f.mw * f.u0 * m * one_plus_cos2;
    Quartic {
        a: [
            m * b,
            -(b * (sin2 * f.zw + cos2 * f.xu)),
            -(m * f.u0 * f.mw) + b * stiffness,
            f.mw * (cos2 * f.u0 * f.xu + sin2 * f.x0),
            -(stiffness * f.u0 * f.mw),
        ],
        delta3: b * f.lift * f.mw * f.u0 * sin2 * bracket,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::{Aero, Load, Units};
    use stability::{Interval, quartic_delta3};

    fn box_of(aero: Aero, weight: f64) -> SlungLoad {
        SlungLoad {
            units: Units::Imperial,
            load: Load {
                length: 20.0,
                width: 8.0,
                height: 8.0,
                weight,
                gyration: None,
            },
            aero,
        }
    }

    fn aero() -> Aero {
        SlungLoad::container_8x8x20().aero
    }

    #[test]
    fn the_factored_delta3_is_the_expanded_one() {
        for aero in [
            aero(),
            Aero {
                cl_alpha: -0.3,
                cy_beta: -0.4,
                cn_beta: -0.2,
                ..aero()
            },
        ] {
            let system = box_of(aero, 10_000.0);
            for scales in [Scales::PHYSICAL, Scales::natural(&system)] {
                let consts = AeroConstants::<f64>::new(&system, &scales);
                let i = inertias::<f64>(&system, WheelShape::Disk, 0.05, 3.0, &scales);
                for delta in [0.01, 0.05, 0.3, 2.0] {
                    let f = FlightCondition::new(&consts, delta);
                    for l in [30.0, 100.0, 900.0] {
                        let u = scales.length / l;
                        for q in [
                            lateral(&i, &f, u, 0.0),
                            lateral(&i, &f, u, 3.7 * i.mass),
                            longitudinal(&i, &f, u),
                        ] {
                            let expanded = quartic_delta3(&q.a);
                            let scale = q.a[1] * q.a[2] * q.a[3];
                            assert!(
                                (q.delta3 - expanded).abs() <= 1e-12 * scale.abs(),
                                "δ {delta} l {l}: {} vs {expanded}",
                                q.delta3
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn exact_boundaries_give_an_exact_zero() {
        let cases = [
            Aero {
                cn_beta: 0.0,
                ..aero()
            },
            Aero {
                cy_beta: -0.8,
                cd: 0.8,
                ..aero()
            },
            Aero {
                cl_alpha: 0.0,
                ..aero()
            },
        ];
        for (n, a) in cases.into_iter().enumerate() {
            let system = box_of(a, 10_000.0);
            let scales = Scales::natural(&system);
            let consts = AeroConstants::<Interval>::new(&system, &scales);
            let i = inertias::<Interval>(&system, WheelShape::Disk, 0.05, 3.0, &scales);
            let f = FlightCondition::new(&consts, Interval::point(0.05));
            let u = Interval::point(0.2);
            let q = if n < 2 {
                lateral(&i, &f, u, Interval::point(2.0))
            } else {
                longitudinal(&i, &f, u)
            };
            assert_eq!(q.delta3, Interval::point(0.0), "case {n}");
        }
    }

    #[test]
    fn natural_units_change_no_margin_and_keep_huge_loads_finite() {
        let system = box_of(aero(), 10_000.0);
        let eta = |q: Quartic<f64>| q.delta3 / (q.a[1] * q.a[2] * q.a[3]);
        let margins = |system: &SlungLoad, scales: &Scales| {
            let consts = AeroConstants::<f64>::new(system, scales);
            let i = inertias::<f64>(system, WheelShape::Ring, 0.1, 2.0, scales);
            let f = FlightCondition::new(&consts, 0.04);
            let u = scales.length / 80.0;
            // s = H²/A' has the dimension of mass·length²/time².
            let s_physical = 40.0 * system.load.weight / system.units.gravity();
            let s: f64 = scales.convert(s_physical, 1, 2, -2);
            [eta(lateral(&i, &f, u, s)), eta(longitudinal(&i, &f, u))]
        };
        let physical = margins(&system, &Scales::PHYSICAL);
        let natural = margins(&system, &Scales::natural(&system));
        for (p, n) in physical.iter().zip(natural) {
            assert!((p - n).abs() < 1e-12, "{p} vs {n}");
        }
        // A 1e40 lbf load overflows a product of physical coefficients but
        // not of natural ones.
        let huge = box_of(aero(), 1e40);
        let natural = margins(&huge, &Scales::natural(&huge));
        assert!(natural.iter().all(|m| m.is_finite()), "{natural:?}");
    }
}
