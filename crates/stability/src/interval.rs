//! Interval arithmetic that never rounds towards a false claim.
//!
//! An [`Interval`] `[lo, hi]` stands for an unknown real number known to lie
//! in it. Every operation returns an interval that contains every exact
//! result of the operation on members of its operands: each end of a
//! product, quotient or square root is computed rounded to nearest and
//! moved one ulp outwards (`f64::next_up` / `next_down`), which covers the
//! half-ulp rounding error. Sums are sharper: Knuth's TwoSum recovers their
//! rounding error exactly, so an end moves only when the sum was inexact
//! in that direction and exact cancellations stay exact — `0.3 − 0.3` is
//! `[0, 0]`, as is a product with an exact zero, so a stability condition
//! with a factor that vanishes exactly (a box with `Cnβ = 0`) is exactly
//! zero, not a rounding error of either sign. Near underflow both ends
//! move; infinities and NaN widen to the whole line, which is never a
//! false claim.

use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A closed interval of reals, `lo <= hi`, possibly unbounded.
#[derive(Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

impl fmt::Debug for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{:e}, {:e}]", self.lo, self.hi)
    }
}

/// Below this magnitude a product's rounding error may itself be rounded
/// (subnormal), so the error-free transformation cannot be trusted.
const TINY: f64 = 1e-290;

/// The largest double that is at most the exact value `x + err`, where `x`
/// is a rounded result and `err` has the sign of its rounding error.
#[inline]
fn down(x: f64, err: f64) -> f64 {
    if x.is_nan() || x == f64::NEG_INFINITY {
        return f64::NEG_INFINITY;
    }
    if x == f64::INFINITY {
        // Overflow: the exact value is beyond the largest double.
        return f64::MAX;
    }
    if x.abs() < TINY || err.is_nan() {
        return x.next_down();
    }
    if err < 0.0 { x.next_down() } else { x }
}

/// The smallest double that is at least the exact value `x + err`.
#[inline]
fn up(x: f64, err: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        return f64::INFINITY;
    }
    if x == f64::NEG_INFINITY {
        return f64::MIN;
    }
    if x.abs() < TINY || err.is_nan() {
        return x.next_up();
    }
    if err > 0.0 { x.next_up() } else { x }
}

/// `a + b` and its exact rounding error (TwoSum).
#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    let err = (a - (s - bb)) + (b - bb);
    (s, err)
}

/// Sums are exact in the subnormal range too, so only the sign of TwoSum's
/// error decides.
#[inline]
fn add_down(a: f64, b: f64) -> f64 {
    let (s, e) = two_sum(a, b);
    if s.is_finite() && e.is_finite() {
        if e < 0.0 { s.next_down() } else { s }
    } else {
        down(s, e)
    }
}

#[inline]
fn add_up(a: f64, b: f64) -> f64 {
    let (s, e) = two_sum(a, b);
    if s.is_finite() && e.is_finite() {
        if e > 0.0 { s.next_up() } else { s }
    } else {
        up(s, e)
    }
}

#[inline]
fn mul_down(a: f64, b: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        return 0.0;
    }
    down(a * b, -1.0)
}

#[inline]
fn mul_up(a: f64, b: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        return 0.0;
    }
    up(a * b, 1.0)
}

#[inline]
fn div_down(a: f64, b: f64) -> f64 {
    if a == 0.0 {
        return 0.0;
    }
    let q = a / b;
    if q.is_infinite() && a.is_finite() && b != 0.0 {
        return if q > 0.0 { f64::MAX } else { q };
    }
    down(q, -1.0)
}

#[inline]
fn div_up(a: f64, b: f64) -> f64 {
    if a == 0.0 {
        return 0.0;
    }
    let q = a / b;
    if q.is_infinite() && a.is_finite() && b != 0.0 {
        return if q < 0.0 { f64::MIN } else { q };
    }
    up(q, 1.0)
}

impl Interval {
    /// Every real number.
    pub const ENTIRE: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    /// The interval `[lo, hi]`.
    ///
    /// # Panics
    /// If `lo > hi` or either end is NaN.
    #[track_caller]
    pub fn new(lo: f64, hi: f64) -> Self {
        assert!(lo <= hi, "an interval needs lo <= hi, not [{lo}, {hi}]");
        Interval { lo, hi }
    }

    /// The exact number `x` (NaN becomes [`Interval::ENTIRE`]).
    #[inline]
    pub fn point(x: f64) -> Self {
        if x.is_nan() {
            Interval::ENTIRE
        } else {
            Interval { lo: x, hi: x }
        }
    }

    /// The smallest interval holding both `a` and `b`.
    pub fn hull(self, other: Interval) -> Interval {
        Interval {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
        }
    }

    /// The common part of two intervals, or `None` when they are disjoint.
    pub fn intersect(self, other: Interval) -> Option<Interval> {
        let (lo, hi) = (self.lo.max(other.lo), self.hi.min(other.hi));
        (lo <= hi).then_some(Interval { lo, hi })
    }

    /// The interval times the number `x`.
    #[inline]
    pub fn times(self, x: f64) -> Interval {
        let (lo, hi) = if x >= 0.0 {
            (mul_down(self.lo, x), mul_up(self.hi, x))
        } else {
            (mul_down(self.hi, x), mul_up(self.lo, x))
        };
        Interval {
            lo: if lo.is_nan() { f64::NEG_INFINITY } else { lo },
            hi: if hi.is_nan() { f64::INFINITY } else { hi },
        }
    }

    /// The largest magnitude of a member, `max(|lo|, |hi|)`.
    pub fn mag(self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    /// `hi − lo`, rounded up.
    pub fn width(self) -> f64 {
        add_up(self.hi, -self.lo)
    }

    /// The midpoint, rounded (a member of the interval when it is bounded).
    pub fn mid(self) -> f64 {
        if self.lo == self.hi {
            return self.lo;
        }
        let m = 0.5 * self.lo + 0.5 * self.hi;
        m.clamp(self.lo, self.hi)
    }

    /// Whether `x` lies in the interval.
    pub fn contains(self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// Whether every member is `> 0`.
    pub fn is_positive(self) -> bool {
        self.lo > 0.0
    }

    /// `x²`, tighter than `x · x` when the interval straddles 0.
    pub fn square(self) -> Interval {
        if self.lo >= 0.0 {
            Interval {
                lo: mul_down(self.lo, self.lo),
                hi: mul_up(self.hi, self.hi),
            }
        } else if self.hi <= 0.0 {
            Interval {
                lo: mul_down(self.hi, self.hi),
                hi: mul_up(self.lo, self.lo),
            }
        } else {
            let m = self.lo.abs().max(self.hi);
            Interval {
                lo: 0.0,
                hi: mul_up(m, m),
            }
        }
    }

    /// `√x` over the members `>= 0` (the square root is not defined below).
    pub fn sqrt(self) -> Interval {
        let root_down = |x: f64| if x <= 0.0 { 0.0 } else { down(x.sqrt(), -1.0) };
        let root_up = |x: f64| if x <= 0.0 { 0.0 } else { up(x.sqrt(), 1.0) };
        Interval {
            lo: root_down(self.lo),
            hi: root_up(self.hi),
        }
    }
}

impl Add for Interval {
    type Output = Interval;
    #[inline]
    fn add(self, b: Interval) -> Interval {
        Interval {
            lo: add_down(self.lo, b.lo),
            hi: add_up(self.hi, b.hi),
        }
    }
}

impl Sub for Interval {
    type Output = Interval;
    #[inline]
    fn sub(self, b: Interval) -> Interval {
        Interval {
            lo: add_down(self.lo, -b.hi),
            hi: add_up(self.hi, -b.lo),
        }
    }
}

impl Neg for Interval {
    type Output = Interval;
    #[inline]
    fn neg(self) -> Interval {
        Interval {
            lo: -self.hi,
            hi: -self.lo,
        }
    }
}

impl Mul for Interval {
    type Output = Interval;
    #[inline]
    fn mul(self, b: Interval) -> Interval {
        let a = self;
        // By the signs of the ends, two products suffice but where both
        // operands straddle zero.
        let (lo, hi) = if a.lo >= 0.0 {
            if b.lo >= 0.0 {
                (mul_down(a.lo, b.lo), mul_up(a.hi, b.hi))
            } else if b.hi <= 0.0 {
                (mul_down(a.hi, b.lo), mul_up(a.lo, b.hi))
            } else {
                (mul_down(a.hi, b.lo), mul_up(a.hi, b.hi))
            }
        } else if a.hi <= 0.0 {
            if b.lo >= 0.0 {
                (mul_down(a.lo, b.hi), mul_up(a.hi, b.lo))
            } else if b.hi <= 0.0 {
                (mul_down(a.hi, b.hi), mul_up(a.lo, b.lo))
            } else {
                (mul_down(a.lo, b.hi), mul_up(a.lo, b.lo))
            }
        } else if b.lo >= 0.0 {
            (mul_down(a.lo, b.hi), mul_up(a.hi, b.hi))
        } else if b.hi <= 0.0 {
            (mul_down(a.hi, b.lo), mul_up(a.lo, b.lo))
        } else {
            (
                mul_down(a.lo, b.hi).min(mul_down(a.hi, b.lo)),
                mul_up(a.lo, b.lo).max(mul_up(a.hi, b.hi)),
            )
        };
        // NaN ends (from ∞ · 0 inside an unbounded operand) mean "unknown".
        Interval {
            lo: if lo.is_nan() { f64::NEG_INFINITY } else { lo },
            hi: if hi.is_nan() { f64::INFINITY } else { hi },
        }
    }
}

impl Div for Interval {
    type Output = Interval;
    #[inline]
    fn div(self, b: Interval) -> Interval {
        let a = self;
        if b.lo <= 0.0 && b.hi >= 0.0 {
            return Interval::ENTIRE;
        }
        let lo = div_down(a.lo, b.lo)
            .min(div_down(a.lo, b.hi))
            .min(div_down(a.hi, b.lo))
            .min(div_down(a.hi, b.hi));
        let hi = div_up(a.lo, b.lo)
            .max(div_up(a.lo, b.hi))
            .max(div_up(a.hi, b.lo))
            .max(div_up(a.hi, b.hi));
        Interval { lo, hi }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Exact rational arithmetic on f64 values, as an independent oracle:
    /// every finite double is m·2^e, so sums and products of two of them
    /// are exact in i128 arithmetic after aligning exponents (for the
    /// moderate magnitudes the property test draws).
    fn exact(x: f64) -> (i128, i32) {
        if x == 0.0 {
            return (0, 0);
        }
        let bits = x.to_bits();
        let sign = if bits >> 63 == 1 { -1 } else { 1 };
        let exponent = ((bits >> 52) & 0x7ff) as i32;
        let mantissa = (bits & ((1 << 52) - 1)) as i128 | (1 << 52);
        (sign * mantissa, exponent - 1075)
    }

    /// Compares the exact value m·2^e with the double y: −1, 0 or 1.
    fn compare(m: i128, e: i32, y: f64) -> i32 {
        let (my, ey) = exact(y);
        let shift = e.min(ey);
        let a = m << (e - shift);
        let b = my << (ey - shift);
        (a > b) as i32 - (a < b) as i32
    }

    fn encloses_sum(a: f64, b: f64, i: Interval) -> bool {
        let ((ma, ea), (mb, eb)) = (exact(a), exact(b));
        let e = ea.min(eb);
        let m = (ma << (ea - e)) + (mb << (eb - e));
        compare(m, e, i.lo) >= 0 && compare(m, e, i.hi) <= 0
    }

    fn encloses_product(a: f64, b: f64, i: Interval) -> bool {
        let ((ma, ea), (mb, eb)) = (exact(a), exact(b));
        let (m, e) = (ma * mb, ea + eb);
        compare(m, e, i.lo) >= 0 && compare(m, e, i.hi) <= 0
    }

    fn moderate() -> impl Strategy<Value = f64> {
        prop_oneof![
            (-1e3f64..1e3),
            (-4.0f64..4.0).prop_map(|x| x / 3.0),
            Just(0.1),
            Just(-0.3),
        ]
    }

    proptest! {
        #[test]
        fn sums_and_products_enclose_the_exact_result(a in moderate(), b in moderate()) {
            let (x, y) = (Interval::point(a), Interval::point(b));
            prop_assert!(encloses_sum(a, b, x + y));
            prop_assert!(encloses_sum(a, -b, x - y));
            prop_assert!(encloses_product(a, b, x * y));
            // One ulp at most on each side.
            let s = x + y;
            prop_assert!(s.lo == s.hi || s.lo.next_up() == s.hi);
            let p = x * y;
            prop_assert!(p.lo == p.hi || p.lo.next_up().next_up() >= p.hi);
        }

        #[test]
        fn products_of_intervals_enclose_every_product_of_members(
            a in -4.0f64..4.0, wa in 0.0f64..3.0, b in -4.0f64..4.0, wb in 0.0f64..3.0,
            s in 0.0f64..1.0, t in 0.0f64..1.0,
        ) {
            let (x, y) = (Interval::new(a, a + wa), Interval::new(b, b + wb));
            let p = x * y;
            let (u, v) = (a + s * wa, b + t * wb);
            prop_assert!(p.contains(u * v), "{x:?} · {y:?} = {p:?} misses {}", u * v);
            // Tight: the ends are products of ends, within an ulp.
            let ends = [a * b, a * (b + wb), (a + wa) * b, (a + wa) * (b + wb)];
            let (lo, hi) = ends.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &e| (l.min(e), h.max(e)));
            prop_assert!(p.lo.next_up() >= lo && p.hi.next_down() <= hi, "{p:?} vs [{lo}, {hi}]");
        }

        #[test]
        fn quotients_and_roots_enclose(a in 0.001f64..1e3, b in 0.001f64..1e3) {
            let q = Interval::point(a) / Interval::point(b);
            // b > 0, so a/b ∈ [lo, hi] ⇔ lo·b <= a <= hi·b, checked exactly.
            prop_assert!(product_le(q.lo, b, a) && product_ge(q.hi, b, a), "{q:?}");
            let r = Interval::point(a).sqrt();
            prop_assert!(product_le(r.lo, r.lo, a) && product_ge(r.hi, r.hi, a), "{r:?}");
        }
    }

    /// Whether the exact product `x·y` is `<= z`.
    fn product_le(x: f64, y: f64, z: f64) -> bool {
        let ((mx, ex), (my, ey)) = (exact(x), exact(y));
        compare(mx * my, ex + ey, z) <= 0
    }

    /// Whether the exact product `x·y` is `>= z`.
    fn product_ge(x: f64, y: f64, z: f64) -> bool {
        let ((mx, ex), (my, ey)) = (exact(x), exact(y));
        compare(mx * my, ex + ey, z) >= 0
    }

    #[test]
    fn exact_cancellations_and_zeros_stay_exact() {
        let x = Interval::point(0.3);
        assert_eq!(x - x, Interval::point(0.0));
        assert_eq!(
            Interval::point(0.0) * Interval::point(4.0),
            Interval::point(0.0)
        );
        assert_eq!(
            Interval::point(0.0) / Interval::point(4.0),
            Interval::point(0.0)
        );
        // Products are widened by one ulp each way, exact or not.
        let p = Interval::point(1.5) * Interval::point(4.0);
        assert!(p.lo.next_up() == 6.0 && p.hi.next_down() == 6.0, "{p:?}");
        // 0.1 + 0.2 is inexact: the enclosure is two neighbouring doubles.
        let s = Interval::point(0.1) + Interval::point(0.2);
        assert!(s.lo < s.hi && s.lo.next_up() == s.hi);
    }

    #[test]
    fn signs_and_division_by_an_interval_holding_zero() {
        let x = Interval::new(-2.0, 3.0);
        let y = Interval::new(-1.0, 4.0);
        let p = x * y;
        assert!(p.lo.next_up() == -8.0 && p.hi.next_down() == 12.0, "{p:?}");
        let q = x.square();
        assert!(q.lo == 0.0 && q.hi.next_down() == 9.0, "{q:?}");
        assert_eq!(Interval::point(1.0) / y, Interval::ENTIRE);
        assert_eq!(-x, Interval::new(-3.0, 2.0));
    }

    #[test]
    fn overflow_and_nan_never_give_a_false_bound() {
        let big = Interval::point(f64::MAX);
        let s = big + big;
        assert_eq!(s.lo, f64::MAX);
        assert_eq!(s.hi, f64::INFINITY);
        assert_eq!(Interval::point(f64::NAN), Interval::ENTIRE);
        let tiny = Interval::point(1e-300) * Interval::point(1e-300);
        assert!(tiny.lo <= 0.0);
        assert!(tiny.hi > 0.0);
    }
}
