//! `check`: one design's requirements proven or refuted over the
//! envelope, its sampled worst cases and the limits it breaks, and its
//! report.html. The design comes from the flags or, to full precision,
//! from a point of a front.json.

use anyhow::{Result, bail};
use model::SpinAxis;
use optimizer::check::{check_coupled_design, check_design};
use optimizer::problem::{AxisBounds, Problem};

use super::front_file::{point_index, read_front};
use super::{Outcome, emit, load, optional_wheel, out_dir, spin_axis, write_outputs};
use crate::cli::CheckArgs;

pub fn run(args: CheckArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    let flagged = spin_axis(&args.axis)?;
    let (wheel, recorded) = match (&args.from, args.point) {
        (Some(front), Some(point)) => {
            let front = read_front(front, &problem)?;
            let design = &front.points[point_index(point, front.points.len())?];
            (design.wheel, design.axis)
        }
        _ => (
            optional_wheel(&problem, &args.wheel)?
                .expect("clap requires the three wheel flags or --from"),
            None,
        ),
    };
    let coupled = !problem.wheel.axis.is_pitch() || problem.stability.coupled.is_some();
    let report = if coupled {
        let axis = match (recorded, flagged) {
            (Some(_), Some(_)) => {
                bail!("--axis, --tilt-to-yaw, --tilt-to-roll: the point of --from has its own axis")
            }
            (Some(e), None) => {
                SpinAxis::vector(e).map_err(|e| anyhow::anyhow!("--from: the point's axis: {e}"))?
            }
            (None, flagged) => problem_axis(&problem, flagged)?,
        };
        check_coupled_design(&problem, &wheel, &axis)
    } else {
        if flagged.is_some() {
            bail!(
                "--axis, --tilt-to-yaw, --tilt-to-roll: only for a problem with wheel.axis off \
                 the pitch axis or stability.coupled; `modes --axis` gives any wheel's coupled \
                 roots"
            );
        }
        check_design(&problem, &wheel)
    };
    let page = report::html::report_html(&report::html::from_check(&problem, &wheel, &report))?;
    let text = if args.json {
        String::from_utf8_lossy(&report::check_json(&problem, &wheel, &report)).into_owned()
    } else {
        report::check_text(&problem, &wheel, &report)
    };
    // Standard output first: if it cannot be written, the run fails with
    // the earlier files untouched.
    emit(&text)?;
    // Its own folder by default: solve's report.html of the same problem
    // is a result too, and one design's report must not replace it.
    let dir = match &args.out {
        Some(dir) => dir.clone(),
        None => out_dir(&None, &args.problem).join("check"),
    };
    write_outputs(&dir, vec![("report.html", page.into_bytes())])?;
    Ok(if report.pass() {
        Outcome::Success
    } else {
        Outcome::Negative
    })
}

/// The axis a design of a coupled problem is checked about: the flags',
/// else the file's fixed axis; tilt ranges leave it to the flags.
fn problem_axis(problem: &Problem, flagged: Option<SpinAxis>) -> Result<SpinAxis> {
    match (flagged, problem.wheel.axis) {
        (Some(axis), _) => Ok(axis),
        (None, AxisBounds::Pitch) => Ok(SpinAxis::Pitch),
        (None, AxisBounds::Fixed(axis)) => Ok(axis),
        (None, AxisBounds::Tilt { .. }) => bail!(
            "wheel.axis gives tilt ranges: say which axis to check with --tilt-to-yaw and \
             --tilt-to-roll (degrees) or --axis EX,EY,EZ, or give the design as --from FRONT_JSON \
             --point N"
        ),
    }
}
