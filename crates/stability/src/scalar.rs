//! The number types the stability conditions are written for, so that one
//! expression of each condition serves every use: plain `f64` for the
//! solver, [`Interval`] and [`Dual`] for proofs, and polynomials in the
//! wheel's spin ([`crate::SpinPoly`]) for the spins that meet a condition.

use std::ops::{Add, Div, Mul, Neg, Sub};

use crate::dual::Dual;
use crate::interval::Interval;

/// Numbers that can be added, subtracted and multiplied.
pub trait Ring:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// The exact value `x`.
    fn from_f64(x: f64) -> Self;
}

/// A [`Ring`] with division and square roots.
pub trait Real: Ring + Div<Output = Self> {
    /// `√x`.
    fn sqrt(self) -> Self;
}

impl Ring for f64 {
    #[inline]
    fn from_f64(x: f64) -> Self {
        x
    }
}

impl Real for f64 {
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
}

impl Ring for Interval {
    #[inline]
    fn from_f64(x: f64) -> Self {
        Interval::point(x)
    }
}

impl Real for Interval {
    #[inline]
    fn sqrt(self) -> Self {
        Interval::sqrt(self)
    }
}

impl<const N: usize> Ring for Dual<N> {
    #[inline]
    fn from_f64(x: f64) -> Self {
        Dual::constant(Interval::point(x))
    }
}

impl<const N: usize> Real for Dual<N> {
    #[inline]
    fn sqrt(self) -> Self {
        Dual::sqrt(self)
    }
}
