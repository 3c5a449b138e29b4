//! What a problem file's `[drive]` section states: the rim's material,
//! the motor, the energy supply, the housing and the bearings. Every value
//! is in the problem's units (SI: kg, m, s, N, Pa, W, J; imperial: slug,
//! ft, s, lbf, lbf/ft², ft·lbf/s, ft·lbf); `problem.rs` reads and
//! validates it.

use model::WheelShape;

/// Where the spin-up energy comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Supply {
    /// Carried in the load: a store of `specific_energy` per unit mass,
    /// delivered to the rim with `efficiency`.
    Storage {
        /// Energy per unit mass of the store (J/kg or ft·lbf/slug), `> 0`.
        specific_energy: f64,
        /// Share of the stored energy that reaches the rim, in `(0, 1]`.
        efficiency: f64,
    },
    /// Power through the cable from the aircraft: no storage mass.
    Aircraft,
}

impl Supply {
    /// The name used in files: `"storage"` or `"aircraft"`.
    pub fn name(self) -> &'static str {
        match self {
            Supply::Storage { .. } => "storage",
            Supply::Aircraft => "aircraft",
        }
    }
}

/// The installed drive's data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveSpec {
    /// Rim density `ρ` (kg/m³ or slug/ft³), `> 0`.
    pub rim_density: f64,
    /// Largest allowed rim stress `σ` (Pa or lbf/ft²), `> 0`.
    pub rim_allowable_stress: f64,
    /// Poisson's ratio `ν` of the rim, in `(−1, 0.5]`: given for a disk,
    /// whose centre stress is `(3+ν)/8·ρω²r²`; absent for a thin ring,
    /// whose hoop stress `ρω²r²` does not depend on it.
    pub poisson_ratio: Option<f64>,
    /// Motor torque per unit motor mass (N·m/kg or ft·lbf/slug), `> 0`.
    pub motor_torque_density: f64,
    /// The motor's power limit (W or ft·lbf/s), `> 0`.
    pub motor_max_power: f64,
    /// The longest acceptable spin-up from rest, s, `> 0`.
    pub max_spin_up_time: f64,
    /// Where the energy comes from.
    pub supply: Supply,
    /// Housing mass per unit rim mass, `>= 0`.
    pub housing_fraction: f64,
    /// The largest roll or yaw rate of the box the bearings carry, rad/s, `> 0`.
    pub max_body_rate: f64,
    /// Largest bearing moment `H·max_body_rate` allowed (N·m or ft·lbf), `> 0`.
    pub max_bearing_moment: Option<f64>,
}

impl DriveSpec {
    /// `k` in the rim's peak stress `σ = k·ρ·ω²r²`: `(3+ν)/8` at the
    /// centre of a uniform disk, 1 for a thin ring.
    ///
    /// # Panics
    /// For a disk without a Poisson's ratio, which reading refuses.
    #[track_caller]
    pub fn stress_factor(&self, shape: WheelShape) -> f64 {
        match shape {
            WheelShape::Disk => {
                let nu = self
                    .poisson_ratio
                    .expect("a disk's [drive] has a poisson_ratio");
                (3.0 + nu) / 8.0
            }
            WheelShape::Ring => 1.0,
        }
    }
}
