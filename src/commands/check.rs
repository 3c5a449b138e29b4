//! `check`: one design's requirements proven or refuted over the
//! envelope, its sampled worst cases and the limits it breaks, and its
//! report.html. The design comes from the flags or, to full precision,
//! from a point of a front.json.

use anyhow::Result;
use optimizer::check::check_design;

use super::front_file::{point_index, read_front};
use super::{Outcome, emit, load, optional_wheel, out_dir, write_outputs};
use crate::cli::CheckArgs;

pub fn run(args: CheckArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    super::pitch_axis_only(&problem, "check")?;
    let wheel = match (&args.from, args.point) {
        (Some(front), Some(point)) => {
            let front = read_front(front, &problem)?;
            front.points[point_index(point, front.points.len())?].wheel
        }
        _ => optional_wheel(&problem, &args.wheel)?
            .expect("clap requires the three wheel flags or --from"),
    };
    let report = check_design(&problem, &wheel);
    let page = report::html::report_html(&report::html::from_check(&problem, &wheel, &report))?;
    let text = if args.json {
        String::from_utf8_lossy(&report::check_json(&problem, &wheel, &report)).into_owned()
    } else {
        report::check_text(&problem, &wheel, &report)
    };
    // Standard output first: if it cannot be written, the run fails with
    // the earlier files untouched.
    emit(&text)?;
    let dir = out_dir(&args.out, &args.problem);
    write_outputs(&dir, vec![("report.html", page.into_bytes())])?;
    Ok(if report.pass() {
        Outcome::Success
    } else {
        Outcome::Negative
    })
}
