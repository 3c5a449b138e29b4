//! Speed of the coupled model of a wheel about any axis
//! (`model::coupled`), on the shipped example (`problems/container-8x8x20.toml`)
//! with a 1000 lbf, 3.5 ft disk at 30 rad/s tilted 20° toward yaw and 10°
//! toward roll, at the envelope corner D/W 0.03, cable 60 ft:
//!
//! * `coupled/characteristic`: the degree-8 polynomial by its closed form,
//!   what the solver's inner loop will call;
//! * `coupled/decay_rate`: that polynomial and its roots, the decay rate;
//! * `coupled/cofactor_expansion`: the 10 × 10 determinant expanded by
//!   cofactors, the oracle the closed form is tested against, for scale.
//!
//! The closed form is checked against the expansion once before timing.
//! Short runs: `cargo bench --bench coupled -- --warm-up-time 1 --measurement-time 3`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use model::coupled::{CoupledMass, SpinAxis, coupled_characteristic, coupled_matrix};
use model::{Wheel, WheelShape};
use optimizer::problem::Problem;

const PROBLEM: &str = "problems/container-8x8x20.toml";

fn bench(c: &mut Criterion) {
    let problem = Problem::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join(PROBLEM))
        .expect("the shipped example parses");
    let system = problem.system;
    let disk = Wheel {
        shape: WheelShape::Disk,
        fraction: 1000.0 / system.load.weight,
        radius: 3.5,
        spin: 30.0,
    };
    let axis = SpinAxis::tilt(20.0, 10.0).expect("finite angles");
    let mass = CoupledMass::new(&system, &disk, &axis);
    let flight = system.flight(problem.envelope.drag_to_weight.lo);
    let l = problem.envelope.cable_length.lo;

    let p = coupled_characteristic(&mass, &flight, l);
    let expanded = coupled_matrix(&mass, &flight, l).determinant().coeffs;
    let factor = mass.inertia[0][0] / l;
    let offset = expanded.len() - 11;
    assert!(
        expanded[..offset]
            .iter()
            .all(|&c| c.abs() < 1e-12 * expanded[offset].abs())
    );
    for (k, c) in p.iter().enumerate() {
        let wanted = expanded[offset + k] / factor;
        assert!(
            (c - wanted).abs() <= 1e-12 * wanted.abs(),
            "a{k}: {c:e} vs {wanted:e}"
        );
    }

    let mut group = c.benchmark_group("coupled");
    group.bench_function("characteristic", |b| {
        b.iter(|| coupled_characteristic(black_box(&mass), black_box(&flight), black_box(l)))
    });
    group.bench_function("decay_rate", |b| {
        b.iter(|| {
            stability::decay_rate(&coupled_characteristic(
                black_box(&mass),
                black_box(&flight),
                black_box(l),
            ))
        })
    });
    group.bench_function("cofactor_expansion", |b| {
        b.iter(|| coupled_matrix(black_box(&mass), black_box(&flight), black_box(l)).determinant())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
