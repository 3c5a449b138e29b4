//! `curves`: the shortest stable cable against D/W.

use anyhow::{Result, bail};
use model::Wheel;
use optimizer::problem::Problem;
use report::curves::CurveRow;

use super::{Outcome, emit, load, optional_wheel, out_dir, write_outputs};
use crate::cli::CurvesArgs;

fn curve_rows(problem: &Problem, wheel: &Wheel, deltas: &[f64]) -> Vec<CurveRow> {
    deltas
        .iter()
        .map(|&delta| CurveRow::compute(&problem.system, wheel, delta))
        .collect()
}

pub fn run(args: CurvesArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    let wheel = optional_wheel(&problem, &args.wheel)?;
    if args.points < 2 {
        bail!(
            "--points: {} is out of range; expected at least 2",
            args.points
        );
    }
    let range = &problem.envelope.drag_to_weight;
    let n = args.points;
    // Rounded to 12 significant digits so that the CSV says 0.035, not
    // 0.034999999999999996.
    let round = |x: f64| {
        let scale = 10f64.powi(11 - x.abs().log10().floor() as i32);
        (x * scale).round() / scale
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
            w.fraction,
            w.radius,
            problem.system.units.length(),
            w.spin
        )
    });
    let shown = with_wheel.as_ref().unwrap_or(&bare);
    let csv = report::curves::curves_csv(shown);
    let svg = report::curves::curves_svg(&problem, &bare, with_wheel.as_deref(), label.as_deref())?;
    emit(&String::from_utf8_lossy(&csv))?;
    let dir = out_dir(&args.out, &args.problem);
    for path in write_outputs(
        &dir,
        vec![("curves.csv", csv), ("curves.svg", svg.into_bytes())],
    )? {
        eprintln!("wrote {}", path.display());
    }
    Ok(Outcome::Success)
}
