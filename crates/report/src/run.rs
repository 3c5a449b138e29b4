//! The identity of one run, stamped into every file it writes (the
//! top-level `run_id` of `front.json`, the `run_id` column of `front.csv`,
//! the `<metadata>` of `front.svg`), so that a reader can tell whether
//! files it read belong together; and the random tokens that keep the
//! names of temporary files unique.

use std::hash::{BuildHasher, Hasher, RandomState};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{SystemTime, UNIX_EPOCH};

/// A run's identity: its start in UTC to the nanosecond, the process id
/// and 64 random bits, e.g. `20261213T101530.123456789Z-4242-3f9a0c1d2e3b4a59`.
/// Only ASCII digits, letters, `.` and `-`, so that it needs no quoting or
/// escaping in JSON, CSV or XML.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct RunId(String);

impl RunId {
    /// A new identity, different from every other run's.
    #[allow(clippy::new_without_default)] // each call is a new identity, not a default value
    pub fn new() -> RunId {
        let since_epoch = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .unwrap_or_default();
        let seconds = since_epoch.as_secs();
        let (year, month, day) = civil_date(seconds / 86_400);
        let time_of_day = seconds % 86_400;
        RunId(format!(
            "{year:04}{month:02}{day:02}T{:02}{:02}{:02}.{:09}Z-{}-{}",
            time_of_day / 3600,
            time_of_day / 60 % 60,
            time_of_day % 60,
            since_epoch.subsec_nanos(),
            std::process::id(),
            random_token()
        ))
    }

    /// The identity as text.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl std::fmt::Display for RunId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// The proleptic Gregorian date of a day counted from 1970-01-01
/// (H. Hinnant's `civil_from_days`, for days on or after the epoch).
fn civil_date(days: u64) -> (u64, u64, u64) {
    let shifted = days + 719_468; // days from 0000-03-01
    let era = shifted / 146_097;
    let day_of_era = shifted % 146_097;
    let year_of_era =
        (day_of_era - day_of_era / 1460 + day_of_era / 36_524 - day_of_era / 146_096) / 365;
    let day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
    let month_from_march = (5 * day_of_year + 2) / 153;
    let day = day_of_year - (153 * month_from_march + 2) / 5 + 1;
    let month = if month_from_march < 10 {
        month_from_march + 3
    } else {
        month_from_march - 9
    };
    let year = era * 400 + year_of_era + u64::from(month <= 2);
    (year, month, day)
}

/// 64 unpredictable bits as 16 hex digits. The standard library's
/// `RandomState` is seeded from the operating system's randomness once
/// per thread and never yields the same keys twice; hashing the time, the
/// process id and a counter with it gives a fresh token on every call,
/// without a crate for random numbers.
pub(crate) fn random_token() -> String {
    static CALLS: AtomicU64 = AtomicU64::new(0);
    let mut hasher = RandomState::new().build_hasher();
    let now = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .unwrap_or_default();
    hasher.write_u128(now.as_nanos());
    hasher.write_u32(std::process::id());
    hasher.write_u64(CALLS.fetch_add(1, Ordering::Relaxed));
    format!("{:016x}", hasher.finish())
}

/// `svg` with the run's identity as its first child element,
/// `<metadata data-run-id="…">`, right after the opening `<svg …>` tag.
pub fn stamp_svg(svg: &str, run_id: &RunId) -> String {
    let open_tag_end = svg
        .find("<svg")
        .and_then(|start| svg[start..].find('>').map(|end| start + end + 1))
        .expect("an SVG document has an <svg> element");
    format!(
        "{}\n<metadata data-run-id=\"{run_id}\">slungwheel run {run_id}</metadata>{}",
        &svg[..open_tag_end],
        &svg[open_tag_end..]
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn civil_dates_of_known_days() {
        assert_eq!(civil_date(0), (1970, 1, 1));
        assert_eq!(civil_date(59), (1970, 3, 1));
        assert_eq!(civil_date(11_016), (2000, 2, 29));
        assert_eq!(civil_date(19_782), (2024, 2, 29));
        assert_eq!(civil_date(20_800), (2026, 12, 13));
    }

    #[test]
    fn run_ids_are_unique_and_plain() {
        let ids: std::collections::HashSet<RunId> = (0..1000).map(|_| RunId::new()).collect();
        assert_eq!(ids.len(), 1000);
        for id in &ids {
            let text = id.as_str();
            assert!(
                text.chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '.' || c == '-'),
                "{text}"
            );
            let parts: Vec<&str> = text.split('-').collect();
            assert_eq!(parts.len(), 3, "{text}");
            assert_eq!(parts[0].len(), "20261213T101530.123456789Z".len(), "{text}");
            assert_eq!(parts[1], std::process::id().to_string());
            assert_eq!(parts[2].len(), 16, "{text}");
        }
    }

    #[test]
    fn tokens_differ_call_to_call() {
        let tokens: std::collections::HashSet<String> = (0..1000).map(|_| random_token()).collect();
        assert_eq!(tokens.len(), 1000);
    }

    #[test]
    fn the_stamp_is_the_first_element_inside_svg() {
        let id = RunId::new();
        let svg = "<svg width=\"10\" height=\"10\" xmlns=\"http://www.w3.org/2000/svg\">\n<rect/>\n</svg>\n";
        let stamped = stamp_svg(svg, &id);
        assert_eq!(
            stamped,
            format!(
                "<svg width=\"10\" height=\"10\" xmlns=\"http://www.w3.org/2000/svg\">\n\
                 <metadata data-run-id=\"{id}\">slungwheel run {id}</metadata>\n<rect/>\n</svg>\n"
            )
        );
    }
}
