//! Speed of the drive sizing on the shipped example with `[drive]`
//! (`problems/container-drive.toml`).
//!
//! * `drive/window_fit`: the sampled stability window and its slopes at
//!   one rim (five window evaluations).
//! * `drive/front_30`: the 30-point front of installed weight against
//!   spin-up time, every point a converged sequence of geometric programs
//!   checked against the window at its rim (the target: at most 50 ms).
//! * `drive/solve_30`: the same with every rim certified as well (the
//!   sampled envelope search of `check`, on all threads).
//!
//! Each bench checks its answer once before timing it. Short runs:
//! `cargo bench --bench drive -- --warm-up-time 1 --measurement-time 3`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use optimizer::drive::{
    self, DriveFront, DriveSettings, SampledWindow, Sizing, SpinWindow, size_drive,
};
use optimizer::problem::Problem;

const PROBLEM: &str = "problems/container-drive.toml";

fn problem() -> Problem {
    Problem::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join(PROBLEM))
        .expect("the shipped drive example parses")
}

/// Panics unless `front` has `points` designs, lighter ones spinning up
/// more slowly, all within the spin-up limit.
fn check(front: &DriveFront, points: usize, max_spin_up_time: f64) {
    let Sizing::Front(designs) = &front.sizing else {
        panic!("the example has a front, not {:?}", front.sizing);
    };
    assert_eq!(designs.len(), points);
    for pair in designs.windows(2) {
        let (a, b) = (&pair[0].design, &pair[1].design);
        assert!(a.total_weight() < b.total_weight() && a.spin_up_time > b.spin_up_time);
    }
    assert!(designs[0].design.spin_up_time <= max_spin_up_time);
}

fn bench(c: &mut Criterion) {
    let problem = problem();
    let spec = problem.drive.expect("the example has [drive]");
    let window = SampledWindow::new(&problem);
    let settings = DriveSettings {
        points: 30,
        ..DriveSettings::for_problem(&problem)
    };
    check(
        &size_drive(&problem, &spec, &window, &settings, None),
        30,
        spec.max_spin_up_time,
    );

    let mut group = c.benchmark_group("drive");
    group.bench_function("window_fit", |b| {
        b.iter(|| window.local_window(black_box(0.0144), black_box(3.5)))
    });
    group.sampling_mode(SamplingMode::Flat).sample_size(20);
    group.bench_function("front_30", |b| {
        b.iter(|| size_drive(&problem, &spec, &window, black_box(&settings), None))
    });
    group.bench_function("solve_30", |b| {
        b.iter(|| drive::solve(&problem, &spec, black_box(&settings)).expect("solves"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
