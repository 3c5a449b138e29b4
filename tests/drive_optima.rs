//! The drive front's optima against a brute-force search written here from
//! the equations of the `[drive]` issue, sharing nothing with the
//! geometric programs: a grid over `(m1, r)`, zoomed around its best point,
//! and at every rim a grid over the spins and torques it allows (both
//! ends included), every constraint checked. Both sides see the same
//! stability window: a closed-form one made up here (not a monomial, so
//! the sequential programs have work to do), and once the sampled window
//! of the shipped example.

use optimizer::drive::{
    DriveSettings, DriveSpec, SampledWindow, SizedDrive, Sizing, SpinWindow, Supply, size_drive,
};
use optimizer::problem::Problem;

mod common;
use common::root;

/// Agreement required of every installed weight.
const RELATIVE: f64 = 1e-6;

fn shipped() -> String {
    std::fs::read_to_string(root().join("problems/container-drive.toml")).unwrap()
}

/// The shipped drive example with each `(from, to)` replaced once.
fn edited(edits: &[(&str, &str)]) -> Problem {
    let mut text = shipped();
    for (from, to) in edits {
        assert_eq!(text.matches(from).count(), 1, "{from:?} occurs once");
        text = text.replace(from, to);
    }
    Problem::from_toml_str(&text).unwrap()
}

/// `ω_lo = k·sqrt(A')/(w·r²)` with `A' = a0·(1−w) + w·r²/4`, the shape
/// the lateral window has when its `s = H²/A'` end does not move, times
/// `(1 + w)`; `ω_hi = 4·ω_lo·(1 + r/4)`.
struct MadeUpWindow {
    k: f64,
    a0: f64,
}

impl SpinWindow for MadeUpWindow {
    fn spin_window(&self, w: f64, r: f64) -> Option<(f64, f64)> {
        let a = self.a0 * (1.0 - w) + 0.25 * w * r * r;
        let lo = self.k * a.sqrt() / (w * r * r) * (1.0 + w);
        Some((lo, 4.0 * lo * (1.0 + 0.25 * r)))
    }
}

/// Everything the brute force needs, read off the problem.
struct Data {
    m: f64,
    g: f64,
    kp: f64,
    disk: bool,
    w: (f64, f64),
    r: (f64, f64),
    tip: f64,
    width: f64,
    spec: DriveSpec,
}

impl Data {
    fn new(problem: &Problem) -> Data {
        let g = problem.system.units.gravity();
        let disk = problem.wheel.shape == model::WheelShape::Disk;
        Data {
            m: problem.system.load.weight / g,
            g,
            kp: if disk { 0.5 } else { 1.0 },
            disk,
            w: (
                problem.wheel.weight_fraction.lo,
                problem.wheel.weight_fraction.hi,
            ),
            r: (problem.wheel.radius.lo, problem.wheel.radius.hi),
            tip: problem.wheel.max_tip_speed,
            width: problem.system.load.width,
            spec: problem.drive.unwrap(),
        }
    }

    /// Peak rim stress per `ρ ω² r²`.
    fn stress_factor(&self) -> f64 {
        match self.spec.poisson_ratio {
            Some(nu) if self.disk => (3.0 + nu) / 8.0,
            _ => 1.0,
        }
    }

    /// The installed mass at `(m1, r, ω, τ)` if every constraint holds with
    /// spin-up within `budget` and the rim's window `(lo, hi)`, else `None`.
    fn installed(
        &self,
        (lo, hi): (f64, f64),
        budget: f64,
        m1: f64,
        r: f64,
        omega: f64,
        tau: f64,
    ) -> Option<f64> {
        let s = &self.spec;
        let w = m1 / self.m;
        let inertia = self.kp * m1 * r * r;
        let thickness_ok = if self.disk {
            m1 / (s.rim_density * std::f64::consts::PI * r * r) <= self.width
        } else {
            (m1 / (2.0 * std::f64::consts::PI * s.rim_density * r)).sqrt() <= self.width
        };
        let ok = w >= self.w.0
            && w <= self.w.1
            && r >= self.r.0
            && r <= self.r.1
            && omega >= lo
            && omega <= hi
            && omega * r <= self.tip
            && self.stress_factor() * s.rim_density * omega * omega * r * r
                <= s.rim_allowable_stress
            && inertia * omega / tau <= budget.min(s.max_spin_up_time)
            && tau * omega <= s.motor_max_power
            && s.max_bearing_moment
                .is_none_or(|limit| inertia * omega * s.max_body_rate <= limit)
            && thickness_ok;
        let storage = match s.supply {
            Supply::Storage {
                specific_energy,
                efficiency,
            } => 0.5 * inertia * omega * omega / (specific_energy * efficiency),
            Supply::Aircraft => 0.0,
        };
        ok.then(|| m1 * (1.0 + s.housing_fraction) + tau / s.motor_torque_density + storage)
    }

    /// The spins allowed at a rim by its window `(lo, hi)` and its own limits.
    fn spin_range(&self, (lo, hi): (f64, f64), m1: f64, r: f64) -> Option<(f64, f64)> {
        let s = &self.spec;
        let stress = (s.rim_allowable_stress / (self.stress_factor() * s.rim_density)).sqrt() / r;
        let mut top = hi.min(self.tip / r).min(stress);
        if let Some(limit) = s.max_bearing_moment {
            top = top.min(limit / (s.max_body_rate * self.kp * m1 * r * r));
        }
        (lo <= top).then_some((lo, top))
    }

    /// The least value of `goal` at rim `(m1, r)` over a grid of the spins
    /// and torques it allows, `None` when no grid point meets every
    /// constraint.
    fn best_at(&self, window: &dyn SpinWindow, goal: Least, m1: f64, r: f64) -> Option<f64> {
        const SPINS: usize = 9;
        let s = &self.spec;
        let bounds = window.spin_window(m1 / self.m, r)?;
        let (lo, hi) = self.spin_range(bounds, m1, r)?;
        let budget = match goal {
            Least::Weight { budget } => budget.min(s.max_spin_up_time),
            Least::SpinUp => s.max_spin_up_time,
        };
        // Each grid's ends sit a rounding error inside its interval, so
        // that no end fails its own constraint by rounding.
        let inside = 1.0 + 1e-12;
        let mut best: Option<f64> = None;
        for omega in spaced(lo * inside, hi / inside, SPINS) {
            let inertia = self.kp * m1 * r * r;
            let strongest = s.motor_max_power / omega / inside;
            let weakest = match goal {
                Least::Weight { .. } => inertia * omega / budget * inside,
                Least::SpinUp => 0.5 * strongest,
            };
            if weakest > strongest {
                continue;
            }
            for tau in spaced(weakest, strongest, SPINS) {
                if let Some(mass) = self.installed(bounds, budget, m1, r, omega, tau) {
                    let value = match goal {
                        Least::Weight { .. } => mass,
                        Least::SpinUp => inertia * omega / tau,
                    };
                    best = Some(best.map_or(value, |b: f64| b.min(value)));
                }
            }
        }
        best
    }

    /// The least value of `goal` (a weight, or a time in s): a grid over
    /// `(ln m1, ln r)`, each feasibility boundary crossed between two of
    /// its points along `m1` located by bisection and tried too (the
    /// optimum usually sits on one), then the grid zoomed around the best.
    fn brute_force(&self, window: &dyn SpinWindow, goal: Least) -> f64 {
        const N: usize = 17;
        let m_bounds = ((self.w.0.max(1e-4) * self.m).ln(), (self.w.1 * self.m).ln());
        let r_bounds = (self.r.0.ln(), self.r.1.ln());
        let (mut m_box, mut r_box) = (m_bounds, r_bounds);
        // The grid's ends are the bounds themselves, not their logarithms'
        // rounded exponentials.
        let mass_at = |ln_m: f64| ln_m.exp().clamp(self.w.0 * self.m, self.w.1 * self.m);
        let mut best = (f64::INFINITY, 0.0, 0.0);
        for _level in 0..16 {
            for ln_r in spaced(r_box.0, r_box.1, N) {
                let r = ln_r.exp().clamp(self.r.0, self.r.1);
                let ln_ms = spaced(m_box.0, m_box.1, N);
                let column: Vec<Option<f64>> = ln_ms
                    .iter()
                    .map(|&ln_m| self.best_at(window, goal, mass_at(ln_m), r))
                    .collect();
                let mut consider = |mass: f64, ln_m: f64| {
                    if mass < best.0 {
                        best = (mass, ln_m, ln_r);
                    }
                };
                for (k, value) in column.iter().enumerate() {
                    if let Some(mass) = value {
                        consider(*mass, ln_ms[k]);
                    }
                    if k + 1 < N && value.is_some() != column[k + 1].is_some() {
                        let (mut ok, mut bad) = if value.is_some() {
                            (ln_ms[k], ln_ms[k + 1])
                        } else {
                            (ln_ms[k + 1], ln_ms[k])
                        };
                        for _ in 0..48 {
                            let mid = 0.5 * (ok + bad);
                            if self.best_at(window, goal, mass_at(mid), r).is_some() {
                                ok = mid;
                            } else {
                                bad = mid;
                            }
                        }
                        if let Some(mass) = self.best_at(window, goal, mass_at(ok), r) {
                            consider(mass, ok);
                        }
                    }
                }
            }
            assert!(
                best.0.is_finite(),
                "the brute force finds a design for {goal:?}"
            );
            let half = |b: (f64, f64)| 2.0 * (b.1 - b.0) / (N - 1) as f64;
            let (hm, hr) = (half(m_box), half(r_box));
            let clip = |c: f64, h: f64, (lo, hi): (f64, f64)| ((c - h).max(lo), (c + h).min(hi));
            m_box = clip(best.1, hm, m_bounds);
            r_box = clip(best.2, hr, r_bounds);
        }
        match goal {
            Least::Weight { .. } => best.0 * self.g,
            Least::SpinUp => best.0,
        }
    }
}

/// What a brute-force search minimises.
#[derive(Debug, Clone, Copy)]
enum Least {
    /// Installed weight with spin-up within `budget` s.
    Weight { budget: f64 },
    /// Spin-up time.
    SpinUp,
}

/// `n` evenly spaced points from `lo` to `hi`, both included.
fn spaced(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64)
        .collect()
}

fn front(problem: &Problem, window: &dyn SpinWindow, points: usize) -> Vec<SizedDrive> {
    let settings = DriveSettings {
        points,
        ..DriveSettings::for_problem(problem)
    };
    let spec = problem.drive.unwrap();
    match size_drive(problem, &spec, window, &settings, None).sizing {
        Sizing::Front(front) => front,
        other => panic!("expected a front, got {other:?}"),
    }
}

/// Each front point against the brute force with its own spin-up time as
/// the budget: no design that spins up as fast is lighter, and it is one.
/// At the short end the designs within that budget are a sliver no grid
/// finds, so there the spin-up time itself is checked against the
/// brute-force shortest.
fn check_front(problem: &Problem, window: &dyn SpinWindow, points: usize) {
    let data = Data::new(problem);
    let front = front(problem, window, points);
    assert_eq!(front.len(), points);
    for (k, point) in front.iter().enumerate() {
        let d = &point.design;
        let rim = window
            .spin_window(d.wheel.fraction, d.wheel.radius)
            .unwrap_or_else(|| panic!("point {k} has a window"));
        let own = data.installed(
            rim,
            d.spin_up_time * (1.0 + 1e-12),
            d.wheel.fraction * data.m,
            d.wheel.radius,
            d.wheel.spin,
            d.torque,
        );
        let own = own.unwrap_or_else(|| panic!("point {k} breaks a constraint: {d:?}")) * data.g;
        assert!(
            (own / d.total_weight() - 1.0).abs() < 1e-12,
            "point {k}: {own} against {d:?}"
        );
        let (ours, goal) = if k + 1 < points {
            let budget = d.spin_up_time;
            (d.total_weight(), Least::Weight { budget })
        } else {
            (d.spin_up_time, Least::SpinUp)
        };
        let brute = data.brute_force(window, goal);
        let gap = (ours - brute) / brute;
        assert!(
            gap.abs() <= RELATIVE,
            "point {k}: {ours} against brute force {brute} for {goal:?} (gap {gap:e}), active {:?}",
            point.active
        );
    }
}

#[test]
fn a_battery_powered_disk_matches_the_brute_force() {
    let problem = edited(&[("radius = [0.3, 3.5]", "radius = [0.5, 2.5]")]);
    check_front(&problem, &MadeUpWindow { k: 40.0, a0: 3.0 }, 4);
}

#[test]
fn an_aircraft_powered_ring_with_a_bearing_limit_matches_the_brute_force() {
    let problem = edited(&[
        ("shape = \"disk\"", "shape = \"ring\""),
        ("poisson_ratio = 0.3\n", ""),
        ("supply = \"storage\"", "supply = \"aircraft\""),
        ("storage_specific_energy = 5.8125e6", ""),
        ("drive_efficiency = 0.85 ", "#"),
        (
            "# max_bearing_moment = 2000.0",
            "max_bearing_moment = 1500.0",
        ),
        ("housing_fraction = 0.5", "housing_fraction = 0.0"),
    ]);
    check_front(&problem, &MadeUpWindow { k: 5.0, a0: 3.0 }, 4);
}

#[test]
fn the_shipped_example_matches_the_brute_force_on_its_sampled_window() {
    let problem = edited(&[]);
    let window = SampledWindow::new(&problem);
    check_front(&problem, &window, 3);
}
