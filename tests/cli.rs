//! End-to-end tests of the command line: exit codes, the files `solve`
//! writes (read back as JSON and CSV), infeasible problems, `check`,
//! `curves` and `modes`.

use std::path::{Path, PathBuf};

use model::{Mode, Wheel, WheelShape};
use optimizer::problem::Problem;
use stability::quartic_eta;

mod common;
use common::{EXAMPLE, root, run, scratch, stderr, stdout};

fn example_text() -> String {
    std::fs::read_to_string(root().join(EXAMPLE)).expect("example exists")
}

/// The example with `from` replaced by `to` (which must occur once), written to `dir`.
fn edited_example(dir: &Path, from: &str, to: &str) -> PathBuf {
    let text = example_text();
    assert_eq!(
        text.matches(from).count(),
        1,
        "{from:?} occurs once in the example"
    );
    let path = dir.join("problem.toml");
    std::fs::write(&path, text.replace(from, to)).unwrap();
    path
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn keys(value: &serde_json::Value) -> Vec<String> {
    let mut k: Vec<String> = value.as_object().unwrap().keys().cloned().collect();
    k.sort();
    k
}

fn contains_all(have: &[String], want: &[&str]) -> bool {
    want.iter().all(|w| have.iter().any(|h| h == w))
}

#[test]
fn solve_writes_a_front_that_reads_back_the_same_from_json_and_csv() {
    let dir = scratch("solve");
    let out = run(&["solve", EXAMPLE, "--out", dir.to_str().unwrap(), "--quiet"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));

    let doc = json(&dir.join("front.json"));
    assert!(contains_all(
        &keys(&doc),
        &["problem", "units", "status", "points", "solver"]
    ));
    assert_eq!(doc["status"], "optimal");
    assert_eq!(doc["units"], "imperial");
    let problem = Problem::from_file(&root().join(EXAMPLE)).unwrap();
    assert_eq!(doc["problem"], problem.name.as_str());
    let points = doc["points"].as_array().unwrap();
    assert_eq!(points.len(), problem.front.points);
    for p in points {
        assert!(contains_all(
            &keys(p),
            &[
                "wheel_weight",
                "wheel_fraction",
                "radius",
                "spin_rate",
                "tip_speed",
                "angular_momentum",
                "spin_energy",
                "lateral",
                "longitudinal",
                "active"
            ]
        ));
        for mode in ["lateral", "longitudinal"] {
            assert!(contains_all(
                &keys(&p[mode]),
                &["margin", "drag_to_weight", "cable_length"]
            ));
        }
    }
    assert!(doc["solver"]["margin_evaluations"].as_u64().unwrap() > 0);

    let mut csv = csv::Reader::from_path(dir.join("front.csv")).unwrap();
    let header: Vec<String> = csv.headers().unwrap().iter().map(String::from).collect();
    // The original columns come first, in their original order.
    assert!(header.join(",").starts_with(
        "wheel_weight,wheel_fraction,radius,spin_rate,tip_speed,angular_momentum,spin_energy,\
         lateral_margin,lateral_drag_to_weight,lateral_cable_length,longitudinal_margin,\
         longitudinal_drag_to_weight,longitudinal_cable_length,"
    ));
    assert_eq!(header.last().map(String::as_str), Some("run_id"));
    let rows: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), points.len());
    let run_id = doc["run_id"].as_str().expect("a run id");
    for (row, p) in rows.iter().zip(points) {
        assert_eq!(&row[header.len() - 1], run_id);
        let num = |k: usize| row[k].parse::<f64>().unwrap();
        let same = |a: f64, b: &serde_json::Value| {
            (a - b.as_f64().unwrap()).abs() <= 1e-12 * a.abs().max(1.0)
        };
        assert!(same(num(0), &p["wheel_weight"]));
        assert!(same(num(3), &p["spin_rate"]));
        assert!(same(num(6), &p["spin_energy"]));
        assert!(same(num(7), &p["lateral"]["margin"]));
        assert!(same(num(10), &p["longitudinal"]["margin"]));
        // The file's numbers are consistent with the physics they name.
        let wheel = Wheel {
            shape: problem.wheel.shape,
            fraction: num(1),
            radius: num(2),
            spin: num(3),
        };
        let mass = problem.system.mass(&wheel);
        assert!((mass.spin_energy() - num(6)).abs() <= 1e-9 * num(6));
        assert!((wheel.tip_speed() - num(4)).abs() <= 1e-9 * num(4));
        assert!((mass.h - num(5)).abs() <= 1e-9 * num(5));
        let at = |k: usize| {
            let flight = problem.system.flight(num(k + 1));
            quartic_eta(&model::lateral_quartic(&mass, &flight, num(k + 2)))
        };
        assert!(
            (at(7) - num(7)).abs() <= 1e-12,
            "the certificate's point has the certificate's margin"
        );
    }
    let svg = std::fs::read_to_string(dir.join("front.svg")).unwrap();
    assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"));
    assert!(svg.contains("lbf"));
    assert!(svg.contains(&format!("<metadata data-run-id=\"{run_id}\">")));
    // No temporary left behind.
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(
        sorted,
        ["front.csv", "front.json", "front.svg", "report.html"]
    );
}

#[test]
fn solve_prints_a_table_with_units_unless_quiet() {
    let dir = scratch("table");
    let out = run(&[
        "solve",
        EXAMPLE,
        "--out",
        dir.to_str().unwrap(),
        "--points",
        "5",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(
        text.contains("lbf") && text.contains("ft·lbf") && text.contains("rad/s"),
        "{text}"
    );
    assert_eq!(
        json(&dir.join("front.json"))["points"]
            .as_array()
            .unwrap()
            .len(),
        5
    );
    let quiet = run(&[
        "solve",
        EXAMPLE,
        "--out",
        dir.to_str().unwrap(),
        "--points",
        "5",
        "--quiet",
    ]);
    assert_eq!(quiet.status.code(), Some(0));
    assert!(stdout(&quiet).trim().is_empty());
}

/// The longitudinal closed form, the test's own oracle.
fn longitudinal_floor(problem: &Problem, wheel: &Wheel, delta: f64) -> f64 {
    let a = &problem.system.aero;
    let mass = problem.system.mass(wheel);
    (mass.b_pitch / mass.m)
        * (1.0 + delta * delta).sqrt()
        * ((a.cl_alpha + a.cd) * delta * delta + 2.0 * a.cd)
        / (-a.reference_length * a.cm_alpha * delta * (delta * delta + 2.0))
}

#[test]
fn cables_below_the_longitudinal_floor_are_diagnosed_with_the_shortest_stable_cable() {
    let dir = scratch("floor");
    let problem_path = edited_example(
        &dir,
        "cable_length = [60.0, 150.0]",
        "cable_length = [10.0, 40.0]",
    );
    let out_dir = dir.join("out");
    let out = run(&[
        "solve",
        problem_path.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stdout(&out).contains("longitudinal"), "{}", stdout(&out));

    let doc = json(&out_dir.join("front.json"));
    assert_eq!(doc["status"], "infeasible");
    assert!(doc["points"].as_array().unwrap().is_empty());
    let diagnosis = &doc["diagnosis"];
    assert_eq!(diagnosis["mode"], "longitudinal");
    assert!(diagnosis["best_margin"].as_f64().unwrap() < 0.0);
    let problem = Problem::from_file(&problem_path).unwrap();
    let wheel = &diagnosis["best_wheel"];
    let best = Wheel {
        shape: problem.wheel.shape,
        fraction: wheel["wheel_fraction"].as_f64().unwrap(),
        radius: wheel["radius"].as_f64().unwrap(),
        spin: 0.0,
    };
    let shortest = diagnosis["shortest_cable"].as_array().unwrap();
    assert_eq!(shortest.len(), 2);
    for entry in shortest {
        let delta = entry["drag_to_weight"].as_f64().unwrap();
        let cable = entry["cable_length"].as_f64().unwrap();
        let expected = longitudinal_floor(&problem, &best, delta);
        assert!(
            (cable - expected).abs() <= 1e-9 * expected,
            "{cable} vs {expected} at D/W {delta}"
        );
        // Above the shortest cable flown: that is why no wheel helps.
        assert!(cable > 10.0);
    }
    // No allowed wheel lowers the floor below the range: every corner of
    // the wheel bounds still needs a longer cable than 10 ft at D/W 0.03.
    let b = &problem.wheel;
    for w in [b.weight_fraction.lo, b.weight_fraction.hi] {
        for r in [b.radius.lo, b.radius.hi] {
            let wheel = Wheel {
                shape: b.shape,
                fraction: w,
                radius: r,
                spin: 0.0,
            };
            assert!(
                longitudinal_floor(&problem, &wheel, problem.envelope.drag_to_weight.lo) > 40.0
            );
        }
    }
}

/// Brute-force best lateral worst-case margin over a grid of allowed
/// wheels, each mode's worst case taken on an envelope grid.
fn brute_force_best_lateral(problem: &Problem) -> f64 {
    let b = &problem.wheel;
    let mut best = f64::NEG_INFINITY;
    for i in 0..=4 {
        let w =
            b.weight_fraction.lo + (b.weight_fraction.hi - b.weight_fraction.lo) * i as f64 / 4.0;
        for j in 0..=6 {
            let r = b.radius.lo + (b.radius.hi - b.radius.lo) * j as f64 / 6.0;
            for k in 0..=40 {
                let spin = b.max_tip_speed / r * k as f64 / 40.0;
                let wheel = Wheel {
                    shape: b.shape,
                    fraction: w,
                    radius: r,
                    spin,
                };
                let worst = worst_on_grid(problem, &wheel, Mode::Lateral, 10);
                best = best.max(worst);
            }
        }
    }
    best
}

#[test]
fn a_lateral_margin_no_allowed_wheel_reaches_is_diagnosed_with_the_best_margin() {
    let dir = scratch("lateral");
    let path = edited_example(
        &dir,
        "weight_fraction = [0.002, 0.2]",
        "weight_fraction = [0.002, 0.01]",
    );
    let problem = Problem::from_file(&path).unwrap();
    let reachable = brute_force_best_lateral(&problem);
    assert!(
        reachable < 0.01,
        "the test needs an unreachable margin, brute force reaches {reachable}"
    );

    let out_dir = dir.join("out");
    let out = run(&[
        "solve",
        path.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let doc = json(&out_dir.join("front.json"));
    assert_eq!(doc["status"], "infeasible");
    let diagnosis = &doc["diagnosis"];
    assert_eq!(diagnosis["mode"], "lateral");
    let best = diagnosis["best_margin"].as_f64().unwrap();
    // The solver's best is at least the brute force's and still short.
    assert!(
        best >= reachable - 1e-9 && best < 0.01,
        "best {best}, brute force {reachable}"
    );
    assert!(stdout(&out).contains("lateral"));
}

/// A small SI load (found by the random-problems test) whose lateral mode
/// needs a heavy wheel and whose pitch mode cannot carry one: the wheel's
/// inertia adds to `B'`.
const MODES_IN_CONFLICT: &str = r#"
name = "modes in conflict"
units = "si"
[load]
length = 1.610583984925992
width = 0.48729712249083085
height = 1.0994178854153511
weight = 2224.1108
[aero]
reference_area = 0.2678715859889273
reference_length = 1.971778723959991
cd = 0.18362905409604377
cl_alpha = -1.0
cm_alpha = -0.6945502026297614
cy_beta = -0.024164737797539804
cn_beta = -0.00272320114558384
air_density = 0.6125
[envelope]
drag_to_weight = [0.0064104470802838496, 0.015335539127356414]
cable_length = [1.0, 2.2450861141058063]
[wheel]
shape = "ring"
radius = [0.0009853930370575066, 0.09853930370575065]
weight_fraction = [0.0, 0.5]
max_tip_speed = 9.144000000000002
[stability]
lateral = { hurwitz = 0.0 }
longitudinal = { hurwitz = 0.0 }
"#;

/// The worst η of `mode` from its quartic over an `(n + 1) × (n + 1)` grid
/// of the envelope.
fn worst_on_grid(problem: &Problem, wheel: &Wheel, mode: Mode, n: usize) -> f64 {
    let env = &problem.envelope;
    let mass = problem.system.mass(wheel);
    let mut worst = f64::INFINITY;
    for a in 0..=n {
        let delta = env.drag_to_weight.lo
            + (env.drag_to_weight.hi - env.drag_to_weight.lo) * a as f64 / n as f64;
        let flight = problem.system.flight(delta);
        for c in 0..=n {
            let l = env.cable_length.lo
                + (env.cable_length.hi - env.cable_length.lo) * c as f64 / n as f64;
            worst = worst.min(quartic_eta(&model::quartic(mode, &mass, &flight, l)));
        }
    }
    worst
}

#[test]
fn requirements_that_conflict_across_the_modes_are_diagnosed_as_a_conflict() {
    let problem = Problem::from_toml_str(MODES_IN_CONFLICT).unwrap();

    // Brute force over a grid of wheels: some reach a stable lateral mode,
    // none of those with a stable pitch mode does.
    let b = &problem.wheel;
    let (mut best_any, mut best_within) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for i in 0..=20 {
        let fraction =
            b.weight_fraction.lo + (b.weight_fraction.hi - b.weight_fraction.lo) * i as f64 / 20.0;
        for j in 0..=10 {
            let radius = b.radius.lo + (b.radius.hi - b.radius.lo) * j as f64 / 10.0;
            let at_rest = Wheel {
                shape: b.shape,
                fraction,
                radius,
                spin: 0.0,
            };
            let pitch_stable = worst_on_grid(&problem, &at_rest, Mode::Longitudinal, 10) > 0.0;
            for k in 0..=40 {
                let wheel = Wheel {
                    spin: b.max_tip_speed / radius * k as f64 / 40.0,
                    ..at_rest
                };
                let lateral = worst_on_grid(&problem, &wheel, Mode::Lateral, 10);
                best_any = best_any.max(lateral);
                if pitch_stable {
                    best_within = best_within.max(lateral);
                }
            }
        }
    }
    assert!(
        best_any > 0.0 && best_within < 0.0,
        "the test needs modes in conflict: best lateral η {best_any}, {best_within} with a \
         stable pitch mode"
    );

    let (out, doc) = solve_text(&scratch("conflict"), MODES_IN_CONFLICT);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let diagnosis = &doc["diagnosis"];
    assert_eq!(diagnosis["mode"], "lateral");
    assert!(
        diagnosis["best_margin"].as_f64().unwrap() < 0.0,
        "{diagnosis}"
    );
    let conflict = &diagnosis["conflict"];
    assert_eq!(conflict["mode"], "longitudinal", "{diagnosis}");
    // The wheel it names fails the pitch mode where it says, and the best
    // wheel named beside it does not fail it on the grid.
    let wheel_of = |record: &serde_json::Value| Wheel {
        shape: b.shape,
        fraction: record["wheel_fraction"].as_f64().unwrap(),
        radius: record["radius"].as_f64().unwrap(),
        spin: record["spin_rate"].as_f64().unwrap(),
    };
    let conflicting = wheel_of(&conflict["wheel"]);
    let mass = problem.system.mass(&conflicting);
    let flight = problem
        .system
        .flight(conflict["drag_to_weight"].as_f64().unwrap());
    let l = conflict["cable_length"].as_f64().unwrap();
    assert!(quartic_eta(&model::longitudinal_quartic(&mass, &flight, l)) < 0.0);
    assert!(worst_on_grid(&problem, &conflicting, Mode::Lateral, 10) > 0.0);
    let best = wheel_of(&diagnosis["best_wheel"]);
    assert!(worst_on_grid(&problem, &best, Mode::Longitudinal, 10) > 0.0);
    let message = stdout(&out);
    assert!(
        message.contains("conflict") && message.contains("longitudinal"),
        "{message}"
    );
}

/// Solves `text` into `dir/out`, quietly; the process's output and
/// `front.json`.
fn solve_text(dir: &Path, text: &str) -> (std::process::Output, serde_json::Value) {
    let path = dir.join("problem.toml");
    std::fs::write(&path, text).unwrap();
    let out_dir = dir.join("out");
    let out = run(&[
        "solve",
        path.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "--quiet",
    ]);
    let doc = json(&out_dir.join("front.json"));
    (out, doc)
}

/// [`MODES_IN_CONFLICT`] with a tip speed of 30 m/s and the lateral
/// requirements `lateral`.
fn conflict_case_at_30_m_s(lateral: &str) -> String {
    MODES_IN_CONFLICT
        .replace("max_tip_speed = 9.144000000000002", "max_tip_speed = 30.0")
        .replace(
            "lateral = { hurwitz = 0.0 }",
            &format!("lateral = {{ {lateral} }}"),
        )
}

#[test]
fn a_lateral_requirement_no_wheel_meets_is_named_before_any_conflict() {
    // The conflicting case, with a lateral η that only wheels failing the
    // pitch mode reach and a damping ratio that no wheel reaches at all.
    let text = conflict_case_at_30_m_s("hurwitz = 0.001, damping = 0.003");
    let (out, doc) = solve_text(&scratch("unreachable-first"), &text);
    assert_eq!(out.status.code(), Some(1));
    let diagnosis = &doc["diagnosis"];
    assert_eq!(diagnosis["kind"], "damping", "{diagnosis}");
    assert!(diagnosis["best_margin"].as_f64().unwrap() < 0.003);
    assert!(diagnosis.get("conflict").is_none(), "{diagnosis}");
}

#[test]
fn a_band_of_feasible_fractions_narrower_than_the_scan_is_found() {
    // The conflicting case with a faster tip and a small lateral η: only
    // fractions near 0.19–0.195 meet both modes, a band narrower than
    // the fraction scan's step of 1/32.
    let text = conflict_case_at_30_m_s("hurwitz = 0.001");
    let (out, doc) = solve_text(&scratch("band"), &text);
    assert_eq!(out.status.code(), Some(0), "{}", doc["diagnosis"]);
    let lightest = doc["points"][0]["wheel_fraction"].as_f64().unwrap();
    // The same problem on the band alone, where the scan cannot miss it.
    let narrowed = text.replace(
        "weight_fraction = [0.0, 0.5]",
        "weight_fraction = [0.19, 0.196]",
    );
    let (out, alone) = solve_text(&scratch("band-alone"), &narrowed);
    assert_eq!(out.status.code(), Some(0));
    let expected = alone["points"][0]["wheel_fraction"].as_f64().unwrap();
    assert!(
        (lightest - expected).abs() <= 1e-6 * expected,
        "lightest {lightest}, on the band alone {expected}"
    );
}

#[test]
fn a_conflict_names_the_longitudinal_requirement_that_binds() {
    let si = std::fs::read_to_string(root().join("problems/container-si.toml")).unwrap();
    let with = |longitudinal: &str| {
        si.replace(
            "lateral = { hurwitz = 0.01 }",
            "lateral = { hurwitz = 0.0285 }",
        )
        .replace(
            "longitudinal = { hurwitz = 0.0 }",
            &format!("longitudinal = {{ {longitudinal} }}"),
        )
    };
    // With the decay rate alone the lateral requirement is met: that one
    // is not what conflicts.
    let (out, doc) = solve_text(&scratch("binds-alone"), &with("decay_rate = 5.5e-6"));
    assert_eq!(
        (out.status.code(), &doc["status"]),
        (Some(0), &serde_json::json!("optimal"))
    );
    let (out, doc) = solve_text(
        &scratch("binds"),
        &with("decay_rate = 5.5e-6, damping = 7.2e-6"),
    );
    assert_eq!(out.status.code(), Some(1));
    let conflict = &doc["diagnosis"]["conflict"];
    assert_eq!(conflict["kind"], "damping", "{conflict}");
    assert!(conflict["margin"].as_f64().unwrap() < 7.2e-6, "{conflict}");
}

#[test]
fn longitudinal_requirements_met_alone_but_not_together_are_a_conflict() {
    let si = std::fs::read_to_string(root().join("problems/container-si.toml")).unwrap();
    let with = |longitudinal: &str| {
        si.replace(
            "longitudinal = { hurwitz = 0.0 }",
            &format!("longitudinal = {{ {longitudinal} }}"),
        )
    };
    // Each alone is met: a heavy wheel gives the pitch mode its η, a
    // light one its damping ratio.
    for alone in ["hurwitz = 4.5e-5", "damping = 6.4e-6"] {
        let (out, doc) = solve_text(&scratch("lon-alone"), &with(alone));
        assert_eq!(out.status.code(), Some(0), "{alone}: {}", doc["diagnosis"]);
    }
    let (out, doc) = solve_text(
        &scratch("lon-pair"),
        &with("hurwitz = 4.5e-5, damping = 6.4e-6"),
    );
    assert_eq!(out.status.code(), Some(1));
    let diagnosis = &doc["diagnosis"];
    assert_eq!(diagnosis["mode"], "longitudinal", "{diagnosis}");
    let required = diagnosis["required"].as_f64().unwrap();
    assert!(
        diagnosis["best_margin"].as_f64().unwrap() < required,
        "{diagnosis}"
    );
    let conflict = &diagnosis["conflict"];
    assert_eq!(conflict["mode"], "longitudinal", "{diagnosis}");
    assert_ne!(conflict["kind"], diagnosis["kind"], "{diagnosis}");
    assert!(conflict["margin"].as_f64().unwrap() < conflict["required"].as_f64().unwrap());
}

#[test]
fn a_failed_solve_leaves_an_earlier_result_untouched() {
    let dir = scratch("keep");
    let out_dir = dir.join("out");
    let ok = run(&[
        "solve",
        EXAMPLE,
        "--out",
        out_dir.to_str().unwrap(),
        "--quiet",
        "--points",
        "4",
    ]);
    assert_eq!(ok.status.code(), Some(0));
    let before: Vec<Vec<u8>> = ["front.json", "front.csv", "front.svg"]
        .iter()
        .map(|f| std::fs::read(out_dir.join(f)).unwrap())
        .collect();
    let bad = edited_example(&dir, "weight = 10000.0", "weight = -1.0");
    let failed = run(&[
        "solve",
        bad.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(failed.status.code(), Some(2));
    assert!(
        stderr(&failed).contains("load.weight"),
        "{}",
        stderr(&failed)
    );
    let after: Vec<Vec<u8>> = ["front.json", "front.csv", "front.svg"]
        .iter()
        .map(|f| std::fs::read(out_dir.join(f)).unwrap())
        .collect();
    assert_eq!(before, after);
}

#[test]
fn bad_input_exits_2_names_the_key_and_writes_nothing() {
    let dir = scratch("bad");
    let cases = [
        (
            "cable_length = [60.0, 150.0]",
            "cable_length = [150.0, 60.0]",
            "envelope.cable_length",
        ),
        ("cd = 0.8", "cd = \"high\"", "aero.cd"),
        ("radius = [0.3, 3.5]", "radius = [0.3, 9.0]", "wheel.radius"),
        ("cd = 0.8", "cd = = 0.8", "line"),
    ];
    for (from, to, named) in cases {
        let path = edited_example(&dir, from, to);
        let out_dir = dir.join("never");
        for args in [
            vec![
                "solve",
                path.to_str().unwrap(),
                "--out",
                out_dir.to_str().unwrap(),
            ],
            vec![
                "curves",
                path.to_str().unwrap(),
                "--out",
                out_dir.to_str().unwrap(),
            ],
            vec![
                "check",
                path.to_str().unwrap(),
                "--fraction",
                "0.05",
                "--radius",
                "3",
                "--spin",
                "60",
                "--out",
                out_dir.to_str().unwrap(),
            ],
        ] {
            let out = run(&args);
            assert_eq!(out.status.code(), Some(2), "{args:?}");
            assert!(stderr(&out).contains(named), "{args:?}: {}", stderr(&out));
            assert!(!stderr(&out).contains("panicked"));
            assert!(!out_dir.exists(), "nothing written for {args:?}");
        }
    }
    let flag = run(&[
        "check",
        EXAMPLE,
        "--fraction",
        "1.5",
        "--radius",
        "3",
        "--spin",
        "60",
    ]);
    assert_eq!(flag.status.code(), Some(2));
    // The old spelling is an alias; the message names the flag's name.
    assert!(stderr(&flag).contains("--wheel-fraction: 1.5 is out of range"));
}

#[test]
fn check_passes_a_good_design_and_fails_one_that_spins_too_fast() {
    let problem = Problem::from_file(&root().join(EXAMPLE)).unwrap();
    let design = |spin: f64| Wheel {
        shape: WheelShape::Disk,
        fraction: 0.05,
        radius: 3.0,
        spin,
    };
    // The oracle: η rises with spin, peaks and falls (docs/physics.md).
    assert!(worst_on_grid(&problem, &design(100.0), Mode::Lateral, 40) >= 0.01);
    assert!(worst_on_grid(&problem, &design(400.0), Mode::Lateral, 40) < 0.01);
    assert!(worst_on_grid(&problem, &design(10.0), Mode::Lateral, 40) < 0.01);

    let dir = scratch("check");
    let out = dir.to_str().unwrap();
    let good = run(&[
        "check",
        EXAMPLE,
        "--fraction",
        "0.05",
        "--radius",
        "3",
        "--spin",
        "100",
        "--json",
        "--out",
        out,
    ]);
    assert_eq!(good.status.code(), Some(0), "{}", stderr(&good));
    let doc: serde_json::Value = serde_json::from_slice(&good.stdout).unwrap();
    assert_eq!(doc["pass"], true);
    let margin = doc["lateral"]["margin"].as_f64().unwrap();
    assert!(margin <= worst_on_grid(&problem, &design(100.0), Mode::Lateral, 40) + 1e-12);

    let fast = run(&[
        "check",
        EXAMPLE,
        "--fraction",
        "0.05",
        "--radius",
        "3",
        "--spin",
        "400",
        "--json",
        "--out",
        out,
    ]);
    assert_eq!(fast.status.code(), Some(1));
    let doc: serde_json::Value = serde_json::from_slice(&fast.stdout).unwrap();
    assert_eq!(doc["pass"], false);
    assert_eq!(doc["lateral"]["pass"], false);
    assert_eq!(doc["longitudinal"]["pass"], true);

    let text = run(&[
        "check",
        EXAMPLE,
        "--fraction",
        "0.05",
        "--radius",
        "3",
        "--spin",
        "400",
        "--out",
        out,
    ]);
    assert!(stdout(&text).contains("FAIL"));
    // The failing design's page says so, with its margins and figures.
    let page = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(page.contains("The design FAILS"));
    assert_eq!(page.matches("<svg class=\"heat\"").count(), 2);
}

#[test]
fn curves_prints_the_shortest_stable_cables_and_writes_csv_and_svg() {
    let dir = scratch("curves");
    let out = run(&[
        "curves",
        EXAMPLE,
        "--points",
        "8",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(!text.contains("NaN"));
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(
        &header[..3],
        [
            "drag_to_weight",
            "lateral_cable_min",
            "longitudinal_cable_min"
        ]
    );
    let problem = Problem::from_file(&root().join(EXAMPLE)).unwrap();
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 8);
    for row in &rows {
        let delta: f64 = row[0].parse().unwrap();
        let lon: f64 = row[2].parse().unwrap();
        let expected = longitudinal_floor(&problem, &Wheel::none(), delta);
        assert!((lon - expected).abs() <= 1e-6 * expected);
    }
    assert_eq!(
        std::fs::read_to_string(dir.join("curves.csv")).unwrap(),
        text
    );
    assert!(
        std::fs::read_to_string(dir.join("curves.svg"))
            .unwrap()
            .contains("D/W")
    );
}

#[test]
fn modes_prints_both_quartics_roots_and_margins() {
    let out = run(&[
        "modes",
        EXAMPLE,
        "--drag-to-weight",
        "0.05",
        "--cable",
        "100",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("lateral") && text.contains("longitudinal") && text.contains("period"));
    // Without a wheel, 100 ft is below the lateral bound at D/W 0.05 (≈ 194 ft):
    assert!(text.contains("UNSTABLE"));
    let wheel = run(&[
        "modes",
        EXAMPLE,
        "--drag-to-weight",
        "0.05",
        "--cable",
        "100",
        "--fraction",
        "0.05",
        "--radius",
        "3",
        "--spin",
        "60",
    ]);
    assert!(!stdout(&wheel).contains("UNSTABLE"), "{}", stdout(&wheel));
}

/// The lines of the root tables `modes` prints, sorted.
fn root_lines(text: &str) -> Vec<String> {
    let mut lines: Vec<String> = text
        .lines()
        .map(str::trim)
        .filter(|line| line.starts_with(['+', '-']) && line.contains('i'))
        .map(str::to_owned)
        .collect();
    lines.sort();
    lines
}

#[test]
fn modes_with_a_spin_axis_prints_the_roots_of_the_coupled_motion() {
    let modes = |extra: &[&str]| {
        let mut args = vec![
            "modes",
            EXAMPLE,
            "--drag-to-weight",
            "0.1",
            "--cable",
            "150",
            "--fraction",
            "0.1",
            "--radius",
            "3.5",
            "--spin",
            "30",
        ];
        args.extend(extra);
        let out = run(&args);
        assert_eq!(out.status.code(), Some(0), "{extra:?}: {}", stderr(&out));
        stdout(&out)
    };
    let quartics = modes(&[]);
    assert!(!quartics.contains("coupled"));
    // Along the pitch axis the coupled roots are those of Eqs. (3) and (4).
    let pitch = modes(&["--axis", "0,1,0"]);
    assert!(pitch.contains("coupled motion") && !pitch.contains("quartic"));
    assert_eq!(root_lines(&pitch).len(), 8);
    assert_eq!(root_lines(&pitch), root_lines(&quartics));
    // The same tilted axis, as angles and as a vector (cos 20°, sin 20°).
    let tilted = modes(&["--tilt-to-yaw", "20"]);
    assert!(tilted.contains("tilt to yaw 20.0000°"), "{tilted}");
    assert_eq!(root_lines(&tilted).len(), 8);
    assert_ne!(root_lines(&tilted), root_lines(&pitch));
    let as_vector = modes(&["--axis", "0,0.9396926207859084,0.3420201433256687"]);
    assert_eq!(root_lines(&as_vector), root_lines(&tilted));
    let negative = modes(&["--axis", "-0.5,0.8660254037844386,0"]);
    assert!(negative.contains("tilt to roll -30.0000°"), "{negative}");
}

#[test]
fn modes_refuses_an_axis_without_direction_and_names_the_flag() {
    let cases: [(&[&str], &str); 9] = [
        (&["--axis", "0,0,0"], "--axis"),
        // Beyond ±90° as in the problem file's tilt ranges.
        (&["--tilt-to-yaw", "91"], "--tilt-to-yaw"),
        (&["--tilt-to-roll", "-90.5"], "--tilt-to-roll"),
        (&["--axis", "1,2"], "--axis"),
        (&["--axis", "1,nan,0"], "--axis"),
        (&["--tilt-to-yaw", "nan"], "--tilt-to-yaw"),
        (&["--tilt-to-roll", "inf"], "--tilt-to-roll"),
        (&["--axis", "1,0,0", "--tilt-to-yaw", "3"], "--axis"),
        // About x the disk lies across the 8 ft width and height.
        (&["--axis", "1,0,0", "--radius", "4.5"], "--radius"),
    ];
    for (extra, named) in cases {
        let mut args = vec![
            "modes",
            EXAMPLE,
            "--drag-to-weight",
            "0.05",
            "--cable",
            "100",
            "--fraction",
            "0.1",
            "--spin",
            "30",
        ];
        if !extra.contains(&"--radius") {
            args.extend(["--radius", "3.5"]);
        }
        args.extend(extra);
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2), "{extra:?}");
        assert!(stderr(&out).contains(named), "{extra:?}: {}", stderr(&out));
        assert!(!stderr(&out).contains("panicked"), "{extra:?}");
        assert!(stdout(&out).is_empty(), "{extra:?}");
    }
    // A 4.5 ft disk does not fit across the 8 ft height about the pitch
    // axis, but tilted 30° toward yaw it reaches only 4.5·cos 30° = 3.9 ft
    // up and down.
    let fits = |extra: &[&str]| {
        let mut args = vec![
            "modes",
            EXAMPLE,
            "--drag-to-weight",
            "0.05",
            "--cable",
            "100",
            "--fraction",
            "0.1",
            "--radius",
            "4.5",
            "--spin",
            "30",
        ];
        args.extend(extra);
        run(&args).status.code()
    };
    assert_eq!(fits(&[]), Some(2));
    assert_eq!(fits(&["--tilt-to-yaw", "30"]), Some(0));
}
