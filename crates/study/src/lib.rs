//! Trade studies: one base problem file, swept along axes that are dotted
//! keys of that file, each case sized by the solver (its lightest feasible
//! wheel, proven over the continuous envelope, or why there is none).
//!
//! * [`spec`] reads a study file: the base problem, the axes
//!   ([`axis`]), the design (full factorial or a Latin hypercube,
//!   [`design`]) and the wheel weights whose front energies are wanted.
//!   Every case is validated by the problem reader before anything runs,
//!   so an invalid combination is refused with the problem file's own
//!   key-path message.
//! * [`case`] applies a case's values to the parsed base problem;
//!   [`solve`] sizes it.
//! * [`shard`] splits the cases deterministically (case `i` belongs to
//!   shard `i mod N`), [`run`] sizes a shard's unfinished cases across
//!   threads, [`progress`] keeps an append-only record of the finished
//!   cases so that a killed run resumes, [`manifest`] names what a run's
//!   files hold, and [`merge`] joins the shards' files again.
//!
//! ```
//! use slungwheel_study::spec::Study;
//! let dir = tempfile::tempdir()?;
//! let base = include_str!("../../../problems/container-8x8x20.toml");
//! std::fs::write(dir.path().join("base.toml"), base)?;
//! std::fs::write(
//!     dir.path().join("study.toml"),
//!     "base = \"base.toml\"\n\
//!      [axes]\n\
//!      \"load.weight\" = [5000.0, 10000.0]\n\
//!      \"envelope.cable_length\" = [[60.0, 150.0], [40.0, 150.0]]\n",
//! )?;
//! let study = Study::from_file(&dir.path().join("study.toml"))?;
//! assert_eq!(study.cases.count(), 4);
//! assert_eq!(study.columns(), ["load.weight", "envelope.cable_length[0]", "envelope.cable_length[1]"]);
//! let problem = study.problem(3)?;
//! assert_eq!(problem.system.load.weight, 10000.0);
//! assert_eq!(problem.envelope.cable_length.lo, 40.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod axis;
pub mod case;
pub mod design;
pub mod manifest;
pub mod merge;
pub mod progress;
pub mod run;
pub mod shard;
pub mod solve;
pub mod spec;

mod error;
mod hash;

pub use error::StudyError;
pub use manifest::Manifest;
pub use shard::Shard;
pub use solve::{Lightest, Outcome};
pub use spec::Study;
