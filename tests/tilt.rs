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
//!   fold each angle onto its magnitude;
//! * report.html draws, for each detailed design, its coupled decay rate
//!   against each free tilt angle, and the value it marks at the design's
//!   own angle is front.json's worst case, and the roots' at its place.

mod common;

use model::coupled::{CoupledMass, SpinAxis, coupled_characteristic};
use model::quartic::{lateral_quartic, longitudinal_quartic};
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

/// The least decay rate each coupled requirement of `problem` allows, and
/// the least damping ratio: `(σ, ζ)`, a half time `t½` asking for
/// `σ = ln 2/t½`.
fn required_floors(problem: &Problem) -> (f64, f64) {
    let mut floors = (0.0f64, 0.0f64);
    for r in &problem.stability.coupled.as_ref().unwrap().list {
        match r.kind.name() {
            "decay_rate" => floors.0 = floors.0.max(r.value),
            "half_time" => floors.0 = floors.0.max(std::f64::consts::LN_2 / r.value),
            "damping" => floors.1 = floors.1.max(r.value),
            other => panic!("{other} is not a coupled requirement"),
        }
    }
    floors
}

#[test]
fn every_tilted_front_point_meets_its_requirement_on_a_dense_grid() {
    let problem = tilted();
    assert!(required_decay_rate(&problem) > 0.0);
    verify_front(&problem);
}

#[test]
fn a_tilted_front_under_damping_and_half_time_meets_both_on_a_dense_grid() {
    let text = std::fs::read_to_string(common::root().join(TILTED)).unwrap();
    let line = text
        .lines()
        .find(|line| line.starts_with("coupled = "))
        .unwrap();
    let edited = text.replace(line, "coupled = { half_time = 4000.0, damping = 0.0001 }");
    let mut problem = Problem::from_toml_str(&edited).unwrap();
    assert_eq!(problem.stability.coupled.as_ref().unwrap().list.len(), 2);
    problem.front.points = 6;
    verify_front(&problem);
}

/// One-sided tilt ranges, another envelope and a small decay rate: the
/// lightest design sits at the tip speed, where the decay rate at a corner
/// moves fast with the spin, and a crossing of the spin set 6e-9 off in
/// `x = (ω1/ω_tip)²` put it below the requirement at a point the search
/// already knew. The problem was called infeasible, though a stricter
/// requirement was not (found by review).
#[test]
fn a_steep_crossing_at_the_tip_speed_does_not_make_a_feasible_problem_infeasible() {
    let text = std::fs::read_to_string(common::root().join(TILTED)).unwrap();
    let replace = |text: String, prefix: &str, with: &str| {
        let line = text
            .lines()
            .find(|l| l.starts_with(prefix))
            .unwrap()
            .to_owned();
        text.replace(&line, with)
    };
    let text = replace(
        text,
        "axis = ",
        "axis = { tilt_to_yaw = [0.0, 15.0], tilt_to_roll = [5.0, 25.0] }",
    );
    let text = replace(text, "drag_to_weight = ", "drag_to_weight = [0.04, 0.12]");
    let text = replace(text, "cable_length = ", "cable_length = [40.0, 120.0]");
    let text = replace(text, "coupled = ", "coupled = { decay_rate = 0.000034657 }");
    let mut problem = Problem::from_toml_str(&text).unwrap();
    problem.front.points = 6;
    verify_front(&problem);
}

/// A small damping ratio that a pitch-axis wheel already meets: the
/// lightest design lies on the pitch axis, at the requirement's edge, where
/// the quartics' proof cannot decide; it is sampled, as off the axis, not
/// dropped (the problem was called infeasible though a damping of 0 and of
/// 1e-5 were not: found by review). The front is monotone in the
/// requirement, and its lightest point meets it on a dense grid.
#[test]
fn a_small_damping_ratio_met_on_the_pitch_axis_is_not_called_infeasible() {
    let text = std::fs::read_to_string(common::root().join(TILTED)).unwrap();
    let line = text.lines().find(|l| l.starts_with("coupled = ")).unwrap();
    let lightest = |damping: f64| {
        let edited = text.replace(line, &format!("coupled = {{ damping = {damping:e} }}"));
        let mut problem = Problem::from_toml_str(&edited).unwrap();
        problem.front.points = 3;
        let settings = SolveSettings::for_problem(&problem);
        let solution = solve(&problem, &settings, &|_, _| {}).unwrap();
        assert_eq!(solution.status, Status::Optimal, "damping {damping}");
        (problem, solution.points[0].clone())
    };
    let (_, loose) = lightest(0.0);
    let (problem, small) = lightest(5e-6);
    assert!(small.wheel_weight >= loose.wheel_weight * (1.0 - 1e-9));
    let coupled = small.coupled.as_ref().unwrap();
    assert!(coupled.holds());
    let axis = SpinAxis::vector(coupled.axis).unwrap();
    let mass = CoupledMass::new(&problem.system, &small.wheel, &axis);
    let env = problem.envelope;
    let n = 61;
    for i in 0..n {
        let delta = along(env.drag_to_weight.lo, env.drag_to_weight.hi, n, i);
        for j in 0..n {
            let l = along(env.cable_length.lo, env.cable_length.hi, n, j);
            let (_, damping, _) = roots_summary(&coupled_characteristic(
                &mass,
                &problem.system.flight(delta),
                l,
            ));
            assert!(damping >= 5e-6, "ζ {damping} at D/W {delta}, cable {l}");
        }
    }
}

/// front.csv carries each point's axis, tilt angles and coupled worst
/// cases as front.json does, and the method of each coupled requirement
/// (empty for a kind not required).
fn csv_matches_json(csv_bytes: &[u8], points: &[serde_json::Value]) {
    let mut reader = csv::Reader::from_reader(csv_bytes);
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), points.len());
    let cell = |row: &csv::StringRecord, name: &str| -> String {
        let k = header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{name}"));
        row[k].to_owned()
    };
    let float = |text: String| text.parse::<f64>().unwrap();
    for (k, (row, p)) in rows.iter().zip(points).enumerate() {
        for (i, axis) in ["axis_x", "axis_y", "axis_z"].into_iter().enumerate() {
            assert_eq!(
                float(cell(row, axis)),
                p["axis"][i].as_f64().unwrap(),
                "{k}"
            );
        }
        for angle in ["tilt_to_yaw", "tilt_to_roll"] {
            assert_eq!(float(cell(row, angle)), p[angle].as_f64().unwrap(), "{k}");
        }
        for kind in ["damping", "decay_rate", "half_time"] {
            let json = &p["coupled"][kind];
            for (column, key) in [
                (format!("coupled_{kind}"), "value"),
                (format!("coupled_{kind}_drag_to_weight"), "drag_to_weight"),
                (format!("coupled_{kind}_cable_length"), "cable_length"),
            ] {
                assert_eq!(
                    float(cell(row, &column)),
                    json[key].as_f64().unwrap(),
                    "{k}"
                );
            }
            let method = json["method"].as_str().unwrap_or("");
            assert_eq!(cell(row, &format!("coupled_{kind}_method")), method, "{k}");
        }
    }
}

/// Solves `problem` and checks every point of its front.json against
/// companion-matrix roots on a 61 × 61 grid and 1201 points along each
/// cable limit: each coupled requirement met,
/// the reported worst decay rate the value at its reported place, the
/// axis that of the reported angles, the front non-dominated.
fn verify_front(problem: &Problem) {
    let (floor_decay, floor_damping) = required_floors(problem);
    let settings = SolveSettings::for_problem(problem);
    let solution = solve(problem, &settings, &|_, _| {}).unwrap();
    let json: serde_json::Value =
        serde_json::from_slice(&report::front_json(problem, &solution)).unwrap();
    let points = json["points"].as_array().unwrap();
    assert!(points.len() >= 2);
    csv_matches_json(&report::front_csv(problem, &solution), points);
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
        let (mut worst, mut least_damping) = (f64::INFINITY, f64::INFINITY);
        for i in 0..n {
            let delta = along(env.drag_to_weight.lo, env.drag_to_weight.hi, n, i);
            for j in 0..n {
                let l = along(env.cable_length.lo, env.cable_length.hi, n, j);
                let (decay, damping, _) = at(delta, l);
                worst = worst.min(decay);
                least_damping = least_damping.min(damping);
            }
        }
        // And finely along both cable limits, where the worst cases of the
        // coupled motion tend to lie: a valley at an interior D/W on the
        // longest cable is narrower than the grid's spacing.
        let fine = 1201;
        for l in [env.cable_length.lo, env.cable_length.hi] {
            for i in 0..fine {
                let delta = along(env.drag_to_weight.lo, env.drag_to_weight.hi, fine, i);
                let (decay, damping, _) = at(delta, l);
                worst = worst.min(decay);
                least_damping = least_damping.min(damping);
            }
        }
        assert!(
            worst >= floor_decay,
            "point {k}: decay rate {worst} on the dense grid, required {floor_decay}"
        );
        assert!(
            least_damping >= floor_damping,
            "point {k}: damping {least_damping} on the dense grid, required {floor_damping}"
        );
        let required = p["coupled"]["required"].as_object().unwrap();
        assert_eq!(
            required.len(),
            problem.stability.coupled.as_ref().unwrap().list.len()
        );
        for kind in required.keys() {
            assert_eq!(
                p["coupled"][kind]["method"], "sampled",
                "point {k}: {kind} off the pitch axis"
            );
        }
        let reported = &p["coupled"]["decay_rate"];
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

/// The tilted example with its axis fixed along the pitch axis, as a file.
fn pitch_variant(dir: &std::path::Path) -> std::path::PathBuf {
    let text = std::fs::read_to_string(common::root().join(TILTED)).unwrap();
    let axis_line = text
        .lines()
        .find(|line| line.starts_with("axis = "))
        .unwrap();
    let path = dir.join("pitch.toml");
    std::fs::write(&path, text.replace(axis_line, "axis = \"pitch\"")).unwrap();
    path
}

#[test]
fn the_command_line_solves_checks_and_refuses_tilted_problems() {
    let dir = common::scratch("tilt-cli");
    let out = dir.join("front");
    let solved = common::run(&[
        "solve",
        TILTED,
        "--quiet",
        "--points",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(solved.status.code(), Some(0), "{}", common::stderr(&solved));
    let front = out.join("front.json");
    let front_arg = front.to_str().unwrap();
    // A point of the front, checked about its own axis: met, and said to
    // be sampled, not proven.
    let checked = common::run(&[
        "check",
        TILTED,
        "--from",
        front_arg,
        "--point",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        checked.status.code(),
        Some(0),
        "{}",
        common::stderr(&checked)
    );
    let text = common::stdout(&checked);
    assert!(text.contains("sampled (not proven)"), "{text}");
    assert!(
        !text.contains("proven over the continuous envelope"),
        "{text}"
    );
    // The same wheel tilted beyond the file's range breaks a limit.
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&front).unwrap()).unwrap();
    let p = &json["points"][1];
    let number = |key: &str| p[key].as_f64().unwrap().to_string();
    let (w, r, s) = (
        number("wheel_fraction"),
        number("radius"),
        number("spin_rate"),
    );
    // `check` of that wheel in `file`, about the axis `flags` give.
    let check_design = |file: &str, flags: &[&str], into: &std::path::Path| {
        let design = ["--wheel-fraction", &w, "--radius", &r, "--spin", &s];
        let rest = ["--out", into.to_str().unwrap()];
        common::run(&[&["check", file][..], &design, flags, &rest].concat())
    };
    let beyond = check_design(TILTED, &["--tilt-to-roll", "45"], &out);
    assert_eq!(beyond.status.code(), Some(1));
    assert!(common::stdout(&beyond).contains("limit wheel.axis.tilt_to_roll"));
    // The point's own axis reversed is the same motion, within the ranges.
    let reversed: Vec<String> = p["axis"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (-c.as_f64().unwrap()).to_string())
        .collect();
    let flipped = check_design(TILTED, &["--axis", &reversed.join(",")], &out);
    assert_eq!(
        flipped.status.code(),
        Some(0),
        "{}",
        common::stdout(&flipped)
    );
    // Tilt ranges do not say which axis to check; nothing is written.
    let bare = dir.join("bare");
    let unsaid = check_design(TILTED, &[], &bare);
    assert_eq!(unsaid.status.code(), Some(2));
    assert!(common::stderr(&unsaid).contains("--tilt-to-yaw"));
    assert!(!bare.exists());
    // Commands that know only the pitch-axis model refuse the problem.
    for command in [
        vec!["select", TILTED, "--lightest", "--from", front_arg],
        vec!["curves", TILTED, "--out", bare.to_str().unwrap()],
    ] {
        let refused = common::run(&command);
        assert_eq!(refused.status.code(), Some(2), "{command:?}");
        assert!(
            common::stderr(&refused).contains("wheel.axis"),
            "{command:?}"
        );
    }
    assert!(!bare.exists());
    let study = dir.join("study.toml");
    std::fs::write(
        &study,
        format!(
            "base = {:?}\n[axes]\n\"envelope.drag_to_weight\" = [[0.03, 0.10], [0.05, 0.10]]\n",
            common::root().join(TILTED)
        ),
    )
    .unwrap();
    let refused = common::run(&[
        "study",
        study.to_str().unwrap(),
        "--out",
        bare.to_str().unwrap(),
    ]);
    assert_eq!(
        refused.status.code(),
        Some(2),
        "{}",
        common::stderr(&refused)
    );
    assert!(common::stderr(&refused).contains("wheel.axis"));
    assert!(!bare.exists());
    // Along the pitch axis the requirement cannot be met: exit 1, and the
    // diagnosis speaks of the coupled motion.
    let pitch = pitch_variant(&dir);
    let infeasible = common::run(&[
        "solve",
        pitch.to_str().unwrap(),
        "--quiet",
        "--out",
        dir.join("pitch").to_str().unwrap(),
    ]);
    assert_eq!(infeasible.status.code(), Some(1));
    let said = common::stderr(&infeasible) + &common::stdout(&infeasible);
    assert!(said.contains("coupled motion"), "{said}");
    // A fixed axis is a limit too: the same wheel 10° off the pitch axis
    // of the pitch variant, or off a fixed axis, breaks `wheel.axis`;
    // about the fixed axis itself (either sign) it does not.
    let fixed = dir.join("fixed.toml");
    let text = std::fs::read_to_string(&pitch).unwrap();
    std::fs::write(
        &fixed,
        text.replace("axis = \"pitch\"", "axis = [0.3, 0.9, 0.0]"),
    )
    .unwrap();
    let limit_broken = |file: &std::path::Path, axis: &[&str]| {
        let flags = [axis, &["--json"]].concat();
        let checked = check_design(file.to_str().unwrap(), &flags, &out);
        let json: serde_json::Value = serde_json::from_slice(&checked.stdout).unwrap();
        let limits = json["limits"].as_array().unwrap();
        limits.iter().find(|l| l["key"] == "wheel.axis").map(|l| {
            assert_eq!(checked.status.code(), Some(1));
            l["value"].as_f64().unwrap()
        })
    };
    let off_pitch = limit_broken(&pitch, &["--tilt-to-roll", "10"]).unwrap();
    assert!((off_pitch - 10.0).abs() < 1e-9, "{off_pitch}");
    assert_eq!(limit_broken(&pitch, &["--axis", "0,-1,0"]), None);
    // Both axes lie in the roll–pitch plane: the angle between them is the
    // difference of their tilts toward roll.
    let expected = 25.0 - 0.3f64.atan2(0.9).to_degrees();
    let off_fixed = limit_broken(&fixed, &["--tilt-to-roll", "25"]).unwrap();
    assert!(
        (off_fixed - expected).abs() < 1e-9,
        "{off_fixed} vs {expected}"
    );
    assert_eq!(limit_broken(&fixed, &["--axis", "-0.3,-0.9,0"]), None);
    assert_eq!(limit_broken(&fixed, &[]), None);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn along_the_pitch_axis_a_coupled_requirement_is_proven() {
    let text = std::fs::read_to_string(common::root().join(TILTED)).unwrap();
    let axis = text.lines().find(|l| l.starts_with("axis = ")).unwrap();
    let coupled = text.lines().find(|l| l.starts_with("coupled = ")).unwrap();
    let edited = text
        .replace(axis, "axis = \"pitch\"")
        .replace(coupled, "coupled = { decay_rate = 0.000001 }");
    let mut problem = Problem::from_toml_str(&edited).unwrap();
    problem.front.points = 5;
    let settings = SolveSettings::for_problem(&problem);
    let solution = solve(&problem, &settings, &|_, _| {}).unwrap();
    let json: serde_json::Value =
        serde_json::from_slice(&report::front_json(&problem, &solution)).unwrap();
    let points = json["points"].as_array().unwrap();
    assert_eq!(points.len(), 5);
    let env = problem.envelope;
    for (k, p) in points.iter().enumerate() {
        assert_eq!(p["axis"], serde_json::json!([0.0, 1.0, 0.0]));
        let decay = &p["coupled"]["decay_rate"];
        assert_eq!(decay["method"], "proven", "point {k}");
        let bound = decay["proof"]["lower_bound"].as_f64().unwrap();
        assert!(bound >= 1e-6, "point {k}: proven bound {bound}");
        // Both quartics' roots on a dense grid stay above the proven bound.
        let wheel = Wheel {
            shape: WheelShape::Disk,
            fraction: p["wheel_fraction"].as_f64().unwrap(),
            radius: p["radius"].as_f64().unwrap(),
            spin: p["spin_rate"].as_f64().unwrap(),
        };
        let mass = problem.system.mass(&wheel);
        let n = 41;
        for i in 0..n {
            let flight =
                problem
                    .system
                    .flight(along(env.drag_to_weight.lo, env.drag_to_weight.hi, n, i));
            for j in 0..n {
                let l = along(env.cable_length.lo, env.cable_length.hi, n, j);
                let longitudinal = roots_summary(&longitudinal_quartic(&mass, &flight, l)).0;
                let lateral = roots_summary(&lateral_quartic(&mass, &flight, l)).0;
                assert!(
                    longitudinal.min(lateral) >= bound,
                    "point {k}: decay rate {} below the proven {bound}",
                    longitudinal.min(lateral)
                );
            }
        }
    }
}

/// The value of `attribute` in the first tag of `text` that has one.
fn attribute<'a>(text: &'a str, attribute: &str) -> &'a str {
    let key = format!("{attribute}=\"");
    let at = text.find(&key).unwrap_or_else(|| panic!("no {attribute}")) + key.len();
    &text[at..at + text[at..].find('"').unwrap()]
}

#[test]
fn the_report_plots_each_design_against_its_free_tilts_through_its_worst_case() {
    let problem = tilted();
    let settings = SolveSettings::for_problem(&problem);
    let solution = solve(&problem, &settings, &|_, _| {}).unwrap();
    let json: serde_json::Value =
        serde_json::from_slice(&report::front_json(&problem, &solution)).unwrap();
    let page =
        report::html::report_html(&report::html::from_solution(&problem, &solution)).unwrap();
    let points = json["points"].as_array().unwrap();
    let number = |v: &serde_json::Value| v.as_f64().unwrap();
    // Both angles are free in the example, and only a decay rate is
    // required: two panels per detailed design.
    assert_eq!(
        page.matches("<svg class=\"tilt\"").count(),
        2 * report::html::DETAILED_DESIGNS
    );
    let mut checked = 0;
    for (k, p) in points.iter().enumerate() {
        let start = format!("data-design=\"{}\"", k + 1);
        let section = &page[page.find(&start).unwrap()..];
        let section = &section[..section.find("</section>").unwrap()];
        let panels: Vec<&str> = section.split("<svg class=\"tilt\"").skip(1).collect();
        if panels.is_empty() {
            continue;
        }
        checked += 1;
        let e: Vec<f64> = p["axis"].as_array().unwrap().iter().map(number).collect();
        let wheel = Wheel {
            shape: WheelShape::Disk,
            fraction: number(&p["wheel_fraction"]),
            radius: number(&p["radius"]),
            spin: number(&p["spin_rate"]),
        };
        let reported = &p["coupled"]["decay_rate"];
        let (value, delta, l) = (
            number(&reported["value"]),
            number(&reported["drag_to_weight"]),
            number(&reported["cable_length"]),
        );
        let mass = CoupledMass::new(
            &problem.system,
            &wheel,
            &SpinAxis::vector([e[0], e[1], e[2]]).unwrap(),
        );
        let (there, _, sensitivity) = roots_summary(&coupled_characteristic(
            &mass,
            &problem.system.flight(delta),
            l,
        ));
        assert_eq!(panels.len(), 2, "design {}", k + 1);
        let mut tilts = Vec::new();
        for panel in panels {
            assert_eq!(attribute(panel, "data-margin"), "decay_rate");
            let tilt = attribute(panel, "data-tilt");
            tilts.push(tilt.to_owned());
            let angle: f64 = attribute(panel, "data-angle").parse().unwrap();
            assert_eq!(angle, number(&p[tilt]), "design {}, {tilt}", k + 1);
            let plotted: f64 = attribute(panel, "data-value").parse().unwrap();
            for (what, expected) in [("front.json", value), ("the roots", there)] {
                assert!(
                    (plotted - expected).abs() <= 10.0 * sensitivity,
                    "design {}, {tilt}: plotted {plotted}, {what} {expected} \
                     (an ε of every coefficient moves it by {sensitivity:e})",
                    k + 1
                );
            }
            let curve = attribute(panel, "points");
            assert_eq!(curve.split_whitespace().count(), report::html::TILT_SAMPLES);
            assert_eq!(panel.matches("<line class=\"required\"").count(), 1);
        }
        assert_eq!(tilts, ["tilt_to_yaw", "tilt_to_roll"]);
    }
    assert_eq!(checked, report::html::DETAILED_DESIGNS);
}
