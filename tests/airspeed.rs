//! Airspeed envelopes: a front solved from an airspeed range is the front
//! of the equivalent D/W range, and every report gives the airspeed `U0`
//! beside D/W.

use model::Mode;
use optimizer::problem::Problem;
use optimizer::{SolveSettings, Status, solve};
use serde_json::Value;

mod common;
use common::{EXAMPLE, root, run, scratch, stderr, stdout};

fn example_text() -> String {
    std::fs::read_to_string(root().join(EXAMPLE)).unwrap()
}

/// D/W at `knots` for the example box, from D = ½ρU²·S·CD written out
/// here, with 1 kt = 1852 m/h and 1 ft = 0.3048 m.
fn drag_to_weight_at(knots: f64) -> f64 {
    let u = knots * 1852.0 / 3600.0 / 0.3048;
    0.002377 * u * u * 64.0 * 0.8 / (2.0 * 10_000.0)
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

#[test]
fn a_front_from_airspeeds_equals_the_front_from_their_drag_to_weight() {
    let text = example_text();
    let from_speeds = Problem::from_toml_str(
        &text.replace("drag_to_weight = [0.03, 0.10]", "airspeed = [45, 70]"),
    )
    .unwrap();
    let (lo, hi) = (drag_to_weight_at(45.0), drag_to_weight_at(70.0));
    let from_ratios = Problem::from_toml_str(&text.replace(
        "drag_to_weight = [0.03, 0.10]",
        &format!("drag_to_weight = [{lo:?}, {hi:?}]"),
    ))
    .unwrap();
    let solved = |p: &Problem| solve(p, &SolveSettings::for_problem(p), &|_, _| {}).unwrap();
    let (a, b) = (solved(&from_speeds), solved(&from_ratios));
    assert_eq!(a.status, Status::Optimal);
    assert_eq!(a.points.len(), b.points.len());
    for (p, q) in a.points.iter().zip(&b.points) {
        for (x, y, what) in [
            (p.wheel_weight, q.wheel_weight, "W1"),
            (p.spin_energy, q.spin_energy, "E"),
            (p.wheel.radius, q.wheel.radius, "r"),
            (p.wheel.spin, q.wheel.spin, "ω1"),
            (p.lateral.eta.value, q.lateral.eta.value, "η"),
            (
                p.lateral.eta.drag_to_weight,
                q.lateral.eta.drag_to_weight,
                "D/W of the worst η",
            ),
        ] {
            assert!(relative(x, y) <= 1e-9, "{what}: {x} vs {y}");
        }
        assert_eq!(p.active, q.active);
        for mode in Mode::ALL {
            assert_eq!(p.mode(mode).checks.len(), q.mode(mode).checks.len());
        }
    }
}

#[test]
fn reports_give_the_airspeed_beside_drag_to_weight() {
    let dir = scratch("reports");
    let path = dir.join("speeds.toml");
    std::fs::write(
        &path,
        example_text().replace("drag_to_weight = [0.03, 0.10]", "airspeed = [45, 70]"),
    )
    .unwrap();
    let problem = path.to_str().unwrap();
    let out_dir = dir.join("out");
    let out = run(&[
        "solve",
        problem,
        "--out",
        out_dir.to_str().unwrap(),
        "--points",
        "4",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stdout(&out).contains("U0 [kt]"));
    let doc: Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("front.json")).unwrap())
            .unwrap();
    assert_eq!(
        doc["input"]["envelope"]["airspeed"],
        serde_json::json!([45.0, 70.0])
    );
    assert_eq!(doc["units_of"]["airspeed"], "kt");
    // Every worst case's airspeed is its D/W's, by the formula above.
    let knots_of = |delta: f64| {
        let (mut lo, mut hi) = (0.0, 1000.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if drag_to_weight_at(mid) < delta {
                lo = mid
            } else {
                hi = mid
            }
        }
        0.5 * (lo + hi)
    };
    for point in doc["points"].as_array().unwrap() {
        for mode in ["lateral", "longitudinal"] {
            for record in [
                &point[mode],
                &point[mode]["damping"],
                &point[mode]["half_time"],
            ] {
                let delta = record["drag_to_weight"].as_f64().unwrap();
                let speed = record["airspeed"].as_f64().unwrap();
                assert!(
                    relative(speed, knots_of(delta)) <= 1e-9,
                    "{speed} kt at D/W {delta}"
                );
                assert!((45.0 - 1e-9..=70.0 + 1e-9).contains(&speed));
            }
        }
    }
    let csv = std::fs::read_to_string(out_dir.join("front.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.contains(",lateral_airspeed,longitudinal_airspeed,"));
    assert!(header.contains("lateral_damping_drag_to_weight,lateral_damping_airspeed,"));

    // curves, check and modes say it too.
    let curves = run(&[
        "curves",
        problem,
        "--points",
        "3",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    let text = stdout(&curves);
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let column = reader
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == "airspeed")
        .unwrap();
    let speeds: Vec<f64> = reader
        .records()
        .map(|r| r.unwrap()[column].parse().unwrap())
        .collect();
    assert!(
        relative(speeds[0], 45.0) <= 1e-12 && relative(speeds[2], 70.0) <= 1e-12,
        "{speeds:?}"
    );
    let check = run(&[
        "check",
        problem,
        "--wheel-fraction",
        "0.1",
        "--radius",
        "3.5",
        "--spin",
        "30",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert!(
        stdout(&check).contains("(airspeed U0 45–70 kt)"),
        "{}",
        stdout(&check)
    );
    let by_speed = run(&[
        "modes",
        EXAMPLE,
        "--airspeed",
        "60",
        "--cable",
        "100",
        "--json",
    ]);
    let by_ratio = run(&[
        "modes",
        EXAMPLE,
        "--drag-to-weight",
        &format!("{:?}", drag_to_weight_at(60.0)),
        "--cable",
        "100",
        "--json",
    ]);
    let (a, b): (Value, Value) = (
        serde_json::from_slice(&by_speed.stdout).unwrap(),
        serde_json::from_slice(&by_ratio.stdout).unwrap(),
    );
    assert!(relative(a["flight"]["airspeed"].as_f64().unwrap(), 60.0) <= 1e-12);
    for (p, q) in a["polynomials"]
        .as_array()
        .unwrap()
        .iter()
        .zip(b["polynomials"].as_array().unwrap())
    {
        for (x, y) in p["coefficients"]
            .as_array()
            .unwrap()
            .iter()
            .zip(q["coefficients"].as_array().unwrap())
        {
            assert!(relative(x.as_f64().unwrap(), y.as_f64().unwrap()) <= 1e-12);
        }
    }
}
