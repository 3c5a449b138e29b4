//! `simulate`: the lateral response to a side gust, with and without the wheel.

use anyhow::{Result, bail};
use report::simulate::{Simulation, simulate_csv, simulate_summary, simulate_svg};

use super::{Outcome, emit, flight_condition, load, optional_wheel, out_dir, write_outputs};
use crate::cli::SimulateArgs;

/// The longest `--duration`, s: a day of flight is more than any question
/// about a linearised motion needs.
const MAX_DURATION: f64 = 86_400.0;

pub fn run(args: SimulateArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    super::pitch_axis_only(&problem, "simulate")?;
    let wheel = optional_wheel(&problem, &args.wheel)?;
    let (delta, cable) = flight_condition(&problem, &args.flight)?;
    if let Some(duration) = args.duration
        && !(duration.is_finite() && duration > 0.0 && duration <= MAX_DURATION)
    {
        bail!("--duration: {duration} is out of range; expected a time in (0, {MAX_DURATION}] s");
    }
    let simulation = Simulation::new(
        &problem.system,
        wheel.as_ref(),
        delta,
        cable,
        args.duration,
        report::simulate::MAX_STEPS,
    );
    let csv = simulate_csv(&simulation);
    let svg = simulate_svg(&simulation, &problem.name, report::simulate::FIGURE_SIZE)?;
    let dir = out_dir(&args.out, &args.problem);
    // Standard output first: if it cannot be written, the run fails with
    // the earlier files untouched.
    emit(&simulate_summary(&simulation))?;
    write_outputs(
        &dir,
        vec![("simulate.csv", csv), ("simulate.svg", svg.into_bytes())],
    )?;
    Ok(Outcome::Success)
}
