//! The equations of motion, matrices (1) and (2), as first-order systems
//! `ẋ = A x`, and their exact response `x(t) = e^{A t} x(0)`.
//!
//! Matrices (1) and (2) are a descriptor system: matrix (1) has an unknown
//! with no derivative (the tension change `ΔT`) and a row with no derivative
//! (the rigid cable, `−a x′ + h z′ = 0`). Those are eliminated here, not
//! integrated (derivation in `docs/physics.md`, §4):
//!
//! * **Longitudinal**, state `(x′, u, θ, q)`. The cable row gives
//!   `z′ = x′ tan γ` and, differentiated with rows 4–5, `w = U0 θ + u tan γ`.
//!   `h·row 1 + a·row 2` is free of `ΔT`, and with those substitutions reads
//!   `m u̇ = (cos²γ Xu + sin²γ Zw) u + sin γ cos γ (U0 Zw − X0) θ + (X0/a) x′`;
//!   row 3 is `B′ q̇ = Mw (U0 θ + u tan γ)`. `ΔT` then follows algebraically:
//!   `ΔT = −sin γ Xu u + cos γ Zw w − cos γ X0 θ`. The characteristic
//!   polynomial of this 4 × 4 `A` is Eq. (3) divided by `m B′ l²`.
//! * **Lateral**, state `(v, ψ, r, φ, p, y′)` with `r = ψ̇`, `p = φ̇`. No
//!   unknown is algebraic: each row of matrix (2) is solved for its highest
//!   derivative. The characteristic polynomial is `λ²` times Eq. (4)
//!   divided by `m C′`. The double root at `λ = 0` is one Jordan block: the
//!   roll angle `φ` enters no equation (nothing restores roll with the cable
//!   at the c.m. and `Lv = 0`), and `A′ p − H ψ` is conserved (row 2
//!   integrated once). A disturbance that starts with `A′ p − H ψ = 0` ends
//!   with the roll angle at a constant offset; otherwise the load ends up
//!   rolling at a constant rate.
//!
//! ```
//! use slungwheel_model::{SlungLoad, StateSpace, Wheel};
//! let system = SlungLoad::container_8x8x20();
//! let lateral = StateSpace::lateral(&system.mass(&Wheel::none()), &system.flight(0.05), 100.0);
//! assert_eq!(lateral.a.shape(), (6, 6));
//! assert_eq!(lateral.states[0].name, "sway_velocity");
//! ```

use nalgebra::{DMatrix, DVector};

use crate::quartic::Mode;
use crate::system::{FlightCondition, MassProperties};

/// What a state measures, which fixes its unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// A displacement, in the problem's length unit.
    Length,
    /// A velocity, in the problem's length unit per second.
    Speed,
    /// An angle, in radians.
    Angle,
    /// An angular rate, in radians per second.
    AngularRate,
}

/// One component of the state vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateVariable {
    /// Name in files, e.g. `"sway_velocity"`.
    pub name: &'static str,
    /// The paper's symbol, e.g. `"v"`.
    pub symbol: &'static str,
    /// What it measures.
    pub quantity: Quantity,
}

const fn state(name: &'static str, symbol: &'static str, quantity: Quantity) -> StateVariable {
    StateVariable {
        name,
        symbol,
        quantity,
    }
}

/// The lateral state `(v, ψ, r, φ, p, y′)`.
pub const LATERAL_STATES: [StateVariable; 6] = [
    state("sway_velocity", "v", Quantity::Speed),
    state("yaw_angle", "ψ", Quantity::Angle),
    state("yaw_rate", "r", Quantity::AngularRate),
    state("roll_angle", "φ", Quantity::Angle),
    state("roll_rate", "p", Quantity::AngularRate),
    state("sway_displacement", "y′", Quantity::Length),
];

/// The longitudinal state `(x′, u, θ, q)`; `z′ = x′ tan γ` and
/// `w = U0 θ + u tan γ` follow from it.
pub const LONGITUDINAL_STATES: [StateVariable; 4] = [
    state("surge_displacement", "x′", Quantity::Length),
    state("surge_velocity", "u", Quantity::Speed),
    state("pitch_angle", "θ", Quantity::Angle),
    state("pitch_rate", "q", Quantity::AngularRate),
];

/// Indices into the lateral state.
pub mod lateral {
    /// `v`.
    pub const SWAY_VELOCITY: usize = 0;
    /// `ψ`.
    pub const YAW_ANGLE: usize = 1;
    /// `r = ψ̇`.
    pub const YAW_RATE: usize = 2;
    /// `φ`.
    pub const ROLL_ANGLE: usize = 3;
    /// `p = φ̇`.
    pub const ROLL_RATE: usize = 4;
    /// `y′`.
    pub const SWAY_DISPLACEMENT: usize = 5;
}

/// Indices into the longitudinal state.
pub mod longitudinal {
    /// `x′`.
    pub const SURGE_DISPLACEMENT: usize = 0;
    /// `u`.
    pub const SURGE_VELOCITY: usize = 1;
    /// `θ`.
    pub const PITCH_ANGLE: usize = 2;
    /// `q = θ̇`.
    pub const PITCH_RATE: usize = 3;
}

/// One mode's linearised motion as `ẋ = A x`.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// Which motion.
    pub mode: Mode,
    /// The state's components, in the order of `a`'s rows.
    pub states: &'static [StateVariable],
    /// The system matrix.
    pub a: DMatrix<f64>,
}

impl StateSpace {
    /// The state space of `mode`.
    pub fn new(mode: Mode, mass: &MassProperties, flight: &FlightCondition, l: f64) -> Self {
        match mode {
            Mode::Lateral => Self::lateral(mass, flight, l),
            Mode::Longitudinal => Self::longitudinal(mass, flight, l),
        }
    }

    /// Matrix (2) solved for `v̇, ψ̇, ṙ, φ̇, ṗ, ẏ′`, with `Z0 = Lv = 0`:
    /// `m v̇ = Yv v + X0 ψ − m U0 r + (X0/a) y′`, `C′ ṙ = Nv v − H p`,
    /// `A′ ṗ = H r`, `ẏ′ = v + U0 ψ`.
    pub fn lateral(mass: &MassProperties, flight: &FlightCondition, l: f64) -> Self {
        use lateral::*;
        let f = flight;
        let (m, h) = (mass.m, mass.h);
        let stiffness = f.x0 / (l * f.sin_gamma);
        let mut a = DMatrix::zeros(6, 6);
        a[(SWAY_VELOCITY, SWAY_VELOCITY)] = f.yv / m;
        a[(SWAY_VELOCITY, YAW_ANGLE)] = f.x0 / m;
        a[(SWAY_VELOCITY, YAW_RATE)] = -f.u0;
        a[(SWAY_VELOCITY, SWAY_DISPLACEMENT)] = stiffness / m;
        a[(YAW_ANGLE, YAW_RATE)] = 1.0;
        a[(YAW_RATE, SWAY_VELOCITY)] = f.nv / mass.c_yaw;
        a[(YAW_RATE, ROLL_RATE)] = -h / mass.c_yaw;
        a[(ROLL_ANGLE, ROLL_RATE)] = 1.0;
        a[(ROLL_RATE, YAW_RATE)] = h / mass.a_roll;
        a[(SWAY_DISPLACEMENT, SWAY_VELOCITY)] = 1.0;
        a[(SWAY_DISPLACEMENT, YAW_ANGLE)] = f.u0;
        StateSpace {
            mode: Mode::Lateral,
            states: &LATERAL_STATES,
            a,
        }
    }

    /// Matrix (1) with `ΔT` and the cable row eliminated, with
    /// `Xw = Zu = Mu = Z0 = 0` (see the module's documentation).
    pub fn longitudinal(mass: &MassProperties, flight: &FlightCondition, l: f64) -> Self {
        use longitudinal::*;
        let f = flight;
        let (m, sin, cos) = (mass.m, f.sin_gamma, f.cos_gamma);
        let tan = sin / cos;
        let mut a = DMatrix::zeros(4, 4);
        a[(SURGE_DISPLACEMENT, SURGE_VELOCITY)] = 1.0;
        a[(SURGE_VELOCITY, SURGE_DISPLACEMENT)] = f.x0 / (l * sin) / m;
        a[(SURGE_VELOCITY, SURGE_VELOCITY)] = (cos * cos * f.xu + sin * sin * f.zw) / m;
        a[(SURGE_VELOCITY, PITCH_ANGLE)] = sin * cos * (f.u0 * f.zw - f.x0) / m;
        a[(PITCH_ANGLE, PITCH_RATE)] = 1.0;
        a[(PITCH_RATE, SURGE_VELOCITY)] = f.mw * tan / mass.b_pitch;
        a[(PITCH_RATE, PITCH_ANGLE)] = f.mw * f.u0 / mass.b_pitch;
        StateSpace {
            mode: Mode::Longitudinal,
            states: &LONGITUDINAL_STATES,
            a,
        }
    }

    /// The exact response `x(k Δt) = (e^{A Δt})^k x(0)` for
    /// `k = 0, 1, …, steps`: one matrix exponential (nalgebra's Padé
    /// approximant with scaling and squaring), then one product per step,
    /// so the only error is rounding.
    pub fn response(&self, initial: &DVector<f64>, step: f64, steps: usize) -> Vec<DVector<f64>> {
        assert_eq!(initial.len(), self.states.len(), "one value per state");
        let transition = (&self.a * step).exp();
        let mut out = Vec::with_capacity(steps + 1);
        out.push(initial.clone());
        for k in 0..steps {
            out.push(&transition * &out[k]);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eom::{lateral_matrix, longitudinal_matrix};
    use crate::quartic::quartic;
    use crate::system::{Aero, Load, SlungLoad, Units, Wheel, WheelShape};
    use nalgebra::Complex;
    use stability::Poly;

    /// The paper's 8 × 8 × 20 ft box, and a heavier SI box with its own radii of gyration
    /// and a weaker side force, so that nothing here is tuned to one case.
    fn systems() -> [SlungLoad; 2] {
        [
            SlungLoad::container_8x8x20(),
            SlungLoad {
                units: Units::Si,
                load: Load {
                    length: 5.0,
                    width: 2.2,
                    height: 2.9,
                    weight: 61_000.0,
                    gyration: Some([1.1, 1.6, 1.7]),
                },
                aero: Aero {
                    reference_area: 7.5,
                    reference_length: 5.0,
                    cd: 1.05,
                    cl_alpha: 0.3,
                    cm_alpha: -0.6,
                    cy_beta: -0.9,
                    cn_beta: 0.45,
                    air_density: 1.1,
                },
            },
        ]
    }

    fn wheels() -> [Wheel; 3] {
        [
            Wheel::none(),
            Wheel {
                shape: WheelShape::Disk,
                fraction: 0.05,
                radius: 1.2,
                spin: 60.0,
            },
            Wheel {
                shape: WheelShape::Ring,
                fraction: 0.12,
                radius: 0.9,
                spin: 140.0,
            },
        ]
    }

    /// Every (system, wheel, δ, l) the tests run over.
    fn cases() -> Vec<(MassProperties, FlightCondition, f64)> {
        let mut out = Vec::new();
        for system in systems() {
            for wheel in wheels() {
                for delta in [0.02, 0.07, 0.3] {
                    for l in [9.0, 40.0, 210.0] {
                        out.push((system.mass(&wheel), system.flight(delta), l));
                    }
                }
            }
        }
        out
    }

    /// Each row of a polynomial matrix applied to the unknowns `z` and
    /// their first and second derivatives: `Σ_j (c0 z + c1 ż + c2 z̈)`.
    fn rows_applied(rows: &[Vec<Poly>], derivatives: [&[f64]; 3]) -> Vec<f64> {
        rows.iter()
            .map(|row| {
                row.iter()
                    .enumerate()
                    .map(|(j, entry)| {
                        // Highest power first; entries are of degree ≤ 2.
                        let c = &entry.coeffs;
                        (0..c.len())
                            .map(|k| c[c.len() - 1 - k] * derivatives[k][j])
                            .sum::<f64>()
                    })
                    .sum()
            })
            .collect()
    }

    /// A state with every component of order one in its own unit.
    fn probe(n: usize, variant: usize) -> DVector<f64> {
        DVector::from_fn(n, |i, _| ((variant * 7 + i * 13) % 11) as f64 / 5.0 - 1.0)
    }

    /// The largest term of each row, to judge its residual against.
    fn row_scale(rows: &[Vec<Poly>], derivatives: [&[f64]; 3]) -> f64 {
        rows.iter()
            .flat_map(|row| {
                row.iter().enumerate().flat_map(move |(j, entry)| {
                    let c = &entry.coeffs;
                    (0..c.len()).map(move |k| (c[c.len() - 1 - k] * derivatives[k][j]).abs())
                })
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn lateral_states_satisfy_every_row_of_matrix_2() {
        use lateral::*;
        for (mass, flight, l) in cases() {
            let system = StateSpace::lateral(&mass, &flight, l);
            for variant in 0..4 {
                let x = probe(6, variant);
                let dx = &system.a * &x;
                // Unknowns of matrix (2): (v, ψ, φ, y′).
                let z = [
                    x[SWAY_VELOCITY],
                    x[YAW_ANGLE],
                    x[ROLL_ANGLE],
                    x[SWAY_DISPLACEMENT],
                ];
                let dz = [
                    dx[SWAY_VELOCITY],
                    x[YAW_RATE],
                    x[ROLL_RATE],
                    dx[SWAY_DISPLACEMENT],
                ];
                // Only ψ and φ are of second order.
                let ddz = [0.0, dx[YAW_RATE], dx[ROLL_RATE], 0.0];
                let rows = lateral_matrix(&mass, &flight, l).rows;
                let derivatives = [&z[..], &dz[..], &ddz[..]];
                let scale = row_scale(&rows, derivatives);
                for residual in rows_applied(&rows, derivatives) {
                    assert!(residual.abs() <= 1e-13 * scale, "{residual} of {scale}");
                }
            }
        }
    }

    #[test]
    fn longitudinal_states_with_the_eliminated_unknowns_satisfy_every_row_of_matrix_1() {
        use longitudinal::*;
        for (mass, flight, l) in cases() {
            let system = StateSpace::longitudinal(&mass, &flight, l);
            let f = &flight;
            let tan = f.sin_gamma / f.cos_gamma;
            for variant in 0..4 {
                let x = probe(4, variant);
                let dx = &system.a * &x;
                let (xp, u, theta, q) = (
                    x[SURGE_DISPLACEMENT],
                    x[SURGE_VELOCITY],
                    x[PITCH_ANGLE],
                    x[PITCH_RATE],
                );
                // What the state does not carry: the cable keeps the c.m.
                // displacement perpendicular to itself, and ΔT carries the
                // force along the cable.
                let (w, zp) = (f.u0 * theta + tan * u, tan * xp);
                let dw = f.u0 * q + tan * dx[SURGE_VELOCITY];
                let tension =
                    -f.sin_gamma * f.xu * u + f.cos_gamma * f.zw * w - f.cos_gamma * f.x0 * theta;
                // Unknowns of matrix (1): (u, w, ΔT, θ, x′, z′).
                let z = [u, w, tension, theta, xp, zp];
                let dz = [dx[SURGE_VELOCITY], dw, 0.0, q, u, tan * u];
                let ddz = [0.0, 0.0, 0.0, dx[PITCH_RATE], 0.0, 0.0];
                let rows = longitudinal_matrix(&mass, &flight, l).rows;
                let derivatives = [&z[..], &dz[..], &ddz[..]];
                let scale = row_scale(&rows, derivatives);
                for residual in rows_applied(&rows, derivatives) {
                    assert!(residual.abs() <= 1e-13 * scale, "{residual} of {scale}");
                }
            }
        }
    }

    /// Pairs each root with the nearest unused eigenvalue and returns the
    /// eigenvalues left over.
    fn match_roots(
        roots: &[Complex<f64>],
        eigenvalues: &[Complex<f64>],
        tolerance: f64,
    ) -> Vec<Complex<f64>> {
        let mut left: Vec<Complex<f64>> = eigenvalues.to_vec();
        for root in roots {
            let (nearest, distance) = left
                .iter()
                .enumerate()
                .map(|(i, e)| (i, (e - root).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("as many eigenvalues as roots");
            assert!(
                distance <= tolerance,
                "root {root} has no eigenvalue within {tolerance}: {eigenvalues:?}"
            );
            left.swap_remove(nearest);
        }
        left
    }

    #[test]
    fn eigenvalues_are_the_roots_of_eqs_3_and_4_and_a_double_zero() {
        for (mass, flight, l) in cases() {
            for mode in Mode::ALL {
                let system = StateSpace::new(mode, &mass, &flight, l);
                let eigenvalues: Vec<Complex<f64>> =
                    system.a.complex_eigenvalues().iter().copied().collect();
                let roots: Vec<Complex<f64>> = stability::roots(&quartic(mode, &mass, &flight, l))
                    .iter()
                    .map(|root| root.value)
                    .collect();
                let scale = roots.iter().map(|r| r.norm()).fold(0.0, f64::max);
                let left = match_roots(&roots, &eigenvalues, 1e-7 * scale);
                match mode {
                    Mode::Longitudinal => assert!(left.is_empty()),
                    // A defective double zero splits by about √ε times the
                    // matrix's scale under rounding; nothing else is that small.
                    Mode::Lateral => {
                        assert_eq!(left.len(), 2);
                        for zero in left {
                            assert!(zero.norm() <= 1e-6 * scale, "{zero} vs {scale}");
                        }
                    }
                }
            }
        }
    }

    fn rank(matrix: &DMatrix<f64>) -> usize {
        let singular = matrix.clone().svd(false, false).singular_values;
        let largest = singular.max();
        singular.iter().filter(|&&s| s > 1e-10 * largest).count()
    }

    #[test]
    fn the_lateral_zero_roots_are_a_free_roll_angle_and_a_conserved_roll_momentum() {
        use lateral::*;
        for (mass, flight, l) in cases() {
            let a = StateSpace::lateral(&mass, &flight, l).a;
            // φ appears in no equation.
            assert!(a.column(ROLL_ANGLE).iter().all(|&x| x == 0.0));
            // d/dt (A′ p − H ψ) = 0 for every state.
            let conserved = a.row(ROLL_RATE) * mass.a_roll - a.row(YAW_ANGLE) * mass.h;
            let scale = mass.a_roll * a.row(ROLL_RATE).amax() + mass.h;
            assert!(conserved.amax() <= 1e-15 * scale, "{conserved}");
            // One eigenvector for the double zero: a Jordan block, so a
            // constant roll rate is a motion and roll can drift.
            assert_eq!(rank(&a), 5);
            assert_eq!(rank(&(&a * &a)), 4);
        }
    }

    #[test]
    fn the_response_keeps_the_roll_momentum_and_runs_backwards_to_the_start() {
        use lateral::*;
        let system = SlungLoad::container_8x8x20();
        let wheel = wheels()[1];
        let mass = system.mass(&wheel);
        let model = StateSpace::lateral(&mass, &system.flight(0.06), 80.0);
        let mut initial = DVector::zeros(6);
        initial[SWAY_VELOCITY] = 1.0;
        initial[YAW_ANGLE] = 0.05;
        initial[ROLL_RATE] = 0.01;
        let momentum = |x: &DVector<f64>| mass.a_roll * x[ROLL_RATE] - mass.h * x[YAW_ANGLE];
        let path = model.response(&initial, 0.25, 400);
        assert_eq!(path.len(), 401);
        for x in &path {
            assert!((momentum(x) - momentum(&initial)).abs() <= 1e-9 * momentum(&initial).abs());
        }
        // e^{−A t} undoes e^{A t}: the same function on −A returns the start.
        let backwards = StateSpace {
            a: -&model.a,
            ..model.clone()
        };
        let back = backwards.response(&path[400], 100.0, 1);
        assert!((&back[1] - &initial).amax() <= 1e-8 * initial.amax());
    }
}
