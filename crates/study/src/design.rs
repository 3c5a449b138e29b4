//! Which combinations of axis values a study runs, numbered from 0.
//!
//! * `design = "full"` (the default): every combination, the first axis
//!   of the file varying slowest (nested loops in the file's order).
//! * `design = { latin_hypercube = N, seed = S }`: N cases; each axis is
//!   cut into N strata of equal probability and every stratum is used
//!   once, in an order shuffled per axis from the seed; a case's point
//!   inside its stratum is drawn from the seed too. A listed axis (or a
//!   range with steps) of m values gives each value about N/m cases; a
//!   range without steps is sampled continuously.
//!
//! Both are pure functions of the study file, so every machine computes
//! the same cases, and a shard is a subset of them.

use toml::Value;

use crate::StudyError;
use crate::axis::Axis;

/// The most cases a study may have: 10⁷ (about 1.4 hours at 2000 cases/s
/// on one machine). A run and a merge hold their rows in memory (about
/// 200 bytes each), so this bounds them to a few GB; a larger study is
/// several studies.
pub const MAX_CASES: u64 = 10_000_000;
/// The most samples of a Latin hypercube: as many as cases (its per-axis
/// orders take 4 bytes a sample and axis).
pub const MAX_SAMPLES: u64 = MAX_CASES;

/// How cases are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Design {
    /// Every combination.
    Full,
    /// A Latin hypercube of `samples` cases.
    LatinHypercube {
        /// The number of cases.
        samples: u64,
        /// The seed of the shuffles and the points in the strata.
        seed: u64,
    },
}

/// The cases of a study.
#[derive(Debug, Clone, PartialEq)]
pub struct Cases {
    axes: Vec<Axis>,
    plan: Plan,
}

#[derive(Debug, Clone, PartialEq)]
enum Plan {
    Full { count: u64 },
    Hypercube { seed: u64, strata: Vec<Vec<u32>> },
}

impl Cases {
    /// The cases of `axes` under `design`; a full factorial beyond
    /// [`MAX_CASES`] is refused.
    pub fn new(axes: Vec<Axis>, design: Design) -> Result<Cases, StudyError> {
        let plan = match design {
            Design::Full => {
                let mut count: u64 = 1;
                for axis in &axes {
                    let n = axis.value_count().expect("a full design has discrete axes") as u64;
                    count = count.saturating_mul(n);
                }
                if count > MAX_CASES {
                    return Err(StudyError::field(
                        "axes",
                        format!(
                            "the full factorial has {} cases; at most {MAX_CASES} \
                             (use fewer values, or design = {{ latin_hypercube = N }})",
                            if count == u64::MAX {
                                "more than 10^19".to_owned()
                            } else {
                                count.to_string()
                            }
                        ),
                    ));
                }
                Plan::Full { count }
            }
            Design::LatinHypercube { samples, seed } => Plan::Hypercube {
                seed,
                strata: (0..axes.len() as u64)
                    .map(|axis| shuffled(samples, mix(seed ^ mix(axis))))
                    .collect(),
            },
        };
        Ok(Cases { axes, plan })
    }

    /// The axes, in the study file's order.
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// How many cases there are.
    pub fn count(&self) -> u64 {
        match &self.plan {
            Plan::Full { count } => *count,
            Plan::Hypercube { strata, .. } => strata.first().map_or(0, |s| s.len() as u64),
        }
    }

    /// The value of each axis in case `case < count()`.
    pub fn values(&self, case: u64) -> Vec<Value> {
        match &self.plan {
            Plan::Full { .. } => {
                let mut rest = case;
                let mut values: Vec<Value> = self
                    .axes
                    .iter()
                    .rev()
                    .map(|axis| {
                        let n = axis.value_count().expect("discrete") as u64;
                        let value = axis.value((rest % n) as usize);
                        rest /= n;
                        value
                    })
                    .collect();
                values.reverse();
                values
            }
            Plan::Hypercube { seed, strata } => {
                let n = strata[0].len() as f64;
                self.axes
                    .iter()
                    .zip(strata)
                    .enumerate()
                    .map(|(j, (axis, order))| {
                        let jitter = unit(mix(mix(seed ^ mix(j as u64)) ^ case));
                        axis.value_at((f64::from(order[case as usize]) + jitter) / n)
                    })
                    .collect()
            }
        }
    }
}

/// SplitMix64's finaliser: a bijection of `u64` that mixes every bit
/// (Steele, Lea & Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014).
fn mix(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A number in `[0, 1)` from 53 bits of `x`.
fn unit(x: u64) -> f64 {
    (x >> 11) as f64 / (1u64 << 53) as f64
}

/// `0..n` in an order shuffled by Fisher–Yates from `state`.
fn shuffled(n: u64, mut state: u64) -> Vec<u32> {
    let mut order: Vec<u32> = (0..n as u32).collect();
    for i in (1..order.len()).rev() {
        state = mix(state);
        // Multiply-shift maps 64 random bits onto 0..=i without a modulo.
        let j = ((u128::from(state) * (i as u128 + 1)) >> 64) as usize;
        order.swap(i, j);
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(key: &str, text: &str) -> Axis {
        let table: toml::Table = format!("x = {text}").parse().unwrap();
        Axis::read(key, &table["x"], true).unwrap()
    }

    #[test]
    fn a_full_design_nests_the_first_axis_outermost() {
        let cases = Cases::new(
            vec![axis("a", "[1, 2]"), axis("b", "[10, 20, 30]")],
            Design::Full,
        )
        .unwrap();
        let all: Vec<Vec<Value>> = (0..cases.count()).map(|i| cases.values(i)).collect();
        let expected: Vec<Vec<Value>> = [1, 2]
            .iter()
            .flat_map(|&a| [10, 20, 30].map(|b| vec![Value::Integer(a), Value::Integer(b)]))
            .collect();
        assert_eq!(all, expected);
    }

    #[test]
    fn a_hypercube_uses_every_stratum_of_every_axis_once() {
        let n = 50;
        let cases = Cases::new(
            vec![
                axis("a", "{ from = 0.0, to = 1.0 }"),
                axis("b", "{ from = 1.0, to = 100.0, scale = \"log\" }"),
            ],
            Design::LatinHypercube {
                samples: n,
                seed: 7,
            },
        )
        .unwrap();
        assert_eq!(cases.count(), n);
        let mut a_strata = vec![0; n as usize];
        let mut b_strata = vec![0; n as usize];
        for case in 0..n {
            let values = cases.values(case);
            let a = values[0].as_float().unwrap();
            let b = values[1].as_float().unwrap();
            a_strata[(a * n as f64) as usize] += 1;
            b_strata[(b.log10() / 2.0 * n as f64) as usize] += 1;
        }
        assert!(a_strata.iter().all(|&k| k == 1), "{a_strata:?}");
        assert!(b_strata.iter().all(|&k| k == 1), "{b_strata:?}");
        let again = Cases::new(
            cases.axes().to_vec(),
            Design::LatinHypercube {
                samples: n,
                seed: 7,
            },
        )
        .unwrap();
        assert_eq!(again.values(13), cases.values(13));
        let other = Cases::new(
            cases.axes().to_vec(),
            Design::LatinHypercube {
                samples: n,
                seed: 8,
            },
        )
        .unwrap();
        assert_ne!(other.values(13), cases.values(13));
    }

    #[test]
    fn shuffles_are_permutations() {
        let mut order = shuffled(1000, 42);
        assert_ne!(order, (0..1000).collect::<Vec<u32>>());
        order.sort_unstable();
        assert_eq!(order, (0..1000).collect::<Vec<u32>>());
    }

    #[test]
    fn too_many_cases_are_refused() {
        let big = axis("a", "{ from = 0.0, to = 1.0, steps = 100000 }");
        let error = Cases::new(vec![big.clone(), big], Design::Full).unwrap_err();
        assert!(
            error
                .to_string()
                .starts_with("axes: the full factorial has 10000000000 cases")
        );
    }
}
