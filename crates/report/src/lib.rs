//! Reports of a sizing run, in the problem's units: the Pareto
//! front as `front.json`, `front.csv` and `front.svg` (wheel weight `W1`
//! against spin energy `E = ½ C1 ω1²`), a text table for the terminal, and
//! the shortest stable cable against `D/W` as `curves.csv` / `curves.svg`
//! (Figs. 2–6 of the source paper). The keys and columns, listed in
//! docs/formats.md, are the contract that users' scripts read.
//!
//! Every file is rendered in memory first; then the files of one run go
//! into the output folder together ([`commit`]): the folder is swapped
//! whole for one holding the new files, so that a reader sees one run's
//! files, never a mix, and a failed run leaves the previous reports as
//! they were. Each file of a run carries its [`run::RunId`].
//!
//! ```
//! use optimizer::{Info, Optimality, Solution, Status};
//! use optimizer::problem::Problem;
//!
//! let text = include_str!("../../../problems/container-8x8x20.toml");
//! let problem = Problem::from_toml_str(text).unwrap();
//! let solution = Solution {
//!     status: Status::Optimal,
//!     points: Vec::new(),
//!     optimality: Optimality::Searched,
//!     info: Info::default(),
//! };
//! let json: serde_json::Value =
//!     serde_json::from_slice(&slungwheel_report::front_json(&problem, &solution)).unwrap();
//! assert_eq!(json["status"], "optimal");
//! assert_eq!(json["units_of"]["spin_energy"], "ft·lbf");
//!
//! let run = slungwheel_report::RunId::new();
//! let out = tempfile::tempdir().unwrap();
//! let files = vec![
//!     ("front.json", slungwheel_report::front::front_json_of_run(&problem, &solution, &run)),
//!     ("front.csv", slungwheel_report::front::front_csv_of_run(&problem, &solution, &run)),
//!     ("front.svg", slungwheel_report::plot::front_svg_of_run(&problem, &solution, &run)?.into_bytes()),
//! ];
//! let committed = slungwheel_report::replace_files(&out.path().join("front"), &files)?;
//! assert!(committed.paths[2].ends_with("front/front.svg"));
//! let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&committed.paths[0])?)?;
//! assert_eq!(json["run_id"], run.as_str());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

use std::path::PathBuf;

pub mod check;
pub mod commit;
pub mod curves;
mod diagnosis;
pub mod drive;
pub mod front;
pub mod html;
mod input;
pub mod modes;
pub mod plot;
pub mod run;
pub mod select;
pub mod simulate;
pub mod study;
pub mod table;
mod text;

#[cfg(test)]
mod fixtures;

pub use check::{check_json, check_text};
pub use commit::replace_files;
pub use curves::{CurveRow, curves_csv, curves_svg};
pub use drive::{drive_csv, drive_json, drive_svg, drive_table};
pub use front::{diagnosis_message, front_csv, front_json};
pub use input::input_json;
pub use plot::front_svg;
pub use run::RunId;
pub use table::{front_table, unmet_requirements};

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
