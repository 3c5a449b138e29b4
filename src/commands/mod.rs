//! What each command does: read, validate, call the library, report.

/// Appends a formatted line to a `String`.
macro_rules! push_line {
    ($out:expr, $($arg:tt)*) => {{
        use std::fmt::Write as _;
        writeln!($out, $($arg)*).expect("writing to a String cannot fail");
    }};
}

mod check;
mod curves;
mod modes;
mod progress;
mod solve;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use model::{ModelError, SpinAxis, Wheel};
use optimizer::problem::Problem;

use crate::cli::{AxisArgs, Cli, Command, RequiredWheelArgs, WheelArgs};

/// Writes to standard output; a reader that went away (`| head`) is not
/// an error.
pub(crate) fn emit(text: &str) -> Result<()> {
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
        Command::Solve(args) => solve::run(args),
        Command::Check(args) => check::run(args),
        Command::Curves(args) => curves::run(args),
        Command::Modes(args) => modes::run(args),
    }
}

pub(crate) fn load(path: &Path) -> Result<Problem> {
    Problem::from_file(path).with_context(|| format!("{} is not a valid problem", path.display()))
}

/// `out/<problem file stem>` unless `--out` says otherwise.
pub(crate) fn out_dir(out: &Option<PathBuf>, problem: &Path) -> PathBuf {
    out.clone().unwrap_or_else(|| {
        let stem = problem
            .file_stem()
            .map_or_else(|| "problem".into(), |s| s.to_os_string());
        Path::new("out").join(stem)
    })
}

/// Writes rendered files into `dir`, all or none.
pub(crate) fn write_outputs(dir: &Path, files: Vec<(&str, Vec<u8>)>) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let files: Vec<(PathBuf, Vec<u8>)> = files
        .into_iter()
        .map(|(name, bytes)| (dir.join(name), bytes))
        .collect();
    report::atomic::write_all_or_nothing(&files)?;
    Ok(files.into_iter().map(|(path, _)| path).collect())
}

/// A wheel from the command line spinning about the pitch axis, checked
/// against the problem's box.
pub(crate) fn wheel_from(
    problem: &Problem,
    fraction: f64,
    radius: f64,
    spin: f64,
) -> Result<Wheel> {
    wheel_about(problem, fraction, radius, spin, &SpinAxis::Pitch)
}

/// A wheel from the command line spinning about `axis`, checked against the
/// problem's box.
fn wheel_about(
    problem: &Problem,
    fraction: f64,
    radius: f64,
    spin: f64,
    axis: &SpinAxis,
) -> Result<Wheel> {
    let unit = problem.system.units.length();
    if !(fraction.is_finite() && (0.0..1.0).contains(&fraction)) {
        bail!("--fraction: {fraction} is out of range; expected a weight fraction W1/W in [0, 1)");
    }
    if !(radius.is_finite() && radius > 0.0) {
        bail!("--radius: {radius} is out of range; expected a radius > 0 {unit}");
    }
    let e = axis.unit_vector();
    let max_radius = problem.system.load.max_wheel_radius_about(e);
    if radius > max_radius {
        let why = if *axis == SpinAxis::Pitch {
            "(half the smaller of length and height, since the wheel spins about the y axis)"
                .to_string()
        } else {
            format!(
                "for a wheel spinning about ({:.6}, {:.6}, {:.6})",
                e[0], e[1], e[2]
            )
        };
        bail!(
            "--radius: {radius} {unit} does not fit in the box: at most {max_radius} {unit} {why}"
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

pub(crate) fn optional_wheel(problem: &Problem, args: &WheelArgs) -> Result<Option<Wheel>> {
    optional_wheel_about(problem, args, &SpinAxis::Pitch)
}

/// The wheel of `args`, if any, spinning about `axis`.
pub(crate) fn optional_wheel_about(
    problem: &Problem,
    args: &WheelArgs,
    axis: &SpinAxis,
) -> Result<Option<Wheel>> {
    match (args.fraction, args.radius, args.spin) {
        (Some(w), Some(r), Some(s)) => wheel_about(problem, w, r, s, axis).map(Some),
        _ => Ok(None),
    }
}

/// The spin axis of `--axis` or `--tilt-to-yaw`/`--tilt-to-roll`; `None`
/// when none of them is given.
pub(crate) fn spin_axis(args: &AxisArgs) -> Result<Option<SpinAxis>> {
    if let Some(components) = &args.axis {
        let Ok(direction) = <[f64; 3]>::try_from(components.as_slice()) else {
            bail!(
                "--axis: expected three components EX,EY,EZ, got {}",
                components.len()
            );
        };
        return SpinAxis::vector(direction)
            .map(Some)
            .map_err(|e| anyhow::anyhow!("--axis: {e}"));
    }
    if args.tilt_to_yaw.is_none() && args.tilt_to_roll.is_none() {
        return Ok(None);
    }
    let (a, b) = (
        args.tilt_to_yaw.unwrap_or(0.0),
        args.tilt_to_roll.unwrap_or(0.0),
    );
    SpinAxis::tilt(a, b).map(Some).map_err(|e| match e {
        ModelError::TiltNotFinite { name, .. } => {
            anyhow::anyhow!("--{}: {e}", name.replace('_', "-"))
        }
        other => anyhow::anyhow!(other),
    })
}

pub(crate) fn required_wheel(problem: &Problem, args: &RequiredWheelArgs) -> Result<Wheel> {
    wheel_from(problem, args.fraction, args.radius, args.spin)
}
