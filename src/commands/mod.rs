//! What each command does: read, validate, call the library, report.

mod check;
mod curves;
mod front_file;
mod modes;
mod progress;
mod select;
mod simulate;
mod solve;
mod study;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use model::{ModelError, SpinAxis, Wheel};
use optimizer::problem::{MAX_TILT_DEGREES, Problem};
use optimizer::shown::Shown;

use crate::cli::{AxisArgs, Cli, Command, FlightArgs, WheelArgs};

/// Writes a status line (`wrote …`, a note, an error) to standard error.
/// Never fails and never panics: with stderr closed or full (`2>/dev/full`)
/// the line is lost, but the exit code still says how the run went.
pub(crate) fn say(line: &str) {
    use std::io::Write as _;
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}

/// Writes data (a table, CSV, JSON) to standard output; a reader that
/// went away (`| head`) is not an error, any other failure is, and
/// commands write their data before their files, so that the failure
/// leaves the files as they were.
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
        Command::Select(args) => select::run(args),
        Command::Curves(args) => curves::run(args),
        Command::Modes(args) => modes::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Study(args) => study::run(args),
    }
}

/// Whether the problem "file" is standard input (`-`).
pub(crate) fn is_stdin(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Reads and validates the problem, from standard input when `path` is
/// `-` (with the same size limit as a file).
pub(crate) fn load(path: &Path) -> Result<Problem> {
    if is_stdin(path) {
        return Problem::from_reader(std::io::stdin().lock(), Path::new("standard input"))
            .context("the problem on standard input is not valid");
    }
    Problem::from_file(path).with_context(|| format!("{} is not a valid problem", path.display()))
}

/// Refuses a problem with a spin axis off the pitch axis or requirements
/// on the coupled motion in a command that knows only the pitch-axis
/// model (Eqs. (3) and (4)), rather than answer for the wrong wheel.
pub(crate) fn pitch_axis_only(problem: &Problem, command: &str) -> Result<()> {
    if problem.wheel.axis.is_pitch() && problem.stability.coupled.is_none() {
        return Ok(());
    }
    anyhow::bail!(
        "`{command}` supports only the pitch axis: the problem has wheel.axis off the pitch axis \
         or stability.coupled; `solve` sizes such a wheel, `check` checks one, and \
         `modes --axis` or `modes --tilt-to-yaw/--tilt-to-roll` gives its coupled roots"
    )
}

/// `out/<problem file stem>` (`out/stdin` for standard input) unless
/// `--out` says otherwise.
pub(crate) fn out_dir(out: &Option<PathBuf>, problem: &Path) -> PathBuf {
    out.clone().unwrap_or_else(|| {
        if is_stdin(problem) {
            return Path::new("out").join("stdin");
        }
        let stem = problem.file_stem().map(|stem| stem.to_string_lossy());
        Path::new("out").join(folder_name(stem.as_deref().unwrap_or("")))
    })
}

/// A file stem made safe as one folder name under `out/`: only
/// `A–Z a–z 0–9 . _ -` are kept (anything else becomes `_`), and a name
/// that is empty, `.`, `..` or hidden (a leading dot, as from `...toml`)
/// cannot leave `out/` or hide: it becomes `problem` (or gets that prefix).
pub(crate) fn folder_name(stem: &str) -> String {
    let safe: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if safe.chars().all(|c| c == '.') {
        "problem".to_owned()
    } else if safe.starts_with('.') {
        format!("problem{safe}")
    } else {
        safe
    }
}

/// Replaces the rendered files in `dir` together (see `report::commit`),
/// then says `wrote …` for each on standard error; notes about leftovers
/// go there too.
pub(crate) fn write_outputs(dir: &Path, files: Vec<(&str, Vec<u8>)>) -> Result<Vec<PathBuf>> {
    let committed = report::replace_files(dir, &files)?;
    for note in &committed.notes {
        say(&format!("note: {note}"));
    }
    for path in &committed.paths {
        say(&format!("wrote {}", path.display()));
    }
    Ok(committed.paths)
}

/// An integer flag checked against `[lo, hi]`, naming the flag and the
/// range (a negative value parses, to be refused here).
pub(crate) fn count_in_range(flag: &str, value: i128, lo: usize, hi: usize) -> Result<usize> {
    match usize::try_from(value) {
        Ok(count) if (lo..=hi).contains(&count) => Ok(count),
        _ => bail!("{flag}: {value} is out of range; expected an integer in [{lo}, {hi}]"),
    }
}

/// `--points N` checked against `[lo, hi]`, naming the limit.
pub(crate) fn points_in_range(points: i128, lo: usize, hi: usize) -> Result<usize> {
    count_in_range("--points", points, lo, hi)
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
        bail!(
            "--wheel-fraction: {} is out of range; expected a wheel fraction W1/W in [0, 1)",
            Shown(fraction)
        );
    }
    if !(radius.is_finite() && radius > 0.0) {
        bail!(
            "--radius: {} is out of range; expected a radius > 0 {unit}",
            Shown(radius)
        );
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
            "--radius: {} {unit} does not fit in the box: at most {} {unit} {why}",
            Shown(radius),
            Shown(max_radius)
        );
    }
    if !(spin.is_finite() && spin >= 0.0) {
        bail!(
            "--spin: {} is out of range; expected a spin rate >= 0 rad/s",
            Shown(spin)
        );
    }
    Ok(Wheel {
        shape: problem.wheel.shape,
        fraction,
        radius,
        spin,
    })
}

/// `--drag-to-weight` (or `--airspeed`, as its D/W) and `--cable`, checked.
pub(crate) fn flight_condition(problem: &Problem, args: &FlightArgs) -> Result<(f64, f64)> {
    let delta = match (args.drag_to_weight, args.airspeed) {
        (Some(delta), _) => {
            if !(delta.is_finite() && delta > 0.0) {
                bail!(
                    "--drag-to-weight: {} is out of range; expected D/W > 0",
                    Shown(delta)
                );
            }
            delta
        }
        (None, Some(speed)) => {
            let delta = problem.system.drag_to_weight_at(speed);
            if !(speed.is_finite() && speed > 0.0 && delta > 0.0 && delta.is_finite()) {
                bail!(
                    "--airspeed: {} is out of range; expected an airspeed > 0 {}",
                    Shown(speed),
                    problem.system.units.airspeed()
                );
            }
            delta
        }
        (None, None) => unreachable!("clap requires --drag-to-weight or --airspeed"),
    };
    let cable = args.cable;
    let unit = problem.system.units.length();
    if !(cable.is_finite() && cable > 0.0) {
        bail!(
            "--cable: {} is out of range; expected a cable length > 0 {unit}",
            Shown(cable)
        );
    }
    Ok((delta, cable))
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
    match (args.wheel_fraction, args.radius, args.spin) {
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
    for (flag, angle) in [("--tilt-to-yaw", a), ("--tilt-to-roll", b)] {
        if angle.abs() > MAX_TILT_DEGREES {
            bail!(
                "{flag}: {angle} is out of range; expected degrees in [-{MAX_TILT_DEGREES}, \
                 {MAX_TILT_DEGREES}] (a larger tilt reverses the axis, which changes nothing)"
            );
        }
    }
    SpinAxis::tilt(a, b).map(Some).map_err(|e| match e {
        ModelError::TiltNotFinite { name, .. } => {
            anyhow::anyhow!("--{}: {e}", name.replace('_', "-"))
        }
        other => anyhow::anyhow!(other),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folder_names_stay_inside_out() {
        for (stem, folder) in [
            ("container-8x8x20", "container-8x8x20"),
            ("v1.2_final", "v1.2_final"),
            ("", "problem"),
            (".", "problem"),
            ("..", "problem"),
            ("...", "problem"),
            (".hidden", "problem.hidden"),
            ("a/b", "a_b"),
            ("a\\b", "a_b"),
            ("caf\u{e9} \u{1b}[31m", "caf____31m"),
            ("\u{0}", "_"),
        ] {
            assert_eq!(folder_name(stem), folder, "{stem:?}");
        }
    }

    #[test]
    fn the_default_folder_is_one_level_under_out() {
        for file in ["...toml", "..toml", ".toml", "a/..toml", "/tmp/x/...toml"] {
            let dir = out_dir(&None, Path::new(file));
            let parts: Vec<_> = dir.components().collect();
            assert_eq!(parts.len(), 2, "{file} -> {}", dir.display());
            assert_eq!(parts[0].as_os_str(), "out");
            let name = parts[1].as_os_str().to_str().unwrap();
            assert!(!name.starts_with('.'), "{file} -> {name}");
        }
    }
}
