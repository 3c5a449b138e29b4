//! The command line; every flag is listed in docs/formats.md.

use std::path::PathBuf;

use clap::{ArgGroup, Args, Parser, Subcommand, ValueEnum};

/// Sizes a reaction wheel inside a helicopter slung load so that the load
/// stays stable (Routh–Hurwitz, Eqs. 3–5 of Micale and Poli, "Dynamics of
/// Slung Bodies Utilizing a Rotating Wheel for Stability", J. Aircraft
/// 1973) everywhere in its flight envelope, and reports the Pareto front
/// between wheel weight and spin energy.
///
/// All quantities are in the problem file's units: imperial (ft, lbf,
/// slug, s; airspeeds in kt) or SI (m, N, kg, s; airspeeds in m/s); spin
/// rates in rad/s. A PROBLEM of `-` is read from standard input.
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
    /// Check one wheel design, given by flags or as a point of a
    /// front.json: each requirement proven or refuted over the envelope,
    /// each margin's worst case and where it occurs, every limit of the
    /// file's [wheel] section; writes report.html.
    Check(CheckArgs),
    /// Pick one design from a front (the knee, the lightest, the nearest to
    /// a wheel weight, or the lightest within an energy budget) and print
    /// its one-page summary: margins with proofs, active constraints with
    /// their multipliers, slack of the others, and dE/dW1.
    Select(SelectArgs),
    /// Shortest stable cable vs drag-to-weight ratio, with and without a
    /// wheel (Figs. 2–6 of Micale and Poli), and the shortest cable meeting
    /// each requirement of the file; prints CSV (or JSON), writes
    /// curves.csv and curves.svg.
    Curves(CurvesArgs),
    /// Roots of both quartics at one flight condition, with damping ratio,
    /// natural frequency, period and margins; with --axis or --tilt-to-*,
    /// the roots of the coupled motion of a wheel about that axis.
    Modes(ModesArgs),
    /// The lateral motion after a side gust (sway velocity U0·tan 1°, yaw
    /// rate 1°/s), integrated exactly from Eqs. (1)-(2), with the wheel and
    /// without; writes simulate.csv and simulate.svg.
    Simulate(SimulateArgs),
    /// A trade study: a base problem swept along axes (dotted keys of the
    /// problem file), each case's lightest feasible wheel; writes
    /// study.csv, study.svg and study.json (shard-K-of-N.csv and .json
    /// for a shard). `study merge` joins shards. See docs/study.md.
    Study(StudyArgs),
}

/// A wheel design given on the command line. Negative numbers parse, so
/// that they are refused with the allowed range rather than taken for
/// flags.
#[derive(Debug, Clone, Copy, Args)]
pub struct WheelArgs {
    /// Wheel weight fraction W1/W, in [0, 1) (old spelling: --fraction).
    #[arg(
        long,
        visible_alias = "fraction",
        value_name = "W",
        allow_negative_numbers = true,
        requires_all = ["radius", "spin"]
    )]
    pub wheel_fraction: Option<f64>,
    /// Wheel radius r, in ft (imperial) or m (SI).
    #[arg(
        long,
        value_name = "R",
        allow_negative_numbers = true,
        requires_all = ["wheel_fraction", "spin"]
    )]
    pub radius: Option<f64>,
    /// Wheel spin rate ω1, in rad/s.
    #[arg(
        long,
        value_name = "OMEGA",
        allow_negative_numbers = true,
        requires_all = ["wheel_fraction", "radius"]
    )]
    pub spin: Option<f64>,
}

/// A flight condition: a D/W or an airspeed, and a cable length.
#[derive(Debug, Clone, Copy, Args)]
#[command(group(ArgGroup::new("speed").required(true).args(["drag_to_weight", "airspeed"])))]
pub struct FlightArgs {
    /// Drag-to-weight ratio D/W of the flight condition (> 0).
    #[arg(long, value_name = "D", allow_negative_numbers = true)]
    pub drag_to_weight: Option<f64>,
    /// Airspeed U0 of the flight condition instead of D/W, in kt
    /// (imperial) or m/s (SI), through D = ½ρU0²·S·CD (> 0).
    #[arg(long, value_name = "U", allow_negative_numbers = true)]
    pub airspeed: Option<f64>,
    /// Cable length l, in ft (imperial) or m (SI) (> 0).
    #[arg(long, value_name = "L", allow_negative_numbers = true)]
    pub cable: f64,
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

/// How much of a long front `solve` prints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TableArg {
    /// The first and last 10 points of a front longer than 20.
    Short,
    /// Every point.
    Full,
}

/// `solve`.
#[derive(Debug, Args)]
pub struct SolveArgs {
    /// The problem file (TOML; see problems/ for examples), or `-` for
    /// standard input.
    pub problem: PathBuf,
    /// Folder for front.json, front.csv, front.svg and report.html [default: out/<problem file stem>, out/stdin for -].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Pareto points to report, overriding the file's front.points (2–10000).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub points: Option<i128>,
    /// Worker threads, at most 4 × the available cores [default: all cores].
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub threads: Option<i128>,
    /// No progress bar and no table; errors, warnings, the diagnosis and
    /// the `wrote …` lines still print.
    #[arg(long)]
    pub quiet: bool,
    /// How much of a long front the table shows.
    #[arg(long, value_enum, default_value_t = TableArg::Short)]
    pub table: TableArg,
}

/// `check`.
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("design").required(true).args(["wheel_fraction", "from"])))]
pub struct CheckArgs {
    /// The problem file (TOML), or `-` for standard input.
    pub problem: PathBuf,
    /// The design, by its three numbers.
    #[command(flatten)]
    pub wheel: WheelArgs,
    /// The design as a point of this front.json, to full precision; it
    /// must have been solved from PROBLEM.
    #[arg(long, value_name = "FRONT_JSON", requires = "point", conflicts_with_all = ["wheel_fraction", "radius", "spin"])]
    pub from: Option<PathBuf>,
    /// Which point of --from, counted from 1 in front.json's order
    /// (lightest first).
    #[arg(
        long,
        value_name = "N",
        requires = "from",
        allow_negative_numbers = true
    )]
    pub point: Option<i128>,
    /// The spin axis, for a problem with wheel.axis or stability.coupled
    /// (with --from, the point's own axis is used).
    #[command(flatten)]
    pub axis: AxisArgs,
    /// Print JSON: { "wheel": {…}, "lateral": {…}, "longitudinal": {…}, "limits": […], "pass": … }.
    #[arg(long)]
    pub json: bool,
    /// Folder for the design's report.html [default: out/<problem file stem>/check, beside, not over, solve's report].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// `select`.
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("rule").required(true).args(["knee", "lightest", "wheel_weight", "energy"])))]
pub struct SelectArgs {
    /// The problem file (TOML) the front was solved from, or `-`.
    pub problem: PathBuf,
    /// The front [default: out/<problem file stem>/front.json].
    #[arg(long, value_name = "FRONT_JSON")]
    pub from: Option<PathBuf>,
    /// The knee: the point farthest from the straight line between the
    /// front's two ends, with log W1 and log E each scaled to [0, 1].
    #[arg(long)]
    pub knee: bool,
    /// The lightest wheel.
    #[arg(long)]
    pub lightest: bool,
    /// The point nearest to this wheel weight W1, in lbf (imperial) or N
    /// (SI); nothing is interpolated.
    #[arg(long, value_name = "W1", allow_negative_numbers = true)]
    pub wheel_weight: Option<f64>,
    /// The lightest point whose spin energy is at most this, in ft·lbf
    /// (imperial) or J (SI).
    #[arg(long, value_name = "E", allow_negative_numbers = true)]
    pub energy: Option<f64>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `curves`.
#[derive(Debug, Args)]
pub struct CurvesArgs {
    /// The problem file (TOML), or `-` for standard input.
    pub problem: PathBuf,
    /// A wheel to compare with the box alone (all three or none).
    #[command(flatten)]
    pub wheel: WheelArgs,
    /// Drag-to-weight ratios, evenly spaced over the file's envelope.drag_to_weight (2–10000).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 15,
        allow_negative_numbers = true
    )]
    pub points: i128,
    /// Folder for curves.csv and curves.svg [default: out/<problem file stem>].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print JSON (every stable interval) instead of the CSV.
    #[arg(long)]
    pub json: bool,
}

/// `modes`.
#[derive(Debug, Args)]
pub struct ModesArgs {
    /// The problem file (TOML), or `-` for standard input.
    pub problem: PathBuf,
    /// The flight condition.
    #[command(flatten)]
    pub flight: FlightArgs,
    /// A wheel (all three or none: none means the box alone).
    #[command(flatten)]
    pub wheel: WheelArgs,
    /// With a spin axis, the roots of the coupled motion are printed
    /// instead of the two quartics'.
    #[command(flatten)]
    pub axis: AxisArgs,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The problem file (TOML), or `-` for standard input.
    pub problem: PathBuf,
    /// The flight condition.
    #[command(flatten)]
    pub flight: FlightArgs,
    /// A wheel (all three or none: none means the box alone).
    #[command(flatten)]
    pub wheel: WheelArgs,
    /// Simulated time in s, at most 86400 [default: 6 periods of the slowest oscillatory mode, at most 600 s].
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Folder for simulate.csv and simulate.svg [default: out/<problem file stem>].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// `study`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct StudyArgs {
    /// `study merge`.
    #[command(subcommand)]
    pub command: Option<StudyCommand>,
    /// The study file (TOML; see docs/study.md).
    #[arg(required = true)]
    pub study: Option<PathBuf>,
    /// Folder for the study's files and its progress record [default: out/<study file stem>].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Run only shard K of N (0 <= K < N): the cases i with i mod N = K
    /// [default: from SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT, else the whole study].
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Worker threads, at most 4 × the available cores [default: all cores].
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub threads: Option<i128>,
    /// No progress bar and no summary; errors and the `wrote …` lines still print.
    #[arg(long)]
    pub quiet: bool,
}

/// What `study` can do besides running one.
#[derive(Debug, Subcommand)]
pub enum StudyCommand {
    /// Join the shards (shard-K-of-N.csv and .json) found in the folders
    /// into the study's study.csv, study.svg and study.json, checking that
    /// they are shards of one study and hold every case once.
    Merge(MergeArgs),
}

/// `study merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Folders holding shard outputs.
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Folder for the merged study.csv, study.svg and study.json.
    #[arg(long, value_name = "DIR", required = true)]
    pub out: PathBuf,
    /// No summary; errors and the `wrote …` lines still print.
    #[arg(long)]
    pub quiet: bool,
}
