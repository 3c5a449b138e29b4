//! The requirement kinds `solve` optimises, each checked against oracles
//! written here from the physics and nothing of the optimizer's margin,
//! spin or proof code:
//!
//! * `hurwitz`: `η = Δ3/(a1 a2 a3) ≥ η_min` with every `ai > 0` (Eq. 5);
//! * `decay_rate`: every root has `Re λ ≤ −σ` (1/s);
//! * `half_time`: the same with `σ = ln 2/t½` (s);
//! * `damping`: every root has `−Re λ/|λ| ≥ ζ`, which is the sector
//!   `|arg(−λ)| ≤ arccos ζ` (a decaying real root gives 1).
//!
//! The quartics' coefficients come from the model crate (Eqs. 3–4, whose
//! expansion `tests/seed_equations.rs` checks against the determinants of
//! matrices (1)–(2)); their roots are the eigenvalues of the companion
//! matrix (nalgebra), polished by Newton's method. The oracles are a
//! brute-force minimum-energy search over radius and spin on a dense
//! envelope grid, the requirements judged root by root at every grid
//! point; a search for the best worst-case damping any allowed wheel
//! reaches; and the symmetries of the quartics under a change of the
//! load's weight.

mod common;

use std::f64::consts::LN_2;

use model::{FlightCondition, MassProperties, Mode, Wheel, WheelShape};
use nalgebra::{Complex, Matrix4};
use optimizer::problem::Problem;
use optimizer::requirement::Kind;
use optimizer::{Diagnosis, FrontPoint, Solution, SolveSettings, Status, design_at_weight, solve};
use rayon::prelude::*;

/// Front points per solve: enough for a light, a middle and a heavy design.
const FRONT_POINTS: usize = 5;

/// The brute force's envelope grid, D/W × cable: twice as many intervals
/// as the solver's default sampling grid (21 × 11) along each axis, and
/// ten times as many again in the cells around the stations that decide
/// a design ([`refined_energy`]).
const SEARCH_GRID: (usize, usize) = (41, 21);

/// The grid on which every front point must meet its requirements.
const CHECK_GRID: (usize, usize) = (201, 91);

/// The relative gap to which the solver shows each front energy globally
/// optimal (`SolveSettings::optimality_gap`, reported as
/// `Optimality::Proven`).
const CLAIMED_GAP: f64 = 1e-6;

/// The relative slack the solver sizes designs with inside each
/// requirement (`SolveSettings::requirement_slack`): the optimum it claims
/// is that of the requirements tightened by it.
const SIZING_SLACK: f64 = 1e-9;

// ---------------------------------------------------------------------------
// Requirements as the oracle reads them

/// One requirement in the oracle's terms: a bound on `η`, on the decay
/// rate `σ` (1/s) or on the damping ratio `ζ`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Need {
    Hurwitz(f64),
    Decay(f64),
    Damping(f64),
}

/// A requirement as a problem file writes it: its key and value.
type Written = (&'static str, f64);

impl Need {
    fn from_written((key, value): Written) -> Need {
        match key {
            "hurwitz" => Need::Hurwitz(value),
            "decay_rate" => Need::Decay(value),
            // Amplitudes halve within t½ exactly when they decay at least
            // as fast as e^(−σt) with σ = ln 2/t½.
            "half_time" => Need::Decay(LN_2 / value),
            "damping" => Need::Damping(value),
            other => panic!("no requirement kind {other}"),
        }
    }

    /// Moved inwards by the relative `slack`, as the solver sizes it.
    fn tightened(self, slack: f64) -> Need {
        match self {
            Need::Hurwitz(x) => Need::Hurwitz(x * (1.0 + slack)),
            Need::Decay(x) => Need::Decay(x * (1.0 + slack)),
            Need::Damping(x) => Need::Damping(x * (1.0 + slack)),
        }
    }

    fn bound(self) -> f64 {
        match self {
            Need::Hurwitz(x) | Need::Decay(x) | Need::Damping(x) => x,
        }
    }

    /// Its margin for the quartic `a`, whose roots are `roots`.
    fn margin(self, a: &[f64; 5], roots: &[Complex<f64>; 4]) -> f64 {
        match self {
            Need::Hurwitz(_) => eta(a),
            Need::Decay(_) => decay_rate(roots),
            Need::Damping(_) => damping_ratio(roots),
        }
    }

    /// How far the quartic `a` is inside it: `(margin − bound)/bound`, or
    /// the plain difference for a bound of 0; `≥ 0` exactly when it holds.
    /// `found` keeps the roots once they are needed.
    fn excess(self, a: &[f64; 5], found: &mut Option<[Complex<f64>; 4]>) -> f64 {
        let value = match self {
            Need::Hurwitz(_) => eta(a),
            _ => self.margin(a, found.get_or_insert_with(|| roots(a))),
        };
        let scale = if self.bound() > 0.0 {
            self.bound()
        } else {
            1.0
        };
        (value - self.bound()) / scale
    }

    /// How far rounding may move the margin of a quartic with roots
    /// `roots`: the polished roots are good to a few units in the last
    /// place of their modulus, so `σ` to 1e-12 of the largest modulus,
    /// `ζ` (a ratio to the modulus) and `η` (ratios of coefficient
    /// products) to 1e-12 absolutely — far below the slack of 1e-9 in
    /// `H²/A'` the solver places designs inside their requirements with.
    fn rounding(self, roots: &[Complex<f64>; 4]) -> f64 {
        match self {
            Need::Decay(_) => 1e-12 * roots.iter().map(|z| z.norm()).fold(0.0, f64::max),
            Need::Hurwitz(_) | Need::Damping(_) => 1e-12,
        }
    }
}

/// `{ kind = value, … }` for a problem file.
fn table(list: &[Written]) -> String {
    let items: Vec<String> = list.iter().map(|(k, v)| format!("{k} = {v:e}")).collect();
    format!("{{ {} }}", items.join(", "))
}

/// The shipped example with lines replaced: each `(key, text)` replaces
/// the one line that starts with `key =`.
fn edited(edits: &[(&str, String)]) -> String {
    let text = std::fs::read_to_string(common::root().join(common::EXAMPLE)).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    for (key, value) in edits {
        let prefix = format!("{key} =");
        let hits: Vec<usize> = (0..lines.len())
            .filter(|&i| lines[i].starts_with(&prefix))
            .collect();
        assert_eq!(hits.len(), 1, "one line starts with `{prefix}`");
        lines[hits[0]] = format!("{key} = {value}");
    }
    lines.join("\n") + "\n"
}

/// A problem and the requirements the oracle reads from the same words.
struct Case {
    text: String,
    problem: Problem,
    lateral: Vec<Need>,
    longitudinal: Vec<Need>,
}

impl Case {
    /// The shipped example with these requirements and other edits.
    fn new(lateral: &[Written], longitudinal: &[Written], other: &[(&str, String)]) -> Case {
        Case::try_new(lateral, longitudinal, other)
            .unwrap_or_else(|(_, error)| panic!("the edited example parses: {error}"))
    }

    /// The same, or the file's text and why the problem file is refused.
    fn try_new(
        lateral: &[Written],
        longitudinal: &[Written],
        other: &[(&str, String)],
    ) -> Result<Case, (String, String)> {
        let mut edits = vec![
            ("lateral", table(lateral)),
            ("longitudinal", table(longitudinal)),
        ];
        edits.extend(other.iter().cloned());
        let text = edited(&edits);
        let problem = Problem::from_toml_str(&text).map_err(|e| (text.clone(), e.to_string()))?;
        Ok(Case {
            text,
            problem,
            lateral: lateral.iter().copied().map(Need::from_written).collect(),
            longitudinal: longitudinal
                .iter()
                .copied()
                .map(Need::from_written)
                .collect(),
        })
    }

    /// The same problem with every requirement as the solver sizes for it.
    fn as_sized(&self) -> Case {
        let tighten = |needs: &[Need]| needs.iter().map(|n| n.tightened(SIZING_SLACK)).collect();
        Case {
            text: self.text.clone(),
            problem: self.problem.clone(),
            lateral: tighten(&self.lateral),
            longitudinal: tighten(&self.longitudinal),
        }
    }

    fn needs(&self, mode: Mode) -> &[Need] {
        match mode {
            Mode::Lateral => &self.lateral,
            Mode::Longitudinal => &self.longitudinal,
        }
    }

    fn solved(&self) -> Solution {
        solve(&self.problem, &settings(&self.problem), &|_, _| {}).expect("solver starts")
    }
}

fn settings(problem: &Problem) -> SolveSettings {
    SolveSettings {
        points: FRONT_POINTS,
        ..SolveSettings::for_problem(problem)
    }
}

// ---------------------------------------------------------------------------
// Roots and margins of one quartic

/// `p(z)` and `p'(z)` for `p = z⁴ + d1 z³ + d2 z² + d3 z + d4`.
fn monic_and_derivative(d: &[f64; 5], z: Complex<f64>) -> (Complex<f64>, Complex<f64>) {
    let (mut p, mut dp) = (Complex::new(1.0, 0.0), Complex::new(0.0, 0.0));
    for &c in &d[1..] {
        dp = dp * z + p;
        p = p * z + c;
    }
    (p, dp)
}

/// The roots of `a0 λ⁴ + a1 λ³ + a2 λ² + a3 λ + a4` (`a0 ≠ 0`). With
/// `λ = ρ μ` and `ρ = max |ai/a0|^(1/i)`, every coefficient of the monic
/// polynomial in μ is at most 1 in size, so its companion matrix is well
/// scaled; each eigenvalue is then polished by Newton steps while they
/// lower |p|.
fn roots(a: &[f64; 5]) -> [Complex<f64>; 4] {
    let c: [f64; 5] = std::array::from_fn(|i| a[i] / a[0]);
    let rho = (1..5)
        .map(|i| c[i].abs().powf(1.0 / i as f64))
        .fold(0.0, f64::max);
    if rho == 0.0 {
        return [Complex::new(0.0, 0.0); 4];
    }
    let d: [f64; 5] = std::array::from_fn(|i| c[i] / rho.powi(i as i32));
    #[rustfmt::skip]
    let companion = Matrix4::new(
        -d[1], -d[2], -d[3], -d[4],
        1.0, 0.0, 0.0, 0.0,
        0.0, 1.0, 0.0, 0.0,
        0.0, 0.0, 1.0, 0.0,
    );
    let eigenvalues = companion.complex_eigenvalues();
    std::array::from_fn(|k| {
        let mut z = eigenvalues[k];
        for _ in 0..4 {
            let (p, dp) = monic_and_derivative(&d, z);
            let next = z - p / dp;
            if !(next.re.is_finite() && next.im.is_finite())
                || monic_and_derivative(&d, next).0.norm() >= p.norm()
            {
                break;
            }
            z = next;
        }
        z * rho
    })
}

/// `η = Δ3/(a1 a2 a3)` with `Δ3 = a3(a1 a2 − a0 a3) − a1² a4` (Eq. 5),
/// `−∞` unless every coefficient is positive.
fn eta(a: &[f64; 5]) -> f64 {
    if a.iter().any(|&x| x <= 0.0) {
        return f64::NEG_INFINITY;
    }
    let delta3 = a[3] * (a[1] * a[2] - a[0] * a[3]) - a[1] * a[1] * a[4];
    delta3 / (a[1] * a[2] * a[3])
}

/// `σ = −max Re λ`, 1/s.
fn decay_rate(roots: &[Complex<f64>; 4]) -> f64 {
    -roots.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max)
}

/// `ζ = min −Re λ/|λ|`: 1 for a decaying real root, 0 for a root at 0,
/// negative for a growing one.
fn damping_ratio(roots: &[Complex<f64>; 4]) -> f64 {
    roots
        .iter()
        .map(|z| {
            if z.norm() == 0.0 {
                0.0
            } else {
                -z.re / z.norm()
            }
        })
        .fold(f64::INFINITY, f64::min)
}

/// How far the quartic `a` is inside all of `needs`: the least excess,
/// `≥ 0` exactly when every one holds. Positive factors on each excess
/// leave that sign alone, so the mixed scales do not matter.
fn merit(needs: &[Need], a: &[f64; 5]) -> f64 {
    let mut found = None;
    needs
        .iter()
        .map(|n| n.excess(a, &mut found))
        .fold(f64::INFINITY, f64::min)
}

/// Whether every requirement holds for the quartic `a`, compared exactly.
fn all_hold(needs: &[Need], a: &[f64; 5]) -> bool {
    let mut found = None;
    needs.iter().all(|n| n.excess(a, &mut found) >= 0.0)
}

// ---------------------------------------------------------------------------
// The envelope and one wheel

/// One flight condition and cable length of the envelope.
#[derive(Clone, Copy)]
struct Station {
    delta: f64,
    cable: f64,
    flight: FlightCondition,
}

fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            if i + 1 == n {
                hi
            } else {
                lo + (hi - lo) * i as f64 / (n - 1) as f64
            }
        })
        .collect()
}

/// A rectangular grid over `[δ0, δ1] × [l0, l1]`, both ends included, δ
/// major.
fn stations(
    problem: &Problem,
    delta: (f64, f64),
    cable: (f64, f64),
    n: (usize, usize),
) -> Vec<Station> {
    let cables = linspace(cable.0, cable.1, n.1);
    linspace(delta.0, delta.1, n.0)
        .into_iter()
        .flat_map(|d| {
            let flight = problem.system.flight(d);
            cables.iter().map(move |&l| Station {
                delta: d,
                cable: l,
                flight,
            })
        })
        .collect()
}

/// The whole envelope on an `n` grid.
struct Grid {
    n: (usize, usize),
    stations: Vec<Station>,
    deltas: Vec<f64>,
    cables: Vec<f64>,
}

impl Grid {
    fn new(problem: &Problem, n: (usize, usize)) -> Grid {
        let (d, l) = (
            problem.envelope.drag_to_weight,
            problem.envelope.cable_length,
        );
        Grid {
            n,
            stations: stations(problem, (d.lo, d.hi), (l.lo, l.hi), n),
            deltas: linspace(d.lo, d.hi, n.0),
            cables: linspace(l.lo, l.hi, n.1),
        }
    }

    /// The grid ten times denser in the cells around station `k`.
    fn zoom(&self, problem: &Problem, k: usize) -> Vec<Station> {
        let (i, j) = (k / self.n.1, k % self.n.1);
        let span = |v: &[f64], i: usize| (v[i.saturating_sub(1)], v[(i + 1).min(v.len() - 1)]);
        stations(
            problem,
            span(&self.deltas, i),
            span(&self.cables, j),
            (21, 21),
        )
    }
}

/// The wheel's inertias at rest.
fn at_rest(problem: &Problem, fraction: f64, radius: f64) -> MassProperties {
    problem.system.mass(&Wheel {
        shape: problem.wheel.shape,
        fraction,
        radius,
        spin: 0.0,
    })
}

/// The same wheel spinning at `spin`: only `H = C1 ω1` changes.
fn spinning(rest: &MassProperties, spin: f64) -> MassProperties {
    MassProperties {
        h: rest.c1 * spin,
        ..*rest
    }
}

fn quartic(mode: Mode, mass: &MassProperties, s: &Station) -> [f64; 5] {
    model::quartic(mode, mass, &s.flight, s.cable)
}

/// The first station where a mode misses a requirement.
fn first_failure(case: &Case, mode: Mode, mass: &MassProperties, at: &[Station]) -> Option<usize> {
    at.iter()
        .position(|s| !all_hold(case.needs(mode), &quartic(mode, mass, s)))
}

/// The worst value of each of `needs`' margins over `at`, with a rounding
/// allowance: `(margin − bound + rounding)` at its lowest, which is ≥ 0
/// when the requirement holds everywhere.
fn worst_excess(
    needs: &[Need],
    mode: Mode,
    mass: &MassProperties,
    at: &[Station],
) -> Vec<(f64, f64, f64)> {
    needs
        .iter()
        .map(|n| {
            at.par_iter()
                .map(|s| {
                    let a = quartic(mode, mass, s);
                    let r = roots(&a);
                    (
                        n.margin(&a, &r) - n.bound() + n.rounding(&r),
                        s.delta,
                        s.cable,
                    )
                })
                .reduce(
                    || (f64::INFINITY, 0.0, 0.0),
                    |x, y| if y.0 < x.0 { y } else { x },
                )
        })
        .collect()
}

/// The worst margin of one kind over `at`.
fn worst(need: Need, mode: Mode, mass: &MassProperties, at: &[Station]) -> f64 {
    at.par_iter()
        .map(|s| {
            let a = quartic(mode, mass, s);
            need.margin(&a, &roots(&a))
        })
        .reduce(|| f64::INFINITY, f64::min)
}

// ---------------------------------------------------------------------------
// The brute force

/// The golden ratio's reciprocal, for golden-section searches.
const GOLDEN: f64 = 0.618_033_988_749_894_8;

/// The largest value of `f` golden-section search finds in `[a, b]`, down
/// to a bracket of `tol` relative or until `enough` of a value, with where
/// (the better of the last two points, the best of all it tried).
fn golden_max(
    mut f: impl FnMut(f64) -> f64,
    (a, b): (f64, f64),
    tol: f64,
    enough: impl Fn(f64) -> bool,
) -> (f64, f64) {
    let (mut a, mut b) = (a, b);
    let (mut x1, mut x2) = (b - GOLDEN * (b - a), a + GOLDEN * (b - a));
    let (mut f1, mut f2) = (f(x1), f(x2));
    while b - a > tol * b.abs() && !enough(f1.max(f2)) {
        if f1 > f2 {
            (b, x2, f2) = (x2, x1, f1);
            x1 = b - GOLDEN * (b - a);
            f1 = f(x1);
        } else {
            (a, x1, f1) = (x1, x2, f2);
            x2 = a + GOLDEN * (b - a);
            f2 = f(x2);
        }
    }
    if f1 >= f2 { (x1, f1) } else { (x2, f2) }
}

/// A point of `[a, b]` where `f ≥ 0`, from a search for the largest `f`
/// down to a bracket of 1e-13; `None` when the largest found is negative.
fn peak_at_or_above_zero(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> Option<f64> {
    let (x, v) = golden_max(f, (a, b), 1e-13, |v| v >= 0.0);
    (v >= 0.0).then_some(x)
}

/// The least `x` in `[from, max]` with `merit(x) ≥ 0`, to 1e-12 relative,
/// for a merit known to be negative below `from`: `from` itself, or the
/// first of 400 geometric steps from `max`·1e-6 up to `max` (3.5 % apart)
/// where it holds, bisected back to the step before. A window of
/// feasible spins narrower than a step shows as a peak of the merit
/// between steps: each peak below the first feasible step is searched
/// for a point where the merit reaches 0 first.
fn least(merit: impl Fn(f64) -> f64, from: f64, max: f64) -> Option<f64> {
    if from > max {
        return None;
    }
    const STEPS: i32 = 400;
    let start = max * 1e-6;
    let mut xs = vec![from];
    xs.extend(
        (0..=STEPS)
            .map(|k| {
                if k == STEPS {
                    max
                } else {
                    start * (max / start).powf(f64::from(k) / f64::from(STEPS))
                }
            })
            .filter(|&x| x > from),
    );
    let bisect = |mut below: f64, mut above: f64| {
        while above - below > 1e-12 * above {
            let mid = 0.5 * (below + above);
            if merit(mid) >= 0.0 {
                above = mid
            } else {
                below = mid
            }
        }
        above
    };
    let mut values: Vec<f64> = Vec::with_capacity(xs.len());
    for (i, &x) in xs.iter().enumerate() {
        let v = merit(x);
        if v >= 0.0 {
            return Some(if i == 0 { x } else { bisect(xs[i - 1], x) });
        }
        values.push(v);
        // A peak at the step before: the merit rose to it and falls after.
        let peak = i >= 1 && values[i - 1] >= v && (i == 1 || values[i - 1] > values[i - 2]);
        if peak && values[i - 1] > f64::NEG_INFINITY {
            let below = xs[i.saturating_sub(2)];
            if let Some(y) = peak_at_or_above_zero(&merit, below, x) {
                return Some(bisect(below, y));
            }
        }
    }
    None
}

/// The least spin (within the tip-speed limit) at which the lateral
/// requirements hold at every station of `at`, by the exchange method:
/// the least spin that meets them at the `critical` stations found so
/// far, checked at every station; a station where it fails joins the
/// critical ones and the search goes on from that spin (more stations can
/// only raise it). `critical` returns the stations that decided it.
fn least_spin(
    case: &Case,
    rest: &MassProperties,
    radius: f64,
    at: &[Station],
    critical: &mut Vec<usize>,
    from: f64,
) -> Option<f64> {
    let max_spin = case.problem.wheel.max_tip_speed / radius;
    let mut from = from;
    loop {
        let inside = |spin: f64| {
            let mass = spinning(rest, spin);
            critical
                .iter()
                .map(|&k| merit(&case.lateral, &quartic(Mode::Lateral, &mass, &at[k])))
                .fold(f64::INFINITY, f64::min)
        };
        let spin = least(inside, from, max_spin)?;
        match first_failure(case, Mode::Lateral, &spinning(rest, spin), at) {
            None => return Some(spin),
            Some(k) => {
                critical.push(k);
                from = spin;
            }
        }
    }
}

/// The least-energy design at one weight and radius on a grid.
#[derive(Debug, Clone)]
struct Design {
    energy: f64,
    radius: f64,
    spin: f64,
    critical: Vec<usize>,
}

/// The grid's corners, where every search starts.
fn corners(grid: &Grid) -> Vec<usize> {
    let (nd, nl) = grid.n;
    vec![0, nl - 1, (nd - 1) * nl, nd * nl - 1]
}

fn design_at_radius(case: &Case, grid: &Grid, fraction: f64, radius: f64) -> Option<Design> {
    let rest = at_rest(&case.problem, fraction, radius);
    // H does not enter Eq. (3): the longitudinal mode is decided at rest.
    if first_failure(case, Mode::Longitudinal, &rest, &grid.stations).is_some() {
        return None;
    }
    let mut critical = corners(grid);
    let spin = least_spin(case, &rest, radius, &grid.stations, &mut critical, 0.0)?;
    Some(Design {
        energy: 0.5 * rest.c1 * spin * spin,
        radius,
        spin,
        critical,
    })
}

fn energy(design: &Option<Design>) -> f64 {
    design.as_ref().map_or(f64::INFINITY, |d| d.energy)
}

/// The least spin energy at `fraction` over radius and spin, with the
/// requirements judged at every station of the grid: a scan of 25 radii
/// and `also` (where a front's lightest wheel sits, the radii that work at
/// all may be an interval far narrower than the scan's step), then
/// golden-section search in the cells beside the best (to a bracket of
/// 1e-10 of the radius), its ends included.
fn brute_force(case: &Case, grid: &Grid, fraction: f64, also: Option<f64>) -> Option<Design> {
    let r = case.problem.wheel.radius;
    let mut radii = linspace(r.lo, r.hi, 25);
    radii.extend(also.filter(|x| r.lo < *x && *x < r.hi));
    radii.sort_by(f64::total_cmp);
    let scan: Vec<Option<Design>> = radii
        .par_iter()
        .map(|&x| design_at_radius(case, grid, fraction, x))
        .collect();
    let k = (0..radii.len()).min_by(|&i, &j| energy(&scan[i]).total_cmp(&energy(&scan[j])))?;
    let mut best = scan[k].clone()?;
    let bracket = (
        radii[k.saturating_sub(1)],
        radii[(k + 1).min(radii.len() - 1)],
    );
    let minus_energy = |x: f64| {
        let d = design_at_radius(case, grid, fraction, x);
        let e = energy(&d);
        if let Some(d) = d.filter(|d| d.energy < best.energy) {
            best = d;
        }
        -e
    };
    golden_max(minus_energy, bracket, 1e-10, |_| false);
    Some(best)
}

/// The energy of the brute force's design on a grid ten times denser
/// around the stations that decided it: no lower than on the grid, and
/// closer to the continuous envelope's.
fn refined_energy(case: &Case, grid: &Grid, fraction: f64, design: &Design) -> f64 {
    let mut at = grid.stations.clone();
    for &k in &design.critical {
        at.extend(grid.zoom(&case.problem, k));
    }
    let rest = at_rest(&case.problem, fraction, design.radius);
    if first_failure(case, Mode::Longitudinal, &rest, &at).is_some() {
        return f64::INFINITY;
    }
    let mut critical = design.critical.clone();
    least_spin(case, &rest, design.radius, &at, &mut critical, design.spin)
        .map_or(f64::INFINITY, |spin| 0.5 * rest.c1 * spin * spin)
}

// ---------------------------------------------------------------------------
// What every front must satisfy

/// Every requirement of both modes holds at every station of the check
/// grid, within rounding, for every front point.
fn assert_meets_everywhere(case: &Case, points: &[FrontPoint], label: &str) {
    let at = Grid::new(&case.problem, CHECK_GRID).stations;
    for p in points {
        let mass = case.problem.system.mass(&p.wheel);
        for mode in Mode::ALL {
            for (need, (excess, delta, cable)) in
                case.needs(mode)
                    .iter()
                    .zip(worst_excess(case.needs(mode), mode, &mass, &at))
            {
                assert!(
                    excess >= 0.0,
                    "{label}: W1 {} misses {} {need:?} at D/W {delta}, cable {cable} by {:e}",
                    p.wheel_weight,
                    mode.name(),
                    -excess
                );
            }
        }
        let b = &case.problem.wheel;
        assert!(b.radius.lo <= p.wheel.radius && p.wheel.radius <= b.radius.hi);
        assert!(p.wheel.tip_speed() <= b.max_tip_speed * (1.0 + 1e-12));
    }
}

/// The front's energies against the brute force near its lightest, and at
/// its middle and heaviest weights. The lightest wheel sits where its
/// last spin window closes: at the solver's radius the spins meeting the
/// requirements there can span 1e-9 of the spin (the slack designs are
/// placed inside requirements with), below what a search of the merit on
/// a grid resolves. The solver's design a thousandth heavier
/// ([`design_at_weight`]) stands in for it; [`assert_nothing_lighter`]
/// judges the lightest itself.
///
/// * **Not above the brute force.** The solver claims each energy is the
///   global minimum over radius and spin to a relative `CLAIMED_GAP`, so
///   it is no higher than that of the brute force's design made feasible
///   over the continuous envelope, both sized for the requirements
///   tightened by `SIZING_SLACK` (near a closing spin window that slack
///   alone costs 1e-5 of the energy). The brute force judges the envelope
///   at grid stations only, which can only lower its energy; refining
///   the grid tenfold around the stations that decided it measures that
///   error, and what remains after it is at most a ninth of the change
///   for an error linear in the spacing (less for a smooth minimum, none
///   at a corner); twice that is allowed.
/// * **Not below it.** The solver's design meets the requirements at
///   every grid station (checked by [`assert_meets_everywhere`]), so its
///   energy is at least the least energy on the grid at its own radius
///   (spins bisected to 1e-12). It is at least the brute force's too, as
///   far as the scan of 25 radii brackets the best one: refined to a
///   bracket of 1e-10 of the radius (its ends exact), 1e-9 of the energy
///   is ample.
fn assert_front_matches_brute_force(case: &Case, solution: &Solution, label: &str) {
    let grid = Grid::new(&case.problem, SEARCH_GRID);
    let points = &solution.points;
    let n = points.len();
    let near_lightest = design_at_weight(
        &case.problem,
        &settings(&case.problem),
        (points[0].wheel.fraction * 1.001).min(points[n - 1].wheel.fraction),
    )
    .expect("solver starts")
    .unwrap_or_else(|| panic!("{label}: a thousandth above the lightest is infeasible"));
    let sized = case.as_sized();
    for p in [&near_lightest, &points[n / 2], &points[n - 1]] {
        let w = p.wheel.fraction;
        let brute = brute_force(&sized, &grid, w, Some(p.wheel.radius)).unwrap_or_else(|| {
            panic!(
                "{label}: the brute force finds W1 {} infeasible",
                p.wheel_weight
            )
        });
        let refined = refined_energy(&sized, &grid, w, &brute);
        let remaining = 2.0 * (refined - brute.energy) / 9.0;
        let own =
            design_at_radius(case, &grid, w, p.wheel.radius).map_or(f64::INFINITY, |d| d.energy);
        eprintln!(
            "{label}: W1 {:.6} solver E {:.10e} (r {}, ω {}), brute force {:.10e} (r {}, ω {}), refined {:.10e}, on the grid at the solver's radius {:.10e}",
            p.wheel_weight,
            p.spin_energy,
            p.wheel.radius,
            p.wheel.spin,
            brute.energy,
            brute.radius,
            brute.spin,
            refined,
            own
        );
        assert!(
            p.spin_energy <= refined * (1.0 + CLAIMED_GAP) + remaining,
            "{label}: W1 {}: solver E {} above the brute force's {refined} (grid {})",
            p.wheel_weight,
            p.spin_energy,
            brute.energy
        );
        assert!(
            p.spin_energy >= own * (1.0 - 1e-12),
            "{label}: W1 {}: solver E {} below the least on the grid at its radius {own}",
            p.wheel_weight,
            p.spin_energy
        );
        assert!(
            p.spin_energy >= brute.energy * (1.0 - 1e-9),
            "{label}: W1 {}: solver E {} below the brute force's {}",
            p.wheel_weight,
            p.spin_energy,
            brute.energy
        );
    }
}

/// Lighter than the front's lightest wheel by 1e-4 (a hundred times the
/// claimed gap), no radius and spin meets the requirements even at the
/// grid stations alone (a relaxation: what it finds feasible may still
/// fail between stations, so a failure here is to be confirmed with
/// `check`).
fn assert_nothing_lighter(case: &Case, solution: &Solution, label: &str) {
    let grid = Grid::new(&case.problem, SEARCH_GRID);
    let lightest = &solution.points[0];
    let lighter = lightest.wheel.fraction * (1.0 - 1e-4);
    if lighter >= case.problem.wheel.weight_fraction.lo {
        let found = brute_force(case, &grid, lighter, Some(lightest.wheel.radius));
        assert!(
            found.is_none(),
            "{label}: a wheel 1e-4 lighter than the lightest, {} lbf, is feasible: {found:?}",
            lightest.wheel_weight
        );
    }
}

fn optimal(case: &Case, label: &str) -> Solution {
    let solution = case.solved();
    assert_eq!(solution.status, Status::Optimal, "{label}");
    assert!(!solution.points.is_empty(), "{label}");
    eprintln!(
        "{label}: {:?}, {} points",
        solution.optimality,
        solution.points.len()
    );
    solution
}

// ---------------------------------------------------------------------------
// 1. Fronts of each kind

/// The shipped example's longitudinal requirement, kept in every case
/// where the longitudinal mode is not the subject.
const LONGITUDINAL: &[Written] = &[("hurwitz", 0.0)];

fn assert_front_of(lateral: &[Written]) {
    let label = table(lateral);
    let case = Case::new(lateral, LONGITUDINAL, &[]);
    let solution = optimal(&case, &label);
    assert_meets_everywhere(&case, &solution.points, &label);
    assert_front_matches_brute_force(&case, &solution, &label);
    assert_nothing_lighter(&case, &solution, &label);
}

#[test]
fn a_hurwitz_front_is_the_brute_force_optimum() {
    assert_front_of(&[("hurwitz", 0.01)]);
}

#[test]
fn a_decay_rate_front_is_the_brute_force_optimum() {
    assert_front_of(&[("decay_rate", 0.002)]);
}

#[test]
fn a_half_time_front_is_the_brute_force_optimum() {
    assert_front_of(&[("half_time", 300.0)]);
}

#[test]
fn a_damping_front_is_the_brute_force_optimum() {
    assert_front_of(&[("damping", 0.003)]);
}

/// With almost no drag (CD = 10⁻⁷) the lateral quartic has a fast pair of
/// roots (about ±318 rad/s in the load's units) beside the slow, lightly
/// damped one. The fast pair moves far across a box in absolute terms but
/// little beside its own distance from the others; judged against the slow
/// pair's separation instead, the damping proof gave up on every box wider
/// than 3·10⁻⁴ of the envelope and called the problem infeasible (found by
/// review). Each front point is checked against the roots on a dense grid.
#[test]
fn a_fast_mode_does_not_stall_the_damping_proof_of_a_slow_one() {
    let lateral = [("damping", 0.001)];
    let label = format!("{} with cd = 1e-7", table(&lateral));
    let case = Case::new(&lateral, LONGITUDINAL, &[("cd", "1e-7".to_owned())]);
    let solution = optimal(&case, &label);
    assert_eq!(solution.points.len(), FRONT_POINTS, "{label}");
    assert_meets_everywhere(&case, &solution.points, &label);
}

/// The pitch mode of the shipped box is barely damped (ζ about 6·10⁻⁶ at
/// worst for these wheels) and its root moves mostly in frequency across a
/// box. Its damping proof boxed the box's spread of p(z) first and rotated
/// it by 1/p′ after, which mixed that motion into the real part (600 times
/// too wide, found by review): no longitudinal damping requirement could be
/// proven, even 10⁻⁹. Then, with that fixed, a requirement of 5·10⁻⁶ still
/// took more boxes than a proof may use, because boxes were split across
/// the variable that moved the roots most rather than the one its open
/// margin varied along: the problem was called infeasible (second review).
#[test]
fn a_barely_damped_pitch_mode_has_its_damping_proven() {
    let longitudinal = [("damping", 5e-6)];
    let label = format!("longitudinal {}", table(&longitudinal));
    let case = Case::new(&[("hurwitz", 0.01)], &longitudinal, &[]);
    let solution = optimal(&case, &label);
    assert_eq!(solution.points.len(), FRONT_POINTS, "{label}");
    assert_meets_everywhere(&case, &solution.points, &label);
}

/// A strongly damped sway (CYβ = −40) on a wide envelope: across it the
/// lateral pair of every design turns from complex into two real roots,
/// where no rectangle isolates either root. Every such proof used to end
/// undecided, and the problem was called infeasible (first review); a disc
/// about the real axis now holds the pair, or, beside an enclosed complex
/// pair, the quadratic Vieta's formulas leave.
#[test]
fn a_pair_of_roots_turning_real_inside_the_envelope_has_its_damping_proven() {
    let lateral = [("damping", 0.27)];
    let label = format!("overdamped sway, lateral {}", table(&lateral));
    let case = Case::new(
        &lateral,
        LONGITUDINAL,
        &[
            ("cy_beta", "-40.0".to_owned()),
            ("drag_to_weight", "[0.0964, 0.482]".to_owned()),
            ("cable_length", "[384.0, 1921.0]".to_owned()),
        ],
    );
    let solution = optimal(&case, &label);
    assert_meets_everywhere(&case, &solution.points, &label);
    // The case is what it claims: for every design the count of real
    // lateral roots changes across the envelope.
    let at = Grid::new(&case.problem, SEARCH_GRID).stations;
    for p in &solution.points {
        let mass = case.problem.system.mass(&p.wheel);
        let real_roots: Vec<usize> = at
            .iter()
            .map(|s| {
                let r = roots(&quartic(Mode::Lateral, &mass, s));
                r.iter().filter(|z| z.im.abs() <= 1e-9 * z.norm()).count()
            })
            .collect();
        let (fewest, most) = (
            real_roots.iter().min().unwrap(),
            real_roots.iter().max().unwrap(),
        );
        assert!(
            fewest < most,
            "{label}: {:?} has {fewest} real roots everywhere",
            p.wheel
        );
    }
}

/// A sway so strongly damped (CYβ ≈ −410) that inside the envelope a real
/// root meets the lateral pair as it turns real: three roots nearly at one
/// point, which neither a rectangle nor a disc of two holds apart (third
/// review: every proof ended undecided and the problem was called
/// infeasible, though a wheel of true worst ζ 0.44 existed); one disc holds
/// all three.
#[test]
fn three_roots_meeting_inside_the_envelope_have_their_damping_proven() {
    let lateral = [("damping", 0.3)];
    let label = format!("three roots meeting, lateral {}", table(&lateral));
    let case = Case::new(
        &lateral,
        LONGITUDINAL,
        &[
            ("cd", "0.5974394071329586".to_owned()),
            ("cy_beta", "-409.9669776382831".to_owned()),
            ("cn_beta", "3.3951705486969077".to_owned()),
            (
                "drag_to_weight",
                "[0.20893087970384125, 1.0446543985192063]".to_owned(),
            ),
            (
                "cable_length",
                "[146.6961918681906, 733.480959340953]".to_owned(),
            ),
        ],
    );
    let solution = optimal(&case, &label);
    assert_meets_everywhere(&case, &solution.points, &label);
    // The case is what it claims: for a wheel met on the way (third
    // review), three roots come together near D/W 0.98 and a 243 ft cable
    // (within 3 % of their size of each other at the point the review
    // found; a spread like the cube root of the distance from it, so
    // within 15 % on a grid of a few thousand points around it).
    let mass = case.problem.system.mass(&Wheel {
        shape: WheelShape::Disk,
        fraction: 0.07596692345950662,
        radius: 1.313701426199998,
        spin: 349.13011788045367,
    });
    let tightest = stations(&case.problem, (0.97, 0.99), (235.0, 250.0), (41, 41))
        .iter()
        .map(|s| {
            let r = roots(&quartic(Mode::Lateral, &mass, s));
            (0..4)
                .map(|skip| {
                    let three: Vec<Complex<f64>> =
                        (0..4).filter(|&k| k != skip).map(|k| r[k]).collect();
                    let size = three.iter().map(|z| z.norm()).fold(0.0, f64::max);
                    let spread = (0..3)
                        .flat_map(|i| (0..3).map(move |j| (i, j)))
                        .map(|(i, j)| (three[i] - three[j]).norm())
                        .fold(0.0, f64::max);
                    spread / size
                })
                .fold(f64::INFINITY, f64::min)
        })
        .fold(f64::INFINITY, f64::min);
    assert!(
        tightest < 0.15,
        "{label}: the closest three roots are {tightest} apart"
    );
}

/// Near the best worst-case damping ratio or decay rate any wheel reaches
/// (0.00371 and 0.00302 1/s, as the diagnoses of unreachable ones say),
/// the spins meeting the requirement form a narrow window that closes
/// from both ends as the wheel gets lighter: the lightest wheel is where
/// it closes, not at the tip-speed limit.
const NEAR_THE_BEST: [Written; 2] = [("damping", 0.0036), ("decay_rate", 0.0029)];

/// Just below the best any wheel reaches.
const JUST_BELOW_THE_BEST: [Written; 2] = [("damping", 0.0037), ("decay_rate", 0.003)];

#[test]
fn nothing_lighter_meets_a_requirement_near_the_best_reachable() {
    for lateral in NEAR_THE_BEST {
        let label = table(&[lateral]);
        let case = Case::new(&[lateral], LONGITUDINAL, &[]);
        let solution = optimal(&case, &label);
        assert_meets_everywhere(&case, &solution.points, &label);
        assert_nothing_lighter(&case, &solution, &label);
    }
}

#[test]
fn a_requirement_just_below_the_best_reachable_is_met() {
    for lateral in JUST_BELOW_THE_BEST {
        let label = table(&[lateral]);
        let case = Case::new(&[lateral], LONGITUDINAL, &[]);
        let solution = case.solved();
        if let Status::Infeasible(d) = &solution.status {
            let at = Grid::new(&case.problem, CHECK_GRID).stations;
            let mass = case.problem.system.mass(&d.best_wheel);
            let excess = worst_excess(&case.lateral, Mode::Lateral, &mass, &at);
            panic!(
                "{label} called infeasible, yet the diagnosis' own wheel {:?} meets it at every station of a {CHECK_GRID:?} grid, by {:e} at least",
                d.best_wheel, excess[0].0
            );
        }
        assert_meets_everywhere(&case, &solution.points, &label);
        assert_front_matches_brute_force(&case, &solution, &label);
    }
}

// ---------------------------------------------------------------------------
// 2. Combined requirements

/// Every requirement of `lateral` and `longitudinal` holds on the check
/// grid for every front point; the energies match the brute force; and
/// each point needs at least the energy of each requirement alone at its
/// weight (each alone, the other mode held only to plain stability,
/// which every kind with a bound ≥ 0 implies, is a relaxation: its
/// optimum is no higher, and the solver's is within `CLAIMED_GAP` of it).
fn assert_combined(lateral: &[Written], longitudinal: &[Written]) -> (Case, Solution) {
    let label = format!(
        "lateral {} longitudinal {}",
        table(lateral),
        table(longitudinal)
    );
    let case = Case::new(lateral, longitudinal, &[]);
    let solution = optimal(&case, &label);
    assert_meets_everywhere(&case, &solution.points, &label);
    let plain: &[Written] = &[("hurwitz", 0.0)];
    let alone: Vec<Case> = lateral
        .iter()
        .map(|&r| Case::new(&[r], plain, &[]))
        .chain(longitudinal.iter().map(|&r| Case::new(plain, &[r], &[])))
        .collect();
    for single in &alone {
        for p in &solution.points {
            let relaxed = design_at_weight(
                &single.problem,
                &settings(&single.problem),
                p.wheel.fraction,
            )
            .expect("solver starts")
            .unwrap_or_else(|| {
                panic!(
                    "{label}: W1 {} is infeasible for one requirement alone",
                    p.wheel_weight
                )
            });
            assert!(
                p.spin_energy >= relaxed.spin_energy * (1.0 - CLAIMED_GAP),
                "{label}: W1 {} needs E {} < {} for one requirement alone",
                p.wheel_weight,
                p.spin_energy,
                relaxed.spin_energy
            );
        }
    }
    assert_front_matches_brute_force(&case, &solution, &label);
    (case, solution)
}

/// Hurwitz margin and damping ratio together: each alone is met by
/// light wheels at the tip-speed limit, together only where the spins
/// meeting the one overlap those meeting the other.
const HURWITZ_AND_DAMPING: &[Written] = &[("hurwitz", 0.01), ("damping", 0.003)];

#[test]
fn hurwitz_and_damping_together_on_the_lateral_mode() {
    assert_combined(HURWITZ_AND_DAMPING, LONGITUDINAL);
}

#[test]
fn nothing_lighter_meets_hurwitz_and_damping_together() {
    let case = Case::new(HURWITZ_AND_DAMPING, LONGITUDINAL, &[]);
    let solution = optimal(&case, "lateral η and ζ");
    assert_nothing_lighter(&case, &solution, "lateral η and ζ");
}

#[test]
fn three_lateral_kinds_together() {
    let (case, solution) = assert_combined(
        &[
            ("hurwitz", 0.005),
            ("decay_rate", 0.0025),
            ("damping", 0.003),
        ],
        LONGITUDINAL,
    );
    assert_nothing_lighter(&case, &solution, "three lateral kinds");
}

#[test]
fn a_longitudinal_decay_rate_with_lateral_requirements() {
    // The example's pitch–surge mode decays at about 5e-6 1/s everywhere
    // (the box alone is nearly neutral in pitch); 1e-6 leaves a factor 5.
    let lateral: &[Written] = &[("hurwitz", 0.01), ("damping", 0.003)];
    let longitudinal: &[Written] = &[("decay_rate", 1e-6)];
    let case = Case::new(lateral, longitudinal, &[]);
    let grid = Grid::new(&case.problem, SEARCH_GRID);
    let heaviest = case.problem.wheel.weight_fraction.hi;
    assert!(
        brute_force(&case, &grid, heaviest, None).is_some(),
        "the heaviest wheel meets every requirement at every grid station"
    );
    assert_combined(lateral, longitudinal);
}

// ---------------------------------------------------------------------------
// 3. The blind spot of η

/// The η blind spot, built with a box that is weathercock unstable in
/// yaw (`Cnβ < 0`). With `X0 = −D` and `D/a = K`, Eq. (4)'s last
/// coefficient is `a4 = K (Nv U0 + H²/A')`, the yaw stiffness: the
/// aerodynamic part `Nv U0 = qS b Cnβ` is now negative, and the wheel's
/// gyroscopic stiffness `s = H²/A'` must make up for it. The cheapest spin
/// that η accepts puts `s` just above `−Nv U0` at the envelope's highest
/// D/W, where `a4 → 0⁺` and a real root `≈ −a4/a3` walks to 0, while
/// `a3 = Nv D + y s = −Nv (y U0 − D) > 0` stays put and `η` tends to
/// `1 − a0 a3/(a1 a2)`, well clear of its bound. So the η design barely
/// decays at all; a decay-rate requirement must reject it and spin the
/// wheel faster.
#[test]
fn a_decay_rate_requirement_resizes_the_design_eta_accepts_as_a4_goes_to_zero() {
    let unstable_in_yaw = [("cn_beta", "-0.05".to_owned())];
    let sigma = 2e-4;
    let eta_only = Case::new(&[("hurwitz", 0.01)], LONGITUDINAL, &unstable_in_yaw);
    let with_decay = Case::new(
        &[("hurwitz", 0.01), ("decay_rate", sigma)],
        LONGITUDINAL,
        &unstable_in_yaw,
    );
    let accepted = optimal(&eta_only, "η alone, Cnβ < 0");
    assert_meets_everywhere(&eta_only, &accepted.points, "η alone, Cnβ < 0");
    let at = Grid::new(&eta_only.problem, CHECK_GRID).stations;
    let dir = common::scratch("blind-spot");
    let file = dir.join("decay.toml");
    std::fs::write(&file, &with_decay.text).unwrap();
    for p in &accepted.points {
        let mass = eta_only.problem.system.mass(&p.wheel);
        let eta_worst = worst(Need::Hurwitz(0.0), Mode::Lateral, &mass, &at);
        let (sigma_worst, delta, _) =
            worst_excess(&[Need::Decay(0.0)], Mode::Lateral, &mass, &at)[0];
        // Where −Nv U0 = −qS b Cnβ, which grows with q ∝ δ, is largest.
        assert_eq!(delta, eta_only.problem.envelope.drag_to_weight.hi);
        eprintln!(
            "η design W1 {}: worst η {eta_worst}, worst σ {sigma_worst:e} 1/s",
            p.wheel_weight
        );
        // η five times its bound, yet a mode that takes weeks to halve.
        assert!(
            eta_worst >= 0.05 && sigma_worst < 1e-6,
            "W1 {}: η {eta_worst}, σ {sigma_worst}",
            p.wheel_weight
        );
        // `check` with the decay requirement fails that design …
        let out = common::run(&[
            "check",
            file.to_str().unwrap(),
            "--fraction",
            &p.wheel.fraction.to_string(),
            "--radius",
            &p.wheel.radius.to_string(),
            "--spin",
            &p.wheel.spin.to_string(),
            "--out",
            dir.to_str().unwrap(),
        ]);
        let said = common::stdout(&out);
        assert_eq!(out.status.code(), Some(1), "{said}");
        assert!(
            said.contains("decay_rate") && said.contains("FAIL"),
            "{said}"
        );
        // … and the solver resizes it: a faster, costlier wheel of the
        // same weight that decays at σ; or, where the η design already
        // runs at the tip-speed limit (the lightest), none of that weight.
        let resized = design_at_weight(
            &with_decay.problem,
            &settings(&with_decay.problem),
            p.wheel.fraction,
        )
        .expect("solver starts");
        match resized {
            Some(resized) => {
                assert!(resized.spin_energy > p.spin_energy && resized.wheel.spin > p.wheel.spin);
                assert_meets_everywhere(&with_decay, &[resized], "η and σ, Cnβ < 0, same weight");
            }
            None => {
                assert!(p.wheel.tip_speed() >= eta_only.problem.wheel.max_tip_speed * (1.0 - 1e-9));
                // Infeasible on the grid alone, so infeasible.
                assert!(
                    brute_force(
                        &with_decay,
                        &Grid::new(&with_decay.problem, SEARCH_GRID),
                        p.wheel.fraction,
                        Some(p.wheel.radius)
                    )
                    .is_none()
                );
            }
        }
    }
    let label = "η and σ, Cnβ < 0";
    let solution = optimal(&with_decay, label);
    assert_meets_everywhere(&with_decay, &solution.points, label);
    assert_front_matches_brute_force(&with_decay, &solution, label);
    assert_nothing_lighter(&with_decay, &solution, label);
}

// ---------------------------------------------------------------------------
// 4. A requirement no wheel meets

/// The worst damping ratio over `at` of a wheel spinning at `spin`, or
/// `None` as soon as some station shows `floor` or less; the stations in
/// `first` are tried first (where the best wheel so far was worst).
fn worst_damping_above(
    rest: &MassProperties,
    spin: f64,
    at: &[Station],
    first: &[usize],
    floor: f64,
) -> Option<(f64, usize)> {
    let mass = spinning(rest, spin);
    let zeta = |k: usize| damping_ratio(&roots(&quartic(Mode::Lateral, &mass, &at[k])));
    let mut lowest = (f64::INFINITY, 0);
    for k in first.iter().copied().chain(0..at.len()) {
        let z = zeta(k);
        if z <= floor {
            return None;
        }
        if z < lowest.0 {
            lowest = (z, k);
        }
    }
    Some(lowest)
}

/// The best worst-case lateral damping ratio over a scan of allowed
/// wheels (5 weights × 9 radii × 201 spins up to the tip-speed limit, the
/// bounds included), each judged at every grid station; the best spin of
/// every weight and radius that comes within 10 % of the best is then
/// refined by golden-section search between its neighbouring steps, to
/// 1e-10. Returns the best value and the wheel reaching it.
fn best_damping(case: &Case, grid: &Grid) -> (f64, Wheel) {
    const SPINS: i32 = 200;
    let b = &case.problem.wheel;
    let spins = |max: f64| {
        (0..=SPINS).map(move |k| {
            if k == 0 {
                0.0
            } else {
                max * 1e-4f64.powf(1.0 - f64::from(k) / f64::from(SPINS))
            }
        })
    };
    let wheels: Vec<(f64, f64)> = linspace(b.weight_fraction.lo, b.weight_fraction.hi, 5)
        .into_iter()
        .flat_map(|w| {
            linspace(b.radius.lo, b.radius.hi, 9)
                .into_iter()
                .map(move |r| (w, r))
        })
        .collect();
    // The best spin of each weight and radius, abandoning a spin as soon
    // as a station shows no more than the best of that wheel so far.
    let scanned: Vec<(f64, f64, usize)> = wheels
        .par_iter()
        .map(|&(w, r)| {
            let rest = at_rest(&case.problem, w, r);
            let mut best = (f64::NEG_INFINITY, 0.0, 0);
            for spin in spins(b.max_tip_speed / r) {
                if let Some((z, at)) =
                    worst_damping_above(&rest, spin, &grid.stations, &[best.2], best.0)
                {
                    best = (z, spin, at);
                }
            }
            best
        })
        .collect();
    let top = scanned
        .iter()
        .map(|s| s.0)
        .fold(f64::NEG_INFINITY, f64::max);
    let step = 1e4f64.powf(1.0 / f64::from(SPINS));
    wheels
        .par_iter()
        .zip(&scanned)
        .filter(|(_, s)| s.0 >= top - 0.1 * top.abs())
        .map(|(&(w, r), &(z, spin, at))| {
            let rest = at_rest(&case.problem, w, r);
            let max = b.max_tip_speed / r;
            let value = |x: f64| {
                worst_damping_above(&rest, x, &grid.stations, &[at], f64::NEG_INFINITY)
                    .map_or(f64::NEG_INFINITY, |v| v.0)
            };
            let bracket = if spin == 0.0 {
                (0.0, max * 1e-4)
            } else {
                ((spin / step).max(max * 1e-4), (spin * step).min(max))
            };
            let (x, v) = golden_max(value, bracket, 1e-10, |_| false);
            let best = if v > z { (v, x) } else { (z, spin) };
            let wheel = Wheel {
                shape: b.shape,
                fraction: w,
                radius: r,
                spin: best.1,
            };
            (best.0, wheel)
        })
        .reduce(
            || (f64::NEG_INFINITY, Wheel::none()),
            |x, y| if y.0 > x.0 { y } else { x },
        )
}

#[test]
fn a_damping_ratio_no_wheel_reaches_is_diagnosed_with_the_best_one_reached() {
    let case = Case::new(&[("damping", 0.5)], LONGITUDINAL, &[]);
    let solution = case.solved();
    let Status::Infeasible(d) = &solution.status else {
        panic!("damping 0.5 reported feasible: {:?}", solution.status);
    };
    assert_eq!(
        (d.mode, d.requirement.kind, d.requirement.value),
        (Mode::Lateral, Kind::Damping, 0.5)
    );
    assert!(d.best_value < 0.5, "{d:?}");
    assert_diagnosed_wheel_reaches_its_value(&case, d);
    // The best the brute force finds: each wheel judged at grid stations
    // only, which can only raise its worst case. The diagnosis' value is
    // reached by one allowed wheel, so the brute force, whose search
    // covers every allowed wheel to the resolution of its scan (refined
    // in spin to 1e-10; the weight and radius scans include the bounds,
    // where the best wheel sits), must find at least as much. The other
    // way round proves nothing: a sampled worst case is only an upper
    // bound on the true one, the brute force's as well as the solver's.
    let grid = Grid::new(&case.problem, SEARCH_GRID);
    let (best, wheel) = best_damping(&case, &grid);
    eprintln!(
        "diagnosis: ζ {} with {:?}; brute force: ζ {best} with {wheel:?}",
        d.best_value, d.best_wheel
    );
    assert!(
        best >= d.best_value * (1.0 - 1e-6),
        "brute force {best} < diagnosis {}",
        d.best_value
    );
    // No wheel the brute force tried comes near 0.5 even at grid stations.
    assert!(best < 0.5);

    // The command line: exit 1, and the best value in the requirement's
    // own terms.
    let dir = common::scratch("damping-0.5");
    let file = dir.join("damping.toml");
    std::fs::write(&file, &case.text).unwrap();
    let out = common::run(&[
        "solve",
        file.to_str().unwrap(),
        "--points",
        "5",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let text = common::stdout(&out);
    let said = text
        .split("damping ratio any allowed wheel reaches is ")
        .nth(1)
        .unwrap_or_else(|| panic!("no best damping ratio in {text}"));
    let said: f64 = said
        .split(|c: char| c.is_whitespace() || c == ',' || c == '(')
        .next()
        .unwrap()
        .parse()
        .unwrap_or_else(|e| panic!("{e}: {text}"));
    // Printed to three significant digits.
    assert!(
        (said - d.best_value).abs() <= 5e-3 * d.best_value,
        "{said} vs {}",
        d.best_value
    );
    assert!(text.contains("0.5"), "{text}");
}

/// The diagnosis' wheel is allowed, and its damping ratio at the station
/// the diagnosis names, from the oracle's roots, is the value reported.
fn assert_diagnosed_wheel_reaches_its_value(case: &Case, d: &Diagnosis) {
    let b = &case.problem.wheel;
    let w = &d.best_wheel;
    assert!(b.weight_fraction.lo <= w.fraction && w.fraction <= b.weight_fraction.hi);
    assert!(b.radius.lo <= w.radius && w.radius <= b.radius.hi);
    assert!(w.tip_speed() <= b.max_tip_speed * (1.0 + 1e-12));
    let station = Station {
        delta: d.worst.drag_to_weight,
        cable: d.worst.cable_length,
        flight: case.problem.system.flight(d.worst.drag_to_weight),
    };
    let mass = case.problem.system.mass(w);
    let there = damping_ratio(&roots(&quartic(Mode::Lateral, &mass, &station)));
    assert!(
        (there - d.worst.value).abs() <= 1e-9 * there.abs(),
        "{there} vs {:?}",
        d.worst
    );
    assert_eq!(d.worst.value, d.best_value);
}

// ---------------------------------------------------------------------------
// 5. Scale invariance
//
// What a change of the load's weight W → kW leaves alone, with every
// length, the wheel's fraction w, radius r and spin ω1, and δ = D/W fixed:
// m = W/g and every inertia (mass × fixed lengths²) scale by k; D = δW,
// q = D/(S CD) and K = T0/l by k; U0 = √(2q/ρ) by √k; the derivatives
// (qS/U0)·slope by √k; H = C1 ω1 by k and s = H²/A' by k. In Eq. (4),
// a0 = mC', a2 = KC' + Nv m U0 + m s and a4 = K(Nv U0 + s) scale by k²,
// a1 = y C' and a3 = Nv D + y s by k^{3/2}; in Eq. (3) divided by l², the
// same (a1 and a3 are one derivative times a mass or a force). So
// p(λ) = k²·[a0 λ⁴ + k^{-1/2} a1 λ³ + a2 λ² + k^{-1/2} a3 λ + a4]: the
// aerodynamic damping falls like k^{-1/2} against the inertia and the
// stiffness, and the roots move — but each ratio in
// η = 1 − a0a3/(a1a2) − a1a4/(a2a3) pairs an odd coefficient with an even
// one above and below, so η is the same function of (w, r, ω1). A front
// held to Hurwitz margins is therefore the same in w, r and ω1, with wheel
// weights and energies (E = ½ C1 ω1²) k times as large.
//
// Scaling the air density ρ → kρ as well keeps U0, makes every derivative
// scale by k and every coefficient by k²: the roots themselves stay, and
// a front held to any kind of requirement is the same.

/// The weight (and air density) scale factors of the tests, from 1e-6 to
/// 1e12.
const SCALES: [f64; 7] = [1e-6, 1e-3, 1.0, 1e3, 1e6, 1e9, 1e12];

/// The shipped example's weight and air density.
const WEIGHT: f64 = 10_000.0;
const AIR_DENSITY: f64 = 0.002377;

/// The example with its weight and air density set.
fn scaled_or_refused(
    lateral: &[Written],
    weight: f64,
    air_density: f64,
) -> Result<Case, (String, String)> {
    Case::try_new(
        lateral,
        LONGITUDINAL,
        &[
            ("weight", format!("{weight:e}")),
            ("air_density", format!("{air_density:e}")),
        ],
    )
}

fn scaled(lateral: &[Written], weight: f64, air_density: f64) -> Case {
    scaled_or_refused(lateral, weight, air_density).unwrap_or_else(|(_, error)| {
        panic!("weight {weight:e}, air density {air_density:e}: {error}")
    })
}

#[test]
fn the_quartics_scale_with_the_weight_as_the_invariance_needs() {
    let base = scaled(&[("hurwitz", 0.01)], WEIGHT, AIR_DENSITY);
    let wheel = |case: &Case| {
        case.problem.system.mass(&Wheel {
            shape: case.problem.wheel.shape,
            fraction: 0.05,
            radius: 3.0,
            spin: 40.0,
        })
    };
    for k in SCALES {
        for (density_too, odd_power) in [(false, 1.5), (true, 2.0)] {
            let rho = if density_too {
                AIR_DENSITY * k
            } else {
                AIR_DENSITY
            };
            let case = scaled(&[("hurwitz", 0.01)], WEIGHT * k, rho);
            for (delta, l) in [(0.03, 60.0), (0.07, 100.0), (0.1, 150.0)] {
                for mode in Mode::ALL {
                    let station = |c: &Case| Station {
                        delta,
                        cable: l,
                        flight: c.problem.system.flight(delta),
                    };
                    let a = quartic(mode, &wheel(&base), &station(&base));
                    let b = quartic(mode, &wheel(&case), &station(&case));
                    for i in 0..5 {
                        let power = if i % 2 == 0 { 2.0 } else { odd_power };
                        let expected = a[i] * k.powf(power);
                        assert!(
                            (b[i] - expected).abs() <= 1e-12 * expected.abs(),
                            "k {k}, density scaled {density_too}, {} a{i}: {} vs {expected}",
                            mode.name(),
                            b[i]
                        );
                    }
                }
            }
        }
    }
}

/// The front of `scaled` is that of `reference` in fractions, radii and
/// spins to 1e-9, with weights and energies `k` times as large.
fn assert_same_front(reference: &Solution, scaled: &Solution, k: f64, label: &str) {
    assert_eq!(scaled.status, Status::Optimal, "{label}");
    assert_eq!(reference.points.len(), scaled.points.len(), "{label}");
    let same = |x: f64, y: f64| (x - y).abs() <= 1e-9 * x.abs().max(y.abs());
    for (p, q) in reference.points.iter().zip(&scaled.points) {
        for (what, x, y) in [
            ("wheel fraction", p.wheel.fraction, q.wheel.fraction),
            ("radius", p.wheel.radius, q.wheel.radius),
            ("spin", p.wheel.spin, q.wheel.spin),
            ("wheel weight / k", p.wheel_weight, q.wheel_weight / k),
            ("spin energy / k", p.spin_energy, q.spin_energy / k),
        ] {
            assert!(same(x, y), "{label}: {what} {y} vs {x}");
        }
    }
}

#[test]
fn hurwitz_fronts_are_the_same_in_fractions_for_weights_from_1e_minus_6_to_1e12_times_the_example()
{
    let reference = scaled(&[("hurwitz", 0.01)], WEIGHT, AIR_DENSITY).solved();
    for k in SCALES {
        let solution = scaled(&[("hurwitz", 0.01)], WEIGHT * k, AIR_DENSITY).solved();
        assert_same_front(
            &reference,
            &solution,
            k,
            &format!("hurwitz, weight × {k:e}"),
        );
    }
}

#[test]
fn fronts_of_every_kind_are_the_same_when_weight_and_air_density_scale_together() {
    for lateral in [&[("damping", 0.003)][..], &[("decay_rate", 0.002)][..]] {
        let reference = scaled(lateral, WEIGHT, AIR_DENSITY).solved();
        for k in SCALES {
            let solution = scaled(lateral, WEIGHT * k, AIR_DENSITY * k).solved();
            let label = format!("{}, weight and air density × {k:e}", table(lateral));
            assert_same_front(&reference, &solution, k, &label);
        }
    }
}

/// Beyond 1e-6…1e12 (1e-50 and 1e40 lbf, as the issue tried): the same
/// fractions again, or a refusal with exit 2 that names the key. Held to
/// a Hurwitz margin the weight alone scales; held to a damping ratio, the
/// air density with it.
#[test]
fn extreme_weights_give_the_same_fractions_or_are_refused() {
    let dir = common::scratch("extreme-weights");
    for (lateral, density_too) in [
        (&[("hurwitz", 0.01)][..], false),
        (&[("damping", 0.003)][..], true),
    ] {
        let reference = scaled(lateral, WEIGHT, AIR_DENSITY).solved();
        for weight in [1e-50, 1e40] {
            let k = weight / WEIGHT;
            let rho = if density_too {
                AIR_DENSITY * k
            } else {
                AIR_DENSITY
            };
            let label = format!(
                "{}, weight {weight:e} lbf, air density {rho:e}",
                table(lateral)
            );
            match scaled_or_refused(lateral, weight, rho) {
                Ok(case) => assert_same_front(&reference, &case.solved(), k, &label),
                Err((text, _)) => {
                    let file = dir.join("extreme.toml");
                    std::fs::write(&file, &text).unwrap();
                    let out = common::run(&[
                        "solve",
                        file.to_str().unwrap(),
                        "--out",
                        dir.to_str().unwrap(),
                    ]);
                    let said = common::stderr(&out);
                    assert_eq!(out.status.code(), Some(2), "{label}: {said}");
                    assert!(
                        said.contains("load.weight") || said.contains("aero.air_density"),
                        "{label}: {said}"
                    );
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------
// 4. Modes at the edge of stability

/// Two problems where the pitch–surge mode is within rounding of neutral
/// at an envelope corner for small wheels (η ≈ 1e-20 there, against a
/// `hurwitz = 0` that asks η > 0): designs were sized at that edge, none
/// could be proven, and the search moved up from them until it gave up.
/// Each has a design that `check` proves; the front must exist and start
/// no heavier than it.
#[test]
fn a_nearly_neutral_pitch_mode_does_not_hide_a_proven_design() {
    let cases = [
        (
            &[("decay_rate", 1e-3)][..],
            vec![
                ("weight", "15000.0".to_owned()),
                ("cable_length", "[50.0, 120.0]".to_owned()),
            ],
            (0.032, 1.5307692307692309, 389.65415311853377),
        ),
        (
            &[("damping", 2e-3)][..],
            vec![
                ("weight", "6000.0".to_owned()),
                ("cn_beta", "0.5".to_owned()),
                ("drag_to_weight", "[0.02, 0.15]".to_owned()),
                ("cable_length", "[65.0, 200.0]".to_owned()),
            ],
            (0.2, 1.0, 103.3),
        ),
    ];
    for (lateral, edits, (fraction, radius, spin)) in cases {
        let case = Case::new(lateral, LONGITUDINAL, &edits);
        let label = format!("{} with {edits:?}", table(lateral));
        let wheel = Wheel {
            shape: case.problem.wheel.shape,
            fraction,
            radius,
            spin,
        };
        let report = optimizer::check::check_design(&case.problem, &wheel);
        assert!(report.pass(), "{label}: check proves {wheel:?}");
        let solution = case.solved();
        assert_eq!(solution.status, Status::Optimal, "{label}");
        assert!(
            solution.points[0].wheel.fraction <= fraction,
            "{label}: the front starts at W1/W {} above the proven {fraction}",
            solution.points[0].wheel.fraction
        );
        assert_meets_everywhere(&case, &solution.points, &label);
    }
}

/// A damping ratio of 0 is plain stability. Sized as a damping ratio of
/// 1e-9 it left sector tests no proof could resolve, and the front kept 3
/// of 30 points, starting 64 % heavier than a design `check` proves.
/// Every kind with a bound of 0 must give the front of plain stability.
#[test]
fn a_damping_ratio_of_zero_gives_the_whole_front_of_plain_stability() {
    let edits = vec![
        ("weight", "5000.0".to_owned()),
        ("cable_length", "[50.0, 150.0]".to_owned()),
    ];
    let proven = Wheel {
        shape: WheelShape::Disk,
        fraction: 0.03194538182090036,
        radius: 1.6000000004004504,
        spin: 353.9834559595915,
    };
    let plain = Case::new(&[("hurwitz", 0.0)], LONGITUDINAL, &edits).solved();
    assert_eq!(plain.status, Status::Optimal);
    for kind in ["damping", "decay_rate"] {
        let case = Case::new(&[(kind, 0.0)], LONGITUDINAL, &edits);
        let label = format!("lateral {kind} = 0");
        assert!(
            optimizer::check::check_design(&case.problem, &proven).pass(),
            "{label}: check proves {proven:?}"
        );
        let solution = case.solved();
        assert_eq!(solution.status, Status::Optimal, "{label}");
        assert_eq!(solution.points.len(), FRONT_POINTS, "{label}");
        assert!(
            solution.points[0].wheel.fraction <= proven.fraction,
            "{label}"
        );
        for (p, q) in solution.points.iter().zip(&plain.points) {
            assert_eq!(p.wheel, q.wheel, "{label}: the front of plain stability");
        }
        assert_meets_everywhere(&case, &solution.points, &label);
    }
}
