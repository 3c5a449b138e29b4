//! The coupled motion of the slung box when the wheel's spin axis `e` points
//! anywhere in body axes (x forward, y starboard, z down).
//!
//! With `e` along the pitch axis y the motion splits into the longitudinal
//! Eq. (1) and the lateral Eq. (2) of Micale & Poli. Any other axis couples
//! them through the rotational rows, which become, with `λ = d/dt`, rates
//! `(p, q, r) = λ(φ, θ, ψ)`, the inertia tensor `I` of box plus wheel and
//! the wheel's angular momentum `h = H e`:
//!
//! * roll:  `(I λ²(φ, θ, ψ))_x + λ(hz θ − hy ψ) − Lv v = 0`
//! * pitch: `Mu u + Mw w − (I λ²(φ, θ, ψ))_y − λ(hx ψ − hz φ) = 0`
//! * yaw:   `(I λ²(φ, θ, ψ))_z + λ(hy φ − hx θ) − Nv v = 0`
//!
//! the components of `I ω̇ + ω × h = M`, each with the sign its row has in
//! Eqs. (1)–(2); `h = (0, H, 0)` gives back the `∓λω1C1` entries of Eq. (2).
//! The wheel's tensor is `A1(𝟙 − e eᵀ) + C1 e eᵀ`, so along y it adds `A1`,
//! `C1`, `A1` to the box's principal inertias, the `A′ = Ab + A1`,
//! `B′ = Bb + C1`, `C′ = Cb + A1` of the pitch-axis model, and off the axes
//! its products of inertia `(C1 − A1) ej ek` join the rotational rows by
//! `λ²` terms. [`coupled_matrix`] is the 10 × 10 polynomial matrix.
//!
//! Its determinant is `(Ixx/l) λ² p(λ)` with `p` of degree 8. The factor
//! `λ²` holds for every axis: no force or moment depends on the roll angle
//! (`Z0 = 0`, cable at the centre of mass), so any constant roll angle is an
//! equilibrium; and no roll moment depends on anything but rates and
//! accelerations (`Lv = 0`), so the roll row integrates once, to the
//! conservation of the roll component of angular momentum. Both are the
//! neutral integrals Eq. (4) also leaves out.
//!
//! [`coupled_characteristic`] computes `p` from a closed form, and
//! [`coupled_polynomial`] the same divided by `l²` in any number type and
//! unit system ([`crate::family`]), for enclosures and natural units.
//! Eliminating
//! the kinematic rows and the cable tension, dividing the roll row and the
//! roll column by `λ` (which removes `λ²`), and eliminating roll with its
//! constant pivot `Ixx` leaves a 4 × 4 determinant whose expansion is
//!
//! `p = Long·Lat + (hy²/Ixx)·G·Long + (hz²/Ixx)·F·Lat + F·G·λ²·(β² + 2αγ − α²λ²)`
//!
//! * `Long`: Eq. (3) with `B′ → Iyy − Ixy²/Ixx`;
//! * `Lat`: Eq. (4) without spin and with `C′ → Izz − Ixz²/Ixx`;
//! * `F = m l² λ² − (h²Xu + a²Zw) λ − X0 l²/a` and `G = m λ² − Yv λ − X0/a`,
//!   the longitudinal and lateral pendulums on the cable;
//! * `α = Iyz − Ixy Ixz/Ixx`, `β = hx + (Ixy hy + Ixz hz)/Ixx`,
//!   `γ = hy hz/Ixx`: what couples pitch to yaw once roll is eliminated.
//!
//! A term `γ²·F·G` that the elimination makes twice with opposite signs is
//! cancelled by hand, so that a fast wheel costs no accuracy. Along y,
//! `hx = hz = α = β = γ = 0` and `p` is Eq. (3) times Eq. (4), whose spin
//! term is `(H²/A′)·G`. The leading coefficient is `m² l² det(I)/Ixx > 0`.
//!
//! ```
//! use slungwheel_model::{CoupledMass, SlungLoad, SpinAxis, Wheel, WheelShape};
//! use slungwheel_model::{coupled_characteristic, lateral_quartic, longitudinal_quartic};
//!
//! let system = SlungLoad::container_8x8x20();
//! let disk = Wheel { shape: WheelShape::Disk, fraction: 0.1, radius: 3.5, spin: 30.0 };
//! let flight = system.flight(0.1);
//! // Along pitch: Eq. (3) times Eq. (4); the constant terms show it.
//! let pitch = CoupledMass::new(&system, &disk, &SpinAxis::Pitch);
//! let p = coupled_characteristic(&pitch, &flight, 150.0);
//! let mass = system.mass(&disk);
//! let product = longitudinal_quartic(&mass, &flight, 150.0)[4] * lateral_quartic(&mass, &flight, 150.0)[4];
//! assert!((p[8] - product).abs() < 1e-14 * product);
//! // Tilted 20° toward yaw: one polynomial for the whole motion.
//! let tilted = CoupledMass::new(&system, &disk, &SpinAxis::tilt(20.0, 0.0).unwrap());
//! let p = coupled_characteristic(&tilted, &flight, 150.0);
//! assert!(p.iter().all(|&a| a > 0.0));
//! ```

use stability::{Poly, Real, Ring};

use crate::eom::{PolyMatrix, k, linear, quadratic};
use crate::error::ModelError;
use crate::family::{self, Inertias, MassParts, Scales};
use crate::system::{FlightCondition, SlungLoad, Wheel};

/// The direction of the wheel's spin axis in body axes (x forward,
/// y starboard, z down).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum SpinAxis {
    /// Along the pitch axis y, `e = (0, 1, 0)`: the uncoupled Eqs. (1)–(2).
    #[default]
    Pitch,
    /// A fixed direction `e`; its length does not matter.
    /// [`SpinAxis::vector`] builds it from input, refusing a vector without
    /// a direction.
    Vector([f64; 3]),
    /// Tilted from the pitch axis by `a = tilt_to_yaw` toward z and
    /// `b = tilt_to_roll` toward x, in degrees:
    /// `e = (sin b, cos a cos b, sin a cos b)`.
    Tilt {
        /// `a`, degrees.
        tilt_to_yaw: f64,
        /// `b`, degrees.
        tilt_to_roll: f64,
    },
}

impl SpinAxis {
    /// The axis along `direction`, normalised to unit length.
    pub fn vector(direction: [f64; 3]) -> Result<Self, ModelError> {
        let norm = norm(direction);
        if !(norm.is_finite() && norm > 0.0) {
            return Err(ModelError::AxisWithoutDirection(direction));
        }
        Ok(SpinAxis::Vector(direction.map(|c| c / norm)))
    }

    /// The axis tilted from pitch by `tilt_to_yaw` and `tilt_to_roll`
    /// degrees (see [`SpinAxis::Tilt`]).
    pub fn tilt(tilt_to_yaw: f64, tilt_to_roll: f64) -> Result<Self, ModelError> {
        for (name, value) in [("tilt_to_yaw", tilt_to_yaw), ("tilt_to_roll", tilt_to_roll)] {
            if !value.is_finite() {
                return Err(ModelError::TiltNotFinite { name, value });
            }
        }
        Ok(SpinAxis::Tilt {
            tilt_to_yaw,
            tilt_to_roll,
        })
    }

    /// The unit vector `e` in body axes.
    ///
    /// # Panics
    /// If a [`SpinAxis::Vector`] was built by hand with no direction (zero
    /// or not finite); [`SpinAxis::vector`] refuses those.
    #[track_caller]
    pub fn unit_vector(&self) -> [f64; 3] {
        match *self {
            SpinAxis::Pitch => [0.0, 1.0, 0.0],
            SpinAxis::Vector(direction) => {
                let norm = norm(direction);
                assert!(
                    norm.is_finite() && norm > 0.0,
                    "SpinAxis::Vector({direction:?}) has no direction"
                );
                direction.map(|c| c / norm)
            }
            SpinAxis::Tilt {
                tilt_to_yaw,
                tilt_to_roll,
            } => {
                let (sin_a, cos_a) = tilt_to_yaw.to_radians().sin_cos();
                let (sin_b, cos_b) = tilt_to_roll.to_radians().sin_cos();
                [sin_b, cos_a * cos_b, sin_a * cos_b]
            }
        }
    }

    /// `(tilt_to_yaw, tilt_to_roll)` in degrees, the angles of
    /// [`SpinAxis::Tilt`] that give this axis: `b = asin ex` in [−90, 90],
    /// `a = atan2(ez, ey)` in (−180, 180]. A [`SpinAxis::Tilt`] returns its
    /// own angles.
    pub fn tilt_angles(&self) -> (f64, f64) {
        match *self {
            SpinAxis::Tilt {
                tilt_to_yaw,
                tilt_to_roll,
            } => (tilt_to_yaw, tilt_to_roll),
            _ => {
                let [ex, ey, ez] = self.unit_vector();
                (
                    ez.atan2(ey).to_degrees(),
                    ex.clamp(-1.0, 1.0).asin().to_degrees(),
                )
            }
        }
    }
}

fn norm(v: [f64; 3]) -> f64 {
    v[0].hypot(v[1]).hypot(v[2])
}

/// What the coupled equations need of the load and its wheel: the total
/// mass, the full inertia tensor and the wheel's angular momentum vector.
/// Generic over the number type, like [`crate::family`]; `f64` by default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoupledMass<T = f64> {
    /// Total mass `m = W/g`.
    pub m: T,
    /// Inertia tensor of box plus wheel about the centre of mass, in body
    /// axes: `inertia[j][k]` for `j, k` in x, y, z. Symmetric.
    pub inertia: [[T; 3]; 3],
    /// The wheel's angular momentum `h = H e = C1 ω1 e`, in body axes.
    pub h: [T; 3],
}

impl CoupledMass {
    /// Box plus `wheel` spinning about `axis`, in the problem's units.
    pub fn new(system: &SlungLoad, wheel: &Wheel, axis: &SpinAxis) -> Self {
        CoupledMass::in_units(system, wheel, axis.unit_vector(), &Scales::PHYSICAL)
    }
}

impl<T: Real> CoupledMass<T> {
    /// Box plus `wheel` spinning about the unit vector `e`, in the units
    /// `scales`.
    ///
    /// The box's tensor is its principal inertias; the wheel adds
    /// `A1(𝟙 − e eᵀ) + C1 e eᵀ`, which along y is exactly `A1`, `C1`, `A1`
    /// on the diagonal and nothing off it: the `A′`, `B′`, `C′` of
    /// [`family::inertias`], to the last bit.
    pub fn in_units(system: &SlungLoad, wheel: &Wheel, e: [T; 3], scales: &Scales) -> Self {
        let parts: MassParts<T> =
            family::mass_parts(system, wheel.shape, wheel.fraction, wheel.radius, scales);
        let (c1, a1) = (parts.polar, parts.transverse);
        let one = T::from_f64(1.0);
        let inertia = std::array::from_fn(|j| {
            std::array::from_fn(|k| {
                if j == k {
                    let along = e[j] * e[j];
                    parts.box_principal[j] + (a1 * (one - along) + c1 * along)
                } else {
                    // ej·ek first, so that the tensor is exactly symmetric.
                    (c1 - a1) * (e[j] * e[k])
                }
            })
        });
        // A spin rate has the dimension 1/time.
        let spin: T = scales.convert(wheel.spin, 0, 0, -1);
        let momentum = c1 * spin;
        CoupledMass {
            m: parts.mass,
            inertia,
            h: e.map(|c| momentum * c),
        }
    }
}

/// `c2 λ² + c1 λ`: an entry of a rotational row.
fn rotational(c2: f64, c1: f64) -> Poly {
    Poly::new(vec![c2, c1, 0.0])
}

/// Eqs. (1) and (2) in one 10 × 10 polynomial matrix for a wheel about any
/// axis, unknowns `(u, w, ΔT, θ, x′, z′, v, ψ, φ, y′)`, rows in the order
/// of Eq. (1)'s then Eq. (2)'s, with the steady-state zeros
/// `Xw = Zu = Mu = Z0 = Lv = 0`.
///
/// Along the pitch axis it is exactly the block diagonal of
/// [`crate::eom::longitudinal_matrix`] and [`crate::eom::lateral_matrix`].
pub fn coupled_matrix(mass: &CoupledMass, flight: &FlightCondition, l: f64) -> PolyMatrix {
    let f = flight;
    let m = mass.m;
    let i = &mass.inertia;
    let [hx, hy, hz] = mass.h;
    let a = l * f.sin_gamma;
    let h = l * f.cos_gamma;
    let (xw, zu, mu, z0, lv) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let zero = || k(0.0);
    let row = |longitudinal: [Poly; 6], lateral: [Poly; 4]| -> Vec<Poly> {
        longitudinal.into_iter().chain(lateral).collect()
    };
    PolyMatrix {
        rows: vec![
            row(
                [
                    linear(m, -f.xu),
                    k(-xw),
                    k(-a / l),
                    k(-z0),
                    k(-f.x0 / a),
                    zero(),
                ],
                [zero(), zero(), zero(), zero()],
            ),
            row(
                [
                    k(-zu),
                    linear(m, -f.zw),
                    k(h / l),
                    linear(-m * f.u0, f.x0),
                    zero(),
                    k(-f.x0 / a),
                ],
                [zero(), zero(), zero(), zero()],
            ),
            // Pitch: M − (I ω̇)_y − (ω × h)_y, the sign of Eq. (1)'s row.
            row(
                [k(mu), k(f.mw), zero(), quadratic(-i[1][1]), zero(), zero()],
                [
                    zero(),
                    rotational(-i[1][2], -hx),
                    rotational(-i[1][0], hz),
                    zero(),
                ],
            ),
            row(
                [k(-1.0), zero(), zero(), zero(), linear(1.0, 0.0), zero()],
                [zero(), zero(), zero(), zero()],
            ),
            row(
                [zero(), k(-1.0), zero(), k(f.u0), zero(), linear(1.0, 0.0)],
                [zero(), zero(), zero(), zero()],
            ),
            row(
                [zero(), zero(), zero(), zero(), k(-a), k(h)],
                [zero(), zero(), zero(), zero()],
            ),
            row(
                [zero(), zero(), zero(), zero(), zero(), zero()],
                [
                    linear(m, -f.yv),
                    linear(m * f.u0, -f.x0),
                    k(z0),
                    k(-f.x0 / a),
                ],
            ),
            // Roll: (I ω̇)_x + (ω × h)_x − L, the sign of Eq. (2)'s row.
            row(
                [
                    zero(),
                    zero(),
                    zero(),
                    rotational(i[0][1], hz),
                    zero(),
                    zero(),
                ],
                [k(-lv), rotational(i[0][2], -hy), quadratic(i[0][0]), zero()],
            ),
            // Yaw: (I ω̇)_z + (ω × h)_z − N.
            row(
                [
                    zero(),
                    zero(),
                    zero(),
                    rotational(i[2][1], -hx),
                    zero(),
                    zero(),
                ],
                [
                    k(-f.nv),
                    quadratic(i[2][2]),
                    rotational(i[2][0], hy),
                    zero(),
                ],
            ),
            row(
                [zero(), zero(), zero(), zero(), zero(), zero()],
                [k(-1.0), k(-f.u0), zero(), linear(1.0, 0.0)],
            ),
        ],
    }
}

/// The characteristic polynomial `p` of the coupled motion, degree 8,
/// coefficients highest power of λ first: `det(coupled_matrix) =
/// (Ixx/l) λ² p(λ)`, and along the pitch axis `p` = Eq. (3) · Eq. (4).
#[inline]
pub fn coupled_characteristic(mass: &CoupledMass, flight: &FlightCondition, l: f64) -> [f64; 9] {
    coupled_polynomial(mass, flight, 1.0 / l).map(|c| c * l * l)
}

/// `p/l²` in any number type and unit system, at inverse cable length
/// `u = 1/l`: the factor `l²` that Eq. (3) carries divided out, as
/// [`family::longitudinal`] does, so that the longitudinal pendulum is
/// `F/l² = m λ² − (cos²γ Xu + sin²γ Zw) λ + T0 u`.
///
/// From the closed form in the [module documentation](self): the two
/// quartics of [`crate::family`] without spin and five small products, no
/// matrix.
#[inline]
pub fn coupled_polynomial<T: Real>(
    mass: &CoupledMass<T>,
    flight: &FlightCondition<T>,
    inverse_length: T,
) -> [T; 9] {
    let f = flight;
    let i = &mass.inertia;
    let [hx, hy, hz] = mass.h;
    let ixx = i[0][0];
    let (ixy, ixz, iyz) = (i[0][1], i[0][2], i[1][2]);
    let zero = T::from_f64(0.0);
    // Eqs. (3) and (4) read only the mass and these three inertias; NaN
    // makes any other use show. Their spin terms are added below, split by
    // component.
    let reduced = Inertias {
        mass: mass.m,
        polar: T::from_f64(f64::NAN),
        roll: ixx,
        pitch: i[1][1] - ixy * ixy / ixx,
        yaw: i[2][2] - ixz * ixz / ixx,
    };
    let longitudinal = family::longitudinal(&reduced, f, inverse_length).a;
    let lateral = family::lateral(&reduced, f, inverse_length, zero).a;
    let stiffness = f.tension * inverse_length;
    let longitudinal_pendulum = [
        mass.m,
        -(f.sin2_gamma * f.zw + f.cos2_gamma * f.xu),
        stiffness,
    ];
    // Eq. (4) is Lat + (H²/A′)·G.
    let lateral_pendulum = [mass.m, -f.yv, stiffness];

    let alpha = iyz - ixy * ixz / ixx;
    let beta = hx + (ixy * hy + ixz * hz) / ixx;
    let gamma = hy * hz / ixx;

    let mut p: [T; 9] = convolve(&longitudinal, &lateral);
    let yaw_spin: [T; 7] = convolve(&lateral_pendulum, &longitudinal);
    let pitch_spin: [T; 7] = convolve(&longitudinal_pendulum, &lateral);
    let (s_yaw, s_pitch) = (hy * hy / ixx, hz * hz / ixx);
    for (c, (y, z)) in p[2..].iter_mut().zip(yaw_spin.iter().zip(pitch_spin)) {
        *c = *c + s_yaw * *y + s_pitch * z;
    }
    let pendulums: [T; 5] = convolve(&longitudinal_pendulum, &lateral_pendulum);
    let by_lambda4 = -(alpha * alpha);
    let by_lambda2 = beta * beta + T::from_f64(2.0) * alpha * gamma;
    for (k, &fg) in pendulums.iter().enumerate() {
        p[k] = p[k] + by_lambda4 * fg;
        p[k + 2] = p[k + 2] + by_lambda2 * fg;
    }
    p
}

/// The product of two polynomials, coefficients highest power first;
/// `N` must be the length of the product.
#[inline]
fn convolve<T: Ring, const N: usize>(p: &[T], q: &[T]) -> [T; N] {
    debug_assert_eq!(p.len() + q.len() - 1, N);
    let mut out = [T::from_f64(0.0); N];
    for (j, &pj) in p.iter().enumerate() {
        for (k, &qk) in q.iter().enumerate() {
            out[j + k] = out[j + k] + pj * qk;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::WheelShape;

    fn heavy_disk(spin: f64) -> Wheel {
        Wheel {
            shape: WheelShape::Disk,
            fraction: 0.1,
            radius: 3.5,
            spin,
        }
    }

    #[test]
    fn tilt_angles_give_the_unit_vector_of_the_issue() {
        let e = SpinAxis::tilt(20.0, 30.0).unwrap().unit_vector();
        let (a, b) = (20f64.to_radians(), 30f64.to_radians());
        let expected = [b.sin(), a.cos() * b.cos(), a.sin() * b.cos()];
        for (x, y) in e.iter().zip(expected) {
            assert!((x - y).abs() < 1e-15);
        }
        assert!((norm(e) - 1.0).abs() < 1e-15);
        let (a, b) = SpinAxis::vector(e).unwrap().tilt_angles();
        assert!(
            (a - 20.0).abs() < 1e-12 && (b - 30.0).abs() < 1e-12,
            "{a} {b}"
        );
        assert_eq!(
            SpinAxis::tilt(0.0, 0.0).unwrap().unit_vector(),
            [0.0, 1.0, 0.0]
        );
        assert_eq!(SpinAxis::Pitch.tilt_angles(), (0.0, 0.0));
    }

    #[test]
    fn an_axis_needs_a_direction_and_finite_angles() {
        assert_eq!(
            SpinAxis::vector([0.0, 0.0, 0.0]),
            Err(ModelError::AxisWithoutDirection([0.0; 3]))
        );
        assert!(SpinAxis::vector([f64::NAN, 1.0, 0.0]).is_err());
        assert!(SpinAxis::vector([f64::INFINITY, 1.0, 0.0]).is_err());
        assert!(matches!(
            SpinAxis::tilt(f64::NAN, 0.0),
            Err(ModelError::TiltNotFinite {
                name: "tilt_to_yaw",
                ..
            })
        ));
        assert!(matches!(
            SpinAxis::tilt(0.0, f64::INFINITY),
            Err(ModelError::TiltNotFinite {
                name: "tilt_to_roll",
                ..
            })
        ));
        assert_eq!(
            SpinAxis::vector([0.0, 3.0, 4.0]).unwrap(),
            SpinAxis::Vector([0.0, 0.6, 0.8])
        );
    }

    #[test]
    fn along_pitch_the_tensor_is_that_of_the_pitch_axis_model() {
        let system = SlungLoad::container_8x8x20();
        for wheel in [Wheel::none(), heavy_disk(30.0)] {
            let mass = system.mass(&wheel);
            for axis in [SpinAxis::Pitch, SpinAxis::tilt(0.0, 0.0).unwrap()] {
                let coupled = CoupledMass::new(&system, &wheel, &axis);
                assert_eq!(coupled.m, mass.m);
                let diagonal = [mass.a_roll, mass.b_pitch, mass.c_yaw];
                for (j, (row, principal)) in coupled.inertia.iter().zip(diagonal).enumerate() {
                    for (k, &entry) in row.iter().enumerate() {
                        let expected = if j == k { principal } else { 0.0 };
                        assert_eq!(entry, expected, "I[{j}][{k}]");
                    }
                }
                assert_eq!(coupled.h, [0.0, mass.h, 0.0]);
            }
        }
    }

    #[test]
    fn the_wheel_tensor_keeps_its_trace_and_its_principal_axis() {
        let system = SlungLoad::container_8x8x20();
        let wheel = heavy_disk(30.0);
        let parts: MassParts<f64> = family::mass_parts(
            &system,
            wheel.shape,
            wheel.fraction,
            wheel.radius,
            &Scales::PHYSICAL,
        );
        let (c1, a1, box_inertia) = (parts.polar, parts.transverse, parts.box_principal);
        let axis = SpinAxis::tilt(17.0, -41.0).unwrap();
        let e = axis.unit_vector();
        let coupled = CoupledMass::new(&system, &wheel, &axis);
        let trace: f64 = (0..3).map(|j| coupled.inertia[j][j] - box_inertia[j]).sum();
        assert!((trace - (c1 + 2.0 * a1)).abs() < 1e-12 * trace);
        // e is an eigenvector of the wheel's tensor with eigenvalue C1.
        for j in 0..3 {
            let wheel_e: f64 = (0..3)
                .map(|k| {
                    let box_part = if j == k { box_inertia[j] } else { 0.0 };
                    (coupled.inertia[j][k] - box_part) * e[k]
                })
                .sum();
            assert!((wheel_e - c1 * e[j]).abs() < 1e-12 * c1, "{j}");
            assert_eq!(
                coupled.inertia[j][(j + 1) % 3],
                coupled.inertia[(j + 1) % 3][j]
            );
        }
        let h = norm(coupled.h);
        assert!((h - c1 * wheel.spin).abs() < 1e-12 * h);
    }

    #[test]
    fn a_disk_of_the_largest_radius_about_an_axis_touches_the_box_and_stays_in_it() {
        let load = SlungLoad::container_8x8x20().load;
        let half = [load.length / 2.0, load.width / 2.0, load.height / 2.0];
        assert_eq!(load.max_wheel_radius_about([0.0, 1.0, 0.0]), 4.0);
        for axis in [
            SpinAxis::tilt(20.0, 0.0).unwrap(),
            SpinAxis::tilt(-65.0, 30.0).unwrap(),
            SpinAxis::vector([1.0, 0.0, 0.0]).unwrap(),
            SpinAxis::vector([0.3, -0.2, 0.9]).unwrap(),
        ] {
            let e = axis.unit_vector();
            let r = load.max_wheel_radius_about(e);
            // Any vector off e, crossed with e, gives one across it; e crossed
            // with that gives the other: together they span the disk.
            let off_axis = if e[0].abs() < 0.9 {
                [1.0, 0.0, 0.0]
            } else {
                [0.0, 1.0, 0.0]
            };
            let cross = |a: [f64; 3], b: [f64; 3]| {
                [
                    a[1] * b[2] - a[2] * b[1],
                    a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0],
                ]
            };
            let u = cross(e, off_axis).map(|c| c / norm(cross(e, off_axis)));
            let v = cross(e, u);
            let mut reach = [0.0f64; 3];
            for step in 0..20_000 {
                let (sin, cos) = (std::f64::consts::TAU * step as f64 / 20_000.0).sin_cos();
                for j in 0..3 {
                    reach[j] = reach[j].max((r * (u[j] * cos + v[j] * sin)).abs());
                }
            }
            let slack: Vec<f64> = (0..3).map(|j| half[j] - reach[j]).collect();
            assert!(slack.iter().all(|&s| s > -1e-9), "{axis:?}: {slack:?}");
            assert!(slack.iter().any(|&s| s < 1e-6), "{axis:?}: {slack:?}");
        }
    }

    /// With the pitch row's sign turned to that of the others
    /// (`I ω̇ + ω × h − M`), the rotational block of the matrix is `I λ²`
    /// plus the skew matrix of `h` times `λ`: inertia symmetric, gyroscopic
    /// moments workless.
    #[test]
    fn the_rotational_block_is_the_tensor_and_the_skew_matrix_of_h() {
        let system = SlungLoad::container_8x8x20();
        let axis = SpinAxis::vector([0.4, 0.7, -0.6]).unwrap();
        let mass = CoupledMass::new(&system, &heavy_disk(30.0), &axis);
        let matrix = coupled_matrix(&mass, &system.flight(0.05), 90.0);
        // Rows and columns of roll, pitch and yaw: (φ, θ, ψ).
        let (rows, columns) = ([7, 2, 8], [8, 3, 7]);
        let sign = [1.0, -1.0, 1.0];
        let [hx, hy, hz] = mass.h;
        let skew = [[0.0, hz, -hy], [-hz, 0.0, hx], [hy, -hx, 0.0]];
        for j in 0..3 {
            for k in 0..3 {
                let entry = &matrix.rows[rows[j]][columns[k]].coeffs;
                let padded: Vec<f64> = std::iter::repeat_n(0.0, 3 - entry.len())
                    .chain(entry.iter().copied())
                    .collect();
                assert_eq!(sign[j] * padded[0], mass.inertia[j][k], "λ² ({j}, {k})");
                assert_eq!(sign[j] * padded[1], skew[j][k], "λ ({j}, {k})");
                assert_eq!(padded[2], 0.0, "1 ({j}, {k})");
            }
        }
    }

    /// The same motion in units of the load itself: every root scaled by
    /// the time unit, and an interval evaluation encloses the `f64` one.
    #[test]
    fn in_natural_units_and_in_intervals_it_is_the_same_polynomial() {
        use crate::family::AeroConstants;
        use stability::Interval;
        let system = SlungLoad::container_8x8x20();
        let wheel = heavy_disk(30.0);
        let e = SpinAxis::tilt(20.0, 10.0).unwrap().unit_vector();
        let (delta, l) = (0.05, 80.0);
        let physical = coupled_characteristic(
            &CoupledMass::new(&system, &wheel, &SpinAxis::Vector(e)),
            &system.flight(delta),
            l,
        );
        let scales = Scales::natural(&system);
        let natural = coupled_polynomial(
            &CoupledMass::in_units(&system, &wheel, e, &scales),
            &FlightCondition::new(&AeroConstants::new(&system, &scales), delta),
            scales.length / l,
        );
        let roots = |p: &[f64]| -> Vec<_> { stability::roots(p).iter().map(|r| r.value).collect() };
        for (a, b) in roots(&physical).iter().zip(roots(&natural)) {
            let expected = a * scales.time;
            assert!(
                (b - expected).norm() < 1e-10 * expected.norm(),
                "{b} vs {expected}"
            );
        }
        let enclosure = coupled_polynomial(
            &CoupledMass::in_units(&system, &wheel, e.map(Interval::point), &scales),
            &FlightCondition::new(
                &AeroConstants::<Interval>::new(&system, &scales),
                Interval::point(delta),
            ),
            Interval::point(scales.length) / Interval::point(l),
        );
        for (interval, x) in enclosure.iter().zip(natural) {
            assert!(interval.contains(x), "{interval:?} does not hold {x}");
            assert!(interval.width() < 1e-12 * x.abs(), "{interval:?}");
        }
    }

    #[test]
    fn the_leading_coefficient_is_m2_l2_det_i_over_ixx() {
        let system = SlungLoad::container_8x8x20();
        let flight = system.flight(0.07);
        let mass = CoupledMass::new(
            &system,
            &heavy_disk(30.0),
            &SpinAxis::vector([0.3, 0.8, -0.5]).unwrap(),
        );
        let i = mass.inertia;
        let det = i[0][0] * (i[1][1] * i[2][2] - i[1][2] * i[2][1])
            - i[0][1] * (i[1][0] * i[2][2] - i[1][2] * i[2][0])
            + i[0][2] * (i[1][0] * i[2][1] - i[1][1] * i[2][0]);
        let l = 80.0;
        let p = coupled_characteristic(&mass, &flight, l);
        let expected = mass.m * mass.m * l * l * det / i[0][0];
        assert!(
            (p[0] - expected).abs() < 1e-13 * expected,
            "{} vs {expected}",
            p[0]
        );
    }
}
