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
//! let files = vec![
//!     (out.path().join("front.json"), slungwheel_report::front_json(&problem, &solution)),
//!     (out.path().join("front.csv"), slungwheel_report::front_csv(&solution)),
//!     (out.path().join("front.svg"), slungwheel_report::front_svg(&problem, &solution)?.into_bytes()),
//! ];
//! slungwheel_report::write_all_or_nothing(&files)?;
//! assert!(out.path().join("front.svg").exists());
//! # Ok::<(), slungwheel_report::ReportError>(())
//! ```
#![warn(missing_docs)]

use std::path::PathBuf;

pub mod atomic;
pub mod check;
pub mod curves;
mod diagnosis;
pub mod front;
pub mod html;
pub mod plot;
pub mod simulate;
pub mod table;
mod text;

#[cfg(test)]
mod fixtures;

pub use atomic::{write_all_or_nothing, write_atomically};
pub use check::{check_json, check_text};
pub use curves::{CurveRow, curves_csv, curves_svg};
pub use front::{diagnosis_message, front_csv, front_json};
pub use plot::front_svg;
pub use table::front_table;

/// Why a report could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// A file could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The file that was to be written.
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
