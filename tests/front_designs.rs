//! Designs taken from a front: `check --from` with full precision and its
//! refusal of a front from another problem, `select`'s rules, and the
//! sensitivities it reports (`dE/dW1`, the radius multiplier) against an
//! oracle written here from the quartic alone.

use std::path::{Path, PathBuf};

use model::{Mode, Wheel};
use optimizer::problem::Problem;
use serde_json::Value;
use stability::quartic_eta;

mod common;
use common::{EXAMPLE, root, run, scratch, stderr, stdout};

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Solves the example into a fresh folder and returns its front.json path.
fn solved_front(name: &str) -> PathBuf {
    let dir = scratch(name);
    let out = run(&["solve", EXAMPLE, "--out", dir.to_str().unwrap(), "--quiet"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    dir.join("front.json")
}

fn number(value: &Value) -> f64 {
    value.as_f64().expect("a number")
}

#[test]
fn every_front_point_passes_check_from_with_its_exact_numbers() {
    let front = solved_front("every-point");
    let doc = json(&front);
    let points = doc["points"].as_array().unwrap();
    assert_eq!(points.len(), 30);
    for (k, point) in points.iter().enumerate() {
        let n = (k + 1).to_string();
        let out = run(&[
            "check",
            EXAMPLE,
            "--from",
            front.to_str().unwrap(),
            "--point",
            &n,
            "--json",
            "--out",
            front.parent().unwrap().join("check").to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(0), "point {n}: {}", stderr(&out));
        let checked: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(checked["pass"], true, "point {n}");
        // To the last bit, not the table's four digits.
        for (from, to) in [
            ("wheel_fraction", "wheel_fraction"),
            ("radius", "radius"),
            ("spin_rate", "spin_rate"),
        ] {
            assert_eq!(
                number(&checked["wheel"][to]).to_bits(),
                number(&point[from]).to_bits(),
                "point {n} {from}"
            );
        }
    }
}

#[test]
fn the_tables_rounded_numbers_are_not_the_design() {
    // The report: the 523.5 lbf point typed from the table.
    let out = run(&[
        "check",
        EXAMPLE,
        "--wheel-fraction",
        "0.05235",
        "--radius",
        "3.5",
        "--spin",
        "43.55",
        "--out",
        scratch("rounded").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stdout(&out));
}

#[test]
fn check_from_refuses_a_front_of_another_problem_and_a_point_out_of_range() {
    let front = solved_front("refuse");
    let dir = front.parent().unwrap().to_owned();
    let from = front.to_str().unwrap();
    let text = std::fs::read_to_string(root().join(EXAMPLE)).unwrap();
    let other = dir.join("other.toml");
    std::fs::write(&other, text.replace("weight = 10000.0", "weight = 10001.0")).unwrap();
    let commented = dir.join("commented.toml");
    std::fs::write(&commented, format!("# a note\n{text}")).unwrap();
    let check = |problem: &str, point: &str| {
        run(&[
            "check",
            problem,
            "--from",
            from,
            "--point",
            point,
            "--out",
            dir.join("pages").to_str().unwrap(),
        ])
    };
    let refused = check(other.to_str().unwrap(), "1");
    assert_eq!(refused.status.code(), Some(2));
    assert!(
        stderr(&refused).contains("was solved from another problem: its problem_sha256"),
        "{}",
        stderr(&refused)
    );
    assert!(stdout(&refused).is_empty());
    // Only a comment differs: the same problem, said in a note.
    let same = check(commented.to_str().unwrap(), "1");
    assert_eq!(same.status.code(), Some(0), "{}", stderr(&same));
    assert!(stderr(&same).contains("states the same problem"));
    for point in ["0", "31", "-1"] {
        let out = check(EXAMPLE, point);
        assert_eq!(out.status.code(), Some(2), "{point}");
        assert!(
            stderr(&out).contains(&format!(
                "--point: {point} is out of range; expected an integer in [1, 30]"
            )),
            "{}",
            stderr(&out)
        );
    }
    // A front.json that does not say where it came from.
    let mut doc = json(&front);
    doc.as_object_mut().unwrap().remove("problem_sha256");
    let old = dir.join("old.json");
    std::fs::write(&old, serde_json::to_vec(&doc).unwrap()).unwrap();
    let out = run(&[
        "check",
        EXAMPLE,
        "--from",
        old.to_str().unwrap(),
        "--point",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("has no problem_sha256"),
        "{}",
        stderr(&out)
    );
}

/// The least spin at which a wheel meets the example's lateral η ≥ 0.01
/// on a grid of the envelope that holds its corners, where this box's
/// worst case lies; by bisection on the quartic.
fn least_energy(problem: &Problem, fraction: f64, radius: f64) -> f64 {
    let wheel = |spin| Wheel {
        shape: problem.wheel.shape,
        fraction,
        radius,
        spin,
    };
    let env = &problem.envelope;
    let worst = |spin: f64| {
        let mass = problem.system.mass(&wheel(spin));
        let mut worst = f64::INFINITY;
        for i in 0..=6 {
            let delta = env.drag_to_weight.lo
                + (env.drag_to_weight.hi - env.drag_to_weight.lo) * i as f64 / 6.0;
            let flight = problem.system.flight(delta);
            for j in 0..=6 {
                let l = env.cable_length.lo
                    + (env.cable_length.hi - env.cable_length.lo) * j as f64 / 6.0;
                worst = worst.min(quartic_eta(&model::quartic(
                    Mode::Lateral,
                    &mass,
                    &flight,
                    l,
                )));
            }
        }
        worst
    };
    // η rises with spin up to a peak, then falls: the first spin of a
    // fine scan that meets it brackets the least one with the spin before.
    let top = problem.wheel.max_tip_speed / radius;
    let steps = 2000;
    let first = (1..=steps)
        .find(|&k| worst(top * k as f64 / steps as f64) >= 0.01)
        .expect("a spin below the tip-speed limit meets the requirement");
    let (mut lo, mut hi) = (
        top * (first - 1) as f64 / steps as f64,
        top * first as f64 / steps as f64,
    );
    while hi - lo > 1e-14 * hi {
        let mid = 0.5 * (lo + hi);
        if worst(mid) >= 0.01 {
            hi = mid
        } else {
            lo = mid
        }
    }
    0.5 * problem.system.mass(&wheel(0.0)).c1 * hi * hi
}

#[test]
fn select_picks_by_each_rule_and_its_sensitivities_match_an_oracle() {
    let front = solved_front("select");
    let from = front.to_str().unwrap();
    let doc = json(&front);
    let points = doc["points"].as_array().unwrap();
    let weights: Vec<f64> = points.iter().map(|p| number(&p["wheel_weight"])).collect();
    let energies: Vec<f64> = points.iter().map(|p| number(&p["spin_energy"])).collect();
    let select = |rule: &[&str]| {
        let mut args = vec!["select", EXAMPLE, "--from", from, "--json"];
        args.extend(rule);
        let out = run(&args);
        (out.status.code(), out)
    };
    let picked = |rule: &[&str]| {
        let (code, out) = select(rule);
        assert_eq!(code, Some(0), "{rule:?}: {}", stderr(&out));
        let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
        doc
    };

    let lightest = picked(&["--lightest"]);
    let min = (0..weights.len())
        .min_by(|&a, &b| weights[a].total_cmp(&weights[b]))
        .unwrap();
    assert_eq!(lightest["point"], min + 1);

    let near = picked(&["--wheel-weight", "1000"]);
    let nearest = (0..weights.len())
        .min_by(|&a, &b| {
            (weights[a] - 1000.0)
                .abs()
                .total_cmp(&(weights[b] - 1000.0).abs())
        })
        .unwrap();
    assert_eq!(near["point"], nearest + 1);

    let budget = 100_000.0;
    let within = picked(&["--energy", "100000"]);
    let expected = (0..weights.len())
        .filter(|&k| energies[k] <= budget)
        .min_by(|&a, &b| weights[a].total_cmp(&weights[b]))
        .unwrap();
    assert_eq!(within["point"], expected + 1);
    let (code, out) = select(&["--energy", "100"]);
    assert_eq!(code, Some(1), "no point stores so little");
    assert!(stdout(&out).contains("the least energy on the front is"));

    // The documented knee: farthest from the chord in scaled log coordinates.
    let (x, y): (Vec<f64>, Vec<f64>) = weights
        .iter()
        .zip(&energies)
        .map(|(w, e)| (w.ln(), e.ln()))
        .unzip();
    let n = x.len() - 1;
    let off = |k: usize| ((x[k] - x[0]) / (x[n] - x[0]) - (y[k] - y[0]) / (y[n] - y[0])).abs();
    let knee = (0..=n).max_by(|&a, &b| off(a).total_cmp(&off(b))).unwrap();
    let picked_knee = picked(&["--knee"]);
    assert_eq!(picked_knee["point"], knee + 1);
    assert!(knee > 0 && knee < n, "the example's front bends inside");

    // dE/dW1 and the radius multiplier at the knee, from the oracle. Both
    // energies are good to about 1e-10 relative; a difference over a step
    // of 1e-4 makes that 1e-6 of the derivative (measured: 1e-9).
    let problem = Problem::from_file(&root().join(EXAMPLE)).unwrap();
    let w = number(&points[knee]["wheel_fraction"]);
    let r = number(&points[knee]["radius"]);
    assert_eq!(
        r, problem.wheel.radius.hi,
        "the knee sits on the radius limit"
    );
    let h = 1e-4;
    let weight = problem.system.load.weight;
    let slope = (least_energy(&problem, w * (1.0 + h), r)
        - least_energy(&problem, w * (1.0 - h), r))
        / (2.0 * h * w * weight);
    let reported = number(&picked_knee["de_dw1"]["value"]);
    assert!(
        (reported - slope).abs() <= 1e-6 * slope.abs(),
        "dE/dW1 {reported} vs oracle {slope}"
    );
    assert_eq!(picked_knee["de_dw1"]["difference"], "central");
    let multiplier = -(least_energy(&problem, w, r * (1.0 + h))
        - least_energy(&problem, w, r * (1.0 - h)))
        / (2.0 * h * r);
    let reported = number(&picked_knee["multipliers"]["max_radius"]["value"]);
    assert!(
        (reported - multiplier).abs() <= 1e-6 * multiplier.abs(),
        "max_radius multiplier {reported} vs oracle {multiplier}"
    );
    assert!(multiplier > 0.0, "a larger radius needs less energy");
    // The slack of the tip speed, which the knee does not touch.
    let tip = number(&points[knee]["tip_speed"]);
    assert!((number(&picked_knee["slack"]["max_tip_speed"]) - (600.0 - tip)).abs() <= 1e-9);
    assert_eq!(
        picked_knee["slack"].get("max_radius"),
        None,
        "an active constraint has no slack"
    );

    // The text names every part of the summary.
    let out = run(&["select", EXAMPLE, "--from", from, "--knee"]);
    let text = stdout(&out);
    for part in [
        "selected point",
        "hurwitz ≥ 0.01: pass, proven",
        "active constraints: lateral_margin, max_radius",
        "max_radius:",
        "slack of the inactive constraints",
        "max_tip_speed:",
        "marginal energy dE/dW1:",
    ] {
        assert!(text.contains(part), "{part} missing:\n{text}");
    }
}

#[test]
fn front_json_gives_each_points_slack_and_slope() {
    let front = solved_front("slack");
    let doc = json(&front);
    let problem = Problem::from_file(&root().join(EXAMPLE)).unwrap();
    let points = doc["points"].as_array().unwrap();
    for (k, p) in points.iter().enumerate() {
        let active: Vec<&str> = p["active"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| a.as_str().unwrap())
            .collect();
        let slack = p["slack"].as_object().unwrap();
        for name in active.iter().filter(|a| !a.ends_with("_margin")) {
            assert!(!slack.contains_key(*name), "point {k}: {name} is active");
        }
        if !active.contains(&"max_tip_speed") {
            let tip = number(&p["tip_speed"]);
            assert!(
                (number(&slack["max_tip_speed"]) - (problem.wheel.max_tip_speed - tip)).abs()
                    <= 1e-9
            );
        }
        if !active.contains(&"max_fraction") {
            let expected = problem.wheel.weight_fraction.hi - number(&p["wheel_fraction"]);
            assert!((number(&slack["max_fraction"]) - expected).abs() <= 1e-15);
        }
        // More wheel, less energy, all along the front.
        assert!(number(&p["de_dw1"]) < 0.0, "point {k}");
    }
}
