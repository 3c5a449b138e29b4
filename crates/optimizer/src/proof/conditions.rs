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
fn normalised<T: Real>(conditions: &Conditions<T>) -> impl Iterator<Item = T> + '_ {
    conditions.as_slice().iter().map(|c| match c.scale {
        Some(scale) => c.value / scale,
        None => c.value,
    })
}

/// The conditions' verdict at a point, in interval arithmetic.
fn verdict_of(conditions: &Conditions<Interval>) -> PointVerdict {
    let mut verdict = PointVerdict::Holds;
    for (c, v) in conditions.as_slice().iter().zip(normalised(conditions)) {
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

pub(crate) struct ConditionTest<'a, S: QuarticSource> {
    pub source: &'a S,
    pub region: Region,
    pub strict: u32,
    /// The verdict at the centre of the last box enclosed, which the
    /// search asks for next.
    centre: Option<((f64, f64), PointVerdict)>,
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
            centre: None,
        }
    }
}

impl<S: QuarticSource> BoxTest for ConditionTest<'_, S> {
    fn enclose(&mut self, cell: &Cell) -> Option<Enclosure> {
        let (cd, cu) = cell.centre();
        let at_centre = self
            .source
            .quartic(Interval::point(cd), Interval::point(cu));
        let centre = self.region.conditions(&at_centre);
        self.centre = Some(((cd, cu), verdict_of(&centre)));
        let offsets = [
            cell.delta - Interval::point(cd),
            cell.u - Interval::point(cu),
        ];
        let mut e = Enclosure::new(self.strict);
        let mut push = |c: Interval, n: Interval, g: [Interval; 2]| {
            let mean_value = c + g[0] * offsets[0] + g[1] * offsets[1];
            e.push(n.intersect(mean_value).unwrap_or(n), g);
        };
        if cell.u.lo == cell.u.hi {
            // On a cable limit only δ varies: half the derivatives to carry.
            let over_edge = self.source.quartic(cell.delta, Dual::<1>::from(cell.u));
            let natural = self.region.conditions(&over_edge);
            for (c, n) in normalised(&centre).zip(normalised(&natural)) {
                push(c, n.value, [n.gradient[0], Interval::point(0.0)]);
            }
        } else {
            let over_box = self
                .source
                .quartic(cell.delta, Dual::<2>::variable(1, cell.u));
            let natural = self.region.conditions(&over_box);
            for (c, n) in normalised(&centre).zip(normalised(&natural)) {
                push(c, n.value, n.gradient);
            }
        }
        Some(e)
    }

    fn at_point(&mut self, delta: f64, u: f64) -> PointVerdict {
        if let Some((at, verdict)) = self.centre.take()
            && at == (delta, u)
        {
            return verdict;
        }
        let q = self
            .source
            .quartic(Interval::point(delta), Interval::point(u));
        verdict_of(&self.region.conditions(&q))
    }
}
