//! `curves`: the shortest stable cable against D/W.

use anyhow::Result;
use model::Wheel;
use optimizer::problem::Problem;
use optimizer::shown::Shown;
use report::curves::CurveRow;

use super::{Outcome, emit, load, optional_wheel, out_dir, points_in_range, say, write_outputs};
use crate::cli::CurvesArgs;

/// The most D/W points `--points` may ask for: each costs a scan of
/// cable lengths for both modes and a CSV line; more is a typo.
pub const MAX_CURVE_POINTS: usize = 10_000;

fn curve_rows(problem: &Problem, wheel: &Wheel, deltas: &[f64]) -> Vec<CurveRow> {
    deltas
        .iter()
        .map(|&delta| CurveRow::compute(&problem.system, wheel, delta))
        .collect()
}

pub fn run(args: CurvesArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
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
    let bare = curve_rows(&problem, &Wheel::none(), &deltas);
    let with_wheel = wheel.map(|w| curve_rows(&problem, &w, &deltas));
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
    let csv = report::curves::curves_csv(shown);
    let svg = report::curves::curves_svg(&problem, &bare, with_wheel.as_deref(), label.as_deref())?;
    // Standard output first: if it cannot be written, the run fails with
    // the earlier files untouched.
    emit(&String::from_utf8_lossy(&csv))?;
    let dir = out_dir(&args.out, &args.problem);
    for path in write_outputs(
        &dir,
        vec![("curves.csv", csv), ("curves.svg", svg.into_bytes())],
    )? {
        say(&format!("wrote {}", path.display()));
    }
    Ok(Outcome::Success)
}
