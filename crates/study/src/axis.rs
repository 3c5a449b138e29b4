//! One axis of a study: a dotted key of the problem file and the values
//! it takes, listed or as a range.
//!
//! ```toml
//! [axes]
//! "load.weight" = { from = 5000.0, to = 20000.0, steps = 7, scale = "log" }
//! "envelope.cable_length" = [[40.0, 150.0], [60.0, 150.0]]   # a range-valued key: pairs
//! "wheel.shape" = ["disk", "ring"]
//! ```

use optimizer::problem::printable;
use toml::Value;

use crate::StudyError;

/// How a range spaces its values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Equal steps.
    Linear,
    /// Equal ratios (both ends > 0).
    Log,
}

/// `{ from, to, steps, scale }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// First value.
    pub from: f64,
    /// Last value (may be below `from`).
    pub to: f64,
    /// Values from `from` to `to`, both included, `≥ 2`; `None` (only in a
    /// Latin hypercube) samples the range continuously.
    pub steps: Option<usize>,
    /// Spacing.
    pub scale: Scale,
}

impl Range {
    /// The value at `t ∈ [0, 1]` along the range; the ends are exact.
    pub fn at(&self, t: f64) -> f64 {
        if t <= 0.0 {
            return self.from;
        }
        if t >= 1.0 {
            return self.to;
        }
        match self.scale {
            Scale::Linear => self.from + (self.to - self.from) * t,
            Scale::Log => self.from * (self.to / self.from).powf(t),
        }
    }

    /// The `i`-th of its `steps` values. A linear step is a weighted mean
    /// of the ends, which keeps round grids round (0.005 to 0.02 in 4
    /// steps gives 0.01, where `from + (to − from)·t` gives
    /// 0.009999999999999998).
    fn step(&self, i: usize, steps: usize) -> f64 {
        let last = (steps - 1) as f64;
        match self.scale {
            Scale::Linear if i + 1 < steps => {
                (self.from * (last - i as f64) + self.to * i as f64) / last
            }
            _ => self.at(i as f64 / last),
        }
    }
}

/// The values of an axis.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// Listed, each a value the key takes in a problem file.
    List(Vec<Value>),
    /// A range of numbers.
    Range(Range),
}

/// One axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The dotted key of the problem file, e.g. `load.weight`.
    pub key: String,
    /// What it takes.
    pub values: Values,
}

/// The most values one listed axis or one range may have.
pub const MAX_AXIS_VALUES: usize = 1_000_000;

impl Axis {
    /// The axis `key = value` of a study file's `[axes]`; `continuous`
    /// allows a range without `steps`.
    pub fn read(key: &str, value: &Value, continuous: bool) -> Result<Axis, StudyError> {
        let path = format!("axes.\"{}\"", printable(key));
        let values = match value {
            Value::Array(list) if list.is_empty() => {
                return Err(StudyError::field(
                    path,
                    "empty; expected at least one value",
                ));
            }
            Value::Array(list) if list.len() > MAX_AXIS_VALUES => {
                return Err(StudyError::field(
                    path,
                    format!("{} values; at most {MAX_AXIS_VALUES}", list.len()),
                ));
            }
            Value::Array(list) => Values::List(list.clone()),
            Value::Table(table) => Values::Range(read_range(&path, table, continuous)?),
            other => {
                return Err(StudyError::field(
                    path,
                    format!(
                        "expected a list of values or a range {{ from, to, steps, scale }}, \
                         found {}",
                        other.type_str()
                    ),
                ));
            }
        };
        Ok(Axis {
            key: key.to_owned(),
            values,
        })
    }

    /// How many values it takes; `None` for a continuous range.
    pub fn value_count(&self) -> Option<usize> {
        match &self.values {
            Values::List(list) => Some(list.len()),
            Values::Range(range) => range.steps,
        }
    }

    /// The `i`-th value, `i < value_count()`.
    pub fn value(&self, i: usize) -> Value {
        match &self.values {
            Values::List(list) => list[i].clone(),
            Values::Range(range) => {
                Value::Float(range.step(i, range.steps.expect("a range with steps")))
            }
        }
    }

    /// The value at `t ∈ [0, 1)`: the value of stratum `⌊t·len⌋` of a
    /// discrete axis, or the point `t` along a continuous range.
    pub fn value_at(&self, t: f64) -> Value {
        match self.value_count() {
            Some(n) => self.value(((t * n as f64) as usize).min(n - 1)),
            None => match &self.values {
                Values::Range(range) => Value::Float(range.at(t)),
                Values::List(_) => unreachable!("a list has a length"),
            },
        }
    }

    /// The number of CSV columns the axis takes: one per element when
    /// every value is a list of numbers of the same length (a range such
    /// as `envelope.cable_length`), one otherwise.
    pub fn width(&self) -> usize {
        let Values::List(list) = &self.values else {
            return 1;
        };
        let numbers = |value: &Value| match value {
            Value::Array(elements)
                if elements
                    .iter()
                    .all(|e| matches!(e, Value::Float(_) | Value::Integer(_))) =>
            {
                Some(elements.len())
            }
            _ => None,
        };
        match numbers(&list[0]) {
            Some(n) if n > 0 && list.iter().all(|v| numbers(v) == Some(n)) => n,
            _ => 1,
        }
    }

    /// Its CSV column names: the key, or `key[0]`, `key[1]`, ….
    pub fn columns(&self) -> Vec<String> {
        match self.width() {
            1 => vec![self.key.clone()],
            n => (0..n).map(|i| format!("{}[{i}]", self.key)).collect(),
        }
    }

    /// The CSV cells of `value`, [`Axis::width`] of them: numbers as the
    /// shortest text that reads back to them, strings as they are, other
    /// values as TOML.
    pub fn cells(&self, value: &Value) -> Vec<String> {
        match (self.width(), value) {
            (1, value) => vec![cell(value)],
            (_, Value::Array(elements)) => elements.iter().map(cell).collect(),
            (_, other) => unreachable!("a {} in an axis of lists", other.type_str()),
        }
    }
}

/// One value as a CSV cell.
fn cell(value: &Value) -> String {
    match value {
        Value::Float(x) => x.to_string(),
        Value::Integer(n) => n.to_string(),
        Value::String(text) => text.clone(),
        Value::Boolean(b) => b.to_string(),
        other => other.to_string(),
    }
}

const RANGE_KEYS: &[&str] = &["from", "to", "steps", "scale"];

fn read_range(path: &str, table: &toml::Table, continuous: bool) -> Result<Range, StudyError> {
    if let Some(unknown) = table.keys().find(|k| !RANGE_KEYS.contains(&k.as_str())) {
        return Err(StudyError::field(
            format!("{path}.{}", printable(unknown)),
            format!("unknown key; expected one of {}", RANGE_KEYS.join(", ")),
        ));
    }
    let number = |key: &str| -> Result<f64, StudyError> {
        let at = format!("{path}.{key}");
        match table.get(key) {
            Some(Value::Float(x)) if x.is_finite() => Ok(*x),
            Some(Value::Integer(n)) => Ok(*n as f64),
            Some(Value::Float(x)) => Err(StudyError::field(
                at,
                format!("expected a finite number, found {x}"),
            )),
            Some(other) => Err(StudyError::field(
                at,
                format!("expected a number, found {}", other.type_str()),
            )),
            None => Err(StudyError::field(at, "missing")),
        }
    };
    let (from, to) = (number("from")?, number("to")?);
    let scale = match table.get("scale") {
        None => Scale::Linear,
        Some(Value::String(s)) if s == "linear" => Scale::Linear,
        Some(Value::String(s)) if s == "log" => Scale::Log,
        Some(other) => {
            return Err(StudyError::field(
                format!("{path}.scale"),
                format!("expected \"linear\" or \"log\", found {other}"),
            ));
        }
    };
    if scale == Scale::Log && !(from > 0.0 && to > 0.0) {
        return Err(StudyError::field(
            path,
            "a log scale needs from > 0 and to > 0",
        ));
    }
    let steps = match table.get("steps") {
        Some(Value::Integer(n)) if (2..=MAX_AXIS_VALUES as i64).contains(n) => Some(*n as usize),
        Some(Value::Integer(n)) => {
            return Err(StudyError::field(
                format!("{path}.steps"),
                format!(
                    "{n} is out of range; expected an integer in [2, {MAX_AXIS_VALUES}] \
                     (a range has both its ends; a single value is a list of one)"
                ),
            ));
        }
        Some(other) => {
            return Err(StudyError::field(
                format!("{path}.steps"),
                format!("expected an integer, found {}", other.type_str()),
            ));
        }
        None if continuous => None,
        None => {
            return Err(StudyError::field(
                format!("{path}.steps"),
                "missing (only a Latin hypercube samples a range without steps)",
            ));
        }
    };
    Ok(Range {
        from,
        to,
        steps,
        scale,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(text: &str) -> Result<Axis, StudyError> {
        let table: toml::Table = format!("x = {text}").parse().unwrap();
        Axis::read("load.weight", &table["x"], false)
    }

    #[test]
    fn ranges_hit_both_ends_exactly_and_space_their_steps() {
        let linear = axis("{ from = 1.0, to = 2.0, steps = 5 }").unwrap();
        let values: Vec<f64> = (0..5)
            .map(|i| linear.value(i).as_float().unwrap())
            .collect();
        assert_eq!(values, [1.0, 1.25, 1.5, 1.75, 2.0]);
        let round = axis("{ from = 0.005, to = 0.02, steps = 4 }").unwrap();
        let values: Vec<f64> = (0..4).map(|i| round.value(i).as_float().unwrap()).collect();
        assert_eq!(values, [0.005, 0.01, 0.015, 0.02]);
        let log = axis("{ from = 5000.0, to = 20000.0, steps = 3, scale = \"log\" }").unwrap();
        assert_eq!(log.value(0).as_float(), Some(5000.0));
        assert_eq!(log.value(2).as_float(), Some(20000.0));
        let middle = log.value(1).as_float().unwrap();
        assert!((middle - 10000.0).abs() < 1e-9, "{middle}");
    }

    #[test]
    fn bad_axes_name_their_key() {
        for (text, path) in [
            ("[]", "axes.\"load.weight\""),
            (
                "{ from = 1.0, to = 2.0, steps = 0 }",
                "axes.\"load.weight\".steps",
            ),
            (
                "{ from = 1.0, to = 2.0, steps = 1 }",
                "axes.\"load.weight\".steps",
            ),
            ("{ from = 1.0, to = 2.0 }", "axes.\"load.weight\".steps"),
            (
                "{ from = 1.0, to = 2.0, steps = 3, step = 1 }",
                "axes.\"load.weight\".step",
            ),
            ("{ to = 2.0, steps = 3 }", "axes.\"load.weight\".from"),
            (
                "{ from = 0.0, to = 2.0, steps = 3, scale = \"log\" }",
                "axes.\"load.weight\"",
            ),
            (
                "{ from = 1.0, to = 2.0, steps = 3, scale = \"ln\" }",
                "axes.\"load.weight\".scale",
            ),
            ("5.0", "axes.\"load.weight\""),
        ] {
            match axis(text) {
                Err(StudyError::Field { path: got, .. }) => assert_eq!(got, path, "{text}"),
                other => panic!("{text}: {other:?}"),
            }
        }
    }

    #[test]
    fn pairs_take_a_column_per_element() {
        let table: toml::Table = "x = [[60.0, 150.0], [40, 150.0]]\ny = [[1.0], [1.0, 2.0]]"
            .parse()
            .unwrap();
        let pairs = Axis::read("envelope.cable_length", &table["x"], false).unwrap();
        assert_eq!(
            pairs.columns(),
            ["envelope.cable_length[0]", "envelope.cable_length[1]"]
        );
        assert_eq!(pairs.cells(&pairs.value(1)), ["40", "150"]);
        let ragged = Axis::read("k", &table["y"], false).unwrap();
        assert_eq!(ragged.columns(), ["k"]);
        assert_eq!(ragged.cells(&ragged.value(1)), ["[1.0, 2.0]"]);
    }

    #[test]
    fn strata_cover_a_discrete_axis_evenly() {
        let three = axis("[1.0, 2.0, 3.0]").unwrap();
        let picked: Vec<f64> = [0.0, 0.33, 0.34, 0.66, 0.67, 0.999]
            .map(|t| three.value_at(t).as_float().unwrap())
            .to_vec();
        assert_eq!(picked, [1.0, 1.0, 2.0, 2.0, 3.0, 3.0]);
    }
}
