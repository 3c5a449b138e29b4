//! The command line (FORMATS.md, "Commands").

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

/// Sizes a reaction wheel inside a helicopter slung load so that the load
/// stays stable (Routh–Hurwitz, seed Eqs. 3–5) everywhere in its flight
/// envelope, and reports the Pareto front between wheel weight and spin
/// energy.
///
/// All quantities are in the problem file's units: imperial (ft, lbf,
/// slug, s) or SI (m, N, kg, s); spin rates in rad/s.
#[derive(Debug, Parser)]
#[command(name = "slungwheel", version, propagate_version = true)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Compute the Pareto front (wheel weight vs spin energy), certified
    /// over the whole envelope; writes front.json, front.csv, front.svg and
    /// report.html.
    Solve(SolveArgs),
    /// Check one wheel design: each mode's worst-case margin over the
    /// envelope and where it occurs; writes report.html.
    Check(CheckArgs),
    /// Shortest stable cable vs drag-to-weight ratio, with and without a
    /// wheel (the seed's Figs. 2–6); prints CSV, writes curves.csv and
    /// curves.svg.
    Curves(CurvesArgs),
    /// Roots of both quartics at one flight condition, with damping ratio,
    /// natural frequency, period and margins; with --axis or --tilt-to-*,
    /// the roots of the coupled motion of a wheel about that axis.
    Modes(ModesArgs),
    /// The lateral motion after a side gust (sway velocity U0·tan 1°, yaw
    /// rate 1°/s), integrated exactly from Eqs. (1)-(2), with the wheel and
    /// without; writes simulate.csv and simulate.svg.
    Simulate(SimulateArgs),
}

/// A wheel design given on the command line.
#[derive(Debug, Clone, Copy, Args)]
pub struct WheelArgs {
    /// Wheel weight fraction W1/W, in [0, 1).
    #[arg(long, value_name = "W", requires_all = ["radius", "spin"])]
    pub fraction: Option<f64>,
    /// Wheel radius r, in ft (imperial) or m (SI).
    #[arg(long, value_name = "R", requires_all = ["fraction", "spin"])]
    pub radius: Option<f64>,
    /// Wheel spin rate ω1, in rad/s.
    #[arg(long, value_name = "OMEGA", requires_all = ["fraction", "radius"])]
    pub spin: Option<f64>,
}

/// A wheel design that must be given.
#[derive(Debug, Clone, Copy, Args)]
pub struct RequiredWheelArgs {
    /// Wheel weight fraction W1/W, in [0, 1).
    #[arg(long, value_name = "W")]
    pub fraction: f64,
    /// Wheel radius r, in ft (imperial) or m (SI).
    #[arg(long, value_name = "R")]
    pub radius: f64,
    /// Wheel spin rate ω1, in rad/s.
    #[arg(long, value_name = "OMEGA")]
    pub spin: f64,
}

/// The wheel's spin axis, when it is not the pitch axis.
#[derive(Debug, Clone, Args)]
pub struct AxisArgs {
    /// Spin axis as a direction EX,EY,EZ in body axes (x forward, y
    /// starboard, z down), normalised to unit length; 0,1,0 is the pitch axis.
    #[arg(
        long,
        value_name = "EX,EY,EZ",
        value_delimiter = ',',
        allow_hyphen_values = true,
        conflicts_with_all = ["tilt_to_yaw", "tilt_to_roll"]
    )]
    pub axis: Option<Vec<f64>>,
    /// Spin axis tilted from the pitch axis toward yaw (z) by this angle, in
    /// degrees: e = (sin b, cos a·cos b, sin a·cos b) with a this angle and
    /// b the tilt to roll [default: 0].
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub tilt_to_yaw: Option<f64>,
    /// Spin axis tilted from the pitch axis toward roll (x) by this angle,
    /// in degrees [default: 0].
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub tilt_to_roll: Option<f64>,
}

/// `solve`.
#[derive(Debug, Args)]
pub struct SolveArgs {
    /// The problem file (TOML; see problems/ for examples).
    pub problem: PathBuf,
    /// Folder for front.json, front.csv, front.svg and report.html [default: out/<problem file stem>].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Pareto points to report, overriding the file's front.points (2–10000).
    #[arg(long, value_name = "N")]
    pub points: Option<usize>,
    /// Worker threads, at most 4 × the available cores [default: all cores].
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// No progress bar and no table; errors and the diagnosis still print.
    #[arg(long)]
    pub quiet: bool,
}

/// `check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The problem file (TOML).
    pub problem: PathBuf,
    /// The design.
    #[command(flatten)]
    pub wheel: RequiredWheelArgs,
    /// Print JSON: { "lateral": {…}, "longitudinal": {…}, "pass": … }.
    #[arg(long)]
    pub json: bool,
    /// Folder for report.html [default: out/<problem file stem>].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// `curves`.
#[derive(Debug, Args)]
pub struct CurvesArgs {
    /// The problem file (TOML).
    pub problem: PathBuf,
    /// A wheel to compare with the box alone (all three or none).
    #[command(flatten)]
    pub wheel: WheelArgs,
    /// Drag-to-weight ratios, evenly spaced over the file's envelope.drag_to_weight (2–10000).
    #[arg(long, value_name = "N", default_value_t = 15)]
    pub points: usize,
    /// Folder for curves.csv and curves.svg [default: out/<problem file stem>].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// `modes`.
#[derive(Debug, Args)]
pub struct ModesArgs {
    /// The problem file (TOML).
    pub problem: PathBuf,
    /// Drag-to-weight ratio D/W of the flight condition (> 0).
    #[arg(long, value_name = "D")]
    pub drag_to_weight: f64,
    /// Cable length l, in ft (imperial) or m (SI) (> 0).
    #[arg(long, value_name = "L")]
    pub cable: f64,
    /// A wheel (all three or none: none means the box alone).
    #[command(flatten)]
    pub wheel: WheelArgs,
    /// With a spin axis, the roots of the coupled motion are printed
    /// instead of the two quartics'.
    #[command(flatten)]
    pub axis: AxisArgs,
}

/// `simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The problem file (TOML).
    pub problem: PathBuf,
    /// Drag-to-weight ratio D/W of the flight condition (> 0).
    #[arg(long, value_name = "D")]
    pub drag_to_weight: f64,
    /// Cable length l, in ft (imperial) or m (SI) (> 0).
    #[arg(long, value_name = "L")]
    pub cable: f64,
    /// A wheel (all three or none: none means the box alone).
    #[command(flatten)]
    pub wheel: WheelArgs,
    /// Simulated time in s, at most 86400 [default: 6 periods of the slowest oscillatory mode, at most 600 s].
    #[arg(long, value_name = "T")]
    pub duration: Option<f64>,
    /// Folder for simulate.csv and simulate.svg [default: out/<problem file stem>].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}
