//! The files of a run change together (the folder commit of
//! `report::commit`): a `solve` killed at every step of its commit leaves
//! the folder holding one run's complete set, and the next run tidies up
//! and succeeds; a failure injected at any step before the commit point
//! changes nothing; concurrent `solve`s into one folder each land whole,
//! and a reader that opens the folder once sees one run's files while
//! they run.

use std::collections::BTreeSet;
use std::fs;
use std::io::Read;
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::Output;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use report::commit::FAULT_HOOK;

mod common;
use common::{EXAMPLE, command, root, scratch, stderr};

const FRONT: [&str; 4] = ["front.json", "front.csv", "front.svg", "report.html"];
/// More steps than any commit has: the loops below end when a run is no
/// longer killed, and this bounds them if that never happens.
const MAX_STEPS: usize = 64;

fn solve(out: &str, points: usize, fault: Option<String>, cwd: Option<&Path>) -> Output {
    let example = root().join(EXAMPLE);
    let points = points.to_string();
    let mut command = command(&[
        "solve",
        example.to_str().unwrap(),
        "--out",
        out,
        "--points",
        &points,
        "--quiet",
    ]);
    match fault {
        Some(fault) => command.env(FAULT_HOOK, fault),
        None => command.env_remove(FAULT_HOOK),
    };
    if let Some(cwd) = cwd {
        command.current_dir(cwd);
    }
    command.output().expect("binary runs")
}

fn ok(output: &Output) {
    assert_eq!(output.status.code(), Some(0), "{}", stderr(output));
}

/// The run id in each of the three files' bytes.
fn run_ids(json: &[u8], csv: &[u8], svg: &[u8]) -> [String; 3] {
    let json: serde_json::Value = serde_json::from_slice(json).unwrap();
    let csv = String::from_utf8(csv.to_vec()).unwrap();
    let row = csv.lines().nth(1).expect("a front point");
    let svg = String::from_utf8(svg.to_vec()).unwrap();
    let svg_id = svg
        .split_once("data-run-id=\"")
        .and_then(|(_, rest)| rest.split_once('"'))
        .expect("a run id in the SVG")
        .0;
    [
        json["run_id"].as_str().unwrap().to_owned(),
        row.rsplit(',').next().unwrap().to_owned(),
        svg_id.to_owned(),
    ]
}

/// The folder's front, which must be one run's whole set: its run id and
/// its number of points.
fn one_runs_front(dir: &Path) -> (String, usize) {
    let read = |name: &str| {
        fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{name} in {}: {e}", dir.display()))
    };
    let (json, csv, svg) = (read("front.json"), read("front.csv"), read("front.svg"));
    let [a, b, c] = run_ids(&json, &csv, &svg);
    assert!(a == b && b == c, "a mixed set: {a} {b} {c}");
    let doc: serde_json::Value = serde_json::from_slice(&json).unwrap();
    (a, doc["points"].as_array().unwrap().len())
}

fn names(dir: &Path) -> BTreeSet<String> {
    fs::read_dir(dir)
        .unwrap()
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .collect()
}

fn set(names: &[&str]) -> BTreeSet<String> {
    names.iter().map(|name| name.to_string()).collect()
}

/// A user's own files in the output folder, which every commit keeps.
fn plant_users_files(dir: &Path) {
    fs::write(dir.join("notes.txt"), b"my notes").unwrap();
    fs::create_dir_all(dir.join("sub")).unwrap();
    fs::write(dir.join("sub").join("keep.txt"), b"keep").unwrap();
}

fn users_files_are_there(dir: &Path) {
    assert_eq!(fs::read(dir.join("notes.txt")).unwrap(), b"my notes");
    assert_eq!(fs::read(dir.join("sub").join("keep.txt")).unwrap(), b"keep");
}

fn killed(output: &Output) -> bool {
    output.status.signal() == Some(9)
}

#[test]
fn a_solve_killed_at_any_step_leaves_one_runs_files_and_the_next_run_tidies_up() {
    let base = scratch("kill-swap");
    let out = base.join("out");
    let out_arg = out.to_str().unwrap();
    ok(&solve(out_arg, 2, None, None));
    plant_users_files(&out);
    let mut saw_new = false;
    let mut steps = 0;
    for step in 1..=MAX_STEPS {
        let run = solve(out_arg, 3, Some(format!("kill-after:{step}")), None);
        if run.status.success() {
            steps = step - 1;
            break;
        }
        assert!(
            killed(&run),
            "step {step}: {:?} {}",
            run.status,
            stderr(&run)
        );
        let (_, points) = one_runs_front(&out);
        assert!(points == 2 || points == 3, "step {step}: {points} points");
        saw_new |= points == 3;
        // Until the next run, a killed one may have left only its own
        // staging folder (or the old folder) beside the output.
        for name in names(&base) {
            assert!(
                name == "out" || name == ".out.lock" || name.starts_with(".out.new-"),
                "step {step}: {name}"
            );
        }
        ok(&solve(out_arg, 2, None, None));
        assert_eq!(one_runs_front(&out).1, 2);
        assert_eq!(names(&base), set(&[".out.lock", "out"]), "step {step}");
        assert_eq!(
            names(&out),
            set(&[
                "front.csv",
                "front.json",
                "front.svg",
                "notes.txt",
                "report.html",
                "sub"
            ]),
            "step {step}"
        );
        users_files_are_there(&out);
    }
    assert!(steps >= 8, "the commit has {steps} steps");
    assert!(saw_new, "no kill came after the swap");
}

#[test]
fn a_first_solve_killed_at_any_step_leaves_no_folder_or_a_whole_one() {
    let base = scratch("kill-new");
    let out = base.join("out");
    for step in 1..=MAX_STEPS {
        let run = solve(
            out.to_str().unwrap(),
            2,
            Some(format!("kill-after:{step}")),
            None,
        );
        if run.status.success() {
            break;
        }
        assert!(killed(&run), "step {step}: {}", stderr(&run));
        if out.exists() {
            assert_eq!(names(&out), set(&FRONT), "step {step}");
            one_runs_front(&out);
        }
        fs::remove_dir_all(&out).ok();
    }
}

/// In the working folder (`--out .`) the folder cannot be swapped, and the
/// files are replaced one by one with a journal: a reader may see a mix
/// right after a kill, but the next run completes the killed run's set
/// (rolls forward) before anything else.
#[test]
fn in_the_working_folder_a_killed_solve_is_rolled_forward_by_the_next_run() {
    let base = scratch("kill-journal");
    let out = base.join("out");
    fs::create_dir_all(&out).unwrap();
    ok(&solve(".", 2, None, Some(&out)));
    plant_users_files(&out);
    let (mut saw_old, mut saw_new) = (false, false);
    for step in 1..=MAX_STEPS {
        let run = solve(".", 3, Some(format!("kill-after:{step}")), Some(&out));
        if run.status.success() {
            break;
        }
        assert!(killed(&run), "step {step}: {}", stderr(&run));
        // A run that stops right after recovering, as a later run would.
        let recovering = solve(".", 4, Some("fail-after:2".to_owned()), Some(&out));
        assert_eq!(recovering.status.code(), Some(2), "{}", stderr(&recovering));
        assert!(stderr(&recovering).contains("injected failure after step 2"));
        let (_, points) = one_runs_front(&out);
        assert!(points == 2 || points == 3, "step {step}: {points} points");
        saw_old |= points == 2;
        saw_new |= points == 3;
        assert_eq!(names(&base), set(&[".out.lock", "out"]), "step {step}");
        assert_eq!(
            names(&out),
            set(&[
                "front.csv",
                "front.json",
                "front.svg",
                "notes.txt",
                "report.html",
                "sub"
            ]),
            "step {step}"
        );
        users_files_are_there(&out);
        ok(&solve(".", 2, None, Some(&out)));
    }
    assert!(saw_old && saw_new, "kills before and after the journal");
}

#[test]
fn a_failure_at_any_step_before_the_commit_point_changes_nothing() {
    for (name, in_working_folder) in [("fail-swap", false), ("fail-journal", true)] {
        let base = scratch(name);
        let out = base.join("out");
        fs::create_dir_all(&out).unwrap();
        let (out_arg, cwd) = if in_working_folder {
            (".".to_owned(), Some(out.as_path()))
        } else {
            (out.to_str().unwrap().to_owned(), None)
        };
        ok(&solve(&out_arg, 2, None, cwd));
        plant_users_files(&out);
        let before: Vec<Vec<u8>> = FRONT
            .iter()
            .map(|name| fs::read(out.join(name)).unwrap())
            .collect();
        let mut failures = 0;
        for step in 1..=MAX_STEPS {
            let run = solve(&out_arg, 3, Some(format!("fail-after:{step}")), cwd);
            match run.status.code() {
                Some(2) => {
                    failures += 1;
                    let message = stderr(&run);
                    assert!(message.contains("injected failure"), "{message}");
                    let after: Vec<Vec<u8>> = FRONT
                        .iter()
                        .map(|name| fs::read(out.join(name)).unwrap())
                        .collect();
                    assert_eq!(after, before, "{name}, step {step} changed a file");
                    assert_eq!(names(&base), set(&[".out.lock", "out"]), "{name} {step}");
                    assert_eq!(
                        names(&out),
                        set(&[
                            "front.csv",
                            "front.json",
                            "front.svg",
                            "notes.txt",
                            "report.html",
                            "sub"
                        ]),
                        "{name}, step {step}"
                    );
                }
                // Past the commit point nothing fails: the run completes.
                Some(0) => {
                    assert_eq!(one_runs_front(&out).1, 3);
                    break;
                }
                other => panic!("{name}, step {step}: {other:?} {}", stderr(&run)),
            }
        }
        assert!(
            failures >= 3,
            "{name}: {failures} steps before the commit point"
        );
        users_files_are_there(&out);
    }
}

/// Reads the three files relative to one open folder, as a careful reader
/// does: the folder it opened is one run's (or is being emptied, and then
/// a file is missing).
fn read_through_folder(dir: &Path) -> Option<[Vec<u8>; 3]> {
    use rustix::fs::{Mode, OFlags, open, openat};
    let folder = open(dir, OFlags::RDONLY | OFlags::DIRECTORY, Mode::empty()).ok()?;
    let read = |name: &str| -> Option<Vec<u8>> {
        let fd = openat(&folder, name, OFlags::RDONLY, Mode::empty()).ok()?;
        let mut bytes = Vec::new();
        fs::File::from(fd).read_to_end(&mut bytes).ok()?;
        Some(bytes)
    };
    Some([read("front.json")?, read("front.csv")?, read("front.svg")?])
}

#[test]
fn concurrent_solves_into_one_folder_each_land_whole() {
    const WRITERS: usize = 8;
    const ROUNDS: usize = 12;
    let base = scratch("concurrent");
    let out = base.join("out");
    ok(&solve(out.to_str().unwrap(), 2, None, None));
    let done = AtomicBool::new(false);
    let observed = AtomicUsize::new(0);
    /// Stops the reader however the writers' loop ends, a failed assertion
    /// included: otherwise the scope would wait for the reader for ever.
    struct StopOnDrop<'a>(&'a AtomicBool);
    impl Drop for StopOnDrop<'_> {
        fn drop(&mut self) {
            self.0.store(true, Ordering::Relaxed);
        }
    }
    std::thread::scope(|scope| {
        let stop = StopOnDrop(&done);
        let reader = scope.spawn(|| {
            while !done.load(Ordering::Relaxed) {
                if let Some([json, csv, svg]) = read_through_folder(&out) {
                    let [a, b, c] = run_ids(&json, &csv, &svg);
                    assert!(a == b && b == c, "a reader saw a mixed set: {a} {b} {c}");
                    observed.fetch_add(1, Ordering::Relaxed);
                }
            }
        });
        let mut ids = BTreeSet::new();
        for round in 0..ROUNDS {
            let runs: Vec<Output> = std::thread::scope(|writers| {
                let handles: Vec<_> = (0..WRITERS)
                    .map(|k| {
                        let out: PathBuf = out.clone();
                        writers.spawn(move || solve(out.to_str().unwrap(), 2 + k, None, None))
                    })
                    .collect();
                handles.into_iter().map(|h| h.join().unwrap()).collect()
            });
            runs.iter().for_each(ok);
            let (id, points) = one_runs_front(&out);
            assert!((2..2 + WRITERS).contains(&points), "round {round}");
            assert!(ids.insert(id), "round {round} left an earlier round's set");
            assert_eq!(names(&base), set(&[".out.lock", "out"]), "round {round}");
            assert_eq!(names(&out), set(&FRONT), "round {round}");
        }
        drop(stop);
        reader.join().unwrap();
    });
    assert!(
        observed.load(Ordering::Relaxed) > 0,
        "the reader saw nothing"
    );
}
