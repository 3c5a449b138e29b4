//! `check`: one design's requirements proven or refuted over the
//! envelope, its sampled worst cases and the limits it breaks.

use anyhow::Result;
use optimizer::check::check_design;

use super::{Outcome, emit, load, required_wheel};
use crate::cli::CheckArgs;

pub fn run(args: CheckArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    let wheel = required_wheel(&problem, &args.wheel)?;
    let report = check_design(&problem, &wheel);
    if args.json {
        emit(&String::from_utf8_lossy(&report::check_json(
            &problem, &wheel, &report,
        )))?;
    } else {
        emit(&report::check_text(&problem, &wheel, &report))?;
    }
    Ok(if report.pass() {
        Outcome::Success
    } else {
        Outcome::Negative
    })
}
