//! The solver's proofs against oracles written here from the physics. The
//! grids take Eqs. (3) and (4) from the model crate; Eq. (5), the margin
//! `η = Δ3/(a1a2a3)` with `Δ3 = a3(a1a2 − a0a3) − a1²a4`, the grids, the
//! spin scans and the searches are written here and share nothing with the
//! solver's margins, spin sets or proofs. The grids are ten times denser
//! than the solver's in both D/W and cable length, nothing here assumes
//! that a worst case lies on a cable limit, and the least margin of a grid
//! is evaluated again in double-double arithmetic from Eqs. (3) and (4)
//! written out here, so that a bound is held to the exact margin.
//!
//! * Random wheels on random problems, wheels whose margin dips inside the
//!   envelope, and the front points of random solves: a proven bound is
//!   never above the exact margin at a grid point, and no bound above it
//!   is ever proven; a requirement not proven comes with a point that
//!   shows why.
//! * Where the least margin is at a corner, a front point's bound is within
//!   1e-9 of it (ignored: the bound can be 1e-6, or all the way to the
//!   requirement, below).
//! * A narrow dip between grid points: a design that every grid passes and
//!   the proof refutes.
//! * `Cnβ = 0`: no wheel stabilises the lateral mode, since `Δ3 ≡ 0` for
//!   every spin.
//! * The lightest wheel of a wide envelope against a brute-force search:
//!   radius scan, spin scan, weight bisection.

mod common;

use model::{Mode, Units, Wheel, WheelShape};
use optimizer::check::{CheckReport, check_design};
use optimizer::problem::Problem;
use optimizer::proof::{Outcome, Prover};
use optimizer::requirement::{Kind, ModeRequirements, Region};
use optimizer::{FrontPoint, ModeReport, SolveSettings, Status, Verdict, solve};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use rayon::prelude::*;

/// Dense oracle grid, D/W × cable length: ten times the solver's sampling
/// grid (21 × 11) per axis.
const DENSE: (usize, usize) = (201, 101);
/// Relative rounding of `η` per unit of the terms it is the difference of:
/// each coefficient carries a few ulps from its expansion, and each ratio
/// of [`eta_rounding`] is a product of four of them.
const ROUNDING: f64 = 1e-13;
/// How close to the grid's minimum a proven bound must be where that
/// minimum is at a corner, relative.
const CORNER_TOLERANCE: f64 = 1e-9;

/// Eq. (5) as a margin: `η = Δ3/(a1a2a3)`, `−∞` unless every `ai > 0`.
fn eta(a: &[f64; 5]) -> f64 {
    if a.iter().any(|&x| x.is_nan() || x <= 0.0) {
        return f64::NEG_INFINITY;
    }
    let delta3 = a[3] * (a[1] * a[2] - a[0] * a[3]) - a[1] * a[1] * a[4];
    delta3 / (a[1] * a[2] * a[3])
}

/// How far `η` as computed in `f64` may be from the exact `η` of the
/// problem's numbers: `η = 1 − a0a3/(a1a2) − a1a4/(a2a3)` loses the
/// rounding of both ratios to the cancellation. It is also as close as any
/// `f64` evaluation of the expanded quartic can resolve `η`.
fn eta_rounding(a: &[f64; 5]) -> f64 {
    if a.iter().any(|&x| x.is_nan() || x <= 0.0) {
        return 0.0;
    }
    ROUNDING * (1.0 + a[0] * a[3] / (a[1] * a[2]) + a[1] * a[4] / (a[2] * a[3]))
}

/// `n` evenly spaced values from `lo` to `hi`, both included.
fn linspace(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| {
        if i + 1 == n {
            hi
        } else {
            lo + (hi - lo) * i as f64 / (n - 1) as f64
        }
    })
}

/// `n` geometrically spaced values from `lo` to `hi`, both included.
fn geomspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    linspace(lo.ln(), hi.ln(), n)
        .map(|x| x.exp().clamp(lo, hi))
        .collect()
}

/// The quartic of `mode` at one flight condition, in `f64`.
fn quartic(problem: &Problem, wheel: &Wheel, mode: Mode, delta: f64, l: f64) -> [f64; 5] {
    let system = &problem.system;
    model::quartic(mode, &system.mass(wheel), &system.flight(delta), l)
}

/// A double-double number `hi + lo` with `|lo| ≤ ulp(hi)/2`: about 32
/// significant digits, enough that the margins below are exact to far
/// beyond any rounding a proof allows itself (Dekker's products with a
/// fused multiply–add, Knuth's two-sum).
#[derive(Debug, Clone, Copy)]
struct Dd {
    hi: f64,
    lo: f64,
}

impl Dd {
    fn from(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }

    /// `a + b` exactly, as a sum and its error.
    fn two_sum(a: f64, b: f64) -> Dd {
        let s = a + b;
        let v = s - a;
        Dd {
            hi: s,
            lo: (a - (s - v)) + (b - v),
        }
    }

    /// `a + b` exactly when `|a| ≥ |b|`.
    fn fast_two_sum(a: f64, b: f64) -> Dd {
        let s = a + b;
        Dd {
            hi: s,
            lo: b - (s - a),
        }
    }

    fn sqrt(self) -> Dd {
        if self.hi <= 0.0 {
            return Dd::from(self.hi.max(0.0).sqrt());
        }
        // One Newton step from the f64 root doubles its digits.
        let x = Dd::from(self.hi.sqrt());
        x + (self - x * x) / (x + x)
    }

    fn square(self) -> Dd {
        self * self
    }

    fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
}

impl std::ops::Add for Dd {
    type Output = Dd;
    fn add(self, b: Dd) -> Dd {
        let s = Dd::two_sum(self.hi, b.hi);
        let t = Dd::two_sum(self.lo, b.lo);
        let s = Dd::fast_two_sum(s.hi, s.lo + t.hi);
        Dd::fast_two_sum(s.hi, s.lo + t.lo)
    }
}

impl std::ops::Neg for Dd {
    type Output = Dd;
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl std::ops::Sub for Dd {
    type Output = Dd;
    fn sub(self, b: Dd) -> Dd {
        self + -b
    }
}

impl std::ops::Mul for Dd {
    type Output = Dd;
    fn mul(self, b: Dd) -> Dd {
        let p = self.hi * b.hi;
        let e = self.hi.mul_add(b.hi, -p) + (self.hi * b.lo + self.lo * b.hi);
        Dd::fast_two_sum(p, e)
    }
}

impl std::ops::Div for Dd {
    type Output = Dd;
    fn div(self, b: Dd) -> Dd {
        let q1 = self.hi / b.hi;
        let r = self - b * Dd::from(q1);
        let q2 = r.hi / b.hi;
        let r = r - b * Dd::from(q2);
        let q3 = r.hi / b.hi;
        Dd::fast_two_sum(q1, q2) + Dd::from(q3)
    }
}

/// Eqs. (3) and (4) written out afresh in double-double from the problem's
/// numbers (mass properties, flight condition and derivatives as the model
/// states them), sharing no code with the model crate's expansion.
fn exact_quartic(problem: &Problem, wheel: &Wheel, mode: Mode, delta: f64, l: f64) -> [Dd; 5] {
    exact_quartic_terms(problem, wheel, mode, delta, l)
        .map(|terms| terms.into_iter().fold(Dd::from(0.0), |sum, t| sum + t))
}

/// The terms of each coefficient of [`exact_quartic`], in double-double:
/// their sum is the coefficient, the sum of their sizes the scale its
/// rounding in `f64` is relative to.
fn exact_quartic_terms(
    problem: &Problem,
    wheel: &Wheel,
    mode: Mode,
    delta: f64,
    l: f64,
) -> [Vec<Dd>; 5] {
    let k = Dd::from;
    let (load, aero) = (&problem.system.load, &problem.system.aero);
    let weight = k(load.weight);
    let m = weight / k(problem.system.units.gravity());
    let m1 = k(wheel.fraction) * m;
    let mb = m - m1;
    let [lx2, ly2, lz2] = [load.length, load.width, load.height].map(|x| k(x).square());
    let twelve = k(12.0);
    let [kx2, ky2, kz2] = match load.gyration {
        Some(radii) => radii.map(|x| k(x).square()),
        None => [
            (ly2 + lz2) / twelve,
            (lx2 + lz2) / twelve,
            (lx2 + ly2) / twelve,
        ],
    };
    let (kp, kt) = match wheel.shape {
        WheelShape::Disk => (0.5, 0.25),
        WheelShape::Ring => (1.0, 0.5),
    };
    let r2 = k(wheel.radius).square();
    let c1 = k(kp) * m1 * r2;
    let a1_wheel = k(kt) * m1 * r2;
    let (a_roll, b_pitch, c_yaw) = (mb * kx2 + a1_wheel, mb * ky2 + c1, mb * kz2 + a1_wheel);
    let h2 = (c1 * k(wheel.spin)).square();

    let d = k(delta);
    let drag = d * weight;
    let area = k(aero.reference_area);
    let q = drag / (area * k(aero.cd));
    let u0 = (k(2.0) * q / k(aero.air_density)).sqrt();
    let qs_u0 = q * area / u0;
    let secant = (k(1.0) + d * d).sqrt();
    let l = k(l);
    let (a, h) = (l * d / secant, l / secant);
    let x0 = -drag;
    let xu = -(k(2.0) * drag / u0);
    let zw = -(qs_u0 * (k(aero.cl_alpha) + k(aero.cd)));
    let mw = qs_u0 * k(aero.reference_length) * k(aero.cm_alpha);
    let yv = qs_u0 * k(aero.cy_beta);
    let nv = qs_u0 * k(aero.reference_length) * k(aero.cn_beta);
    let l2 = l * l;
    match mode {
        Mode::Longitudinal => [
            vec![m * b_pitch * l2],
            vec![-(a * a * b_pitch * zw), -(h * h * b_pitch * xu)],
            vec![-(l2 * m * u0 * mw), -(l2 / a * b_pitch * x0)],
            vec![h * h * u0 * xu * mw, a * a * mw * x0],
            vec![l2 / a * x0 * u0 * mw],
        ],
        Mode::Lateral => [
            vec![m * c_yaw],
            vec![-(yv * c_yaw)],
            vec![-(x0 * c_yaw / a), nv * m * u0, h2 * m / a_roll],
            vec![-(nv * x0), -(h2 * yv / a_roll)],
            vec![-(nv * u0 * x0 / a), -(h2 * x0 / (a * a_roll))],
        ],
    }
}

/// Relative rounding of [`exact_eta`] per unit of the terms it is the
/// difference of.
const EXACT_ROUNDING: f64 = 1e-28;

/// Eq. (5) as a margin from [`exact_quartic`], and how far it may be from
/// the exact value.
fn exact_eta(problem: &Problem, wheel: &Wheel, mode: Mode, delta: f64, l: f64) -> (f64, f64) {
    let a = exact_quartic(problem, wheel, mode, delta, l);
    if a.iter().any(|x| x.hi.is_nan() || x.hi <= 0.0) {
        return (f64::NEG_INFINITY, 0.0);
    }
    let [a0, a1, a2, a3, a4] = a;
    let denominator = a1 * a2 * a3;
    let delta3 = a3 * (a1 * a2 - a0 * a3) - a1 * a1 * a4;
    let terms = (a3 * a1 * a2 + a0 * a3 * a3 + a1 * a1 * a4) / denominator;
    (
        (delta3 / denominator).to_f64(),
        EXACT_ROUNDING * terms.to_f64(),
    )
}

/// The lowest margin of a grid of the envelope.
#[derive(Debug, Clone, Copy)]
struct GridMinimum {
    /// The least `η` of the grid (in double-double, among the points whose
    /// `f64` margin is within rounding of the least).
    eta: f64,
    /// How far `eta` may be from the exact margin there.
    exact_rounding: f64,
    /// [`eta_rounding`] there: the resolution of an `f64` evaluation.
    resolution: f64,
    drag_to_weight: f64,
    cable_length: f64,
    /// Whether it is at a corner of the envelope, with nothing lower on a
    /// scan a hundred times finer along both edges of its first cells.
    corner: bool,
}

/// The least margin of `mode` on a grid of `grid.0` D/W × `grid.1` cable
/// lengths.
fn grid_minimum(problem: &Problem, wheel: &Wheel, mode: Mode, grid: (usize, usize)) -> GridMinimum {
    let system = &problem.system;
    let mass = system.mass(wheel);
    let (d, c) = (
        problem.envelope.drag_to_weight,
        problem.envelope.cable_length,
    );
    let deltas: Vec<f64> = linspace(d.lo, d.hi, grid.0).collect();
    let cables: Vec<f64> = linspace(c.lo, c.hi, grid.1).collect();
    let mut values = Vec::with_capacity(grid.0 * grid.1);
    for (i, &delta) in deltas.iter().enumerate() {
        let flight = system.flight(delta);
        for (j, &l) in cables.iter().enumerate() {
            let a = model::quartic(mode, &mass, &flight, l);
            values.push((eta(&a), eta_rounding(&a), i, j));
        }
    }
    // Only points whose margin may, within rounding, be below every
    // other's can hold the least exact one.
    let ceiling = values
        .iter()
        .map(|v| v.0 + 2.0 * v.1)
        .fold(f64::INFINITY, f64::min);
    let mut best: Option<(usize, usize, GridMinimum)> = None;
    for &(value, resolution, i, j) in &values {
        if value - 2.0 * resolution > ceiling {
            continue;
        }
        let (delta, l) = (deltas[i], cables[j]);
        let (exact, exact_rounding) = exact_eta(problem, wheel, mode, delta, l);
        if best.is_none_or(|(_, _, b)| exact < b.eta) {
            let point = GridMinimum {
                eta: exact,
                exact_rounding,
                resolution,
                drag_to_weight: delta,
                cable_length: l,
                corner: false,
            };
            best = Some((i, j, point));
        }
    }
    let (i, j, mut min) = best.expect("a grid has points");
    let at_end = |k: usize, n: usize| k == 0 || k + 1 == n;
    if at_end(i, grid.0) && at_end(j, grid.1) {
        let next = |k: usize, all: &[f64]| match all.len() {
            1 => all[0],
            _ if k == 0 => all[1],
            _ => all[k - 1],
        };
        let finer = linspace(min.drag_to_weight, next(i, &deltas), 101)
            .map(|delta| (delta, min.cable_length))
            .chain(
                linspace(min.cable_length, next(j, &cables), 101).map(|l| (min.drag_to_weight, l)),
            )
            .collect::<Vec<_>>();
        min.corner = finer.into_iter().all(|(delta, l)| {
            eta(&quartic(problem, wheel, mode, delta, l)) >= min.eta + min.resolution
                || exact_eta(problem, wheel, mode, delta, l).0 >= min.eta
        });
    }
    min
}

fn mode_report(report: &CheckReport, mode: Mode) -> &ModeReport {
    match mode {
        Mode::Lateral => &report.lateral,
        Mode::Longitudinal => &report.longitudinal,
    }
}

/// A proven bound is a lower bound of the margin everywhere: never above
/// the exact margin at any grid point. With `tight`, where the grid's
/// minimum is a corner (where a proof decides a single point), the bound
/// is also within [`CORNER_TOLERANCE`] of it, up to what `f64` can resolve
/// there.
fn check_bound(
    what: &str,
    bound: f64,
    requirement: f64,
    min: &GridMinimum,
    tight: bool,
) -> Result<(), TestCaseError> {
    prop_assert!(
        bound >= requirement,
        "{what}: proven bound {bound} below the requirement {requirement}"
    );
    prop_assert!(
        bound <= min.eta + min.exact_rounding,
        "{what}: proven bound {bound} above the margin {} at D/W {}, cable {}",
        min.eta,
        min.drag_to_weight,
        min.cable_length
    );
    if tight && min.corner && min.eta.is_finite() {
        prop_assert!(
            bound >= min.eta - CORNER_TOLERANCE * min.eta.abs() - min.resolution,
            "{what}: proven bound {bound} further than {CORNER_TOLERANCE} from the least \
             margin {}, at the corner D/W {}, cable {}",
            min.eta,
            min.drag_to_weight,
            min.cable_length
        );
    }
    Ok(())
}

/// Boxes the probes of [`check_no_proof_above`] may take: a bound within
/// rounding of the margin can be neither proven nor refuted, and a
/// probe's only question is whether it is proven.
const PROBE_BUDGET: u64 = 2_000;

/// No proof of a margin above the grid's least is found: the proof refutes
/// it, or gives up.
fn check_no_proof_above(
    what: &str,
    problem: &Problem,
    wheel: &Wheel,
    mode: Mode,
    min: &GridMinimum,
) -> Result<(), TestCaseError> {
    let above = if min.eta.is_finite() {
        min.eta + min.exact_rounding + 1e-15 * min.eta.abs()
    } else {
        0.0
    };
    let prover = Prover::new(&problem.system, &problem.envelope);
    let report = prover.prove_within(
        mode,
        &prover.enclose(wheel),
        &Region::Hurwitz { eta: above },
        PROBE_BUDGET,
    );
    prop_assert!(
        !report.proven(),
        "{what}: η ≥ {above} proven, but η = {} at D/W {}, cable {}",
        min.eta,
        min.drag_to_weight,
        min.cable_length
    );
    Ok(())
}

/// The problem's unit of length per foot and of force per pound-force.
fn units_per_imperial(units: Units) -> (f64, f64) {
    match units {
        Units::Imperial => (1.0, 1.0),
        Units::Si => (0.3048, 4.448_221_6),
    }
}

/// Sea-level air density in the problem's units.
fn sea_level_density(units: Units) -> f64 {
    match units {
        Units::Imperial => 0.002_377,
        Units::Si => 1.225,
    }
}

/// What varies between random problems, in feet and pounds-force.
#[derive(Debug, Clone)]
struct Spec {
    units: Units,
    /// `[length, width, height]`.
    size: [f64; 3],
    weight: f64,
    /// Radii of gyration as multiples of the uniform box's, if given.
    gyration: Option<[f64; 3]>,
    /// `[CD, CLα, Cmα, CYβ, Cnβ]`, per radian.
    aero: [f64; 5],
    /// Multiple of sea-level density.
    density: f64,
    drag_to_weight: [f64; 2],
    /// Multiples of the box's length.
    cable_length: [f64; 2],
    shape: WheelShape,
    radius: [f64; 2],
    weight_fraction: [f64; 2],
    max_tip_speed: f64,
    lateral: f64,
    longitudinal: f64,
}

impl Spec {
    /// The problem file; `{:?}` prints an `f64` so that it reads back
    /// exactly.
    fn toml(&self) -> String {
        let (ft, lbf) = units_per_imperial(self.units);
        let [lx, ly, lz] = self.size.map(|x| x * ft);
        let [cd, cl_alpha, cm_alpha, cy_beta, cn_beta] = self.aero;
        let gyration = self.gyration.map_or(String::new(), |[fx, fy, fz]| {
            let uniform = |a: f64, b: f64| ((a * a + b * b) / 12.0).sqrt();
            format!(
                "gyration = [{:?}, {:?}, {:?}]\n",
                fx * uniform(ly, lz),
                fy * uniform(lx, lz),
                fz * uniform(lx, ly)
            )
        });
        format!(
            r#"name = "proof oracle"
units = "{units}"

[load]
length = {lx:?}
width = {ly:?}
height = {lz:?}
weight = {weight:?}
{gyration}
[aero]
reference_area = {area:?}
reference_length = {lx:?}
cd = {cd:?}
cl_alpha = {cl_alpha:?}
cm_alpha = {cm_alpha:?}
cy_beta = {cy_beta:?}
cn_beta = {cn_beta:?}
air_density = {density:?}

[envelope]
drag_to_weight = [{d0:?}, {d1:?}]
cable_length = [{l0:?}, {l1:?}]

[wheel]
shape = "{shape}"
radius = [{r0:?}, {r1:?}]
weight_fraction = [{w0:?}, {w1:?}]
max_tip_speed = {tip:?}

[stability]
lateral = {{ hurwitz = {lateral:?} }}
longitudinal = {{ hurwitz = {longitudinal:?} }}
"#,
            units = self.units.name(),
            weight = self.weight * lbf,
            area = ly * lz,
            density = self.density * sea_level_density(self.units),
            d0 = self.drag_to_weight[0],
            d1 = self.drag_to_weight[1],
            l0 = self.cable_length[0] * lx,
            l1 = self.cable_length[1] * lx,
            shape = self.shape.name(),
            r0 = self.radius[0] * ft,
            r1 = self.radius[1] * ft,
            w0 = self.weight_fraction[0],
            w1 = self.weight_fraction[1],
            tip = self.max_tip_speed * ft,
            lateral = self.lateral,
            longitudinal = self.longitudinal,
        )
    }

    fn problem(&self) -> Problem {
        Problem::from_toml_str(&self.toml()).expect("a valid problem")
    }
}

/// Uniform in `ln x` over `[lo, hi]`.
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..=hi.ln()).prop_map(move |x| x.exp().clamp(lo, hi))
}

/// `[lo, hi]` in `[min, max]`: a single point one time in five.
fn log_range(min: f64, max: f64) -> impl Strategy<Value = [f64; 2]> {
    (
        log_uniform(min, max),
        0.0..=1.0f64,
        proptest::bool::weighted(0.2),
    )
        .prop_map(move |(lo, t, point)| {
            let hi = if point { lo } else { lo * (max / lo).powf(t) };
            [lo, hi.min(max)]
        })
}

/// A magnitude log-uniform in `[lo, hi]`, negative with weight `negative`.
fn signed(lo: f64, hi: f64, positive: u32, negative: u32) -> impl Strategy<Value = f64> {
    prop_oneof![
        positive => log_uniform(lo, hi),
        negative => log_uniform(lo, hi).prop_map(|x| -x),
    ]
}

fn units() -> impl Strategy<Value = Units> {
    prop_oneof![Just(Units::Imperial), Just(Units::Si)]
}

fn shape() -> impl Strategy<Value = WheelShape> {
    prop_oneof![Just(WheelShape::Disk), Just(WheelShape::Ring)]
}

/// Any box, any aerodynamic signs (`−CYβ` below `CD`, `Cnβ < 0`, `CLα`
/// tiny or negative, `Cmα` near 0), any envelope: for random wheels.
fn wide_spec() -> impl Strategy<Value = Spec> {
    let body = (
        units(),
        (
            log_uniform(1.0, 100.0),
            log_uniform(0.1, 1.5),
            log_uniform(0.1, 1.5),
        ),
        log_uniform(500.0, 50_000.0),
        proptest::option::weighted(0.25, [0.5..=1.5f64, 0.5..=1.5f64, 0.5..=1.5f64]),
    );
    let aero = (
        log_uniform(0.1, 2.0),
        signed(1e-3, 3.0, 6, 1),
        log_uniform(1e-4, 3.0).prop_map(|x| -x),
        log_uniform(0.01, 4.0).prop_map(|x| -x),
        signed(1e-3, 1.0, 3, 1),
        0.5..=1.25f64,
    );
    let envelope = (log_range(0.005, 0.5), log_range(0.3, 100.0));
    (body, aero, envelope, shape()).prop_map(
        |(
            (units, (length, width, height), weight, gyration),
            (cd, cl_alpha, cm_alpha, cy_beta, cn_beta, density),
            (drag_to_weight, cable_length),
            shape,
        )| {
            let size = [length, length * width, length * height];
            Spec {
                units,
                size,
                weight,
                gyration,
                aero: [cd, cl_alpha, cm_alpha, cy_beta, cn_beta],
                density,
                drag_to_weight,
                cable_length,
                shape,
                radius: [
                    1e-3 * 0.5 * size[0].min(size[2]),
                    0.5 * size[0].min(size[2]),
                ],
                weight_fraction: [0.0, 0.5],
                max_tip_speed: 1e6,
                lateral: 0.0,
                longitudinal: 0.0,
            }
        },
    )
}

/// A random wheel within a [`wide_spec`] problem's bounds:
/// `(fraction, radius as a fraction of the largest, log10 of s = H²/A′
/// in units of W·C′/(m·llo), or None for no spin)`.
fn random_wheel() -> impl Strategy<Value = (f64, f64, Option<f64>)> {
    (
        log_uniform(1e-3, 0.5),
        0.01..=1.0f64,
        proptest::option::weighted(0.85, -3.0..=2.0f64),
    )
}

/// The wheel of [`random_wheel`]'s numbers on `problem`.
fn wheel_on(problem: &Problem, (fraction, radius, spin): (f64, f64, Option<f64>)) -> Wheel {
    let mut wheel = Wheel {
        shape: problem.wheel.shape,
        fraction,
        radius: radius * problem.wheel.radius.hi,
        spin: 0.0,
    };
    if let Some(exponent) = spin {
        let mass = problem.system.mass(&wheel);
        let s = 10f64.powf(exponent) * problem.system.load.weight * mass.c_yaw
            / (mass.m * problem.envelope.cable_length.lo);
        wheel.spin = (s * mass.a_roll).sqrt() / mass.c1;
    }
    wheel
}

/// Persists shrunk failures of one property in `proptest-regressions/`.
macro_rules! config {
    ($cases:expr, $file:literal) => {
        ProptestConfig {
            cases: $cases,
            failure_persistence: Some(Box::new(FileFailurePersistence::Direct(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/proptest-regressions/",
                $file
            )))),
            ..ProptestConfig::default()
        }
    };
}

/// Cable lengths on which `wheel` is stable in every mode of `modes` at
/// both ends and the middle of the D/W range, from a scan of 0.3–100 box
/// lengths: the longest run of them, if any.
fn stable_cables(problem: &Problem, wheel: &Wheel, modes: &[Mode]) -> Option<[f64; 2]> {
    let d = problem.envelope.drag_to_weight;
    let length = problem.system.load.length;
    let scan = geomspace(0.3 * length, 100.0 * length, 61);
    let stable: Vec<bool> = scan
        .iter()
        .map(|&l| {
            [d.lo, 0.5 * (d.lo + d.hi), d.hi].iter().all(|&delta| {
                modes
                    .iter()
                    .all(|&mode| eta(&quartic(problem, wheel, mode, delta, l)) > 0.0)
            })
        })
        .collect();
    let mut best: Option<[usize; 2]> = None;
    let mut i = 0;
    while i < scan.len() {
        if !stable[i] {
            i += 1;
            continue;
        }
        let first = i;
        while i + 1 < scan.len() && stable[i + 1] {
            i += 1;
        }
        if best.is_none_or(|[a, b]| i - first > b - a) {
            best = Some([first, i]);
        }
        i += 1;
    }
    best.map(|[a, b]| [scan[a], scan[b]])
}

/// Where in a range `[lo, hi]` a sub-range lies: `lo (hi/lo)^t` for each of
/// the two fractions `t`, in order.
fn sub_range([lo, hi]: [f64; 2], (s, t): (f64, f64)) -> [f64; 2] {
    let at = |t: f64| (lo * (hi / lo).powf(t)).clamp(lo, hi);
    [at(s.min(t)), at(s.max(t))]
}

/// Requires each mode of `wheel` to keep the fraction `fractions[k]` of its
/// dense-grid margin (or 0 where that is not positive) and checks the
/// design: a proven bound is a lower bound of every grid point's exact
/// margin; a requirement that is not proven comes with a point where the
/// margin is below it (or, undecided, at it); nothing above the grid's
/// least margin is proven.
fn check_wheel(
    mut problem: Problem,
    wheel: &Wheel,
    fractions: [f64; 2],
) -> Result<(), TestCaseError> {
    let minima = Mode::ALL.map(|mode| grid_minimum(&problem, wheel, mode, DENSE));
    let required = [0, 1].map(|k| {
        let min = &minima[k];
        if min.eta > min.resolution {
            fractions[k] * min.eta
        } else {
            0.0
        }
    });
    problem.stability.lateral = ModeRequirements::one(Kind::Hurwitz, required[0]);
    problem.stability.longitudinal = ModeRequirements::one(Kind::Hurwitz, required[1]);
    let report = check_design(&problem, wheel);
    for ((mode, min), requirement) in Mode::ALL.into_iter().zip(&minima).zip(required) {
        let what = format!(
            "{} mode of {wheel:?} on {:?}",
            mode.name(),
            problem.envelope
        );
        let check = mode_report(&report, mode)
            .check_of(Kind::Hurwitz)
            .expect("a Hurwitz requirement");
        match check.verdict {
            Verdict::Proven(proof) => check_bound(&what, proof.bound, requirement, min, false)?,
            Verdict::Fails(at) | Verdict::Unproven(at) => {
                // Not proven: the verdict's point must show why, with a
                // margin there below (or, undecided, at) the requirement.
                let (delta, l) = (at.drag_to_weight, at.cable_length);
                let resolution = eta_rounding(&quartic(&problem, wheel, mode, delta, l));
                let (exact, _) = exact_eta(&problem, wheel, mode, delta, l);
                let slack = match check.verdict {
                    Verdict::Fails(_) => resolution,
                    _ => 1e-6 * requirement.abs() + 1e3 * resolution,
                };
                prop_assert!(
                    exact <= requirement + slack,
                    "{what}: not proven ({:?}), yet the margin there is {exact}, above the \
                     requirement {requirement}; the grid's least is {} at D/W {}, cable {}",
                    check.verdict,
                    min.eta,
                    min.drag_to_weight,
                    min.cable_length
                );
                prop_assert!(
                    (at.value - exact).abs() <= 10.0 * resolution || at.value == exact,
                    "{what}: the margin at {at:?} is {exact}"
                );
            }
        }
        check_no_proof_above(&what, &problem, wheel, mode, min)?;
    }
    Ok(())
}

/// A fraction of a margin to require: none, or any below 0.999.
fn fraction() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), 0.0..0.999f64]
}

proptest! {
    #![proptest_config(config!(320, "proofs_random_wheels.txt"))]

    /// Random wheels on random problems, on the problem's envelope or (three
    /// times in four) on cables where the wheel is stable in both modes, or
    /// failing that in one.
    #[test]
    fn a_proven_bound_never_exceeds_the_margin_on_a_dense_grid(
        spec in wide_spec(),
        numbers in random_wheel(),
        cables in proptest::option::weighted(0.75, (0.0..=1.0f64, 0.0..=1.0f64)),
        lateral_first in any::<bool>(),
        fractions in (fraction(), fraction()),
    ) {
        let mut problem = spec.problem();
        let wheel = wheel_on(&problem, numbers);
        let one = if lateral_first { Mode::ALL } else { [Mode::Longitudinal, Mode::Lateral] };
        let stable = [&Mode::ALL[..], &one[..1], &one[1..]]
            .iter()
            .find_map(|modes| stable_cables(&problem, &wheel, modes));
        if let (Some(within), Some(stable)) = (cables, stable) {
            let [lo, hi] = sub_range(stable, within);
            problem.envelope.cable_length.lo = lo;
            problem.envelope.cable_length.hi = hi;
        }
        check_wheel(problem, &wheel, [fractions.0, fractions.1])?;
    }
}

proptest! {
    #![proptest_config(config!(256, "proofs_double_double.txt"))]

    /// The double-double quartics, written out here, are the model's: every
    /// coefficient agrees to the model's rounding, which is relative to the
    /// size of its terms (they cancel in a2 when Cnβ < 0). (What vouches
    /// for either expansion against matrices (1) and (2) is
    /// `tests/seed_equations.rs`.)
    #[test]
    fn the_double_double_quartics_are_the_models(
        spec in wide_spec(),
        numbers in random_wheel(),
        at in (0.0..=1.0f64, 0.0..=1.0f64),
    ) {
        let problem = spec.problem();
        let wheel = wheel_on(&problem, numbers);
        let (d, c) = (problem.envelope.drag_to_weight, problem.envelope.cable_length);
        let (delta, l) = (d.lo + at.0 * (d.hi - d.lo), c.lo + at.1 * (c.hi - c.lo));
        for mode in Mode::ALL {
            let model = quartic(&problem, &wheel, mode, delta, l);
            let terms = exact_quartic_terms(&problem, &wheel, mode, delta, l);
            for (i, (m, terms)) in model.iter().zip(terms).enumerate() {
                let size: f64 = terms.iter().map(|t| t.to_f64().abs()).sum();
                let e = terms.into_iter().fold(Dd::from(0.0), |sum, t| sum + t).to_f64();
                prop_assert!(
                    (m - e).abs() <= 1e-13 * size.max(1e-300),
                    "{} a{i}: model {m}, double-double {e} (terms of size {size}) \
                     at D/W {delta}, cable {l}",
                    mode.name()
                );
            }
        }
    }
}

/// A wheel whose lateral margin dips to its least inside the D/W range.
///
/// With `−CYβ < CD`, the lateral `Δ3` of Eq. (5) factors as
/// `Nv·(y·U0 − D)·[m·(Nv·D + s·y) − y·K·C′]` with `y = −Yv`,
/// `K = W·sqrt(1+δ²)/l` and `s = H²/A′`, and its first two factors have
/// opposite signs. Divided by `qS/U0 > 0`, the bracket's negative is
/// `G(δ) = −CYβ·W·C′·sqrt(1+δ²)/l − m·b·Cnβ·W·δ + m·s·CYβ`, convex in δ,
/// least where `sin γ = m·b·Cnβ·l/(−CYβ·C′)` (`tan γ = δ`), and there equal
/// to `−CYβ·(W·C′·cos γ/l − m·s)`. So `Cnβ` places the dip at any `δ*`, and
/// `s = s0·(1 + ε)` with `s0 = W·C′·cos γ*/(m·l)` sets its depth: for
/// `ε > 0` the mode is unstable for `|δ − δ*| < sqrt(2ε)/cos γ*`, a gap as
/// narrow as `ε` is small; for `ε < 0` it is stable with a margin of order
/// `|ε|` there. `G` falls as `l` grows, so the dip is deepest on the
/// longest cable.
#[derive(Debug, Clone)]
struct Dip {
    problem: Problem,
    wheel: Wheel,
    /// `δ*`, on the longest cable.
    drag_to_weight: f64,
}

/// The numbers of a [`Dip`]: the box scale, `−CYβ/CD < 1`, the wheel's
/// shape, fraction and radius (of the largest), `δ*`, where the D/W
/// range lies around it (`δ*·(1 − below)` to `δ*·(1 + above)`), the
/// longest cable (in box lengths), the shortest as a fraction of it, and
/// `ε`.
#[derive(Debug, Clone, Copy)]
struct DipSpec {
    scale: f64,
    side_to_drag: f64,
    shape: WheelShape,
    fraction: f64,
    radius: f64,
    target: f64,
    below: f64,
    above: f64,
    longest: f64,
    shortest: f64,
    epsilon: f64,
}

impl DipSpec {
    fn dip(&self) -> Dip {
        let size = [20.0 * self.scale, 8.0 * self.scale, 8.0 * self.scale];
        let l_hi = self.longest * size[0];
        let (cd, cy_beta) = (0.8, -0.8 * self.side_to_drag);
        let spec = Spec {
            units: Units::Imperial,
            size,
            weight: 10_000.0 * self.scale.powi(3),
            gyration: None,
            aero: [cd, 0.5, -1.0, cy_beta, 0.3],
            density: 1.0,
            drag_to_weight: [
                self.target * (1.0 - self.below),
                self.target * (1.0 + self.above),
            ],
            cable_length: [self.shortest * self.longest, self.longest],
            shape: self.shape,
            radius: [
                0.01 * 0.5 * size[0].min(size[2]),
                0.5 * size[0].min(size[2]),
            ],
            weight_fraction: [0.0, 0.5],
            max_tip_speed: 1e6,
            lateral: 0.0,
            longitudinal: 0.0,
        };
        let mut problem = spec.problem();
        let mut wheel = Wheel {
            shape: self.shape,
            fraction: self.fraction,
            radius: self.radius * problem.wheel.radius.hi,
            spin: 0.0,
        };
        let mass = problem.system.mass(&wheel);
        let (sin, cos) = {
            let secant = (1.0 + self.target * self.target).sqrt();
            (self.target / secant, 1.0 / secant)
        };
        let aero = &mut problem.system.aero;
        aero.cn_beta = sin * -cy_beta * mass.c_yaw / (mass.m * aero.reference_length * l_hi);
        let s0 = problem.system.load.weight * mass.c_yaw * cos / (mass.m * l_hi);
        wheel.spin = (s0 * (1.0 + self.epsilon) * mass.a_roll).sqrt() / mass.c1;
        Dip {
            problem,
            wheel,
            drag_to_weight: self.target,
        }
    }
}

fn dip_spec() -> impl Strategy<Value = DipSpec> {
    (
        (0.3..=3.0f64, 0.05..=0.95f64, shape()),
        (log_uniform(0.002, 0.3), 0.05..=1.0f64),
        (log_uniform(0.005, 0.5), 0.01..=0.9f64, 0.01..=3.0f64),
        (log_uniform(1.0, 50.0), 0.1..=1.0f64),
        signed(1e-12, 1e-2, 1, 1),
    )
        .prop_map(
            |(
                (scale, side_to_drag, shape),
                (fraction, radius),
                (target, below, above),
                (longest, shortest),
                epsilon,
            )| DipSpec {
                scale,
                side_to_drag,
                shape,
                fraction,
                radius,
                target,
                below,
                above,
                longest,
                shortest,
                epsilon,
            },
        )
}

proptest! {
    #![proptest_config(config!(256, "proofs_dips.txt"))]

    /// Wheels whose lateral margin is least inside the envelope, just
    /// above or just below 0 there: where a proof must subdivide.
    #[test]
    fn a_proven_bound_never_exceeds_a_margin_that_dips_inside_the_envelope(
        spec in dip_spec(),
        fractions in (fraction(), fraction()),
    ) {
        let dip = spec.dip();
        check_wheel(dip.problem, &dip.wheel, [fractions.0, fractions.1])?;
    }
}

/// Problems near the shipped example, most of them feasible: for solves.
fn example_like_spec() -> impl Strategy<Value = Spec> {
    let body = (
        units(),
        0.6..=1.6f64,
        0.5..=2.0f64,
        (0.8..=1.25f64, 0.8..=1.25f64),
    );
    let aero = (
        0.5..=1.2f64,
        0.2..=1.5f64,
        0.3..=2.0f64,
        // −CYβ mostly above CD, sometimes below.
        prop_oneof![4 => 1.3..=3.0f64, 1 => 0.2..=0.5f64],
        0.05..=0.6f64,
    );
    let envelope = ((0.02..=0.08f64, 1.0..=4.0f64), (3.0..=6.0f64, 1.0..=3.0f64));
    let wheel = (
        shape(),
        0.002..=0.02f64,
        0.1..=0.3f64,
        300.0..=900.0f64,
        (
            prop_oneof![1 => Just(0.0), 3 => 0.0..=0.03f64],
            prop_oneof![Just(0.0), log_uniform(1e-6, 1e-4)],
        ),
    );
    (body, aero, envelope, wheel).prop_map(
        |(
            (units, scale, heavier, (wide, tall)),
            (cd, cl_alpha, cm_alpha, side, cn_beta),
            ((d_lo, d_span), (l_lo, l_span)),
            (shape, w_lo, w_hi, tip, (lateral, longitudinal)),
        )| {
            let size = [20.0 * scale, 8.0 * scale * wide, 8.0 * scale * tall];
            let max_radius = 0.5 * size[0].min(size[2]);
            Spec {
                units,
                size,
                weight: 10_000.0 * scale.powi(3) * heavier,
                gyration: None,
                aero: [cd, cl_alpha, -cm_alpha, -side, cn_beta],
                density: 1.0,
                drag_to_weight: [d_lo, d_lo * d_span],
                cable_length: [l_lo, l_lo * l_span],
                shape,
                radius: [0.3 * scale, max_radius],
                weight_fraction: [w_lo, w_hi],
                max_tip_speed: tip,
                lateral,
                longitudinal,
            }
        },
    )
}

/// Every requirement of a front point is proven, with a bound that holds
/// on the dense grid (and, with `tight`, is tight at a corner).
fn check_front_point(
    problem: &Problem,
    point: &FrontPoint,
    tight: bool,
) -> Result<(), TestCaseError> {
    for mode in Mode::ALL {
        let what = format!("{} mode of front point {:?}", mode.name(), point.wheel);
        let min = grid_minimum(problem, &point.wheel, mode, DENSE);
        let report = point.mode(mode);
        prop_assert!(!report.checks.is_empty(), "{what}: no requirement checked");
        for check in &report.checks {
            let Verdict::Proven(proof) = check.verdict else {
                return Err(TestCaseError::fail(format!(
                    "{what}: a front point not proven: {:?}",
                    check.verdict
                )));
            };
            check_bound(&what, proof.bound, check.requirement.value, &min, tight)?;
        }
        check_no_proof_above(&what, problem, &point.wheel, mode, &min)?;
    }
    Ok(())
}

/// Solves a problem for three front points and checks each.
fn solve_and_check(spec: &Spec, tight: bool) -> Result<(), TestCaseError> {
    let problem = spec.problem();
    let settings = SolveSettings {
        points: 3,
        ..SolveSettings::for_problem(&problem)
    };
    let solution = solve(&problem, &settings, &|_, _| {}).expect("valid settings");
    if solution.status == Status::Optimal {
        for point in &solution.points {
            check_front_point(&problem, point, tight)?;
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config!(96, "proofs_random_fronts.txt"))]

    /// Every front point of a random problem near the shipped example is
    /// proven, with bounds that hold on the dense grid.
    #[test]
    fn front_points_carry_bounds_that_hold_on_a_dense_grid(spec in example_like_spec()) {
        solve_and_check(&spec, false)?;
    }
}

proptest! {
    #![proptest_config(config!(40, "proofs_tight_fronts.txt"))]

    /// Where a front point's least margin is at a corner, its proven bound
    /// is within 1e-9 of it.
    #[test]
    fn front_points_carry_bounds_within_1e_9_of_a_corner_minimum(spec in example_like_spec()) {
        solve_and_check(&spec, true)?;
    }
}

/// The shipped example's text with `from` replaced by `to` (once).
fn edited_example(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(common::root().join(common::EXAMPLE)).expect("the example");
    assert_eq!(text.matches(from).count(), 1, "{from:?} occurs once");
    text.replace(from, to)
}

/// With `Cnβ = 0` every spinning wheel leaves `Δ3 = 0` exactly: a pair of
/// roots of Eq. (4) on the imaginary axis, a nutation that never decays
/// (Eq. (5) asks `Δ3 > 0`). Plain stability, `hurwitz = 0`, is not met.
#[test]
fn without_weathercock_stiffness_plain_stability_is_not_met() {
    let text = edited_example("cn_beta = 0.3", "cn_beta = 0.0").replace(
        "lateral = { hurwitz = 0.01 }",
        "lateral = { hurwitz = 0.0 }",
    );
    let problem = Problem::from_toml_str(&text).expect("a valid problem");
    let wheel = Wheel {
        shape: WheelShape::Disk,
        fraction: 0.05,
        radius: 3.0,
        spin: 100.0,
    };
    let env = problem.envelope;
    let (margin, rounding) = exact_eta(
        &problem,
        &wheel,
        Mode::Lateral,
        env.drag_to_weight.lo,
        env.cable_length.lo,
    );
    assert!(margin.abs() <= rounding, "η = {margin}");
    let report = check_design(&problem, &wheel);
    assert!(!report.lateral.met(), "{:?}", report.lateral.checks);
    let solution =
        solve(&problem, &SolveSettings::for_problem(&problem), &|_, _| {}).expect("valid settings");
    assert!(
        matches!(solution.status, Status::Infeasible(_)),
        "a front of {} points, the first {:?}",
        solution.points.len(),
        solution.points.first().map(|p| p.wheel)
    );
}

/// A dip of the lateral margin on the shipped box, negative on a gap of
/// D/W 4e-4 wide (0.2 % of the range flown), whose centre lies half a cell
/// from the nearest point of both the solver's sampling grid (21 D/W) and
/// a grid ten times denser.
fn narrow_dip() -> Dip {
    // δ* = δlo + 10.55·h with h = (δhi − δlo)/20: between points 10 and 11
    // of 21, and between points 105 and 106 of 201.
    let (target, cell) = (0.3, 0.01);
    DipSpec {
        scale: 1.0,
        side_to_drag: 0.3,
        shape: WheelShape::Disk,
        fraction: 0.05,
        radius: 0.5,
        target,
        below: 10.55 * cell / target,
        above: 9.45 * cell / target,
        longest: 7.5,
        shortest: 2.0 / 3.0,
        epsilon: 2e-8,
    }
    .dip()
}

#[test]
fn a_narrow_dip_between_grid_points_passes_every_grid_but_not_the_proof() {
    let dip = narrow_dip();
    let (problem, wheel) = (&dip.problem, &dip.wheel);
    let (d, l_hi) = (
        problem.envelope.drag_to_weight,
        problem.envelope.cable_length.hi,
    );
    let lateral = Mode::Lateral;
    // The dip is there: at its centre the mode is unstable beyond rounding.
    let resolution = eta_rounding(&quartic(problem, wheel, lateral, dip.drag_to_weight, l_hi));
    let (at_dip, _) = exact_eta(problem, wheel, lateral, dip.drag_to_weight, l_hi);
    assert!(
        at_dip < -10.0 * resolution,
        "the margin at the dip is {at_dip}"
    );
    for points in [21, 201] {
        let cell = (d.hi - d.lo) / (points - 1) as f64;
        let offset = ((dip.drag_to_weight - d.lo) / cell).fract();
        assert!(
            (offset - 0.5).abs() < 0.1,
            "the dip sits {offset} of a cell past a grid point"
        );
        let min = grid_minimum(problem, wheel, lateral, (points, (points - 1) / 2 + 1));
        assert!(
            min.eta > 10.0 * min.resolution,
            "a {points}-point grid sees the dip: {min:?}"
        );
    }
    let prover = Prover::new(&problem.system, &problem.envelope);
    let report = prover.prove(
        lateral,
        &prover.enclose(wheel),
        &Region::Hurwitz { eta: 0.0 },
    );
    match report.outcome {
        Outcome::Proven => panic!(
            "a margin of {at_dip} at D/W {} proven non-negative",
            dip.drag_to_weight
        ),
        Outcome::Refuted {
            drag_to_weight,
            cable_length,
        } => {
            let (there, _) = exact_eta(problem, wheel, lateral, drag_to_weight, cable_length);
            assert!(
                there < 0.0,
                "the counterexample at D/W {drag_to_weight}, cable {cable_length} has margin {there}"
            );
        }
        Outcome::Undecided { .. } => panic!("a margin of {at_dip} not refuted: {report:?}"),
    }
    let check = check_design(problem, wheel);
    assert!(!check.lateral.met() && !check.pass(), "{:?}", check.lateral);
}

#[test]
fn without_weathercock_stiffness_no_wheel_is_feasible() {
    let text = edited_example("cn_beta = 0.3", "cn_beta = 0.0");
    let problem = Problem::from_toml_str(&text).expect("a valid problem");
    let bounds = problem.wheel;
    let wheels: Vec<Wheel> = [bounds.weight_fraction.lo, 0.05, bounds.weight_fraction.hi]
        .into_iter()
        .flat_map(|fraction| {
            [bounds.radius.lo, 1.5, bounds.radius.hi]
                .into_iter()
                .flat_map(move |radius| {
                    let tip = bounds.max_tip_speed / radius;
                    [0.0, 1.0, 0.1 * tip, tip].map(|spin| Wheel {
                        shape: bounds.shape,
                        fraction,
                        radius,
                        spin,
                    })
                })
        })
        .collect();
    // Eq. (5) with Nv = 0: a3 = s·y and a4 = s·K with y = −Yv, while
    // a1·a2 − a0·a3 = y·K·C′², so Δ3 = a3·(a1a2 − a0a3) − a1²·a4 = 0 for
    // every spin (and a3 = a4 = 0 without one): no margin is positive.
    let env = problem.envelope;
    for wheel in &wheels {
        for delta in linspace(env.drag_to_weight.lo, env.drag_to_weight.hi, 5) {
            for l in linspace(env.cable_length.lo, env.cable_length.hi, 5) {
                let (margin, rounding) = exact_eta(&problem, wheel, Mode::Lateral, delta, l);
                assert!(
                    margin <= rounding,
                    "{wheel:?} at D/W {delta}, cable {l}: {margin}"
                );
            }
        }
    }

    let solution =
        solve(&problem, &SolveSettings::for_problem(&problem), &|_, _| {}).expect("valid settings");
    match &solution.status {
        Status::Infeasible(diagnosis) => assert_eq!(diagnosis.mode, Mode::Lateral),
        Status::Optimal => panic!("feasible without Cnβ: {:?}", solution.points.first()),
    }
    assert!(solution.points.is_empty());
    for wheel in &wheels {
        let report = check_design(&problem, wheel);
        assert!(
            !report.lateral.met() && !report.pass(),
            "{wheel:?} passes: {:?}",
            report.lateral
        );
    }

    let dir = common::scratch("cn-beta-zero");
    let path = dir.join("problem.toml");
    std::fs::write(&path, &text).unwrap();
    let path = path.to_str().unwrap();
    let out = dir.join("out");
    let solved = common::run(&["solve", path, "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(solved.status.code(), Some(1), "{}", common::stderr(&solved));
    let front: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("front.json")).unwrap()).unwrap();
    assert_eq!(front["status"], "infeasible");
    let reports = dir.join("reports");
    let reports = reports.to_str().unwrap();
    for spin in ["0", "100", "2000"] {
        let args = [
            "check",
            path,
            "--fraction",
            "0.2",
            "--radius",
            "0.3",
            "--spin",
            spin,
            "--out",
            reports,
        ];
        let checked = common::run(&args);
        assert_eq!(
            checked.status.code(),
            Some(1),
            "{args:?}: {}",
            common::stdout(&checked)
        );
    }
}

/// Solves for five front points and checks each, tightness included.
fn assert_front_tight(problem: &Problem) {
    let settings = SolveSettings {
        points: 5,
        ..SolveSettings::for_problem(problem)
    };
    let solution = solve(problem, &settings, &|_, _| {}).expect("valid settings");
    assert_eq!(solution.status, Status::Optimal);
    for point in &solution.points {
        check_front_point(problem, point, true).unwrap();
    }
}

/// The shipped example with plain lateral stability required: the
/// lightest wheel's least lateral margin is 6e-11 at the corner (0.03,
/// 60 ft), and its proven bound is 0.
#[test]
fn a_bound_at_a_requirement_of_zero_is_tight() {
    let text = edited_example(
        "lateral = { hurwitz = 0.01 }",
        "lateral = { hurwitz = 0.0 }",
    );
    assert_front_tight(&Problem::from_toml_str(&text).expect("a valid problem"));
}

/// A single flight condition where the lateral margin, 2.9e-5, is the
/// difference `1 − a0a3/(a1a2) − a1a4/(a2a3)` of terms 0.43 and 0.57: the
/// proof resolves it to 1e-9 but not 1e-10, and the bound is 1e-6 below.
#[test]
fn a_bound_on_a_margin_with_heavy_cancellation_is_tight() {
    let spec = Spec {
        units: Units::Imperial,
        size: [12.0, 3.84, 3.84],
        weight: 1080.0,
        gyration: None,
        aero: [0.5, 0.2, -0.3, -2.606_078_476_016_275_4, 0.05],
        density: 1.0,
        drag_to_weight: [0.068_563_466_902_744_95; 2],
        cable_length: [5.574_241_418_136_297; 2],
        shape: WheelShape::Disk,
        radius: [0.18, 1.92],
        weight_fraction: [0.002, 0.1],
        max_tip_speed: 300.0,
        lateral: 2.881_881_126_599_298_7e-5,
        longitudinal: 0.0,
    };
    assert_front_tight(&spec.problem());
}

/// The lateral quartic at every point of a grid, split as `base + s·per_spin`:
/// every coefficient of Eq. (4) is affine in `s = H²/A′` at fixed inertias.
struct SpinGrid(Vec<([f64; 5], [f64; 5])>);

impl SpinGrid {
    fn new(problem: &Problem, wheel: &Wheel, grid: (usize, usize)) -> SpinGrid {
        let system = &problem.system;
        let mass = system.mass(wheel);
        let (d, c) = (
            problem.envelope.drag_to_weight,
            problem.envelope.cable_length,
        );
        let mut points = Vec::with_capacity(grid.0 * grid.1);
        for delta in linspace(d.lo, d.hi, grid.0) {
            let flight = system.flight(delta);
            for l in linspace(c.lo, c.hi, grid.1) {
                points.push(model::quartic::lateral_quartic_split(&mass, &flight, l));
            }
        }
        SpinGrid(points)
    }

    /// The least lateral margin of the grid at gyroscopic stiffness `s`.
    fn worst(&self, s: f64) -> f64 {
        self.0
            .iter()
            .map(|(base, per_spin)| eta(&std::array::from_fn(|i| base[i] + s * per_spin[i])))
            .fold(f64::INFINITY, f64::min)
    }
}

/// Grid for the spin scan, and the dense one every decision is made on.
const SCAN_GRID: (usize, usize) = (41, 6);
const SPIN_GRID: (usize, usize) = (201, 21);

/// The best worst-case lateral margin any spin within the tip-speed limit
/// gives a wheel of weight fraction `fraction` and radius `radius`: a log
/// scan of `s = H²/A′` over ten decades below the limit on a coarse grid,
/// then a golden-section search on the dense grid around the best scanned
/// spin. For `c ≥ 0` the spins meeting `η ≥ c` at one flight condition form
/// an interval (each `ai` is affine in `s`, and `Δ3 − c·a1a2a3` is a
/// quadratic in `s` with a negative leading coefficient), so the worst case
/// over the grid is unimodal in `s` where it is non-negative, and the
/// search finds its peak whenever the scan lands where it is.
fn best_lateral(problem: &Problem, fraction: f64, radius: f64) -> f64 {
    let wheel = Wheel {
        shape: problem.wheel.shape,
        fraction,
        radius,
        spin: 0.0,
    };
    let mass = problem.system.mass(&wheel);
    let s_tip = (mass.c1 * problem.wheel.max_tip_speed / radius).powi(2) / mass.a_roll;
    let (scan, dense) = (
        SpinGrid::new(problem, &wheel, SCAN_GRID),
        SpinGrid::new(problem, &wheel, SPIN_GRID),
    );
    let spins = geomspace(1e-10 * s_tip, s_tip, 251);
    let (k, _) = spins.iter().map(|&s| scan.worst(s)).enumerate().fold(
        (0, f64::NEG_INFINITY),
        |best, (k, v)| {
            if v > best.1 { (k, v) } else { best }
        },
    );
    let (mut a, mut b) = (
        spins[k.saturating_sub(2)].ln(),
        spins[(k + 2).min(spins.len() - 1)].ln(),
    );
    let at = |x: f64| dense.worst(x.exp().min(s_tip));
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut x1, mut x2) = (b - ratio * (b - a), a + ratio * (b - a));
    let (mut f1, mut f2) = (at(x1), at(x2));
    while b - a > 1e-12 {
        if f1 < f2 {
            a = x1;
            (x1, f1) = (x2, f2);
            x2 = a + ratio * (b - a);
            f2 = at(x2);
        } else {
            b = x2;
            (x2, f2) = (x1, f1);
            x1 = b - ratio * (b - a);
            f1 = at(x1);
        }
    }
    [
        f1,
        f2,
        at(spins[k].ln()),
        dense.worst(s_tip),
        dense.worst(0.0),
    ]
    .into_iter()
    .fold(f64::NEG_INFINITY, f64::max)
}

/// Whether some spin within the tip-speed limit makes the wheel meet both
/// modes' Hurwitz requirements at every point of the dense grids.
fn feasible(problem: &Problem, fraction: f64, radius: f64) -> bool {
    let required = |mode| {
        problem
            .stability
            .of(mode)
            .get(Kind::Hurwitz)
            .expect("a Hurwitz requirement")
            .value
    };
    let wheel = Wheel {
        shape: problem.wheel.shape,
        fraction,
        radius,
        spin: 0.0,
    };
    grid_minimum(problem, &wheel, Mode::Longitudinal, DENSE).eta >= required(Mode::Longitudinal)
        && best_lateral(problem, fraction, radius) >= required(Mode::Lateral)
}

/// The lightest feasible weight fraction at one radius, by bisection to a
/// relative 1e-7 (the feasible end), if even the heaviest is infeasible
/// `None`.
fn lightest_at_radius(problem: &Problem, radius: f64) -> Option<f64> {
    let w = problem.wheel.weight_fraction;
    if !feasible(problem, w.hi, radius) {
        return None;
    }
    if feasible(problem, w.lo, radius) {
        return Some(w.lo);
    }
    let (mut lo, mut hi) = (w.lo, w.hi);
    while hi - lo > 1e-7 * hi {
        let mid = 0.5 * (lo + hi);
        if feasible(problem, mid, radius) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}

/// The lightest feasible wheel, `(fraction, radius)`: the lightest of 64
/// radii spaced geometrically over the allowed range, then twice the
/// lightest of 17 between the best one's neighbours.
fn lightest_by_bisection(problem: &Problem) -> Option<(f64, f64)> {
    let r = problem.wheel.radius;
    let mut radii = geomspace(r.lo, r.hi, 64);
    let mut best = None;
    for _ in 0..3 {
        let found: Vec<Option<f64>> = radii
            .par_iter()
            .map(|&radius| lightest_at_radius(problem, radius))
            .collect();
        let Some((k, w)) = found
            .iter()
            .enumerate()
            .filter_map(|(k, w)| w.map(|w| (k, w)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
        else {
            return best;
        };
        if best.is_none_or(|(b, _)| w < b) {
            best = Some((w, radii[k]));
        }
        radii = geomspace(
            radii[k.saturating_sub(1)],
            radii[(k + 1).min(radii.len() - 1)],
            17,
        );
    }
    best
}

/// The wide envelope of the shipped example: D/W 0.02–0.5, cables 90–400 ft,
/// lateral η ≥ 0.03. Its lightest wheel sits at a small radius, on the
/// tip-speed limit, with a narrow spin window.
///
/// The brute force can only be heavier than the lightest wheel through its
/// radius grid and its bisection (to 1e-7), and lighter through its
/// envelope grid, which sees fewer flight conditions than the continuous
/// envelope; a grid four times denser in D/W gives the same weight to 1e-7.
/// The solver claims its lightest is within `optimality_gap` (1e-6) of the
/// lightest feasible wheel, so it may exceed the brute force's by that.
#[test]
fn the_lightest_wheel_of_a_wide_envelope_is_no_heavier_than_a_brute_force_search_finds() {
    let text = edited_example(
        "drag_to_weight = [0.03, 0.10]",
        "drag_to_weight = [0.02, 0.5]",
    )
    .replace(
        "cable_length = [60.0, 150.0]",
        "cable_length = [90.0, 400.0]",
    )
    .replace(
        "lateral = { hurwitz = 0.01 }",
        "lateral = { hurwitz = 0.03 }",
    );
    let problem = Problem::from_toml_str(&text).expect("a valid problem");
    let (fraction, radius) = lightest_by_bisection(&problem).expect("a feasible wheel");
    let brute_force = fraction * problem.system.load.weight;

    let settings = SolveSettings {
        points: 2,
        ..SolveSettings::for_problem(&problem)
    };
    let solution = solve(&problem, &settings, &|_, _| {}).expect("valid settings");
    assert_eq!(solution.status, Status::Optimal);
    let lightest = &solution.points[0];
    assert!(
        lightest.wheel_weight <= brute_force * (1.0 + settings.optimality_gap),
        "the solver's lightest wheel, {} lbf ({:?}), is heavier than the brute force's, \
         {brute_force} lbf at radius {radius}",
        lightest.wheel_weight,
        lightest.wheel
    );
    for (mode, required) in [(Mode::Lateral, 0.03), (Mode::Longitudinal, 0.0)] {
        let min = grid_minimum(&problem, &lightest.wheel, mode, DENSE);
        assert!(
            min.eta >= required - min.exact_rounding,
            "{} mode of the solver's lightest wheel {:?}: {min:?}",
            mode.name(),
            lightest.wheel
        );
    }
    assert!(lightest.wheel.tip_speed() <= problem.wheel.max_tip_speed);
}
