//! `solve`: the Pareto front, written as front.json, front.csv and front.svg,
//! and the page report.html; with `[drive]`, the front of installed weight
//! against spin-up time (front.json, front.csv and front.svg).

use std::path::Path;

use anyhow::{Context, Result, bail};
use optimizer::drive::{DriveSettings, DriveSpec, DriveStatus};
use optimizer::problem::{MAX_FRONT_POINTS, MIN_FRONT_POINTS, Problem};
use optimizer::{SolveSettings, Status};
use report::RunId;

use super::progress::Progress;
use super::{Outcome, count_in_range, emit, load, out_dir, points_in_range, say, write_outputs};
use crate::cli::{SolveArgs, TableArg};

/// Worker threads allowed per available core: more only adds start-up
/// time and contention (2000 threads took 20 s to start).
pub const THREADS_PER_CORE: usize = 4;

/// The most worker threads `--threads` may ask for on this machine.
pub fn max_threads() -> usize {
    THREADS_PER_CORE * std::thread::available_parallelism().map_or(1, usize::from)
}

/// Starts `--threads` worker threads, if given, checked against
/// [`max_threads`].
pub(crate) fn start_threads(threads: Option<i128>) -> Result<()> {
    let Some(threads) = threads else {
        return Ok(());
    };
    let most = max_threads();
    let Ok(threads) = count_in_range("--threads", threads, 1, most) else {
        let cores = most / THREADS_PER_CORE;
        bail!(
            "--threads: {threads} is out of range; expected an integer in [1, {most}] \
             ({THREADS_PER_CORE} × the {cores} available {})",
            if cores == 1 { "core" } else { "cores" }
        );
    };
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build_global()
        .context("--threads: cannot start the worker threads")
}

pub fn run(args: SolveArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    let mut settings = SolveSettings::for_problem(&problem);
    if let Some(points) = args.points {
        settings.points = points_in_range(points, MIN_FRONT_POINTS, MAX_FRONT_POINTS)?;
    }
    start_threads(args.threads)?;
    let dir = out_dir(&args.out, &args.problem);
    if let Some(spec) = &problem.drive {
        return drive(&problem, spec, settings.points, &dir, args.quiet);
    }
    let progress = Progress::new(args.quiet);
    let solution = optimizer::solve(&problem, &settings, &|done, total| {
        progress.update(done, total)
    })?;
    progress.finish();

    let run = RunId::new();
    let files = vec![
        (
            "front.json",
            report::front::front_json_of_run(&problem, &solution, &run),
        ),
        (
            "front.csv",
            report::front::front_csv_of_run(&problem, &solution, &run),
        ),
        (
            "front.svg",
            report::plot::front_svg_of_run(&problem, &solution, &run)?.into_bytes(),
        ),
        (
            "report.html",
            report::html::report_html(&report::html::from_solution(&problem, &solution))?
                .into_bytes(),
        ),
    ];
    // Standard output first: if it cannot be written, the run fails with
    // the earlier files untouched.
    let outcome = match &solution.status {
        Status::Optimal => {
            let unmet = report::unmet_requirements(&problem, &solution);
            if !args.quiet {
                let length = match args.table {
                    TableArg::Short => report::table::TableLength::Short,
                    TableArg::Full => report::table::TableLength::Full,
                };
                emit(&report::table::front_table(&problem, &solution, length))?;
            } else {
                for line in &unmet {
                    say(&format!("warning: {line}"));
                }
            }
            // A point that misses a requirement is not a certified design.
            if unmet.is_empty() {
                Outcome::Success
            } else {
                Outcome::Negative
            }
        }
        Status::Infeasible(diagnosis) => {
            emit(&(report::front::diagnosis_message(&problem, diagnosis) + "\n"))?;
            Outcome::Negative
        }
    };
    write_outputs(&dir, files)?;
    Ok(outcome)
}

/// The drive front: written and exit 0 when found, written and exit 1
/// when infeasible, an error (nothing written) when it did not converge.
fn drive(
    problem: &Problem,
    spec: &DriveSpec,
    points: usize,
    dir: &Path,
    quiet: bool,
) -> Result<Outcome> {
    let settings = DriveSettings {
        points,
        ..DriveSettings::for_problem(problem)
    };
    let solution = optimizer::drive::solve(problem, spec, &settings)?;
    if let DriveStatus::Stalled(stage, stall) = solution.status {
        bail!("{}", report::drive::stall_message(stage, stall));
    }
    let run = RunId::new();
    let files = vec![
        (
            "front.json",
            report::drive::drive_json(problem, &solution, &run),
        ),
        (
            "front.csv",
            report::drive::drive_csv(problem, &solution, &run),
        ),
        (
            "front.svg",
            report::drive::drive_svg(problem, &solution, &run)?.into_bytes(),
        ),
    ];
    // Standard output first, as for the rim front.
    let optimal = solution.status == DriveStatus::Optimal;
    if !quiet || !optimal {
        emit(&report::drive::drive_table(problem, &solution))?;
    }
    write_outputs(dir, files)?;
    Ok(if optimal {
        Outcome::Success
    } else {
        Outcome::Negative
    })
}
