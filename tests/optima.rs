//! The front's optima, checked against oracles that share nothing with the
//! solver: every point's energy against a brute-force nested 1-D solve
//! written here (radius scan, bisection on spin, dense envelope grids), its
//! feasibility on a grid ten times denser than the solver's, and the
//! paper's closed-form stability bounds (docs/physics.md, Eqs. 6–7).

use model::{FlightCondition, Mode, SlungLoad, Wheel};
use optimizer::envelope::GridSize;
use optimizer::problem::Problem;
use optimizer::{Solution, SolveSettings, Status, solve};
use stability::quartic_eta;

const EXAMPLES: [&str; 2] = [
    "problems/container-8x8x20.toml",
    "problems/container-si.toml",
];

fn example(path: &str) -> Problem {
    Problem::from_file(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(path)
            .as_path(),
    )
    .expect("shipped example parses")
}

fn solved(problem: &Problem) -> Solution {
    solve(problem, &SolveSettings::for_problem(problem), &|_, _| {}).expect("solver starts")
}

fn hurwitz(req: &optimizer::requirement::ModeRequirements) -> f64 {
    req.get(optimizer::requirement::Kind::Hurwitz)
        .expect("examples use hurwitz margins")
        .value
}

fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

/// Brute-force worst case of a mode's η over the envelope: a grid, then
/// two rounds of zooming a finer grid around its lowest point.
fn worst_eta(problem: &Problem, wheel: &Wheel, mode: Mode) -> f64 {
    let system = &problem.system;
    let mass = system.mass(wheel);
    let eta =
        |delta: f64, l: f64| quartic_eta(&model::quartic(mode, &mass, &system.flight(delta), l));
    let (mut d, mut l) = (
        problem.envelope.drag_to_weight,
        problem.envelope.cable_length,
    );
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let (ds, ls) = (linspace(d.lo, d.hi, 25), linspace(l.lo, l.hi, 25));
        let (mut bi, mut bj) = (0, 0);
        for (i, &x) in ds.iter().enumerate() {
            for (j, &y) in ls.iter().enumerate() {
                let v = eta(x, y);
                if v < best {
                    best = v;
                    (bi, bj) = (i, j);
                }
            }
        }
        d.lo = ds[bi.saturating_sub(1)];
        d.hi = ds[(bi + 1).min(24)];
        l.lo = ls[bj.saturating_sub(1)];
        l.hi = ls[(bj + 1).min(24)];
    }
    best
}

/// The least spin energy at weight fraction `w`, by brute force: for each
/// radius of a scan (then a golden-section zoom around the best), the
/// smallest spin whose worst lateral margin meets the requirement, found
/// by a log scan of spins and bisection, within the tip-speed limit.
fn brute_force_energy(problem: &Problem, fraction: f64) -> f64 {
    let c_lat = hurwitz(&problem.stability.lateral);
    let c_lon = hurwitz(&problem.stability.longitudinal);
    let bounds = &problem.wheel;
    let wheel = |r: f64, spin: f64| Wheel {
        shape: bounds.shape,
        fraction,
        radius: r,
        spin,
    };
    let energy_at = |r: f64| -> f64 {
        if worst_eta(problem, &wheel(r, 0.0), Mode::Longitudinal) < c_lon {
            return f64::INFINITY;
        }
        let max_spin = bounds.max_tip_speed / r;
        let ok = |spin: f64| worst_eta(problem, &wheel(r, spin), Mode::Lateral) >= c_lat;
        let c1 = problem.system.mass(&wheel(r, 0.0)).c1;
        if ok(0.0) {
            return 0.0;
        }
        // The lowest feasible spin of a log scan brackets the cheapest one.
        let scan: Vec<f64> = (0..=120)
            .map(|k| max_spin * 10f64.powf(-6.0 + 6.0 * k as f64 / 120.0))
            .collect();
        let Some(k) = scan.iter().position(|&s| ok(s)) else {
            return f64::INFINITY;
        };
        let (mut lo, mut hi) = (if k == 0 { 0.0 } else { scan[k - 1] }, scan[k]);
        while hi - lo > 1e-13 * hi {
            let mid = 0.5 * (lo + hi);
            if ok(mid) { hi = mid } else { lo = mid }
        }
        0.5 * c1 * hi * hi
    };
    let radii = linspace(bounds.radius.lo, bounds.radius.hi, 21);
    let energies: Vec<f64> = radii.iter().map(|&r| energy_at(r)).collect();
    let k = (0..radii.len())
        .min_by(|&a, &b| energies[a].total_cmp(&energies[b]))
        .unwrap();
    let (mut a, mut b) = (
        radii[k.saturating_sub(1)],
        radii[(k + 1).min(radii.len() - 1)],
    );
    let mut best = energies[k];
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    while b - a > 1e-9 * b {
        let (x1, x2) = (b - ratio * (b - a), a + ratio * (b - a));
        let (f1, f2) = (energy_at(x1), energy_at(x2));
        best = best.min(f1).min(f2);
        if f1 < f2 { b = x2 } else { a = x1 }
    }
    best.min(energy_at(a)).min(energy_at(b))
}

#[test]
fn every_front_energy_matches_an_independent_nested_solve() {
    for path in EXAMPLES {
        let problem = example(path);
        let solution = solved(&problem);
        assert_eq!(solution.status, Status::Optimal, "{path}");
        let mut largest_gap = 0.0_f64;
        for (i, point) in solution.points.iter().enumerate() {
            let expected = brute_force_energy(&problem, point.wheel.fraction);
            let gap = (point.spin_energy - expected).abs() / expected;
            largest_gap = largest_gap.max(gap);
            assert!(
                gap <= 1e-6,
                "{path} point {i} (W1 {}): solver E {} vs brute force {} (gap {gap:e})",
                point.wheel_weight,
                point.spin_energy,
                expected
            );
        }
        eprintln!("{path}: largest relative energy gap to the brute force {largest_gap:e}");
    }
}

#[test]
fn every_front_point_is_stable_on_a_grid_ten_times_denser_than_the_solver() {
    let dense = SolveSettings::default().grid.denser(10);
    for path in EXAMPLES {
        let problem = example(path);
        let solution = solved(&problem);
        let c_lat = hurwitz(&problem.stability.lateral);
        let c_lon = hurwitz(&problem.stability.longitudinal);
        let ds = linspace(
            problem.envelope.drag_to_weight.lo,
            problem.envelope.drag_to_weight.hi,
            dense.drag_to_weight,
        );
        let ls = linspace(
            problem.envelope.cable_length.lo,
            problem.envelope.cable_length.hi,
            dense.cable_length,
        );
        for point in &solution.points {
            let mass = problem.system.mass(&point.wheel);
            for &delta in &ds {
                let flight = problem.system.flight(delta);
                for &l in &ls {
                    let lat = model::lateral_quartic(&mass, &flight, l);
                    let lon = model::longitudinal_quartic(&mass, &flight, l);
                    // Eq. (5) itself: every coefficient positive and Δ3 > 0 …
                    for a in [lat, lon] {
                        assert!(
                            a.iter().all(|&x| x > 0.0),
                            "{path} W1 {}: {a:?}",
                            point.wheel_weight
                        );
                        assert!(a[3] * (a[1] * a[2] - a[0] * a[3]) - a[1] * a[1] * a[4] > 0.0);
                    }
                    // … and the required margins.
                    assert!(
                        quartic_eta(&lat) >= c_lat,
                        "{path} W1 {} at ({delta}, {l})",
                        point.wheel_weight
                    );
                    assert!(
                        quartic_eta(&lon) >= c_lon,
                        "{path} W1 {} at ({delta}, {l})",
                        point.wheel_weight
                    );
                }
            }
            // The certificate's worst case is no higher than what the grid saw.
            let cert = point.lateral.eta;
            let seen = worst_eta(&problem, &point.wheel, Mode::Lateral);
            assert!(
                cert.value <= seen + 1e-12,
                "{path}: certificate {} above brute force {seen}",
                cert.value
            );
        }
    }
}

/// The closed-form shortest stable cables (Eqs. 6 and 7
/// without their rounding), for a uniform box.
fn closed_form_lengths(system: &SlungLoad, wheel: &Wheel, flight: &FlightCondition) -> (f64, f64) {
    let aero = &system.aero;
    let mass = system.mass(wheel);
    let delta = flight.drag_to_weight;
    let secant = (1.0 + delta * delta).sqrt();
    let weight = system.load.weight;
    let lateral = secant * (-aero.cy_beta) * (mass.c_yaw / mass.m)
        / (aero.reference_length * aero.cn_beta * delta
            - aero.cy_beta * mass.h * mass.h / (mass.a_roll * weight));
    let longitudinal = (mass.b_pitch / mass.m)
        * secant
        * ((aero.cl_alpha + aero.cd) * delta * delta + 2.0 * aero.cd)
        / (-aero.reference_length * aero.cm_alpha * delta * (delta * delta + 2.0));
    (lateral, longitudinal)
}

#[test]
fn the_papers_closed_forms_agree_that_every_front_point_is_stable() {
    for path in EXAMPLES {
        let problem = example(path);
        let aero = &problem.system.aero;
        // Where the closed forms apply (docs/physics.md).
        assert!(
            -aero.cy_beta > aero.cd
                && aero.cn_beta > 0.0
                && aero.cl_alpha > 0.0
                && aero.cm_alpha < 0.0
        );
        let solution = solved(&problem);
        let d = problem.envelope.drag_to_weight;
        for point in &solution.points {
            for delta in linspace(d.lo, d.hi, 201) {
                let flight = problem.system.flight(delta);
                let (lateral, longitudinal) =
                    closed_form_lengths(&problem.system, &point.wheel, &flight);
                let shortest = problem.envelope.cable_length.lo;
                assert!(
                    lateral < shortest,
                    "{path} W1 {}: lateral needs {lateral} at D/W {delta}",
                    point.wheel_weight
                );
                assert!(
                    longitudinal < shortest,
                    "{path}: longitudinal needs {longitudinal} at D/W {delta}"
                );
            }
        }
    }
}

#[test]
fn the_front_runs_from_the_lightest_feasible_wheel_to_the_heaviest_allowed() {
    for path in EXAMPLES {
        let problem = example(path);
        let solution = solved(&problem);
        let points = &solution.points;
        assert_eq!(points.len(), problem.front.points, "{path}");
        let lightest = points[0].wheel.fraction;
        let heaviest = points.last().unwrap().wheel.fraction;
        assert!((heaviest - problem.wheel.weight_fraction.hi).abs() < 1e-15);
        // Lighter by 1e-6 (relative) is infeasible for every radius and spin
        // the brute force tries; the lightest itself is feasible.
        assert!(brute_force_energy(&problem, lightest).is_finite());
        assert!(
            brute_force_energy(&problem, lightest * (1.0 - 1e-6)).is_infinite(),
            "{path}"
        );
        // Non-dominated: heavier wheels need strictly less energy.
        for pair in points.windows(2) {
            assert!(
                pair[1].wheel_weight > pair[0].wheel_weight
                    && pair[1].spin_energy < pair[0].spin_energy
            );
        }
        // Bounds respected.
        for p in points {
            let b = &problem.wheel;
            assert!(b.radius.lo <= p.wheel.radius && p.wheel.radius <= b.radius.hi);
            assert!(p.wheel.tip_speed() <= b.max_tip_speed * (1.0 + 1e-12));
        }
    }
}

#[test]
fn certificates_are_confirmed_on_the_dense_grid() {
    // The certificate's worst case is no higher than the solver-grid minimum.
    let problem = example(EXAMPLES[0]);
    let solution = solved(&problem);
    let grid = GridSize::default();
    for p in &solution.points {
        let mass = problem.system.mass(&p.wheel);
        let coarse = linspace(
            problem.envelope.drag_to_weight.lo,
            problem.envelope.drag_to_weight.hi,
            grid.drag_to_weight,
        )
        .into_iter()
        .flat_map(|delta| {
            let flight = problem.system.flight(delta);
            linspace(
                problem.envelope.cable_length.lo,
                problem.envelope.cable_length.hi,
                grid.cable_length,
            )
            .into_iter()
            .map(move |l| quartic_eta(&model::lateral_quartic(&mass, &flight, l)))
        })
        .fold(f64::INFINITY, f64::min);
        assert!(p.lateral.eta.value <= coarse + 1e-15);
        let at = p.lateral.eta;
        let recomputed = quartic_eta(&model::lateral_quartic(
            &mass,
            &problem.system.flight(at.drag_to_weight),
            at.cable_length,
        ));
        // The solver evaluates η through the quartic per line of constant
        // D/W; the two orders of operations round differently, by far
        // less than 1e-13 of a margin that is at most 1.
        assert!(
            (recomputed - at.value).abs() < 1e-13,
            "the certificate names where its margin occurs: {recomputed} vs {}",
            at.value
        );
    }
}

#[test]
fn a_single_weight_is_solved_like_a_front_point() {
    let problem = example(EXAMPLES[0]);
    let fraction = 500.0 / problem.system.load.weight;
    let design =
        optimizer::design_at_weight(&problem, &SolveSettings::for_problem(&problem), fraction)
            .expect("solver starts")
            .expect("500 lbf is feasible");
    let expected = brute_force_energy(&problem, fraction);
    assert!((design.spin_energy - expected).abs() <= 1e-6 * expected);
    assert!(design.lateral.eta.value >= hurwitz(&problem.stability.lateral));
    // Below the lightest feasible wheel there is no design.
    let solution = solved(&problem);
    let lightest = solution.points[0].wheel.fraction;
    let none = optimizer::design_at_weight(
        &problem,
        &SolveSettings::for_problem(&problem),
        0.9 * lightest,
    )
    .unwrap();
    assert!(none.is_none());
}
