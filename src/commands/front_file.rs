//! Designs read back from a `front.json`, to full precision, after making
//! sure that it was solved from the problem at hand.

use std::path::Path;

use anyhow::{Context, Result, bail};
use model::Wheel;
use optimizer::Active;
use optimizer::problem::Problem;
use optimizer::sensitivity::constraint_named;
use serde_json::Value;

use super::say;

/// The largest `front.json` read: 10 000 points of a few kilobytes each
/// fit with room to spare.
const MAX_FRONT_BYTES: u64 = 256 << 20;

/// One point of a front as `front.json` records it.
#[derive(Debug, Clone)]
pub struct FrontDesign {
    /// The wheel, every number as written (JSON numbers read back exactly).
    pub wheel: Wheel,
    /// `W1`.
    pub wheel_weight: f64,
    /// `E`.
    pub spin_energy: f64,
    /// The constraints active at it.
    pub active: Vec<Active>,
    /// Its spin axis, when the front records one (`axis`).
    pub axis: Option<[f64; 3]>,
}

/// A front read from `front.json`.
pub struct Front {
    /// Its points, in the file's order (lightest first).
    pub points: Vec<FrontDesign>,
}

/// Reads `path` and checks that it was solved from `problem`: the same
/// file (`problem_sha256`), or a file that parses to the same problem
/// (`input`, e.g. after a comment was edited), which a note reports.
pub fn read_front(path: &Path, problem: &Problem) -> Result<Front> {
    let shown = path.display();
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(
        &mut std::io::Read::take(
            std::fs::File::open(path).with_context(|| format!("--from: cannot read {shown}"))?,
            MAX_FRONT_BYTES + 1,
        ),
        &mut bytes,
    )
    .with_context(|| format!("--from: cannot read {shown}"))?;
    if bytes.len() as u64 > MAX_FRONT_BYTES {
        bail!(
            "--from: {shown} is larger than {} MiB, more than any front.json",
            MAX_FRONT_BYTES >> 20
        );
    }
    let doc: Value =
        serde_json::from_slice(&bytes).with_context(|| format!("--from: {shown} is not JSON"))?;
    let Some(sha) = doc.get("problem_sha256").and_then(Value::as_str) else {
        bail!(
            "--from: {shown} has no problem_sha256, so nothing says which problem it was solved \
             from (an older slungwheel wrote it); solve the problem again"
        );
    };
    if sha != problem.sha256 {
        if doc.get("input") == Some(&report::input_json(problem)) {
            say(&format!(
                "note: {shown} was solved from a different file (problem_sha256 {}…, this one \
                 {}…) that states the same problem",
                &sha[..sha.len().min(12)],
                &problem.sha256[..12]
            ));
        } else {
            bail!(
                "--from: {shown} was solved from another problem: its problem_sha256 is {}…, \
                 this file's is {}…, and its input differs; give the problem it was solved from, \
                 or solve this one again",
                &sha[..sha.len().min(12)],
                &problem.sha256[..12]
            );
        }
    }
    let status = doc.get("status").and_then(Value::as_str).unwrap_or("");
    let points = doc
        .get("points")
        .and_then(Value::as_array)
        .with_context(|| format!("--from: {shown} has no points array"))?;
    if points.is_empty() {
        bail!("--from: {shown} has no points (its status is {status:?})");
    }
    let points = points
        .iter()
        .enumerate()
        .map(|(k, point)| {
            design(problem, point).with_context(|| format!("--from: point {} of {shown}", k + 1))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Front { points })
}

fn design(problem: &Problem, point: &Value) -> Result<FrontDesign> {
    let number = |key: &str| {
        point
            .get(key)
            .and_then(Value::as_f64)
            .with_context(|| format!("{key} is missing or not a number"))
    };
    let active = point
        .get("active")
        .and_then(Value::as_array)
        .context("active is missing")?
        .iter()
        .map(|name| {
            let name = name.as_str().context("active holds a non-string")?;
            constraint_named(name).with_context(|| format!("unknown active constraint {name:?}"))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(FrontDesign {
        wheel: Wheel {
            shape: problem.wheel.shape,
            fraction: number("wheel_fraction")?,
            radius: number("radius")?,
            spin: number("spin_rate")?,
        },
        wheel_weight: number("wheel_weight")?,
        spin_energy: number("spin_energy")?,
        active,
        axis: match point.get("axis") {
            None => None,
            Some(axis) => {
                let components: Vec<f64> = axis
                    .as_array()
                    .context("axis is not an array")?
                    .iter()
                    .map(|c| c.as_f64().context("axis holds a non-number"))
                    .collect::<Result<_>>()?;
                Some(
                    <[f64; 3]>::try_from(components.as_slice())
                        .ok()
                        .context("axis does not have three components")?,
                )
            }
        },
    })
}

/// `--point N` of a front of `count` points, as an index from 0.
pub fn point_index(point: i128, count: usize) -> Result<usize> {
    match usize::try_from(point) {
        Ok(n) if (1..=count).contains(&n) => Ok(n - 1),
        _ => bail!(
            "--point: {point} is out of range; expected an integer in [1, {count}] (the front's points, counted from 1)"
        ),
    }
}
