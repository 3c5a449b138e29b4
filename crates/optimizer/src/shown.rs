//! Numbers as messages and terminal text show them: never hundreds of
//! digits. Rust writes `1e300` as 301 digits with `{}` and `5e-324` as 324
//! zeros and a 5; these formatters switch to exponent notation outside
//! [`PLAIN_RANGE`], so that every message stays one readable line.
//!
//! ```
//! use slungwheel_optimizer::shown::{Rounded, Shown};
//! assert_eq!(Shown(0.35).to_string(), "0.35");
//! assert_eq!(Shown(1e308).to_string(), "1e308");
//! assert_eq!(Shown(5e-324).to_string(), "5e-324");
//! assert_eq!(Rounded(171.42857, 2).to_string(), "171.43");
//! assert_eq!(Rounded(-1.5e300, 2).to_string(), "-1.50e300");
//! assert_eq!(format!("{:>9}", Rounded(1.0, 2)), "     1.00");
//! ```

use std::fmt;
use std::ops::Range;

/// Magnitudes written without an exponent: from 10⁻⁴ (`0.0001` is still
/// short) up to 10¹⁶ (where an `f64` stops holding every integer).
pub const PLAIN_RANGE: Range<f64> = 1e-4..1e16;

fn plain(x: f64) -> bool {
    x == 0.0 || PLAIN_RANGE.contains(&x.abs())
}

/// A number exactly as given (the shortest text that reads back to it),
/// with an exponent when it is huge or tiny. For echoing what the user
/// wrote, e.g. `--radius: 1e308 ft does not fit in the box`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shown(pub f64);

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let text = if plain(self.0) || !self.0.is_finite() {
            format!("{}", self.0)
        } else {
            format!("{:e}", self.0)
        };
        f.pad(&text)
    }
}

/// A computed number with a fixed count of decimals (`Rounded(x, 6)` reads
/// like `{:.6}`; a tiny number is then short, `0.000000`), or as many
/// decimals of the mantissa when it is too large to write out (from
/// [`PLAIN_RANGE`]'s upper end). Width and alignment flags apply to the
/// whole text.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rounded(pub f64, pub usize);

impl fmt::Display for Rounded {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Rounded(x, decimals) = *self;
        let text = if x.abs() < PLAIN_RANGE.end || !x.is_finite() {
            format!("{x:.decimals$}")
        } else {
            format!("{x:.decimals$e}")
        };
        f.pad(&text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_number_is_written_out_in_hundreds_of_digits() {
        for x in [
            f64::MAX,
            -f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            1e16,
            1.5e-5,
            123_456.789,
            0.0,
        ] {
            for text in [Shown(x).to_string(), Rounded(x, 6).to_string()] {
                assert!(text.len() <= 24, "{x:e} shown as {text}");
            }
            // Shown is exact: it reads back to the same number.
            assert_eq!(Shown(x).to_string().parse::<f64>().unwrap(), x);
        }
    }

    #[test]
    fn plain_numbers_stay_plain() {
        assert_eq!(Shown(10_000.0).to_string(), "10000");
        assert_eq!(Shown(0.0001).to_string(), "0.0001");
        assert_eq!(Shown(0.00001).to_string(), "1e-5");
        assert_eq!(Shown(f64::NEG_INFINITY).to_string(), "-inf");
        assert_eq!(Shown(f64::NAN).to_string(), "NaN");
        assert_eq!(Rounded(0.004029, 6).to_string(), "0.004029");
        assert_eq!(Rounded(-4.4e-16, 6).to_string(), "-0.000000");
        assert_eq!(Rounded(5e-324, 2).to_string(), "0.00");
        assert_eq!(Rounded(1e16, 1).to_string(), "1.0e16");
        assert_eq!(Rounded(f64::NEG_INFINITY, 6).to_string(), "-inf");
        assert_eq!(format!("{:<6}|", Shown(1.5)), "1.5   |");
    }
}
