//! The cost of `report.html` for the shipped example's 30-point front,
//! against which `solve` itself takes a few milliseconds
//! (`benches/solver.rs`, `front/*`).
//!
//! * `report/html`: the whole page, from the solution to the string.
//! * `report/figures_of_one_design`: the page of a one-point front, which
//!   draws one design's heat maps, root loci and gust response.
//! * `report/numbers_only`: the page with no figures (an empty front), the
//!   floor the figures add to.
//! * `report/commit_four_files`: front.json, front.csv, front.svg and
//!   report.html, already rendered, put in place as `solve` does (lock,
//!   recovery of earlier runs, every file and folder synced, one atomic
//!   swap), in memory (`/dev/shm`, where benches/peer/side_by_side.py
//!   writes; the system's temporary folder where there is none): the part
//!   of a `solve` process no solver speed removes. On a disk, the syncs
//!   cost far more (some 25 ms on an ext4 virtual disk).
//!
//! `cargo bench --bench report -- --warm-up-time 1 --measurement-time 3`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use optimizer::problem::Problem;
use optimizer::{SolveSettings, Status};
use report::front::{front_csv, front_json};
use report::html::{from_solution, report_html};
use report::plot::front_svg;

const PROBLEM: &str = "problems/container-8x8x20.toml";

fn bench(c: &mut Criterion) {
    let problem = Problem::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join(PROBLEM))
        .expect("the shipped example parses");
    let solution = optimizer::solve(&problem, &SolveSettings::for_problem(&problem), &|_, _| {})
        .expect("the example solves");
    assert_eq!(solution.status, Status::Optimal);
    let page = report_html(&from_solution(&problem, &solution)).unwrap();
    assert_eq!(page.matches("data-point=").count(), solution.points.len());

    let mut one = solution.clone();
    one.points.truncate(1);
    let mut none = solution.clone();
    none.points.clear();

    let mut group = c.benchmark_group("report");
    group.bench_function("html", |b| {
        b.iter(|| report_html(&from_solution(&problem, black_box(&solution))).unwrap())
    });
    group.bench_function("figures_of_one_design", |b| {
        b.iter(|| report_html(&from_solution(&problem, black_box(&one))).unwrap())
    });
    group.bench_function("numbers_only", |b| {
        b.iter(|| report_html(&from_solution(&problem, black_box(&none))).unwrap())
    });
    let files = vec![
        ("front.json", front_json(&problem, &solution)),
        ("front.csv", front_csv(&problem, &solution)),
        (
            "front.svg",
            front_svg(&problem, &solution).unwrap().into_bytes(),
        ),
        ("report.html", page.into_bytes()),
    ];
    let shm = Path::new("/dev/shm");
    let root = if shm.is_dir() {
        tempfile::tempdir_in(shm)
    } else {
        tempfile::tempdir()
    }
    .expect("a temporary folder");
    let out = root.path().join("out");
    group.bench_function("commit_four_files", |b| {
        b.iter(|| report::replace_files(&out, black_box(&files)).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
