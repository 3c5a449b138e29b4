//! `study.json` / `shard-K-of-N.json`: what a run's CSV holds, so that a
//! merge can check that its shards belong together.

use model::Units;
use optimizer::problem::sha256_hex;
use serde::{Deserialize, Serialize};

use crate::{Shard, Study};

/// The manifest of a run's CSV.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The run's identity, as in its SVG.
    pub run_id: String,
    /// The version of slungwheel that wrote it.
    pub tool_version: String,
    /// The study file, as given on the command line.
    pub study: String,
    /// The base problem file, as found from the study file.
    pub base: String,
    /// SHA-256 of the tool version, the study file and the base problem:
    /// equal hashes mean the same cases with the same results.
    pub study_sha256: String,
    /// Which shard the CSV holds.
    pub shard: ShardRecord,
    /// Cases in the whole study.
    pub cases: u64,
    /// The unit system of every number in the CSV: the base problem's.
    pub units: Units,
    /// Rows in the CSV: the shard's cases.
    pub rows: u64,
    /// The CSV's file name, beside the manifest.
    pub csv: String,
    /// SHA-256 of the CSV's bytes as the run wrote them, so that a merge
    /// can tell a CSV edited since; absent from manifests written before
    /// it was recorded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub csv_sha256: Option<String>,
}

/// A shard as the manifest writes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardRecord {
    /// `K`, from 0.
    pub index: u64,
    /// `N`.
    pub count: u64,
}

impl Manifest {
    /// The manifest of `study`'s `shard`, written by the run `run_id`,
    /// for the CSV `csv`.
    pub fn new(study: &Study, shard: Shard, run_id: &str, csv: &[u8]) -> Manifest {
        Manifest {
            run_id: run_id.to_owned(),
            tool_version: env!("CARGO_PKG_VERSION").to_owned(),
            study: study.path.display().to_string(),
            base: study.base_path.display().to_string(),
            study_sha256: study.hash.clone(),
            shard: ShardRecord {
                index: shard.index,
                count: shard.count,
            },
            cases: study.cases.count(),
            units: study.units(),
            rows: shard.len(study.cases.count()),
            csv: format!("{}.csv", shard.stem()),
            csv_sha256: Some(sha256_hex(csv)),
        }
    }

    /// The manifest as JSON, with a final line end.
    pub fn to_json(&self) -> Vec<u8> {
        let mut json =
            serde_json::to_vec_pretty(self).expect("plain fields always serialise to JSON");
        json.push(b'\n');
        json
    }

    /// The shard it describes.
    pub fn shard(&self) -> Shard {
        Shard {
            index: self.shard.index,
            count: self.shard.count,
        }
    }
}
