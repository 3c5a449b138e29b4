//! The solver at the edges of what a problem file may say: D/W tiny and
//! large, cables from 1 to 10⁴, weight-fraction bounds that touch, a margin
//! requirement of exactly 0, and a box that needs no wheel at all.
//!
//! Every verdict is derived here, independently of the solver: from the
//! closed forms of docs/physics.md (written out below) or by brute force over a
//! grid of wheels, with Eq. (5) evaluated on the model's
//! quartics (which `paper_equations.rs` proves against the paper's matrices).

use model::{Mode, Wheel};
use optimizer::problem::Problem;
use optimizer::requirement::Kind;
use optimizer::{Diagnosis, FrontPoint, Solution, SolveSettings, Status};

mod common;
use common::{EXAMPLE, root, run, scratch};

/// The example problem with each `(from, to)` replaced; `from` must occur once.
fn edited(edits: &[(&str, &str)]) -> String {
    let mut text = std::fs::read_to_string(root().join(EXAMPLE)).expect("example exists");
    for (from, to) in edits {
        assert_eq!(text.matches(from).count(), 1, "{from:?} occurs once");
        text = text.replace(from, to);
    }
    text
}

fn problem(edits: &[(&str, &str)]) -> Problem {
    Problem::from_toml_str(&edited(edits)).expect("a valid problem")
}

fn solve(problem: &Problem, points: usize) -> Solution {
    let settings = SolveSettings {
        points,
        ..SolveSettings::for_problem(problem)
    };
    optimizer::solve(problem, &settings, &|_, _| {}).expect("hurwitz requirements")
}

fn required(problem: &Problem, mode: Mode) -> f64 {
    problem
        .stability
        .of(mode)
        .get(Kind::Hurwitz)
        .expect("these problems require Hurwitz margins")
        .value
}

/// Seed Eq. (5): `η = Δ3/(a1a2a3) = 1 − a0a3/(a1a2) − a1a4/(a2a3)` when
/// every `ai > 0`, else `−∞`; stable iff `η > 0`. Written with ratios,
/// which do not overflow on absurdly long cables as `a1a2a3` does.
fn eta(a: &[f64; 5]) -> f64 {
    if a.iter().all(|&ai| ai > 0.0) {
        1.0 - (a[0] / a[1]) * (a[3] / a[2]) - (a[1] / a[2]) * (a[4] / a[3])
    } else {
        f64::NEG_INFINITY
    }
}

fn linspace(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> + Clone {
    (0..n).map(move |i| {
        if i + 1 == n {
            hi
        } else {
            lo + (hi - lo) * i as f64 / (n - 1) as f64
        }
    })
}

/// The worst margin of `mode` for `wheel` on an `n × n` grid of the envelope.
fn worst_on_grid(problem: &Problem, wheel: &Wheel, mode: Mode, n: usize) -> f64 {
    let env = &problem.envelope;
    let mass = problem.system.mass(wheel);
    let cables = linspace(env.cable_length.lo, env.cable_length.hi, n);
    linspace(env.drag_to_weight.lo, env.drag_to_weight.hi, n)
        .flat_map(|delta| {
            let flight = problem.system.flight(delta);
            cables
                .clone()
                .map(move |l| eta(&model::quartic(mode, &mass, &flight, l)))
        })
        .fold(f64::INFINITY, f64::min)
}

/// Whether `wheel` meets both requirements on an `n × n` envelope grid.
fn meets_both(problem: &Problem, wheel: &Wheel, n: usize) -> bool {
    Mode::ALL
        .iter()
        .all(|&mode| worst_on_grid(problem, wheel, mode, n) >= required(problem, mode))
}

/// docs/physics.md, longitudinal: with `CLα > 0`, `Cmα < 0` the mode is stable
/// iff `l` exceeds this, whatever the spin.
fn longitudinal_floor(problem: &Problem, wheel: &Wheel, delta: f64) -> f64 {
    let a = &problem.system.aero;
    let mass = problem.system.mass(wheel);
    (mass.b_pitch / mass.m)
        * (1.0 + delta * delta).sqrt()
        * ((a.cl_alpha + a.cd) * delta * delta + 2.0 * a.cd)
        / (-a.reference_length * a.cm_alpha * delta * (delta * delta + 2.0))
}

/// docs/physics.md, lateral: with `−CYβ > CD`, `Cnβ > 0` the mode is stable iff
/// `l` exceeds this.
fn lateral_bound(problem: &Problem, wheel: &Wheel, delta: f64) -> f64 {
    let a = &problem.system.aero;
    let mass = problem.system.mass(wheel);
    let weight = problem.system.load.weight;
    (1.0 + delta * delta).sqrt() * (-a.cy_beta) * (mass.c_yaw / mass.m)
        / (a.reference_length * a.cn_beta * delta
            - a.cy_beta * mass.h * mass.h / (mass.a_roll * weight))
}

fn wheel(problem: &Problem, fraction: f64, radius: f64, spin: f64) -> Wheel {
    Wheel {
        shape: problem.wheel.shape,
        fraction,
        radius,
        spin,
    }
}

/// The corners of the allowed `(w, r)` at rest: the longitudinal floor is
/// affine in `w` and in `r²` (through `B' = (1 − w) m ky² + kp w m r²`),
/// so its extremes over the allowed wheels are among these.
fn corner_wheels(problem: &Problem) -> Vec<Wheel> {
    let b = &problem.wheel;
    [b.weight_fraction.lo, b.weight_fraction.hi]
        .into_iter()
        .flat_map(|w| [b.radius.lo, b.radius.hi].map(|r| wheel(problem, w, r, 0.0)))
        .collect()
}

/// The longitudinal verdict from the closed form: infeasible, with the
/// solver's best wheel the one of least floor and its shortest cables the
/// closed form's.
fn assert_longitudinal_floor_diagnosed(problem: &Problem, diagnosis: &Diagnosis) {
    assert_eq!(diagnosis.mode, Mode::Longitudinal, "{diagnosis:?}");
    let d = &problem.envelope.drag_to_weight;
    let least_floor = |delta: f64| {
        corner_wheels(problem)
            .iter()
            .map(|w| longitudinal_floor(problem, w, delta))
            .fold(f64::INFINITY, f64::min)
    };
    for &(delta, cable) in &diagnosis.shortest_cables() {
        let expected = longitudinal_floor(problem, &diagnosis.best_wheel, delta);
        assert!(
            (cable - expected).abs() <= 1e-6 * expected,
            "shortest cable {cable} vs closed form {expected} at D/W {delta}"
        );
        assert!(
            (expected - least_floor(delta)).abs() <= 1e-9 * expected,
            "the best wheel {:?} has floor {expected}, but an allowed wheel has {}",
            diagnosis.best_wheel,
            least_floor(delta)
        );
    }
    assert_eq!(
        diagnosis
            .shortest_cables()
            .iter()
            .map(|c| c.0)
            .collect::<Vec<_>>(),
        // Each end of the D/W range once: a single D/W is one end.
        if d.lo == d.hi {
            vec![d.lo]
        } else {
            vec![d.lo, d.hi]
        }
    );
    assert!(diagnosis.best_value < diagnosis.requirement.value);
    assert!(diagnosis.best_value.is_finite());
}

/// Every front point meets both requirements on a dense envelope grid and
/// keeps within its bounds.
fn assert_front_certified(problem: &Problem, points: &[FrontPoint]) {
    assert!(!points.is_empty());
    let b = &problem.wheel;
    for p in points {
        let w = &p.wheel;
        assert!(
            (b.weight_fraction.lo..=b.weight_fraction.hi).contains(&w.fraction)
                && (b.radius.lo..=b.radius.hi).contains(&w.radius)
                && w.tip_speed() <= b.max_tip_speed * (1.0 + 1e-9),
            "{w:?} outside {b:?}"
        );
        assert!(p.spin_energy.is_finite() && p.spin_energy >= 0.0);
        for mode in Mode::ALL {
            let worst = worst_on_grid(problem, w, mode, 41);
            assert!(
                worst >= required(problem, mode) - 1e-9,
                "{} margin {worst} below {} for {w:?}",
                mode.name(),
                required(problem, mode)
            );
        }
    }
}

/// The least spin at which `wheel` (spin ignored) meets both requirements
/// on an `n × n` grid: a scan up to the tip-speed limit, then bisection.
fn least_spin(problem: &Problem, fraction: f64, radius: f64, n: usize) -> Option<f64> {
    let max_spin = problem.wheel.max_tip_speed / radius;
    let ok = |spin: f64| meets_both(problem, &wheel(problem, fraction, radius, spin), n);
    let scan: Vec<f64> = linspace(0.0, max_spin, 201).collect();
    let first = scan.iter().position(|&spin| ok(spin))?;
    if first == 0 {
        return Some(0.0);
    }
    let (mut lo, mut hi) = (scan[first - 1], scan[first]);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if ok(mid) { hi = mid } else { lo = mid }
    }
    Some(hi)
}

/// Brute force: the least spin energy at weight fraction `w` over a grid of
/// radii, each at its least spin.
fn least_energy(problem: &Problem, fraction: f64, radii: usize, n: usize) -> Option<f64> {
    let r = &problem.wheel.radius;
    linspace(r.lo, r.hi, radii)
        .filter_map(|radius| {
            least_spin(problem, fraction, radius, n).map(|spin| {
                problem
                    .system
                    .mass(&wheel(problem, fraction, radius, spin))
                    .spin_energy()
            })
        })
        .min_by(f64::total_cmp)
}

/// Brute force: whether weight fraction `w` has a wheel meeting both
/// requirements among a grid of radii and spins (the tip-speed limit included).
fn some_wheel_meets(problem: &Problem, fraction: f64, n: usize) -> bool {
    let b = &problem.wheel;
    linspace(b.radius.lo, b.radius.hi, 9).any(|radius| {
        linspace(0.0, b.max_tip_speed / radius, 81)
            .any(|spin| meets_both(problem, &wheel(problem, fraction, radius, spin), n))
    })
}

#[test]
fn a_tiny_drag_to_weight_puts_the_longitudinal_floor_beyond_every_cable() {
    let problem = problem(&[(
        "drag_to_weight = [0.03, 0.10]",
        "drag_to_weight = [1e-4, 1e-4]",
    )]);
    // At D/W 1e-4 the floor is (B'/m)·2CD/(2 c̄ |Cmα| δ) ≈ 12 000 ft.
    for w in corner_wheels(&problem) {
        assert!(longitudinal_floor(&problem, &w, 1e-4) > 12_000.0);
    }
    let solution = solve(&problem, 5);
    let Status::Infeasible(diagnosis) = &solution.status else {
        panic!(
            "a 60–150 ft cable is below the floor: {:?}",
            solution.status
        );
    };
    assert!(solution.points.is_empty());
    assert_longitudinal_floor_diagnosed(&problem, diagnosis);
}

#[test]
fn a_drag_to_weight_of_one_is_solved_with_the_lightest_wheel_brute_force_finds() {
    let problem = problem(&[
        (
            "drag_to_weight = [0.03, 0.10]",
            "drag_to_weight = [1.0, 1.0]",
        ),
        ("cable_length = [60.0, 150.0]", "cable_length = [5.0, 10.0]"),
    ]);
    // The closed forms: the longitudinal floor is below the cables for
    // every allowed wheel, the box alone is laterally unstable on them.
    for w in corner_wheels(&problem) {
        assert!(longitudinal_floor(&problem, &w, 1.0) < 5.0);
    }
    assert!(lateral_bound(&problem, &Wheel::none(), 1.0) > 10.0);

    let solution = solve(&problem, 5);
    assert_eq!(solution.status, Status::Optimal);
    assert_front_certified(&problem, &solution.points);

    // The lightest feasible fraction by bisection over brute-force wheels.
    let b = problem.wheel.weight_fraction;
    assert!(!some_wheel_meets(&problem, b.lo, 41));
    assert!(some_wheel_meets(&problem, b.hi, 41));
    let (mut lo, mut hi) = (b.lo, b.hi);
    while hi - lo > 1e-7 {
        let mid = 0.5 * (lo + hi);
        if some_wheel_meets(&problem, mid, 41) {
            hi = mid
        } else {
            lo = mid
        }
    }
    let lightest = solution.points[0].wheel.fraction;
    assert!(
        lightest <= hi * (1.0 + 1e-6) && lightest >= lo * (1.0 - 1e-3),
        "solver's lightest fraction {lightest}, brute force in [{lo}, {hi}]"
    );

    // Each point's energy is the least brute force finds at its weight.
    for p in &solution.points {
        let brute = least_energy(&problem, p.wheel.fraction, 41, 41).expect("feasible");
        assert!(
            p.spin_energy <= brute * (1.0 + 1e-6) && p.spin_energy >= brute * (1.0 - 1e-3),
            "E {} at w {}, brute force {brute}",
            p.spin_energy,
            p.wheel.fraction
        );
    }
}

#[test]
fn cables_from_1_to_10_000_are_held_to_the_longitudinal_floor() {
    let problem = problem(&[("cable_length = [60.0, 150.0]", "cable_length = [1.0, 1e4]")]);
    for w in corner_wheels(&problem) {
        for delta in [0.03, 0.1] {
            assert!(longitudinal_floor(&problem, &w, delta) > 1.0);
        }
    }
    let solution = solve(&problem, 5);
    let Status::Infeasible(diagnosis) = &solution.status else {
        panic!("a 1 ft cable is below the floor: {:?}", solution.status);
    };
    assert_longitudinal_floor_diagnosed(&problem, diagnosis);
    assert!(diagnosis.worst.value < 0.0);
    assert!((1.0..=1e4).contains(&diagnosis.worst.cable_length));
}

#[test]
fn a_single_cable_of_10_000_needs_no_wheel() {
    let problem = problem(&[("cable_length = [60.0, 150.0]", "cable_length = [1e4, 1e4]")]);
    let lightest = wheel(&problem, problem.wheel.weight_fraction.lo, 1.0, 0.0);
    assert!(meets_both(&problem, &lightest, 41));
    let solution = solve(&problem, 5);
    assert_eq!(solution.status, Status::Optimal);
    assert_one_design_at_rest(&problem, &solution);
}

/// The front of a problem the lightest allowed wheel at rest satisfies:
/// that one design, energy 0.
fn assert_one_design_at_rest(problem: &Problem, solution: &Solution) {
    assert_eq!(solution.points.len(), 1, "{:?}", solution.points);
    let p = &solution.points[0];
    assert_eq!(p.wheel.fraction, problem.wheel.weight_fraction.lo);
    assert_eq!(p.wheel.spin, 0.0);
    assert_eq!(p.spin_energy, 0.0);
    assert_eq!(p.angular_momentum, 0.0);
    assert_front_certified(problem, &solution.points);
}

#[test]
fn touching_weight_fraction_bounds_give_the_one_weight_at_its_least_energy() {
    let problem = problem(&[(
        "weight_fraction = [0.002, 0.2]",
        "weight_fraction = [0.05, 0.05]",
    )]);
    // A witness: the `check` test's design passes on a dense grid.
    assert!(meets_both(&problem, &wheel(&problem, 0.05, 3.0, 100.0), 41));
    let solution = solve(&problem, 5);
    assert_eq!(solution.status, Status::Optimal);
    assert_eq!(solution.points.len(), 1);
    assert_eq!(solution.points[0].wheel.fraction, 0.05);
    assert_front_certified(&problem, &solution.points);
    let brute = least_energy(&problem, 0.05, 41, 21).expect("the witness is feasible");
    let e = solution.points[0].spin_energy;
    assert!(
        e <= brute * (1.0 + 1e-6) && e >= brute * (1.0 - 1e-3),
        "E {e}, brute force {brute}"
    );
}

#[test]
fn touching_bounds_on_fraction_and_radius_leave_only_the_spin_to_choose() {
    let problem = problem(&[
        (
            "weight_fraction = [0.002, 0.2]",
            "weight_fraction = [0.05, 0.05]",
        ),
        ("radius = [0.3, 3.5]", "radius = [3.0, 3.0]"),
    ]);
    let solution = solve(&problem, 5);
    assert_eq!(solution.status, Status::Optimal);
    assert_eq!(solution.points.len(), 1);
    let p = &solution.points[0];
    assert_eq!((p.wheel.fraction, p.wheel.radius), (0.05, 3.0));
    assert_front_certified(&problem, &solution.points);
    let brute = least_spin(&problem, 0.05, 3.0, 41).expect("the check test's wheel is feasible");
    assert!(
        (p.wheel.spin - brute).abs() <= 1e-3 * brute,
        "spin {}, brute force {brute}",
        p.wheel.spin
    );
}

#[test]
fn touching_weight_fraction_bounds_below_the_lightest_feasible_are_diagnosed() {
    let problem = problem(&[(
        "weight_fraction = [0.002, 0.2]",
        "weight_fraction = [0.01, 0.01]",
    )]);
    assert!(!some_wheel_meets(&problem, 0.01, 21));
    let solution = solve(&problem, 5);
    let Status::Infeasible(diagnosis) = &solution.status else {
        panic!("no wheel of 1 % meets the margin: {:?}", solution.status);
    };
    assert_eq!(diagnosis.mode, Mode::Lateral);
    assert_eq!(diagnosis.best_wheel.fraction, 0.01);
    assert!(diagnosis.best_value < 0.01 && diagnosis.best_value.is_finite());
    // The best margin is reached by the wheel it names.
    let worst = worst_on_grid(&problem, &diagnosis.best_wheel, Mode::Lateral, 41);
    assert!(diagnosis.best_value <= worst + 1e-12);
}

#[test]
fn a_longitudinal_mode_stable_only_on_short_cables_is_not_called_stable_at_any_length() {
    // CLα + CD = 0 removes the heave damping Zw: The floor no longer
    // applies, and the mode is stable only on short cables.
    let problem = problem(&[("cl_alpha = 0.5", "cl_alpha = -0.8")]);
    let solution = solve(&problem, 3);
    let Status::Infeasible(diagnosis) = &solution.status else {
        panic!("60–150 ft is unstable: {:?}", solution.status);
    };
    assert_eq!(diagnosis.mode, Mode::Longitudinal);
    // Brute force, for the wheel the diagnosis names: stable at 1 ft,
    // unstable on every cable flown.
    let mass = problem.system.mass(&diagnosis.best_wheel);
    for delta in [0.03, 0.1] {
        let flight = problem.system.flight(delta);
        let at = |l: f64| eta(&model::longitudinal_quartic(&mass, &flight, l));
        assert!(at(1.0) > 0.0);
        assert!(linspace(60.0, 150.0, 91).all(|l| at(l) < 0.0));
    }
    let message = report::diagnosis_message(&problem, diagnosis);
    assert!(
        !message.contains("any length"),
        "the cables flown are unstable, yet: {message}"
    );
}

#[test]
fn a_lateral_requirement_of_exactly_zero_is_plain_stability() {
    // Any design meeting η ≥ 0.01 meets η ≥ 0, and the example has one.
    let problem = problem(&[(
        "lateral = { hurwitz = 0.01 }",
        "lateral = { hurwitz = 0.0 }",
    )]);
    assert!(meets_both(&problem, &wheel(&problem, 0.05, 3.0, 100.0), 41));
    let solution = solve(&problem, 5);
    let Status::Optimal = solution.status else {
        panic!(
            "the example with a lateral requirement of 0 is feasible, but: {:?}",
            solution.status
        );
    };
    assert_front_certified(&problem, &solution.points);
    let stricter = solve(&self::problem(&[]), 5);
    assert!(solution.points[0].wheel_weight <= stricter.points[0].wheel_weight);
}

#[test]
fn a_lateral_requirement_of_zero_on_cables_the_box_alone_survives_needs_no_wheel() {
    let problem = problem(&[
        (
            "lateral = { hurwitz = 0.01 }",
            "lateral = { hurwitz = 0.0 }",
        ),
        (
            "cable_length = [60.0, 150.0]",
            "cable_length = [3000.0, 10000.0]",
        ),
    ]);
    let lightest = wheel(&problem, problem.wheel.weight_fraction.lo, 0.3, 0.0);
    assert!(meets_both(&problem, &lightest, 41));
    let solution = solve(&problem, 5);
    assert_eq!(solution.status, Status::Optimal);
    assert_one_design_at_rest(&problem, &solution);
}

#[test]
fn a_longitudinal_requirement_of_zero_holds_on_the_boundary_not_below_it() {
    // The example's own requirement: the lightest design's longitudinal
    // margin may sit at 0 but never measurably below.
    let problem = problem(&[]);
    assert_eq!(required(&problem, Mode::Longitudinal), 0.0);
    let solution = solve(&problem, 5);
    assert_eq!(solution.status, Status::Optimal);
    for p in &solution.points {
        assert!(p.longitudinal.eta.value >= 0.0);
        assert!(worst_on_grid(&problem, &p.wheel, Mode::Longitudinal, 61) >= -1e-12);
    }
}

#[test]
fn when_the_box_alone_meets_the_margins_the_front_is_one_design_at_rest() {
    let text = edited(&[(
        "cable_length = [60.0, 150.0]",
        "cable_length = [3000.0, 10000.0]",
    )]);
    let problem = Problem::from_toml_str(&text).unwrap();
    // The closed form: above 3000 ft the box alone is laterally and
    // longitudinally stable at both ends of the D/W range …
    for delta in [0.03, 0.1] {
        assert!(lateral_bound(&problem, &Wheel::none(), delta) < 3000.0);
        assert!(longitudinal_floor(&problem, &Wheel::none(), delta) < 3000.0);
    }
    // … and, on a dense grid, with the lightest wheel at rest it meets the
    // required margins too.
    let lightest = wheel(&problem, problem.wheel.weight_fraction.lo, 0.3, 0.0);
    assert!(meets_both(&problem, &lightest, 41));
    let solution = solve(&problem, 30);
    assert_one_design_at_rest(&problem, &solution);

    let dir = scratch("no-wheel");
    let path = dir.join("problem.toml");
    std::fs::write(&path, &text).unwrap();
    let out_dir = dir.join("out");
    let out = run(&[
        "solve",
        path.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}");
    assert!(
        stdout.to_lowercase().contains("no spin is needed"),
        "solve should say plainly that no spin is needed:\n{stdout}"
    );
    assert!(stdout.contains("1 Pareto point"), "{stdout}");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("front.json")).unwrap())
            .unwrap();
    let points = doc["points"].as_array().unwrap();
    assert_eq!(points.len(), 1);
    assert_eq!(points[0]["spin_energy"], 0.0);
    assert_eq!(points[0]["spin_rate"], 0.0);
    assert_eq!(
        points[0]["wheel_fraction"].as_f64(),
        Some(problem.wheel.weight_fraction.lo)
    );
}

#[test]
fn the_longest_cables_allowed_get_the_verdict_of_the_closed_forms() {
    // Up to the longest cable a file may give, 10⁵ box lengths (2·10⁶ ft):
    // nonsense physically, and no different from 10⁴ ft for the closed forms.
    let problem = problem(&[(
        "cable_length = [60.0, 150.0]",
        "cable_length = [3000.0, 2e6]",
    )]);
    for delta in [0.03, 0.1] {
        assert!(lateral_bound(&problem, &Wheel::none(), delta) < 3000.0);
        assert!(longitudinal_floor(&problem, &Wheel::none(), delta) < 3000.0);
    }
    let lightest = wheel(&problem, problem.wheel.weight_fraction.lo, 0.3, 0.0);
    let mass = problem.system.mass(&lightest);
    for delta in linspace(0.03, 0.1, 15) {
        let flight = problem.system.flight(delta);
        for log_l in linspace(3000f64.log10(), 2e6f64.log10(), 200) {
            let l = 10f64.powf(log_l);
            for mode in Mode::ALL {
                let margin = eta(&model::quartic(mode, &mass, &flight, l));
                assert!(
                    margin >= required(&problem, mode),
                    "{mode:?} at {l}: {margin}"
                );
            }
        }
    }
    let solution = solve(&problem, 5);
    assert_eq!(
        solution.status,
        Status::Optimal,
        "the lightest wheel at rest passes everywhere"
    );
    assert_one_design_at_rest(&problem, &solution);
}

#[test]
fn the_longest_cable_a_file_may_give_is_refused_or_reported_without_nan() {
    let dir = scratch("huge-cable");
    let path = dir.join("problem.toml");
    std::fs::write(
        &path,
        edited(&[(
            "cable_length = [60.0, 150.0]",
            "cable_length = [1e308, 1e308]",
        )]),
    )
    .unwrap();
    let out_dir = dir.join("out");
    let out = run(&[
        "solve",
        path.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    match out.status.code() {
        // Refused as physically impossible, naming the key and the range.
        Some(2) => assert!(text.contains("envelope.cable_length"), "{text}"),
        Some(0 | 1) => {
            let json = std::fs::read_to_string(out_dir.join("front.json")).unwrap();
            assert!(!text.contains("NaN") && !json.contains("NaN"), "{text}");
            assert!(!json.contains("null"), "a number lost to NaN: {json}");
        }
        other => panic!("exit {other:?}: {text}"),
    }
}

#[test]
fn extreme_envelopes_never_print_nan() {
    let dir = scratch("nan");
    for (k, edits) in [
        vec![(
            "drag_to_weight = [0.03, 0.10]",
            "drag_to_weight = [1e-4, 1e-4]",
        )],
        vec![(
            "drag_to_weight = [0.03, 0.10]",
            "drag_to_weight = [1.0, 1.0]",
        )],
        vec![("cable_length = [60.0, 150.0]", "cable_length = [1.0, 1e4]")],
        vec![(
            "weight_fraction = [0.002, 0.2]",
            "weight_fraction = [0.0, 0.0]",
        )],
    ]
    .into_iter()
    .enumerate()
    {
        let path = dir.join(format!("problem-{k}.toml"));
        std::fs::write(&path, edited(&edits)).unwrap();
        let out_dir = dir.join(format!("out-{k}"));
        let path = path.to_str().unwrap();
        for args in [
            vec![
                "solve",
                path,
                "--out",
                out_dir.to_str().unwrap(),
                "--points",
                "4",
            ],
            vec![
                "curves",
                path,
                "--points",
                "5",
                "--out",
                out_dir.to_str().unwrap(),
            ],
        ] {
            let out = run(&args);
            let text = format!(
                "{}{}",
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            );
            assert!(
                matches!(out.status.code(), Some(0 | 1)),
                "{edits:?} {args:?}: {text}"
            );
            assert!(
                !text.contains("NaN") && !text.contains("panicked"),
                "{edits:?} {args:?}: {text}"
            );
        }
        for file in ["front.json", "front.csv", "curves.csv"] {
            let written = std::fs::read_to_string(out_dir.join(file)).unwrap();
            assert!(!written.contains("NaN"), "{edits:?} {file}: {written}");
        }
    }
}

#[test]
fn the_envelope_worst_case_of_a_partly_infinite_or_undefined_function_lies_inside_the_envelope() {
    // With a lateral requirement of 0 the upper end of every spin interval
    // is +∞, so the solver asks for the minimum of a function that is +∞
    // everywhere; a NaN point returned by the refinement there once read
    // as −∞ and made feasible problems infeasible.
    let problem = problem(&[]);
    let env = problem.envelope;
    // The finite cases are ±l: the search lands within one cell of the
    // default grid (9 ft) of the infimum.
    let cell = (env.cable_length.hi - env.cable_length.lo) / 10.0;
    let inf = f64::INFINITY;
    type Case = (
        &'static str,
        (f64, f64),
        Box<dyn Fn(f64, f64) -> f64 + Sync>,
    );
    let cases: Vec<Case> = vec![
        ("+∞ everywhere", (inf, inf), Box::new(|_, _| f64::INFINITY)),
        (
            "+∞ on long cables",
            (60.0, 60.0 + cell),
            Box::new(|_, l| if l > 100.0 { f64::INFINITY } else { l }),
        ),
        (
            "+∞ on short cables",
            (100.0, 100.0 + cell),
            Box::new(|_, l| if l < 100.0 { f64::INFINITY } else { l }),
        ),
        (
            // An undefined margin may count as the worst: never as safe.
            "NaN on long cables",
            (-inf, -100.0 + cell),
            Box::new(|_, l| if l > 100.0 { f64::NAN } else { -l }),
        ),
        (
            "−∞ on the longest cable",
            (-inf, -inf),
            Box::new(|_, l| if l >= 150.0 { f64::NEG_INFINITY } else { l }),
        ),
    ];
    for (name, (lo, hi), f) in &cases {
        for found in [
            optimizer::envelope::minimize(&env, Default::default(), f),
            optimizer::envelope::minimize_dense(&env, Default::default(), f),
        ] {
            let p = found.point;
            assert!(
                (env.drag_to_weight.lo..=env.drag_to_weight.hi).contains(&p.drag_to_weight)
                    && (env.cable_length.lo..=env.cable_length.hi).contains(&p.cable_length),
                "{name}: {p:?} is outside the envelope"
            );
            assert!(
                (*lo..=*hi).contains(&p.value),
                "{name}: {p:?}, expected a value in [{lo}, {hi}]"
            );
        }
    }
}
