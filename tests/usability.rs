//! What a new user meets: limits enforced by `check`, negative numbers
//! refused with their range, a problem on standard input, one stream for
//! status lines, `--quiet` and `--table`, JSON from every command,
//! spreadsheet-ready CSV, and a front.json that says what produced it.

use std::io::Write as _;
use std::process::Stdio;

use model::{Mode, Wheel};
use optimizer::problem::Problem;
use serde_json::Value;

mod common;
use common::{EXAMPLE, command, root, run, scratch, stderr, stdout};

fn example_text() -> String {
    std::fs::read_to_string(root().join(EXAMPLE)).unwrap()
}

#[test]
fn check_names_every_limit_a_design_breaks_and_exits_1() {
    let dir = scratch("limits");
    let out_dir = dir.to_str().unwrap();
    let check = |w: &str, r: &str, spin: &str| {
        run(&[
            "check",
            EXAMPLE,
            "--wheel-fraction",
            w,
            "--radius",
            r,
            "--spin",
            spin,
            "--json",
            "--out",
            out_dir,
        ])
    };
    // 230 rad/s on 3 ft is a 690 ft/s tip against max_tip_speed = 600.
    let fast = check("0.05", "3", "230");
    assert_eq!(fast.status.code(), Some(1));
    let doc: Value = serde_json::from_slice(&fast.stdout).unwrap();
    assert_eq!(doc["pass"], false);
    let limits = doc["limits"].as_array().unwrap();
    assert_eq!(limits.len(), 1);
    assert_eq!(limits[0]["key"], "wheel.max_tip_speed");
    assert!((limits[0]["value"].as_f64().unwrap() - 690.0).abs() < 1e-9);
    assert_eq!(limits[0]["bound"], 600.0);
    assert_eq!(limits[0]["unit"], "ft/s");
    // The wheel is in the JSON too.
    assert_eq!(doc["wheel"]["wheel_weight"], 500.0);
    // 0.3 and 3.9 ft against 0.2 and 3.5 ft, in words.
    let big = run(&[
        "check",
        EXAMPLE,
        "--fraction",
        "0.3",
        "--radius",
        "3.9",
        "--spin",
        "30",
        "--out",
        out_dir,
    ]);
    assert_eq!(big.status.code(), Some(1));
    let text = stdout(&big);
    assert!(
        text.contains(
            "limit wheel.weight_fraction: wheel fraction W1/W 0.3 is above the allowed 0.2 — FAIL"
        ),
        "{text}"
    );
    assert!(
        text.contains("limit wheel.radius: radius 3.9 ft is above the allowed 3.5 ft — FAIL"),
        "{text}"
    );
    assert!(text.contains("the design FAILS"));
}

#[test]
fn negative_numbers_parse_and_are_refused_with_the_allowed_range() {
    let base = [
        "check",
        EXAMPLE,
        "--wheel-fraction",
        "0.05",
        "--radius",
        "3",
        "--spin",
        "60",
    ];
    let cases: [(&[&str], &str, &str); 9] = [
        (
            &["--spin", "-10"],
            "check",
            "--spin: -10 is out of range; expected a spin rate >= 0 rad/s",
        ),
        (
            &["--radius", "-3"],
            "check",
            "--radius: -3 is out of range; expected a radius > 0 ft",
        ),
        (
            &["--wheel-fraction", "-0.1"],
            "check",
            "--wheel-fraction: -0.1 is out of range; expected a wheel fraction W1/W in [0, 1)",
        ),
        (
            &["--drag-to-weight", "-0.05"],
            "modes",
            "--drag-to-weight: -0.05 is out of range; expected D/W > 0",
        ),
        (
            &["--cable", "-100"],
            "modes",
            "--cable: -100 is out of range; expected a cable length > 0 ft",
        ),
        (
            &["--airspeed", "-60"],
            "modes",
            "--airspeed: -60 is out of range; expected an airspeed > 0 kt",
        ),
        (
            &["--points", "-5"],
            "curves",
            "--points: -5 is out of range; expected an integer in [2, 10000]",
        ),
        (
            &["--points", "-5"],
            "solve",
            "--points: -5 is out of range; expected an integer in [2, 10000]",
        ),
        (
            &["--duration", "-1"],
            "simulate",
            "--duration: -1 is out of range",
        ),
    ];
    for (flag, subcommand, message) in cases {
        let mut args: Vec<&str> = match subcommand {
            "check" => base.to_vec(),
            "modes" | "simulate" => {
                vec![
                    subcommand,
                    EXAMPLE,
                    "--drag-to-weight",
                    "0.05",
                    "--cable",
                    "100",
                ]
            }
            _ => vec![subcommand, EXAMPLE],
        };
        // The flag under test replaces the base's value (an airspeed
        // replaces the D/W).
        let replaced = if flag[0] == "--airspeed" {
            "--drag-to-weight"
        } else {
            flag[0]
        };
        if let Some(k) = args.iter().position(|a| *a == replaced) {
            args.drain(k..k + 2);
        }
        args.extend(flag);
        if subcommand != "modes" {
            args.extend(["--out", "/nonexistent/never-written"]);
        }
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(message), "{args:?}: {}", stderr(&out));
        assert!(!stderr(&out).contains("unexpected argument"), "{args:?}");
    }
}

#[test]
fn solve_reads_the_problem_from_standard_input() {
    let dir = scratch("stdin");
    let feed = |bytes: &[u8], args: &[&str]| {
        let mut child = command(args)
            .current_dir(&dir)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // A writer that stops early (the limit) is not the test's failure.
        let _ = child.stdin.take().unwrap().write_all(bytes);
        child.wait_with_output().unwrap()
    };
    let out = feed(example_text().as_bytes(), &["solve", "-", "--quiet"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    // The default folder for standard input is out/stdin.
    let doc: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/stdin/front.json")).unwrap())
            .unwrap();
    assert_eq!(doc["status"], "optimal");
    assert!(stderr(&out).contains("wrote out/stdin/front.json"));
    let from_file = Problem::from_file(&root().join(EXAMPLE)).unwrap();
    assert_eq!(doc["problem_sha256"], from_file.sha256.as_str());
    // The file's limit holds for standard input too.
    let mut huge = example_text().into_bytes();
    huge.resize((1 << 20) + 10, b' ');
    let out = feed(
        &huge,
        &["solve", "-", "--out", dir.join("huge").to_str().unwrap()],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("standard input"), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("larger than 1 MiB"),
        "{}",
        stderr(&out)
    );
    assert!(!dir.join("huge").exists());
}

#[test]
fn status_lines_go_to_standard_error_and_data_to_standard_output() {
    let dir = scratch("streams");
    let out_dir = dir.to_str().unwrap();
    for args in [
        vec!["solve", EXAMPLE, "--points", "3", "--out", out_dir],
        vec!["curves", EXAMPLE, "--points", "3", "--out", out_dir],
        vec![
            "check",
            EXAMPLE,
            "--wheel-fraction",
            "0.05",
            "--radius",
            "3",
            "--spin",
            "100",
            "--out",
            out_dir,
        ],
        vec![
            "simulate",
            EXAMPLE,
            "--drag-to-weight",
            "0.05",
            "--cable",
            "100",
            "--duration",
            "10",
            "--out",
            out_dir,
        ],
    ] {
        let out = run(&args);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
        assert!(!stdout(&out).contains("wrote "), "{args:?}");
        assert!(stderr(&out).contains("wrote "), "{args:?}");
    }
}

#[test]
fn quiet_silences_the_table_only_and_table_full_prints_every_point() {
    let dir = scratch("quiet");
    let out_dir = dir.join("out");
    let solve = |extra: &[&str]| {
        let mut args = vec!["solve", EXAMPLE, "--out", out_dir.to_str().unwrap()];
        args.extend(extra);
        run(&args)
    };
    let rows = |text: &str| {
        text.lines()
            .filter(|l| l.contains("lateral_margin"))
            .count()
    };
    let short = solve(&[]);
    assert_eq!(rows(&stdout(&short)), 20);
    assert!(stdout(&short).contains("… 10 more points (points 11–20)"));
    let full = solve(&["--table", "full"]);
    assert_eq!(rows(&stdout(&full)), 30);
    let quiet = solve(&["--quiet"]);
    assert!(stdout(&quiet).is_empty());
    assert!(stderr(&quiet).contains("wrote"));
    // Errors and the diagnosis are never silenced.
    let text = example_text().replace(
        "cable_length = [60.0, 150.0]",
        "cable_length = [10.0, 40.0]",
    );
    let short_cables = dir.join("short.toml");
    std::fs::write(&short_cables, text).unwrap();
    let infeasible = run(&[
        "solve",
        short_cables.to_str().unwrap(),
        "--quiet",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(infeasible.status.code(), Some(1));
    assert!(stdout(&infeasible).contains("infeasible: the longitudinal mode"));
    let bad = run(&["solve", "no-such-file.toml", "--quiet"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("no-such-file.toml"));
}

#[test]
fn front_json_says_what_produced_it() {
    let dir = scratch("provenance");
    let out = run(&[
        "solve",
        EXAMPLE,
        "--points",
        "3",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let doc: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("front.json")).unwrap()).unwrap();
    assert_eq!(doc["tool_version"], env!("CARGO_PKG_VERSION"));
    // The file's hash, by the system's own tool.
    let sum = std::process::Command::new("sha256sum")
        .arg(root().join(EXAMPLE))
        .output()
        .expect("sha256sum runs");
    let expected = String::from_utf8(sum.stdout).unwrap();
    assert_eq!(
        doc["problem_sha256"],
        expected.split_whitespace().next().unwrap()
    );
    let input = &doc["input"];
    assert_eq!(
        input["envelope"]["cable_length"],
        serde_json::json!([60.0, 150.0])
    );
    assert_eq!(input["wheel"]["max_tip_speed"], 600.0);
    assert_eq!(
        input["stability"]["lateral"],
        serde_json::json!({ "hurwitz": 0.01 })
    );
    assert_eq!(input["units_of"]["load.weight"], "lbf");

    // front.csv: the original columns, then units, active and slope.
    let csv = std::fs::read_to_string(dir.join("front.csv")).unwrap();
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(
        header[..13].join(","),
        "wheel_weight,wheel_fraction,radius,spin_rate,tip_speed,angular_momentum,spin_energy,\
         lateral_margin,lateral_drag_to_weight,lateral_cable_length,longitudinal_margin,\
         longitudinal_drag_to_weight,longitudinal_cable_length"
    );
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    for (row, point) in reader.records().zip(doc["points"].as_array().unwrap()) {
        let row = row.unwrap();
        let active: Vec<&str> = point["active"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| a.as_str().unwrap())
            .collect();
        assert_eq!(&row[column("active")], active.join(";"));
        assert_eq!(&row[column("units")], "imperial");
        assert_eq!(
            row[column("de_dw1")].parse::<f64>().unwrap(),
            point["de_dw1"].as_f64().unwrap()
        );
    }
}

/// The least damping ratio of the lateral quartic at one length, from its
/// roots.
fn lateral_damping(problem: &Problem, delta: f64, l: f64) -> f64 {
    let mass = problem.system.mass(&Wheel::none());
    let a = model::quartic(Mode::Lateral, &mass, &problem.system.flight(delta), l);
    stability::roots(&a)
        .iter()
        .map(|root| root.damping_ratio)
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn curves_gives_the_shortest_cable_meeting_each_requirement() {
    let dir = scratch("curves");
    let path = dir.join("damped.toml");
    std::fs::write(
        &path,
        example_text().replace(
            "lateral = { hurwitz = 0.01 }",
            "lateral = { hurwitz = 0.01, damping = 0.002 }",
        ),
    )
    .unwrap();
    let out = run(&[
        "curves",
        path.to_str().unwrap(),
        "--points",
        "3",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(!text.contains("inf") && !text.contains("NaN"), "{text}");
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let problem = Problem::from_file(&path).unwrap();
    for row in reader.records() {
        let row = row.unwrap();
        let delta: f64 = row[0].parse().unwrap();
        let plain: f64 = row[column("lateral_cable_min")].parse().unwrap();
        let damped: f64 = row[column("lateral_damping_cable_min")].parse().unwrap();
        let hurwitz: f64 = row[column("lateral_hurwitz_cable_min")].parse().unwrap();
        assert!(
            damped > plain && hurwitz > plain,
            "{damped} {hurwitz} {plain}"
        );
        // The damping ratio crosses 0.002 there, and only there.
        assert!(lateral_damping(&problem, delta, damped * (1.0 - 1e-6)) < 0.002);
        assert!(lateral_damping(&problem, delta, damped * (1.0 + 1e-6)) > 0.002);
        // An empty cell, not inf, where no upper end exists.
        assert_eq!(&row[column("lateral_damping_cable_max")], "");
    }
    let json = run(&[
        "curves",
        path.to_str().unwrap(),
        "--points",
        "3",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let doc: Value = serde_json::from_slice(&json.stdout).unwrap();
    let first = &doc["rows"][0];
    assert!(
        first["required"]["lateral_damping"]["cable_min"]
            .as_f64()
            .unwrap()
            > 0.0
    );
    assert_eq!(
        first["required"]["lateral_damping"]["cable_max"],
        Value::Null
    );
}

#[test]
fn modes_says_what_spins_and_prints_json() {
    let text = stdout(&run(&[
        "modes",
        EXAMPLE,
        "--drag-to-weight",
        "0.05",
        "--cable",
        "100",
    ]));
    assert!(text.contains("wheel: none (the box alone)"), "{text}");
    assert!(
        text.contains("a0 λ⁴ + a1 λ³ + a2 λ² + a3 λ + a4 with"),
        "{text}"
    );
    let out = run(&[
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
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["wheel"]["wheel_fraction"], 0.05);
    // Stable with that wheel (the README's example), by its roots.
    for p in doc["polynomials"].as_array().unwrap() {
        assert!(
            p["roots"]
                .as_array()
                .unwrap()
                .iter()
                .all(|r| r["re"].as_f64().unwrap() < 0.0)
        );
        assert_eq!(p["stable"], true);
    }
}
