//! A case as a problem file: the base problem's parsed TOML with each
//! axis key set to the case's value, then read by the problem reader, so
//! that a bad value or combination gets the problem file's own message.

use optimizer::error::ProblemError;
use toml::{Table, Value};

/// Sets the dotted `key` of `table` to `value`, creating the tables on
/// the way that the base problem leaves out (an optional `[front]`); a
/// part of the way that is not a table is an error naming it.
pub fn set(table: &mut Table, key: &str, value: Value) -> Result<(), ProblemError> {
    let mut parts = key.split('.').peekable();
    let mut current = table;
    let mut path = String::new();
    while let Some(part) = parts.next() {
        if !path.is_empty() {
            path.push('.');
        }
        path.push_str(part);
        if part.is_empty() {
            return Err(ProblemError::Field {
                path,
                why: "empty key in the axis' dotted path".to_owned(),
            });
        }
        if parts.peek().is_none() {
            current.insert(part.to_owned(), value);
            return Ok(());
        }
        let next = current
            .entry(part.to_owned())
            .or_insert_with(|| Value::Table(Table::new()));
        current = match next {
            Value::Table(inner) => inner,
            other => {
                let child = key[path.len() + 1..].split('.').next().unwrap_or_default();
                return Err(ProblemError::Field {
                    why: format!(
                        "is not a table (the base problem has a {} here), so it has no key `{child}`",
                        other.type_str(),
                    ),
                    path,
                });
            }
        };
    }
    unreachable!("split yields at least one part")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_set_where_they_point_and_missing_tables_made() {
        let mut table: Table = "name = \"x\"\n[load]\nweight = 1.0\n".parse().unwrap();
        set(&mut table, "load.weight", Value::Float(2.0)).unwrap();
        set(&mut table, "front.points", Value::Integer(5)).unwrap();
        assert_eq!(table["load"]["weight"].as_float(), Some(2.0));
        assert_eq!(table["front"]["points"].as_integer(), Some(5));
        let error = set(&mut table, "name.first", Value::Integer(1)).unwrap_err();
        assert_eq!(
            error.to_string(),
            "name: is not a table (the base problem has a string here), so it has no key `first`"
        );
        assert!(set(&mut table, "load..weight", Value::Integer(1)).is_err());
    }
}
