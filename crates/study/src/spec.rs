//! The study file (TOML):
//!
//! ```toml
//! base = "container-8x8x20.toml"     # the base problem, relative to this file
//! design = "full"                    # or { latin_hypercube = 1000, seed = 1 }
//!
//! [axes]                             # dotted keys of the problem file, in quotes
//! "load.weight" = { from = 5000.0, to = 20000.0, steps = 7, scale = "log" }
//! "envelope.drag_to_weight" = [[0.03, 0.10], [0.05, 0.10]]
//!
//! [output]
//! weights = [500.0, 1000.0]          # wheel weights whose front energy is wanted
//! ```
//!
//! Reading checks the keys of the study file, the base problem (a valid
//! problem file on its own) and each axis key (its first value applied to
//! the base must pass the problem reader, so that a key the problem file
//! does not have is refused by name); [`Study::validate_cases`] then
//! checks every case a run will size, before it sizes any.

use std::path::{Path, PathBuf};

use model::Units;
use optimizer::problem::{self, Problem};
use rayon::prelude::*;
use toml::{Table, Value};

use crate::axis::Axis;
use crate::case;
use crate::design::{Cases, Design, MAX_SAMPLES};
use crate::hash::study_hash;
use crate::{Shard, StudyError};

/// The most wheel weights `[output] weights` may list.
pub const MAX_WEIGHTS: usize = 100;
/// The most axes a study may have.
pub const MAX_AXES: usize = 32;

const TOP_KEYS: &[&str] = &["base", "design", "axes", "output"];
const DESIGN_KEYS: &[&str] = &["latin_hypercube", "seed"];
const OUTPUT_KEYS: &[&str] = &["weights"];
/// Keys that cannot be axes: the columns' units follow the base's.
const FIXED_KEYS: &[&str] = &["units"];

/// A validated study.
#[derive(Debug, Clone)]
pub struct Study {
    /// The study file.
    pub path: PathBuf,
    /// The base problem file, as found from the study file's folder.
    pub base_path: PathBuf,
    /// The base problem, parsed but not yet read as a problem.
    pub base: Table,
    /// The base problem, read.
    pub base_problem: Problem,
    /// How the cases are chosen.
    pub design: Design,
    /// The cases.
    pub cases: Cases,
    /// Wheel weights (in the problem's force unit) at which each case's
    /// minimum spin energy is reported.
    pub weights: Vec<f64>,
    /// SHA-256 of the tool version, the study file and the base problem.
    pub hash: String,
}

impl Study {
    /// Reads and validates a study file and its base problem.
    pub fn from_file(path: &Path) -> Result<Study, StudyError> {
        let text = problem::read_text(path).map_err(StudyError::Read)?;
        let table = problem::parse_table(&text).map_err(StudyError::Read)?;
        let base_key = match table.get("base") {
            Some(Value::String(base)) => base.clone(),
            Some(other) => {
                return Err(StudyError::field(
                    "base",
                    format!(
                        "expected a path to the base problem file, found {}",
                        other.type_str()
                    ),
                ));
            }
            None => return Err(StudyError::field("base", "missing")),
        };
        let base_path = path
            .parent()
            .unwrap_or_else(|| Path::new(""))
            .join(&base_key);
        let base_text = problem::read_text(&base_path).map_err(|source| StudyError::Base {
            path: base_path.clone(),
            source,
        })?;
        Study::from_texts(path, &text, &table, base_path, &base_text)
    }

    fn from_texts(
        path: &Path,
        text: &str,
        table: &Table,
        base_path: PathBuf,
        base_text: &str,
    ) -> Result<Study, StudyError> {
        if let Some(unknown) = table.keys().find(|k| !TOP_KEYS.contains(&k.as_str())) {
            return Err(StudyError::field(
                problem::printable(unknown),
                format!("unknown key; expected one of {}", TOP_KEYS.join(", ")),
            ));
        }
        let base_error = |source| StudyError::Base {
            path: base_path.clone(),
            source,
        };
        let base = problem::parse_table(base_text).map_err(base_error)?;
        let base_problem = Problem::from_table(&base).map_err(base_error)?;
        let design = read_design(table.get("design"))?;
        let axes = read_axes(text, table.get("axes"), design)?;
        for axis in &axes {
            check_key(&base, axis)?;
        }
        let weights = read_weights(table.get("output"))?;
        Ok(Study {
            path: path.to_owned(),
            base_path,
            base,
            base_problem,
            design,
            cases: Cases::new(axes, design)?,
            weights,
            hash: study_hash(text, base_text),
        })
    }

    /// The units of every column: the base problem's.
    pub fn units(&self) -> Units {
        self.base_problem.system.units
    }

    /// The axes' CSV columns, in order.
    pub fn columns(&self) -> Vec<String> {
        self.cases.axes().iter().flat_map(Axis::columns).collect()
    }

    /// Case `case`'s axis values as CSV cells, in the order of
    /// [`Study::columns`].
    pub fn cells(&self, case: u64) -> Vec<String> {
        self.cases
            .axes()
            .iter()
            .zip(self.cases.values(case))
            .flat_map(|(axis, value)| axis.cells(&value))
            .collect()
    }

    /// Case `case` as a problem.
    pub fn problem(&self, case: u64) -> Result<Problem, StudyError> {
        let values = self.cases.values(case);
        let mut table = self.base.clone();
        let invalid = |source| StudyError::Case {
            case,
            assignment: self
                .cases
                .axes()
                .iter()
                .zip(&values)
                .map(|(axis, value)| format!("{} = {value}", problem::printable(&axis.key)))
                .collect::<Vec<_>>()
                .join(", "),
            source,
        };
        for (axis, value) in self.cases.axes().iter().zip(values.iter().cloned()) {
            case::set(&mut table, &axis.key, value).map_err(invalid)?;
        }
        Problem::from_table(&table).map_err(invalid)
    }

    /// Checks every case of `shard`, in parallel; the error is that of its
    /// first invalid case, so that it does not depend on the threads.
    pub fn validate_cases(&self, shard: Shard) -> Result<(), StudyError> {
        let cases: Vec<u64> = shard.cases(self.cases.count()).collect();
        match cases
            .into_par_iter()
            .find_first(|&case| self.problem(case).is_err())
        {
            Some(case) => self.problem(case).map(|_| ()),
            None => Ok(()),
        }
    }
}

/// The axis' first value applied to the base must be readable: a key that
/// the problem file does not have is refused here, by its name.
fn check_key(base: &Table, axis: &Axis) -> Result<(), StudyError> {
    let error = |source| StudyError::Axis {
        key: axis.key.clone(),
        source,
    };
    if FIXED_KEYS.contains(&axis.key.as_str()) {
        return Err(StudyError::field(
            format!("axes.\"{}\"", problem::printable(&axis.key)),
            "cannot be an axis: every column's unit follows the base problem's units",
        ));
    }
    let mut table = base.clone();
    let first = match axis.value_count() {
        Some(_) => axis.value(0),
        None => axis.value_at(0.0),
    };
    case::set(&mut table, &axis.key, first).map_err(error)?;
    Problem::from_table(&table).map(|_| ()).map_err(error)
}

fn unknown_key(path: &str, key: &str, keys: &[&str]) -> StudyError {
    StudyError::field(
        format!("{path}.{}", problem::printable(key)),
        format!("unknown key; expected one of {}", keys.join(", ")),
    )
}

fn read_design(value: Option<&Value>) -> Result<Design, StudyError> {
    let expected = "expected \"full\" or { latin_hypercube = N, seed = S }";
    let table = match value {
        None => return Ok(Design::Full),
        Some(Value::String(name)) if name == "full" => return Ok(Design::Full),
        Some(Value::Table(table)) => table,
        Some(other) => {
            return Err(StudyError::field(
                "design",
                format!("{expected}, found {other}"),
            ));
        }
    };
    if let Some(unknown) = table.keys().find(|k| !DESIGN_KEYS.contains(&k.as_str())) {
        return Err(unknown_key("design", unknown, DESIGN_KEYS));
    }
    let samples = match table.get("latin_hypercube") {
        Some(Value::Integer(n)) if (1..=MAX_SAMPLES as i64).contains(n) => *n as u64,
        Some(other) => {
            return Err(StudyError::field(
                "design.latin_hypercube",
                format!("expected a number of cases in [1, {MAX_SAMPLES}], found {other}"),
            ));
        }
        None => return Err(StudyError::field("design.latin_hypercube", "missing")),
    };
    let seed = match table.get("seed") {
        None => 0,
        Some(Value::Integer(seed)) if *seed >= 0 => *seed as u64,
        Some(other) => {
            return Err(StudyError::field(
                "design.seed",
                format!("expected an integer >= 0, found {other}"),
            ));
        }
    };
    Ok(Design::LatinHypercube { samples, seed })
}

/// The axes in the order the file writes them (a parsed table sorts its
/// keys, so the order comes from the keys' places in the text).
fn read_axes(text: &str, value: Option<&Value>, design: Design) -> Result<Vec<Axis>, StudyError> {
    let table = match value {
        Some(Value::Table(table)) => table,
        Some(other) => {
            return Err(StudyError::field(
                "axes",
                format!("expected a table of axes, found {}", other.type_str()),
            ));
        }
        None => return Err(StudyError::field("axes", "missing")),
    };
    if table.is_empty() {
        return Err(StudyError::field(
            "axes",
            "empty; expected at least one axis such as \"load.weight\" = [5000.0, 10000.0]",
        ));
    }
    if table.len() > MAX_AXES {
        return Err(StudyError::field(
            "axes",
            format!("{} axes; at most {MAX_AXES}", table.len()),
        ));
    }
    let continuous = matches!(design, Design::LatinHypercube { .. });
    let mut axes = Vec::with_capacity(table.len());
    for key in keys_in_file_order(text, table) {
        let value = &table[&key];
        if let Value::Table(inner) = value
            && !inner
                .keys()
                .any(|k| ["from", "to", "steps", "scale"].contains(&k.as_str()))
        {
            let inner_key = inner.keys().next().map_or("…", String::as_str);
            return Err(StudyError::field(
                format!("axes.{}", problem::printable(&key)),
                format!(
                    "is a table, not an axis; write a dotted key in quotes: \
                     \"{}.{}\" = […]",
                    problem::printable(&key),
                    problem::printable(inner_key)
                ),
            ));
        }
        axes.push(Axis::read(&key, value, continuous)?);
    }
    Ok(axes)
}

/// The keys of `[axes]` sorted by where they stand in `text`.
fn keys_in_file_order(text: &str, axes: &Table) -> Vec<String> {
    let mut keys: Vec<String> = axes.keys().cloned().collect();
    let positions = toml::de::DeTable::parse(text).ok().and_then(|root| {
        let root = root.into_inner();
        let entry = root.iter().find(|(key, _)| key.get_ref() == "axes")?;
        match entry.1.get_ref() {
            toml::de::DeValue::Table(inner) => Some(
                inner
                    .keys()
                    .map(|key| (key.get_ref().to_string(), key.span().start))
                    .collect::<Vec<_>>(),
            ),
            _ => None,
        }
    });
    if let Some(positions) = positions {
        let place = |key: &String| {
            positions
                .iter()
                .find(|(name, _)| name == key)
                .map_or(usize::MAX, |(_, start)| *start)
        };
        keys.sort_by_key(place);
    }
    keys
}

fn read_weights(value: Option<&Value>) -> Result<Vec<f64>, StudyError> {
    let table = match value {
        None => return Ok(Vec::new()),
        Some(Value::Table(table)) => table,
        Some(other) => {
            return Err(StudyError::field(
                "output",
                format!("expected a table, found {}", other.type_str()),
            ));
        }
    };
    if let Some(unknown) = table.keys().find(|k| !OUTPUT_KEYS.contains(&k.as_str())) {
        return Err(unknown_key("output", unknown, OUTPUT_KEYS));
    }
    let Some(weights) = table.get("weights") else {
        return Ok(Vec::new());
    };
    let Value::Array(list) = weights else {
        return Err(StudyError::field(
            "output.weights",
            format!(
                "expected a list of wheel weights, found {}",
                weights.type_str()
            ),
        ));
    };
    if list.len() > MAX_WEIGHTS {
        return Err(StudyError::field(
            "output.weights",
            format!("{} weights; at most {MAX_WEIGHTS}", list.len()),
        ));
    }
    let mut numbers = Vec::with_capacity(list.len());
    for (i, value) in list.iter().enumerate() {
        let number = match value {
            Value::Float(x) => *x,
            Value::Integer(n) => *n as f64,
            _ => f64::NAN,
        };
        if !(number.is_finite() && number > 0.0) {
            return Err(StudyError::field(
                format!("output.weights[{i}]"),
                format!("expected a wheel weight > 0, found {value}"),
            ));
        }
        if numbers.contains(&number) {
            return Err(StudyError::field(
                format!("output.weights[{i}]"),
                format!("{value} is listed twice"),
            ));
        }
        numbers.push(number);
    }
    Ok(numbers)
}
