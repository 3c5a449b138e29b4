//! A failed run never destroys an earlier result: after a solve has written
//! its front into a folder, a solve that fails — on a bad problem file, or
//! because writing fails (injected with `SLUNGWHEEL_FAULT=fail-after:5`,
//! the test hook of `report::commit`, here after the new files were
//! written to the staging folder and before it is swapped in) — leaves
//! every file byte for byte as it was, and no temporary behind.
//! `tests/commit.rs` injects the failure at every step.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Output;

mod common;
use common::{command, root, scratch, stderr};

const EXAMPLE: &str = "problems/container-8x8x20.toml";
const EXAMPLE_SI: &str = "problems/container-si.toml";
const FRONT: [&str; 4] = ["front.csv", "front.json", "front.svg", "report.html"];
const INJECT: &str = report::commit::FAULT_HOOK;
/// Step 5 of a commit is "the new files are written in the staging folder".
const AFTER_WRITING: &str = "fail-after:5";

fn run(args: &[&str], inject_write_failure: bool) -> Output {
    let mut command = command(args);
    if inject_write_failure {
        command.env(INJECT, AFTER_WRITING);
    } else {
        command.env_remove(INJECT);
    }
    command.output().expect("binary runs")
}

/// Every file in `dir` (hidden ones included) with its bytes.
fn contents(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|entry| {
            let entry = entry.unwrap();
            let name = entry.file_name().to_string_lossy().into_owned();
            (name, std::fs::read(entry.path()).unwrap_or_default())
        })
        .collect()
}

fn names(files: &BTreeMap<String, Vec<u8>>) -> Vec<&str> {
    files.keys().map(String::as_str).collect()
}

fn solve_args<'a>(problem: &'a str, out: &'a Path, points: &'a str) -> Vec<&'a str> {
    vec![
        "solve",
        problem,
        "--out",
        out.to_str().unwrap(),
        "--points",
        points,
        "--quiet",
    ]
}

/// Solves the example into `out` and returns what it wrote.
fn first_result(out: &Path) -> BTreeMap<String, Vec<u8>> {
    let ok = run(&solve_args(EXAMPLE, out, "4"), false);
    assert_eq!(ok.status.code(), Some(0), "{}", stderr(&ok));
    let before = contents(out);
    assert_eq!(names(&before), FRONT);
    before
}

#[test]
fn a_solve_of_a_bad_file_leaves_the_earlier_front_untouched() {
    let dir = scratch("bad-file");
    let out = dir.join("out");
    let before = first_result(&out);

    let text = std::fs::read_to_string(root().join(EXAMPLE)).unwrap();
    for (k, bad) in [
        text.replace("weight = 10000.0", "weight = -1.0"),
        text.replace("cd = 0.8", "cd = = 0.8"),
        text[..text.len() / 2].to_owned(),
    ]
    .iter()
    .enumerate()
    {
        let path = dir.join(format!("bad-{k}.toml"));
        std::fs::write(&path, bad).unwrap();
        let failed = run(&solve_args(path.to_str().unwrap(), &out, "4"), false);
        assert_eq!(failed.status.code(), Some(2), "{}", stderr(&failed));
        assert!(!stderr(&failed).contains("panicked"));
        assert_eq!(contents(&out), before, "bad file {k} changed the folder");
    }
}

#[test]
fn a_write_that_fails_after_the_temporaries_leaves_the_earlier_front_untouched() {
    let dir = scratch("write-failure");
    let out = dir.join("out");
    let before = first_result(&out);

    // A different problem and point count, so that a write that went
    // through would have changed every file.
    let failed = run(&solve_args(EXAMPLE_SI, &out, "3"), true);
    assert_eq!(failed.status.code(), Some(2), "{}", stderr(&failed));
    let message = stderr(&failed);
    assert!(
        message.contains("cannot write") && message.contains("files written"),
        "{message}"
    );
    assert!(!message.contains("panicked"), "{message}");
    let after = contents(&out);
    assert_eq!(
        names(&after),
        FRONT,
        "a temporary was left behind or a file lost"
    );
    assert_eq!(after, before, "the failed write changed a file");

    // The same run without the hook does replace them: the check above
    // compared against a write that would have shown.
    let ok = run(&solve_args(EXAMPLE_SI, &out, "3"), false);
    assert_eq!(ok.status.code(), Some(0), "{}", stderr(&ok));
    let replaced = contents(&out);
    assert_eq!(names(&replaced), FRONT);
    for name in FRONT {
        assert_ne!(replaced[name], before[name], "{name} unchanged");
    }
}

#[test]
fn a_write_that_fails_into_a_new_folder_leaves_it_empty() {
    let dir = scratch("new-folder");
    let out = dir.join("out");
    let failed = run(&solve_args(EXAMPLE, &out, "3"), true);
    assert_eq!(failed.status.code(), Some(2), "{}", stderr(&failed));
    // The folder appears only with its files.
    assert!(!out.exists(), "{:?}", names(&contents(&out)));
    assert_eq!(names(&contents(&dir)), [".out.lock"]);
}

#[test]
fn curves_that_fail_to_write_leave_the_earlier_curves_untouched() {
    let dir = scratch("curves");
    let out = dir.join("out");
    let args = |points: &'static str| {
        vec![
            "curves".to_owned(),
            EXAMPLE.to_owned(),
            "--points".to_owned(),
            points.to_owned(),
            "--out".to_owned(),
            out.to_str().unwrap().to_owned(),
        ]
    };
    let first: Vec<String> = args("6");
    let first: Vec<&str> = first.iter().map(String::as_str).collect();
    let ok = run(&first, false);
    assert_eq!(ok.status.code(), Some(0), "{}", stderr(&ok));
    let before = contents(&out);
    assert_eq!(names(&before), ["curves.csv", "curves.svg"]);

    let second: Vec<String> = args("9");
    let second: Vec<&str> = second.iter().map(String::as_str).collect();
    let failed = run(&second, true);
    assert_eq!(failed.status.code(), Some(2), "{}", stderr(&failed));
    assert_eq!(contents(&out), before);
}

/// `check` of a design from a front, with no `--out`, writes its report
/// beside the front's folder rather than over the front's own report.html.
#[test]
fn a_check_after_a_solve_leaves_the_solves_report_in_place() {
    let dir = scratch("check-beside-solve");
    let problem = dir.join("box.toml");
    std::fs::copy(root().join(EXAMPLE), &problem).unwrap();
    let in_dir = |args: &[&str]| {
        command(args)
            .current_dir(&dir)
            .env_remove(INJECT)
            .output()
            .expect("binary runs")
    };
    let solved = in_dir(&["solve", "box.toml", "--points", "4", "--quiet"]);
    assert_eq!(solved.status.code(), Some(0), "{}", stderr(&solved));
    let front = dir.join("out").join("box");
    let before = contents(&front);
    assert_eq!(names(&before), FRONT);
    let checked = in_dir(&[
        "check",
        "box.toml",
        "--from",
        "out/box/front.json",
        "--point",
        "2",
    ]);
    assert_eq!(checked.status.code(), Some(0), "{}", stderr(&checked));
    let after = contents(&front);
    for name in FRONT {
        assert_eq!(after.get(name), before.get(name), "{name} changed");
    }
    let page = std::fs::read_to_string(front.join("check").join("report.html")).unwrap();
    assert!(page.contains("<html"), "check's report is a page");
}
