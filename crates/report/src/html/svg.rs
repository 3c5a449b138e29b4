//! Just enough SVG for the report's own figures: a plotting frame with
//! ticked axes, and text escaped for markup. The report's figures need
//! attributes on their elements (`data-point`, classes, titles), which
//! plotters cannot give them.

use std::fmt::Write as _;

use crate::text::significant;

/// `text` with the five markup characters escaped, for element content
/// and attribute values alike.
pub(crate) fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// A pixel coordinate rounded to a whole pixel.
pub(crate) fn pixel(v: f64) -> i32 {
    v.round() as i32
}

/// One axis: data from `lo` to `hi` (linear, or logarithmic with `lo > 0`)
/// onto pixels from `from` to `to`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Axis {
    pub lo: f64,
    pub hi: f64,
    pub log: bool,
    pub from: f64,
    pub to: f64,
}

impl Axis {
    /// A linear axis over `[lo, hi]`, widened when empty.
    pub fn linear(lo: f64, hi: f64, from: f64, to: f64) -> Axis {
        let (lo, hi) = if hi > lo {
            (lo, hi)
        } else {
            let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
            (lo - pad, hi + pad)
        };
        Axis {
            lo,
            hi,
            log: false,
            from,
            to,
        }
    }

    /// A logarithmic axis over `[lo, hi]`, both positive.
    pub fn logarithmic(lo: f64, hi: f64, from: f64, to: f64) -> Axis {
        Axis {
            lo,
            hi: if hi > lo { hi } else { 2.0 * lo },
            log: true,
            from,
            to,
        }
    }

    /// Where `value` goes, in pixels.
    pub fn at(&self, value: f64) -> f64 {
        let fraction = if self.log {
            (value / self.lo).ln() / (self.hi / self.lo).ln()
        } else {
            (value - self.lo) / (self.hi - self.lo)
        };
        self.from + fraction * (self.to - self.from)
    }

    /// Round values inside the axis to label: steps of 1, 2 or 5 times a
    /// power of ten (at most about six ticks); decades, with 2 and 5 when
    /// fewer than three decades show, on a log axis.
    pub fn ticks(&self) -> Vec<f64> {
        let inside = |v: &f64| *v >= self.lo - 1e-9 * self.lo.abs() && *v <= self.hi * (1.0 + 1e-9);
        if self.log {
            let decades = self.lo.log10().floor() as i32..=self.hi.log10().ceil() as i32;
            let with = |digits: &[f64]| -> Vec<f64> {
                decades
                    .clone()
                    .flat_map(|p| digits.iter().map(move |d| d * 10f64.powi(p)))
                    .filter(inside)
                    .collect()
            };
            let plain = with(&[1.0]);
            if plain.len() >= 3 {
                plain
            } else {
                with(&[1.0, 2.0, 5.0])
            }
        } else {
            let raw = (self.hi - self.lo) / 6.0;
            let power = 10f64.powf(raw.log10().floor());
            let step = [1.0, 2.0, 5.0, 10.0]
                .iter()
                .map(|m| m * power)
                .find(|&s| s >= raw)
                .unwrap_or(10.0 * power);
            let first = (self.lo / step).ceil() as i64;
            let last = (self.hi / step).floor() as i64;
            (first..=last).map(|k| k as f64 * step).collect()
        }
    }
}

/// A plot area in an SVG of `width × height` pixels, with its two axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame {
    pub width: u32,
    pub height: u32,
    pub x: Axis,
    pub y: Axis,
}

/// Space around the plot area, in pixels: left for the y labels, bottom for the x labels.
pub(crate) const LEFT: f64 = 64.0;
pub(crate) const RIGHT: f64 = 16.0;
pub(crate) const TOP: f64 = 28.0;
pub(crate) const BOTTOM: f64 = 44.0;

impl Frame {
    /// The pixel ranges of the plot area inside `width × height`, for
    /// building axes: `(left, right, bottom, top)`.
    pub fn area(width: u32, height: u32) -> (f64, f64, f64, f64) {
        (LEFT, width as f64 - RIGHT, height as f64 - BOTTOM, TOP)
    }

    /// `(x, y)` in whole pixels: formatting integers is several times
    /// cheaper than formatting decimals, and a pixel is fine enough.
    pub fn at(&self, x: f64, y: f64) -> (i32, i32) {
        (pixel(self.x.at(x)), pixel(self.y.at(y)))
    }

    /// Opens the `<svg>` and draws the title, the box, the ticks with their
    /// labels and the axis names; the caller adds the data and closes it
    /// with `</svg>`.
    pub fn open(&self, class: &str, title: &str, x_name: &str, y_name: &str) -> String {
        let (w, h) = (self.width, self.height);
        let (left, right, bottom, top) = Frame::area(w, h);
        let mut svg = format!(
            "<svg class=\"{class}\" viewBox=\"0 0 {w} {h}\" width=\"{w}\" height=\"{h}\" \
             role=\"img\">\
             <text class=\"title\" x=\"{}\" y=\"18\">{}</text>\
             <rect class=\"area\" x=\"{left}\" y=\"{top}\" width=\"{}\" height=\"{}\"/>",
            left,
            escape(title),
            right - left,
            bottom - top
        );
        for tick in self.x.ticks() {
            let x = pixel(self.x.at(tick));
            let _ = write!(
                svg,
                "<line class=\"grid\" x1=\"{x}\" y1=\"{top}\" x2=\"{x}\" y2=\"{bottom}\"/>\
                 <text class=\"tick\" x=\"{x}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
                bottom + 16.0,
                significant(tick, 3)
            );
        }
        for tick in self.y.ticks() {
            let y = pixel(self.y.at(tick));
            let _ = write!(
                svg,
                "<line class=\"grid\" x1=\"{left}\" y1=\"{y}\" x2=\"{right}\" y2=\"{y}\"/>\
                 <text class=\"tick\" x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>",
                left - 5.0,
                y + 4,
                significant(tick, 3)
            );
        }
        let _ = write!(
            svg,
            "<text class=\"axis\" x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\
             <text class=\"axis\" transform=\"translate(14 {}) rotate(-90)\" \
             text-anchor=\"middle\">{}</text>",
            pixel(0.5 * (left + right)),
            h as f64 - 8.0,
            escape(x_name),
            pixel(0.5 * (top + bottom)),
            escape(y_name)
        );
        svg
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_is_escaped() {
        assert_eq!(
            escape("a<b & \"c\">'"),
            "a&lt;b &amp; &quot;c&quot;&gt;&#39;"
        );
    }

    #[test]
    fn linear_ticks_are_round_and_inside() {
        let axis = Axis::linear(0.03, 0.1, 0.0, 100.0);
        let ticks = axis.ticks();
        assert!(ticks.len() >= 3 && ticks.len() <= 8, "{ticks:?}");
        assert!(ticks.iter().all(|t| (0.03..=0.1 + 1e-12).contains(t)));
        assert_eq!(ticks.len(), 4, "steps of 0.02 from 0.04: {ticks:?}");
        assert!((ticks[1] - ticks[0] - 0.02).abs() < 1e-12, "{ticks:?}");
        assert_eq!(axis.at(0.03), 0.0);
        assert!((axis.at(0.1) - 100.0).abs() < 1e-12);
    }

    #[test]
    fn log_ticks_are_decades_or_one_two_five() {
        let wide = Axis::logarithmic(3.0, 4.2e5, 0.0, 1.0);
        assert_eq!(wide.ticks(), [10.0, 100.0, 1e3, 1e4, 1e5]);
        let narrow = Axis::logarithmic(1.2e4, 4.2e6, 0.0, 1.0);
        assert_eq!(narrow.ticks(), [2e4, 5e4, 1e5, 2e5, 5e5, 1e6, 2e6]);
        assert!((narrow.at(4.2e6) - 1.0).abs() < 1e-12);
    }
}
