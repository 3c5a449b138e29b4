//! The attacks of the reliability review, each a regression test on the
//! binary: absurd sizes and counts are refused fast with the limit named,
//! standard streams that cannot be written never change the result or
//! panic, hostile names and file names stay where they belong, and a
//! margin of −∞ never reads as met.

use std::path::{Path, PathBuf};
use std::process::{Output, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::{EXAMPLE, command, root, run, scratch, stderr, stdout};

fn example_text() -> String {
    std::fs::read_to_string(root().join(EXAMPLE)).unwrap()
}

/// The example with `from` (which must occur once) replaced, written to `dir/name`.
fn edited(dir: &Path, name: &str, from: &str, to: &str) -> PathBuf {
    let text = example_text();
    assert_eq!(text.matches(from).count(), 1, "{from:?}");
    let path = dir.join(name);
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    path
}

fn refused(out: &Output, phrase: &str) {
    assert_eq!(out.status.code(), Some(2), "{}", stderr(out));
    let message = stderr(out);
    assert!(message.contains(phrase), "`{message}` lacks `{phrase}`");
    assert!(!message.contains("panicked"), "{message}");
}

/// Runs to the end within `limit`, or fails the test: what used to loop
/// for ever must now stop at once.
fn run_within(args: &[&str], limit: Duration) -> Output {
    let mut child = command(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            child.kill().unwrap();
            panic!("{args:?} still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    child.wait_with_output().unwrap()
}

#[test]
fn a_box_of_1e303_ft_is_refused_instead_of_looping_for_ever() {
    let dir = scratch("huge-box");
    let problem = edited(&dir, "p.toml", "\nlength = 20.0", "\nlength = 1e303");
    let out = dir.join("out");
    for args in [
        vec![
            "solve",
            problem.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        vec![
            "curves",
            problem.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
    ] {
        let result = run_within(&args, Duration::from_secs(20));
        refused(
            &result,
            "load.length: 1e303 is out of range; expected a length in [0.001, 1000000] ft",
        );
    }
    assert!(!out.exists());
}

/// A weight of 1e200 lbf made every command that draws the report panic
/// (the coefficients overflowed), and 1e-200 lbf gave an infeasible front
/// for a problem that is the shipped one scaled.
#[test]
fn a_load_weight_beyond_floating_point_is_refused_by_every_command() {
    let dir = scratch("huge-weight");
    for weight in ["1e200", "1e-200"] {
        let problem = edited(
            &dir,
            "p.toml",
            "\nweight = 10000.0",
            &format!("\nweight = {weight}"),
        );
        let out = dir.join("out");
        let path = problem.to_str().unwrap();
        let design = ["--wheel-fraction", "0.05", "--radius", "3", "--spin", "60"];
        let flight = ["--drag-to-weight", "0.05", "--cable", "100"];
        let mut commands: Vec<Vec<&str>> = vec![
            vec!["solve", path, "--out", out.to_str().unwrap()],
            vec!["curves", path, "--out", out.to_str().unwrap()],
        ];
        commands.push(
            [
                &["check", path, "--out", out.to_str().unwrap()][..],
                &design,
            ]
            .concat(),
        );
        commands.push(
            [
                &["simulate", path, "--out", out.to_str().unwrap()][..],
                &flight,
            ]
            .concat(),
        );
        for args in commands {
            let result = run_within(&args, Duration::from_secs(20));
            refused(
                &result,
                &format!(
                    "load.weight: {weight} is out of range; expected a weight in [1e-50, 1e50] lbf"
                ),
            );
        }
        assert!(!out.exists());
    }
}

#[test]
fn an_endless_or_huge_problem_file_is_refused_naming_the_limit() {
    let dir = scratch("huge-file");
    let big = dir.join("big.toml");
    let mut text = example_text();
    text.push_str(&"# padding\n".repeat(220_000));
    std::fs::write(&big, text).unwrap();
    for file in ["/dev/zero", big.to_str().unwrap()] {
        let out = run_within(&["solve", file, "--quiet"], Duration::from_secs(20));
        refused(&out, "larger than 1 MiB (1048576 bytes)");
    }
}

#[test]
fn counts_beyond_their_limits_are_refused_naming_the_limit() {
    for (args, phrase) in [
        (
            vec!["curves", EXAMPLE, "--points", "1000000000"],
            "--points: 1000000000 is out of range; expected an integer in [2, 10000]",
        ),
        (
            vec!["curves", EXAMPLE, "--points", "18446744073709551615"],
            "--points: 18446744073709551615 is out of range; expected an integer in [2, 10000]",
        ),
        (
            vec!["solve", EXAMPLE, "--points", "18446744073709551615"],
            "--points: 18446744073709551615 is out of range; expected an integer in [2, 10000]",
        ),
        (
            vec!["curves", EXAMPLE, "--points", "1"],
            "expected an integer in [2, 10000]",
        ),
        (
            vec!["solve", EXAMPLE, "--threads", "100000"],
            "--threads: 100000 is out of range; expected an integer in [1, ",
        ),
        (
            vec!["solve", EXAMPLE, "--threads", "0"],
            "--threads: 0 is out of range",
        ),
    ] {
        let out = run_within(&args, Duration::from_secs(20));
        refused(&out, phrase);
    }
}

#[test]
fn threads_are_capped_at_four_per_core() {
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let dir = scratch("threads");
    let out_dir = dir.join("out");
    let most = (4 * cores).to_string();
    let over = (4 * cores + 1).to_string();
    let out = run(&[
        "solve",
        EXAMPLE,
        "--threads",
        &over,
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    refused(
        &out,
        &format!("expected an integer in [1, {most}] (4 × the {cores} available core"),
    );
    let out = run(&[
        "solve",
        EXAMPLE,
        "--threads",
        &most,
        "--points",
        "2",
        "--quiet",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

#[test]
fn messages_write_huge_and_tiny_numbers_with_an_exponent() {
    for (args, phrase) in [
        (
            vec![
                "check",
                EXAMPLE,
                "--fraction",
                "0.05",
                "--radius",
                "1e308",
                "--spin",
                "1",
            ],
            "--radius: 1e308 ft does not fit in the box",
        ),
        (
            vec![
                "check",
                EXAMPLE,
                "--fraction",
                "1e300",
                "--radius",
                "1",
                "--spin",
                "1",
            ],
            "--wheel-fraction: 1e300 is out of range",
        ),
        (
            vec![
                "modes",
                EXAMPLE,
                "--drag-to-weight=-5e-324",
                "--cable",
                "60",
            ],
            "--drag-to-weight: -5e-324 is out of range",
        ),
        (
            vec![
                "modes",
                EXAMPLE,
                "--drag-to-weight",
                "0.05",
                "--cable=-1e300",
            ],
            "--cable: -1e300 is out of range",
        ),
    ] {
        refused(&run(&args), phrase);
    }
    // Valid but extreme values in the reports themselves.
    let out = run(&[
        "check",
        EXAMPLE,
        "--fraction",
        "0.05",
        "--radius",
        "5e-324",
        "--spin",
        "1e300",
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(
        text.contains("e-324 ft") && text.contains("e300 rad/s"),
        "{text}"
    );
    assert!(
        text.lines().all(|line| line.chars().count() < 200),
        "{text}"
    );
    let out = run(&[
        "modes",
        EXAMPLE,
        "--drag-to-weight",
        "5e-324",
        "--cable",
        "1e300",
    ]);
    assert!(stdout(&out).lines().all(|line| line.chars().count() < 200));
}

fn files_of(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|entry| {
            let entry = entry.unwrap();
            let bytes = std::fs::read(entry.path()).unwrap_or_default();
            (entry.file_name().to_string_lossy().into_owned(), bytes)
        })
        .collect();
    files.sort();
    files
}

fn to_dev_full(args: &[&str], stream: &str) -> Output {
    let full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap()
    };
    let mut command = command(args);
    match stream {
        "stdout" => command.stdout(full()),
        _ => command.stderr(full()),
    };
    command.output().unwrap()
}

#[test]
fn an_unwritable_stdout_exits_2_with_the_earlier_result_untouched() {
    let dir = scratch("dev-full");
    let out = dir.join("out");
    let out_arg = out.to_str().unwrap();
    let first = run(&[
        "solve", EXAMPLE, "--out", out_arg, "--points", "2", "--quiet",
    ]);
    assert_eq!(first.status.code(), Some(0), "{}", stderr(&first));
    let first = run(&["curves", EXAMPLE, "--out", out_arg, "--points", "3"]);
    assert_eq!(first.status.code(), Some(0), "{}", stderr(&first));
    let before = files_of(&out);
    for args in [
        vec!["solve", EXAMPLE, "--out", out_arg, "--points", "3"],
        vec!["curves", EXAMPLE, "--out", out_arg, "--points", "4"],
    ] {
        let result = to_dev_full(&args, "stdout");
        refused(&result, "cannot write to standard output");
        assert_eq!(files_of(&out), before, "{args:?} changed the folder");
    }
    // The same runs with a writable stdout do change it.
    let result = run(&["solve", EXAMPLE, "--out", out_arg, "--points", "3"]);
    assert_eq!(result.status.code(), Some(0));
    assert_ne!(files_of(&out), before);
}

#[test]
fn an_unwritable_stderr_never_panics_and_keeps_the_exit_code() {
    let dir = scratch("stderr-full");
    let out = dir.join("out");
    let out_arg = out.to_str().unwrap();
    let bad = edited(&dir, "bad.toml", "weight = 10000.0", "weight = -1.0");
    for (args, code) in [
        (vec!["solve", bad.to_str().unwrap(), "--out", out_arg], 2),
        (vec!["solve", "no/such/file.toml"], 2),
        (
            vec![
                "check",
                EXAMPLE,
                "--fraction",
                "2",
                "--radius",
                "1",
                "--spin",
                "1",
            ],
            2,
        ),
        (vec!["solve", EXAMPLE, "--out", out_arg, "--points", "2"], 0),
        (
            vec!["curves", EXAMPLE, "--out", out_arg, "--points", "2"],
            0,
        ),
        (vec!["solve", EXAMPLE, "--bogus-flag"], 2),
    ] {
        let result = to_dev_full(&args, "stderr");
        assert_eq!(result.status.code(), Some(code), "{args:?}");
    }
}

#[test]
fn data_goes_to_stdout_and_status_lines_to_stderr() {
    let dir = scratch("streams");
    let out = dir.join("out");
    let out_arg = out.to_str().unwrap();
    let solved = run(&["solve", EXAMPLE, "--out", out_arg, "--points", "2"]);
    assert!(stdout(&solved).contains("Pareto points"));
    assert!(!stdout(&solved).contains("wrote"));
    for name in ["front.json", "front.csv", "front.svg"] {
        let line = format!("wrote {}", out.join(name).display());
        assert!(
            stderr(&solved).lines().any(|l| l == line),
            "{}",
            stderr(&solved)
        );
    }
    let curves = run(&["curves", EXAMPLE, "--out", out_arg, "--points", "2"]);
    assert!(stdout(&curves).starts_with("drag_to_weight,"));
    assert!(!stdout(&curves).contains("wrote"));
    assert!(stderr(&curves).contains("wrote"));
}

#[test]
fn names_with_control_characters_are_refused_and_never_reach_the_terminal_raw() {
    let dir = scratch("names");
    let name_line = "name = \"8x8x20 ft container, single-point suspension\"";
    for (k, bad) in ["a\\u0000b", "\\u001b]0;pwned\\u0007", "x\\uFFFE"]
        .iter()
        .enumerate()
    {
        let problem = edited(
            &dir,
            &format!("p{k}.toml"),
            name_line,
            &format!("name = \"{bad}\""),
        );
        let out = dir.join("out");
        let result = run(&[
            "solve",
            problem.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        refused(&result, "name: contains U+");
        let all = [result.stdout.as_slice(), result.stderr.as_slice()].concat();
        assert!(
            !all.contains(&0x1b) && !all.contains(&0x07) && !all.contains(&0),
            "{bad}"
        );
        assert!(!out.exists());
    }
    // Unknown keys and values are quoted with their control characters escaped.
    let problem = edited(&dir, "key.toml", "cd = 0.8", "cd = 0.8\n\"\\u001b[2J\" = 1");
    let result = run(&[
        "check",
        problem.to_str().unwrap(),
        "--fraction",
        "0",
        "--radius",
        "1",
        "--spin",
        "0",
    ]);
    refused(&result, r"aero.\u{1b}[2J: unknown key");
    assert!(!result.stderr.contains(&0x1b));
}

#[test]
fn a_problem_file_named_dots_writes_under_out_not_beside_it() {
    let work = scratch("dots");
    let problem = work.join("...toml");
    std::fs::write(&problem, example_text()).unwrap();
    let result = command(&["solve", problem.to_str().unwrap(), "--points", "2"])
        .current_dir(&work)
        .output()
        .unwrap();
    assert_eq!(result.status.code(), Some(0), "{}", stderr(&result));
    let mut top: Vec<String> = std::fs::read_dir(&work)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    top.sort();
    assert_eq!(
        top,
        ["...toml", "out"],
        "nothing is written beside the problem"
    );
    // The stem of `...toml` is `..`.
    let out = work.join("out").join("problem");
    assert!(
        out.join("front.json").is_file(),
        "{:?}",
        std::fs::read_dir(work.join("out"))
    );
}

/// With `cn_beta = 0` the box has no weathercock stability: the lateral
/// quartic's a4 vanishes, so every lateral margin is −∞ and nothing can
/// pass. `check` must fail the design, and a `solve` that reports points
/// with such margins must not exit 0 or say that no spin is needed.
#[test]
fn a_margin_of_minus_infinity_never_reads_as_met() {
    let dir = scratch("no-weathercock");
    let problem = edited(&dir, "p.toml", "cn_beta = 0.3", "cn_beta = 0.0");
    let problem = problem.to_str().unwrap();
    let check = run(&[
        "check",
        problem,
        "--fraction",
        "0.002",
        "--radius",
        "0.3",
        "--spin",
        "0",
        "--json",
    ]);
    assert_eq!(check.status.code(), Some(1), "{}", stderr(&check));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&check)).unwrap();
    assert_eq!(doc["pass"], false);
    assert_eq!(doc["lateral"]["pass"], false);
    let check = run(&[
        "check",
        problem,
        "--fraction",
        "0.002",
        "--radius",
        "0.3",
        "--spin",
        "0",
    ]);
    assert!(stdout(&check).contains("FAIL"));

    let out = dir.join("out");
    let solved = run(&["solve", problem, "--out", out.to_str().unwrap()]);
    let text = stdout(&solved);
    assert!(!text.contains("No spin is needed"), "{text}");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("front.json")).unwrap()).unwrap();
    let minus_infinity = doc["points"]
        .as_array()
        .unwrap()
        .iter()
        .any(|point| point["lateral"]["margin"].is_null());
    if minus_infinity {
        assert_eq!(solved.status.code(), Some(1), "{text}");
        assert!(
            text.contains("does not meet the lateral requirement"),
            "{text}"
        );
    } else {
        assert_ne!(doc["status"], "optimal", "{text}");
    }
}
