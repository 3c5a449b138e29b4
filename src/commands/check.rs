//! `check`: one design's requirements proven or refuted over the
//! envelope, its sampled worst cases and the limits it breaks, and its
//! report.html.

use anyhow::Result;
use optimizer::check::check_design;

use super::{Outcome, emit, load, out_dir, required_wheel, write_outputs};
use crate::cli::CheckArgs;

pub fn run(args: CheckArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    let wheel = required_wheel(&problem, &args.wheel)?;
    let report = check_design(&problem, &wheel);
    let page = report::html::report_html(&report::html::from_check(&problem, &wheel, &report))?;
    let dir = out_dir(&args.out, &args.problem);
    for path in write_outputs(&dir, vec![("report.html", page.into_bytes())])? {
        eprintln!("wrote {}", path.display());
    }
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
