//! Numbers and designs for people to read, shared by the messages, the
//! table and the plots. Files for scripts keep full precision instead.

use model::{Units, Wheel};

/// `x` rounded to `digits` significant digits, without trailing zeros;
/// scientific notation only where the plain form would be unreadable.
pub(crate) fn significant(x: f64, digits: u32) -> String {
    if x == 0.0 {
        return "0".to_owned();
    }
    if x.is_nan() {
        return "NaN".to_owned();
    }
    if x.is_infinite() {
        return if x > 0.0 { "∞" } else { "-∞" }.to_owned();
    }
    let digits = digits.max(1) as i32;
    let magnitude = x.abs().log10().floor() as i32;
    if !(-4..9).contains(&magnitude) {
        let precision = (digits - 1) as usize;
        return format!("{x:.precision$e}");
    }
    let step = 10f64.powi(magnitude + 1 - digits);
    let rounded = (x / step).round() * step;
    let decimals = (digits - 1 - magnitude).max(0) as usize;
    let plain = format!("{rounded:.decimals$}");
    if plain.contains('.') {
        plain.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        plain
    }
}

/// Three significant digits with a typographic minus, for sentences.
pub(crate) fn prose(x: f64) -> String {
    significant(x, 3).replace('-', "\u{2212}")
}

/// `r 3.5 ft, ω1 171 rad/s, tip 600 ft/s`.
pub(crate) fn wheel_geometry(units: Units, wheel: &Wheel) -> String {
    format!(
        "r {} {}, ω1 {} rad/s, tip {} {}",
        prose(wheel.radius),
        units.length(),
        prose(wheel.spin),
        prose(wheel.tip_speed()),
        units.speed()
    )
}

/// Splits `text` at spaces into lines of at most `width` characters (a
/// longer word gets a line of its own): SVG text does not wrap itself.
pub(crate) fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split_whitespace() {
        match lines.last_mut() {
            Some(line) if line.chars().count() + 1 + word.chars().count() <= width => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_owned()),
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(significant(-0.5312, 3), "-0.531");
        assert_eq!(significant(0.03, 3), "0.03");
        assert_eq!(significant(0.1, 3), "0.1");
        assert_eq!(significant(171.43, 3), "171");
        assert_eq!(significant(2000.0, 3), "2000");
        assert_eq!(significant(999.7, 3), "1000");
        assert_eq!(significant(0.09996, 3), "0.1");
        assert_eq!(significant(391_234.0, 3), "391000");
        assert_eq!(significant(1.234e-7, 3), "1.23e-7");
        assert_eq!(significant(0.0, 3), "0");
        assert_eq!(significant(f64::INFINITY, 3), "∞");
        assert_eq!(prose(-0.53), "\u{2212}0.53");
    }

    #[test]
    fn wrapping_keeps_words_whole() {
        assert_eq!(
            wrap("the shortest stable cable is 51.6 ft", 12),
            ["the shortest", "stable cable", "is 51.6 ft"]
        );
        assert_eq!(wrap("unbreakable", 4), ["unbreakable"]);
    }
}
