//! A wheel whose spin axis the solver tilts (`wheel.axis` with tilt
//! ranges) against a requirement on the coupled motion
//! (`stability.coupled`), checked with code that shares nothing with the
//! solver's sizing:
//!
//! * the shipped tilted example asks a decay rate no pitch-axis wheel
//!   reaches: along the pitch axis the longitudinal quartic, Eq. (3), does
//!   not contain the spin, and its roots (found here as eigenvalues of its
//!   companion matrix) miss the requirement for every allowed weight; the
//!   solver calls that problem infeasible, and feasible with tilts;
//! * every point of the tilted front, rebuilt from front.json's numbers
//!   alone (wheel, axis vector), meets the requirement at every point of a
//!   dense grid of the envelope, its roots again companion eigenvalues of
//!   the degree-8 polynomial, and its reported worst case is the value at
//!   the reported place;
//! * the reported axis is `(sin b, cos a cos b, sin a cos b)` of the
//!   reported angles, which lie in their ranges;
//! * the motion is the same for `±a` and `±b`, which the search uses to
//!   fold each angle onto its magnitude.

mod common;

use model::coupled::{CoupledMass, SpinAxis, coupled_characteristic};
use model::quartic::longitudinal_quartic;
use model::{Wheel, WheelShape};
use nalgebra::{Complex, DMatrix};
use optimizer::problem::{AxisBounds, Problem};
use optimizer::{SolveSettings, Status, solve};

const TILTED: &str = "problems/container-tilted.toml";

fn tilted() -> Problem {
    Problem::from_file(&common::root().join(TILTED)).unwrap()
}

/// Roots of `c[0] λⁿ + … + c[n]` (leading zeros dropped) as the
/// eigenvalues of its companion matrix, in `μ = λ/s` with `s` the
/// geometric mean of the roots' magnitudes (a balanced companion): the
/// decay rate `−max Re λ`, the least damping ratio `−Re λ/|λ|`, and how
/// far the rightmost root moves when each coefficient moves by `ε` of
/// itself, `ε Σ|c_k||λ|^(n−k) / |p′(λ)|`, the first-order bound on what
/// rounding of the coefficients does to it.
fn roots_summary(coeffs: &[f64]) -> (f64, f64, f64) {
    let c: Vec<f64> = coeffs.iter().copied().skip_while(|&x| x == 0.0).collect();
    let n = c.len() - 1;
    let s = (c[n] / c[0]).abs().powf(1.0 / n as f64);
    let mut companion = DMatrix::<f64>::zeros(n, n);
    for k in 0..n {
        companion[(0, k)] = -c[k + 1] / (c[0] * s.powi(k as i32 + 1));
        if k + 1 < n {
            companion[(k + 1, k)] = 1.0;
        }
    }
    let roots: Vec<Complex<f64>> = companion
        .complex_eigenvalues()
        .iter()
        .map(|mu| mu * s)
        .collect();
    let rightmost = roots
        .iter()
        .copied()
        .fold(Complex::new(f64::NEG_INFINITY, 0.0), |a, r| {
            if r.re > a.re { r } else { a }
        });
    let damping = roots
        .iter()
        .map(|r| -r.re / r.norm())
        .fold(f64::INFINITY, f64::min);
    let (mut size, mut slope) = (0.0, Complex::new(0.0, 0.0));
    for (k, &ck) in c.iter().enumerate() {
        let power = (n - k) as i32;
        size += ck.abs() * rightmost.norm().powi(power);
        if power > 0 {
            slope += rightmost.powi(power - 1) * (ck * f64::from(power));
        }
    }
    (-rightmost.re, damping, f64::EPSILON * size / slope.norm())
}

/// `n` points from `lo` to `hi`, both included.
fn along(lo: f64, hi: f64, n: usize, i: usize) -> f64 {
    lo + (hi - lo) * i as f64 / (n - 1) as f64
}

/// The required coupled decay rate of the shipped tilted example.
fn required_decay_rate(problem: &Problem) -> f64 {
    let coupled = problem.stability.coupled.as_ref().unwrap();
    assert_eq!(coupled.list.len(), 1);
    assert_eq!(coupled.list[0].kind.name(), "decay_rate");
    coupled.list[0].value
}

#[test]
fn the_example_is_infeasible_along_the_pitch_axis_and_feasible_tilted() {
    let problem = tilted();
    let required = required_decay_rate(&problem);
    let env = problem.envelope;
    // Along the pitch axis the coupled roots include Eq. (3)'s, which do
    // not depend on the spin: at every allowed weight and radius some
    // flight condition keeps one of them slower than required.
    let (n, m) = (5, 5);
    for i in 0..n {
        let fraction = along(
            problem.wheel.weight_fraction.lo,
            problem.wheel.weight_fraction.hi,
            n,
            i,
        );
        for j in 0..m {
            let radius = along(problem.wheel.radius.lo, problem.wheel.radius.hi, m, j);
            let wheel = Wheel {
                shape: WheelShape::Disk,
                fraction,
                radius,
                spin: 0.0,
            };
            let mass = problem.system.mass(&wheel);
            let mut worst = f64::INFINITY;
            for d in 0..9 {
                let flight = problem.system.flight(along(
                    env.drag_to_weight.lo,
                    env.drag_to_weight.hi,
                    9,
                    d,
                ));
                for l in 0..9 {
                    let cable = along(env.cable_length.lo, env.cable_length.hi, 9, l);
                    let quartic = longitudinal_quartic(&mass, &flight, cable);
                    worst = worst.min(roots_summary(&quartic).0);
                }
            }
            assert!(
                worst < required,
                "w {fraction}, r {radius}: the longitudinal decay rate {worst} meets {required}"
            );
        }
    }
    let mut pitch = problem.clone();
    pitch.wheel.axis = AxisBounds::Pitch;
    let settings = SolveSettings::for_problem(&pitch);
    let along_pitch = solve(&pitch, &settings, &|_, _| {}).unwrap();
    assert!(
        matches!(along_pitch.status, Status::Infeasible(_)),
        "the pitch axis was called feasible"
    );
    let settings = SolveSettings::for_problem(&problem);
    let tilted = solve(&problem, &settings, &|_, _| {}).unwrap();
    assert!(matches!(tilted.status, Status::Optimal));
    assert_eq!(tilted.points.len(), problem.front.points);
}

#[test]
fn every_tilted_front_point_meets_its_requirement_on_a_dense_grid() {
    let problem = tilted();
    let required = required_decay_rate(&problem);
    let settings = SolveSettings::for_problem(&problem);
    let solution = solve(&problem, &settings, &|_, _| {}).unwrap();
    let json: serde_json::Value =
        serde_json::from_slice(&report::front_json(&problem, &solution)).unwrap();
    let points = json["points"].as_array().unwrap();
    assert!(points.len() >= 2);
    let AxisBounds::Tilt {
        tilt_to_yaw,
        tilt_to_roll,
    } = problem.wheel.axis
    else {
        panic!("the example's axis is tilted");
    };
    let env = problem.envelope;
    let number = |v: &serde_json::Value| v.as_f64().unwrap();
    let mut last: Option<(f64, f64)> = None;
    for (k, p) in points.iter().enumerate() {
        let (a, b) = (number(&p["tilt_to_yaw"]), number(&p["tilt_to_roll"]));
        assert!(
            tilt_to_yaw.lo <= a && a <= tilt_to_yaw.hi,
            "point {k}: a = {a}"
        );
        assert!(
            tilt_to_roll.lo <= b && b <= tilt_to_roll.hi,
            "point {k}: b = {b}"
        );
        let e: Vec<f64> = p["axis"].as_array().unwrap().iter().map(number).collect();
        let (ar, br) = (a.to_radians(), b.to_radians());
        let expected = [br.sin(), ar.cos() * br.cos(), ar.sin() * br.cos()];
        for (got, want) in e.iter().zip(expected) {
            assert!(
                (got - want).abs() <= 1e-12,
                "point {k}: axis {e:?}, angles {a}, {b}"
            );
        }
        let wheel = Wheel {
            shape: WheelShape::Disk,
            fraction: number(&p["wheel_fraction"]),
            radius: number(&p["radius"]),
            spin: number(&p["spin_rate"]),
        };
        assert!(wheel.tip_speed() <= problem.wheel.max_tip_speed * (1.0 + 1e-12));
        let axis = SpinAxis::vector([e[0], e[1], e[2]]).unwrap();
        let mass = CoupledMass::new(&problem.system, &wheel, &axis);
        let at = |delta: f64, l: f64| {
            let flight = problem.system.flight(delta);
            roots_summary(&coupled_characteristic(&mass, &flight, l))
        };
        // The dense grid: 61 × 61, against the solver's own 3 × denser
        // than its sizing grid, refined near its worst cells.
        let n = 61;
        let mut worst = f64::INFINITY;
        for i in 0..n {
            let delta = along(env.drag_to_weight.lo, env.drag_to_weight.hi, n, i);
            for j in 0..n {
                let l = along(env.cable_length.lo, env.cable_length.hi, n, j);
                worst = worst.min(at(delta, l).0);
            }
        }
        assert!(
            worst >= required,
            "point {k}: decay rate {worst} on the dense grid, required {required}"
        );
        let reported = &p["coupled"]["decay_rate"];
        assert_eq!(
            reported["method"], "sampled",
            "point {k}: off the pitch axis"
        );
        let (value, delta, l) = (
            number(&reported["value"]),
            number(&reported["drag_to_weight"]),
            number(&reported["cable_length"]),
        );
        // The solver works in the load's own units: its coefficients are
        // these to a few ε, and each root finder adds a few ε of backward
        // error, so the two rightmost roots agree to some 10 times the
        // first-order bound of an ε perturbation.
        let (there, _, sensitivity) = at(delta, l);
        assert!(
            (value - there).abs() <= 10.0 * sensitivity,
            "point {k}: reported {value} at ({delta}, {l}), the roots there give {there} \
             (an ε of every coefficient moves it by {sensitivity:e})"
        );
        let (weight, energy) = (number(&p["wheel_weight"]), number(&p["spin_energy"]));
        if let Some((lighter, more)) = last {
            assert!(weight > lighter && energy < more, "point {k} is dominated");
        }
        last = Some((weight, energy));
    }
}

#[test]
fn the_coupled_polynomial_is_the_same_for_either_sign_of_each_tilt() {
    let problem = tilted();
    let wheel = Wheel {
        shape: WheelShape::Disk,
        fraction: 0.05,
        radius: 3.0,
        spin: 40.0,
    };
    for (a, b) in [(12.0, 0.0), (0.0, 25.0), (17.0, -33.0), (-8.0, 41.0)] {
        let p = |a: f64, b: f64| {
            let mass = CoupledMass::new(&problem.system, &wheel, &SpinAxis::tilt(a, b).unwrap());
            coupled_characteristic(&mass, &problem.system.flight(0.07), 90.0)
        };
        let base = p(a, b);
        let scale = base.iter().fold(0.0f64, |s, c| s.max(c.abs()));
        for (sa, sb) in [(-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
            let other = p(sa * a, sb * b);
            for (x, y) in base.iter().zip(other) {
                assert!(
                    (x - y).abs() <= 1e-12 * scale,
                    "a {a}, b {b} against signs {sa}, {sb}: {base:?} vs {other:?}"
                );
            }
        }
    }
}
