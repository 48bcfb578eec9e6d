//! Instants as the store keeps them: UTC, millisecond resolution, written in RFC 3339 with a
//! fixed width (`2026-12-15T07:01:00.123Z`) so that comparing the text compares the times.

use std::time::{SystemTime, UNIX_EPOCH};

/// An instant, in milliseconds since the Unix epoch (UTC).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Timestamp {
    unix_ms: i64,
}

const MS_PER_DAY: i64 = 86_400_000;

impl Timestamp {
    pub fn now() -> Self {
        let unix_ms = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map(|d| i64::try_from(d.as_millis()).unwrap_or(i64::MAX))
            .unwrap_or(0);
        Timestamp { unix_ms }
    }

    /// Instants before the epoch are clamped to it (the store never writes one).
    pub fn from_unix_ms(unix_ms: i64) -> Self {
        Timestamp {
            unix_ms: unix_ms.max(0),
        }
    }

    pub fn unix_ms(self) -> i64 {
        self.unix_ms
    }

    /// This instant moved `days` days back (clamped at the epoch).
    pub fn days_before(self, days: u64) -> Self {
        let back = i64::try_from(days)
            .unwrap_or(i64::MAX)
            .saturating_mul(MS_PER_DAY);
        Timestamp::from_unix_ms(self.unix_ms.saturating_sub(back))
    }

    /// `YYYY-MM-DDTHH:MM:SS.mmmZ`: RFC 3339, always 24 characters.
    pub fn to_rfc3339(self) -> String {
        let days = self.unix_ms.div_euclid(MS_PER_DAY);
        let ms_of_day = self.unix_ms.rem_euclid(MS_PER_DAY);
        let (year, month, day) = civil_from_days(days);
        let (h, rest) = (ms_of_day / 3_600_000, ms_of_day % 3_600_000);
        let (m, rest) = (rest / 60_000, rest % 60_000);
        let (s, ms) = (rest / 1000, rest % 1000);
        format!("{year:04}-{month:02}-{day:02}T{h:02}:{m:02}:{s:02}.{ms:03}Z")
    }
}

/// The proleptic Gregorian date of a day number counted from 1970-01-01 (H. Hinnant's
/// `civil_from_days`, valid for every day from the epoch on).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097); // day of the 400-year era, [0, 146096]
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365; // [0, 399]
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100); // day of the year from March 1st
    let mp = (5 * doy + 2) / 153; // month from March, [0, 11]
    let day = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let month = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let year = yoe + era * 400 + i64::from(month <= 2);
    (year, month, day)
}
