//! Errors of the study crate.

use std::path::PathBuf;

use optimizer::error::ProblemError;
use optimizer::problem::printable;

/// Why a study could not be read, run or merged. A bad study file names
/// the key (`axes."load.weight".steps`); a bad case names the case, its
/// values and the problem file's key.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The study file could not be read, or is not TOML.
    #[error(transparent)]
    Read(ProblemError),
    /// A key of the study file is unknown, missing, mistyped or out of range.
    #[error("{path}: {why}")]
    Field {
        /// Dotted key path in the study file, e.g. `design.latin_hypercube`.
        path: String,
        /// What is wrong and what is allowed.
        why: String,
    },
    /// The base problem is not a valid problem file.
    #[error("base problem {}: {source}", path.display())]
    Base {
        /// The base problem file.
        path: PathBuf,
        /// What the problem reader said.
        source: ProblemError,
    },
    /// An axis whose key cannot be set in a problem file, or whose first
    /// value the problem reader refuses.
    #[error("axes.\"{}\": {source}", printable(key))]
    Axis {
        /// The axis key.
        key: String,
        /// What the problem reader said.
        source: ProblemError,
    },
    /// A case (a combination of axis values) is not a valid problem.
    #[error("case {case} ({assignment}): {source}")]
    Case {
        /// The case number, from 0.
        case: u64,
        /// Its values, `key = value, …`.
        assignment: String,
        /// What the problem reader said.
        source: ProblemError,
    },
    /// The solver refused its settings.
    #[error(transparent)]
    Solve(#[from] optimizer::SolveError),
    /// A file of a run or a shard could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// A progress record or a shard's file is not what this study wrote.
    #[error("{}: {why}", path.display())]
    Foreign {
        /// The file.
        path: PathBuf,
        /// What does not match.
        why: String,
    },
    /// The shards given to a merge do not make up one whole study.
    #[error("{0}")]
    Incomplete(String),
}

impl StudyError {
    pub(crate) fn field(path: impl Into<String>, why: impl Into<String>) -> StudyError {
        StudyError::Field {
            path: path.into(),
            why: why.into(),
        }
    }

    pub(crate) fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> StudyError + '_ {
        move |source| StudyError::Io {
            path: path.to_owned(),
            source,
        }
    }
}
