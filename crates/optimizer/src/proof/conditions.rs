//! The test of a region through its conditions on the quartic's
//! coefficients ([`crate::requirement::Region::conditions`]): each
//! condition enclosed over a box twice — by evaluating it in interval
//! arithmetic, and by the mean-value form at the box's centre with its
//! gradient enclosed by forward differentiation — the tighter kept.
//! A condition with a scale is divided by it first: the quotient is a
//! dimensionless margin (`η − c` for the Hurwitz condition).

use stability::{Dual, Interval, Real};

use crate::requirement::{Conditions, Region};

use super::QuarticSource;
use super::search::{BoxTest, Cell, Enclosure, PointVerdict};

/// Each condition's value, divided by its scale where it has one (the
/// scale is positive wherever the other conditions hold; where it is not
/// shown positive the quotient is unbounded and proves nothing).
fn normalised<T: Real>(conditions: &Conditions<T>) -> Vec<T> {
    conditions
        .as_slice()
        .iter()
        .map(|c| match c.scale {
            Some(scale) => c.value / scale,
            None => c.value,
        })
        .collect()
}

pub(crate) struct ConditionTest<'a, S: QuarticSource> {
    pub source: &'a S,
    pub region: Region,
    pub strict: u32,
}

impl<'a, S: QuarticSource> ConditionTest<'a, S> {
    pub fn new(source: &'a S, region: Region) -> Self {
        let zero = model::family::Quartic {
            a: [0.0; 5],
            delta3: 0.0,
        };
        let strict =
            region
                .conditions(&zero)
                .as_slice()
                .iter()
                .enumerate()
                .fold(
                    0,
                    |bits, (j, c)| if c.strict { bits | 1 << j } else { bits },
                );
        ConditionTest {
            source,
            region,
            strict,
        }
    }
}

impl<S: QuarticSource> BoxTest for ConditionTest<'_, S> {
    fn enclose(&mut self, cell: &Cell) -> Option<Enclosure> {
        let (cd, cu) = cell.centre();
        let at_centre = self
            .source
            .quartic(Interval::point(cd), Interval::point(cu));
        let over_box = self.source.quartic(
            Dual::<2>::variable(0, cell.delta),
            Dual::variable(1, cell.u),
        );
        let centre = normalised(&self.region.conditions(&at_centre));
        let natural = normalised(&self.region.conditions(&over_box));
        let offsets = [
            cell.delta - Interval::point(cd),
            cell.u - Interval::point(cu),
        ];
        let mut e = Enclosure::new(self.strict);
        for (c, n) in centre.iter().zip(&natural) {
            let g = n.gradient;
            let mean_value = *c + g[0] * offsets[0] + g[1] * offsets[1];
            e.push(n.value.intersect(mean_value).unwrap_or(n.value), g);
        }
        Some(e)
    }

    fn at_point(&mut self, delta: f64, u: f64) -> PointVerdict {
        let q = self
            .source
            .quartic(Interval::point(delta), Interval::point(u));
        let conditions = self.region.conditions(&q);
        let values = normalised(&conditions);
        let mut verdict = PointVerdict::Holds;
        for (c, v) in conditions.as_slice().iter().zip(values) {
            let (fails, holds) = if c.strict {
                (v.hi <= 0.0, v.lo > 0.0)
            } else {
                (v.hi < 0.0, v.lo >= 0.0)
            };
            if fails {
                return PointVerdict::Fails;
            }
            if !holds {
                verdict = PointVerdict::Unknown;
            }
        }
        verdict
    }
}
