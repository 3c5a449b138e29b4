//! What each command does: read, validate, call the library, report.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use model::{Mode, Wheel};
use optimizer::check::{CheckReport, ModeCheck, check_design};
use optimizer::envelope::GridSize;
use optimizer::problem::Problem;
use optimizer::{SolveSettings, Status};
use report::curves::CurveRow;
use serde_json::json;

use crate::cli::{
    CheckArgs, Cli, Command, CurvesArgs, ModesArgs, RequiredWheelArgs, SolveArgs, WheelArgs,
};

/// Appends a formatted line to a `String`.
macro_rules! push_line {
    ($out:expr, $($arg:tt)*) => {{
        use std::fmt::Write as _;
        writeln!($out, $($arg)*).expect("writing to a String cannot fail");
    }};
}

/// Writes to standard output; a reader that went away (`| head`) is not
/// an error.
fn emit(text: &str) -> Result<()> {
    use std::io::Write as _;
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(e).context("cannot write to standard output")
        }
        _ => Ok(()),
    }
}

/// How a command that ran to the end turned out.
pub enum Outcome {
    /// Success: exit 0.
    Success,
    /// Valid input, but infeasible or a failing design: exit 1.
    Negative,
}

impl Outcome {
    pub fn exit_code(&self) -> ExitCode {
        match self {
            Outcome::Success => ExitCode::SUCCESS,
            Outcome::Negative => ExitCode::from(1),
        }
    }
}

/// Runs the command.
pub fn run(cli: Cli) -> Result<Outcome> {
    match cli.command {
        Command::Solve(args) => solve(args),
        Command::Check(args) => check(args),
        Command::Curves(args) => curves(args),
        Command::Modes(args) => modes(args),
    }
}

fn load(path: &Path) -> Result<Problem> {
    Problem::from_file(path).with_context(|| format!("{} is not a valid problem", path.display()))
}

/// `out/<problem file stem>` unless `--out` says otherwise.
fn out_dir(out: &Option<PathBuf>, problem: &Path) -> PathBuf {
    out.clone().unwrap_or_else(|| {
        let stem = problem
            .file_stem()
            .map_or_else(|| "problem".into(), |s| s.to_os_string());
        Path::new("out").join(stem)
    })
}

/// Writes rendered files into `dir`, all or none.
fn write_outputs(dir: &Path, files: Vec<(&str, Vec<u8>)>) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let files: Vec<(PathBuf, Vec<u8>)> = files
        .into_iter()
        .map(|(name, bytes)| (dir.join(name), bytes))
        .collect();
    report::atomic::write_all_or_nothing(&files)?;
    Ok(files.into_iter().map(|(path, _)| path).collect())
}

/// A wheel from the command line, checked against the problem's box.
fn wheel_from(problem: &Problem, fraction: f64, radius: f64, spin: f64) -> Result<Wheel> {
    let unit = problem.system.units.length();
    if !(fraction.is_finite() && (0.0..1.0).contains(&fraction)) {
        bail!("--fraction: {fraction} is out of range; expected a weight fraction W1/W in [0, 1)");
    }
    let max_radius = problem.system.load.max_wheel_radius();
    if !(radius.is_finite() && radius > 0.0) {
        bail!("--radius: {radius} is out of range; expected a radius > 0 {unit}");
    }
    if radius > max_radius {
        bail!(
            "--radius: {radius} {unit} does not fit in the box: at most {max_radius} {unit} \
             (half the smaller of length and height, since the wheel spins about the y axis)"
        );
    }
    if !(spin.is_finite() && spin >= 0.0) {
        bail!("--spin: {spin} is out of range; expected a spin rate >= 0 rad/s");
    }
    Ok(Wheel {
        shape: problem.wheel.shape,
        fraction,
        radius,
        spin,
    })
}

fn optional_wheel(problem: &Problem, args: &WheelArgs) -> Result<Option<Wheel>> {
    match (args.fraction, args.radius, args.spin) {
        (Some(w), Some(r), Some(s)) => wheel_from(problem, w, r, s).map(Some),
        _ => Ok(None),
    }
}

fn required_wheel(problem: &Problem, args: &RequiredWheelArgs) -> Result<Wheel> {
    wheel_from(problem, args.fraction, args.radius, args.spin)
}

/// A progress bar on stderr that appears only once a run has lasted about
/// a second, and never with `--quiet` or when stderr is not a terminal.
struct Progress {
    bar: ProgressBar,
    started: Instant,
    shown: Mutex<bool>,
    enabled: bool,
}

impl Progress {
    fn new(quiet: bool) -> Self {
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template("{spinner} {msg} [{bar:30}] {pos}/{len} ({elapsed})")
                .expect("static template")
                .progress_chars("=> "),
        );
        bar.set_message("solving");
        Progress {
            bar,
            started: Instant::now(),
            shown: Mutex::new(false),
            enabled: !quiet && std::io::IsTerminal::is_terminal(&std::io::stderr()),
        }
    }

    fn update(&self, done: usize, total: usize) {
        if !self.enabled {
            return;
        }
        let mut shown = self.shown.lock().expect("progress lock");
        if !*shown && self.started.elapsed() > Duration::from_secs(1) {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            *shown = true;
        }
        self.bar.set_length(total as u64);
        self.bar.set_position(done as u64);
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

fn solve(args: SolveArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    let mut settings = SolveSettings::for_problem(&problem);
    if let Some(points) = args.points {
        if !(2..=10_000).contains(&points) {
            bail!("--points: {points} is out of range; expected an integer in [2, 10000]");
        }
        settings.points = points;
    }
    if let Some(threads) = args.threads {
        if threads == 0 {
            bail!("--threads: 0 is out of range; expected at least 1");
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build_global()
            .context("--threads: cannot start the worker threads")?;
    }
    let dir = out_dir(&args.out, &args.problem);
    let progress = Progress::new(args.quiet);
    let solution = optimizer::solve(&problem, &settings, &|done, total| {
        progress.update(done, total)
    })?;
    progress.finish();

    let files = vec![
        ("front.json", report::front::front_json(&problem, &solution)),
        ("front.csv", report::front::front_csv(&solution)),
        (
            "front.svg",
            report::plot::front_svg(&problem, &solution)?.into_bytes(),
        ),
    ];
    let written = write_outputs(&dir, files)?;
    match &solution.status {
        Status::Optimal => {
            if !args.quiet {
                let mut text = report::table::front_table(&problem, &solution);
                for path in &written {
                    push_line!(text, "wrote {}", path.display());
                }
                emit(&text)?;
            }
            Ok(Outcome::Success)
        }
        Status::Infeasible(diagnosis) => {
            let mut text = report::front::diagnosis_message(&problem, diagnosis);
            text.push('\n');
            if !args.quiet {
                for path in &written {
                    push_line!(text, "wrote {}", path.display());
                }
            }
            emit(&text)?;
            Ok(Outcome::Negative)
        }
    }
}

fn mode_json(problem: &Problem, check: &ModeCheck) -> serde_json::Value {
    let kind = check.required.kind();
    json!({
        "margin": check.worst.value,
        "drag_to_weight": check.worst.drag_to_weight,
        "cable_length": check.worst.cable_length,
        "kind": kind.name(),
        "required": check.required.threshold(),
        "pass": check.pass(),
        "units": { "cable_length": problem.system.units.length(), "margin": kind.unit() },
    })
}

fn check(args: CheckArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    let wheel = required_wheel(&problem, &args.wheel)?;
    let report = check_design(&problem, &wheel, GridSize::default());
    if args.json {
        let doc = json!({
            "lateral": mode_json(&problem, &report.lateral),
            "longitudinal": mode_json(&problem, &report.longitudinal),
            "pass": report.pass(),
        });
        emit(&(serde_json::to_string_pretty(&doc)? + "\n"))?;
    } else {
        emit(&check_text(&problem, &wheel, &report))?;
    }
    Ok(if report.pass() {
        Outcome::Success
    } else {
        Outcome::Negative
    })
}

fn check_text(problem: &Problem, wheel: &Wheel, report: &CheckReport) -> String {
    let units = problem.system.units;
    let weight = wheel.fraction * problem.system.load.weight;
    let mass = problem.system.mass(wheel);
    let mut out = format!(
        "wheel: {} {:.6} of W = {:.6} {}, radius {} {}, spin {} rad/s (tip {:.6} {}), H {:.6} {}, E {:.6} {}\n",
        wheel.shape.name(),
        wheel.fraction,
        weight,
        units.force(),
        wheel.radius,
        units.length(),
        wheel.spin,
        wheel.tip_speed(),
        units.speed(),
        mass.h,
        units.angular_momentum(),
        mass.spin_energy(),
        units.energy(),
    );
    let d = &problem.envelope.drag_to_weight;
    let l = &problem.envelope.cable_length;
    out += &format!(
        "envelope: D/W {}–{}, cable {}–{} {}\n",
        d.lo,
        d.hi,
        l.lo,
        l.hi,
        units.length()
    );
    for check in [&report.lateral, &report.longitudinal] {
        let kind = check.required.kind();
        out += &format!(
            "{:<13} worst {} margin {:>12.6} at D/W {:.6}, cable {:.4} {}; required >= {} {} — {}\n",
            check.mode.name(),
            kind.name(),
            check.worst.value,
            check.worst.drag_to_weight,
            check.worst.cable_length,
            units.length(),
            check.required.threshold(),
            kind.unit(),
            if check.pass() { "pass" } else { "FAIL" }
        );
    }
    out += if report.pass() {
        "the design passes everywhere in the envelope\n"
    } else {
        "the design FAILS\n"
    };
    out
}

fn curve_rows(problem: &Problem, wheel: &Wheel, deltas: &[f64]) -> Vec<CurveRow> {
    deltas
        .iter()
        .map(|&delta| CurveRow::compute(&problem.system, wheel, delta))
        .collect()
}

fn curves(args: CurvesArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    let wheel = optional_wheel(&problem, &args.wheel)?;
    if args.points < 2 {
        bail!(
            "--points: {} is out of range; expected at least 2",
            args.points
        );
    }
    let range = &problem.envelope.drag_to_weight;
    let n = args.points;
    // Rounded to 12 significant digits so that the CSV says 0.035, not
    // 0.034999999999999996.
    let round = |x: f64| {
        let scale = 10f64.powi(11 - x.abs().log10().floor() as i32);
        (x * scale).round() / scale
    };
    let deltas: Vec<f64> = (0..n)
        .map(|i| {
            if i + 1 == n {
                range.hi
            } else {
                round(range.lo + (range.hi - range.lo) * i as f64 / (n - 1) as f64)
            }
        })
        .collect();
    let bare = curve_rows(&problem, &Wheel::none(), &deltas);
    let with_wheel = wheel.map(|w| curve_rows(&problem, &w, &deltas));
    let label = wheel.map(|w| {
        format!(
            "wheel W1/W {}, r {} {}, {} rad/s",
            w.fraction,
            w.radius,
            problem.system.units.length(),
            w.spin
        )
    });
    let shown = with_wheel.as_ref().unwrap_or(&bare);
    let csv = report::curves::curves_csv(shown);
    let svg = report::curves::curves_svg(&problem, &bare, with_wheel.as_deref(), label.as_deref())?;
    emit(&String::from_utf8_lossy(&csv))?;
    let dir = out_dir(&args.out, &args.problem);
    for path in write_outputs(
        &dir,
        vec![("curves.csv", csv), ("curves.svg", svg.into_bytes())],
    )? {
        eprintln!("wrote {}", path.display());
    }
    Ok(Outcome::Success)
}

fn modes(args: ModesArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    let wheel = optional_wheel(&problem, &args.wheel)?.unwrap_or_else(Wheel::none);
    let (delta, cable) = (args.drag_to_weight, args.cable);
    if !(delta.is_finite() && delta > 0.0) {
        bail!("--drag-to-weight: {delta} is out of range; expected D/W > 0");
    }
    let unit = problem.system.units.length();
    if !(cable.is_finite() && cable > 0.0) {
        bail!("--cable: {cable} is out of range; expected a cable length > 0 {unit}");
    }
    let flight = problem.system.flight(delta);
    let mut out = String::new();
    let mass = problem.system.mass(&wheel);
    push_line!(
        out,
        "flight: D/W {delta}, cable {cable} {unit}, speed U0 {:.4} {}, dynamic pressure {:.4} {}/{}²",
        flight.u0,
        problem.system.units.speed(),
        flight.dynamic_pressure,
        problem.system.units.force(),
        unit
    );
    for mode in Mode::ALL {
        let a = model::quartic(mode, &mass, &flight, cable);
        let margin = stability::margin::hurwitz_margin(&a);
        push_line!(out, "");
        push_line!(
            out,
            "{} quartic (seed Eq. {}): {:?}",
            mode.name(),
            if mode == Mode::Lateral { 4 } else { 3 },
            a
        );
        let verdict = if margin.eta > 0.0 {
            "stable"
        } else {
            "UNSTABLE"
        };
        match &margin.failed {
            Some(failure) => push_line!(
                out,
                "  hurwitz margin η = {} ({verdict}: {failure})",
                margin.eta
            ),
            None => push_line!(out, "  hurwitz margin η = {:.6} ({verdict})", margin.eta),
        }
        push_line!(
            out,
            "  decay rate σ = {:.6} 1/s, least damping ζ = {:.6}",
            stability::margin::decay_rate(&a),
            stability::margin::min_damping(&a)
        );
        push_line!(
            out,
            "  {:>26}  {:>9}  {:>12}  {:>10}",
            "root λ [1/s]",
            "damping ζ",
            "ωn [rad/s]",
            "period [s]"
        );
        for root in stability::roots::try_roots(&a)? {
            let value = format!("{:+.6} {:+.6}i", root.value.re, root.value.im);
            let period = root
                .period
                .map_or_else(|| "—".to_string(), |p| format!("{p:.4}"));
            push_line!(
                out,
                "  {value:>26}  {:>9.5}  {:>12.6}  {period:>10}",
                root.damping_ratio,
                root.natural_frequency
            );
        }
    }
    emit(&out)?;
    Ok(Outcome::Success)
}
