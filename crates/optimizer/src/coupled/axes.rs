//! The spin axes the sizing may choose from, and the design coordinates:
//! the radius and the free tilt angles, each mapped onto `[0, 1]`.
//!
//! The motion is the same for `±a` and for `±b`: turning `ez` (or `ex`)
//! round flips the signs of `hz`, `Ixz` and `Iyz` (or `hx`, `Ixy` and
//! `Ixz`), and the coupled polynomial depends on them only through `hz²`,
//! `α²`, `αγ` and `β²` (see [`model::coupled`]); a box is the same seen in
//! a mirror. So each angle is searched by its magnitude, over the
//! magnitudes its range allows, and given the sign that lies in the range.

use model::SpinAxis;

use crate::problem::{AxisBounds, Range};

/// Design coordinates, each in `[0, 1]`: the radius between its least
/// and the largest that fits at the axis, then the magnitudes of the tilt
/// toward yaw and toward roll within their allowed ranges.
pub(crate) type Coords = [f64; 3];

/// Index of the radius in [`Coords`].
pub(crate) const RADIUS: usize = 0;

/// One tilt angle: its allowed range and the magnitudes in it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Angle {
    range: Range,
    least: f64,
    most: f64,
}

impl Angle {
    fn new(range: Range) -> Self {
        let (least, most) = if range.lo >= 0.0 {
            (range.lo, range.hi)
        } else if range.hi <= 0.0 {
            (-range.hi, -range.lo)
        } else {
            (0.0, range.hi.max(-range.lo))
        };
        Angle { range, least, most }
    }

    fn free(&self) -> bool {
        self.most > self.least
    }

    /// The angle at coordinate `c`: its magnitude, with the sign that is in
    /// the range.
    fn at(&self, c: f64) -> f64 {
        let magnitude = self.least + c * (self.most - self.least);
        if self.range.lo <= magnitude && magnitude <= self.range.hi {
            magnitude
        } else {
            -magnitude
        }
    }

    /// Whether the angle at `c` is at an end of its range.
    fn at_limit(&self, c: f64) -> bool {
        let angle = self.at(c);
        let close = |end: f64| (angle - end).abs() <= 1e-9 * (1.0 + end.abs());
        self.free() && (close(self.range.lo) || close(self.range.hi))
    }
}

/// The axes allowed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum AxisSpace {
    /// One axis.
    Fixed(SpinAxis),
    /// Tilt angles to choose.
    Tilt { yaw: Angle, roll: Angle },
}

impl AxisSpace {
    pub fn new(bounds: &AxisBounds) -> Self {
        match *bounds {
            AxisBounds::Pitch => AxisSpace::Fixed(SpinAxis::Pitch),
            AxisBounds::Fixed(axis) => AxisSpace::Fixed(axis),
            AxisBounds::Tilt {
                tilt_to_yaw,
                tilt_to_roll,
            } => AxisSpace::Tilt {
                yaw: Angle::new(tilt_to_yaw),
                roll: Angle::new(tilt_to_roll),
            },
        }
    }

    /// The coordinates the search moves: the radius, and each free angle.
    pub fn free(&self) -> Vec<usize> {
        let mut free = vec![RADIUS];
        if let AxisSpace::Tilt { yaw, roll } = self {
            if yaw.free() {
                free.push(1);
            }
            if roll.free() {
                free.push(2);
            }
        }
        free
    }

    /// The axis at `coords`.
    pub fn axis(&self, coords: &Coords) -> SpinAxis {
        match *self {
            AxisSpace::Fixed(axis) => axis,
            AxisSpace::Tilt { yaw, roll } => SpinAxis::Tilt {
                tilt_to_yaw: yaw.at(coords[1]),
                tilt_to_roll: roll.at(coords[2]),
            },
        }
    }

    /// Whether the tilt toward yaw and toward roll at `coords` are at an end
    /// of their ranges.
    pub fn at_limits(&self, coords: &Coords) -> (bool, bool) {
        match self {
            AxisSpace::Fixed(_) => (false, false),
            AxisSpace::Tilt { yaw, roll } => (yaw.at_limit(coords[1]), roll.at_limit(coords[2])),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn magnitudes_fold_into_the_range_and_keep_its_sign() {
        let both = Angle::new(Range {
            lo: -10.0,
            hi: 30.0,
        });
        assert_eq!((both.least, both.most), (0.0, 30.0));
        assert_eq!(both.at(0.5), 15.0);
        let negative = Angle::new(Range {
            lo: -40.0,
            hi: -20.0,
        });
        assert_eq!(negative.at(0.0), -20.0);
        assert_eq!(negative.at(1.0), -40.0);
        assert!(negative.at_limit(1.0) && !negative.at_limit(0.5));
        let wide_below = Angle::new(Range { lo: -50.0, hi: 5.0 });
        assert_eq!(wide_below.at(1.0), -50.0);
        assert_eq!(wide_below.at(0.05), 2.5);
        assert!(!Angle::new(Range { lo: 7.0, hi: 7.0 }).free());
    }
}
