//! `solve` on problems with `[drive]`: every reported design checked
//! against every constraint, recomputed here from the numbers in
//! `front.json` and the problem file; the stress-limited rim against its
//! closed form; infeasible drives (exit 1, the limits named) and bad
//! `[drive]` sections (exit 2, the key named, nothing written).

use std::path::{Path, PathBuf};

use model::{Mode, Wheel, WheelShape};
use optimizer::drive::Supply;
use optimizer::problem::Problem;
use optimizer::requirement::{Kind, ModeRequirements};
use serde_json::Value;
use stability::quartic_eta;

mod common;
use common::{root, run, scratch, stderr, stdout};

const DRIVE_EXAMPLE: &str = "problems/container-drive.toml";

/// The drive example with each `(from, to)` replaced once, written to `dir`.
fn edited(dir: &Path, edits: &[(&str, &str)]) -> PathBuf {
    let mut text = std::fs::read_to_string(root().join(DRIVE_EXAMPLE)).unwrap();
    for (from, to) in edits {
        assert_eq!(text.matches(from).count(), 1, "{from:?} occurs once");
        text = text.replace(from, to);
    }
    let path = dir.join("problem.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// Runs `solve` on `problem` into `dir`; the exit code and front.json (if written).
fn solve(problem: &Path, dir: &Path) -> (Option<i32>, String, Option<Value>) {
    let out = run(&[
        "solve",
        problem.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    let json = std::fs::read_to_string(dir.join("front.json"))
        .ok()
        .map(|text| serde_json::from_str(&text).unwrap());
    (out.status.code(), stdout(&out) + &stderr(&out), json)
}

fn number(value: &Value, key: &str) -> f64 {
    value[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is a number in {value}"))
}

/// `|a/b − 1| ≤ 1e-12`: a value recomputed from the file's own numbers.
fn same(a: f64, b: f64, what: &str) {
    assert!(
        (a / b - 1.0).abs() <= 1e-12,
        "{what}: {a} recomputed, {b} reported"
    );
}

/// The worst lateral and longitudinal η on a 41 × 41 envelope grid.
fn worst_margins(problem: &Problem, wheel: &Wheel) -> (f64, f64) {
    let mass = problem.system.mass(wheel);
    let (d, l) = (
        problem.envelope.drag_to_weight,
        problem.envelope.cable_length,
    );
    let n = 41;
    let mut worst = (f64::INFINITY, f64::INFINITY);
    for i in 0..n {
        let flight = problem
            .system
            .flight(d.lo + (d.hi - d.lo) * i as f64 / (n - 1) as f64);
        for j in 0..n {
            let cable = l.lo + (l.hi - l.lo) * j as f64 / (n - 1) as f64;
            let eta = |mode| quartic_eta(&model::quartic(mode, &mass, &flight, cable));
            worst.0 = worst.0.min(eta(Mode::Lateral));
            worst.1 = worst.1.min(eta(Mode::Longitudinal));
        }
    }
    worst
}

fn hurwitz(requirements: &ModeRequirements) -> f64 {
    match requirements.list.as_slice() {
        [only] if only.kind == Kind::Hurwitz => only.value,
        other => panic!("the drive examples use one hurwitz margin per mode, not {other:?}"),
    }
}

/// Every point of `doc` against every constraint of `problem`.
fn check_every_constraint(problem: &Problem, doc: &Value) {
    let spec = problem.drive.unwrap();
    let g = problem.system.units.gravity();
    let weight = problem.system.load.weight;
    let disk = problem.wheel.shape == WheelShape::Disk;
    let kp = if disk { 0.5 } else { 1.0 };
    let stress_factor = spec.poisson_ratio.map_or(1.0, |nu| (3.0 + nu) / 8.0);
    let points = doc["points"].as_array().unwrap();
    assert!(!points.is_empty());
    let mut previous: Option<(f64, f64)> = None;
    for p in points {
        let (w, r, omega, tau) = (
            number(p, "wheel_fraction"),
            number(p, "radius"),
            number(p, "spin_rate"),
            number(p, "torque"),
        );
        let m1 = w * weight / g;
        let inertia = kp * m1 * r * r;
        let installed = &p["installed"];
        let rim = number(installed, "rim_weight");
        same(w * weight, rim, "rim weight");
        same(
            tau / spec.motor_torque_density * g,
            number(installed, "motor_weight"),
            "motor",
        );
        let energy = 0.5 * inertia * omega * omega;
        match spec.supply {
            Supply::Storage {
                specific_energy,
                efficiency,
            } => same(
                energy / (specific_energy * efficiency) * g,
                number(installed, "storage_weight"),
                "storage",
            ),
            Supply::Aircraft => assert_eq!(number(installed, "storage_weight"), 0.0),
        }
        let housing = spec.housing_fraction * rim;
        if housing > 0.0 {
            same(housing, number(installed, "housing_weight"), "housing");
        }
        let parts: f64 = [
            "rim_weight",
            "motor_weight",
            "storage_weight",
            "housing_weight",
        ]
        .iter()
        .map(|k| number(installed, k))
        .sum();
        same(parts, number(installed, "total_weight"), "total");
        let spin_up = inertia * omega / tau;
        let power = tau * omega;
        let stress = stress_factor * spec.rim_density * omega * omega * r * r;
        let moment = inertia * omega * spec.max_body_rate;
        let thickness = if disk {
            m1 / (spec.rim_density * std::f64::consts::PI * r * r)
        } else {
            (m1 / (2.0 * std::f64::consts::PI * spec.rim_density * r)).sqrt()
        };
        same(spin_up, number(p, "spin_up_time"), "spin-up time");
        same(power, number(p, "power"), "power");
        same(stress, number(p, "rim_stress"), "rim stress");
        same(moment, number(p, "bearing_moment"), "bearing moment");
        same(thickness, number(p, "thickness"), "thickness");
        same(inertia * omega, number(p, "angular_momentum"), "H");
        same(energy, number(p, "spin_energy"), "E");

        // The limits, as they are.
        let bounds = &problem.wheel;
        assert!(bounds.weight_fraction.lo <= w && w <= bounds.weight_fraction.hi);
        assert!(bounds.radius.lo <= r && r <= bounds.radius.hi);
        assert!(omega * r <= bounds.max_tip_speed, "tip speed {}", omega * r);
        assert!(stress <= spec.rim_allowable_stress, "stress {stress}");
        assert!(spin_up <= spec.max_spin_up_time, "spin-up {spin_up}");
        assert!(power <= spec.motor_max_power, "power {power}");
        if let Some(limit) = spec.max_bearing_moment {
            assert!(moment <= limit, "bearing moment {moment}");
        }
        assert!(
            thickness <= problem.system.load.width,
            "thickness {thickness}"
        );
        let wheel = Wheel {
            shape: bounds.shape,
            fraction: w,
            radius: r,
            spin: omega,
        };
        let (lateral, longitudinal) = worst_margins(problem, &wheel);
        assert!(
            lateral >= hurwitz(&problem.stability.lateral) - 1e-9,
            "lateral η {lateral}"
        );
        assert!(
            longitudinal >= hurwitz(&problem.stability.longitudinal) - 1e-9,
            "longitudinal η {longitudinal}"
        );
        // A front: lighter installed weight only for a longer spin-up.
        let here = (number(installed, "total_weight"), spin_up);
        if let Some((lighter, slower)) = previous {
            assert!(
                here.0 > lighter && here.1 < slower,
                "{here:?} after {previous:?}"
            );
        }
        previous = Some(here);
    }
}

#[test]
fn every_reported_design_meets_every_constraint() {
    let dir = scratch("every-constraint");
    let (code, text, doc) = solve(&root().join(DRIVE_EXAMPLE), &dir);
    assert_eq!(code, Some(0), "{text}");
    let doc = doc.unwrap();
    assert_eq!(doc["status"], "optimal");
    let problem = Problem::from_file(&root().join(DRIVE_EXAMPLE)).unwrap();
    assert_eq!(
        doc["points"].as_array().unwrap().len(),
        problem.front.points
    );
    check_every_constraint(&problem, &doc);
    for key in [
        "total_weight",
        "torque",
        "power",
        "spin_up_time",
        "rim_stress",
        "thickness",
    ] {
        assert!(doc["units_of"][key].is_string(), "units_of.{key}");
    }

    // The CSV holds the same numbers.
    let mut csv = csv::Reader::from_path(dir.join("front.csv")).unwrap();
    let header = csv.headers().unwrap().clone();
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    // The drive's columns follow `units`, where they have always been; the
    // spin axis's, added later, come after them.
    assert_eq!(column("rim_weight"), column("units") + 1);
    assert!(column("axis_x") > column("thickness"));
    assert_eq!(column("run_id"), header.len() - 1);
    for (row, point) in csv.records().zip(doc["points"].as_array().unwrap()) {
        let row = row.unwrap();
        let at = |name: &str| row[column(name)].parse::<f64>().unwrap();
        assert_eq!(
            at("total_weight"),
            number(&point["installed"], "total_weight")
        );
        assert_eq!(at("spin_up_time"), number(point, "spin_up_time"));
        assert_eq!(at("wheel_weight"), number(point, "wheel_weight"));
        assert_eq!(Some(&row[column("run_id")]), doc["run_id"].as_str());
        let active: Vec<&str> = point["active"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| a.as_str().unwrap())
            .collect();
        assert_eq!(&row[column("active")], active.join(";"));
    }
}

#[test]
fn a_ring_powered_from_the_aircraft_with_a_bearing_limit_meets_every_constraint() {
    let dir = scratch("ring-aircraft");
    let path = edited(
        &dir,
        &[
            ("shape = \"disk\"", "shape = \"ring\""),
            ("poisson_ratio = 0.3\n", ""),
            ("supply = \"storage\"", "supply = \"aircraft\""),
            ("storage_specific_energy = 5.8125e6", ""),
            ("drive_efficiency = 0.85 ", "#"),
            (
                "# max_bearing_moment = 2000.0",
                "max_bearing_moment = 2000.0",
            ),
            ("points = 30", "points = 8"),
        ],
    );
    let (code, text, doc) = solve(&path, &dir);
    assert_eq!(code, Some(0), "{text}");
    let doc = doc.unwrap();
    check_every_constraint(&Problem::from_file(&path).unwrap(), &doc);
    let active = doc["points"][0]["active"].to_string();
    assert!(active.contains("max_bearing_moment"), "{active}");
}

/// `ω·r` of a rim held by its stress limit: `σ = k ρ (ω r)²`.
fn stress_limited_rim_speed(edits: &[(&str, &str)], k: f64) {
    let dir = scratch(&format!("stress-{k}"));
    let path = edited(&dir, edits);
    let (code, text, doc) = solve(&path, &dir);
    assert_eq!(code, Some(0), "{text}");
    let doc = doc.unwrap();
    let spec = Problem::from_file(&path).unwrap().drive.unwrap();
    let lightest = &doc["points"][0];
    let active = lightest["active"].to_string();
    assert!(active.contains("rim_stress"), "{active}");
    let speed = number(lightest, "spin_rate") * number(lightest, "radius");
    let closed_form = (spec.rim_allowable_stress / (k * spec.rim_density)).sqrt();
    assert!(
        (speed / closed_form - 1.0).abs() < 1e-8,
        "ω r = {speed}, closed form {closed_form}"
    );
}

#[test]
fn a_stress_limited_disk_reaches_its_closed_form_rim_speed() {
    // ω r = sqrt(8σ/((3+ν)ρ)), below the 600 ft/s tip-speed limit.
    stress_limited_rim_speed(&[("points = 30", "points = 2")], (3.0 + 0.3) / 8.0);
}

#[test]
fn a_stress_limited_ring_reaches_its_closed_form_rim_speed() {
    // ω r = sqrt(σ/ρ).
    stress_limited_rim_speed(
        &[
            ("shape = \"disk\"", "shape = \"ring\""),
            ("poisson_ratio = 0.3\n", ""),
            ("points = 30", "points = 2"),
        ],
        1.0,
    );
}

#[test]
fn a_spin_up_no_motor_within_the_power_limit_meets_is_infeasible_and_named() {
    let dir = scratch("too-fast");
    let path = edited(
        &dir,
        &[("max_spin_up_time = 600.0", "max_spin_up_time = 1.0")],
    );
    let (code, text, doc) = solve(&path, &dir);
    assert_eq!(code, Some(1), "{text}");
    for key in ["drive.max_spin_up_time", "drive.motor_max_power"] {
        assert!(text.contains(key), "{key} named in:\n{text}");
    }
    let doc = doc.unwrap();
    assert_eq!(doc["status"], "infeasible");
    assert_eq!(doc["points"], serde_json::json!([]));
    let keys = doc["diagnosis"]["keys"].to_string();
    assert!(keys.contains("drive.max_spin_up_time") && keys.contains("drive.motor_max_power"));
    assert!(number(&doc["diagnosis"], "factor") > 1.0);
    let csv = std::fs::read_to_string(dir.join("front.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1, "only the header:\n{csv}");
}

#[test]
fn bad_drive_sections_name_the_key_and_write_nothing() {
    let cases: [(&[(&str, &str)], &str); 6] = [
        (
            &[("motor_max_power = 14751.2", "")],
            "drive.motor_max_power: missing",
        ),
        (
            &[("supply = \"storage\"", "supply = \"solar\"")],
            "drive.supply: unknown value",
        ),
        (
            &[("supply = \"storage\"", "supply = \"aircraft\"")],
            "drive.storage_specific_energy: only for supply = \"storage\"",
        ),
        (
            &[("shape = \"disk\"", "shape = \"ring\"")],
            "drive.poisson_ratio: only for wheel.shape = \"disk\"",
        ),
        (
            &[("drive_efficiency = 0.85", "drive_efficiency = 1.5")],
            "drive.drive_efficiency: 1.5 is out of range",
        ),
        (
            &[("max_body_rate = 0.5", "max_body_rate = 0.5\ncolour = 1")],
            "drive.colour: unknown key",
        ),
    ];
    for (k, (edits, message)) in cases.into_iter().enumerate() {
        let dir = scratch(&format!("bad-{k}"));
        let path = edited(&dir, edits);
        let out_dir = dir.join("out");
        let (code, text, doc) = solve(&path, &out_dir);
        assert_eq!(code, Some(2), "{text}");
        assert!(text.contains(message), "{message:?} in:\n{text}");
        assert!(doc.is_none() && !out_dir.exists(), "nothing written");
    }
}

#[test]
fn without_a_drive_the_front_has_no_drive_keys() {
    let dir = scratch("no-drive");
    let (code, text, doc) = solve(&root().join("problems/container-8x8x20.toml"), &dir);
    assert_eq!(code, Some(0), "{text}");
    let doc = doc.unwrap();
    assert!(doc["points"][0].get("installed").is_none());
    assert!(doc["units_of"].get("torque").is_none());
}
