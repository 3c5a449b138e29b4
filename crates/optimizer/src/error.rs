//! Errors of the optimizer crate.

use std::path::PathBuf;

/// Why a problem file was rejected. Every message says where: the file for
/// a read error, the line and column for bad TOML, the dotted key path from
/// the root (e.g. `envelope.cable_length`) for a bad value.
#[derive(Debug, thiserror::Error)]
pub enum ProblemError {
    /// The file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file asked for.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The file is longer than the limit, which is all that was read.
    #[error(
        "cannot read {}: the file is larger than {} MiB ({limit} bytes), the limit for a problem file",
        path.display(),
        limit >> 20
    )]
    TooLarge {
        /// The file asked for.
        path: PathBuf,
        /// The limit, in bytes.
        limit: u64,
    },
    /// The text is not valid TOML (or not UTF-8).
    #[error("line {line}, column {column}: {message}")]
    Syntax {
        /// 1-based line of the offending character.
        line: usize,
        /// 1-based column, counted in characters.
        column: usize,
        /// The TOML parser's description.
        message: String,
    },
    /// Valid TOML, but a key is unknown, missing, of the wrong type or has
    /// a value that is not allowed.
    #[error("{path}: {why}")]
    Field {
        /// Dotted key path from the root, e.g. `wheel.radius`; an array
        /// element adds its index, e.g. `load.gyration[1]`.
        path: String,
        /// What is wrong and, for a value out of range, what is allowed.
        why: String,
    },
}
