//! An instant as the store writes it: RFC 3339 in UTC with milliseconds,
//! `2026-10-01T09:30:00.123Z`, the form both backends produce (SQLite's `strftime`,
//! PostgreSQL's `to_char`). Being one fixed form, its text orders as the instants do.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A valid instant in the store's form; [`Timestamp::parse`] is the only way to make one
/// (serde goes through it too). On the wire it is its text.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Timestamp(String);

/// Text that is not an instant in the store's form.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{text:?} is not an instant of the form 2026-10-01T09:30:00.123Z")]
pub struct TimestampError {
    pub text: String,
}

/// The form, position by position: `d` a digit, anything else itself.
const FORM: &[u8; 24] = b"dddd-dd-ddTdd:dd:dd.dddZ";

impl Timestamp {
    pub fn parse(text: &str) -> Result<Timestamp, TimestampError> {
        let bytes = text.as_bytes();
        let shaped = bytes.len() == FORM.len()
            && bytes.iter().zip(FORM).all(|(&b, &f)| match f {
                b'd' => b.is_ascii_digit(),
                _ => b == f,
            });
        if !shaped || !in_range(text) {
            return Err(TimestampError {
                text: text.to_string(),
            });
        }
        Ok(Timestamp(text.to_string()))
    }

    pub fn as_str(&self) -> &str {
        &self.0
    }
}

/// Whether the fields of a well-shaped text name a real date and time of day.
fn in_range(text: &str) -> bool {
    let field = |from: usize, to: usize| text[from..to].parse::<u32>().unwrap_or(u32::MAX);
    let (year, month, day) = (field(0, 4), field(5, 7), field(8, 10));
    let (hour, minute, second) = (field(11, 13), field(14, 16), field(17, 19));
    let leap = year % 4 == 0 && (year % 100 != 0 || year % 400 == 0);
    let days = match month {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if leap => 29,
        2 => 28,
        _ => return false,
    };
    (1..=days).contains(&day) && hour < 24 && minute < 60 && second < 60
}

impl fmt::Display for Timestamp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // `pad`, so that a table's `{:<24}` lays it out as it would the text.
        f.pad(&self.0)
    }
}

impl FromStr for Timestamp {
    type Err = TimestampError;

    fn from_str(text: &str) -> Result<Timestamp, TimestampError> {
        Timestamp::parse(text)
    }
}

impl Serialize for Timestamp {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&self.0)
    }
}

impl<'de> Deserialize<'de> for Timestamp {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Timestamp, D::Error> {
        let text = String::deserialize(deserializer)?;
        Timestamp::parse(&text).map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_form_both_backends_write_is_read_as_it_is() {
        for text in [
            "2026-10-01T09:30:00.123Z",
            "2024-02-29T23:59:59.999Z",
            "2000-02-29T00:00:00.000Z",
        ] {
            assert_eq!(Timestamp::parse(text).unwrap().as_str(), text);
        }
    }

    #[test]
    fn other_forms_and_impossible_instants_are_refused() {
        for text in [
            "",
            "2026-10-01T09:30:00Z",
            "2026-10-01T09:30:00.123",
            "2026-10-01T09:30:00.123+00:00",
            "2026-10-01 09:30:00.123Z",
            "2026-13-01T09:30:00.123Z",
            "2026-00-01T09:30:00.123Z",
            "2025-02-29T09:30:00.123Z",
            "1900-02-29T09:30:00.123Z",
            "2026-04-31T09:30:00.123Z",
            "2026-10-01T24:00:00.000Z",
            "2026-10-01T09:60:00.000Z",
            "2026-10-01T09:30:60.000Z",
            "2026-10-01T09:30:00.12aZ",
        ] {
            assert_eq!(
                Timestamp::parse(text),
                Err(TimestampError { text: text.into() }),
                "{text}"
            );
        }
    }

    #[test]
    fn serde_reads_and_writes_the_text_and_goes_through_the_check() {
        let text = "\"2026-10-01T09:30:00.123Z\"";
        let stamp: Timestamp = serde_json::from_str(text).unwrap();
        assert_eq!(serde_json::to_string(&stamp).unwrap(), text);
        assert!(serde_json::from_str::<Timestamp>("\"2026-10-01T09:30:00Z\"").is_err());
    }

    #[test]
    fn the_text_orders_as_the_instants_do() {
        let earlier = Timestamp::parse("2026-09-30T23:59:59.999Z").unwrap();
        let later = Timestamp::parse("2026-10-01T00:00:00.000Z").unwrap();
        assert!(earlier < later);
    }
}
