use std::hint::black_box;
use std::path::Path;
use criterion::{Criterion, criterion_group, criterion_main};
use optimizer::problem::Problem;
use optimizer::SolveSettings;

fn bench(c: &mut Criterion) {
    let problem = Problem::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/container-8x8x20.toml")).unwrap();
    let settings = SolveSettings::for_problem(&problem);
    let mut group = c.benchmark_group("case");
    group.bench_function("lightest_design", |b| b.iter(|| optimizer::lightest_design(black_box(&problem), &settings).unwrap().is_ok()));
    group.bench_function("design_at_weight", |b| b.iter(|| optimizer::design_at_weight(black_box(&problem), &settings, 0.05).unwrap().is_some()));
    group.bench_function("from_table", |b| { let t = optimizer::problem::parse_table(include_str!("../problems/container-8x8x20.toml")).unwrap(); b.iter(|| Problem::from_table(black_box(&t.clone())).unwrap())});
    group.finish();
}
criterion_group!(benches, bench);
criterion_main!(benches);
