//! The cost of `report.html` for the shipped example's 30-point front,
//! against which `solve` itself takes a few milliseconds
//! (`benches/solver.rs`, `front/*`).
//!
//! * `report/html`: the whole page, from the solution to the string.
//! * `report/figures_of_one_design`: the page of a one-point front, which
//!   draws one design's heat maps, root loci and gust response.
//! * `report/numbers_only`: the page with no figures (an empty front), the
//!   floor the figures add to.
//!
//! `cargo bench --bench report -- --warm-up-time 1 --measurement-time 3`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use optimizer::problem::Problem;
use optimizer::{SolveSettings, Status};
use report::html::{from_solution, report_html};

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
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
