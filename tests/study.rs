//! `slungwheel study` end to end: shards run as separate processes and
//! merged give the whole study's CSV byte for byte, a killed study
//! resumes to the same bytes, bad study files are refused by key with
//! nothing written, and a merge refuses shards that do not make up one
//! study.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::{EXAMPLE, command, root, run, scratch, stderr};

/// Seven load weights (so that three shards are uneven) and two cable
/// ranges, the shorter one below the example's longitudinal floor at
/// D/W 0.03, so that some cases are infeasible.
const STUDY: &str = r#"
base = "base.toml"

[axes]
"load.weight" = { from = 5000.0, to = 20000.0, steps = 7, scale = "log" }
"envelope.cable_length" = [[60.0, 150.0], [40.0, 150.0]]

[output]
weights = [400.0]
"#;
const CASES: usize = 14;

/// A folder with the example as `base.toml` and `study` as `study.toml`.
fn study_folder(name: &str, study: &str) -> PathBuf {
    let dir = scratch(name);
    std::fs::copy(root().join(EXAMPLE), dir.join("base.toml")).unwrap();
    std::fs::write(dir.join("study.toml"), study).unwrap();
    dir
}

fn path(dir: &Path, name: &str) -> String {
    dir.join(name).to_str().unwrap().to_owned()
}

fn study(dir: &Path, out: &str, extra: &[&str]) -> Output {
    let mut args = vec![
        "study".to_owned(),
        path(dir, "study.toml"),
        "--out".to_owned(),
        path(dir, out),
        "--quiet".to_owned(),
    ];
    args.extend(extra.iter().map(|a| a.to_string()));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    run(&args)
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name))
        .unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()))
}

/// The rows of a study CSV as maps from column name to cell.
fn records(csv: &str) -> Vec<Vec<(String, String)>> {
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            header
                .iter()
                .cloned()
                .zip(r.iter().map(String::from))
                .collect()
        })
        .collect()
}

fn cell<'a>(row: &'a [(String, String)], column: &str) -> &'a str {
    &row.iter()
        .find(|(name, _)| name == column)
        .unwrap_or_else(|| panic!("no column {column}"))
        .1
}

#[test]
fn three_shards_merged_equal_the_whole_study_byte_for_byte() {
    let dir = study_folder("shards", STUDY);
    let whole = study(&dir, "whole", &[]);
    assert_eq!(whole.status.code(), Some(0), "{}", stderr(&whole));
    let csv = read(&dir.join("whole"), "study.csv");
    assert_eq!(csv.lines().count(), 1 + CASES);

    // Separate processes at the same time, two of them into one folder.
    let shards: Vec<_> = [(0, "a"), (1, "b"), (2, "b")]
        .iter()
        .map(|(k, out)| {
            command(&[
                "study",
                &path(&dir, "study.toml"),
                "--out",
                &path(&dir, out),
                "--shard",
                &format!("{k}/3"),
                "--quiet",
            ])
            .spawn()
            .unwrap()
        })
        .collect();
    for mut shard in shards {
        assert!(shard.wait().unwrap().success());
    }
    let shard_rows = read(&dir.join("b"), "shard-2-of-3.csv").lines().count() - 1;
    assert_eq!(shard_rows, (CASES - 2).div_ceil(3));
    let merged = run(&[
        "study",
        "merge",
        &path(&dir, "a"),
        &path(&dir, "b"),
        "--out",
        &path(&dir, "merged"),
    ]);
    assert_eq!(merged.status.code(), Some(0), "{}", stderr(&merged));
    assert_eq!(read(&dir.join("merged"), "study.csv"), csv);
    let manifest: serde_json::Value =
        serde_json::from_str(&read(&dir.join("merged"), "study.json")).unwrap();
    let original: serde_json::Value =
        serde_json::from_str(&read(&dir.join("whole"), "study.json")).unwrap();
    assert_eq!(manifest["study_sha256"], original["study_sha256"]);
    assert_eq!(manifest["rows"], CASES);
    assert_ne!(manifest["run_id"], original["run_id"]);
    assert!(read(&dir.join("merged"), "study.svg").contains(manifest["run_id"].as_str().unwrap()));
}

#[test]
fn a_case_row_is_what_solve_finds_for_that_problem_file() {
    let dir = study_folder("oracle", STUDY);
    let out = study(&dir, "out", &[]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let rows = records(&read(&dir.join("out"), "study.csv"));
    assert_eq!(rows.len(), CASES);
    let infeasible = rows
        .iter()
        .filter(|row| cell(row, "status") == "infeasible")
        .count();
    assert!(infeasible > 0 && infeasible < CASES, "{infeasible}");
    // The full design nests the first axis outermost: case 2k is the
    // 60 ft cable at the k-th weight. Each case is written out as a
    // problem file by editing the text (not the study's table) and solved.
    let example = std::fs::read_to_string(root().join(EXAMPLE)).unwrap();
    for case in [5, 10] {
        let row = &rows[case];
        assert_eq!(cell(row, "case"), case.to_string());
        let weight = cell(row, "load.weight");
        let low = cell(row, "envelope.cable_length[0]");
        assert_eq!(low, if case % 2 == 0 { "60" } else { "40" });
        let text = example
            .replace("weight = 10000.0", &format!("weight = {weight}"))
            .replace("[60.0, 150.0]", &format!("[{low}, 150.0]"));
        let problem = dir.join(format!("case{case}.toml"));
        std::fs::write(&problem, text).unwrap();
        let solved = run(&[
            "solve",
            problem.to_str().unwrap(),
            "--out",
            &path(&dir, &format!("solve{case}")),
            "--quiet",
            "--points",
            "2",
        ]);
        let front = read(&dir.join(format!("solve{case}")), "front.csv");
        let front = records(&front);
        if cell(row, "status") == "feasible" {
            assert_eq!(solved.status.code(), Some(0), "{}", stderr(&solved));
            let first = &front[0];
            let solve_weight = first
                .iter()
                .find(|(name, _)| name.starts_with("wheel_weight"))
                .unwrap()
                .1
                .clone();
            assert_eq!(cell(row, "lightest_wheel_weight"), solve_weight);
            assert_eq!(cell(row, "units"), "imperial");
        } else {
            assert_eq!(solved.status.code(), Some(1), "{}", stderr(&solved));
            assert!(front.is_empty());
            assert_eq!(cell(row, "infeasible_mode"), "longitudinal");
        }
    }
}

#[test]
fn a_killed_study_resumes_to_the_same_bytes() {
    let dir = study_folder("resume", STUDY);
    assert!(study(&dir, "whole", &[]).status.success());
    let whole = read(&dir.join("whole"), "study.csv");

    let killed = command(&[
        "study",
        &path(&dir, "study.toml"),
        "--out",
        &path(&dir, "resumed"),
        "--quiet",
    ])
    .env("SLUNGWHEEL_STUDY_FAULT", "kill-after-cases:4")
    .output()
    .unwrap();
    assert_eq!(killed.status.code(), None, "killed by a signal");
    let resumed = dir.join("resumed");
    assert!(!resumed.join("study.csv").exists());
    let record = std::fs::read_dir(&resumed)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|e| e == "progress"))
        .expect("a progress record");
    let lines = std::fs::read_to_string(&record).unwrap();
    assert_eq!(lines.lines().count(), 1 + 4);

    // A crash in the middle of a line leaves half of it.
    let half = &lines.lines().nth(2).unwrap()[..20];
    std::fs::write(&record, format!("{lines}{half}")).unwrap();
    let second = command(&[
        "study",
        &path(&dir, "study.toml"),
        "--out",
        &path(&dir, "resumed"),
    ])
    .env("SLUNGWHEEL_STUDY_FAULT", "kill-after-cases:3")
    .output()
    .unwrap();
    assert_eq!(second.status.code(), None);
    assert!(
        stderr(&second).contains("4 already finished"),
        "{}",
        stderr(&second)
    );

    let last = study(&dir, "resumed", &[]);
    assert_eq!(last.status.code(), Some(0), "{}", stderr(&last));
    assert_eq!(read(&resumed, "study.csv"), whole);
    // Finished: a rerun computes nothing and writes the same bytes.
    let again = run(&[
        "study",
        &path(&dir, "study.toml"),
        "--out",
        &path(&dir, "resumed"),
    ]);
    assert!(stderr(&again).contains(&format!("{CASES} already finished")));
    assert_eq!(read(&resumed, "study.csv"), whole);
}

#[test]
fn slurm_array_variables_choose_the_shard() {
    let dir = study_folder("slurm", STUDY);
    assert!(study(&dir, "flag", &["--shard", "1/3"]).status.success());
    let out = command(&[
        "study",
        &path(&dir, "study.toml"),
        "--out",
        &path(&dir, "slurm"),
        "--quiet",
    ])
    .env("SLURM_ARRAY_TASK_ID", "2")
    .env("SLURM_ARRAY_TASK_MIN", "1")
    .env("SLURM_ARRAY_TASK_COUNT", "3")
    .output()
    .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let csv = read(&dir.join("slurm"), "shard-1-of-3.csv");
    assert_eq!(csv, read(&dir.join("flag"), "shard-1-of-3.csv"));
    for row in records(&csv) {
        assert_eq!(cell(&row, "case").parse::<usize>().unwrap() % 3, 1);
    }
}

#[test]
fn bad_study_files_exit_2_naming_the_key_with_nothing_written() {
    let with_axes = |axes: &str| format!("base = \"base.toml\"\n[axes]\n{axes}\n");
    let cases = [
        (with_axes("\"load.wieght\" = [5000.0]"), "load.wieght: unknown key"),
        (with_axes("\"load.weight\" = []"), "axes.\"load.weight\": empty"),
        (
            with_axes("\"load.weight\" = { from = 5000.0, to = 20000.0, steps = 0 }"),
            "axes.\"load.weight\".steps: 0 is out of range",
        ),
        (
            with_axes("\"envelope.cable_length\" = [60.0, 150.0]"),
            "envelope.cable_length: expected an array of 2 numbers",
        ),
        (
            with_axes("\"wheel.radius\" = [[0.3, 3.5], [0.3, 50.0]]"),
            "case 1 (wheel.radius = [0.3, 50.0]): wheel.radius: 50 ft does not fit in the box",
        ),
        (with_axes("\"units\" = [\"si\"]"), "axes.\"units\": cannot be an axis"),
        (
            with_axes("load.weight = [5000.0]"),
            "axes.load: is a table, not an axis; write a dotted key in quotes",
        ),
        (
            "base = \"base.toml\"\ndesign = { latin_hypercube = 0 }\n[axes]\n\"load.weight\" = [1.0]\n"
                .to_owned(),
            "design.latin_hypercube: expected a number of cases",
        ),
        ("base = \"base.toml\"\n[axis]\n".to_owned(), "axis: unknown key"),
        ("base = \"missing.toml\"\n[axes]\n\"load.weight\" = [1.0]\n".to_owned(), "missing.toml"),
        (
            "base = \"bad.toml\"\n[axes]\n\"load.weight\" = [1.0]\n".to_owned(),
            "base problem",
        ),
    ];
    for (text, expected) in cases {
        let dir = study_folder("bad", &text);
        let example = std::fs::read_to_string(root().join(EXAMPLE)).unwrap();
        std::fs::write(
            dir.join("bad.toml"),
            example.replace("cd = 0.8", "cd = -0.8"),
        )
        .unwrap();
        let out = study(&dir, "out", &[]);
        assert_eq!(out.status.code(), Some(2), "{text}: {}", stderr(&out));
        assert!(stderr(&out).contains(expected), "{text}: {}", stderr(&out));
        assert!(!dir.join("out").exists(), "{text}: wrote its folder");
    }
    let dir = study_folder(
        "bad-base",
        "base = \"bad.toml\"\n[axes]\n\"load.weight\" = [1.0]\n",
    );
    let example = std::fs::read_to_string(root().join(EXAMPLE)).unwrap();
    std::fs::write(
        dir.join("bad.toml"),
        example.replace("cd = 0.8", "cd = -0.8"),
    )
    .unwrap();
    let out = study(&dir, "out", &[]);
    assert!(
        stderr(&out).contains("aero.cd: -0.8 is out of range"),
        "{}",
        stderr(&out)
    );
    for flag in [["--shard", "3/3"], ["--shard", "x"]] {
        let dir = study_folder("bad-flag", STUDY);
        let out = study(&dir, "out", &flag);
        assert_eq!(out.status.code(), Some(2));
        assert!(stderr(&out).contains("--shard"), "{}", stderr(&out));
        assert!(!dir.join("out").exists());
    }
}

#[test]
fn merge_refuses_foreign_missing_and_duplicated_shards() {
    let dir = study_folder("merge", STUDY);
    for k in 0..3 {
        assert!(
            study(&dir, &format!("s{k}"), &["--shard", &format!("{k}/3")])
                .status
                .success()
        );
    }
    // The same study with another requested weight is another study.
    let other = study_folder("merge-other", &STUDY.replace("400.0", "450.0"));
    assert!(study(&other, "s2", &["--shard", "2/3"]).status.success());
    let copy = dir.join("copy");
    std::fs::create_dir_all(&copy).unwrap();
    for ext in ["csv", "json"] {
        std::fs::copy(
            dir.join("s0").join(format!("shard-0-of-3.{ext}")),
            copy.join(format!("shard-0-of-3.{ext}")),
        )
        .unwrap();
    }
    let tampered = dir.join("tampered");
    std::fs::create_dir_all(&tampered).unwrap();
    let csv = read(&dir.join("s1"), "shard-1-of-3.csv");
    let fewer: String = csv.lines().take(3).map(|l| format!("{l}\n")).collect();
    std::fs::write(tampered.join("shard-1-of-3.csv"), fewer).unwrap();
    std::fs::copy(
        dir.join("s1").join("shard-1-of-3.json"),
        tampered.join("shard-1-of-3.json"),
    )
    .unwrap();
    // The same shortened CSV under a manifest of before CSV hashes were
    // recorded: the row count still gives it away.
    let unhashed = dir.join("unhashed");
    std::fs::create_dir_all(&unhashed).unwrap();
    std::fs::copy(
        tampered.join("shard-1-of-3.csv"),
        unhashed.join("shard-1-of-3.csv"),
    )
    .unwrap();
    let mut manifest: serde_json::Value =
        serde_json::from_str(&read(&dir.join("s1"), "shard-1-of-3.json")).unwrap();
    assert!(manifest["csv_sha256"].is_string());
    manifest.as_object_mut().unwrap().remove("csv_sha256");
    std::fs::write(
        unhashed.join("shard-1-of-3.json"),
        serde_json::to_vec(&manifest).unwrap(),
    )
    .unwrap();
    // One digit of one result changed, every row kept.
    let edited = dir.join("edited");
    std::fs::create_dir_all(&edited).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    let last = rows.len() - 1;
    let digit = rows[last].rfind(|c: char| c.is_ascii_digit()).unwrap();
    let mut changed = rows[last].to_owned();
    let other_digit = if &changed[digit..=digit] == "1" {
        "2"
    } else {
        "1"
    };
    changed.replace_range(digit..=digit, other_digit);
    let text: String = rows[..last]
        .iter()
        .chain([&changed.as_str()])
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(edited.join("shard-1-of-3.csv"), text).unwrap();
    std::fs::copy(
        dir.join("s1").join("shard-1-of-3.json"),
        edited.join("shard-1-of-3.json"),
    )
    .unwrap();

    let s = |name: &str| path(&dir, name);
    for (dirs, expected) in [
        (
            vec![s("s0"), s("s1"), path(&other, "s2")],
            "a different study",
        ),
        (vec![s("s0"), s("s1")], "1 of 3 shards missing: 2/3"),
        (
            vec![s("s0"), s("s1"), s("s2"), s("copy")],
            "shard 0/3 appears twice",
        ),
        (
            vec![s("s0"), s("tampered"), s("s2")],
            "has changed since its run wrote it",
        ),
        (
            vec![s("s0"), s("edited"), s("s2")],
            "has changed since its run wrote it",
        ),
        (
            vec![s("s0"), s("unhashed"), s("s2")],
            "holds 2 rows, its manifest",
        ),
        (vec![s("s0"), s("s1"), s("s2"), s("nothing")], "nothing"),
    ] {
        std::fs::create_dir_all(dir.join("nothing")).unwrap();
        let mut args = vec!["study", "merge"];
        args.extend(dirs.iter().map(String::as_str));
        let out_dir = s("merged");
        args.extend(["--out", &out_dir]);
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2), "{expected}: {}", stderr(&out));
        assert!(
            stderr(&out).contains(expected),
            "{expected}: {}",
            stderr(&out)
        );
        assert!(!dir.join("merged").exists());
    }
}

#[test]
fn a_second_run_of_the_same_shard_is_refused_while_the_first_holds_its_record() {
    let dir = study_folder("locked", STUDY);
    assert!(study(&dir, "out", &[]).status.success());
    let manifest: serde_json::Value =
        serde_json::from_str(&read(&dir.join("out"), "study.json")).unwrap();
    let hash = manifest["study_sha256"].as_str().unwrap();
    let record = dir
        .join("out")
        .join(format!("study-{}.progress", &hash[..16]));
    let before = std::fs::read(&record).unwrap();
    let held = std::fs::File::open(&record).unwrap();
    rustix::fs::flock(&held, rustix::fs::FlockOperation::LockExclusive).unwrap();
    let out = study(&dir, "out", &[]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("another `slungwheel study` is running shard 0/1"),
        "{}",
        stderr(&out)
    );
    assert_eq!(std::fs::read(&record).unwrap(), before);
    drop(held);
    assert!(study(&dir, "out", &[]).status.success());
}

#[test]
fn a_shard_checks_its_own_cases_and_only_the_one_holding_a_bad_case_is_refused() {
    let text =
        "base = \"base.toml\"\n[axes]\n\"wheel.radius\" = [[0.3, 3.5], [0.3, 50.0], [0.3, 3.0]]\n";
    let dir = study_folder("shard-check", text);
    let good = study(&dir, "even", &["--shard", "0/2"]);
    assert_eq!(good.status.code(), Some(0), "{}", stderr(&good));
    assert_eq!(
        read(&dir.join("even"), "shard-0-of-2.csv").lines().count(),
        1 + 2
    );
    let bad = study(&dir, "odd", &["--shard", "1/2"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(
        stderr(&bad).contains("case 1 (wheel.radius = [0.3, 50.0])"),
        "{}",
        stderr(&bad)
    );
    assert!(!dir.join("odd").exists());
    let merged = run(&[
        "study",
        "merge",
        &path(&dir, "even"),
        "--out",
        &path(&dir, "m"),
    ]);
    assert_eq!(merged.status.code(), Some(2));
    assert!(
        stderr(&merged).contains("1 of 2 shards missing: 1/2"),
        "{}",
        stderr(&merged)
    );
}

#[test]
fn the_shipped_study_files_are_valid_with_the_case_counts_they_state() {
    for (file, cases) in [
        ("studies/container-fleet.toml", 84),
        ("benches/studies/around-example.toml", 200),
        ("benches/studies/latin-4000.toml", 4000),
    ] {
        let study =
            study::Study::from_file(&root().join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(study.cases.count(), cases, "{file}");
        for case in 0..cases {
            if let Err(error) = study.problem(case) {
                panic!("{file}, case {case}: {error}");
            }
        }
    }
}
