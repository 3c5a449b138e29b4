//! `modes`: the roots of both quartics at one flight condition, or with a
//! spin axis, the roots of the coupled motion (rendered by
//! `report::modes`).

use anyhow::Result;
use report::modes::{ModesInput, modes_json, modes_text};

use super::{Outcome, emit, flight_condition, load, optional_wheel_about, spin_axis};
use crate::cli::ModesArgs;

pub fn run(args: ModesArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    let axis = spin_axis(&args.axis)?;
    let wheel = optional_wheel_about(&problem, &args.wheel, &axis.unwrap_or_default())?;
    let (drag_to_weight, cable_length) = flight_condition(&problem, &args.flight)?;
    let input = ModesInput {
        problem: &problem,
        wheel: wheel.as_ref(),
        axis: axis.as_ref(),
        drag_to_weight,
        cable_length,
    };
    emit(&if args.json {
        String::from_utf8_lossy(&modes_json(&input)?).into_owned()
    } else {
        modes_text(&input)?
    })?;
    Ok(Outcome::Success)
}
