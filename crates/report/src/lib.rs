//! Reports of a sizing run (DESIGN §4), in the problem's units: the Pareto
//! front as `front.json`, `front.csv` and `front.svg` (wheel weight `W1`
//! against spin energy `E = ½ C1 ω1²`), a text table for the terminal, and
//! the shortest stable cable against `D/W` as `curves.csv` / `curves.svg`
//! (the seed's Figs. 2–6). The keys and columns are the contract of
//! FORMATS.md that users' scripts read.
//!
//! Every file is rendered in memory first and then written atomically — a
//! temporary file in the same folder, fsynced, then renamed over the target
//! — so a reader never sees half a file, and a failed run leaves the
//! previous reports as they were ([`atomic`]).
//!
//! ```
//! use optimizer::{Solution, Status};
//! use optimizer::problem::Problem;
//!
//! let text = include_str!("../../../problems/container-8x8x20.toml");
//! let problem = Problem::from_toml_str(text).unwrap();
//! let solution = Solution {
//!     status: Status::Optimal,
//!     points: Vec::new(),
//!     margin_evaluations: 0,
//!     seconds: 0.0,
//! };
//! let json: serde_json::Value =
//!     serde_json::from_slice(&slungwheel_report::front_json(&problem, &solution)).unwrap();
//! assert_eq!(json["status"], "optimal");
//! assert_eq!(json["units_of"]["spin_energy"], "ft·lbf");
//!
//! let out = tempfile::tempdir().unwrap();
//! slungwheel_report::write_front(out.path(), &problem, &solution).unwrap();
//! assert!(out.path().join("front.svg").exists());
//! ```
#![warn(missing_docs)]

use std::path::{Path, PathBuf};

use model::Wheel;
use optimizer::Solution;
use optimizer::problem::Problem;

pub mod atomic;
pub mod curves;
pub mod diagnosis;
pub mod front;
pub mod plot;
pub mod table;
mod text;

#[cfg(test)]
mod fixtures;

pub use atomic::{write_all_or_nothing, write_atomically};
pub use curves::{CurveRow, curves_csv, curves_svg};
pub use diagnosis::diagnosis_message;
pub use front::{front_csv, front_json};
pub use plot::front_svg;
pub use table::front_table;

/// Why a report could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// A file or folder could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The file or folder that was to be written.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The plotting library could not lay out or draw a figure.
    #[error("cannot draw the plot: {0}")]
    Plot(String),
}

impl<E: std::error::Error + Send + Sync> From<plotters::drawing::DrawingAreaErrorKind<E>>
    for ReportError
{
    fn from(error: plotters::drawing::DrawingAreaErrorKind<E>) -> Self {
        ReportError::Plot(error.to_string())
    }
}

/// Writes `front.json`, `front.csv` and `front.svg` into `dir` (created if
/// missing), all or none of them, and returns their paths.
pub fn write_front(
    dir: &Path,
    problem: &Problem,
    solution: &Solution,
) -> Result<Vec<PathBuf>, ReportError> {
    let files = vec![
        (dir.join("front.json"), front_json(problem, solution)),
        (dir.join("front.csv"), front_csv(solution)),
        (
            dir.join("front.svg"),
            front_svg(problem, solution)?.into_bytes(),
        ),
    ];
    write_into(dir, files)
}

/// Writes `curves.csv` (for the given wheel, or without a wheel when there
/// is none) and `curves.svg` (both) into `dir` (created if missing), all or
/// none of them, and returns their paths.
pub fn write_curves(
    dir: &Path,
    problem: &Problem,
    without_wheel: &[CurveRow],
    with_wheel: Option<(&Wheel, &[CurveRow])>,
) -> Result<Vec<PathBuf>, ReportError> {
    let tabulated = with_wheel.map_or(without_wheel, |(_, rows)| rows);
    let files = vec![
        (dir.join("curves.csv"), curves_csv(tabulated)),
        (
            dir.join("curves.svg"),
            curves_svg(problem, without_wheel, with_wheel)?.into_bytes(),
        ),
    ];
    write_into(dir, files)
}

fn write_into(dir: &Path, files: Vec<(PathBuf, Vec<u8>)>) -> Result<Vec<PathBuf>, ReportError> {
    std::fs::create_dir_all(dir).map_err(|source| ReportError::Io {
        path: dir.to_owned(),
        source,
    })?;
    write_all_or_nothing(&files)?;
    Ok(files.into_iter().map(|(path, _)| path).collect())
}
