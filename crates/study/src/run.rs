//! Running a shard's unfinished cases: rayon across cases, each case's
//! row appended to the progress record by one writer as soon as it is
//! done.

use std::collections::BTreeMap;
use std::sync::mpsc;

use rayon::prelude::*;

use crate::progress::Progress;
use crate::solve::{Outcome, solve_case};
use crate::{Shard, Study, StudyError};

/// Runs every case of `shard` that `done` does not hold, appending each
/// row (`render` of the case and its outcome, one CSV line without its
/// end) to `record`, and returns every row of the shard by case.
/// `progress(finished, total)` is told how far the shard has got.
pub fn run_shard(
    study: &Study,
    shard: Shard,
    mut done: BTreeMap<u64, String>,
    record: &mut Progress,
    render: &(dyn Fn(u64, &Outcome) -> String + Sync),
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<BTreeMap<u64, String>, StudyError> {
    let total = shard.len(study.cases.count());
    let todo: Vec<u64> = shard
        .cases(study.cases.count())
        .filter(|case| !done.contains_key(case))
        .collect();
    let already = done.len() as u64;
    progress(already, total);
    if todo.is_empty() {
        return Ok(done);
    }
    // Bounded, so that a slow disk holds the workers back instead of
    // filling the memory.
    let (sender, receiver) = mpsc::sync_channel::<(u64, String)>(4096);
    let rows = std::thread::scope(|scope| {
        let writer = scope.spawn(move || -> Result<BTreeMap<u64, String>, StudyError> {
            let mut rows = BTreeMap::new();
            let mut waiting = receiver.recv().ok();
            while let Some((case, row)) = waiting {
                let next = receiver.try_recv().ok();
                record.append(&row, next.is_some())?;
                rows.insert(case, row);
                progress(already + rows.len() as u64, total);
                waiting = next.or_else(|| receiver.recv().ok());
            }
            record.sync()?;
            Ok(rows)
        });
        let computed =
            todo.par_iter()
                .try_for_each_with(sender, |sender, &case| -> Result<(), StudyError> {
                    let problem = study.problem(case)?;
                    let outcome = solve_case(&problem, &study.weights)?;
                    // A closed channel means the writer failed; its error is
                    // the one reported.
                    sender
                        .send((case, render(case, &outcome)))
                        .map_err(|_| StudyError::Incomplete("the progress writer stopped".into()))
                });
        let rows = writer.join().expect("the writer does not panic")?;
        computed.map(|()| rows)
    })?;
    done.extend(rows);
    Ok(done)
}
