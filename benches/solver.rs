//! Solver speed, from one margin evaluation up to the whole Pareto front
//! of the 8×8×20 ft container (`problems/container-8x8x20.toml`).
//!
//! * `margin/*`: one evaluation at one envelope point, as the solver's
//!   inner loop makes it (the flight condition already worked out), and
//!   one proof of a mode's requirement over the continuous envelope.
//! * `envelope/*`: one design's worst case over the continuous envelope,
//!   on the default 21×11 grid.
//! * `design/*`: one certified minimum-energy design at a fixed wheel weight.
//! * `front/*`: the whole 30-point front, on one thread and on all.
//! * `front_points/*`, `front_grid/*`: how the front grows with the number
//!   of points and with the solver's envelope grid, on one thread so that
//!   the numbers count work rather than parallel speed-up.
//! * `front_kind/*`: the 30-point front, on all threads, with the lateral
//!   requirement stated as η (the example's), as a decay rate and as a
//!   damping ratio: what each kind of proof costs.
//!
//! Every bench checks its answer once before timing it, so that a fast
//! wrong answer fails instead of passing. Short runs while developing:
//! `cargo bench --bench solver -- --warm-up-time 1 --measurement-time 3`.

use std::hint::black_box;
use std::path::Path;

use criterion::measurement::WallTime;
use criterion::{
    BenchmarkGroup, BenchmarkId, Criterion, SamplingMode, criterion_group, criterion_main,
};
use model::family::{self, AeroConstants, Inertias};
use model::{FlightCondition, MassProperties, Mode, Scales, Wheel};
use optimizer::envelope::{self, EnvelopePoint, GridSize};
use optimizer::margins::DesignMargins;
use optimizer::problem::Problem;
use optimizer::proof::Prover;
use optimizer::requirement::Kind;
use optimizer::spin::feasible_spins;
use optimizer::{Solution, SolveSettings, Status};
use stability::quartic_eta;

const PROBLEM: &str = "problems/container-8x8x20.toml";
/// The lightest feasible wheel of [`PROBLEM`], lbf (tests/optima.rs checks
/// it against an independent nested solve).
const LIGHTEST_WHEEL: f64 = 138.37;
/// Slack allowed below a required margin: rounding, not a looser margin.
const MARGIN_ROUNDING: f64 = 1e-9;

fn problem() -> Problem {
    Problem::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join(PROBLEM))
        .expect("the shipped example parses")
}

/// Required η of each mode.
fn required(problem: &Problem, mode: Mode) -> f64 {
    problem
        .stability
        .of(mode)
        .get(Kind::Hurwitz)
        .expect("the example uses hurwitz margins")
        .value
}

/// A rayon pool of `threads` threads (`None`: one per core); whatever
/// `solve` runs in parallel stays inside the pool it is installed in.
fn pool(threads: Option<usize>) -> rayon::ThreadPool {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        builder = builder.num_threads(n);
    }
    builder.build().expect("rayon pool starts")
}

fn solve(problem: &Problem, settings: &SolveSettings) -> Solution {
    optimizer::solve(problem, settings, &|_, _| {}).expect("the solver supports the example")
}

/// Panics unless `solution` is the front `settings` asked for: optimal,
/// every point there, lightest wheel first and where it should be, energy
/// falling as weight rises, every certified margin meeting its requirement.
fn check_front(problem: &Problem, settings: &SolveSettings, solution: &Solution) {
    assert_eq!(solution.status, Status::Optimal);
    let points = &solution.points;
    assert_eq!(points.len(), settings.points, "front points");
    let lightest = points[0].wheel_weight;
    assert!(
        (lightest / LIGHTEST_WHEEL - 1.0).abs() <= 0.01,
        "lightest wheel {lightest} lbf, expected {LIGHTEST_WHEEL} lbf within 1%"
    );
    for pair in points.windows(2) {
        assert!(pair[0].wheel_weight < pair[1].wheel_weight);
        assert!(pair[0].spin_energy > pair[1].spin_energy);
    }
    for point in points {
        for mode in Mode::ALL {
            let margin = point.mode(mode).eta.value;
            assert!(
                margin >= required(problem, mode) - MARGIN_ROUNDING,
                "{} margin {margin} at W1 = {}",
                mode.name(),
                point.wheel_weight
            );
        }
    }
}

/// The lightest design of the front, where the lateral margin is active:
/// the operating point of the smaller benches.
struct Design {
    wheel: Wheel,
    mass: MassProperties,
    /// Each mode's certified worst case.
    worst: [EnvelopePoint; 2],
}

fn lightest_design(problem: &Problem) -> Design {
    let settings = SolveSettings::for_problem(problem);
    let solution = solve(problem, &settings);
    check_front(problem, &settings, &solution);
    let point = &solution.points[0];
    Design {
        wheel: point.wheel,
        mass: problem.system.mass(&point.wheel),
        worst: Mode::ALL.map(|mode| point.mode(mode).eta),
    }
}

fn eta(mode: Mode, mass: &MassProperties, flight: &FlightCondition, cable_length: f64) -> f64 {
    quartic_eta(&model::quartic(mode, mass, flight, cable_length))
}

/// (a) One margin evaluation at one envelope point: each mode's η at its
/// worst case, the spins meeting the lateral requirement there, and the
/// proof of each mode's requirement over the whole envelope.
fn margin(c: &mut Criterion) {
    let problem = problem();
    let design = lightest_design(&problem);
    let mut group = c.benchmark_group("margin");
    for (mode, worst) in Mode::ALL.into_iter().zip(design.worst) {
        let flight = problem.system.flight(worst.drag_to_weight);
        let l = worst.cable_length;
        let value = eta(mode, &design.mass, &flight, l);
        assert!(
            (value - worst.value).abs() <= 1e-12,
            "{} η {value}, the front says {}",
            mode.name(),
            worst.value
        );
        assert!(value >= required(&problem, mode) - MARGIN_ROUNDING);
        let quartic = match mode {
            Mode::Lateral => model::lateral_quartic,
            Mode::Longitudinal => model::longitudinal_quartic,
        };
        group.bench_function(format!("{}_eta", mode.name()), |b| {
            b.iter(|| {
                quartic_eta(&quartic(
                    black_box(&design.mass),
                    black_box(&flight),
                    black_box(l),
                ))
            })
        });
    }

    // The spins meeting the lateral requirement at the critical point, in
    // the load's units, as the solver computes them.
    let [worst, _] = design.worst;
    let scales = Scales::natural(&problem.system);
    let aero = AeroConstants::new(&problem.system, &scales);
    let inertias: Inertias<f64> = family::inertias(
        &problem.system,
        design.wheel.shape,
        design.wheel.fraction,
        design.wheel.radius,
        &scales,
    );
    let flight = FlightCondition::new(&aero, worst.drag_to_weight);
    let u = scales.length / worst.cable_length;
    let region = problem.stability.lateral.list[0].region(&scales);
    let spins = feasible_spins(&inertias, &flight, u, &region);
    // The design spins as slowly as the margin allows at its critical point.
    let h = inertias.polar * design.wheel.spin * scales.time;
    let s = h * h / inertias.roll;
    let lowest = spins.min().expect("the design's spin is in the set");
    assert!(
        (lowest / s - 1.0).abs() <= 1e-6,
        "spins {spins:?}, design s = {s}"
    );
    group.bench_function("lateral_spin_set", |b| {
        b.iter(|| {
            feasible_spins(
                black_box(&inertias),
                black_box(&flight),
                black_box(u),
                black_box(&region),
            )
        })
    });

    let prover = Prover::new(&problem.system, &problem.envelope);
    let enclosed = prover.enclose(&design.wheel);
    for mode in Mode::ALL {
        let region = problem.stability.of(mode).list[0].region(prover.scales());
        assert!(prover.prove(mode, &enclosed, &region).proven());
        group.bench_function(format!("proof/{}", mode.name()), |b| {
            b.iter(|| prover.prove(mode, black_box(&enclosed), &region))
        });
    }
    group.finish();
}

/// (b) One design's sampled worst case over the envelope, default grid
/// (`minimize`), and confirmed on a grid ten times denser
/// (`minimize_dense`, which the proofs make unnecessary).
fn worst_case(c: &mut Criterion) {
    let problem = problem();
    let design = lightest_design(&problem);
    let grid = GridSize::default();
    let margins = DesignMargins::new(&problem.system, &design.wheel);
    let mut group = c.benchmark_group("envelope");
    for (mode, reported) in Mode::ALL.into_iter().zip(design.worst) {
        let f = margins.along(mode, Kind::Hurwitz);
        let limits = envelope::minimize_on_cable_limits(&problem.envelope, grid.drag_to_weight, &f);
        let search = envelope::minimize(&problem.envelope, grid, &f);
        let dense = envelope::minimize_dense(&problem.envelope, grid, &f);
        // The search on the cable limits is what `solve` reported for this
        // wheel (the wheel's spin, rounded to rad/s, moves the value by
        // rounding only); the whole-envelope searches find the same worst
        // case, and the denser one can only find a lower one.
        assert_eq!(
            (limits.point.drag_to_weight, limits.point.cable_length),
            (reported.drag_to_weight, reported.cable_length),
            "{} worst case",
            mode.name()
        );
        assert!((limits.point.value - reported.value).abs() <= 1e-12 * reported.value.abs());
        assert!((search.point.value - limits.point.value).abs() <= 1e-12 * reported.value.abs());
        assert!(dense.point.value <= search.point.value);
        assert!(search.point.value - dense.point.value <= 1e-9);
        assert!(search.evaluations > grid.points() as u64);
        group.bench_function(format!("minimize_on_cable_limits/{}", mode.name()), |b| {
            b.iter(|| {
                envelope::minimize_on_cable_limits(&problem.envelope, grid.drag_to_weight, &f)
            })
        });
        group.bench_function(format!("minimize/{}", mode.name()), |b| {
            b.iter(|| envelope::minimize(&problem.envelope, black_box(grid), &f))
        });
        group.bench_function(format!("minimize_dense/{}", mode.name()), |b| {
            b.iter(|| envelope::minimize_dense(&problem.envelope, black_box(grid), &f))
        });
    }
    group.finish();
}

/// Groups of solves, a millisecond or more each: flat sampling and fewer
/// samples than criterion's default of 100.
fn solve_group<'c>(c: &'c mut Criterion, name: &str) -> BenchmarkGroup<'c, WallTime> {
    let mut group = c.benchmark_group(name);
    group.sampling_mode(SamplingMode::Flat).sample_size(20);
    group
}

/// Checks the front of `settings` once on `threads`, then times it there.
fn bench_front(
    group: &mut BenchmarkGroup<'_, WallTime>,
    id: BenchmarkId,
    problem: &Problem,
    settings: &SolveSettings,
    threads: Option<usize>,
) {
    let pool = pool(threads);
    check_front(
        problem,
        settings,
        &pool.install(|| solve(problem, settings)),
    );
    group.bench_function(id, |b| {
        b.iter(|| pool.install(|| solve(problem, black_box(settings))))
    });
}

/// (c) One certified minimum-energy design at a fixed wheel weight, the
/// middle of the front, on one thread: the exchange method started from
/// the envelope's corners, then the certificate on the dense grid.
fn design(c: &mut Criterion) {
    let problem = problem();
    let settings = SolveSettings::for_problem(&problem);
    let front = solve(&problem, &settings);
    check_front(&problem, &settings, &front);
    let expected = &front.points[front.points.len() / 2];
    let fraction = expected.wheel.fraction;
    let pool = pool(Some(1));
    let at_weight = || {
        optimizer::design_at_weight(&problem, black_box(&settings), black_box(fraction))
            .expect("the solver supports the example")
    };
    let design = pool
        .install(at_weight)
        .expect("a weight on the front has a design");
    assert!(
        (design.spin_energy / expected.spin_energy - 1.0).abs() <= 1e-6,
        "energy {} at W1 = {}, the front says {}",
        design.spin_energy,
        design.wheel_weight,
        expected.spin_energy
    );
    for mode in Mode::ALL {
        assert!(design.mode(mode).eta.value >= required(&problem, mode) - MARGIN_ROUNDING);
    }
    let mut group = solve_group(c, "design");
    group.bench_function(BenchmarkId::new("at_weight", "threads/1"), |b| {
        b.iter(|| pool.install(at_weight))
    });
    group.finish();
}

/// (d) The whole front of the example, on one thread and on all.
fn front(c: &mut Criterion) {
    let problem = problem();
    let settings = SolveSettings::for_problem(&problem);
    let mut group = solve_group(c, "front");
    for (label, threads) in [("1", Some(1)), ("all", None)] {
        bench_front(
            &mut group,
            BenchmarkId::new("threads", label),
            &problem,
            &settings,
            threads,
        );
    }
    group.finish();
}

/// (e) The front on one thread as the number of points and the solver's
/// envelope grid grow.
fn scaling(c: &mut Criterion) {
    let problem = problem();
    let defaults = SolveSettings::for_problem(&problem);

    let mut group = solve_group(c, "front_points");
    for points in [10, 30, 100] {
        let settings = SolveSettings {
            points,
            ..defaults.clone()
        };
        let id = BenchmarkId::from_parameter(points);
        bench_front(&mut group, id, &problem, &settings, Some(1));
    }
    group.finish();

    let mut group = solve_group(c, "front_grid");
    for (drag_to_weight, cable_length) in [(11, 6), (21, 11), (41, 21)] {
        let grid = GridSize {
            drag_to_weight,
            cable_length,
        };
        let settings = SolveSettings {
            grid,
            ..defaults.clone()
        };
        let id = BenchmarkId::from_parameter(format!("{drag_to_weight}x{cable_length}"));
        bench_front(&mut group, id, &problem, &settings, Some(1));
    }
    group.finish();
}

/// The example with its lateral requirement replaced by `requirement`
/// (TOML inline-table contents).
fn with_lateral(requirement: &str) -> Problem {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(PROBLEM))
        .expect("the shipped example is readable");
    let stated = "lateral = { hurwitz = 0.01 }";
    assert!(
        text.contains(stated),
        "the example states its lateral requirement"
    );
    let edited = text.replace(stated, &format!("lateral = {{ {requirement} }}"));
    Problem::from_toml_str(&edited).expect("the edited example parses")
}

/// (f) The front under each kind of lateral requirement. Each answer is
/// checked once: optimal, 30 points, energy falling with weight, and every
/// point's lateral requirement proven.
fn kinds(c: &mut Criterion) {
    let mut group = solve_group(c, "front_kind");
    group.sample_size(10);
    for (label, requirement) in [
        ("hurwitz", "hurwitz = 0.01"),
        ("decay_rate", "decay_rate = 0.0025"),
        ("damping", "damping = 0.003"),
    ] {
        let problem = with_lateral(requirement);
        let settings = SolveSettings::for_problem(&problem);
        let solution = solve(&problem, &settings);
        assert_eq!(solution.status, Status::Optimal, "{label}");
        assert_eq!(solution.points.len(), settings.points, "{label}");
        for pair in solution.points.windows(2) {
            assert!(pair[0].spin_energy > pair[1].spin_energy, "{label}");
        }
        for point in &solution.points {
            assert!(
                point.lateral.checks.iter().all(|c| c.proof().is_some()),
                "{label}: W1 = {} not proven",
                point.wheel_weight
            );
        }
        group.bench_function(label, |b| b.iter(|| solve(&problem, black_box(&settings))));
    }
    group.finish();
}

criterion_group!(benches, margin, worst_case, design, front, scaling, kinds);
criterion_main!(benches);
