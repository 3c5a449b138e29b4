//! `solve`: the Pareto front, written as front.json, front.csv and front.svg,
//! and the page report.html.

use anyhow::{Context, Result, bail};
use optimizer::{SolveSettings, Status};

use super::progress::Progress;
use super::{Outcome, emit, load, out_dir, write_outputs};
use crate::cli::SolveArgs;

pub fn run(args: SolveArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    let mut settings = SolveSettings::for_problem(&problem);
    if let Some(points) = args.points {
        if !(2..=10_000).contains(&points) {
            bail!("--points: {points} is out of range; expected an integer in [2, 10000]");
        }
        settings.points = points;
    }
    if let Some(threads) = args.threads {
        if threads == 0 {
            bail!("--threads: 0 is out of range; expected at least 1");
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build_global()
            .context("--threads: cannot start the worker threads")?;
    }
    let dir = out_dir(&args.out, &args.problem);
    let progress = Progress::new(args.quiet);
    let solution = optimizer::solve(&problem, &settings, &|done, total| {
        progress.update(done, total)
    })?;
    progress.finish();

    let files = vec![
        ("front.json", report::front::front_json(&problem, &solution)),
        ("front.csv", report::front::front_csv(&solution)),
        (
            "front.svg",
            report::plot::front_svg(&problem, &solution)?.into_bytes(),
        ),
        (
            "report.html",
            report::html::report_html(&report::html::from_solution(&problem, &solution))?
                .into_bytes(),
        ),
    ];
    let written = write_outputs(&dir, files)?;
    match &solution.status {
        Status::Optimal => {
            if !args.quiet {
                let mut text = report::table::front_table(&problem, &solution);
                for path in &written {
                    push_line!(text, "wrote {}", path.display());
                }
                emit(&text)?;
            }
            Ok(Outcome::Success)
        }
        Status::Infeasible(diagnosis) => {
            let mut text = report::front::diagnosis_message(&problem, diagnosis);
            text.push('\n');
            if !args.quiet {
                for path in &written {
                    push_line!(text, "wrote {}", path.display());
                }
            }
            emit(&text)?;
            Ok(Outcome::Negative)
        }
    }
}
