//! The coupled model of a wheel about any axis (`model::coupled`), checked
//! against what it must reproduce and against expansions that share nothing
//! with its closed form:
//!
//! * along the pitch axis its matrix is Micale & Poli's Eqs. (1) and (2)
//!   side by side, and its polynomial is Eq. (3) times Eq. (4);
//! * for any axis, the 10 × 10 determinant expanded by cofactors, and
//!   evaluated by LU on a circle and turned into coefficients by a discrete
//!   Fourier transform, is `(Ixx/l) λ² p(λ)` with the closed-form `p`;
//! * without spin, the roots move continuously with the axis and become the
//!   uncoupled ones as the products of inertia vanish;
//! * on the shipped example, tilting the axis raises the worst-case decay
//!   rate well above what the pitch axis reaches.

mod common;

use model::coupled::{CoupledMass, SpinAxis, coupled_characteristic, coupled_matrix};
use model::eom::{PolyMatrix, lateral_matrix, longitudinal_matrix};
use model::{
    Aero, FlightCondition, Load, MassProperties, SlungLoad, Units, Wheel, WheelShape,
    lateral_quartic, longitudinal_quartic,
};
use nalgebra::{Complex, DMatrix};
use optimizer::problem::Problem;
use proptest::prelude::*;
use stability::Poly;

/// An SI box with its own radii of gyration, unlike the shipped example.
fn si_box() -> SlungLoad {
    SlungLoad {
        units: Units::Si,
        load: Load {
            length: 6.1,
            width: 2.4,
            height: 2.6,
            weight: 44_000.0,
            gyration: Some([1.1, 1.9, 2.0]),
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
    }
}

fn wheel(shape: WheelShape, fraction: f64, radius: f64, spin: f64) -> Wheel {
    Wheel {
        shape,
        fraction,
        radius,
        spin,
    }
}

/// Wheels from none to heavy and fast, for both boxes.
fn wheels() -> [Wheel; 4] {
    [
        Wheel::none(),
        wheel(WheelShape::Disk, 0.05, 1.2, 60.0),
        wheel(WheelShape::Ring, 0.15, 0.9, 20.0),
        wheel(WheelShape::Disk, 0.2, 1.25, 400.0),
    ]
}

/// Coefficients with leading zeros dropped, so that `[0, c]`, `[-0, c]` and
/// `[c]` compare equal, and an all-zero entry is empty.
fn significant(coeffs: &[f64]) -> &[f64] {
    let first = coeffs
        .iter()
        .position(|&c| c != 0.0)
        .unwrap_or(coeffs.len());
    &coeffs[first..]
}

/// The coefficient of `λ^power` of coefficients stored highest power first.
fn coefficient(coeffs: &[f64], power: usize) -> f64 {
    coeffs
        .len()
        .checked_sub(power + 1)
        .map_or(0.0, |index| coeffs[index])
}

/// Coefficient by coefficient, the sum of the magnitudes of the terms of
/// the Leibniz expansion of the determinant (every polynomial coefficient
/// replaced by its magnitude): the scale of any expansion's rounding error.
fn magnitude_permanent(matrix: &PolyMatrix) -> Poly {
    fn expand(rows: &[Vec<Poly>], columns: &[usize]) -> Poly {
        let Some((row, rest_rows)) = rows.split_first() else {
            return Poly::constant(1.0);
        };
        let mut sum = Poly::constant(0.0);
        for &col in columns {
            if row[col].coeffs.iter().all(|&c| c == 0.0) {
                continue;
            }
            let rest: Vec<usize> = columns.iter().copied().filter(|&c| c != col).collect();
            let magnitude = Poly::new(row[col].coeffs.iter().map(|c| c.abs()).collect());
            sum = sum.add(&magnitude.mul(&expand(rest_rows, &rest)));
        }
        sum
    }
    let columns: Vec<usize> = (0..matrix.size()).collect();
    expand(&matrix.rows, &columns)
}

/// Relative tolerance of a determinant coefficient against its magnitude
/// sum. The cofactor expansion forms each term from at most 10 entries of a
/// few operations each, and adds at most 4 terms at each of its 10 levels,
/// so it errs by some 100 ε ≈ 2e-14 of the magnitude sum at worst; LU on the
/// circle and the closed form by less (the errors seen are below 1e-15).
/// 1e-12 leaves a factor of 50 over that bound, while a wrong or missing
/// term is off by its own size.
const DETERMINANT_TOLERANCE: f64 = 1e-12;

/// `det(coupled_matrix) = (Ixx/l) λ² p(λ)`, as coefficients highest power
/// first.
fn expected_determinant(mass: &CoupledMass, p: &[f64; 9], l: f64) -> Vec<f64> {
    let factor = mass.inertia[0][0] / l;
    p.iter().map(|c| factor * c).chain([0.0, 0.0]).collect()
}

/// The closed form's polynomial against the cofactor expansion of the
/// matrix, coefficient by coefficient; the two lowest must be exactly zero.
fn assert_cofactor_expansion_agrees(
    mass: &CoupledMass,
    flight: &FlightCondition,
    l: f64,
) -> Result<(), TestCaseError> {
    let matrix = coupled_matrix(mass, flight, l);
    let determinant = matrix.determinant();
    let scale = magnitude_permanent(&matrix);
    let expected = expected_determinant(mass, &coupled_characteristic(mass, flight, l), l);
    prop_assert_eq!(coefficient(&determinant.coeffs, 0), 0.0);
    prop_assert_eq!(coefficient(&determinant.coeffs, 1), 0.0);
    let powers = determinant.coeffs.len().max(expected.len());
    for power in 0..powers {
        let actual = coefficient(&determinant.coeffs, power);
        let wanted = coefficient(&expected, power);
        let bound = DETERMINANT_TOLERANCE * coefficient(&scale.coeffs, power);
        prop_assert!(
            (actual - wanted).abs() <= bound,
            "λ^{}: cofactors {:e}, closed form {:e}, allowed {:e}",
            power,
            actual,
            wanted,
            bound
        );
    }
    Ok(())
}

/// The matrix's determinant at the complex point `lambda`, by LU.
fn determinant_at(matrix: &PolyMatrix, lambda: Complex<f64>) -> Complex<f64> {
    let n = matrix.size();
    DMatrix::from_fn(n, n, |i, j| matrix.rows[i][j].eval_complex(lambda))
        .lu()
        .determinant()
}

/// The coefficients of `det/λ²` from its values at 16 points on the circle
/// `|λ| = ρ`, by a discrete Fourier transform, against the closed form's:
/// all 16 recovered, so that the degree (8) is checked too.
fn assert_circle_interpolation_agrees(
    mass: &CoupledMass,
    flight: &FlightCondition,
    l: f64,
) -> Result<(), TestCaseError> {
    const POINTS: usize = 16;
    let matrix = coupled_matrix(mass, flight, l);
    let p = coupled_characteristic(mass, flight, l);
    let factor = mass.inertia[0][0] / l;
    // The geometric mean of the roots' moduli balances the coefficients.
    let rho = (p[8] / p[0]).abs().powf(1.0 / 8.0);
    let nodes: Vec<Complex<f64>> = (0..POINTS)
        .map(|j| Complex::from_polar(rho, std::f64::consts::TAU * j as f64 / POINTS as f64))
        .collect();
    let values: Vec<Complex<f64>> = nodes
        .iter()
        .map(|&z| determinant_at(&matrix, z) / (z * z))
        .collect();
    // LU is backward stable: its error is a modest multiple of ε times the
    // magnitude sum of the terms at |λ| = ρ, divided by ρ² like the values.
    let scale = magnitude_permanent(&matrix).eval(rho) / (rho * rho);
    for power in 0..POINTS {
        let recovered: Complex<f64> = nodes
            .iter()
            .zip(&values)
            .map(|(z, v)| v * (z / rho).powi(-(power as i32)))
            .sum::<Complex<f64>>()
            / POINTS as f64;
        let wanted = if power <= 8 {
            factor * p[8 - power] * rho.powi(power as i32)
        } else {
            0.0
        };
        let error = (recovered - wanted).norm();
        prop_assert!(
            error <= DETERMINANT_TOLERANCE * scale,
            "λ^{} (scaled by ρ^{}): interpolated {}, closed form {:e}, scale {:e}",
            power,
            power,
            recovered,
            wanted,
            scale
        );
    }
    Ok(())
}

#[test]
fn along_pitch_the_matrix_is_that_of_eqs_1_and_2_side_by_side() {
    for system in [SlungLoad::container_8x8x20(), si_box()] {
        for wheel in wheels() {
            let mass = system.mass(&wheel);
            let coupled = CoupledMass::new(&system, &wheel, &SpinAxis::Pitch);
            for (delta, l) in [(0.03, 60.0), (0.1, 150.0), (0.4, 12.0)] {
                let flight = system.flight(delta);
                let matrix = coupled_matrix(&coupled, &flight, l);
                let longitudinal = longitudinal_matrix(&mass, &flight, l);
                let lateral = lateral_matrix(&mass, &flight, l);
                assert_eq!(matrix.size(), 10);
                for i in 0..10 {
                    for j in 0..10 {
                        let expected = match (i < 6, j < 6) {
                            (true, true) => significant(&longitudinal.rows[i][j].coeffs),
                            (false, false) => significant(&lateral.rows[i - 6][j - 6].coeffs),
                            _ => &[],
                        };
                        assert_eq!(
                            significant(&matrix.rows[i][j].coeffs),
                            expected,
                            "entry ({i}, {j}), {wheel:?}, D/W {delta}, l {l}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn along_pitch_the_polynomial_is_eq3_times_eq4() {
    let mut compared = 0;
    for system in [SlungLoad::container_8x8x20(), si_box()] {
        for wheel in wheels() {
            let mass = system.mass(&wheel);
            let coupled = CoupledMass::new(&system, &wheel, &SpinAxis::Pitch);
            for delta in [0.01, 0.03, 0.1, 0.5] {
                let flight = system.flight(delta);
                for l in [8.0, 60.0, 150.0, 3000.0] {
                    let product = Poly::new(longitudinal_quartic(&mass, &flight, l).to_vec())
                        .mul(&Poly::new(lateral_quartic(&mass, &flight, l).to_vec()));
                    let p = coupled_characteristic(&coupled, &flight, l);
                    let constant = p[0] / product.coeffs[0];
                    for (k, (c, q)) in p.iter().zip(&product.coeffs).enumerate() {
                        assert!(
                            (c - constant * q).abs() <= 1e-12 * (constant * q).abs(),
                            "a{k}: {c:e} vs {:e} ({wheel:?}, D/W {delta}, l {l})",
                            constant * q
                        );
                    }
                    compared += 1;
                }
            }
        }
    }
    assert_eq!(compared, 2 * 4 * 4 * 4);
}

#[test]
fn a_massless_wheel_couples_nothing_whatever_its_axis() {
    let system = SlungLoad::container_8x8x20();
    let mass = system.mass(&Wheel::none());
    let flight = system.flight(0.06);
    let l = 90.0;
    let product = Poly::new(longitudinal_quartic(&mass, &flight, l).to_vec())
        .mul(&Poly::new(lateral_quartic(&mass, &flight, l).to_vec()));
    for axis in [
        SpinAxis::tilt(35.0, -20.0).unwrap(),
        SpinAxis::vector([1.0, 0.0, 0.0]).unwrap(),
    ] {
        let coupled = CoupledMass::new(&system, &Wheel::none(), &axis);
        let p = coupled_characteristic(&coupled, &flight, l);
        for (c, q) in p.iter().zip(&product.coeffs) {
            assert!((c - q).abs() <= 1e-13 * q.abs(), "{c:e} vs {q:e}");
        }
    }
}

#[test]
fn along_pitch_the_cofactor_expansion_is_a_prime_over_l_lambda2_eq3_eq4() {
    for system in [SlungLoad::container_8x8x20(), si_box()] {
        for wheel in wheels() {
            let coupled = CoupledMass::new(&system, &wheel, &SpinAxis::Pitch);
            let flight = system.flight(0.05);
            assert_cofactor_expansion_agrees(&coupled, &flight, 100.0).unwrap();
        }
    }
}

/// Any box of the two, any wheel, any axis, any flight and cable.
fn any_coupled_case() -> impl Strategy<Value = (CoupledMass, FlightCondition, f64)> {
    let direction = prop::array::uniform3(-1.0..1.0f64).prop_filter("a direction", |e| {
        e.iter().map(|c| c * c).sum::<f64>() > 1e-2
    });
    (
        any::<bool>(),
        prop_oneof![Just(WheelShape::Disk), Just(WheelShape::Ring)],
        0.0..0.3f64,
        0.1..1.25f64,
        0.0..500.0f64,
        direction,
        (-3.0..0.0f64).prop_map(|e| 10f64.powf(e)),
        (0.5..3.5f64).prop_map(|e| 10f64.powf(e)),
    )
        .prop_map(
            |(paper_box, shape, fraction, radius, spin, direction, delta, l)| {
                let system = if paper_box {
                    SlungLoad::container_8x8x20()
                } else {
                    si_box()
                };
                let axis = SpinAxis::vector(direction).unwrap();
                let mass = CoupledMass::new(&system, &wheel(shape, fraction, radius, spin), &axis);
                (mass, system.flight(delta), l)
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// For any axis the cofactor expansion of the 10 × 10 matrix, exact
    /// zeros and all, is `(Ixx/l) λ² p(λ)`.
    #[test]
    fn the_cofactor_expansion_agrees_for_any_axis((mass, flight, l) in any_coupled_case()) {
        assert_cofactor_expansion_agrees(&mass, &flight, l)?;
    }

    /// For any axis the determinant by LU on a circle, interpolated by a
    /// discrete Fourier transform, is `(Ixx/l) λ² p(λ)` and of degree 10.
    #[test]
    fn the_interpolated_determinant_agrees_for_any_axis((mass, flight, l) in any_coupled_case()) {
        assert_circle_interpolation_agrees(&mass, &flight, l)?;
    }
}

/// The roots of a polynomial, highest power first.
fn roots_of(p: &[f64]) -> Vec<Complex<f64>> {
    stability::roots(p).iter().map(|r| r.value).collect()
}

/// The uncoupled roots: those of Eq. (3) and Eq. (4), each found alone.
fn uncoupled_roots(mass: &MassProperties, flight: &FlightCondition, l: f64) -> Vec<Complex<f64>> {
    let mut roots = roots_of(&longitudinal_quartic(mass, flight, l));
    roots.extend(roots_of(&lateral_quartic(mass, flight, l)));
    roots
}

/// The distance between two sets of roots: over every pairing, the least
/// largest relative gap `|a − b|/|b|` between paired roots.
fn root_distance(a: &[Complex<f64>], b: &[Complex<f64>]) -> f64 {
    fn search(
        a: &[Complex<f64>],
        b: &[Complex<f64>],
        used: &mut [bool],
        worst: f64,
        best: &mut f64,
    ) {
        let Some((first, rest)) = a.split_first() else {
            *best = best.min(worst);
            return;
        };
        for j in 0..b.len() {
            if used[j] {
                continue;
            }
            let gap = worst.max((first - b[j]).norm() / b[j].norm());
            if gap < *best {
                used[j] = true;
                search(rest, b, used, gap, best);
                used[j] = false;
            }
        }
    }
    assert_eq!(a.len(), b.len());
    let mut best = f64::INFINITY;
    search(a, b, &mut vec![false; b.len()], 0.0, &mut best);
    best
}

/// `mass` with every product of inertia multiplied by `k`.
fn products_scaled(mass: &CoupledMass, k: f64) -> CoupledMass {
    let mut scaled = *mass;
    for j in 0..3 {
        for i in 0..3 {
            if i != j {
                scaled.inertia[j][i] *= k;
            }
        }
    }
    scaled
}

/// The pitch-axis inertias of a tensor's diagonal, no spin.
fn diagonal_only(mass: &CoupledMass) -> MassProperties {
    MassProperties {
        m: mass.m,
        m1: 0.0,
        c1: 0.0,
        a_roll: mass.inertia[0][0],
        b_pitch: mass.inertia[1][1],
        c_yaw: mass.inertia[2][2],
        h: 0.0,
    }
}

#[test]
fn without_spin_the_roots_become_the_uncoupled_ones_as_the_products_vanish() {
    let system = SlungLoad::container_8x8x20();
    let still = wheel(WheelShape::Disk, 0.1, 3.5, 0.0);
    let flight = system.flight(0.05);
    let l = 100.0;
    for axis in [
        SpinAxis::tilt(20.0, 0.0).unwrap(),
        SpinAxis::tilt(0.0, 30.0).unwrap(),
        SpinAxis::tilt(40.0, -25.0).unwrap(),
        SpinAxis::vector([0.6, 0.0, 0.8]).unwrap(),
    ] {
        let mass = CoupledMass::new(&system, &still, &axis);
        let uncoupled = uncoupled_roots(&diagonal_only(&mass), &flight, l);
        let distances: Vec<f64> = [1.0, 0.1, 0.01, 0.001]
            .iter()
            .map(|&k| {
                let p = coupled_characteristic(&products_scaled(&mass, k), &flight, l);
                root_distance(&roots_of(&p), &uncoupled)
            })
            .collect();
        // The products move the roots by far more than rounding (~1e-13)...
        assert!(distances[0] > 1e-7, "{axis:?}: {distances:?}");
        // ...and enter squared: each tenfold cut divides the gap by about a
        // hundred (fifty is asked), down to a millionth of it.
        for pair in distances.windows(2) {
            assert!(pair[1] < pair[0] / 50.0, "{axis:?}: {distances:?}");
        }
        assert!(
            distances[3] < 1e-5 * distances[0],
            "{axis:?}: {distances:?}"
        );
    }
}

#[test]
fn without_spin_the_roots_move_continuously_with_the_axis() {
    let system = SlungLoad::container_8x8x20();
    let still = wheel(WheelShape::Ring, 0.15, 3.0, 0.0);
    let flight = system.flight(0.08);
    let l = 70.0;
    let axis_at = |t: f64| SpinAxis::tilt(55.0 * t, -35.0 * t).unwrap();
    let roots_at = |t: f64| {
        let mass = CoupledMass::new(&system, &still, &axis_at(t));
        roots_of(&coupled_characteristic(&mass, &flight, l))
    };
    // Along the path, a step h moves the roots by O(h): a tenth of the step,
    // about a tenth of the move.
    let mut largest = [0.0f64; 2];
    for i in 0..=20 {
        let t = i as f64 / 20.0;
        let here = roots_at(t);
        for (slot, h) in largest.iter_mut().zip([1e-3, 1e-4]) {
            *slot = slot.max(root_distance(&roots_at(t + h), &here));
        }
    }
    assert!(largest[0] > 0.0 && largest[0] < 0.05, "{largest:?}");
    assert!(largest[1] < largest[0] / 5.0, "{largest:?}");
    // Toward t = 0 they become the pitch-axis roots, Eqs. (3) and (4).
    let pitch = uncoupled_roots(&system.mass(&still), &flight, l);
    let gaps: Vec<f64> = [1e-1, 1e-2, 1e-3]
        .iter()
        .map(|&t| root_distance(&roots_at(t), &pitch))
        .collect();
    for pair in gaps.windows(2) {
        assert!(pair[1] < pair[0] / 5.0, "{gaps:?}");
    }
}

/// The worst decay rate `σ = −max Re λ` over a grid of the envelope.
fn worst_decay_rate(
    problem: &Problem,
    grid: (usize, usize),
    decay_rate: impl Fn(&FlightCondition, f64) -> f64,
) -> f64 {
    let (dlo, dhi) = (
        problem.envelope.drag_to_weight.lo,
        problem.envelope.drag_to_weight.hi,
    );
    let (llo, lhi) = (
        problem.envelope.cable_length.lo,
        problem.envelope.cable_length.hi,
    );
    let along = |lo: f64, hi: f64, n: usize, i: usize| lo + (hi - lo) * i as f64 / (n - 1) as f64;
    let mut worst = f64::INFINITY;
    for i in 0..grid.0 {
        let flight = problem.system.flight(along(dlo, dhi, grid.0, i));
        for j in 0..grid.1 {
            worst = worst.min(decay_rate(&flight, along(llo, lhi, grid.1, j)));
        }
    }
    worst
}

#[test]
fn on_the_shipped_example_a_tilted_axis_damps_the_whole_motion_better() {
    let problem = Problem::from_file(&common::root().join(common::EXAMPLE)).unwrap();
    let system = problem.system;
    let disk = wheel(WheelShape::Disk, 1000.0 / system.load.weight, 3.5, 30.0);
    let grid = (15, 8);
    let coupled = |axis: SpinAxis, products: f64| {
        let mass = products_scaled(&CoupledMass::new(&system, &disk, &axis), products);
        worst_decay_rate(&problem, grid, |flight, l| {
            stability::decay_rate(&coupled_characteristic(&mass, flight, l))
        })
    };
    // The pitch axis by the coupled polynomial, and by Eqs. (3) and (4) alone.
    let pitch = coupled(SpinAxis::Pitch, 1.0);
    let mass = system.mass(&disk);
    let by_quartics = worst_decay_rate(&problem, grid, |flight, l| {
        stability::decay_rate(&longitudinal_quartic(&mass, flight, l))
            .min(stability::decay_rate(&lateral_quartic(&mass, flight, l)))
    });
    assert!(pitch > 0.0, "{pitch:e}");
    assert!(
        (pitch - by_quartics).abs() < 1e-8 * by_quartics,
        "{pitch:e} vs {by_quartics:e}"
    );
    for axis in [
        SpinAxis::tilt(15.0, 0.0).unwrap(),
        SpinAxis::tilt(20.0, 0.0).unwrap(),
        SpinAxis::tilt(0.0, 30.0).unwrap(),
    ] {
        for products in [1.0, 0.0] {
            let tilted = coupled(axis, products);
            assert!(
                tilted > 10.0 * pitch,
                "{axis:?}, products × {products}: worst decay rate {tilted:e} against {pitch:e} along pitch"
            );
        }
    }
}
