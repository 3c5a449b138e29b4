//! The numerical critical cable length (`optimizer::cable`: a scan of the
//! Eq. (5) margin and Brent) against The closed forms and the
//! paper's printed Eqs. (6) and (7). Every closed form is written out here
//! from the formulas, with its own inertias from docs/physics.md, so that nothing
//! of the code under test but the numerical search is trusted.

use model::{Aero, Load, Mode, SlungLoad, Units, Wheel, WheelShape, lateral_quartic};
use optimizer::cable::{StableCables, stable_cable_lengths};
use optimizer::requirement::{Kind, Requirement};

/// Plain stability: a Hurwitz margin above 0, the source paper's criterion.
const STABLE: Requirement = Requirement {
    kind: Kind::Hurwitz,
    value: 0.0,
};

/// Brent solves each crossing to 1e-13 ft; what limits the crossing is the
/// rounding of `η = 1 − a0a3/(a1a2) − a1a4/(a2a3)` near zero divided by its
/// slope in ln l, which is smallest at small D/W. The errors seen are at most
/// 7e-12 (longitudinal, D/W 0.005), so 1e-9 leaves a factor of 100.
const RELATIVE: f64 = 1e-9;

/// The shipped example: the paper's 8×8×20 ft, 10 000 lbf container.
fn formats_example() -> SlungLoad {
    SlungLoad::container_8x8x20()
}

/// The shipped example in SI units (m, N, kg/m³).
fn formats_example_si() -> SlungLoad {
    const FOOT: f64 = 0.3048;
    const POUND_FORCE: f64 = 4.448_221_615_260_5;
    const SLUG_PER_CUBIC_FOOT: f64 = 515.378_818;
    let imperial = formats_example();
    SlungLoad {
        units: Units::Si,
        load: Load {
            length: 20.0 * FOOT,
            width: 8.0 * FOOT,
            height: 8.0 * FOOT,
            weight: 10_000.0 * POUND_FORCE,
            gyration: None,
        },
        aero: Aero {
            reference_area: 64.0 * FOOT * FOOT,
            reference_length: 20.0 * FOOT,
            air_density: imperial.aero.air_density * SLUG_PER_CUBIC_FOOT,
            ..imperial.aero
        },
    }
}

/// A squat crate, imperial, other aerodynamics.
fn squat_crate() -> SlungLoad {
    SlungLoad {
        units: Units::Imperial,
        load: Load {
            length: 10.0,
            width: 6.0,
            height: 4.0,
            weight: 4000.0,
            gyration: None,
        },
        aero: Aero {
            reference_area: 40.0,
            reference_length: 10.0,
            cd: 1.1,
            cl_alpha: 0.9,
            cm_alpha: -0.4,
            cy_beta: -2.0,
            cn_beta: 0.15,
            air_density: 0.002377,
        },
    }
}

/// A long pallet in SI with given radii of gyration.
fn long_pallet() -> SlungLoad {
    SlungLoad {
        units: Units::Si,
        load: Load {
            length: 5.0,
            width: 2.0,
            height: 1.5,
            weight: 20_000.0,
            gyration: Some([0.7, 1.5, 1.55]),
        },
        aero: Aero {
            reference_area: 7.5,
            reference_length: 5.0,
            cd: 0.6,
            cl_alpha: 1.2,
            cm_alpha: -0.8,
            cy_beta: -1.0,
            cn_beta: 0.5,
            air_density: 1.225,
        },
    }
}

/// Every system above: `CLα > 0`, `Cmα < 0`, `−CYβ > CD`, `Cnβ > 0`, so both
/// closed forms are lower bounds.
fn systems() -> [SlungLoad; 4] {
    [
        formats_example(),
        formats_example_si(),
        squat_crate(),
        long_pallet(),
    ]
}

/// Disk and ring wheels of two sizes (fractions of the largest radius that
/// fits) and two spins, and no wheel.
fn wheels(system: &SlungLoad) -> Vec<Wheel> {
    let largest = 0.5 * system.load.length.min(system.load.height);
    let mut wheels = vec![Wheel::none()];
    for shape in [WheelShape::Disk, WheelShape::Ring] {
        for (fraction, size) in [(0.02, 0.3), (0.15, 0.9)] {
            for spin in [10.0, 80.0] {
                wheels.push(Wheel {
                    shape,
                    fraction,
                    radius: size * largest,
                    spin,
                });
            }
        }
    }
    wheels
}

/// D/W from 0.005 to 0.5.
const DRAG_TO_WEIGHT: [f64; 8] = [0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.35, 0.5];

/// Box-plus-wheel inertias, docs/physics.md, written out here.
struct Inertias {
    /// `m = W/g`.
    m: f64,
    /// `A' = Ab + A1`.
    roll: f64,
    /// `B' = Bb + C1`.
    pitch: f64,
    /// `C' = Cb + A1`.
    yaw: f64,
    /// `H = C1 ω1`.
    momentum: f64,
}

fn inertias(system: &SlungLoad, wheel: &Wheel) -> Inertias {
    let g = match system.units {
        Units::Imperial => 32.174,
        Units::Si => 9.80665,
    };
    let Load {
        length: lx,
        width: ly,
        height: lz,
        weight,
        gyration,
    } = system.load;
    let m = weight / g;
    let m1 = wheel.fraction * m;
    let box_mass = m - m1;
    let [kx2, ky2, kz2] = match gyration {
        Some([kx, ky, kz]) => [kx * kx, ky * ky, kz * kz],
        None => [
            (ly * ly + lz * lz) / 12.0,
            (lx * lx + lz * lz) / 12.0,
            (lx * lx + ly * ly) / 12.0,
        ],
    };
    let (polar, transverse) = match wheel.shape {
        WheelShape::Disk => (0.5, 0.25),
        WheelShape::Ring => (1.0, 0.5),
    };
    let r2 = wheel.radius * wheel.radius;
    Inertias {
        m,
        roll: box_mass * kx2 + transverse * m1 * r2,
        pitch: box_mass * ky2 + polar * m1 * r2,
        yaw: box_mass * kz2 + transverse * m1 * r2,
        momentum: polar * m1 * r2 * wheel.spin,
    }
}

/// docs/physics.md, longitudinal, valid when `CLα > 0` and `Cmα < 0`: stable iff
/// `l > (B'/m) sqrt(1+δ²) [(CLα+CD) δ² + 2CD] / (−c̄ Cmα δ (δ²+2))`.
fn longitudinal_closed_form(system: &SlungLoad, wheel: &Wheel, delta: f64) -> f64 {
    let i = inertias(system, wheel);
    let a = &system.aero;
    (i.pitch / i.m)
        * (1.0 + delta * delta).sqrt()
        * ((a.cl_alpha + a.cd) * delta * delta + 2.0 * a.cd)
        / (-a.reference_length * a.cm_alpha * delta * (delta * delta + 2.0))
}

/// docs/physics.md, lateral: the length where `Δ3` changes sign,
/// `sqrt(1+δ²) (−CYβ) (C'/m) / (b Cnβ δ − CYβ H²/(A' W))`; a lower bound
/// when `−CYβ > CD`, an upper one when `−CYβ < CD` (both with `Cnβ > 0`).
fn lateral_closed_form(system: &SlungLoad, wheel: &Wheel, delta: f64) -> f64 {
    let i = inertias(system, wheel);
    let a = &system.aero;
    (1.0 + delta * delta).sqrt() * (-a.cy_beta) * (i.yaw / i.m)
        / (a.reference_length * a.cn_beta * delta
            - a.cy_beta * i.momentum * i.momentum / (i.roll * system.load.weight))
}

/// Radians per degree as the paper rounds it.
const SEED_DEGREE: f64 = 57.3;

/// Seed Eq. (6) as printed, for the 8×20 ft container: slopes per degree,
/// no `sqrt(1+δ²)`.
fn paper_eq6(aero: &Aero, delta: f64) -> f64 {
    let cl_alpha = aero.cl_alpha / SEED_DEGREE;
    let cm_alpha = aero.cm_alpha / SEED_DEGREE;
    let d2 = delta * delta;
    (-(1.933 * aero.cd + 110.9 * cl_alpha) * d2 - 3.866 * aero.cd)
        / (57.3 * cm_alpha * (d2 + 2.0) * delta)
}

/// Seed Eq. (7) as printed, for the 8×20 ft container and a disk wheel of
/// weight fraction `w`, radius `r` (ft) and spin `ω1` (rad/s), its
/// numerator read as `−CYβ [(D/W)² + 1]^½ {…}`. Only the ratio of CYβ to
/// Cnβ enters, so their angle unit does not matter.
fn paper_eq7(aero: &Aero, delta: f64, w: f64, r: f64, spin: f64) -> f64 {
    let r2 = r * r;
    let (cy, cn) = (aero.cy_beta, aero.cn_beta);
    -cy * (delta * delta + 1.0).sqrt() * (38.67 * (1.0 - w) + r2 / 4.0 * w)
        / (20.0 * cn * delta
            - cy * (spin * r2).powi(2) * w * w / (1372.0 * (1.0 - w) + 32.2 * r2 * w))
}

#[track_caller]
fn assert_relative(actual: f64, expected: f64, tolerance: f64, context: &str) {
    assert!(
        ((actual - expected) / expected).abs() <= tolerance,
        "{context}: numerical {actual}, expected {expected}, relative error {:e}",
        (actual - expected) / expected
    );
}

/// Stable exactly above `expected`: one interval `(expected, ∞)` and
/// `shortest()` equal to its lower end.
#[track_caller]
fn assert_stable_above(cables: &StableCables, expected: f64, context: &str) {
    assert_eq!(cables.intervals.len(), 1, "{context}: {cables:?}");
    let (lo, hi) = cables.intervals[0];
    assert_eq!(hi, f64::INFINITY, "{context}: {cables:?}");
    assert_eq!(cables.shortest(), lo, "{context}");
    assert_eq!(cables.first_upper(), f64::INFINITY, "{context}");
    assert_relative(lo, expected, RELATIVE, context);
}

/// The critical length lies inside the range the search scans (from 1e-3
/// of the box's largest dimension), so the comparison means something.
#[track_caller]
fn assert_in_scanned_range(system: &SlungLoad, l: f64, context: &str) {
    let load = &system.load;
    let scale = load.length.max(load.width).max(load.height);
    assert!(l > 2e-3 * scale && l < 1e5 * scale, "{context}: {l}");
}

#[test]
fn longitudinal_critical_length_is_designs_closed_form() {
    for system in systems() {
        for wheel in wheels(&system) {
            for delta in DRAG_TO_WEIGHT {
                let context = format!("{:?} {wheel:?}, D/W {delta}", system.load);
                let expected = longitudinal_closed_form(&system, &wheel, delta);
                assert_in_scanned_range(&system, expected, &context);
                let cables =
                    stable_cable_lengths(&system, &wheel, Mode::Longitudinal, delta, &STABLE);
                assert_stable_above(&cables, expected, &context);
            }
        }
    }
}

/// Spin does not enter Eq. (3): the longitudinal bound is a floor that no
/// spin lowers; the wheel moves it only through its mass, via B'.
#[test]
fn spin_leaves_the_longitudinal_floor_unchanged() {
    for system in systems() {
        for wheel in wheels(&system).into_iter().filter(|w| w.fraction > 0.0) {
            for delta in DRAG_TO_WEIGHT {
                let length = |spin: f64| {
                    let spun = Wheel { spin, ..wheel };
                    stable_cable_lengths(&system, &spun, Mode::Longitudinal, delta, &STABLE)
                        .shortest()
                };
                let (still, fast) = (length(0.0), length(2000.0));
                assert_eq!(still, fast, "{:?} {wheel:?}, D/W {delta}", system.load);
                let expected = longitudinal_closed_form(&system, &wheel, delta);
                assert_relative(still, expected, RELATIVE, "spin 0");
            }
        }
    }
}

#[test]
fn lateral_critical_length_is_designs_closed_form() {
    for system in systems() {
        for wheel in wheels(&system) {
            for delta in DRAG_TO_WEIGHT {
                let context = format!("{:?} {wheel:?}, D/W {delta}", system.load);
                let expected = lateral_closed_form(&system, &wheel, delta);
                assert_in_scanned_range(&system, expected, &context);
                let cables = stable_cable_lengths(&system, &wheel, Mode::Lateral, delta, &STABLE);
                assert_stable_above(&cables, expected, &context);
            }
        }
    }
}

/// At a fixed wheel mass and size, more spin (larger H²/A') always lowers
/// the lateral critical length.
#[test]
fn spin_lowers_the_lateral_critical_length_monotonically() {
    let spins = [0.0, 2.0, 5.0, 10.0, 20.0, 40.0, 70.0, 100.0, 150.0];
    for system in systems() {
        for wheel in wheels(&system).into_iter().filter(|w| w.fraction > 0.0) {
            for delta in [0.01, 0.05, 0.2] {
                let mut previous = f64::INFINITY;
                for spin in spins {
                    let spun = Wheel { spin, ..wheel };
                    let context = format!("{:?} {spun:?}, D/W {delta}", system.load);
                    let expected = lateral_closed_form(&system, &spun, delta);
                    assert_in_scanned_range(&system, expected, &context);
                    let cables =
                        stable_cable_lengths(&system, &spun, Mode::Lateral, delta, &STABLE);
                    assert_stable_above(&cables, expected, &context);
                    assert!(
                        cables.shortest() < previous,
                        "{context}: {previous} then {cables:?}"
                    );
                    previous = cables.shortest();
                }
            }
        }
    }
}

/// The same load in ft and in m: the critical lengths agree after
/// conversion, to the 1e-6 by which 32.174 ft/s² and 9.80665 m/s² differ.
#[test]
fn critical_lengths_do_not_depend_on_the_unit_system() {
    let (imperial, si) = (formats_example(), formats_example_si());
    for delta in DRAG_TO_WEIGHT {
        for mode in Mode::ALL {
            let wheel_ft = Wheel {
                shape: WheelShape::Disk,
                fraction: 0.05,
                radius: 3.0,
                spin: 60.0,
            };
            let wheel_m = Wheel {
                radius: 3.0 * 0.3048,
                ..wheel_ft
            };
            let feet = stable_cable_lengths(&imperial, &wheel_ft, mode, delta, &STABLE).shortest();
            let metres = stable_cable_lengths(&si, &wheel_m, mode, delta, &STABLE).shortest();
            assert_relative(metres / 0.3048, feet, 1e-5, mode.name());
        }
    }
}

/// Seed Eq. (6), printed with slopes per degree (57.3 per radian) and with
/// `sqrt(1+δ²)` dropped: the numerical length over Eq. (6) is
/// `sqrt(1+δ²)` to the 1e-3 of the paper's four printed digits (see
/// `paper_eq6_constants` in paper_equations.rs: 110.9 is 0.11 % high, but
/// the lift term it multiplies is a small part of the numerator).
#[test]
fn paper_eq6_is_the_longitudinal_length_without_the_secant() {
    let base = formats_example();
    let aeros = [
        base.aero,
        Aero {
            cd: 0.5,
            cl_alpha: 1.0,
            cm_alpha: -0.5,
            ..base.aero
        },
        Aero {
            cd: 1.2,
            cl_alpha: 0.2,
            cm_alpha: -2.0,
            ..base.aero
        },
    ];
    for aero in aeros {
        let system = SlungLoad { aero, ..base };
        for delta in DRAG_TO_WEIGHT {
            let numeric =
                stable_cable_lengths(&system, &Wheel::none(), Mode::Longitudinal, delta, &STABLE)
                    .shortest();
            let ratio = numeric / paper_eq6(&aero, delta);
            assert_relative(
                ratio,
                (1.0 + delta * delta).sqrt(),
                1e-3,
                &format!("{aero:?}, D/W {delta}"),
            );
        }
    }
}

/// Seed Eq. (7) with its printed constants (38.67, 20, 1372, 32.2), disk
/// wheel: the numerical lateral length agrees to 2e-3 (1372 is 0.06 % below
/// 4g·A/m, 32.2 is 0.08 % above g, 38.67 is rounded).
#[test]
fn paper_eq7_is_the_lateral_length() {
    let system = formats_example();
    let mut compared = 0;
    for delta in [0.01, 0.02, 0.035, 0.05, 0.075, 0.1] {
        for w in [0.0, 0.02, 0.05, 0.1, 0.2] {
            for r in [1.0, 2.0, 3.0, 4.0] {
                for spin in [0.0, 10.0, 30.0, 60.0, 100.0] {
                    let wheel = Wheel {
                        shape: WheelShape::Disk,
                        fraction: w,
                        radius: r,
                        spin,
                    };
                    let numeric =
                        stable_cable_lengths(&system, &wheel, Mode::Lateral, delta, &STABLE)
                            .shortest();
                    let printed = paper_eq7(&system.aero, delta, w, r, spin);
                    assert_relative(numeric, printed, 2e-3, &format!("{wheel:?}, D/W {delta}"));
                    compared += 1;
                }
            }
        }
    }
    assert_eq!(compared, 6 * 5 * 4 * 5);
}

/// The hand-worked numbers for the shipped example, asserted through the
/// closed forms; the rounded values only bound them to ±1 ft.
#[test]
fn hand_checks_of_the_formats_example() {
    let system = formats_example();
    let wheel = Wheel {
        shape: WheelShape::Disk,
        fraction: 0.05,
        radius: 3.0,
        spin: 60.0,
    };
    let cases = [
        (Mode::Lateral, Wheel::none(), 0.03, 322.0),
        (Mode::Lateral, Wheel::none(), 0.10, 97.0),
        (Mode::Longitudinal, Wheel::none(), 0.03, 52.0),
        (Mode::Longitudinal, Wheel::none(), 0.10, 16.0),
        (Mode::Lateral, wheel, 0.03, 55.0),
        (Mode::Lateral, wheel, 0.10, 39.0),
    ];
    for (mode, wheel, delta, rounded) in cases {
        let context = format!("{} {wheel:?}, D/W {delta}", mode.name());
        let expected = match mode {
            Mode::Lateral => lateral_closed_form(&system, &wheel, delta),
            Mode::Longitudinal => longitudinal_closed_form(&system, &wheel, delta),
        };
        let cables = stable_cable_lengths(&system, &wheel, mode, delta, &STABLE);
        assert_stable_above(&cables, expected, &context);
        assert!(
            (cables.shortest() - rounded).abs() <= 1.0,
            "{context}: {cables:?}"
        );
    }
}

/// No cable is stable when a coefficient cannot be positive: `Cmα > 0`
/// makes `a4 = (l²/a) X0 U0 Mw < 0` in Eq. (3); `CYβ > 0` makes
/// `a1 = −Yv C' < 0` in Eq. (4).
#[test]
fn no_stable_cable_when_a_coefficient_is_negative() {
    let base = formats_example();
    let cases = [
        (
            Mode::Longitudinal,
            Aero {
                cm_alpha: 1.0,
                ..base.aero
            },
        ),
        (
            Mode::Lateral,
            Aero {
                cy_beta: 1.5,
                ..base.aero
            },
        ),
    ];
    for (mode, aero) in cases {
        let system = SlungLoad { aero, ..base };
        for wheel in wheels(&system) {
            for delta in DRAG_TO_WEIGHT {
                let cables = stable_cable_lengths(&system, &wheel, mode, delta, &STABLE);
                let context = format!("{} {aero:?} {wheel:?}, D/W {delta}", mode.name());
                assert!(cables.intervals.is_empty(), "{context}: {cables:?}");
                assert_eq!(cables.shortest(), f64::INFINITY, "{context}");
                assert_eq!(cables.first_upper(), f64::INFINITY, "{context}");
            }
        }
    }
}

// Lateral with −CYβ < CD (side force weaker than drag), Cnβ > 0.
//
// docs/physics.md: Δ3/C' = Nv (y U0 − D) [m (Nv D + H² y/A') − y K C'], with
// y = −Yv = −qS CYβ/U0 > 0 and K = W sqrt(1+δ²)/l (= D/a = X0-term of a2
// and a4: D/(l sin γ) with sin γ = δ/sqrt(1+δ²)).
//
// Coefficients of Eq. (4): a0 = m C' > 0, a1 = y C' > 0,
// a2 = K C' + m (Nv U0 + H²/A') > 0, a3 = Nv D + y H²/A' > 0,
// a4 = K (Nv U0 + H²/A') > 0: all positive for every l, so stability is
// Δ3 > 0 alone.
//
// y U0 − D = qS (−CYβ − CD) < 0 and Nv > 0, so Δ3 > 0 ⇔ the bracket is
// negative ⇔ y K C' > m (Nv D + H² y/A') ⇔ (K ∝ 1/l)
//   l < l_u = sqrt(1+δ²) y C' W / (m (Nv D + H² y/A')).
// Dividing numerator and denominator by qS/U0 (y → −CYβ, Nv D → b Cnβ δ W):
//   l_u = sqrt(1+δ²) (−CYβ) (C'/m) / (b Cnβ δ − CYβ H²/(A' W)),
// the lateral closed form, now an upper bound: stable exactly on (0, l_u).
#[test]
fn weak_side_force_makes_the_lateral_bound_an_upper_one() {
    let base = formats_example();
    let system = SlungLoad {
        aero: Aero {
            cy_beta: -0.5,
            ..base.aero
        },
        ..base
    };
    assert!(-system.aero.cy_beta < system.aero.cd && system.aero.cn_beta > 0.0);
    for wheel in wheels(&system) {
        for delta in DRAG_TO_WEIGHT {
            let context = format!("{wheel:?}, D/W {delta}");
            let upper = lateral_closed_form(&system, &wheel, delta);
            assert_in_scanned_range(&system, upper, &context);
            // The derivation's premise, on either side of l_u.
            let (mass, flight) = (system.mass(&wheel), system.flight(delta));
            for l in [0.5 * upper, 2.0 * upper] {
                let a = lateral_quartic(&mass, &flight, l);
                assert!(a.iter().all(|&c| c > 0.0), "{context}, l {l}: {a:?}");
            }
            let cables = stable_cable_lengths(&system, &wheel, Mode::Lateral, delta, &STABLE);
            assert_eq!(cables.intervals.len(), 1, "{context}: {cables:?}");
            let (lo, hi) = cables.intervals[0];
            assert_eq!(lo, 0.0, "{context}: {cables:?}");
            assert_eq!(cables.shortest(), 0.0, "{context}");
            assert_eq!(cables.first_upper(), hi, "{context}");
            assert_relative(hi, upper, RELATIVE, &context);
        }
    }
}
