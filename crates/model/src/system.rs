//! The physical system: units, the box, the wheel, the aerodynamics, and
//! what follows from them at a flight condition.

use serde::{Deserialize, Serialize};

use crate::family::{AeroConstants, Inertias, Scales};

/// The unit system of a problem; everything inside is consistent in it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    /// ft, lbf, slug, s.
    Imperial,
    /// m, N, kg, s.
    Si,
}

impl Units {
    /// Standard gravity in this system.
    pub fn gravity(self) -> f64 {
        match self {
            Units::Imperial => 32.174,
            Units::Si => 9.80665,
        }
    }

    /// The name used in files: `"imperial"` or `"si"`.
    pub fn name(self) -> &'static str {
        match self {
            Units::Imperial => "imperial",
            Units::Si => "si",
        }
    }

    /// Unit of length.
    pub fn length(self) -> &'static str {
        match self {
            Units::Imperial => "ft",
            Units::Si => "m",
        }
    }

    /// Unit of force (weights).
    pub fn force(self) -> &'static str {
        match self {
            Units::Imperial => "lbf",
            Units::Si => "N",
        }
    }

    /// Unit of mass.
    pub fn mass(self) -> &'static str {
        match self {
            Units::Imperial => "slug",
            Units::Si => "kg",
        }
    }

    /// Unit of energy.
    pub fn energy(self) -> &'static str {
        match self {
            Units::Imperial => "ft·lbf",
            Units::Si => "J",
        }
    }

    /// Unit of speed.
    pub fn speed(self) -> &'static str {
        match self {
            Units::Imperial => "ft/s",
            Units::Si => "m/s",
        }
    }

    /// Unit in which airspeeds are given and reported: knots for
    /// imperial (pilots' unit), m/s for SI.
    pub fn airspeed(self) -> &'static str {
        match self {
            Units::Imperial => "kt",
            Units::Si => "m/s",
        }
    }

    /// One airspeed unit in the speed unit: 1 kt = 1852 m per hour
    /// = 1852/(3600 · 0.3048) ft/s exactly; 1 for SI.
    pub fn speed_per_airspeed(self) -> f64 {
        match self {
            Units::Imperial => 1852.0 / (3600.0 * 0.3048),
            Units::Si => 1.0,
        }
    }

    /// Unit of angular momentum.
    pub fn angular_momentum(self) -> &'static str {
        match self {
            Units::Imperial => "slug·ft²/s",
            Units::Si => "kg·m²/s",
        }
    }

    /// Unit of air density.
    pub fn density(self) -> &'static str {
        match self {
            Units::Imperial => "slug/ft³",
            Units::Si => "kg/m³",
        }
    }
}

/// The slung box, wheel included in its weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Load {
    /// `Lx`, along the flight path.
    pub length: f64,
    /// `Ly`.
    pub width: f64,
    /// `Lz`.
    pub height: f64,
    /// Total slung weight `W` (box + cargo + wheel).
    pub weight: f64,
    /// Radii of gyration about x, y, z of the box without wheel; `None`
    /// means a uniform solid box.
    pub gyration: Option<[f64; 3]>,
}

impl Load {
    /// Squared radii of gyration `(kx², ky², kz²)` of the box without wheel.
    pub fn gyration_squared(&self) -> [f64; 3] {
        self.gyration_squared_in()
    }

    /// [`Load::gyration_squared`] in any number type.
    pub fn gyration_squared_in<T: stability::Real>(&self) -> [T; 3] {
        let k = T::from_f64;
        match self.gyration {
            Some(radii) => radii.map(|r| k(r) * k(r)),
            None => {
                let [lx2, ly2, lz2] = [self.length, self.width, self.height].map(|x| k(x) * k(x));
                let twelve = k(12.0);
                [
                    (ly2 + lz2) / twelve,
                    (lx2 + lz2) / twelve,
                    (lx2 + ly2) / twelve,
                ]
            }
        }
    }

    /// The largest wheel radius that fits: the wheel spins about the y axis,
    /// so it lies in the x–z plane.
    pub fn max_wheel_radius(&self) -> f64 {
        self.max_wheel_radius_about([0.0, 1.0, 0.0])
    }

    /// The largest wheel radius that fits, centred in the box, when it
    /// spins about the unit vector `e`: a disk of radius r reaches
    /// `r·sqrt(1 − ej²)` from the centre along each axis j, which must stay
    /// within half the box's size along j.
    pub fn max_wheel_radius_about(&self, e: [f64; 3]) -> f64 {
        [self.length, self.width, self.height]
            .iter()
            .zip(e)
            .map(|(size, ej)| 0.5 * size / (1.0 - ej * ej).max(0.0).sqrt())
            .fold(f64::INFINITY, f64::min)
    }
}

/// Aerodynamic coefficients, slopes per radian, Poli & Cromack sign
/// conventions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aero {
    /// `S`.
    pub reference_area: f64,
    /// `b` and `c̄`.
    pub reference_length: f64,
    /// `CD`.
    pub cd: f64,
    /// `CLα`.
    pub cl_alpha: f64,
    /// `Cmα`.
    pub cm_alpha: f64,
    /// `CYβ`.
    pub cy_beta: f64,
    /// `Cnβ`.
    pub cn_beta: f64,
    /// `ρ`.
    pub air_density: f64,
}

/// Shape of the wheel, which fixes its inertia factors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WheelShape {
    /// Uniform disk: `C1 = ½ m1 r²`, `A1 = ¼ m1 r²`.
    Disk,
    /// Thin ring: `C1 = m1 r²`, `A1 = ½ m1 r²`.
    Ring,
}

impl WheelShape {
    /// Polar inertia factor `kp` in `C1 = kp m1 r²`.
    pub fn polar_factor(self) -> f64 {
        match self {
            WheelShape::Disk => 0.5,
            WheelShape::Ring => 1.0,
        }
    }

    /// Transverse inertia factor `kt` in `A1 = kt m1 r²`.
    pub fn transverse_factor(self) -> f64 {
        match self {
            WheelShape::Disk => 0.25,
            WheelShape::Ring => 0.5,
        }
    }

    /// The name used in files: `"disk"` or `"ring"`.
    pub fn name(self) -> &'static str {
        match self {
            WheelShape::Disk => "disk",
            WheelShape::Ring => "ring",
        }
    }
}

/// A reaction wheel: a design point of the sizing problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wheel {
    /// Disk or ring.
    pub shape: WheelShape,
    /// Weight fraction `w = W1/W`.
    pub fraction: f64,
    /// Radius `r`.
    pub radius: f64,
    /// Spin rate `ω1`, rad/s.
    pub spin: f64,
}

impl Wheel {
    /// No wheel at all (`w = 0`): the paper's box alone.
    pub fn none() -> Self {
        Wheel {
            shape: WheelShape::Disk,
            fraction: 0.0,
            radius: 0.0,
            spin: 0.0,
        }
    }

    /// Rim speed `ω1 r`.
    pub fn tip_speed(&self) -> f64 {
        self.spin * self.radius
    }
}

/// The slung system: what a problem file's `units`, `[load]` and `[aero]`
/// describe.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlungLoad {
    /// Unit system of every number here.
    pub units: Units,
    /// The box.
    pub load: Load,
    /// Its aerodynamics.
    pub aero: Aero,
}

/// Inertias of box plus wheel that enter Eqs. (3) and (4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Total mass `m = W/g`.
    pub m: f64,
    /// Wheel mass `m1 = w m`.
    pub m1: f64,
    /// Wheel polar inertia `C1 = kp m1 r²`.
    pub c1: f64,
    /// `A' = Ab + A1` (roll).
    pub a_roll: f64,
    /// `B' = Bb + C1` (pitch; the paper drops `C1`, we keep it).
    pub b_pitch: f64,
    /// `C' = Cb + A1` (yaw).
    pub c_yaw: f64,
    /// Angular momentum of the wheel `H = C1 ω1`.
    pub h: f64,
}

impl MassProperties {
    /// Spin energy `E = ½ C1 ω1²`.
    pub fn spin_energy(&self) -> f64 {
        if self.c1 > 0.0 {
            0.5 * self.h * self.h / self.c1
        } else {
            0.0
        }
    }
}

/// Everything at one drag-to-weight ratio δ that does not depend on the
/// cable or the wheel: steady flight and the stability derivatives (per
/// unit velocity). Steady state has α = β = 0, so `Z0 = Zu = Mu = Lv = Xw
/// = 0`. Generic over the number type so that proofs can enclose it
/// ([`crate::family`]); `f64` by default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightCondition<T = f64> {
    /// δ = D/W.
    pub drag_to_weight: T,
    /// Drag `D = δW`.
    pub drag: T,
    /// Dynamic pressure `q = D/(S CD)`.
    pub dynamic_pressure: T,
    /// Speed `U0 = sqrt(2q/ρ)`.
    pub u0: T,
    /// `sin γ`, the cable's trail angle from the vertical (`tan γ = δ`).
    pub sin_gamma: T,
    /// `cos γ`.
    pub cos_gamma: T,
    /// `sin² γ = δ²/(1 + δ²)`.
    pub sin2_gamma: T,
    /// `cos² γ = 1/(1 + δ²)`.
    pub cos2_gamma: T,
    /// Steady cable tension `T0 = W sqrt(1 + δ²)`: the cable's restoring
    /// stiffness per unit sway is `T0/l = −X0/a`.
    pub tension: T,
    /// `D/U0 = qS CD/U0`: `−Xu/2`.
    pub drag_per_velocity: T,
    /// `X0 = −D`.
    pub x0: T,
    /// `Xu = −2D/U0`.
    pub xu: T,
    /// `Zw = −qS(CLα + CD)/U0`.
    pub zw: T,
    /// `Mw = qS c̄ Cmα/U0`.
    pub mw: T,
    /// `Yv = qS CYβ/U0`.
    pub yv: T,
    /// `Nv = qS b Cnβ/U0`.
    pub nv: T,
    /// `qS CLα/U0`: the lift-curve part of `Zw`, the factor that decides
    /// the longitudinal Eq. (5) (zero exactly when `CLα = 0`).
    pub lift: T,
    /// `−Yv U0 − D = qS(−CYβ − CD)`: side force beyond drag, the factor
    /// that decides the lateral Eq. (5) (zero exactly when `CYβ = −CD`).
    pub side_excess: T,
}

impl SlungLoad {
    /// The paper's 8×8×20 ft, 10 000 lbf container (uniform box) with the
    /// aerodynamics of `problems/container-8x8x20.toml`, which stand in for
    /// Poli & Cromack's data (the paper uses them but does not print them).
    pub fn container_8x8x20() -> Self {
        SlungLoad {
            units: Units::Imperial,
            load: Load {
                length: 20.0,
                width: 8.0,
                height: 8.0,
                weight: 10_000.0,
                gyration: None,
            },
            aero: Aero {
                reference_area: 64.0,
                reference_length: 20.0,
                cd: 0.8,
                cl_alpha: 0.5,
                cm_alpha: -1.0,
                cy_beta: -1.5,
                cn_beta: 0.3,
                air_density: 0.002377,
            },
        }
    }

    /// Total mass `m = W/g`.
    pub fn total_mass(&self) -> f64 {
        self.load.weight / self.units.gravity()
    }

    /// Inertias of box and wheel.
    pub fn mass(&self, wheel: &Wheel) -> MassProperties {
        let i: Inertias<f64> = crate::family::inertias(
            self,
            wheel.shape,
            wheel.fraction,
            wheel.radius,
            &Scales::PHYSICAL,
        );
        MassProperties {
            m: i.mass,
            m1: wheel.fraction * i.mass,
            c1: i.polar,
            a_roll: i.roll,
            b_pitch: i.pitch,
            c_yaw: i.yaw,
            h: i.polar * wheel.spin,
        }
    }

    /// The airspeed `U0` at δ = D/W, in [`Units::airspeed`] (kt or m/s):
    /// from `D = δW = ½ρU0²·S·CD`.
    pub fn airspeed(&self, drag_to_weight: f64) -> f64 {
        self.flight(drag_to_weight).u0 / self.units.speed_per_airspeed()
    }

    /// The D/W flown at airspeed `airspeed` (kt or m/s), the inverse of
    /// [`SlungLoad::airspeed`]: `δ = ρU0²·S·CD/(2W)`, increasing in `U0`.
    pub fn drag_to_weight_at(&self, airspeed: f64) -> f64 {
        let a = &self.aero;
        let u0 = airspeed * self.units.speed_per_airspeed();
        a.air_density * u0 * u0 * a.reference_area * a.cd / (2.0 * self.load.weight)
    }

    /// Steady flight and stability derivatives at δ = D/W, in the
    /// problem's units.
    pub fn flight(&self, drag_to_weight: f64) -> FlightCondition {
        FlightCondition::new(&AeroConstants::new(self, &Scales::PHYSICAL), drag_to_weight)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 60 kt is 101.27 ft/s; the container's drag there, ½ρU²·S·CD, is
    /// 624 lbf of its 10 000 lbf, worked out by hand from the definition.
    #[test]
    fn airspeed_and_drag_to_weight_are_inverse() {
        let system = SlungLoad::container_8x8x20();
        let u = 60.0 * 6_076.115_485_564_304 / 3600.0;
        let drag = 0.5 * 0.002377 * u * u * 64.0 * 0.8;
        let delta = system.drag_to_weight_at(60.0);
        assert!((delta - drag / 10_000.0).abs() <= 1e-15, "{delta}");
        assert!((system.airspeed(delta) - 60.0).abs() <= 1e-12);
        for delta in [0.03, 0.1, 2.0] {
            let back = system.drag_to_weight_at(system.airspeed(delta));
            assert!((back - delta).abs() <= 1e-15 * delta.max(1.0), "{delta}");
        }
        assert_eq!(Units::Si.speed_per_airspeed(), 1.0);
        assert_eq!(Units::Imperial.airspeed(), "kt");
    }
}
