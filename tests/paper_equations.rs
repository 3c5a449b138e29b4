//! The equations of Micale and Poli, "Dynamics of Slung Bodies Utilizing a Rotating
//! Wheel for Stability": matrices (1) and (2) are the printed ones, their
//! determinants are Eqs. (3) and (4) up to the factors docs/physics.md states,
//! the container's printed constants follow from the inertias of docs/physics.md, and
//! with the paper's aerodynamics every coefficient of Eqs. (3) and (4) is
//! positive, as the paper says.

use model::eom::{PolyMatrix, lateral_matrix, longitudinal_matrix};
use model::{
    Aero, FlightCondition, Load, MassProperties, SlungLoad, Units, Wheel, WheelShape,
    lateral_quartic, longitudinal_quartic,
};
use proptest::prelude::*;
use stability::Poly;

/// The shipped example: the paper's 8×8×20 ft, 10 000 lbf container,
/// with the example's aerodynamics standing in for Poli & Cromack's data,
/// which the paper uses but does not print.
fn container_8x8x20() -> SlungLoad {
    SlungLoad::container_8x8x20()
}

/// `10^e` for `e` uniform in `lo..hi`: a value spread over decades.
fn decades(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..hi).prop_map(|e| 10f64.powf(e))
}

/// A value over decades, of either sign, sometimes exactly zero.
fn signed_decades(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(0.0),
        9 => (decades(lo, hi), any::<bool>()).prop_map(|(x, negative)| if negative { -x } else { x }),
    ]
}

/// `strategy`, or exactly zero one time in four.
fn or_zero(strategy: impl Strategy<Value = f64>) -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(0.0), 3 => strategy]
}

/// Any box, weight and aerodynamics, in either unit system. `CD > 0` is the
/// only sign the model needs (`q = D/(S CD)`); the slopes take both signs.
fn any_system() -> impl Strategy<Value = SlungLoad> {
    let units = prop_oneof![Just(Units::Imperial), Just(Units::Si)];
    let dimensions = prop::array::uniform3(decades(-0.5, 1.7));
    let gyration = prop::option::of(prop::array::uniform3(decades(-0.7, 1.3)));
    let aero = (
        decades(-0.5, 3.0),
        decades(-0.5, 1.7),
        decades(-2.0, 1.0),
        signed_decades(-3.0, 1.0),
        signed_decades(-3.0, 1.0),
        signed_decades(-3.0, 1.0),
        signed_decades(-3.0, 1.0),
        decades(-3.0, 0.5),
    )
        .prop_map(
            |(s, b, cd, cl_alpha, cm_alpha, cy_beta, cn_beta, rho)| Aero {
                reference_area: s,
                reference_length: b,
                cd,
                cl_alpha,
                cm_alpha,
                cy_beta,
                cn_beta,
                air_density: rho,
            },
        );
    (units, dimensions, decades(1.0, 7.0), gyration, aero).prop_map(
        |(units, [length, width, height], weight, gyration, aero)| SlungLoad {
            units,
            load: Load {
                length,
                width,
                height,
                weight,
                gyration,
            },
            aero,
        },
    )
}

/// Any wheel, including none (`w = 0`), a point (`r = 0`) and no spin.
fn any_wheel() -> impl Strategy<Value = Wheel> {
    (
        prop_oneof![Just(WheelShape::Disk), Just(WheelShape::Ring)],
        or_zero(0.0..0.5),
        or_zero(decades(-2.0, 1.0)),
        or_zero(decades(-1.0, 3.0)),
    )
        .prop_map(|(shape, fraction, radius, spin)| Wheel {
            shape,
            fraction,
            radius,
            spin,
        })
}

/// One parameter set: system, wheel, δ = D/W in (0.001, 1), cable over decades.
fn any_case() -> impl Strategy<Value = (SlungLoad, Wheel, f64, f64)> {
    (
        any_system(),
        any_wheel(),
        decades(-3.0, 0.0),
        decades(-1.0, 4.0),
    )
}

/// Coefficients highest power first, leading zeros dropped, so that `[0, c]`
/// and `[c]` compare equal.
fn significant(coeffs: &[f64]) -> &[f64] {
    let first = coeffs
        .iter()
        .position(|&c| c != 0.0)
        .unwrap_or(coeffs.len());
    &coeffs[first..]
}

/// The paper's matrix (1), transcribed here from the printed equation with
/// `Xw = Zu = Mu = Z0 = 0`; each entry's coefficients highest power of λ
/// first.
fn paper_matrix_1(mass: &MassProperties, f: &FlightCondition, l: f64) -> Vec<Vec<Vec<f64>>> {
    let (m, a, h) = (mass.m, l * f.sin_gamma, l * f.cos_gamma);
    let b = mass.b_pitch;
    vec![
        vec![
            vec![m, -f.xu],
            vec![],
            vec![-a / l],
            vec![],
            vec![-f.x0 / a],
            vec![],
        ],
        vec![
            vec![],
            vec![m, -f.zw],
            vec![h / l],
            vec![-m * f.u0, f.x0],
            vec![],
            vec![-f.x0 / a],
        ],
        vec![
            vec![],
            vec![f.mw],
            vec![],
            vec![-b, 0.0, 0.0],
            vec![],
            vec![],
        ],
        vec![vec![-1.0], vec![], vec![], vec![], vec![1.0, 0.0], vec![]],
        vec![
            vec![],
            vec![-1.0],
            vec![],
            vec![f.u0],
            vec![],
            vec![1.0, 0.0],
        ],
        vec![vec![], vec![], vec![], vec![], vec![-a], vec![h]],
    ]
}

/// The paper's matrix (2), transcribed from the printed equation with
/// `Lv = Z0 = 0`, `ω1 C1 = H`, `A + A1 = A'`, `C + A1 = C'`.
fn paper_matrix_2(mass: &MassProperties, f: &FlightCondition, l: f64) -> Vec<Vec<Vec<f64>>> {
    let (m, a, spin) = (mass.m, l * f.sin_gamma, mass.h);
    vec![
        vec![
            vec![m, -f.yv],
            vec![m * f.u0, -f.x0],
            vec![],
            vec![-f.x0 / a],
        ],
        vec![
            vec![],
            vec![-spin, 0.0],
            vec![mass.a_roll, 0.0, 0.0],
            vec![],
        ],
        vec![
            vec![-f.nv],
            vec![mass.c_yaw, 0.0, 0.0],
            vec![spin, 0.0],
            vec![],
        ],
        vec![vec![-1.0], vec![-f.u0], vec![], vec![1.0, 0.0]],
    ]
}

/// Every entry of `matrix` equals the transcription `paper` (to rounding:
/// both compute `a = l sin γ` and divide by it).
fn assert_matrix_is(matrix: &PolyMatrix, paper: &[Vec<Vec<f64>>]) -> Result<(), TestCaseError> {
    prop_assert_eq!(matrix.size(), paper.len());
    for (i, (row, paper_row)) in matrix.rows.iter().zip(paper).enumerate() {
        prop_assert_eq!(row.len(), paper_row.len());
        for (j, (entry, expected)) in row.iter().zip(paper_row).enumerate() {
            let actual = significant(&entry.coeffs);
            let expected = significant(expected);
            prop_assert_eq!(actual.len(), expected.len(), "entry ({}, {})", i, j);
            for (x, y) in actual.iter().zip(expected) {
                prop_assert!(
                    (x - y).abs() <= 1e-15 * y.abs(),
                    "entry ({}, {}): {:?} but the paper has {:?}",
                    i,
                    j,
                    actual,
                    expected
                );
            }
        }
    }
    Ok(())
}

/// The permanent of the entries' magnitudes, `Σ over permutations σ of
/// ∏ |A[i][σ(i)]|` with every polynomial coefficient replaced by its
/// magnitude: coefficient by coefficient, the sum of the magnitudes of all
/// the terms of the Leibniz expansion of the determinant. It bounds every
/// partial sum any expansion forms, so it sets the scale of rounding error.
fn magnitude_permanent(matrix: &PolyMatrix) -> Poly {
    fn expand(rows: &[Vec<Poly>], columns: &[usize]) -> Poly {
        let Some((row, rest_rows)) = rows.split_first() else {
            return Poly::constant(1.0);
        };
        let mut sum = Poly::constant(0.0);
        for &col in columns {
            let rest: Vec<usize> = columns.iter().copied().filter(|&c| c != col).collect();
            let magnitude = Poly::new(row[col].coeffs.iter().map(|c| c.abs()).collect());
            sum = sum.add(&magnitude.mul(&expand(rest_rows, &rest)));
        }
        sum
    }
    let columns: Vec<usize> = (0..matrix.size()).collect();
    expand(&matrix.rows, &columns)
}

/// Relative tolerance of a determinant coefficient, against the sum of the
/// magnitudes of its terms. A term of the 6×6 expansion is a product of at
/// most 6 entries, each computed in a few operations, so it carries a
/// relative error of some 20 ε ≈ 4e-15; the at most 720 terms, added in any
/// order, then err by at most 720 · 20 ε ≈ 3e-12 of the magnitude sum, and
/// the hand expansions (3) and (4) by far less. 1e-9 leaves a factor of 300
/// over that worst case (the errors seen are below 1e-13), while a wrong or
/// missing term is off by its own size, which is not below 1e-9 of the total
/// except in rare draws.
const DETERMINANT_TOLERANCE: f64 = 1e-9;

/// `determinant` equals the polynomial `expected` (highest power first),
/// coefficient by coefficient, each within the tolerance times that
/// coefficient's magnitude sum `scale`; polynomials are aligned at their
/// constant terms and missing leading coefficients are zero.
fn assert_same_polynomial(
    determinant: &Poly,
    expected: &[f64],
    scale: &Poly,
) -> Result<(), TestCaseError> {
    let n = determinant
        .coeffs
        .len()
        .max(expected.len())
        .max(scale.coeffs.len());
    // Coefficient of λ^power, zero beyond the stored ones.
    let at = |coeffs: &[f64], power: usize| {
        coeffs
            .len()
            .checked_sub(power + 1)
            .map_or(0.0, |index| coeffs[index])
    };
    for power in 0..n {
        let actual = at(&determinant.coeffs, power);
        let wanted = at(expected, power);
        let bound = DETERMINANT_TOLERANCE * at(&scale.coeffs, power);
        prop_assert!(
            (actual - wanted).abs() <= bound,
            "coefficient of λ^{}: determinant {:e}, closed form {:e}, allowed error {:e}\n\
             determinant {:?}\nclosed form {:?}",
            power,
            actual,
            wanted,
            bound,
            determinant.coeffs,
            expected
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Matrix (1) is the paper's, and its determinant is `−(a² + h²)/l³ ·
    /// Eq. (3) = −(1/l) · Eq. (3)`, since `a = l sin γ` and `h = l cos γ`.
    #[test]
    fn longitudinal_determinant_is_eq3_over_minus_l(
        (system, wheel, delta, l) in any_case(),
    ) {
        let mass = system.mass(&wheel);
        let flight = system.flight(delta);
        let matrix = longitudinal_matrix(&mass, &flight, l);
        assert_matrix_is(&matrix, &paper_matrix_1(&mass, &flight, l))?;
        let expected: Vec<f64> =
            longitudinal_quartic(&mass, &flight, l).iter().map(|a| -a / l).collect();
        assert_same_polynomial(&matrix.determinant(), &expected, &magnitude_permanent(&matrix))?;
    }

    /// Matrix (2) is the paper's, and its determinant is `−A' λ² · Eq. (4)`:
    /// `[−A'a0, −A'a1, −A'a2, −A'a3, −A'a4, 0, 0]`, the two neutral integrals.
    #[test]
    fn lateral_determinant_is_minus_a_prime_lambda_squared_eq4(
        (system, wheel, delta, l) in any_case(),
    ) {
        let mass = system.mass(&wheel);
        let flight = system.flight(delta);
        let matrix = lateral_matrix(&mass, &flight, l);
        assert_matrix_is(&matrix, &paper_matrix_2(&mass, &flight, l))?;
        let mut expected: Vec<f64> = lateral_quartic(&mass, &flight, l)
            .iter()
            .map(|a| -mass.a_roll * a)
            .collect();
        expected.extend([0.0, 0.0]);
        assert_same_polynomial(&matrix.determinant(), &expected, &magnitude_permanent(&matrix))?;
    }
}

/// The lateral matrix evaluated at points λ of the complex plane, its
/// determinant taken by nalgebra's LU factorisation, equals the polynomial
/// determinant evaluated there: the expansion checked against a numerical
/// elimination that shares nothing with it.
///
/// The root package has no nalgebra dev-dependency (and this file may not
/// add one), so nalgebra's types come through stability's public API:
/// `hurwitz_matrix` returns a `DMatrix<f64>` (here a 4×4 template whose
/// values are ignored) and `Root::value` is a `Complex<f64>`.
#[test]
fn lateral_determinant_agrees_with_lu_at_complex_points() {
    let system = container_8x8x20();
    let template = stability::hurwitz_matrix(&[0.0; 5]);
    assert_eq!(template.shape(), (4, 4));
    // ±i, as nalgebra computes them: which complex number exactly does not
    // matter, both sides are evaluated at the same λ.
    let unit = stability::roots(&[1.0, 0.0, 1.0])[0].value;
    assert!((unit.re.abs() < 1e-12) && (unit.im.abs() - 1.0).abs() < 1e-12);
    let points: Vec<(f64, f64)> = vec![
        (0.0, 0.0),
        (-0.3, 0.0),
        (2.0, 0.0),
        (-0.05, 0.7),
        (0.2, -1.5),
        (-1.0, 3.0),
        (0.0, 10.0),
        (-4.0, -0.2),
    ];
    let wheels = [
        Wheel::none(),
        Wheel {
            shape: WheelShape::Disk,
            fraction: 0.05,
            radius: 3.0,
            spin: 60.0,
        },
        Wheel {
            shape: WheelShape::Ring,
            fraction: 0.2,
            radius: 1.5,
            spin: 300.0,
        },
    ];
    let mut compared = 0;
    for wheel in &wheels {
        for delta in [0.01, 0.1, 0.5] {
            for l in [5.0, 100.0, 2000.0] {
                let mass = system.mass(wheel);
                let matrix = lateral_matrix(&mass, &system.flight(delta), l);
                let determinant = matrix.determinant();
                let magnitudes = magnitude_permanent(&matrix);
                for &(re, im) in &points {
                    let lambda = unit * im + re;
                    let numeric = template
                        .map_with_location(|i, j, _| matrix.rows[i][j].eval_complex(lambda));
                    let by_lu = numeric.lu().determinant();
                    let by_expansion = determinant.eval_complex(lambda);
                    // LU with partial pivoting is backward stable: its error
                    // is a small multiple of ε times the magnitude sum of the
                    // terms at |λ|, the same scale as for the coefficients.
                    let scale = magnitudes.eval(lambda.norm());
                    let error = (by_lu - by_expansion).norm();
                    assert!(
                        error <= DETERMINANT_TOLERANCE * scale,
                        "{wheel:?}, D/W {delta}, l {l}, λ = {lambda}: LU {by_lu}, \
                         expansion {by_expansion}, |error| {error:e}, scale {scale:e}"
                    );
                    compared += 1;
                }
            }
        }
    }
    assert_eq!(compared, wheels.len() * 3 * 3 * points.len());
}

/// `x` printed to `decimals` places is `printed`.
fn rounds_to(x: f64, decimals: i32, printed: f64) -> bool {
    let scale = 10f64.powi(decimals);
    (x * scale).round() == (printed * scale).round()
}

/// The container's constants printed in the paper (and in docs/physics.md)
/// follow from the uniform box of docs/physics.md: `(Lx² + Lz²)/12 = 38.67` (B/m, and
/// C/m = (Lx² + Ly²)/12, the 38.67 of Eq. (7)), `(Ly² + Lz²)/12 = 10.67`
/// (A/m); Eq. (7)'s `1372 ≈ 4g · 10.67` and `32.2 ≈ g`.
#[test]
fn container_8x8x20_constants() {
    let system = container_8x8x20();
    let mass = system.mass(&Wheel::none());
    assert_eq!(mass.m, 10_000.0 / 32.174);
    assert_eq!((mass.m1, mass.c1, mass.h), (0.0, 0.0, 0.0));

    let pitch = mass.b_pitch / mass.m;
    let roll = mass.a_roll / mass.m;
    let yaw = mass.c_yaw / mass.m;
    assert!((pitch - (20.0f64.powi(2) + 8.0f64.powi(2)) / 12.0).abs() < 1e-12);
    assert!((roll - (8.0f64.powi(2) + 8.0f64.powi(2)) / 12.0).abs() < 1e-12);
    assert!(rounds_to(pitch, 2, 38.67), "B/m = {pitch}");
    assert!(rounds_to(yaw, 2, 38.67), "C/m = {yaw}");
    assert!(rounds_to(roll, 2, 10.67), "A/m = {roll}");

    let g = system.units.gravity();
    assert_eq!(g, 32.174);
    assert!(rounds_to(g, 1, 32.2), "g = {g}");
    // 4 g A/m = 1372.76 ft³/s² rounds to 1373, not the printed 1372 (nor
    // does 4 · 32.2 · 10.67 = 1374.3): the paper's constant is 0.06 % low,
    // as if from 4 · 32.174 · 10.66. Within its four digits' reach only.
    let constant = 4.0 * g * roll;
    assert!((constant - 1372.76).abs() < 0.005, "4 g A/m = {constant}");
    assert!(
        (constant / 1372.0 - 1.0).abs() < 1e-3,
        "4 g A/m = {constant}"
    );
}

/// Eq. (6)'s constants with `B/m = 38.67 ft²` and `c̄ = 20 ft`: 1.933 =
/// (B/m)/c̄, 3.866 = 2 · 1.933 and 110.9 ≈ 57.3 · (B/m)/c̄ (the per-degree
/// lift slope). Printed to four digits; two of them are rounded oddly:
/// 2 · 1.9333 = 3.8667 (printed 3.866, i.e. 2 × the rounded 1.933), and
/// 57.3 · 1.9333 = 110.78 (printed 110.9, 0.11 % high; docs/physics.md's
/// "110.9 = 1.933·57.3" is 110.76).
#[test]
fn paper_eq6_constants() {
    let system = container_8x8x20();
    let mass = system.mass(&Wheel::none());
    let pitch_over_chord = mass.b_pitch / mass.m / system.aero.reference_length;
    assert!(rounds_to(pitch_over_chord, 3, 1.933), "{pitch_over_chord}");
    assert!((2.0 * pitch_over_chord / 3.866 - 1.0).abs() < 2e-4);
    assert!((57.3 * pitch_over_chord / 110.9 - 1.0).abs() < 1.5e-3);
    assert!(!rounds_to(57.3 * pitch_over_chord, 1, 110.9));
}

/// The paper: "using the aerodynamic data provided in Ref. 6, it is seen that
/// in Eqs. (3) and (4) all the coefficients are positive". With the
/// example's data (CLα > 0, Cmα < 0, CYβ < 0, Cnβ > 0), over the paper's
/// D/W 0.01–0.2 and cables 10–1000 ft, with and without a wheel.
#[test]
fn every_coefficient_is_positive_with_the_papers_aerodynamics() {
    let system = container_8x8x20();
    let wheels = [
        Wheel::none(),
        Wheel {
            shape: WheelShape::Disk,
            fraction: 0.05,
            radius: 3.0,
            spin: 60.0,
        },
        Wheel {
            shape: WheelShape::Disk,
            fraction: 0.2,
            radius: 4.0,
            spin: 0.0,
        },
        Wheel {
            shape: WheelShape::Ring,
            fraction: 0.1,
            radius: 2.0,
            spin: 150.0,
        },
    ];
    let steps = 12;
    let log_step = |lo: f64, hi: f64, i: usize| lo * (hi / lo).powf(i as f64 / steps as f64);
    for wheel in &wheels {
        let mass = system.mass(wheel);
        for i in 0..=steps {
            let delta = log_step(0.01, 0.2, i);
            let flight = system.flight(delta);
            for j in 0..=steps {
                let l = log_step(10.0, 1000.0, j);
                for (name, a) in [
                    ("Eq. (3)", longitudinal_quartic(&mass, &flight, l)),
                    ("Eq. (4)", lateral_quartic(&mass, &flight, l)),
                ] {
                    assert!(
                        a.iter().all(|&c| c > 0.0),
                        "{name} at D/W {delta}, l {l}, {wheel:?}: {a:?}"
                    );
                }
            }
        }
    }
}
