//! Trade-study speed: a fixed 200-case lightest-wheel study around the
//! shipped example (`benches/studies/around-example.toml`: load weights
//! 5000–20000 lbf, D/W ranges, cable ranges).
//!
//! * `study/run_200`: the whole run as `slungwheel study` does it — every
//!   case validated, sized on all cores and its row appended to a fresh
//!   progress record — reported in cases per second.
//! * `study/solve_one_thread_200`: the same 200 cases sized one after
//!   another on one thread: the solver's cost per case.
//! * `study/overhead_200`: everything per case but the solver (the
//!   case's problem built from the parsed base and validated, the row
//!   rendered), on one thread.
//!
//! `cargo bench --bench study -- --warm-up-time 1 --measurement-time 5`.

use std::hint::black_box;
use std::path::Path;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use study::progress::Progress;
use study::run::run_shard;
use study::solve::solve_case;
use study::{Outcome, Shard, Study};

const STUDY: &str = "benches/studies/around-example.toml";
const CASES: u64 = 200;

fn study() -> Study {
    let study = Study::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join(STUDY))
        .expect("the bench study is valid");
    assert_eq!(study.cases.count(), CASES);
    study
}

fn render(study: &Study) -> impl Fn(u64, &Outcome) -> String + Sync + '_ {
    |case, outcome| {
        report::study::study_csv_row(
            case,
            &study.cells(case),
            outcome,
            study.weights.len(),
            study.units(),
        )
    }
}

fn bench(c: &mut Criterion) {
    let study = study();
    let render = render(&study);
    let mut group = c.benchmark_group("study");
    group.throughput(Throughput::Elements(CASES));
    group.sample_size(10);

    // Checked once: every case has a row, and most are feasible (the
    // bench measures sizing, not quick refusals).
    let dir = tempfile::tempdir().unwrap();
    let (mut record, done) = Progress::open(dir.path(), &study, Shard::WHOLE).unwrap();
    let rows = run_shard(&study, Shard::WHOLE, done, &mut record, &render, &|_, _| {}).unwrap();
    assert_eq!(rows.len() as u64, CASES);
    let feasible = rows
        .values()
        .filter(|row| row.contains(",feasible,"))
        .count();
    assert!(feasible > 150, "{feasible} of {CASES} feasible");

    group.bench_function("run_200", |b| {
        b.iter_batched(
            || {
                let dir = tempfile::tempdir().unwrap();
                let (record, done) = Progress::open(dir.path(), &study, Shard::WHOLE).unwrap();
                (dir, record, done)
            },
            |(dir, mut record, done)| {
                study.validate_cases(Shard::WHOLE).unwrap();
                let rows = run_shard(&study, Shard::WHOLE, done, &mut record, &render, &|_, _| {})
                    .unwrap();
                (dir, black_box(rows))
            },
            BatchSize::PerIteration,
        )
    });

    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let problems: Vec<_> = (0..CASES)
        .map(|case| study.problem(case).unwrap())
        .collect();
    group.bench_function("solve_one_thread_200", |b| {
        b.iter(|| {
            one_thread.install(|| {
                for problem in &problems {
                    black_box(solve_case(problem, &study.weights).unwrap());
                }
            })
        })
    });

    let outcome = solve_case(&problems[0], &study.weights).unwrap();
    group.bench_function("overhead_200", |b| {
        b.iter(|| {
            for case in 0..CASES {
                black_box(study.problem(case).unwrap());
                black_box(render(case, &outcome));
            }
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
