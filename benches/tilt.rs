//! Speed of a front whose spin axis is a design variable: the shipped
//! tilted container (`problems/container-tilted.toml`, a coupled decay
//! rate of 2e-4 1/s, tilts of ±30° toward yaw and ±40° toward roll),
//! 30 points, on all threads.
//!
//! The answer is checked once before timing: optimal, 30 points, energy
//! falling as weight rises, every point's coupled decay rate meeting the
//! requirement (sampled, as the solver certifies off the pitch axis).
//! Run: `cargo bench --bench tilt -- --warm-up-time 1 --measurement-time 20`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use optimizer::problem::Problem;
use optimizer::{Solution, SolveSettings, Status};

const PROBLEM: &str = "problems/container-tilted.toml";

fn solve(problem: &Problem, settings: &SolveSettings) -> Solution {
    optimizer::solve(problem, settings, &|_, _| {}).expect("the solver supports the example")
}

fn bench(c: &mut Criterion) {
    let problem = Problem::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join(PROBLEM))
        .expect("the shipped tilted example parses");
    let settings = SolveSettings::for_problem(&problem);
    let required = problem
        .stability
        .coupled
        .as_ref()
        .and_then(|c| c.list.first())
        .expect("the example states a coupled requirement")
        .value;
    let solution = solve(&problem, &settings);
    assert_eq!(solution.status, Status::Optimal);
    assert_eq!(solution.points.len(), 30);
    for pair in solution.points.windows(2) {
        assert!(pair[0].wheel_weight < pair[1].wheel_weight);
        assert!(pair[0].spin_energy > pair[1].spin_energy);
    }
    for point in &solution.points {
        let coupled = point.coupled.as_ref().expect("a coupled report");
        assert!(coupled.holds() && coupled.decay_rate.value >= required);
    }
    let mut group = c.benchmark_group("tilt");
    group.sampling_mode(SamplingMode::Flat).sample_size(10);
    group.bench_function("front_30", |b| {
        b.iter(|| solve(black_box(&problem), &settings))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
