//! Splitting a study across processes: case `i` belongs to shard
//! `i mod N`, a pure function of the case number, so that any machine
//! computes the same subset and a merge can check it.

use crate::StudyError;

/// The most shards a study may be split into.
pub const MAX_SHARDS: u64 = 1_000_000;

/// Shard `index` of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Shard {
    /// `K`, from 0.
    pub index: u64,
    /// `N ≥ 1`.
    pub count: u64,
}

impl Shard {
    /// The whole study.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// `K/N` as `--shard` gives it, `0 <= K < N`.
    pub fn parse(text: &str) -> Result<Shard, StudyError> {
        let bad = |why: String| StudyError::field("--shard", why);
        let Some((k, n)) = text.split_once('/') else {
            return Err(bad(format!(
                "expected K/N (shard K of N, 0 <= K < N), found \"{}\"",
                text.escape_default()
            )));
        };
        let number = |part: &str, name: &str| {
            part.trim().parse::<u64>().map_err(|_| {
                bad(format!(
                    "{name} \"{}\" is not a whole number; expected K/N with 0 <= K < N",
                    part.escape_default()
                ))
            })
        };
        Shard::new(number(k, "K")?, number(n, "N")?).map_err(|why| bad(why.to_owned()))
    }

    /// The shard of a Slurm job array task: `SLURM_ARRAY_TASK_ID` minus
    /// `SLURM_ARRAY_TASK_MIN` (0 when unset) of `SLURM_ARRAY_TASK_COUNT`;
    /// `None` unless both the id and the count are set. `var` reads a
    /// variable.
    pub fn from_slurm(var: impl Fn(&str) -> Option<String>) -> Result<Option<Shard>, StudyError> {
        let (Some(id), Some(count)) = (var("SLURM_ARRAY_TASK_ID"), var("SLURM_ARRAY_TASK_COUNT"))
        else {
            return Ok(None);
        };
        let number = |name: &str, text: &str| {
            text.trim().parse::<u64>().map_err(|_| {
                StudyError::field(
                    name,
                    format!("\"{}\" is not a whole number", text.escape_default()),
                )
            })
        };
        let id = number("SLURM_ARRAY_TASK_ID", &id)?;
        let count = number("SLURM_ARRAY_TASK_COUNT", &count)?;
        let min = match var("SLURM_ARRAY_TASK_MIN") {
            Some(min) => number("SLURM_ARRAY_TASK_MIN", &min)?,
            None => 0,
        };
        let index = id.checked_sub(min).ok_or_else(|| {
            StudyError::field(
                "SLURM_ARRAY_TASK_ID",
                format!("{id} is below SLURM_ARRAY_TASK_MIN = {min}"),
            )
        })?;
        Shard::new(index, count).map(Some).map_err(|why| {
            StudyError::field(
                "SLURM_ARRAY_TASK_ID",
                format!(
                    "task {id} - {min} of {count} tasks: {why} (give the array as \
                     --array=0-{} or --array=1-{count}, without steps or gaps)",
                    count.saturating_sub(1)
                ),
            )
        })
    }

    fn new(index: u64, count: u64) -> Result<Shard, &'static str> {
        if count == 0 || count > MAX_SHARDS {
            return Err("N is out of range; expected 1 <= N <= 1000000");
        }
        if index >= count {
            return Err("K is out of range; expected 0 <= K < N");
        }
        Ok(Shard { index, count })
    }

    /// Whether case `case` is this shard's.
    pub fn owns(&self, case: u64) -> bool {
        case % self.count == self.index
    }

    /// The cases of this shard among `cases`, in order.
    pub fn cases(&self, cases: u64) -> impl Iterator<Item = u64> + use<> {
        (self.index..cases).step_by(self.count as usize)
    }

    /// How many of `cases` are this shard's.
    pub fn len(&self, cases: u64) -> u64 {
        cases.saturating_sub(self.index).div_ceil(self.count)
    }

    /// Whether this is the whole study.
    pub fn is_whole(&self) -> bool {
        self.count == 1
    }

    /// The stem of the shard's files: `study`, or `shard-K-of-N`.
    pub fn stem(&self) -> String {
        if self.is_whole() {
            "study".to_owned()
        } else {
            format!("shard-{}-of-{}", self.index, self.count)
        }
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_cases() {
        let cases = 17;
        let mut seen = vec![0; cases as usize];
        for index in 0..5 {
            let shard = Shard { index, count: 5 };
            let mine: Vec<u64> = shard.cases(cases).collect();
            assert_eq!(mine.len() as u64, shard.len(cases));
            for case in mine {
                assert!(shard.owns(case));
                seen[case as usize] += 1;
            }
        }
        assert!(seen.iter().all(|&n| n == 1));
        assert_eq!(Shard { index: 4, count: 5 }.len(3), 0);
    }

    #[test]
    fn shard_flags_and_slurm_variables() {
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { index: 2, count: 3 });
        for bad in ["3/3", "1/0", "a/3", "3", "-1/3", "1/2/3"] {
            let error = Shard::parse(bad).unwrap_err().to_string();
            assert!(error.starts_with("--shard: "), "{bad}: {error}");
        }
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |name: &str| {
                pairs
                    .iter()
                    .find(|(key, _)| *key == name)
                    .map(|(_, value)| value.to_string())
            }
        };
        assert_eq!(Shard::from_slurm(env(&[])).unwrap(), None);
        assert_eq!(
            Shard::from_slurm(env(&[
                ("SLURM_ARRAY_TASK_ID", "2"),
                ("SLURM_ARRAY_TASK_COUNT", "4")
            ]))
            .unwrap(),
            Some(Shard { index: 2, count: 4 })
        );
        assert_eq!(
            Shard::from_slurm(env(&[
                ("SLURM_ARRAY_TASK_ID", "4"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
            ]))
            .unwrap(),
            Some(Shard { index: 3, count: 4 })
        );
        let error = Shard::from_slurm(env(&[
            ("SLURM_ARRAY_TASK_ID", "4"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]))
        .unwrap_err();
        assert!(
            error.to_string().starts_with("SLURM_ARRAY_TASK_ID: "),
            "{error}"
        );
    }
}
