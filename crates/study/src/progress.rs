//! The record of a run's finished cases, so that a killed study resumes
//! where it stopped and still ends with the same `study.csv`.
//!
//! The record is one append-only file per study and shard in the output
//! folder, `study-<hash>.progress` or `shard-K-of-N-<hash>.progress`
//! (`<hash>`: the first 16 hex digits of the study's hash, so that
//! records of different studies never meet). Its first line names the
//! study's whole hash and the shard; every further line is one finished
//! case, `<checksum> <row>`: the row exactly as it goes into the CSV, and
//! the 64-bit FNV-1a of the row in 16 hex digits. A run takes an
//! exclusive lock on the file (a second run of the same shard into the
//! same folder is refused), keeps every line that is whole, matches its
//! checksum and names a case of the shard not seen before, cuts the file
//! after the last such line (a crash can leave half a line), and appends
//! the cases it finishes. The CSV is then the header and every row sorted
//! by case, the same bytes whatever order the cases finished in and
//! however often the run was interrupted.
//!
//! Lines reach the operating system as soon as no other row is waiting,
//! so that a killed process loses at most the cases in flight, and are
//! synced to the disk at least every second, so that a machine that goes
//! down loses at most the last second.
//!
//! Test hook: the environment variable [`FAULT_HOOK`] set to
//! `kill-after-cases:N` kills the process with SIGKILL once N rows have
//! been appended by it.

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::hash::checksum;
use crate::{Shard, Study, StudyError};

/// The environment variable of the test hook.
pub const FAULT_HOOK: &str = "SLUNGWHEEL_STUDY_FAULT";

/// The longest rows wait in memory before they are synced to the disk.
const SYNC_EVERY: Duration = Duration::from_secs(1);

/// The progress record of one shard, locked and open for appending.
#[derive(Debug)]
pub struct Progress {
    path: PathBuf,
    writer: BufWriter<File>,
    synced: Instant,
    appended: u64,
    kill_after: Option<u64>,
}

/// The name of the record of `study`'s `shard`.
pub fn file_name(study: &Study, shard: Shard) -> String {
    format!("{}-{}.progress", shard.stem(), &study.hash[..16])
}

fn header(study: &Study, shard: Shard) -> String {
    format!("slungwheel study progress {} shard {shard}\n", study.hash)
}

impl Progress {
    /// Opens (creating if need be) the record of `study`'s `shard` in
    /// `dir`, and returns it with the rows it already holds, by case.
    pub fn open(
        dir: &Path,
        study: &Study,
        shard: Shard,
    ) -> Result<(Progress, BTreeMap<u64, String>), StudyError> {
        let path = dir.join(file_name(study, shard));
        let mut file = OpenOptions::new()
            .read(true)
            .append(true)
            .create(true)
            .open(&path)
            .map_err(StudyError::io(&path))?;
        match rustix::fs::flock(&file, rustix::fs::FlockOperation::NonBlockingLockExclusive) {
            Ok(()) => {}
            Err(rustix::io::Errno::WOULDBLOCK) => {
                return Err(StudyError::Foreign {
                    path,
                    why: format!(
                        "another `slungwheel study` is running shard {shard} of this study into \
                         this folder"
                    ),
                });
            }
            Err(error) => return Err(StudyError::io(&path)(error.into())),
        }
        let mut bytes = Vec::new();
        file.read_to_end(&mut bytes)
            .map_err(StudyError::io(&path))?;
        let header = header(study, shard);
        let (rows, keep) = if bytes.starts_with(header.as_bytes()) {
            read_rows(&bytes, header.len(), study.cases.count(), shard)
        } else if header.as_bytes().starts_with(&bytes) {
            // New, or killed while the header was being written.
            file.set_len(0).map_err(StudyError::io(&path))?;
            file.write_all(header.as_bytes())
                .map_err(StudyError::io(&path))?;
            (BTreeMap::new(), header.len())
        } else {
            return Err(StudyError::Foreign {
                path,
                why: "is not the progress record of this study and shard; move it away".to_owned(),
            });
        };
        file.set_len(keep as u64).map_err(StudyError::io(&path))?;
        file.seek(SeekFrom::End(0)).map_err(StudyError::io(&path))?;
        file.sync_data().map_err(StudyError::io(&path))?;
        Ok((
            Progress {
                path,
                writer: BufWriter::new(file),
                synced: Instant::now(),
                appended: 0,
                kill_after: kill_after()?,
            },
            rows,
        ))
    }

    /// The record's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Appends a finished case's row (without its line end); `more` says
    /// whether another row is already waiting, and when none is the rows
    /// go to the operating system at once.
    pub fn append(&mut self, row: &str, more: bool) -> Result<(), StudyError> {
        let line = format!("{:016x} {row}\n", checksum(row.as_bytes()));
        self.writer
            .write_all(line.as_bytes())
            .map_err(StudyError::io(&self.path))?;
        self.appended += 1;
        if !more || self.kill_after == Some(self.appended) {
            self.writer.flush().map_err(StudyError::io(&self.path))?;
        }
        if self.kill_after == Some(self.appended) {
            let _ = rustix::process::kill_process(
                rustix::process::getpid(),
                rustix::process::Signal::KILL,
            );
        }
        if self.synced.elapsed() >= SYNC_EVERY {
            self.sync()?;
        }
        Ok(())
    }

    /// Writes out and syncs everything appended.
    pub fn sync(&mut self) -> Result<(), StudyError> {
        self.writer.flush().map_err(StudyError::io(&self.path))?;
        self.writer
            .get_ref()
            .sync_data()
            .map_err(StudyError::io(&self.path))?;
        self.synced = Instant::now();
        Ok(())
    }
}

/// The rows of the record after its header, and where the last good one
/// ends.
fn read_rows(
    bytes: &[u8],
    start: usize,
    cases: u64,
    shard: Shard,
) -> (BTreeMap<u64, String>, usize) {
    let mut rows = BTreeMap::new();
    let mut end = start;
    for line in bytes[start..].split_inclusive(|&b| b == b'\n') {
        let Some(row) = whole_row(line, cases, shard) else {
            break;
        };
        if rows.insert(row.0, row.1).is_some() {
            break;
        }
        end += line.len();
    }
    (rows, end)
}

/// `(case, row)` of a line that is whole, matches its checksum and names
/// a case of `shard`.
fn whole_row(line: &[u8], cases: u64, shard: Shard) -> Option<(u64, String)> {
    let line = std::str::from_utf8(line.strip_suffix(b"\n")?).ok()?;
    let (sum, row) = line.split_once(' ')?;
    if sum.len() != 16 || u64::from_str_radix(sum, 16).ok()? != checksum(row.as_bytes()) {
        return None;
    }
    let case: u64 = row.split(',').next()?.parse().ok()?;
    (case < cases && shard.owns(case)).then(|| (case, row.to_owned()))
}

fn kill_after() -> Result<Option<u64>, StudyError> {
    let Some(value) = std::env::var_os(FAULT_HOOK) else {
        return Ok(None);
    };
    let value = value.to_string_lossy();
    value
        .strip_prefix("kill-after-cases:")
        .and_then(|n| n.parse::<u64>().ok())
        .filter(|&n| n >= 1)
        .map(Some)
        .ok_or_else(|| {
            StudyError::field(
                FAULT_HOOK,
                format!("expected kill-after-cases:N with N >= 1, found {value:?}"),
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(row: &str) -> String {
        format!("{:016x} {row}\n", checksum(row.as_bytes()))
    }

    #[test]
    fn torn_corrupt_and_foreign_lines_end_what_is_kept() {
        let shard = Shard { index: 1, count: 2 };
        let good = line("1,a") + &line("3,b");
        for (tail, kept) in [
            (String::new(), 2),
            (line("5,c"), 3),
            (line("5,c")[..8].to_owned(), 2),
            (line("5,c").trim_end().to_owned(), 2),
            (line("5,c").replace("5,c", "5,d"), 2),
            (line("4,c"), 2),
            (line("9,c"), 2),
            (line("1,a"), 2),
        ] {
            let bytes = format!("{good}{tail}");
            let (rows, end) = read_rows(bytes.as_bytes(), 0, 8, shard);
            assert_eq!(rows.len(), kept, "{tail:?}");
            let whole: usize = rows.values().map(|row| line(row).len()).sum();
            assert_eq!(end, whole, "{tail:?}");
        }
    }
}
