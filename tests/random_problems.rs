//! Property tests of the solver over random valid problems: every answer is
//! either a front whose every point an independent check finds stable with
//! the required margins, or a diagnosed infeasibility — never a panic, a
//! NaN, a negative or infinite energy, or a design outside its bounds.
//!
//! The problems are written as TOML text and read with
//! `Problem::from_toml_str`, so that validation is exercised too: a problem
//! this file considers valid must be accepted. They range over two decades
//! of box size and weight, both unit systems and wheel shapes, envelopes
//! from a single flight condition to D/W 0.005–0.5 and cables 1–2000 (in
//! the problem's unit), and the unusual aerodynamic signs: `−CYβ < CD`,
//! `Cnβ < 0` (only spin can stabilise), `Cmα` near 0, small or negative
//! `CLα`, `CYβ ≥ 0` (no spin helps).
//!
//! The check is written here from docs/physics.md and Eq. (5), not taken
//! from the model crate: a dense grid of the envelope on which every
//! coefficient of both quartics is positive, `Δ3 = a3(a1a2 − a0a3) − a1²a4`
//! is positive and `η = Δ3/(a1a2a3)` meets its requirement.

use model::{Mode, Units, Wheel, WheelShape};
use optimizer::problem::Problem;
use optimizer::requirement::Kind;
use optimizer::{Diagnosis, FrontPoint, SolveSettings, Status};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

/// Random problems solved per run: about 5 s in release on two cores.
const CASES: u32 = 512;
/// Independent check grid over the envelope: D/W × cable length.
const CHECK_GRID: (usize, usize) = (61, 31);
/// Slack allowed between a requirement and the margin found at a grid point.
const MARGIN_TOLERANCE: f64 = 1e-9;
/// Relative slack of a bound (fraction, radius, tip speed).
const BOUND_TOLERANCE: f64 = 1e-9;

/// Everything that varies between random problems, in the file's units.
#[derive(Debug, Clone)]
struct Spec {
    units: Units,
    /// `[length, width, height]`.
    size: [f64; 3],
    weight: f64,
    /// Radii of gyration as multiples of the uniform box's.
    gyration: Option<[f64; 3]>,
    /// Reference area as a multiple of `width × height`, and reference
    /// length as a multiple of `length`.
    reference: (f64, f64),
    cd: f64,
    cl_alpha: f64,
    cm_alpha: f64,
    cy_beta: f64,
    cn_beta: f64,
    /// Multiple of sea-level density.
    density: f64,
    drag_to_weight: [f64; 2],
    cable_length: [f64; 2],
    shape: WheelShape,
    /// Radius range as fractions of the largest radius that fits.
    radius: [f64; 2],
    weight_fraction: [f64; 2],
    max_tip_speed: f64,
    lateral: f64,
    longitudinal: f64,
}

/// The problem's unit of length per foot. Sizes, radii and speeds are
/// drawn in feet and converted, so that both unit systems see the same
/// physical range; cable lengths are drawn in the problem's own unit.
fn foot(units: Units) -> f64 {
    match units {
        Units::Imperial => 1.0,
        Units::Si => 0.3048,
    }
}

fn pound(units: Units) -> f64 {
    match units {
        Units::Imperial => 1.0,
        Units::Si => 4.448_221_6,
    }
}

fn sea_level_density(units: Units) -> f64 {
    match units {
        Units::Imperial => 0.002_377,
        Units::Si => 1.225,
    }
}

/// Uniform in `ln x` over `[lo, hi]`.
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..=hi.ln()).prop_map(move |x| x.exp().clamp(lo, hi))
}

/// `[lo, hi]` within `[min, max]`, from a single point (one case in five)
/// to the whole range: `lo` log-uniform, `hi = lo (max/lo)^t`.
fn log_range(min: f64, max: f64) -> impl Strategy<Value = [f64; 2]> {
    let point = proptest::bool::weighted(0.2);
    (log_uniform(min, max), 0.0..=1.0f64, point).prop_map(move |(lo, t, point)| {
        let hi = if point { lo } else { lo * (max / lo).powf(t) };
        [lo, hi.min(max)]
    })
}

/// A negative number whose magnitude is log-uniform in `[lo, hi]`, or, with
/// weight `positive`, a positive one.
fn signed(lo: f64, hi: f64, positive: u32, negative: u32) -> impl Strategy<Value = f64> {
    prop_oneof![
        positive => log_uniform(lo, hi),
        negative => log_uniform(lo, hi).prop_map(|x| -x),
    ]
}

/// Longitudinal margins are small: the paper's box reaches η ≈ 3·10⁻³ on
/// long cables.
fn longitudinal_requirement() -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(0.0), 1 => log_uniform(1e-7, 1e-4)]
}

/// Units, `[length, width, height]`, weight, gyration factors and
/// reference factors, as in [`Spec`].
type Body = (Units, [f64; 3], f64, Option<[f64; 3]>, (f64, f64));

fn body() -> impl Strategy<Value = Body> {
    (
        prop_oneof![Just(Units::Imperial), Just(Units::Si)],
        // Length over two decades; width and height in proportion, as
        // slender as 1:10 (a long box pitches slowly and has a far
        // longitudinal floor).
        (
            log_uniform(1.0, 100.0),
            log_uniform(0.1, 1.5),
            log_uniform(0.1, 1.5),
        )
            .prop_map(|(length, width, height)| [length, length * width, length * height]),
        log_uniform(500.0, 50_000.0),
        proptest::option::weighted(0.25, [0.5..=1.5f64, 0.5..=1.5f64, 0.5..=1.5f64]),
        (0.5..=2.0f64, 0.5..=2.0f64),
    )
}

/// `(CD, CLα, Cmα, CYβ, Cnβ, density factor)`.
type Coefficients = (f64, f64, f64, f64, f64, f64);

fn aerodynamics() -> impl Strategy<Value = Coefficients> {
    (
        log_uniform(0.1, 2.0),
        // CLα: mostly positive and sometimes tiny; a negative one can make
        // CLα + CD ≤ 0 and the longitudinal mode unstable for every wheel.
        signed(1e-3, 3.0, 6, 1),
        // Cmα < 0, sometimes nearly 0 (which puts the longitudinal floor
        // far beyond the longest cable).
        prop_oneof![1 => log_uniform(1e-4, 1e-2), 3 => log_uniform(0.1, 3.0)].prop_map(|x| -x),
        // CYβ: −CYβ above or below CD; rarely ≥ 0, where no spin helps.
        prop_oneof![9 => log_uniform(0.01, 4.0).prop_map(|x| -x), 1 => 0.0..=0.5f64],
        // Cnβ < 0: only spin can stabilise.
        signed(1e-3, 1.0, 3, 1),
        0.5..=1.25f64,
    )
}

/// A random problem whose lateral requirement is drawn by `lateral`.
fn spec(lateral: impl Strategy<Value = f64>) -> impl Strategy<Value = Spec> {
    let envelope = (log_range(0.005, 0.5), cables());
    let wheel = (
        prop_oneof![Just(WheelShape::Disk), Just(WheelShape::Ring)],
        (0.02..=1.0f64, 0.01..=1.0f64),
        (
            log_uniform(0.01, 0.5),
            prop_oneof![1 => Just(0.0), 4 => 0.0..=1.0f64],
        ),
        log_uniform(30.0, 1000.0),
    );
    let requirements = (lateral, longitudinal_requirement());
    (body(), aerodynamics(), envelope, wheel, requirements).prop_map(
        |(
            (units, size, weight, gyration, reference),
            (cd, cl_alpha, cm_alpha, cy_beta, cn_beta, density),
            (drag_to_weight, cables),
            (shape, (r_hi, r_lo), (w_hi, w_lo), max_tip_speed),
            (lateral, longitudinal),
        )| {
            let mut spec = Spec {
                units,
                size,
                weight,
                gyration,
                reference,
                cd,
                cl_alpha,
                cm_alpha,
                cy_beta,
                cn_beta,
                density,
                drag_to_weight,
                cable_length: CABLES,
                shape,
                radius: [r_hi * r_lo, r_hi],
                weight_fraction: [w_hi * w_lo, w_hi],
                max_tip_speed,
                lateral,
                longitudinal,
            };
            spec.cable_length = cables.place(&spec);
            spec
        },
    )
}

/// Cable lengths flown, in the problem's unit.
const CABLES: [f64; 2] = [1.0, 2000.0];

/// How a problem's cable range is chosen. Anywhere in [`CABLES`], most
/// random problems are infeasible: by the longitudinal floor (docs/physics.md),
/// which no wheel lowers, or because the lateral bound is far above the
/// cables and the wheel allowed is too small. So most start near the
/// shortest cables on which the box alone would be stable: above the
/// longitudinal one, and below or above the lateral one (where spin must
/// help, or the wheel is not needed).
#[derive(Debug, Clone, Copy)]
enum Cables {
    Anywhere([f64; 2]),
    /// `lo = max(longitudinal floor × above, lateral floor × lateral)`,
    /// `hi = lo (max/lo)^t`.
    NearFloors {
        above: f64,
        lateral: f64,
        t: f64,
    },
}

fn cables() -> impl Strategy<Value = Cables> {
    prop_oneof![
        1 => log_range(CABLES[0], CABLES[1]).prop_map(Cables::Anywhere),
        3 => (log_uniform(1.0, 3.0), log_uniform(0.3, 1.5), 0.0..=1.0f64)
            .prop_map(|(above, lateral, t)| Cables::NearFloors { above, lateral, t }),
    ]
}

impl Cables {
    fn place(self, spec: &Spec) -> [f64; 2] {
        let (above, lateral, t) = match self {
            Cables::Anywhere(range) => return range,
            Cables::NearFloors { above, lateral, t } => (above, lateral, t),
        };
        let problem = Problem::from_toml_str(&spec.toml()).expect("a valid problem");
        let floors = (
            shortest_stable_cable(&problem, Mode::Longitudinal),
            shortest_stable_cable(&problem, Mode::Lateral),
        );
        let lo = match floors {
            (Some(lon), Some(lat)) => (lon * above).max(lat * lateral),
            (Some(lon), None) => lon * above,
            (None, _) => return CABLES,
        }
        .clamp(CABLES[0], CABLES[1]);
        [lo, (lo * (CABLES[1] / lo).powf(t)).min(CABLES[1])]
    }
}

/// The shortest cable of a logarithmic scan of [`CABLES`] on which the box
/// without a wheel meets its requirement for `mode` at every D/W of a scan,
/// if any.
fn shortest_stable_cable(problem: &Problem, mode: Mode) -> Option<f64> {
    let required = required(problem, mode);
    let d = &problem.envelope.drag_to_weight;
    let none = Wheel {
        shape: problem.wheel.shape,
        fraction: 0.0,
        radius: 0.0,
        spin: 0.0,
    };
    linspace(CABLES[0].ln(), CABLES[1].ln(), 241)
        .map(f64::exp)
        .find(|&l| {
            linspace(d.lo, d.hi, 11).all(|delta| {
                eq5_margin(&quartic(problem, &none, mode, delta, l))
                    .is_some_and(|eta| eta > required)
            })
        })
}

impl Spec {
    /// The problem file. `{:?}` prints an `f64` so that it reads back exactly.
    fn toml(&self) -> String {
        let ft = foot(self.units);
        let [lx, ly, lz] = self.size.map(|x| x * ft);
        let max_radius = 0.5 * lx.min(lz);
        let gyration = self.gyration.map_or(String::new(), |[fx, fy, fz]| {
            let k = |a: f64, b: f64| ((a * a + b * b) / 12.0).sqrt();
            format!(
                "gyration = [{:?}, {:?}, {:?}]\n",
                fx * k(ly, lz),
                fy * k(lx, lz),
                fz * k(lx, ly)
            )
        });
        format!(
            r#"name = "random problem"
units = "{units}"

[load]
length = {lx:?}
width = {ly:?}
height = {lz:?}
weight = {weight:?}
{gyration}
[aero]
reference_area = {area:?}
reference_length = {length:?}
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
            weight = self.weight * pound(self.units),
            area = self.reference.0 * ly * lz,
            length = self.reference.1 * lx,
            cd = self.cd,
            cl_alpha = self.cl_alpha,
            cm_alpha = self.cm_alpha,
            cy_beta = self.cy_beta,
            cn_beta = self.cn_beta,
            density = self.density * sea_level_density(self.units),
            d0 = self.drag_to_weight[0],
            d1 = self.drag_to_weight[1],
            l0 = self.cable_length[0],
            l1 = self.cable_length[1],
            shape = self.shape.name(),
            r0 = self.radius[0] * max_radius,
            r1 = self.radius[1] * max_radius,
            w0 = self.weight_fraction[0],
            w1 = self.weight_fraction[1],
            tip = self.max_tip_speed * ft,
            lateral = self.lateral,
            longitudinal = self.longitudinal,
        )
    }
}

/// The quartics of docs/physics.md, written out afresh: `(lateral, longitudinal)`,
/// each `[a0, …, a4]`.
fn quartics(problem: &Problem, wheel: &Wheel, delta: f64, l: f64) -> ([f64; 5], [f64; 5]) {
    let load = &problem.system.load;
    let aero = &problem.system.aero;
    let g = match problem.system.units {
        Units::Imperial => 32.174,
        Units::Si => 9.80665,
    };
    let weight = load.weight;
    let m = weight / g;
    let m1 = wheel.fraction * m;
    let mb = m - m1;
    let (lx2, ly2, lz2) = (load.length.powi(2), load.width.powi(2), load.height.powi(2));
    let [kx2, ky2, kz2] = match load.gyration {
        Some(k) => k.map(|k| k * k),
        None => [(ly2 + lz2) / 12.0, (lx2 + lz2) / 12.0, (lx2 + ly2) / 12.0],
    };
    let (kp, kt) = match wheel.shape {
        WheelShape::Disk => (0.5, 0.25),
        WheelShape::Ring => (1.0, 0.5),
    };
    let r2 = wheel.radius * wheel.radius;
    let c1 = kp * m1 * r2;
    let a1_wheel = kt * m1 * r2;
    let a_roll = mb * kx2 + a1_wheel;
    let b_pitch = mb * ky2 + c1;
    let c_yaw = mb * kz2 + a1_wheel;
    let h = c1 * wheel.spin;

    let drag = delta * weight;
    let q = drag / (aero.reference_area * aero.cd);
    let u0 = (2.0 * q / aero.air_density).sqrt();
    let qs = q * aero.reference_area;
    let gamma = delta.atan();
    let (a, hh) = (l * gamma.sin(), l * gamma.cos());
    let x0 = -drag;
    let xu = -2.0 * drag / u0;
    let zw = -qs * (aero.cl_alpha + aero.cd) / u0;
    let mw = qs * aero.reference_length * aero.cm_alpha / u0;
    let yv = qs * aero.cy_beta / u0;
    let nv = qs * aero.reference_length * aero.cn_beta / u0;

    let l2 = l * l;
    let longitudinal = [
        m * b_pitch * l2,
        -(a * a * b_pitch * zw + hh * hh * b_pitch * xu),
        -(l2 * m * u0 * mw + l2 / a * b_pitch * x0),
        hh * hh * u0 * xu * mw + a * a * mw * x0,
        l2 / a * x0 * u0 * mw,
    ];
    let h2 = h * h;
    let lateral = [
        m * c_yaw,
        -yv * c_yaw,
        -x0 * c_yaw / a + nv * m * u0 + h2 * m / a_roll,
        -(nv * x0 + h2 * yv / a_roll),
        -(nv * u0 * x0 / a + h2 * x0 / (a * a_roll)),
    ];
    (lateral, longitudinal)
}

/// The quartic of one mode, from [`quartics`].
fn quartic(problem: &Problem, wheel: &Wheel, mode: Mode, delta: f64, l: f64) -> [f64; 5] {
    let (lateral, longitudinal) = quartics(problem, wheel, delta, l);
    match mode {
        Mode::Lateral => lateral,
        Mode::Longitudinal => longitudinal,
    }
}

/// Seed Eq. (5): the quartic is stable iff every `ai > 0` and
/// `Δ3 = a3(a1a2 − a0a3) − a1²a4 > 0`; then `η = Δ3/(a1a2a3)`. `None` when
/// unstable. `Δ3 > 0` is judged up to the rounding of its cancellation:
/// where a margin requirement of 0 is active the solver's designs sit on
/// `Δ3 = 0`, which floating point cannot place on either side.
fn eq5_margin(a: &[f64; 5]) -> Option<f64> {
    let (first, second, third) = (a[3] * a[1] * a[2], a[3] * a[0] * a[3], a[1] * a[1] * a[4]);
    let delta3 = a[3] * (a[1] * a[2] - a[0] * a[3]) - a[1] * a[1] * a[4];
    let rounding = ROUNDING * (first.abs() + second.abs() + third.abs());
    (a.iter().all(|&ai| ai > 0.0) && delta3 > -rounding).then(|| delta3 / (a[1] * a[2] * a[3]))
}

/// Relative rounding allowed in `Δ3` and `η`: a few hundred ulps.
const ROUNDING: f64 = 1e-13;

/// Rounding in η from the cancellation in `1 − a0a3/(a1a2) − a1a4/(a2a3)`.
fn eta_rounding(a: &[f64; 5]) -> f64 {
    ROUNDING * (1.0 + (a[0] * a[3] / (a[1] * a[2])).abs() + (a[1] * a[4] / (a[2] * a[3])).abs())
}

fn linspace(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| {
        if i + 1 == n {
            hi
        } else {
            lo + (hi - lo) * i as f64 / (n - 1) as f64
        }
    })
}

fn required(problem: &Problem, mode: Mode) -> f64 {
    problem
        .stability
        .of(mode)
        .get(Kind::Hurwitz)
        .expect("these problems require Hurwitz margins")
        .value
}

/// Every grid point of the envelope is stable in both modes with the
/// required margins; and the certificate's worst case is no better than
/// the worst grid point (it claims the minimum over the continuous
/// envelope, which a grid can only overestimate).
fn check_point_on_dense_grid(problem: &Problem, point: &FrontPoint) -> Result<(), TestCaseError> {
    let env = &problem.envelope;
    for delta in linspace(env.drag_to_weight.lo, env.drag_to_weight.hi, CHECK_GRID.0) {
        for l in linspace(env.cable_length.lo, env.cable_length.hi, CHECK_GRID.1) {
            for mode in Mode::ALL {
                let (name, required) = (mode.name(), required(problem, mode));
                let a = quartic(problem, &point.wheel, mode, delta, l);
                let Some(eta) = eq5_margin(&a) else {
                    return Err(TestCaseError::fail(format!(
                        "{name} unstable at D/W {delta}, cable {l}: quartic {a:?}, wheel {:?}",
                        point.wheel
                    )));
                };
                prop_assert!(
                    eta >= required - MARGIN_TOLERANCE - eta_rounding(&a),
                    "{name} η = {eta} < required {required} at D/W {delta}, cable {l}, wheel {:?}",
                    point.wheel
                );
                let claimed = point.mode(mode).eta.value;
                prop_assert!(
                    claimed <= eta + MARGIN_TOLERANCE + eta_rounding(&a),
                    "{name} certificate claims worst η {claimed} but η = {eta} at D/W {delta}, cable {l}"
                );
            }
        }
    }
    Ok(())
}

fn inside(x: f64, lo: f64, hi: f64) -> bool {
    let slack = BOUND_TOLERANCE * lo.abs().max(hi.abs());
    x >= lo - slack && x <= hi + slack
}

fn check_envelope_point(
    problem: &Problem,
    what: &str,
    p: &optimizer::envelope::EnvelopePoint,
) -> Result<(), TestCaseError> {
    let env = &problem.envelope;
    prop_assert!(
        inside(
            p.drag_to_weight,
            env.drag_to_weight.lo,
            env.drag_to_weight.hi
        ) && inside(p.cable_length, env.cable_length.lo, env.cable_length.hi),
        "{what} at D/W {}, cable {} is outside the envelope {env:?}",
        p.drag_to_weight,
        p.cable_length
    );
    prop_assert!(!p.value.is_nan(), "{what}: NaN margin");
    Ok(())
}

fn check_front(problem: &Problem, points: &[FrontPoint]) -> Result<(), TestCaseError> {
    prop_assert!(!points.is_empty(), "optimal with no points");
    let bounds = &problem.wheel;
    for point in points {
        let w = &point.wheel;
        prop_assert_eq!(w.shape, bounds.shape);
        for (name, x) in [
            ("fraction", w.fraction),
            ("radius", w.radius),
            ("spin", w.spin),
            ("wheel weight", point.wheel_weight),
            ("angular momentum", point.angular_momentum),
            ("spin energy", point.spin_energy),
        ] {
            prop_assert!(x.is_finite() && x >= 0.0, "{name} = {x} in {point:?}");
        }
        prop_assert!(
            inside(
                w.fraction,
                bounds.weight_fraction.lo,
                bounds.weight_fraction.hi
            ),
            "fraction {} outside {:?}",
            w.fraction,
            bounds.weight_fraction
        );
        prop_assert!(
            inside(w.radius, bounds.radius.lo, bounds.radius.hi),
            "radius {} outside {:?}",
            w.radius,
            bounds.radius
        );
        prop_assert!(
            w.tip_speed() <= bounds.max_tip_speed * (1.0 + BOUND_TOLERANCE),
            "tip speed {} above {}",
            w.tip_speed(),
            bounds.max_tip_speed
        );
        let weight = w.fraction * problem.system.load.weight;
        prop_assert!((point.wheel_weight - weight).abs() <= 1e-12 * weight.max(1e-300));
        check_envelope_point(problem, "lateral certificate", &point.lateral.eta)?;
        check_envelope_point(problem, "longitudinal certificate", &point.longitudinal.eta)?;
        check_point_on_dense_grid(problem, point)?;
    }
    // A front: heavier wheels, strictly less energy.
    for pair in points.windows(2) {
        prop_assert!(
            pair[0].wheel_weight < pair[1].wheel_weight
                && pair[0].spin_energy > pair[1].spin_energy,
            "not a Pareto front: {:?} then {:?}",
            (pair[0].wheel_weight, pair[0].spin_energy),
            (pair[1].wheel_weight, pair[1].spin_energy)
        );
    }
    Ok(())
}

fn check_diagnosis(problem: &Problem, diagnosis: &Diagnosis) -> Result<(), TestCaseError> {
    let b = diagnosis.best_value;
    prop_assert!(
        b.is_finite() || b == f64::NEG_INFINITY,
        "best margin {b} is neither finite nor −∞"
    );
    // A bound of 0 is sized as η ≥ 1e-9: a best margin below that fails it.
    let as_sized = if diagnosis.requirement.value == 0.0 {
        SolveSettings::default().requirement_slack
    } else {
        diagnosis.requirement.value
    };
    prop_assert!(
        b < as_sized,
        "infeasible, yet the best margin {b} meets the requirement {} as sized ({as_sized}): {diagnosis:?}",
        diagnosis.requirement.value
    );
    prop_assert_eq!(
        diagnosis.requirement.value,
        required(problem, diagnosis.mode)
    );
    check_envelope_point(problem, "diagnosis worst case", &diagnosis.worst)?;
    let bounds = &problem.wheel;
    let wheel = &diagnosis.best_wheel;
    prop_assert!(
        inside(
            wheel.fraction,
            bounds.weight_fraction.lo,
            bounds.weight_fraction.hi
        ) && inside(wheel.radius, bounds.radius.lo, bounds.radius.hi)
            && wheel.spin.is_finite()
            && wheel.spin >= 0.0
            && wheel.tip_speed() <= bounds.max_tip_speed * (1.0 + BOUND_TOLERANCE),
        "best wheel {wheel:?} outside the bounds {bounds:?}"
    );
    if let Some(conflict) = &diagnosis.conflict {
        // The lateral requirement is met only by wheels that fail a
        // longitudinal one: the best of them fails it where it says.
        prop_assert_eq!(diagnosis.mode, Mode::Lateral);
        check_envelope_point(problem, "conflict worst case", &conflict.worst)?;
        let required = conflict.requirement.value;
        prop_assert_eq!(required, self::required(problem, Mode::Longitudinal));
        let as_sized = if required == 0.0 {
            SolveSettings::default().requirement_slack
        } else {
            required
        };
        let longitudinal = quartic(
            problem,
            &conflict.wheel,
            Mode::Longitudinal,
            conflict.worst.drag_to_weight,
            conflict.worst.cable_length,
        );
        let eta = eq5_margin(&longitudinal);
        prop_assert!(
            eta.is_none_or(|eta| eta < as_sized + eta_rounding(&longitudinal)),
            "the conflicting wheel {:?} meets the longitudinal requirement {required} \
             where the diagnosis says it fails: η = {eta:?}",
            conflict.wheel
        );
    }
    // `0` means "however short" down to the solver's scan, 1e-3 of the box.
    let load = &problem.system.load;
    let shortest_scanned = 1e-3 * load.length.max(load.width).max(load.height);
    for &(delta, cable) in &diagnosis.shortest_cables() {
        prop_assert!(
            inside(
                delta,
                problem.envelope.drag_to_weight.lo,
                problem.envelope.drag_to_weight.hi
            ) && !cable.is_nan()
                && cable >= 0.0,
            "shortest cable {cable} at D/W {delta}"
        );
        if cable.is_finite() {
            let l = if cable == 0.0 {
                shortest_scanned
            } else {
                cable * (1.0 + 1e-6)
            };
            let longitudinal = quartic(problem, wheel, Mode::Longitudinal, delta, l);
            let eta = eq5_margin(&longitudinal);
            prop_assert!(
                eta.is_some_and(
                    |eta| eta > diagnosis.requirement.value - eta_rounding(&longitudinal)
                ),
                "the shortest stable cable {cable} at D/W {delta} is not stable just above: \
                 η({l}) = {eta:?}"
            );
        }
    }
    Ok(())
}

fn solve_and_check(text: &str) -> Result<(), TestCaseError> {
    let problem = Problem::from_toml_str(text)
        .map_err(|e| TestCaseError::fail(format!("a valid problem was rejected: {e}\n{text}")))?;
    let settings = SolveSettings {
        points: 5,
        ..SolveSettings::for_problem(&problem)
    };
    let solution = optimizer::solve(&problem, &settings, &|_, _| {})
        .map_err(|e| TestCaseError::fail(format!("solve failed: {e}")))?;
    prop_assert!(
        solution.info.seconds.is_finite() && solution.info.seconds >= 0.0,
        "seconds {}",
        solution.info.seconds
    );
    match &solution.status {
        Status::Optimal => check_front(&problem, &solution.points),
        Status::Infeasible(diagnosis) => {
            prop_assert!(solution.points.is_empty(), "infeasible with points");
            check_diagnosis(&problem, diagnosis)
        }
    }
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

proptest! {
    #![proptest_config(config!(CASES, "random_problems.txt"))]

    #[test]
    fn every_answer_is_a_certified_front_or_a_diagnosis(
        spec in spec(log_uniform(1e-4, 0.02)),
    ) {
        solve_and_check(&spec.toml())?;
    }
}

proptest! {
    #![proptest_config(config!(CASES / 4, "random_problems_zero_lateral.txt"))]

    /// A lateral requirement of exactly 0 (plain stability), where the
    /// upper end of every spin interval is +∞: it once made the envelope
    /// search evaluate a NaN cable length and call feasible problems
    /// infeasible.
    #[test]
    fn a_lateral_requirement_of_zero_is_solved_too(spec in spec(Just(0.0))) {
        solve_and_check(&spec.toml())?;
    }
}
