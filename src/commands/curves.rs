//! `curves`: the shortest stable cable against D/W, and the shortest
//! cable meeting each requirement of the file.

use anyhow::Result;
use model::{Mode, Wheel};
use optimizer::problem::Problem;
use optimizer::requirement::Requirement;
use optimizer::shown::Shown;
use report::curves::{CurveRow, requirements_of};

use super::{Outcome, emit, load, optional_wheel, out_dir, points_in_range, write_outputs};
use crate::cli::CurvesArgs;

/// The most D/W points `--points` may ask for: each costs a scan of
/// cable lengths for both modes and a CSV line; more is a typo.
pub const MAX_CURVE_POINTS: usize = 10_000;

fn curve_rows(
    problem: &Problem,
    wheel: &Wheel,
    deltas: &[f64],
    requirements: &[(Mode, Requirement)],
) -> Vec<CurveRow> {
    deltas
        .iter()
        .map(|&delta| CurveRow::compute(&problem.system, wheel, delta, requirements))
        .collect()
}

pub fn run(args: CurvesArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    super::pitch_axis_only(&problem, "curves")?;
    let wheel = optional_wheel(&problem, &args.wheel)?;
    let n = points_in_range(args.points, 2, MAX_CURVE_POINTS)?;
    let range = &problem.envelope.drag_to_weight;
    // Rounded to 12 significant digits so that the CSV says 0.035, not
    // 0.034999999999999996; through text, which has no scale factor to
    // overflow at tiny or huge numbers.
    let round = |x: f64| {
        format!("{x:.11e}")
            .parse::<f64>()
            .expect("a formatted number reads back")
    };
    let deltas: Vec<f64> = (0..n)
        .map(|i| {
            if i + 1 == n {
                range.hi
            } else {
                round(range.lo + (range.hi - range.lo) * i as f64 / (n - 1) as f64)
            }
        })
        .collect();
    let requirements = requirements_of(&problem);
    // The box alone is drawn for comparison; its requirement columns are
    // not needed when a wheel is given.
    let bare_requirements = if wheel.is_some() {
        &[][..]
    } else {
        &requirements[..]
    };
    let bare = curve_rows(&problem, &Wheel::none(), &deltas, bare_requirements);
    let with_wheel = wheel.map(|w| curve_rows(&problem, &w, &deltas, &requirements));
    let label = wheel.map(|w| {
        format!(
            "wheel W1/W {}, r {} {}, {} rad/s",
            Shown(w.fraction),
            Shown(w.radius),
            problem.system.units.length(),
            Shown(w.spin)
        )
    });
    let shown = with_wheel.as_ref().unwrap_or(&bare);
    let csv = report::curves::curves_csv(&requirements, shown);
    let svg = report::curves::curves_svg(&problem, &bare, with_wheel.as_deref(), label.as_deref())?;
    // Standard output first: if it cannot be written, the run fails with
    // the earlier files untouched.
    if args.json {
        emit(&String::from_utf8_lossy(&report::curves::curves_json(
            &problem,
            wheel.as_ref(),
            &requirements,
            shown,
        )))?;
    } else {
        emit(&String::from_utf8_lossy(&csv))?;
    }
    let dir = out_dir(&args.out, &args.problem);
    write_outputs(
        &dir,
        vec![("curves.csv", csv), ("curves.svg", svg.into_bytes())],
    )?;
    Ok(Outcome::Success)
}
