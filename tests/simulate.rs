//! `simulate`: the exact response decays (or grows) at the rate of the
//! slowest root of Eq. (4), computed here from the quartic's roots, which
//! share nothing with the matrix exponential the command integrates with.

use model::{Mode, Wheel, WheelShape};
use optimizer::problem::Problem;

mod common;
use common::{root, run, scratch, stderr, stdout};

/// The SI example, a wheel and a flight condition that no other test and
/// no default uses.
const PROBLEM: &str = "problems/container-si.toml";
const WHEEL: Wheel = Wheel {
    shape: WheelShape::Disk,
    fraction: 0.08,
    radius: 0.9,
    spin: 50.0,
};
const DRAG_TO_WEIGHT: f64 = 0.07;
const CABLE: f64 = 30.0;

/// A table read back from `simulate.csv`.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    fn read(path: &std::path::Path) -> Table {
        let mut reader = csv::Reader::from_path(path).unwrap();
        let header = reader
            .headers()
            .unwrap()
            .iter()
            .map(str::to_owned)
            .collect();
        let rows = reader
            .records()
            .map(|record| record.unwrap().iter().map(|f| f.parse().unwrap()).collect())
            .collect();
        Table { header, rows }
    }

    fn column(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header))
    }
}

/// The slope of the least-squares line through `(t, y)`.
fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (mt, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (t, y)| (a + t / n, b + y / n));
    let (sty, stt) = points.iter().fold((0.0, 0.0), |(a, b), (t, y)| {
        (a + (t - mt) * (y - my), b + (t - mt) * (t - mt))
    });
    sty / stt
}

/// The late-time growth rate of `log ‖x‖` over `window` seconds at the end:
/// a line through the peaks of `log ‖x‖` (each refined by a parabola
/// through its sample and the two beside it), or through every sample if
/// the norm has no peaks there (a real slowest root).
fn late_rate(times: &[f64], norms: &[f64], window: f64) -> f64 {
    let log: Vec<f64> = norms.iter().map(|n| n.ln()).collect();
    let start = times.partition_point(|&t| t < times[times.len() - 1] - window);
    let mut peaks = Vec::new();
    for k in start.max(1)..log.len() - 1 {
        let (a, b, c) = (log[k - 1], log[k], log[k + 1]);
        if b > a && b >= c {
            let curvature = a - 2.0 * b + c;
            let offset = 0.5 * (a - c) / curvature;
            let step = times[k + 1] - times[k];
            peaks.push((times[k] + offset * step, b - 0.25 * (a - c) * offset));
        }
    }
    if peaks.len() >= 3 {
        slope(&peaks)
    } else {
        let points: Vec<(f64, f64)> = (start..log.len()).map(|k| (times[k], log[k])).collect();
        slope(&points)
    }
}

#[test]
fn the_late_response_decays_at_the_rate_of_the_slowest_root_with_and_without_the_wheel() {
    let problem = Problem::from_file(&root().join(PROBLEM)).unwrap();
    let flight = problem.system.flight(DRAG_TO_WEIGHT);
    let roots_of = |wheel: &Wheel| {
        let mass = problem.system.mass(wheel);
        stability::roots(&model::quartic(Mode::Lateral, &mass, &flight, CABLE))
    };
    let runs = [
        ("", roots_of(&WHEEL)),
        ("no_wheel_", roots_of(&Wheel::none())),
    ];

    // Long enough that every faster mode is 10⁻⁶ of the slowest by the
    // last three periods: the gap between the two slowest real parts sets it.
    let mut duration: f64 = 0.0;
    let mut window: f64 = 0.0;
    for (_, roots) in &runs {
        let slowest = roots[0].value;
        let next = roots
            .iter()
            .find(|r| r.value.re < slowest.re - 1e-12 * slowest.norm())
            .expect("two distinct real parts")
            .value;
        let period = roots[0].period.unwrap_or(1.0 / slowest.re.abs());
        window = window.max(3.0 * period);
        duration = duration.max(14.0 / (slowest.re - next.re) + 3.0 * period);
    }
    let dir = scratch("decay");
    let out = run(&[
        "simulate",
        PROBLEM,
        "--drag-to-weight",
        &DRAG_TO_WEIGHT.to_string(),
        "--cable",
        &CABLE.to_string(),
        "--fraction",
        &WHEEL.fraction.to_string(),
        "--radius",
        &WHEEL.radius.to_string(),
        "--spin",
        &WHEEL.spin.to_string(),
        "--duration",
        &duration.to_string(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    // Status lines go to standard error, as for every command.
    assert!(stderr(&out).contains("wrote"), "{}", stderr(&out));
    assert!(!stdout(&out).contains("wrote"));

    let table = Table::read(&dir.join("simulate.csv"));
    assert_eq!(table.header[0], "time [s]");
    let times: Vec<f64> = table.rows.iter().map(|row| row[0]).collect();
    assert!((times[times.len() - 1] - duration).abs() <= 1e-9 * duration);
    for (prefix, roots) in &runs {
        // The roll angle is left out: nothing restores it, so it settles at
        // an offset instead of decaying.
        let columns: Vec<usize> = [
            "sway_velocity [m/s]",
            "yaw_angle [deg]",
            "yaw_rate [deg/s]",
            "roll_rate [deg/s]",
            "sway_displacement [m]",
        ]
        .iter()
        .map(|name| table.column(&format!("{prefix}{name}")))
        .collect();
        let norms: Vec<f64> = table
            .rows
            .iter()
            .map(|row| columns.iter().map(|&c| row[c] * row[c]).sum::<f64>().sqrt())
            .collect();
        let measured = late_rate(&times, &norms, window);
        let expected = roots[0].value.re;
        assert!(
            (measured - expected).abs() <= 0.01 * expected.abs(),
            "{prefix}: late-time rate {measured} vs slowest root {expected}"
        );
    }
}

#[test]
fn without_a_wheel_only_the_box_alone_is_written_and_the_default_duration_is_six_periods() {
    let dir = scratch("bare");
    let out = run(&[
        "simulate",
        PROBLEM,
        "--drag-to-weight",
        "0.05",
        "--cable",
        "25",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let table = Table::read(&dir.join("simulate.csv"));
    assert_eq!(
        table.header,
        [
            "time [s]",
            "sway_velocity [m/s]",
            "yaw_angle [deg]",
            "yaw_rate [deg/s]",
            "roll_angle [deg]",
            "roll_rate [deg/s]",
            "sway_displacement [m]"
        ]
    );
    let problem = Problem::from_file(&root().join(PROBLEM)).unwrap();
    let mass = problem.system.mass(&Wheel::none());
    let roots = stability::roots(&model::quartic(
        Mode::Lateral,
        &mass,
        &problem.system.flight(0.05),
        25.0,
    ));
    let longest = roots.iter().filter_map(|r| r.period).fold(0.0, f64::max);
    let end = table.rows[table.rows.len() - 1][0];
    assert!(
        (end - (6.0 * longest).min(600.0)).abs() <= 1e-9 * end,
        "{end} vs {longest}"
    );
    // The gust: 1° of sideslip at the flight speed, 1°/s of yaw rate.
    let first = &table.rows[0];
    assert!((first[1] - problem.system.flight(0.05).u0 * 1f64.to_radians().tan()).abs() < 1e-12);
    assert_eq!(&first[2..], &[0.0, 1.0, 0.0, 0.0, 0.0]);
    let svg = std::fs::read_to_string(dir.join("simulate.svg")).unwrap();
    assert!(svg.contains("box alone") && svg.contains("time [s]"));
}

#[test]
fn bad_durations_are_refused_by_name_and_write_nothing() {
    let dir = scratch("bad");
    for duration in ["0", "-3", "nan", "1e9"] {
        let flag = format!("--duration={duration}");
        let out = run(&[
            "simulate",
            PROBLEM,
            "--drag-to-weight",
            "0.05",
            "--cable",
            "25",
            &flag,
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2), "{duration}");
        assert!(stderr(&out).contains("--duration"), "{}", stderr(&out));
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
}
