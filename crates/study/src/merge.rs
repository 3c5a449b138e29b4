//! Joining shards: every `shard-K-of-N.json` in the folders given, each
//! with its CSV, checked to be shards of one study (the same hash, the
//! same N and case count, the same header), each CSV as its run wrote it
//! (the SHA-256 its manifest records), every shard once, every case
//! once and in its own shard; the result is the header and every row
//! sorted by case, which is byte for byte the CSV of the study run whole.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use optimizer::problem::sha256_hex;

use crate::{Manifest, Shard, StudyError};

/// The joined study.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// The manifest of the whole study (a new run id is the caller's).
    pub manifest: Manifest,
    /// The CSV: the header, then every row by case.
    pub csv: Vec<u8>,
}

/// A shard's files, read.
struct ShardFiles {
    manifest: Manifest,
    json: PathBuf,
    csv: PathBuf,
    text: String,
}

/// Merges the shards found in `dirs`.
pub fn merge(dirs: &[PathBuf]) -> Result<Merged, StudyError> {
    let mut shards: Vec<ShardFiles> = Vec::new();
    for dir in dirs {
        let found = shard_manifests(dir)?;
        if found.is_empty() {
            return Err(StudyError::Incomplete(format!(
                "{} holds no shard outputs (shard-K-of-N.json)",
                dir.display()
            )));
        }
        for (shard, json) in found {
            shards.push(read_shard(shard, json)?);
        }
    }
    let first = &shards[0];
    for other in &shards[1..] {
        let (a, b) = (&first.manifest, &other.manifest);
        if a.study_sha256 != b.study_sha256 {
            return Err(StudyError::Foreign {
                path: other.json.clone(),
                why: format!(
                    "is a shard of a different study (hash {}…) than {} ({}…): the study file, \
                     its base problem or the tool version differ",
                    &b.study_sha256[..16],
                    first.json.display(),
                    &a.study_sha256[..16]
                ),
            });
        }
        if a.shard.count != b.shard.count || a.cases != b.cases {
            return Err(StudyError::Foreign {
                path: other.json.clone(),
                why: format!(
                    "splits the study into {} shards of {} cases, {} into {} of {}",
                    b.shard.count,
                    b.cases,
                    first.json.display(),
                    a.shard.count,
                    a.cases
                ),
            });
        }
    }
    let count = first.manifest.shard.count;
    let mut by_index: BTreeMap<u64, &ShardFiles> = BTreeMap::new();
    for shard in &shards {
        if let Some(earlier) = by_index.insert(shard.manifest.shard.index, shard) {
            return Err(StudyError::Incomplete(format!(
                "shard {} appears twice: {} and {}",
                shard.manifest.shard(),
                earlier.json.display(),
                shard.json.display()
            )));
        }
    }
    let missing: Vec<String> = (0..count)
        .filter(|k| !by_index.contains_key(k))
        .map(|index| Shard { index, count }.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(StudyError::Incomplete(format!(
            "{} of {count} shards missing: {}",
            missing.len(),
            listed(&missing)
        )));
    }

    for shard in by_index.values() {
        let Some(expected) = &shard.manifest.csv_sha256 else {
            continue;
        };
        let found = sha256_hex(shard.text.as_bytes());
        if !found.eq_ignore_ascii_case(expected) {
            return Err(StudyError::Foreign {
                path: shard.csv.clone(),
                why: format!(
                    "has changed since its run wrote it: its SHA-256 is {}…, {} says {}…",
                    &found[..16],
                    shard.json.display(),
                    &expected[..expected.len().min(16)]
                ),
            });
        }
    }
    let header = first.text.lines().next().unwrap_or_default();
    let mut rows: BTreeMap<u64, &str> = BTreeMap::new();
    for shard in by_index.values() {
        let mut lines = shard.text.lines();
        if lines.next() != Some(header) {
            return Err(StudyError::Foreign {
                path: shard.csv.clone(),
                why: format!("has another header than {}", first.csv.display()),
            });
        }
        let mut held = 0;
        for row in lines {
            let case = row
                .split(',')
                .next()
                .and_then(|cell| cell.parse::<u64>().ok())
                .filter(|&case| case < first.manifest.cases && shard.manifest.shard().owns(case))
                .ok_or_else(|| StudyError::Foreign {
                    path: shard.csv.clone(),
                    why: format!(
                        "row \"{}\" is not a case of shard {}",
                        row.chars().take(40).collect::<String>().escape_default(),
                        shard.manifest.shard()
                    ),
                })?;
            if rows.insert(case, row).is_some() {
                return Err(StudyError::Incomplete(format!(
                    "case {case} appears twice in {}",
                    shard.csv.display()
                )));
            }
            held += 1;
        }
        if held != shard.manifest.rows {
            return Err(StudyError::Incomplete(format!(
                "{} holds {held} rows, its manifest {} says {}",
                shard.csv.display(),
                shard.json.display(),
                shard.manifest.rows
            )));
        }
    }
    let missing: Vec<String> = (0..first.manifest.cases)
        .filter(|case| !rows.contains_key(case))
        .map(|case| case.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(StudyError::Incomplete(format!(
            "{} cases missing: {}",
            missing.len(),
            listed(&missing)
        )));
    }
    let mut csv = Vec::with_capacity(first.text.len() * count as usize);
    for line in std::iter::once(header).chain(rows.values().copied()) {
        csv.extend_from_slice(line.as_bytes());
        csv.push(b'\n');
    }
    Ok(Merged {
        manifest: Manifest {
            shard: crate::manifest::ShardRecord { index: 0, count: 1 },
            rows: first.manifest.cases,
            csv: "study.csv".to_owned(),
            csv_sha256: Some(sha256_hex(&csv)),
            ..first.manifest.clone()
        },
        csv,
    })
}

/// The first few of `items`, and how many more.
fn listed(items: &[String]) -> String {
    const SHOWN: usize = 10;
    let mut text = items[..items.len().min(SHOWN)].join(", ");
    if items.len() > SHOWN {
        text.push_str(&format!(" and {} more", items.len() - SHOWN));
    }
    text
}

/// `shard-K-of-N.json` files in `dir`, by name.
fn shard_manifests(dir: &Path) -> Result<Vec<(Shard, PathBuf)>, StudyError> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(StudyError::io(dir))? {
        let entry = entry.map_err(StudyError::io(dir))?;
        let name = entry.file_name();
        let Some(shard) = name.to_str().and_then(shard_of_name) else {
            continue;
        };
        found.push((shard, entry.path()));
    }
    found.sort();
    Ok(found)
}

/// The shard of a manifest's name `shard-K-of-N.json`.
fn shard_of_name(name: &str) -> Option<Shard> {
    let (k, n) = name
        .strip_prefix("shard-")?
        .strip_suffix(".json")?
        .split_once("-of-")?;
    Shard::parse(&format!("{k}/{n}")).ok()
}

fn read_shard(shard: Shard, json: PathBuf) -> Result<ShardFiles, StudyError> {
    let bytes = std::fs::read(&json).map_err(StudyError::io(&json))?;
    let manifest: Manifest =
        serde_json::from_slice(&bytes).map_err(|error| StudyError::Foreign {
            path: json.clone(),
            why: format!("is not a shard manifest: {error}"),
        })?;
    if manifest.shard() != shard || manifest.csv != format!("{}.csv", shard.stem()) {
        return Err(StudyError::Foreign {
            path: json,
            why: format!(
                "describes shard {} in {}, not what its name says",
                manifest.shard(),
                manifest.csv
            ),
        });
    }
    let csv = json.with_file_name(&manifest.csv);
    let text = std::fs::read_to_string(&csv).map_err(StudyError::io(&csv))?;
    Ok(ShardFiles {
        manifest,
        json,
        csv,
        text,
    })
}
