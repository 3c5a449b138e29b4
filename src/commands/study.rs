//! `study`: a trade study, or one shard of it, resumable; `study merge`:
//! its shards joined.

use std::path::Path;

use anyhow::{Context, Result};
use report::RunId;
use study::progress::Progress as Record;
use study::run::run_shard;
use study::{Manifest, Shard, Study};

use super::progress::Progress;
use super::solve::start_threads;
use super::{Outcome, out_dir, say, write_outputs};
use crate::cli::{MergeArgs, StudyArgs, StudyCommand};

pub fn run(args: StudyArgs) -> Result<Outcome> {
    if let Some(StudyCommand::Merge(merge)) = args.command {
        return run_merge(merge);
    }
    let path = args.study.expect("clap requires the study file");
    let shard = match &args.shard {
        Some(text) => Shard::parse(text)?,
        None => Shard::from_slurm(|name| std::env::var(name).ok())?.unwrap_or(Shard::WHOLE),
    };
    start_threads(args.threads)?;
    let invalid = || format!("{} is not a valid study", path.display());
    let study = Study::from_file(&path).with_context(invalid)?;
    study.validate_cases(shard).with_context(invalid)?;
    // Refused before anything is written; a case whose axis an axis of the
    // study moves off the pitch axis is refused by the solver instead.
    if let Some(case) = shard.cases(study.cases.count()).next() {
        super::pitch_axis_only(&study.problem(case).with_context(invalid)?, "study")?;
    }
    let dir = out_dir(&args.out, &path);
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let (mut record, done) = Record::open(&dir, &study, shard)?;

    let total = shard.len(study.cases.count());
    if !args.quiet {
        let part = if shard.is_whole() {
            String::new()
        } else {
            format!(", shard {shard}: {total} of them")
        };
        say(&format!(
            "{}: {} cases{part}; {} already finished (in {})",
            path.display(),
            study.cases.count(),
            done.len(),
            record.path().display()
        ));
    }
    let bar = Progress::cases(args.quiet);
    let weights = study.weights.len();
    let render = |case: u64, outcome: &study::Outcome| {
        report::study::study_csv_row(case, &study.cells(case), outcome, weights, study.units())
    };
    let rows = run_shard(&study, shard, done, &mut record, &render, &|done, total| {
        bar.update(done as usize, total as usize)
    })?;
    bar.finish();

    let header = report::study::study_csv_header(&study.columns(), &study.weights);
    let csv = report::study::study_csv(&header, rows.values().map(String::as_str));
    let run = RunId::new();
    let manifest = Manifest::new(&study, shard, run.as_str(), &csv);
    let stem = shard.stem();
    let mut files = vec![
        (format!("{stem}.csv"), csv),
        (format!("{stem}.json"), manifest.to_json()),
    ];
    if shard.is_whole() {
        let svg = report::study::study_svg_of_run(&title(&path), &files[0].1, study.units(), &run)?;
        files.push(("study.svg".to_owned(), svg.into_bytes()));
    }
    commit(&dir, files)
}

/// The plot's title: the study file's name.
fn title(study: &Path) -> String {
    format!(
        "study {}",
        study.file_name().map_or_else(
            || study.display().to_string(),
            |name| name.to_string_lossy().into_owned()
        )
    )
}

/// Commits the files into `dir` together; `write_outputs` says what it
/// wrote.
fn commit(dir: &Path, files: Vec<(String, Vec<u8>)>) -> Result<Outcome> {
    let (names, contents): (Vec<String>, Vec<Vec<u8>>) = files.into_iter().unzip();
    write_outputs(
        dir,
        names.iter().map(String::as_str).zip(contents).collect(),
    )?;
    Ok(Outcome::Success)
}

fn run_merge(args: MergeArgs) -> Result<Outcome> {
    let merged = study::merge::merge(&args.dirs)?;
    let run = RunId::new();
    let manifest = Manifest {
        run_id: run.as_str().to_owned(),
        ..merged.manifest
    };
    let svg = report::study::study_svg_of_run(
        &title(Path::new(&manifest.study)),
        &merged.csv,
        manifest.units,
        &run,
    )?;
    if !args.quiet {
        say(&format!(
            "merged {} cases of study {}",
            manifest.cases, manifest.study
        ));
    }
    commit(
        &args.out,
        vec![
            ("study.csv".to_owned(), merged.csv),
            ("study.json".to_owned(), manifest.to_json()),
            ("study.svg".to_owned(), svg.into_bytes()),
        ],
    )
}
